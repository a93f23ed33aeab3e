"""The design of one robot: a small frozen dataclass, validated where it enters.

A design file is JSON with ``"schema": "ppsa-design/1"`` and the keys of :data:`FIELDS`, all in SI
units. The embedded default, the paper's robot, is ``data/paper_design.json``; where its values
come from is in :data:`FIELDS` (``source``). Loading rejects unknown keys, wrong types,
non-finite numbers and values outside the allowed range with :class:`~ppsa_designer.errors.InputError`.

Layout along the spine (CHOICE, the paper gives no positions): the PPSA strips of one side are laid
end to end from the robot's base, ``ppsa_gap_m`` apart; both sides carry the same layout, opposite
each other. Within a strip the first cross seal is ``end_margin_m`` from the base-side end, then
``pouches_per_ppsa`` pouches at a pitch of ``pouch_length_m``, then a tail of ``tail_margin_m``.
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ppsa_designer.errors import InputError
from ppsa_designer.io.limits import MAX_NAME_CHARS

if TYPE_CHECKING:  # numpy is imported where it is used, so that loading a design stays light
    from ppsa_designer.types import ArrayLike, FloatArray

SCHEMA = "ppsa-design/1"


@dataclass(frozen=True)
class FieldSpec:
    """What a design field is, in which unit, what range is allowed and where its default comes from."""

    name: str
    kind: type
    unit: str
    low: float
    high: float
    description: str
    source: str


#: The fields of a design file, in file order. Ranges are what can be built by hand and what
#: the model was written for; they are input checks, not design bounds (see solve.py for those).
FIELDS: tuple[FieldSpec, ...] = (
    FieldSpec(
        "pouch_length_m",
        float,
        "m",
        0.005,
        0.5,
        "seal-to-seal pitch of the pouches along the strip",
        "paper Fig. 2A: W = 4.5 cm, each seal 4.5 cm from the previous one",
    ),
    FieldSpec(
        "pouch_width_m",
        float,
        "m",
        0.005,
        0.3,
        "flat width of the chamber between the fold and the long seal",
        "paper Fig. 2A: a 9 cm strip folded in half is 4.5 cm, less the 3 mm long seal: 4.2 cm "
        "(the paper's W = 4.5 cm is the chamber's extent along the strip, our pouch_length_m)",
    ),
    FieldSpec(
        "seal_width_m",
        float,
        "m",
        0.0005,
        0.02,
        "width of every heat-seal band",
        "assumed, not in the paper: impulse sealer elements make 2-5 mm bands, we take 3 mm",
    ),
    FieldSpec("end_margin_m", float, "m", 0.0, 0.2, "strip length before the first cross seal", "paper Fig. 2: 2.5 cm"),
    FieldSpec(
        "tail_margin_m",
        float,
        "m",
        0.0,
        0.2,
        "strip length after the last cross seal",
        "paper Fig. 2: 30 cm strip - 2.5 cm - 5 x 4.5 cm = 5 cm",
    ),
    FieldSpec(
        "absorber_diameter_m",
        float,
        "m",
        0.002,
        0.3,
        "diameter of the black absorber disc in each pouch",
        "paper Fig. 2: 3.8 cm",
    ),
    FieldSpec(
        "absorber_areal_density_kg_m2",
        float,
        "kg/m^2",
        0.005,
        1.0,
        "areal density of the absorber sheet",
        "EonTex NW170-PI-20: 170 g/m^2 (the product code's basis weight)",
    ),
    FieldSpec(
        "novec_volume_per_pouch_m3",
        float,
        "m^3",
        1e-8,
        2e-5,
        "Novec 7000 liquid injected into each pouch",
        "paper Fig. 2: 1.5 mL",
    ),
    FieldSpec("pouches_per_ppsa", int, "-", 1, 50, "pouches in series on one strip", "paper Fig. 2: 5"),
    FieldSpec(
        "ppsas_per_side",
        int,
        "-",
        1,
        100,
        "PPSA strips along each side of the spine",
        "assumed: 6 strips of 30 cm cover the 1.8 m hit-test robot",
    ),
    FieldSpec(
        "ppsa_gap_m",
        float,
        "m",
        0.0,
        1.0,
        "spine length left bare between consecutive strips",
        "assumed: strips end to end",
    ),
    FieldSpec(
        "film_thickness_m",
        float,
        "m",
        5e-6,
        5e-4,
        "thickness of one Mylar layer",
        "assumed, not in the paper: 2 mil (50.8 um) heat-sealable clear polyester",
    ),
    FieldSpec(
        "spine_diameter_m",
        float,
        "m",
        0.005,
        0.3,
        "inflated diameter of the LDPE spine tube",
        "paper Sec. Robot Design: 3.2 cm",
    ),
    FieldSpec(
        "spine_wall_m",
        float,
        "m",
        5e-6,
        5e-4,
        "LDPE tube wall thickness",
        "assumed, not in the paper: 51 um (2 mil) LDPE lay-flat tubing",
    ),
    FieldSpec(
        "backbone_pressure_pa",
        float,
        "Pa",
        100.0,
        2e5,
        "spine gauge pressure",
        "paper: P A = 10 N with a 3.2 cm tube, P = 12.43 kPa",
    ),
    FieldSpec(
        "ambient_temperature_k",
        float,
        "K",
        233.15,
        373.15,
        "room temperature the design works in",
        "assumed, not in the paper: 22 C, a laboratory",
    ),
)

_SPEC = {f.name: f for f in FIELDS}


@dataclass(frozen=True)
class Design:
    """One robot's design, SI units. Build with :func:`design_from_dict` or :func:`load_design`."""

    pouch_length_m: float
    pouch_width_m: float
    seal_width_m: float
    end_margin_m: float
    tail_margin_m: float
    absorber_diameter_m: float
    absorber_areal_density_kg_m2: float
    novec_volume_per_pouch_m3: float
    pouches_per_ppsa: int
    ppsas_per_side: int
    ppsa_gap_m: float
    film_thickness_m: float
    spine_diameter_m: float
    spine_wall_m: float
    backbone_pressure_pa: float
    ambient_temperature_k: float
    name: str = "custom"

    # ---- derived quantities (pure arithmetic on the fields) ----
    @property
    def strip_length_m(self) -> float:
        """Length of one Mylar strip [m]: margin + pouches x pitch + tail."""
        return self.end_margin_m + self.pouches_per_ppsa * self.pouch_length_m + self.tail_margin_m

    @property
    def strip_width_m(self) -> float:
        """Unfolded width of one strip [m]: folded in half, the chamber plus the long seal band."""
        return 2.0 * (self.pouch_width_m + self.seal_width_m)

    @property
    def spine_area_m2(self) -> float:
        """Cross-sectional area of the spine [m^2]."""
        return math.pi * self.spine_diameter_m**2 / 4.0

    @property
    def backbone_force_n(self) -> float:
        """Axial force of the pressurised spine, P A [N]."""
        return self.backbone_pressure_pa * self.spine_area_m2

    @property
    def ppsa_load_n(self) -> float:
        """Tension in each PPSA at equilibrium, f1 = f2 = P A / 2 [N] (paper Eqs. 1-2)."""
        return 0.5 * self.backbone_force_n

    @property
    def strip_pitch_m(self) -> float:
        """Distance from the start of one strip to the start of the next along the spine [m]."""
        return self.strip_length_m + self.ppsa_gap_m

    @property
    def layout_length_m(self) -> float:
        """Spine length covered by the strips of one side, from the base [m]."""
        return self.ppsas_per_side * self.strip_length_m + (self.ppsas_per_side - 1) * self.ppsa_gap_m

    @property
    def pouch_count(self) -> int:
        """Pouches on the whole robot (both sides)."""
        return 2 * self.ppsas_per_side * self.pouches_per_ppsa

    def pouch_intervals(self) -> list[tuple[float, float]]:
        """Arc-length intervals [m] from the base occupied by the pouches of one side."""
        out = []
        for k in range(self.ppsas_per_side):
            start = k * self.strip_pitch_m + self.end_margin_m
            for j in range(self.pouches_per_ppsa):
                a = start + j * self.pouch_length_m
                out.append((a, a + self.pouch_length_m))
        return out

    def ppsa_intervals(self) -> list[tuple[float, float]]:
        """Arc-length intervals [m] from the base of the pouch-carrying part of each strip."""
        span = self.pouches_per_ppsa * self.pouch_length_m
        return [
            (k * self.strip_pitch_m + self.end_margin_m, k * self.strip_pitch_m + self.end_margin_m + span)
            for k in range(self.ppsas_per_side)
        ]

    def actuated_fraction(self, s_start: ArrayLike, s_end: ArrayLike) -> FloatArray:
        """Fraction of each grown interval [s_start, s_end] [m] that carries pouches [-].

        Vectorised over numpy arrays; used by the simulator to bend only where pouches are.
        """
        import numpy as np

        a: FloatArray = np.asarray(s_start, dtype=float)
        b: FloatArray = np.asarray(s_end, dtype=float)
        covered = np.zeros(np.broadcast(a, b).shape)
        for lo, hi in self.ppsa_intervals():
            covered += np.clip(np.minimum(b, hi) - np.maximum(a, lo), 0.0, None)
        length = np.where(b > a, b - a, 1.0)
        return np.clip(covered / length, 0.0, 1.0)

    def to_dict(self) -> dict[str, Any]:
        """The design as a design-file dictionary (schema first, fields in file order)."""
        # (getattr, not dataclasses.asdict: the fields are plain numbers, and asdict's deep copy
        # was a tenth of explore's time)
        out: dict[str, Any] = {"schema": SCHEMA, "name": self.name}
        for spec in FIELDS:
            out[spec.name] = getattr(self, spec.name)
        return out

    def to_json(self) -> str:
        """Canonical JSON text of the design file (sorted as in FIELDS, 2-space indent, newline)."""
        return json.dumps(self.to_dict(), indent=2) + "\n"

    def with_changes(self, **changes: Any) -> Design:
        """A copy with some fields changed, validated again."""
        merged = self.to_dict()
        merged.update(changes)
        return design_from_dict(merged)


class DesignColumns:
    """Many designs as one object whose fields are numpy columns of shape (n, 1), one row per design.

    The physics chain's functions take a Design or, in its place, a DesignColumns: every field
    broadcasts against a row of fluxes or temperatures, so one call evaluates the chain for every
    design at once, and each row is what its design gives alone, bit for bit (the iterations of
    the chain stop per point: heat.steady_temperature, pouch.solve_arc_angle). The derived sizes
    (the PPSA load and what it needs) are Design's own properties, applied to the columns.
    """

    def __init__(self, designs: Sequence[Design], *, column: bool = True) -> None:
        """``column``: fields of shape (n, 1), against a row of fluxes per design; False: shape (n,),
        one value per design, for a call that takes one flux per design (transient.response_time)."""
        import numpy as np

        if not designs:
            raise ValueError("DesignColumns needs at least one design")
        self.designs = tuple(designs)
        for spec in FIELDS:
            col = np.array([getattr(d, spec.name) for d in self.designs], dtype=float)
            setattr(self, spec.name, col.reshape(-1, 1) if column else col)

    def __len__(self) -> int:
        return len(self.designs)

    def __getattr__(self, name: str) -> Any:  # the fields, set in __init__ (for the type checker)
        raise AttributeError(name)

    # Design's own properties on the columns (vars(): the property objects themselves)
    spine_area_m2 = property(vars(Design)["spine_area_m2"].fget)
    backbone_force_n = property(vars(Design)["backbone_force_n"].fget)
    ppsa_load_n = property(vars(Design)["ppsa_load_n"].fget)


def _check_number(name: str, value: Any, where: str | None) -> float | int:
    spec = _SPEC[name]
    if spec.kind is int:
        if isinstance(value, bool) or not isinstance(value, int):
            if isinstance(value, float) and value.is_integer() and spec.low <= value <= spec.high:
                value = int(value)
            else:
                raise InputError(
                    name, value, f"must be a whole number from {int(spec.low)} to {int(spec.high)}", where=where
                )
    else:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise InputError(name, value, f"must be a number in [{spec.unit}]", where=where)
        value = float(value)
        if not math.isfinite(value):
            raise InputError(name, value, "must be finite", where=where)
    number: float | int = value  # an int or a finite float by now
    if not (spec.low <= number <= spec.high):
        raise InputError(name, number, f"must be between {spec.low:g} and {spec.high:g} {spec.unit}", where=where)
    return number


def design_from_dict(data: Any, *, where: str | None = None) -> Design:
    """Validate a design-file dictionary and build a :class:`Design`.

    Parameters
    ----------
    data : dict
        ``{"schema": "ppsa-design/1", "name": ..., <every key of FIELDS>}``, SI units.
    where : str, optional
        Where the data came from, for error messages (e.g. the file name).

    Returns
    -------
    Design

    Raises
    ------
    InputError
        Naming the field, for unknown keys, missing keys, wrong types, non-finite values and
        values out of range, and for a geometry that cannot be built (an absorber disc wider than
        its chamber).

    Examples
    --------
    >>> d = paper_design().to_dict()
    >>> design_from_dict({**d, "pouch_length_m": 0.05}).pouch_length_m
    0.05
    >>> design_from_dict({**d, "pouch_length_m": -1.0})
    Traceback (most recent call last):
    ...
    ppsa_designer.errors.InputError: pouch_length_m = -1.0: must be between 0.005 and 0.5 m
    """
    if not isinstance(data, dict):
        raise InputError("design", type(data).__name__, "must be a JSON object", where=where)
    schema = data.get("schema", SCHEMA)
    if schema != SCHEMA:
        raise InputError("schema", schema, f"must be {SCHEMA!r}", where=where)
    known = {f.name for f in FIELDS} | {"schema", "name"}
    for key in data:
        if key not in known:
            raise InputError(key, data[key], "unknown key; allowed: " + ", ".join(sorted(known)), where=where)
    values: dict[str, Any] = {}
    for spec in FIELDS:
        if spec.name not in data:
            raise InputError(spec.name, None, f"is required ({spec.description}, [{spec.unit}])", where=where)
        values[spec.name] = _check_number(spec.name, data[spec.name], where)
    name = data.get("name", "custom")
    if (
        not isinstance(name, str)
        or not name
        or len(name) > MAX_NAME_CHARS
        or not name.isprintable()
        or not name.strip()
    ):
        raise InputError(
            "name",
            name,
            f"must be printable text of 1 to {MAX_NAME_CHARS} characters (no control, "
            "NUL or bidirectional-override characters)",
            where=where,
        )
    design = Design(name=name, **values)
    chamber_d = min(design.pouch_width_m, design.pouch_length_m - design.seal_width_m)
    if design.absorber_diameter_m > chamber_d:
        raise InputError(
            "absorber_diameter_m",
            design.absorber_diameter_m,
            f"must fit inside the chamber (at most {chamber_d:g} m: the smaller of the width "
            "and the pitch less one seal band)",
            where=where,
        )
    if design.seal_width_m >= design.pouch_length_m / 2:
        raise InputError(
            "seal_width_m",
            design.seal_width_m,
            f"must be less than half the pouch pitch ({design.pouch_length_m / 2:g} m)",
            where=where,
        )
    return design


def paper_design() -> Design:
    """The paper's robot (paper Fig. 2; docs/model.md section 1), the embedded default design.

    Examples
    --------
    >>> d = paper_design()
    >>> d.pouch_length_m, d.novec_volume_per_pouch_m3, d.spine_diameter_m   # 4.5 cm, 1.5 mL, 3.2 cm
    (0.045, 1.5e-06, 0.032)
    """
    text = resources.files("ppsa_designer.data").joinpath("paper_design.json").read_text(encoding="utf-8")
    return design_from_dict(json.loads(text), where="embedded paper design")


def load_design(spec: str | Path | None) -> Design:
    """A design from the word ``paper`` (or None) or from a path to a design JSON file.

    Examples
    --------
    >>> load_design("paper") == paper_design()
    True
    """
    if spec is None or str(spec) == "paper":
        return paper_design()
    from ppsa_designer.io.files import read_structured

    data = read_structured(spec, "design", "design JSON file (or the word 'paper')")
    return design_from_dict(data, where=str(spec))


__all__ = [
    "Design",
    "DesignColumns",
    "FIELDS",
    "FieldSpec",
    "SCHEMA",
    "design_from_dict",
    "load_design",
    "paper_design",
]
