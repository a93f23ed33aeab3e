"""Back-solve a design for a target: the optimiser (optimise.py) without a reach probability.

The names the rest of the project uses for a target and a solver config live here:
:class:`Target` (a success radius or saturation curvature that the design must reach at least,
under a lamp scale and a room temperature), :class:`SolverConfig` and :func:`load_config` (the
``--config`` TOML: base design, ``[bounds]``, ``[fixed]``, objective, starts, seed; optimise.py).
:func:`solve` returns the best design by the config's objective whose nominal performance meets the
target; designing for a reach probability is designer.design_for_goal.
"""

from __future__ import annotations

from dataclasses import dataclass

from ppsa_designer.constants import PAPER_HIT_OFFSET_MISSED, PAPER_HIT_OFFSET_REACHED
from ppsa_designer.errors import InfeasibleError
from ppsa_designer.model.calibration import IDENTITY, Calibration
from ppsa_designer.model.design import Design
from ppsa_designer.solver.optimise import Evaluator, Goal, Optimum, Problem, load_problem, optimise, performance_limit

#: The paper's success radius [m]: the middle of its bracket (reached at 0.59 m, missed at 0.74 m);
#: `ppsa-design design` with no target designs for it. The lamp's angular exponent was fitted to it.
PAPER_SUCCESS_RADIUS = 0.5 * (PAPER_HIT_OFFSET_REACHED + PAPER_HIT_OFFSET_MISSED)
#: The target of ``ppsa-design design`` with none given [m]: the largest offset from which the paper's
#: robot reached the lamp in its hit test (Fig. 7, 0.59 m). Not the bracket's middle: at the default
#: reach probability of 0.9 the energy-conserving physics model's largest target is about 0.62 m
#: (tests/solver/test_solve.py), so a default design for 0.665 m would be refused.
DEFAULT_DESIGN_RADIUS = PAPER_HIT_OFFSET_REACHED

#: A target is an optimiser goal (kind, value, lamp scale, room temperature).
Target = Goal
SolverConfig = Problem
load_config = load_problem


@dataclass
class Solution:
    design: Design
    target: Target
    achieved: float
    evaluations: int
    optimum: Optimum


def solve(
    target: Target, config: SolverConfig | None = None, calibration: Calibration = IDENTITY, model: str = "physics"
) -> Solution:
    """The best design (config objective) whose nominal performance meets the target. Raises
    InfeasibleError with the true limit (the largest value over the feasible set) otherwise."""
    cfg = config or SolverConfig()
    ev = Evaluator(cfg, target, calibration, model)
    opt = optimise(ev)
    if not opt.feasible:
        lim = performance_limit(cfg, target, calibration, model, evaluator=ev)
        what = "success radius" if target.kind == "success_radius" else "saturation curvature"
        unit = "m" if target.kind == "success_radius" else "1/m"
        raise InfeasibleError(
            f"a {what} of {target.value:g} {unit} is out of reach within the buildable bounds: "
            f"the largest is {lim['limit']:.3f} {unit} (binding: {', '.join(lim['binding'])})",
            constraint=", ".join(lim["binding"]) or f"{target.kind}_reachable",
            nearest=lim["limit"],
        )
    return Solution(opt.design, target, opt.evaluation.performance, opt.evaluations, opt)


__all__ = ["DEFAULT_DESIGN_RADIUS", "PAPER_SUCCESS_RADIUS", "Solution", "solve"]
