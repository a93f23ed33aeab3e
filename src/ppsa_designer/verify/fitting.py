"""Fits of the paper's empirical forms to lab data, with uncertainties, and the statistics of
measured vs predicted values.

* :func:`fit_sigmoid`: gamma = c1 / (1 + exp(-c2 (x - c3))), the paper's form for contraction vs
  distance or flux, and the form of curvature vs distance (paper Fig. 6).
* :func:`fit_power_law`: Q = c1 / x**c2, the paper's lamp fit (Fig. 3A).
* :func:`fit_least_squares`: any model given as a function of named constants (used for the
  pouch model's Mylar correction constants).
* :func:`gain_through_origin` and :func:`bootstrap_gain_interval`: the measured-to-predicted
  ratio and its bootstrap interval (fixed seed, so reports are reproducible).
* :func:`error_stats`: RMSE, bias and friends.

A fit refuses data that cannot determine it, with a message that says what to measure:
too few points or no spread in a column is an :class:`~ppsa_designer.errors.InputError`
(exit 2: the data must change); a fit that does not converge, or whose constants the data leave
undetermined (singular covariance, a sigmoid midpoint outside the measured range), is an
:class:`~ppsa_designer.errors.InfeasibleError` (exit 3: valid data that cannot give the fit).

Uncertainties are one standard deviation from the linearised covariance, s^2 (J^T J)^-1 with
s^2 the residual variance (sum of squares / degrees of freedom), as in
``scipy.optimize.curve_fit(absolute_sigma=False)``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ppsa_designer.errors import InfeasibleError, InputError
from ppsa_designer.types import ArrayLike, FloatArray

#: CHOICE: the bootstrap's random seed, fixed so the same data give the same interval, byte for
#: byte (the paper's arXiv number).
BOOTSTRAP_SEED = 230107362
#: CHOICE: bootstrap resamples. 2000 puts the Monte Carlo error of a 95 % percentile bound at about
#: 1 % of the interval width (Efron and Tibshirani 1993, ch. 19: 1000-2000 for percentile intervals).
BOOTSTRAP_SAMPLES = 2000
#: CHOICE: the confidence level of reported intervals.
INTERVAL_LEVEL = 0.95

#: CHOICE: distinct x values needed for a 3-constant sigmoid: three to pass through, one more so
#: that the residuals say something about the fit.
SIGMOID_MIN_DISTINCT = 4
#: CHOICE: points needed for the 2-constant power law (one degree of freedom left for the
#: uncertainties), at least 2 distinct distances.
POWER_LAW_MIN_POINTS = 3

#: CHOICE: condition number of the column-normalised J^T J (a correlation-like matrix, so the units of
#: the constants do not matter) above which the data count as not determining the constants: at
#: 1e12 fewer than 4 of double precision's 16 digits survive in the worst direction.
SINGULAR_CONDITION = 1e12


@dataclass(frozen=True)
class FitResult:
    """The result of a fit: constants, their standard deviations and the residuals.

    ``residuals`` are measured minus fitted, in the unit of the fitted quantity.
    """

    model: str
    params: Mapping[str, float]
    std: Mapping[str, float]
    residuals: FloatArray
    n: int
    dof: int
    covariance: FloatArray | None = None
    warnings: tuple[str, ...] = ()
    extra: Mapping[str, float] = field(default_factory=dict)

    @property
    def rmse(self) -> float:
        return float(np.sqrt(np.mean(self.residuals**2)))

    @property
    def max_abs_residual(self) -> float:
        return float(np.max(np.abs(self.residuals)))

    def summary(self) -> dict[str, Any]:
        """JSON-ready dictionary: each constant, its ``_std``, and the residual statistics."""
        out: dict[str, Any] = {}
        for k, v in self.params.items():
            out[k] = float(v)
        for k, v in self.std.items():
            out[f"{k}_std"] = float(v)
        out.update(
            {
                "model": self.model,
                "n": self.n,
                "dof": self.dof,
                "residual_rmse": self.rmse,
                "residual_max_abs": self.max_abs_residual,
            }
        )
        out.update({k: float(v) for k, v in self.extra.items()})
        out["warnings"] = list(self.warnings)
        return out


# ---- the model forms ------------------------------------------------------------------------


def sigmoid(x: ArrayLike, c1: float, c2: float, c3: float) -> FloatArray:
    """The paper's sigmoid c1 / (1 + exp(-c2 (x - c3))).

    Parameters
    ----------
    x : numeric   the variable [unit of x] (distance [m] or flux [W/m^2]).
    c1 : float    the upper asymptote [unit of the result].
    c2 : float    the steepness [1/unit of x]; negative for a curve that falls with x.
    c3 : float    the midpoint [unit of x].

    Computed as c1 (1 + tanh(c2 (x - c3) / 2)) / 2, the same function without overflow.
    """
    xa: FloatArray = np.asarray(x, dtype=float)
    return c1 * 0.5 * (1.0 + np.tanh(0.5 * c2 * (xa - c3)))


def power_law(x: ArrayLike, c1: float, c2: float) -> FloatArray:
    """Q = c1 / x**c2: the lamp's flux at distance x [m] -> [W/m^2] (c1 [W m^(c2-2)], c2 [-])."""
    xa: FloatArray = np.asarray(x, dtype=float)
    return c1 / xa**c2


# ---- statistics of measured vs predicted ------------------------------------------------------


def error_stats(measured: ArrayLike, predicted: ArrayLike) -> dict[str, float]:
    """RMSE, bias (mean of measured - predicted), mean and largest absolute error [unit of data]."""
    m = np.asarray(measured, dtype=float)
    p = np.asarray(predicted, dtype=float)
    e = m - p
    return {
        "rmse": float(np.sqrt(np.mean(e**2))),
        "bias": float(np.mean(e)),
        "mae": float(np.mean(np.abs(e))),
        "max_abs_error": float(np.max(np.abs(e))),
    }


def gain_through_origin(measured: ArrayLike, predicted: ArrayLike) -> float:
    """The factor k minimising sum (measured - k predicted)^2, i.e. sum(m p) / sum(p^2) [-].

    CHOICE: this least-squares gain is the measured-to-predicted ratio we report and the
    multiplier a calibration applies, because multiplying the prediction by it is the best
    single-factor correction in the RMSE sense; data that are exactly k times the prediction give
    k back. Raises InfeasibleError when every prediction is zero (no ratio exists).
    """
    m = np.asarray(measured, dtype=float)
    p = np.asarray(predicted, dtype=float)
    den = float(np.sum(p * p))
    if not den > 0:
        raise InfeasibleError(
            "the measured-to-predicted ratio is undefined: the model predicts zero at every "
            "measured point; measure where the model predicts a response",
            constraint="predictions all zero",
        )
    return float(np.sum(m * p) / den)


def bootstrap_gain_interval(
    measured: ArrayLike,
    predicted: ArrayLike,
    *,
    samples: int = BOOTSTRAP_SAMPLES,
    seed: int = BOOTSTRAP_SEED,
    level: float = INTERVAL_LEVEL,
) -> tuple[float, float] | None:
    """Percentile bootstrap interval of :func:`gain_through_origin`, resampling rows with a fixed seed.

    Returns (low, high) [-], or None with fewer than 3 rows (no meaningful resampling).
    """
    m = np.asarray(measured, dtype=float)
    p = np.asarray(predicted, dtype=float)
    n = m.size
    if n < 3:
        return None
    from ppsa_designer.io.limits import MAX_BOOTSTRAP_CHUNK_ELEMENTS

    rng = np.random.default_rng(seed)
    # resample in chunks of rows (bounded memory); the generator's stream, and so the interval, is the
    # same as drawing all samples x n indices at once
    chunk = max(1, MAX_BOOTSTRAP_CHUNK_ELEMENTS // n)
    ks = []
    for start in range(0, samples, chunk):
        idx = rng.integers(0, n, size=(min(chunk, samples - start), n))
        mb, pb = m[idx], p[idx]
        den = np.sum(pb * pb, axis=1)
        ok = den > 0
        ks.append(np.sum(mb * pb, axis=1)[ok] / den[ok])
    k = np.concatenate(ks)
    if k.size == 0:
        return None
    alpha = (1.0 - level) / 2.0
    lo, hi = np.quantile(k, [alpha, 1.0 - alpha])
    return float(lo), float(hi)


# ---- checks shared by the fits ---------------------------------------------------------------


def _as_1d(values: ArrayLike, name: str) -> FloatArray:
    a = np.asarray(values, dtype=float).ravel()
    if not np.all(np.isfinite(a)):
        raise InputError(name, "non-finite value", "must hold finite numbers only")
    return a


def _require_spread(a: FloatArray, name: str, what: str) -> None:
    scale = max(float(np.max(np.abs(a))), 1e-300)
    if float(np.ptp(a)) <= 1e-9 * scale:
        raise InputError(
            name,
            f"all {a.size} values equal {a[0]:.6g}",
            f"must vary to determine {what}: measure at several different values",
        )


def _covariance(jac: FloatArray, residuals: FloatArray, dof: int) -> tuple[FloatArray | None, float]:
    """s^2 (J^T J)^-1, or None when J^T J is singular after normalising its columns."""
    norms = np.linalg.norm(jac, axis=0)
    if not np.all(np.isfinite(norms)) or np.any(norms <= 0):
        return None, math.inf
    jn = jac / norms
    jtj = jn.T @ jn
    try:
        cond = float(np.linalg.cond(jtj))
    except np.linalg.LinAlgError:  # pragma: no cover - defensive
        return None, math.inf
    if not math.isfinite(cond) or cond > SINGULAR_CONDITION:
        return None, cond
    s2 = float(np.sum(residuals**2)) / dof if dof > 0 else math.nan
    return np.linalg.inv(jtj) / np.outer(norms, norms) * s2, cond


# ---- sigmoid ------------------------------------------------------------------------------


def _sigmoid_starts(
    x: FloatArray, y: FloatArray, p0: Sequence[float] | None
) -> tuple[list[tuple[float, ...]], FloatArray]:
    """Starting points (c1, c2, c3) of the sigmoid fit, and the constants' scales: the asymptote is the
    largest response in magnitude (with its sign), the midpoint where the data cross half of it
    (else the median x), and five steepnesses over the x span (or ``p0`` alone)."""
    span = float(np.ptp(x))
    order = np.argsort(x)
    xs, ys = x[order], y[order]
    slope_sign = 1.0 if np.corrcoef(x, y)[0, 1] >= 0 else -1.0
    c1_0 = float(ys[np.argmax(np.abs(ys))])
    half = 0.5 * c1_0
    crossing = float(np.median(x))
    for i in range(len(xs) - 1):
        a, b = ys[i] - half, ys[i + 1] - half
        if a == 0:
            crossing = float(xs[i])
            break
        if a * b < 0:
            crossing = float(xs[i] + (xs[i + 1] - xs[i]) * a / (a - b))
            break
    starts: list[tuple[float, ...]] = (
        [tuple(p0)]
        if p0 is not None
        else [
            (c1_0, slope_sign * k / span, c3)
            for k in (2.0, 5.0, 12.0, 30.0, 80.0)
            for c3 in (crossing, float(np.median(x)))
        ]
    )
    return starts, np.array([max(abs(c1_0), 1e-12), 1.0 / span, span])


def _poorly_determined(values: Sequence[float], std: FloatArray) -> list[str]:
    """A warning for each sigmoid constant whose standard deviation exceeds half its value."""
    return [
        f"{name} is poorly determined ({name} = {v:.4g} +/- {s:.2g}); add points near the transition"
        for name, v, s in zip(("c1", "c2", "c3"), values, std)
        if math.isfinite(s) and v != 0 and s / abs(v) > 0.5
    ]


def fit_sigmoid(
    x: ArrayLike, y: ArrayLike, *, x_name: str = "x", y_name: str = "y", p0: Sequence[float] | None = None
) -> FitResult:
    """Fit the paper's sigmoid y = c1 / (1 + exp(-c2 (x - c3))) by least squares.

    Parameters
    ----------
    x : array   the variable [m] or [W/m^2].
    y : array   the response (contraction [-] or curvature [1/m]).
    x_name, y_name : str   column names used in messages.
    p0 : (c1, c2, c3), optional   a starting point; by default a multi-start from the data.

    Returns
    -------
    FitResult with params c1, c2, c3 and their standard deviations.

    Raises
    ------
    InputError       fewer than 4 distinct x values, or no spread in y.
    InfeasibleError  no convergence, constants not determined (the data do not show the
                     transition), or a midpoint outside the measured range.
    """
    from scipy.optimize import least_squares

    x = _as_1d(x, x_name)
    y = _as_1d(y, y_name)
    if x.size != y.size:
        raise InputError(y_name, y.size, f"must have as many values as {x_name} ({x.size})")
    distinct = np.unique(x).size
    if distinct < SIGMOID_MIN_DISTINCT:
        raise InputError(
            x_name,
            f"{distinct} distinct value{'s' if distinct != 1 else ''}",
            f"need at least {SIGMOID_MIN_DISTINCT} distinct values of {x_name} to fit the 3-constant "
            "sigmoid (and tell how well it fits); measure at more positions",
        )
    _require_spread(y, y_name, "the sigmoid's height and midpoint")

    starts, scale = _sigmoid_starts(x, y, p0)
    span = float(np.ptp(x))
    xs = np.sort(x)

    def resid(p: FloatArray) -> FloatArray:
        return sigmoid(x, *p) - y

    best = None
    for start in starts:
        try:
            r = least_squares(
                resid,
                np.asarray(start, dtype=float),
                x_scale=scale,
                method="lm",
                xtol=1e-12,
                ftol=1e-12,
                gtol=1e-12,
                max_nfev=4000,
            )
        except (ValueError, FloatingPointError):  # pragma: no cover - defensive
            continue
        if r.status > 0 and np.all(np.isfinite(r.x)) and (best is None or r.cost < best.cost):
            best = r
    if best is None:
        raise InfeasibleError(
            f"the sigmoid fit of {y_name} vs {x_name} did not converge from any starting point; "
            "check that the data rise or fall in one step",
            constraint="convergence",
        )
    c1, c2, c3 = (float(v) for v in best.x)
    residuals = y - sigmoid(x, c1, c2, c3)
    dof = x.size - 3
    cov, cond = _covariance(best.jac, residuals, dof)
    if cov is None or not np.all(np.isfinite(np.diag(cov))):
        raise InfeasibleError(
            f"the data do not determine the sigmoid of {y_name} vs {x_name} (the fit's constants are degenerate, "
            f"condition number {cond:.3g}): the measurements must cover the transition, with points on the "
            "plateau, in the rise and where the response vanishes",
            constraint="undetermined constants",
        )
    lo, hi = float(xs[0]), float(xs[-1])
    if not (lo - 0.5 * span <= c3 <= hi + 0.5 * span):
        raise InfeasibleError(
            f"the fitted sigmoid midpoint c3 = {c3:.4g} lies far outside the measured {x_name} range "
            f"[{lo:.4g}, {hi:.4g}]: the data do not show the transition; measure on both sides of it",
            constraint="midpoint outside data",
        )
    std = np.sqrt(np.maximum(np.diag(cov), 0.0)) if dof > 0 else np.full(3, math.nan)
    warnings = _poorly_determined((c1, c2, c3), std)
    ss_tot = float(np.sum((y - y.mean()) ** 2))
    r2 = 1.0 - float(np.sum(residuals**2)) / ss_tot
    return FitResult(
        "sigmoid",
        {"c1": c1, "c2": c2, "c3": c3},
        {"c1": float(std[0]), "c2": float(std[1]), "c3": float(std[2])},
        residuals,
        int(x.size),
        dof,
        cov,
        tuple(warnings),
        {"r_squared": r2},
    )


# ---- power law ----------------------------------------------------------------------------


def fit_power_law(x: ArrayLike, q: ArrayLike, *, x_name: str = "distance_m", q_name: str = "flux_w_m2") -> FitResult:
    """Fit Q = c1 / x**c2 by linear least squares on log Q = log c1 - c2 log x.

    CHOICE: the fit is in log space, i.e. on relative errors, because the flux estimate's main
    uncertainty, the convection coefficient, scales with the flux (paper Sec. Flux vs Distance),
    and the closed form gives exact uncertainties. std(c1) = c1 std(log c1) (delta method).

    Parameters
    ----------
    x : array   distances [m], positive.
    q : array   fluxes [W/m^2], positive.

    Returns
    -------
    FitResult with c1 [W m^(c2-2)], c2 [-]; residuals in W/m^2; extra: ``residual_rms_relative``
    [-] (rms of log residuals) and ``c1_c2_correlation`` [-].

    Raises
    ------
    InputError       fewer than 3 points, fewer than 2 distinct distances, a non-positive flux.
    InfeasibleError  a flux that does not fall with distance (c2 <= 0).
    """
    x = _as_1d(x, x_name)
    q = _as_1d(q, q_name)
    if x.size < POWER_LAW_MIN_POINTS:
        raise InputError(
            x_name,
            f"{x.size} point{'s' if x.size != 1 else ''}",
            f"need at least {POWER_LAW_MIN_POINTS} points to fit Q = c1 / x^c2 with uncertainties",
        )
    if np.any(x <= 0):
        raise InputError(x_name, float(x[np.argmax(x <= 0)]), "must be positive")
    bad = np.flatnonzero(q <= 0)
    if bad.size:
        raise InputError(
            q_name,
            float(q[bad[0]]),
            f"must be positive at every distance (row {bad[0] + 1} of the data): a plate no warmer than "
            "the air gives no flux to fit",
        )
    if np.unique(x).size < 2:
        _require_spread(x, x_name, "how the flux falls with distance")
    lx, lq = np.log(x), np.log(q)
    a = np.column_stack([np.ones_like(lx), -lx])
    coef, *_ = np.linalg.lstsq(a, lq, rcond=None)
    log_c1, c2 = float(coef[0]), float(coef[1])
    c1 = math.exp(log_c1)
    lres = lq - a @ coef
    dof = x.size - 2
    s2 = float(np.sum(lres**2)) / dof
    cov_log = np.linalg.inv(a.T @ a) * s2
    std_log_c1, std_c2 = math.sqrt(cov_log[0, 0]), math.sqrt(cov_log[1, 1])
    corr = float(cov_log[0, 1] / (std_log_c1 * std_c2)) if std_log_c1 > 0 and std_c2 > 0 else 0.0
    if c2 <= 0:
        raise InfeasibleError(
            f"the flux does not fall with distance (fitted c2 = {c2:.3g}); check the distances and temperatures",
            constraint="c2 > 0",
        )
    # covariance of (c1, c2) by the delta method
    jac = np.array([[c1, 0.0], [0.0, 1.0]])
    cov = jac @ cov_log @ jac.T
    residuals = q - power_law(x, c1, c2)
    return FitResult(
        "power_law",
        {"c1": c1, "c2": c2},
        {"c1": c1 * std_log_c1, "c2": std_c2},
        residuals,
        int(x.size),
        dof,
        cov,
        (),
        {"residual_rms_relative": float(np.sqrt(np.mean(lres**2))), "c1_c2_correlation": corr},
    )


# ---- general least squares ------------------------------------------------------------------


def fit_least_squares(
    model: Callable[[dict[str, float]], ArrayLike],
    y: ArrayLike,
    start: Mapping[str, float],
    *,
    y_name: str = "y",
    bounds: Mapping[str, tuple[float, float]] | None = None,
) -> FitResult:
    """Fit named constants of ``model`` (a function of a {name: value} mapping returning predictions
    at the data points) to ``y`` by least squares, starting from ``start``.

    Raises InputError with fewer points than constants + 1 or no spread in y; InfeasibleError when
    the fit fails or the data leave some constant undetermined (naming it).
    """
    from scipy.optimize import least_squares

    y = _as_1d(y, y_name)
    names = list(start)
    if y.size < len(names) + 1:
        raise InputError(
            y_name,
            f"{y.size} points",
            f"need at least {len(names) + 1} points to fit "
            f"{len(names)} constant(s) ({', '.join(names)}) and judge the fit",
        )
    _require_spread(y, y_name, ", ".join(names))
    p0 = np.array([float(start[n]) for n in names])
    lo = np.array([(bounds or {}).get(n, (-np.inf, np.inf))[0] for n in names], dtype=float)
    hi = np.array([(bounds or {}).get(n, (-np.inf, np.inf))[1] for n in names], dtype=float)
    p0 = np.clip(p0, np.where(np.isfinite(lo), lo, -np.inf), np.where(np.isfinite(hi), hi, np.inf))
    scale = np.where(np.abs(p0) > 0, np.abs(p0), 1.0)

    def resid(p: FloatArray) -> FloatArray:
        out: FloatArray = np.asarray(model(dict(zip(names, (float(v) for v in p)))), dtype=float).ravel() - y
        if not np.all(np.isfinite(out)):
            fixed: FloatArray = np.where(np.isfinite(out), out, 1e6 * (np.max(np.abs(y)) + 1.0))
            return fixed
        return out

    try:
        r = least_squares(resid, p0, x_scale=scale, bounds=(lo, hi), method="trf", max_nfev=200 * (len(names) + 1))
    except ValueError as exc:
        raise InfeasibleError(
            f"the least-squares fit of {', '.join(names)} failed ({exc})", constraint="convergence"
        ) from None
    if r.status <= 0:
        raise InfeasibleError(
            f"the least-squares fit of {', '.join(names)} did not converge ({r.message})", constraint="convergence"
        )
    params = {n: float(v) for n, v in zip(names, r.x)}
    residuals = -np.asarray(r.fun, dtype=float)
    dof = y.size - len(names)
    jac = np.asarray(r.jac, dtype=float)
    colnorm = np.linalg.norm(jac * scale, axis=0)
    dead = [n for n, c in zip(names, colnorm) if c <= 1e-9 * max(float(np.max(colnorm)), 1e-300)]
    cov, cond = _covariance(jac, residuals, dof)
    if dead or cov is None:
        which = dead or names
        raise InfeasibleError(
            f"the data do not determine {', '.join(which)} (condition number {cond:.3g}): fit fewer "
            "constants (--fit NAME) or measure over a wider range of temperature and contraction",
            constraint="undetermined constants",
        )
    std = np.sqrt(np.maximum(np.diag(cov), 0.0))
    warnings = tuple(f"{n} is at its bound {v:g}" for n, v, a, b in zip(names, r.x, lo, hi) if v <= a or v >= b)
    return FitResult(
        "least_squares", params, {n: float(s) for n, s in zip(names, std)}, residuals, int(y.size), dof, cov, warnings
    )


__all__ = [
    "BOOTSTRAP_SAMPLES",
    "BOOTSTRAP_SEED",
    "FitResult",
    "INTERVAL_LEVEL",
    "bootstrap_gain_interval",
    "error_stats",
    "fit_least_squares",
    "fit_power_law",
    "fit_sigmoid",
    "gain_through_origin",
    "power_law",
    "sigmoid",
]
