"""The chains the commands run: design and verify, check a design, write a build folder.

Kept out of the CLI so that the command functions only parse, call and print.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ppsa_designer.constants import ZERO_CELSIUS
from ppsa_designer.errors import InfeasibleError, InputError
from ppsa_designer.io.progress import ProgressHook, Stages
from ppsa_designer.model.calibration import IDENTITY, Calibration
from ppsa_designer.model.design import Design
from ppsa_designer.solver import constraints as K
from ppsa_designer.solver.designer import DEFAULT_CONFIDENCE, design_for_goal
from ppsa_designer.solver.optimise import VARIABLE, performance_limit
from ppsa_designer.solver.solve import SolverConfig, Target

if TYPE_CHECKING:
    from ppsa_designer.model.scene import Scene

_WHAT = {"success_radius": ("success radius", "m"), "curvature": ("saturation curvature", "1/m")}

#: Expected seconds of each part of :func:`run_design`, which share its progress in proportion
#: (measured on the 2-core benchmark machine: designs for the paper's lamp took 8 to 19 s, the build
#: folder 0.9 to 1.4 s; the tolerance Monte Carlo 0.9 s for 2000 samples, README 56 s for 200000).
PROGRESS_DESIGN_S = 12.0
PROGRESS_FOLDER_S = 1.2
PROGRESS_MC_S_PER_SAMPLE = 3e-4
#: Share of :func:`design_and_verify` the design search takes; the forward checks take the rest
#: (0.03 s of 8 s and more in the same runs).
PROGRESS_SEARCH = 0.99


def _hint(bad: K.Constraint, growth_speed: float) -> str:
    """The nearest feasible request, where one follows directly from the failed constraint."""
    if bad.name == "response_vs_growth" and bad.value > 0:
        return f"; grow at most {growth_speed * bad.limit / bad.value * 1e3:.2f} mm/s (--growth-speed)"
    return ""


def verified_performance(
    design: Design, target: Target | None, calibration: Calibration = IDENTITY, model: str = "physics"
) -> dict[str, Any]:
    """Forward-model figures of a design: success radius, saturation curvature (centreline and the paper's
    circle through the lit-side PPSA centres), response time, and the heat balance's calibrated disc
    absorptance (bounded to (0, 1]; physics/optics.py)."""
    from ppsa_designer.sim import predict

    lamp = target.lamp_scale if target else 1.0
    amb = target.ambient_temperature if target else None
    d = design if amb is None else design.with_changes(ambient_temperature_k=amb)
    return {
        "success_radius_m": predict.success_radius(d, calibration, lamp, model),
        "curvature_saturation_per_m": predict.saturation_curvature(d, calibration, model),
        "curvature_saturation_paper_circle_per_m": predict.saturation_curvature_paper_circle(d, calibration, model),
        "response_time_s": predict.response_time(
            d, predict.quality_check_distance(d, calibration, model), calibration, lamp
        ),
        "absorber_absorptance": predict.absorber_absorptance(calibration),
    }


def _goal_summary(goal: Target) -> str:
    if goal.kind == "scene":
        return f"robot {goal.robot} of the scene {goal.scene_path} reaches its target"
    what, unit = _WHAT[goal.kind]
    return f"a {what} of at least {goal.value:g} {unit}"


def design_name(target: Target) -> str:
    """The name a designed robot gets: what it was designed for (:meth:`Goal.design_name`)."""
    return target.design_name()


def design_and_verify(
    target: Target,
    config: SolverConfig,
    calibration: Calibration = IDENTITY,
    model: str = "physics",
    growth_speed: float | None = None,
    confidence: float | None = DEFAULT_CONFIDENCE,
    *,
    progress: ProgressHook | None = None,
) -> dict[str, Any]:
    """Optimise a design for the target at the reach probability ``confidence`` (designer.py),
    verify it with the forward simulator and a fresh Monte Carlo, report every constraint margin.

    Returns ``feasible`` False with ``message``, ``binding``, ``limit`` (the true nominal limit over
    the feasible set) and ``nearest`` (the largest target estimated reachable at ``confidence``;
    the limit itself without one) when the target is out of reach. ``progress``: a hook
    (io/progress.py) told at each stage of the search and the verification, ending at 1.0."""
    from ppsa_designer.model.section import MODELS

    if model not in MODELS:  # before the search, which would read a refusal as "out of reach"
        raise InputError("model", model, "must be one of " + ", ".join(MODELS))
    stages = Stages.of(progress)
    try:
        out = design_for_goal(
            target,
            config,
            calibration,
            model,
            confidence=confidence,
            growth_speed=growth_speed,
            progress=stages.part(0.0, PROGRESS_SEARCH),
        )
    except InfeasibleError as exc:
        stages("out of reach: " + exc.constraint if exc.constraint else "out of reach", 1.0)
        return {
            "feasible": False,
            "message": str(exc),
            "binding": exc.constraint,
            "nearest": exc.nearest,
            "limit": exc.limit,
            "target": target.to_dict(),
        }
    design = out["design"]
    if design != config.base:
        design = design.with_changes(name=design_name(target))
    opt = out["optimum"]
    stages("verifying: the forward model and every constraint", PROGRESS_SEARCH)
    verified = verified_performance(design, target, calibration, model)
    if target.kind == "scene":
        from ppsa_designer.solver.optimise import scene_flux_margin

        verified["scene_flux_margin"] = scene_flux_margin(design, target.scene, target.robot, calibration, model)
        verified["scene_reached"] = verified["scene_flux_margin"] >= 0
    cons = list(out["evaluation"].constraints)
    prob = out["reach_probability"]
    if confidence is not None:
        cons.append(
            K.make_constraint(
                "reach_probability",
                prob["estimate"],
                confidence,
                "-",
                "lower",
                f"fresh Monte Carlo ({prob['samples']} samples, seed {prob['seed']}) of the "
                "tolerance model against the requested confidence",
            )
        )
    bad = K.binding(cons)
    result = {
        "target": {**target.to_dict(), "confidence": confidence},
        "design": design.to_dict(),
        "verified": verified,
        "reach_probability": {k: prob[k] for k in ("estimate", "ci_low", "ci_high", "samples")},
        "reach_probability_detail": {k: v for k, v in prob.items() if k not in ("estimate", "ci_low", "ci_high")},
        "constraints": [c.to_dict() for c in cons],
        "feasible": bad is None,
        "solver": {
            **opt.to_dict(),
            "model": model,
            "required_nominal": out["required"],
            "confidence_rounds": out["rounds"],
            "bounds": {n: list(b) for n, b in config.bounds.items()},
            "bound_sources": {n: VARIABLE[n].source for n in config.bounds},
        },
        "_design": design,
        "_goal": target,
        "_base": config.base,
    }
    if bad is not None:
        result["binding"] = bad.name
        result["message"] = (
            f"the design for {_goal_summary(target)} fails the constraint "
            f"{bad.name}: {bad.value:.4g} {bad.unit} against a "
            f"{'maximum' if bad.bound == 'upper' else 'minimum'} of {bad.limit:.4g} {bad.unit} "
            f"({bad.source}){_hint(bad, K.DEFAULT_GROWTH_SPEED if growth_speed is None else growth_speed)}"
        )
    stages("verified" if bad is None else f"verified: fails {bad.name}", 1.0)
    return result


def check_design(
    design: Design,
    target: Target | None,
    calibration: Calibration = IDENTITY,
    model: str = "physics",
    *,
    lamp_scale: float = 1.0,
    ambient_temperature: float | None = None,
    growth_speed: float | None = None,
    config: SolverConfig | None = None,
    scene: Scene | None = None,
) -> dict[str, Any]:
    """Every constraint for a design; with a target, the design's own performance against it and,
    when the design falls short, the largest value any buildable design reaches (the true limit).

    ``scene``: take the film checks' hottest flux from this scene's robots instead of the hit test.
    """
    from ppsa_designer.sim import predict

    gs = K.DEFAULT_GROWTH_SPEED if growth_speed is None else growth_speed
    cons = K.design_constraints(
        design,
        ambient_temperature=ambient_temperature,
        lamp_scale=lamp_scale,
        growth_speed=gs,
        calibration=calibration,
        model=model,
        scene=scene,
    )
    nearest = None
    if target is not None:
        what, unit = _WHAT[target.kind]
        d = design if ambient_temperature is None else design.with_changes(ambient_temperature_k=ambient_temperature)
        own = (
            predict.success_radius(d, calibration, lamp_scale, model)
            if target.kind == "success_radius"
            else predict.saturation_curvature(d, calibration, model)
        )
        if own < target.value:
            lim = performance_limit(config or SolverConfig(base=d), target, calibration, model, gs)
            nearest = max(lim["limit"], own if K.binding(cons) is None else -np.inf)
            cons.append(
                K.target_constraint(
                    target.kind,
                    target.value,
                    nearest,
                    f"the most any design within the buildable bounds reaches with this lamp "
                    f"(scale {lamp_scale:g}) and room (binding there: "
                    f"{', '.join(lim['binding']) or 'none'})",
                )
            )
        cons.append(
            K.make_constraint(
                f"design_{target.kind}", own, target.value, unit, "lower", f"this design's {what} against the target"
            )
        )
    bad = K.binding(cons)
    report = {"feasible": bad is None, "constraints": [c.to_dict() for c in cons]}
    if bad is not None:
        report["binding"] = bad.name
        hint = _hint(bad, gs)
        if bad.name.endswith("_reachable") and target is not None:
            what, unit = _WHAT[target.kind]
            amb_c = (ambient_temperature or design.ambient_temperature_k) - ZERO_CELSIUS
            report["message"] = (
                f"a {what} of {target.value:g} {unit} is out of reach: with this lamp (scale "
                f"{lamp_scale:g}) at {amb_c:.0f} C the largest is {nearest:.3f} {unit} "
                f"({bad.source})"
            )
            report["limit"] = nearest
        else:
            report["message"] = (
                f"infeasible: {bad.name} is {bad.value:.4g} {bad.unit} against a "
                f"{'maximum' if bad.bound == 'upper' else 'minimum'} of {bad.limit:.4g} {bad.unit} "
                f"({bad.source}){hint}"
            )
    return report


def build_design_folder(
    folder: Path,
    result: dict[str, Any],
    calibration: Calibration,
    model: str,
    fab_opts: dict[str, Any],
    *,
    progress: ProgressHook | None = None,
) -> list[str]:
    """Write design.json, verification.json, trajectory.png, the fabrication files and manifest.json.

    ``progress``: a hook (io/progress.py) told as each file (or group of files) is started, ending at
    1.0 when manifest.json is written."""
    from ppsa_designer import plots
    from ppsa_designer.fab.writer import write_fabrication
    from ppsa_designer.io.jsonfmt import dumps
    from ppsa_designer.io.outdir import manifest
    from ppsa_designer.sim import predict

    design: Design = result["_design"]
    # shares: the figure took 0.6 s of the folder's 1.2 s, the fabrication files 0.6 s (fab/writer.py)
    stages = Stages.of(progress).part(0.0, 1.0, "writing the build folder: ")
    stages("design.json, verification.json", 0.0)
    (folder / "design.json").write_text(design.to_json(), encoding="utf-8")
    public = {k: v for k, v in result.items() if not k.startswith("_")}
    (folder / "verification.json").write_text(dumps(public), encoding="utf-8")
    radius = result["verified"]["success_radius_m"]
    stages("trajectory.png", 0.01)
    goal = result.get("_goal")
    if goal is not None and goal.kind == "scene":
        from dataclasses import replace

        scene = goal.scene
        robots = tuple(replace(r, design=design) if i == goal.robot else r for i, r in enumerate(scene.robots))
        scene = replace(scene, robots=robots)
        runs = predict.simulate_scene(scene, calibration, model)
        paths = [np.asarray(r["path_m"]) for r in runs]
        labels = [
            f"robot {i}{' (designed)' if i == goal.robot else ''}: "
            f"{'reached' if r['reached'] else r['stop_reason'].replace('_', ' ')}"
            for i, r in enumerate(runs)
        ]
        base = result.get("_base")
        if base is not None and base != design:  # the base design in the same place, for comparison
            alone = replace(scene, robots=(replace(scene.robots[goal.robot], design=base),))
            b = predict.simulate_scene(alone, calibration, model)[0]
            paths.append(np.asarray(b["path_m"]))
            labels.append(f"base design ({base.name}): {'reached' if b['reached'] else 'missed'}")
            runs = [*runs, b]
        plots.save(
            plots.scene_figure(
                lamps=scene.lamps,
                target=scene.target,
                obstacles=scene.obstacles,
                paths=paths,
                labels=labels,
                stars=np.array([r["end_of_actuated_m"] for r in runs]),
            ),
            folder / "trajectory.png",
        )
    else:
        lamp_scale = result["target"].get("lamp_scale", 1.0)
        plots.save(
            plots.trajectory_figure(
                design, calibration=calibration, lamp_scale=lamp_scale, model=model, radius_m=radius
            ),
            folder / "trajectory.png",
        )
    pose = predict.preview_pose(design, calibration, offset_m=0.9 * radius, model=model)
    perf = dict(result["verified"])
    perf.update(
        {
            "ambient_c": design.ambient_temperature_k - ZERO_CELSIUS,
            "lamp_scale": result["target"].get("lamp_scale", 1.0) or 1.0,
            "quality_check_distance_m": predict.quality_check_distance(design, calibration, model),
        }
    )
    files = write_fabrication(design, folder, pose=pose, performance=perf, progress=stages.part(0.5, 0.99), **fab_opts)
    stages("manifest.json", 0.99)
    (folder / "manifest.json").write_text(dumps(manifest(folder)), encoding="utf-8")
    stages(f"{len(files) + 4} files written", 1.0)
    return sorted(["design.json", "verification.json", "trajectory.png", "manifest.json", *files])


def run_design(
    target: Target,
    config: SolverConfig,
    calibration: Calibration,
    model: str,
    *,
    growth_speed: float | None,
    confidence: float | None,
    out: Path | None,
    force: bool,
    fab_opts: dict[str, Any],
    tolerance_samples: int | None = None,
    inputs: tuple[object, ...] = (),
    progress: ProgressHook | None = None,
) -> dict[str, Any]:
    """The ``design`` command's chain: design and verify, refuse (InfeasibleError, exit 3) with the
    true limit, optionally the tolerance Monte Carlo, then the build folder (written whole or not at all).

    ``progress``: a hook (io/progress.py) ``hook(stage, fraction)`` told at every stage (optimiser
    starts and iterations, the Monte Carlos, each file of the build folder); the fractions rise to
    1.0 once the folder is in place. It never changes a result; if it raises, the exception
    propagates and no folder is left (the folder is staged, io/outdir.py)."""
    from ppsa_designer.io.outdir import OutputFolder

    # the output folder is checked before the (long) search; a default name is claimed at the end
    staged = OutputFolder(out, force=force, default=f"design-{design_name(target)}", inputs=inputs)
    # each part's share of the progress in proportion to its expected time (PROGRESS_DESIGN_S ...)
    mc_s = 0.0 if tolerance_samples is None else PROGRESS_MC_S_PER_SAMPLE * tolerance_samples
    total = PROGRESS_DESIGN_S + mc_s + PROGRESS_FOLDER_S
    at_mc, at_folder = PROGRESS_DESIGN_S / total, (PROGRESS_DESIGN_S + mc_s) / total
    stages = Stages.of(progress)
    result = design_and_verify(
        target, config, calibration, model, growth_speed, confidence, progress=stages.part(0.0, at_mc)
    )
    if not result["feasible"]:
        raise InfeasibleError(
            result["message"],
            constraint=result.get("binding"),
            nearest=result.get("nearest", result.get("limit")),
            limit=result.get("limit"),
        )
    if tolerance_samples is not None:
        from ppsa_designer.solver.robustness import robustness

        offset = target.value if target.kind == "success_radius" else None
        result["robustness"] = robustness(
            result["_design"],
            target if target.kind == "success_radius" else None,
            calibration,
            model,
            samples=tolerance_samples,
            offset_m=offset,
            progress=stages.part(at_mc, at_folder),
        )
    with staged as tmp:
        # (up to 0.999: 1.0 is for the folder in place, after the rename)
        files = build_design_folder(tmp, result, calibration, model, fab_opts, progress=stages.part(at_folder, 0.999))
    result["outputs"] = {"folder": str(staged.path), "files": files}
    stages(f"done: {len(files)} files in {staged.path.name if staged.path else 'the build folder'}", 1.0)
    return result


__all__ = [
    "PROGRESS_DESIGN_S",
    "PROGRESS_FOLDER_S",
    "PROGRESS_MC_S_PER_SAMPLE",
    "PROGRESS_SEARCH",
    "build_design_folder",
    "check_design",
    "design_and_verify",
    "design_name",
    "run_design",
    "verified_performance",
]
