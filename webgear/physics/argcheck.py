"""The plain checks of the public API's arguments, which know no design (``arguments`` adds the
design's own, and re-exports these): a wrong type is an ``InputError`` naming the argument, the
value given and what is allowed, before any work (never an ``AttributeError`` from deep inside,
and never a silent default for an argument that was given). The design module itself uses them,
so they sit below it.

``instance(value, cls, name)`` an object of ``cls`` or None (the default); ``changes(value)``
a mapping of dotted string keys; ``values(value)`` a list, tuple or 1-D array of values (a
string is one value, not a sequence of characters); ``path(value, name)`` a string or
``os.PathLike``.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from .errors import InputError, Problem


_EXPORTED = ("ModelOptions", "SolverSettings")
"""Classes the front door exports that take no required argument (named in a hint)."""


def shown(value: Any) -> Any:
    """The value as a problem shows it: itself for short plain values, else its type."""
    if value is None or isinstance(value, (bool, int, float, str)):
        return value if not isinstance(value, str) or len(value) <= 80 else value[:77] + "..."
    return f"<{type(value).__name__}>"


def instance(value: Any, cls: type, name: str) -> Any:
    """``value`` if it is None (the caller's default) or a ``cls``; else an ``InputError``."""
    if value is None or isinstance(value, cls):
        return value
    hint = f"e.g. webgear.{cls.__name__}()" if cls.__name__ in _EXPORTED else ""
    raise InputError(Problem(name, shown(value), f"must be a {cls.__name__} (or None for the default)", hint=hint))


def sequence_of(value: Any, cls: type, name: str) -> Any:
    """None, one ``cls`` or a list/tuple of them."""
    if isinstance(value, (list, tuple)):
        bad = [Problem(f"{name}[{i}]", shown(v), f"must be a {cls.__name__}")
               for i, v in enumerate(value) if not isinstance(v, cls)]
        if bad:
            raise InputError(bad)
        return value
    return instance(value, cls, name)


def changes(value: Any, name: str = "changes") -> Mapping[str, Any]:
    """A mapping of dotted string keys (``{"ring.material": "peek"}``)."""
    if not isinstance(value, Mapping):
        hint = ' (write {"ring.material": "peek"})' if isinstance(value, str) else ""
        raise InputError(Problem(name, shown(value), f"must be a dict of dotted keys to values{hint}"))
    bad = [Problem(f"{name} key", shown(k), 'must be a dotted key string, e.g. "ring.material"')
           for k in value if not isinstance(k, str) or not k.strip()]
    if bad:
        raise InputError(bad)
    return value


def values(value: Any, name: str = "values") -> list[Any]:
    """A list of values from a list, tuple, range or 1-D array (numpy scalars become Python
    numbers); a string, a mapping or a lone number is refused (a string would be iterated
    character by character)."""
    import numpy as np
    if isinstance(value, np.ndarray):
        if value.ndim != 1:
            raise InputError(Problem(name, f"array of shape {value.shape}", "must be a 1-D sequence of values"))
        return value.tolist()
    if isinstance(value, (list, tuple, range)):
        return [v.item() if isinstance(v, np.generic) else v for v in value]
    hint = " (write [1000.0] for one value)" if isinstance(value, (str, int, float)) else ""
    raise InputError(Problem(name, shown(value), f"must be a list, tuple or 1-D array of values{hint}"))


def path(value: Any, name: str, what: str = "a path") -> Any:
    """``value`` if it is a path (a string or ``os.PathLike``); else an ``InputError``."""
    import os
    if isinstance(value, (str, os.PathLike)) and str(value) != "":
        return value
    raise InputError(Problem(name, shown(value), f"must be {what} (a string or pathlib.Path)"))


def mapping_or_none(value: Any, name: str, what: str) -> Any:
    """None, or a mapping (``what`` says of what)."""
    if value is None or isinstance(value, Mapping):
        return value
    raise InputError(Problem(name, shown(value), f"must be a dict of {what} (or None)"))
