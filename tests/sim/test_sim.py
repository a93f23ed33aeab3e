"""The growth simulator: scalar reference, scenarios from the paper, stop reasons."""

import math

import numpy as np
import pytest

from ppsa_designer.model.design import paper_design
from ppsa_designer.model.scene import CircleObstacle, Lamp, PolygonObstacle, Target
from ppsa_designer.model.section import build_section_model
from ppsa_designer.sim.engine import BLOCKED, FULL_LENGTH, REACHED, LampArrays, simulate_batch, simulate_scalar
from ppsa_designer.sim.hittest import paper_lamp, paper_target


@pytest.fixture(scope="module")
def model():
    return build_section_model(paper_design(), model="paper")


@pytest.fixture(scope="module")
def physics_model():
    return build_section_model(paper_design(), model="physics")


@pytest.mark.parametrize("which", ["paper", "physics"])
def test_batch_matches_scalar_reference(model, physics_model, which):
    """The batch engine and the scalar reference agree under both models: the paper's constant
    spacing and the physics model's spacing that follows each side's bulge."""
    model = model if which == "paper" else physics_model
    assert (model.constant_spacing is None) == (which == "physics")
    lamps = LampArrays.from_lamps([paper_lamp()])
    offs = np.linspace(0.3, 0.9, 13)
    base = np.column_stack([np.full_like(offs, -1.0), -offs])
    res = simulate_batch(model, base, np.array([1.0, 0.0]), 1.8, lamps, target=paper_target())
    for i, o in enumerate(offs):
        reached, tip = simulate_scalar(model, (-1.0, -o), (1.0, 0.0), 1.8, lamps, target=paper_target())
        assert reached == bool(res.reached[i])
        assert np.allclose(tip, res.tip[i], atol=1e-9)


def test_no_light_grows_straight(model):
    lamps = LampArrays.from_lamps([Lamp(position_m=(0, 0), facing=(0, -1))])
    # behind the lamp (cos^n field is zero there): straight line of the full length
    res = simulate_batch(model, [[-1.0, 1.0]], [1.0, 0.0], 1.8, lamps, record=True)
    assert res.stop_reason[0] == FULL_LENGTH
    assert res.tip[0, 1] == pytest.approx(1.0, abs=1e-12)  # straight
    # both lines at the zero-flux contraction (the paper's sigmoid gives 2e-5 there) shorten it a little
    g0 = float(model.contraction(0.0))
    covered = 6 * 0.225
    assert res.tip[0, 0] == pytest.approx(-1.0 + 1.8 - g0 * covered, abs=1e-9)
    assert res.path.shape == (1, 361, 2)


def test_bends_toward_the_lamp_and_stops_parallel_to_its_axis(model):
    lamps = LampArrays.from_lamps([paper_lamp()])
    res = simulate_batch(model, [[-1.0, -0.45]], [1.0, 0.0], 1.8, lamps, record=True)
    h = res.heading[0]
    assert h[1] == pytest.approx(1.0, abs=1e-9)  # turned to +y, into the lamp, and not past it
    assert res.tip[0, 1] > -0.45  # moved toward the lamp


def test_obstacle_deflection_and_self_correction(model):
    # paper Fig. 8: the body deflects around a round obstacle and corrects back toward the light
    lamp = Lamp(position_m=(0.0, 0.0), facing=(0.0, -1.0))
    lamps = LampArrays.from_lamps([lamp])
    target = Target(center_m=(0.0, -0.15), size_m=(0.6, 0.3))
    for cx in (0.06, -0.06):  # obstacle right of the line (Fig. 8 A-C), then left of it (D-F)
        ob = CircleObstacle(center_m=(cx, -0.6), radius_m=0.08)
        res = simulate_batch(
            model, [[0.0, -1.2]], [0.0, 1.0], 1.4, lamps, target=target, obstacles=[ob], shading="bearing", record=True
        )
        path = res.path[0, : res.n_points[0]]
        assert res.stop_reason[0] == REACHED
        aside = -np.sign(cx) * path[:, 0]
        assert aside.max() > 0.08  # pushed aside, away from the obstacle
        assert -np.sign(cx) * res.tip[0, 0] < aside.max() - 0.02  # and came back toward the light
        d = np.hypot(path[:, 0] - cx, path[:, 1] + 0.6)
        assert d.min() >= 0.08 - 1e-9  # never inside the obstacle


def test_polygon_obstacle_and_blocking(model):
    lamps = LampArrays.from_lamps([paper_lamp()])
    wall = PolygonObstacle(vertices_m=((-0.5, -0.9), (0.5, -0.9), (0.5, -0.8), (-0.5, -0.8)))
    res = simulate_batch(model, [[0.0, -1.5]], [0.0, 1.0], 1.8, lamps, obstacles=[wall])
    assert res.stop_reason[0] == BLOCKED  # head on into a flat wall
    slanted = PolygonObstacle(vertices_m=((-0.5, -1.0), (0.5, -0.8), (0.5, -0.7), (-0.5, -0.9)))
    res = simulate_batch(model, [[0.0, -1.5]], [0.0, 1.0], 1.8, lamps, obstacles=[slanted], record=True)
    assert res.stop_reason[0] != BLOCKED
    from shapely.geometry import Point, Polygon

    poly = Polygon(slanted.vertices_m)
    assert not any(poly.contains(Point(p)) for p in res.path[0, : res.n_points[0]])


def test_two_robots_one_lamp(model):
    # paper Fig. 10B: two robots growing in parallel to the same source both reach it
    lamps = LampArrays.from_lamps([paper_lamp()])
    res = simulate_batch(
        model, [[-1.0, -0.4], [1.0, -0.4]], [[1.0, 0.0], [-1.0, 0.0]], 1.8, lamps, target=paper_target()
    )
    assert res.reached.all()


def test_two_robots_two_lamps_diverge(model):
    # paper Fig. 10C: each robot follows the nearer source
    lamps = LampArrays.from_lamps(
        [Lamp(position_m=(-0.6, -0.2), facing=(1.0, 0.0)), Lamp(position_m=(0.6, -0.2), facing=(-1.0, 0.0))]
    )
    res = simulate_batch(model, [[-0.1, -0.9], [0.1, -0.9]], [0.0, 1.0], 1.0, lamps, shading="bearing")
    assert res.tip[0, 0] < -0.25 and res.tip[1, 0] > 0.25


def test_different_lengths_and_zero_heading(model):
    lamps = LampArrays.from_lamps([paper_lamp()])
    res = simulate_batch(model, [[-1, 2.0], [-1, 2.0]], [1.0, 0.0], [0.5, 1.0], lamps)
    np.testing.assert_allclose(res.grown, [0.5, 1.0])
    from ppsa_designer.errors import InputError

    with pytest.raises(InputError):
        simulate_batch(model, [[0, 0]], [0.0, 0.0], 1.0, lamps)


def test_sun_tracking(model):
    # paper Fig. 9: facing up outdoors, the robot bends one way at 10:00 and the other at 14:00.
    # The sun is a lamp with no distance fall-off (c2 = 0) far away along the sun's direction, in the
    # robot's vertical east-west plane (x east, y up). Sun positions and clear-sky GHI from pvlib at
    # Santa Barbara on 2026-06-21 (solar position, Ineichen clear sky): 10:00 elevation 49.2 deg, azimuth 93.2 deg,
    # 717 W/m^2; 14:00 elevation 73.1 deg, azimuth 233.3 deg, 943 W/m^2.
    from ppsa_designer.physics.light import LampProfile

    tips = []
    for elev, azim, ghi in ((49.2, 93.2, 717.0), (73.1, 233.3, 943.0)):
        e, a = math.radians(elev), math.radians(azim)
        u = np.array([math.cos(e) * math.sin(a), math.sin(e)])
        u /= np.linalg.norm(u)
        sun = Lamp(
            position_m=tuple(1e4 * u), facing=tuple(-u), profile=LampProfile(c1=ghi, c2=0.0, angular_exponent=0.0)
        )
        res = simulate_batch(model, [[0.0, 0.0]], [0.0, 1.0], 0.6, LampArrays.from_lamps([sun]))
        tips.append(res.tip[0, 0])
        h = res.heading[0]
        assert h @ u == pytest.approx(1.0, abs=1e-6)  # ends pointing at the sun
    assert tips[0] > 0.05 and tips[1] < -0.02  # east in the morning, west in the afternoon


def test_cached_response_times_are_the_physics_times():
    from ppsa_designer.model.design import paper_design
    from ppsa_designer.physics.transient import response_time
    from ppsa_designer.sim import predict

    base = paper_design()
    designs = [base, base.with_changes(pouch_width_m=0.03, absorber_diameter_m=0.025)]
    predict._cached_response.cache_clear()
    got = predict.response_times_at_flux(designs, [400.0, 250.0])
    assert got == [float(response_time(400.0, designs[0])), float(response_time(250.0, designs[1]))]
    assert predict.response_time_at_flux(designs[1], 250.0) == got[1]  # from the cache
    assert len(predict._cached_response) == 2
