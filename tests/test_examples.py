"""The example scenes in examples/ run and show the paper's behaviours."""

import json
from pathlib import Path

import pytest

from ppsa_designer.cli import main

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def robots(capsys, name):
    code = main(["simulate", "--scene", str(EXAMPLES / name), "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    return json.loads(out)["robots"]


def test_obstacle(capsys):
    (r,) = robots(capsys, "obstacle.toml")
    xs = [p[0] for p in r["path_m"]]
    assert r["reached"] and min(xs) < -0.08 and r["tip_m"][0] > min(xs) + 0.02  # aside, then back


def test_two_robots_one_lamp(capsys):
    assert [r["reached"] for r in robots(capsys, "two_robots_one_lamp.toml")] == [True, True]


def test_two_robots_two_lamps(capsys):
    left, right = robots(capsys, "two_robots_two_lamps.toml")
    assert left["reached"] and left["tip_m"][0] < -0.25 and right["tip_m"][0] > 0.25


@pytest.mark.parametrize("name,east", [("sun_1000.toml", True), ("sun_1400.toml", False)])
def test_sun(capsys, name, east):
    # the paper's Fig. 9: east at 10:00, west at 14:00. At 14:00 the sun is high (73 deg) and a side
    # face gets 358 W/m^2 (scripts/sun_irradiance.py), which heats the pouch like ~145 W/m^2 of the
    # lamp, below the sigmoid's midpoint: the robot bends west, less than it bent east at 10:00. The
    # sun heats through the disc alone (the film absorbs under 1 % of sunlight), and near Novec's
    # boiling point that is sensitive to the disc's share of the face: the tip moves 0.094 m west with
    # the paper's 42 mm chamber (disc 60 % of the face), 0.019 m with a 45 mm one (56 %)
    (r,) = robots(capsys, name)
    assert (r["tip_m"][0] > 0.2) if east else (-0.11 < r["tip_m"][0] < -0.08)


def test_hot_spot_is_found():
    # a 300 C hot spot 0.2 m across (examples/hot_spot.toml): reached from 0.4 m, not from 0.5 m
    import pathlib
    import tempfile

    from ppsa_designer.model.scene import load_scene
    from ppsa_designer.sim import predict

    sc = load_scene(EXAMPLES / "hot_spot.toml")
    assert sc.lamps[0].source.kind == "greybody"
    assert predict.simulate_scene(sc)[0]["reached"]
    text = (EXAMPLES / "hot_spot.toml").read_text().replace("[-1.0, -0.4]", "[-1.0, -0.5]")
    with tempfile.TemporaryDirectory() as tmp:
        far = pathlib.Path(tmp) / "far.toml"
        far.write_text(text)
        assert not predict.simulate_scene(load_scene(far))[0]["reached"]
