"""Training on a dataset and the quality record of a response surrogate.

``train_response(data)`` fits a ``ResponseSurrogate`` on a ``dynamics.full`` dataset (the first
``n_train`` points: a prefix of a Sobol' dataset is itself a balanced Sobol' sample).
``assess_response(model, data)`` measures it on a held-out dataset against the response
surrogate's accuracy targets (``TARGETS``): errors on the ok period-1 points, the same errors on
ok points of other motion (what the period-1 regression does where the classifier should have
stopped it), the classifier (balanced accuracy, confusion matrix, class counts), the exact
feasibility against the dataset's statuses, calibration (fraction within 2 std, coverage against
nominal level) and parity data. ``learning_curve`` repeats both for several sizes.
"""

from __future__ import annotations

import math
from typing import Any, Callable

import numpy as np

from webgear.physics.errors import InputError, Problem

from .response import CLASSES, ResponseSurrogate, classes_of
from .response_data import response_frame
from .response_file import fingerprint_of, slim_manifest

TARGETS = {"imbalance_abs_p95": 0.005, "imbalance_low_tenth_abs_p95": 0.005, "dlc_rel_p95": 0.01,
           "lsc_rel_p95": 0.005, "rms_acceleration_rel_p95": 0.05, "balanced_accuracy": 0.95,
           "coverage_2std": (0.90, 0.99)}
RELATIVE = ("dlc_", "lsc_", "rms_acceleration_", "thrust_film_min_ratio")
LEVELS = (0.5, 0.68, 0.8, 0.9, 0.95, 0.99)


def train_response(data: Any, n_train: int | None = None, exclude: np.ndarray | None = None,
                   on_epoch: Callable[[str, int, float], None] | None = None, harmonic: bool = False,
                   **params: Any) -> ResponseSurrogate:
    """Fit on ``data`` (see ``response_frame``), without the rows ``exclude`` (a held-out part),
    on its first ``n_train`` points; ``params`` go to ``ResponseSurrogate``. ``harmonic``: the
    harmonic tier (``webgear.surrogates.response_harmonic.HarmonicResponseSurrogate``), which needs the
    harmonic balance's columns in the frame (``with_harmonic``) or computes them (slow)."""
    df, manifest, space, base = response_frame(data)
    if exclude is not None:
        df = df.drop(index=exclude).reset_index(drop=True)
    if n_train is not None:
        if isinstance(n_train, bool) or not isinstance(n_train, (int, np.integer)) or not 8 <= n_train <= len(df):
            raise InputError(Problem("n_train", n_train, f"must be an integer in [8, {len(df)}] (points in the data)"))
        df = df.iloc[:n_train]
    if harmonic:
        from .response_harmonic import HarmonicResponseSurrogate
        model = HarmonicResponseSurrogate(space, base, **params)
    else:
        model = ResponseSurrogate(space, base, **params)
    return model.fit(df, df, manifest=slim_manifest(manifest), on_epoch=on_epoch)


def holdout_rows(n: int, fraction: float, seed: int) -> np.ndarray:
    """Rows held out of a dataset for testing when no test dataset is given."""
    if not 0 < fraction < 1:
        raise InputError(Problem("holdout", fraction, "must be in (0, 1)"))
    return np.sort(np.random.default_rng(seed + 7919).permutation(n)[:max(1, int(round(n * fraction)))])


def errors_of(name: str, pred: np.ndarray, truth: np.ndarray) -> np.ndarray:
    """Relative error for DLC, LSC, RMS acceleration and the film ratio; absolute otherwise."""
    if name.startswith(RELATIVE):
        return np.abs(pred / truth - 1.0)
    return np.abs(pred - truth)


def _p95(e: np.ndarray) -> float | None:
    return float(np.percentile(e, 95)) if len(e) else None


def _summary(model: ResponseSurrogate, mean: np.ndarray, std: np.ndarray, truth: np.ndarray) -> dict[str, Any]:
    out = {}
    for j, c in enumerate(model.outputs_):
        e = errors_of(c, mean[:, j], truth[:, j])
        within = np.abs(mean[:, j] - truth[:, j]) <= 2.0 * std[:, j]
        out[c] = {"error": "relative" if c.startswith(RELATIVE) else "absolute", "p95": _p95(e),
                  "max": float(e.max()) if len(e) else None, "mean": float(e.mean()) if len(e) else None,
                  "within_2std": float(within.mean()) if len(e) else None}
    return out


def _balanced(conf: np.ndarray) -> float | None:
    rows = conf.sum(axis=1)
    present = rows > 0
    return float(np.mean(np.diag(conf)[present] / rows[present])) if present.sum() > 1 else None


def _classifier(pred: np.ndarray, labels: np.ndarray) -> dict[str, Any]:
    conf = np.zeros((3, 3), dtype=int)
    np.add.at(conf, (labels, pred), 1)
    motion = conf[:2, :2]
    fail = np.array([[conf[:2, :2].sum(), conf[:2, 2].sum()], [conf[2, :2].sum(), conf[2, 2]]])
    counts = {c: int(conf[i].sum()) for i, c in enumerate(CLASSES)}
    n = max(1, int(conf.sum()))
    return {"classes": list(CLASSES), "confusion": conf.tolist(), "counts": counts,
            "balanced_accuracy": _balanced(conf), "motion_confusion": motion.tolist(),
            "motion_balanced_accuracy": _balanced(motion), "failure_confusion": fail.tolist(),
            "failure_balanced_accuracy": _balanced(fail),
            "each_class_5pct": bool(all(v / n >= 0.05 for v in counts.values()))}


def _coverage_curve(mean: np.ndarray, std: np.ndarray, truth: np.ndarray) -> dict[str, list[float]]:
    from scipy.stats import norm
    z = np.abs(mean - truth) / np.maximum(std, 1e-300)
    return {"nominal": list(LEVELS), "observed": [float((z <= norm.ppf(0.5 + p / 2)).mean()) for p in LEVELS]}


def assess_response(model: ResponseSurrogate, data: Any, parity_points: int = 300, seed: int = 0) -> dict[str, Any]:
    """The quality record of ``model`` on the held-out ``data`` (see the module docstring)."""
    df, manifest, _, _ = response_frame(data)
    p = model.predict_all(df)
    labels = classes_of(df["status"].to_numpy(object), df["motion"].to_numpy(object))
    truth = np.column_stack([df[c].to_numpy(float) for c in model.outputs_])
    groups = {}
    for cls, name in ((0, "period_1"), (1, "other_motion")):
        rows = (labels == cls) & p.feasible & np.all(np.isfinite(truth), axis=1)
        groups[name] = {"n": int(rows.sum()), "errors": _summary(model, p.mean[rows], p.std[rows], truth[rows])}
    p1 = (labels == 0) & p.feasible & np.all(np.isfinite(truth), axis=1)
    m, s, t = p.mean[p1], p.std[p1], truth[p1]
    record: dict[str, Any] = {"n_test": int(len(df)), "test_data": manifest.get("name"),
                              "test_fingerprint_matches": fingerprint_of(manifest) == model_fingerprint(model),
                              **groups}
    k = model.outputs_.index("imbalance")
    low = np.argsort(t[:, k])[:max(1, int(math.ceil(len(t) / 10)))] if len(t) else np.array([], int)
    e = groups["period_1"]["errors"]
    record["headline"] = {
        "imbalance_abs_p95": e["imbalance"]["p95"],
        "imbalance_low_tenth_abs_p95": _p95(np.abs(m[low, k] - t[low, k])),
        "dlc_rel_p95": max((e[c]["p95"] or 0.0) for c in ("dlc_1", "dlc_2")) if len(t) else None,
        "lsc_rel_p95": max((e[c]["p95"] or 0.0) for c in ("lsc_1", "lsc_2")) if len(t) else None,
        "rms_acceleration_rel_p95": max((e[c]["p95"] or 0.0) for c in model.outputs_ if c.startswith("rms_")) if len(t)
        else None}
    record["meets"] = {key: (v is not None and v <= TARGETS[key]) for key, v in record["headline"].items()}
    buildable = labels >= 0
    record["classifier"] = _classifier(np.argmax(np.nan_to_num(p.proba[buildable & p.feasible], nan=0.0), axis=1),
                                       labels[buildable & p.feasible])
    record["feasibility"] = {"exact_feasible_data_infeasible": int((p.feasible & ~buildable).sum()),
                             "exact_infeasible_data_buildable": int((~p.feasible & buildable).sum()),
                             "agree": int((p.feasible == buildable).sum()), "n": int(len(df))}
    cov = {c: v["within_2std"] for c, v in groups["period_1"]["errors"].items()}
    record["calibration"] = {"within_2std": cov, "curve": _coverage_curve(m, s, t) if len(t) else None,
                             "all_in_band": bool(all(v is not None and TARGETS["coverage_2std"][0] <= v <=
                                                     TARGETS["coverage_2std"][1] for v in cov.values()))}
    pick = np.random.default_rng(seed).permutation(len(t))[:parity_points]
    record["parity"] = {c: {"truth": t[pick, j].tolist(), "pred": m[pick, j].tolist(), "std": s[pick, j].tolist()}
                        for j, c in enumerate(model.outputs_)}
    return record


def model_fingerprint(model: ResponseSurrogate) -> str | None:
    """The physics fingerprint of the data ``model`` was trained on (None without a manifest)."""
    return fingerprint_of(model.manifest_)


def learning_curve(train: Any, test: Any, sizes: list[int], progress: Callable[[int], None] | None = None,
                   **params: Any) -> list[dict[str, Any]]:
    """Held-out errors of models trained on the first ``n`` points of ``train``, per size."""
    rows = []
    for n in sizes:
        model = train_response(train, n_train=n, **params)
        rec = assess_response(model, test, parity_points=0)
        rows.append({"n_train": int(n), "n_regression": model.train_info_["n_regression"],
                     "train_s": model.train_info_["train_s"], "headline": rec["headline"],
                     "balanced_accuracy": rec["classifier"]["balanced_accuracy"],
                     "within_2std": rec["calibration"]["within_2std"]})
        if progress is not None:
            progress(n)
    return rows


def baselines(model: ResponseSurrogate, train: Any, test: Any, gp_points: int = 300, seed: int = 0,
              exclude: np.ndarray | None = None) -> dict[str, Any]:
    """scikit-learn baselines on the split ``model`` was trained on: ``HistGradientBoostingRegressor``
    per output and one ``GaussianProcessRegressor`` (anisotropic RBF + white noise, on at most
    ``gp_points`` training points), both on the model's features and latent outputs (the same
    transforms), errors measured like ``assess_response`` on the ok period-1 test points."""
    import time

    from sklearn.ensemble import HistGradientBoostingRegressor
    from sklearn.gaussian_process import GaussianProcessRegressor
    from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel

    def xy(data: Any, drop: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
        """Encoded features and latent targets of a dataset, rows ``drop`` left out."""
        df = response_frame(data)[0]
        if drop is not None:
            df = df.drop(index=drop).reset_index(drop=True)
        labels = classes_of(df["status"].to_numpy(object), df["motion"].to_numpy(object))
        Y = np.column_stack([df[c].to_numpy(float) for c in model.outputs_])
        rows = (labels == 0) & np.all(np.isfinite(Y), axis=1)
        cols = model.encoder.columns({k: df[k].to_numpy() for k in model.space.names})
        from .response_exact import exact_columns
        exact, feasible, _ = exact_columns(model.base, cols, model.mesh)
        st = model.statics(cols, exact, feasible)
        F = model.features(cols, exact, st)
        return F[rows].astype(float), Y[rows], model.offsets(st)[rows]

    Ftr, Ytr, Otr = xy(train, exclude)
    Fte, Yte, Ote = xy(test, None)
    Ztr = model.transform_.forward(Ytr - Otr)
    out: dict[str, Any] = {"n_train": int(len(Ftr)), "n_test": int(len(Fte))}
    t0 = time.perf_counter()
    Zh = np.column_stack([HistGradientBoostingRegressor(random_state=seed).fit(Ftr, Ztr[:, j]).predict(Fte)
                          for j in range(Ztr.shape[1])])
    out["hist_gradient_boosting"] = {"fit_s": time.perf_counter() - t0,
                                     "p95": _p95_table(model, model.transform_.inverse(Zh) + Ote, Yte)}
    pick = np.random.default_rng(seed).permutation(len(Ftr))[:gp_points]
    kernel = ConstantKernel() * RBF(length_scale=np.ones(Ftr.shape[1]), length_scale_bounds=(1e-2, 1e3)) \
        + WhiteKernel(1e-3, (1e-8, 1.0))
    t0 = time.perf_counter()
    import warnings

    from sklearn.exceptions import ConvergenceWarning
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ConvergenceWarning)  # a length scale at its bound: reported, not fatal
        gp = GaussianProcessRegressor(kernel, normalize_y=True, random_state=seed).fit(Ftr[pick], Ztr[pick])
    Zg = gp.predict(Fte)
    out["gaussian_process"] = {"fit_s": time.perf_counter() - t0, "n_fit": int(len(pick)),
                               "p95": _p95_table(model, model.transform_.inverse(Zg.reshape(len(Fte), -1)) + Ote, Yte)}
    out["ensemble"] = {"p95": _p95_table(model, model.predict_all_features(Fte, Ote), Yte)}
    return out


def _p95_table(model: ResponseSurrogate, pred: np.ndarray, truth: np.ndarray) -> dict[str, float | None]:
    from .response_net import project
    pred = project(model.outputs_, np.array(pred, dtype=float))
    return {c: _p95(errors_of(c, pred[:, j], truth[:, j])) for j, c in enumerate(model.outputs_)}


def gate_record(model: Any, data: Any) -> dict[str, Any]:
    """The harmonic tier's record on a held-out ``(frame, manifest)`` with the balance's columns
    (``with_harmonic``): ``assess_response``'s measures on the trusted period-1 points and on the
    flagged ones, and the gate against the full model's spline engagement (a stop engaged any
    part of the time)."""
    df, manifest, _, _ = response_frame(data)
    p = model.predict_all(df)
    trusted = np.asarray(p.trusted, bool)
    labels = classes_of(df["status"].to_numpy(object), df["motion"].to_numpy(object))
    p1 = (labels == 0) & p.feasible
    eng = (df["spline_engagement_fraction_1"].to_numpy(float) + df["spline_engagement_fraction_2"].to_numpy(float)) > 0
    conf = [[int((p1 & trusted & ~eng).sum()), int((p1 & ~trusted & ~eng).sum())],
            [int((p1 & trusted & eng).sum()), int((p1 & ~trusted & eng).sum())]]
    balanced = 0.5 * (conf[0][0] / max(1, sum(conf[0])) + conf[1][1] / max(1, sum(conf[1])))
    rec = {"n_period_1": int(p1.sum()), "n_trusted": int((p1 & trusted).sum()),
           "gate_confusion": {"rows": ["stops free", "a stop engages"], "columns": ["trusted", "flagged"],
                              "counts": conf},
           "gate_balanced_accuracy": float(balanced) if all(sum(r) for r in conf) else None,
           "engaged_fraction_max_of_trusted": float(np.max(
               np.fmax(df["spline_engagement_fraction_1"], df["spline_engagement_fraction_2"]).to_numpy(float)[
                   p1 & trusted], initial=0.0))}
    for name, keep in (("trusted", trusted), ("flagged", ~trusted)):
        sub = df[keep].reset_index(drop=True)
        r = assess_response(model, (sub, manifest))
        rec[name] = {"n_period_1": r["period_1"]["n"], "headline": r["headline"], "meets": r["meets"],
                     "calibration_within_2std": r["calibration"]["within_2std"]}
    return rec
