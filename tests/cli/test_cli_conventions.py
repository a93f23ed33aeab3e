"""The command line's conventions: --version, python -m, shell completion, key results in text mode."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from importlib.metadata import version
from pathlib import Path

from ppsa_designer import __version__
from ppsa_designer.cli import main

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"


def run(capsys, *args):
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def test_version_comes_from_the_package_metadata(capsys):
    assert __version__ == version("ppsa_designer")
    code, out, _ = run(capsys, "--version")
    assert code == 0 and out.strip() == f"ppsa-design {__version__}"


def test_citation_file_names_this_version():
    text = (ROOT / "CITATION.cff").read_text(encoding="utf-8")
    assert re.search(r"^version: (\S+)$", text, re.M).group(1) == __version__
    assert "arXiv:2301.07362" in text and "Deglurkar" in text


def test_python_dash_m_runs_the_command_line():
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    r = subprocess.run(
        [sys.executable, "-m", "ppsa_designer", "--version"], capture_output=True, text=True, env=env, timeout=60
    )
    assert r.returncode == 0 and r.stdout.strip() == f"ppsa-design {__version__}"


def test_shell_completion_is_offered(capsys):
    code, out, _ = run(capsys, "--help")
    assert code == 0 and "--install-completion" in out and "--show-completion" in out


def test_simulate_text_says_how_far_the_robot_bent(capsys):
    code, out, _ = run(capsys, "simulate", "--scene", EXAMPLES / "sun_1000.toml")
    assert code == 0
    assert "grew its full length" in out and re.search(r"bent \d+ deg to the right", out)  # east: toward the sun
    assert "did not reach" not in out


def test_shell_completion_completes_command_names():
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path), "_PPSA_DESIGN_COMPLETE": "complete_bash",
           "COMP_WORDS": "ppsa-design si", "COMP_CWORD": "1"}  # fmt: skip
    r = subprocess.run([sys.executable, "-m", "ppsa_designer"], capture_output=True, text=True, env=env, timeout=60)
    assert r.returncode == 0 and r.stdout.split() == ["simulate"]


def test_design_shows_a_progress_bar_only_on_a_terminal(monkeypatch, capsys):
    import sys

    from ppsa_designer.cli._common import terminal_progress

    with terminal_progress("designing") as hook:
        assert hook is None  # stderr is not a terminal under pytest: nothing is drawn
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True, raising=False)
    with terminal_progress("designing") as hook:
        assert callable(hook)
        hook("optimising: start 1 of 2 (base design), step 1 of at most 10", 0.25)
        hook("x" * 200, 1.0)  # long stage names are cut, not wrapped
    out = capsys.readouterr()
    assert out.out == ""  # the bar never touches stdout (--json stays clean)
