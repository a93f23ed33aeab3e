"""Make the synthetic example datasets in src/ppsa_designer/data/examples/ (deterministic).

    /work/venv/bin/python scripts/make_example_data.py [--out DIR]

Every file is SYNTHETIC: made from the paper's published fits (or, where the paper gives only a
figure or a single number, from the model anchored to that number), with Gaussian noise from a
fixed seed. Each file says so in its first comment line, and data/examples/README.md lists how
each was made. They exist to show the measure-verify-recalibrate loop, not as measurements.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from ppsa_designer.constants import (  # noqa: E402
    PAPER_CONTRACTION_VS_DISTANCE,
    PAPER_CONTRACTION_VS_FLUX,
    PAPER_FLUX_FIT,
    PAPER_FULL_TURN_TIME,
    PAPER_MEASURED_SATURATION_CURVATURE,
    ZERO_CELSIUS,
)
from ppsa_designer.verify.fitting import power_law, sigmoid  # noqa: E402

#: CHOICE: the seed of every example file (the paper's arXiv number).
SEED = 230107362
HEADER = "# SYNTHETIC example data made by scripts/make_example_data.py (seed {seed}), not measurements: {how}"


def _write(folder: Path, name: str, how: str, header: str, rows, formats) -> None:
    lines = [HEADER.format(seed=SEED, how=how), header]
    for row in rows:
        lines.append(",".join(f.format(v) for f, v in zip(formats, row)))
    (folder / name).write_text("\n".join(lines) + "\n", encoding="utf-8")


def curvature(folder: Path, rng) -> None:
    """The paper's curvature test (Fig. 6): sigmoid with the shape of the contraction-vs-distance fit
    (c2, c3 of Fig. 3C) and the measured maximum of about 7 1/m; three trials per distance with
    noise std 0.5 1/m (the paper's mean between-trial std)."""
    c = PAPER_CONTRACTION_VS_DISTANCE
    d = np.round(np.arange(0.30, 1.101, 0.10), 3)
    rows = []
    for x in d:
        for trial in (1, 2, 3):
            k = sigmoid(x, PAPER_MEASURED_SATURATION_CURVATURE, c["c2"], c["c3"]) + rng.normal(0.0, 0.5)
            rows.append((x, k, trial))
    _write(
        folder,
        "curvature.csv",
        "curvature = 7.0 / (1 + exp(24.145 (x - 0.699))) 1/m (paper Fig. 6 maximum, Fig. 3C shape) "
        "+ N(0, 0.5 1/m), 3 trials",
        "distance_m,curvature_per_m,trial",
        rows,
        ("{:.2f}", "{:.3f}", "{:d}"),
    )


def contraction(folder: Path, rng) -> None:
    """The paper's contraction tests at 5 N: Fig. 3D (vs flux) and Fig. 3C (vs distance), noise std 0.004."""
    q = np.arange(25.0, 426.0, 25.0)
    g = sigmoid(q, **PAPER_CONTRACTION_VS_FLUX) + rng.normal(0.0, 0.004, q.size)
    _write(
        folder,
        "contraction_vs_flux.csv",
        "gamma = 0.206 / (1 + exp(-0.0571 (Q - 161.737))) (paper Fig. 3D) + N(0, 0.004)",
        "flux_w_m2,contraction",
        zip(q, g),
        ("{:.1f}", "{:.4f}"),
    )
    d = np.round(np.arange(0.30, 1.201, 0.075), 3)
    g = sigmoid(d, **PAPER_CONTRACTION_VS_DISTANCE) + rng.normal(0.0, 0.004, d.size)
    _write(
        folder,
        "contraction_vs_distance.csv",
        "gamma = 0.209 / (1 + exp(24.145 (x - 0.699))) (paper Fig. 3C) + N(0, 0.004)",
        "distance_m,contraction",
        zip(d, g),
        ("{:.3f}", "{:.4f}"),
    )


def plate(folder: Path, rng) -> None:
    """The paper's lamp test (Fig. 3A): plate temperatures whose energy balance (heat.plate_flux, the
    default 'balance' form) gives the paper's flux fit; ambient 22 C; noise std 0.2 C on the plate
    reading (CHOICE: a K-type thermocouple's repeatability), written to 0.1 C."""
    from scipy.optimize import brentq

    from ppsa_designer.physics import heat

    t_amb = 22.0 + ZERO_CELSIUS
    d = np.round(np.arange(0.30, 1.501, 0.15), 3)
    rows = []
    for x in d:
        q = float(power_law(x, **PAPER_FLUX_FIT))
        t = brentq(lambda tp, q=q: float(heat.plate_flux(tp, t_amb)) - q, t_amb + 1e-6, t_amb + 400.0, xtol=1e-9)
        rows.append((x, t - ZERO_CELSIUS + rng.normal(0.0, 0.2), 22.0))
    _write(
        folder,
        "plate.csv",
        "plate temperatures whose energy balance gives Q = 81.922 / x^1.883 W/m^2 (paper Fig. 3A), "
        "ambient 22 C, + N(0, 0.2 C)",
        "distance_m,plate_temp_c,ambient_c",
        rows,
        ("{:.2f}", "{:.1f}", "{:.1f}"),
    )


def hit_test(folder: Path, rng) -> None:
    """The paper's hit test (Fig. 7): cases A-D; A and B reach (B at the paper's 0.59 m), C and D miss
    (C at the paper's 0.74 m); the star markers are the model's predicted ends displaced by the
    paper's endpoint errors 0.01, 0.13, 0.04, 0.11 m in random directions. Offsets of A and D are a
    CHOICE (the paper gives only the bracket)."""
    from ppsa_designer.model.design import paper_design
    from ppsa_designer.sim import predict

    off = np.array([0.40, 0.59, 0.74, 0.90])
    reached = np.array([1, 1, 0, 0])
    end = np.asarray(predict.hit_test(paper_design(), off)["end_m"], dtype=float)
    err = np.array([0.01, 0.13, 0.04, 0.11])
    ang = rng.uniform(0.0, 2.0 * np.pi, off.size)
    meas = end + err[:, None] * np.column_stack([np.cos(ang), np.sin(ang)])
    rows = [(o, r, x, y) for o, r, (x, y) in zip(off, reached, meas)]
    _write(
        folder,
        "hit_test.csv",
        "paper Fig. 7 cases A-D (reach at 0.40 and 0.59 m, miss at 0.74 and 0.90 m); ends = model's "
        "predicted star markers moved by the paper's errors 0.01, 0.13, 0.04, 0.11 m",
        "offset_m,reached,end_x_m,end_y_m",
        rows,
        ("{:.2f}", "{:d}", "{:.4f}", "{:.4f}"),
    )


def response_time(folder: Path, rng) -> None:
    """Response time vs distance: the model's distance dependence scaled so that 0.35 m gives the
    paper's ~90 s full turn (Sec. Speed of Response), noise 5 % (CHOICE)."""
    from ppsa_designer.model.design import paper_design
    from ppsa_designer.sim import predict

    des = paper_design()
    # 0.30-0.65 m: farther out the model's loaded pouch barely passes Novec's boiling point (1133 s at
    # 0.70 m) and from about 0.8 m does not contract at all (infinite time)
    d = np.array([0.30, 0.35, 0.45, 0.55, 0.65])
    t = np.asarray(predict.response_time(des, d), dtype=float)
    t = t * PAPER_FULL_TURN_TIME / float(predict.response_time(des, 0.35))
    t = t * (1.0 + rng.normal(0.0, 0.05, d.size))
    _write(
        folder,
        "response_time.csv",
        "model response time vs distance scaled to the paper's ~90 s at 0.35 m, + 5 % noise",
        "distance_m,response_time_s",
        zip(d, t),
        ("{:.2f}", "{:.1f}"),
    )


def force(folder: Path, rng) -> None:
    """The paper's temperature-box test (Fig. 5): force vs contraction at 40.3, 46.5 and 50.0 C from the
    pouch model with its default correction, noise std 0.1 N (CHOICE: a Mark-10 M3-5 reads 0.01 N;
    the test's repeatability is not given)."""
    from ppsa_designer.model.design import paper_design
    from ppsa_designer.physics import pouch

    des = paper_design()
    rows = []
    for tc in (40.3, 46.5, 50.0):
        for g in np.arange(0.02, 0.241, 0.02):
            f = float(np.asarray(pouch.predict_force(tc + ZERO_CELSIUS, g, des), dtype=float))
            if f > 0.2:
                rows.append((tc, g, max(0.0, f + rng.normal(0.0, 0.1))))
    _write(
        folder,
        "force.csv",
        "pouch.predict_force of the paper's PPSA with the default correction at 40.3, 46.5, 50.0 C "
        "(paper Fig. 5 temperatures) + N(0, 0.1 N)",
        "temperature_c,contraction,force_n",
        rows,
        ("{:.1f}", "{:.3f}", "{:.3f}"),
    )


MAKERS = {
    "curvature": curvature,
    "contraction": contraction,
    "plate": plate,
    "hit_test": hit_test,
    "response_time": response_time,
    "force": force,
}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=ROOT / "src" / "ppsa_designer" / "data" / "examples")
    ap.add_argument("--only", nargs="*", choices=sorted(MAKERS), help="make only these files")
    args = ap.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    for name, fn in MAKERS.items():
        # one generator per file, each seeded on its own, so regenerating one leaves the others unchanged
        if args.only and name not in args.only:
            continue
        fn(args.out, np.random.default_rng([SEED, list(MAKERS).index(name)]))
        print(f"made {name}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
