"""fab.checklist: what the checklist says follows what was written (G-code or not, the bed, the pose)."""

from __future__ import annotations

import numpy as np
import pytest

from ppsa_designer.fab import weld
from ppsa_designer.fab.mesh import PreviewPose
from ppsa_designer.fab.writer import write_fabrication
from ppsa_designer.model.design import paper_design

D = paper_design()


@pytest.fixture
def no_microweldr(monkeypatch):
    monkeypatch.setattr(weld, "microweldr_available", lambda: False)


def test_without_microweldr_it_says_how_to_get_the_gcode(tmp_path, no_microweldr):
    names = write_fabrication(D, tmp_path)
    assert "weld.gcode" not in names and not (tmp_path / "weld.gcode").exists()
    md = (tmp_path / "checklist.md").read_text()
    assert 'pip install "ppsa_designer[weld]"' in md
    assert "| `weld.gcode` |" not in md  # never listed when not written
    assert "Run `weld.gcode`" not in md
    # the pauses listed are the ones weld.svg and weld.dxf carry
    svg = (tmp_path / "weld.svg").read_text()
    for p in weld.weld_plan(D).pauses():
        assert p.message in md
    assert svg.count("data-message=") == len(weld.weld_plan(D).pauses())


def test_a_bed_too_shallow_writes_no_weld_files_and_says_why(tmp_path, no_microweldr):
    names = write_fabrication(D, tmp_path, bed_mm=(250.0, 40.0))
    assert not any(n.startswith("weld.") for n in names)
    md = (tmp_path / "checklist.md").read_text()
    assert "No weld files: the folded strip is 45.0 mm wide" in md  # the paper's 9 cm strip folded (Fig. 2A)
    assert "Pouch 1: slip" not in md


def test_bill_of_materials_and_safety_cover_the_bench(tmp_path, no_microweldr):
    write_fabrication(D, tmp_path)
    md = (tmp_path / "checklist.md").read_text()
    for needle in (
        "Infratech W-7512 SS",
        "regulator",
        "gauge",
        "| Base |",
        "Heat sealer",
        "Laser cutting",
        "nozzle runs at 170 C",
        "Leak check, before any Novec",
        "gain 2.1 g",
        "base end",
    ):
        assert needle in md, needle


def test_tube_covers_the_grown_length(tmp_path, no_microweldr):
    s = np.linspace(0.0, 2.5, 200)  # a robot that grows 2.5 m, beyond the 1.8 m of strips
    pose = PreviewPose(
        path_m=np.column_stack([s, np.zeros_like(s)]), gamma_left=np.zeros(200), gamma_right=np.zeros(200)
    )
    write_fabrication(D, tmp_path, pose=pose)
    md = (tmp_path / "checklist.md").read_text()
    assert "| 2.8 m |" in md  # 2.5 m grown + 0.3 m allowance
    assert "grows up to 2.5 m" in md and "carries no PPSAs" in md


def test_tube_covers_the_hit_test_length(tmp_path, no_microweldr):
    """Issue 11: a design whose strips cover 1.6 m still grows the hit test's 1.8 m (sim.hittest.ROBOT_LENGTH)
    when it misses the target, so its tube is 1.8 m + 0.3 m, not 1.6 m + 0.3 m."""
    d = D.with_changes(ppsas_per_side=5, tail_margin_m=0.046)  # 5 strips of 32.1 cm = 1.605 m
    s = np.linspace(0.0, 1.2, 50)
    pose = PreviewPose(path_m=np.column_stack([s, np.zeros_like(s)]), gamma_left=np.zeros(50), gamma_right=np.zeros(50))
    write_fabrication(d, tmp_path, pose=pose)
    md = (tmp_path / "checklist.md").read_text()
    assert "| 2.1 m |" in md and "grows up to 1.8 m" in md
