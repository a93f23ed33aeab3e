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
:data:`RADIUS_RESOLUTION` by two vectorised sweeps (:func:`success_radius`).
"""

from __future__ import annotations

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
    the margin.
    """
    run = partial(hit_test, model, lamp_scale=lamp_scale, profile=profile, calibration=calibration)
    hi = upper
    while True:
        grid = np.linspace(0.0, hi, SWEEP_POINTS)
        reached = run(grid, section_length=COARSE_FACTOR * SECTION_LENGTH).reached
        i = _first_miss(reached)
        if i < len(grid):
            break
        if hi >= MAX_SEARCH_RADIUS:
            raise InfeasibleError(
                f"the robot reaches the target from every offset up to {MAX_SEARCH_RADIUS:g} m; "
                "the success radius is beyond what the search covers"
            )
        hi *= 2.0
    if i == 0:
        return 0.0
    edge = 0.5 * (grid[i - 1] + grid[i])
    margin = 0.5 * (grid[1] - grid[0]) + COARSE_ERROR
    for _ in range(8):
        lo_off = max(edge - margin, 0.0)
        fine = np.linspace(lo_off, edge + margin, SWEEP_POINTS)
        r = run(fine).reached
        j = _first_miss(r)
        if j == 0 and lo_off > 0:  # the edge lies below the window
            edge, margin = lo_off, 2 * margin
            continue
        if j == len(fine):  # the edge lies above the window
            edge, margin = fine[-1], 2 * margin
            continue
        if j == 0:
            return 0.0
        lo, hi_ = fine[j - 1], fine[j]
        while hi_ - lo > RADIUS_RESOLUTION:
            finer = np.linspace(lo, hi_, SWEEP_POINTS)
            rr = run(finer).reached
            m = _first_miss(rr)
            lo, hi_ = finer[max(m - 1, 0)], finer[min(m, len(finer) - 1)]
        return float(lo)
    raise InfeasibleError("the success radius search did not converge (the hit/miss boundary moves with resolution)")


__all__ = [
    "COARSE_ERROR",
    "COARSE_FACTOR",
    "MAX_SEARCH_RADIUS",
    "RADIUS_RESOLUTION",
    "ROBOT_LENGTH",
    "START_BEFORE_LAMP",
    "SWEEP_POINTS",
    "hit_test",
    "paper_lamp",
    "paper_target",
    "success_radius",
]
