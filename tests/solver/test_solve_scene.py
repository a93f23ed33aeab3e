"""Scene targets: the lab-layout example is missed by the paper's robot and reached by a designed one."""

from pathlib import Path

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


def test_scene_robot_index_and_unreachable_scene(tmp_path):
    with pytest.raises(InputError) as exc:
        scene_goal(EXAMPLE, robot=3)
    assert exc.value.field == "robot"
    far = tmp_path / "far.toml"
    far.write_text(EXAMPLE.read_text().replace("base_m = [-1.2, -0.68]", "base_m = [-1.2, -4.0]"))
    with pytest.raises(InfeasibleError) as exc:
        design_for_goal(scene_goal(far), Problem(starts=1), confidence=0.9)
    assert "out of reach" in str(exc.value)


LATE_TARGET = """shading = "paper"
[[lamp]]
position_m = [0.0, 0.0]
facing = [0.0, -1.0]
[[robot]]
base_m = [-1.0, -0.45]
heading = [1.0, 0.0]
length_m = 2.0
[target]
center_m = [0.5, -0.15]
size_m = [0.5, 0.3]
"""


def test_a_scene_refusal_never_names_a_margin_above_the_one_needed(tmp_path):
    # a target past the lamp, missed by turning too early (README, "Targets"): refused, and the
    # refusal's best margin is below the margin it says is needed (before, a design the search had
    # evaluated on the way met the requirement, and it was refused all the same)
    import re

    path = tmp_path / "late.toml"
    path.write_text(LATE_TARGET, encoding="utf-8")
    goal = scene_goal(path)
    with pytest.raises(InfeasibleError) as err:
        design_for_goal(goal, Problem(), confidence=0.9)
    needed = float(re.search(r"needed ([0-9.]+)", str(err.value)).group(1))
    assert err.value.limit < needed
