"""The progress hook through the design chain (pipeline.run_design, designer, optimise, reach,
robustness, the build folder): stages a user reads, fractions that rise to 1.0, and no effect on
any result or file."""

from __future__ import annotations

from pathlib import Path

import pytest

from ppsa_designer.model.calibration import IDENTITY
from ppsa_designer.model.design import paper_design
from ppsa_designer.solver import reach
from ppsa_designer.solver.optimise import Goal
from ppsa_designer.solver.pipeline import run_design
from ppsa_designer.solver.robustness import robustness
from ppsa_designer.solver.solve import SolverConfig, Target


class Recorder:
    def __init__(self, stop_at: str | None = None):
        self.calls: list[tuple[str, float]] = []
        self.stop_at = stop_at

    def __call__(self, stage: str, fraction: float) -> None:
        self.calls.append((stage, fraction))
        if self.stop_at is not None and stage.startswith(self.stop_at):
            raise KeyboardInterrupt(stage)

    @property
    def fractions(self) -> list[float]:
        return [f for _, f in self.calls]


def design(out: Path, progress: Recorder | None = None, confidence: float | None = 0.9, samples: int | None = 100):
    # the fastest real request of the solver tests: one start (tests/solver/test_robustness.py); at
    # P = 0.9 a 0.6 m radius takes three optimise-and-check rounds, so every stage is passed
    return run_design(
        Target("success_radius", 0.6),
        SolverConfig(starts=1),
        IDENTITY,
        "physics",
        growth_speed=None,
        confidence=confidence,
        out=out,
        force=False,
        fab_opts={},
        tolerance_samples=samples,
        progress=progress,
    )


def files(folder: Path) -> dict[str, bytes]:
    return {p.relative_to(folder).as_posix(): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def test_run_design_reports_rising_stages_and_writes_the_same_files(tmp_path: Path) -> None:
    rec = Recorder()
    with_hook = design(tmp_path / "hooked", rec)
    without = design(tmp_path / "plain")
    # the hook never changes a result: the same files, byte for byte, and the same answer
    assert files(tmp_path / "hooked") == files(tmp_path / "plain")
    assert with_hook["design"] == without["design"] and with_hook["reach_probability"] == without["reach_probability"]
    # fractions rise, from 0 to 1.0 exactly once, at the very end
    f = rec.fractions
    assert f[0] == 0.0 and f[-1] == 1.0 and f.count(1.0) == 1
    assert all(a <= b for a, b in zip(f, f[1:])), f
    stages = [s for s, _ in rec.calls]
    for expected in (
        "optimising: the base design's spread (design Monte Carlo of 2000 robots)",
        "optimising: start 1 of 1 (base design), step 1 of at most 10",
        "checking round 1: design Monte Carlo of 2000 robots",
        "round 2: optimising: start 1 of 1 (warm start), step 1 of at most 10",
        f"verifying: Monte Carlo of {reach.VERIFY_SAMPLES} robots (drawing their tolerances)",
        "tolerance Monte Carlo of 100 robots: offset 12 of 12",
        "writing the build folder: trajectory.png",
        "writing the build folder: preview.glb, preview.stl",
        "writing the build folder: manifest.json",
    ):
        assert expected in stages, expected
    assert stages[-1] == f"done: {len(without['outputs']['files'])} files in hooked"
    # the order of the parts: search, fresh Monte Carlo, tolerance Monte Carlo, build folder
    first = {
        k: next(i for i, s in enumerate(stages) if s.startswith(k)) for k in ("optimising", "verifying", "tol", "wri")
    }
    assert first["optimising"] < first["verifying"] < first["tol"] < first["wri"]


def test_a_nominal_design_reports_its_one_round(tmp_path: Path) -> None:
    rec = Recorder()
    design(tmp_path / "d", rec, confidence=None, samples=None)
    stages = [s for s, _ in rec.calls]
    assert not [s for s in stages if s.startswith(("checking", "round ", "tolerance"))]
    # the paper's robot already reaches 0.6 m nominally: least change needs no search (optimise.py)
    assert stages[0] == "optimising: the base design already meets the target and every constraint, no search"
    f = rec.fractions
    assert f[0] == 0.0 and f[-1] == 1.0 and all(a <= b for a, b in zip(f, f[1:]))


@pytest.mark.parametrize("stop_at", ["optimising", "writing the build folder: pattern"])
def test_a_raising_hook_leaves_no_folder(tmp_path: Path, stop_at: str) -> None:
    rec = Recorder(stop_at=stop_at)
    with pytest.raises(KeyboardInterrupt):
        design(tmp_path / "out", rec, confidence=None, samples=None)
    assert rec.calls[-1][0].startswith(stop_at)
    # neither the folder nor its hidden partial sibling (the folder is staged, io/outdir.py)
    assert list(tmp_path.iterdir()) == []


def test_robustness_hook_is_called_per_step_and_changes_nothing() -> None:
    d = paper_design()
    rec = Recorder()
    a = robustness(d, None, samples=200, progress=rec)
    b = robustness(d, None, samples=200, progress=False)
    assert a == b
    stages = [s for s, _ in rec.calls]
    assert stages[0] == "tolerance Monte Carlo of 200 robots: drawing their tolerances"
    assert [s for s in stages if " offset " in s] == [
        f"tolerance Monte Carlo of 200 robots: offset {i} of 12" for i in range(1, 13)
    ]
    f = rec.fractions
    assert f[-1] == 1.0 and all(a <= b for a, b in zip(f, f[1:]))


def test_reach_probability_hook_changes_nothing() -> None:
    rec = Recorder()
    goal = Goal("success_radius", 0.6)
    a = reach.reach_probability(paper_design(), goal, samples=500, progress=rec)
    assert a == reach.reach_probability(paper_design(), goal, samples=500)
    assert rec.fractions == [0.0, 0.5, 1.0]
    assert rec.calls[-1][0] == f"verifying: Monte Carlo of 500 robots: {a['estimate']:.1%} reach"
