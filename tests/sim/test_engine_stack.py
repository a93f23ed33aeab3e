"""Robots of many designs in one engine run (model.SectionStack): bit for bit each design's own run."""

import numpy as np
import pytest

from ppsa_designer.constants import SECTION_LENGTH
from ppsa_designer.errors import InfeasibleError, InputError
from ppsa_designer.model.calibration import IDENTITY
from ppsa_designer.model.design import design_from_dict, paper_design
from ppsa_designer.model.scene import CircleObstacle, Lamp, Target
from ppsa_designer.model.section import FLUX_GRID, SectionStack, build_section_model
from ppsa_designer.sim import hittest, predict
from ppsa_designer.sim.engine import LampArrays, simulate_batch
from ppsa_designer.sim.hittest import hit_test, success_radii, success_radius
from ppsa_designer.solver import reach
from ppsa_designer.solver.explore import sample_designs
from ppsa_designer.solver.optimise import load_problem

FIELDS = ("reached", "stop_reason", "tip", "heading", "grown", "actuated_end")
RECORDED = ("path", "gamma_left", "gamma_right", "n_points")


def _loads(d):
    try:
        design_from_dict(d.to_dict())
    except InputError:
        return False
    return True


@pytest.fixture(scope="module")
def designs():
    """Sampled designs that load, and the paper's (diverse pitches, margins, pouches, spines)."""
    ds = [d for d in sample_designs(load_problem(None), 16, 3) if _loads(d)] + [paper_design()]
    assert len(ds) >= 12
    return ds


@pytest.fixture(scope="module", params=["physics", "paper"])
def models(request, designs):
    return [build_section_model(d, model=request.param) for d in designs]


def _assert_same(one, many, rows, fields):
    for f in fields:
        a, b = getattr(one, f), getattr(many, f)
        assert a is not None and b is not None, f
        assert np.array_equal(a, b[rows]), f


def test_stacked_lookup_is_each_table(models):
    stack = SectionStack.from_models(models)
    # on the grid, between grid points, and clamped at both ends (the last row of each table)
    q = np.concatenate([FLUX_GRID[:5], FLUX_GRID[-3:], [-1.0, 1.3, 161.7, 4999.9, 5000.0, 1e6]])
    for j, m in enumerate(models):
        g, h = stack.contraction.both(q, np.full(q.shape, stack.row_offset[j]))
        g1, h1 = m.contraction.both(q)
        assert np.array_equal(g, g1) and np.array_equal(h, h1)
        assert np.array_equal(stack.contraction(q, int(stack.row_offset[j])), m.contraction(q))


def test_some_sections_bend_for_some_designs_only(models):
    # the stacked runs below cover steps where some robots' sections carry pouches and others' not
    act, star = SectionStack.from_models(models).actuation(SECTION_LENGTH, 360)
    mixed = (act.max(axis=0) > 0) & (act.min(axis=0) == 0)
    assert mixed.any()
    assert len(set(star.tolist())) > 1


@pytest.mark.parametrize("record", [False, True])
@pytest.mark.parametrize("perturbed", [False, True])
def test_stacked_hit_test_is_per_design(models, record, perturbed):
    stack = SectionStack.from_models(models)
    off = np.linspace(0.0, 1.0, 24)
    n = off.size
    D = len(models)
    rng = np.random.default_rng(5)
    kw = {}
    if perturbed:
        kw = {
            "flux_gain": rng.uniform(0.6, 1.4, n * D),
            "flux_offset": rng.normal(0.0, 10.0, n * D),
            "bend_gain": rng.uniform(0.7, 1.3, n * D),
        }
    # designs interleaved, so that dropping stopped robots mixes them
    di = np.tile(np.arange(D), n)
    offs = np.repeat(off, D)
    many = hit_test(stack, offs, design_index=di, record=record, **kw)
    for j, m in enumerate(models):
        rows = di == j
        one = hit_test(m, offs[rows], record=record, **{k: v[rows] for k, v in kw.items()})
        _assert_same(one, many, rows, FIELDS + (RECORDED if record else ()))


def test_stacked_scene_with_obstacle_and_lengths(models):
    """Robots of different lengths and headings near an obstacle (the engine's general path)."""
    stack = SectionStack.from_models(models)
    lamps = LampArrays.from_lamps([Lamp(position_m=(0.0, 0.0), facing=(0.0, -1.0))])
    target = Target(center_m=(0.0, -0.2), size_m=(0.4, 0.2))
    obstacles = [CircleObstacle(center_m=(-0.3, -0.45), radius_m=0.08)]
    rng = np.random.default_rng(9)
    D = len(models)
    B = 12 * D
    di = rng.permutation(np.repeat(np.arange(D), 12))
    base = np.column_stack([rng.uniform(-1.0, -0.6, B), rng.uniform(-0.8, -0.3, B)])
    head = np.column_stack([np.ones(B), rng.uniform(-0.2, 0.4, B)])
    length = rng.uniform(0.5, 1.8, B)
    kw = {"target": target, "obstacles": obstacles}
    for record in (False, True):
        many = simulate_batch(stack, base, head, length, lamps, design_index=di, record=record, **kw)
        for j, m in enumerate(models):
            rows = di == j
            one = simulate_batch(m, base[rows], head[rows], length[rows], lamps, record=record, **kw)
            if record:  # a run of one design has as many points as its longest robot needs
                assert one.path is not None and many.path is not None
                w = one.path.shape[1]
                assert np.array_equal(one.path, many.path[rows, :w])
                assert np.all(many.path[rows, w:] == many.path[rows, w - 1 : w])
                assert np.array_equal(one.n_points, many.n_points[rows])
            _assert_same(one, many, rows, FIELDS)


def test_stack_refuses_mixed_models(designs):
    with pytest.raises(ValueError, match="contraction model"):
        SectionStack.from_models([build_section_model(designs[0]), build_section_model(designs[1], model="paper")])
    with pytest.raises(InputError):
        simulate_batch(
            SectionStack.from_models([build_section_model(designs[0])]),
            [[0.0, 0.0]],
            [1.0, 0.0],
            0.1,
            LampArrays.from_lamps([hittest.paper_lamp()]),
        )


def test_success_radii_are_per_design(models):
    assert success_radii(models) == [success_radius(m) for m in models]
    assert success_radii(models, lamp_scale=1.7, upper=0.5) == [
        success_radius(m, lamp_scale=1.7, upper=0.5) for m in models
    ]


def _forced(monkeypatch, bad, stage):
    """hit_test with the robots of design ``bad`` all reaching: in every sweep (its search doubles
    to MAX_SEARCH_RADIUS) or only in the fine sweeps (its fine windows never hold the edge)."""
    real = hittest.hit_test

    def fake(model, offsets, *, design_index=None, **kw):
        res = real(model, offsets, design_index=design_index, **kw)
        is_bad = np.array([m.design == bad for m in model.models])[design_index]
        if stage == "coarse" or kw.get("section_length") == SECTION_LENGTH:
            res.reached[is_bad] = True
        return res

    monkeypatch.setattr(hittest, "hit_test", fake)


@pytest.mark.parametrize(("stage", "message"), [("coarse", "every offset"), ("fine", "did not converge")])
def test_success_radii_errors(monkeypatch, designs, stage, message):
    ms = [build_section_model(d) for d in designs[:4]]
    good = [success_radius(m) for m in ms]
    _forced(monkeypatch, designs[2], stage)
    got = success_radii(ms, errors="nan")
    assert np.isnan(got[2])
    assert got[:2] + got[3:] == good[:2] + good[3:]
    with pytest.raises(InfeasibleError, match=message):
        success_radii(ms)
    with pytest.raises(InfeasibleError, match=message):
        success_radius(ms[2])
    with pytest.raises(ValueError):
        success_radii(ms, errors="ignore")


def test_predict_success_radii_seed_the_cache(monkeypatch, designs):
    predict._cached_success_radius.cache_clear()
    one = [predict.success_radius(d) for d in designs]
    predict._cached_success_radius.cache_clear()
    many = predict.success_radii(designs + designs[:2])
    assert many == one + one[:2]
    assert len(predict._cached_success_radius) == len(designs)

    def no_search(*args, **kwargs):
        raise AssertionError("searched again")

    monkeypatch.setattr(hittest, "success_radius", no_search)
    monkeypatch.setattr(hittest, "success_radii", no_search)
    assert [predict.success_radius(d) for d in designs] == one
    assert predict.success_radii(designs) == one


def test_predict_success_radii_do_not_cache_failures(monkeypatch, designs):
    predict._cached_success_radius.cache_clear()
    _forced(monkeypatch, designs[1], "fine")
    got = predict.success_radii(designs[:3], errors="nan")
    assert np.isnan(got[1]) and not np.isnan(got[0])
    assert len(predict._cached_success_radius) == 2
    with pytest.raises(InfeasibleError):
        predict.success_radius(designs[1])
    predict._cached_success_radius.cache_clear()


def test_hit_test_reached_many_is_per_design(designs):
    perts = [reach.perturbations(d, IDENTITY, "physics", 60, 11 + i) for i, d in enumerate(designs)]
    for offsets in (0.45, [0.1 + 0.05 * i for i in range(len(designs))]):
        many = predict.hit_test_reached_many(designs, offsets, perts, IDENTITY, "physics", 1.3)
        per = offsets if isinstance(offsets, list) else [offsets] * len(designs)
        one = [reach.hit_test_reached(d, o, p, IDENTITY, "physics", 1.3) for d, o, p in zip(designs, per, perts)]
        assert all(np.array_equal(a, b) for a, b in zip(many, one))
        assert any(a.any() for a in one) and any(not a.all() for a in one)  # hits and misses both


def test_path_peak_flux_many_is_per_design(designs):
    assert predict.path_peak_flux_many(designs) == [predict.path_peak_flux(d) for d in designs]
    offs = [0.05 * i for i in range(len(designs))]
    assert predict.path_peak_flux_many(designs, lamp_scale=0.8, offsets=offs) == [
        predict.path_peak_flux(d, lamp_scale=0.8, offset_m=o) for d, o in zip(designs, offs)
    ]
    with pytest.raises(InputError):
        predict.path_peak_flux_many(designs, offsets=offs[:-1])


def test_a_design_turning_sharply_leaves_the_others_as_alone(models):
    """The engine turns by the cos/sin series unless a robot turns by 0.05 rad or more in a
    section; that choice is each design's own, as in its run alone (here one design's gain of 12
    turns it by up to ~0.5 rad per 20 mm section, the others stay below 0.05 rad)."""
    from dataclasses import replace

    sharp = [replace(models[0], curvature_gain=12.0)] + models[1:]
    stack = SectionStack.from_models(sharp)
    D = len(sharp)
    off = np.linspace(0.0, 1.0, 16)
    di = np.repeat(np.arange(D), off.size)
    offs = np.tile(off, D)
    for ds in (SECTION_LENGTH, 4 * SECTION_LENGTH):
        many = hit_test(stack, offs, design_index=di, section_length=ds)
        for j, m in enumerate(sharp):
            rows = di == j
            _assert_same(hit_test(m, offs[rows], section_length=ds), many, rows, FIELDS)
