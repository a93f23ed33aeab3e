"""Commands: design (optimise, verify, write the build folder), check (feasibility), robustness, explore."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import typer

from ppsa_designer.cli import app
from ppsa_designer.cli._common import (
    AmbientOpt,
    CalibrationOpt,
    CurvatureOpt,
    DesignArg,
    ForceOpt,
    GrowthCheckOpt,
    JsonOpt,
    LampScaleOpt,
    ModelOpt,
    SamplesOpt,
    SuccessRadiusOpt,
    ambient_kelvin,
    dumps,
    emit,
    positive,
    target_from_options,
    terminal_progress,
)


@app.command()
def design(
    success_radius: SuccessRadiusOpt = None,
    curvature: CurvatureOpt = None,
    scene: Path | None = typer.Option(
        None, "--scene", help="Scene TOML: design the robot that reaches its target from its base pose (README)."
    ),
    robot: int | None = typer.Option(None, "--robot", help="Which robot of the scene to design [default 0]."),
    confidence: float = typer.Option(
        0.9,
        "--confidence",
        help="Reach probability the design must have under the tolerance model, in (0, 1) (README).",
    ),
    nominal: bool = typer.Option(
        False,
        "--nominal",
        help="Design for the nominal target only (no reach probability requirement; it is still reported).",
    ),
    objective: str | None = typer.Option(
        None, "--objective", help="least_change (default), least_novec, least_film, fastest_response or most_robust."
    ),
    lamp_scale: LampScaleOpt = 1.0,
    ambient_c: AmbientOpt = None,
    config: Path | None = typer.Option(
        None, "--config", help="Solver config TOML: base design, [bounds], [fixed], objective, starts (README)."
    ),
    out: Path | None = typer.Option(None, "--out", help="Output folder [default: a new folder under outputs/]."),
    sheet: str = typer.Option("600x400", "--sheet", help="Stock sheet for nesting, WIDTHxHEIGHT in mm."),
    kerf: float = typer.Option(0.0, "--kerf", help="Laser kerf to compensate [mm]."),
    page: str = typer.Option("a4", "--page", help="Page size of the tiled 1:1 PDF: a4 or letter."),
    bed: str = typer.Option("250x220", "--bed", help="Sealing printer's bed WIDTHxDEPTH in mm for weld.gcode."),
    growth_speed: GrowthCheckOpt = None,
    tolerance: bool = typer.Option(
        False, "--tolerance", help="Also run the Monte Carlo over fabrication and set-up tolerances at several offsets."
    ),
    samples: SamplesOpt = 2000,
    calibration: CalibrationOpt = None,
    model: ModelOpt = "physics",
    force: ForceOpt = False,
    as_json: JsonOpt = False,
) -> None:
    """Design the best buildable robot for a target at a reach probability, verify it, write the build folder.

    With no target: the largest offset the paper's robot reached from (0.59 m) under the paper's lamp,
    by 9 robots in 10.
    """
    from ppsa_designer.cli.fab_cmds import parse_sheet
    from ppsa_designer.errors import InputError
    from ppsa_designer.fab.writer import check_options
    from ppsa_designer.model.calibration import load_calibration
    from ppsa_designer.solver.designer import check_confidence, scene_goal
    from ppsa_designer.solver.pipeline import run_design
    from ppsa_designer.solver.solve import load_config

    if scene is not None and (success_radius is not None or curvature is not None):
        raise InputError("scene", str(scene), "give a scene or a --success-radius / --curvature target, not both")
    if robot is not None and scene is None:
        raise InputError("robot", robot, "only applies with --scene")
    conf = None if nominal else check_confidence(confidence)
    positive("--growth-speed", growth_speed)
    cfg = load_config(config, objective)
    if scene is not None:
        tgt = scene_goal(scene, robot, ambient_kelvin(ambient_c), cfg.base)
    else:
        paper_or_given = target_from_options(success_radius, curvature, lamp_scale, ambient_c, default_paper=True)
        assert paper_or_given is not None  # default_paper: the paper's success radius when no target is given
        tgt = paper_or_given
    cal = load_calibration(calibration)
    from ppsa_designer.cli.fab_cmds import parse_bed
    from ppsa_designer.fab.weld import check_bed

    sheet_mm, page_name, bed_mm = parse_sheet(sheet), page.lower(), parse_bed(bed)
    fab_opts = {"sheet_mm": sheet_mm, "kerf_mm": kerf, "page": page_name, "bed_mm": bed_mm}
    check_options(sheet_mm, kerf, page_name)
    check_bed(bed_mm)
    with terminal_progress("designing") as progress:
        result = run_design(
            tgt,
            cfg,
            cal,
            model,
            growth_speed=growth_speed,
            confidence=conf,
            out=out,
            force=force,
            fab_opts=fab_opts,
            tolerance_samples=samples if tolerance else None,
            inputs=(config, calibration, scene),
            progress=progress,
        )
    public = {k: v for k, v in result.items() if not k.startswith("_")}
    emit(public, as_json, _design_text(public, tgt, scene, samples))


def _design_text(public: dict[str, Any], tgt: Any, scene: Path | None, samples: int) -> str:
    """The text ``design`` prints (without --json): the design, its verification and the solver's evidence."""
    d = public["design"]
    v = public["verified"]
    p = public["reach_probability"]
    sol = public["solver"]
    what = f"scene {scene} robot {tgt.robot}" if tgt.kind == "scene" else f"{tgt.kind.replace('_', ' ')} {tgt.value:g}"
    text = (
        f"design for {what} ({sol['objective']}: {sol['objective_value']:.4g}): pouch "
        f"{d['pouch_length_m'] * 1e3:.1f} x {d['pouch_width_m'] * 1e3:.1f} mm, {d['pouches_per_ppsa']} per strip, "
        f"{d['ppsas_per_side']} strips per side, {d['novec_volume_per_pouch_m3'] * 1e6:.2f} mL Novec 7000 per "
        f"pouch, film {d['film_thickness_m'] * 1e6:.1f} um, spine {d['spine_diameter_m'] * 1e3:.1f} mm at "
        f"{d['backbone_pressure_pa'] / 1e3:.2f} kPa\n"
        f"verified: success radius {v['success_radius_m']:.3f} m, saturation curvature "
        f"{v['curvature_saturation_per_m']:.2f} 1/m (centreline; "
        f"{v['curvature_saturation_paper_circle_per_m']:.2f} 1/m by the paper's circle through the lit-side "
        f"PPSA centres), response time {v['response_time_s']:.0f} s; disc absorptance "
        f"{v['absorber_absorptance']:.3f} (calibrated, at most 1)\n"
        f"reach probability {p['estimate']:.3f} (95 % interval {p['ci_low']:.3f}-{p['ci_high']:.3f}, "
        f"{p['samples']} fresh samples)\n"
        f"{sol['starts_feasible']} of {len(sol['starts'])} starts feasible, objective spread "
        f"{sol['starts_objective_spread'] or 0:.3g}; binding: {', '.join(sol['binding']) or 'none'}\n"
        f"all {len(public['constraints'])} constraints met; files in {public['outputs']['folder']}"
    )
    if "robustness" in public:
        text += "\n" + "\n".join(_robustness_lines(public["robustness"], samples))
    return text


@app.command()
def check(
    design: DesignArg = "paper",
    success_radius: SuccessRadiusOpt = None,
    curvature: CurvatureOpt = None,
    lamp_scale: LampScaleOpt = 1.0,
    ambient_c: AmbientOpt = None,
    growth_speed: GrowthCheckOpt = None,
    scene: Path | None = typer.Option(
        None,
        "--scene",
        help="Scene TOML file: check the pouch film, pressure "
        "and seals at the most flux its robots meet (default: the paper's hit test).",
    ),
    calibration: CalibrationOpt = None,
    model: ModelOpt = "physics",
    as_json: JsonOpt = False,
) -> None:
    """Check a design (and optionally a target) against every feasibility constraint; exit 3 if one fails."""
    from ppsa_designer.errors import InfeasibleError
    from ppsa_designer.model.calibration import load_calibration
    from ppsa_designer.model.design import load_design
    from ppsa_designer.solver.pipeline import check_design

    positive("--growth-speed", growth_speed)
    d = load_design(design)
    tgt = target_from_options(success_radius, curvature, lamp_scale, ambient_c, default_paper=False)
    cal = load_calibration(calibration)
    sc = None
    if scene is not None:
        from ppsa_designer.model.scene import load_scene

        sc = load_scene(scene, default_design=d)
    report = check_design(
        d,
        tgt,
        cal,
        model,
        lamp_scale=lamp_scale,
        ambient_temperature=ambient_kelvin(ambient_c),
        growth_speed=growth_speed,
        scene=sc,
    )
    lines = []
    for c in report["constraints"]:
        lines.append(
            f"{'ok  ' if c['ok'] else 'FAIL'} {c['name']:<26} {c['value']:10.4g} {c['unit']:<4} "
            f"({'max' if c['bound'] == 'upper' else 'min'} {c['limit']:.4g}, margin {100 * c['margin']:+.0f} %)"
        )
    public = {"feasible": report["feasible"], "constraints": report["constraints"]}
    if report["feasible"]:
        emit(public, as_json, "\n".join(lines + ["feasible"]))
        return
    if as_json:
        typer.echo(dumps(public), nl=False)
    else:
        typer.echo("\n".join(lines))
    raise InfeasibleError(report["message"], constraint=report.get("binding"))


@app.command()
def robustness(
    design: DesignArg = "paper",
    offset: float | None = typer.Option(
        None, "--offset", help="Start offset to test [m]; default the design's success radius."
    ),
    samples: SamplesOpt = 2000,
    lamp_scale: LampScaleOpt = 1.0,
    calibration: CalibrationOpt = None,
    model: ModelOpt = "physics",
    as_json: JsonOpt = False,
) -> None:
    """Probability that a built robot reaches the lamp, over fabrication and set-up tolerances (Monte Carlo)."""
    from ppsa_designer.model.calibration import load_calibration
    from ppsa_designer.model.design import load_design
    from ppsa_designer.solver.robustness import robustness as run
    from ppsa_designer.solver.solve import Target

    positive("--offset", offset, limit="MAX_SCENE_EXTENT_M")
    positive("--lamp-scale", lamp_scale, limit="MAX_LAMP_SCALE")
    d = load_design(design)
    cal = load_calibration(calibration)
    tgt = Target("success_radius", offset, lamp_scale) if offset is not None else None
    if tgt is None and lamp_scale != 1.0:
        from ppsa_designer.sim import predict

        tgt = Target("success_radius", predict.success_radius(d, cal, lamp_scale, model), lamp_scale)
    with terminal_progress("Monte Carlo") as progress:
        r = run(d, tgt, cal, model, samples=samples, progress=progress)
    emit(r, as_json, "\n".join(_robustness_lines(r, samples)))


def _robustness_lines(r: dict[str, Any], samples: int) -> list[str]:
    """The Monte Carlo's key figures as text (robustness, design --tolerance)."""
    lines = [
        f"probability of reaching the target from {r['design_offset_m']:.3f} m: "
        f"{100 * r['probability_at_design_offset']:.1f} % ({samples} samples)"
    ]
    lines += [f"  from {c['offset_m']:.3f} m: {100 * c['probability']:.1f} %" for c in r["probability_vs_offset"]]
    lines.append(f"reached with 90 % probability from up to {r['offset_90_percent_m']:.3f} m")
    return lines


@app.command()
def explore(
    samples: int = typer.Option(1024, "--samples", help="Designs to sample (scrambled Sobol)."),
    seed: int = typer.Option(0, "--seed", help="Seed of the samples and their Monte Carlo (same seed, same table)."),
    out: Path | None = typer.Option(None, "--out", help="Output folder [default: a new folder under outputs/]."),
    config: Path | None = typer.Option(None, "--config", help="Solver config TOML: base design, [bounds], [fixed]."),
    offset: float | None = typer.Option(
        None, "--offset", help="Hit-test offset for the reach probability [m]; default the paper's success radius."
    ),
    lamp_scale: LampScaleOpt = 1.0,
    workers: int | None = typer.Option(None, "--workers", help="Local processes [default: every core]."),
    scheduler: str | None = typer.Option(
        None, "--scheduler", help="Dask scheduler tcp://HOST:PORT (needs the 'dask' extra)."
    ),
    calibration: CalibrationOpt = None,
    model: ModelOpt = "physics",
    force: ForceOpt = False,
    as_json: JsonOpt = False,
) -> None:
    """Map the design space: sample designs, evaluate each, write designs.csv, Pareto plots and summary.html."""
    from ppsa_designer.errors import InputError
    from ppsa_designer.io.outdir import check_writable, new_default_folder
    from ppsa_designer.model.calibration import load_calibration
    from ppsa_designer.solver.explore import explore as run
    from ppsa_designer.solver.solve import load_config

    positive("--offset", offset)
    positive("--lamp-scale", lamp_scale)
    if workers is not None and not 1 <= workers <= 256:
        raise InputError("--workers", workers, "must be a whole number from 1 to 256")
    cfg = load_config(config)
    cal = load_calibration(calibration)
    if out is not None:
        check_writable(out, force)
    folder = out if out is not None else new_default_folder(f"explore-{samples}-s{seed}")
    r = run(
        cfg,
        samples=samples,
        seed=seed,
        offset=offset,
        lamp_scale=lamp_scale,
        calibration=cal,
        model=model,
        workers=workers,
        scheduler=scheduler,
        out=folder,
        force=force,
    )
    text = (
        f"{r['samples']} designs sampled, {r['feasible']} feasible; Pareto fronts: "
        + ", ".join(f"{k} ({v})" for k, v in r["fronts"].items())
        + f"\nfiles in {r['folder']}"
    )
    emit(r, as_json, text)


__all__ = ["check", "design", "explore", "robustness"]
