"""Calibration: corrections that bring the model onto a lab's measurements.

A calibration file is JSON with ``"schema": "ppsa-calibration/1"`` and any of these keys (all
optional; an absent key leaves the model as it is):

``flux_fit``            {"c1": [W m^(c2-2)], "c2": [-]}: replaces the lamp's flux-distance law
                        Q = c1 / x**c2 (from ``ppsa-design calibrate plate``).
``flux_scale``          [-] multiplies every lamp's flux (a stronger or weaker lamp than modelled).
``contraction_fit``     {"c1": [-], "c2": [m^2/W], "c3": [W/m^2]}: replaces the flux-to-contraction
                        curve at the design load by the paper's sigmoid form
                        (from ``ppsa-design calibrate contraction``).
``curvature_gain``      [-] multiplies every section's bend (the paper measured 1.4 x its model).
``response_time_scale`` [-] multiplies the predicted thermal response time.
``pouch_correction``    {name: value}: overrides constants of the pouch model's Mylar correction
                        (from ``ppsa-design calibrate force``).
``source``              free text or object: where the calibration came from.

The identity calibration (no keys) changes nothing.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ppsa_designer.errors import InputError
from ppsa_designer.io import limits

SCHEMA = "ppsa-calibration/1"


@dataclass(frozen=True)
class Calibration:
    """Corrections applied by every predicting command (``--calibration FILE``)."""

    flux_fit: Mapping[str, float] | None = None
    flux_scale: float = 1.0
    contraction_fit: Mapping[str, float] | None = None
    curvature_gain: float = 1.0
    response_time_scale: float = 1.0
    pouch_correction: Mapping[str, float] = field(default_factory=dict)
    source: Any = None

    @property
    def is_identity(self) -> bool:
        return (
            self.flux_fit is None
            and self.flux_scale == 1.0
            and self.contraction_fit is None
            and self.curvature_gain == 1.0
            and self.response_time_scale == 1.0
            and not self.pouch_correction
        )

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"schema": SCHEMA}
        if self.flux_fit is not None:
            out["flux_fit"] = dict(self.flux_fit)
        out["flux_scale"] = self.flux_scale
        if self.contraction_fit is not None:
            out["contraction_fit"] = dict(self.contraction_fit)
        out["curvature_gain"] = self.curvature_gain
        out["response_time_scale"] = self.response_time_scale
        if self.pouch_correction:
            out["pouch_correction"] = dict(self.pouch_correction)
        if self.source is not None:
            out["source"] = self.source
        return out

    def to_json(self) -> str:
        """The calibration file's text; kept after the first call (a calibration is frozen, and its
        text is the key of the prediction caches, asked for at every prediction)."""
        text: str | None = self.__dict__.get("_json")
        if text is None:
            text = json.dumps(self.to_dict(), indent=2, sort_keys=False) + "\n"
            object.__setattr__(self, "_json", text)
        return text


IDENTITY = Calibration()


def _positive(name: str, value: Any, where: str, high: float | None = None, limit: str = "") -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
        raise InputError(name, value, "must be a positive finite number", where=where)
    if high is not None and value > high:
        raise InputError(name, value, f"must be at most {high:g} ({limits.cite(limit)})", where=where)
    return float(value)


def _finite(name: str, value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise InputError(name, value, "must be a finite number", where=where)
    return float(value)


def calibration_from_dict(data: Any, *, where: str = "calibration") -> Calibration:
    """Validate a calibration dictionary (see the module docstring for the keys)."""
    if not isinstance(data, dict):
        raise InputError("calibration", type(data).__name__, "must be a JSON object", where=where)
    allowed = {
        "schema",
        "flux_fit",
        "flux_scale",
        "contraction_fit",
        "curvature_gain",
        "response_time_scale",
        "pouch_correction",
        "source",
    }
    for key in data:
        if key not in allowed:
            raise InputError(key, data[key], "unknown key; allowed: " + ", ".join(sorted(allowed)), where=where)
    if data.get("schema", SCHEMA) != SCHEMA:
        raise InputError("schema", data.get("schema"), f"must be {SCHEMA!r}", where=where)
    flux_fit = data.get("flux_fit")
    if flux_fit is not None:
        if (
            not isinstance(flux_fit, dict)
            or set(flux_fit) - {"c1", "c2", "c1_std", "c2_std"}
            or not {"c1", "c2"} <= set(flux_fit)
        ):
            raise InputError("flux_fit", flux_fit, "must be an object with c1 and c2", where=where)
        flux_fit = {
            "c1": _positive("flux_fit.c1", flux_fit["c1"], where, limits.MAX_LAMP_C1, "MAX_LAMP_C1"),
            "c2": _positive("flux_fit.c2", flux_fit["c2"], where, limits.MAX_LAMP_C2, "MAX_LAMP_C2"),
        }
    cfit = data.get("contraction_fit")
    if cfit is not None:
        if not isinstance(cfit, dict) or not {"c1", "c2", "c3"} <= set(cfit):
            raise InputError("contraction_fit", cfit, "must be an object with c1, c2 and c3", where=where)
        c1 = _positive("contraction_fit.c1", cfit["c1"], where)
        if c1 >= 1:
            raise InputError("contraction_fit.c1", c1, "must be below 1 (a contraction ratio)", where=where)
        cfit = {
            "c1": c1,
            "c2": _positive("contraction_fit.c2", cfit["c2"], where),
            "c3": _finite("contraction_fit.c3", cfit["c3"], where),
        }
    pc = data.get("pouch_correction", {}) or {}
    if not isinstance(pc, dict):
        raise InputError("pouch_correction", pc, "must be an object of name: number", where=where)
    pc = {str(k): _finite(f"pouch_correction.{k}", v, where) for k, v in pc.items()}
    return Calibration(
        flux_fit=flux_fit,
        flux_scale=_positive("flux_scale", data.get("flux_scale", 1.0), where, limits.MAX_LAMP_SCALE, "MAX_LAMP_SCALE"),
        contraction_fit=cfit,
        curvature_gain=_positive(
            "curvature_gain",
            data.get("curvature_gain", 1.0),
            where,
            limits.MAX_CALIBRATION_FACTOR,
            "MAX_CALIBRATION_FACTOR",
        ),
        response_time_scale=_positive(
            "response_time_scale",
            data.get("response_time_scale", 1.0),
            where,
            limits.MAX_CALIBRATION_FACTOR,
            "MAX_CALIBRATION_FACTOR",
        ),
        pouch_correction=pc,
        source=data.get("source"),
    )


def load_calibration(path: str | Path | None) -> Calibration:
    """The calibration in a file, or the identity calibration for None.

    Examples
    --------
    >>> load_calibration(None) == IDENTITY
    True
    """
    if path is None:
        return IDENTITY
    from ppsa_designer.io.files import read_structured

    data = read_structured(path, "calibration", "calibration JSON file")
    return calibration_from_dict(data, where=str(path))


__all__ = ["Calibration", "IDENTITY", "SCHEMA", "calibration_from_dict", "load_calibration"]
