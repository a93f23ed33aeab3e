"""Fuzz: design JSON files (check, export) keep the contract of tests/fuzzkit.py."""

from __future__ import annotations

import json

from hypothesis import given
from hypothesis import strategies as st

from fuzzkit import budget, deep, names, run_cli, value, workdir
from ppsa_designer.model.design import FIELDS, paper_design

PAPER = paper_design().to_dict()
KEYS = [f.name for f in FIELDS] + ["name", "schema"]


@st.composite
def design_text(draw) -> str:
    d = dict(PAPER)
    for _ in range(draw(st.integers(0, 3))):
        op = draw(st.sampled_from(["set", "set", "drop", "extra", "name"]))
        key = draw(st.sampled_from(KEYS))
        if op == "set":
            d[key] = draw(value())
        elif op == "drop":
            d.pop(key, None)
        elif op == "extra":
            d[draw(st.text(min_size=1, max_size=6))] = draw(value())
        else:
            d["name"] = draw(names())
    text = json.dumps(d, allow_nan=True)
    raw = draw(st.sampled_from(["none"] * 6 + ["dup", "deep", "bigint", "truncate", "nan", "array", "bom"]))
    if raw == "dup":
        text = text[:-1] + ', "pouch_length_m": 0.045}'
    elif raw == "deep":
        text = text[:-1] + ', "x": ' + deep(draw(st.sampled_from([40, 100_000]))) + "}"
    elif raw == "bigint":
        text = text.replace('"pouches_per_ppsa": 5', '"pouches_per_ppsa": ' + "9" * 5000)
    elif raw == "truncate":
        text = text[: draw(st.integers(0, len(text) - 1))]
    elif raw == "nan":
        text = text.replace("0.045", "NaN", 1)
    elif raw == "array":
        text = "[" + text + "]"
    elif raw == "bom":
        text = "\ufeff" + text
    return text


@budget(80)
@given(text=design_text(), command=st.sampled_from(["check"] * 15 + ["export"]))
def test_fuzz_design_file(text, command):
    with workdir() as wd:
        (wd / "d.json").write_text(text, encoding="utf-8", errors="surrogatepass")
        argv = [command, "d.json"] + (["--out", "fab"] if command == "export" else [])
        run_cli("design-json", argv, wd)
