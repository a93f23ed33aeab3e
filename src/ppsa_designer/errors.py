"""Error types that map to the command line's exit codes.

``InputError`` (exit 2): the request is malformed; the message names the field, the value and
what is allowed. ``InfeasibleError`` (exit 3): the request is valid but cannot be met; the
message names the binding constraint and, where there is one, the nearest feasible request
(``nearest``) and the hard limit behind it (``limit``: for a design at a reach probability, the
nominal limit, of which the nearest target at that probability is a fraction).
"""

from __future__ import annotations

#: Longest value text an error message prints; longer values are cut with an ellipsis.
MAX_SHOWN_CHARS = 80


def printable(text: object) -> str:
    """``text`` with every non-printable character (control, NUL, bidirectional override, lone
    surrogate, line break) written as a backslash escape, so a message stays one honest line."""
    text = str(text)
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() else (repr(c)[1:-1] if c not in "'\"" else c) for c in text)


def compact(value: object) -> str:
    """A value as an error message shows it: numbers to 6 significant digits when long, text escaped
    (control, bidirectional and other non-printable characters as \\x.. or \\u.... escapes) and cut."""
    if isinstance(value, bool) or value is None:
        return repr(value)
    if isinstance(value, int):
        text = (
            repr(value) if abs(value) < 10**15 else f"{float(value):.6g}" if abs(value) < 10**308 else "a huge integer"
        )
        return text
    if isinstance(value, float):
        text = repr(value)
        return text if len(text) <= 17 else f"{value:.6g}"
    text = repr(value)
    if len(text) > MAX_SHOWN_CHARS:
        text = text[: MAX_SHOWN_CHARS - 3] + "..."
    return text


class PPSAError(Exception):
    """Base class of the errors the command line turns into a message and an exit code."""

    exit_code = 1


class InputError(PPSAError, ValueError):
    """Bad input: a field with a value outside what is allowed (exit code 2)."""

    exit_code = 2

    def __init__(self, field: str, value: object, allowed: str, *, where: str | None = None):
        self.field = field
        self.value = value
        self.allowed = allowed
        self.where = where
        prefix = f"{printable(where)}: " if where else ""
        super().__init__(f"{prefix}{printable(field)} = {compact(value)}: {printable(allowed)}")


class InfeasibleError(PPSAError):
    """A valid request that cannot be met (exit code 3)."""

    exit_code = 3

    def __init__(self, message: str, *, constraint: str | None = None, nearest: object = None, limit: object = None):
        self.constraint = constraint
        self.nearest = nearest
        self.limit = nearest if limit is None else limit
        super().__init__(message)


__all__ = ["InfeasibleError", "InputError", "PPSAError"]
