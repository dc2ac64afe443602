"""Type checks of the public API's arguments: a wrong type is an ``InputError`` naming the
argument, the value given and what is allowed, before any work (never an ``AttributeError``
from deep inside, and never a silent default for an argument that was given).

``design(value)`` accepts a ``Design``; ``designs(value)`` a Design or a list/tuple of them; the
checks that know no design (``instance``, ``sequence_of``, ``changes``, ``values``, ``path``,
``mapping_or_none``) live in ``argcheck``, below the design module, and are re-exported here.
"""

from __future__ import annotations

from typing import Any

from .argcheck import changes, instance, mapping_or_none, path, sequence_of, shown, values
from .design import Design
from .errors import InputError, Problem

__all__ = ["changes", "design", "designs", "instance", "mapping_or_none", "path", "sequence_of", "shown", "values"]


def design(value: Any, name: str = "design") -> Any:
    """``value`` if it is a ``Design``; else an ``InputError`` saying how to get one."""
    if isinstance(value, Design):
        return value
    hint = " (a name or path: webgear.load_design(...))" if isinstance(value, str) else ""
    raise InputError(Problem(name, shown(value), f"must be a webgear Design{hint}"))


def designs(value: Any, name: str = "design") -> Any:
    """A Design, or a list/tuple whose every element is one (the index names a bad element)."""
    if isinstance(value, (list, tuple)):
        bad = [Problem(f"{name}[{i}]", shown(v), "must be a webgear Design")
               for i, v in enumerate(value) if not _is_design(v)]
        if bad:
            raise InputError(bad)
        return value
    return design(value, name)


def _is_design(value: Any) -> bool:
    return isinstance(value, Design)
