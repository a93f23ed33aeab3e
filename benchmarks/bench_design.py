"""Benchmark the design solver (issue 10): a robust design at P = 0.9 (<= 15 s asked), `explore`
(10000 samples <= 60 s asked), `--help` (<= 0.3 s).

    python benchmarks/bench_design.py [--explore-samples N] [--json]

Robust design: `design_and_verify` for the default target (solve.DEFAULT_DESIGN_RADIUS, 0.59 m: what a
plain `ppsa-design design` asks; the paper's bracket middle, 0.665 m, is beyond the P = 0.9 limit of
about 0.62 m) at the default confidence 0.9,
in this process after one warm-up design for another target (imports loaded, the target's section
models not cached), default config (2 starts). Explore: the library's `explore` on every local core,
N samples (default 10000, the asked figure), in chunks of explore.CHUNK designs that share engine
runs and physics calls. The ratio lines compare with the asked limits.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--explore-samples", type=int, default=10000)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()

    from ppsa_designer.sim import predict
    from ppsa_designer.solver.explore import explore
    from ppsa_designer.solver.pipeline import design_and_verify
    from ppsa_designer.solver.solve import DEFAULT_DESIGN_RADIUS, SolverConfig, Target

    design_and_verify(Target("success_radius", 0.5), SolverConfig(starts=1), confidence=None)  # warm up
    predict._cached_model.cache_clear()
    t0 = time.perf_counter()
    res = design_and_verify(Target("success_radius", DEFAULT_DESIGN_RADIUS), SolverConfig(), confidence=0.9)
    robust_s = time.perf_counter() - t0
    robust = {
        "seconds": robust_s,
        "evaluations": res["solver"]["evaluations"],
        "feasible": res["feasible"],
        "reach_probability": res["reach_probability"],
        "starts": len(res["solver"]["starts"]),
    }

    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        ex = explore(SolverConfig(), samples=args.explore_samples, seed=0, out=Path(tmp) / "map")
        explore_s = time.perf_counter() - t0

    exe = shutil.which("ppsa-design")
    base = [exe] if exe else [sys.executable, "-m", "ppsa_designer.cli"]
    helps = []
    for _ in range(5):
        t0 = time.perf_counter()
        subprocess.run(base + ["--help"], check=True, capture_output=True)
        helps.append(time.perf_counter() - t0)
    out = {
        "robust_design_p90": robust,
        "explore": {
            "samples": args.explore_samples,
            "seconds": explore_s,
            "feasible": ex["feasible"],
            "cores": os.cpu_count(),
        },
        "help_s": statistics.median(helps),
    }
    if args.json:
        print(json.dumps(out, indent=2))
        return
    p = robust["reach_probability"]
    print(
        f"robust design at P = 0.9 (default target {DEFAULT_DESIGN_RADIUS:g} m): {robust_s:.1f} s, "
        f"{robust['evaluations']} forward evaluations, "
        f"reach probability {p['estimate']:.3f} [{p['ci_low']:.3f}, {p['ci_high']:.3f}]; "
        f"{robust_s / 15:.2f} x the 15 s asked"
    )
    per = explore_s / args.explore_samples
    print(
        f"explore {args.explore_samples} samples on {os.cpu_count()} cores: {explore_s:.1f} s ({per * 1e3:.0f} ms per "
        f"design, {ex['feasible']} feasible); 10000 samples at this rate: {per * 1e4:.0f} s = "
        f"{per * 1e4 / 60:.1f} x the 60 s asked"
    )
    print(f"ppsa-design --help (median of 5): {out['help_s']:.3f} s")


if __name__ == "__main__":
    main()
