"""The physics fingerprint: which physics made a dataset, so a model learned from it can tell.

A learned model of the full dynamic model (``webgear.surrogates.response``) is only as good as the
physics its data came from. Two things can make that data stale:

* the *settings* of the evaluator: the base design (by name and by the digest of its TOML
  text), the bearing model and its loader, every ``ModelOptions`` and ``SolverSettings`` field,
  resolved to explicit values by ``webgear.physics.datagen.response.resolve_settings`` (a field added
  later with a default changes the resolved table, hence the fingerprint); and
* the *code* of the physics: a change that alters what ``dynamics.full`` returns for the same
  inputs (a corrected equation, a new excitation term, a retrained bundled bearing surrogate)
  changes nothing in the settings. ``PHYSICS_MODEL_VERSION`` is bumped by hand with such a
  change (the rule: if a golden dynamics value moves, bump it), and is part of the fingerprint.

``physics_fingerprint(settings)`` is the first 16 hex digits of the SHA-256 of the canonical
JSON of both. ``current_fingerprint(settings)`` re-resolves stored settings with the physics
installed now, which is what a model checks itself against when it is loaded.
"""

from __future__ import annotations

import hashlib
import json
from typing import Any, Mapping

PHYSICS_MODEL_VERSION = 2
"""Bump when a physics change alters any ``dynamics.full`` output for the same inputs and settings."""


def physics_fingerprint(resolved: Mapping[str, Any], version: int | None = None) -> str:
    """Fingerprint of resolved ``dynamics.full`` settings under physics model ``version``
    (default: the installed ``PHYSICS_MODEL_VERSION``)."""
    from .plugins import package_relative
    version = PHYSICS_MODEL_VERSION if version is None else version
    if isinstance(resolved.get("bearing_loader"), str):   # the loader's module, not where webgear is installed
        resolved = {**resolved, "bearing_loader": package_relative(resolved["bearing_loader"])}
    text = json.dumps({"physics_model_version": int(version), "settings": resolved}, sort_keys=True,
                      default=str, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def current_fingerprint(settings: Mapping[str, Any]) -> tuple[str, dict[str, Any]]:
    """The fingerprint the installed physics gives stored ``settings`` (and the resolved table).

    The stored base-design digest is left out before resolving (a changed base design would
    otherwise be an error here); it comes back as the digest of the base design installed now,
    so an edited shipped design changes the fingerprint. Raises ``InputError`` when the stored
    settings are no longer valid settings (a field was removed).
    """
    from .datagen.response import resolve_settings
    plain = {k: v for k, v in settings.items() if k != "base_design_digest"}
    resolved = resolve_settings(plain)[0]
    return physics_fingerprint(resolved), resolved
