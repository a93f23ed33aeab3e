"""Write examples/notebook.ipynb (unexecuted) from the cells below: the notebook's one source.

    python scripts/make_notebook.py

The tests execute it (tests/test_notebook.py, with nbclient); outputs are not stored, so the file
stays small and diffs stay readable.
"""

from __future__ import annotations

from pathlib import Path

import nbformat

CELLS = [
    (
        "md",
        """# Designing a light-seeking vine robot with `ppsa_designer`

This notebook walks through the Python API: the paper's robot, a design back-solved for a new
target, its robustness to fabrication and set-up tolerances, and the verification of a built
robot against measurements. Every quantity is SI (m, Pa, K, W/m^2); the model and its sources are
in `docs/model.md`, the robot and its semi-empirical model in Deglurkar et al., arXiv:2301.07362.""",
    ),
    (
        "code",
        """%matplotlib inline
import ppsa_designer as ppsa
from ppsa_designer import plots

ppsa.__version__""",
    ),
    (
        "md",
        """## 1. The paper's robot

`paper_design()` is the robot of the paper's Fig. 2: 4.5 cm pouches, 1.5 mL of Novec 7000 each,
a 3.2 cm spine at 12.4 kPa. Its success radius is the largest start offset from the lamp from which
it still reaches the target in the paper's hit test (the paper: reached at 0.59 m, missed at 0.74 m).""",
    ),
    (
        "code",
        """paper = ppsa.paper_design()
r0 = ppsa.success_radius(paper)
print(f"success radius {r0:.3f} m, curvature at 0.3 m {ppsa.curvature(paper, 0.3):.2f} 1/m")
plots.trajectory_figure(paper, radius_m=r0)""",
    ),
    (
        "md",
        """The pouch's steady energy balance (absorbed flux = convection + radiation + conduction to the
spine) sets its temperature; Novec 7000 boils at 34 C.""",
    ),
    (
        "code",
        """for q in (100.0, 161.7, 250.0):
    t = ppsa.pouch_steady_temperature(q, paper)
    print(f"flux {q:5.1f} W/m^2 -> pouch at {t - 273.15:.1f} C")

b = ppsa.pouch_energy_balance(paper, flux=161.7)  # what `ppsa-design pouch` prints
print(
    f"at the sigmoid's midpoint the pouch absorbs {b['absorbed_w']['total']:.3f} W "
    f"(film {b['absorbed_w']['film']:.3f} W, disc {b['absorbed_w']['disc']:.3f} W) and loses as much: "
    f"residual {b['balance_residual']:.0e}"
)""",
    ),
    (
        "md",
        """## 2. A design for a new target

`design_robot` back-solves the least change from the paper's robot that reaches the target,
re-simulates it (within 2 %) and checks every feasibility constraint. Here: a robot whose success
radius is 0.61 m, a little less than the paper's 0.66 m (at the default reach probability of 0.9 the
largest target is about 0.62 m).""",
    ),
    (
        "code",
        """result = ppsa.design_robot(success_radius=0.61)
d = result.design
print(
    f"pouch {d.pouch_length_m * 1e3:.1f} x {d.pouch_width_m * 1e3:.1f} mm, "
    f"spine {d.spine_diameter_m * 1e3:.1f} mm at {d.backbone_pressure_pa / 1e3:.2f} kPa"
)
print({k: round(v, 3) for k, v in result.verified.items()})
[(c["name"], round(c["margin"], 2)) for c in result.constraints]""",
    ),
    ("code", """plots.trajectory_figure(d, radius_m=result.verified["success_radius_m"])"""),
    (
        "md",
        """A target out of reach is refused with the true limit (the command line exits 3 with the same
message):""",
    ),
    (
        "code",
        """try:
    ppsa.design_robot(success_radius=3.0)
except ppsa.InfeasibleError as exc:
    print(exc)""",
    ),
    (
        "md",
        """## 3. Robustness

Built robots differ from the drawing: the Novec fill (10 %), the seal positions (1 mm), the lamp's
output (10 %) and the room (2 K). The Monte Carlo grows every sample in one batch of the hit test.
A design's success radius is where a robot built exactly to it stops reaching, so about half of
the built robots reach from there; the offset reached with 90 % probability is what to promise.""",
    ),
    (
        "code",
        """rob = ppsa.robustness(d, offset_m=result.verified["success_radius_m"], samples=500)
print(
    f"{100 * rob.probability_at_design_offset:.0f} % reach from the design offset; "
    f"90 % reach from up to {rob.offset_90_percent_m:.3f} m"
)
plots.robustness_figure(rob)""",
    ),
    (
        "md",
        """## 4. Verification against measurements

After building, measure the robot as the paper did and compare. The example data here are
synthetic (made from the paper's fits by `scripts/make_example_data.py`, labelled as such): a
curvature-vs-distance test in which the robot bends about 1.3 x more than the model predicts, much
as the paper found (1.4 x).""",
    ),
    (
        "code",
        """from importlib.resources import files

data = files("ppsa_designer.data.examples") / "curvature.csv"
v = ppsa.verify_robot("paper", data)
print("PASS" if v.passed else "FAIL", {k: v.summary[k] for k in ("rmse_per_m", "ratio_measured_to_predicted")})
plots.verification_figure(v)""",
    ),
    (
        "md",
        """The verification's calibration brings the model onto the data; the next prediction (or design)
uses it:""",
    ),
    (
        "code",
        """print(v.calibration.to_dict())
print(f"curvature at 0.3 m, calibrated: {ppsa.curvature(paper, 0.3, calibration=v.calibration):.2f} 1/m")""",
    ),
    (
        "md",
        """## 5. The build folder

`result.write(folder)` writes what `ppsa-design design` writes: cut and seal patterns (DXF, SVG, a
tiled 1:1 PDF), microweldr weld files, the checklist, a 3-D preview and a manifest.""",
    ),
    (
        "code",
        """import tempfile
from pathlib import Path

with tempfile.TemporaryDirectory() as tmp:
    files_written = result.write(Path(tmp) / "robot-0.61")
files_written""",
    ),
]


def build() -> nbformat.NotebookNode:
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nb.metadata["language_info"] = {"name": "python"}
    for i, (kind, text) in enumerate(CELLS):
        cell = nbformat.v4.new_markdown_cell(text) if kind == "md" else nbformat.v4.new_code_cell(text)
        cell["id"] = f"cell-{i:02d}"  # stable ids: the same file on every run
        nb.cells.append(cell)
    return nb


def main() -> None:
    out = Path(__file__).resolve().parent.parent / "examples" / "notebook.ipynb"
    nbformat.write(build(), out)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
