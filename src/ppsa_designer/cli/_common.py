"""Helpers shared by the command modules: output, JSON, loading inputs. No physics here."""

from __future__ import annotations

import contextlib
import math
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from ppsa_designer.constants import ZERO_CELSIUS
from ppsa_designer.errors import InputError
from ppsa_designer.io.jsonfmt import dumps

if TYPE_CHECKING:
    from ppsa_designer.io.progress import ProgressHook
    from ppsa_designer.solver.solve import Target

DESIGN_HELP = "Design: the word 'paper' (the paper's robot, default) or a path to a design JSON file."
CALIBRATION_HELP = "Calibration JSON file (from 'ppsa-design verify' or 'calibrate') applied to every prediction."
MODEL_HELP = (
    "Contraction model: 'physics' (heat, Novec and pouch chain, scales with the design; default) or "
    "'paper' (the paper's fitted sigmoid, exact for the paper's robot only)."
)

# Options shared by several commands, declared once (name, unit and help together).
DesignArg = Annotated[str, typer.Argument(help=DESIGN_HELP)]
CalibrationOpt = Annotated[Path | None, typer.Option("--calibration", help=CALIBRATION_HELP)]
ModelOpt = Annotated[str, typer.Option("--model", help=MODEL_HELP)]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print JSON on stdout.")]
ForceOpt = Annotated[bool, typer.Option("--force", help="Replace an existing output.")]
LampScaleOpt = Annotated[
    float, typer.Option("--lamp-scale", help="Flux multiplier for a lamp stronger or weaker than the paper's [-].")
]
AmbientOpt = Annotated[
    float | None,
    typer.Option("--ambient-c", help="Room temperature [C]; default the design's (22 C for the paper's)."),
]
SuccessRadiusOpt = Annotated[
    float | None, typer.Option("--success-radius", help="Target success radius [m] (the paper's hit test).")
]
CurvatureOpt = Annotated[float | None, typer.Option("--curvature", help="Target saturation curvature [1/m].")]
GrowthCheckOpt = Annotated[
    float | None,
    typer.Option("--growth-speed", help="Tip growth speed [m/s] for the response check [default 0.001]."),
]
SamplesOpt = Annotated[int, typer.Option("--samples", help="Monte Carlo samples (fixed seed).")]


def emit(obj: Any, as_json: bool, text: str) -> None:
    """Print the JSON form with --json, else the readable text."""
    if as_json:
        typer.echo(dumps(obj), nl=False)
    else:
        typer.echo(text)


@contextlib.contextmanager
def terminal_progress(label: str) -> Iterator[ProgressHook | None]:
    """A progress bar on stderr while the block runs, when stderr is a terminal; yields the hook to
    pass as the library's ``progress=`` (None otherwise: pipes, files and tests see nothing). The bar
    is removed when the block ends, so what the command prints afterwards stands alone."""
    import sys

    if not sys.stderr.isatty():
        yield None
        return
    from rich.console import Console
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    bar = Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        TextColumn("{task.percentage:>3.0f} %"),
        TimeElapsedColumn(),
        console=Console(stderr=True),
        transient=True,
    )
    with bar:
        task = bar.add_task(label, total=1.0)

        def hook(stage: str, fraction: float) -> None:
            # 70 characters: the stage, the bar, the percentage and the time fit one 120-column line
            bar.update(task, completed=fraction, description=stage if len(stage) <= 70 else stage[:69] + "...")

        yield hook


def positive(name: str, value: float | None, *, allow_zero: bool = False, limit: str | None = None) -> None:
    """Refuse a given option value unless finite and > 0 (>= 0 with ``allow_zero``), and at most the
    maximum ``limit`` names in io/limits.py."""
    if value is None:
        return
    if not math.isfinite(value) or value < 0 or (value == 0 and not allow_zero):
        raise InputError(name, value, "must be a positive finite number" + (" or zero" if allow_zero else ""))
    if limit is not None:
        from ppsa_designer.io import limits

        top = getattr(limits, limit)
        if value > top:
            raise InputError(name, value, f"must be at most {top:g} ({limits.cite(limit)})")


def ambient_kelvin(ambient_c: float | None) -> float | None:
    """--ambient-c [C] as kelvin (None stays None); refused outside -40 to 100 C."""
    if ambient_c is None:
        return None
    if not math.isfinite(ambient_c) or not (-40.0 <= ambient_c <= 100.0):
        raise InputError("--ambient-c", ambient_c, "must be a room temperature between -40 and 100 C")
    return ambient_c + ZERO_CELSIUS


#: Library field names and the command-line option (or argument) that sets them. The library's
#: errors name fields; :func:`option_message` shows the option a user typed instead.
FIELD_OPTIONS = {
    "growth_speed": "--growth-speed",
    "model": "--model",
    "plot": "--plot",
    "sheet_mm": "--sheet",
    "kerf_mm": "--kerf",
    "page": "--page",
    "samples": "--samples",
    "tolerance": "--tolerance",
    "min_agreement": "--min-agreement",
    "calibration": "--calibration",
    "scene": "--scene",
    "config": "--config",
    "out": "--out",
    "calibration_out": "--calibration-out",
    "form": "--form",
    "emissivity": "--emissivity",
    "h": "--h",
    "fit": "--fit",
    "data": "DATA",
    "design": "DESIGN",
    "bed_mm": "--bed",
    "confidence": "--confidence",
    "objective": "--objective",
    "robot": "--robot",
    "scheduler": "--scheduler",
    "seed": "--seed",
}


def target_from_options(
    success_radius: float | None,
    curvature: float | None,
    lamp_scale: float,
    ambient_c: float | None,
    *,
    default_paper: bool,
) -> Target | None:
    """The design and check commands' target (the web app's too): a success radius or a saturation
    curvature, not both, within their ranges; with neither, the paper's success radius when
    ``default_paper`` and None otherwise. InputError naming the option."""
    from ppsa_designer.solver.solve import DEFAULT_DESIGN_RADIUS, Target

    if success_radius is not None and curvature is not None:
        raise InputError("--curvature", curvature, "give either --success-radius or --curvature, not both")
    positive("--success-radius", success_radius)
    positive("--curvature", curvature)
    positive("--lamp-scale", lamp_scale, limit="MAX_LAMP_SCALE")
    amb = ambient_kelvin(ambient_c)
    if success_radius is not None:
        if success_radius > 20:
            raise InputError("--success-radius", success_radius, "must be at most 20 m")
        return Target("success_radius", success_radius, lamp_scale, amb)
    if curvature is not None:
        if curvature > 200:
            raise InputError("--curvature", curvature, "must be at most 200 1/m (a 5 mm bend radius)")
        return Target("curvature", curvature, lamp_scale, amb)
    if default_paper:
        return Target("success_radius", DEFAULT_DESIGN_RADIUS, lamp_scale, amb)
    return None


def option_message(exc: InputError) -> str:
    """The error's message with its field shown as the command-line option that sets it."""
    option = FIELD_OPTIONS.get(exc.field) if exc.where is None else None
    if option is None:
        return str(exc)
    from ppsa_designer.errors import compact, printable

    return f"{option} = {compact(exc.value)}: {printable(exc.allowed)}"


__all__ = [
    "AmbientOpt",
    "CALIBRATION_HELP",
    "CalibrationOpt",
    "CurvatureOpt",
    "DESIGN_HELP",
    "DesignArg",
    "FIELD_OPTIONS",
    "ForceOpt",
    "GrowthCheckOpt",
    "JsonOpt",
    "LampScaleOpt",
    "MODEL_HELP",
    "ModelOpt",
    "SamplesOpt",
    "SuccessRadiusOpt",
    "ambient_kelvin",
    "dumps",
    "emit",
    "option_message",
    "positive",
    "target_from_options",
    "terminal_progress",
]
