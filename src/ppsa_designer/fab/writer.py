"""Write every fabrication file of a design into an existing (temporary) folder.

The caller (``ppsa-design design`` or ``export``) owns the folder: it creates it through
:func:`ppsa_designer.io.outdir.output_folder`, and writes design.json, verification.json, plots and
finally manifest.json. Geometry is built and nested once here and handed to every writer.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ppsa_designer.errors import InputError
from ppsa_designer.fab.geometry import build_model
from ppsa_designer.fab.nesting import DEFAULT_SHEET_MM, nest
from ppsa_designer.fab.units import MM_PER_M
from ppsa_designer.io.progress import ProgressHook, Stages
from ppsa_designer.model.design import Design

MAX_KERF_MM = 2.0  # CHOICE: CO2 laser kerfs are 0.1-0.5 mm; 2 mm would mean a wrong unit or a blade
#: Where each writer starts in the progress of :func:`write_fabrication` (measured on the paper's
#: robot: pattern files 0.26 s, cut files 0.03 s, weld files 0.13 s, checklists 0.06 s, preview 0.11 s).
PROGRESS_AT = {"pattern": 0.0, "cut": 0.45, "weld": 0.5, "checklist": 0.75, "preview": 0.85}


def check_options(sheet_mm: tuple[float, float], kerf_mm: float, page: str) -> None:
    """Reject sheet, kerf and page values the writers cannot use (InputError, exit 2)."""
    from ppsa_designer.fab.pdf import PAGE_SIZES_M

    if len(sheet_mm) != 2 or not all(isinstance(v, (int, float)) and 0 < v < float("inf") for v in sheet_mm):
        raise InputError("sheet_mm", sheet_mm, "must be two positive sizes in mm, WIDTHxHEIGHT, e.g. 600x400")
    from ppsa_designer.io import limits

    if not all(limits.MIN_SHEET_MM <= v <= limits.MAX_SHEET_MM for v in sheet_mm):
        raise InputError(
            "sheet_mm",
            "x".join(f"{v:g}" for v in sheet_mm),
            f"each side must be from {limits.MIN_SHEET_MM:g} to {limits.MAX_SHEET_MM:g} mm "
            f"({limits.cite('MAX_SHEET_MM')})",
        )
    if not (0.0 <= kerf_mm < MAX_KERF_MM):
        raise InputError("kerf_mm", kerf_mm, f"must be at least 0 and less than {MAX_KERF_MM:g} mm")
    if page not in PAGE_SIZES_M:
        raise InputError("page", page, "must be one of: " + ", ".join(PAGE_SIZES_M))


def check_size(design: Design) -> None:
    """Refuse a design whose fabrication set would take more than about a minute (io/limits.py)."""
    from ppsa_designer.io import limits

    if design.pouch_count > limits.MAX_FAB_POUCHES:
        raise InputError(
            "design",
            design.name,
            f"has {design.pouch_count} pouches (2 x ppsas_per_side x "
            f"pouches_per_ppsa); the fabrication files are written for at most {limits.MAX_FAB_POUCHES} "
            f"({limits.cite('MAX_FAB_POUCHES')})",
        )


def write_fabrication(
    design: Design,
    folder: Path,
    *,
    sheet_mm: tuple[float, float] = DEFAULT_SHEET_MM,
    kerf_mm: float = 0.0,
    page: str = "a4",
    pose: Any = None,
    performance: dict[str, Any] | None = None,
    bed_mm: tuple[float, float] | None = None,
    progress: ProgressHook | None = None,
) -> list[str]:
    """Write pattern.dxf/.svg/.pdf, weld.dxf/.svg (+ weld.gcode with microweldr), checklist.md/.html,
    preview.glb/.stl into ``folder``; returns the file names written, in writing order.

    sheet_mm : stock sheet (width, height) [mm]; kerf_mm : laser kerf [mm], cut outlines are offset
    outward by half of it; page : "a4" or "letter"; pose : a PreviewPose (or compatible values) for
    the preview, None for straight and flat; performance : predicted figures for the checklist;
    bed_mm : the sealing printer's bed (width along X, depth along Y) [mm], default microweldr's 250 x 220;
    progress : a hook (io/progress.py) told as each writer starts.
    Raises InputError for bad options and InfeasibleError for a part bigger than the sheet.
    """
    from ppsa_designer.fab import checklist, cutfiles, dxf, mesh, pdf, svg, weld

    folder = Path(folder)
    check_options(sheet_mm, kerf_mm, page)
    check_size(design)
    bed_m = weld.MICROWELDR_BED_M if bed_mm is None else (bed_mm[0] / MM_PER_M, bed_mm[1] / MM_PER_M)
    if bed_mm is not None:
        weld.check_bed(bed_mm)
    bed_problem = weld.bed_problem(design, bed_m)
    plan = None if bed_problem else weld.weld_plan(design, bed_m)
    model = build_model(design, registration_x_m=plan.registration_x_m if plan else ())
    layout = nest(model, sheet_m=(sheet_mm[0] / MM_PER_M, sheet_mm[1] / MM_PER_M), kerf_m=kerf_mm / MM_PER_M)
    written: list[str] = []
    stages = Stages.of(progress)
    stages("pattern.dxf, pattern.svg, pattern.pdf", PROGRESS_AT["pattern"])
    dxf.write_pattern_dxf(layout, folder / "pattern.dxf")
    svg.write_pattern_svg(layout, folder / "pattern.svg")
    pdf.write_pattern_pdf(layout, folder / "pattern.pdf", page=page)
    written += ["pattern.dxf", "pattern.svg", "pattern.pdf"]
    stages("cut files, one DXF and SVG per sheet", PROGRESS_AT["cut"])
    written += cutfiles.write_cut_files(layout, folder)
    if plan is not None:
        stages("weld.dxf, weld.svg, weld.gcode", PROGRESS_AT["weld"])
        weld.write_weld_dxf(plan, folder / "weld.dxf")
        weld.write_weld_svg(plan, folder / "weld.svg")
        written += ["weld.dxf", "weld.svg"]
        if weld.write_weld_gcode(plan, folder / "weld.gcode"):
            written.append("weld.gcode")
    files = written + ["checklist.md", "checklist.html", "preview.glb", "preview.stl"]
    stages("checklist.md, checklist.html", PROGRESS_AT["checklist"])
    written += checklist.write_checklists(
        design,
        layout,
        folder,
        performance,
        files,
        plan=plan,
        bed_m=bed_m,
        bed_problem=bed_problem,
        pose=None if pose is None else mesh.as_pose(pose, design),
    )
    stages("preview.glb, preview.stl", PROGRESS_AT["preview"])
    mesh.write_preview(design, mesh.as_pose(pose, design), folder / "preview.glb", folder / "preview.stl")
    written += ["preview.glb", "preview.stl"]
    return written


__all__ = ["MAX_KERF_MM", "PROGRESS_AT", "check_options", "write_fabrication"]
