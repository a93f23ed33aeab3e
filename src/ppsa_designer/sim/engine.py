"""Forward growth simulator: where a robot grows in a scene (quasi-static, vectorised).

The paper's model is quasi-static: a section's flux depends only on where the sections between it
and the base have put it, so one pass from base to tip gives the settled pose. The engine grows B
robots at once in sections of :data:`~ppsa_designer.constants.SECTION_LENGTH` of grown length; each
step is a handful of numpy operations on arrays of length B. The robots may be of one design (a
SectionModel) or of several (a model.SectionStack and each robot's design index): every robot then
takes its own design's table, l0, spacing and actuated fraction, and grows bit for bit as it would in
a run of its design alone, while the loop's per-section overhead is shared by all the designs.

Per section:

1. flux of every lamp at the section (light.py law), split onto the left and right PPSA lines by
   the shading rule;
2. each side's contraction from the design's tabulated contraction curve (model.py);
3. the section bends by the trapezoid model (pose.py) times the fraction of the section that carries
   pouches; the centreline advances by the grown length times 1 - (gamma_l + gamma_r) / 2;
4. a tip that would enter an obstacle slides along its surface (the body takes the surface's
   tangent) or, meeting it nearly head on (within :data:`BLOCK_ANGLE` of the normal), is blocked;
5. a tip inside the target stops the robot (reached).

Shading rules (``shading=``):

``"paper"`` (default, the paper's rule for the hit test): a lamp lights only the PPSA line on its
side of the body until the body has turned parallel to the lamp's axis (pointing into the lamp),
then lights both lines equally, so the body stops turning there.
``"bearing"``: the same, with "pointing at the lamp" (the direction from the section to the lamp)
in place of the lamp's axis; more natural for several lamps or a lamp seen from the side.
In both, a section never turns past the direction at which the lamp would light both sides.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ppsa_designer.constants import SECTION_LENGTH
from ppsa_designer.errors import InputError
from ppsa_designer.model.section import SectionModel, SectionStack, UniformTable
from ppsa_designer.physics.light import MIN_DISTANCE, LampProfile
from ppsa_designer.physics.pose import half_bend, ppsa_spacing
from ppsa_designer.types import ArrayLike, BoolArray, FloatArray, IntArray

_MIN_D2 = MIN_DISTANCE**2

if TYPE_CHECKING:
    from shapely.geometry import Polygon

    from ppsa_designer.model.design import Design
    from ppsa_designer.model.scene import CircleObstacle, Lamp, PolygonObstacle, Target

STOP_REASONS = ("reached_target", "full_length", "blocked")
REACHED, FULL_LENGTH, BLOCKED = 0, 1, 2

#: A tip meeting an obstacle within this angle of its surface normal is blocked [rad] (CHOICE: vine
#: robots slide along surfaces they meet obliquely; head on they buckle or stall. 5 deg).
BLOCK_ANGLE = math.radians(5.0)

#: A body within this angle [rad] of a lamp's aim counts as aligned with it: both PPSA lines are lit
#: (the paper's rule). Turning is clipped to land exactly on the aim, so without a tolerance rounding
#: (1e-16) would decide whether the shaded side is active.
ALIGNED = 1e-9


@dataclass(frozen=True)
class LampArrays:
    """Lamps resolved for the engine (positions, unit facings, effective c1 with scale, c2, n)."""

    position: FloatArray  # (L, 2) [m]
    facing: FloatArray  # (L, 2) [-]
    c1: FloatArray  # (L,) [W m^(c2-2)], scale included
    c2: FloatArray  # (L,) [-]
    exponent: FloatArray  # (L,) [-]

    @classmethod
    def from_lamps(
        cls,
        lamps: Iterable[Lamp],
        *,
        flux_scale: float = 1.0,
        flux_fit: Mapping[str, float] | None = None,
        design: Design | None = None,
        correction: Mapping[str, float] | None = None,
    ) -> LampArrays:
        """From scene lamps; a calibration's flux_fit replaces c1, c2 and flux_scale multiplies.

        A lamp with a ``source`` (greybody disc, sun) takes that source's lamp-equivalent law for
        ``design`` (its optics and the correction's absorber_absorptance; the paper's design if
        None); the lamp calibration (flux_fit, flux_scale) does not apply to it.
        """
        pos: list[tuple[float, float]] = []
        fac: list[tuple[float, float]] = []
        c1: list[float] = []
        c2: list[float] = []
        n: list[float] = []
        for lamp in lamps:
            prof: LampProfile = lamp.profile
            source = getattr(lamp, "source", None)
            if source is not None:
                if design is not None:
                    from ppsa_designer.physics.pouch import resolve_correction

                    prof = source.profile_for(design, resolve_correction(correction)["absorber_absorptance"])
                a, b, scale = prof.c1, prof.c2, lamp.scale
            else:
                a, b = (flux_fit["c1"], flux_fit["c2"]) if flux_fit is not None else (prof.c1, prof.c2)
                scale = lamp.scale * flux_scale
            pos.append(lamp.position_m)
            fac.append(lamp.facing)
            c1.append(a * scale)
            c2.append(b)
            n.append(prof.angular_exponent)
        return cls(
            np.array(pos, float), np.array(fac, float), np.array(c1, float), np.array(c2, float), np.array(n, float)
        )


def side_fluxes(
    px: FloatArray, py: FloatArray, hx: FloatArray, hy: FloatArray, lamps: LampArrays, shading: str = "paper"
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Flux on the left and right PPSA lines of sections at (px, py) with headings (hx, hy).

    Parameters
    ----------
    px, py : numpy.ndarray
        Section positions [m].
    hx, hy : numpy.ndarray
        Unit headings [-].
    lamps : LampArrays
    shading : {"paper", "bearing"}
        The shading rule (module docstring).

    Returns
    -------
    (q_left, q_right, lim_left, lim_right)
        Fluxes [W/m^2] and, per side, the angle [rad] the body may still turn toward that side
        before it reaches the aim of a lamp that lights only that side (inf where none does). With
        one lamp the two limits are the same array: the lamp lights one side only, so the body can
        only turn that way.
    """
    paper_rule = shading == "paper"
    ql: FloatArray | None = None
    qr = lim_l = lim_r = ql
    for j in range(lamps.position.shape[0]):
        lx, ly = lamps.position[j]
        bx, by = -lamps.facing[j, 0], -lamps.facing[j, 1]  # into the lamp
        n = lamps.exponent[j]
        rx = lx - px
        ry = ly - py
        lr2 = np.log(np.maximum(rx * rx + ry * ry, _MIN_D2))  # log r^2
        if n > 0:
            u = rx * bx + ry * by  # r cos(alpha); <= 0 behind the lamp
            q = np.exp(n * np.log(np.maximum(u, 1e-300)) - 0.5 * (lamps.c2[j] + n) * lr2 + math.log(lamps.c1[j]))
        else:
            q = np.exp(math.log(lamps.c1[j]) - 0.5 * lamps.c2[j] * lr2)
        side = hx * ry - hy * rx  # > 0: lamp on the left
        if paper_rule:
            ax, ay = bx, by
        else:
            r = np.exp(0.5 * lr2)
            ax, ay = rx / r, ry / r
        cr = hx * ay - hy * ax  # > 0: the aim lies to the left
        to_left = (side > 0) & (cr > ALIGNED)
        to_right = (side < 0) & (cr < -ALIGNED)
        ang = np.arctan2(np.abs(cr), hx * ax + hy * ay)
        qlj = q * ~to_right
        qrj = q * ~to_left
        if lamps.position.shape[0] == 1:
            lim = np.where(to_left | to_right, ang, np.inf)
            return qlj, qrj, lim, lim
        llj = np.where(to_left, ang, np.inf)
        lrj = np.where(to_right, ang, np.inf)
        if ql is None or qr is None or lim_l is None or lim_r is None:
            ql, qr, lim_l, lim_r = qlj, qrj, llj, lrj
        else:
            ql, qr = ql + qlj, qr + qrj
            lim_l, lim_r = np.minimum(lim_l, llj), np.minimum(lim_r, lrj)
    if ql is None or qr is None or lim_l is None or lim_r is None:
        raise InputError("lamps", [], "the engine needs at least one lamp")
    return ql, qr, lim_l, lim_r


@dataclass
class BatchResult:
    """What the engine returns for B robots (SI)."""

    reached: BoolArray  # (B,) bool
    stop_reason: NDArray[np.int8]  # (B,) int, index into STOP_REASONS
    tip: FloatArray  # (B, 2) [m]
    heading: FloatArray  # (B, 2) [-]
    grown: FloatArray  # (B,) grown length when stopped [m]
    actuated_end: FloatArray  # (B, 2) [m] end of the pouch-carrying section (paper's star marker)
    path: FloatArray | None = None  # (B, N+1, 2) [m]; rows after a robot stops repeat its tip
    gamma_left: FloatArray | None = None  # (B, N+1) [-] contraction of the left line at each point
    gamma_right: FloatArray | None = None  # (B, N+1) [-]
    n_points: IntArray | None = None  # (B,) valid path points


def _circle_arrays(
    obstacles: Iterable[CircleObstacle | PolygonObstacle],
) -> tuple[list[CircleObstacle], list[PolygonObstacle]]:
    from ppsa_designer.model.scene import CircleObstacle

    circles = [o for o in obstacles if isinstance(o, CircleObstacle)]
    polys = [o for o in obstacles if not isinstance(o, CircleObstacle)]
    return circles, polys


def _slide(
    px: FloatArray | None,
    py: FloatArray | None,
    hx: FloatArray | float,
    hy: FloatArray | float,
    step: FloatArray | None,
    nx: FloatArray,
    ny: FloatArray,
) -> tuple[FloatArray, FloatArray, BoolArray]:
    """Tangent direction at a contact with outward normal (nx, ny), and whether it is head on."""
    tx, ty = -ny, nx
    flip = tx * hx + ty * hy < 0
    tx = np.where(flip, -tx, tx)
    ty = np.where(flip, -ty, ty)
    head_on = (tx * hx + ty * hy) < math.sin(BLOCK_ANGLE)
    return tx, ty, head_on


def _start_state(
    base: ArrayLike, heading: ArrayLike, length: ArrayLike
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    """Validated start of B robots: base x, y [m], unit heading x, y [-], grown lengths (B,) [m]."""
    b = np.atleast_2d(np.asarray(base, dtype=float))
    B = b.shape[0]
    h0 = np.broadcast_to(np.asarray(heading, dtype=float), (B, 2))
    hn = np.hypot(h0[:, 0], h0[:, 1])
    if np.any(hn == 0):
        raise InputError("heading", h0.tolist(), "must be non-zero directions")
    L = np.broadcast_to(np.asarray(length, dtype=float), (B,)).copy()
    return b[:, 0].copy(), b[:, 1].copy(), h0[:, 0] / hn, h0[:, 1] / hn, L


def _perturbations(
    B: int, flux_gain: ArrayLike | None, flux_offset: ArrayLike | None, bend_gain: ArrayLike | None
) -> tuple[FloatArray, FloatArray, FloatArray] | None:
    """Per-robot (flux gain, flux offset, bend gain), shape (B,); None when there are none."""
    if flux_gain is None and flux_offset is None and bend_gain is None:
        return None
    fgain = np.broadcast_to(np.asarray(1.0 if flux_gain is None else flux_gain, dtype=float), (B,))
    foff = np.broadcast_to(np.asarray(0.0 if flux_offset is None else flux_offset, dtype=float), (B,))
    bgain = np.broadcast_to(np.asarray(1.0 if bend_gain is None else bend_gain, dtype=float), (B,))
    return fgain, foff, bgain


def _prepared_polygons(polys: Sequence[PolygonObstacle]) -> list[Polygon]:
    """Shapely polygons of the obstacles, prepared for fast point tests."""
    import shapely
    from shapely.geometry import Polygon

    poly_geoms = [Polygon(o.vertices_m) for o in polys]
    for g in poly_geoms:
        shapely.prepare(g)
    return poly_geoms


def _slide_on_circles(
    circles: Sequence[CircleObstacle],
    alive: BoolArray,
    reason: NDArray[np.int8],
    px: FloatArray,
    py: FloatArray,
    hx: FloatArray,
    hy: FloatArray,
    mx: FloatArray,
    my: FloatArray,
    stepv: FloatArray,
    nx_: FloatArray,
    ny_: FloatArray,
    nhx: FloatArray,
    nhy: FloatArray,
) -> None:
    """Step 4 (module docstring) for circles: tips that would enter one slide along it or are blocked.

    Updates the new positions (nx_, ny_), headings (nhx, nhy), ``reason`` and ``alive`` in place.
    """
    for ob in circles:
        cx, cy = ob.center_m
        rr = ob.radius_m
        inside = alive & ((nx_ - cx) ** 2 + (ny_ - cy) ** 2 < rr * rr)
        if inside.any():
            idx = np.nonzero(inside)[0]
            ox, oy = px[idx] - cx, py[idx] - cy
            on = np.maximum(np.hypot(ox, oy), 1e-12)
            tx, ty, head_on = _slide(px[idx], py[idx], mx[idx], my[idx], None, ox / on, oy / on)
            st = stepv[idx] if np.ndim(stepv) else stepv
            qx, qy = px[idx] + st * tx, py[idx] + st * ty
            qd = np.maximum(np.hypot(qx - cx, qy - cy), 1e-12)
            scale = np.maximum(rr * (1 + 1e-9) / qd, 1.0)
            qx, qy = cx + (qx - cx) * scale, cy + (qy - cy) * scale
            blocked = idx[head_on]
            ok = idx[~head_on]
            nx_[ok], ny_[ok] = qx[~head_on], qy[~head_on]
            nhx[ok], nhy[ok] = tx[~head_on], ty[~head_on]
            nx_[blocked], ny_[blocked] = px[blocked], py[blocked]
            nhx[blocked], nhy[blocked] = hx[blocked], hy[blocked]
            reason[blocked] = BLOCKED
            alive[blocked] = False


def _slide_on_polygons(
    poly_geoms: Sequence[Polygon],
    alive: BoolArray,
    reason: NDArray[np.int8],
    px: FloatArray,
    py: FloatArray,
    hx: FloatArray,
    hy: FloatArray,
    mx: FloatArray,
    my: FloatArray,
    stepv: FloatArray,
    nx_: FloatArray,
    ny_: FloatArray,
    nhx: FloatArray,
    nhy: FloatArray,
) -> None:
    """Step 4 (module docstring) for polygons, one contact at a time; in place as :func:`_slide_on_circles`."""
    import shapely
    from shapely.geometry import Point

    for geom in poly_geoms:
        inside = alive & shapely.contains_xy(geom, nx_, ny_)
        if inside.any():
            ring = geom.exterior
            for i in np.nonzero(inside)[0]:
                pnt = Point(px[i], py[i])
                sproj = ring.project(pnt)
                near = ring.interpolate(sproj)
                ox, oy = px[i] - near.x, py[i] - near.y
                on = math.hypot(ox, oy)
                if on < 1e-12:  # on the boundary: normal from the local edge direction
                    a1 = ring.interpolate(sproj - 1e-4)
                    a2 = ring.interpolate(sproj + 1e-4)
                    ex, ey = a2.x - a1.x, a2.y - a1.y
                    en = math.hypot(ex, ey) or 1.0
                    ox, oy, on = ey / en, -ex / en, 1.0
                    if geom.contains(Point(near.x + ox * 1e-6, near.y + oy * 1e-6)):
                        ox, oy = -ox, -oy
                tx, ty, head_on = _slide(None, None, mx[i], my[i], None, np.array(ox / on), np.array(oy / on))
                st = float(stepv[i] if np.ndim(stepv) else stepv)
                if bool(head_on):
                    nx_[i], ny_[i], nhx[i], nhy[i] = px[i], py[i], hx[i], hy[i]
                    reason[i] = BLOCKED
                    alive[i] = False
                    continue
                qx, qy = px[i] + st * float(tx), py[i] + st * float(ty)
                if geom.contains(Point(qx, qy)):  # corner: stop at the surface
                    q = ring.interpolate(ring.project(Point(qx, qy)))
                    qx, qy = q.x + (ox / on) * 1e-9, q.y + (oy / on) * 1e-9
                nx_[i], ny_[i], nhx[i], nhy[i] = qx, qy, float(tx), float(ty)


class _Recorder:
    """The path and both lines' contractions at every point of B robots (``record=True``)."""

    def __init__(self, B: int, n_steps: int, px: FloatArray, py: FloatArray) -> None:
        self.path = np.empty((B, n_steps + 1, 2))
        self.path[:, 0, 0], self.path[:, 0, 1] = px, py
        self.gl_rec = np.zeros((B, n_steps + 1))
        self.gr_rec = np.zeros((B, n_steps + 1))
        self.npts = np.ones(B, dtype=int)

    def step(
        self,
        k: int,
        px: FloatArray,
        py: FloatArray,
        gl: FloatArray | float,
        gr: FloatArray | float,
        was_alive: BoolArray,
        reason: NDArray[np.int8],
    ) -> None:
        """Point k + 1: robots that were still growing in step k move, the others repeat."""
        self.path[:, k + 1, 0], self.path[:, k + 1, 1] = px, py
        self.gl_rec[:, k + 1] = np.where(was_alive, gl, self.gl_rec[:, k])
        self.gr_rec[:, k + 1] = np.where(was_alive, gr, self.gr_rec[:, k])
        self.npts += was_alive & (reason != BLOCKED)

    def hold(self, k: int) -> None:
        """Every robot stopped in step k: the remaining points repeat point k + 1."""
        self.path[:, k + 2 :, :] = self.path[:, k + 1 : k + 2, :]
        self.gl_rec[:, k + 2 :] = self.gl_rec[:, k + 1 : k + 2]
        self.gr_rec[:, k + 2 :] = self.gr_rec[:, k + 1 : k + 2]

    def attach(self, res: BatchResult) -> None:
        res.path, res.gamma_left, res.gamma_right, res.n_points = self.path, self.gl_rec, self.gr_rec, self.npts


class _Output:
    """Each robot's final state at its original index in the batch.

    Without a recorded path, robots that have stopped are dropped from the engine's arrays; their
    state is written here first (:meth:`flush`).
    """

    def __init__(self, B: int) -> None:
        self.reason = np.full(B, FULL_LENGTH, dtype=np.int8)
        self.tip, self.head, self.star = np.empty((B, 2)), np.empty((B, 2)), np.empty((B, 2))
        self.grown = np.empty(B)

    def flush(
        self,
        mask: BoolArray,
        orig: IntArray,
        px: FloatArray,
        py: FloatArray,
        hx: FloatArray,
        hy: FloatArray,
        grown: FloatArray,
        reason: NDArray[np.int8],
        star: FloatArray,
    ) -> None:
        """Write the robots selected by ``mask`` (of the current arrays; ``orig`` their batch indices)."""
        idx = orig[mask]
        sx, sy = star[mask, 0], star[mask, 1]
        unset = np.isnan(sx)
        self.star[idx, 0] = np.where(unset, px[mask], sx)
        self.star[idx, 1] = np.where(unset, py[mask], sy)
        self.tip[idx, 0], self.tip[idx, 1] = px[mask], py[mask]
        self.head[idx, 0], self.head[idx, 1] = hx[mask], hy[mask]
        self.grown[idx] = grown[mask]
        self.reason[idx] = reason[mask]

    def result(self) -> BatchResult:
        return BatchResult(
            reached=self.reason == REACHED,
            stop_reason=self.reason,
            tip=self.tip,
            heading=self.head,
            grown=self.grown,
            actuated_end=self.star,
        )


#: The engine turns a section by the 4th/5th-order series for cos and sin of the half bend when
#: every robot's |half| < 0.05 rad, i.e. half^2 < 2.5e-3 [rad^2] (series error below 2e-11; at 5 mm
#: sections the half bend stays under 0.02 rad), else by np.cos and np.sin.
_SERIES_H2 = 2.5e-3


def _series_cos_sin(half: FloatArray, h2: FloatArray) -> tuple[FloatArray, FloatArray]:
    """(cos, sin) of small angles ``half`` [rad] by their 4th/5th-order series; ``h2`` = half^2."""
    ch: FloatArray = 1.0 + h2 * (h2 * (1.0 / 24.0) - 0.5)
    sh: FloatArray = half * (1.0 + h2 * (h2 * (1.0 / 120.0) - 1.0 / 6.0))
    return ch, sh


class _Designs:
    """Each robot's design in a run: its table rows, l0, spine diameter, spacing and bend gain.

    With one design in the run these are that design's numbers (floats, as a lone section model
    gives them); with several, arrays over the robots, gathered from the stack by design index.
    Elementwise arithmetic gives the same floats either way, so a robot grows bit for bit as it
    would in a run of its design alone.
    """

    def __init__(self, stack: SectionStack, design_index: IntArray, section_length: float, n_steps: int) -> None:
        self.table = stack.contraction
        self.n_designs = len(stack)
        act, star_step = stack.actuation(section_length, n_steps)
        present = np.unique(design_index)
        self.single = present.size == 1
        gain = stack.curvature_gain / stack.pouch_length  # (D,) [1/m]
        self.di = design_index
        if self.single:
            j = int(present[0])
            self.act_t = act[j]  # (n_steps,)
            self.star_step: IntArray | int = int(star_step[j])
            off = int(stack.row_offset[j])
            self.rows: IntArray | int | None = off if off else None
            self.l0: FloatArray | float = float(stack.pouch_length[j])
            self.spine: FloatArray | float = float(stack.spine_diameter[j])
            cs = stack.constant_spacing
            self.spacing: FloatArray | float | None = None if cs is None else float(cs[j])
            self.gain: FloatArray | float = float(gain[j])
            self.star_steps = {int(star_step[j])}
        else:
            self.act_t = np.ascontiguousarray(act.T)  # (n_steps, D)
            self.act_any = act[present].max(axis=0) > 0.0  # (n_steps,) some robot's section bends
            self.act_all = act[present].min(axis=0) > 0.0  # every robot's section bends
            self._stack_numbers = (stack.row_offset, stack.pouch_length, stack.spine_diameter, stack.constant_spacing)
            self._star_by_design = star_step
            self._gain_by_design = gain
            self.star_steps = {int(star_step[j]) for j in present}
            self._gather()

    def _gather(self) -> None:
        """The per-robot arrays of several designs from the current design indices."""
        rows, l0, spine, cs = self._stack_numbers
        di = self.di
        r = rows[di]
        self.rows = np.concatenate([r, r])  # the lookup takes both sides' fluxes at once
        self.l0, self.spine = l0[di], spine[di]
        self.spacing = None if cs is None else cs[di]
        self.gain = self._gain_by_design[di]
        self.star_step = self._star_by_design[di]

    def keep(self, mask: BoolArray) -> None:
        """Drop the robots not in ``mask`` (stopped robots leaving the engine's arrays)."""
        self.di = self.di[mask]
        if not self.single:
            self._gather()

    def all_below(self, values: FloatArray, limit: float) -> BoolArray:
        """Per robot: whether every robot of its design has a value below ``limit`` (NaN is not)."""
        top = np.full(self.n_designs, -np.inf)
        np.maximum.at(top, self.di, values)  # NaN propagates, as in values.max()
        below: BoolArray = (top < limit)[self.di]
        return below

    def fraction(self, k: int) -> tuple[FloatArray | float, bool, bool]:
        """Actuated fraction of step k per robot, and whether any / every robot's is > 0."""
        if self.single:
            a: float = self.act_t[k]
            return a, a > 0.0, a > 0.0
        return self.act_t[k][self.di], bool(self.act_any[k]), bool(self.act_all[k])


def _half_bends(
    des: _Designs,
    lamps: LampArrays,
    shading: str,
    px: FloatArray,
    py: FloatArray,
    hx: FloatArray,
    hy: FloatArray,
    scale: FloatArray | float,
    pert: tuple[FloatArray, FloatArray, FloatArray] | None,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Steps 1-3 (module docstring) for one section of B robots: (gamma_left, gamma_right, half bend).

    ``des`` holds each robot's design (table rows, l0, spacing); ``scale`` is the curvature gain
    over l0 times the actuated fraction and the grown length of the step; the half bend [rad] is
    limited so that the heading never passes a lamp's aim.
    """
    ql, qr, lim_l, lim_r = side_fluxes(px, py, hx, hy, lamps, shading)
    if pert is not None:
        ql = np.maximum(ql * pert[0] + pert[1], 0.0)
        qr = np.maximum(qr * pert[0] + pert[1], 0.0)
    B = px.shape[0]
    d: FloatArray | float
    if des.spacing is not None:
        g = des.table(np.concatenate([ql, qr]), des.rows)
        d = des.spacing
    else:
        g, h = des.table.both(np.concatenate([ql, qr]), des.rows)
        d = ppsa_spacing(des.spine, h[:B], h[B:])
    gl, gr = g[:B], g[B:]
    half: FloatArray = half_bend(gl, gr, des.l0, d) * scale
    if pert is not None:
        half *= pert[2]
    if lim_l is lim_r:
        lim = 0.5 * lim_l
        half = np.minimum(np.maximum(half, -lim), lim)
    else:
        half = np.minimum(np.maximum(half, -0.5 * lim_r), 0.5 * lim_l)
    return gl, gr, half


def _design_index(
    model: SectionModel | SectionStack, design_index: ArrayLike | None, B: int
) -> tuple[SectionStack, IntArray]:
    """The run's stack and each robot's design in it (a lone section model is a stack of one)."""
    if isinstance(model, SectionModel):
        if design_index is not None:
            raise InputError("design_index", design_index, "is only for a SectionStack")
        return SectionStack.from_models([model]), np.zeros(B, dtype=np.intp)
    if design_index is None:
        raise InputError("design_index", None, "a SectionStack needs each robot's design index")
    di = np.asarray(design_index)
    if di.shape != (B,) or di.dtype.kind not in "iu" or (B and (di.min() < 0 or di.max() >= len(model))):
        raise InputError("design_index", di.tolist(), f"must be {B} whole numbers from 0 to {len(model) - 1}")
    return model, di.astype(np.intp)


def simulate_batch(
    model: SectionModel | SectionStack,
    base: ArrayLike,
    heading: ArrayLike,
    length: ArrayLike,
    lamps: LampArrays,
    *,
    design_index: ArrayLike | None = None,
    target: Target | None = None,
    obstacles: Iterable[CircleObstacle | PolygonObstacle] = (),
    shading: str = "paper",
    section_length: float = SECTION_LENGTH,
    record: bool = False,
    miss_beyond_x: float | None = None,
    flux_gain: ArrayLike | None = None,
    flux_offset: ArrayLike | None = None,
    bend_gain: ArrayLike | None = None,
) -> BatchResult:
    """Grow B robots, of one design or of several, in one scene (module docstring).

    Over 80 lines because the loop over sections (about 80) stays one piece: the robots' state is a
    dozen local arrays (positions, headings, masks, grown length, stop reason, star marker) that
    every step rebinds and that shrink when stopped robots are dropped, so cutting the step further
    would pass and return most of them every step. What stands alone is in helpers: the robots'
    designs (:class:`_Designs`), the turn of a section (:func:`_half_bends`, steps 1-3), obstacles
    (step 4), the recorded path and the output.

    Robots of several designs (a SectionStack and ``design_index``) grow exactly as each would in a
    run of its own design: every robot's numbers are its design's, and a robot whose section carries
    no pouches while others' do is turned by exactly 0 (cos 1, sin 0) and advances by its grown
    length, and the choice of the cos/sin series is each design's. "Alone" means a run of the same
    robots of that design; one caveat: a run whose robots all have one length ends after
    ceil(L / ds - 1e-9) sections, a run of several lengths stops each robot once its grown length is
    within 1e-12 m of L, so a design whose robots share a length that is within ~1e-9 sections of
    a whole number of sections, stacked with robots of other lengths, can grow one more (tiny)
    section than alone. Running many designs at once shares the loop's per-section overhead.

    Parameters
    ----------
    model : SectionModel or SectionStack
        The design's tabulated contraction and spacing (model.build_section_model), or several
        designs' (model.SectionStack.from_models) with ``design_index``.
    base : array_like, shape (B, 2)
        Base points [m].
    heading : array_like, shape (B, 2)
        Initial unit headings [-].
    length : array_like, shape (B,) or float
        Grown length of each robot [m].
    lamps : LampArrays
    design_index : array_like of int, shape (B,), optional
        With a SectionStack: the design (index into the stack) of each robot.
    target : scene.Target, optional
    obstacles : sequence of scene obstacles
    shading : {"paper", "bearing"}
    section_length : float
        Grown length per section [m].
    record : bool
        Keep the path and the contractions at every point.
    miss_beyond_x : float, optional
        Stop a robot (as not reached, reason full_length) once its tip is beyond this x [m]. Only for
        scenes where x cannot decrease, such as the paper's hit test (hittest.py says why).
    flux_gain, flux_offset, bend_gain : array_like, shape (B,), optional
        Per-robot perturbations for Monte Carlo runs (robustness.py): each side's flux becomes
        max(gain q + offset, 0) [W/m^2] and each bend is multiplied by bend_gain [-].
    """
    if shading not in ("paper", "bearing"):
        raise InputError("shading", shading, "must be 'paper' or 'bearing'")
    px, py, hx, hy, L = _start_state(base, heading, length)
    B = px.shape[0]
    stack, di = _design_index(model, design_index, B)
    ds = float(section_length)
    n_steps = int(math.ceil(L.max() / ds - 1e-9))
    des = _Designs(stack, di, ds, n_steps)

    alive = np.ones(B, dtype=bool)
    reason = np.full(B, FULL_LENGTH, dtype=np.int8)
    grown = np.zeros(B)
    star = np.full((B, 2), np.nan)
    same_length = bool(np.all(L == L[0]))
    circles, polys = _circle_arrays(obstacles)
    poly_geoms = _prepared_polygons(polys) if polys else []
    rec = _Recorder(B, n_steps, px, py) if record else None

    box = target.axis_aligned_bounds() if target is not None else None

    ones = np.ones(B)
    pert = _perturbations(B, flux_gain, flux_offset, bend_gain)
    # without a recorded path, robots that have stopped are dropped from the arrays (their final
    # state is written out at their original index) once a quarter of the batch has stopped
    orig = np.arange(B)
    out = _Output(B)

    gl: FloatArray | float
    gr: FloatArray | float
    step_len: FloatArray | float
    for k in range(n_steps):
        was_alive = alive.copy() if record else alive
        a_k, any_act, all_act = des.fraction(k)
        if same_length:
            step_len = min(ds, L[0] - k * ds)
        else:
            step_len = np.clip(L - k * ds, 0.0, ds)
        if any_act:
            gl, gr, half = _half_bends(des, lamps, shading, px, py, hx, hy, des.gain * a_k * step_len, pert)
            if not all_act:  # robots whose section carries no pouches turn by exactly 0
                flat = a_k == 0.0
                half[flat] = 0.0
                if record:
                    gl[flat] = 0.0
                    gr[flat] = 0.0
            all_alive = bool(alive.all())
            if not all_alive:
                half *= alive
            # rotate by half (mid-section heading) then by the other half; |half| < 0.02 rad, so the
            # 4th/5th-order series for cos/sin where the bend is small (always at 5 mm sections)
            h2 = half * half
            if h2.max() < _SERIES_H2:
                ch, sh = _series_cos_sin(half, h2)
            else:
                ch, sh = np.cos(half), np.sin(half)
                if not des.single:  # the choice is each design's, as in a run of its robots alone
                    small = des.all_below(h2, _SERIES_H2)
                    if small.any():
                        ch[small], sh[small] = _series_cos_sin(half[small], h2[small])
            mx = hx * ch - hy * sh
            my = hx * sh + hy * ch
            nhx = mx * ch - my * sh
            nhy = mx * sh + my * ch
            adv = step_len * (1.0 - (0.5 * a_k) * (gl + gr))
        else:
            gl = gr = np.zeros(B) if record else 0.0
            mx, my, nhx, nhy = hx, hy, hx.copy(), hy.copy()
            adv = step_len * ones
            all_alive = bool(alive.all())
        stepv = adv if all_alive else adv * alive
        nx_ = px + stepv * mx
        ny_ = py + stepv * my
        # obstacles: slide along, or block
        if circles:
            _slide_on_circles(circles, alive, reason, px, py, hx, hy, mx, my, stepv, nx_, ny_, nhx, nhy)
        if poly_geoms:
            _slide_on_polygons(poly_geoms, alive, reason, px, py, hx, hy, mx, my, stepv, nx_, ny_, nhx, nhy)
        px, py, hx, hy = nx_, ny_, nhx, nhy
        if circles or polys:  # a robot blocked in this step does not grow in it
            all_alive = bool(alive.all())
        grown += step_len if all_alive else step_len * alive
        if k + 1 in des.star_steps:  # the end of some robots' pouch-carrying part
            at_end = alive if des.single else alive & (des.star_step == k + 1)
            star[:, 0] = np.where(at_end, px, star[:, 0])
            star[:, 1] = np.where(at_end, py, star[:, 1])
        if target is not None:
            if box is not None:
                inside = (px >= box[0]) & (px <= box[1]) & (py >= box[2]) & (py <= box[3])
            else:
                inside = target.contains(px, py)
            hit = alive & inside
            if hit.any():
                reason[hit] = REACHED
                alive &= ~hit
                first = hit & np.isnan(star[:, 0])
                star[first, 0], star[first, 1] = px[first], py[first]
        if rec is not None:
            rec.step(k, px, py, gl, gr, was_alive, reason)
        if not same_length:
            alive &= (k + 1) * ds < L - 1e-12
        if miss_beyond_x is not None:
            alive &= px <= miss_beyond_x
        if not alive.any():
            if rec is not None:
                rec.hold(k)
            break
        if rec is None:
            n_alive = int(np.count_nonzero(alive))
            if n_alive <= 0.75 * B:
                out.flush(~alive, orig, px, py, hx, hy, grown, reason, star)
                keep = alive
                orig = orig[keep]
                px, py, hx, hy = px[keep], py[keep], hx[keep], hy[keep]
                grown, reason, star = grown[keep], reason[keep], star[keep]
                des.keep(keep)
                if pert is not None:
                    pert = (pert[0][keep], pert[1][keep], pert[2][keep])
                if not same_length:
                    L = L[keep]
                B = n_alive
                alive = np.ones(B, dtype=bool)
                ones = np.ones(B)
    out.flush(np.ones(B, dtype=bool), orig, px, py, hx, hy, grown, reason, star)
    res = out.result()
    if rec is not None:
        rec.attach(res)
    return res


# ------------------------------------------------------------------ scalar reference
def simulate_scalar(
    model: SectionModel,
    base: Sequence[float],
    heading: Sequence[float],
    length: float,
    lamps: LampArrays,
    *,
    target: Target | None = None,
    shading: str = "paper",
    section_length: float = SECTION_LENGTH,
) -> tuple[bool, tuple[float, float]]:
    """The same physics as :func:`simulate_batch` for one robot, one section at a time, in plain Python.

    The reference the vectorised engine is tested and benchmarked against (no obstacles).
    Returns (reached, tip).
    """
    ctab = model.contraction
    assert ctab.y2 is not None and ctab.dy2 is not None  # SectionModel tabulates the bulge with the contraction
    cy, cdy, by2, bdy2 = ctab.y.tolist(), ctab.dy.tolist(), ctab.y2.tolist(), ctab.dy2.tolist()

    def lookup(tab: UniformTable, y: list[float], dy: list[float], x: float) -> float:
        u = min(max((x - tab.x0) * tab.inv_h, 0.0), tab.x_last)
        i = int(u)
        return y[i] + (u - i) * dy[i]

    l0 = model.pouch_length
    design = model.design
    px, py = float(base[0]), float(base[1])
    hn = math.hypot(heading[0], heading[1])
    hx, hy = heading[0] / hn, heading[1] / hn
    ds = section_length
    n_steps = int(math.ceil(length / ds - 1e-9))
    intervals = design.ppsa_intervals()
    for k in range(n_steps):
        s_a, s_b = k * ds, min((k + 1) * ds, length)
        step = s_b - s_a
        cov = sum(max(0.0, min(s_b, hi) - max(s_a, lo)) for lo, hi in intervals)
        a_k = min(1.0, cov / ds) if ds > 0 else 0.0
        ql = qr = 0.0
        lim_l = lim_r = math.inf
        if a_k > 0:
            for j in range(lamps.position.shape[0]):
                rx = lamps.position[j, 0] - px
                ry = lamps.position[j, 1] - py
                r = max(math.hypot(rx, ry), MIN_DISTANCE)
                fx, fy = lamps.facing[j]
                n = lamps.exponent[j]
                q = lamps.c1[j] / r ** lamps.c2[j]
                if n > 0:
                    c = -(rx * fx + ry * fy) / r
                    q = q * c**n if c > 0 else 0.0
                side = hx * ry - hy * rx
                ax, ay = (-fx, -fy) if shading == "paper" else (rx / r, ry / r)
                cr = hx * ay - hy * ax
                dt = hx * ax + hy * ay
                excl = (side > 0 and cr > ALIGNED) or (side < 0 and cr < -ALIGNED)
                if not (excl and side < 0):
                    ql += q
                if not (excl and side > 0):
                    qr += q
                ang = math.atan2(abs(cr), dt)
                if excl and side > 0:
                    lim_l = min(lim_l, ang)
                if excl and side < 0:
                    lim_r = min(lim_r, ang)
            gl, gr = lookup(ctab, cy, cdy, ql), lookup(ctab, cy, cdy, qr)
            if model.constant_spacing is not None:
                d = model.constant_spacing
            else:
                d = ppsa_spacing(model.spine_diameter, lookup(ctab, by2, bdy2, ql), lookup(ctab, by2, bdy2, qr))
            dphi = 2.0 * float(half_bend(gl, gr, l0, d)) * model.curvature_gain * a_k * step / l0
            dphi = min(dphi, lim_l) if dphi > 0 else max(dphi, -lim_r)
            adv = step * (1.0 - 0.5 * a_k * (gl + gr))
        else:
            dphi, adv = 0.0, step
        half = 0.5 * dphi
        ch, sh = math.cos(half), math.sin(half)
        mx, my = hx * ch - hy * sh, hx * sh + hy * ch
        hx, hy = mx * ch - my * sh, mx * sh + my * ch
        px, py = px + adv * mx, py + adv * my
        if target is not None and bool(target.contains(px, py)):
            return True, (px, py)
    return False, (px, py)


__all__ = [
    "ALIGNED",
    "BLOCK_ANGLE",
    "BatchResult",
    "LampArrays",
    "STOP_REASONS",
    "side_fluxes",
    "simulate_batch",
    "simulate_scalar",
]
