"""Pytest hooks: the fuzz suite's statistics (exit codes per suite) at the end of the run."""

from __future__ import annotations

import sys


def pytest_terminal_summary(terminalreporter):
    kit = sys.modules.get("fuzzkit")
    if kit is None or not kit.STATS:
        return
    terminalreporter.section("fuzz statistics (tests/fuzz/test_fuzz_*.py)")
    for line in kit.summary():
        terminalreporter.write_line(line)
