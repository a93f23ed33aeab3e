"""Reading and validating the lab's measurement CSV files.

One file holds one kind of test; the kind is known from the header (column order is free, names
are matched without regard to case or surrounding spaces):

=========================  =================================================  ===========================
kind                       columns (``[optional]``)                           test in the paper
=========================  =================================================  ===========================
``curvature``              ``distance_m, curvature_per_m [, trial]``          Fig. 6, curvature vs distance
``hit_test``               ``offset_m, reached [, end_x_m, end_y_m]``         Fig. 7, hit test (star marker)
``contraction_distance``   ``distance_m, contraction``                        Fig. 3C, PPSA at the design load
``contraction_flux``       ``flux_w_m2, contraction``                         Fig. 3D
``response_time``          ``distance_m, response_time_s``                    Sec. Speed of Response
``plate``                  ``distance_m, plate_temp_c, ambient_c``            Fig. 3A, black plate + thermocouple
``force``                  ``temperature_c, contraction, force_n``            Fig. 5, temperature-controlled box
=========================  =================================================  ===========================

Units are the column names' suffixes: metres, 1/m, W/m^2, seconds, degrees Celsius, newtons;
``contraction`` is the ratio [-] (0.2 is 20 %, not 20); ``reached`` is 1/0, true/false or yes/no.
Lines starting with ``#`` are comments (kept, shown in reports); blank lines are skipped. The
first other line is the header. ``end_x_m, end_y_m`` are the end of the actuated section in the
frame of ``predict.hit_test`` (see there).

Every problem is an :class:`~ppsa_designer.errors.InputError` (exit code 2) naming the file, the
line number (1-based, as an editor shows it) and the column: no header, an unknown header, a
row with the wrong number of cells, an empty cell, a non-number, NaN or infinity, a negative
distance, a contraction given in percent, an empty file.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ppsa_designer.errors import InputError
from ppsa_designer.io.limits import MAX_CSV_BYTES, MAX_CSV_ROWS, MAX_LAMP_C1, MAX_SCENE_EXTENT_M, cite

if TYPE_CHECKING:  # numpy is imported where the columns are built
    from numpy.typing import NDArray

ZERO_CELSIUS_C = -273.15  # [degC] absolute zero
_EXTENT = MAX_SCENE_EXTENT_M  # [m] largest distance or coordinate (io/limits.py)
#: [1/m] largest measured curvature: a 1 mm bend radius, far tighter than a 3.2 cm spine can bend
MAX_CURVATURE_PER_M = 1000.0


@dataclass(frozen=True)
class Column:
    """A CSV column: its unit, what values are allowed and how to say so."""

    name: str
    unit: str
    description: str
    check: Callable[[float], bool]
    allowed: str
    parse: str = "float"  # "float", "bool" or "int"


def _finite(v: float) -> bool:
    return True


COLUMNS: Mapping[str, Column] = {
    c.name: c
    for c in (
        Column(
            "distance_m",
            "m",
            "distance from the lamp",
            lambda v: 0 < v <= _EXTENT,
            f"must be a positive distance from the lamp in metres, at most {_EXTENT:g}",
        ),
        Column(
            "curvature_per_m",
            "1/m",
            "measured curvature (positive towards the light)",
            lambda v: abs(v) <= MAX_CURVATURE_PER_M,
            f"must be a curvature in 1/m within +/-{MAX_CURVATURE_PER_M:g} (a 1 mm bend radius)",
        ),
        Column("trial", "-", "trial number", lambda v: 0 <= v <= 10**9, "must be a whole number >= 0", parse="int"),
        Column(
            "offset_m",
            "m",
            "starting offset of the robot from the light",
            lambda v: 0 <= v <= _EXTENT,
            f"must be a non-negative offset in metres, at most {_EXTENT:g}",
        ),
        Column(
            "reached",
            "-",
            "whether the robot reached the target",
            _finite,
            "must be 1/0, true/false or yes/no",
            parse="bool",
        ),
        Column(
            "end_x_m",
            "m",
            "x of the end of the actuated section (star marker)",
            lambda v: abs(v) <= _EXTENT,
            f"must be a coordinate in metres within +/-{_EXTENT:g}",
        ),
        Column(
            "end_y_m",
            "m",
            "y of the end of the actuated section (star marker)",
            lambda v: abs(v) <= _EXTENT,
            f"must be a coordinate in metres within +/-{_EXTENT:g}",
        ),
        Column(
            "contraction",
            "-",
            "contraction ratio",
            lambda v: -1.0 < v < 1.0,
            "must be a contraction ratio between -1 and 1 (0.2 means 20 %; do not give percent)",
        ),
        Column(
            "flux_w_m2",
            "W/m^2",
            "light flux",
            lambda v: 0 <= v <= MAX_LAMP_C1,
            f"must be a non-negative flux in W/m^2, at most {MAX_LAMP_C1:g}",
        ),
        Column(
            "response_time_s",
            "s",
            "response time",
            lambda v: 0 < v <= 1e6,
            "must be a positive time in seconds, at most 1e6 (11 days)",
        ),
        Column(
            "plate_temp_c",
            "degC",
            "equilibrium plate temperature",
            lambda v: ZERO_CELSIUS_C < v <= 1000,
            "must be a temperature in degrees Celsius above absolute zero, at most 1000",
        ),
        Column(
            "ambient_c",
            "degC",
            "ambient air temperature",
            lambda v: ZERO_CELSIUS_C < v <= 1000,
            "must be a temperature in degrees Celsius above absolute zero, at most 1000",
        ),
        Column(
            "temperature_c",
            "degC",
            "pouch (box) temperature",
            lambda v: ZERO_CELSIUS_C < v <= 1000,
            "must be a temperature in degrees Celsius above absolute zero, at most 1000",
        ),
        Column(
            "force_n",
            "N",
            "measured tension",
            lambda v: 0 <= v <= 1e4,
            "must be a non-negative force in newtons, at most 1e4",
        ),
    )
}


@dataclass(frozen=True)
class Kind:
    """A kind of measurement file: its name, required and optional columns, and what it is."""

    name: str
    required: tuple[str, ...]
    optional: tuple[str, ...] = ()
    title: str = ""
    together: tuple[tuple[str, ...], ...] = ()  # optional columns that must come as a group

    @property
    def header(self) -> str:
        grouped = [c for g in self.together for c in g]
        parts = [f"[,{','.join(g)}]" for g in self.together]
        parts += [f"[,{c}]" for c in self.optional if c not in grouped]
        return ",".join(self.required) + "".join(parts)


KINDS: Mapping[str, Kind] = {
    k.name: k
    for k in (
        Kind("curvature", ("distance_m", "curvature_per_m"), ("trial",), "curvature vs distance from the lamp"),
        Kind(
            "hit_test",
            ("offset_m", "reached"),
            ("end_x_m", "end_y_m"),
            "hit test (reach the lamp from an offset)",
            together=(("end_x_m", "end_y_m"),),
        ),
        Kind(
            "contraction_distance", ("distance_m", "contraction"), (), "PPSA contraction vs distance at the design load"
        ),
        Kind("contraction_flux", ("flux_w_m2", "contraction"), (), "PPSA contraction vs flux at the design load"),
        Kind("response_time", ("distance_m", "response_time_s"), (), "response time vs distance"),
        Kind("plate", ("distance_m", "plate_temp_c", "ambient_c"), (), "plate temperature vs distance (lamp flux)"),
        Kind("force", ("temperature_c", "contraction", "force_n"), (), "force vs contraction at fixed temperatures"),
    )
}

#: The kinds ``ppsa-design verify`` compares with predictions.
VERIFY_KINDS = ("curvature", "hit_test", "contraction_distance", "contraction_flux", "response_time")


@dataclass(frozen=True)
class Dataset:
    """The validated contents of one measurement file.

    ``columns`` maps each column name to a numpy array (float, or bool for ``reached``, int for
    ``trial``); ``lines`` holds the file line number of each row (for messages); ``comments``
    the text of the ``#`` lines, without the ``#``.
    """

    kind: str
    columns: Mapping[str, NDArray[Any]]  # float, bool (reached) or int (trial) by column
    lines: tuple[int, ...]
    comments: tuple[str, ...] = ()
    source: str = "data"

    @property
    def n(self) -> int:
        return len(self.lines)

    def __getitem__(self, name: str) -> NDArray[Any]:
        return self.columns[name]

    def has(self, name: str) -> bool:
        return name in self.columns

    def line_of(self, index: int) -> int:
        return self.lines[index]


def _headers_help(kinds: Sequence[str]) -> str:
    return "; ".join(f"{KINDS[k].header} for {KINDS[k].title}" for k in kinds)


def detect_kind(names: Sequence[str], *, where: str, line: int, expect: Sequence[str] | None = None) -> str:
    """The kind of file a header (its column names, already normalised) describes.

    Raises InputError naming the header line when no kind, or a kind outside ``expect``, matches.
    """
    kinds = tuple(expect) if expect else tuple(KINDS)
    have = set(names)
    for kname, kind in KINDS.items():
        if set(kind.required) <= have and have <= set(kind.required) | set(kind.optional):
            for group in kind.together:
                present = [c for c in group if c in have]
                if present and len(present) != len(group):
                    raise InputError(
                        "header",
                        ",".join(names),
                        f"columns {', '.join(group)} must be given together",
                        where=f"{where}, line {line}",
                    )
            if kname not in kinds:
                raise InputError(
                    "header",
                    ",".join(names),
                    f"is a {kind.title} file, but this command reads: {_headers_help(kinds)}",
                    where=f"{where}, line {line}",
                )
            return kname
    unknown = [n for n in names if n not in COLUMNS]
    hint = f" (unknown column{'s' if len(unknown) > 1 else ''}: {', '.join(unknown)})" if unknown else ""
    raise InputError(
        "header",
        ",".join(names),
        f"is not a known header{hint}; expected one of: {_headers_help(kinds)}",
        where=f"{where}, line {line}",
    )


def _looks_numeric(cells: Sequence[str]) -> bool:
    for c in cells:
        try:
            float(c)
        except ValueError:
            return False
    return bool(cells)


_TRUE = {"1", "true", "yes", "y", "t"}
_FALSE = {"0", "false", "no", "n", "f"}


def _parse_cell(text: str, col: Column, *, where: str, line: int, index: int) -> bool | float | int:
    loc = f"{where}, line {line}, column {index}"
    field_name = col.name
    if text == "":
        raise InputError(field_name, text, f"is empty; {col.allowed}", where=loc)
    if col.parse == "bool":
        low = text.lower()
        if low in _TRUE:
            return True
        if low in _FALSE:
            return False
        raise InputError(field_name, text, col.allowed, where=loc)
    try:
        value = float(text)
    except ValueError:
        raise InputError(field_name, text, f"is not a number; {col.allowed}", where=loc) from None
    if not math.isfinite(value):
        raise InputError(field_name, text, f"must be finite (not NaN or infinity); {col.allowed}", where=loc)
    if col.parse == "int":
        if not value.is_integer():
            raise InputError(field_name, text, col.allowed, where=loc)
        value = int(value)
    if not col.check(value):
        raise InputError(field_name, text, col.allowed, where=loc)
    return value


def _header_names(cells: list[str], stripped: str, expect: Sequence[str] | None, *, where: str) -> list[str]:
    """The header line's column names, lower case (InputError when the line holds numbers, an empty
    name or a repeated one)."""
    if _looks_numeric(cells):
        raise InputError(
            "header",
            stripped,
            f"is missing: the first line holds numbers; start the file with "
            f"a header line, one of: {_headers_help(expect or tuple(KINDS))}",
            where=where,
        )
    names = [c.lower() for c in cells]
    if "" in names:
        raise InputError("header", stripped, f"has an empty column name (column {names.index('') + 1})", where=where)
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise InputError("header", stripped, f"repeats column {', '.join(dup)}", where=where)
    return names


def parse_csv_text(text: str, *, source: str = "data", expect: Sequence[str] | None = None) -> Dataset:
    """Validate CSV text (see the module docstring) and return its :class:`Dataset`.

    Parameters
    ----------
    text : the file's contents.
    source : the name used in messages (usually the file name).
    expect : the kinds the caller can use; any other kind is refused naming what is expected.
    """
    import numpy as np

    if text.startswith("\ufeff"):  # a byte-order mark from a spreadsheet export
        text = text[1:]
    comments: list[str] = []
    header: list[str] | None = None
    header_line = 0
    rows: list[tuple[int, list[str]]] = []
    physical = text.splitlines()
    if not any(ln.strip() for ln in physical):
        raise InputError(
            "file",
            source,
            "is empty; the first line must be a header such as "
            + (_headers_help(expect) if expect else "distance_m,curvature_per_m"),
            where=source,
        )
    for lineno, raw in enumerate(physical, start=1):
        stripped = raw.strip()
        if not stripped:
            continue
        if stripped.startswith("#"):
            comments.append(stripped[1:].strip())
            continue
        try:
            cells = next(csv.reader(io.StringIO(raw), skipinitialspace=True))
        except csv.Error as exc:
            raise InputError("line", raw, f"is not valid CSV ({exc})", where=f"{source}, line {lineno}") from None
        cells = [c.strip() for c in cells]
        if header is None:
            names = _header_names(cells, stripped, expect, where=f"{source}, line {lineno}")
            header = names
            header_line = lineno
            continue
        rows.append((lineno, cells))
        if len(rows) > MAX_CSV_ROWS:
            raise InputError(
                "file",
                source,
                f"holds more than {MAX_CSV_ROWS} data rows ({cite('MAX_CSV_ROWS')})",
                where=f"{source}, line {lineno}",
            )
    if header is None:
        raise InputError("file", source, "holds only comments; the first other line must be a header", where=source)
    kind = detect_kind(header, where=source, line=header_line, expect=expect)
    if not rows:
        raise InputError("file", source, f"has a header ({','.join(header)}) but no data rows", where=source)
    values: dict[str, list[bool | float | int]] = {name: [] for name in header}
    lines: list[int] = []
    for lineno, cells in rows:
        if len(cells) != len(header):
            raise InputError(
                "row",
                ",".join(cells),
                f"has {len(cells)} cells, the header has {len(header)} ({','.join(header)})",
                where=f"{source}, line {lineno}",
            )
        for index, (name, cell) in enumerate(zip(header, cells), start=1):
            values[name].append(_parse_cell(cell, COLUMNS[name], where=source, line=lineno, index=index))
        lines.append(lineno)
    columns: dict[str, NDArray[Any]] = {}
    for name in header:
        col = COLUMNS[name]
        dtype = bool if col.parse == "bool" else int if col.parse == "int" else float
        arr = np.asarray(values[name], dtype=dtype)
        arr.setflags(write=False)
        columns[name] = arr
    return Dataset(kind=kind, columns=columns, lines=tuple(lines), comments=tuple(comments), source=source)


def read_csv(path: str | Path, *, expect: Sequence[str] | None = None, option: str = "data") -> Dataset:
    """Read and validate a measurement CSV file (see :func:`parse_csv_text`).

    A missing or unreadable file, or one that is not UTF-8 text, is an InputError naming ``option``.
    """
    p = Path(path)
    if not p.is_file():
        raise InputError(option, str(path), "must be a path to an existing CSV file")
    try:
        size = p.stat().st_size
        if size > MAX_CSV_BYTES:
            raise InputError(option, str(path), f"is {size} bytes, more than {MAX_CSV_BYTES} ({cite('MAX_CSV_BYTES')})")
        raw = p.read_bytes()
    except OSError as exc:
        raise InputError(option, str(path), f"could not be read ({exc.strerror})") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        raise InputError(
            option, str(path), f"is not UTF-8 text (line {line}); save the CSV as UTF-8", where=f"{p.name}, line {line}"
        ) from None
    return parse_csv_text(text, source=p.name, expect=expect)


__all__ = ["COLUMNS", "Column", "Dataset", "KINDS", "Kind", "VERIFY_KINDS", "detect_kind", "parse_csv_text", "read_csv"]
