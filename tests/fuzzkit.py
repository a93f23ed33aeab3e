"""Shared parts of the property-based fuzz suite (tests/fuzz/test_fuzz_*.py).

The contract every generated request must keep (issue 12, README "Exit codes and limits"):
exit 0, 2 or 3 only (and 4, ``verify``'s documented FAIL verdict, for ``verify``: its report is
written); no traceback and no RuntimeWarning (overflow, invalid value); on exit 2 or 3
the working folder is exactly as before; whatever the exit, nothing partial is left; each run
within the time limit and the process within the memory limit.

The suite runs the command line in this process (``ppsa_designer.cli.main(argv)``), each example in
a fresh working folder. Hypothesis runs derandomised (a fixed seed) with a fixed example budget per
test (``FUZZ_EXAMPLES`` scales it: 0.5 halves it, 4 runs four times as many); the exit codes seen
are printed at the end of the pytest run (tests/conftest.py).
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import os
import resource
import shutil
import tempfile
import time
import warnings
from collections import Counter, defaultdict
from dataclasses import dataclass
from pathlib import Path

from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

TIME_LIMIT_S = 60.0  # README: any accepted request finishes within about a minute
MEMORY_LIMIT_BYTES = 2 << 30  # README: within 2 GB
STATS: dict[str, Counter] = defaultdict(Counter)
SECONDS: dict[str, float] = defaultdict(float)


def budget(n: int) -> settings:
    """A fixed seed (derandomize) and a fixed number of examples, no deadline (the time limit is ours)."""
    scale = float(os.environ.get("FUZZ_EXAMPLES", "1"))
    return settings(
        max_examples=max(1, int(n * scale)),
        derandomize=True,
        database=None,
        deadline=None,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.filter_too_much],
        print_blob=True,
    )


@dataclass
class Run:
    code: int
    out: str
    err: str
    seconds: float


def _tree(folder: Path) -> set[str]:
    return {p.relative_to(folder).as_posix() for p in folder.rglob("*")}


def run_cli(suite: str, argv: list[str], workdir: Path) -> Run:
    """Run ``ppsa-design argv`` in ``workdir`` and check the contract (module doc)."""
    from ppsa_designer.cli import main

    before = _tree(workdir)
    out, err = io.StringIO(), io.StringIO()
    old = os.getcwd()
    os.chdir(workdir)
    t0 = time.perf_counter()
    try:
        with (
            warnings.catch_warnings(record=True) as caught,
            contextlib.redirect_stdout(out),
            contextlib.redirect_stderr(err),
        ):
            warnings.simplefilter("always")
            code = main(argv)
    finally:
        os.chdir(old)
    dt = time.perf_counter() - t0
    STATS[suite][code] += 1
    SECONDS[suite] += dt
    e = err.getvalue()
    shown = f"argv={argv!r}\nstderr={e[-2000:]!r}"
    allowed = (0, 2, 3, 4) if argv[:1] == ["verify"] else (0, 2, 3)  # 4: verify's FAIL verdict (README)
    assert code in allowed, f"exit {code}\n{shown}"
    assert "Traceback" not in e and "internal error" not in e, shown
    runtime = [str(w.message) for w in caught if issubclass(w.category, RuntimeWarning)]
    assert not runtime, f"RuntimeWarning {runtime[:3]}\n{shown}"
    assert dt < TIME_LIMIT_S, f"{dt:.1f} s\n{shown}"
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    assert peak < MEMORY_LIMIT_BYTES, f"peak {peak / 2**30:.2f} GB\n{shown}"
    after = _tree(workdir)
    partial = sorted(p for p in after if ".partial-" in p)
    assert not partial, f"partial output left: {partial}\n{shown}"
    if code in (2, 3):
        assert after == before, f"exit {code} but the folder changed: {sorted(after ^ before)[:5]}\n{shown}"
        assert e.strip(), f"exit {code} without a message\n{shown}"
        lines = [ln for ln in e.strip().splitlines() if ln.startswith("error:")]
        if lines:  # the tool's own messages (typer's usage errors have their own frame)
            assert len(e.strip().splitlines()) == 1, f"more than one line\n{shown}"
            assert len(lines[0]) < 1500, f"message too long ({len(lines[0])} chars)\n{shown}"
    return Run(code, out.getvalue(), e, dt)


@contextlib.contextmanager
def workdir():
    d = Path(tempfile.mkdtemp(prefix="ppsa-fuzz-"))
    try:
        yield d
    finally:
        shutil.rmtree(d, ignore_errors=True)


# ---------------------------------------------------------------- strategies
EDGE_NUMBERS = [
    0,
    -0.0,
    1,
    -1,
    0.5,
    2,
    3,
    5,
    10,
    100,
    1e3,
    1e5,
    1e-9,
    1e-308,
    5e-324,
    1e16,
    1e300,
    1e308,
    -1e308,
    2**31,
    2**53 + 1,
    2**63 - 1,
    2**63,
    10**30,
    -(10**30),
]


def numbers() -> st.SearchStrategy:
    return st.one_of(
        st.sampled_from(EDGE_NUMBERS),
        st.floats(allow_nan=False, allow_infinity=False),
        st.integers(min_value=-(10**6), max_value=10**6),
        st.floats(min_value=-10, max_value=10, allow_nan=False),
    )


def junk() -> st.SearchStrategy:
    """Values of the wrong kind."""
    return st.one_of(
        st.none(),
        st.booleans(),
        st.text(max_size=8),
        st.just([]),
        st.just({}),
        st.lists(st.integers(), max_size=3),
        st.just("1e308"),
        st.just(float("nan")),
        st.just(float("inf")),
    )


def value() -> st.SearchStrategy:
    return st.one_of(numbers(), numbers(), junk())


NUMBER_TEXT = [
    "nan",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "1e-400",
    "1e400",
    "abc",
    "",
    " ",
    "0x10",
    "1_000",
    "-0",
    "0",
    "1",
    "0.5",
    "3",
    "-3",
    "1e3",
    "99999999999999999999",
    "5" * 5000,
    "\u0661",
    "1,5",
    "2.",
    ".5",
]


def number_text() -> st.SearchStrategy:
    return st.one_of(st.sampled_from(NUMBER_TEXT), st.floats().map(repr), st.integers(-100, 10**9).map(str))


def names() -> st.SearchStrategy:
    """Design names: printable, control characters, NUL, bidirectional overrides, lone surrogates, long."""
    return st.one_of(
        st.text(max_size=20),
        st.sampled_from(["paper", "a\x00b", "x\u202ey", "\ud800", "a\nb", "<b>&amp;</b>", "x" * 200, "", " ", "\t"]),
    )


def toml_value(v) -> str:
    """A Python value as TOML text (inline tables and arrays; non-finite floats as TOML's inf/nan)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, dict):
        return "{" + ", ".join(f"{json.dumps(str(k))} = {toml_value(x)}" for k, x in v.items()) + "}"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    if v is None:
        return '""'
    raise TypeError(type(v))


def toml_document(data: dict) -> str:
    return "".join(f"{json.dumps(str(k))} = {toml_value(v)}\n" for k, v in data.items())


def deep(depth: int, opener: str = "[", closer: str = "]") -> str:
    return opener * depth + closer * depth


def summary() -> list[str]:
    lines = []
    for suite in sorted(STATS):
        c = STATS[suite]
        total = sum(c.values())
        parts = ", ".join(f"exit {k}: {v}" for k, v in sorted(c.items()))
        lines.append(f"{suite:<16} {total:4d} runs in {SECONDS[suite]:6.1f} s ({parts})")
    return lines
