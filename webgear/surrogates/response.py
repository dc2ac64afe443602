"""``ResponseSurrogate``: the full dynamic model's responses over a design space, learned.

Two deep ensembles (``webgear.surrogates.ensemble``) on the features of ``webgear.surrogates.response_encoding``:

- a **regression** ensemble of the responses (``REGRESSION``: DLC, LSC, RMS acceleration,
  contact-loss and spline-engagement fractions of each half, imbalance, mean-load imbalance,
  minimum thrust-film ratio; an output that is null on every training point -- the thrust film
  on a located design -- is left out and listed in ``dropped_``), trained on the points whose
  solve ended ``ok`` with period-1 motion only;
- a **classifier** ensemble of three classes (``CLASSES``): ``period-1`` (ok, period-1),
  ``other motion`` (ok, any other motion label) and ``failed`` (not_steady, diverged, failed),
  trained on every buildable point with class-balanced cross-entropy.

How the model copes with responses that are not smooth: the jumps between attractors (period-1
to period-k, quasi-periodic, chaotic) and the failures are the classifier's, not the
regression's; the regression learns one smooth branch, the period-1 one, and its value on a
point the classifier calls other is the period-1 branch's extrapolation (the quality record
measures how far that is from the truth). The kinks inside the period-1 branch (a spline stop
that starts to engage, contact loss) are left to the network and to its ensemble spread.
Infeasible geometry is never learned: ``feasibility`` is exact (``webgear.surrogates.response_exact``)
and an infeasible point gets NaN responses and probabilities with ``feasible`` false and the
reason.

The predictive std is the ensemble's spread multiplied per output by the factor that puts
``COVERAGE`` of the validation errors inside two standard deviations (a validation split of
the period-1 training points, also used for early stopping).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any, Callable, Mapping

import numpy as np

from webgear.physics.errors import InputError, Problem
from webgear.physics.space import DesignSpace

from .response_encoding import ResponseEncoder
from .response_exact import exact_columns
from .response_net import NumpyEnsemble, ResponseTransform, project

REGRESSION = ["dlc_1", "dlc_2", "lsc_1", "lsc_2", "imbalance", "mean_load_imbalance",
              "rms_acceleration_1_m_per_s2", "rms_acceleration_2_m_per_s2",
              "contact_loss_fraction_1", "contact_loss_fraction_2",
              "spline_engagement_fraction_1", "spline_engagement_fraction_2", "thrust_film_min_ratio"]
CLASSES = ("period-1", "other motion", "failed")
STATIC_EXACT = ("static_mesh_share_1", "static_mesh_share_2", "static_mean_load_imbalance",
                "static_ring_windup_1_rad", "static_ring_windup_2_rad")
"""The exact static quantities a prediction carries beside the ring's."""
STATIC_OFFSETS = {"imbalance": "static_mean_load_imbalance", "mean_load_imbalance": "static_mean_load_imbalance"}
"""Outputs learned as the dynamic part over the exact static value (``webgear.physics.statics_batch``):
the static load split is a linear solve, computed exactly for every point, and the network
learns only what the dynamics add to it (measured on 800 training points: the p95 error of the
imbalance falls from 0.28 to 0.046 with gradient boosting when it learns the residual)."""
EXACT_FEATURES = ("ring_axial_stiffness_N_per_m", "ring_torsional_stiffness_Nm_per_rad", "ring_lateral_stiffness_N_per_m")
"""Exact quantities fed to both networks (as standardised logs) beside the encoded space: the
three ring stiffnesses are the combinations of material and geometry the dynamics feels, so the
networks need not learn the ring formulas from the raw properties (measured: it halves the
held-out errors of the dev dataset)."""


def classes_of(status: np.ndarray, motion: np.ndarray) -> np.ndarray:
    """Class index of each point (-1: infeasible, not a class)."""
    status = np.asarray(status, dtype=object)
    motion = np.asarray(motion, dtype=object)
    ok = status == "ok"
    out = np.where(ok, np.where(motion == "period-1", 0, 1), 2)
    return np.where(status == "infeasible", -1, out)


@dataclass
class ResponsePrediction:
    """Predictions of a batch: ``mean``/``std`` (n, n_outputs) in ``outputs`` order, class
    probabilities (n, 3) in ``CLASSES`` order, the exact ring quantities, ``feasible`` and the
    reason of each infeasible point. NaN marks every learned value of an infeasible point."""

    outputs: list[str]
    mean: np.ndarray
    std: np.ndarray
    proba: np.ndarray
    exact: dict[str, np.ndarray]
    feasible: np.ndarray
    reason: np.ndarray
    trusted: np.ndarray | None = None
    """The harmonic tier's gate (``webgear.surrogates.response_harmonic``): True where the prediction
    holds (no spline stop engages in the motion); None for the fast tier."""
    harmonic: dict[str, np.ndarray] | None = None
    """The harmonic tier's balance values per row (``HB_COLUMNS``); None for the fast tier."""

    def column(self, name: str) -> np.ndarray:
        """The predicted mean of output ``name`` over the batch, (n,)."""
        return self.mean[:, self.outputs.index(name)]


def status_counts(Y: Any) -> str:
    """The points' statuses and the ok points' motions, counted ("31 not_steady, 17 ok (12 period-1,
    5 quasi-periodic)"): what a refusal for too little usable data names, so the cause shows."""
    status = np.asarray(Y["status"], dtype=object)
    motion = np.asarray(Y["motion"], dtype=object) if "motion" in Y else np.full(len(status), None, dtype=object)
    out = []
    for s_ in sorted({str(x) for x in status}, key=lambda x: (x != "ok", x)):
        n = int(np.sum(status.astype(str) == s_))
        text = f"{n} {s_}"
        if s_ == "ok":
            m = motion[status.astype(str) == "ok"].astype(str)
            kinds = ", ".join(f"{int(np.sum(m == k))} {k}" for k in sorted(set(m)))
            text += f" ({kinds})" if kinds else ""
        out.append(text)
    return ", ".join(out) or "no points"


class ResponseSurrogate:
    """Deep-ensemble surrogate of ``dynamics.full`` (see the module docstring).

    Parameters
    ----------
    space : DesignSpace
        The dataset's space.
    base : Design
        The dataset's base design.
    members, hidden, cls_hidden, epochs, batch_size, lr, patience, val_fraction, seed
        Ensemble size, hidden widths of the regression and the classifier, training length,
        Adam settings, early-stopping patience, validation fraction, seed.
    device : {"cpu", "cuda"}
        Where to train (prediction runs in numpy on the CPU).
    """

    def __init__(self, space: DesignSpace, base: Any, *, members: int = 5, hidden: tuple[int, ...] = (64, 64),
                 cls_hidden: tuple[int, ...] = (32, 32), epochs: int = 600, batch_size: int = 128, lr: float = 3e-3,
                 patience: int = 100, val_fraction: float = 0.15, seed: int = 0, device: str = "cpu"):
        self.space, self.base = space, base
        self.members, self.hidden, self.cls_hidden = members, tuple(hidden), tuple(cls_hidden)
        self.epochs, self.batch_size, self.lr, self.patience = epochs, batch_size, lr, patience
        self.val_fraction, self.seed, self.device = val_fraction, seed, device
        self.encoder = ResponseEncoder(space, base)

    def get_params(self) -> dict[str, Any]:
        """The hyperparameters (the scikit-learn contract), as the constructor takes them."""
        return {k: getattr(self, k) for k in ("members", "hidden", "cls_hidden", "epochs", "batch_size", "lr",
                                              "patience", "val_fraction", "seed")}

    # --- training -----------------------------------------------------------------------
    def fit(self, X: Any, Y: Any | None = None, manifest: dict | None = None,
            on_epoch: Callable[[str, int, float], None] | None = None) -> "ResponseSurrogate":
        """Train on inputs ``X`` (the space's columns) and ``Y`` (outputs, ``status``, ``motion``;
        default ``X`` itself: a dataset frame holds both)."""
        from .response_fit import fit_classifier, fit_regression
        Y = X if Y is None else Y
        t0 = time.perf_counter()
        self.manifest_ = manifest or {}
        cols = self.encoder.columns({k: np.asarray(X[k]) for k in self.space.names})
        exact, feasible, _ = exact_columns(self.base, cols, self.mesh)
        logs = np.column_stack([np.log(exact[k]) for k in EXACT_FEATURES])
        ok = np.all(np.isfinite(logs), axis=1)
        self.exact_mean_ = logs[ok].mean(axis=0)
        sd = logs[ok].std(axis=0)
        self.exact_scale_ = np.where(sd > 0, sd, 1.0)
        self._make_static_table(manifest or {})
        st = self.statics(cols, exact, feasible)
        share = st["static_mesh_share_1"][np.isfinite(st["static_mesh_share_1"])]
        self.static_mean_ = float(share.mean()) if share.size else 0.5
        self.static_scale_ = float(share.std()) if share.size > 1 and share.std() > 0 else 1.0
        F = self.features(cols, exact, st)
        labels = classes_of(np.asarray(Y["status"], dtype=object), np.asarray(Y["motion"], dtype=object))
        reg = labels == 0
        if reg.sum() < 4:
            raise InputError(Problem("data", f"{int(reg.sum())} ok period-1 points of {len(labels)} "
                                     f"({status_counts(Y)})", "must hold at least 4 ok period-1 points to train the "
                                     "response regression"))
        Yall = np.column_stack([np.asarray(Y[c], dtype=float) if c in Y else np.full(len(F), np.nan)
                                for c in REGRESSION])
        present = [j for j, c in enumerate(REGRESSION) if np.isfinite(Yall[reg, j]).any()]
        self.dropped_ = [c for j, c in enumerate(REGRESSION) if j not in present]
        self.outputs_ = [REGRESSION[j] for j in present]
        self.latent_outputs_ = [f"{c}-static" if c in STATIC_OFFSETS else c for c in self.outputs_]
        Yr = Yall[reg][:, present] - self.offsets(st)[reg]
        rows = np.all(np.isfinite(Yr), axis=1)
        groups = self._calibration_groups()
        self.reg_, self.transform_, self.std_scale_, rinfo = fit_regression(
            self, F[reg][rows], Yr[rows], on_epoch, None if groups is None else groups[reg][rows])
        self._fit_more(F[reg][rows], Yr[rows], None if groups is None else groups[reg][rows], on_epoch)
        self.cls_, cinfo = fit_classifier(self, F[labels >= 0], labels[labels >= 0], on_epoch)
        self.train_info_ = {"n_points": int(len(F)), "n_regression": int(rows.sum()),
                            "n_regression_incomplete": int((~rows).sum()), "n_classifier": int((labels >= 0).sum()),
                            "class_counts": {c: int((labels == i).sum()) for i, c in enumerate(CLASSES)},
                            "n_infeasible": int((labels < 0).sum()), "regression": rinfo, "classifier": cinfo,
                            "train_s": time.perf_counter() - t0, "fitted": time.strftime("%Y-%m-%dT%H:%M:%S")}
        self.quality_: dict[str, Any] = {}
        return self

    def _prepare(self, X: Any, cols: Mapping[str, np.ndarray], feasible: np.ndarray) -> None:
        """Per-batch inputs a subclass needs beyond the space's columns, once the rows' exact
        feasibility is known (the harmonic tier: each buildable row's harmonic balance)."""

    def _fit_more(self, F: np.ndarray, Y: np.ndarray, groups: np.ndarray | None, on_epoch: Callable | None) -> None:
        """More regression ensembles on the same rows (features ``F``, latent outputs ``Y``):
        none here; the harmonic tier fits one on its trusted rows."""

    def _calibration_groups(self) -> np.ndarray | None:
        """An integer per training row when the std is calibrated per group (the harmonic tier:
        trusted or not); None: one calibration."""
        return None

    # --- prediction ---------------------------------------------------------------------
    def _check_fitted(self) -> None:
        if not hasattr(self, "reg_"):
            raise InputError(Problem("surrogate", "unfitted", "must be fitted (fit) or loaded (load) first"))

    def values(self, X: Any) -> dict[str, np.ndarray]:
        """The space's columns of ``X``: a table (DataFrame, dict of arrays), a Design or a list of Designs."""
        if hasattr(X, "ring") and hasattr(X, "to_dict"):
            X = [X]
        if isinstance(X, (list, tuple)):
            return self.encoder.values_of_designs(X)
        missing = [k for k in self.space.names if k not in X]
        if missing:
            raise InputError(Problem(missing[0], "<missing>", "is a variable of the model's space and must be given"))
        return self.encoder.columns({k: np.asarray(X[k]) for k in self.space.names})

    def predict_all(self, X: Any) -> ResponsePrediction:
        """Everything for ``X`` (see ``values``): responses with std, class probabilities,
        exact ring quantities and feasibility. A value outside the trained space is refused."""
        self._check_fitted()
        cols = self.values(X)
        self.encoder.check(cols)
        exact, feasible, reason = exact_columns(self.base, cols, self.mesh)
        self._prepare(X, cols, feasible)
        st = self.statics(cols, exact, feasible)
        F = self.features(cols, exact, st, checked=True)
        # the networks run on the buildable rows only: the others' learned values are NaN
        rows = np.flatnonzero(feasible)
        n = len(feasible)
        mean, std = (np.full((n, len(self.outputs_)), np.nan) for _ in range(2))
        proba = np.full((n, len(CLASSES)), np.nan)
        if rows.size:
            mean[rows], std[rows] = self._mean_std(F[rows], self.offsets(st)[rows])
            proba[rows] = self._proba(F[rows])
        exact = {**exact, **{k: st[k] for k in STATIC_EXACT}}
        return ResponsePrediction(list(self.outputs_), mean, std, proba, exact, feasible, reason)

    # --- the exact static split -----------------------------------------------------------
    def _make_static_table(self, manifest: Mapping[str, Any]) -> None:
        """The mean mesh stiffness over the space (an LTCA table; a constant when the data's mesh
        model is not the LTCA at the design's own load)."""
        from webgear.physics.dynamics.model import build_model
        from webgear.physics.dynamics.settings import ModelOptions
        from webgear.physics.statics_table import space_table
        options = dict(((manifest.get("evaluator") or {}).get("settings") or {}).get("options") or {})
        opts = ModelOptions().updated(**{**options, "bearing": "short"})
        self.static_options_ = {k: v for k, v in options.items() if k != "bearing"}
        if opts.mesh == "ltca" and opts.mesh_load_N is None:
            low = {v.name: v.low for v in self.space.continuous}
            high = {v.name: v.high for v in self.space.continuous}
            self.static_table_ = space_table(self.base, opts, low, high, n_radius=16, n_load=4)
            self.static_km_ = None
        else:
            self.static_table_ = None
            self.static_km_ = [float(m.km_N_per_m) for m in build_model(self.base, options=opts).meshes]

    def statics(self, cols: Mapping[str, np.ndarray], exact: Mapping[str, np.ndarray] | None = None,
                feasible: np.ndarray | None = None) -> dict[str, np.ndarray]:
        """The batched statics of ``cols``; ``exact``/``feasible``: the exact part already computed
        for them (``exact_columns``), reused rather than computed again."""
        from webgear.physics.dynamics.settings import ModelOptions
        from webgear.physics.statics_batch import static_batch
        opts = ModelOptions().updated(**{**self.static_options_, "bearing": "short"})
        n = len(next(iter(cols.values())))
        km = None if self.static_km_ is None else np.repeat(np.asarray(self.static_km_, float)[:, None], n, axis=1)
        given = None if exact is None or feasible is None else (exact, feasible)
        return static_batch(self.base, cols, self.static_table_, options=opts, km_N_per_m=km, exact=given)

    def offsets(self, st: Mapping[str, np.ndarray]) -> np.ndarray:
        """The static offsets the regression learns around, (n, outputs): each output's static value
        from the statics ``st`` (``STATIC_OFFSETS``), 0 for an output without one."""
        n = len(st["static_mesh_share_1"])
        out = np.zeros((n, len(self.outputs_)))
        for j, c in enumerate(self.outputs_):
            if c in STATIC_OFFSETS:
                out[:, j] = st[STATIC_OFFSETS[c]]
        return out

    @property
    def mesh(self) -> str:
        """The mesh model of the data (its feasibility includes the tooth-fillet check on 'ltca')."""
        settings = (getattr(self, "manifest_", None) or {}).get("evaluator", {}).get("settings") or {}
        return (settings.get("options") or {}).get("mesh", "ltca")

    def features(self, cols: Mapping[str, np.ndarray], exact: Mapping[str, np.ndarray],
                 statics: Mapping[str, np.ndarray], checked: bool = False) -> np.ndarray:
        """Encoded space, standardised log stiffnesses and the standardised static share of half
        1 (0 where the ring cannot be built or the statics fail: such a point's learned values
        are NaN or its class is the classifier's)."""
        with np.errstate(invalid="ignore", divide="ignore"):
            logs = np.column_stack([np.log(np.asarray(exact[k], float)) for k in EXACT_FEATURES])
        Z = (logs - self.exact_mean_) / self.exact_scale_
        S = ((np.asarray(statics["static_mesh_share_1"], float) - self.static_mean_) / self.static_scale_)[:, None]
        Z = np.hstack([Z, S])
        return np.hstack([self.encoder.features(cols, checked), np.nan_to_num(Z, nan=0.0, posinf=0.0, neginf=0.0)])

    def predict_all_features(self, F: np.ndarray, offsets: np.ndarray | None = None) -> np.ndarray:
        """Ensemble mean on ready-made features (``features``) and static offsets (``offsets``;
        None: zero): for baselines on the same inputs."""
        return self._mean_std(np.asarray(F, dtype=np.float64), offsets)[0]

    def _mean_std(self, F: np.ndarray, offsets: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        return self._ensemble(self.reg_, self.transform_, self.std_scale_, F, offsets)

    def _ensemble(self, reg: NumpyEnsemble, transform: ResponseTransform, scale: np.ndarray, F: np.ndarray,
                  offsets: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
        """Mean and calibrated std (``scale``) of one regression ensemble, physical units."""
        Ym = transform.inverse(reg(F))
        mean = Ym.mean(axis=0, dtype=np.float64)
        std = Ym.std(axis=0, ddof=1, dtype=np.float64) if Ym.shape[0] > 1 else np.zeros(Ym.shape[1:])
        if offsets is not None:
            mean = mean + np.nan_to_num(offsets)
        return project(self.outputs_, mean), std * np.asarray(scale, float)

    def _proba(self, F: np.ndarray) -> np.ndarray:
        L = self.cls_(F)
        L -= L.max(axis=-1, keepdims=True)
        P = np.exp(L)
        P /= P.sum(axis=-1, keepdims=True)
        return P.mean(axis=0, dtype=np.float64)

    def predict(self, X: Any) -> np.ndarray:
        """Ensemble mean of the responses, (n, len(outputs_)), physical units."""
        return self.predict_all(X).mean

    def predict_std(self, X: Any) -> np.ndarray:
        """Calibrated standard deviation, (n, len(outputs_))."""
        return self.predict_all(X).std

    def predict_proba(self, X: Any) -> np.ndarray:
        """Class probabilities (n, 3) in ``CLASSES`` order."""
        return self.predict_all(X).proba

    # --- persistence --------------------------------------------------------------------
    def save(self, path: Any, overwrite: bool = False) -> Any:
        """Write the fitted model to ``path`` (``response_file.save_response``); an existing file is replaced
        only with ``overwrite``."""
        from .response_file import save_response   # torch: imported when a model is saved
        self._check_fitted()
        return save_response(self, path, overwrite=overwrite)

    @classmethod
    def load(cls, path: Any, on_mismatch: str = "error") -> "ResponseSurrogate":
        """Load a model file of this class (or of a subclass of it); a model whose physics
        fingerprint or base design differs from the installed physics is refused
        (``on_mismatch="warn"``: loaded with a warning). ``response_io.load_response`` loads
        either tier."""
        from .response_file import read_checked, restore   # torch: imported when a model is read
        meta, state = read_checked(path, on_mismatch)
        kinds, todo = {}, [cls]
        while todo:
            k = todo.pop()
            kinds[k.__name__] = k
            todo += k.__subclasses__()
        name = meta.get("class", "ResponseSurrogate")
        if name not in kinds:
            raise InputError(Problem("path", str(path), f"holds a {name}, not a {cls.__name__}: load it with "
                                     "webgear.load_response (or its own class)"))
        return restore(kinds[name], meta, state, path)

    def set_statics(self, meta: Mapping[str, Any]) -> None:
        """Restore the statics' options, table and scaling from a model file's ``meta``
        (``statics_meta``'s form; ``response_file``)."""
        from webgear.physics.statics_table import MeshStiffnessTable
        st = meta["statics"]
        self.static_options_ = dict(st["options"])
        self.static_table_ = None if st["table"] is None else MeshStiffnessTable.from_dict(
            {k: np.asarray(v, float) for k, v in st["table"].items()})
        self.static_km_ = st["km"]
        self.static_mean_, self.static_scale_ = float(st["mean"]), float(st["scale"])
        self.latent_outputs_ = list(st["latent_outputs"])

    def statics_meta(self) -> dict[str, Any]:
        """The statics' options, table and scaling as a model file stores them (``response_file``)."""
        table = None if self.static_table_ is None else {k: np.asarray(v).tolist()
                                                          for k, v in self.static_table_.to_dict().items()}
        return {"options": self.static_options_, "table": table, "km": self.static_km_, "mean": self.static_mean_,
                "scale": self.static_scale_, "latent_outputs": self.latent_outputs_}

    def set_nets(self, reg: NumpyEnsemble, cls_: NumpyEnsemble, transform: ResponseTransform,
                 std_scale: np.ndarray, outputs: list[str], dropped: list[str], exact_mean: np.ndarray,
                 exact_scale: np.ndarray) -> None:
        """Install a model file's ensembles, their output transform and the feature scaling
        (``response_file``)."""
        self.reg_, self.cls_, self.transform_, self.std_scale_ = reg, cls_, transform, std_scale
        self.exact_mean_, self.exact_scale_ = exact_mean, exact_scale
        self.outputs_, self.dropped_ = outputs, dropped
