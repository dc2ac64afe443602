"""Named components that packages downstream of physics provide: a registry of import targets.

Physics never imports ``surrogates`` (the one-way flow of docs/architecture.md). Where a piece of
physics is asked for a learned component by name -- a data-generation spec saying
``bearing = "surrogate"`` -- the name is looked up here, in a table of ``"module:attribute"``
strings that the package providing it registers (``webgear`` registers the bundled bearing
surrogate on import). The target is a plain string, so it travels with a task to a worker
process or a Dask worker, which loads it there; physics holds no reference to the package.
"""

from __future__ import annotations

import importlib
import re
from functools import lru_cache
from typing import Any

from .errors import InputError, Problem

BEARING_MODELS: dict[str, str] = {}
"""Bearing-model name -> ``"module:callable"`` returning a ``BearingModel`` (no arguments)."""

_TARGET = re.compile(r"[A-Za-z_][\w.]*:[A-Za-z_]\w*")

_MOVED = ("physics", "surrogates", "optimize", "reports")
"""The packages that were top-level before they moved under ``webgear``: a target naming one of them
(in a dataset manifest or a model file written before the move) names its module under ``webgear``."""


def canonical_target(target: str) -> str:
    """``target`` with a module of the old top-level layout (``surrogates.bearing:bundled``) named
    where it lives now (``webgear.surrogates.bearing:bundled``); any other target unchanged."""
    head = target.split(".", 1)[0].split(":", 1)[0]
    return f"webgear.{target}" if head in _MOVED else target


def package_relative(target: str) -> str:
    """The form of a target that the physics fingerprint hashes: a module of webgear's own named
    relative to the package (``surrogates.bearing:bundled``). Where the package sits on the import
    path is not physics, so model files and datasets written before the packages moved under
    ``webgear`` keep their fingerprint."""
    target = canonical_target(target)
    return target[len("webgear."):] if target.startswith("webgear.") else target


def register_bearing_model(name: str, target: str) -> None:
    """Make ``name`` resolve to the bearing model built by ``target`` (``"package.module:function"``)."""
    if not _TARGET.fullmatch(target):
        raise InputError(Problem("target", target, "must be 'package.module:function'"))
    BEARING_MODELS[name] = target


def bearing_target(name: str, field: str = "bearing") -> str:
    """The registered target of bearing model ``name``; an ``InputError`` naming what to do if none."""
    if name not in BEARING_MODELS:
        known = ", ".join(sorted(BEARING_MODELS)) or "none registered"
        raise InputError(Problem(field, name, f"is not a registered bearing model ({known}); 'import webgear' "
                                 "registers 'surrogate' (the bundled bearing surrogate), or use 'reynolds'"))
    return BEARING_MODELS[name]


def load_target(target: str) -> Any:
    """Call ``target`` once per process and keep what it returns (a stateless model object)."""
    if not isinstance(target, str) or not _TARGET.fullmatch(target):
        raise InputError(Problem("target", target, "must be 'package.module:function'"))
    return _load(canonical_target(target))


@lru_cache(maxsize=8)
def _load(target: str) -> Any:
    module, attr = target.split(":")
    try:
        fn = getattr(importlib.import_module(module), attr)
    except (ImportError, AttributeError) as err:
        raise InputError(Problem("target", target, f"cannot be loaded ({type(err).__name__}: {err})")) from None
    return fn()
