"""Fuzz: solver config TOML files (design --config) keep the contract of tests/fuzzkit.py."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from fuzzkit import budget, junk, numbers, run_cli, toml_document, value, workdir
from ppsa_designer.model.design import FIELDS

NAMES = [f.name for f in FIELDS] + ["nope"]


@st.composite
def config(draw) -> dict:
    data: dict = {}
    if draw(st.booleans()):
        data["base"] = draw(
            st.one_of(
                st.sampled_from(["paper", "d.json", "../d.json", "nofile.json"]), junk(), st.just(5), st.just(["a"])
            )
        )
    if draw(st.booleans()):
        data["bounds"] = draw(
            st.one_of(
                st.dictionaries(
                    st.sampled_from(NAMES), st.one_of(st.lists(numbers(), min_size=2, max_size=2), value()), max_size=2
                ),
                st.just(5),
                st.just([{"a": 1}]),
                junk(),
            )
        )
    if draw(st.booleans()):
        data["fixed"] = draw(st.one_of(st.dictionaries(st.sampled_from(NAMES), value(), max_size=2), junk()))
    if draw(st.integers(0, 5)) == 0:
        data[draw(st.text(min_size=1, max_size=5))] = draw(value())
    return data


@budget(40)
@given(data=config())
def test_fuzz_config_file(data):
    with workdir() as wd:
        sub = wd / "cfg"
        sub.mkdir()
        (wd / "d.json").write_text('{"secret": "do-not-print"}')
        (sub / "d.json").write_text('{"schema": "ppsa-design/1", "secret": "do-not-print"}')
        (sub / "c.toml").write_text(toml_document(data), encoding="utf-8", errors="surrogatepass")
        r = run_cli("config-toml", ["design", "--config", "cfg/c.toml", "--out", "res"], wd)
        assert "do-not-print" not in r.err
