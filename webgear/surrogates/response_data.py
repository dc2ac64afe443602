"""The data a response surrogate learns from: a ``dynamics.full`` dataset read back with its
manifest, design space and base design, checked against the installed physics."""

from __future__ import annotations

from typing import Any

import pandas as pd

from webgear.physics.datagen.response import design_digest
from webgear.physics.datagen.store import load_dataset
from webgear.physics.errors import InputError, Problem
from webgear.physics.space import DesignSpace


def response_frame(data: Any) -> tuple[pd.DataFrame, dict[str, Any], DesignSpace, Any]:
    """Points (sorted by ``point``), manifest, space and base design of a ``dynamics.full`` dataset
    (a folder, or a ``(DataFrame, manifest)`` pair)."""
    from webgear.physics.datagen.response import base_design_of
    df, manifest = load_dataset(data) if not isinstance(data, tuple) else data
    ev = manifest.get("evaluator") or {}
    if ev.get("name") != "dynamics.full":
        raise InputError(Problem("data", manifest.get("name"), f"is a '{ev.get('name')}' dataset, not a "
                                 "dynamics.full one (webgear dataset generate datasets/specs/web_design.toml)"))
    settings = ev["settings"]
    base = base_design_of(settings["base_design"])
    if design_digest(base) != settings.get("base_design_digest"):
        raise InputError(Problem("data", manifest.get("name"), f"was made on base design '{settings['base_design']}' "
                                 f"with digest {settings.get('base_design_digest')}, not the installed "
                                 f"{design_digest(base)}: regenerate it with the installed physics"))
    space = DesignSpace.from_dict(manifest["spec"]["variables"])
    return df.sort_values("point", ignore_index=True), manifest, space, base
