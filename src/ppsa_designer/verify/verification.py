"""Compare a built robot's measurements with the model's predictions, and build the calibration
that brings the model onto them.

:func:`verify` takes a design, a validated :class:`~ppsa_designer.csvdata.Dataset` and an
optional starting calibration, predicts every measured point through :mod:`ppsa_designer.predict`,
and returns a :class:`Verification`: statistics for the kind of test, a pass or fail against a
tolerance, the per-row table, dense predicted curves for plots, and a new
:class:`~ppsa_designer.calibration.Calibration` (the starting one with this test's correction
composed onto it, so that corrections from several tests accumulate).

Per kind (tolerances in :data:`DEFAULT_TOLERANCES`, each with its reason):

``curvature``  RMSE, bias, the measured-to-predicted ratio (least-squares gain, bootstrap
               interval), the refitted sigmoid of measured curvature vs distance beside the
               sigmoid fitted to the prediction (the paper's "maximum about 1.4 x predicted"),
               the between-trial scatter. Correction: ``curvature_gain`` x= ratio.
``hit_test``   hit/miss agreement case by case, the measured success boundary (between the
               largest reached and the smallest missed offset) beside the predicted success
               radius, and with ``end_x_m,end_y_m`` the distance between measured and predicted
               ends of the actuated section (the paper's star markers). Correction:
               ``flux_scale``, only when the predicted radius falls outside the measured bracket,
               solved so that the predicted radius sits in the bracket's middle (the choice
               constants.py makes for the lamp's angular exponent).
``contraction`` RMSE, bias, ratio; the sigmoid refitted to contraction vs flux (distance data are
               converted with the model's lamp, as the paper did). Correction: ``contraction_fit``.
``response_time`` RMSE, bias, rms relative error, ratio (here the mean of measured / predicted, as
               times span orders of magnitude). Correction: ``response_time_scale`` x= ratio.

Everything is a pure function of its inputs; the bootstrap uses a fixed seed.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, ParamSpec, Protocol, TypeVar

import numpy as np

from ppsa_designer.errors import InfeasibleError, InputError
from ppsa_designer.model.calibration import IDENTITY, Calibration
from ppsa_designer.types import ArrayLike, BoolArray, FloatArray, FloatLike
from ppsa_designer.verify import fitting
from ppsa_designer.verify.csvdata import VERIFY_KINDS, Dataset

if TYPE_CHECKING:
    from ppsa_designer.model.design import Design
    from ppsa_designer.sim.predict import HitTestResult

_P = ParamSpec("_P")
_T = TypeVar("_T")

SCHEMA = "ppsa-verification/1"

#: Default pass/fail tolerances, by kind: (metric name, value, reason).
DEFAULT_TOLERANCES: Mapping[str, tuple[str, float, str]] = {
    "curvature": (
        "rmse_per_m",
        1.0,
        "twice the paper's mean between-trial standard deviation of 0.5 1/m (Sec. Results), "
        "so a model as good as the test's repeatability passes and the paper's own model "
        "(saturation 5.3 vs 7 1/m) fails",
    ),
    "hit_test": (
        "endpoint_error_max_m",
        0.15,
        "just above the paper's worst star-marker error of 0.13 m (Sec. Light-seeking "
        "Behavior; errors 0.01, 0.13, 0.04, 0.11 m); every hit/miss must also agree (--min-agreement)",
    ),
    "contraction": (
        "rmse",
        0.02,
        "about 10 % of the paper's plateau contraction of 0.206; the paper gives no "
        "repeatability for its contraction test",
    ),
    "response_time": (
        "rms_relative_error",
        0.3,
        "30 %; the paper reports single response times (95 s, 90 s) with no "
        "repeatability, and a lumped thermal model is not expected to do better",
    ),
}
#: CHOICE: the fraction of hit-test cases whose hit/miss the model must get right to pass (the
#: paper's model got all four of its cases right).
DEFAULT_MIN_AGREEMENT = 1.0
#: Points on each dense predicted curve drawn in the report (CHOICE: smooth at print size).
CURVE_POINTS = 61
#: CHOICE: the range searched for a hit-test flux_scale, [-]: a lamp 20 x weaker to 20 x stronger.
FLUX_SCALE_RANGE = (0.05, 20.0)
#: CHOICE: when every case reached (or every case missed), the measured boundary is one-sided; the
#: correction then moves the predicted radius 5 % beyond the last reached (or first missed) offset.
ONE_SIDED_MARGIN = 0.05


def _kind_group(kind: str) -> str:
    return "contraction" if kind.startswith("contraction") else kind


@dataclass(frozen=True)
class Verification:
    """The outcome of comparing one data file with the model (see the module docstring)."""

    kind: str
    design_name: str
    source: str
    summary: Mapping[str, Any]
    rows: tuple[Mapping[str, Any], ...]
    curves: Mapping[str, Mapping[str, Any]]
    calibration: Calibration
    base_calibration: Calibration
    notes: tuple[str, ...] = ()
    comments: tuple[str, ...] = ()
    units: Mapping[str, str] = field(default_factory=dict)

    @property
    def passed(self) -> bool:
        return bool(self.summary["pass"])

    def to_dict(self) -> dict[str, Any]:
        """The content of verification.json: schema, summary, notes, data comments and the table."""
        out = {
            "schema": SCHEMA,
            **self.summary,
            "data": self.source,
            "design": self.design_name,
            "calibration_in": self.base_calibration.to_dict(),
            "notes": list(self.notes),
            "data_comments": list(self.comments),
            "rows": [dict(r) for r in self.rows],
        }
        return out


# ---- helpers ---------------------------------------------------------------------------------

#: The predict functions that take a contraction model (``model="physics"|"paper"``).
_MODEL_FUNCTIONS = (
    "curvature",
    "curvature_paper_circle",
    "hit_test",
    "success_radius",
    "contraction_at_flux",
    "contraction_at_distance",
)


class Predictor(Protocol):
    """What :func:`verify` calls: the functions of :mod:`ppsa_designer.sim.predict` (the default) with
    these arguments; tests pass a stand-in."""

    def curvature(
        self, design: Design, distance_m: ArrayLike, /, *, calibration: Calibration | None = None
    ) -> FloatLike: ...

    def curvature_paper_circle(
        self, design: Design, distance_m: ArrayLike, /, *, calibration: Calibration | None = None
    ) -> FloatLike: ...

    def hit_test(
        self, design: Design, offsets_m: ArrayLike, /, *, calibration: Calibration | None = None
    ) -> HitTestResult: ...

    def success_radius(self, design: Design, /, *, calibration: Calibration | None = None) -> float: ...

    def flux_at_distance(self, distance_m: ArrayLike, /, *, calibration: Calibration | None = None) -> FloatLike: ...

    def contraction_at_flux(
        self, design: Design, flux_w_m2: ArrayLike, /, *, calibration: Calibration | None = None
    ) -> FloatLike: ...

    def contraction_at_distance(
        self, design: Design, distance_m: ArrayLike, /, *, calibration: Calibration | None = None
    ) -> FloatLike: ...

    def response_time(
        self, design: Design, distance_m: ArrayLike, /, *, calibration: Calibration | None = None
    ) -> FloatLike: ...


class _WithModel:
    """A predictor whose model-dependent functions are called with a fixed ``model=``."""

    def __init__(self, predictor: Predictor, model: str) -> None:
        self._predictor = predictor
        self._model = model

    def __getattr__(self, name: str) -> Any:  # the predictor's function, as Predictor declares it
        fn = getattr(self._predictor, name)
        if name in _MODEL_FUNCTIONS:
            return functools.partial(fn, model=self._model)
        return fn


def _predictor(predictor: Predictor | None) -> Predictor:
    if predictor is not None:
        return predictor
    from ppsa_designer.sim import predict

    return predict


def _arr(values: ArrayLike, n: int | None = None) -> FloatArray:
    a = np.asarray(values, dtype=float)
    if n is not None:
        a = np.broadcast_to(a, (n,) + a.shape[1:]) if a.ndim == 0 else a
    return a


def _check_predictions(pred: FloatArray, ds: Dataset, xcol: str) -> None:
    bad = np.flatnonzero(~np.isfinite(pred))
    if bad.size:
        i = int(bad[0])
        raise InfeasibleError(
            f"the model gives no prediction at {xcol} = {ds[xcol][i]:g} ({ds.source}, line "
            f"{ds.line_of(i)}); {bad.size} row(s) are outside what the model covers",
            constraint="prediction range",
        )


def _grid(x: FloatArray) -> FloatArray:
    lo, hi = float(np.min(x)), float(np.max(x))
    if hi <= lo:
        lo, hi = lo * 0.8, hi * 1.2 if hi > 0 else 1.0
    return np.linspace(lo, hi, CURVE_POINTS)


def _try_fit(notes: list[str], label: str, fn: Callable[_P, _T], *args: _P.args, **kwargs: _P.kwargs) -> _T | None:
    try:
        return fn(*args, **kwargs)
    except (InputError, InfeasibleError) as exc:
        notes.append(f"{label}: not fitted ({exc})")
        return None


def _source(ds: Dataset, design: Design, base: Calibration, extra: Mapping[str, Any] | None = None) -> dict[str, Any]:
    src: dict[str, Any] = {
        "command": "ppsa-design verify",
        "kind": ds.kind,
        "data": ds.source,
        "design": design.name,
        "n": ds.n,
    }
    if extra:
        src.update(extra)
    if base.source is not None:
        src["based_on"] = base.source
    return src


def _ratio_block(measured: ArrayLike, predicted: ArrayLike, notes: list[str]) -> dict[str, Any]:
    try:
        gain = fitting.gain_through_origin(measured, predicted)
    except InfeasibleError as exc:
        notes.append(str(exc))
        return {"ratio_measured_to_predicted": None, "ratio_interval": None}
    ci = fitting.bootstrap_gain_interval(measured, predicted)
    if ci is None:
        notes.append("ratio interval: fewer than 3 rows, no bootstrap")
    return {
        "ratio_measured_to_predicted": gain,
        "ratio_interval": list(ci) if ci else None,
        "ratio_interval_level": fitting.INTERVAL_LEVEL,
        "ratio_bootstrap_samples": fitting.BOOTSTRAP_SAMPLES,
        "ratio_bootstrap_seed": fitting.BOOTSTRAP_SEED,
    }


def _tolerance(kind: str, tolerance: float | None) -> dict[str, Any]:
    metric, default, reason = DEFAULT_TOLERANCES[_kind_group(kind)]
    if tolerance is None:
        return {"metric": metric, "value": default, "source": reason}
    if not (isinstance(tolerance, (int, float)) and math.isfinite(tolerance) and tolerance > 0):
        raise InputError("tolerance", tolerance, f"must be a positive number ({metric})")
    return {"metric": metric, "value": float(tolerance), "source": "user (--tolerance)"}


def _between_trial_std(x: FloatArray, y: FloatArray) -> float | None:
    """Mean over distances measured more than once of the sample std of the response (paper: 0.5 1/m)."""
    stds = []
    for v in np.unique(x):
        sel = y[x == v]
        if sel.size >= 2:
            stds.append(float(np.std(sel, ddof=1)))
    return float(np.mean(stds)) if stds else None


# ---- per kind ------------------------------------------------------------------------------

#: How a curvature CSV's values were measured: a comment line ``# curvature_method: <name>``.
#: "paper_circle" (default): a circle through the lit-side PPSA centres, as the paper measured;
#: "centreline": the curvature of the spine's centreline.
CURVATURE_METHODS = ("paper_circle", "centreline")


def curvature_method(ds: Dataset) -> str:
    """The measurement method a curvature dataset declares (CURVATURE_METHODS; default the paper's)."""
    for c in ds.comments:
        key, sep, value = c.partition(":")
        if sep and key.strip() == "curvature_method":
            v = value.strip()
            if v not in CURVATURE_METHODS:
                raise InputError(
                    "curvature_method", v, "must be one of " + ", ".join(CURVATURE_METHODS), where=ds.source
                )
            return v
    return "paper_circle"


def _errors(st: Mapping[str, float], suffix: str = "") -> dict[str, float]:
    """The error statistics of a comparison (fitting.error_stats) under the summary's names."""
    return {f"{k}{suffix}": st[k] for k in ("rmse", "bias", "mae", "max_abs_error")}


def _rows(ds: Dataset, columns: Sequence[tuple[str, Any, Callable[[Any], Any]]]) -> tuple[dict[str, Any], ...]:
    """One dict per measured row: its CSV line, then each (name, values, type) column in order
    (a column whose values are None is left out)."""
    cols = [(name, values, kind) for name, values, kind in columns if values is not None]
    return tuple({"line": ds.line_of(i), **{n: kind(v[i]) for n, v, kind in cols}} for i in range(ds.n))


def _result(
    kind: str,
    design: Design,
    ds: Dataset,
    parts: tuple[dict[str, Any], tuple[dict[str, Any], ...], dict[str, Any]],
    cal: Calibration,
    base: Calibration,
    notes: list[str],
    axes: tuple[str, str],
) -> Verification:
    """The Verification of one dataset: ``parts`` = (summary, rows, curves)."""
    summary, rows, curves = parts
    return Verification(
        kind, design.name, ds.source, summary, rows, curves, cal, base, tuple(notes), ds.comments, dict(zip("xy", axes))
    )


def _scaled(
    base: Calibration, ds: Dataset, design: Design, name: str, gain: float | None, notes: list[str] | None = None
) -> Calibration:
    """``base`` with the gain field ``name`` multiplied by a positive measured-to-predicted ``gain``
    (unchanged otherwise, with a note when ``notes`` is given)."""
    if gain is not None and gain > 0:
        return dataclasses.replace(
            base, **{name: getattr(base, name) * gain}, source=_source(ds, design, base, {"correction": name})
        )
    if notes is not None:
        notes.append(f"{name} unchanged: no positive measured-to-predicted ratio")
    return base


def _fit_if_varies(notes: list[str], label: str, x: FloatArray, y: FloatArray, x_name: str, y_name: str) -> Any:
    """A sigmoid fitted to (x, y), or None when y is constant (a prediction with nothing to fit)."""
    if not np.ptp(y) > 0:
        return None
    return _try_fit(notes, label, fitting.fit_sigmoid, x, y, x_name=x_name, y_name=y_name)


def _verify_curvature(
    design: Design, ds: Dataset, base: Calibration, tol: dict[str, Any], pr: Predictor
) -> Verification:
    notes: list[str] = []
    d = ds["distance_m"]
    k = ds["curvature_per_m"]
    method = curvature_method(ds)
    if method == "paper_circle":
        curvature = pr.curvature_paper_circle
        notes.append(
            "curvature compared as the paper measured it: the circle through the lit-side PPSA centres "
            "(a comment '# curvature_method: centreline' compares the centreline instead)"
        )
    else:
        curvature = pr.curvature
        notes.append("curvature compared on the centreline ('# curvature_method: centreline')")
    p = _arr(curvature(design, d, calibration=base))
    _check_predictions(p, ds, "distance_m")
    st = fitting.error_stats(k, p)
    ratio = _ratio_block(k, p, notes)
    xg = _grid(d)
    pg = _arr(curvature(design, xg, calibration=base))
    fit_m = _try_fit(
        notes,
        "sigmoid of the measured curvature",
        fitting.fit_sigmoid,
        d,
        k,
        x_name="distance_m",
        y_name="curvature_per_m",
    )
    fit_p = _fit_if_varies(
        notes, "sigmoid of the predicted curvature", xg, pg, "distance_m", "predicted curvature_per_m"
    )
    sat_ratio = (fit_m.params["c1"] / fit_p.params["c1"]) if (fit_m and fit_p and fit_p.params["c1"] != 0) else None
    cal = _scaled(base, ds, design, "curvature_gain", ratio["ratio_measured_to_predicted"], notes)
    p_after = _arr(curvature(design, d, calibration=cal))
    pg_after = _arr(curvature(design, xg, calibration=cal))
    summary = {
        "kind": "curvature",
        "n": ds.n,
        "curvature_method": method,
        **_errors(st, "_per_m"),
        **ratio,
        "between_trial_std_per_m": _between_trial_std(d, k),
        "refit_measured": fit_m.summary() if fit_m else None,
        "refit_predicted": fit_p.summary() if fit_p else None,
        "saturation_measured_per_m": fit_m.params["c1"] if fit_m else None,
        "saturation_predicted_per_m": fit_p.params["c1"] if fit_p else None,
        "saturation_ratio": sat_ratio,
        "tolerance": tol,
        "pass": bool(st["rmse"] <= tol["value"]),
        "rmse_after_calibration_per_m": fitting.error_stats(k, p_after)["rmse"],
        "correction": {"curvature_gain": cal.curvature_gain},
    }
    rows = _rows(
        ds,
        [
            ("distance_m", d, float),
            ("trial", ds["trial"] if ds.has("trial") else None, int),
            ("curvature_per_m", k, float),
            ("predicted_per_m", p, float),
            ("error_per_m", k - p, float),
            ("calibrated_per_m", p_after, float),
        ],
    )
    curves = {"predicted": {"x": xg, "y": pg}, "calibrated": {"x": xg, "y": pg_after}}
    if fit_m:
        curves["refit_measured"] = {"x": xg, "y": fitting.sigmoid(xg, **fit_m.params)}
    return _result(
        "curvature", design, ds, (summary, rows, curves), cal, base, notes, ("distance_m", "curvature_per_m")
    )


def _measured_boundary(off: FloatArray, reached: BoolArray) -> dict[str, Any]:
    """The success boundary the hit test shows [m]: bracket, estimate, whether it is clean."""
    r_max = float(np.max(off[reached])) if np.any(reached) else None
    m_min = float(np.min(off[~reached])) if np.any(~reached) else None
    if r_max is not None and m_min is not None and r_max < m_min:
        return {
            "reached_max_m": r_max,
            "missed_min_m": m_min,
            "estimate_m": 0.5 * (r_max + m_min),
            "consistent": True,
            "misclassified": 0,
        }
    if r_max is None or m_min is None:
        return {
            "reached_max_m": r_max,
            "missed_min_m": m_min,
            "estimate_m": None,
            "consistent": True,
            "misclassified": 0,
        }
    # overlapping outcomes: the threshold that misclassifies the fewest cases (mid-interval)
    xs = np.unique(off)
    cuts = np.concatenate([[xs[0] - 1e-9], 0.5 * (xs[1:] + xs[:-1]), [xs[-1] + 1e-9]])
    errors = np.array([np.sum(reached & (off > c)) + np.sum(~reached & (off < c)) for c in cuts])
    best = np.flatnonzero(errors == errors.min())
    estimate = float(np.median(cuts[best]))
    return {
        "reached_max_m": r_max,
        "missed_min_m": m_min,
        "estimate_m": estimate,
        "consistent": False,
        "misclassified": int(errors.min()),
    }


def _solve_flux_scale(
    pr: Predictor, design: Design, base: Calibration, target: float, notes: list[str]
) -> float | None:
    from scipy.optimize import brentq

    def radius(log_s: float) -> float:
        cal = dataclasses.replace(base, flux_scale=base.flux_scale * math.exp(log_s))
        return float(pr.success_radius(design, calibration=cal)) - target

    a, b = math.log(FLUX_SCALE_RANGE[0]), math.log(FLUX_SCALE_RANGE[1])
    fa, fb = radius(a), radius(b)
    if not (math.isfinite(fa) and math.isfinite(fb)) or fa * fb > 0:
        notes.append(
            f"no flux_scale in [{FLUX_SCALE_RANGE[0]:g}, {FLUX_SCALE_RANGE[1]:g}] puts the predicted success "
            f"radius at {target:.3f} m; flux_scale unchanged"
        )
        return None
    return math.exp(brentq(radius, a, b, xtol=1e-3))


def _hit_test_calibration(
    pr: Predictor,
    design: Design,
    ds: Dataset,
    base: Calibration,
    radius: float,
    bnd: dict[str, Any],
    notes: list[str],
) -> tuple[bool, Calibration]:
    """Whether the predicted success radius lies inside the measured bracket, and the calibration:
    ``base``, or its flux_scale solved so that the radius lands on the measured boundary (one-sided
    data: ONE_SIDED_MARGIN beyond the outermost case)."""
    lo = bnd["reached_max_m"] if bnd["consistent"] else bnd["estimate_m"]
    hi = bnd["missed_min_m"] if bnd["consistent"] else bnd["estimate_m"]
    inside = (lo is None or radius > lo) and (hi is None or radius < hi)
    target = None
    if not inside:
        if bnd["estimate_m"] is not None:
            target = bnd["estimate_m"]
        elif hi is None:  # every case reached, the model says some miss
            target = lo * (1.0 + ONE_SIDED_MARGIN)
        else:  # every case missed, the model says some reach
            target = hi * (1.0 - ONE_SIDED_MARGIN)
    scale = _solve_flux_scale(pr, design, base, target, notes) if target is not None else None
    if scale is None:
        if target is None:
            notes.append("the predicted success radius lies within the measured bracket: flux_scale unchanged")
        return inside, base
    return inside, dataclasses.replace(
        base,
        flux_scale=base.flux_scale * scale,
        source=_source(ds, design, base, {"correction": "flux_scale", "target_success_radius_m": target}),
    )


def _endpoint_errors(ds: Dataset, end_pred: FloatArray, summary: dict[str, Any]) -> FloatArray | None:
    """Distance [m] from each measured end point (end_x_m, end_y_m) to the predicted one, with its
    mean, max and rms added to ``summary``; None when the CSV has no end points."""
    if not ds.has("end_x_m"):
        return None
    end_err: FloatArray = np.hypot(*(np.column_stack([ds["end_x_m"], ds["end_y_m"]]) - end_pred).T)
    summary.update(
        {
            "endpoint_error_mean_m": float(np.mean(end_err)),
            "endpoint_error_max_m": float(np.max(end_err)),
            "endpoint_error_rms_m": float(np.sqrt(np.mean(end_err**2))),
        }
    )
    return end_err


def _verify_hit_test(
    design: Design, ds: Dataset, base: Calibration, tol: dict[str, Any], min_agreement: float, pr: Predictor
) -> Verification:
    notes: list[str] = []
    off = ds["offset_m"]
    reached = ds["reached"]
    res = pr.hit_test(design, off, calibration=base)
    p_reached = np.asarray(res["reached"], dtype=bool)
    agree = p_reached == reached
    radius = float(pr.success_radius(design, calibration=base))
    bnd = _measured_boundary(off, reached)
    if not bnd["consistent"]:
        notes.append(
            f"the outcomes overlap (a reached offset of {bnd['reached_max_m']:g} m beyond a missed one of "
            f"{bnd['missed_min_m']:g} m): the boundary is the threshold that misclassifies fewest cases "
            f"({bnd['misclassified']})"
        )
    inside, cal = _hit_test_calibration(pr, design, ds, base, radius, bnd, notes)
    summary: dict[str, Any] = {
        "kind": "hit_test",
        "n": ds.n,
        "n_agree": int(np.sum(agree)),
        "agreement": float(np.mean(agree)),
        "predicted_success_radius_m": radius,
        "measured_reached_max_m": bnd["reached_max_m"],
        "measured_missed_min_m": bnd["missed_min_m"],
        "measured_boundary_m": bnd["estimate_m"],
        "boundary_consistent": bnd["consistent"],
        "predicted_radius_in_bracket": bool(inside),
    }
    end_pred = np.asarray(res["end_m"], dtype=float).reshape(-1, 2)
    end_err = _endpoint_errors(ds, end_pred, summary)
    ok = summary["agreement"] >= min_agreement - 1e-12
    if end_err is not None:
        ok = ok and summary["endpoint_error_max_m"] <= tol["value"]
    else:
        notes.append("no end_x_m,end_y_m columns: pass/fail on hit/miss agreement only")
    res_after = pr.hit_test(design, off, calibration=cal) if cal is not base else res
    reached_after = np.asarray(res_after["reached"], dtype=bool)
    summary.update(
        {
            "tolerance": tol,
            "min_agreement": float(min_agreement),
            "pass": bool(ok),
            "success_radius_after_calibration_m": float(pr.success_radius(design, calibration=cal))
            if cal is not base
            else radius,
            "agreement_after_calibration": float(np.mean(reached_after == reached)),
            "correction": {"flux_scale": cal.flux_scale},
        }
    )
    has_end = end_err is not None
    rows = _rows(
        ds,
        [
            ("offset_m", off, float),
            ("reached", reached, bool),
            ("predicted_reached", p_reached, bool),
            ("agree", agree, bool),
            ("predicted_end_x_m", end_pred[:, 0], float),
            ("predicted_end_y_m", end_pred[:, 1], float),
            ("end_x_m", ds["end_x_m"] if has_end else None, float),
            ("end_y_m", ds["end_y_m"] if has_end else None, float),
            ("endpoint_error_m", end_err, float),
        ],
    )
    tip = np.asarray(res["tip_m"], float).reshape(-1, 2)
    curves = {
        "predicted_end": {"x": end_pred[:, 0], "y": end_pred[:, 1]},
        "predicted_tip": {"x": tip[:, 0], "y": tip[:, 1]},
    }
    return _result("hit_test", design, ds, (summary, rows, curves), cal, base, notes, ("offset_m", "reached"))


def _contraction_fit(base: Calibration, ds: Dataset, design: Design, fit_q: Any, notes: list[str]) -> Calibration:
    """``base`` with the sigmoid refitted to the measured contraction vs flux, when it rises with flux
    to a contraction below 1 (unchanged otherwise, with the reason in ``notes``)."""
    if fit_q is None:
        notes.append("contraction_fit unchanged: no sigmoid could be fitted to these data")
        return base
    c = fit_q.params
    if c["c2"] > 0 and 0 < c["c1"] < 1:
        return dataclasses.replace(
            base,
            contraction_fit={"c1": c["c1"], "c2": c["c2"], "c3": c["c3"]},
            source=_source(ds, design, base, {"correction": "contraction_fit"}),
        )
    notes.append(
        f"contraction_fit unchanged: the refitted sigmoid (c1 = {c['c1']:.3g}, c2 = {c['c2']:.3g}) "
        "does not rise with flux to a contraction below 1"
    )
    return base


def _verify_contraction(
    design: Design, ds: Dataset, base: Calibration, tol: dict[str, Any], pr: Predictor
) -> Verification:
    notes: list[str] = []
    xcol = "flux_w_m2" if ds.kind == "contraction_flux" else "distance_m"
    by_flux = xcol == "flux_w_m2"
    x = ds[xcol]
    g = ds["contraction"]
    predict_fn = pr.contraction_at_flux if by_flux else pr.contraction_at_distance
    p = _arr(predict_fn(design, x, calibration=base))
    _check_predictions(p, ds, xcol)
    st = fitting.error_stats(g, p)
    ratio = _ratio_block(g, p, notes)
    q = x if by_flux else _arr(pr.flux_at_distance(x, calibration=base))
    fit_q = _try_fit(
        notes, "sigmoid of contraction vs flux", fitting.fit_sigmoid, q, g, x_name="flux_w_m2", y_name="contraction"
    )
    fit_x = None
    if not by_flux:
        fit_x = _try_fit(
            notes,
            "sigmoid of contraction vs distance",
            fitting.fit_sigmoid,
            x,
            g,
            x_name="distance_m",
            y_name="contraction",
        )
    xg = _grid(x)
    pg = _arr(predict_fn(design, xg, calibration=base))
    qg = xg if by_flux else _arr(pr.flux_at_distance(xg, calibration=base))
    fit_p = _fit_if_varies(
        notes, "sigmoid of the predicted contraction vs flux", qg, pg, "flux_w_m2", "predicted contraction"
    )
    cal = _contraction_fit(base, ds, design, fit_q, notes)
    p_after = _arr(predict_fn(design, x, calibration=cal))
    pg_after = _arr(predict_fn(design, xg, calibration=cal))
    summary = {
        "kind": "contraction",
        "x_column": xcol,
        "n": ds.n,
        **_errors(st),
        **ratio,
        "between_trial_std": _between_trial_std(x, g),
        "refit_measured": fit_q.summary() if fit_q else None,
        "refit_measured_vs_distance": fit_x.summary() if fit_x else None,
        "refit_predicted": fit_p.summary() if fit_p else None,
        "tolerance": tol,
        "pass": bool(st["rmse"] <= tol["value"]),
        "rmse_after_calibration": fitting.error_stats(g, p_after)["rmse"],
        "correction": {"contraction_fit": dict(cal.contraction_fit) if cal.contraction_fit else None},
    }
    rows = _rows(
        ds,
        [
            (xcol, x, float),
            ("flux_w_m2", None if by_flux else q, float),
            ("contraction", g, float),
            ("predicted", p, float),
            ("error", g - p, float),
            ("calibrated", p_after, float),
        ],
    )
    curves = {"predicted": {"x": xg, "y": pg}, "calibrated": {"x": xg, "y": pg_after}}
    if fit_q is not None:
        curves["refit_measured"] = {"x": xg, "y": fitting.sigmoid(qg, **fit_q.params)}
    return _result(ds.kind, design, ds, (summary, rows, curves), cal, base, notes, (xcol, "contraction"))


def _verify_response_time(
    design: Design, ds: Dataset, base: Calibration, tol: dict[str, Any], pr: Predictor
) -> Verification:
    notes: list[str] = []
    d = ds["distance_m"]
    t = ds["response_time_s"]
    p = _arr(pr.response_time(design, d, calibration=base))
    _check_predictions(p, ds, "distance_m")
    st = fitting.error_stats(t, p)
    rel = (t - p) / p
    # CHOICE: response times span orders of magnitude with distance, so the ratio (and the scale the
    # calibration applies) weights every row alike: the mean of measured / predicted, i.e. the gain
    # that minimises the rms *relative* error, with its bootstrap interval.
    ratio = _ratio_block(t / p, np.ones_like(p), notes)
    cal = _scaled(base, ds, design, "response_time_scale", ratio["ratio_measured_to_predicted"])
    xg = _grid(d)
    pg = _arr(pr.response_time(design, xg, calibration=base))
    p_after = _arr(pr.response_time(design, d, calibration=cal))
    pg_after = _arr(pr.response_time(design, xg, calibration=cal))
    rms_rel = float(np.sqrt(np.mean(rel**2)))
    summary = {
        "kind": "response_time",
        "n": ds.n,
        **_errors(st, "_s"),
        "rms_relative_error": rms_rel,
        **ratio,
        "tolerance": tol,
        "pass": bool(rms_rel <= tol["value"]),
        "rmse_after_calibration_s": fitting.error_stats(t, p_after)["rmse"],
        "rms_relative_error_after_calibration": float(np.sqrt(np.mean(((t - p_after) / p_after) ** 2))),
        "correction": {"response_time_scale": cal.response_time_scale},
    }
    rows = _rows(
        ds,
        [
            ("distance_m", d, float),
            ("response_time_s", t, float),
            ("predicted_s", p, float),
            ("error_s", t - p, float),
            ("relative_error", rel, float),
            ("calibrated_s", p_after, float),
        ],
    )
    curves = {"predicted": {"x": xg, "y": pg}, "calibrated": {"x": xg, "y": pg_after}}
    return _result(
        "response_time", design, ds, (summary, rows, curves), cal, base, notes, ("distance_m", "response_time_s")
    )


def verify(
    design: Design,
    dataset: Dataset,
    *,
    calibration: Calibration | None = None,
    tolerance: float | None = None,
    min_agreement: float = DEFAULT_MIN_AGREEMENT,
    model: str | None = None,
    predictor: Predictor | None = None,
) -> Verification:
    """Compare ``dataset`` with the model's predictions for ``design``.

    Parameters
    ----------
    design : Design
    dataset : Dataset     one of :data:`~ppsa_designer.csvdata.VERIFY_KINDS`.
    calibration : Calibration, optional   applied to every prediction (default: identity); the
                          returned calibration composes this test's correction onto it.
    tolerance : float, optional   pass/fail threshold of the kind's metric, in its unit
                          (see :data:`DEFAULT_TOLERANCES`).
    min_agreement : float   hit test: fraction of cases whose hit/miss must agree [-].
    model : {"physics", "paper"}, optional   the contraction model of the prediction (default: the
                          predictor's own default, "physics").
    predictor : module-like, optional   what provides ``curvature``, ``hit_test``,
                          ``success_radius``, ``flux_at_distance``, ``contraction_at_flux``,
                          ``contraction_at_distance`` and ``response_time`` with the signatures of
                          :mod:`ppsa_designer.predict` (the default); tests pass a stand-in.
    """
    if dataset.kind not in VERIFY_KINDS:
        raise InputError("data", dataset.source, f"is a {dataset.kind} file; verify reads: {', '.join(VERIFY_KINDS)}")
    if not (0.0 <= min_agreement <= 1.0):
        raise InputError("min_agreement", min_agreement, "must be between 0 and 1")
    base = calibration if calibration is not None else IDENTITY
    tol = _tolerance(dataset.kind, tolerance)
    pr = _predictor(predictor)
    if model is not None:
        pr = _WithModel(pr, model)
    if dataset.kind == "curvature":
        out = _verify_curvature(design, dataset, base, tol, pr)
    elif dataset.kind == "hit_test":
        out = _verify_hit_test(design, dataset, base, tol, min_agreement, pr)
    elif dataset.kind.startswith("contraction"):
        out = _verify_contraction(design, dataset, base, tol, pr)
    else:
        out = _verify_response_time(design, dataset, base, tol, pr)
    if model is not None:
        out = dataclasses.replace(out, summary={**out.summary, "model": model})
    return out


__all__ = ["DEFAULT_MIN_AGREEMENT", "DEFAULT_TOLERANCES", "SCHEMA", "Predictor", "Verification", "verify"]
