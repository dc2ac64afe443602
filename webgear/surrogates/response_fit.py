"""Training of the two ensembles of a ``ResponseSurrogate`` (regression and classifier).

Both train on one thread (the result is then independent of the core count, and small
mini-batch products are faster on one thread than on two contended cores; see
``webgear.surrogates.model``), each member with its own initialisation and shuffle from one seeded
generator, early stopping per member on a validation split drawn with the same seed.
"""

from __future__ import annotations

from typing import Any, Callable

import numpy as np
import torch

from webgear.physics.errors import InputError, Problem

from .ensemble import EnsembleMLP, train_ensemble
from .response_net import COVERAGE, NumpyEnsemble, ResponseTransform

N_CLASSES = 3


def _split(n: int, fraction: float, seed: int) -> tuple[np.ndarray, np.ndarray]:
    perm = np.random.default_rng(seed).permutation(n)
    nv = max(1, int(round(n * fraction)))
    if n - nv < 1:
        raise InputError(Problem("val_fraction", fraction, f"must leave at least one training point of {n}"))
    return np.sort(perm[nv:]), np.sort(perm[:nv])


def _train(model: Any, F: np.ndarray, Z: np.ndarray, tr: np.ndarray, val: np.ndarray, hidden: tuple[int, ...],
           seed: int, tag: str, on_epoch: Callable[[str, int, float], None] | None,
           loss: Callable | None = None) -> tuple[EnsembleMLP, Any]:
    gen = torch.Generator().manual_seed(int(seed))
    net = EnsembleMLP(model.members, F.shape[1], hidden, Z.shape[1], gen)
    if model.device == "cuda" and not torch.cuda.is_available():
        raise InputError(Problem("device", "cuda", "is not available on this machine (no CUDA GPU seen by torch); "
                                 "use cpu"))
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        log = train_ensemble(net, F[tr], Z[tr], F[val], Z[val], epochs=model.epochs, batch_size=model.batch_size,
                             lr=model.lr, patience=model.patience, weights=np.ones(Z.shape[1]), generator=gen,
                             on_epoch=None if on_epoch is None else (lambda e, v: on_epoch(tag, e, v)), loss=loss,
                             device=model.device)
    finally:
        torch.set_num_threads(threads)
    return net, log


def calibration_scale(ratio: np.ndarray) -> np.ndarray:
    """Per output, the factor that puts ``COVERAGE`` of the validation errors (``ratio``: error
    over the ensemble spread, rows x outputs) inside 2 std; an output that is exactly reproduced
    (a fraction that is 0 on every point) keeps its spread as it is."""
    scale = np.quantile(ratio, COVERAGE, axis=0) / 2.0
    return np.where(np.isfinite(scale) & (scale > 0), scale, 1.0)


MIN_GROUP_VALIDATION = 20
"""Validation points a calibration group needs for its own factors (else: the overall ones)."""


def fit_regression(model: Any, F: np.ndarray, Y: np.ndarray, on_epoch: Callable | None,
                   groups: np.ndarray | None = None, tag: str = "regression"
                   ) -> tuple[NumpyEnsemble, ResponseTransform, np.ndarray, dict[str, Any]]:
    """The regression ensemble on ok period-1 rows, its transform, its std calibration.
    ``groups`` (an integer per row): the calibration is also made per group, in
    ``info["std_scale_groups"]`` (group -> factors; a group with fewer than
    ``MIN_GROUP_VALIDATION`` validation rows gets the overall ones); ``tag``: the name
    ``on_epoch`` is called with."""
    tr, val = _split(len(F), model.val_fraction, model.seed)
    transform = ResponseTransform.choose(Y[tr], getattr(model, "latent_outputs_", model.outputs_))
    Z = transform.forward(Y)
    net, log = _train(model, F, Z, tr, val, model.hidden, model.seed, tag, on_epoch)
    reg = NumpyEnsemble.from_torch(net)
    Ym = transform.inverse(reg(F[val]))
    mean = transform.project(Ym.mean(axis=0, dtype=np.float64))
    std = Ym.std(axis=0, ddof=1, dtype=np.float64) if Ym.shape[0] > 1 else np.zeros(Ym.shape[1:])
    ratio = np.abs(mean - Y[val]) / np.maximum(std, 1e-300)
    scale = calibration_scale(ratio)
    info: dict[str, Any] = {}
    if groups is not None:
        g = np.asarray(groups)[val]
        info["std_scale_groups"] = {int(k): (calibration_scale(ratio[g == k]) if (g == k).sum() >= MIN_GROUP_VALIDATION
                                             else scale).tolist() for k in np.unique(groups)}
        info["n_val_groups"] = {int(k): int((g == k).sum()) for k in np.unique(groups)}
    info |= {"n_train": int(len(tr)), "n_val": int(len(val)), "epochs_run": log.epochs, "best_epoch": log.best_epoch,
            "best_val_loss": log.best_val_loss, "train_s": log.seconds, "transforms": transform.kinds,
            "std_scale": scale.tolist()}
    return reg, transform, scale, info


def _cross_entropy(pred: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
    """Class-weighted cross-entropy per member; ``target`` is one-hot times the class weight."""
    return -(target * torch.log_softmax(pred, dim=-1)).sum(dim=-1).mean(dim=-1)


def fit_classifier(model: Any, F: np.ndarray, labels: np.ndarray, on_epoch: Callable | None
                   ) -> tuple[NumpyEnsemble, dict[str, Any]]:
    """The 3-class ensemble on every buildable row, class-balanced (a rare class weighs as
    much in the loss as a common one; an absent class weighs nothing)."""
    tr, val = _split(len(F), model.val_fraction, model.seed + 1)
    counts = np.bincount(labels[tr], minlength=N_CLASSES).astype(float)
    present = counts > 0
    # inverse square-root frequency: balanced weights (1/n_k) let 3 failed points of 200 outweigh
    # the rest 70 to 1 and the ensemble then calls a third of the period-1 points failed (dev
    # dataset); the square root keeps a rare class visible without that over-correction
    w = np.where(present, 1.0 / np.sqrt(np.maximum(counts, 1.0)), 0.0)
    w *= len(tr) / float((w * counts).sum())  # mean weight 1 over the training rows
    T = np.eye(N_CLASSES)[labels] * w
    net, log = _train(model, F, T, tr, val, model.cls_hidden, model.seed + 1, "classifier", on_epoch,
                      loss=_cross_entropy)
    info = {"n_train": int(len(tr)), "n_val": int(len(val)), "epochs_run": log.epochs, "best_epoch": log.best_epoch,
            "train_s": log.seconds, "class_weights": w.tolist()}
    return NumpyEnsemble.from_torch(net), info
