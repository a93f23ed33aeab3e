"""Calibrate workflows: fit the model's empirical constants from the paper's characterisation tests.

Each function reads a measurement CSV (:mod:`.csvdata`), fits (:mod:`.fitting`) and returns a
:class:`CalibrationResult`: the JSON result the command line prints, plus the files it would
write (a lamp profile, a calibration file). Writing them is the caller's choice.

- :func:`calibrate_plate`: the lamp's flux law Q = c1 / x^c2 from black-plate temperatures
  (the paper's Fig. 3A), through the plate's energy balance (physics.heat.plate_flux).
- :func:`calibrate_contraction`: the sigmoid gamma = c1 / (1 + exp(-c2 (Q - c3))) (Fig. 3D).
- :func:`calibrate_force`: the pouch model's Mylar correction constants from force vs
  contraction at controlled temperatures (the temperature-box test).
- :func:`calibrate_absorptance`: the heat balance's one thermal constant, the disc's effective
  absorptance (bounded to (0, 1]), from contraction vs flux or distance at the design load.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ppsa_designer.constants import LAMP_ANGULAR_EXPONENT, PLATE_LENGTH, ZERO_CELSIUS
from ppsa_designer.errors import InfeasibleError, InputError, PPSAError
from ppsa_designer.io.jsonfmt import dumps
from ppsa_designer.model.calibration import Calibration
from ppsa_designer.model.design import Design
from ppsa_designer.physics import heat, pouch
from ppsa_designer.physics.light import LAMP_PROFILE_SCHEMA, PAPER_IR, LampProfile
from ppsa_designer.types import FloatArray
from ppsa_designer.verify.csvdata import read_csv
from ppsa_designer.verify.fitting import FitResult, error_stats, fit_least_squares, fit_power_law, fit_sigmoid

__all__ = [
    "CalibrationResult",
    "PLATE_FORMS",
    "calibrate_absorptance",
    "calibrate_contraction",
    "calibrate_force",
    "calibrate_plate",
    "default_force_fit",
]

#: The plate energy balances :func:`calibrate_plate` can use (physics.heat.plate_flux ``form``).
PLATE_FORMS = heat.PLATE_FORMS


@dataclass(frozen=True)
class CalibrationResult:
    """What a calibrate workflow found.

    result : the JSON-ready summary (fit parameters, their standard errors, residual rows)
    fit : the main fit
    calibration : a calibration file's dict (``ppsa-calibration/1``), and its file text
    lamp_profile : a ``ppsa-lamp/1`` profile (plate calibration only) and its file text, else None
    """

    result: dict[str, Any]
    fit: FitResult
    calibration: dict[str, Any]
    calibration_text: str
    lamp_profile: dict[str, Any] | None = None
    lamp_profile_text: str | None = None
    extra: dict[str, Any] = field(default_factory=dict)


def _plate_data(
    data: str | Path, form: str, emissivity: float, h: float | None, plate_length_m: float
) -> tuple[Any, FloatArray, FloatArray]:
    """The plate CSV after the options are checked: the dataset, plate and room temperatures [K]
    (InputError naming the option, or the first row whose plate is not above the room)."""
    if form not in PLATE_FORMS:
        raise InputError("form", form, "must be 'balance' or 'paper'")
    if not (0 < emissivity <= 1):
        raise InputError("emissivity", emissivity, "must be in (0, 1]")
    if h is not None and not (h > 0):
        raise InputError("h", h, "must be a positive convection coefficient in W/m^2/K")
    if not (plate_length_m > 0):
        raise InputError("plate_length_m", plate_length_m, "must be positive")
    ds = read_csv(data, expect=("plate",))
    t_plate = ds["plate_temp_c"] + ZERO_CELSIUS
    t_amb = ds["ambient_c"] + ZERO_CELSIUS
    cold = np.flatnonzero(t_plate <= t_amb)
    if cold.size:
        i = int(cold[0])
        raise InputError(
            "plate_temp_c",
            float(ds["plate_temp_c"][i]),
            f"must be above ambient_c ({ds['ambient_c'][i]:g}) for the plate to measure a flux",
            where=f"{ds.source}, line {ds.line_of(i)}",
        )
    return ds, t_plate, t_amb


def calibrate_plate(
    data: str | Path,
    *,
    form: str = "balance",
    emissivity: float = 1.0,
    h: float | None = None,
    plate_length_m: float = PLATE_LENGTH,
    name: str = "calibrated",
) -> CalibrationResult:
    """Fit the lamp's flux law Q = c1 / x^c2 [W/m^2, x in m] to plate temperatures at several distances.

    Parameters
    ----------
    data : path
        CSV with ``distance_m,plate_temp_c,ambient_c`` (a black plate with a thermocouple).
    form : {"balance", "paper"}
        Plate energy balance: absorbed = emitted + convected (default) or the paper's printed
        sigma T^4 - h (T - T_amb); the other form is fitted too, for comparison.
    emissivity : float
        Plate emissivity = absorptivity [-], in (0, 1]; the paper's plate is a blackbody (1).
    h : float, optional
        Fixed convection coefficient [W/m^2/K]; default the Churchill-Chu vertical plate.
    plate_length_m : float
        Plate height [m] for the convection correlation (the paper's: 16 mm).
    name : str
        Name stored in the lamp profile.

    Returns
    -------
    CalibrationResult
        With the lamp profile (``ppsa-lamp/1``) and a calibration carrying the ``flux_fit``.

    References
    ----------
    The paper's plate estimate, Sec. "Empirical Component" (its Fig. 3A fit: c1 = 81.922, c2 = 1.883);
    Churchill-Chu free convection (Bergman, Eq. 9.26). ``docs/model.md``, section 2.

    Examples
    --------
    >>> from importlib.resources import files
    >>> r = calibrate_plate(files("ppsa_designer.data.examples") / "plate.csv")  # synthetic, from the paper's fit
    >>> round(r.fit.params["c2"], 1), r.lamp_profile["schema"]
    (1.9, 'ppsa-lamp/1')
    """
    ds, t_plate, t_amb = _plate_data(data, form, emissivity, h, plate_length_m)
    fluxes = {
        f: np.asarray(
            heat.plate_flux(t_plate, t_amb, emissivity=emissivity, h=h, plate_length=plate_length_m, form=f),
            dtype=float,
        )
        for f in PLATE_FORMS
    }
    fit = fit_power_law(ds["distance_m"], fluxes[form])
    other = "paper" if form == "balance" else "balance"
    try:
        other_fit: dict[str, Any] = fit_power_law(ds["distance_m"], fluxes[other]).summary()
    except PPSAError as exc:  # the comparison is informative only
        other_fit = {"error": str(exc)}
    source = {
        "command": "ppsa-design calibrate plate",
        "data": ds.source,
        "form": form,
        "emissivity": emissivity,
        "h_w_m2_k": h,
        "plate_length_m": plate_length_m,
        "n": ds.n,
        "residual_rms_relative": fit.extra["residual_rms_relative"],
    }
    profile = {
        "schema": LAMP_PROFILE_SCHEMA,
        "name": name,
        "c1": fit.params["c1"],
        "c2": fit.params["c2"],
        "c1_std": fit.std["c1"],
        "c2_std": fit.std["c2"],
        "angular_exponent": LAMP_ANGULAR_EXPONENT,
        "source": source,
    }
    cal = Calibration(flux_fit={"c1": fit.params["c1"], "c2": fit.params["c2"]}, source=source).to_dict()
    cal["flux_fit"].update({"c1_std": fit.std["c1"], "c2_std": fit.std["c2"]})
    rows = [
        {
            "line": ln,
            "distance_m": float(x),
            "flux_w_m2": float(q),
            "fitted_w_m2": float(q - r),
            "flux_other_form_w_m2": float(qo),
        }
        for ln, x, q, r, qo in zip(ds.lines, ds["distance_m"], fluxes[form], fit.residuals, fluxes[other])
    ]
    result = {
        **fit.summary(),
        "form": form,
        "angular_exponent": LAMP_ANGULAR_EXPONENT,
        "other_form": other,
        "other_form_fit": other_fit,
        "rows": rows,
    }
    return CalibrationResult(
        result=result,
        fit=fit,
        calibration=cal,
        calibration_text=dumps(cal),
        lamp_profile=profile,
        lamp_profile_text=dumps(profile),
        extra={"n": ds.n, "other_form_fit": other_fit, "other": other},
    )


def calibrate_contraction(data: str | Path, *, lamp: LampProfile = PAPER_IR) -> CalibrationResult:
    """Fit the sigmoid gamma = c1 / (1 + exp(-c2 (Q - c3))) of contraction [-] vs flux [W/m^2].

    Parameters
    ----------
    data : path
        CSV with ``flux_w_m2,contraction`` or ``distance_m,contraction`` (a PPSA at its design
        load); distances are converted to flux with ``lamp``'s law, and a sigmoid in distance is
        fitted too (the paper's Fig. 3C form).
    lamp : LampProfile
        Lamp converting distance to flux (default the paper's fit).
    """
    ds = read_csv(data, expect=("contraction_flux", "contraction_distance"))
    g = ds["contraction"]
    vs_distance = None
    lamp_used = None
    if ds.kind == "contraction_distance":
        x = ds["distance_m"]
        q = lamp.c1 / x**lamp.c2
        lamp_used = {"name": lamp.name, "c1": lamp.c1, "c2": lamp.c2}
        vs_distance = fit_sigmoid(x, g, x_name="distance_m", y_name="contraction")
    else:
        q = ds["flux_w_m2"]
    fit = fit_sigmoid(q, g, x_name="flux_w_m2", y_name="contraction")
    c = fit.params
    if not (c["c2"] > 0 and 0 < c["c1"] < 1):
        raise InfeasibleError(
            f"the fitted sigmoid (c1 = {c['c1']:.3g}, c2 = {c['c2']:.3g} m^2/W) does not rise with "
            "flux to a contraction between 0 and 1; check the data",
            constraint="sigmoid shape",
        )
    source = {"command": "ppsa-design calibrate contraction", "data": ds.source, "n": ds.n, "lamp": lamp_used}
    calib = Calibration(contraction_fit={"c1": c["c1"], "c2": c["c2"], "c3": c["c3"]}, source=source)
    cal = calib.to_dict()
    rows = [
        {"line": ln, "flux_w_m2": float(qq), "contraction": float(gg), "fitted": float(gg - r)}
        for ln, qq, gg, r in zip(ds.lines, np.atleast_1d(q), g, fit.residuals)
    ]
    result = {
        **fit.summary(),
        "x_column": "flux_w_m2",
        "lamp": lamp_used,
        "vs_distance": vs_distance.summary() if vs_distance else None,
        "rows": rows,
    }
    return CalibrationResult(
        result=result,
        fit=fit,
        calibration=cal,
        calibration_text=calib.to_json(),
        extra={"n": ds.n, "vs_distance": vs_distance},
    )


def default_force_fit() -> list[str]:
    """The correction constants :func:`calibrate_force` fits by default.

    Force vs contraction at known temperatures determines the mechanical constants
    (pouch.MECHANICAL_CORRECTION_NAMES), but ``contraction_max`` acts as a step (zero force beyond
    it) that least squares cannot locate; it is fitted only when asked for, with data that
    straddle it.
    """
    return [n for n in pouch.MECHANICAL_CORRECTION_NAMES if n != "contraction_max"]


def calibrate_force(data: str | Path, design: Design, *, fit_names: Sequence[str] | None = None) -> CalibrationResult:
    """Fit the pouch model's Mylar correction constants to measured force [N] vs contraction [-].

    Parameters
    ----------
    data : path
        CSV with ``temperature_c,contraction,force_n`` (the temperature-controlled box test).
    design : Design
        The tested pouch's design.
    fit_names : sequence of str, optional
        Constants to fit (pouch.CORRECTION_NAMES); default :func:`default_force_fit`.
    """
    ds = read_csv(data, expect=("force",))
    names_all = tuple(pouch.CORRECTION_NAMES)
    defaults = {str(k): float(v) for k, v in pouch.resolve_correction().items()}
    chosen = list(dict.fromkeys(fit_names)) if fit_names else default_force_fit()
    for n in chosen:
        if n not in names_all:
            raise InputError("fit", n, "must be one of: " + ", ".join(names_all))
    t_k = ds["temperature_c"] + ZERO_CELSIUS
    gam = ds["contraction"]
    f_meas = ds["force_n"]
    fixed = {n: v for n, v in defaults.items() if n not in chosen}

    def model(params: dict[str, float]) -> FloatArray:
        return np.asarray(pouch.predict_force(t_k, gam, design, correction={**fixed, **params}), dtype=float)

    start = {n: defaults[n] for n in chosen}
    before = model(start)
    ranges = pouch.CORRECTION_RANGES
    fit = fit_least_squares(
        model,
        f_meas,
        start,
        y_name="force_n",
        bounds={n: (ranges[n][0], ranges[n][1]) for n in chosen if n in ranges} or None,
    )
    after = f_meas - fit.residuals
    source = {
        "command": "ppsa-design calibrate force",
        "data": ds.source,
        "design": design.name,
        "n": ds.n,
        "fitted": chosen,
    }
    calib = Calibration(pouch_correction=dict(fit.params), source=source)
    cal = calib.to_dict()
    rows = [
        {
            "line": ln,
            "temperature_c": float(t),
            "contraction": float(g),
            "force_n": float(fm),
            "model_default_n": float(b),
            "fitted_n": float(a),
        }
        for ln, t, g, fm, b, a in zip(ds.lines, ds["temperature_c"], gam, f_meas, before, after)
    ]
    before_stats = error_stats(f_meas, before)
    result = {
        "pouch_correction": dict(fit.params),
        "std": dict(fit.std),
        "fixed": fixed,
        "n": fit.n,
        "dof": fit.dof,
        "residual_rmse_n": fit.rmse,
        "residual_max_abs_n": fit.max_abs_residual,
        "default_rmse_n": before_stats["rmse"],
        "warnings": list(fit.warnings),
        "rows": rows,
    }
    return CalibrationResult(
        result=result,
        fit=fit,
        calibration=cal,
        calibration_text=calib.to_json(),
        extra={"n": ds.n, "chosen": chosen, "defaults": defaults, "before_rmse": before_stats["rmse"]},
    )


def calibrate_absorptance(data: str | Path, design: Design, *, lamp: LampProfile = PAPER_IR) -> CalibrationResult:
    """Fit the disc's effective absorptance [-] (``absorber_absorptance``, bounded to (0, 1]).

    The mechanical constants stay at their fitted values; least squares over the physics chain
    (physics.contraction.contraction_vs_flux) at the design's load and room. A fit at the bound 1
    means the data need more heat than the film and a black disc can absorb: the warning says so
    (missing physics, e.g. the paper's own data need 1.59 x; data/pouch_correction.json).

    Parameters
    ----------
    data : path
        CSV with ``flux_w_m2,contraction`` or ``distance_m,contraction`` (distances through ``lamp``).
    design : Design
        The tested PPSA's design.
    lamp : LampProfile
        Lamp converting distance to flux (default the paper's fit).
    """
    from ppsa_designer.physics import contraction

    ds = read_csv(data, expect=("contraction_flux", "contraction_distance"))
    g = ds["contraction"]
    q = lamp.c1 / ds["distance_m"] ** lamp.c2 if ds.kind == "contraction_distance" else ds["flux_w_m2"]
    defaults = {str(k): float(v) for k, v in pouch.resolve_correction().items()}
    fixed = {n: v for n, v in defaults.items() if n != "absorber_absorptance"}
    lo, hi, _ = pouch.CORRECTION_RANGES["absorber_absorptance"]

    def model(params: dict[str, float]) -> np.ndarray:
        return np.asarray(contraction.contraction_vs_flux(q, design, correction={**fixed, **params}), dtype=float)

    start = {"absorber_absorptance": min(defaults["absorber_absorptance"], 0.9)}
    before = model({"absorber_absorptance": defaults["absorber_absorptance"]})
    fit = fit_least_squares(model, g, start, y_name="contraction", bounds={"absorber_absorptance": (1e-3, hi)})
    alpha = float(fit.params["absorber_absorptance"])
    warnings = list(fit.warnings)
    if alpha >= hi - 1e-6:
        warnings.append(
            "the absorptance sits at its bound 1: the data need more heat than the film and a black "
            "disc can absorb from this lamp (missing physics, not a constant to raise)"
        )
    source = {"command": "ppsa-design calibrate absorptance", "data": ds.source, "design": design.name, "n": ds.n}
    calib = Calibration(pouch_correction={"absorber_absorptance": alpha}, source=source)
    rows = [
        {
            "line": ln,
            "flux_w_m2": float(qq),
            "contraction": float(gg),
            "model_default": float(b),
            "fitted": float(gg - r),
        }
        for ln, qq, gg, b, r in zip(ds.lines, np.atleast_1d(q), g, before, fit.residuals)
    ]
    result = {
        "pouch_correction": {"absorber_absorptance": alpha},
        "std": dict(fit.std),
        "fixed": fixed,
        "bound": [lo, hi],
        "n": fit.n,
        "residual_rmse": fit.rmse,
        "default_rmse": error_stats(g, before)["rmse"],
        "warnings": warnings,
        "rows": rows,
    }
    return CalibrationResult(
        result=result,
        fit=fit,
        calibration=calib.to_dict(),
        calibration_text=calib.to_json(),
        extra={"n": ds.n, "warnings": warnings, "default": defaults["absorber_absorptance"]},
    )
