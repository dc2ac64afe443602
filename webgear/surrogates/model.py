"""``MLPSurrogate``: a deep ensemble of torch MLPs with the scikit-learn estimator contract.

``fit(X, Y)`` takes the inputs as a table (DataFrame or dict of arrays) keyed by the design
space's variable names, in physical units, and the outputs as a table with the named output
columns. It scales inputs by the design space, picks output transforms from the data
(``webgear.surrogates.transforms``), holds out a validation split for early stopping, trains the
ensemble, and calibrates the spread of the ensemble on the validation split: the members'
standard deviation is multiplied, per output, by the factor that puts 95 % of the validation
errors inside two standard deviations. ``predict`` is the ensemble mean, ``predict_std`` the
calibrated standard deviation, both in physical units.

Same data, same hyperparameters and same ``seed`` give the same model: training runs on one
thread, so the order of every floating-point reduction is fixed (tested bit for bit on one
machine; another CPU's vector instructions may still round differently).
"""

from __future__ import annotations

import copy
import time
from typing import Any, Callable, Mapping

import numpy as np
import torch

from webgear.physics.errors import InputError, Problem
from webgear.physics.space import DesignSpace

from .checkpoint import read_meta, save_checkpoint
from .ensemble import EnsembleMLP, train_ensemble
from .transforms import InputScaler, OutputTransform, choose_transforms

BLOCK = 256       # rows of every forward pass in prediction (see _members)
COVERAGE = 0.95  # fraction of validation errors inside 2 calibrated standard deviations


def _table(Y: Any, names: list[str], what: str) -> np.ndarray:
    if isinstance(Y, np.ndarray):
        if Y.ndim != 2 or Y.shape[1] != len(names):
            raise InputError(Problem(what, f"array of shape {Y.shape}", f"must have {len(names)} columns"))
        return Y.astype(float)
    missing = [c for c in names if c not in Y]
    if missing:
        raise InputError(Problem(what, missing[0], "is a column the model needs; columns given: "
                                 + ", ".join(map(str, list(Y)))))
    return np.column_stack([np.asarray(Y[c], dtype=float) for c in names])


class MLPSurrogate:
    """Deep ensemble of MLPs on a design space (see the module docstring).

    Parameters
    ----------
    space : DesignSpace
        The inputs; their scaling and the range the model may be queried on.
    outputs : list of str, optional
        Output column names (default: every column of ``Y`` not in the space).
    groups : dict, optional
        Output columns that form one matrix, e.g. ``{"K": ["Kxx", "Kxy", "Kyx", "Kyy"]}``.
    members, hidden, epochs, batch_size, lr, patience, val_fraction, seed
        Ensemble size, hidden layer widths, training length, Adam settings, early-stopping
        patience (epochs), validation fraction and seed.
    loss_weights : dict, optional
        Weight of each latent column in the loss (default 1).
    """

    def __init__(self, space: DesignSpace, outputs: list[str] | None = None, groups: dict | None = None, *,
                 members: int = 5, hidden: tuple[int, ...] = (64, 64, 64), epochs: int = 600, batch_size: int = 128,
                 lr: float = 3e-3, patience: int = 100, val_fraction: float = 0.15, seed: int = 0,
                 loss_weights: Mapping[str, float] | None = None):
        self.space, self.outputs, self.groups = space, outputs, groups
        self.members, self.hidden, self.epochs, self.batch_size = members, tuple(hidden), epochs, batch_size
        self.lr, self.patience, self.val_fraction, self.seed = lr, patience, val_fraction, seed
        self.loss_weights = loss_weights

    def get_params(self) -> dict[str, Any]:
        """The hyperparameters (the scikit-learn contract), as the constructor takes them."""
        return {k: getattr(self, k) for k in ("members", "hidden", "epochs", "batch_size", "lr", "patience",
                                              "val_fraction", "seed")}

    # --- training -----------------------------------------------------------------------
    def _check_params(self, n: int) -> None:
        problems = []
        for k in ("members", "epochs", "batch_size", "patience"):
            v = getattr(self, k)
            if isinstance(v, bool) or not isinstance(v, int) or v < 1:
                problems.append(Problem(k, v, "must be an integer >= 1"))
        if not self.hidden or any(int(h) < 1 for h in self.hidden):
            problems.append(Problem("hidden", self.hidden, "must list positive layer widths"))
        if not 0 < self.val_fraction < 1 or int(n * self.val_fraction) < 1 or n - int(n * self.val_fraction) < 1:
            problems.append(Problem("val_fraction", self.val_fraction,
                                    f"must leave at least one validation and one training point of {n}"))
        if problems:
            raise InputError(problems, "surrogate")

    def fit(self, X: Any, Y: Any, manifest: dict | None = None,
            on_epoch: Callable[[int, float], None] | None = None) -> "MLPSurrogate":
        """Train on inputs ``X`` (columns named by the space) and outputs ``Y``."""
        self.outputs_ = list(self.outputs or [c for c in Y if c not in self.space.names])
        Yv = _table(Y, self.outputs_, "Y")
        n = len(Yv)
        self._check_params(n)
        if not np.all(np.isfinite(Yv)):
            raise InputError(Problem("Y", "non-finite values", "must be finite (drop failed points first)"))
        values = {k: np.asarray(X[k]) for k in self.space.names} if not isinstance(X, np.ndarray) else None
        if values is None:
            raise InputError(Problem("X", "array", "must be a table with the space's variables as columns"))
        self.scaler_ = InputScaler(self.space)
        F = self.scaler_.transform(values)
        rng = np.random.default_rng(self.seed)
        perm = rng.permutation(n)
        nv = int(n * self.val_fraction)
        val, tr = perm[:nv], perm[nv:]
        self.transform_ = choose_transforms(Yv[tr], self.outputs_, self.groups)
        Z = self.transform_.forward(Yv)
        latent = self.transform_.latent_names()
        w = np.array([float((self.loss_weights or {}).get(c, 1.0)) for c in latent])
        gen = torch.Generator().manual_seed(int(self.seed))
        self._net64 = None
        self.net_ = EnsembleMLP(self.members, F.shape[1], self.hidden, Z.shape[1], gen)
        # one thread: the result then does not depend on the machine's core count (reductions
        # split across threads add in another order), and the small matrix products of a
        # mini-batch are up to 10x faster on one thread than on two contended cores (measured)
        threads = torch.get_num_threads()
        torch.set_num_threads(1)
        try:
            log = train_ensemble(self.net_, F[tr], Z[tr], F[val], Z[val], epochs=self.epochs,
                                 batch_size=self.batch_size, lr=self.lr, patience=self.patience, weights=w,
                                 generator=gen, on_epoch=on_epoch)
        finally:
            torch.set_num_threads(threads)
        self.std_scale_ = np.ones(len(self.outputs_))
        mean, std = self._mean_std(F[val])
        ratio = np.abs(mean - Yv[val]) / np.maximum(std, 1e-300)
        self.std_scale_ = np.quantile(ratio, COVERAGE, axis=0) / 2.0
        self.val_rows_ = np.sort(val)  # positions in the training table, for reports
        self.manifest_ = manifest or {}
        self.train_info_ = {"n_train": int(len(tr)), "n_val": int(nv), "epochs_run": log.epochs,
                            "best_epoch": log.best_epoch, "best_val_loss": log.best_val_loss,
                            "train_s": log.seconds, "latent": latent,
                            "fitted": time.strftime("%Y-%m-%dT%H:%M:%S")}
        return self

    # --- prediction ---------------------------------------------------------------------
    def _check_fitted(self) -> None:
        if not hasattr(self, "net_"):
            raise InputError(Problem("surrogate", "unfitted", "must be fitted (fit) or loaded (load) first"))

    def _members(self, F: np.ndarray) -> np.ndarray:
        # Prediction runs in float64 on an exact copy of the float32 weights: the answer is then
        # a smooth function of the inputs to rounding (float32 noise of ~1e-7 in ln S stalls a
        # root find that asks for 1e-8), at ~25 % of the float32 speed.
        # Every forward pass takes exactly BLOCK rows, the last block padded with zero rows, in a
        # tensor of its own, on one thread: the batched products then have one shape, so a row
        # is computed with the same arithmetic alone, in a block's tail or inside a block (BLAS
        # picks its kernels, and the order of a row's sums, from the shape and the threads).
        if getattr(self, "_net64", None) is None:
            self._net64 = copy.deepcopy(self.net_).double()
        Ft = torch.as_tensor(np.asarray(F, dtype=np.float64))
        n = len(Ft)
        if n == 0:
            return np.empty((self.members, 0, len(self.outputs_)))
        threads = torch.get_num_threads()
        torch.set_num_threads(1)
        try:
            with torch.no_grad():
                parts = []
                for i in range(0, n, BLOCK):
                    r = min(BLOCK, n - i)
                    x = torch.zeros(BLOCK, Ft.shape[1], dtype=torch.float64)
                    x[:r] = Ft[i:i + r]
                    parts.append(self._net64(x)[:, :r])
                Z = torch.cat(parts, dim=1)
        finally:
            torch.set_num_threads(threads)
        return self.transform_.inverse(Z.numpy())

    def _mean_std(self, F: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        Ym = self._members(F)
        std = Ym.std(axis=0, ddof=1) if Ym.shape[0] > 1 else np.zeros(Ym.shape[1:])
        return Ym.mean(axis=0), std * self.std_scale_

    def predict_mean_std(self, X: Any) -> tuple[np.ndarray, np.ndarray]:
        """Ensemble mean and calibrated standard deviation, (n, n_outputs) each, physical units."""
        self._check_fitted()
        values = {k: X[k] for k in self.space.names}
        return self._mean_std(self.scaler_.transform(values))

    def predict(self, X: Any) -> np.ndarray:
        """Ensemble mean of every output, (n, len(outputs_)), in the outputs' units."""
        return self.predict_mean_std(X)[0]

    def predict_std(self, X: Any) -> np.ndarray:
        """Calibrated standard deviation of every output, (n, len(outputs_)), in the outputs' units."""
        return self.predict_mean_std(X)[1]

    # --- persistence --------------------------------------------------------------------
    def save(self, path: Any, overwrite: bool = False) -> Any:
        """Write the fitted model to ``path`` (``checkpoint.save_checkpoint``); an existing file is replaced only
        with ``overwrite``."""
        self._check_fitted()
        return save_checkpoint(self, path, overwrite=overwrite)

    @classmethod
    def load(cls, path: Any, space: DesignSpace | None = None) -> "MLPSurrogate":
        """Load a checkpoint; with ``space`` given, refuse a model trained on another space."""
        meta, state = read_meta(path)
        trained = DesignSpace.from_dict(meta["space"])
        if space is not None and trained != space:
            raise InputError(Problem("model", str(path), f"was trained on the design space {trained.to_dict()}, "
                                     f"not on the expected {space.to_dict()}; retrain it on this space"))
        params = dict(meta["params"])
        params["hidden"] = tuple(params["hidden"])
        model = cls(trained, meta["outputs"], meta["groups"] or None, **params)
        transform = OutputTransform.from_dict(meta["transform"])
        model._restore(meta["outputs"], transform, np.asarray(meta["std_scale"], float), meta["manifest"],
                       meta["train"], state, len(transform.latent_names()))
        return model

    def _restore(self, outputs: list[str], transform: OutputTransform, std_scale: np.ndarray,
                 manifest: dict, train_info: dict, state: dict[str, torch.Tensor], n_out: int) -> None:
        self.outputs_, self.transform_, self.std_scale_ = outputs, transform, std_scale
        self.manifest_, self.train_info_ = manifest, train_info
        self.scaler_ = InputScaler(self.space)
        self.net_ = EnsembleMLP(self.members, self.scaler_.n_features, self.hidden, n_out)
        self.net_.load_state_dict(state)
        self._net64 = None
