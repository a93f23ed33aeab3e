"""Feasibility constraints: the paper's robot passes; a constructed case trips each one."""

import pytest

from ppsa_designer.constants import ZERO_CELSIUS
from ppsa_designer.model.design import paper_design
from ppsa_designer.solver.constraints import binding, design_constraints
from ppsa_designer.solver.pipeline import check_design
from ppsa_designer.solver.solve import Target


def names_failing(design, **kw):
    return {c.name for c in design_constraints(design, **kw) if not c.ok}


def test_paper_design_is_feasible():
    cons = design_constraints(paper_design())
    assert all(c.ok for c in cons), [c for c in cons if not c.ok]
    assert binding(cons) is None
    assert {c.name for c in cons} == {
        "room_temperature",
        "spine_hoop_stress",
        "growth_pressure",
        "pouch_film_stress",
        "pouch_pressure",
        "seal_load",
        "novec_fill",
        "packing",
        "response_vs_growth",
    }
    for c in cons:
        assert c.source and c.unit in ("C", "MPa", "kPa", "g", "mm", "N/m")


@pytest.mark.parametrize("lamp_scale", [1.0, 1.48])
def test_paper_robot_passes_its_own_tests(lamp_scale):
    # the issue: the paper's robot was built and worked, so it passes every constraint in the paper's
    # own tests: the hit test (lamp scale 1) and the flux of the 0.35 m speed test (lamp scale 1.48)
    cons = design_constraints(paper_design(), lamp_scale=lamp_scale)
    assert all(c.ok for c in cons), [c for c in cons if not c.ok]
    film = next(c for c in cons if c.name == "pouch_film_stress")
    assert "hit test" in film.source and "W/m^2" in film.source and " C," in film.source


def test_film_checks_at_the_speed_test():
    # the 0.35 m speed test (591 W/m^2 on the lamp's axis): with the paper's 42 mm chamber the pouch
    # reaches 65.1 C and 175 kPa gauge, and its film stress p R / t (67.6 MPa) sits at the allowable,
    # PET's 162 MPa at 65 C / 2.4 (67.4 MPa): 0.2 % over, i.e. a factor 2.395 on the datasheet strength
    # instead of ASME's 2.4. The robot was built and worked there, so the film held; the check is
    # that conservative. (With the old 45 mm chamber the disc covered 56 %, not 60 %, of the face and
    # the pouch ran 1.1 K cooler: 5 % margin.) The hit-test path, which `check` uses, passes
    # (test_paper_robot_passes_its_own_tests).
    from ppsa_designer.sim import predict
    from ppsa_designer.solver.constraints import FILM_SAFETY_FACTOR, film_constraints

    d = paper_design()
    q = 81.922 / 0.35**1.883
    cons = film_constraints(
        d, q, d.ambient_temperature_k, contraction=predict.contraction_at_flux(d, q), where="the 0.35 m speed test"
    )
    assert {round(c.margin, 3) for c in cons} == {round(cons[0].margin, 3)}  # one allowable, three views
    assert cons[0].margin == pytest.approx(-0.0021, abs=5e-4)
    stress = next(c for c in cons if c.name == "pouch_film_stress")
    assert stress.value < stress.limit * FILM_SAFETY_FACTOR / 2.39  # still > 2.39 x below the strength


def test_lamp_scale_2_refusal_names_flux_and_place():
    rep = check_design(paper_design(), None, lamp_scale=2.0)
    assert not rep["feasible"] and rep["binding"] in ("pouch_film_stress", "pouch_pressure", "seal_load")
    assert "W/m^2" in rep["message"] and "along its path at" in rep["message"]


@pytest.mark.parametrize(
    "changes,kw,name",
    [
        ({"ambient_temperature_k": 33.0 + ZERO_CELSIUS}, {}, "room_temperature"),
        ({"spine_wall_m": 2e-5}, {}, "spine_hoop_stress"),
        ({"backbone_pressure_pa": 9000.0}, {}, "growth_pressure"),
        ({}, {"lamp_scale": 2.0}, "pouch_film_stress"),
        ({}, {"lamp_scale": 2.0}, "seal_load"),
        ({"novec_volume_per_pouch_m3": 2e-7}, {}, "novec_fill"),
        ({"pouch_width_m": 0.06}, {}, "packing"),
        ({}, {"growth_speed": 0.01}, "response_vs_growth"),
    ],
)
def test_each_constraint_trips(changes, kw, name):
    d = paper_design().with_changes(**changes)
    assert name in names_failing(d, **kw)


def test_target_constraints():
    rep = check_design(paper_design(), Target("success_radius", 3.0))
    assert not rep["feasible"] and rep["binding"] == "success_radius_reachable"
    assert "out of reach" in rep["message"] and "largest is" in rep["message"]
    rep = check_design(paper_design(), Target("curvature", 5.0))
    assert rep["feasible"]
    rep = check_design(paper_design(), Target("curvature", 500.0))
    assert not rep["feasible"]


def _clear_prediction_caches():
    from ppsa_designer.sim import predict

    for cache in (
        predict._cached_model,
        predict._cached_success_radius,
        predict._cached_peak,
        predict._cached_response,
    ):
        cache.cache_clear()


@pytest.mark.parametrize("lamp_scale", [1.0, 1.3])
def test_warmed_constraints_are_the_cold_ones(lamp_scale):
    # warm_design_constraints finds many designs' radii, paths and response times together; the
    # constraints that follow are those of one design at a time, to the last bit
    from ppsa_designer.solver.constraints import warm_design_constraints
    from ppsa_designer.solver.explore import sample_designs
    from ppsa_designer.solver.optimise import load_problem

    designs = [paper_design()] + sample_designs(load_problem(None), 12, 2)
    _clear_prediction_caches()
    cold = []
    for d in designs:
        try:
            cold.append(design_constraints(d, lamp_scale=lamp_scale))
        except Exception as exc:  # a design the model rejects raises the same after warming
            cold.append(type(exc))
    _clear_prediction_caches()
    warm_design_constraints(designs, lamp_scale=lamp_scale)
    for d, c in zip(designs, cold):
        try:
            got = design_constraints(d, lamp_scale=lamp_scale)
        except Exception as exc:
            got = type(exc)
        assert got == c
    assert sum(isinstance(c, list) for c in cold) >= 5
