"""Pouch mechanics: Niiyama's pouch motor with a calibrated correction for the paper's Mylar PPSA.

Stage 3 of the physics chain (flux -> temperature -> pressure -> **contraction**).

Ideal pouch motor (Niiyama et al. 2015; docs/model.md)
    A flat pouch of length l (seal-to-seal pitch, ``pouch_length_m``) and width w
    (``pouch_width_m``) at gauge pressure p bends its faces into arcs of half-angle theta in
    [0, pi/2]:
        contraction    eps(theta) = 1 - sin(theta) / theta          (max 1 - 2/pi = 36.3 %)
        force          F = p w l cos(theta) / theta
        volume         V = w l^2 (theta - sin(theta) cos(theta)) / (2 theta^2)
        bulge          h = R (1 - cos(theta)),  R = l (1 - eps) / (2 sin(theta))  (half-thickness)
    The pouches of a PPSA are in series and carry the same tension, so the PPSA contracts as one
    pouch does.

The Mylar correction (the paper: ideal / Daerden models over-predict the force at a given
contraction and the maximum contraction, "possibly because [they] did not consider the effects
of materials with non-negligible bending stiffness and internal hysteresis")
    F = eta p w l cos(theta) / (theta + theta_0),     gamma = min(eps(theta), gamma_max)
    - ``force_efficiency`` eta [-]: the fraction of the ideal force the tied Mylar series delivers.
    - ``blocked_force_angle`` theta_0 [rad]: regularises the ideal model's infinite force at zero
      contraction (cos(theta)/theta -> inf); the blocked force becomes finite, eta p w l / theta_0,
      as measured pouch motors show. Under a tension F the pouch starts to contract only once
      p > F theta_0 / (eta w l): an onset pressure proportional to the load (hysteresis-like),
      while an unloaded pouch inflates as soon as there is any gauge pressure (fitted: 16.6 kPa,
      i.e. 38.4 C, at the paper's 5 N). CHOICE: it scales
      with the film's bending stiffness, theta_0 = theta_0,ref (t / t_ref)^3, t_ref = 50.8 um (the
      paper design's film), so thicker film needs more pressure and a very thin one approaches the
      ideal pouch (the supple polyethylene of Greer et al. 2017, which the paper contrasts).
    - ``contraction_max`` gamma_max [-]: the tied, pleated series pouch locks at a contraction
      well below the ideal 36.3 % (the paper's plateau, 0.206-0.209). Below it the contraction is
      the ideal eps(theta), so :func:`bulge_half_thickness` describes the real pouch too.
    - ``absorber_absorptance`` alpha_d [-] is the correction's thermal constant, used by heat.py:
      the effective absorptance of the black disc, bounded to (0, 1] (physics/optics.py). It is the
      model's only thermal calibration; every design's output shows it.
    The constants are fitted once by scripts/fit_pouch_correction.py and shipped in
    data/pouch_correction.json; a calibration file's ``pouch_correction`` overrides them by name
    (:data:`CORRECTION_NAMES`). ``ppsa-design calibrate force`` fits the mechanical ones
    (:data:`MECHANICAL_CORRECTION_NAMES`) to measured rows with :func:`predict_force`.

Novec fill limit (fluid.py)
    The vapour fills V(theta). While liquid remains p = Psat(T) - P_atm; when the vapour needed,
    Psat V M / (R T), exceeds the fill, the gas law holds and p falls as the pouch grows. Force
    balance p_available(theta) = p_required(theta) is then a monotone root in theta (the available
    pressure falls, the required one rises), solved by vectorised bisection.
"""

from __future__ import annotations

import json
import math
from functools import lru_cache
from importlib import resources
from types import MappingProxyType
from typing import Any

import numpy as np

from ppsa_designer.constants import (
    ATMOSPHERIC_PRESSURE,
    GAS_CONSTANT,
    NOVEC7000_LIQUID_DENSITY,
    NOVEC7000_MOLAR_MASS,
)
from ppsa_designer.errors import InputError
from ppsa_designer.physics import fluid
from ppsa_designer.physics.checks import as_output

#: Ideal pouch motor's largest contraction, 1 - 2/pi [-] (Niiyama et al. 2015), at theta = pi/2.
IDEAL_MAX_CONTRACTION = 1.0 - 2.0 / math.pi

#: Names of the correction constants, stable: a calibration file's ``pouch_correction`` uses them.
CORRECTION_NAMES = ("absorber_absorptance", "force_efficiency", "blocked_force_angle", "contraction_max")
#: The mechanical subset, which force-contraction data at known temperatures can fit
#: (``ppsa-design calibrate force``, :func:`predict_force`).
MECHANICAL_CORRECTION_NAMES = ("force_efficiency", "blocked_force_angle", "contraction_max")
#: Units of the correction constants.
CORRECTION_UNITS = MappingProxyType(
    {"absorber_absorptance": "-", "force_efficiency": "-", "blocked_force_angle": "rad", "contraction_max": "-"}
)
#: Allowed ranges of the correction constants (input checks): (low, high, low_inclusive).
CORRECTION_RANGES = MappingProxyType(
    {
        "absorber_absorptance": (0.0, 1.0, False),  # an absorptance: never more than falls on it
        "force_efficiency": (0.0, 10.0, False),
        "blocked_force_angle": (0.0, 1000.0, True),
        "contraction_max": (0.0, IDEAL_MAX_CONTRACTION, False),
    }
)
#: Film thickness at which ``blocked_force_angle`` is given [m]: the paper design's 2 mil Mylar
#: (design.FIELDS, film_thickness_m).
REFERENCE_FILM_THICKNESS = 50.8e-6

_HALF_PI = 0.5 * math.pi


# ---- correction constants ----------------------------------------------------------------------
@lru_cache(maxsize=1)
def fitted_correction_file() -> MappingProxyType[str, Any]:
    """The shipped fit, data/pouch_correction.json (written by scripts/fit_pouch_correction.py)."""
    text = resources.files("ppsa_designer.data").joinpath("pouch_correction.json").read_text(encoding="utf-8")
    return MappingProxyType(json.loads(text))


def fitted_correction() -> dict[str, float]:
    """The fitted correction constants {name: value} (units: :data:`CORRECTION_UNITS`)."""
    consts = fitted_correction_file()["constants"]
    return {name: float(consts[name]) for name in CORRECTION_NAMES}


_RESOLVED: dict[str, float] = {}


def resolve_correction(correction: Any = None) -> dict[str, float]:
    """The fitted constants with ``correction`` {name: value} applied on top (validated).

    Raises :class:`InputError` for an unknown name or a value outside :data:`CORRECTION_RANGES`.
    """
    if correction and set(CORRECTION_NAMES) <= set(correction):
        out = {}  # everything given: the shipped file is not needed (the fit script bootstraps so)
    else:
        if not _RESOLVED:
            _RESOLVED.update(fitted_correction())
        if not correction:
            return dict(_RESOLVED)
        out = dict(_RESOLVED)
    for name, value in dict(correction).items():
        if name not in CORRECTION_RANGES:
            raise InputError(
                f"pouch_correction.{name}",
                value,
                "unknown correction constant; allowed: " + ", ".join(CORRECTION_NAMES),
            )
        lo, hi, lo_incl = CORRECTION_RANGES[name]
        ok = (
            isinstance(value, (int, float))
            and not isinstance(value, bool)
            and math.isfinite(value)
            and (value >= lo if lo_incl else value > lo)
            and value <= hi
        )
        if not ok:
            raise InputError(
                f"pouch_correction.{name}",
                value,
                f"must be a number {'>=' if lo_incl else '>'} {lo:g} and <= {hi:g} [{CORRECTION_UNITS[name]}]",
            )
        out[name] = float(value)
    return out


def blocked_force_angle(design: Any, correction: Any = None) -> float:
    """theta_0 for the design's film [rad]: the fitted value times (t / 50.8 um)^3."""
    return float(blocked_angle(design, resolve_correction(correction)))


def blocked_angle(design: Any, c: Any) -> Any:
    """theta_0 [rad] for resolved correction constants ``c`` (a float, or an array for DesignColumns)."""
    r = design.film_thickness_m / REFERENCE_FILM_THICKNESS
    return c["blocked_force_angle"] * (r * r * r)  # (not r**3: heat._grashof says why)


# ---- ideal geometry ------------------------------------------------------------------------------


def _eps(theta: Any) -> Any:
    theta = np.asarray(theta, dtype=float)
    small = theta < 1e-4
    safe = np.where(small, 1.0, theta)
    return np.where(small, theta**2 / 6.0, 1.0 - np.sin(safe) / safe)


def _theta_of_eps(eps: Any) -> Any:
    """Inverse of eps(theta) on [0, pi/2] for eps in [0, 1 - 2/pi] (Newton from sqrt(6 eps))."""
    eps = np.asarray(eps, dtype=float)
    th = np.clip(np.sqrt(6.0 * eps), 1e-6, _HALF_PI)
    for _ in range(12):  # quadratic convergence: ~5 steps reach 1e-12 from this start
        s, c = np.sin(th), np.cos(th)
        f = 1.0 - s / th - eps
        df = (s - th * c) / th**2
        th = np.clip(th - f / np.maximum(df, 1e-12), 1e-6, _HALF_PI)
    return np.where(eps <= 0.0, 0.0, th)


#: The last contraction grid whose angles were found, and the angles (every section model asks for
#: the same grid's bulge, model.section.GAMMA_GRID, with its own pitch; the angles do not depend on it).
_LAST_ANGLES: list[tuple[Any, Any]] = []


def _angles_of(g: Any) -> Any:
    """:func:`_theta_of_eps` of ``g``, kept for the last grid of more than 100 contractions."""
    if g.size <= 100:
        return _theta_of_eps(g)
    for grid, th in _LAST_ANGLES:
        if grid.shape == g.shape and np.array_equal(grid, g):
            return th
    th = _theta_of_eps(g)
    th.setflags(write=False)
    _LAST_ANGLES[:] = [(g.copy(), th)]
    return th


def _check_contraction(contraction: Any, high: Any = IDEAL_MAX_CONTRACTION) -> Any:
    g = np.asarray(contraction, dtype=float)
    bad = ~np.isfinite(g) | (g < 0) | (g > high + 1e-12)
    if np.any(bad):
        raise InputError(
            "contraction",
            g[bad].flat[0].item(),
            f"must be a contraction ratio from 0 to {high:.6g} (the ideal pouch's maximum 1 - 2/pi)",
        )
    return np.minimum(g, high)


def _check_positive(name: Any, value: Any, unit: Any) -> Any:
    v = np.asarray(value, dtype=float)
    bad = ~np.isfinite(v) | (v <= 0)
    if np.any(bad):
        raise InputError(name, v[bad].flat[0].item(), f"must be a finite length > 0 {unit}")
    return v


def contraction_of_angle(theta: Any) -> Any:
    """Ideal contraction eps = 1 - sin(theta)/theta [-] for arc half-angle ``theta`` [rad] in [0, pi/2]."""
    th = np.asarray(theta, dtype=float)
    if np.any(~np.isfinite(th) | (th < 0) | (th > _HALF_PI + 1e-12)):
        raise InputError("theta", th.flat[0].item(), "must be an angle from 0 to pi/2 rad")
    return as_output(_eps(th))


def angle_of_contraction(contraction: Any) -> Any:
    """Arc half-angle theta [rad] of an ideal pouch contracting by ``contraction`` [-] (0 to 1 - 2/pi)."""
    return as_output(_theta_of_eps(_check_contraction(contraction)))


def chamber_volume(theta: Any, w: Any, l: Any) -> Any:
    """Volume [m^3] of a pouch of width w and pitch l [m] at arc half-angle theta [rad]; no checks."""
    th = np.asarray(theta, dtype=float)
    small = th < 1e-3
    safe = np.where(small, 1.0, th)
    # theta - sin cos = 2 theta^3/3 - ... -> V ~ w l^2 theta / 3 for small theta
    l2 = l * l  # (not l**2: heat._grashof says why)
    return np.where(small, w * l2 * th / 3.0, w * l2 * (safe - np.sin(safe) * np.cos(safe)) / (2.0 * safe**2))


def pouch_volume(theta: Any, pouch_width: Any, pouch_length: Any) -> Any:
    """Ideal pouch volume w l^2 (theta - sin theta cos theta) / (2 theta^2) [m^3].

    ``theta`` [rad] in [0, pi/2], ``pouch_width`` [m], ``pouch_length`` [m].
    """
    th = np.asarray(theta, dtype=float)
    if np.any(~np.isfinite(th) | (th < 0) | (th > _HALF_PI + 1e-12)):
        raise InputError("theta", th.flat[0].item(), "must be an angle from 0 to pi/2 rad")
    w = _check_positive("pouch_width", pouch_width, "m")
    l = _check_positive("pouch_length", pouch_length, "m")
    return as_output(chamber_volume(th, w, l))


def ideal_force(p_gauge: Any, theta: Any, pouch_width: Any, pouch_length: Any) -> Any:
    """Ideal pouch-motor force p w l cos(theta)/theta [N] (``p_gauge`` [Pa], ``theta`` [rad] > 0, sizes [m])."""
    p = np.asarray(p_gauge, dtype=float)
    th = np.asarray(theta, dtype=float)
    if np.any(~np.isfinite(th) | (th <= 0) | (th > _HALF_PI + 1e-12)):
        raise InputError("theta", th.flat[0].item(), "must be an angle in (0, pi/2] rad")
    return as_output(p * pouch_width * pouch_length * np.cos(th) / th)


def bulge_half_thickness(contraction: Any, pouch_length: Any) -> Any:
    """Half-thickness of a pouch's bulge at a contraction (ideal geometry; the PPSA spacing uses it).

    Parameters
    ----------
    contraction : float or array
        Contraction ratio [-], 0 to 1 - 2/pi (0.363).
    pouch_length : float or array
        Seal-to-seal pitch l [m].

    Returns
    -------
    float or array
        h = R (1 - cos theta) with 1 - sin(theta)/theta = contraction and
        R = l (1 - contraction) / (2 sin theta) [m]; 0 for a flat pouch. docs/model.md: l = 4.5 cm,
        contraction 0.206 gives about 1.15 cm.
    """
    g = _check_contraction(contraction)
    l = _check_positive("pouch_length", pouch_length, "m")
    th = _angles_of(g)
    small = th < 1e-6
    s = np.where(small, 1.0, np.sin(th))
    R = l * (1.0 - g) / (2.0 * s)
    h = np.where(small, l * th / 4.0, R * (1.0 - np.cos(th)))  # R(1 - cos) -> l theta / 4
    return as_output(h)


# ---- the corrected pouch under load --------------------------------------------------------------
def solve_arc_angle(T: Any, p_gauge: Any, F: Any, design: Any, c: Any, fill: Any) -> Any:
    """Arc angle of the corrected pouch under tension F [N] (arrays broadcast), no input checks.

    p_gauge [Pa]: saturated gauge pressure (Psat - P_atm, clipped at 0). With ``fill`` the Novec
    mass limits the pressure once all of it is vapour (T [K] must then be given).
    Returns theta [rad], capped at the contraction_max angle.
    """
    w, l = design.pouch_width_m, design.pouch_length_m
    eta = c["force_efficiency"]
    th0 = blocked_angle(design, c)
    fill_mass = design.novec_volume_per_pouch_m3 * NOVEC7000_LIQUID_DENSITY
    th_cap = _cap_angle(c["contraction_max"])
    p = np.maximum(np.asarray(p_gauge, dtype=float), 0.0)
    F = np.asarray(F, dtype=float)
    shape = np.broadcast(p, F, T if T is not None else 0.0, w, l, th0).shape
    p = np.broadcast_to(p, shape).ravel()
    F = np.broadcast_to(F, shape).ravel()
    # a design's sizes are floats, or columns of many designs (model.design.DesignColumns): flattened
    # with the points, so that each point meets its own design's sizes
    w, l, th0, fill_mass = (v if np.ndim(v) == 0 else np.broadcast_to(v, shape).ravel() for v in (w, l, th0, fill_mass))
    with np.errstate(divide="ignore", invalid="ignore"):
        X = np.where(F > 0, p * eta * w * l / np.where(F > 0, F, 1.0), np.inf)
    X = np.where(p > 0, X, 0.0)
    # theta + theta_0 - X cos(theta) = 0: convex and increasing in theta, so Newton from pi/2
    # descends monotonically onto the root; no root (X <= theta_0) means no contraction.
    finite = np.isfinite(X)
    Xf = np.where(finite, X, 0.0)
    th = np.full(p.shape, _HALF_PI)
    active = np.ones(p.shape, dtype=bool)  # per point, as heat.steady_temperature: independent of the array
    for _ in range(40):  # typically 7 steps to 1e-10 rad
        g = th + th0 - Xf * np.cos(th)
        step = g / (1.0 + Xf * np.sin(th))
        th = np.where(active, th - step, th)
        active &= ~(np.abs(step) < 1e-10)
        if not active.any():
            break
    th = np.where(finite, np.where(Xf > th0, np.clip(th, 0.0, _HALF_PI), 0.0), np.where(p > 0, _HALF_PI, 0.0))
    th = np.minimum(th, th_cap)
    if not fill:
        return th.reshape(shape)
    # Novec fill: where the vapour needed at this angle exceeds the fill, bisect on theta between
    # 0 and this angle for p_gas(theta) - P_atm = p_required(theta).
    T = np.broadcast_to(np.asarray(T, dtype=float), shape).ravel()
    m = fill_mass
    V = chamber_volume(th, w, l)
    psat_abs = p + ATMOSPHERIC_PRESSURE
    dry = (psat_abs * V * NOVEC7000_MOLAR_MASS / (GAS_CONSTANT * T) > m) & (th > 0)
    if np.any(dry):
        Td, Fd, hi = T[dry], F[dry], th[dry]
        psd = psat_abs[dry]
        wd, ld, th0d, md = (v if np.ndim(v) == 0 else v[dry] for v in (w, l, th0, m))
        mRT = md * GAS_CONSTANT * Td / NOVEC7000_MOLAR_MASS

        def excess(a: Any) -> Any:  # pressure the vapour gives minus what the load needs [Pa]
            p_av = np.minimum(psd, mRT / np.maximum(chamber_volume(a, wd, ld), 1e-300)) - ATMOSPHERIC_PRESSURE
            return p_av - Fd * (a + th0d) / (eta * wd * ld * np.cos(a))

        th = th.copy()
        th[dry] = _falling_root(excess, hi)
    return th.reshape(shape)


#: The fill-limited angle is found to DRY_ANGLE_RESOLUTION of its bracket [0, theta without the
#: fill limit] (2^-50: as fine as a float's 52-bit mantissa allows for such a bracket, with room
#: for the last rounding), in at most DRY_ANGLE_STEPS steps of the Illinois method (80: above the 50
#: halvings a bisection would need, a bound for a slow case; it takes about 10).
DRY_ANGLE_RESOLUTION = 2.0**-50
DRY_ANGLE_STEPS = 80


def _falling_root(f: Any, hi: Any) -> Any:
    """The largest angle in [0, hi] at which the falling function f is still >= 0 (vectorised).

    f(0) > 0 (the load's onset is below the pressure); where f(hi) >= 0 the answer is hi. The
    Illinois variant of regula falsi (Dowell and Jarratt, BIT 11 (1971) 168): the bracket's end
    kept twice in a row has its value halved, which makes the method superlinear; each point stops
    once its bracket is DRY_ANGLE_RESOLUTION x hi wide, and the end where f >= 0 is returned (about
    10 steps against the 52 of a bisection to the same width).
    """
    a = np.zeros_like(hi)
    b = hi.copy()
    fa = f(a)
    fb = f(b)
    kept = np.zeros(hi.shape, dtype=np.int8)  # +1: a was replaced last, -1: b was
    active = fb < 0
    a = np.where(active, a, b)  # f(hi) >= 0: the answer is hi
    tol = DRY_ANGLE_RESOLUTION * hi
    for _ in range(DRY_ANGLE_STEPS):
        active &= (b - a) > tol
        if not active.any():
            break
        with np.errstate(divide="ignore", invalid="ignore"):
            c = b - fb * (b - a) / (fb - fa)
        mid = 0.5 * (a + b)
        c = np.where(np.isfinite(c) & (c > a) & (c < b), c, mid)
        fc = f(c)
        pos = fc >= 0
        new_fa = np.where(pos, fc, np.where(kept == -1, 0.5 * fa, fa))
        new_fb = np.where(pos, np.where(kept == 1, 0.5 * fb, fb), fc)
        a = np.where(active & pos, c, a)
        b = np.where(active & ~pos, c, b)
        fa = np.where(active, new_fa, fa)
        fb = np.where(active, new_fb, fb)
        kept = np.where(active, np.where(pos, 1, -1), kept).astype(np.int8)
    return a


@lru_cache(maxsize=64)
def _cap_angle(contraction_max: float) -> float:
    """Arc angle [rad] at which the tied pouch locks (eps(theta) = contraction_max)."""
    return float(_theta_of_eps(contraction_max))


def contraction_from_angle(th: Any, c: Any) -> Any:
    """Contraction [-] of the corrected pouch at arc angle th [rad], locked at c's contraction_max."""
    gmax = c["contraction_max"]
    e = _eps(th)
    return np.where((th >= _cap_angle(gmax)) | (e >= gmax - 1e-12), gmax, e)


def check_load(load: Any) -> Any:
    """The PPSA tension [N] as an array, or InputError unless finite and >= 0."""
    F = np.asarray(load, dtype=float)
    bad = ~np.isfinite(F) | (F < 0)
    if np.any(bad):
        raise InputError("load", F[bad].flat[0].item(), "must be a finite tension >= 0 N")
    return F


def contraction_at_pressure(
    p_gauge: Any, load: Any, design: Any, *, temperature: Any = None, correction: Any = None
) -> Any:
    """Contraction of a corrected pouch at a gauge pressure, holding a tension.

    Parameters
    ----------
    p_gauge : float or array
        Gauge pressure available while liquid remains [Pa] (Psat(T) - P_atm; negative is taken
        as 0).
    load : float or array
        Tension in the PPSA [N], >= 0.
    design : Design
        pouch_width_m, pouch_length_m, film_thickness_m, novec_volume_per_pouch_m3.
    temperature : float or array, optional
        Pouch temperature [K]. Given, the Novec fill limits the pressure once all of it has
        evaporated (gas law); omitted, the pressure is ``p_gauge`` at every angle.
    correction : dict, optional
        Overrides of the fitted constants (:data:`CORRECTION_NAMES`).

    Returns
    -------
    float or array
        Contraction ratio [-], from 0 to contraction_max.
    """
    c = resolve_correction(correction)
    p = np.asarray(p_gauge, dtype=float)
    if np.any(~np.isfinite(p)):
        raise InputError("p_gauge", p[~np.isfinite(p)].flat[0].item(), "must be a finite pressure [Pa]")
    F = check_load(load)
    T = None
    if temperature is not None:
        T = np.asarray(temperature, dtype=float)
        if np.any(~np.isfinite(T) | (T <= 0)):
            raise InputError("temperature", T.flat[0].item(), "must be a finite temperature > 0 K")
    th = solve_arc_angle(T, p, F, design, c, fill=temperature is not None)
    return as_output(contraction_from_angle(th, c))


def _available_pressure(T: Any, th: Any, design: Any) -> Any:
    m = design.novec_volume_per_pouch_m3 * NOVEC7000_LIQUID_DENSITY
    V = chamber_volume(th, design.pouch_width_m, design.pouch_length_m)
    return np.maximum(fluid.absolute_pressure(T, m, V) - ATMOSPHERIC_PRESSURE, 0.0)


def predict_force(temperature: Any, contraction: Any, design: Any, correction: Any = None) -> Any:
    """Tension a PPSA holds at a temperature and contraction (the force-contraction curves).

    For ``ppsa-design calibrate force``: fit :data:`MECHANICAL_CORRECTION_NAMES` to measured rows
    (temperature_c -> K, contraction, force_n) by least squares on this function, passing the
    trial constants as ``correction``.

    Parameters
    ----------
    temperature : float or array
        Pouch temperature [K], 150.65 K up.
    contraction : float or array
        Contraction ratio [-], 0 to 1 - 2/pi.
    design : Design
    correction : dict, optional
        Overrides of the fitted constants (:data:`CORRECTION_NAMES`).

    Returns
    -------
    float or array
        Force [N]: eta p(theta) w l cos(theta) / (theta + theta_0), theta from
        1 - sin(theta)/theta = contraction, p(theta) the available gauge pressure including the
        Novec fill limit at that pouch volume. Above contraction_max the tied pouch cannot
        contract: 0 N (at exactly contraction_max, the force at the locking angle).
    """
    c = resolve_correction(correction)
    g = _check_contraction(contraction)
    T = np.asarray(temperature, dtype=float)
    if np.any(~np.isfinite(T) | (T < fluid.SATURATION_FIT["Tmin"])):
        raise InputError(
            "temperature", T.flat[0].item(), f"must be a finite temperature >= {fluid.SATURATION_FIT['Tmin']:g} K"
        )
    th = _theta_of_eps(g)
    th0 = blocked_angle(design, c)
    p = _available_pressure(T, th, design)
    w, l = design.pouch_width_m, design.pouch_length_m
    denom = th + th0
    with np.errstate(divide="ignore", invalid="ignore"):
        f = c["force_efficiency"] * p * w * l * np.cos(th) / np.where(denom > 0, denom, 1.0)
    # the ideal model (theta_0 = 0) has an infinite blocked force
    f = np.where(denom > 0, f, np.where(p > 0, np.inf, 0.0))
    f = np.where(g > c["contraction_max"] + 1e-12, 0.0, f)
    return as_output(f)


def force_contraction_curve(temperature: Any, design: Any, *, correction: Any = None, points: Any = 61) -> Any:
    """A force-contraction curve at one temperature (the paper's Fig. "Force vs contraction").

    Parameters
    ----------
    temperature : float
        Pouch temperature [K].
    design : Design
    correction : dict, optional
    points : int
        Samples from 0 to contraction_max (the blocked force at 0 is finite when theta_0 > 0).

    Returns
    -------
    (ndarray, ndarray)
        Contraction [-] and force [N] (:func:`predict_force`).
    """
    c = resolve_correction(correction)
    if not isinstance(points, int) or points < 2:
        raise InputError("points", points, "must be a whole number >= 2")
    g = np.linspace(0.0, c["contraction_max"], points)
    return g, np.asarray(predict_force(temperature, g, design, correction), dtype=float)


__all__ = [
    "CORRECTION_NAMES",
    "CORRECTION_RANGES",
    "CORRECTION_UNITS",
    "IDEAL_MAX_CONTRACTION",
    "MECHANICAL_CORRECTION_NAMES",
    "REFERENCE_FILM_THICKNESS",
    "angle_of_contraction",
    "blocked_angle",
    "blocked_force_angle",
    "bulge_half_thickness",
    "chamber_volume",
    "check_load",
    "contraction_at_pressure",
    "contraction_from_angle",
    "contraction_of_angle",
    "fitted_correction",
    "force_contraction_curve",
    "ideal_force",
    "pouch_volume",
    "predict_force",
    "resolve_correction",
    "solve_arc_angle",
]
