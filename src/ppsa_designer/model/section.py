"""The per-design section model the simulator runs on: flux -> contraction -> bend.

Two contraction models (``model=``):

``"physics"`` (default)
    The physics chain (heat balance, Novec 7000 saturation, Niiyama pouch with the calibrated Mylar
    correction; contraction.py) at the design's load P A / 2 and room temperature, and the spacing
    d from the geometry, d = spine diameter + h(gamma_lit) + h(gamma_shaded). It scales with every
    design variable and reproduces the paper's sigmoid at the paper's design.
``"paper"``
    The paper's empirical sigmoid gamma(Q) (measured for the paper's PPSA at 5 N) with a constant d,
    as the paper assumes, taken from the geometry at the sigmoid's plateau. Exact for the paper's
    robot only; ``ppsa-design reproduce`` uses it.

A calibration's ``contraction_fit`` replaces gamma(Q) in either model; its ``curvature_gain``
multiplies every bend. The contraction curve is tabulated once per design on :data:`FLUX_GRID` and
interpolated by the simulator (np.interp), so a simulation never calls the physics chain itself.
:class:`SectionStack` holds several designs' section models for an engine run that grows robots of
all of them at once (their tables one after the other, looked up with a row offset).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from ppsa_designer.constants import PAPER_CONTRACTION_VS_FLUX
from ppsa_designer.errors import InputError
from ppsa_designer.model.calibration import IDENTITY, Calibration
from ppsa_designer.model.design import Design, DesignColumns
from ppsa_designer.physics.contraction import contraction_vs_flux
from ppsa_designer.physics.pose import half_bend, ppsa_spacing
from ppsa_designer.physics.pouch import bulge_half_thickness
from ppsa_designer.types import ArrayLike, FloatArray, IntArray

MODELS = ("physics", "paper")

#: Flux grid of the tabulated contraction curve [W/m^2], uniform so that lookups are an index
#: computation: 2.5 W/m^2 steps to 5000 W/m^2 (5 x full sun, 1000 W/m^2). Linear interpolation of
#: the paper's sigmoid on it errs by at most c1 c2^2 h^2 / 80 < 2e-4 (h = 2.5 W/m^2); above the
#: grid the last value holds (every design is saturated there).
FLUX_STEP = 2.5
FLUX_GRID = np.arange(0.0, 5000.0 + FLUX_STEP / 2, FLUX_STEP)

#: Contraction grid of the tabulated bulge h(gamma) [-], uniform up to the ideal pouch's maximum 1 - 2/pi.
GAMMA_GRID = np.linspace(0.0, 1.0 - 2.0 / np.pi - 1e-9, 201)


class UniformTable:
    """Piecewise-linear interpolation on a uniform grid, clamped at both ends (vectorised).

    Same values as np.interp on the same grid; a multiply, a truncation and two gathers instead of
    a binary search, which makes it ~10 x faster on large arrays (benchmarks/bench_sim.py).
    """

    __slots__ = ("x0", "inv_h", "y", "dy", "y2", "dy2", "n", "x_last")

    x0: float
    inv_h: float
    y: FloatArray
    dy: FloatArray
    y2: FloatArray | None
    dy2: FloatArray | None
    n: int
    x_last: float

    def __init__(self, x: ArrayLike, y: ArrayLike, y2: ArrayLike | None = None) -> None:
        x = np.asarray(x, dtype=float)
        self.x0 = float(x[0])
        self.inv_h = float((len(x) - 1) / (x[-1] - x[0]))
        self.y = np.asarray(y, dtype=float)
        self.dy = np.append(np.diff(self.y), 0.0)
        self.y2 = None if y2 is None else np.asarray(y2, dtype=float)
        self.dy2 = None if self.y2 is None else np.append(np.diff(self.y2), 0.0)
        self.n = len(x)
        self.x_last = float(self.n - 1)

    @classmethod
    def stacked(cls, tables: Sequence[UniformTable]) -> tuple[UniformTable, IntArray]:
        """Tables on one grid, one after the other: (the stacked table, each table's first row).

        A lookup of table j is the stacked table's lookup with ``rows`` = j's first row: the same
        index computation on the shared grid, then the same rows of y and dy (each table keeps
        its own dy, whose last entry is 0), so the same floats bit for bit. The tables must share
        the grid and all have, or all lack, the second column y2.
        """
        first = tables[0]
        grid = (first.x0, first.inv_h, first.n)
        if any((t.x0, t.inv_h, t.n) != grid for t in tables):
            raise ValueError("stacked tables must share their grid")
        two = first.y2 is not None
        if any((t.y2 is not None) != two for t in tables):
            raise ValueError("stacked tables must all have, or all lack, the second column y2")
        out = cls.__new__(cls)
        out.x0, out.inv_h, out.n, out.x_last = first.x0, first.inv_h, first.n, first.x_last
        out.y = np.concatenate([t.y for t in tables])
        out.dy = np.concatenate([t.dy for t in tables])
        out.y2 = np.concatenate([t.y2 for t in tables if t.y2 is not None]) if two else None
        out.dy2 = np.concatenate([t.dy2 for t in tables if t.dy2 is not None]) if two else None
        return out, np.arange(len(tables), dtype=np.intp) * first.n

    def __call__(self, x: ArrayLike, rows: IntArray | int | None = None) -> FloatArray:
        """y(x), clamped to the end values outside the grid (a 0-d array for a scalar x).

        ``rows``: for a stacked table (:meth:`stacked`), the first row of the table each x is looked
        up in (an int, or an array shaped like x); None or 0 for the first table.
        """
        u = np.clip((np.asarray(x, dtype=float) - self.x0) * self.inv_h, 0.0, self.x_last)
        i = u.astype(np.intp)
        f = u - i
        if rows is not None:
            i += rows
        out: FloatArray = self.y[i] + f * self.dy[i]
        return out

    def both(self, x: ArrayLike, rows: IntArray | int | None = None) -> tuple[FloatArray, FloatArray]:
        """(y(x), y2(x)) with one index computation (a table built with a second column y2);
        ``rows`` as in :meth:`__call__`."""
        y2, dy2 = self.y2, self.dy2
        if y2 is None or dy2 is None:
            raise TypeError("UniformTable.both needs a table built with a second column y2")
        u = np.clip((np.asarray(x, dtype=float) - self.x0) * self.inv_h, 0.0, self.x_last)
        i = u.astype(np.intp)
        f = u - i
        if rows is not None:
            i += rows
        g: FloatArray = self.y[i] + f * self.dy[i]
        g2: FloatArray = y2[i] + f * dy2[i]
        return g, g2


def sigmoid(x: ArrayLike, c1: float, c2: float, c3: float) -> FloatArray:
    """The paper's sigmoid c1 / (1 + exp(-c2 (x - c3))) [same unit as c1]."""
    z = np.clip(-c2 * (np.asarray(x, dtype=float) - c3), -700.0, 700.0)
    out: FloatArray = c1 / (1.0 + np.exp(z))
    return out


def paper_contraction_vs_flux(flux: ArrayLike) -> FloatArray:
    """The paper's fit gamma(Q) [-] for flux [W/m^2] (Fig. 3D: c1 0.206, c2 0.0571 m^2/W, c3 161.737 W/m^2)."""
    c = PAPER_CONTRACTION_VS_FLUX
    return sigmoid(flux, c["c1"], c["c2"], c["c3"])


@dataclass(frozen=True, eq=False)
class SectionModel:
    """Everything the simulator needs about one design, precomputed (all SI)."""

    design: Design
    model: str
    pouch_length: float  # l0 [m]
    spine_diameter: float  # [m]
    flux_grid: FloatArray  # [W/m^2]
    gamma_grid: FloatArray  # contraction at the design load [-]
    constant_spacing: float | None  # d [m] in the paper model; None: from geometry
    bulge_grid: FloatArray  # h(GAMMA_GRID) [m]
    curvature_gain: float  # [-]
    # contraction(flux [W/m^2]) -> [-] and bulge(gamma [-]) -> [m], set in __post_init__;
    # contraction.both(flux) -> (contraction [-], bulge [m])
    contraction: UniformTable = field(init=False, repr=False, compare=False)
    bulge: UniformTable = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        bulge = UniformTable(GAMMA_GRID, self.bulge_grid)
        # the bulge of a side lit by each flux of the grid [m], so the simulator gets a side's
        # contraction and bulge from one lookup (contraction.both)
        object.__setattr__(self, "contraction", UniformTable(self.flux_grid, self.gamma_grid, bulge(self.gamma_grid)))
        object.__setattr__(self, "bulge", bulge)

    def spacing(self, gamma_lit: ArrayLike, gamma_shaded: ArrayLike) -> FloatArray:
        """Spacing d [m] between the PPSA lines for the two sides' contractions."""
        return _spacing(self.constant_spacing, self.spine_diameter, self.bulge, gamma_lit, gamma_shaded)

    def bend_rate(self, gamma_left: ArrayLike, gamma_right: ArrayLike) -> FloatArray:
        """Bend per grown length inside a pouch [rad/m], positive toward the left side."""
        return _bend_rate(self, gamma_left, gamma_right)

    def curvature(self, gamma_lit: ArrayLike, gamma_shaded: ArrayLike) -> FloatArray:
        """Centreline curvature [1/m] of a section with these contractions (paper's curvature test)."""
        return _curvature(self, gamma_lit, gamma_shaded)

    def curvature_paper_circle(self, gamma_lit: ArrayLike, gamma_shaded: ArrayLike) -> FloatArray:
        """Curvature [1/m] of the circle through the lit-side PPSA centres (the paper's measurement).

        The paper fits "a circle through the center points of the PPSAs that are closest to the IR
        light". In a run of equal symmetric trapezoids the lit side of each is a chord of length
        l0 (1 - g1) whose ends turn by the half-bend phi; its midpoint (the pouch's centre on the
        lit line) lies at l0 (1 - g1) / (2 tan phi) from the bend centre, so the circle through
        the midpoints has curvature 2 tan(phi) / (l0 (1 - g1)) = (g1 - g2) / (d (1 - g1)), with
        the same calibration gain as :meth:`curvature`. It exceeds the centreline's (the lit line
        is on the inside of the bend, nearer its centre): 5.9 against 5.2 1/m at the paper's
        saturation.
        """
        g1: FloatArray = np.asarray(gamma_lit, dtype=float)
        g2: FloatArray = np.asarray(gamma_shaded, dtype=float)
        d = self.spacing(g1, g2)
        out: FloatArray = self.curvature_gain * (g1 - g2) / (d * (1.0 - g1))
        return out

    @property
    def saturation_curvature_paper_circle(self) -> float:
        """:meth:`curvature_paper_circle` with the lit side at its largest contraction, the shaded flat."""
        return float(self.curvature_paper_circle(self.saturation_contraction, 0.0))

    @property
    def saturation_contraction(self) -> float:
        """Largest contraction on the flux grid [-]."""
        return float(self.gamma_grid.max())

    @property
    def half_max_flux(self) -> float:
        """Flux [W/m^2] at half the plateau contraction (:func:`half_max_flux` on the table)."""
        return half_max_flux(self.flux_grid, self.gamma_grid, 0.5 * self.saturation_contraction)

    @property
    def saturation_curvature(self) -> float:
        """Curvature [1/m] with the lit side at its largest contraction and the shaded side flat."""
        return float(self.curvature(self.saturation_contraction, 0.0))


def _spacing(
    constant: float | None, spine_diameter: float, bulge: UniformTable, gamma_lit: ArrayLike, gamma_shaded: ArrayLike
) -> FloatArray:
    if constant is not None:
        return np.full(np.broadcast(np.asarray(gamma_lit), np.asarray(gamma_shaded)).shape, constant)
    d: FloatArray = ppsa_spacing(spine_diameter, bulge(gamma_lit), bulge(gamma_shaded))
    return d


def _bend_rate(m: SectionModel | _BendOnly, gamma_left: ArrayLike, gamma_right: ArrayLike) -> FloatArray:
    d = _spacing(m.constant_spacing, m.spine_diameter, m.bulge, gamma_left, gamma_right)
    l0 = m.pouch_length
    rate: FloatArray = m.curvature_gain * 2.0 * half_bend(gamma_left, gamma_right, l0, d) / l0
    return rate


def _curvature(m: SectionModel | _BendOnly, gamma_lit: ArrayLike, gamma_shaded: ArrayLike) -> FloatArray:
    g1: FloatArray = np.asarray(gamma_lit, dtype=float)
    g2: FloatArray = np.asarray(gamma_shaded, dtype=float)
    return _bend_rate(m, g1, g2) / (1.0 - 0.5 * (g1 + g2))


@dataclass(frozen=True)
class _BendOnly:
    """The bend geometry of a design without its contraction table (for :func:`curve_summaries`)."""

    constant_spacing: float | None
    spine_diameter: float
    pouch_length: float
    curvature_gain: float
    bulge: UniformTable


def half_max_flux(flux: FloatArray, gamma: FloatArray, half: float) -> float:
    """Flux [W/m^2] at which a tabulated contraction curve first reaches ``half`` [-]: linear
    between the grid points on either side of the first point at or above it; 0 if the first is."""
    i = int(np.argmax(gamma >= half))
    if i == 0:
        return 0.0
    x0, x1, g0, g1 = flux[i - 1], flux[i], gamma[i - 1], gamma[i]
    return float(x0 + (half - g0) * (x1 - x0) / (g1 - g0))


@dataclass(frozen=True)
class CurveSummary:
    """What the tolerance Monte Carlo needs of a design's contraction curve (solver/robustness.py)."""

    plateau_contraction: float  # largest contraction on FLUX_GRID [-] (SectionModel.saturation_contraction)
    half_max_flux: float  # flux at half of it [W/m^2] (SectionModel.half_max_flux)
    saturation_curvature: float  # [1/m] (SectionModel.saturation_curvature)


#: :func:`curve_summaries` evaluates every SUMMARY_STRIDE-th point of FLUX_GRID and its last (64 of
#: 2001), then the 31 grid points of the cell where half the plateau is first reached: 95 physics
#: evaluations per design instead of 2001 (a stride s costs about 2000 / s + s points, least near
#: s = 45; 32 is within 6 % of that).
SUMMARY_STRIDE = 32


def curve_summaries(
    designs: Sequence[Design], calibration: Calibration = IDENTITY, model: str = "physics"
) -> list[CurveSummary]:
    """Plateau contraction, half-max flux and saturation curvature of each design's section model,
    without tabulating its whole curve: the physics chain for all designs at once on every
    :data:`SUMMARY_STRIDE`-th flux of the grid, then on the grid points of the cell where each
    curve first reaches half its plateau. The same numbers as ``build_section_model``'s table
    (SectionModel.saturation_contraction, half_max_flux, saturation_curvature) wherever the
    curve does not fall with flux, which the chain's never does (flux -> temperature -> pressure
    -> contraction, each step rising; tests/model/test_section_curvature.py compares them on
    sampled designs). The paper model and a fitted contraction curve take the table itself.
    """
    if model not in MODELS:
        raise InputError("model", model, "must be one of " + ", ".join(MODELS))
    if model != "physics" or calibration.contraction_fit is not None or not designs:
        out = []
        for d in designs:
            sm = build_section_model(d, calibration, model)
            out.append(CurveSummary(sm.saturation_contraction, sm.half_max_flux, sm.saturation_curvature))
        return out
    cols = DesignColumns(designs)
    corr = dict(calibration.pouch_correction) or None
    top = GAMMA_GRID[-1]
    last = len(FLUX_GRID) - 1
    idx = np.unique(np.append(np.arange(0, last, SUMMARY_STRIDE), last))  # the last flux is the plateau's
    coarse = np.clip(contraction_vs_flux(FLUX_GRID[idx], cols, correction=corr), 0.0, top)
    plateau = coarse.max(axis=1)
    half = 0.5 * plateau
    first = np.argmax(coarse >= half[:, None], axis=1)  # coarse index of the first point at or above half
    # the grid points inside the cell before it (a curve at half from the first point needs none:
    # its cell's points are evaluated and ignored); the last cell is shorter, its points repeat
    start = idx[np.maximum(first - 1, 0)]
    stop = idx[np.maximum(first, 1)]
    cell = np.minimum(start[:, None] + np.arange(1, SUMMARY_STRIDE)[None, :], (stop - 1)[:, None])
    fine = np.clip(contraction_vs_flux(FLUX_GRID[cell], cols, correction=corr), 0.0, top)
    out = []
    for j, d in enumerate(designs):
        where, keep = np.unique(np.concatenate((idx, cell[j])), return_index=True)  # grid order, once each
        flux = FLUX_GRID[where]
        gamma = np.concatenate((coarse[j], fine[j]))[keep]
        g_max = float(max(plateau[j], fine[j].max()))
        h = 0.5 * g_max
        bend = _BendOnly(
            None,
            d.spine_diameter_m,
            d.pouch_length_m,
            calibration.curvature_gain,
            UniformTable(GAMMA_GRID, bulge_half_thickness(GAMMA_GRID, d.pouch_length_m)),
        )
        out.append(CurveSummary(g_max, half_max_flux(flux, gamma, h), float(_curvature(bend, g_max, 0.0))))
    return out


@dataclass(frozen=True, eq=False)
class SectionStack:
    """The section models of several designs, for growing robots of all of them in one engine run.

    Built by :meth:`from_models`. Design j's contraction table is rows ``row_offset[j]`` on of the
    stacked table ``contraction`` (UniformTable.stacked: a lookup there gives the floats of j's own
    table bit for bit); the per-design numbers are arrays indexed by design (all SI).
    """

    models: tuple[SectionModel, ...]
    model: str
    flux_grid: FloatArray  # [W/m^2], shared
    contraction: UniformTable  # the stacked contraction (and bulge) tables
    row_offset: IntArray  # (D,) first row of each design's table in ``contraction``
    pouch_length: FloatArray  # (D,) l0 [m]
    spine_diameter: FloatArray  # (D,) [m]
    curvature_gain: FloatArray  # (D,) [-]
    constant_spacing: FloatArray | None  # (D,) d [m] in the paper model; None: from geometry
    # (section length [m], steps) -> (actuated fraction (D, steps), star-marker step (D,)); see actuation
    _actuation: dict[tuple[float, int], tuple[FloatArray, IntArray]] = field(
        default_factory=dict, init=False, repr=False, compare=False
    )

    @classmethod
    def from_models(cls, models: Sequence[SectionModel]) -> SectionStack:
        """Stack section models that share the contraction model and the flux grid, and all have a
        constant spacing or all none (ValueError otherwise)."""
        ms = tuple(models)
        if not ms:
            raise ValueError("a section stack needs at least one section model")
        first = ms[0]
        if any(m.model != first.model for m in ms):
            raise ValueError("stacked section models must share the contraction model")
        if any(m.flux_grid is not first.flux_grid and not np.array_equal(m.flux_grid, first.flux_grid) for m in ms):
            raise ValueError("stacked section models must share the flux grid")
        constant = first.constant_spacing is not None
        if any((m.constant_spacing is not None) != constant for m in ms):
            raise ValueError("stacked section models must all have a constant spacing or all none")
        if len(ms) == 1:
            table, rows = first.contraction, np.zeros(1, dtype=np.intp)
        else:
            table, rows = UniformTable.stacked([m.contraction for m in ms])
        return cls(
            models=ms,
            model=first.model,
            flux_grid=first.flux_grid,
            contraction=table,
            row_offset=rows,
            pouch_length=np.array([m.pouch_length for m in ms], dtype=float),
            spine_diameter=np.array([m.spine_diameter for m in ms], dtype=float),
            curvature_gain=np.array([m.curvature_gain for m in ms], dtype=float),
            constant_spacing=(np.array([m.constant_spacing for m in ms], dtype=float) if constant else None),
        )

    def __len__(self) -> int:
        return len(self.models)

    def actuation(self, section_length: float, n_steps: int) -> tuple[FloatArray, IntArray]:
        """Each design's actuated fraction of the sections k = 0 .. n_steps - 1 of ``section_length``
        [m] (Design.actuated_fraction), shape (D, n_steps), and the step after which its star marker
        (the end of the pouch-carrying part) is taken, shape (D,). Kept per (section_length, n_steps).
        """
        key = (float(section_length), int(n_steps))
        got = self._actuation.get(key)
        if got is None:
            ds = key[0]
            s0 = np.arange(key[1]) * ds
            act = np.array([m.design.actuated_fraction(s0, s0 + ds) for m in self.models], dtype=float)
            act = act.reshape(len(self.models), key[1])
            # 1e-9: a part ending on a section boundary, up to rounding, ends with that section
            ends = [max(hi for _, hi in m.design.ppsa_intervals()) for m in self.models]
            star = np.array([int(math.ceil(e / ds - 1e-9)) for e in ends], dtype=np.intp)
            got = (act, star)
            self._actuation[key] = got
        return got


def build_section_model(
    design: Design,
    calibration: Calibration = IDENTITY,
    model: str = "physics",
    *,
    ambient_temperature: float | None = None,
) -> SectionModel:
    """Tabulate a design's contraction curve and spacing for the simulator.

    Parameters
    ----------
    design : Design
    calibration : Calibration
        Corrections from lab data (identity by default).
    model : {"physics", "paper"}
        Contraction model (module docstring).
    ambient_temperature : float, optional
        Room temperature [K]; default the design's.
    """
    if model not in MODELS:
        raise InputError("model", model, "must be one of " + ", ".join(MODELS))
    bulge = np.asarray(bulge_half_thickness(GAMMA_GRID, design.pouch_length_m), dtype=float)
    if calibration.contraction_fit is not None:
        c = calibration.contraction_fit
        gamma = sigmoid(FLUX_GRID, c["c1"], c["c2"], c["c3"])
    elif model == "paper":
        gamma = paper_contraction_vs_flux(FLUX_GRID)
    else:
        gamma = np.asarray(
            contraction_vs_flux(
                FLUX_GRID,
                design,
                ambient_temperature=ambient_temperature,
                correction=dict(calibration.pouch_correction) or None,
            ),
            dtype=float,
        )
    constant = None
    if model == "paper":
        plateau = (
            float(PAPER_CONTRACTION_VS_FLUX["c1"])
            if calibration.contraction_fit is None
            else float(calibration.contraction_fit["c1"])
        )
        constant = float(
            ppsa_spacing(design.spine_diameter_m, bulge_half_thickness(plateau, design.pouch_length_m), 0.0)
        )
    return SectionModel(
        design=design,
        model=model,
        pouch_length=design.pouch_length_m,
        spine_diameter=design.spine_diameter_m,
        flux_grid=FLUX_GRID,
        gamma_grid=np.clip(gamma, 0.0, GAMMA_GRID[-1]),
        constant_spacing=constant,
        bulge_grid=bulge,
        curvature_gain=calibration.curvature_gain,
    )


__all__ = [
    "SUMMARY_STRIDE",
    "CurveSummary",
    "FLUX_GRID",
    "FLUX_STEP",
    "GAMMA_GRID",
    "MODELS",
    "SectionModel",
    "SectionStack",
    "UniformTable",
    "build_section_model",
    "curve_summaries",
    "half_max_flux",
    "paper_contraction_vs_flux",
    "sigmoid",
]
