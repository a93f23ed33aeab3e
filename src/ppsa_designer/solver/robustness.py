"""Vectorised Monte Carlo over fabrication and set-up tolerances: how likely is a built robot to reach?

Each sample is one robot as built and tested: its Novec fill, its seal positions, the lamp's
output and the room temperature drawn from :data:`TOLERANCES` (normal, 1-sigma; fixed seed, so the
same request gives the same answer). All samples grow in one batch of the paper's hit test, each
with its own perturbation of the design's section model:

* lamp output: each side's flux is multiplied by the sample's lamp factor (exact);
* room temperature: the contraction curve shifts along the flux axis; the shift is the change in
  the flux at half the plateau contraction, tabulated by the physics chain over the sampled range
  (exact at half-max, a first-order approximation elsewhere on the curve);
* Novec fill and seal positions (the pitch of each pouch): the bend is scaled by the change in
  saturation curvature and the flux axis shifted by the change in half-max flux, both from the
  physics chain (first order). Pitch errors of single pouches average over the pouches of one
  side, so the robot-level pitch error is sigma * sqrt(2 / pouches per side).

The result: the probability of reaching the target from the design offset (the target success
radius), the probability at nearby offsets, and the offset reached with 90 % probability.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from ppsa_designer.io.lru import LruCache
from ppsa_designer.io.progress import ProgressHook, Stages
from ppsa_designer.model.calibration import IDENTITY, Calibration
from ppsa_designer.model.design import Design
from ppsa_designer.model.section import CurveSummary, curve_summaries

if TYPE_CHECKING:
    from ppsa_designer.solver.optimise import Goal

#: 1-sigma tolerances (all CHOICE, each with its reason):
TOLERANCES = {
    # relative; a 1 mL syringe is graduated in 0.05 mL, but Novec 7000 (bp 34 C) evaporates from the
    # needle and the open chamber before the seal closes: 10 %
    "novec_fill_rel": 0.10,
    # each cross seal placed by hand against the 1:1 template: 1 mm
    "seal_position_m": 0.001,
    # relative lamp output at the robot: mains voltage (IR heater power ~ V^2) and aim, 10 %
    "lamp_scale_rel": 0.10,
    # room temperature from day to day in a laboratory: 2 K
    "ambient_k": 2.0,
}
SEED = 20230118  # fixed seed (the paper's arXiv date) so reruns are identical
DEFAULT_SAMPLES = 2000
#: Offsets, as fractions of the design offset, at which the probability is also reported.
OFFSET_FRACTIONS = (0.8, 0.9, 1.0, 1.1)


#: Room temperatures and Novec fills at which the curve's sensitivities are tabulated: +-4 sigma in 9 steps.
SENSITIVITY_SIGMAS = np.linspace(-4, 4, 9)
#: Pitch change of the central difference for the seal-position sensitivity [m] (2 mm: twice the 1 mm
#: tolerance, far above the physics chain's 1e-10 noise and within its linear range).
PITCH_STEP = 0.002


def variants(design: Design) -> list[Design]:
    """The designs whose curves give the sensitivities: 9 room temperatures, 9 fills, pitch +- 2 mm."""
    # (dataclasses.replace for the pitch: a misplaced seal moves the pitch, not the disc, so a disc
    # that fills its chamber must not make the shorter pitch an invalid design)
    from dataclasses import replace

    ta_grid, v_grid = _grids(design)
    return (
        [design.with_changes(ambient_temperature_k=float(t)) for t in ta_grid]
        + [design.with_changes(novec_volume_per_pouch_m3=float(v)) for v in v_grid]
        + [replace(design, pouch_length_m=design.pouch_length_m + d) for d in (PITCH_STEP, -PITCH_STEP)]
    )


def _grids(design: Design) -> tuple[np.ndarray, np.ndarray]:
    """The variants' room temperatures [K] and Novec fills [m^3] (the fills bounded to 5 % of the design's)."""
    tol = TOLERANCES
    ta_grid = design.ambient_temperature_k + tol["ambient_k"] * SENSITIVITY_SIGMAS
    v_grid = design.novec_volume_per_pouch_m3 * np.clip(1 + tol["novec_fill_rel"] * SENSITIVITY_SIGMAS, 0.05, None)
    return ta_grid, v_grid


#: Variant curves of the designs seen last, by (design, calibration JSON, model); 128 entries: more
#: than the designs one optimiser run sends through the Monte Carlo, and one chunk of explore.
SENSITIVITY_CACHE_SIZE = 128
_SENSITIVITY_CACHE: LruCache[tuple[Design, str, str], tuple[CurveSummary, ...]] = LruCache(SENSITIVITY_CACHE_SIZE)


def sensitivities(designs: Sequence[Design], calibration: Calibration, model: str) -> list[tuple[CurveSummary, ...]]:
    """Each design's 20 variant curves (:func:`variants`: 9 rooms, 9 fills, 2 pitches), computed in
    one physics run for every design not seen lately (model.section.curve_summaries)."""
    found = _sensitivities(designs, calibration, model, skip_invalid=False)
    return [found[d] for d in designs]


def warm_sensitivities(designs: Sequence[Design], calibration: Calibration, model: str) -> None:
    """:func:`sensitivities` of the designs whose variants are valid designs, kept for the calls
    that follow (explore's chunk); a design with an invalid variant is left for its own call to
    raise."""
    _sensitivities(designs, calibration, model, skip_invalid=True)


def _sensitivities(
    designs: Sequence[Design], calibration: Calibration, model: str, *, skip_invalid: bool
) -> dict[Design, tuple[CurveSummary, ...]]:
    from ppsa_designer.errors import InputError

    cal = calibration.to_json()
    found: dict[Design, tuple[CurveSummary, ...]] = {}
    todo: list[tuple[Design, list[Design]]] = []
    for d in dict.fromkeys(designs):
        hit = _SENSITIVITY_CACHE.get((d, cal, model))
        if hit is not None:
            found[d] = hit
            continue
        try:
            todo.append((d, variants(d)))
        except InputError:
            if not skip_invalid:
                raise
    if todo:
        flat = curve_summaries([v for _, vs in todo for v in vs], calibration, model)
        k = 0
        for d, vs in todo:
            found[d] = tuple(flat[k : k + len(vs)])
            k += len(vs)
        for d, _ in todo:
            _SENSITIVITY_CACHE.put((d, cal, model), found[d])
    return found


def perturbations(
    design: Design, calibration: Calibration, model: str, samples: int, rng: np.random.Generator
) -> dict[str, Any]:
    from ppsa_designer.sim.predict import section_model

    tol = TOLERANCES
    base = section_model(design, calibration, model)
    q50, ksat = base.half_max_flux, base.saturation_curvature
    var = sensitivities([design], calibration, model)[0]
    ta0, v0 = design.ambient_temperature_k, design.novec_volume_per_pouch_m3
    ta_grid, v_grid = _grids(design)  # the variants' rooms and fills
    q50_ta = np.array([c.half_max_flux for c in var[:9]])
    k_v = np.array([c.saturation_curvature for c in var[9:18]])
    q50_v = np.array([c.half_max_flux for c in var[9:18]])
    plus, minus = var[18], var[19]
    dl = PITCH_STEP
    dk_dl = (plus.saturation_curvature - minus.saturation_curvature) / (2 * dl)
    dq_dl = (plus.half_max_flux - minus.half_max_flux) / (2 * dl)

    lamp = np.clip(1 + tol["lamp_scale_rel"] * rng.standard_normal(samples), 0.05, None)
    ta = ta0 + tol["ambient_k"] * rng.standard_normal(samples)
    vol = v0 * np.clip(1 + tol["novec_fill_rel"] * rng.standard_normal(samples), 0.05, None)
    pitch = (
        tol["seal_position_m"]
        * math.sqrt(2.0 / design.pouches_per_ppsa / design.ppsas_per_side)
        * rng.standard_normal(samples)
    )
    offset = (q50 - np.interp(ta, ta_grid, q50_ta)) + (q50 - np.interp(vol, v_grid, q50_v)) - dq_dl * pitch
    bend = (np.interp(vol, v_grid, k_v) / ksat) * (1 + dk_dl * pitch / ksat) if ksat > 0 else np.ones(samples)
    return {
        "flux_gain": lamp,
        "flux_offset": offset,
        "bend_gain": np.clip(bend, 0.0, None),
        "samples": {"lamp_scale": lamp, "ambient_k": ta, "novec_m3": vol, "pitch_error_m": pitch},
    }


def robustness(
    design: Design,
    target: Goal | None,
    calibration: Calibration | None = None,
    model: str = "physics",
    *,
    samples: int = DEFAULT_SAMPLES,
    offset_m: float | None = None,
    progress: ProgressHook | Stages | None = None,
) -> dict[str, Any]:
    """Probability of reaching the target under :data:`TOLERANCES` (module docstring).

    ``target`` is a solve.Target (its lamp scale applies; for a curvature target the design's
    success radius is the design offset) or None; ``offset_m`` overrides the design offset [m].

    ``progress``: a hook (io/progress.py) told as each of its offsets is grown; the caller shows
    it (the command line's bar is cli/_common.terminal_progress).
    """
    from ppsa_designer.errors import InputError
    from ppsa_designer.io import limits
    from ppsa_designer.sim import predict
    from ppsa_designer.sim.hittest import hit_test
    from ppsa_designer.solver.reach import MODEL_FLUX_REL

    if (
        isinstance(samples, bool)
        or not isinstance(samples, int)
        or not (limits.MIN_SAMPLES <= samples <= limits.MAX_SAMPLES)
    ):
        raise InputError(
            "samples",
            samples,
            f"must be a whole number from {limits.MIN_SAMPLES} to {limits.MAX_SAMPLES} ({limits.cite('MAX_SAMPLES')})",
        )
    hook = Stages.of(progress or None)  # (False, from older callers, means none)
    hook(f"tolerance Monte Carlo of {samples} robots: drawing their tolerances", 0.0)
    cal = calibration or IDENTITY
    lamp_scale = getattr(target, "lamp_scale", 1.0) if target is not None else 1.0
    if offset_m is None:
        if target is not None and target.kind == "success_radius":
            offset_m = target.value
        else:
            offset_m = predict.success_radius(design, cal, lamp_scale, model)
    from ppsa_designer.solver.reach import perturbations as reach_perturbations

    # the fabrication and set-up tolerances and the model's own uncertainty (reach.py)
    pert = reach_perturbations(design, cal, model, samples, SEED)
    sm = predict.section_model(design, cal, model)
    kw = {k: pert[k] for k in ("flux_gain", "flux_offset", "bend_gain")}

    steps = len(OFFSET_FRACTIONS) + 8
    done = 0

    def prob(off: float) -> float:
        nonlocal done
        hook(f"tolerance Monte Carlo of {samples} robots: offset {done + 1} of {steps}", done / steps)
        r = hit_test(sm, np.full(samples, off), lamp_scale=lamp_scale, calibration=cal, **kw).reached
        done += 1
        return float(r.mean())

    curve = [{"offset_m": f * offset_m, "probability": prob(f * offset_m)} for f in OFFSET_FRACTIONS]
    # offset reached with 90 % probability: bisection with the same samples (common random numbers)
    lo, hi = 0.0, offset_m * 1.2
    for _ in range(8):
        mid = 0.5 * (lo + hi)
        if prob(mid) >= 0.9:
            lo = mid
        else:
            hi = mid
    at_design = next(c["probability"] for c in curve if c["offset_m"] == offset_m)
    hook(f"tolerance Monte Carlo of {samples} robots: {at_design:.1%} reach from {offset_m:.3f} m", 1.0)
    s = pert["samples"]
    return {
        "samples": samples,
        "seed": SEED,
        "tolerances_1sigma": {**TOLERANCES, "model_flux_rel": MODEL_FLUX_REL},
        "design_offset_m": offset_m,
        "probability_at_design_offset": at_design,
        "probability_vs_offset": curve,
        "offset_90_percent_m": lo,
        "offset_90_percent_resolution_m": hi - lo,
        "sampled_ranges": {k: [float(np.min(v)), float(np.max(v))] for k, v in s.items()},
    }


__all__ = [
    "DEFAULT_SAMPLES",
    "OFFSET_FRACTIONS",
    "PITCH_STEP",
    "SEED",
    "SENSITIVITY_CACHE_SIZE",
    "SENSITIVITY_SIGMAS",
    "TOLERANCES",
    "robustness",
    "sensitivities",
    "variants",
    "warm_sensitivities",
]
