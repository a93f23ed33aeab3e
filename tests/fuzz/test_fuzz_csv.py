"""Fuzz: measurement CSV files of every kind (verify, calibrate) keep the contract of tests/fuzzkit.py."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from fuzzkit import budget, number_text, run_cli, workdir
from ppsa_designer.verify.csvdata import KINDS

COMMAND = {
    "plate": ["calibrate", "plate"],
    "contraction_flux": ["calibrate", "contraction"],
    "force": ["calibrate", "force"],
}
GOOD = {
    "distance_m": ["0.1", "0.2", "0.3", "0.5", "0.8"],
    "curvature_per_m": ["5.1", "5.0", "4.2", "2.0", "0.5"],
    "trial": ["0", "1", "2"],
    "offset_m": ["0.3", "0.59", "0.74"],
    "reached": ["1", "yes", "0"],
    "end_x_m": ["0.1", "-0.2"],
    "end_y_m": ["0.2", "0.3"],
    "contraction": ["0.1", "0.2", "0.25"],
    "flux_w_m2": ["100", "800", "2000"],
    "response_time_s": ["30", "60"],
    "plate_temp_c": ["40", "60", "90"],
    "ambient_c": ["22"],
    "temperature_c": ["30", "50", "80"],
    "force_n": ["1", "3", "5"],
}


def cell(column: str):
    """A good value of the column nine times in ten, else any number text (most files are nearly valid)."""
    good = st.sampled_from(GOOD.get(column, ["1"]))
    return st.integers(0, 9).flatmap(lambda k: good if k else number_text())


@st.composite
def csv_file(draw) -> tuple[str, str]:
    kind = draw(st.sampled_from(sorted(KINDS)))
    k = KINDS[kind]
    cols = list(k.required) + [c for c in k.optional if draw(st.booleans())]
    if draw(st.integers(0, 5)) == 0:
        cols = draw(st.permutations(cols))
    if draw(st.integers(0, 7)) == 0:
        cols = cols + [draw(st.sampled_from(["extra", "distance_m", ""]))]
    n = draw(st.sampled_from([0, 1, 3, 3, 5, 5, 8, 12]))
    rows = [[draw(cell(c)) for c in cols] for _ in range(n)]
    if rows and draw(st.integers(0, 6)) == 0:
        rows[0] = rows[0][:-1]  # a short row
    lines = ["# fuzz"] if draw(st.booleans()) else []
    lines.append(",".join(cols))
    lines += [",".join(r) for r in rows]
    return kind, "\n".join(lines) + ("\n" if draw(st.booleans()) else "")


@budget(120)
@given(f=csv_file(), out=st.sampled_from([None, "res", "data.csv", ".", "/"]))
def test_fuzz_csv_file(f, out):
    kind, text = f
    with workdir() as wd:
        (wd / "data.csv").write_text(text, encoding="utf-8", errors="surrogatepass")
        argv = COMMAND.get(kind, ["verify", "paper"]) + ["data.csv"]
        if out is not None:
            argv += ["--out", out if kind not in COMMAND else out + ".json" if out not in (".", "/") else out]
        run_cli("csv", argv, wd)
        assert (wd / "data.csv").read_text(encoding="utf-8", errors="surrogatepass") == text
