"""Surrogate checkpoints: the weights plus everything needed to use them correctly.

A checkpoint is one ``torch.save`` file holding the ensemble's weights and a JSON text with the
design space, the output transforms and scalers, the calibration of the uncertainty, the
hyperparameters, the training summary and the manifest of the dataset it was trained on. It is
read with ``weights_only=True`` (tensors and plain data only, no code is unpickled) and loading
refuses a model whose design space differs from the one the caller expects.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import numpy as np
import torch

from webgear.physics import __version__
from webgear.physics.fileio import atomic_output
from webgear.physics.errors import InputError, Problem

FORMAT = "webgear-surrogate/1"


def save_checkpoint(model: Any, path: str | os.PathLike[str], overwrite: bool = False) -> Path:
    """Write ``model`` (an ``MLPSurrogate``) to ``path``: its weights and the JSON record of its space,
    transforms, calibration, parameters, training and dataset; an existing file is replaced only with
    ``overwrite``."""
    p = Path(path)
    if p.exists() and not overwrite:
        raise InputError(Problem("output", str(p), "exists already; pass overwrite (--force) to replace it"))
    meta = {"format": FORMAT, "class": type(model).__name__, "webgear_version": __version__,
            "torch_version": torch.__version__, "space": model.space.to_dict(), "params": model.get_params(),
            "outputs": model.outputs_, "groups": model.groups or {}, "transform": model.transform_.to_dict(),
            "std_scale": np.asarray(model.std_scale_).tolist(), "train": model.train_info_,
            "manifest": model.manifest_}
    return write_blob(p, FORMAT, meta, model.net_.state_dict())


def write_blob(path: Path, fmt: str, meta: dict[str, Any], state: dict[str, torch.Tensor]) -> Path:
    """A model file: ``fmt``, the JSON ``meta`` and the tensors ``state``, written atomically."""
    blob = {"format": fmt, "meta": json.dumps(meta, default=str), "state": state}
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_output(path, overwrite=True) as tmp:
        torch.save(blob, tmp)
    return path


def read_blob(path: str | os.PathLike[str], fmt: str, missing: str, kind: str
              ) -> tuple[dict[str, Any], dict[str, torch.Tensor]]:
    """(meta, state) of a model file of format ``fmt`` (tensors only: ``weights_only``); a missing,
    truncated or foreign file is an ``InputError`` (``missing`` / ``kind`` say what was expected)."""
    p = Path(path)
    if not p.is_file():
        raise InputError(Problem("model", str(p), missing))
    try:
        blob = torch.load(p, map_location="cpu", weights_only=True)
    except Exception as err:  # a truncated or foreign file: say what it is not
        raise InputError(Problem("model", str(p), f"is not a webgear model file ({type(err).__name__})")) from None
    if not isinstance(blob, dict) or blob.get("format") != fmt:
        raise InputError(Problem("model", str(p), f"is not a {fmt} {kind}"))
    try:
        meta = json.loads(blob["meta"])
        state = blob["state"]
    except (KeyError, TypeError, ValueError) as err:  # the record inside the file is damaged
        raise InputError(Problem("model", str(p), f"is damaged: its record cannot be read ({type(err).__name__}); "
                                 "train the model again")) from None
    if not isinstance(meta, dict) or not isinstance(state, dict):
        raise InputError(Problem("model", str(p), "is damaged: its record is not a model's; train the model again"))
    return meta, state


def read_meta(path: str | os.PathLike[str]) -> tuple[dict[str, Any], dict[str, torch.Tensor]]:
    """(meta, state) of a bearing-surrogate checkpoint file; a missing, truncated or foreign file is an
    ``InputError``."""
    return read_blob(path, FORMAT, "must be an existing model file", "checkpoint")
