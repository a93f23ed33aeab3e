"""The design-space map: deterministic samples, same rows locally and on a Dask cluster."""

import csv

import pytest

from ppsa_designer.model.design import design_from_dict
from ppsa_designer.solver.explore import COLUMNS, explore, pareto_mask, run_samples, sample_designs
from ppsa_designer.solver.optimise import Problem


def test_samples_are_deterministic_and_inside_bounds():
    prob = Problem()
    a = sample_designs(prob, 32, seed=3)
    assert a == sample_designs(prob, 32, seed=3)
    assert a != sample_designs(prob, 32, seed=4)
    for d in a:
        for n, (lo, hi) in prob.bounds.items():
            assert lo <= getattr(d, n) <= hi, n


def test_pareto_mask():
    import numpy as np

    x = np.array([1.0, 2.0, 3.0, 2.5])
    y = np.array([1.0, 3.0, 2.0, 3.5])  # maximise y, minimise x
    assert pareto_mask(x, y, "min", "max").tolist() == [True, True, False, True]


def test_explore_writes_table_plots_and_summary(tmp_path):
    out = tmp_path / "map"
    r = explore(Problem(), samples=16, seed=1, out=out, workers=1)
    assert r["samples"] == 16
    rows = list(csv.DictReader(open(out / "designs.csv", newline="")))
    assert len(rows) == 16 and list(rows[0]) == COLUMNS
    for row in rows:
        if row["feasible"] == "true":
            float(row["success_radius_m"]), float(row["reach_probability"])
    html = (out / "summary.html").read_text()
    assert "data:image/png;base64," in html and "<script src" not in html
    for f in r["files"]:
        assert (out / f).stat().st_size > 0
    pq = pytest.importorskip("pyarrow.parquet")
    assert pq.read_table(out / "designs.parquet").num_rows == 16
    exported = [d for d in r["files"]]
    assert "designs.csv" in exported
    # the exported design files are valid designs
    import base64
    import json
    import re

    for b64 in re.findall(r'href="data:application/json;base64,([^"]+)"', html)[:3]:
        design_from_dict(json.loads(base64.b64decode(b64)))


def test_same_rows_on_one_core_two_processes_and_a_dask_cluster():
    designs = sample_designs(Problem(), 8, seed=5)
    one = run_samples(designs, 5, 0.665, workers=1)
    two = run_samples(designs, 5, 0.665, workers=2, chunk=3)  # three tasks on two processes
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cl:
        dask_rows = run_samples(designs, 5, 0.665, scheduler=cl.scheduler_address, chunk=3)
    import math

    def same(a, b):
        return all((a[k] == b[k]) or (isinstance(a[k], float) and math.isnan(a[k]) and math.isnan(b[k])) for k in a)

    assert len(one) == len(two) == len(dask_rows) == 8
    assert all(same(a, b) for a, b in zip(one, two))
    assert all(same(a, b) for a, b in zip(one, dask_rows))


def test_explore_command(tmp_path, capsys):
    import json

    from ppsa_designer.cli import main

    out = tmp_path / "m"
    code = main(["explore", "--samples", "8", "--seed", "2", "--workers", "1", "--out", str(out), "--json"])
    res = json.loads(capsys.readouterr().out)
    assert code == 0 and res["samples"] == 8 and (out / "summary.html").is_file()
    code = main(["explore", "--samples", "8", "--out", str(out)])  # exists: refuse without --force
    assert code == 2 and "--force" in capsys.readouterr().err
    code = main(["explore", "--samples", "4", "--scheduler", "http://nowhere", "--out", str(tmp_path / "s")])
    assert code == 2 and "--scheduler" in capsys.readouterr().err
    assert not (tmp_path / "s").exists()


def test_a_chunk_gives_the_rows_each_design_gives_alone():
    # evaluate_chunk shares engine runs and physics calls among its designs: the same rows, bit for bit
    import math

    from ppsa_designer.sim import predict
    from ppsa_designer.solver import robustness
    from ppsa_designer.solver.explore import evaluate_chunk, evaluate_design
    from ppsa_designer.solver.optimise import load_problem
    from ppsa_designer.solver.solve import PAPER_SUCCESS_RADIUS

    designs = sample_designs(load_problem(None), 40, 4)
    alone = [evaluate_design(d, 7 + i, 4, PAPER_SUCCESS_RADIUS) for i, d in enumerate(designs)]
    for cache in (predict._cached_model, predict._cached_success_radius, predict._cached_peak):
        cache.cache_clear()
    robustness._SENSITIVITY_CACHE.cache_clear()
    together = evaluate_chunk(designs, 7, 4, PAPER_SUCCESS_RADIUS)
    assert sum(r["feasible"] for r in alone) >= 5  # the Monte Carlo path is exercised
    for a, b in zip(alone, together):
        assert a.keys() == b.keys()
        for k in a:
            same = a[k] == b[k] or (isinstance(a[k], float) and math.isnan(a[k]) and math.isnan(b[k]))
            assert same, (k, a[k], b[k])
