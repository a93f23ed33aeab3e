"""Predictions for one design: the facade every command, the solver and the reports call.

Each function takes a Design, SI arrays or floats, an optional Calibration (None = identity) and a
contraction model ("physics" default, or "paper"; see model.py). Section models are cached per
(design, calibration, model, ambient), so repeated predictions for a design do not tabulate again.
A few take many designs at once (:func:`success_radii`, :func:`hit_test_reached_many`,
:func:`path_peak_flux_many`): their robots grow in shared engine runs (model.SectionStack), with the
same results as one design at a time.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from functools import lru_cache
from typing import TYPE_CHECKING, Any, TypeAlias, TypedDict, overload

import numpy as np

from ppsa_designer.constants import PAPER_FLUX_FIT, ZERO_CELSIUS
from ppsa_designer.errors import InputError
from ppsa_designer.io.lru import LruCache
from ppsa_designer.model.calibration import IDENTITY, Calibration
from ppsa_designer.model.design import Design
from ppsa_designer.model.section import MODELS, SectionModel, build_section_model
from ppsa_designer.physics.light import PAPER_IR, LampProfile, flux_on_axis
from ppsa_designer.types import ArrayLike, BoolArray, FloatArray, FloatLike

if TYPE_CHECKING:
    from ppsa_designer.model.scene import Scene
    from ppsa_designer.sim.engine import BatchResult, LampArrays
    from ppsa_designer.sim.preview import PreviewPose

DEFAULT_MODEL = "physics"


class HitTestResult(TypedDict):
    """What :func:`hit_test` returns: per offset, reached (bool), the star marker and the tip [m]."""

    reached: BoolArray  # (B,)
    end_m: FloatArray  # (B, 2) end of the pouch-carrying part (paper's star marker)
    tip_m: FloatArray  # (B, 2)
    result: BatchResult


@lru_cache(maxsize=256)
def _cached_model(design: Design, calibration_json: str, model: str, ambient: float | None) -> SectionModel:
    return build_section_model(design, _calibration_of(calibration_json), model, ambient_temperature=ambient)


#: (16: a process works with a handful of calibrations, each a key of the caches below)
@lru_cache(maxsize=16)
def _calibration_of(calibration_json: str) -> Calibration:
    """A calibration from its JSON text (the caches' key)."""
    import json

    from ppsa_designer.model.calibration import calibration_from_dict

    return calibration_from_dict(json.loads(calibration_json))


def _ambient_key(design: Design, ambient_temperature: float | None) -> float | None:
    """The cache key of a room temperature: None for the design's own, so that asking with the
    design's temperature spelled out finds the same entry as asking without it."""
    if ambient_temperature is None:
        return None
    a = float(ambient_temperature)
    return None if a == design.ambient_temperature_k else a


def section_model(
    design: Design,
    calibration: Calibration | None = None,
    model: str = DEFAULT_MODEL,
    ambient_temperature: float | None = None,
) -> SectionModel:
    """The (cached) tabulated section model of a design."""
    cal = calibration or IDENTITY
    return _cached_model(design, cal.to_json(), model, _ambient_key(design, ambient_temperature))


def lamp_profile(calibration: Calibration | None = None, profile: LampProfile = PAPER_IR) -> LampProfile:
    """The lamp law after a calibration's flux_fit (the angular exponent is kept)."""
    cal = calibration or IDENTITY
    if cal.flux_fit is None:
        return profile
    return LampProfile(
        c1=cal.flux_fit["c1"], c2=cal.flux_fit["c2"], angular_exponent=profile.angular_exponent, name="calibrated"
    )


@overload
def flux_at_distance(distance_m: float, calibration: Calibration | None = None, lamp_scale: float = 1.0) -> float: ...
@overload
def flux_at_distance(
    distance_m: ArrayLike, calibration: Calibration | None = None, lamp_scale: float = 1.0
) -> FloatLike: ...
def flux_at_distance(
    distance_m: ArrayLike, calibration: Calibration | None = None, lamp_scale: float = 1.0
) -> FloatLike:
    """Flux on the lamp's axis [W/m^2] at distance [m] (paper's law, or the calibration's)."""
    cal = calibration or IDENTITY
    fit = cal.flux_fit or PAPER_FLUX_FIT
    q: FloatLike = flux_on_axis(distance_m, fit["c1"], fit["c2"]) * (cal.flux_scale * lamp_scale)
    return q


@overload
def contraction_at_flux(
    design: Design,
    flux_w_m2: float,
    calibration: Calibration | None = None,
    model: str = DEFAULT_MODEL,
    ambient_temperature: float | None = None,
) -> float: ...
@overload
def contraction_at_flux(
    design: Design,
    flux_w_m2: ArrayLike,
    calibration: Calibration | None = None,
    model: str = DEFAULT_MODEL,
    ambient_temperature: float | None = None,
) -> FloatLike: ...
def contraction_at_flux(
    design: Design,
    flux_w_m2: ArrayLike,
    calibration: Calibration | None = None,
    model: str = DEFAULT_MODEL,
    ambient_temperature: float | None = None,
) -> FloatLike:
    """Contraction [-] of the design's PPSA at its load P A / 2 for flux [W/m^2]."""
    q = np.asarray(flux_w_m2, dtype=float)
    if np.any(~np.isfinite(q)) or np.any(q < 0):
        raise InputError("flux_w_m2", flux_w_m2, "must be zero or positive and finite")
    out = section_model(design, calibration, model, ambient_temperature).contraction(q)
    return float(out) if np.ndim(out) == 0 else out


@overload
def contraction_at_distance(
    design: Design,
    distance_m: float,
    calibration: Calibration | None = None,
    model: str = DEFAULT_MODEL,
    lamp_scale: float = 1.0,
    ambient_temperature: float | None = None,
) -> float: ...
@overload
def contraction_at_distance(
    design: Design,
    distance_m: ArrayLike,
    calibration: Calibration | None = None,
    model: str = DEFAULT_MODEL,
    lamp_scale: float = 1.0,
    ambient_temperature: float | None = None,
) -> FloatLike: ...
def contraction_at_distance(
    design: Design,
    distance_m: ArrayLike,
    calibration: Calibration | None = None,
    model: str = DEFAULT_MODEL,
    lamp_scale: float = 1.0,
    ambient_temperature: float | None = None,
) -> FloatLike:
    """Contraction [-] at a distance [m] on the lamp's axis."""
    return contraction_at_flux(
        design, flux_at_distance(distance_m, calibration, lamp_scale), calibration, model, ambient_temperature
    )


@overload
def curvature(
    design: Design,
    distance_m: float,
    calibration: Calibration | None = None,
    model: str = DEFAULT_MODEL,
    lamp_scale: float = 1.0,
    ambient_temperature: float | None = None,
) -> float: ...
@overload
def curvature(
    design: Design,
    distance_m: ArrayLike,
    calibration: Calibration | None = None,
    model: str = DEFAULT_MODEL,
    lamp_scale: float = 1.0,
    ambient_temperature: float | None = None,
) -> FloatLike: ...
def curvature(
    design: Design,
    distance_m: ArrayLike,
    calibration: Calibration | None = None,
    model: str = DEFAULT_MODEL,
    lamp_scale: float = 1.0,
    ambient_temperature: float | None = None,
) -> FloatLike:
    """The paper's curvature test [1/m]: a section at ``distance_m`` [m] on the lamp's axis, its lit
    side facing the lamp and its shaded side flat (the paper: "opposite PPSAs were assumed to not
    contract")."""
    sm, g = _lit_section(design, distance_m, calibration, model, lamp_scale, ambient_temperature)
    out = sm.curvature(g, np.zeros_like(g))
    return float(out) if np.ndim(out) == 0 else out


def curvature_paper_circle(
    design: Design,
    distance_m: ArrayLike,
    calibration: Calibration | None = None,
    model: str = DEFAULT_MODEL,
    lamp_scale: float = 1.0,
    ambient_temperature: float | None = None,
) -> FloatLike:
    """The paper's curvature test measured the paper's way [1/m]: the circle through the lit-side
    PPSA centres (model.section.SectionModel.curvature_paper_circle), shaded side flat."""
    sm, g = _lit_section(design, distance_m, calibration, model, lamp_scale, ambient_temperature)
    out = sm.curvature_paper_circle(g, np.zeros_like(g))
    return float(out) if np.ndim(out) == 0 else out


def _lit_section(
    design: Design,
    distance_m: ArrayLike,
    calibration: Calibration | None,
    model: str,
    lamp_scale: float,
    ambient_temperature: float | None,
) -> tuple[SectionModel, FloatArray]:
    """The section model and the lit side's contraction [-] at ``distance_m`` on the lamp's axis."""
    sm = section_model(design, calibration, model, ambient_temperature)
    return sm, np.asarray(sm.contraction(flux_at_distance(distance_m, calibration, lamp_scale)), dtype=float)


def curvature_report(
    design: Design,
    distance_m: float,
    calibration: Calibration | None = None,
    model: str = DEFAULT_MODEL,
    lamp_scale: float = 1.0,
    ambient_temperature: float | None = None,
) -> dict[str, float]:
    """The paper's curvature test at one distance as the ``curvature --json`` object (the CLI's and the
    web app's): the centreline curvature and the circle through the lit-side PPSA centres [1/m]."""
    k = curvature(design, distance_m, calibration, model, lamp_scale, ambient_temperature=ambient_temperature)
    kp = curvature_paper_circle(design, distance_m, calibration, model, lamp_scale, ambient_temperature)
    return {"distance_m": distance_m, "curvature_per_m": float(k), "curvature_paper_circle_per_m": float(kp)}


def saturation_curvature(
    design: Design,
    calibration: Calibration | None = None,
    model: str = DEFAULT_MODEL,
    ambient_temperature: float | None = None,
) -> float:
    """Curvature [1/m] with the lit side fully contracted and the shaded side flat."""
    return section_model(design, calibration, model, ambient_temperature).saturation_curvature


def saturation_curvature_paper_circle(
    design: Design,
    calibration: Calibration | None = None,
    model: str = DEFAULT_MODEL,
    ambient_temperature: float | None = None,
) -> float:
    """Saturation curvature [1/m] measured the paper's way (circle through the lit-side PPSA centres)."""
    return section_model(design, calibration, model, ambient_temperature).saturation_curvature_paper_circle


def absorber_absorptance(calibration: Calibration | None = None) -> float:
    """The effective disc absorptance [-] the heat balance uses: the fitted value or the calibration's."""
    from ppsa_designer.physics.pouch import resolve_correction

    cal = calibration or IDENTITY
    return float(resolve_correction(dict(cal.pouch_correction) or None)["absorber_absorptance"])


def hit_test(
    design: Design,
    offsets_m: ArrayLike,
    calibration: Calibration | None = None,
    lamp_scale: float = 1.0,
    model: str = DEFAULT_MODEL,
    ambient_temperature: float | None = None,
    record: bool = False,
) -> HitTestResult:
    """The paper's hit test at each offset [m]: {"reached", "end_m" (star marker), "tip_m", "result"}."""
    from ppsa_designer.sim.hittest import hit_test as _hit

    off = np.atleast_1d(np.asarray(offsets_m, dtype=float))
    if np.any(~np.isfinite(off)) or np.any(off < 0):
        raise InputError("offset_m", offsets_m, "must be zero or positive and finite")
    cal = calibration or IDENTITY
    res = _hit(
        section_model(design, cal, model, ambient_temperature),
        off,
        lamp_scale=lamp_scale,
        calibration=cal,
        record=record,
        early_exit=False,
    )
    return {"reached": res.reached, "end_m": res.actuated_end, "tip_m": res.tip, "result": res}


def success_radius(
    design: Design,
    calibration: Calibration | None = None,
    lamp_scale: float = 1.0,
    model: str = DEFAULT_MODEL,
    ambient_temperature: float | None = None,
) -> float:
    """Largest hit-test offset [m] that still reaches the target, to 1 mm (cached like the section model:
    the solver's objective, its constraints and the reports ask for the same design's radius)."""
    return success_radii([design], calibration, lamp_scale, model, ambient_temperature)[0]


def success_radii(
    designs: Sequence[Design],
    calibration: Calibration | None = None,
    lamp_scale: float = 1.0,
    model: str = DEFAULT_MODEL,
    ambient_temperature: float | None = None,
    *,
    errors: str = "raise",
) -> list[float]:
    """:func:`success_radius` of each design [m], the radii not yet cached found together
    (sim.hittest.success_radii: the designs' sweeps share engine runs) and then cached, so a later
    :func:`success_radius` of one of them is a lookup. The same floats as :func:`success_radius`.

    ``errors``: a design whose search fails (InfeasibleError): "raise" the first such error, or
    "nan" for a NaN in its place (not cached: :func:`success_radius` of it raises).
    """
    from ppsa_designer.sim.hittest import success_radii as _radii

    cal = calibration or IDENTITY
    cal_json = cal.to_json()
    scale = float(lamp_scale)
    keys = [(d, cal_json, scale, model, _ambient_key(d, ambient_temperature)) for d in designs]

    def search(missing: list[_RadiusKey]) -> list[float]:
        models = [_cached_model(key[0], cal_json, model, key[4]) for key in missing]
        return _radii(models, lamp_scale=scale, calibration=_calibration_of(cal_json), errors=errors)

    return _cached_success_radius.get_many(keys, search, keep=lambda r: not math.isnan(r))


def hit_test_reached_many(
    designs: Sequence[Design],
    offsets: float | Sequence[ArrayLike],
    perts: Sequence[Mapping[str, Any]],
    calibration: Calibration,
    model: str,
    lamp_scale: float = 1.0,
) -> list[BoolArray]:
    """Whether each perturbed sample of each design reaches the paper's hit-test target, every
    design's samples grown in one engine run (model.SectionStack): per design the same array as its
    own hit test with its perturbations (solver.reach.hit_test_reached).

    Parameters
    ----------
    designs : sequence of Design
    offsets : float, or one entry per design (a float or an array of its samples' offsets) [m]
    perts : sequence of dict
        Per design, its samples' perturbations: ``flux_gain`` (n,) and ``flux_offset``,
        ``bend_gain`` (engine.simulate_batch), as solver.reach.perturbations draws them.
    calibration : Calibration
    model : {"physics", "paper"}
    lamp_scale : float
    """
    from ppsa_designer.model.section import SectionStack
    from ppsa_designer.sim.hittest import hit_test as _hit

    if len(perts) != len(designs):
        raise InputError("perts", len(perts), f"must be one set of perturbations per design ({len(designs)})")
    if not designs:
        return []
    per = [offsets] * len(designs) if isinstance(offsets, (int, float)) else list(offsets)
    if len(per) != len(designs):
        raise InputError("offsets", offsets, f"must be one offset (or array of offsets) per design ({len(designs)})")
    sizes = [int(np.asarray(p["flux_gain"]).size) for p in perts]

    def joined(values: Sequence[Any], default: float) -> FloatArray:
        """Per design (None: the engine's no-perturbation value), each broadcast to its samples."""
        return np.concatenate(
            [np.broadcast_to(np.asarray(default if v is None else v, dtype=float), (n,)) for v, n in zip(values, sizes)]
        )

    stack = SectionStack.from_models([section_model(d, calibration, model) for d in designs])
    reached = _hit(
        stack,
        joined(per, 0.0),
        design_index=np.repeat(np.arange(len(designs)), sizes),
        lamp_scale=lamp_scale,
        calibration=calibration,
        flux_gain=joined([p.get("flux_gain") for p in perts], 1.0),
        flux_offset=joined([p.get("flux_offset") for p in perts], 0.0),
        bend_gain=joined([p.get("bend_gain") for p in perts], 1.0),
    ).reached
    bounds = np.cumsum([0, *sizes])
    return [reached[bounds[j] : bounds[j + 1]] for j in range(len(designs))]


#: A success radius's cache key: (design, calibration JSON, lamp scale, model, ambient key)
_RadiusKey: TypeAlias = tuple[Design, str, float, str, float | None]


#: (256 entries, as the section-model cache: more than the ~150 designs one optimiser run evaluates)
_cached_success_radius: LruCache[_RadiusKey, float] = LruCache(maxsize=256)


def path_peak_flux(
    design: Design,
    calibration: Calibration | None = None,
    lamp_scale: float = 1.0,
    model: str = DEFAULT_MODEL,
    ambient_temperature: float | None = None,
    *,
    offset_m: float | None = None,
    scene: Scene | None = None,
) -> dict[str, Any]:
    """The highest flux a lit PPSA line meets on the robot's predicted path.

    Without ``scene``: the paper's hit test at ``offset_m`` [m] (default 0.9 x the design's success
    radius, a case that reaches the target). With ``scene``: every robot of the scene. The flux of
    each settled section is the simulator's own (sim.side_fluxes: the lamp law and the shading
    rule, per PPSA line), so this is what the pouches on the path were predicted to see.

    Returns
    -------
    dict
        ``flux_w_m2`` (paper scale, calibration and lamp scale included), ``point_m`` [x, y],
        ``arc_length_m`` along the path, ``robot`` (index; 0 for the hit test), ``where`` (text).
    """
    from ppsa_designer.sim.engine import LampArrays

    cal = calibration or IDENTITY
    if scene is None:
        return path_peak_flux_many(
            [design], cal, lamp_scale, model, ambient_temperature, offsets=None if offset_m is None else [offset_m]
        )[0]
    runs = simulate_scene(scene, cal, model)
    paths = [np.asarray(r["path_m"], dtype=float) for r in runs]
    lamps = [
        LampArrays.from_lamps(
            scene.lamps,
            flux_scale=cal.flux_scale,
            flux_fit=cal.flux_fit,
            design=r.design,
            correction=dict(cal.pouch_correction) or None,
        )
        for r in scene.robots
    ]
    return _peak_on_paths(paths, lamps, scene.shading, "the scene")


def path_peak_flux_many(
    designs: Sequence[Design],
    calibration: Calibration | None = None,
    lamp_scale: float = 1.0,
    model: str = DEFAULT_MODEL,
    ambient_temperature: float | None = None,
    *,
    offsets: Sequence[float] | None = None,
) -> list[dict[str, Any]]:
    """:func:`path_peak_flux` of each design in the paper's hit test (no scene), the designs' recorded
    hit tests grown in one engine run (model.SectionStack): the same dicts as one design at a time.

    ``offsets`` [m]: one per design; default 0.9 x each design's success radius (:func:`success_radii`).
    """
    from ppsa_designer.model.section import SectionStack
    from ppsa_designer.sim.engine import LampArrays
    from ppsa_designer.sim.hittest import hit_test as _hit
    from ppsa_designer.sim.hittest import paper_lamp

    cal = calibration or IDENTITY
    if not designs:
        return []
    if offsets is None:
        offsets = [0.9 * r for r in success_radii(designs, cal, lamp_scale, model, ambient_temperature)]
    off = np.asarray(offsets, dtype=float)
    if off.shape != (len(designs),):
        raise InputError("offsets", offsets, f"must be one offset per design ({len(designs)})")
    if np.any(~np.isfinite(off)) or np.any(off < 0):
        raise InputError("offset_m", offsets, "must be zero or positive and finite")
    cal_json = cal.to_json()
    keys = [
        (d, cal_json, float(lamp_scale), model, _ambient_key(d, ambient_temperature), float(o))
        for d, o in zip(designs, off)
    ]

    def grow(missing: list[_PeakKey]) -> list[dict[str, Any]]:
        stack = SectionStack.from_models([section_model(k[0], cal, model, ambient_temperature) for k in missing])
        res = _hit(
            stack,
            np.array([k[5] for k in missing]),
            design_index=np.arange(len(missing)),
            lamp_scale=lamp_scale,
            calibration=cal,
            record=True,
            early_exit=False,
        )
        assert res.path is not None and res.n_points is not None  # recorded
        lamps = [LampArrays.from_lamps([paper_lamp(lamp_scale)], flux_scale=cal.flux_scale, flux_fit=cal.flux_fit)]
        return [
            _peak_on_paths(
                [np.asarray(res.path[j, : int(res.n_points[j])], dtype=float)],
                lamps,
                "paper",
                f"the paper's hit test at offset {k[5]:.3f} m (lamp scale {lamp_scale:g})",
            )
            for j, k in enumerate(missing)
        ]

    return [dict(v) for v in _cached_peak.get_many(keys, grow)]  # (copies: callers may edit them)


#: A hit-test path peak's cache key: the radius key and the offset [m]
_PeakKey: TypeAlias = tuple[Design, str, float, str, float | None, float]
#: Path peaks of the designs seen last (the film checks of the constraints ask for each design's
#: once per evaluation; 256 entries as the radius cache)
_cached_peak: LruCache[_PeakKey, dict[str, Any]] = LruCache(maxsize=256)


def _peak_on_paths(
    paths: Sequence[FloatArray], lamps: Sequence[LampArrays], shading: str, label: str
) -> dict[str, Any]:
    """The highest flux a lit PPSA line meets on any of ``paths`` (each (N, 2) [m]), with ``lamps``
    (one per path, or one for all) and the shading rule: :func:`path_peak_flux`'s dict, ``where``
    beginning with ``label``."""
    from ppsa_designer.sim.engine import side_fluxes

    best: dict[str, Any] = {"flux_w_m2": 0.0, "point_m": [0.0, 0.0], "arc_length_m": 0.0, "robot": 0}
    for k, p in enumerate(paths):
        if len(p) < 2:
            continue
        seg = np.diff(p, axis=0)
        ln = np.hypot(seg[:, 0], seg[:, 1])
        ok = ln > 0
        h = seg[ok] / ln[ok, None]
        mid = 0.5 * (p[1:] + p[:-1])[ok]
        la = lamps[k] if len(lamps) > 1 else lamps[0]
        ql, qr, _, _ = side_fluxes(mid[:, 0], mid[:, 1], h[:, 0], h[:, 1], la, shading)
        q = np.maximum(ql, qr)
        i = int(np.argmax(q))
        if q[i] > best["flux_w_m2"]:
            s = np.concatenate(([0.0], np.cumsum(ln[ok])))
            best = {
                "flux_w_m2": float(q[i]),
                "point_m": mid[i].tolist(),
                "arc_length_m": float(0.5 * (s[i] + s[i + 1])),
                "robot": k,
            }
    where = (
        f"{label}, robot {best['robot']}, {best['arc_length_m']:.2f} m along its path at "
        f"({best['point_m'][0]:.3f}, {best['point_m'][1]:.3f}) m"
    )
    return {**best, "where": where}


def pouch_report(
    design: Design,
    calibration: Calibration | None = None,
    *,
    distance_m: float | None = None,
    load_n: float | None = None,
    scene: Scene | None = None,
    robot: int = 0,
    at_m: float | None = None,
    lamp_scale: float = 1.0,
    ambient_c: float | None = None,
    backing: str = "spine",
    model: str = DEFAULT_MODEL,
) -> dict[str, Any]:
    """The energy balance of one pouch (physics.energy.pouch_energy_balance) where the robot is.

    ``distance_m`` [m]: on the paper's lamp axis (lamp law, calibration's flux fit and scale, and
    ``lamp_scale``). Or ``scene`` with ``robot`` (index) and ``at_m`` (arc length along its
    predicted path [m]; default where its lit side meets the most flux): the simulator's own flux
    on that section's lit PPSA line. ``ambient_c`` [C] overrides the design's room. The result
    adds ``where``.
    """
    from ppsa_designer.physics.energy import pouch_energy_balance
    from ppsa_designer.sim.engine import LampArrays, side_fluxes

    cal = calibration or IDENTITY
    if ambient_c is not None and not (isinstance(ambient_c, (int, float)) and np.isfinite(ambient_c)):
        raise InputError("ambient_c", ambient_c, "must be a finite temperature [C]")
    Ta = None if ambient_c is None else float(ambient_c) + ZERO_CELSIUS
    if not (isinstance(lamp_scale, (int, float)) and np.isfinite(lamp_scale) and lamp_scale > 0):
        raise InputError("lamp_scale", lamp_scale, "must be a positive finite number")
    if scene is None:
        if distance_m is None or not np.isfinite(distance_m) or distance_m <= 0:
            raise InputError("distance_m", distance_m, "must be a positive finite distance [m]")
        q = float(flux_at_distance(distance_m, cal, lamp_scale))
        where = f"{distance_m:g} m from the paper's lamp on its axis (lamp scale {lamp_scale:g})"
    else:
        if not isinstance(robot, int) or not (0 <= robot < len(scene.robots)):
            raise InputError("robot", robot, f"must be a robot index from 0 to {len(scene.robots) - 1}")
        run = simulate_scene(scene, cal, model)[robot]
        p = np.asarray(run["path_m"], dtype=float)
        seg = np.diff(p, axis=0)
        ln = np.hypot(seg[:, 0], seg[:, 1])
        ok = ln > 0
        s_mid = (np.concatenate(([0.0], np.cumsum(ln)))[:-1] + 0.5 * ln)[ok]
        h = seg[ok] / ln[ok, None]
        mid = 0.5 * (p[1:] + p[:-1])[ok]
        lamps = LampArrays.from_lamps(
            scene.lamps,
            flux_scale=cal.flux_scale,
            flux_fit=cal.flux_fit,
            design=scene.robots[robot].design,
            correction=dict(cal.pouch_correction) or None,
        )
        ql, qr, _, _ = side_fluxes(mid[:, 0], mid[:, 1], h[:, 0], h[:, 1], lamps, scene.shading)
        qq = np.maximum(ql, qr)
        if at_m is None:
            i = int(np.argmax(qq))
        else:
            if not np.isfinite(at_m) or at_m < 0 or at_m > float(s_mid[-1]) + 1e-9:
                raise InputError(
                    "at_m",
                    at_m,
                    f"must be an arc length from 0 to {float(s_mid[-1]):.3f} m (the robot's predicted path)",
                )
            i = int(np.argmin(np.abs(s_mid - at_m)))
        q = float(qq[i])
        where = f"robot {robot} of the scene, {s_mid[i]:.3f} m along its path at ({mid[i, 0]:.3f}, {mid[i, 1]:.3f}) m"
        if any(getattr(lamp, "source", None) is not None for lamp in scene.lamps) and len(scene.lamps) > 1:
            where += " (flux on the lamp-equivalent scale: a greybody or sun source heats the pouch like it)"
    corr = dict(cal.pouch_correction) or None
    source = None
    if scene is not None:
        design = scene.robots[robot].design
        if len(scene.lamps) == 1:
            source = getattr(scene.lamps[0], "source", None)
    if source is not None:
        # one greybody or sun source: report its own irradiance and spectrum (the lamp-equivalent flux
        # q heats the pouch as the lamp would; turn it back into the source's irradiance)
        from ppsa_designer.physics import optics
        from ppsa_designer.physics.pouch import resolve_correction

        alpha = resolve_correction(corr)["absorber_absorptance"]
        temp = source.temperature_k if source.kind == "greybody" else None
        a_src = optics.face_optics(design, alpha, source.kind, temp).absorbed
        a_lamp = optics.face_optics(design, alpha, "lamp").absorbed
        g_src = float(optics.irradiance_from_flux(q)) * a_lamp / a_src
        out = pouch_energy_balance(
            design,
            irradiance=g_src,
            source=source.kind,
            source_temperature=temp,
            ambient_temperature=Ta,
            load=load_n,
            correction=corr,
            backing=backing,
        )
    else:
        out = pouch_energy_balance(
            design, flux=q, ambient_temperature=Ta, load=load_n, correction=corr, backing=backing
        )
    out["response_time_s"] = (
        None if out["response_time_s"] is None else out["response_time_s"] * cal.response_time_scale
    )
    return {"where": where, **out}


@overload
def response_time(
    design: Design,
    distance_m: float,
    calibration: Calibration | None = None,
    lamp_scale: float = 1.0,
    ambient_temperature: float | None = None,
) -> float: ...
@overload
def response_time(
    design: Design,
    distance_m: ArrayLike,
    calibration: Calibration | None = None,
    lamp_scale: float = 1.0,
    ambient_temperature: float | None = None,
) -> FloatLike: ...
def response_time(
    design: Design,
    distance_m: ArrayLike,
    calibration: Calibration | None = None,
    lamp_scale: float = 1.0,
    ambient_temperature: float | None = None,
) -> FloatLike:
    """Time [s] for a pouch at ``distance_m`` [m] on the lamp's axis to reach 90 % of its steady contraction."""
    from ppsa_designer.physics.transient import response_time as pouch_response_time

    cal = calibration or IDENTITY
    q = flux_at_distance(distance_m, cal, lamp_scale)
    if np.ndim(q) == 0:
        return response_time_at_flux(design, float(q), ambient_temperature) * cal.response_time_scale
    out: FloatArray = (
        np.asarray(pouch_response_time(q, design, ambient_temperature), dtype=float) * cal.response_time_scale
    )
    return out


#: A pouch response time's cache key: (design, flux [W/m^2], ambient key, pouch correction JSON)
_ResponseKey: TypeAlias = tuple[Design, float, float | None, str]
#: Response times of the designs seen last (512: two fluxes for each of the radius cache's 256)
_cached_response: LruCache[_ResponseKey, float] = LruCache(maxsize=512)


def _response_key(
    design: Design, flux: float, ambient_temperature: float | None, correction: Mapping[str, float] | None
) -> _ResponseKey:
    import json

    corr = json.dumps(dict(correction), sort_keys=True) if correction else ""
    return (design, float(flux), _ambient_key(design, ambient_temperature), corr)


def response_time_at_flux(
    design: Design,
    flux_w_m2: float,
    ambient_temperature: float | None = None,
    correction: Mapping[str, float] | None = None,
) -> float:
    """physics.transient.response_time [s] of one pouch at ``flux_w_m2`` [W/m^2] (no calibration
    scale), cached: the constraints, the reports and explore ask for the same designs' times."""
    return response_times_at_flux([design], [flux_w_m2], ambient_temperature, correction)[0]


def response_times_at_flux(
    designs: Sequence[Design],
    fluxes: Sequence[float],
    ambient_temperature: float | None = None,
    correction: Mapping[str, float] | None = None,
) -> list[float]:
    """:func:`response_time_at_flux` of each design at its flux, the ones not cached in one physics
    call for all (model.design.DesignColumns): the same floats as one at a time."""
    from ppsa_designer.model.design import DesignColumns
    from ppsa_designer.physics.transient import response_time as pouch_response_time

    if len(fluxes) != len(designs):
        raise InputError("fluxes", fluxes, f"must be one flux per design ({len(designs)})")
    keys = [_response_key(d, q, ambient_temperature, correction) for d, q in zip(designs, fluxes)]

    def integrate(missing: list[_ResponseKey]) -> list[float]:
        cols = DesignColumns([k[0] for k in missing], column=False)
        corr = dict(correction) if correction else None
        q = np.array([k[1] for k in missing])
        return [float(t) for t in np.asarray(pouch_response_time(q, cols, ambient_temperature, correction=corr))]

    return _cached_response.get_many(keys, integrate)


def preview_pose(
    design: Design, calibration: Calibration | None = None, offset_m: float | None = None, model: str = DEFAULT_MODEL
) -> PreviewPose:
    """The settled pose in the paper's hit-test scene, for the preview mesh (:class:`.preview.PreviewPose`).

    ``offset_m`` defaults to 90 % of the design's success radius (a case that reaches the lamp).
    """
    from ppsa_designer.sim.hittest import paper_lamp, paper_target
    from ppsa_designer.sim.preview import PreviewPose

    cal = calibration or IDENTITY
    if offset_m is None:
        offset_m = 0.9 * success_radius(design, cal, model=model)
    out = hit_test(design, [offset_m], cal, model=model, record=True)["result"]
    assert out.n_points is not None and out.path is not None  # record=True keeps the path
    assert out.gamma_left is not None and out.gamma_right is not None
    n = int(out.n_points[0])
    lamp = paper_lamp()
    tgt = paper_target()
    return PreviewPose(
        path_m=out.path[0, :n].copy(),
        gamma_left=out.gamma_left[0, :n].copy(),
        gamma_right=out.gamma_right[0, :n].copy(),
        lamps=((np.array(lamp.position_m), np.array(lamp.facing)),),
        target=(np.array(tgt.center_m), np.array(tgt.size_m)),
    )


def _saturation_flux(sm: SectionModel) -> float:
    """Flux [W/m^2] at which a tabulated curve reaches 99 % of its largest contraction."""
    g = sm.gamma_grid
    return float(sm.flux_grid[int(np.argmax(g >= 0.99 * g.max()))])


def plateau_flux(
    design: Design,
    calibration: Calibration | None = None,
    model: str = DEFAULT_MODEL,
    ambient_temperature: float | None = None,
) -> float:
    """The flux [W/m^2] at which this design's PPSAs are fully working: the paper's plateau
    (~250 W/m^2, paper Sec. Interpretation) scaled by the flux this design needs to saturate
    (99 % of its largest contraction) relative to the paper's robot under the same model."""
    from ppsa_designer.constants import PAPER_PLATEAU_FLUX

    own = _saturation_flux(section_model(design, calibration, model, ambient_temperature))
    ref = _paper_saturation_flux(model)
    return PAPER_PLATEAU_FLUX * own / ref if ref > 0 else PAPER_PLATEAU_FLUX


@lru_cache(maxsize=len(MODELS))
def _paper_saturation_flux(model: str) -> float:
    """:func:`_saturation_flux` of the paper's robot (kept apart from the section-model cache, which a
    long run of other designs would empty of it)."""
    from ppsa_designer.model.design import paper_design

    return _saturation_flux(section_model(paper_design(), None, model))


def quality_check_distance(design: Design, calibration: Calibration | None = None, model: str = DEFAULT_MODEL) -> float:
    """Distance [m] on the lamp's axis for the checklist's per-pouch quality check: where the lamp
    gives the design's plateau flux, so a good pouch inflates fully there."""
    from ppsa_designer.physics.light import distance_for_flux

    cal = calibration or IDENTITY
    fit = cal.flux_fit or PAPER_FLUX_FIT
    return float(distance_for_flux(plateau_flux(design, cal, model) / cal.flux_scale, fit["c1"], fit["c2"]))


def performance(
    design: Design, calibration: Calibration | None = None, lamp_scale: float = 1.0, model: str = DEFAULT_MODEL
) -> dict[str, float]:
    """The predicted figures the checklist and reports print."""
    cal = calibration or IDENTITY
    qd = quality_check_distance(design, cal, model)
    return {
        "success_radius_m": success_radius(design, cal, lamp_scale, model),
        "curvature_saturation_per_m": saturation_curvature(design, cal, model),
        "response_time_s": response_time(design, qd, cal, lamp_scale),
        "ambient_c": design.ambient_temperature_k - ZERO_CELSIUS,
        "lamp_scale": lamp_scale,
        "quality_check_distance_m": qd,
    }


def scene_robot_reached(
    design: Design,
    scene: Scene,
    robot: int,
    calibration: Calibration | None = None,
    model: str = DEFAULT_MODEL,
    *,
    flux_gain: ArrayLike,
    flux_offset: ArrayLike | None = None,
    bend_gain: ArrayLike | None = None,
) -> BoolArray:
    """Whether copies of robot ``robot`` of the scene, built to ``design``, reach the scene's target:
    one copy per entry of ``flux_gain``, each grown with its own perturbation (flux gain, flux
    offset [W/m^2], bend gain; engine.simulate_batch) in one batch. The solver's scene margin and the
    scene Monte Carlo both ask this."""
    from ppsa_designer.sim.engine import LampArrays, simulate_batch

    cal = calibration or IDENTITY
    r = scene.robots[robot]
    gains = np.asarray(flux_gain, dtype=float)
    res = simulate_batch(
        section_model(design, cal, model),
        np.tile(np.asarray(r.base_m, float), (gains.size, 1)),
        np.asarray(r.heading, float),
        r.length_m,
        LampArrays.from_lamps(scene.lamps, flux_scale=cal.flux_scale, flux_fit=cal.flux_fit),
        target=scene.target,
        obstacles=scene.obstacles,
        shading=scene.shading,
        flux_gain=gains,
        flux_offset=flux_offset,
        bend_gain=bend_gain,
    )
    return np.asarray(res.reached, bool)


def simulate_scene(
    scene: Scene, calibration: Calibration | None = None, model: str = DEFAULT_MODEL, record: bool = True
) -> list[dict[str, Any]]:
    """Grow every robot of a scene (robots do not interact, so each design's robots run as one batch).

    Returns one dict per robot, in scene order: reached, stop_reason, tip_m, path_m, length_m
    (grown length), end_of_actuated_m, and the contractions along the path under "_gamma_left" and
    "_gamma_right".
    """
    from ppsa_designer.sim.engine import STOP_REASONS, LampArrays, simulate_batch

    cal = calibration or IDENTITY
    out: list[dict[str, Any] | None] = [None] * len(scene.robots)
    groups: dict[Design, list[int]] = {}
    for i, robot in enumerate(scene.robots):
        groups.setdefault(robot.design, []).append(i)
    for design, idx in groups.items():
        lamps = LampArrays.from_lamps(
            scene.lamps,
            flux_scale=cal.flux_scale,
            flux_fit=cal.flux_fit,
            design=design,
            correction=dict(cal.pouch_correction) or None,
        )
        sm = section_model(design, cal, model)
        robots = [scene.robots[i] for i in idx]
        res = simulate_batch(
            sm,
            np.array([r.base_m for r in robots]),
            np.array([r.heading for r in robots]),
            np.array([r.length_m for r in robots]),
            lamps,
            target=scene.target,
            obstacles=scene.obstacles,
            shading=scene.shading,
            record=record,
        )
        path, gl, gr, npts = res.path, res.gamma_left, res.gamma_right, res.n_points
        for row, i in enumerate(idx):
            n = int(npts[row]) if npts is not None else 0
            out[i] = {
                "reached": bool(res.reached[row]),
                "stop_reason": STOP_REASONS[int(res.stop_reason[row])],
                "tip_m": res.tip[row].tolist(),
                "path_m": path[row, :n].tolist() if path is not None else [],
                "length_m": float(res.grown[row]),
                "end_of_actuated_m": res.actuated_end[row].tolist(),
                "_gamma_left": gl[row, :n] if gl is not None else None,
                "_gamma_right": gr[row, :n] if gr is not None else None,
            }
    return [o for o in out if o is not None]  # every robot is in one design's group


def paper_scene(offset_m: float, design: Design, lamp_scale: float = 1.0) -> Scene:
    """The paper's hit-test scene (hittest.py) at one offset [m] as a Scene."""
    from ppsa_designer.model.scene import Robot, Scene
    from ppsa_designer.sim.hittest import ROBOT_LENGTH, START_BEFORE_LAMP, paper_lamp, paper_target

    return Scene(
        lamps=(paper_lamp(lamp_scale),),
        robots=(
            Robot(base_m=(-START_BEFORE_LAMP, -offset_m), heading=(1.0, 0.0), length_m=ROBOT_LENGTH, design=design),
        ),
        target=paper_target(),
    )


__all__ = [
    "DEFAULT_MODEL",
    "HitTestResult",
    "absorber_absorptance",
    "contraction_at_distance",
    "contraction_at_flux",
    "curvature",
    "curvature_paper_circle",
    "curvature_report",
    "flux_at_distance",
    "hit_test",
    "hit_test_reached_many",
    "lamp_profile",
    "paper_scene",
    "path_peak_flux",
    "path_peak_flux_many",
    "performance",
    "plateau_flux",
    "pouch_report",
    "preview_pose",
    "quality_check_distance",
    "response_time",
    "response_time_at_flux",
    "response_times_at_flux",
    "saturation_curvature",
    "saturation_curvature_paper_circle",
    "section_model",
    "scene_robot_reached",
    "simulate_scene",
    "success_radii",
    "success_radius",
]
