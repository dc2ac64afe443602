"""Loading a response surrogate of either tier, and the ones shipped with webgear.

The file format (weights, the base design, the quality record and the physics fingerprint checked
on loading) is ``response_file``; this module sits above both model classes, so ``load_response``
gives a file's own class, fast (``ResponseSurrogate``) or harmonic (``HarmonicResponseSurrogate``).
"""

from __future__ import annotations

import os
from typing import Any

from webgear.physics.errors import InputError, Problem

from .response import ResponseSurrogate
from .response_file import (FORMAT, PhysicsMismatchWarning, fingerprint_of, physics_mismatches, read_checked,
                            read_response_meta, restore, save_response, slim_manifest)
from .response_harmonic import HarmonicResponseSurrogate

CLASSES = {"ResponseSurrogate": ResponseSurrogate, "HarmonicResponseSurrogate": HarmonicResponseSurrogate}


def load_response(path: str | os.PathLike[str], on_mismatch: str = "error") -> Any:
    """The response surrogate in the model file ``path``, of the file's own tier; a model made by
    other physics is refused (``on_mismatch="warn"``: loaded with a ``PhysicsMismatchWarning``)."""
    meta, state = read_checked(path, on_mismatch)
    cls = CLASSES.get(meta.get("class"), ResponseSurrogate)
    return restore(cls, meta, state, path)


BUNDLED = "response_located.pt"
BUNDLED_HARMONIC = "response_located_harmonic.pt"
TIERS = {"fast": BUNDLED, "harmonic": BUNDLED_HARMONIC}


def bundled_response(on_mismatch: str = "error", tier: str = "fast") -> Any:
    """A response surrogate shipped with webgear for the located design: ``tier="fast"``
    (``webgear/surrogates/data/response_located.pt``: microseconds a design, for search) or
    ``"harmonic"`` (``response_located_harmonic.pt``: the harmonic balance per design plus the
    networks, tens of milliseconds a design, the accurate one; ``webgear.surrogates.response_harmonic``)."""
    from importlib import resources
    if tier not in TIERS:
        raise InputError(Problem("tier", tier, f"must be one of {sorted(TIERS)}"))
    name = TIERS[tier]
    ref = resources.files("webgear.surrogates") / "data" / name
    if not ref.is_file():
        raise InputError(Problem("model", "bundled" if tier == "fast" else f"bundled-{tier}", f"is not installed "
                                 f"(webgear/surrogates/data/{name} is missing); make one with 'webgear train response "
                                 f"--data DIR --out webgear/surrogates/data/{name}' or pass --model PATH"))
    with resources.as_file(ref) as p:
        return load_response(p, on_mismatch=on_mismatch)


def missed_targets(model: Any) -> list[str]:
    """The accuracy targets the model's training record (``quality_["meets"]``, written by
    ``webgear train response``) says it did not meet, in the record's order; [] when all were met
    or the model carries no record."""
    meets = (getattr(model, "quality_", None) or {}).get("meets") or {}
    return [k for k, ok in meets.items() if not ok]


def missed_targets_line(model: Any, name: str) -> str | None:
    """One warning line naming the missed targets of ``model`` (``name``: how the user called
    it), or None when it met them all."""
    missed = missed_targets(model)
    if not missed:
        return None
    return (f"model {name} did not meet its accuracy targets in training: {', '.join(missed)} (its quality record; "
            "check a design it favours on the full model)")


__all__ = ["BUNDLED", "BUNDLED_HARMONIC", "CLASSES", "FORMAT", "PhysicsMismatchWarning", "TIERS", "bundled_response",
           "fingerprint_of", "load_response", "missed_targets", "missed_targets_line", "physics_mismatches",
           "read_response_meta", "save_response", "slim_manifest"]
