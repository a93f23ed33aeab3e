"""The design optimiser: the best buildable robot for a target, under every constraint.

Variables. Every continuous design variable (:data:`VARIABLES`: pouch length and width, seal width,
end and tail margins, absorber diameter, Novec fill, film thickness, spine diameter and wall,
backbone pressure, strip gap) moves within buildable bounds, each bound with its source; pouches
per PPSA and PPSAs per side are integers. A solver config (``--config``) may fix any variable or
narrow its bounds.

Problem. minimise objective(x) subject to: every constraint of constraints.design_constraints
(relative margin >= 0), the geometry a builder can make (absorber inside its chamber, seals less
than half the pitch, strips no longer than the grown robot), and the goal: a success radius or
saturation curvature of at least the required value, or, for a scene, reaching its target with a
flux margin of at least the required one (:func:`scene_flux_margin`).

Method. The continuous variables are mapped onto the unit cube (log scale for sizes, so a step is a
relative change; linear for the strip gap, which may be 0) and SLSQP (scipy.optimize.minimize) runs
from several starts: the base design and scrambled Sobol points (scipy.stats.qmc). Why SLSQP: the
forward model costs ~50-80 ms per new design (a tabulated section model and a 1 mm success-radius
search), so an optimiser must get by with a few hundred evaluations; SLSQP uses gradients
(forward differences of 5 % of each variable's range, large enough to see through the success
radius's 1 mm steps) and handles the nonlinear inequality constraints directly, where
differential_evolution would need tens of thousands of evaluations and COBYLA many more iterations
in 12 dimensions. The integers are searched as integers: each start keeps the base design's pair,
then the neighbours of the best solution (+-1 in each) are re-optimised from it, warm-started,
while one improves. The result reports the objective, every constraint margin and each start's
outcome (the spread shows how global the optimum is). One case needs no search: with the
least-change objective, a base design that already meets the goal and every constraint is the
global minimum (the objective is a sum of squares, 0 there), and it is returned as the only start.

Limits. The largest success radius or saturation curvature is the same optimisation with the goal
itself as the objective (:func:`performance_limit`), never below the best feasible design any
evaluation has met; the constraints and bounds active there are the binding ones.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ppsa_designer.errors import InfeasibleError, InputError
from ppsa_designer.io.progress import ProgressHook, Stages
from ppsa_designer.model.calibration import IDENTITY, Calibration
from ppsa_designer.model.design import FIELDS, Design, load_design, paper_design
from ppsa_designer.types import BoolArray, FloatArray

if TYPE_CHECKING:
    from ppsa_designer.model.scene import Scene
    from ppsa_designer.solver.constraints import Constraint


@dataclass(frozen=True)
class Variable:
    """One design variable the optimiser may move: its buildable bounds (SI) and their source."""

    name: str
    low: float
    high: float
    source: str
    integer: bool = False
    log: bool = True  # optimised on a log scale (relative steps)
    step: float = 1e-4  # the resolution a builder works to (the final design is rounded to it)


#: The design variables and their buildable bounds. Every bound is a CHOICE with its reason.
VARIABLES: tuple[Variable, ...] = (
    Variable(
        "pouch_length_m",
        0.03,
        0.08,
        "3-8 cm pitch: shorter leaves too little chamber between 3 mm seals, longer bulges past the spine "
        "diameter and buckles the body",
    ),
    Variable(
        "pouch_width_m",
        0.025,
        0.08,
        "2.5 cm: a 2 cm absorber disc and a syringe needle fit; 8 cm: a common impulse-sealer pass with margin",
    ),
    Variable("seal_width_m", 0.002, 0.005, "impulse-sealer elements make 2-5 mm bands", step=1e-4),
    Variable(
        "end_margin_m",
        0.005,
        0.05,
        "5 mm: the least strip beyond a seal that tape can hold to the spine; 5 cm: twice the paper's 2.5 cm",
    ),
    Variable("tail_margin_m", 0.005, 0.1, "5 mm: as the end margin; 10 cm: twice the paper's 5 cm"),
    Variable(
        "absorber_diameter_m",
        0.01,
        0.075,
        "1 cm: the smallest disc that still darkens most of a 2.5 cm chamber; 7.5 cm: the widest chamber "
        "less a seal band (the disc must also fit its chamber, a constraint)",
    ),
    Variable(
        "novec_volume_per_pouch_m3",
        0.2e-6,
        3.0e-6,
        "0.2-3 mL: what a 1 mL / 3 mL syringe meters reliably by hand",
        step=1e-8,
    ),
    Variable(
        "film_thickness_m",
        25.4e-6,
        127e-6,
        "heat-sealable polyester film is sold from 1 mil (25.4 um) to 5 mil (127 um)",
        step=1e-7,
    ),
    Variable("spine_diameter_m", 0.02, 0.06, "LDPE lay-flat tubing sold for vine robots: 2-6 cm inflated diameter"),
    Variable("spine_wall_m", 25.4e-6, 152.4e-6, "LDPE lay-flat tubing is sold from 1 mil to 6 mil wall", step=1e-7),
    Variable(
        "backbone_pressure_pa",
        11.5e3,
        23.7e3,
        "the growth-pressure range reported for LDPE vine robots (Agharese and Okamura, arXiv 2306.01166)",
        step=1.0,
    ),
    Variable("ppsa_gap_m", 0.0, 0.1, "0: strips end to end; 10 cm: a third of the paper's strip left bare", log=False),
    Variable(
        "pouches_per_ppsa",
        2,
        10,
        "2: the least that is still a series actuator; 10: a strip of 10 x 8 cm still fits a 1 m sealer table",
        integer=True,
        step=1,
    ),
    Variable(
        "ppsas_per_side",
        1,
        12,
        "1-12 strips per side: 12 x 30 cm covers twice the 1.8 m hit-test robot",
        integer=True,
        step=1,
    ),
)
VARIABLE = {v.name: v for v in VARIABLES}
CONTINUOUS = tuple(v.name for v in VARIABLES if not v.integer)
INTEGERS = tuple(v.name for v in VARIABLES if v.integer)

#: Objectives (``--objective``) and the variables each depends on (an objective whose variables are
#: all fixed cannot be optimised: a contradictory config).
OBJECTIVES: dict[str, tuple[str, ...]] = {
    "least_change": tuple(v.name for v in VARIABLES),
    "least_novec": ("novec_volume_per_pouch_m3", "pouches_per_ppsa", "ppsas_per_side"),
    "least_film": (
        "pouch_length_m",
        "pouch_width_m",
        "seal_width_m",
        "end_margin_m",
        "tail_margin_m",
        "pouches_per_ppsa",
        "ppsas_per_side",
    ),
    "fastest_response": tuple(v.name for v in VARIABLES),
    "most_robust": tuple(v.name for v in VARIABLES),
}
OBJECTIVE_HELP = {
    "least_change": "least relative change from the base design: sum of ln(x / x_base)^2 (the strip gap, which may "
    "be 0, as ((x - x_base) / base pitch)^2)",
    "least_novec": "least Novec 7000 on the whole robot [mL]",
    "least_film": "least Mylar film on the whole robot [m^2]",
    "fastest_response": "fastest pouch response at the design's quality-check distance [s]",
    "most_robust": "largest goal margin: the most success radius (or curvature, or scene flux margin) over the "
    "required value, which raises the reach probability under the tolerance model",
}
DEFAULT_OBJECTIVE = "least_change"
#: Starts of the local search: the base design and one Sobol point (each start costs ~100 forward
#: evaluations, ~10 s on the benchmark machine; a config may ask for more, ``starts = 8``).
DEFAULT_STARTS = 2
DEFAULT_SEED = 12345
#: Forward-difference step in unit-cube coordinates (5 % of each variable's range, module docstring).
FD_STEP = 0.05
#: The local problems aim this far inside every linearised constraint [-] (relative margin), so
#: that the curvature the linear model misses does not leave the true step just outside.
INTERIOR = 2e-3
#: Trust-region iterations per start, and per integer neighbour.
MAX_ITER = 10
INTEGER_ITER = 4
#: Initial trust radius and the smallest step in unit-cube coordinates [-].
TRUST_RADIUS = 0.2
MIN_STEP = 0.004
#: Objective tolerance of SLSQP (the objectives are O(0.01-1)).
FTOL = 1e-5
#: The limit search (performance_limit) runs longer and from more starts than a design: a limit
#: that falls short of a design the tool made would be a false refusal.
LIMIT_STARTS = 2
LIMIT_ITER = 25
LIMIT_RESTARTS = 3
#: Then up to LIMIT_PUSHES least-change searches for LIMIT_PUSH x the limit found (2 %, about the
#: spread between the local optima seen).
LIMIT_PUSHES = 3
LIMIT_PUSH = 1.02
#: A constraint whose margin is below this at the optimum is reported as binding [-].
BINDING_MARGIN = 0.01
#: The goal is met with this relative margin inside the optimiser so that rounding the design to a
#: builder's resolution (0.1 mm, 1 Pa, 0.01 mL) does not take it under (rounding moves the success
#: radius by well under 1 mm).
GOAL_SLACK = 0.002
#: Share of an optimiser run's progress the starts take, the rest the whole-number neighbours
#: (CHOICE: a neighbour is re-optimised only when promising, for at most INTEGER_ITER = 4 iterations
#: against a start's MAX_ITER = 10, and in the designs timed for designer.py's progress none was).
PROGRESS_STARTS = 0.9
#: Share of the limit search's progress the maximising search takes, the rest its restarts and pushes
#: (timed for a 5 m success radius with the default config: 11.1 s of 14.0 s).
PROGRESS_LIMIT_SEARCH = 0.8


@dataclass(frozen=True)
class Goal:
    """What the design must achieve: ``kind`` "success_radius" [m], "curvature" [1/m] (at least
    ``value``), or "scene" (robot ``robot`` of ``scene`` reaches its target)."""

    kind: str
    value: float = 0.0
    lamp_scale: float = 1.0
    ambient_temperature: float | None = None  # [K]
    scene: Any = None
    robot: int = 0
    scene_path: str | None = None

    def design_name(self) -> str:
        """The name of a design solved for this goal: "r0.600" (success radius [m]), "k6.00"
        (curvature [1/m]) or "scene-<file stem>", with "-lamp<scale>" and "-<ambient>C" when they
        differ from the paper's (a lamp scale of 1 and the design's room temperature)."""
        from ppsa_designer.constants import ZERO_CELSIUS

        if self.kind == "scene":
            return ("scene-" + Path(self.scene_path or "scene").stem)[:64]
        name = f"r{self.value:.3f}" if self.kind == "success_radius" else f"k{self.value:.2f}"
        if self.lamp_scale != 1.0:
            name += f"-lamp{self.lamp_scale:g}"
        if self.ambient_temperature is not None:
            name += f"-{self.ambient_temperature - ZERO_CELSIUS:g}C"
        return name

    def to_dict(self) -> dict[str, Any]:
        from ppsa_designer.constants import ZERO_CELSIUS

        amb = None if self.ambient_temperature is None else self.ambient_temperature - ZERO_CELSIUS
        if self.kind == "scene":
            return {"scene": self.scene_path, "robot": self.robot, "ambient_c": amb}
        key = "success_radius_m" if self.kind == "success_radius" else "curvature_saturation_per_m"
        return {key: self.value, "lamp_scale": self.lamp_scale, "ambient_c": amb}


@dataclass(frozen=True)
class Problem:
    """The design space: a base design, the free variables with bounds, the fixed ones, an objective."""

    base: Design = field(default_factory=paper_design)
    bounds: dict[str, tuple[float, float]] = field(default_factory=lambda: {v.name: (v.low, v.high) for v in VARIABLES})
    objective: str = DEFAULT_OBJECTIVE
    starts: int = DEFAULT_STARTS
    seed: int = DEFAULT_SEED

    @property
    def free(self) -> tuple[str, ...]:
        return tuple(n for n in (v.name for v in VARIABLES) if n in self.bounds)

    def with_objective(self, objective: str | None) -> Problem:
        if objective is None:
            return self
        check_objective(objective, self.free)
        return replace(self, objective=objective)


def check_objective(objective: str, free: tuple[str, ...], where: str | None = None) -> None:
    """An objective must be known and depend on at least one free variable (InputError "objective")."""
    if objective not in OBJECTIVES:
        raise InputError("objective", objective, "must be one of " + ", ".join(OBJECTIVES), where=where)
    if not any(n in free for n in OBJECTIVES[objective]):
        raise InputError(
            "objective",
            objective,
            "every variable it depends on (" + ", ".join(OBJECTIVES[objective]) + ") is fixed in the config",
            where=where,
        )


def _number(key: str, value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise InputError(key, value, "must be a finite number (SI)", where=where)
    return float(value)


def load_problem(path: str | Path | None, objective: str | None = None) -> Problem:
    """Read a solver config TOML (README): optional ``base = "paper" | "design.json"``,
    ``objective``, ``starts``, ``seed``, ``[bounds]`` name = [low, high] (SI, inside the buildable
    bounds), ``[fixed]`` name = value (SI; removes the variable from the free set). Contradictions
    (a fixed value outside its bounds, a variable both fixed and bounded, an objective whose
    variables are all fixed) are InputErrors naming the key."""
    if path is None:
        return Problem().with_objective(objective)
    from ppsa_designer.io.files import read_structured

    p = Path(path)
    data = read_structured(p, "config", "solver config TOML file")
    where = str(p)
    allowed = ("base", "bounds", "fixed", "objective", "starts", "seed")
    for k in data:
        if k not in allowed:
            raise InputError(k, data[k], "unknown key; allowed: " + ", ".join(allowed), where=where)
    base_spec = data.get("base", "paper")
    if not isinstance(base_spec, str) or not base_spec:
        raise InputError(
            "base", base_spec, "must be 'paper' or the path of a design JSON file, relative to this file", where=where
        )
    if base_spec == "paper":
        base = load_design("paper")
    else:  # a file inside the config's folder; its values never appear in an error (io.files.referenced)
        from ppsa_designer.io.files import referenced, resolve_reference

        ref = resolve_reference(base_spec, p.parent, "base", where=where)
        with referenced("base", base_spec, where=where):
            base = load_design(ref)
    bounds = {v.name: (v.low, v.high) for v in VARIABLES}
    raw_bounds = data.get("bounds") or {}
    if not isinstance(raw_bounds, dict):
        raise InputError("bounds", raw_bounds, "must be a table of name = [low, high]", where=where)
    for name, val in raw_bounds.items():
        key = f"bounds.{name}"
        if name not in VARIABLE:
            raise InputError(key, val, "must be one of " + ", ".join(VARIABLE), where=where)
        if not isinstance(val, list) or len(val) != 2:
            raise InputError(key, val, "must be [low, high] (SI)", where=where)
        lo, hi = (_number(key, v, where) for v in val)
        var = VARIABLE[name]
        if not lo < hi:
            raise InputError(key, val, "must be [low, high] with low < high (SI)", where=where)
        if lo < var.low or hi > var.high:
            raise InputError(
                key, val, f"must lie within the buildable {var.low:g}-{var.high:g} ({var.source})", where=where
            )
        if var.integer and (lo != int(lo) or hi != int(hi)):
            raise InputError(key, val, "must be whole numbers", where=where)
        bounds[name] = (lo, hi)
    fixed = data.get("fixed") or {}
    if not isinstance(fixed, dict):
        raise InputError("fixed", fixed, "must be a table of name = value", where=where)
    known = {f.name for f in FIELDS}
    for name, val in fixed.items():
        key = f"fixed.{name}"
        if name not in known:
            raise InputError(
                key, val, "unknown design field; allowed: " + ", ".join(f.name for f in FIELDS), where=where
            )
        if name in raw_bounds:
            raise InputError(key, val, f"is also bounded (bounds.{name}): fix it or bound it, not both", where=where)
        if name in VARIABLE:
            var = VARIABLE[name]
            v = _number(key, val, where)
            if not (var.low <= v <= var.high):
                raise InputError(
                    key, val, f"must lie within the buildable {var.low:g}-{var.high:g} ({var.source})", where=where
                )
    try:
        base = base.with_changes(**fixed)
    except InputError as exc:
        raise InputError(f"fixed.{exc.field}", exc.value, exc.allowed, where=where) from None
    for name in fixed:
        bounds.pop(name, None)
    obj = data.get("objective", DEFAULT_OBJECTIVE) if objective is None else objective
    check_objective(obj, tuple(bounds), where if objective is None else None)
    starts = data.get("starts", DEFAULT_STARTS)
    if isinstance(starts, bool) or not isinstance(starts, int) or not 1 <= starts <= 64:
        raise InputError("starts", starts, "must be a whole number from 1 to 64", where=where)
    seed = data.get("seed", DEFAULT_SEED)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise InputError("seed", seed, "must be a whole number >= 0", where=where)
    return Problem(base=base, bounds=bounds, objective=obj, starts=starts, seed=seed)


# ---------------------------------------------------------------- evaluation
@dataclass
class Evaluation:
    """One design evaluated: the goal's performance, the objective, every constraint."""

    design: Design
    performance: float
    objective: float
    constraints: list[Constraint]
    ok: bool = True


def _make_constraint(name: str, value: float, limit: float, unit: str, bound: str, source: str) -> Constraint:
    from ppsa_designer.solver.constraints import make_constraint

    return make_constraint(name, value, limit, unit, bound, source)


def geometry_constraints(design: Design, robot_length: float) -> list[Constraint]:
    """What a builder can make: the absorber inside its chamber, seals less than half the pitch,
    the strips of one side no longer than the grown robot (strips past its tip never evert)."""
    chamber = min(design.pouch_width_m, design.pouch_length_m - design.seal_width_m)
    return [
        _make_constraint(
            "absorber_fits_chamber",
            design.absorber_diameter_m * 1e3,
            chamber * 1e3,
            "mm",
            "upper",
            "the disc must fit the chamber: the smaller of its width and the pitch less one seal band",
        ),
        _make_constraint(
            "seal_below_half_pitch",
            design.seal_width_m * 1e3,
            design.pouch_length_m / 2 * 1e3,
            "mm",
            "upper",
            "two seal bands must leave a chamber between them",
        ),
        _make_constraint(
            "strips_fit_robot",
            round(design.layout_length_m, 9),
            robot_length,
            "m",
            "upper",
            "the strips of one side must lie on the grown robot (the hit test grows 1.8 m; a scene its robot's length)",
        ),
    ]


def film_area(design: Design) -> float:
    """Mylar on the whole robot [m^2]: two sides x strips x strip length x unfolded strip width."""
    return 2 * design.ppsas_per_side * design.strip_length_m * design.strip_width_m


def novec_total(design: Design) -> float:
    """Novec 7000 liquid on the whole robot [m^3]."""
    return design.pouch_count * design.novec_volume_per_pouch_m3


def scene_flux_margin(
    design: Design, scene: Scene, robot: int, calibration: Calibration = IDENTITY, model: str = "physics"
) -> float:
    """How much the light may change, down or up, for robot ``robot`` of the scene, built to
    ``design``, to still reach: min(ln(1 / g_lo), ln(g_hi)) with [g_lo, g_hi] the run of reaching
    flux gains (on every lamp) through 1. Less light bends the robot too late; more light can make
    it turn too early and miss a target past the lamp, so both ends count (a side that reaches to
    the end of the range counts as ln 4). Negative when it misses at the scene's own light: ln of
    the gain it would need. Resolved to ~0.5 % of the gain: 48 gains from 1/4 to 4, then 16 inside
    each end's cell."""
    from ppsa_designer.sim.predict import scene_robot_reached

    def reached(gains: FloatArray) -> BoolArray:
        return scene_robot_reached(design, scene, robot, calibration, model, flux_gain=gains)

    g = np.exp(np.linspace(math.log(0.25), math.log(4.0), 48))
    hit = reached(g)
    i1 = int(np.searchsorted(g, 1.0))  # first gain >= 1
    top = len(g) - 1
    if not hit.any():
        return -math.log(4.0) - 1.0
    if hit[min(i1, top)] or (i1 > 0 and hit[i1 - 1]):
        j1 = i1 if hit[min(i1, top)] else i1 - 1  # a reaching gain beside 1
        j = j1
        while j > 0 and hit[j - 1]:
            j -= 1
        k = j1
        while k < top and hit[k + 1]:
            k += 1
        lower = math.log(4.0) if j == 0 else -math.log(_gain_edge(reached, g[j - 1], g[j], rising=True))
        upper = math.log(4.0) if k == top else math.log(_gain_edge(reached, g[k], g[k + 1], rising=False))
        return float(min(lower, upper))
    j = int(np.argmax(hit[i1:])) + i1 if hit[i1:].any() else int(np.nonzero(hit)[0][-1])
    if j < i1:  # reaches only with less light (bends too far otherwise)
        return -abs(math.log(g[j]))
    return float(-math.log(_gain_edge(reached, g[j - 1], g[j], rising=True)))


def _gain_edge(reached: Callable[[FloatArray], BoolArray], lo: float, hi: float, *, rising: bool) -> float:
    """The edge of the reaching gains inside [lo, hi] (16 gains, log-spaced): the least that reaches
    where ``hi`` reaches and ``lo`` does not (``rising``), else the largest that reaches."""
    fine = np.exp(np.linspace(math.log(lo), math.log(hi), 16))
    hf = reached(fine)
    if rising:
        return float(fine[int(np.argmax(hf))] if hf.any() else fine[-1])
    miss = ~hf
    m = int(np.argmax(miss)) if miss.any() else len(fine)
    return float(fine[max(m - 1, 0)])


class Evaluator:
    """Evaluates designs for one goal (cached by design)."""

    def __init__(
        self,
        problem: Problem,
        goal: Goal,
        calibration: Calibration = IDENTITY,
        model: str = "physics",
        growth_speed: float | None = None,
        required: float | None = None,
        with_goal: bool = True,
    ):
        from ppsa_designer.solver.constraints import DEFAULT_GROWTH_SPEED

        self.problem = problem
        self.goal = goal
        self.cal = calibration
        self.model = model
        self.growth_speed = DEFAULT_GROWTH_SPEED if growth_speed is None else growth_speed
        base = problem.base
        if goal.ambient_temperature is not None:
            base = base.with_changes(ambient_temperature_k=goal.ambient_temperature)
        self.base = base
        self.required = goal.value if required is None else required
        self.with_goal = with_goal
        self.cont = [n for n in CONTINUOUS if n in problem.bounds]
        lo = [problem.bounds[n][0] for n in self.cont]
        hi = [problem.bounds[n][1] for n in self.cont]
        self.lo = np.array(lo, float)
        self.hi = np.array(hi, float)
        self.log = np.array([VARIABLE[n].log for n in self.cont], bool)
        self._llo = np.log(np.where(self.log, self.lo, 1.0))
        self._lhi = np.log(np.where(self.log, self.hi, 2.0))
        self.cache: dict[Design, Evaluation] = {}
        self.evaluations = 0
        self.best_feasible_performance = -math.inf
        if goal.kind == "scene":
            self.robot_length = goal.scene.robots[goal.robot].length_m
        else:
            from ppsa_designer.sim.hittest import ROBOT_LENGTH

            self.robot_length = ROBOT_LENGTH

    # -------- coordinates
    def to_unit(self, design: Design) -> np.ndarray:
        x = np.array([getattr(design, n) for n in self.cont], float)
        x = np.clip(x, self.lo, self.hi)
        lx = np.log(np.where(self.log, x, 1.0))
        u = np.where(self.log, (lx - self._llo) / (self._lhi - self._llo), (x - self.lo) / (self.hi - self.lo))
        unit: np.ndarray = np.clip(u, 0.0, 1.0)
        return unit

    def from_unit(self, u: np.ndarray, ints: dict[str, int]) -> Design:
        u = np.clip(np.asarray(u, float), 0.0, 1.0)
        x = np.where(self.log, np.exp(self._llo + u * (self._lhi - self._llo)), self.lo + u * (self.hi - self.lo))
        # Design fields by name (floats, and the integer counts): replace() checks them by field, mypy cannot
        vals: dict[str, Any] = {n: float(v) for n, v in zip(self.cont, x)}
        vals.update(ints)
        return replace(self.base, **vals)

    def ints_of(self, design: Design) -> dict[str, int]:
        return {n: int(getattr(design, n)) for n in INTEGERS if n in self.problem.bounds}

    # -------- the model
    def performance(self, d: Design) -> float:
        from ppsa_designer.sim import predict

        g = self.goal
        if g.kind == "success_radius":
            return predict.success_radius(d, self.cal, g.lamp_scale, self.model)
        if g.kind == "curvature":
            return predict.saturation_curvature(d, self.cal, self.model)
        return scene_flux_margin(d, g.scene, g.robot, self.cal, self.model)

    def goal_constraint(self, perf: float) -> Constraint:
        g = self.goal
        if g.kind == "scene":
            return _make_constraint(
                "scene_flux_margin",
                perf,
                self.required,
                "-",
                "lower",
                "ln of how far the light may fall or rise with the robot still reaching the scene's target",
            )
        key = "success_radius" if g.kind == "success_radius" else "curvature"
        unit = "m" if g.kind == "success_radius" else "1/m"
        return _make_constraint(
            f"goal_{key}",
            perf,
            self.required * (1 + GOAL_SLACK),
            unit,
            "lower",
            f"the design's nominal {key.replace('_', ' ')} against the required value "
            "(the target, raised for the reach probability)",
        )

    def objective(self, d: Design, perf: float) -> float:
        obj = self.problem.objective
        if obj == "least_change":
            total = 0.0
            for n in self.problem.free:
                x, x0 = float(getattr(d, n)), float(getattr(self.base, n))
                if VARIABLE[n].log and x0 > 0:
                    total += math.log(x / x0) ** 2
                else:
                    total += ((x - x0) / self.base.pouch_length_m) ** 2
            return total
        if obj == "least_novec":
            return novec_total(d) * 1e6  # mL
        if obj == "least_film":
            return film_area(d)
        if obj == "fastest_response":
            from ppsa_designer.sim import predict

            return float(
                predict.response_time(
                    d, predict.quality_check_distance(d, self.cal, self.model), self.cal, self.goal.lamp_scale
                )
            )
        # most_robust: the goal margin, maximised
        if self.goal.kind == "scene" or self.required <= 0:
            return -perf
        return -math.log(max(perf, 1e-9) / self.required)

    def warm(self, designs: list[Design]) -> None:
        """Find what :meth:`evaluate` will ask of the designs not yet evaluated for all of them
        together (solver.constraints.warm_design_constraints: shared engine runs and physics calls,
        the same numbers as one at a time)."""
        from ppsa_designer.solver.constraints import warm_design_constraints

        todo = [d for d in dict.fromkeys(designs) if d not in self.cache]
        if len(todo) > 1:
            warm_design_constraints(todo, lamp_scale=self.goal.lamp_scale, calibration=self.cal, model=self.model)

    def evaluate(self, d: Design) -> Evaluation:
        hit = self.cache.get(d)
        if hit is not None:
            return hit
        from ppsa_designer.solver.constraints import design_constraints

        self.evaluations += 1
        try:
            perf = float(self.performance(d))
            cons = design_constraints(
                d,
                ambient_temperature=self.goal.ambient_temperature,
                lamp_scale=self.goal.lamp_scale,
                growth_speed=self.growth_speed,
                calibration=self.cal,
                model=self.model,
            )
            cons = [c for c in cons if c.name != "room_temperature"] + geometry_constraints(d, self.robot_length)
            if self.with_goal:
                cons.append(self.goal_constraint(perf))
            obj = float(self.objective(d, perf))
            if not (math.isfinite(perf) and math.isfinite(obj) and all(math.isfinite(c.margin) for c in cons)):
                raise ValueError("non-finite")
            ev = Evaluation(d, perf, obj, cons)
            if all(c.ok for c in (cons[:-1] if self.with_goal else cons)):
                self.best_feasible_performance = max(self.best_feasible_performance, perf)
        except (InputError, InfeasibleError, ValueError, ZeroDivisionError, FloatingPointError):
            ev = Evaluation(d, float("nan"), float("nan"), [], ok=False)
        self.cache[d] = ev
        return ev


# ---------------------------------------------------------------- trust-region SQP
@dataclass
class StartResult:
    start: str
    objective: float
    feasible: bool
    worst_margin: float
    iterations: int
    design: Design | None = None

    def to_dict(self) -> dict[str, Any]:
        # A start's end point is reported to REPORT_DIGITS significant digits: a losing start's SLSQP
        # iterations amplify last-bit floating-point differences (numpy's SIMD sums depend on array
        # alignment, so on the process's memory history) into its 6th digit, and a long-lived process
        # (the web app, a notebook) must write the same report as a fresh `ppsa-design design`.
        return {
            "start": self.start,
            "objective": _report(self.objective),
            "feasible": self.feasible,
            "worst_margin": _report(self.worst_margin),
            "iterations": self.iterations,
        }


#: Significant digits of the per-start figures in the solver report (StartResult.to_dict).
REPORT_DIGITS = 4


def _report(x: float) -> float:
    """``x`` to :data:`REPORT_DIGITS` significant digits (non-finite values unchanged)."""
    return float(f"{x:.{REPORT_DIGITS}g}") if math.isfinite(x) else x


def _violation(e: Evaluation) -> float:
    return sum(max(0.0, -c.margin) for c in e.constraints) if e.ok else math.inf


def _local_step(
    f0: float,
    gf: np.ndarray,
    g0: np.ndarray,
    G: np.ndarray,
    lo: np.ndarray,
    hi: np.ndarray,
    exact_f: Callable[[np.ndarray], float] | None,
) -> np.ndarray:
    """The step of one trust-region iteration: minimise the objective (exact, or its linear model
    f0 + gf dz) subject to the linearised margins g0 + G dz >= INTERIOR inside [lo, hi]; when the
    linear model cannot meet them all, the step of least linearised violation (phase 1)."""
    from scipy.optimize import minimize

    k = len(gf)
    bounds = list(zip(lo, hi))

    def model_f(dz: np.ndarray) -> float:
        return exact_f(dz) if exact_f is not None else float(f0 + gf @ dz)

    def viol(dz: np.ndarray) -> float:
        r = np.minimum(g0 + G @ dz - INTERIOR, 0.0)
        return float(r @ r)

    start = np.zeros(k)
    if viol(start) > 0:
        r1 = minimize(viol, start, method="SLSQP", bounds=bounds, options={"maxiter": 100, "ftol": 1e-12})
        start = np.clip(r1.x, lo, hi)
    if viol(start) > 1e-10:
        return start
    r2 = minimize(
        model_f,
        start,
        method="SLSQP",
        bounds=bounds,
        constraints=[{"type": "ineq", "fun": lambda dz: g0 + G @ dz - INTERIOR, "jac": lambda dz: G}],
        options={"maxiter": 100, "ftol": 1e-10},
    )
    return np.clip(r2.x, lo, hi) if r2.success or viol(r2.x) <= 1e-10 else start


def _local(
    ev: Evaluator,
    u0: np.ndarray,
    ints: dict[str, int],
    objective: Callable[[Evaluation], float],
    exact: Callable[[Design], float] | None,
    max_iter: int | None = None,
    stages: Stages | None = None,
) -> tuple[Evaluation, int]:
    """One local search: trust-region SQP (module docstring). Each iteration linearises every
    constraint margin (and the objective, unless ``exact`` gives it in closed form) by forward
    differences and solves the local problem with SLSQP inside the trust region; the step is kept
    when the true model agrees (less violation, or as little and a lower objective).

    ``stages``: told at each iteration (the fraction: iterations begun of the most allowed)."""

    k = len(u0)
    u = np.clip(np.asarray(u0, float), 0.0, 1.0)
    e = ev.evaluate(ev.from_unit(u, ints))
    if k == 0 or not e.ok:
        return e, 0
    radius = TRUST_RADIUS
    it = 0
    iters = MAX_ITER if max_iter is None else max_iter
    while it < iters:
        if stages:
            stages(f"step {it + 1} of at most {iters}", it / iters)
        it += 1
        f0 = objective(e)
        g0 = np.array([c.margin for c in e.constraints])
        G = np.zeros((len(g0), k))
        gf = np.zeros(k)
        steps = []
        for i in range(k):
            h = FD_STEP if u[i] + FD_STEP <= 1.0 else -FD_STEP
            v = u.copy()
            v[i] += h
            steps.append((i, h, ev.from_unit(v, ints)))
        ev.warm([d for _, _, d in steps])  # the k neighbours' engine runs and physics calls together
        for i, h, di in steps:
            ei = ev.evaluate(di)
            if not ei.ok:
                continue
            G[:, i] = (np.array([c.margin for c in ei.constraints]) - g0) / h
            gf[i] = (objective(ei) - f0) / h
        lo = np.maximum(-radius, -u)
        hi = np.minimum(radius, 1.0 - u)
        exact_f = None if exact is None else (lambda dz, u=u: exact(ev.from_unit(u + dz, ints)))
        step = _local_step(f0, gf, g0, G, lo, hi, exact_f)
        cand = ev.evaluate(ev.from_unit(u + step, ints))
        v_old, v_new = _violation(e), _violation(cand)
        accept = cand.ok and (v_new < v_old - 1e-6 or (v_new <= max(v_old, 1e-9) and objective(cand) < f0 - 1e-9))
        size = float(np.max(np.abs(step))) if k else 0.0
        if accept:
            u = np.clip(u + step, 0.0, 1.0)
            e = cand
            if size >= 0.99 * radius:
                radius = min(2 * radius, 0.5)
            if size < MIN_STEP:
                break
        else:
            radius = 0.25 * min(radius, max(size, MIN_STEP))
            if radius < MIN_STEP:
                break
    return e, it


def round_design(d: Design, bounds: dict[str, tuple[float, float]], fine: float = 1.0) -> Design:
    """The design at a builder's resolution (Variable.step x ``fine``), inside the bounds, validated."""
    vals: dict[str, float | int] = {}
    for n, (lo, hi) in bounds.items():
        var = VARIABLE.get(n)
        if var is None:
            continue
        x = getattr(d, n)
        if var.integer:
            vals[n] = int(round(x))
        else:
            s = var.step * fine
            # the disc rounds down so that it still fits its (rounded) chamber
            x = (math.floor(x / s + 1e-9) if n == "absorber_diameter_m" else round(x / s)) * s
            x = min(max(x, math.ceil(lo / s - 1e-9) * s), math.floor(hi / s + 1e-9) * s)
            vals[n] = float(f"{x:.10g}")
    return d.with_changes(**vals)


def _feasible(e: Evaluation) -> bool:
    return e.ok and all(c.ok for c in e.constraints)


def _worst(e: Evaluation) -> float:
    return min((c.margin for c in e.constraints), default=-1.0) if e.ok else -1.0


def _better(a: Evaluation, b: Evaluation | None, objective: Callable[[Evaluation], float] | None = None) -> bool:
    """Whether a beats b: feasible before infeasible, then lower objective, then larger worst margin."""
    if b is None:
        return True
    fa, fb = _feasible(a), _feasible(b)
    if fa != fb:
        return fa
    if not fa:
        return _worst(a) > _worst(b)
    oa = a.objective if objective is None else objective(a)
    ob = b.objective if objective is None else objective(b)
    return oa < ob - 1e-12


@dataclass
class Optimum:
    """The optimiser's answer."""

    evaluation: Evaluation
    starts: list[StartResult]
    evaluations: int
    objective_name: str

    @property
    def design(self) -> Design:
        return self.evaluation.design

    @property
    def feasible(self) -> bool:
        return _feasible(self.evaluation)

    def binding(self) -> list[str]:
        return binding_names(self.evaluation, None)

    def to_dict(self) -> dict[str, Any]:
        # the spread over the first round's starts (later rounds of a reach-probability design ask more)
        # from the reported (rounded) objectives: a difference of two close end points is otherwise noise
        objs = [_report(s.objective) for s in self.starts if s.feasible and not s.start.startswith("round ")]
        return {
            "method": "trust-region SQP (forward differences; each step by scipy.optimize SLSQP) from several starts "
            "(base design + scrambled Sobol points); integers by neighbourhood search",
            "objective": self.objective_name,
            "objective_description": OBJECTIVE_HELP.get(self.objective_name, self.objective_name),
            "objective_value": self.evaluation.objective,
            "evaluations": self.evaluations,
            "starts": [s.to_dict() for s in self.starts],
            "starts_feasible": len(objs),
            "starts_objective_spread": _report(max(objs) - min(objs)) if objs else None,
            "binding": self.binding(),
        }


def binding_names(e: Evaluation, bounds: dict[str, tuple[float, float]] | None) -> list[str]:
    """Constraints within BINDING_MARGIN of their limit (or violated) and, with ``bounds``,
    variables at a bound (``name at low/high bound``)."""
    out = [c.name for c in e.constraints if c.margin < BINDING_MARGIN]
    if bounds:
        for n, (lo, hi) in bounds.items():
            x = getattr(e.design, n)
            var = VARIABLE[n]
            tol = var.step if var.integer else 1e-3 * (hi - lo)
            if x <= lo + tol:
                out.append(f"{n} at its lower bound {lo:g}")
            elif x >= hi - tol:
                out.append(f"{n} at its upper bound {hi:g}")
    return out


def optimise(
    ev: Evaluator,
    *,
    objective: Callable[[Evaluation], float] | None = None,
    objective_name: str | None = None,
    warm: Design | None = None,
    starts: int | None = None,
    integer_rounds: int = 3,
    max_iter: int | None = None,
    progress: ProgressHook | None = None,
) -> Optimum:
    """Minimise the objective over the problem's feasible set (module docstring).

    ``progress``: a hook (io/progress.py) told at each start and each of its iterations, the
    starts sharing :data:`PROGRESS_STARTS` of the run equally, then the whole-number neighbours."""
    prob = ev.problem
    n_starts = prob.starts if starts is None else starts
    obj = objective if objective is not None else (lambda e: e.objective)
    exact = None
    if objective is None and prob.objective in ("least_change", "least_novec", "least_film"):

        def exact(d: Design) -> float:
            return ev.objective(d, 0.0)

    stages = Stages.of(progress)
    base_eval = ev.evaluate(ev.base)
    if not base_eval.ok:
        raise InfeasibleError("the base design cannot be evaluated by the model", constraint="base")
    if objective is None and prob.objective == "least_change" and _feasible(base_eval) and base_eval.objective == 0.0:
        # the base design meets every constraint and the goal: least change is a sum of squares, so
        # its 0 there is the global minimum and no search can do better (exact, not a heuristic)
        start = StartResult(
            "base design (meets the goal: change 0 is the global minimum)", 0.0, True, _worst(base_eval), 0
        )
        stages("optimising: the base design already meets the target and every constraint, no search", 0.0)
        return _rounded_optimum(ev, base_eval, [start], objective_name or prob.objective, stages)
    from scipy.stats import qmc

    origin = warm if warm is not None else ev.base
    ints0 = ev.ints_of(origin)
    k = len(ev.cont)
    points = [("warm start" if warm is not None else "base design", ev.to_unit(origin))]
    if n_starts > 1 and k > 0:
        m = max(1, math.ceil(math.log2(n_starts)))
        sob = qmc.Sobol(d=k, scramble=True, seed=prob.seed).random_base2(m)
        points += [(f"sobol {i + 1}", sob[i]) for i in range(n_starts - 1)]
    results: list[StartResult] = []
    best: Evaluation | None = None
    for i, (label, u0) in enumerate(points):
        part = stages.part(
            PROGRESS_STARTS * i / len(points),
            PROGRESS_STARTS * (i + 1) / len(points),
            f"optimising: start {i + 1} of {len(points)} ({label}), ",
        )
        e, nit = _local(ev, u0, ints0, obj, exact, max_iter=max_iter, stages=part)
        results.append(StartResult(label, obj(e) if e.ok else math.nan, _feasible(e), _worst(e), nit, e.design))
        if _better(e, best, obj):
            best = e
    assert best is not None
    # integers: neighbours (+-1) of the best; a neighbour is re-optimised (warm) when at the best's
    # continuous values it already has a lower objective or less violation; repeat while one wins
    free_ints = [n for n in INTEGERS if n in prob.bounds]
    tried = {tuple(ints0.values())}
    neighbours = 0
    for _ in range(integer_rounds if free_ints else 0):
        cur = ev.ints_of(best.design)
        u_best = ev.to_unit(best.design)
        improved = False
        for n in free_ints:
            for step in (-1, 1):
                cand = dict(cur)
                cand[n] = cur[n] + step
                lo, hi = prob.bounds[n]
                if not lo <= cand[n] <= hi or tuple(cand.values()) in tried:
                    continue
                tried.add(tuple(cand.values()))
                e0 = ev.evaluate(ev.from_unit(u_best, cand))
                promising = e0.ok and (
                    _violation(e0) < _violation(best) - 1e-6
                    or (exact is not None and exact(e0.design) < obj(best))
                    or (exact is None and obj(e0) < obj(best))
                )
                if not promising:
                    continue
                # the neighbours' count is not known ahead: each takes half of what is left of their share
                neighbours += 1
                share = 1.0 - PROGRESS_STARTS
                part = stages.part(
                    PROGRESS_STARTS + share * (1 - 0.5 ** (neighbours - 1)),
                    PROGRESS_STARTS + share * (1 - 0.5**neighbours),
                    f"optimising: whole-number neighbour {n} = {cand[n]}, ",
                )
                e, nit = _local(ev, u_best, cand, obj, exact, max_iter=INTEGER_ITER, stages=part)
                results.append(
                    StartResult(
                        f"{n} = {cand[n]}", obj(e) if e.ok else math.nan, _feasible(e), _worst(e), nit, e.design
                    )
                )
                if _better(e, best, obj):
                    best, improved = e, True
        if not improved:
            break
    return _rounded_optimum(ev, best, results, objective_name or prob.objective, stages)


def _rounded_optimum(ev: Evaluator, best: Evaluation, results: list[StartResult], name: str, stages: Stages) -> Optimum:
    """The optimum at the builder's resolution; if rounding lost feasibility keep the best feasible
    evaluated design (finer if the builder's steps cross a constraint the optimum touches)."""
    final = best
    for fine in (1.0, 0.1, 0.01):
        try:
            rounded = ev.evaluate(round_design(best.design, ev.problem.bounds, fine))
        except InputError:
            continue
        if _feasible(rounded) or not _feasible(best):
            final = rounded
            break
    stages(
        "optimising: rounded to the builder's resolution"
        if _feasible(final)
        else "optimising: no design within the bounds meets every constraint",
        1.0,
    )
    return Optimum(final, results, ev.evaluations, name)


def performance_limit(
    problem: Problem,
    goal: Goal,
    calibration: Calibration = IDENTITY,
    model: str = "physics",
    growth_speed: float | None = None,
    evaluator: Evaluator | None = None,
    progress: ProgressHook | Stages | None = None,
) -> dict[str, Any]:
    """The largest value of the goal's quantity over the feasible set (the goal's own constraint
    dropped): ``{"limit", "binding", "design", "evaluations"}``. Never below the best feasible
    design any evaluation of ``evaluator`` (if given) has met. ``progress``: a hook (io/progress.py)
    told at each start and step of the maximising search, then at each restart and push."""
    stages = Stages.of(progress)
    ev = Evaluator(problem, goal, calibration, model, growth_speed, with_goal=False)
    opt = optimise(
        ev,
        objective=lambda e: -e.performance if e.ok else math.inf,
        objective_name="largest " + goal.kind,
        starts=max(problem.starts, LIMIT_STARTS),
        max_iter=LIMIT_ITER,
        progress=stages.part(0.0, PROGRESS_LIMIT_SEARCH, "the largest reachable target: "),
    )
    e = opt.evaluation
    stages("the largest reachable target: restarting from the best design", PROGRESS_LIMIT_SEARCH)

    def obj(x: Evaluation) -> float:
        return -x.performance if x.ok else math.inf

    # restart the local search from the best point with a fresh trust region while it still gains
    # (the success radius moves in 1 mm steps, which can shrink a trust region before the optimum)
    for _ in range(LIMIT_RESTARTS if _feasible(e) else 0):
        e2, _nit = _local(ev, ev.to_unit(e.design), ev.ints_of(e.design), obj, None, max_iter=LIMIT_ITER)
        if not (_feasible(e2) and e2.performance > e.performance * (1 + 1e-3)):
            break
        e = e2
    # push: the least-change search for a target a little beyond the limit found (the search that
    # designs); each success raises the limit to what that design reaches
    if _feasible(e) and goal.kind != "scene":
        for k in range(LIMIT_PUSHES):
            stages(
                f"the largest reachable target: asking for 2 % more ({k + 1} of at most {LIMIT_PUSHES})",
                PROGRESS_LIMIT_SEARCH + (1.0 - PROGRESS_LIMIT_SEARCH) * k / LIMIT_PUSHES,
            )
            push = Evaluator(problem, goal, calibration, model, growth_speed, required=e.performance * LIMIT_PUSH)
            p_opt = optimise(push, starts=1, integer_rounds=0)
            if not (p_opt.feasible and p_opt.evaluation.performance > e.performance):
                break
            e = ev.evaluate(p_opt.design)
    limit = e.performance if _feasible(e) else -math.inf
    floor = max(
        ev.best_feasible_performance, evaluator.best_feasible_performance if evaluator is not None else -math.inf
    )
    if floor > limit:
        limit = floor
    binding = [b for b in binding_names(e, problem.bounds) if not b.startswith("goal_") and b != "scene_flux_margin"]
    stages("the largest reachable target: found", 1.0)
    return {
        "limit": limit,
        "binding": binding,
        "design": e.design if _feasible(e) else None,
        "evaluations": ev.evaluations,
        "starts": [s.to_dict() for s in opt.starts],
    }


__all__ = [
    "REPORT_DIGITS",
    "BINDING_MARGIN",
    "CONTINUOUS",
    "DEFAULT_OBJECTIVE",
    "DEFAULT_SEED",
    "DEFAULT_STARTS",
    "Evaluation",
    "Evaluator",
    "FD_STEP",
    "FTOL",
    "GOAL_SLACK",
    "Goal",
    "INTEGERS",
    "INTEGER_ITER",
    "INTERIOR",
    "LIMIT_ITER",
    "LIMIT_PUSH",
    "LIMIT_PUSHES",
    "LIMIT_RESTARTS",
    "LIMIT_STARTS",
    "MAX_ITER",
    "MIN_STEP",
    "OBJECTIVES",
    "OBJECTIVE_HELP",
    "Optimum",
    "PROGRESS_STARTS",
    "Problem",
    "StartResult",
    "TRUST_RADIUS",
    "VARIABLE",
    "VARIABLES",
    "Variable",
    "binding_names",
    "check_objective",
    "film_area",
    "geometry_constraints",
    "load_problem",
    "novec_total",
    "optimise",
    "performance_limit",
    "round_design",
    "scene_flux_margin",
]
