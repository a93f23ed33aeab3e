"""Design for a goal at a reach probability: optimise, check by Monte Carlo, verify afresh.

1. The goal's required nominal value starts at the target raised by the spread of the tolerance
   model at the base design: for a success radius, the base design's success radius over the
   offset it reaches with the aimed probability (design Monte Carlo, reach.DESIGN_SEED); for a
   curvature, over the matching lower quantile of its curvature; for a scene, the flux margin
   that the matching lower quantile of the samples' flux gains needs.
2. The optimiser (optimise.py) finds the best design that meets that nominal requirement.
3. The design Monte Carlo checks the design (same samples, so designs are compared on equal
   terms); if it falls short, the requirement is raised by the shortfall and the optimiser runs
   again from the last design (at most :data:`MAX_ROUNDS` times).
4. A fresh Monte Carlo (reach.VERIFY_SEED, independent samples) gives the reported reach
   probability and its 95 % interval; the design passes when the estimate is at least P.

An infeasible goal is refused with the true limit (optimise.performance_limit) and the constraints
and bounds binding there.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from ppsa_designer.errors import InfeasibleError, InputError
from ppsa_designer.io.progress import ProgressHook, Stages
from ppsa_designer.model.calibration import IDENTITY, Calibration
from ppsa_designer.model.design import Design
from ppsa_designer.solver import reach
from ppsa_designer.solver.optimise import Evaluator, Goal, Problem, StartResult, optimise, performance_limit

#: Default reach probability of ``design`` (README: nine robots in ten reach; a coin flip is what
#: a design that lands exactly on its target gives).
DEFAULT_CONFIDENCE = 0.9
#: Optimise-and-check rounds of step 3 (module docstring).
MAX_ROUNDS = 4
#: Shares of the progress of :func:`design_for_goal` (CHOICE, from designs for a 0.6 m success
#: radius at P = 0.9 on the paper's lamp: with 2 starts, step 1 took 0.7 s, the rounds 11.9, 3.3 and
#: 2.3 s with a design Monte Carlo of 0.6 s each, the fresh Monte Carlo 0.1 s; with 1 start in a
#: fresh process, step 1 took 1.8 s (the first tabulations), the rounds 6.0, 4.9 and 3.2 s with a
#: design Monte Carlo of about 1 s): step 1 up to PROGRESS_REQUIREMENT, the rounds up to
#: PROGRESS_ROUNDS, the fresh Monte Carlo the rest.
PROGRESS_REQUIREMENT = 0.06
PROGRESS_ROUNDS = 0.97
#: The first round's share of the rounds' progress; each later round takes half of what is left
#: (the last all of it), as the rounds after the first start warm from one design. Within a round
#: the design Monte Carlo takes the last PROGRESS_CHECK of it (same runs as above).
PROGRESS_FIRST_ROUND = 0.7
PROGRESS_CHECK = 0.2


def _round_share(rnd: int) -> tuple[float, float]:
    """The share (low, high) of the rounds' progress that round ``rnd`` (from 0) takes."""

    def edge(r: int) -> float:
        if r <= 0:
            return 0.0
        if r >= MAX_ROUNDS:
            return 1.0
        return 1.0 - (1.0 - PROGRESS_FIRST_ROUND) * 0.5 ** (r - 1)

    return edge(rnd), edge(rnd + 1)


_WHAT = {
    "success_radius": ("success radius", "m"),
    "curvature": ("saturation curvature", "1/m"),
    "scene": ("scene flux margin", "-"),
}


def check_confidence(p: float | None) -> float | None:
    if p is None:
        return None
    if isinstance(p, bool) or not isinstance(p, (int, float)) or not math.isfinite(p) or not 0.0 < p < 1.0:
        raise InputError("confidence", p, "must be a probability strictly between 0 and 1")
    return float(p)


def _aimed_quantity(
    design: Design, goal: Goal, probability: float, cal: Calibration, model: str, pert: dict[str, Any]
) -> float:
    """The goal's quantity that ``probability`` of the design's samples reach (the design MC)."""
    from ppsa_designer.sim import predict

    if goal.kind == "success_radius":
        return reach.offset_quantile(design, probability, pert, cal, model, goal.lamp_scale)
    if goal.kind == "curvature":
        return float(np.quantile(pert["bend_gain"], 1 - probability)) * predict.saturation_curvature(design, cal, model)
    hits = reach.scene_reached(design, goal.scene, goal.robot, pert, cal, model)
    return float(hits.mean())


def _requirement(
    design: Design, goal: Goal, probability: float | None, cal: Calibration, model: str, nominal: float
) -> float:
    """The nominal value a design needs for the goal at ``probability`` (step 1)."""
    if probability is None:
        return goal.value if goal.kind != "scene" else 0.0
    pert = reach.perturbations(design, cal, model, reach.DESIGN_SAMPLES, reach.DESIGN_SEED)
    if goal.kind == "scene":
        # reaching with the samples' (1 - P) quantile of flux gain
        q = float(np.quantile(pert["flux_gain"], 1 - probability))
        return max(0.0, -math.log(max(q, 1e-3)))
    q = _aimed_quantity(design, goal, probability, cal, model, pert)
    ratio = nominal / q if q > 0 else 1.5
    return goal.value * max(ratio, 1.0)


def _limit_message(
    goal: Goal, probability: float | None, lim: dict[str, Any], required: float, problem: Problem
) -> str:
    what, unit = _WHAT[goal.kind]
    binding = ", ".join(lim["binding"]) or "none found"
    if goal.kind == "scene":
        return (
            f"the scene's target is out of reach for every design within the buildable bounds: the best design "
            f"{'misses it' if lim['limit'] < 0 else 'reaches it with a flux margin of ' + format(lim['limit'], '.3f')}"
            f" (needed {required:.3f}{'' if probability is None else f' for a reach probability of {probability:g}'}"
            f"); binding there: {binding}"
        )
    amb = "" if goal.ambient_temperature is None else f" at {goal.ambient_temperature - 273.15:.0f} C"
    msg = (
        f"a {what} of {goal.value:g} {unit} is out of reach: with this lamp (scale {goal.lamp_scale:g}){amb} "
        f"the largest {what} within the buildable bounds is {lim['limit']:.3f} {unit} (binding there: {binding})"
    )
    if probability is not None and required > goal.value:
        msg += (
            f"; a reach probability of {probability:g} needs a nominal {required:.3f} {unit}, so the largest "
            f"target at that probability is about {_nearest_at_probability(goal, lim, required):.3f} {unit}"
        )
    return msg


def _nearest_at_probability(goal: Goal, lim: dict[str, Any], required: float) -> float:
    """The largest target reachable at the requested probability, estimated from the nominal limit:
    the optimiser needed a nominal ``required`` for ``goal.value`` at that probability, and the
    tolerance model's spread scales with the target (relative tolerances), so the same ratio holds
    at the limit. An estimate (it is not designed and verified), and the message says "about"."""
    limit = float(lim["limit"])
    if goal.kind == "scene" or required <= goal.value:
        return limit
    return goal.value * limit / required


def design_for_goal(
    goal: Goal,
    problem: Problem,
    calibration: Calibration = IDENTITY,
    model: str = "physics",
    *,
    confidence: float | None = DEFAULT_CONFIDENCE,
    growth_speed: float | None = None,
    verify_samples: int = reach.VERIFY_SAMPLES,
    progress: ProgressHook | None = None,
) -> dict[str, Any]:
    """Design for a goal (module docstring). Raises InfeasibleError with the limit and the binding
    constraints when no buildable design meets it.

    ``progress``: a hook (io/progress.py) told at each step, each optimiser round, start and
    iteration, and the Monte Carlos; the fractions rise to 1.0 at the end."""
    confidence = check_confidence(confidence)
    stages = Stages.of(progress)
    cal = calibration
    ev0 = Evaluator(problem, goal, cal, model, growth_speed)
    base = ev0.base
    base_eval = ev0.evaluate(base)
    if not base_eval.ok:
        raise InfeasibleError("the base design cannot be evaluated by the model", constraint="base")
    aim = None if confidence is None else reach.design_margin_probability(confidence)
    if aim is not None:
        stages(f"optimising: the base design's spread (design Monte Carlo of {reach.DESIGN_SAMPLES} robots)", 0.0)
    required = _requirement(base, goal, aim, cal, model, base_eval.performance)
    first = PROGRESS_REQUIREMENT if aim is not None else 0.0
    rounds_part = stages.part(first, PROGRESS_ROUNDS)
    warm = None
    rounds = []
    opt = None
    ev = None
    starts: list[StartResult] = []  # every round's starts, reported together
    evaluations = 0
    for rnd in range(MAX_ROUNDS):
        ev = Evaluator(problem, goal, cal, model, growth_speed, required=required)
        # with no reach probability there is one round
        this = rounds_part.part(*(_round_share(rnd) if aim is not None else (0.0, 1.0)))
        opt = optimise(
            ev,
            warm=warm,
            starts=None if warm is None else 1,
            progress=this.part(0.0, 1.0 - PROGRESS_CHECK, "" if rnd == 0 else f"round {rnd + 1}: "),
        )
        for st in opt.starts:
            if rnd:
                st.start = f"round {rnd + 1}: {st.start}"
            starts.append(st)
        evaluations += opt.evaluations
        opt.starts = starts
        opt.evaluations = evaluations
        met = [] if opt.feasible else [e for e in ev.cache.values() if e.ok and all(c.ok for c in e.constraints)]
        if met:
            # the searches ended elsewhere, but a design they evaluated on the way (a finite-
            # difference neighbour, a rejected step) meets everything: go on from the best of
            # them rather than refuse a target a design has been seen to meet
            again = optimise(ev, warm=min(met, key=lambda e: e.objective).design, starts=1)
            evaluations += again.evaluations
            if again.feasible:
                starts.extend(again.starts)
                again.starts, again.evaluations = starts, evaluations
                opt = again
        if not opt.feasible:
            lim = performance_limit(
                problem, goal, cal, model, growth_speed, evaluator=ev, progress=stages.part(this.hi, 1.0, "refused: ")
            )
            raise InfeasibleError(
                _limit_message(goal, confidence, lim, required, problem),
                constraint=", ".join(lim["binding"]) or f"{goal.kind}_reachable",
                nearest=_nearest_at_probability(goal, lim, required) if confidence is not None else lim["limit"],
                limit=lim["limit"],
            )
        if aim is None:
            break
        this(f"checking round {rnd + 1}: design Monte Carlo of {reach.DESIGN_SAMPLES} robots", 1.0 - PROGRESS_CHECK)
        pert = reach.perturbations(opt.design, cal, model, reach.DESIGN_SAMPLES, reach.DESIGN_SEED)
        if goal.kind == "scene":
            p = float(reach.scene_reached(opt.design, goal.scene, goal.robot, pert, cal, model).mean())
            rounds.append({"required": required, "design_mc_probability": p})
            if p >= aim:
                break
            required += 0.05 + 0.5 * (aim - p)  # more flux margin; the scene has no offset to scale
        else:
            q = _aimed_quantity(opt.design, goal, aim, cal, model, pert)
            rounds.append({"required": required, "achieved_at_aim": q})
            if q >= goal.value:
                break
            required *= goal.value / max(q, 1e-6) * (1 + 1e-3)
        warm = opt.design
    assert opt is not None and ev is not None
    design = opt.design
    prob = reach.reach_probability(
        design, goal, cal, model, samples=verify_samples, progress=stages.part(PROGRESS_ROUNDS, 1.0)
    )
    return {
        "design": design,
        "optimum": opt,
        "required": required,
        "rounds": rounds,
        "reach_probability": prob,
        "confidence": confidence,
        "evaluation": opt.evaluation,
    }


def scene_goal(
    path: str | Path, robot: int | None = None, ambient_temperature: float | None = None, base: Design | None = None
) -> Goal:
    """A goal from a scene TOML: robot ``robot`` (default 0) must reach the scene's target from its
    base pose, around its obstacles, under its lamps. InputError naming ``robot`` when the scene has
    no such robot."""
    from ppsa_designer.model.scene import load_scene

    scene = load_scene(path, default_design=base)
    k = 0 if robot is None else robot
    if isinstance(k, bool) or not isinstance(k, int) or not 0 <= k < len(scene.robots):
        raise InputError("robot", robot, f"must be a robot index from 0 to {len(scene.robots) - 1} of the scene")
    if scene.target is None:
        raise InfeasibleError("the scene has no target to reach", constraint="scene_target")
    return Goal("scene", 0.0, 1.0, ambient_temperature, scene=scene, robot=k, scene_path=str(path))


__all__ = [
    "DEFAULT_CONFIDENCE",
    "MAX_ROUNDS",
    "PROGRESS_CHECK",
    "PROGRESS_FIRST_ROUND",
    "PROGRESS_REQUIREMENT",
    "PROGRESS_ROUNDS",
    "check_confidence",
    "design_for_goal",
    "scene_goal",
]
