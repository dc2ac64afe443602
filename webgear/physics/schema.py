"""Declarative checks for the frozen dataclasses of a design, and their dict/TOML mapping.

Each field carries metadata: its unit, a check returning what is allowed when the value is
wrong, and a one-line doc. ``validate(obj)`` runs the checks in ``__post_init__`` and
raises one ``DesignError`` listing every bad field; ``from_dict`` builds a dataclass tree
from a parsed TOML table, reporting unknown keys (with the nearest valid name), missing
keys and wrong types together with the field checks, so a user sees all mistakes at once.
"""

from __future__ import annotations

import dataclasses
import difflib
import functools
import math
import types
import typing
from dataclasses import MISSING, field
from typing import Any, Callable

from .errors import DesignError, Problem

Check = Callable[[Any], "str | None"]


def spec(unit: str = "-", check: Check | None = None, doc: str = "", default: Any = MISSING,
         default_factory: Any = MISSING) -> Any:
    """A dataclass field with a unit, a check and a doc line."""
    meta = {"unit": unit, "check": check, "doc": doc}
    if default_factory is not MISSING:
        return field(default_factory=default_factory, metadata=meta)
    return field(default=default, metadata=meta)


# --- checks: each returns None when fine, else a phrase saying what is allowed -------------

def positive(v: float) -> str | None:
    """A field check: None when > 0, else the message."""
    return None if v > 0 else "must be > 0"


def nonneg(v: float) -> str | None:
    """A field check: None when >= 0, else the message."""
    return None if v >= 0 else "must be >= 0"


def between(lo: float, hi: float, lo_open: bool = False, hi_open: bool = False) -> Check:
    """A field check for [lo, hi] (either end open with ``lo_open``/``hi_open``)."""
    def _c(v: float) -> str | None:
        ok_lo = v > lo if lo_open else v >= lo
        ok_hi = v < hi if hi_open else v <= hi
        if ok_lo and ok_hi:
            return None
        return f"must be in {'(' if lo_open else '['}{lo}, {hi}{')' if hi_open else ']'}"
    return _c


def within(lo: float, hi: float, why: str, lo_open: bool = False) -> Check:
    """A number in [lo, hi] ((lo, hi] with ``lo_open``): the range the models support, with the
    physical reason ``why`` in the message; ``check.range`` keeps (lo, hi, why) for the docs."""
    def _c(v: float) -> str | None:
        if (v > lo if lo_open else v >= lo) and v <= hi:
            return None
        if lo == 0 and v <= hi:  # the sign alone is wrong
            return "must be > 0" if lo_open else "must be >= 0"
        return f"must be in {'(' if lo_open else '['}{lo:g}, {hi:g}] ({why})"
    _c.range = (lo, hi, why)  # type: ignore[attr-defined]
    return _c


def int_within(lo: int, hi: int, why: str) -> Check:
    """An integer in [lo, hi], with the reason for the upper bound."""
    def _c(v: int) -> str | None:
        return None if lo <= v <= hi else f"must be an integer in [{lo}, {hi}] ({why})"
    _c.range = (lo, hi, why)  # type: ignore[attr-defined]
    return _c


def int_at_least(n: int) -> Check:
    """A field check for an integer >= ``n``."""
    return lambda v: None if v >= n else f"must be an integer >= {n}"


def nonempty(v: str) -> str | None:
    """A field check for a non-blank string."""
    return None if v.strip() else "must not be empty"


# --- types ---------------------------------------------------------------------------------

@functools.lru_cache(maxsize=None)
def type_hints(cls: type) -> types.MappingProxyType:
    """The resolved annotations of a dataclass, read-only and cached: resolving them
    (``typing.get_type_hints``) was a third of the time of building a Design."""
    return types.MappingProxyType(typing.get_type_hints(cls))


def _unwrap_optional(tp: Any) -> tuple[Any, bool]:
    origin = typing.get_origin(tp)
    if origin in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(tp) if a is not type(None)]
        if len(args) == 1:
            return args[0], True
    return tp, False


def _type_problem(name: str, value: Any, tp: Any, unit: str) -> tuple[Any, Problem | None]:
    """Coerce ``value`` to ``tp`` where lossless (int -> float); else a problem."""
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            return value, Problem(name, value, "must be a number", unit)
        value = float(value)
        if not math.isfinite(value):
            return value, Problem(name, value, "must be a finite number", unit)
        return value, None
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            if isinstance(value, float) and value.is_integer():
                return value, Problem(name, value, "must be an integer (write it without a decimal point)", unit)
            return value, Problem(name, value, "must be an integer", unit)
        return value, None
    if tp is str:
        return value, None if isinstance(value, str) else Problem(name, value, "must be a string", unit)
    if tp is bool:
        return value, None if isinstance(value, bool) else Problem(name, value, "must be true or false", unit)
    return value, None


def validate(obj: Any) -> None:
    """Type-check and range-check every field of a dataclass instance (from ``__post_init__``)."""
    problems: list[Problem] = []
    hints = type_hints(type(obj))
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        tp, optional = _unwrap_optional(hints[f.name])
        if value is None and optional:
            continue
        if dataclasses.is_dataclass(tp) or typing.get_origin(tp) is dict or tp is Any:
            continue
        unit = f.metadata.get("unit", "-")
        value2, prob = _type_problem(f.name, value, tp, unit)
        if prob is not None:
            problems.append(prob)
            continue
        if value2 is not value:
            object.__setattr__(obj, f.name, value2)
        chk = f.metadata.get("check")
        if chk is not None:
            msg = chk(value2)
            if msg:
                problems.append(Problem(f.name, value2, msg, unit))
    if problems:
        raise DesignError(problems)


def fail(problems: list[Problem]) -> None:
    """Raise the collected cross-field problems, if any."""
    if problems:
        raise DesignError(problems)


# --- dict mapping --------------------------------------------------------------------------

def _join(path: str, key: str) -> str:
    return f"{path}.{key}" if path else key


def _nearest(key: str, options: list[str]) -> str:
    close = difflib.get_close_matches(key, options, n=1, cutoff=0.5)
    return f"did you mean '{close[0]}'?" if close else "valid keys: " + ", ".join(options)


def from_dict(cls: type, data: Any, path: str, problems: list[Problem], construct: bool = True) -> Any:
    """Build ``cls`` from a TOML table; append every problem found to ``problems``.

    Returns the instance, or ``None`` when anything in this subtree was wrong. With
    ``construct=False`` it returns the checked keyword arguments instead of calling ``cls``
    (so a caller can collect all section problems before the cross-field checks run).
    """
    if not isinstance(data, dict):
        problems.append(Problem(path or "design", data, f"must be a table [{path}]" if path else "must be a table"))
        return None
    hints = type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls)}
    n_before = len(problems)
    for key in data:
        if key not in fields:
            problems.append(Problem(_join(path, key), data[key], "is not a known key",
                                    hint=_nearest(key, list(fields))))
    kwargs: dict[str, Any] = {}
    for name, f in fields.items():
        fpath = _join(path, name)
        if name not in data:
            if f.default is MISSING and f.default_factory is MISSING:
                problems.append(Problem(fpath, "<missing>", f"is required ({f.metadata.get('doc', '')})".replace(" ()", ""),
                                        f.metadata.get("unit", "-")))
            continue
        tp, _ = _unwrap_optional(hints[name])
        value = data[name]
        if dataclasses.is_dataclass(tp):
            value = from_dict(tp, value, fpath, problems)
        elif typing.get_origin(tp) is dict:
            sub = typing.get_args(tp)[1]
            if not isinstance(value, dict):
                problems.append(Problem(fpath, value, f"must be a table of [{fpath}.NAME] tables"))
                continue
            value = {k: from_dict(sub, v, f"{fpath}.{k}", problems) for k, v in value.items()}
        kwargs[name] = value
    if len(problems) > n_before:
        return None
    if not construct:
        return kwargs
    try:
        return cls(**kwargs)
    except DesignError as err:
        problems.extend(err.prefixed(path).problems)
        return None


def to_dict(obj: Any) -> dict[str, Any]:
    """The TOML table of a dataclass tree; ``None`` fields are left out (TOML has no null)."""
    out: dict[str, Any] = {}
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        if f.metadata.get("derived"):
            continue
        if value is None:
            continue
        if dataclasses.is_dataclass(value):
            value = value.to_dict() if hasattr(value, "to_dict") else to_dict(value)
        elif isinstance(value, dict):
            value = {k: (v.to_dict() if hasattr(v, "to_dict") else to_dict(v)) for k, v in value.items()}
        out[f.name] = value
    return out


def field_docs(cls: type) -> list[tuple[str, str, str]]:
    """(name, unit, doc) of every field, for help texts and the README; a field with a supported
    range (``within``) has it, and its reason, at the end of its doc."""
    out = []
    for f in dataclasses.fields(cls):
        doc = f.metadata.get("doc", "")
        rng = getattr(f.metadata.get("check"), "range", None)
        if rng is not None:
            doc += f"; range [{rng[0]:g}, {rng[1]:g}]: {rng[2]}"
        out.append((f.name, f.metadata.get("unit", "-"), doc))
    return out
