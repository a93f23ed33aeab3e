"""Benchmark the growth simulator (issue: batch >= 50,000 sims/s, ratio >= 100, success radius <= 20 ms).

One process, one sweep of hit-test offsets for the paper robot at 5 mm sections (constants.SECTION_LENGTH):
the vectorised engine grows every robot of the sweep at once; the plain scalar reference loop
(sim.simulate_scalar: one robot, one section at a time, pure Python) grows an evenly strided subset
of the same sweep (running all of it would take minutes). Rates are full growth simulations per
second (each robot grown until it reaches the target or its full 1.8 m). Also times the success
radius (warm, median), the success radii of --designs sampled designs (solver.explore.sample_designs)
one design at a time against all of them stacked in shared engine runs (sim.hittest.success_radii;
section models tabulated beforehand, best of 3), and `ppsa-design --help` (median of fresh processes).

    python benchmarks/bench_sim.py [--json] [--n 20000] [--designs 64]
"""

from __future__ import annotations

import argparse
import json
import shutil
import statistics
import subprocess
import sys
import time

import numpy as np


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--n", type=int, default=20000, help="offsets in the sweep")
    ap.add_argument("--scalar-every", type=int, default=100, help="stride of the scalar subset")
    ap.add_argument("--designs", type=int, default=64, help="sampled designs of the stacked success radii")
    args = ap.parse_args()

    from ppsa_designer.constants import SECTION_LENGTH
    from ppsa_designer.model.design import paper_design
    from ppsa_designer.sim import predict
    from ppsa_designer.sim.engine import LampArrays, simulate_scalar
    from ppsa_designer.sim.hittest import ROBOT_LENGTH, START_BEFORE_LAMP, hit_test, paper_lamp, paper_target

    design = paper_design()
    model = predict.section_model(design)
    offsets = np.linspace(0.0, 1.5, args.n)
    hit_test(model, offsets[:64], early_exit=False)  # warm up
    t0 = time.perf_counter()
    batch = hit_test(model, offsets, early_exit=False)
    t_batch = time.perf_counter() - t0

    lamps = LampArrays.from_lamps([paper_lamp()])
    target = paper_target()
    sub = offsets[:: args.scalar_every]
    t0 = time.perf_counter()
    scalar = [
        simulate_scalar(model, (-START_BEFORE_LAMP, -o), (1.0, 0.0), ROBOT_LENGTH, lamps, target=target) for o in sub
    ]
    t_scalar = time.perf_counter() - t0
    agree = all(bool(batch.reached[i * args.scalar_every]) == r for i, (r, _) in enumerate(scalar))

    predict.success_radius(design)
    times = []
    for _ in range(15):
        t0 = time.perf_counter()
        from ppsa_designer.sim.hittest import success_radius

        success_radius(model)
        times.append(time.perf_counter() - t0)
    t_radius = statistics.median(times)

    from ppsa_designer.sim.hittest import success_radii
    from ppsa_designer.solver.explore import sample_designs
    from ppsa_designer.solver.optimise import load_problem

    sampled = [predict.section_model(d) for d in sample_designs(load_problem(None), args.designs, 0)]
    t_one = t_stack = float("inf")
    for _ in range(3):
        t0 = time.perf_counter()
        one = [success_radius(m) for m in sampled]
        t_one = min(t_one, time.perf_counter() - t0)
        t0 = time.perf_counter()
        stacked = success_radii(sampled, errors="nan")
        t_stack = min(t_stack, time.perf_counter() - t0)
    radii_agree = np.array_equal(np.array(one), np.array(stacked), equal_nan=True)

    help_times = []
    exe = shutil.which("ppsa-design")
    cmd = [exe, "--help"] if exe else [sys.executable, "-m", "ppsa_designer.cli", "--help"]
    for _ in range(5):
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True)
        help_times.append(time.perf_counter() - t0)

    out = {
        "batch_sims_per_s": args.n / t_batch,
        "scalar_sims_per_s": len(sub) / t_scalar,
        "ratio": (args.n / t_batch) / (len(sub) / t_scalar),
        "success_radius_ms": 1e3 * t_radius,
        "radii_one_by_one_s": t_one,
        "radii_stacked_s": t_stack,
        "radii_ratio": t_one / t_stack,
        "radii_designs": len(sampled),
        "radii_stacked_equal_one_by_one": radii_agree,
        "help_s": statistics.median(help_times),
        "section_length_m": SECTION_LENGTH,
        "sweep_offsets": args.n,
        "scalar_subset": len(sub),
        "scalar_agrees_with_batch": agree,
    }
    if args.json:
        print(json.dumps(out, indent=2))
    else:
        print(
            f"batch engine : {out['batch_sims_per_s']:10.0f} simulations/s ({args.n} offsets, "
            f"{SECTION_LENGTH * 1e3:g} mm sections)"
        )
        print(f"scalar loop  : {out['scalar_sims_per_s']:10.0f} simulations/s ({len(sub)} of the same offsets)")
        print(f"ratio        : {out['ratio']:10.0f} x")
        print(f"success radius (warm, median of 15): {out['success_radius_ms']:.1f} ms")
        print(
            f"success radii of {len(sampled)} designs (best of 3): one by one {t_one:.3f} s, "
            f"stacked {t_stack:.3f} s, ratio {out['radii_ratio']:.1f} x (equal: {radii_agree})"
        )
        print(f"ppsa-design --help (median of 5): {out['help_s']:.3f} s")
        print(f"scalar and batch agree on hit/miss: {agree}")


if __name__ == "__main__":
    main()
