"""Response-surrogate model files: weights plus everything needed to trust them (the file layer,
below the model classes: ``response_io`` is the entry that loads either tier).

One ``torch.save`` file (read back with ``weights_only=True``: tensors and plain data, no code
is unpickled) holding the ensembles' stacked weights (regression and classifier; the harmonic
tier's trusted regression beside them) and a JSON text with: the dataset's
space, the base design (its name, its digest ``design_digest`` and its full TOML text, so a
model of a user's base design loads anywhere), the slim dataset manifest, the output
transforms and std calibration, the hyperparameters and training summary, the webgear version,
the quality record, and the **physics fingerprint** (``webgear.physics.fingerprint``) of the settings
that made the data.

On loading, the fingerprint is recomputed from the stored settings with the physics installed
now, and the base design's digest is compared with the shipped design of that name: a model
made by other physics is refused with an ``InputError`` saying what differs, or loaded with a
``PhysicsMismatchWarning`` when ``on_mismatch="warn"``.
"""

from __future__ import annotations

import os
import tomllib
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import torch

from webgear.physics import __version__
from webgear.physics.datagen.response import design_digest
from webgear.physics.errors import InputError, Problem
from webgear.physics import fingerprint as fp
from webgear.physics.fingerprint import current_fingerprint, physics_fingerprint
from webgear.physics.space import DesignSpace

from .checkpoint import read_blob, write_blob
from .response_net import NumpyEnsemble, ResponseTransform

FORMAT = "webgear-response/1"


class PhysicsMismatchWarning(UserWarning):
    """A response model made by other physics than the installed one was loaded anyway."""


def slim_manifest(manifest: dict[str, Any]) -> dict[str, Any]:
    """The manifest without its per-run log and column table (checkpoints stay small)."""
    return {k: v for k, v in manifest.items() if k not in ("runs", "failures", "columns")}


def fingerprint_of(manifest: dict[str, Any]) -> str | None:
    """The physics fingerprint of a dataset manifest: its resolved settings under the physics
    model version the manifest records (datasets made before it was recorded: the installed one)."""
    settings = (manifest.get("evaluator") or {}).get("settings")
    return physics_fingerprint(settings, manifest.get("physics_model_version")) if settings else None


def save_response(model: Any, path: str | os.PathLike[str], overwrite: bool = False) -> Path:
    """Write a fitted response surrogate (either tier) to ``path``: its networks' weights and the JSON record
    (space, base design, transforms, calibration, quality, physics fingerprint); an existing file is replaced
    only with ``overwrite``."""
    p = Path(path)
    if p.exists() and not overwrite:
        raise InputError(Problem("output", str(p), "exists already; pass overwrite (--force) to replace it"))
    manifest = slim_manifest(model.manifest_)
    meta = {"format": FORMAT, "class": type(model).__name__, "webgear_version": __version__,
            "torch_version": torch.__version__,
            "physics_model_version": manifest.get("physics_model_version", fp.PHYSICS_MODEL_VERSION),
            "physics_fingerprint": fingerprint_of(manifest),
            "settings": (manifest.get("evaluator") or {}).get("settings"),
            "space": model.space.to_dict(), "base_design": model.base.meta.name,
            "base_design_digest": design_digest(model.base), "base_design_toml": model.base.to_toml(),
            "params": model.get_params(), "outputs": model.outputs_, "dropped": model.dropped_,
            "transform": model.transform_.to_dict(), "std_scale": np.asarray(model.std_scale_).tolist(),
            "exact_mean": model.exact_mean_.tolist(), "exact_scale": model.exact_scale_.tolist(),
            "statics": model.statics_meta(),
            "train": model.train_info_, "quality": getattr(model, "quality_", {}), "manifest": manifest}
    if hasattr(model, "harmonic_meta"):  # the harmonic tier: the balance's settings and feature scaling
        meta["harmonic"] = model.harmonic_meta()
    state = {}
    nets = {"reg": model.reg_, "cls": model.cls_, **(model.extra_nets() if hasattr(model, "extra_nets") else {})}
    for tag, net in nets.items():
        for i, (w, b) in enumerate(zip(net.weights, net.biases)):
            state[f"{tag}.w{i}"], state[f"{tag}.b{i}"] = torch.from_numpy(w.copy()), torch.from_numpy(b.copy())
    return write_blob(p, FORMAT, meta, state)


def read_response_meta(path: str | os.PathLike[str]) -> tuple[dict[str, Any], dict[str, torch.Tensor]]:
    """(meta, state) of a response model file; a missing, truncated or foreign file is an ``InputError``."""
    return read_blob(path, FORMAT, "must be an existing response model file (webgear train response)",
                     "model (a response surrogate)")


def physics_mismatches(meta: dict[str, Any]) -> list[Problem]:
    """What differs between the physics that made the model's data and the installed one."""
    out: list[Problem] = []
    name, digest = meta["base_design"], meta["base_design_digest"]
    from webgear.physics.design import shipped_design, shipped_designs
    if name in shipped_designs() and design_digest(shipped_design(name)) != digest:
        out.append(Problem("base_design_digest", digest, f"differs from the shipped design '{name}' installed now "
                           f"({design_digest(shipped_design(name))}): the base design changed since training"))
    stored = meta.get("physics_fingerprint")
    if stored is None:
        out.append(Problem("physics_fingerprint", None, "is missing: the model was fitted without a dataset manifest, "
                           "so the physics that made its data is unknown"))
        return out
    try:
        now, _ = current_fingerprint(meta["settings"])
    except InputError as err:
        out.append(Problem("physics_fingerprint", stored, f"cannot be recomputed: the stored settings are not valid "
                           f"settings of the installed physics ({err.problems[0]})"))
        return out
    if now != stored:
        out.append(Problem("physics_fingerprint", stored, f"differs from the installed physics' {now} (physics model "
                           f"version {meta.get('physics_model_version')} then, {fp.PHYSICS_MODEL_VERSION} now, or other "
                           "settings): retrain on data generated with the installed physics"))
    return out


def read_checked(path: Any, on_mismatch: str = "error") -> tuple[dict[str, Any], dict[str, torch.Tensor]]:
    """(meta, state) of a response model file whose physics matches the installed one: a mismatch is
    an ``InputError`` (``on_mismatch="warn"``: a ``PhysicsMismatchWarning``)."""
    from webgear.physics.arguments import path as _path
    if on_mismatch not in ("error", "warn"):
        raise InputError(Problem("on_mismatch", on_mismatch, "must be 'error' or 'warn'"))
    meta, state = read_response_meta(_path(path, "path", "a response model file's path"))
    problems = physics_mismatches(meta)
    if problems and on_mismatch == "error":
        raise InputError(problems, f"model {path} was made by other physics (on_mismatch='warn' loads it anyway)")
    for p in problems:
        warnings.warn(f"model {path}: {p}", PhysicsMismatchWarning, stacklevel=4)
    return meta, state


def restore(cls: type, meta: dict[str, Any], state: dict[str, torch.Tensor], path: Any) -> Any:
    """A fitted model of class ``cls`` (the file's own class) from its file's ``meta`` and ``state``."""
    from webgear.physics.design import Design
    base = Design.from_dict(tomllib.loads(meta["base_design_toml"]), source=f"{path}: base design")
    params = dict(meta["params"])
    for k in ("hidden", "cls_hidden"):
        params[k] = tuple(params[k])
    model = cls(DesignSpace.from_dict(meta["space"]), base, **params)
    nets = {}
    for tag in sorted({k.split(".")[0] for k in state}):
        n = sum(1 for k in state if k.startswith(f"{tag}.w"))
        nets[tag] = NumpyEnsemble([state[f"{tag}.w{i}"].numpy() for i in range(n)],
                                  [state[f"{tag}.b{i}"].numpy() for i in range(n)])
    model.set_nets(nets["reg"], nets["cls"], ResponseTransform.from_dict(meta["transform"]),
                   np.asarray(meta["std_scale"], float), list(meta["outputs"]), list(meta["dropped"]),
                   np.asarray(meta["exact_mean"], float), np.asarray(meta["exact_scale"], float))
    model.set_statics(meta)
    if "harmonic" in meta:
        model.set_harmonic(meta["harmonic"])
        model.set_extra_nets({k: v for k, v in nets.items() if k not in ("reg", "cls")})
    model.manifest_, model.train_info_, model.quality_ = meta["manifest"], meta["train"], meta.get("quality", {})
    model.meta_ = {k: meta[k] for k in ("webgear_version", "physics_model_version", "physics_fingerprint",
                                        "base_design", "base_design_digest")}
    return model
