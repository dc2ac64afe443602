"""Training and checking bearing surrogates on a dataset from ``webgear.physics.datagen``.

``train_bearing`` fits an ``MLPSurrogate`` on the first ``n_train`` successful points of a
bearing dataset (the first points of a stratified Sobol' dataset are themselves a balanced
Sobol' sample, so a prefix is a smaller dataset of the same kind); ``assess_bearing`` measures a
surrogate on a held-out dataset against the targets of ``webgear.surrogates.metrics``;
``learning_curve`` repeats both for several training-set sizes.
"""

from __future__ import annotations

from typing import Any, Callable

import numpy as np
import pandas as pd

from webgear.physics.datagen.store import load_dataset
from webgear.physics.errors import InputError, Problem
from webgear.physics.space import DesignSpace

from .bearing import GROUPS, INPUTS, OUTPUTS, BearingSurrogate
from .metrics import bearing_errors, coverage, summarise
from .model import MLPSurrogate


def bearing_frame(data: Any) -> tuple[pd.DataFrame, dict[str, Any], DesignSpace]:
    """The successful points, the manifest and the design space of a bearing dataset
    (a folder path, or a ``(DataFrame, manifest)`` pair)."""
    df, manifest = load_dataset(data) if not isinstance(data, tuple) else data
    space = DesignSpace.from_dict(manifest["spec"]["variables"])
    missing = [c for c in (*INPUTS, *OUTPUTS) if c not in df.columns]
    if missing:
        raise InputError(Problem("data", manifest.get("name"), f"is not a bearing dataset (no column '{missing[0]}')"))
    ok = df[df["status"] == "ok"].sort_values("point", ignore_index=True)
    return ok, manifest, space


_LIMITS = {"members": (1, 64), "epochs": (1, 100_000), "patience": (1, 100_000), "batch_size": (1, 1_000_000),
           "seed": (0, 2**32 - 1)}
_WHY = {"members": "the members train one after another: 64 take 64 times one, and 5 already give the spread",
        "epochs": "early stopping ends training long before: the defaults stop within 600 epochs",
        "patience": "at most the epochs", "batch_size": "a mini-batch of a million rows is several GB of activations",
        "seed": "numpy's and torch's seeds are 32-bit"}
"""Why each upper bound of ``_LIMITS`` is there (in the refusal)."""


def hyperparameter_problems(params: dict[str, Any], n_train: int | None = None) -> list[Problem]:
    """What is wrong with training hyper-parameters, checked like design values before any data
    is read: integers within their ranges, a finite learning rate in (0, 1], 1-16 hidden layers of
    1-4096 units, a validation fraction in (0, 1). Unknown names are problems too."""
    known = set(_LIMITS) | {"lr", "hidden", "val_fraction", "loss_weights"}
    out = [Problem(k, v, "is not a training parameter; valid: " + ", ".join(sorted(known)))
           for k, v in params.items() if k not in known]
    for k, (lo, hi) in _LIMITS.items():
        v = params.get(k)
        if v is not None and (isinstance(v, bool) or not isinstance(v, (int, np.integer)) or not lo <= v <= hi):
            out.append(Problem(k, v, f"must be an integer in [{lo}, {hi}] ({_WHY[k]})"))
    lr = params.get("lr")
    if lr is not None and (isinstance(lr, bool) or not isinstance(lr, (int, float)) or not np.isfinite(lr)
                           or not 0 < lr <= 1):
        out.append(Problem("lr", lr, "must be a finite learning rate in (0, 1]"))
    hidden = params.get("hidden")
    if hidden is not None:
        widths = list(hidden) if isinstance(hidden, (list, tuple)) else [hidden]
        if not 1 <= len(widths) <= 16 or any(isinstance(h, bool) or not isinstance(h, (int, np.integer))
                                             or not 1 <= h <= 4096 for h in widths):
            out.append(Problem("hidden", hidden, "must be 1 to 16 layer widths, each an integer in [1, 4096]"))
    vf = params.get("val_fraction")
    if vf is not None and not (isinstance(vf, (int, float)) and 0 < vf < 1):
        out.append(Problem("val_fraction", vf, "must be in (0, 1)"))
    if n_train is not None and (isinstance(n_train, bool) or not isinstance(n_train, (int, np.integer)) or n_train < 2):
        out.append(Problem("n_train", n_train, "must be an integer >= 2"))
    return out


def check_hyperparameters(params: dict[str, Any], n_train: int | None = None) -> None:
    """Raise ``InputError`` with every problem of ``hyperparameter_problems``."""
    problems = hyperparameter_problems(params, n_train)
    if problems:
        raise InputError(problems, "training parameters")


def train_bearing(data: Any, n_train: int | None = None, on_epoch: Callable[[int, float], None] | None = None,
                  **params: Any) -> BearingSurrogate:
    """Fit a bearing surrogate on ``data`` (see ``bearing_frame``); ``params`` go to ``MLPSurrogate``
    (checked first by ``check_hyperparameters``)."""
    check_hyperparameters(params, n_train)
    df, manifest, space = bearing_frame(data)
    if n_train is not None:
        if n_train < 2 or n_train > len(df):
            raise InputError(Problem("n_train", n_train, f"must be in [2, {len(df)}] (successful points in the data)"))
        df = df.iloc[:n_train]
    model = MLPSurrogate(space, OUTPUTS, GROUPS, **params)
    model.fit(df, df, manifest=_slim(manifest), on_epoch=on_epoch)
    return BearingSurrogate(model)


def _slim(manifest: dict[str, Any]) -> dict[str, Any]:
    """The manifest without its per-run log, to keep checkpoints small."""
    return {k: v for k, v in manifest.items() if k not in ("runs", "failures", "columns")}


def assess_bearing(surrogate: BearingSurrogate, data: Any) -> dict[str, Any]:
    """Errors (99th percentile, worst, mean) and calibration of ``surrogate`` on ``data``."""
    df, manifest, _ = bearing_frame(data)
    pred: dict[str, np.ndarray] = {}
    std: dict[str, np.ndarray] = {}
    for level, part in df.groupby("cavitation", sort=False):
        r = surrogate.dimensionless(part["ld"].to_numpy(), part["eccentricity"].to_numpy(), str(level))
        cols = _columns(r.sommerfeld, r.attitude_rad, r.K, r.C)
        scols = _columns(r.std["sommerfeld"], r.std["attitude_rad"], r.std["K"], r.std["C"])
        for k in OUTPUTS:
            pred.setdefault(k, np.empty(len(df)))[part.index] = cols[k]
            std.setdefault(k, np.empty(len(df)))[part.index] = scols[k]
    errors = bearing_errors(pred, df)
    summary = summarise(errors)
    cov = coverage(pred, std, df)
    coeff_p99 = max(summary[k]["p99"] for k in OUTPUTS[2:])
    coeff_max = max(summary[k]["max"] for k in OUTPUTS[2:])
    return {"n_test": len(df), "test_data": manifest.get("name"), "errors": summary, "coverage": cov,
            "coefficients_p99": coeff_p99, "coefficients_max": coeff_max,
            "meets_targets": bool(all(s["meets_target"] for s in summary.values()) and 0.90 <= cov["all"] <= 0.99)}


def _columns(S: np.ndarray, phi: np.ndarray, K: np.ndarray, C: np.ndarray) -> dict[str, np.ndarray]:
    out = {"sommerfeld": S, "attitude_rad": phi}
    for i, a in enumerate("xy"):
        for j, b in enumerate("xy"):
            out[f"K{a}{b}"] = K[..., i, j]
            out[f"C{a}{b}"] = C[..., i, j]
    return out


def learning_curve(train: Any, test: Any, sizes: list[int], progress: Callable[[int], None] | None = None,
                   **params: Any) -> list[dict[str, Any]]:
    """Test errors of surrogates trained on the first ``n`` points, for each ``n`` in ``sizes``."""
    check_hyperparameters(params)
    for n in sizes:
        check_hyperparameters({}, n)
    rows = []
    for n in sizes:
        s = train_bearing(train, n_train=n, **params)
        a = assess_bearing(s, test)
        rows.append({"n_train": n, "train_s": s.model.train_info_["train_s"], **a})
        if progress is not None:
            progress(n)
    return rows
