"""The paper's hit test and the success radius.

The paper (Fig. 7) places the robot at an offset from the IR lamp and lets it grow past it; it
reaches the target (the area in front of the lamp) from offsets up to 0.59 m and misses from
0.74 m on. The paper does not give the start position, the robot's length or the target's size.
CHOICE (the paper scene, used by ``simulate --offset``, ``success-radius`` and the solver):

* the lamp at the origin facing -y (scene.Lamp defaults);
* the robot's base at (-:data:`START_BEFORE_LAMP`, -offset), growing along +x, i.e. parallel to
  the lamp's face at a perpendicular distance ``offset``, starting 1.0 m before the lamp's axis;
* grown length :data:`ROBOT_LENGTH` = 1.8 m (0.8 m past the lamp's axis);
* the target 0.6 m x 0.3 m in front of the lamp (scene.default_target).

The success radius is the largest offset that still reaches the target, found to
:data:`RADIUS_RESOLUTION` by two vectorised sweeps (:func:`success_radius`); :func:`success_radii`
runs the sweeps of many designs together, in one engine run per round.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import partial

import numpy as np

from ppsa_designer.constants import SECTION_LENGTH
from ppsa_designer.errors import InfeasibleError
from ppsa_designer.model.calibration import IDENTITY, Calibration
from ppsa_designer.model.scene import Lamp, Target, default_target
from ppsa_designer.model.section import SectionModel, SectionStack
from ppsa_designer.physics.light import PAPER_IR, LampProfile
from ppsa_designer.sim.engine import BatchResult, LampArrays, simulate_batch
from ppsa_designer.types import ArrayLike, BoolArray

START_BEFORE_LAMP = 1.0  # [m] CHOICE: the README's hit-test scene (base_m = [-1.0, -offset]); the paper gives no start
ROBOT_LENGTH = 1.8  # [m] CHOICE: the README's hit-test scene; 6 strips of 30 cm
RADIUS_RESOLUTION = 1e-3  # [m] the success radius is found to 1 mm (docs/model.md sec. 5)
SWEEP_POINTS = 64  # offsets per sweep: a +-3 cm fine window at 64 points resolves 0.95 mm
COARSE_FACTOR = 4  # the coarse sweep's sections are 4 x SECTION_LENGTH (20 mm)
COARSE_ERROR = 0.006  # [m] allowance for the coarse sections moving the edge (measured: 3 mm at the paper design)
MAX_SEARCH_RADIUS = 40.0  # [m] beyond this the search gives up (a lamp ~2000 x the paper's)
FINE_TRIES = 8  # fine windows tried, each twice as wide, before the search gives up (256 x the first)


def paper_lamp(scale: float = 1.0, profile: LampProfile = PAPER_IR) -> Lamp:
    """The paper's lamp at the origin facing -y."""
    return Lamp(position_m=(0.0, 0.0), facing=(0.0, -1.0), profile=profile, scale=scale)


def paper_target() -> Target:
    """The target in front of the paper's lamp (scene.default_target)."""
    return default_target(paper_lamp())


def hit_test(
    model: SectionModel | SectionStack,
    offsets: ArrayLike,
    *,
    design_index: ArrayLike | None = None,
    lamp_scale: float = 1.0,
    profile: LampProfile = PAPER_IR,
    calibration: Calibration = IDENTITY,
    record: bool = False,
    length: float = ROBOT_LENGTH,
    start_before_lamp: float = START_BEFORE_LAMP,
    section_length: float = SECTION_LENGTH,
    early_exit: bool = True,
    flux_gain: ArrayLike | None = None,
    flux_offset: ArrayLike | None = None,
    bend_gain: ArrayLike | None = None,
) -> BatchResult:
    """Run the paper's hit test for an array of offsets [m] in one batch.

    ``model`` is one design's section model, or a stack of several (model.SectionStack) with
    ``design_index``, the design of each offset's robot (engine.simulate_batch): every robot's
    result is the one its design alone gives.

    With ``early_exit`` a robot stops as a miss once its tip is past the target's far edge: in this
    scene the lamp is always ahead and to the left of the body, so the paper's shading rule only
    turns it left and never past the lamp's axis (+y); its heading stays between +x and +y and its
    x never decreases, so a tip beyond the target's far edge cannot come back. (Exact: tested
    against early_exit=False.) The perturbations (flux_gain, flux_offset, bend_gain) pass to the
    engine for Monte Carlo runs (:func:`~ppsa_designer.sim.engine.simulate_batch`).
    """
    off = np.atleast_1d(np.asarray(offsets, dtype=float))
    base = np.column_stack([np.full(off.shape, -start_before_lamp), -off])
    lamps = LampArrays.from_lamps(
        [paper_lamp(lamp_scale, profile)], flux_scale=calibration.flux_scale, flux_fit=calibration.flux_fit
    )
    target = paper_target()
    bounds = target.axis_aligned_bounds()  # the paper's target is axis aligned
    far_edge = bounds[1] if early_exit and not record and bounds is not None else None
    return simulate_batch(
        model,
        base,
        np.array([1.0, 0.0]),
        length,
        lamps,
        design_index=design_index,
        target=target,
        shading="paper",
        record=record,
        section_length=section_length,
        miss_beyond_x=far_edge,
        flux_gain=flux_gain,
        flux_offset=flux_offset,
        bend_gain=bend_gain,
    )


def _first_miss(reached: BoolArray) -> int:
    """Index of the first miss (len if none)."""
    miss = np.nonzero(~reached)[0]
    return int(miss[0]) if miss.size else len(reached)


class _RadiusSearch:
    """One design's success-radius search (:func:`success_radii`), one sweep at a time.

    ``sweep()`` gives the offsets [m] and section length [m] of the next sweep, ``update()`` takes
    which of them reached; the search ends with ``radius`` [m] or ``error`` set.
    """

    def __init__(self, upper: float) -> None:
        self.phase = "coarse"
        self.hi = upper  # coarse: the sweep's farthest offset [m]
        self.edge = self.margin = 0.0  # fine: the window's centre and half width [m]
        self.tries = 0  # fine windows tried
        self.lo = self.hi_ = 0.0  # finer: the bracket [m]
        self.grid = np.empty(0)
        self.radius: float | None = None
        self.error: InfeasibleError | None = None

    @property
    def done(self) -> bool:
        return self.radius is not None or self.error is not None

    def sweep(self) -> tuple[np.ndarray, float]:
        """The next sweep's offsets [m] and section length [m]."""
        if self.phase == "coarse":
            self.grid = np.linspace(0.0, self.hi, SWEEP_POINTS)
            return self.grid, COARSE_FACTOR * SECTION_LENGTH
        if self.phase == "fine":
            lo_off = max(self.edge - self.margin, 0.0)
            self.grid = np.linspace(lo_off, self.edge + self.margin, SWEEP_POINTS)
        else:
            self.grid = np.linspace(self.lo, self.hi_, SWEEP_POINTS)
        return self.grid, SECTION_LENGTH

    def update(self, reached: BoolArray) -> None:
        """Move on with the last sweep's hits."""
        grid = self.grid
        i = _first_miss(reached)
        if self.phase == "coarse":
            if i == len(grid):
                if self.hi >= MAX_SEARCH_RADIUS:
                    self.error = InfeasibleError(
                        f"the robot reaches the target from every offset up to {MAX_SEARCH_RADIUS:g} m; "
                        "the success radius is beyond what the search covers"
                    )
                self.hi *= 2.0
                return
            if i == 0:
                self.radius = 0.0
                return
            self.edge = 0.5 * (grid[i - 1] + grid[i])
            self.margin = 0.5 * (grid[1] - grid[0]) + COARSE_ERROR
            self.phase = "fine"
        elif self.phase == "fine":
            self.tries += 1
            if i == 0 and grid[0] > 0:  # the edge lies below the window
                self.edge, self.margin = grid[0], 2 * self.margin
            elif i == len(grid):  # the edge lies above the window
                self.edge, self.margin = grid[-1], 2 * self.margin
            elif i == 0:
                self.radius = 0.0
                return
            else:
                self.lo, self.hi_ = grid[i - 1], grid[i]
                self.phase = "finer"
                self._finish()
                return
            if self.tries == FINE_TRIES:
                self.error = InfeasibleError(
                    "the success radius search did not converge (the hit/miss boundary moves with resolution)"
                )
        else:
            self.lo, self.hi_ = grid[max(i - 1, 0)], grid[min(i, len(grid) - 1)]
            self._finish()

    def _finish(self) -> None:
        if self.hi_ - self.lo <= RADIUS_RESOLUTION:
            self.radius = float(self.lo)


def success_radii(
    models: Sequence[SectionModel],
    *,
    lamp_scale: float = 1.0,
    profile: LampProfile = PAPER_IR,
    calibration: Calibration = IDENTITY,
    upper: float = 3.0,
    errors: str = "raise",
) -> list[float]:
    """The success radius [m] of each design (:func:`success_radius`), the designs' sweeps run together.

    Each design's search goes as :func:`success_radius` says, one sweep at a time; every round runs
    the sweeps of all designs still searching in one engine run per section length (model.SectionStack:
    each robot grows exactly as in a run of its own design), so the results equal the one-design
    search's bit for bit.

    Parameters
    ----------
    models : sequence of SectionModel
        The designs' section models (sharing the contraction model, as SectionStack requires).
    lamp_scale, profile, calibration, upper
        As in :func:`success_radius`.
    errors : {"raise", "nan"}
        A design whose search fails (InfeasibleError, as :func:`success_radius`): raise the error
        of the first such design, or give NaN for it.
    """
    if errors not in ("raise", "nan"):
        raise ValueError(f"errors must be 'raise' or 'nan', not {errors!r}")
    ms = list(models)
    if not ms:
        return []
    stack = SectionStack.from_models(ms)
    run = partial(hit_test, stack, lamp_scale=lamp_scale, profile=profile, calibration=calibration)
    searches = [_RadiusSearch(upper) for _ in ms]
    while True:
        todo: dict[float, list[tuple[int, np.ndarray]]] = {}
        for j, sr in enumerate(searches):
            if not sr.done:
                grid, ds = sr.sweep()
                todo.setdefault(ds, []).append((j, grid))
        if not todo:
            break
        for ds, sweeps in todo.items():
            idx = np.repeat([j for j, _ in sweeps], [len(g) for _, g in sweeps])
            reached = run(np.concatenate([g for _, g in sweeps]), design_index=idx, section_length=ds).reached
            at = 0
            for j, g in sweeps:
                searches[j].update(reached[at : at + len(g)])
                at += len(g)
        if errors == "raise":
            for sr in searches:
                if sr.error is not None:
                    raise sr.error
    return [math.nan if sr.radius is None else sr.radius for sr in searches]


def success_radius(
    model: SectionModel,
    *,
    lamp_scale: float = 1.0,
    profile: LampProfile = PAPER_IR,
    calibration: Calibration = IDENTITY,
    upper: float = 3.0,
) -> float:
    """Largest offset [m] from which the robot still reaches the target (to 1 mm).

    The success region is the run of reached offsets that starts at 0 (a robot on the lamp's axis
    line grows straight through the target). A coarse sweep of ``SWEEP_POINTS`` offsets over
    [0, upper] at 4 x the section length (doubling ``upper`` while its farthest offset still
    reaches) brackets the region's outer edge; a fine sweep at the simulator's resolution over
    the coarse cell plus COARSE_ERROR on each side (widened if the edge is not inside) finds it to 1 mm. The coarse
    sections move the edge by under 1 cm at the paper design (tests/sim/test_hittest.py), well inside
    the margin. Raises InfeasibleError when every offset up to MAX_SEARCH_RADIUS reaches, or when
    FINE_TRIES fine windows do not hold the edge. The search of :func:`success_radii` for one design.
    """
    return success_radii([model], lamp_scale=lamp_scale, profile=profile, calibration=calibration, upper=upper)[0]


__all__ = [
    "COARSE_ERROR",
    "COARSE_FACTOR",
    "MAX_SEARCH_RADIUS",
    "RADIUS_RESOLUTION",
    "ROBOT_LENGTH",
    "START_BEFORE_LAMP",
    "SWEEP_POINTS",
    "FINE_TRIES",
    "hit_test",
    "paper_lamp",
    "paper_target",
    "success_radii",
    "success_radius",
]
