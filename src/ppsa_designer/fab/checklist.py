"""checklist.md and checklist.html: bill of materials, build steps, quality checks, safety, performance.

The numbers come from the design and the nested layout (one geometry model); the words are in
``templates/checklist.md.j2`` and ``templates/checklist.html.j2`` (Jinja2). No dates: identical
input, identical text. Allowances below are CHOICEs, each with its reason; paper figures cite
the paper (Deglurkar et al., arXiv 2301.07362, Sec. Fabrication and Fig. 2).
"""

from __future__ import annotations

import math
from importlib import resources
from pathlib import Path
from typing import Any, cast

from ppsa_designer.constants import NOVEC7000_LIQUID_DENSITY, PAPER_SINGLE_POUCH_RESPONSE, ZERO_CELSIUS
from ppsa_designer.fab.geometry import SIDES
from ppsa_designer.fab.nesting import MATERIAL_NAMES, Layout
from ppsa_designer.fab.units import MM_PER_M, ml
from ppsa_designer.fab.weld import MICROWELDR_BED_M, WeldPlan, fits_bed
from ppsa_designer.model.design import Design
from ppsa_designer.sim.hittest import ROBOT_LENGTH

SCRAP_ALLOWANCE = 0.25  # [-] CHOICE: 25 % extra Mylar for hand cutting, a practice strip and a failed seal
NOVEC_SPARE_FRACTION = 0.25  # [-] CHOICE: 25 % spare; Novec 7000 boils at 34 C and evaporates from the syringe
TIE_LENGTH_M = 0.15  # [m] CHOICE: per tie, three wraps round a gathered seal plus a knot and tails to hold
TAPE_LINES_PER_STRIP = 1  # CHOICE: one line of double-sided tape along the full length of each strip
TUBE_ALLOWANCE_M = 0.30  # [m] CHOICE: extra LDPE tube for clamping at the base and tying off the tip
SEALER = "Uline impulse heat sealer, 450 W"  # paper, Sec. Fabrication
SEAL_TIME_S = 2.0  # [s] paper, Sec. Fabrication: "an impulse heat sealer for 2 seconds (Uline, 450W)"
SPECTRA = "Spectra fibre (Power Pro, 80 lb test)"  # paper, Sec. Fabrication
ABSORBER = "black microfibre sheet (EonTex NW170-PI-20)"  # paper, absorber configuration A
#: The paper's single-pouch test: configuration A inflated fully in 95 s at 0.76 m from the lamp
#: (paper, Sec. "PPSA" absorber comparison); the quality check when no prediction is given.
PAPER_QC_DISTANCE_M = 0.76
#: The paper's measured response times, printed beside every quality-check threshold.
PAPER_TIMES = (
    "single pouch, absorber A, 95 s at 0.76 m from the lamp (paper, Sec. PPSA)",
    "whole robot turning fully toward the lamp in about 90 s at about 0.35 m (paper, Sec. Speed of Response)",
)
#: Relative uncertainty of a predicted response time [-]: the tolerance the project verifies response
#: times against (30 %, the paper reports single times with no repeatability; docs/model.md, verify).
RESPONSE_TIME_UNCERTAINTY = 0.30
LAMP = "Infratech W-7512 SS infrared heater"  # paper, Sec. Empirical Component
NOVEC_MASS_TOLERANCE = 0.10  # [-] CHOICE: +-10 %, what a 3 mL syringe read to 0.1 mL gives at 1.5 mL (7 %) plus spill
LEAK_LOSS_G = 0.05  # [g] CHOICE: per pouch in 24 h; a sound seal loses nothing a 0.01 g scale shows
PRESSURE_GAUGE_RESOLUTION_KPA = 0.5  # CHOICE: a low-pressure gauge reading to 0.5 kPa resolves 5 % of 12 kPa

PERFORMANCE_LABELS: tuple[tuple[str, str, str, float], ...] = (
    # key, label, unit, scale from SI
    ("success_radius_m", "Success radius (start offset from the lamp that still reaches the target)", "m", 1.0),
    ("curvature_saturation_per_m", "Saturation curvature of the actuated body", "1/m", 1.0),
    ("response_time_s", "Pouch response time (full inflation under the lamp)", "s", 1.0),
    ("quality_check_distance_m", "Quality-check distance from the lamp", "m", 1.0),
    ("ambient_c", "Ambient temperature assumed", "C", 1.0),
    ("lamp_scale", "Lamp strength relative to the paper's Infratech W-7512 SS", "x", 1.0),
)


def n(x: float, digits: int = 1) -> str:
    """A number for the reader: rounded to ``digits`` decimals, trailing zeros dropped."""
    s = f"{x:.{digits}f}"
    if "." in s:
        s = s.rstrip("0").rstrip(".")
    return "0" if s == "-0" else s


def context(
    design: Design,
    layout: Layout,
    performance: dict[str, Any] | None = None,
    files: list[str] | None = None,
    *,
    plan: WeldPlan | None = None,
    bed_m: tuple[float, float] = MICROWELDR_BED_M,
    bed_problem: str | None = None,
    pose: Any = None,
) -> dict[str, Any]:
    """Everything the checklist templates print (numbers already formatted, mm and mL): the strip
    geometry, the bill of materials, the spine and its tube, the quality checks, the weld plan."""
    perf = dict(performance or {})
    weld_ctx = weld_context(design, plan, bed_m, bed_problem, files or [])
    ambient_c = perf.get("ambient_c", design.ambient_temperature_k - ZERO_CELSIUS)
    return {
        "name": design.name,
        **_geometry_context(design, layout),
        **_materials_context(design, layout),
        **_spine_context(design, pose),
        **_quality_context(design, perf),
        "sealer": SEALER,
        "seal_time": n(SEAL_TIME_S),
        "lamp": LAMP,
        "weld": weld_ctx,
        "file_rows": file_rows(files or [], weld_ctx),
        "performance": [
            {"label": label, "value": n(float(perf[key]) * scale, 2), "unit": unit}
            for key, label, unit, scale in PERFORMANCE_LABELS
            if key in perf
        ],
        "ambient_c": n(float(ambient_c), 1),
        "lamp_scale": n(float(perf["lamp_scale"]), 2) if "lamp_scale" in perf else None,
        "files": list(files or []),
    }


def _geometry_context(design: Design, layout: Layout) -> dict[str, Any]:
    """The strips, pouches and seals [mm], and each strip's place on the spine."""
    to_mm = MM_PER_M
    strips = []
    for p in layout.model.strips:
        info = p.info_dict()
        strips.append(
            {
                "id": p.part_id,
                "side": "left" if info["side"] == "L" else "right",
                "start": n(float(cast(float, info["spine_start_m"])) * to_mm),
                "end": n(float(cast(float, info["spine_end_m"])) * to_mm),
            }
        )
    return {
        "strip_length": n(design.strip_length_m * to_mm),
        "strip_width": n(design.strip_width_m * to_mm),
        "folded_width": n(design.strip_width_m / 2 * to_mm),
        "pouch_width": n(design.pouch_width_m * to_mm),
        "chamber_across": n((design.strip_width_m / 2 - design.seal_width_m) * to_mm),
        "pitch": n(design.pouch_length_m * to_mm),
        "seal_width": n(design.seal_width_m * to_mm),
        "end_margin": n(design.end_margin_m * to_mm),
        "tail_margin": n(design.tail_margin_m * to_mm),
        "disc_diameter": n(design.absorber_diameter_m * to_mm),
        "ml_per_pouch": n(ml(design.novec_volume_per_pouch_m3), 2),
        "pouches_per_ppsa": design.pouches_per_ppsa,
        "ppsas_per_side": design.ppsas_per_side,
        "n_strips": 2 * design.ppsas_per_side,
        "pouch_count": design.pouch_count,
        "inner_seals": design.pouches_per_ppsa - 1,
        "ties_per_strip": design.pouches_per_ppsa + 1,
        "strips": strips,
        "pouches": [
            {"id": f"{side}{k + 1}-{j + 1}", "strip": f"PPSA-{side}{k + 1}", "number": j + 1}
            for side in SIDES
            for k in range(design.ppsas_per_side)
            for j in range(design.pouches_per_ppsa)
        ],
    }


def _materials_context(design: Design, layout: Layout) -> dict[str, Any]:
    """The bill of materials: film, absorber and card sheets, Novec, Spectra and tape."""
    n_strips = 2 * design.ppsas_per_side
    mylar_area = n_strips * design.strip_length_m * design.strip_width_m
    disc_area = design.pouch_count * math.pi * design.absorber_diameter_m**2 / 4.0
    novec = ml(design.novec_volume_per_pouch_m3) * design.pouch_count
    ties = n_strips * (design.pouches_per_ppsa + 1)
    sheets = {m: layout.sheets_of(m) for m in MATERIAL_NAMES}
    sheet_area = layout.sheets[0].width_m * layout.sheets[0].height_m
    return {
        "ties": ties,
        "mylar_area": n(mylar_area, 3),
        "mylar_area_scrap": n(mylar_area * (1 + SCRAP_ALLOWANCE), 3),
        "scrap_pct": n(SCRAP_ALLOWANCE * 100, 0),
        "film_um": n(design.film_thickness_m * 1e6),
        "mylar_sheets": len(sheets["mylar"]),
        "absorber_sheets": len(sheets["absorber"]),
        "card_sheets": len(sheets["card"]),
        "sheet_w": n(layout.sheets[0].width_m * MM_PER_M),
        "sheet_h": n(layout.sheets[0].height_m * MM_PER_M),
        "mylar_use_pct": n(100 * mylar_area / (sheet_area * max(1, len(sheets["mylar"]))), 0),
        "disc_area": n(disc_area, 3),
        "absorber": ABSORBER,
        "novec_ml": f"{novec:.1f}",
        "novec_spare_ml": f"{novec * NOVEC_SPARE_FRACTION:.1f}",
        "novec_total_ml": f"{novec * (1 + NOVEC_SPARE_FRACTION):.1f}",
        "novec_spare_pct": n(NOVEC_SPARE_FRACTION * 100, 0),
        "novec_g": n(novec * 1e-6 * NOVEC7000_LIQUID_DENSITY * 1e3, 1),
        "tie_length": n(TIE_LENGTH_M * MM_PER_M, 0),
        "spectra_m": n(ties * TIE_LENGTH_M, 2),
        "spectra": SPECTRA,
        "tape_m": n(n_strips * TAPE_LINES_PER_STRIP * design.strip_length_m, 2),
    }


def _spine_context(design: Design, pose: Any) -> dict[str, Any]:
    """The LDPE tube: size, the length to buy and the backbone pressure."""
    # the longest the body grows: the paper's hit test grows it up to ROBOT_LENGTH (all of it when it misses
    # the target), the preview's pose as far as that case went
    grown = max(grown_length_m(pose) or 0.0, ROBOT_LENGTH)
    tube_base = max(design.layout_length_m, grown)
    return {
        "tube_d": n(design.spine_diameter_m * MM_PER_M),
        "tube_flat": n(math.pi * design.spine_diameter_m / 2 * MM_PER_M),
        "tube_wall_um": n(design.spine_wall_m * 1e6),
        "layout_length": n(design.layout_length_m, 3),
        "tube_length": n(tube_base + TUBE_ALLOWANCE_M, 2),
        "tube_allowance": n(TUBE_ALLOWANCE_M, 2),
        "grown_length": n(grown, 2) if grown else None,
        "grown_beyond_strips": bool(grown > design.layout_length_m + 0.005),  # 5 mm: below the printed precision
        "pressure_kpa": n(design.backbone_pressure_pa / 1e3, 2),
        "ppsa_load": n(design.ppsa_load_n, 2),
        "gauge_kpa": n(PRESSURE_GAUGE_RESOLUTION_KPA, 1),
    }


def _quality_context(design: Design, perf: dict[str, Any]) -> dict[str, Any]:
    """The per-pouch checks: the lamp test's distance and time limit, the fill's weight window, leaks."""
    qc_time = perf.get("response_time_s", PAPER_SINGLE_POUCH_RESPONSE)
    predicted = "response_time_s" in perf
    qc_limit = float(qc_time) * (1.0 + RESPONSE_TIME_UNCERTAINTY) if predicted else float(qc_time)
    grams_per_pouch = design.novec_volume_per_pouch_m3 * NOVEC7000_LIQUID_DENSITY * 1e3
    return {
        "qc_distance": n(float(perf.get("quality_check_distance_m", PAPER_QC_DISTANCE_M)), 2),
        "qc_time": n(float(qc_time), 0),
        "qc_source": "predicted for this design"
        if predicted
        else "the paper's single-pouch test (absorber A: 95 s at 0.76 m)",
        "qc_limit": n(qc_limit, 0),
        "qc_predicted": predicted,
        "qc_uncertainty_pct": n(RESPONSE_TIME_UNCERTAINTY * 100, 0),
        "paper_times": list(PAPER_TIMES),
        "g_per_pouch": n(grams_per_pouch, 2),
        "g_low": n(grams_per_pouch * (1 - NOVEC_MASS_TOLERANCE), 2),
        "g_high": n(grams_per_pouch * (1 + NOVEC_MASS_TOLERANCE), 2),
        "g_tol_pct": n(NOVEC_MASS_TOLERANCE * 100, 0),
        "leak_loss_g": n(LEAK_LOSS_G, 2),
    }


def grown_length_m(pose: Any) -> float | None:
    """The robot's grown length [m] in the preview's hit test: the arc length of the pose's spine path."""
    path = getattr(pose, "path_m", None)
    if path is None or len(path) < 2:
        return None
    import numpy as np

    p = np.asarray(path, dtype=float)
    return float(np.hypot(*np.diff(p, axis=0).T).sum())


def weld_context(
    design: Design, plan: WeldPlan | None, bed_m: tuple[float, float], bed_problem: str | None, files: list[str]
) -> dict[str, Any]:
    """What the checklist says about sealing on a printer: the plan's pauses, or why there is no plan,
    and how to get weld.gcode when it was not written."""
    from ppsa_designer.fab.weld import BED_C, NOZZLE_C, SEAL_WINDOW_C

    bed = f"{n(bed_m[0] * MM_PER_M)} x {n(bed_m[1] * MM_PER_M)}"
    out: dict[str, Any] = {
        "bed": bed,
        "problem": bed_problem,
        "gcode": "weld.gcode" in files,
        "plan": plan is not None,
        "nozzle_c": n(NOZZLE_C, 0),
        "window": f"{n(SEAL_WINDOW_C[0], 0)}-{n(SEAL_WINDOW_C[1], 0)}",
        "bed_c": n(BED_C, 0),
        "fits": plan is not None and fits_bed(design, bed_m),
    }
    if plan is not None:
        out.update(
            {
                "passes": plan.passes,
                "stages": len(plan.stages()),
                "pauses": [
                    {"number": k + 1, "kind": p.kind, "message": p.message} for k, p in enumerate(plan.pauses())
                ],
            }
        )
    return out


def file_rows(files: list[str], weld: dict[str, Any]) -> list[dict[str, str]]:
    """(file, purpose) for every file written, in a fixed order; nothing is listed that was not written."""
    purposes = {
        "pattern.dxf": "the annotated drawing for people, mm: CUT (black) and ABSORBER (blue) outlines, FOLD, MARK and "
        "TEXT (magenta) for a pen, SEAL (grey, not plotted) the seal bands, SHEET (grey) the stock edges",
        "pattern.svg": "the same annotated drawing as SVG (layers as groups)",
        "pattern.pdf": "the same at 1:1 on paper: a cover with the 100 mm square, then tiles with a 100 mm scale bar; "
        "print at 100 %, tape the tiles with the + marks on top of each other, lay the clear Mylar on "
        "it and trace the marks with a fine permanent pen",
        "weld.dxf": "one folded strip at 1:1 for microweldr: welds on layer weld, the numbered pauses and pass "
        "ticks on construction layers (which microweldr ignores)",
        "weld.svg": "the same weld sequence as SVG: black weld lines; the pauses as markers microweldr does not read",
        "weld.gcode": f"the whole sealing sequence of one strip for a {weld['bed']} mm bed: microweldr's welds, with a "
        "pause (M0) for every pass, disc and injection; run it once per strip",
        "preview.glb": "a 3-D look at the robot (glTF)",
        "preview.stl": "the same as STL",
    }
    rows = []
    cut = [f for f in files if f.startswith("cut-") and f.endswith(".dxf")]
    for f in cut:
        material = f.split("-")[1]
        rows.append(
            {
                "file": f"{f}, {f[:-4]}.svg",
                "purpose": f"laser file, one stock sheet of {MATERIAL_NAMES[material]}: cut outlines only, one "
                "layer CUT (black), kerf applied; load it as-is and set the one layer to cut",
            }
        )
    for f in files:
        if f in purposes:
            rows.append({"file": f, "purpose": purposes[f]})
    return rows


def render(kind: str, ctx: dict[str, Any]) -> str:
    """Render ``checklist.{kind}.j2`` (kind "md" or "html") from the installed templates."""
    import jinja2

    text = resources.files("ppsa_designer.templates").joinpath(f"checklist.{kind}.j2").read_text(encoding="utf-8")
    env = jinja2.Environment(
        autoescape=(kind == "html"),
        undefined=jinja2.StrictUndefined,
        keep_trailing_newline=True,
        trim_blocks=True,
        lstrip_blocks=True,
    )
    return env.from_string(text).render(**ctx)


def write_checklists(
    design: Design,
    layout: Layout,
    folder: Path,
    performance: dict[str, Any] | None,
    files: list[str],
    *,
    plan: WeldPlan | None = None,
    bed_m: tuple[float, float] = MICROWELDR_BED_M,
    bed_problem: str | None = None,
    pose: Any = None,
) -> list[str]:
    ctx = context(design, layout, performance, files, plan=plan, bed_m=bed_m, bed_problem=bed_problem, pose=pose)
    for kind in ("md", "html"):
        (folder / f"checklist.{kind}").write_text(render(kind, ctx), encoding="utf-8", newline="\n")
    return ["checklist.md", "checklist.html"]


__all__ = [
    "ABSORBER",
    "NOVEC_SPARE_FRACTION",
    "PAPER_QC_DISTANCE_M",
    "PERFORMANCE_LABELS",
    "SCRAP_ALLOWANCE",
    "SEALER",
    "SEAL_TIME_S",
    "SPECTRA",
    "TAPE_LINES_PER_STRIP",
    "TIE_LENGTH_M",
    "TUBE_ALLOWANCE_M",
    "context",
    "n",
    "render",
    "write_checklists",
]
