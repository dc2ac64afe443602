"""The problem collector the campaign reader checks with.

``Reader`` gathers every ``Problem`` of a campaign file instead of stopping at the first, so that
``webgear.optimize.config`` can raise one ``InputError`` with a line per problem. Each check returns
the checked value, or ``None`` after recording what is wrong, so the reader goes on.
"""

from __future__ import annotations

import difflib
import math
from typing import Any, Iterable, Mapping

from webgear.physics.errors import Problem

UNIT_SUFFIXES = {"_deg": "deg", "_rad": "rad", "_m": "m", "_mm": "mm", "_um": "um", "_Pa": "Pa", "_MPa": "MPa",
                 "_kW": "kW", "_W": "W", "_rpm": "rpm", "_kg": "kg", "_s": "s", "_percent": "%"}


def near(key: str, options: Iterable[str]) -> str:
    """'did you mean ...?' for a misspelt key, or the list of valid ones."""
    opts = sorted(options)
    if not opts:
        return ""
    close = difflib.get_close_matches(key, opts, n=1, cutoff=0.5)
    return f"did you mean '{close[0]}'?" if close else "valid: " + ", ".join(opts)


def _stem(key: str) -> tuple[str, str]:
    for suffix in sorted(UNIT_SUFFIXES, key=len, reverse=True):
        if key.endswith(suffix):
            return key[: -len(suffix)], UNIT_SUFFIXES[suffix]
    return key, ""


def unit_hint(key: str, value: Any, options: Iterable[str]) -> str:
    """A hint for a key written with another unit than the one webgear reads (``max_windup_rad``
    for ``max_windup_deg``), with the value converted where the conversion is plain; '' when
    the key is not such a case. Nothing is converted silently: the key is still refused."""
    stem, unit = _stem(key)
    for opt in options:
        ostem, ounit = _stem(opt)
        if ostem == stem and ounit and ounit != unit:
            text = f"webgear reads it in {ounit}: write {opt}"
            if unit == "rad" and ounit == "deg" and _is_number(value):
                text += f" = {math.degrees(value):.6g}"
            return text
    return ""


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def shown(value: Any) -> Any:
    """A value as a problem line shows it (a table as ``<table>``)."""
    return "<table>" if isinstance(value, Mapping) else value


class Reader:
    """Collects problems; every check records what is wrong and returns ``None`` for it."""

    def __init__(self) -> None:
        self.problems: list[Problem] = []

    def add(self, field: str, value: Any, allowed: str, unit: str = "", hint: str = "") -> None:
        """Record a problem: the key ``field``, the value (a table as ``<table>``), what is allowed, unit,
        hint."""
        self.problems.append(Problem(field, shown(value), allowed, unit, hint))

    def extend(self, problems: Iterable[Problem], prefix: str = "") -> None:
        """Record ``problems``, their fields prefixed with ``prefix`` (unless they already start with it)."""
        for p in problems:
            name = f"{prefix}.{p.field}" if prefix and not p.field.startswith(prefix) else p.field
            self.problems.append(Problem(name, p.value, p.allowed, p.unit, p.hint))

    # --- structure ------------------------------------------------------------------------
    def table(self, parent: Mapping[str, Any], key: str, path: str) -> dict[str, Any]:
        """``parent[key]`` as a table ({} when absent or not a table)."""
        v = parent.get(key, {})
        if not isinstance(v, Mapping):
            self.add(path, v, "must be a table ([" + path + "])")
            return {}
        return dict(v)

    def keys(self, table: Mapping[str, Any], path: str, allowed: Iterable[str]) -> None:
        """Every key of ``table`` is one of ``allowed`` (a did-you-mean or a unit hint if not)."""
        allowed = list(allowed)
        for k, v in table.items():
            if k not in allowed:
                hint = unit_hint(k, v, allowed) or near(k, allowed)
                where = f"[{path}]" if path else "a campaign file"
                self.add(f"{path}.{k}" if path else k, v, f"is not a key of {where}", hint=hint)

    # --- values ---------------------------------------------------------------------------
    def integer(self, v: Any, path: str, minimum: int = 1) -> int | None:
        """An integer (not a bool) >= ``minimum``."""
        if isinstance(v, bool) or not isinstance(v, int) or v < minimum:
            what = "a positive integer" if minimum == 1 else f"an integer >= {minimum}"
            self.add(path, v, f"must be {what}")
            return None
        return v

    def number(self, v: Any, path: str, unit: str = "-", *, gt: float | None = None, ge: float | None = None,
               le: float | None = None, hint: str = "") -> float | None:
        """A finite number (int or float, not a string with a unit) within the given limits."""
        if not _is_number(v):
            extra = f" in {unit}" if unit not in ("", "-") else ""
            self.add(path, v, f"must be a finite number{extra} (no unit in the value: the unit is in the key)",
                     unit if _is_number(v) else "", hint)
            return None
        ok = (gt is None or v > gt) and (ge is None or v >= ge) and (le is None or v <= le)
        if not ok:
            parts = [f"> {gt}" if gt is not None else "", f">= {ge}" if ge is not None else "",
                     f"<= {le}" if le is not None else ""]
            self.add(path, v, "must be " + " and ".join(p for p in parts if p), unit, hint)
            return None
        return float(v)

    def string(self, v: Any, path: str, empty: bool = False) -> str | None:
        """A string, non-empty (not only blanks) unless ``empty``."""
        if not isinstance(v, str) or (not empty and not v.strip()):
            self.add(path, v, "must be a non-empty string" if not empty else "must be a string")
            return None
        return v

    def boolean(self, v: Any, path: str) -> bool | None:
        """``true`` or ``false``."""
        if not isinstance(v, bool):
            self.add(path, v, "must be true or false")
            return None
        return v

    def choice(self, v: Any, path: str, options: Iterable[str], what: str = "") -> str | None:
        """One of ``options`` (a did-you-mean hint if not; ``what`` says what they are)."""
        options = list(options)
        if not isinstance(v, str) or v not in options:
            hint = near(v, options) if isinstance(v, str) else ""
            self.add(path, v, f"must be one of {', '.join(options)}" + (f" ({what})" if what else ""), hint=hint)
            return None
        return v

    def names(self, v: Any, path: str) -> list[str] | None:
        """A list of non-empty strings without repeats."""
        if not isinstance(v, list) or not all(isinstance(x, str) and x for x in v):
            self.add(path, v, "must be a list of names (strings)")
            return None
        dups = sorted({x for x in v if v.count(x) > 1})
        if dups:
            self.add(path, dups[0], "is listed twice")
            return None
        return list(v)
