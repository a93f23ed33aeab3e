"""Fuzz: every command's options, with numbers and paths of every kind, keep the contract of tests/fuzzkit.py."""

from __future__ import annotations

import os

from hypothesis import given
from hypothesis import strategies as st

from fuzzkit import budget, number_text, run_cli, workdir

PATHS = ["res", ".", "/", "", "nodir/x", "afile", "dangling", "tooldir", "userdir", "res/../res", "x" * 300]
PLOTS = ["p.png", "p.svg", "p.pdf", "p.txt", "nodir/p.png", "afile", "dangling", "tooldir"]
MODELS = ["physics", "paper", "bogus", ""]
NUMBER_OPTS = {
    "success-radius": ["--lamp-scale", "--ambient-c"],
    "curvature": ["--distance", "--lamp-scale", "--ambient-c"],
    "check": ["--success-radius", "--curvature", "--lamp-scale", "--ambient-c", "--growth-speed"],
    "robustness": ["--samples", "--offset", "--lamp-scale"],
    "simulate": ["--offset", "--growth-speed"],
    "design": [
        "--success-radius",
        "--curvature",
        "--lamp-scale",
        "--ambient-c",
        "--kerf",
        "--samples",
        "--growth-speed",
    ],
    "export": ["--kerf"],
    "reproduce": [],
}
SHEETS = [
    "600x400",
    "1e308x1e308",
    "100000x100000",
    "0x0",
    "10x10",
    "3000x3000",
    "3001x10",
    "axb",
    "600",
    "-1x5",
    "nanxnan",
    "600×400",
]


@st.composite
def command_line(draw) -> list[str]:
    cmd = draw(st.sampled_from(sorted(NUMBER_OPTS)))
    argv = [cmd]
    opts = NUMBER_OPTS[cmd]
    chosen = draw(st.lists(st.sampled_from(opts), unique=True, max_size=len(opts))) if opts else []
    for o in chosen:
        argv += [o, draw(number_text())]
    if cmd in ("success-radius", "curvature", "check", "robustness", "simulate", "design") and draw(st.booleans()):
        argv += ["--model", draw(st.sampled_from(MODELS))]
    if cmd in ("design", "export", "reproduce") and (cmd == "export" or draw(st.booleans())):
        argv += ["--out", draw(st.sampled_from(PATHS))]
    if cmd in ("design", "export"):
        if draw(st.booleans()):
            argv += ["--sheet", draw(st.sampled_from(SHEETS))]
        if draw(st.booleans()):
            argv += ["--page", draw(st.sampled_from(["a4", "letter", "A4", "a3"]))]
    if cmd == "simulate" and draw(st.booleans()):
        argv += ["--plot", draw(st.sampled_from(PLOTS))]
    if cmd in ("design", "export", "reproduce", "simulate") and draw(st.booleans()):
        argv.append("--force")
    if cmd == "curvature" and "--distance" not in chosen:
        argv += ["--distance", "0.3"]
    if draw(st.integers(0, 9)) == 0:
        argv.append(draw(st.sampled_from(["--json", "--bogus", "extra-arg"])))
    return argv


def _fixtures(wd):
    (wd / "afile").write_text("not a folder")
    os.symlink(wd / "nowhere", wd / "dangling")
    (wd / "userdir").mkdir()
    (wd / "userdir" / "notes.txt").write_text("mine")
    (wd / "tooldir").mkdir()
    (wd / "tooldir" / "manifest.json").write_text('{"schema": "ppsa-manifest/1", "files": []}')


@budget(150)
@given(argv=command_line())
def test_fuzz_command_line(argv):
    slow = argv[0] == "design" and not any(a in argv for a in ("--success-radius", "--curvature", "--samples"))
    if slow and "--out" not in argv:
        argv = argv + ["--out", "res"]
    with workdir() as wd:
        _fixtures(wd)
        run_cli("cli-options", argv, wd)
        assert (wd / "userdir" / "notes.txt").read_text() == "mine"
        assert (wd / "afile").read_text() == "not a folder"
