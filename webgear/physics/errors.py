"""One exception family for webgear.

Every error a user can cause names the field, the value, the unit and what is allowed.
``InputError`` derives from ``ValueError`` (bad input), ``SolverError`` from
``RuntimeError`` (a computation that did not converge or diverged). The CLI turns any
``WebgearError`` into one line per problem and exit code 2.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Iterable


class WebgearError(Exception):
    """Base of every error webgear raises on purpose."""


@dataclass(frozen=True)
class Problem:
    """One thing wrong with an input: where, what was given, and what is allowed."""

    field: str
    value: Any
    allowed: str
    unit: str = ""
    hint: str = ""

    def __str__(self) -> str:
        unit = f" {self.unit}" if self.unit and self.unit != "-" else ""
        shown = repr(self.value) if isinstance(self.value, str) else f"{self.value}"
        text = f"{self.field} = {shown}{unit}: {self.allowed}"
        if self.hint:
            text += f" ({self.hint})"
        return text


class InputError(WebgearError, ValueError):
    """Bad input: one or more problems, each naming field, value, unit and what is allowed."""

    def __init__(self, problems: Iterable[Problem] | Problem, context: str = ""):
        if isinstance(problems, Problem):
            problems = [problems]
        self.problems: list[Problem] = list(problems)
        self.context = context
        super().__init__(self._text())

    def _text(self) -> str:
        head = f"{self.context}: " if self.context else ""
        if len(self.problems) == 1:
            return head + str(self.problems[0])
        lines = [f"{head}{len(self.problems)} problems"]
        lines += [f"  - {p}" for p in self.problems]
        return "\n".join(lines)

    def prefixed(self, prefix: str) -> "InputError":
        """The same problems (same class) with ``prefix.`` in front of every field name."""
        return type(self)(
            [Problem(f"{prefix}.{p.field}", p.value, p.allowed, p.unit, p.hint) for p in self.problems],
            self.context,
        )


class DesignError(InputError):
    """A design file or design object that is not a valid design."""


class SolverError(WebgearError, RuntimeError):
    """A computation that failed to converge or diverged; says how far it got."""


def check(condition: bool, field: str, value: Any, allowed: str, unit: str = "") -> None:
    """Raise ``InputError`` for one problem unless ``condition`` holds."""
    if not condition:
        raise InputError(Problem(field, value, allowed, unit))
