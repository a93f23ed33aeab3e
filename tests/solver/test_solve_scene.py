"""Scene targets: the lab-layout examples are missed by the paper's robot and reached by designed ones."""

from pathlib import Path

import numpy as np
import pytest

from ppsa_designer.errors import InfeasibleError, InputError
from ppsa_designer.model.design import paper_design
from ppsa_designer.solver.designer import design_for_goal, scene_goal
from ppsa_designer.solver.optimise import Problem, scene_flux_margin

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "lab_layout.toml"


def test_paper_robot_misses_the_lab_layout_and_a_designed_one_reaches():
    goal = scene_goal(EXAMPLE)
    assert scene_flux_margin(paper_design(), goal.scene, 0) < 0  # the paper's robot misses
    # at an even chance: at the default 0.9 this scene is out of reach for every buildable design
    # (a 0.9 design needs ~17 % more nominal reach than its target; the best buildable design reaches
    # only ~9 % farther than the paper's robot: README, "The design solver")
    out = design_for_goal(goal, Problem(starts=1), confidence=0.5)
    d = out["design"]
    assert scene_flux_margin(d, goal.scene, 0) > 0
    assert out["reach_probability"]["estimate"] >= 0.5


def test_a_robot_that_turns_too_early_is_redesigned_at_the_default_confidence():
    # examples/bench_past_lamp.toml: a target past the lamp, missed by the paper's robot turning
    # into the lamp too early; the two-sided flux margin lets the search design one that bends
    # later, and 9 in 10 of the Monte Carlo's robots reach (0.967 measured)
    goal = scene_goal(EXAMPLE.with_name("bench_past_lamp.toml"))
    assert scene_flux_margin(paper_design(), goal.scene, 0) < 0
    out = design_for_goal(goal, Problem(), confidence=0.9)
    assert scene_flux_margin(out["design"], goal.scene, 0) > 0
    assert out["reach_probability"]["ci_low"] >= 0.9
    # and it is the upper end that bounds it: with 1.6 x the light it turns too early and misses
    from ppsa_designer.sim.predict import scene_robot_reached

    reached = scene_robot_reached(out["design"], goal.scene, 0, flux_gain=np.array([0.8, 1.0, 1.25, 1.6, 4.0]))
    assert reached.tolist() == [True, True, True, False, False]


def test_scene_robot_index_and_unreachable_scene(tmp_path):
    with pytest.raises(InputError) as exc:
        scene_goal(EXAMPLE, robot=3)
    assert exc.value.field == "robot"
    far = tmp_path / "far.toml"
    far.write_text(EXAMPLE.read_text().replace("base_m = [-1.2, -0.68]", "base_m = [-1.2, -4.0]"))
    with pytest.raises(InfeasibleError) as exc:
        design_for_goal(scene_goal(far), Problem(starts=1), confidence=0.9)
    assert "out of reach" in str(exc.value)
    # a refusal never names a best margin above the one it says is needed (design_for_goal goes on
    # from any evaluated design that meets everything before it refuses)
    import re

    needed = re.search(r"needed ([0-9.]+)", str(exc.value))
    assert needed is not None and exc.value.limit < float(needed.group(1))
