"""The Python API: every public name resolves, results' to_dict() is the command's JSON, and a
build folder written from Python is the command's, byte for byte."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

import ppsa_designer as ppsa
from ppsa_designer.cli import main


def cli_json(capsys, *args):
    code = main([str(a) for a in args] + ["--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    return json.loads(out)


def roundtrip(obj):
    """The canonical JSON text of the command line, read back (floats rounded as the CLI does)."""
    from ppsa_designer.io.jsonfmt import dumps

    return json.loads(dumps(obj))


def test_every_public_name_resolves():
    for name in ppsa.__all__:
        assert getattr(ppsa, name) is not None, name
    assert set(ppsa.__all__) <= set(dir(ppsa))
    with pytest.raises(AttributeError):
        ppsa.no_such_name  # noqa: B018


def test_import_is_lazy():
    code = (
        "import sys, ppsa_designer; heavy = [m for m in ('numpy', 'scipy', 'matplotlib', 'typer') "
        "if m in sys.modules]; print(heavy)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_check_matches_the_command(capsys):
    assert roundtrip(ppsa.check("paper").to_dict()) == cli_json(capsys, "check", "paper")


def test_simulate_matches_the_command(capsys):
    r = ppsa.simulate(offset_m=0.45)
    assert roundtrip(r.to_dict()) == cli_json(capsys, "simulate", "--offset", "0.45")
    fig = r.figure(title="hit test")
    assert fig.axes[0].get_title() == "hit test"


def test_robustness_matches_the_command(capsys):
    r = ppsa.robustness("paper", offset_m=0.6, samples=100)
    assert roundtrip(r.to_dict()) == cli_json(capsys, "robustness", "--offset", "0.6", "--samples", "100")
    assert 0.0 <= r.probability_at_design_offset <= 1.0


def test_design_robot_writes_the_commands_build_folder(capsys, tmp_path):
    r = ppsa.design_robot(success_radius=0.6)
    files = r.write(tmp_path / "api")
    cli = cli_json(capsys, "design", "--success-radius", "0.6", "--out", tmp_path / "cli")
    expected = {k: v for k, v in cli.items() if k != "outputs"}
    assert roundtrip(r.to_dict()) == expected
    assert files == cli["outputs"]["files"]
    for name in files:
        assert (tmp_path / "api" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name


def test_errors_are_the_command_lines(tmp_path):
    with pytest.raises(ppsa.InputError) as e:
        ppsa.design_robot(success_radius=-1)
    assert e.value.field == "success_radius" and e.value.exit_code == 2
    with pytest.raises(ppsa.InfeasibleError) as e:
        ppsa.design_robot(success_radius=5.0)
    assert e.value.exit_code == 3
    (tmp_path / "taken").mkdir()
    with pytest.raises(ppsa.InputError):
        ppsa.export("paper", tmp_path / "taken")  # never over an existing folder without force


def test_confidence_nominal_and_progress_reach_the_solver():
    # the paper's robot reaches 0.55 m nominally and at 0.9: no search, the target kept as asked
    seen = []
    r = ppsa.design_robot(success_radius=0.55, confidence=0.9, progress=lambda s, f: seen.append(f))
    assert r.to_dict()["target"]["success_radius_m"] == pytest.approx(0.55)
    assert r.to_dict()["target"]["confidence"] == 0.9
    assert seen and seen[-1] == 1.0 and all(a <= b for a, b in zip(seen, seen[1:]))
    n = ppsa.design_robot(success_radius=0.55, nominal=True)
    assert n.to_dict()["target"]["confidence"] is None
    assert 0.0 <= n.to_dict()["reach_probability"]["estimate"] <= 1.0  # reported even when not asked for
    with pytest.raises(ppsa.InputError) as e:
        ppsa.design_robot(success_radius=0.55, confidence=1.0)
    assert e.value.field == "confidence"


def test_every_module_declares_all_and_its_names_exist():
    import importlib
    import pkgutil

    for info in pkgutil.walk_packages(ppsa.__path__, "ppsa_designer."):
        if info.name.endswith("__main__"):
            continue
        mod = importlib.import_module(info.name)
        assert hasattr(mod, "__all__"), info.name
        missing = [n for n in mod.__all__ if not hasattr(mod, n)]
        assert not missing, (info.name, missing)
