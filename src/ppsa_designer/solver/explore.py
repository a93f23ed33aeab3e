"""The trade-off map: sample the design space, evaluate every sample, find the Pareto fronts.

Samples are a scrambled Sobol sequence (scipy.stats.qmc, seeded) over the optimiser's variables
and bounds (optimise.VARIABLES, narrowed or fixed by a solver config); integers take the floor of
their share of the range. Every sample is evaluated by the same forward model the optimiser uses:
success radius (paper's hit test), saturation curvature, response time at the quality-check
distance, Novec and film totals, every constraint (``feasible``) and, for feasible designs, the
reach probability at the reference offset (the paper's success radius unless given) from a Monte Carlo of
:data:`REACH_SAMPLES` samples seeded by the sample's index, so each row depends only on the seed
and its index: the same seed gives the same table on one core, many, or a Dask cluster.

Designs go to the workers in chunks of :data:`CHUNK` that share the work (:func:`evaluate_chunk`):
their success radii, film-check paths and Monte Carlo robots grow in shared engine runs, their
response times and variant curves come from shared physics calls; each row is still bit for bit
what :func:`evaluate_design` gives the design alone (tests/solver/test_explore.py), so neither the
chunk size nor the number of workers changes the table.

Outputs: designs.csv (one row per sample: the design-file keys, ``feasible``, ``binding``, the
figures), designs.parquet when pyarrow is installed, pareto_*.png, summary.html (self-contained:
the plots inline, the best designs with their design files as downloads), manifest.json.
"""

from __future__ import annotations

import base64
import csv
import math
from pathlib import Path
from typing import Any, TypeAlias

import numpy as np

from ppsa_designer.errors import InputError
from ppsa_designer.model.calibration import IDENTITY, Calibration
from ppsa_designer.model.design import FIELDS, Design
from ppsa_designer.solver.constraints import MODEL_ERRORS, warm_design_constraints
from ppsa_designer.solver.optimise import VARIABLE, VARIABLES, Problem, film_area, geometry_constraints, novec_total

#: Monte Carlo samples per design for the reach probability (standard error <= 0.035; a map, not a
#: verification: `design` verifies its result with reach.VERIFY_SAMPLES).
REACH_SAMPLES = 200
DEFAULT_SAMPLES = 1024
MAX_SAMPLES = 1_000_000
#: Designs per task sent to a worker: they share engine runs and physics calls (evaluate_chunk).
#: 128 measured 11.0 ms per design on one core against 12.2 for 64 and 11.0 for 256 (1024 sampled
#: designs; benchmarks/bench_design.py); within the prediction caches' 256 designs.
CHUNK = 128
COLUMNS = [f.name for f in FIELDS] + [
    "feasible",
    "binding",
    "success_radius_m",
    "curvature_saturation_per_m",
    "response_time_s",
    "reach_probability",
    "novec_total_ml",
    "film_area_m2",
]
#: Pareto fronts drawn: (x column, y column, x sense, y sense); "max" is better when larger.
FRONTS = (
    ("novec_total_ml", "success_radius_m", "min", "max"),
    ("film_area_m2", "success_radius_m", "min", "max"),
    ("response_time_s", "success_radius_m", "min", "max"),
    ("reach_probability", "novec_total_ml", "max", "min"),
)
LABELS = {
    "novec_total_ml": "Novec 7000 on the robot [mL]",
    "success_radius_m": "success radius [m]",
    "film_area_m2": "Mylar film on the robot [m^2]",
    "response_time_s": "pouch response time [s]",
    "reach_probability": "reach probability at the reference offset [-]",
}


def sample_designs(problem: Problem, samples: int, seed: int) -> list[Design]:
    """``samples`` designs from a scrambled Sobol sequence over the problem's free variables (the
    rest at the base design's values). Designs a builder cannot make (absorber wider than its
    chamber, seals wider than half the pitch) are kept: they are rows with feasible = False."""

    from scipy.stats import qmc

    if isinstance(samples, bool) or not isinstance(samples, int) or not 1 <= samples <= MAX_SAMPLES:
        raise InputError("samples", samples, f"must be a whole number from 1 to {MAX_SAMPLES}")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise InputError("seed", seed, "must be a whole number >= 0")
    free = problem.free
    if not free:
        return [problem.base] * samples
    m = max(0, math.ceil(math.log2(samples)))
    u = qmc.Sobol(d=len(free), scramble=True, seed=seed).random_base2(m)[:samples]
    out = []
    for row in u:
        out.append(_design_at(problem, dict(zip(free, row))))
    return out


def _design_at(problem: Problem, share: dict[str, float]) -> Design:
    """The design at unit coordinates ``share`` (free variables only). Four sizes are drawn inside
    the limits that the others set, so that the samples land in the buildable part of the box
    rather than mostly outside it: the pouch width below the packing cap of the spine, the
    absorber disc inside its chamber, the backbone pressure below the spine wall's hoop-stress cap,
    and the strips per side on the grown robot (constraints.py, optimise.geometry_constraints)."""
    from dataclasses import replace

    from ppsa_designer.constants import LDPE_YIELD_STRESS
    from ppsa_designer.physics.spine import max_pressure_for_stress
    from ppsa_designer.sim.hittest import ROBOT_LENGTH
    from ppsa_designer.solver.constraints import PACKING_FILL, STRESS_SAFETY_FACTOR

    d = problem.base
    # Design fields by name (floats, and the integer counts): replace() checks them by field, mypy cannot
    vals: dict[str, Any] = {}

    def draw(name: str, cap: float | None = None) -> float | int:
        lo, hi = problem.bounds[name]
        var = VARIABLE[name]
        if cap is not None:
            hi = max(lo, min(hi, cap))
        x = share[name]
        if var.integer:
            return int(min(hi, math.floor(lo + x * (hi - lo + 1))))
        if var.log and lo > 0:
            return float(min(max(math.exp(math.log(lo) + x * (math.log(hi) - math.log(lo))), lo), hi))
        return float(min(max(lo + x * (hi - lo), lo), hi))

    order = [
        n
        for n in (
            "seal_width_m",
            "pouch_length_m",
            "spine_diameter_m",
            "spine_wall_m",
            "end_margin_m",
            "tail_margin_m",
            "ppsa_gap_m",
            "novec_volume_per_pouch_m3",
            "film_thickness_m",
            "pouches_per_ppsa",
        )
        if n in share
    ]
    for n in order:
        vals[n] = draw(n)
    d = replace(d, **vals)
    if "pouch_width_m" in share:
        vals["pouch_width_m"] = draw("pouch_width_m", PACKING_FILL * math.pi * d.spine_diameter_m / 2 - d.seal_width_m)
        d = replace(d, **vals)
    if "absorber_diameter_m" in share:
        vals["absorber_diameter_m"] = draw(
            "absorber_diameter_m", min(d.pouch_width_m, d.pouch_length_m - d.seal_width_m)
        )
    if "backbone_pressure_pa" in share:
        allowed = LDPE_YIELD_STRESS / STRESS_SAFETY_FACTOR
        vals["backbone_pressure_pa"] = draw(
            "backbone_pressure_pa", max_pressure_for_stress(allowed, d.spine_diameter_m, d.spine_wall_m)
        )
    if "ppsas_per_side" in share:
        fit = math.floor((ROBOT_LENGTH + d.ppsa_gap_m) / (d.strip_length_m + d.ppsa_gap_m) + 1e-9)
        vals["ppsas_per_side"] = draw("ppsas_per_side", max(fit, 1))
    return replace(problem.base, **vals)


def evaluate_design(
    design: Design,
    index: int,
    seed: int,
    offset: float,
    lamp_scale: float = 1.0,
    calibration: Calibration = IDENTITY,
    model: str = "physics",
) -> dict[str, Any]:
    """One row of the table (module docstring)."""
    row = _figures(design, lamp_scale, calibration, model)
    if row["feasible"]:  # the Monte Carlo (20 variant curves, REACH_SAMPLES robots) only for designs that can be built
        _set_reach(row, _reach([design], [index], seed, offset, lamp_scale, calibration, model)[0])
    return row


def _set_reach(row: dict[str, Any], result: float | Exception) -> None:
    if isinstance(result, Exception):  # the model rejects a variant of the design
        row["feasible"] = False
        row["binding"] = f"model: {type(result).__name__}"
    else:
        row["reach_probability"] = result


def evaluate_chunk(
    designs: list[Design],
    start: int,
    seed: int,
    offset: float,
    lamp_scale: float = 1.0,
    calibration: Calibration = IDENTITY,
    model: str = "physics",
) -> list[dict[str, Any]]:
    """The rows of ``designs`` (sample indices ``start``, ``start + 1``, ...): the rows of
    :func:`evaluate_design`, with the Monte Carlo of every feasible design of the chunk run
    together (their variant curves in one physics call, their robots in one engine run)."""
    warm_design_constraints(designs, lamp_scale=lamp_scale, calibration=calibration, model=model)
    rows = [_figures(d, lamp_scale, calibration, model) for d in designs]
    feas = [i for i, r in enumerate(rows) if r["feasible"]]
    if feas:
        probs = _reach(
            [designs[i] for i in feas], [start + i for i in feas], seed, offset, lamp_scale, calibration, model
        )
        for i, p in zip(feas, probs):
            _set_reach(rows[i], p)
    return rows


def _figures(design: Design, lamp_scale: float, calibration: Calibration, model: str) -> dict[str, Any]:
    """A row without its reach probability: the design's keys, its figures, its constraints."""
    from ppsa_designer.model.design import design_from_dict
    from ppsa_designer.sim import predict
    from ppsa_designer.sim.hittest import ROBOT_LENGTH
    from ppsa_designer.solver.constraints import design_constraints

    row: dict[str, Any] = {k: v for k, v in design.to_dict().items() if k in COLUMNS}
    row.update(
        {
            "feasible": False,
            "binding": "",
            "success_radius_m": math.nan,
            "curvature_saturation_per_m": math.nan,
            "response_time_s": math.nan,
            "reach_probability": math.nan,
            "novec_total_ml": novec_total(design) * 1e6,
            "film_area_m2": film_area(design),
        }
    )
    geo = geometry_constraints(design, ROBOT_LENGTH)
    try:
        design_from_dict(design.to_dict())
    except InputError as exc:
        row["binding"] = exc.field
        return row
    try:
        R = predict.success_radius(design, calibration, lamp_scale, model)
        row["success_radius_m"] = R
        row["curvature_saturation_per_m"] = predict.saturation_curvature(design, calibration, model)
        row["response_time_s"] = float(
            predict.response_time(
                design, predict.quality_check_distance(design, calibration, model), calibration, lamp_scale
            )
        )
        cons = [
            c
            for c in design_constraints(design, lamp_scale=lamp_scale, calibration=calibration, model=model)
            if c.name != "room_temperature"
        ] + geo
        bad = [c.name for c in sorted(cons, key=lambda c: c.margin) if not c.ok]
        row["feasible"] = not bad
        row["binding"] = ";".join(bad)
    except MODEL_ERRORS as exc:  # a design the model rejects
        row["feasible"] = False
        row["binding"] = row["binding"] or f"model: {type(exc).__name__}"
    return row


def _reach(
    designs: list[Design],
    indices: list[int],
    seed: int,
    offset: float,
    lamp_scale: float,
    calibration: Calibration,
    model: str,
) -> list[float | Exception]:
    """Reach probability at ``offset`` of each (feasible) design, REACH_SAMPLES robots seeded by its
    index, or the error the model raised for it."""
    from ppsa_designer.sim import predict
    from ppsa_designer.solver import reach
    from ppsa_designer.solver.robustness import warm_sensitivities

    try:
        warm_sensitivities(designs, calibration, model)  # every design's variant curves in one physics call
    except MODEL_ERRORS:
        pass  # a variant outside the model: each design's own call below finds which, and its row says so
    out: list[float | Exception] = []
    perts: dict[int, dict[str, Any]] = {}
    for j, (d, i) in enumerate(zip(designs, indices)):
        try:
            perts[j] = reach.perturbations(d, calibration, model, REACH_SAMPLES, seed * 1_000_003 + i)
        except MODEL_ERRORS as exc:
            out.append(exc)
            continue
        out.append(math.nan)
    # every design's robots in one engine run (the same hits as reach.hit_test_reached of each)
    hits = predict.hit_test_reached_many(
        [designs[j] for j in perts], offset, list(perts.values()), calibration, model, lamp_scale
    )
    for j, h in zip(perts, hits):
        out[j] = float(h.mean())
    return out


#: one chunk of run_samples: (designs, index of the first, seed, offset [m], lamp scale, calibration JSON, model)
_ChunkArgs: TypeAlias = tuple[list[Design], int, int, float, float, str, str]


def _chunk_task(args: _ChunkArgs) -> list[dict[str, Any]]:
    designs, start, seed, offset, lamp_scale, cal_json, model = args
    import json

    from ppsa_designer.model.calibration import calibration_from_dict

    cal = calibration_from_dict(json.loads(cal_json))
    return evaluate_chunk(designs, start, seed, offset, lamp_scale, cal, model)


def run_samples(
    designs: list[Design],
    seed: int,
    offset: float,
    lamp_scale: float = 1.0,
    calibration: Calibration = IDENTITY,
    model: str = "physics",
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    chunk: int = CHUNK,
) -> list[dict[str, Any]]:
    """Evaluate every design: in this process (workers = 1), on local processes (default: every
    core), or on a Dask cluster (``scheduler`` "tcp://HOST:PORT"). The rows come back in sample order."""
    import os

    tasks = [
        (designs[i : i + chunk], i, seed, offset, lamp_scale, calibration.to_json(), model)
        for i in range(0, len(designs), chunk)
    ]
    if scheduler is not None:
        try:
            from distributed import Client
        except ImportError:
            raise InputError(
                "scheduler", scheduler, "needs dask.distributed: pip install 'ppsa_designer[dask]'"
            ) from None
        if not scheduler.startswith(("tcp://", "tls://", "inproc://")):
            raise InputError("scheduler", scheduler, "must be a Dask scheduler address such as tcp://HOST:8786")
        try:
            client = Client(scheduler, timeout="10s", set_as_default=False)
        except (OSError, TimeoutError) as exc:
            raise InputError("scheduler", scheduler, f"no Dask scheduler answers there ({exc})") from None
        try:
            futures = client.map(_chunk_task, tasks, pure=False)
            chunks = client.gather(futures)
        finally:
            client.close()
    else:
        n = workers if workers is not None else (os.cpu_count() or 1)
        if n <= 1 or len(tasks) <= 1:
            chunks = [_chunk_task(t) for t in tasks]
        else:
            from concurrent.futures import ProcessPoolExecutor

            with ProcessPoolExecutor(max_workers=min(n, len(tasks))) as pool:
                chunks = list(pool.map(_chunk_task, tasks))
    return [row for chunk in chunks for row in chunk]


def pareto_mask(x: np.ndarray, y: np.ndarray, x_sense: str, y_sense: str) -> np.ndarray:
    """Rows not dominated by any other (both objectives at least as good, one strictly better)."""
    a = np.asarray(x, float) * (1 if x_sense == "min" else -1)
    b = np.asarray(y, float) * (1 if y_sense == "min" else -1)
    order = np.lexsort((b, a))
    mask = np.zeros(len(a), bool)
    best = math.inf
    for i in order:
        if b[i] < best:
            mask[i] = True
            best = b[i]
    return mask


def _fmt(v: object) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return "" if not math.isfinite(v) else f"{v:.10g}"
    return str(v)


def write_table(rows: list[dict[str, Any]], folder: Path) -> list[str]:
    """designs.csv, and designs.parquet when pyarrow is installed."""
    with open(folder / "designs.csv", "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(COLUMNS)
        for r in rows:
            w.writerow([_fmt(r[c]) for c in COLUMNS])
    files = ["designs.csv"]
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        return files
    types = {f.name: (pa.int64() if f.kind is int else pa.float64()) for f in FIELDS}
    types.update({"feasible": pa.bool_(), "binding": pa.string()})
    table = pa.table({c: pa.array([r[c] for r in rows], type=types.get(c, pa.float64())) for c in COLUMNS})
    pq.write_table(table, folder / "designs.parquet", compression="zstd", store_schema=True)
    return files + ["designs.parquet"]


def _front_plots(rows: list[dict[str, Any]], folder: Path) -> list[tuple[str, str, list[int]]]:
    from ppsa_designer import plots

    feas = [i for i, r in enumerate(rows) if r["feasible"]]
    out = []
    for xc, yc, xs, ys in FRONTS:
        name = f"pareto_{xc}_{yc}.png"
        idx = [i for i in feas if math.isfinite(rows[i][xc]) and math.isfinite(rows[i][yc])]
        x = np.array([rows[i][xc] for i in idx])
        y = np.array([rows[i][yc] for i in idx])
        front: list[int] = []
        series = []
        if idx:
            m = pareto_mask(x, y, xs, ys)
            order = np.argsort(x[m])
            front = [idx[j] for j in np.nonzero(m)[0][order]]
            series = [(x[m][order], y[m][order], f"Pareto front ({len(front)} designs)")]
        fig = plots.xy_figure(
            series,
            xlabel=LABELS[xc],
            ylabel=LABELS[yc],
            title=f"{len(idx)} feasible of {len(rows)} sampled designs",
            points=[(x, y, "feasible designs" if idx else "no feasible designs")],
        )
        plots.save(fig, folder / name)
        out.append((name, f"{LABELS[yc]} against {LABELS[xc]}", front))
    return out


def write_summary(
    rows: list[dict[str, Any]], fronts: list[tuple[str, str, list[int]]], folder: Path, meta: dict[str, Any]
) -> None:
    """summary.html: self-contained (inline PNGs, design files as data: downloads)."""
    import html
    import json

    from ppsa_designer.model.design import design_from_dict

    def design_link(i: int) -> str:
        fields = {k: rows[i][k] for k in (f.name for f in FIELDS)}
        text = design_from_dict({"schema": "ppsa-design/1", "name": f"explore-{i}", **fields}).to_json()
        b64 = base64.b64encode(text.encode()).decode()
        return f'<a download="design-{i}.json" href="data:application/json;base64,{b64}">design-{i}.json</a>'

    parts = [
        "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>ppsa-design explore</title>",
        "<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em}"
        "table{border-collapse:collapse;font-size:12px}td,th{border:1px solid #ccc;padding:2px 6px;"
        "text-align:right}img{max-width:100%}</style></head><body>",
        "<h1>Design-space map</h1>",
        f"<p>{meta['samples']} designs sampled (scrambled Sobol, seed {meta['seed']}); "
        f"{sum(r['feasible'] for r in rows)} meet every constraint. Reach probability: the hit test from "
        f"{meta['offset_m']:.3f} m, {REACH_SAMPLES} Monte Carlo samples per design. Table: designs.csv.</p>",
    ]
    feas = [i for i, r in enumerate(rows) if r["feasible"]]
    top = sorted(feas, key=lambda i: (-rows[i]["reach_probability"], rows[i]["novec_total_ml"]))[:10]
    cols = [
        "success_radius_m",
        "curvature_saturation_per_m",
        "response_time_s",
        "reach_probability",
        "novec_total_ml",
        "film_area_m2",
    ]
    parts.append(
        "<h2>Most robust feasible designs</h2><table><tr><th>sample</th>"
        + "".join(f"<th>{html.escape(c)}</th>" for c in cols)
        + "<th>export</th></tr>"
    )
    for i in top:
        parts.append(
            f"<tr><td>{i}</td>"
            + "".join(f"<td>{rows[i][c]:.4g}</td>" for c in cols)
            + f"<td>{design_link(i)}</td></tr>"
        )
    parts.append("</table>")
    for name, title, front in fronts:
        b64 = base64.b64encode((folder / name).read_bytes()).decode()
        parts.append(f"<h2>{html.escape(title)}</h2><img alt='{html.escape(title)}' src='data:image/png;base64,{b64}'>")
        if front:
            parts.append(
                "<details><summary>Pareto-front designs</summary><ul>"
                + "".join(f"<li>sample {i}: {design_link(i)}</li>" for i in front[:30])
                + "</ul></details>"
            )
    parts.append(f"<h2>Settings</h2><pre>{html.escape(json.dumps(meta, indent=2, sort_keys=True))}</pre></body></html>")
    (folder / "summary.html").write_text("\n".join(parts) + "\n", encoding="utf-8")


def explore(
    problem: Problem,
    *,
    samples: int = DEFAULT_SAMPLES,
    seed: int = 0,
    offset: float | None = None,
    lamp_scale: float = 1.0,
    calibration: Calibration = IDENTITY,
    model: str = "physics",
    workers: int | None = None,
    scheduler: str | None = None,
    out: Path,
    force: bool = False,
) -> dict[str, Any]:
    """Sample, evaluate, write the folder (module docstring); returns a summary."""
    from ppsa_designer.io.jsonfmt import dumps
    from ppsa_designer.io.outdir import manifest, output_folder
    from ppsa_designer.solver.solve import PAPER_SUCCESS_RADIUS

    off = PAPER_SUCCESS_RADIUS if offset is None else offset
    designs = sample_designs(problem, samples, seed)
    rows = run_samples(designs, seed, off, lamp_scale, calibration, model, workers=workers, scheduler=scheduler)
    meta = {
        "samples": samples,
        "seed": seed,
        "offset_m": off,
        "lamp_scale": lamp_scale,
        "model": model,
        "bounds": {n: list(problem.bounds[n]) for n in problem.free},
        "fixed": {v.name: getattr(problem.base, v.name) for v in VARIABLES if v.name not in problem.bounds},
    }
    with output_folder(out, force) as tmp:
        files = write_table(rows, tmp)
        fronts = _front_plots(rows, tmp)
        write_summary(rows, fronts, tmp, meta)
        (tmp / "manifest.json").write_text(dumps(manifest(tmp)), encoding="utf-8")
    files += [f[0] for f in fronts] + ["summary.html", "manifest.json"]
    return {
        "folder": str(out),
        "files": sorted(files),
        "samples": samples,
        "feasible": int(sum(r["feasible"] for r in rows)),
        "seed": seed,
        "fronts": {f[0]: len(f[2]) for f in fronts},
    }


def rows_from_csv(path: Path) -> list[dict[str, str]]:
    """Read designs.csv back (for tests and further analysis)."""
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


__all__ = [
    "CHUNK",
    "COLUMNS",
    "DEFAULT_SAMPLES",
    "FRONTS",
    "LABELS",
    "MAX_SAMPLES",
    "REACH_SAMPLES",
    "evaluate_chunk",
    "evaluate_design",
    "explore",
    "pareto_mask",
    "rows_from_csv",
    "run_samples",
    "sample_designs",
    "write_summary",
    "write_table",
]
