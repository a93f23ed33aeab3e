"""The Python API: what a script or a notebook needs, in SI units, with results as dataclasses.

Each function here does what the command of the same name does, without printing or exiting:
:func:`design_robot` (``ppsa-design design``), :func:`check`, :func:`robustness`, :func:`simulate`,
:func:`success_radius`, :func:`curvature`, :func:`export`, :func:`verify_robot` (``verify``). Results
are plain frozen dataclasses whose ``to_dict()`` gives the command's ``--json`` output, and errors
are the command line's: :class:`~ppsa_designer.errors.InputError` for bad input (exit 2),
:class:`~ppsa_designer.errors.InfeasibleError` for a request that cannot be met (exit 3).

Designs are :class:`~ppsa_designer.model.design.Design` objects, the word ``"paper"`` (the paper's
robot) or a path to a design JSON file. The model behind every number is described in
``docs/model.md``; the robot and its semi-empirical model are

    Deglurkar, Xiao, Gockowski, Valentine, Hawkes, "A light- and heat-seeking vine-inspired robot
    with material-level responsiveness", arXiv:2301.07362 (2023).

Examples
--------
>>> import ppsa_designer as ppsa
>>> r = ppsa.design_robot(success_radius=0.6)
>>> r.verified["success_radius_m"] >= 0.6, r.feasible  # a target is a minimum, met with margin
(True, True)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # pragma: no cover - names for the type checker only
    import matplotlib.figure

    from ppsa_designer.io.progress import ProgressHook
    from ppsa_designer.model.calibration import Calibration
    from ppsa_designer.model.design import Design
    from ppsa_designer.model.scene import Scene
    from ppsa_designer.solver.solve import SolverConfig, Target
    from ppsa_designer.verify.verification import Verification

__all__ = [
    "CheckResult",
    "DesignResult",
    "RobotResult",
    "RobustnessResult",
    "SimulationResult",
    "check",
    "curvature",
    "design_robot",
    "export",
    "robustness",
    "simulate",
    "success_radius",
    "verify_robot",
]

#: Contraction models (``docs/model.md``): "physics" scales with the design, "paper" is the paper's fit.
MODELS = ("physics", "paper")


# ---- inputs -------------------------------------------------------------------------------------


def _design(design: Design | str | Path | None) -> Design:
    from ppsa_designer.model.design import Design, load_design

    if isinstance(design, Design):
        return design
    return load_design(None if design is None else str(design))


def _calibration(calibration: Calibration | str | Path | None) -> Calibration:
    from ppsa_designer.model.calibration import IDENTITY, Calibration, load_calibration

    if calibration is None:
        return IDENTITY
    if isinstance(calibration, Calibration):
        return calibration
    return load_calibration(calibration)


def _model(model: str) -> str:
    from ppsa_designer.errors import InputError

    if model not in MODELS:
        raise InputError("model", model, "must be 'physics' or 'paper'")
    return model


def _target(
    success_radius: float | None,
    curvature: float | None,
    lamp_scale: float,
    ambient_temperature: float | None,
    *,
    default_paper: bool,
) -> Target | None:
    from ppsa_designer.errors import InputError
    from ppsa_designer.solver.solve import DEFAULT_DESIGN_RADIUS, Target

    if success_radius is not None and curvature is not None:
        raise InputError("curvature", curvature, "give either success_radius or curvature, not both")
    for name, value in (("success_radius", success_radius), ("curvature", curvature), ("lamp_scale", lamp_scale)):
        if value is not None and not (isinstance(value, (int, float)) and 0 < value < float("inf")):
            raise InputError(name, value, "must be a positive finite number")
    if success_radius is not None:
        return Target("success_radius", float(success_radius), float(lamp_scale), ambient_temperature)
    if curvature is not None:
        return Target("curvature", float(curvature), float(lamp_scale), ambient_temperature)
    if default_paper:
        return Target("success_radius", DEFAULT_DESIGN_RADIUS, float(lamp_scale), ambient_temperature)
    return None


# ---- results ------------------------------------------------------------------------------------


@dataclass(frozen=True)
class RobustnessResult:
    """The Monte Carlo over fabrication and set-up tolerances (``docs/model.md``, section 8).

    Attributes
    ----------
    probability_at_design_offset : float
        Probability [-] of reaching the target from the design offset.
    design_offset_m : float
        The design offset [m] (the target success radius, or the design's own).
    offset_90_percent_m : float
        The largest offset [m] reached with at least 90 % probability.
    probability_vs_offset : tuple of dict
        ``{"offset_m", "probability"}`` at 0.8, 0.9, 1.0 and 1.1 x the design offset.
    samples : int
        Monte Carlo samples (fixed seed: the same request gives the same answer).
    data : dict
        Everything the command's ``--json`` prints (tolerances, seed, sampled ranges...).
    """

    probability_at_design_offset: float
    design_offset_m: float
    offset_90_percent_m: float
    probability_vs_offset: tuple[dict[str, float], ...]
    samples: int
    data: dict[str, Any] = field(repr=False)

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> RobustnessResult:
        return cls(
            float(d["probability_at_design_offset"]),
            float(d["design_offset_m"]),
            float(d["offset_90_percent_m"]),
            tuple(dict(c) for c in d["probability_vs_offset"]),
            int(d["samples"]),
            dict(d),
        )

    def to_dict(self) -> dict[str, Any]:
        """The ``ppsa-design robustness --json`` output."""
        return dict(self.data)


@dataclass(frozen=True)
class DesignResult:
    """A back-solved, verified and checked design (``ppsa-design design``).

    Attributes
    ----------
    design : Design
        The solved design (SI units).
    target : Target
        What it was solved for.
    verified : dict
        The forward model's figures for the design: ``success_radius_m`` [m],
        ``curvature_saturation_per_m`` [1/m], ``response_time_s`` [s].
    constraints : tuple of dict
        Every feasibility constraint: ``name``, ``value``, ``limit``, ``margin``, ``ok``, ``unit``,
        ``bound``, ``source``.
    solver : dict
        Solver details (evaluations, objective, model).
    robustness : RobustnessResult or None
        The Monte Carlo, when asked for (``tolerance=True``).
    data : dict
        Everything the solver reported, as the command's ``--json`` prints it (keys the solver
        adds, such as a reach probability, appear here and in :meth:`to_dict`).
    """

    design: Design
    target: Target
    verified: dict[str, float]
    constraints: tuple[dict[str, Any], ...]
    solver: dict[str, Any]
    robustness: RobustnessResult | None = None
    calibration: Calibration | None = field(default=None, repr=False)
    model: str = "physics"
    data: dict[str, Any] = field(default_factory=dict, repr=False)

    @property
    def feasible(self) -> bool:
        """True: every constraint is met (an infeasible request raises instead of returning)."""
        return all(c["ok"] for c in self.constraints)

    def to_dict(self) -> dict[str, Any]:
        """The ``ppsa-design design --json`` output, less ``outputs`` (written by :meth:`write`)."""
        out: dict[str, Any] = {k: v for k, v in self.data.items() if not k.startswith("_") and k != "outputs"}
        if not out:  # built by hand rather than by design_robot
            out = {"target": self.target.to_dict(), "design": self.design.to_dict(), "verified": dict(self.verified),
                   "constraints": [dict(c) for c in self.constraints], "feasible": self.feasible,
                   "solver": dict(self.solver)}  # fmt: skip
        if self.robustness is not None:
            out["robustness"] = self.robustness.to_dict()
        return out

    def write(
        self,
        folder: str | Path,
        *,
        sheet_mm: tuple[float, float] = (600.0, 400.0),
        kerf_mm: float = 0.0,
        page: str = "a4",
        force: bool = False,
    ) -> list[str]:
        """Write the build folder: design, verification, trajectory figure, fabrication files, manifest.

        Parameters
        ----------
        folder : str or Path
            The folder to create; it appears whole or not at all.
        sheet_mm : (float, float)
            Stock sheet for nesting, width and height [mm].
        kerf_mm : float
            Laser kerf [mm]; cut outlines are offset outward by half of it.
        page : {"a4", "letter"}
            Paper of the tiled 1:1 PDF.
        force : bool
            Replace an existing folder (only one this tool wrote).

        Returns
        -------
        list of str
            The file names written, sorted.
        """
        from ppsa_designer.fab.writer import check_options
        from ppsa_designer.io.outdir import check_writable, output_folder
        from ppsa_designer.solver.pipeline import build_design_folder

        folder = Path(folder)
        check_options(sheet_mm, kerf_mm, page.lower())
        check_writable(folder, force, option="folder")
        result = {**self.to_dict(), "_design": self.design}
        fab_opts = {"sheet_mm": tuple(sheet_mm), "kerf_mm": kerf_mm, "page": page.lower()}
        with output_folder(folder, force, option="folder") as tmp:
            return build_design_folder(tmp, result, _calibration(self.calibration), self.model, fab_opts)


@dataclass(frozen=True)
class CheckResult:
    """Every feasibility constraint of a design (``ppsa-design check``).

    Attributes
    ----------
    feasible : bool
        True when every constraint is met.
    constraints : tuple of dict
        ``name``, ``value``, ``limit``, ``margin`` (relative, positive when met), ``ok``, ``unit``,
        ``bound`` ("upper" or "lower"), ``source``.
    message : str or None
        Why it is infeasible, naming the binding constraint (None when feasible).
    """

    feasible: bool
    constraints: tuple[dict[str, Any], ...]
    message: str | None = None

    @property
    def binding(self) -> dict[str, Any] | None:
        """The failed constraint with the least margin, or None."""
        bad = [c for c in self.constraints if not c["ok"]]
        return min(bad, key=lambda c: c["margin"]) if bad else None

    def to_dict(self) -> dict[str, Any]:
        """The ``ppsa-design check --json`` output."""
        return {"feasible": self.feasible, "constraints": [dict(c) for c in self.constraints]}


@dataclass(frozen=True)
class RobotResult:
    """Where one robot of a scene ended (``ppsa-design simulate``); lengths in m.

    Attributes
    ----------
    reached : bool
        Its tip entered the target.
    stop_reason : {"reached_target", "full_length", "blocked"}
    tip_m : (float, float)
        Tip position [m].
    path_m : numpy.ndarray
        Centreline points from base to tip, shape (n, 2) [m].
    length_m : float
        Grown length [m].
    end_of_actuated_m : (float, float)
        End of the last PPSA strip [m] (the paper's star marker).
    time_s : float or None
        Growth time [s] (time-stepped mode only).
    """

    reached: bool
    stop_reason: str
    tip_m: tuple[float, float]
    path_m: Any
    length_m: float
    end_of_actuated_m: tuple[float, float]
    time_s: float | None = None

    def to_dict(self) -> dict[str, Any]:
        import numpy as np

        out = {
            "reached": self.reached,
            "stop_reason": self.stop_reason,
            "tip_m": list(self.tip_m),
            "path_m": np.asarray(self.path_m).tolist(),
            "length_m": self.length_m,
            "end_of_actuated_m": list(self.end_of_actuated_m),
        }
        if self.time_s is not None:
            out["time_s"] = self.time_s
        return out


@dataclass(frozen=True)
class SimulationResult:
    """The robots of a scene after growing, in scene order, and the scene."""

    robots: tuple[RobotResult, ...]
    scene: Scene = field(repr=False)

    def to_dict(self) -> dict[str, Any]:
        """The ``ppsa-design simulate --json`` output."""
        return {"robots": [r.to_dict() for r in self.robots]}

    def figure(self, title: str = "") -> matplotlib.figure.Figure:
        """The scene and the paths as a matplotlib Figure (lamp, target, obstacles, scale bar)."""
        from ppsa_designer import plots

        labels = [f"robot {i}: {plots.STOP_TEXT.get(r.stop_reason, r.stop_reason)}" for i, r in enumerate(self.robots)]
        return plots.scene_figure(
            lamps=self.scene.lamps,
            target=self.scene.target,
            obstacles=self.scene.obstacles,
            paths=[r.path_m for r in self.robots],
            labels=labels,
            title=title,
        )


# ---- functions ----------------------------------------------------------------------------------


def design_robot(
    success_radius: float | None = None,
    curvature: float | None = None,
    *,
    lamp_scale: float = 1.0,
    ambient_temperature: float | None = None,
    config: SolverConfig | str | Path | None = None,
    calibration: Calibration | str | Path | None = None,
    model: str = "physics",
    growth_speed: float | None = None,
    confidence: float = 0.9,
    nominal: bool = False,
    tolerance: bool = False,
    samples: int = 2000,
    progress: ProgressHook | None = None,
) -> DesignResult:
    """Back-solve a design for a target, verify it with the forward simulator and check it.

    The solver finds the least relative change from the paper's robot that meets the target at the
    reach probability ``confidence`` within the buildable bounds, re-simulates it, checks it with a
    fresh Monte Carlo and checks every feasibility constraint (``docs/model.md``, sections 6-7):
    what ``ppsa-design design`` does.

    Parameters
    ----------
    success_radius : float, optional
        Target success radius [m]: the largest offset from the lamp from which the robot still
        reaches it in the paper's hit test. Default (no target): the largest offset the paper's robot
        reached from, 0.59 m.
    curvature : float, optional
        Target saturation curvature [1/m] instead.
    lamp_scale : float
        Flux multiplier for a lamp stronger or weaker than the paper's [-].
    ambient_temperature : float, optional
        Room temperature [K]; default the base design's (22 C for the paper's).
    config : SolverConfig or path, optional
        Base design, bounds and fixed variables (a solver config TOML path, or an object).
    calibration : Calibration or path, optional
        Applied to every prediction.
    model : {"physics", "paper"}
        The contraction model.
    growth_speed : float, optional
        Tip growth speed for the response check [m/s] (default 0.001).
    confidence : float
        Probability [-] in (0, 1) with which a robot built within the tolerances must reach the
        target (``ppsa-design design --confidence``; default 0.9, README "Reach probability").
    nominal : bool
        Design for the nominal target only (``--nominal``); the reach probability is still reported.
    tolerance : bool
        Also run the Monte Carlo over fabrication and set-up tolerances.
    samples : int
        Monte Carlo samples.
    progress : callable, optional
        ``progress(stage, fraction)``, told at each stage of the search and the verification
        (``ppsa_designer.io.progress``); it changes no result.

    Returns
    -------
    DesignResult

    Raises
    ------
    InfeasibleError
        The target is out of reach or the solved design fails a constraint (the message names it;
        ``nearest`` is the largest target estimated at the probability, ``limit`` the nominal one).

    References
    ----------
    Deglurkar et al., arXiv:2301.07362: the hit test (Fig. 7) and the paper's robot (Fig. 2).

    Examples
    --------
    >>> import ppsa_designer as ppsa
    >>> r = ppsa.design_robot(curvature=5.0)
    >>> r.verified["curvature_saturation_per_m"] >= 5.0  # a target is a minimum
    True
    >>> r.design == ppsa.paper_design()  # the paper's robot already bends this tightly: no change
    True
    """
    from ppsa_designer.errors import InfeasibleError
    from ppsa_designer.solver.designer import check_confidence
    from ppsa_designer.solver.pipeline import design_and_verify
    from ppsa_designer.solver.solve import SolverConfig, load_config

    tgt = _target(success_radius, curvature, lamp_scale, ambient_temperature, default_paper=True)
    assert tgt is not None  # default_paper: the paper's reached offset when no target is given
    cal = _calibration(calibration)
    cfg = config if isinstance(config, SolverConfig) else load_config(config)
    conf = None if nominal else check_confidence(confidence)
    res = design_and_verify(tgt, cfg, cal, _model(model), growth_speed, conf, progress=progress)
    if not res["feasible"]:
        raise InfeasibleError(
            res["message"],
            constraint=res.get("binding"),
            nearest=res.get("nearest", res.get("limit")),
            limit=res.get("limit"),
        )
    rob = None
    if tolerance:
        from ppsa_designer.solver.robustness import robustness as run

        rob = RobustnessResult.from_dict(run(res["_design"], tgt, cal, model, samples=samples))
    return DesignResult(
        data={k: v for k, v in res.items() if not k.startswith("_")},
        design=res["_design"],
        target=tgt,
        verified=dict(res["verified"]),
        constraints=tuple(res["constraints"]),
        solver=dict(res["solver"]),
        robustness=rob,
        calibration=cal,
        model=model,
    )


def check(
    design: Design | str | Path = "paper",
    *,
    success_radius: float | None = None,
    curvature: float | None = None,
    lamp_scale: float = 1.0,
    ambient_temperature: float | None = None,
    growth_speed: float | None = None,
    calibration: Calibration | str | Path | None = None,
    model: str = "physics",
) -> CheckResult:
    """Check a design (and optionally a target) against every feasibility constraint.

    Parameters
    ----------
    design : Design, "paper" or path
    success_radius, curvature : float, optional
        A target [m] or [1/m]: adds whether any buildable design, and this one, reaches it.
    lamp_scale : float
        Flux multiplier [-].
    ambient_temperature : float, optional
        Room temperature [K].
    growth_speed : float, optional
        Tip growth speed for the response check [m/s].
    calibration : Calibration or path, optional
    model : {"physics", "paper"}

    Returns
    -------
    CheckResult
        Never raises for an infeasible design: ``feasible`` is False and ``message`` says why.

    Examples
    --------
    >>> import ppsa_designer as ppsa
    >>> r = ppsa.check("paper")
    >>> r.feasible, len(r.constraints) >= 7
    (True, True)
    >>> hot = ppsa.check("paper", ambient_temperature=303.15)  # 30 C: too near Novec's 34 C boiling point
    >>> hot.feasible, [c["name"] for c in hot.constraints if c["name"] == "room_temperature" and not c["ok"]]
    (False, ['room_temperature'])
    """
    from ppsa_designer.solver.pipeline import check_design

    d = _design(design)
    tgt = _target(success_radius, curvature, lamp_scale, ambient_temperature, default_paper=False)
    rep = check_design(
        d,
        tgt,
        _calibration(calibration),
        _model(model),
        lamp_scale=lamp_scale,
        ambient_temperature=ambient_temperature,
        growth_speed=growth_speed,
    )
    return CheckResult(
        feasible=bool(rep["feasible"]), constraints=tuple(rep["constraints"]), message=rep.get("message")
    )


def robustness(
    design: Design | str | Path = "paper",
    *,
    offset_m: float | None = None,
    samples: int = 2000,
    lamp_scale: float = 1.0,
    calibration: Calibration | str | Path | None = None,
    model: str = "physics",
) -> RobustnessResult:
    """Probability that a built robot reaches the lamp, over fabrication and set-up tolerances.

    A Monte Carlo (fixed seed) over the Novec fill (10 %), the seal positions (1 mm), the lamp's
    output (10 %) and the room temperature (2 K), all samples growing in one batch of the paper's
    hit test (``docs/model.md``, section 8).

    Parameters
    ----------
    design : Design, "paper" or path
    offset_m : float, optional
        Start offset to test [m]; default the design's success radius.
    samples : int
        Monte Carlo samples (10 to 1,000,000).
    lamp_scale : float
        Flux multiplier [-].
    calibration : Calibration or path, optional
    model : {"physics", "paper"}

    Returns
    -------
    RobustnessResult

    Examples
    --------
    >>> import ppsa_designer as ppsa
    >>> r = ppsa.robustness("paper", offset_m=0.5, samples=200)
    >>> r.probability_at_design_offset > 0.9
    True
    """
    from ppsa_designer.sim import predict
    from ppsa_designer.solver.robustness import robustness as run
    from ppsa_designer.solver.solve import Target

    d = _design(design)
    cal = _calibration(calibration)
    tgt = _target(offset_m, None, lamp_scale, None, default_paper=False)
    if tgt is None and lamp_scale != 1.0:
        tgt = Target("success_radius", predict.success_radius(d, cal, lamp_scale, _model(model)), lamp_scale)
    return RobustnessResult.from_dict(run(d, tgt, cal, _model(model), samples=samples))


def simulate(
    scene: Scene | str | Path | None = None,
    design: Design | str | Path = "paper",
    *,
    offset_m: float | None = None,
    growth_speed: float | None = None,
    calibration: Calibration | str | Path | None = None,
    model: str = "physics",
) -> SimulationResult:
    """Grow robots in a scene and report where they end.

    Parameters
    ----------
    scene : Scene or path, optional
        A scene (or a scene TOML file); default the paper's hit test at ``offset_m``.
    design : Design, "paper" or path
        The design of robots the scene does not give one (and of the hit test's robot).
    offset_m : float, optional
        Start offset of the paper's hit test [m] (default 0.59 m, the paper's reached case).
    growth_speed : float, optional
        Time-stepped mode: the tip grows at this speed [m/s] and each pouch follows its temperature.
    calibration : Calibration or path, optional
    model : {"physics", "paper"}

    Returns
    -------
    SimulationResult
        ``robots`` in scene order; ``figure()`` draws them.

    Examples
    --------
    >>> import ppsa_designer as ppsa
    >>> r = ppsa.simulate(offset_m=0.59)
    >>> r.robots[0].reached, r.robots[0].stop_reason
    (True, 'reached_target')
    >>> ppsa.simulate(offset_m=0.8).robots[0].reached
    False
    """
    from ppsa_designer.constants import PAPER_HIT_OFFSET_REACHED
    from ppsa_designer.errors import InputError
    from ppsa_designer.model.scene import Scene, load_scene
    from ppsa_designer.sim import predict

    d = _design(design)
    cal = _calibration(calibration)
    if scene is not None and offset_m is not None:
        raise InputError("offset_m", offset_m, "cannot be combined with a scene (the offset defines the paper scene)")
    if scene is None:
        sc = predict.paper_scene(PAPER_HIT_OFFSET_REACHED if offset_m is None else float(offset_m), d)
    elif isinstance(scene, Scene):
        sc = scene
    else:
        sc = load_scene(scene, default_design=d)
    if growth_speed is not None:
        from ppsa_designer.sim.growth import simulate_scene_timed

        rows = simulate_scene_timed(sc, growth_speed, cal, _model(model))
    else:
        rows = predict.simulate_scene(sc, cal, _model(model))
    import numpy as np

    robots = tuple(
        RobotResult(
            reached=bool(r["reached"]),
            stop_reason=str(r["stop_reason"]),
            tip_m=(float(r["tip_m"][0]), float(r["tip_m"][1])),
            path_m=np.asarray(r["path_m"], dtype=float),
            length_m=float(r["length_m"]),
            end_of_actuated_m=(float(r["end_of_actuated_m"][0]), float(r["end_of_actuated_m"][1])),
            time_s=float(r["time_s"]) if "time_s" in r else None,
        )
        for r in rows
    )
    return SimulationResult(robots=robots, scene=sc)


def success_radius(
    design: Design | str | Path = "paper",
    *,
    lamp_scale: float = 1.0,
    ambient_temperature: float | None = None,
    calibration: Calibration | str | Path | None = None,
    model: str = "physics",
) -> float:
    """The largest hit-test offset [m] from which the robot still reaches the target, to 1 mm.

    The paper's hit test (Fig. 7): the lamp at the origin facing -y, the robot's base at
    (-1.0, -offset) growing along +x, 1.8 m grown, the target 0.6 m x 0.3 m in front of the lamp.

    Parameters
    ----------
    design : Design, "paper" or path
    lamp_scale : float
        Flux multiplier [-].
    ambient_temperature : float, optional
        Room temperature [K].
    calibration : Calibration or path, optional
    model : {"physics", "paper"}

    Returns
    -------
    float
        Success radius [m]. The paper: reached at 0.59 m, missed at 0.74 m.

    Examples
    --------
    >>> import ppsa_designer as ppsa
    >>> 0.59 <= ppsa.success_radius("paper") < 0.74
    True
    >>> ppsa.success_radius("paper", lamp_scale=1.2) > ppsa.success_radius("paper")
    True
    """
    from ppsa_designer.sim import predict

    return float(
        predict.success_radius(
            _design(design),
            _calibration(calibration),
            lamp_scale,
            _model(model),
            ambient_temperature=ambient_temperature,
        )
    )


def curvature(
    design: Design | str | Path = "paper",
    distance_m: float | Sequence[float] = 0.3,
    *,
    lamp_scale: float = 1.0,
    ambient_temperature: float | None = None,
    calibration: Calibration | str | Path | None = None,
    model: str = "physics",
) -> Any:
    """The paper's curvature test: a section at a distance from the lamp, lit side facing it.

    Parameters
    ----------
    design : Design, "paper" or path
    distance_m : float or array of float
        Distance from the lamp [m].
    lamp_scale : float
        Flux multiplier [-].
    ambient_temperature : float, optional
        Room temperature [K].
    calibration : Calibration or path, optional
    model : {"physics", "paper"}

    Returns
    -------
    float or numpy.ndarray
        Curvature [1/m]; saturates near the lamp (the paper predicts about 5.3 1/m, Fig. 6).

    Examples
    --------
    >>> import ppsa_designer as ppsa
    >>> 4.8 < ppsa.curvature("paper", 0.3) < 5.8  # saturated near the lamp; the paper predicts about 5.3
    True
    >>> ppsa.curvature("paper", 1.5) < 0.5
    True
    """
    from ppsa_designer.sim import predict

    return predict.curvature(
        _design(design),
        distance_m,
        _calibration(calibration),
        _model(model),
        lamp_scale,
        ambient_temperature=ambient_temperature,
    )


def export(
    design: Design | str | Path,
    folder: str | Path,
    *,
    sheet_mm: tuple[float, float] = (600.0, 400.0),
    kerf_mm: float = 0.0,
    page: str = "a4",
    force: bool = False,
) -> list[str]:
    """Write the fabrication files of a design (``ppsa-design export``).

    Cut and seal patterns (DXF, SVG, tiled 1:1 PDF), microweldr weld files, checklists and preview
    meshes, with ``design.json`` and ``manifest.json``; the folder appears whole or not at all.

    Parameters
    ----------
    design : Design, "paper" or path
    folder : str or Path
        The folder to create.
    sheet_mm : (float, float)
        Stock sheet for nesting, width and height [mm].
    kerf_mm : float
        Laser kerf [mm].
    page : {"a4", "letter"}
        Paper of the tiled PDF.
    force : bool
        Replace an existing folder.

    Returns
    -------
    list of str
        The file names written.

    Examples
    --------
    >>> import tempfile, pathlib, ppsa_designer as ppsa
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     files = ppsa.export("paper", pathlib.Path(tmp) / "build")
    >>> "pattern.dxf" in files and "checklist.html" in files
    True
    """
    from ppsa_designer.fab.writer import check_options, write_fabrication
    from ppsa_designer.io.jsonfmt import dumps
    from ppsa_designer.io.outdir import check_writable, manifest, output_folder
    from ppsa_designer.sim import predict

    d = _design(design)
    folder = Path(folder)
    sheet = (float(sheet_mm[0]), float(sheet_mm[1]))
    check_options(sheet, kerf_mm, page.lower())
    check_writable(folder, force, option="folder")
    pose, perf = predict.preview_pose(d), predict.performance(d)
    with output_folder(folder, force, option="folder") as tmp:
        (tmp / "design.json").write_text(d.to_json(), encoding="utf-8", newline="\n")
        names = write_fabrication(
            d, tmp, sheet_mm=sheet, kerf_mm=kerf_mm, page=page.lower(), pose=pose, performance=perf
        )
        (tmp / "manifest.json").write_text(dumps(manifest(tmp)), encoding="utf-8", newline="\n")
    return ["design.json", *names, "manifest.json"]


def verify_robot(
    design: Design | str | Path,
    data: str | Path,
    *,
    out: str | Path | None = None,
    calibration: Calibration | str | Path | None = None,
    tolerance: float | None = None,
    min_agreement: float = 1.0,
    model: str = "physics",
    force: bool = False,
) -> Verification:
    """Compare a built robot's measurements with the model (``ppsa-design verify``).

    Parameters
    ----------
    design : Design, "paper" or path
    data : str or Path
        A measurement CSV; its header says which test (curvature vs distance, hit test,
        contraction, response time; README, "Measurement CSVs").
    out : str or Path, optional
        Also write the report folder (report.html, report.md, verification.json, calibration.json).
    calibration : Calibration or path, optional
        Applied to every prediction; the result's calibration stacks this test's correction on it.
    tolerance : float, optional
        Pass/fail threshold of the test's metric in its unit (defaults: ``docs/model.md``, section 9).
    min_agreement : float
        Hit test: fraction of cases whose hit/miss must agree [-].
    model : {"physics", "paper"}
    force : bool
        Replace an existing ``out`` folder.

    Returns
    -------
    Verification
        ``passed``, ``summary`` (the ``--json`` figures), ``rows``, ``calibration`` (the correction
        that brings the model onto the data) and ``to_dict()`` (``verification.json``).

    Examples
    --------
    >>> import ppsa_designer as ppsa
    >>> from importlib.resources import files
    >>> data = files("ppsa_designer.data.examples") / "curvature.csv"
    >>> v = ppsa.verify_robot("paper", data)
    >>> v.kind, 1.1 < v.summary["ratio_measured_to_predicted"] < 1.8  # the paper measured ~1.4 x its model
    ('curvature', True)
    """
    from ppsa_designer.verify.csvdata import VERIFY_KINDS, read_csv
    from ppsa_designer.verify.verification import verify

    ds = read_csv(Path(str(data)), expect=VERIFY_KINDS)
    v = verify(
        _design(design),
        ds,
        calibration=_calibration(calibration),
        tolerance=tolerance,
        min_agreement=min_agreement,
        model=_model(model),
    )
    if out is not None:
        from ppsa_designer.io.outdir import check_writable, output_folder
        from ppsa_designer.verify.report import write_report

        check_writable(Path(out), force, option="out")
        with output_folder(Path(out), force, option="out") as tmp:
            write_report(tmp, v)
    return v
