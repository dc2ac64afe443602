"""The search model of a campaign that has no shipped surrogate: the batched harmonic balance of
its own base design and space, and a correction learned from its own full-model points.

The balance (``webgear.physics.dynamics.harmonic_batch``, through
``webgear.surrogates.response_harmonic.harmonic_columns``) is physics: it needs no training data,
applies to any gearbox, and over the period-1 designs whose spline stops stay free it is within
about 1 % of the full model's DLC (``docs/response.md``). What it misses -- the nonlinear part of
the mesh and the bearings, the stops' impacts where a stop reaches its clearance -- is learned per
output from the campaign's full-model points:

* ``imbalance`` as a residual over the balance's imbalance; DLC, LSC and RMS acceleration as the
  log of their ratio to the balance's value (the prediction is the balance times the learned
  ratio); an output the balance does not give (contact loss, spline engagement, the thrust film)
  is learned whole;
* each by a Gaussian process (scikit-learn's ``GaussianProcessRegressor``: a constant times an
  anisotropic Matern-5/2 kernel plus a white-noise term, the targets normalised), not by the
  project's network ensembles: a campaign refits its correction after every verification, on a
  few tens to a few hundred points, where a GP fits in seconds, is exact at its own points up to
  the noise it learns, and gives an uncertainty that grows away from the data -- the ensembles
  need thousands of points and minutes of training to be calibrated;
* its inputs are the space's encoded columns (``ResponseEncoder.features``, the columns that vary
  in the data) and the balance's own log DLC of each half and its stops' reach;
* its std is **calibrated** on the points themselves: a 4-fold cross-validation by design (a
  design's band points in one fold, the hyperparameters refit on each fold's training part, as a
  design the campaign has not run) gives held-out z-scores, and the predicted std is scaled so
  that 95 % of them lie within 2 std -- apart for the designs the balance trusts and the flagged
  ones, whose errors differ several times over. The GP's own std, fit by maximum likelihood on
  the same points, is 2-3x too small held out (measured on located: 2-std coverage 57-83 %; with
  the calibration 92-98 %, ``docs/optimize.md``);
* the period-1 probability is the distance-weighted share of period-1 motion among the
  ``K_NEIGHBOURS`` nearest full-model points (the balance presumes period-1 motion and cannot say).

Designs the balance does not trust (a spline stop's reach over its clearance above 1, the gate of
the shipped harmonic tier) are, with ``flagged = "correction"``, predicted by the correction with
the flagged group's larger calibrated std; with ``flagged = "full"`` the search model gives them
no prediction (they are infeasible for the search, the reason named) and only the full model
judges them: the campaign's dataset and trust-region points.
"""

from __future__ import annotations

from typing import Any, Mapping, Sequence

import numpy as np

from webgear.physics.errors import InputError, Problem

FLAGGED = ("correction", "full")
RATIO = {"dlc_1": "hb_dlc_1", "dlc_2": "hb_dlc_2", "lsc_1": "hb_lsc_1", "lsc_2": "hb_lsc_2",
         "rms_acceleration_1_m_per_s2": "hb_rms_1", "rms_acceleration_2_m_per_s2": "hb_rms_2"}
"""Outputs learned as the log of their ratio to the balance's value."""
RESIDUAL = {"imbalance": "hb_imbalance"}
"""Outputs learned as a residual over the balance's value."""
WHOLE = ("contact_loss_fraction_1", "contact_loss_fraction_2", "spline_engagement_fraction_1",
         "spline_engagement_fraction_2", "thrust_film_min_ratio", "mean_load_imbalance")
"""Outputs the balance does not give: learned whole."""
MIN_POINTS = 8
"""Full-model points (ok, finite) the correction needs at least per output."""
K_NEIGHBOURS = 7
UNCERTAIN = ("gear_pair.errors.", "operating.")
FOLDS = 4
COVER = 0.95
"""The std is scaled so that this share of the cross-validated |z| lies within 2 std (``_Z_COVER``)."""
_Z_COVER = 2.0
MIN_GROUP = 6
"""Points a group (trusted, flagged) needs for a calibration of its own; fewer: the pooled one."""


def needed_outputs(spec: Any) -> list[str]:
    """The learned outputs a campaign's objective and learned constraints read (the halves of a
    derived maximum), always with ``imbalance``; in ``RATIO``/``RESIDUAL``/``WHOLE`` order."""
    from .evaluation import DERIVED, EXACT_OBJECTIVES, PERIOD1, objective_names
    names = {"imbalance"}
    wanted = list(objective_names(spec.objective)) + [c.name for c in spec.constraints.learned]
    for n in wanted:
        if n in EXACT_OBJECTIVES or n == PERIOD1:
            continue
        names.update(DERIVED.get(n, (n,)))
    known = list(RESIDUAL) + list(RATIO) + list(WHOLE)
    unknown = sorted(names - set(known))
    if unknown:
        raise InputError(Problem("objective.output", unknown[0], "is not an output the search model learns: "
                                 + ", ".join(known)))
    return [k for k in known if k in names]


class BalanceSearchModel:
    """The batched harmonic balance of ``base`` over ``space`` (``settings``: a dataset's evaluator
    settings, which build each design's model) with a learned correction of ``outputs`` (see the
    module docstring). ``fit(frame)`` learns the correction from full-model points;
    ``predict_all(X)`` answers as a ``ResponsePrediction``, as the response surrogates do, so the
    campaign searches, ranks and verifies with it alike."""

    tier = "balance"

    def __init__(self, space: Any, base: Any, settings: Mapping[str, Any], outputs: Sequence[str], *,
                 flagged: str = "correction", samples: int | None = None, parametric: int | None = None,
                 workers: int | None = None, seed: int = 0):
        from webgear.surrogates.response_encoding import ResponseEncoder
        from webgear.surrogates.response_harmonic import DEFAULT_PARAMETRIC, DEFAULT_SAMPLES
        problems = []
        if flagged not in FLAGGED:
            problems.append(Problem("budget.flagged", flagged, "must be one of " + ", ".join(FLAGGED)))
        known = list(RESIDUAL) + list(RATIO) + list(WHOLE)
        problems += [Problem("outputs", o, "must be one of " + ", ".join(known)) for o in outputs if o not in known]
        if not outputs:
            problems.append(Problem("outputs", [], "must name at least one output"))
        if problems:
            raise InputError(problems)
        self.space, self.base, self.settings = space, base, dict(settings)
        self.outputs_ = list(outputs)
        self.flagged, self.seed, self.workers = flagged, int(seed), workers
        self.samples = DEFAULT_SAMPLES if samples is None else int(samples)
        self.parametric = DEFAULT_PARAMETRIC if parametric is None else int(parametric)
        self.encoder = ResponseEncoder(space, base)
        self.mesh = str(dict(self.settings.get("options") or {}).get("mesh", "ltca"))
        self._cache: dict[tuple, np.ndarray] = {}
        self._pool: Any = None
        self.gps_: dict[str, Any] = {}
        self.quality_: dict[str, Any] = {}

    # --- the balance ---------------------------------------------------------------------
    def _key(self, cols: Mapping[str, np.ndarray], i: int) -> tuple:
        return tuple((k, _plain(cols[k][i])) for k in self.space.names)

    def balance(self, cols: Mapping[str, np.ndarray], rows: np.ndarray) -> np.ndarray:
        """The balance's columns (n, len(HB_COLUMNS)) of the space columns ``cols`` at ``rows`` (NaN
        elsewhere and where the model refuses a design); each design's balance computed once a run."""
        from webgear.surrogates.response_harmonic import HB_COLUMNS, harmonic_columns
        n = len(next(iter(cols.values())))
        out = np.full((n, len(HB_COLUMNS)), np.nan)
        keys = {int(i): self._key(cols, int(i)) for i in rows}
        todo = sorted({k for k in keys.values() if k not in self._cache})
        if todo:
            rows_ = [dict(k) for k in todo]
            if (self.workers or 1) > 1 and len(rows_) > 1:
                H = self._in_pool(rows_)
            else:
                H = harmonic_columns(self.settings, rows_, self.samples, self.parametric, 1)
            self._cache.update({k: h for k, h in zip(todo, H)})
        for i, k in keys.items():
            out[i] = self._cache[k]
        return out

    def _in_pool(self, rows: list[dict[str, Any]]) -> np.ndarray:
        """The balance of ``rows`` on the model's pool of ``workers`` processes (started once, kept until
        ``close``: a pool per call would pay the workers' start at every batch of the search)."""
        from webgear.physics.datagen.executors import LocalPoolExecutor, TaskLost
        from webgear.physics.errors import SolverError
        if self._pool is None:
            import atexit
            self._pool = LocalPoolExecutor(self.workers).__enter__()
            atexit.register(self.close)   # stopped at exit when no caller closed it (a report's model)
        parts = np.array_split(np.arange(len(rows)), min(self.workers, len(rows)))
        tasks = [(self.settings, [rows[i] for i in p], self.samples, self.parametric) for p in parts]
        out: dict[int, np.ndarray] = {}
        for (i, _), part in self._pool.map_unordered(_balance_part, enumerate(tasks)):
            if isinstance(part, TaskLost):
                raise SolverError(f"a worker of the harmonic balance was lost ({part.error}); run the campaign again "
                                  "with --resume")
            out[i] = part
        return np.vstack([out[i] for i in range(len(tasks))])

    def take_balance(self, previous: "BalanceSearchModel") -> None:
        """Take over ``previous``'s solved balances and its pool of workers (a refit of the same run)."""
        self._cache = previous._cache
        if previous._pool is not None:
            import atexit
            self._pool, previous._pool = previous._pool, None
            atexit.register(self.close)

    def close(self) -> None:
        """Stop the model's pool of balance workers, if it started one."""
        if self._pool is not None:
            self._pool.__exit__(None, None, None)
            self._pool = None

    @staticmethod
    def trusted_rows(H: np.ndarray) -> np.ndarray:
        """Where the balance holds: computed, and both spline stops' reach at most 1 (the shipped
        harmonic tier's gate)."""
        from webgear.surrogates.response_harmonic import HB_COLUMNS
        reach = np.fmax(H[:, HB_COLUMNS.index("hb_reach_1")], H[:, HB_COLUMNS.index("hb_reach_2")])
        return np.isfinite(H).all(axis=1) & (reach <= 1.0)

    def _inputs(self, cols: Mapping[str, np.ndarray], H: np.ndarray) -> np.ndarray:
        from webgear.surrogates.response_harmonic import HB_COLUMNS
        F = self.encoder.features(cols, checked=True)
        with np.errstate(divide="ignore", invalid="ignore"):
            hb = np.column_stack([np.log(np.maximum(H[:, HB_COLUMNS.index(c)], 1e-12)) for c in ("hb_dlc_1", "hb_dlc_2")]
                                 + [np.fmax(H[:, HB_COLUMNS.index("hb_reach_1")], H[:, HB_COLUMNS.index("hb_reach_2")])])
        return np.nan_to_num(np.hstack([F, hb]), nan=0.0, posinf=0.0, neginf=0.0)

    def _target(self, name: str, y: np.ndarray, H: np.ndarray) -> np.ndarray:
        from webgear.surrogates.response_harmonic import HB_COLUMNS
        if name in RESIDUAL:
            return y - H[:, HB_COLUMNS.index(RESIDUAL[name])]
        if name in RATIO:
            with np.errstate(divide="ignore", invalid="ignore"):
                return np.log(y / H[:, HB_COLUMNS.index(RATIO[name])])
        return y

    # --- fitting -------------------------------------------------------------------------
    def fit(self, frame: Any, previous: "BalanceSearchModel | None" = None) -> "BalanceSearchModel":
        """Learn the correction from the full-model points ``frame`` (a dataset frame: the space's
        columns, the outputs, ``status`` and ``motion``); the balance of each point is computed
        (once a run). Refused when an output has fewer than ``MIN_POINTS`` usable points. ``previous``: the
        model of the round before, whose hyperparameters start this fit's (one optimisation, no restart)
        where its inputs are the same columns."""
        missing = [k for k in list(self.space.names) + ["status", "motion"] if k not in frame]
        if missing:
            raise InputError(Problem("data", missing[0], "is a column the search model's points must carry"))
        cols = self.encoder.columns({k: np.asarray(frame[k]) for k in self.space.names})
        self.encoder.check(cols, "full-model points outside the campaign's space")
        status = np.asarray(frame["status"], dtype=object).astype(str)
        motion = np.asarray(frame["motion"], dtype=object).astype(str)
        ok = status == "ok"
        H = self.balance(cols, np.flatnonzero(ok))
        X = self._inputs(cols, H)
        varies = np.ptp(X[ok], axis=0) > 0 if ok.any() else np.zeros(X.shape[1], bool)
        self.columns_ = np.flatnonzero(varies)
        X = X[:, self.columns_]
        trusted = self.trusted_rows(H)
        self.gps_, self.scale_, quality = {}, {}, {}
        for name in self.outputs_:
            if name not in frame:
                raise InputError(Problem("data", name, "is an output the campaign needs and its points do not carry"))
            t = self._target(name, np.asarray(frame[name], float), H)
            use = ok & np.isfinite(t) & (np.isfinite(H).all(axis=1) | (name in WHOLE))
            if self.flagged == "full":
                use &= trusted
            if use.sum() < MIN_POINTS:
                raise InputError(Problem("budget.dataset_points", int(use.sum()),
                                         f"usable full-model points for the correction of {name}: it needs at least "
                                         f"{MIN_POINTS} (ok, with the balance computed)", hint=_counts(status, motion)))
            warm = previous is not None and name in previous.gps_ and np.array_equal(previous.columns_, self.columns_)
            gp = _fit_gp(X[use], t[use], self.seed, previous.gps_[name].kernel_ if warm else None, 0 if warm else 1)
            z = _cv_z(gp, X[use], t[use], design_groups(cols)[use], self.seed)
            groups = trusted[use]
            scale = {}
            for g, rows in (("trusted", groups), ("flagged", ~groups)):
                zz = z[rows] if rows.sum() >= MIN_GROUP else z
                scale[g] = max(float(np.quantile(np.abs(zz), COVER)) / _Z_COVER, 1e-12)
            self.gps_[name], self.scale_[name] = gp, scale
            zc = z / np.where(groups, scale["trusted"], scale["flagged"])
            quality[name] = {"points": int(use.sum()), "trusted": int(groups.sum()), "std_scale": scale,
                             "cv_z_median_abs_raw": float(np.median(np.abs(z))),
                             "cv_within_2_std": float(np.mean(np.abs(zc) <= 2.0))}
        p1 = ok & np.isfinite(X).all(axis=1)
        self.class_X_, self.class_y_ = X[p1], (motion[p1] == "period-1").astype(float)
        self.quality_ = {"headline": {"model": "harmonic balance + Gaussian-process correction", "flagged": self.flagged,
                                      "points": int(ok.sum()), "outputs": quality}, "meets": {}}
        return self

    # --- prediction ----------------------------------------------------------------------
    def predict_all(self, X: Any, progress: bool = False) -> Any:
        """Responses with std, the period-1 probability, the exact ring quantities and feasibility of the
        space columns ``X`` (a table or dict of arrays): the balance times (or plus) the correction, with
        ``trusted`` and the balance's own values (``harmonic``) as the harmonic tier gives them."""
        from webgear.surrogates.response import CLASSES, ResponsePrediction
        from webgear.surrogates.response_exact import exact_columns
        from webgear.surrogates.response_harmonic import HB_COLUMNS
        if not self.gps_:
            raise InputError(Problem("search model", "not fitted", "fit it on the campaign's full-model points first"))
        missing = [k for k in self.space.names if k not in X]
        if missing:
            raise InputError(Problem(missing[0], "<missing>", "is a variable of the campaign's space and must be given"))
        cols = self.encoder.columns({k: np.asarray(X[k]) for k in self.space.names})
        self.encoder.check(cols)
        exact, feasible, reason = exact_columns(self.base, cols, self.mesh)
        feasible = np.asarray(feasible, bool).copy()
        reason = np.asarray(reason, dtype=object).copy()
        n = len(feasible)
        H = self.balance(cols, np.flatnonzero(feasible))
        trusted = feasible & self.trusted_rows(H)
        computed = feasible & np.isfinite(H).all(axis=1)
        reason[feasible & ~computed] = "the harmonic balance refuses the design (a half open at rest)"
        if self.flagged == "full":
            left = computed & ~trusted
            reason[left] = "a spline stop reaches its clearance: left to the full model"
            computed = computed & trusted
        feasible &= computed
        F = self._inputs(cols, H)[:, self.columns_]
        mean, std = (np.full((n, len(self.outputs_)), np.nan) for _ in range(2))
        rows = np.flatnonzero(feasible)
        for j, name in enumerate(self.outputs_):
            if not rows.size:
                break
            mu, sd = _predict(self.gps_[name], F[rows])
            sd = sd * np.where(trusted[rows], self.scale_[name]["trusted"], self.scale_[name]["flagged"])
            if name in RESIDUAL:
                m, s = H[rows, HB_COLUMNS.index(RESIDUAL[name])] + mu, sd
            elif name in RATIO:
                m = H[rows, HB_COLUMNS.index(RATIO[name])] * np.exp(mu)
                s = m * sd
            else:
                m, s = mu, sd
            mean[rows, j], std[rows, j] = m, s
        proba = np.full((n, len(CLASSES)), np.nan)
        if rows.size:
            p = self._period1(F[rows])
            proba[rows] = np.column_stack([p, 1.0 - p, np.zeros_like(p)])
        pred = ResponsePrediction(list(self.outputs_), mean, std, proba, dict(exact), feasible, reason)
        pred.trusted = trusted & feasible
        pred.harmonic = {c: H[:, k] for k, c in enumerate(HB_COLUMNS)}
        return pred

    def _period1(self, F: np.ndarray) -> np.ndarray:
        """The distance-weighted share of period-1 motion among the nearest full-model points."""
        if not len(self.class_y_):
            return np.zeros(len(F))
        k = min(K_NEIGHBOURS, len(self.class_y_))
        d = np.linalg.norm(F[:, None, :] - self.class_X_[None, :, :], axis=2)
        idx = np.argsort(d, axis=1)[:, :k]
        w = 1.0 / np.maximum(np.take_along_axis(d, idx, axis=1), 1e-9)
        return np.sum(w * self.class_y_[idx], axis=1) / np.sum(w, axis=1)


def _fit_gp(X: np.ndarray, y: np.ndarray, seed: int, kernel: Any = None, restarts: int = 1) -> Any:
    """A GP on ``(X, y)``: a constant times an anisotropic Matern-5/2 plus white noise (``kernel``:
    the starting hyperparameters), normalised targets, hyperparameters by maximum likelihood."""
    import warnings

    from sklearn.exceptions import ConvergenceWarning
    from threadpoolctl import threadpool_limits
    from sklearn.gaussian_process import GaussianProcessRegressor
    from sklearn.gaussian_process.kernels import ConstantKernel, Matern, WhiteKernel
    if kernel is None:
        kernel = ConstantKernel(1.0, (1e-3, 1e3)) * Matern(np.ones(X.shape[1]), (1e-2, 1e2), nu=2.5) \
            + WhiteKernel(1e-2, (1e-3, 1e1))
    gp = GaussianProcessRegressor(kernel, normalize_y=True, n_restarts_optimizer=restarts, random_state=seed)
    # one BLAS thread: the factorisations are small, and threads spinning on a shared machine (or
    # beside the balance's workers) made a refit 3x slower (measured)
    with warnings.catch_warnings(), threadpool_limits(1):
        warnings.simplefilter("ignore", ConvergenceWarning)   # a length scale at its bound: kept there
        gp.fit(X, y)
    return gp


def _predict(gp: Any, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A GP's mean and std at ``X``, on one BLAS thread (as ``_fit_gp``)."""
    from threadpoolctl import threadpool_limits
    with threadpool_limits(1):
        return gp.predict(X, return_std=True)


def _cv_z(gp: Any, X: np.ndarray, y: np.ndarray, groups: np.ndarray, seed: int) -> np.ndarray:
    """Z-scores of ``FOLDS``-fold cross-validation by design (a design's band points in one fold), the
    hyperparameters refit on each fold's training part (from ``gp``'s): held-out errors over the
    predicted std, as a design the campaign has not run will see them."""
    ids = np.unique(groups)
    rng = np.random.default_rng(seed)
    fold_of = dict(zip(ids, rng.permutation(len(ids)) % FOLDS))
    fold = np.array([fold_of[g] for g in groups])
    z = np.full(len(y), np.nan)
    for f in range(FOLDS):
        te = fold == f
        if not te.any() or te.all():
            continue
        m = _fit_gp(X[~te], y[~te], seed, gp.kernel_, restarts=0)
        mu, sd = _predict(m, X[te])
        z[te] = (y[te] - mu) / np.maximum(sd, 1e-300)
    return z


def design_groups(cols: Mapping[str, np.ndarray]) -> np.ndarray:
    """An integer per row: rows of one design (equal in every column but the uncertain inputs
    ``gear_pair.errors.*`` and ``operating.*``, which the campaign's bands vary) share it."""
    keys = [k for k in cols if not k.startswith(UNCERTAIN)]
    n = len(next(iter(cols.values())))
    seen: dict[tuple, int] = {}
    return np.array([seen.setdefault(tuple(_plain(cols[k][i]) for k in keys), len(seen)) for i in range(n)])


def _counts(status: np.ndarray, motion: np.ndarray) -> str:
    from webgear.surrogates.response import status_counts
    return status_counts({"status": status, "motion": motion})


def _balance_part(task: tuple[int, tuple]) -> np.ndarray:
    """One worker's share of a batch: ``harmonic_columns`` of its rows in the worker's process."""
    from webgear.surrogates.response_harmonic import harmonic_columns
    settings, rows, samples, parametric = task[1]
    return harmonic_columns(settings, rows, samples, parametric, 1)


def _plain(v: Any) -> Any:
    return v.item() if isinstance(v, np.generic) else v


__all__ = ["BalanceSearchModel", "FLAGGED", "needed_outputs"]
