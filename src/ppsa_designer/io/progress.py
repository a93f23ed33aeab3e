"""Progress of a long job (a back-solve, a Monte Carlo, a build folder), reported to a hook.

A hook is any callable ``hook(stage, fraction)``: ``stage`` is a sentence a user understands
("optimising: start 2 of 3, step 4 of at most 10"), ``fraction`` the part of the *whole* job done,
from 0 to 1, never falling, 1.0 once at the end. The library's long functions take it as their
``progress`` keyword (``run_design``, ``design_and_verify``, ``design_for_goal``, ``optimise``,
``reach_probability``, ``robustness``, ``build_design_folder``, ``write_fabrication``); the web
page's jobs send each call to the page, a Python user may print them.

A hook only watches: the same request gives byte-identical files with and without one. A hook may
raise to stop the job (the exception propagates); a build folder is written whole or not at all, so
a stopped job leaves none.

A function that runs a part of a larger job gets :meth:`Stages.part` of its caller's stages: its
own fractions 0..1 land on its share of the whole.

>>> seen = []
>>> job = Stages(lambda s, f: seen.append((s, round(f, 3))))
>>> job("starting", 0.0)
>>> half = job.part(0.5, 1.0, "verifying: ")
>>> half("Monte Carlo", 0.5)
>>> seen
[('starting', 0.0), ('verifying: Monte Carlo', 0.75)]
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TypeAlias

#: ``hook(stage, fraction)`` (module docstring).
ProgressHook: TypeAlias = Callable[[str, float], None]


class Stages:
    """A hook (or none) and the share ``lo..hi`` of the whole job the caller's fractions 0..1 map onto.

    Calling it with (stage, fraction) calls the hook with the fraction mapped onto the share and
    clipped to it; with no hook it does nothing, so callers need no ``if``."""

    __slots__ = ("hook", "hi", "lo", "prefix")

    def __init__(self, hook: ProgressHook | None, lo: float = 0.0, hi: float = 1.0, prefix: str = ""):
        self.hook = hook
        self.lo = lo
        self.hi = hi
        self.prefix = prefix

    @classmethod
    def of(cls, progress: ProgressHook | Stages | None) -> Stages:
        """The stages of a ``progress`` keyword: a Stages as it is, a plain hook (or None) over 0..1."""
        return progress if isinstance(progress, Stages) else cls(progress)

    def __bool__(self) -> bool:
        return self.hook is not None

    def __call__(self, stage: str, fraction: float) -> None:
        if self.hook is not None:
            f = min(max(float(fraction), 0.0), 1.0)
            self.hook(self.prefix + stage, self.lo + (self.hi - self.lo) * f)

    def part(self, lo: float, hi: float, prefix: str = "") -> Stages:
        """The stages of a part of this job that runs over ``lo..hi`` of it (fractions of this job)."""
        span = self.hi - self.lo
        return Stages(self.hook, self.lo + span * lo, self.lo + span * hi, self.prefix + prefix)


__all__ = ["ProgressHook", "Stages"]
