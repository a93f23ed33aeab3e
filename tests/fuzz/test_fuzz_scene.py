"""Fuzz: scene TOML files (simulate --scene) keep the contract of tests/fuzzkit.py."""

from __future__ import annotations

import json

from hypothesis import given
from hypothesis import strategies as st

from fuzzkit import budget, deep, junk, numbers, run_cli, toml_document, value, workdir
from ppsa_designer.io import limits
from ppsa_designer.model.design import paper_design


def vec():
    return st.one_of(st.lists(numbers(), min_size=2, max_size=2), st.lists(numbers(), max_size=3), junk())


MODELS = [
    "paper-ir",
    "isotropic",
    "greybody",
    "sun",
    "lamp.json",
    "badlamp.json",
    "../lamp.json",
    "/etc/passwd",
    "nofile.json",
    "bad.json",
    "",
]
DESIGNS = ["paper", "paper", "good.json", "d.json", "../d.json", "/etc/hostname", "bad.json", "nofile.json"]


@st.composite
def scene(draw) -> dict:
    def often(good, bad):  # the good value four times in five: most scenes are nearly valid
        return good if draw(st.integers(0, 4)) else draw(bad)

    lamp = {"position_m": often([0.0, 0.0], vec())}
    if draw(st.booleans()):
        lamp["facing"] = often([0.0, -1.0], vec())
    if draw(st.booleans()):
        lamp["model"] = often(
            draw(st.sampled_from(["paper-ir", "isotropic", "lamp.json"])), st.one_of(st.sampled_from(MODELS), junk())
        )
    if draw(st.booleans()):
        lamp["scale"] = often(1.5, value())
    robot = {"base_m": often([0.1, -0.6], vec()), "heading": often([0.0, 1.0], vec()), "length_m": often(0.8, value())}
    if draw(st.booleans()):
        robot["design"] = often(
            draw(st.sampled_from(["paper", "good.json"])), st.one_of(st.sampled_from(DESIGNS), junk())
        )
    data = {
        "lamp": [lamp] * often(1, st.sampled_from([0, 2, limits.MAX_LAMPS + 1])),
        "robot": [robot] * often(1, st.sampled_from([0, 2, 3, limits.MAX_ROBOTS + 1])),
    }
    if draw(st.booleans()):
        data["target"] = {"center_m": often([0.0, -0.15], vec()), "size_m": often([0.6, 0.3], vec())}
    if draw(st.booleans()):
        obs = draw(
            st.one_of(
                st.fixed_dictionaries({"center_m": vec(), "radius_m": value()}),
                st.just({"center_m": [0.3, -0.4], "radius_m": 0.05}),
                st.fixed_dictionaries({"polygon_m": st.lists(vec(), max_size=5)}),
                st.just({"polygon_m": [[0.1, -0.3], [0.2, -0.3], [0.2, -0.4]]}),
                st.just({"polygon_m": [[0.0, 0.0]] * (limits.MAX_POLYGON_VERTICES + 1)}),
            )
        )
        data["obstacle"] = [obs] * often(1, st.sampled_from([2, limits.MAX_OBSTACLES + 1]))
    if draw(st.booleans()):
        data["shading"] = draw(st.one_of(st.sampled_from(["paper", "bearing", "x"]), junk()))
    if draw(st.integers(0, 9)) == 0:
        data[draw(st.text(min_size=1, max_size=5))] = draw(value())
    return data


@budget(120)
@given(
    data=scene(),
    raw=st.sampled_from(["none"] * 8 + ["deep", "dupkey", "bigint"]),
    timed=st.sampled_from([False] * 4 + [True]),
)
def test_fuzz_scene_file(data, raw, timed):
    with workdir() as wd:
        sub = wd / "scenes"
        sub.mkdir()
        (wd / "d.json").write_text('{"secret": "do-not-print"}')
        (wd / "lamp.json").write_text('{"secret": "do-not-print"}')
        (sub / "d.json").write_text('{"schema": "ppsa-design/1", "name": "secret-name-x", "pouch_length_m": 7}')
        (sub / "bad.json").write_text('{"secret": "do-not-print", "secret": 2}')
        (sub / "good.json").write_text(paper_design().to_json())
        (sub / "lamp.json").write_text('{"schema": "ppsa-lamp/1", "c1": 100.0, "c2": 0.5}')
        (sub / "badlamp.json").write_text('{"schema": "ppsa-lamp/1", "c1": 1e308, "c2": 1e308}')
        text = toml_document(data)
        if raw == "deep":
            text += "x = " + deep(100_000) + "\n"
        elif raw == "dupkey":
            text += 'shading = "paper"\nshading = "paper"\n'
        elif raw == "bigint":
            text += "y = " + "9" * 5000 + "\n"
        (sub / "s.toml").write_text(text, encoding="utf-8", errors="surrogatepass")
        argv = ["simulate", "--scene", "scenes/s.toml"] + (["--growth-speed", "0.01"] if timed else [])
        r = run_cli("scene-toml", argv, wd)
        assert "do-not-print" not in r.err and "secret-name-x" not in r.err
        assert json.dumps("do-not-print") not in r.out
