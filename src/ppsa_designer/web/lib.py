"""The one place where the web app meets the library: every import of ppsa_designer the app uses.

The app (app.py, jobs.py, worker.py) parses requests, calls one of the names below and presents the
result; it holds no physics and no formula. When the package layout moves, only the import lines in
this module change.

Four helpers live in the command line's public modules and are used from there rather than copied:
the target check (``cli._common.target_from_options``: either a success radius or a curvature,
their ranges), the positive-number and room-temperature checks (``cli._common.positive``,
``ambient_kelvin``) and the sheet and bed parsers (``fab_cmds.parse_sheet``, ``parse_bed``). They
raise errors named after CLI options (``--lamp-scale``); :data:`OPTION_KEYS` maps those names to the
API's JSON keys.
"""

from __future__ import annotations

from ppsa_designer.cli._common import ambient_kelvin  # CLI-held checks (docstring)
from ppsa_designer.cli._common import positive as check_positive
from ppsa_designer.cli._common import target_from_options as make_target
from ppsa_designer.cli.fab_cmds import parse_bed, parse_sheet
from ppsa_designer.constants import ZERO_CELSIUS
from ppsa_designer.errors import InfeasibleError, InputError, PPSAError
from ppsa_designer.fab.weld import check_bed
from ppsa_designer.fab.writer import check_options as check_fab_options
from ppsa_designer.io.jsonfmt import dumps
from ppsa_designer.io.outdir import manifest
from ppsa_designer.model.calibration import IDENTITY, Calibration, calibration_from_dict, load_calibration
from ppsa_designer.model.design import FIELDS, SCHEMA, Design, design_from_dict, load_design, paper_design
from ppsa_designer.model.scene import CircleObstacle, load_scene
from ppsa_designer.model.section import MODELS
from ppsa_designer.sim.hittest import paper_lamp, paper_target
from ppsa_designer.sim.predict import (
    curvature_report,
    hit_test,
    pouch_report,
    simulate_scene,
    success_radius,
)
from ppsa_designer.solver.designer import DEFAULT_CONFIDENCE, check_confidence, scene_goal
from ppsa_designer.solver.optimise import DEFAULT_OBJECTIVE, OBJECTIVE_HELP, OBJECTIVES, VARIABLES
from ppsa_designer.solver.pipeline import check_design, run_design
from ppsa_designer.solver.robustness import DEFAULT_SAMPLES, robustness
from ppsa_designer.solver.solve import DEFAULT_DESIGN_RADIUS, PAPER_SUCCESS_RADIUS, SolverConfig, Target, load_config
from ppsa_designer.verify.csvdata import VERIFY_KINDS, read_csv
from ppsa_designer.verify.report import render_html, write_report
from ppsa_designer.verify.verification import verify

#: CLI option and argument names (and library field names) errors carry -> the API's JSON keys.
OPTION_KEYS = {
    "--success-radius": "success_radius_m",
    "--curvature": "curvature_saturation_per_m",
    "--lamp-scale": "lamp_scale",
    "--ambient-c": "ambient_c",
    "--growth-speed": "growth_speed",
    "--samples": "samples",
    "--offset": "offset_m",
    "--sheet": "sheet",
    "--kerf": "kerf",
    "--page": "page",
    "--model": "model",
    "--config": "config",
    "--confidence": "confidence",
    "--objective": "objective",
    "--bed": "bed",
    "--distance": "distance_m",
    "--load": "load_n",
    "--backing": "backing",
    "--calibration": "calibration",
    "--scene": "scene",
    "--tolerance": "tolerance",
    "--min-agreement": "min_agreement",
    "DESIGN": "design",
    # library field names where the API's key differs (the design request's keys are the CLI options')
    "kerf_mm": "kerf",
    "sheet_mm": "sheet",
    "DATA": "data",
    "bed_mm": "bed",
}

#: The solver's variables (name -> (low, high) buildable bounds, SI) and their names in order.
DEFAULT_BOUNDS = {v.name: (v.low, v.high) for v in VARIABLES}
DEFAULT_FREE = tuple(DEFAULT_BOUNDS)

__all__ = [
    "DEFAULT_BOUNDS",
    "DEFAULT_CONFIDENCE",
    "DEFAULT_DESIGN_RADIUS",
    "DEFAULT_FREE",
    "DEFAULT_OBJECTIVE",
    "DEFAULT_SAMPLES",
    "FIELDS",
    "IDENTITY",
    "MODELS",
    "OBJECTIVES",
    "OBJECTIVE_HELP",
    "OPTION_KEYS",
    "PAPER_SUCCESS_RADIUS",
    "SCHEMA",
    "VARIABLES",
    "VERIFY_KINDS",
    "ZERO_CELSIUS",
    "Calibration",
    "CircleObstacle",
    "Design",
    "InfeasibleError",
    "InputError",
    "PPSAError",
    "SolverConfig",
    "Target",
    "ambient_kelvin",
    "calibration_from_dict",
    "check_bed",
    "check_confidence",
    "check_design",
    "check_fab_options",
    "check_positive",
    "curvature_report",
    "design_from_dict",
    "dumps",
    "hit_test",
    "load_calibration",
    "load_config",
    "load_design",
    "load_scene",
    "make_target",
    "manifest",
    "paper_design",
    "paper_lamp",
    "paper_target",
    "parse_bed",
    "parse_sheet",
    "pouch_report",
    "read_csv",
    "render_html",
    "robustness",
    "run_design",
    "scene_goal",
    "simulate_scene",
    "success_radius",
    "verify",
    "write_report",
]
