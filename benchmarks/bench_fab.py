"""Benchmark the fabrication writers (issue 11: `export` of the largest design the bounds allow <= 10 s;
`design --json` end to end <= 2 s).

    python benchmarks/bench_fab.py [--json] [--no-wall]

The largest design: the paper's pouches with the field bounds' 50 pouches per strip and 100 strips per
side (200 strips of 2.33 m, 10 000 discs) on 2400 x 1000 mm sheets, the issue's case. Per-writer
times are from one warm process (geometry built and nested once, as write_fabrication does); wall
times are fresh `ppsa-design` processes (median of 3; the largest export once). "preview mesh,
straight" is the preview of the whole robot laid out straight (what the library draws without a pose;
not part of export). The paper's design
is timed the same way for comparison, and each writer's share of the total is printed as a ratio.
`design --json` is timed three ways: the plain command (the robust design at P = 0.9 for the default
target, which needs the optimiser's search: issue 10 budgets it 15 s), and for a target the paper's
robot already meets (0.5 m), with and without `--nominal`: no search, the verifying Monte Carlo and
the build folder, which is what the 2 s can hold.
"""

from __future__ import annotations

import argparse
import json
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def largest():
    from ppsa_designer.model.design import paper_design

    return paper_design().with_changes(name="largest", pouches_per_ppsa=50, ppsas_per_side=100)


def writer_times(design, sheet_mm):
    from ppsa_designer.fab import checklist, cutfiles, dxf, mesh, pdf, svg, weld
    from ppsa_designer.fab.geometry import build_model
    from ppsa_designer.fab.nesting import nest
    from ppsa_designer.sim.predict import preview_pose

    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)

        def timed(label, fn):
            t0 = time.perf_counter()
            value = fn()
            out[label] = time.perf_counter() - t0
            return value

        plan = timed("weld plan", lambda: weld.weld_plan(design))
        model = timed("geometry", lambda: build_model(design, registration_x_m=plan.registration_x_m))
        layout = timed("nesting", lambda: nest(model, sheet_m=(sheet_mm[0] / 1e3, sheet_mm[1] / 1e3)))
        timed("pattern.dxf", lambda: dxf.write_pattern_dxf(layout, folder / "pattern.dxf"))
        timed("pattern.svg", lambda: svg.write_pattern_svg(layout, folder / "pattern.svg"))
        pages = timed("pattern.pdf", lambda: pdf.write_pattern_pdf(layout, folder / "pattern.pdf"))
        files = timed("cut files", lambda: cutfiles.write_cut_files(layout, folder))
        timed(
            "weld.dxf/.svg",
            lambda: (weld.write_weld_dxf(plan, folder / "weld.dxf"), weld.write_weld_svg(plan, folder / "weld.svg")),
        )
        wrote = timed("weld.gcode (microweldr)", lambda: weld.write_weld_gcode(plan, folder / "weld.gcode"))
        timed("checklists", lambda: checklist.write_checklists(design, layout, folder, None, files, plan=plan))
        pose = timed("preview pose (sim)", lambda: preview_pose(design))  # what export shows
        timed(
            "preview mesh",
            lambda: mesh.write_preview(design, mesh.as_pose(pose, design), folder / "p.glb", folder / "p.stl"),
        )
        timed(
            "preview mesh, straight",
            lambda: mesh.write_preview(design, mesh.as_pose(None, design), folder / "s.glb", folder / "s.stl"),
        )
        size = sum(p.stat().st_size for p in folder.iterdir() if not p.name.startswith("s."))  # as export writes
    return out, {"pdf_pages": pages, "sheets": len(layout.sheets), "gcode_written": wrote, "bytes": size}


def wall(args, runs=3):
    exe = shutil.which("ppsa-design")
    base = [exe] if exe else [sys.executable, "-m", "ppsa_designer.cli"]
    times = []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(runs):
            t0 = time.perf_counter()
            subprocess.run(
                base + [a.replace("{out}", str(Path(tmp) / f"o{i}")) for a in args], check=True, capture_output=True
            )
            times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--no-wall", action="store_true", help="skip the fresh-process timings")
    args = ap.parse_args()
    from ppsa_designer.model.design import paper_design

    res = {}
    for label, design, sheet in (("paper", paper_design(), (600.0, 400.0)), ("largest", largest(), (2400.0, 1000.0))):
        times, info = writer_times(design, sheet)
        res[label] = {"writers_s": times, "total_s": sum(v for k, v in times.items() if "straight" not in k), **info}
    if not args.no_wall:
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "largest.json"
            path.write_text(largest().to_json())
            res["wall_s"] = {
                "export paper": wall(["export", "paper", "--out", "{out}"]),
                "export largest --sheet 2400x1000": wall(
                    ["export", str(path), "--out", "{out}", "--sheet", "2400x1000"], runs=1
                ),
                "design --json": wall(["design", "--json", "--out", "{out}"]),
                # a target the paper's robot already meets: no search (least change 0 is the optimum)
                "design --success-radius 0.5 --json": wall(
                    ["design", "--success-radius", "0.5", "--json", "--out", "{out}"]
                ),
                "design --success-radius 0.5 --nominal --json": wall(
                    ["design", "--success-radius", "0.5", "--nominal", "--json", "--out", "{out}"]
                ),
            }
    if args.json:
        print(json.dumps(res, indent=2))
        return
    for label in ("paper", "largest"):
        r = res[label]
        print(
            f"{label}: {r['sheets']} sheets, {r['pdf_pages']} PDF pages, {r['bytes'] / 1e6:.1f} MB, "
            f"writers {r['total_s']:.2f} s (weld.gcode written: {r['gcode_written']})"
        )
        for name, s in sorted(r["writers_s"].items(), key=lambda kv: -kv[1]):
            print(f"  {name:26s} {s:7.3f} s  {s / r['total_s']:6.1%}")
    if "wall_s" in res:
        print("fresh processes (wall):")
        for name, s in res["wall_s"].items():
            asked = " (%.2f x the 2 s asked)" % (s / 2.0) if name.startswith("design") else ""
            print(f"  {name:46s} {s:6.2f} s{asked}")


if __name__ == "__main__":
    main()
