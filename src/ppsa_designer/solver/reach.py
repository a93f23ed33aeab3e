"""Reach probability: how likely a robot built to a design is to meet its target.

The tolerance model is robustness.TOLERANCES (Novec fill, seal positions, lamp output, room
temperature) plus the model's own calibration uncertainty, :data:`MODEL_FLUX_REL`: the paper brackets
the success radius of its robot between 0.59 m (reached) and 0.74 m (missed) and the lamp law was
fitted to the middle of that bracket, so the model's success radius is uncertain by about a quarter
of the bracket (1 sigma: the bracket taken as +-2 sigma). That is carried as an extra flux gain
whose 1-sigma spread gives the same success-radius spread at the paper's design
(scripts/fit_model_uncertainty.py: 0.0375 m of 0.665 m, d ln R / d ln q = 0.56, so 0.10).

Every sample is one robot as built and tested. For a success-radius target the sample reaches when
its hit test from the target offset reaches; for a curvature target when its saturation curvature
is at least the target; for a scene when its robot reaches the scene's target. The estimate is the
fraction of samples that reach, with an exact (Clopper-Pearson) 95 % interval.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from ppsa_designer.io.progress import ProgressHook, Stages
from ppsa_designer.model.calibration import IDENTITY, Calibration
from ppsa_designer.model.design import Design
from ppsa_designer.types import ArrayLike

if TYPE_CHECKING:
    from ppsa_designer.model.scene import Scene
    from ppsa_designer.solver.optimise import Goal

#: 1-sigma relative flux gain for the model's calibration uncertainty (module docstring; fitted by
#: scripts/fit_model_uncertainty.py).
MODEL_FLUX_REL = 0.10
#: Seed of the Monte Carlo the optimiser designs with (common random numbers across designs).
DESIGN_SEED = 20230118
#: Seed of the fresh Monte Carlo that verifies a finished design (independent of the design seed).
VERIFY_SEED = 4_000_037
#: Samples of the design Monte Carlo (standard error 0.007 at P = 0.9).
DESIGN_SAMPLES = 2000
#: Samples of the verifying Monte Carlo (95 % interval about +-0.009 at P = 0.9).
VERIFY_SAMPLES = 4000
#: Confidence level of the reported interval.
CI_LEVEL = 0.95


def perturbations(design: Design, calibration: Calibration, model: str, samples: int, seed: int) -> dict[str, Any]:
    """Per-sample perturbations of the design's section model (flux_gain, flux_offset, bend_gain),
    the fabrication and set-up tolerances of robustness.py times the model's own uncertainty."""
    from ppsa_designer.solver.robustness import perturbations as tolerance_perturbations

    rng = np.random.default_rng(seed)
    pert = tolerance_perturbations(design, calibration, model, samples, rng)
    model_gain = np.clip(1 + MODEL_FLUX_REL * rng.standard_normal(samples), 0.05, None)
    pert["flux_gain"] = pert["flux_gain"] * model_gain
    pert["samples"]["model_flux_gain"] = model_gain
    return pert


def interval(reached: int, samples: int, level: float = CI_LEVEL) -> tuple[float, float]:
    """Exact (Clopper-Pearson) interval for a binomial proportion: k of n reached, the bounds are
    the beta quantiles B(a/2; k, n - k + 1) and B(1 - a/2; k + 1, n - k) with a = 1 - level (0 and
    1 at k = 0 and k = n), from scipy.special.betaincinv directly (scipy.stats.binomtest finds the
    same bounds by root finding, to ~1e-12, and costs 0.5 s to import)."""
    from scipy.special import betaincinv

    k, n = int(reached), int(samples)
    a = 1.0 - level
    lo = 0.0 if k == 0 else float(betaincinv(k, n - k + 1, a / 2))
    hi = 1.0 if k == n else float(betaincinv(k + 1, n - k, 1 - a / 2))
    return lo, hi


def _summary(hits: np.ndarray) -> dict[str, Any]:
    n = int(hits.size)
    k = int(np.count_nonzero(hits))
    lo, hi = interval(k, n)
    return {"estimate": k / n, "ci_low": lo, "ci_high": hi, "samples": n}


def hit_test_reached(
    design: Design,
    offsets: ArrayLike,
    pert: dict[str, Any],
    calibration: Calibration,
    model: str,
    lamp_scale: float = 1.0,
) -> np.ndarray:
    """Whether each perturbed sample reaches the paper's hit-test target from ``offsets`` [m]."""
    from ppsa_designer.sim.hittest import hit_test
    from ppsa_designer.sim.predict import section_model

    sm = section_model(design, calibration, model)
    n = pert["flux_gain"].size
    off = np.broadcast_to(np.asarray(offsets, dtype=float), (n,))
    kw = {k: pert[k] for k in ("flux_gain", "flux_offset", "bend_gain")}
    return hit_test(sm, off, lamp_scale=lamp_scale, calibration=calibration, **kw).reached


def offset_quantile(
    design: Design,
    probability: float,
    pert: dict[str, Any],
    calibration: Calibration,
    model: str,
    lamp_scale: float = 1.0,
    upper: float | None = None,
) -> float:
    """The largest hit-test offset [m] reached by at least ``probability`` of the samples (to 1 mm).

    Each sample's success region is the run of reached offsets from 0, so the fraction reaching
    falls with the offset; bisection with the same samples (common random numbers)."""
    from ppsa_designer.sim.predict import success_radius

    if upper is None:
        upper = 1.5 * success_radius(design, calibration, lamp_scale, model) + 0.05
    lo, hi = 0.0, upper
    while hi - lo > 1e-3:
        mid = 0.5 * (lo + hi)
        if hit_test_reached(design, mid, pert, calibration, model, lamp_scale).mean() >= probability:
            lo = mid
        else:
            hi = mid
    return lo


def scene_reached(
    design: Design, scene: Scene, robot: int, pert: dict[str, Any], calibration: Calibration, model: str
) -> np.ndarray:
    """Whether each perturbed sample of robot ``robot`` of the scene, built to ``design``, reaches its target."""
    from ppsa_designer.sim.predict import scene_robot_reached

    return scene_robot_reached(
        design,
        scene,
        robot,
        calibration,
        model,
        flux_gain=pert["flux_gain"],
        flux_offset=pert["flux_offset"],
        bend_gain=pert["bend_gain"],
    )


def reach_probability(
    design: Design,
    goal: Goal,
    calibration: Calibration | None = None,
    model: str = "physics",
    *,
    samples: int = VERIFY_SAMPLES,
    seed: int = VERIFY_SEED,
    progress: ProgressHook | None = None,
) -> dict[str, Any]:
    """The probability that a robot built to ``design`` meets ``goal`` (module docstring):
    ``{"estimate", "ci_low", "ci_high", "samples"}`` plus ``seed`` and what was tested.

    ``goal`` is a solver goal (optimise.Goal): a success radius (hit test from that offset), a
    saturation curvature, or a scene robot. ``progress``: a hook (io/progress.py) told as the
    samples are drawn, as they grow, and at the end."""
    stages = Stages.of(progress)
    what_mc = f"verifying: Monte Carlo of {samples} robots"
    stages(f"{what_mc} (drawing their tolerances)", 0.0)
    cal = calibration or IDENTITY
    d = (
        design
        if goal.ambient_temperature is None
        else design.with_changes(ambient_temperature_k=goal.ambient_temperature)
    )
    pert = perturbations(d, cal, model, samples, seed)
    # (halfway: drawing the samples tabulates the section model of 20 perturbed designs, 0.12 s of
    # 0.19 s in a nominal design for 0.67 m; growing them took the rest)
    stages(f"{what_mc} (growing them)", 0.5)
    if goal.kind == "success_radius":
        hits = hit_test_reached(d, goal.value, pert, cal, model, goal.lamp_scale)
        what = f"hit test from {goal.value:g} m"
    elif goal.kind == "curvature":
        from ppsa_designer.sim.predict import saturation_curvature

        hits = pert["bend_gain"] * saturation_curvature(d, cal, model) >= goal.value
        what = f"saturation curvature at least {goal.value:g} 1/m"
    else:
        hits = scene_reached(d, goal.scene, goal.robot, pert, cal, model)
        what = f"scene robot {goal.robot} reaches the scene's target"
    out = _summary(np.asarray(hits, bool))
    out.update({"seed": seed, "tested": what, "tolerances_1sigma": {**_tolerances(), "model_flux_rel": MODEL_FLUX_REL}})
    stages(f"{what_mc}: {out['estimate']:.1%} reach", 1.0)
    return out


def _tolerances() -> dict[str, Any]:
    from ppsa_designer.solver.robustness import TOLERANCES

    return dict(TOLERANCES)


def design_margin_probability(probability: float, samples: int = DESIGN_SAMPLES) -> float:
    """The probability the design Monte Carlo aims at so that the fresh one meets ``probability``:
    ``probability`` plus two standard errors of the design Monte Carlo, at most 0.999."""
    return min(probability + 2.0 * math.sqrt(probability * (1 - probability) / samples), 0.999)


__all__ = [
    "CI_LEVEL",
    "DESIGN_SAMPLES",
    "DESIGN_SEED",
    "MODEL_FLUX_REL",
    "VERIFY_SAMPLES",
    "VERIFY_SEED",
    "design_margin_probability",
    "hit_test_reached",
    "interval",
    "offset_quantile",
    "perturbations",
    "reach_probability",
    "scene_reached",
]
