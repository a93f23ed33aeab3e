"""The fabrication files of the paper design: read back, measured against the design, golden files.

Regenerate the golden files (after a deliberate change, and review the diff):

    PPSA_UPDATE_GOLDEN=1 /work/venv/bin/pytest tests/fab/test_fab_files.py

Text files (DXF, SVG, checklists) are stored whole in tests/golden/fab/paper/; binary files (PDF,
GLB, STL) by sha256 in tests/golden/fab/paper/sha256.json.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ppsa_designer.fab.writer import write_fabrication
from ppsa_designer.model.design import paper_design
from support import reader

D = paper_design()
GOLDEN = Path(__file__).resolve().parents[1] / "golden" / "fab" / "paper"
TEXT_FILES = (
    "pattern.dxf",
    "pattern.svg",
    "weld.dxf",
    "weld.svg",
    "checklist.md",
    "checklist.html",
    "cut-mylar-1.dxf",
    "cut-mylar-1.svg",
    "cut-absorber-1.dxf",
    "cut-card-1.svg",
)
BINARY_FILES = ("pattern.pdf", "preview.glb", "preview.stl")
#: A fixed performance dict, so the golden checklist shows the performance section.
PERFORMANCE = {
    "success_radius_m": 0.62,
    "curvature_saturation_per_m": 5.3,
    "response_time_s": 95.0,
    "ambient_c": 22.0,
    "lamp_scale": 1.0,
    "quality_check_distance_m": 0.45,
}
TOL_MM = 0.01

WRITE_SCRIPT = """
import sys, json
from pathlib import Path
from ppsa_designer.model.design import paper_design
from ppsa_designer.fab.writer import write_fabrication
write_fabrication(paper_design(), Path(sys.argv[1]), performance=json.loads(sys.argv[2]))
"""


@pytest.fixture(scope="module")
def out(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("fab_paper")
    names = write_fabrication(D, folder, performance=PERFORMANCE)
    assert set(names) >= set(TEXT_FILES + BINARY_FILES)
    if not _has_microweldr():
        assert "weld.gcode" not in names
    return folder


def _has_microweldr() -> bool:
    import importlib.util

    return importlib.util.find_spec("microweldr") is not None


# ---------------------------------------------------------------- DXF read back and measured
@pytest.fixture(scope="module")
def dxf(out):
    import ezdxf

    return ezdxf.readfile(out / "pattern.dxf")


def _rects(doc, layer):
    out = []
    for e in doc.modelspace().query(f'LWPOLYLINE[layer=="{layer}"]'):
        pts = np.array([p[:2] for p in e.get_points()])
        out.append((pts[:, 0].min(), pts[:, 1].min(), pts[:, 0].max(), pts[:, 1].max()))
    return out


def test_dxf_header_layers_and_audit(dxf):
    assert dxf.dxfversion == "AC1024"  # R2010
    assert dxf.header["$INSUNITS"] == 4  # mm
    colours = {layer.dxf.name: layer.dxf.color for layer in dxf.layers}
    # only cuts in cut colours (black 7, blue 5; red 1 is used by none): marks and labels magenta (pen), seals grey
    assert {"CUT": 7, "ABSORBER": 5, "FOLD": 6, "MARK": 6, "SEAL": 9, "TEXT": 6, "SHEET": 8}.items() <= colours.items()
    assert not dxf.layers.get("SEAL").is_on() or dxf.layers.get("SEAL").dxf.plot == 0
    assert not dxf.audit().has_errors


def test_dxf_sheets_strips_pitch_seals_discs(dxf):
    L, W = D.strip_length_m * 1e3, D.strip_width_m * 1e3
    s, pitch = D.seal_width_m * 1e3, D.pouch_length_m * 1e3
    sheets = _rects(dxf, "SHEET")
    assert len(sheets) == 4
    for x0, y0, x1, y1 in sheets:
        assert (x1 - x0, y1 - y0) == pytest.approx((600.0, 400.0), abs=TOL_MM)
    strips = [
        r for r in _rects(dxf, "CUT") if sorted([r[2] - r[0], r[3] - r[1]]) == pytest.approx(sorted([L, W]), abs=TOL_MM)
    ]
    assert len(strips) == 2 * D.ppsas_per_side
    seals = _rects(dxf, "SEAL")
    for x0, y0, x1, y1 in strips:
        along_x = (x1 - x0) > (y1 - y0)
        inside = [
            r
            for r in seals
            if r[0] >= x0 - TOL_MM and r[2] <= x1 + TOL_MM and r[1] >= y0 - TOL_MM and r[3] <= y1 + TOL_MM
        ]
        long_ = [r for r in inside if max(r[2] - r[0], r[3] - r[1]) == pytest.approx(L, abs=TOL_MM)]
        cross = [r for r in inside if r not in long_]
        assert len(long_) == 2 and len(cross) == 2 * (D.pouches_per_ppsa + 1)
        for r in long_ + cross:
            assert min(r[2] - r[0], r[3] - r[1]) == pytest.approx(s, abs=TOL_MM)  # seal band width
        centres = sorted({round(((r[0] + r[2]) / 2 - x0) if along_x else ((r[1] + r[3]) / 2 - y0), 4) for r in cross})
        assert centres[0] == pytest.approx(D.end_margin_m * 1e3, abs=TOL_MM)
        assert np.diff(centres) == pytest.approx([pitch] * D.pouches_per_ppsa, abs=TOL_MM)
        for x in (x0, x1):  # inside a sheet
            assert any(sx0 - TOL_MM <= x <= sx1 + TOL_MM for sx0, _, sx1, _ in sheets)
    discs = list(dxf.modelspace().query('CIRCLE[layer=="ABSORBER"]'))
    assert len(discs) == D.pouch_count
    for c in discs:
        assert 2 * c.dxf.radius == pytest.approx(D.absorber_diameter_m * 1e3, abs=TOL_MM)
    absorber_sheet = sheets[2]
    for c in discs:
        x, y = c.dxf.center.x, c.dxf.center.y
        assert absorber_sheet[0] < x - c.dxf.radius and x + c.dxf.radius < absorber_sheet[2]
        assert absorber_sheet[1] < y - c.dxf.radius and y + c.dxf.radius < absorber_sheet[3]


def test_dxf_reference_square_and_labels(dxf):
    squares = [
        r for r in _rects(dxf, "MARK") if (r[2] - r[0], r[3] - r[1]) == pytest.approx((100.0, 100.0), abs=TOL_MM)
    ]
    assert len(squares) == 1
    texts = [t.dxf.text for t in dxf.modelspace().query("TEXT")]
    assert "100 mm" in texts
    assert "PPSA-L1 0-300 mm" in texts and "PPSA-R6 1500-1800 mm" in texts


def test_dxf_readable_by_gdal(out):
    ogrinfo = reader("ogrinfo", "apt-get install gdal-bin")
    done = subprocess.run([ogrinfo, "-ro", "-al", "-so", str(out / "pattern.dxf")], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    count = int(re.search(r"Feature Count: (\d+)", done.stdout).group(1))
    assert count > 400
    ext = re.search(r"Extent: \(([-\d.]+), ([-\d.]+)\) - \(([-\d.]+), ([-\d.]+)\)", done.stdout)
    assert float(ext.group(3)) == pytest.approx(4 * 600 + 3 * 20, abs=TOL_MM)  # 4 sheets, 20 mm apart


# ---------------------------------------------------------------- SVG
def test_svg_layers_and_size(out):
    import xml.etree.ElementTree as ET

    root = ET.parse(out / "pattern.svg").getroot()
    assert root.get("width") == "2460mm" and root.get("height") == "420mm"
    ns = "{http://www.w3.org/2000/svg}"
    groups = {g.get("id"): g for g in root.findall(f"{ns}g")}
    assert list(groups) == ["CUT", "ABSORBER", "FOLD", "MARK", "SEAL", "TEXT", "SHEET"]
    assert len(groups["ABSORBER"].findall(f"{ns}circle")) == D.pouch_count
    assert {c.get("r") for c in groups["ABSORBER"]} == {"19"}
    assert len(groups["CUT"].findall(f"{ns}polygon")) == 2 * D.ppsas_per_side + 1  # strips + template


# ---------------------------------------------------------------- PDF
def test_pdf_pages_are_a4(out):
    data = (out / "pattern.pdf").read_bytes()
    boxes = re.findall(rb"/MediaBox \[\s*0 0 ([\d.]+) ([\d.]+)\s*\]", data)
    assert boxes and all({round(float(w), 1), round(float(h), 1)} == {595.3, 841.9} for w, h in boxes)
    assert re.findall(rb"/CreationDate \(D:(\d+)", data) in ([], [b"20000101000000"])  # reportlab's invariant date


# ---------------------------------------------------------------- weld files
def test_weld_dxf_layers_follow_microweldr(out):
    import ezdxf

    doc = ezdxf.readfile(out / "weld.dxf")
    assert doc.header["$INSUNITS"] == 4
    layers = {e.dxf.layer for e in doc.modelspace()}
    assert layers == {"weld", "construction_outline", "construction_stops", "construction_registration"}
    # microweldr reads a layer whose name holds one of these words as a light or construction layer,
    # not as a full weld: the weld layer written must contain none of them
    weak = ("frangible", "light", "break", "seal", "weak", "construction", "const", "guide", "reference", "ref")
    weld_layers = {name for name in layers if not name.startswith("construction_")}
    assert weld_layers and not any(w in name.lower() for name in weld_layers for w in weak)
    lines = list(doc.modelspace().query('LINE[layer=="weld"]'))
    # 3 mm bands: two 2 mm passes each; the long seal in 2 parts (300 mm strip, 240 mm of a 250 mm bed)
    assert len(lines) == 2 * (2 + D.pouches_per_ppsa + 1)


def test_weld_svg_sequence(out):
    import xml.etree.ElementTree as ET

    root = ET.parse(out / "weld.svg").getroot()
    els = [e for e in root if e.tag.split("}")[1] in ("line", "polygon")]
    order = sorted(els, key=lambda e: int(re.search(r"(\d+)", e.get("id")).group(1)))
    colour = {"#ff0000": "stop", "#ff00ff": "pipette", "#00a000": "register"}
    kinds = [colour.get(e.get("stroke"), "weld") for e in order]
    assert kinds.count("stop") == kinds.count("pipette") == D.pouches_per_ppsa
    first_stop = kinds.index("stop")
    assert "weld" in kinds[:first_stop] and "stop" not in kinds[:first_stop]  # long and end seal first
    for i, k in enumerate(kinds):
        if k == "stop":
            assert kinds[i + 1] == "pipette" and "weld" in kinds[i + 2 : i + 4]
    assert "1.50 mL (2.10 g) Novec 7000" in order[first_stop + 1].get("data-message")


# ---------------------------------------------------------------- checklist
def test_checklist_quantities(out):
    md = (out / "checklist.md").read_text()
    assert "12 strips of 300 x 90 mm" in md  # paper Fig. 2A: 30 x 9 cm strips
    assert "90.0 mL" in md and "112.5 mL" in md  # 60 pouches x 1.5 mL, + 25 % spare
    assert "60 discs of 38 mm" in md
    assert "72 ties" in md and "10.8 m" in md
    assert "2 s with the Uline" in md
    assert "0.45 m in front of the lamp" in md and "within 124 s" in md  # 95 s predicted, +30 % model uncertainty
    assert "95 s at 0.76 m" in md  # the paper's measured time beside it
    assert md.count("| [ ] |") == D.pouch_count
    html = (out / "checklist.html").read_text()
    assert html.count("&#9744;") == D.pouch_count and "<h1>Fabrication checklist: paper</h1>" in html
    assert not re.search(r"20\d\d-\d\d-\d\d", md + html)  # no dates


# ---------------------------------------------------------------- determinism and goldens
def test_byte_identical_under_different_hash_seeds(out, tmp_path):
    for seed in ("0", "4242"):
        folder = tmp_path / f"seed{seed}"
        folder.mkdir()
        env = {**os.environ, "PYTHONHASHSEED": seed}
        subprocess.run([sys.executable, "-c", WRITE_SCRIPT, str(folder), json.dumps(PERFORMANCE)], check=True, env=env)
        extra = ("weld.gcode",) if _has_microweldr() else ()  # microweldr's own text, our pauses: same bytes too
        for name in TEXT_FILES + BINARY_FILES + extra:
            assert (folder / name).read_bytes() == (out / name).read_bytes(), (seed, name)


def _sha(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_golden_files(out):
    if os.environ.get("PPSA_UPDATE_GOLDEN"):
        GOLDEN.mkdir(parents=True, exist_ok=True)
        for name in TEXT_FILES:
            shutil.copyfile(out / name, GOLDEN / name)
        (GOLDEN / "sha256.json").write_text(json.dumps({n: _sha(out / n) for n in BINARY_FILES}, indent=2) + "\n")
        pytest.skip("golden files regenerated")
    for name in TEXT_FILES:
        assert (out / name).read_bytes() == (GOLDEN / name).read_bytes(), f"{name} differs from its golden file"
    shas = json.loads((GOLDEN / "sha256.json").read_text())
    for name in BINARY_FILES:
        assert _sha(out / name) == shas[name], f"{name} differs from its golden sha256"
