"""The design optimiser: better than random designs, true limits, config contradictions."""

import math

import pytest

from ppsa_designer.errors import InfeasibleError, InputError
from ppsa_designer.model.design import paper_design
from ppsa_designer.sim import predict
from ppsa_designer.solver.optimise import VARIABLES, Evaluator, Goal, Problem, load_problem, optimise, performance_limit
from ppsa_designer.solver.solve import PAPER_SUCCESS_RADIUS, SolverConfig, Target, solve


def test_every_bound_has_a_source_and_holds_the_paper_design():
    paper = paper_design()
    names = {v.name for v in VARIABLES}
    assert {
        "pouch_length_m",
        "pouch_width_m",
        "seal_width_m",
        "end_margin_m",
        "tail_margin_m",
        "absorber_diameter_m",
        "novec_volume_per_pouch_m3",
        "film_thickness_m",
        "spine_diameter_m",
        "spine_wall_m",
        "backbone_pressure_pa",
        "ppsa_gap_m",
        "pouches_per_ppsa",
        "ppsas_per_side",
    } == names
    for v in VARIABLES:
        assert v.source and v.low < v.high
        assert v.low <= getattr(paper, v.name) <= v.high, v.name


def test_target_already_met_returns_the_base_design():
    # the paper's robot reaches 0.5 m nominally: least change is no change
    sol = solve(Target("success_radius", 0.5), SolverConfig(starts=1))
    assert sol.design == paper_design()
    assert sol.optimum.evaluation.objective == 0.0


def test_optimiser_beats_200_random_feasible_designs():
    # the issue: random feasible designs found lower objectives than the old walk. Here the least
    # Novec that still reaches 0.60 m: the optimiser's design must be no worse than the best of 200
    # random feasible designs near the paper's (scrambled Sobol, every continuous variable within
    # -15 %/+15 % of the paper's value, the strip lengths only shorter so the strips stay on the
    # robot, sizes drawn inside the packing, chamber and hoop-stress caps as explore does)
    from ppsa_designer.solver.explore import sample_designs

    goal = Goal("success_radius", 0.60)
    ev = Evaluator(Problem(starts=2, objective="least_novec"), goal)
    opt = optimise(ev)
    assert opt.feasible
    assert predict.success_radius(opt.design) >= 0.60
    base = paper_design()
    bounds = {}
    for v in VARIABLES:
        if v.integer or v.name == "ppsa_gap_m":
            continue
        x = getattr(base, v.name)
        hi = x if v.name in ("pouch_length_m", "end_margin_m", "tail_margin_m") else 1.15 * x
        bounds[v.name] = (max(v.low, 0.85 * x), min(v.high, hi))
    best_random = math.inf
    feasible = 0
    for d in sample_designs(Problem(bounds=bounds), 512, seed=11):
        e = ev.evaluate(d)
        if e.ok and all(c.ok for c in e.constraints):
            feasible += 1
            best_random = min(best_random, e.objective)
            if feasible == 200:
                break
    assert feasible == 200, feasible
    assert opt.evaluation.objective <= best_random, (opt.evaluation.objective, best_random)


def test_limit_is_never_below_a_design_the_tool_produced():
    # the case: the --curvature 6 design reaches farther than the old "largest" success radius
    k6 = solve(Target("curvature", 6.0), SolverConfig(starts=1)).design
    r6 = predict.success_radius(k6)
    lim = performance_limit(SolverConfig(starts=1), Goal("success_radius", 1.0))
    assert r6 <= lim["limit"]
    # and the design for 0.61 m at a reach probability of 0.9 (nominally farther still). 0.61 m: the
    # refusal message puts the largest target at that probability at about 0.621 m since the pouch
    # correction was refitted at the paper's 42 mm chamber (it was 0.644 m with 45 mm, and this used 0.62)
    from ppsa_designer.solver.designer import design_for_goal

    r61 = predict.success_radius(design_for_goal(Goal("success_radius", 0.61), Problem())["design"])
    assert r61 <= lim["limit"]
    assert lim["binding"]  # the constraints / bounds that stop it
    with pytest.raises(InfeasibleError) as exc:
        solve(Target("success_radius", 3.0), SolverConfig(starts=1))
    assert exc.value.nearest == pytest.approx(lim["limit"], rel=0.02)
    assert "out of reach" in str(exc.value) and "binding" in str(exc.value)


def test_refusal_at_a_probability_gives_the_nearest_target_at_that_probability():
    # issue 10/14: a refusal at --confidence 0.9 names two numbers: the hard (nominal) limit and the
    # largest target estimated reachable at 0.9, which is what a user can ask for instead
    from ppsa_designer.solver.designer import design_for_goal

    with pytest.raises(InfeasibleError) as exc:
        design_for_goal(Goal("success_radius", 3.0), Problem(starts=1), confidence=0.9)
    e = exc.value
    assert isinstance(e.limit, float) and isinstance(e.nearest, float)
    assert 0 < e.nearest < e.limit
    assert f"bounds is {e.limit:.3f} m" in str(e) and f"at that probability is about {e.nearest:.3f} m" in str(e)
    # without a probability the nearest target is the limit itself
    with pytest.raises(InfeasibleError) as nominal:
        design_for_goal(Goal("success_radius", 3.0), Problem(starts=1), confidence=None)
    assert nominal.value.nearest == nominal.value.limit == pytest.approx(e.limit, rel=1e-9)


def test_least_novec_uses_less_novec_than_least_change():
    t = Target("success_radius", PAPER_SUCCESS_RADIUS)
    a = solve(t, SolverConfig(starts=1)).design
    b = solve(t, SolverConfig(starts=1, objective="least_novec")).design
    assert b.pouch_count * b.novec_volume_per_pouch_m3 < a.pouch_count * a.novec_volume_per_pouch_m3
    assert predict.success_radius(b) >= PAPER_SUCCESS_RADIUS


def test_config_fixes_and_bounds(tmp_path):
    p = tmp_path / "c.toml"
    p.write_text(
        'objective = "least_film"\nstarts = 1\n[bounds]\npouch_width_m = [0.03, 0.05]\n'
        "[fixed]\nbackbone_pressure_pa = 15000.0\npouches_per_ppsa = 4\n"
    )
    cfg = load_problem(p)
    assert "backbone_pressure_pa" not in cfg.free and "pouches_per_ppsa" not in cfg.free
    assert cfg.bounds["pouch_width_m"] == (0.03, 0.05) and cfg.objective == "least_film"
    assert cfg.base.backbone_pressure_pa == 15000.0 and cfg.base.pouches_per_ppsa == 4


@pytest.mark.parametrize(
    "text,key",
    [
        ("[bounds]\npouch_width_m = [0.05, 0.03]\n", "bounds.pouch_width_m"),
        ("[bounds]\npouch_width_m = [0.01, 0.03]\n", "bounds.pouch_width_m"),  # outside the buildable bounds
        ("[bounds]\ncolour = [1, 2]\n", "bounds.colour"),
        ("[fixed]\npouch_width_m = 0.2\n", "fixed.pouch_width_m"),  # a fixed value outside its bounds
        ("[fixed]\npouch_width_m = 0.04\n[bounds]\npouch_width_m = [0.03, 0.05]\n", "fixed.pouch_width_m"),
        (
            'objective = "least_novec"\n[fixed]\nnovec_volume_per_pouch_m3 = 1.5e-6\npouches_per_ppsa = 5\n'
            "ppsas_per_side = 6\n",
            "objective",
        ),  # an objective on fixed variables only
        ('objective = "cheapest"\n', "objective"),
        ("[other]\n", "other"),
    ],
)
def test_contradictory_config_names_the_key(tmp_path, text, key):
    p = tmp_path / "c.toml"
    p.write_text(text)
    with pytest.raises(InputError) as exc:
        load_problem(p)
    assert exc.value.field == key
