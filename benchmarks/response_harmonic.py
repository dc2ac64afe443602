"""The response surrogate's harmonic tier against its fast tier, on the shipped datasets.

    PYTHONPATH=. python benchmarks/response_harmonic.py --train datasets/out/web_design \\
        --test datasets/out/web_design_holdout [--members 5] [--samples 96 --parametric 8]
    -> benchmarks/results/response_harmonic.json

Both datasets get the harmonic balance of every buildable point first (``webgear dataset
harmonic``; stored beside the data, reused when there). Then, with ``assess_response``'s measures
on the same 1383 held-out ok period-1 designs:

1. ``harmonic_alone``: the balance's own DLC, LSC, imbalance and RMS acceleration against the
   full model, on every period-1 design and on those whose spline stops stay below their
   clearance in the balance (``stop_reach <= 1``: the tier's gate);
2. ``fast_tier``: ``ResponseSurrogate`` as shipped;
3. ``harmonic_tier``: ``HarmonicResponseSurrogate`` (the balance as inputs, DLC/LSC/RMS as ratios
   to it, the imbalance over it), on every period-1 design and on its trusted ones, with the
   gate's confusion against the full model's spline engagement (``gate_record``);

and the time each takes: the balance per design (the columns' computation), training, and
prediction of held-out designs with the balance computed (``prediction``). Then

4. ``learning_curve``: the harmonic tier on the first n training points (``--sizes``), its errors on
   the trusted held-out designs;
5. ``materials``: both tiers on designs whose ring is a library material no training point had
   (PEEK, glass/epoxy, Ti-6Al-4V; 96 Sobol' points each, solved by the full model into ``--work``,
   the folders ``benchmarks/response_study.py`` uses);
6. ``baselines``: scikit-learn on the harmonic tier's own features and latent outputs (the ratios
   to the balance, the imbalance over it), trained on the trusted training designs (the rows of
   the tier's trusted ensemble), errors on the trusted held-out designs:
   ``HistGradientBoostingRegressor`` per output and a ``GaussianProcessRegressor`` (anisotropic RBF
   + white noise) on 300 training points.
"""


from __future__ import annotations

import argparse
import os
import sys
import time
from typing import Any

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from benchmarks._harness import write  # noqa: E402


def harmonic_baselines(model, train, test, gp_points: int = 300, seed: int = 0) -> dict[str, Any]:
    """Gradient boosting and a GP on the harmonic tier's features and latent outputs, scored like
    ``gate_record``'s trusted headline (p95 of each output on the trusted ok period-1 test rows)."""
    import warnings

    from sklearn.ensemble import HistGradientBoostingRegressor
    from sklearn.exceptions import ConvergenceWarning
    from sklearn.gaussian_process import GaussianProcessRegressor
    from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel

    from webgear.surrogates.response import classes_of
    from webgear.surrogates.response_exact import exact_columns
    from webgear.surrogates.response_harmonic import HB_COLUMNS, RATIO
    from webgear.surrogates.response_net import project
    from webgear.surrogates.response_quality import errors_of

    def xy(df, trusted_only):
        labels = classes_of(df["status"].to_numpy(object), df["motion"].to_numpy(object))
        Y = np.column_stack([df[c].to_numpy(float) for c in model.outputs_])
        H = np.column_stack([df[c].to_numpy(float) for c in HB_COLUMNS])
        cols = model.encoder.columns({k: df[k].to_numpy() for k in model.space.names})
        exact, feasible, _ = exact_columns(model.base, cols, model.mesh)
        st = model.statics(cols, exact, feasible)
        model._hb_now = H
        try:
            F, O = model.features(cols, exact, st), model.offsets(st)
        finally:
            del model._hb_now
        R = np.ones_like(Y)
        for j, c in enumerate(model.outputs_):
            hb = RATIO.get(c.replace("_m_per_s2", ""))
            if hb is not None:
                R[:, j] = H[:, HB_COLUMNS.index(hb)]
        rows = (labels == 0) & np.all(np.isfinite(Y), axis=1) & np.all(np.isfinite(H), axis=1)
        if trusted_only:
            rows &= model._trusted(H)
        return F[rows].astype(float), Y[rows], O[rows], R[rows]

    # trained on the rows the tier's trusted ensemble learns (the trusted training designs), in its
    # latent outputs: the same data and targets as the networks that answer the scored designs
    Ftr, Ytr, Otr, Rtr = xy(train, True)
    Fte, Yte, Ote, Rte = xy(test, True)
    tf = model.transform_trusted_
    Ztr = tf.forward(Ytr / Rtr - Otr)
    heads = {"imbalance": "imbalance_abs_p95", "dlc": "dlc_rel_p95", "lsc": "lsc_rel_p95",
             "rms_acceleration": "rms_acceleration_rel_p95"}

    def score(Z):
        pred = project(model.outputs_, (tf.inverse(Z) + Ote) * Rte)
        p95 = {c: float(np.percentile(errors_of(c, pred[:, j], Yte[:, j]), 95)) for j, c in enumerate(model.outputs_)}
        return {h: max(v for c, v in p95.items() if c == k or c.startswith(k + "_")) for k, h in heads.items()}

    out: dict[str, Any] = {"n_train": int(len(Ftr)), "n_test_trusted": int(len(Fte))}
    t0 = time.perf_counter()
    Zh = np.column_stack([HistGradientBoostingRegressor(random_state=seed).fit(Ftr, Ztr[:, j]).predict(Fte)
                          for j in range(Ztr.shape[1])])
    out["hist_gradient_boosting"] = {"fit_s": time.perf_counter() - t0, "trusted": score(Zh)}
    pick = np.random.default_rng(seed).permutation(len(Ftr))[:gp_points]
    kernel = ConstantKernel() * RBF(length_scale=np.ones(Ftr.shape[1]), length_scale_bounds=(1e-2, 1e3)) \
        + WhiteKernel(1e-3, (1e-8, 1.0))
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ConvergenceWarning)
        gp = GaussianProcessRegressor(kernel, normalize_y=True, random_state=seed).fit(Ftr[pick], Ztr[pick])
    out["gaussian_process"] = {"fit_s": time.perf_counter() - t0, "n_train": int(len(pick)),
                               "trusted": score(gp.predict(Fte))}
    return out


def _alone(test_df, keep=None) -> dict[str, Any]:
    ok = (test_df["status"] == "ok") & (test_df["motion"] == "period-1") & test_df["hb_dlc_1"].notna()
    if keep is not None:
        ok &= keep
    t = test_df[ok]
    rel = lambda a, b: np.abs(t[a].to_numpy(float) / t[b].to_numpy(float) - 1)  # noqa: E731
    p95 = lambda e: float(np.percentile(e, 95))  # noqa: E731
    imb = np.abs(t["hb_imbalance"].to_numpy(float) - t["imbalance"].to_numpy(float))
    low = t["imbalance"].to_numpy(float) <= np.percentile(t["imbalance"].to_numpy(float), 10)
    return {"n": int(ok.sum()), "imbalance_abs_p95": p95(imb), "imbalance_low_tenth_abs_p95": p95(imb[low]),
            "dlc_rel_p95": max(p95(rel(f"hb_dlc_{i}", f"dlc_{i}")) for i in (1, 2)),
            "dlc_signed_median": float(np.median(t["hb_dlc_1"] / t["dlc_1"] - 1)),
            "lsc_rel_p95": max(p95(rel(f"hb_lsc_{i}", f"lsc_{i}")) for i in (1, 2)),
            "rms_acceleration_rel_p95": max(p95(rel(f"hb_rms_{i}", f"rms_acceleration_{i}_m_per_s2")) for i in (1, 2))}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--train", required=True)
    ap.add_argument("--test", required=True)
    ap.add_argument("--members", type=int, default=5)
    ap.add_argument("--samples", type=int, default=96)
    ap.add_argument("--parametric", type=int, default=8)
    ap.add_argument("--workers", type=int, default=len(os.sched_getaffinity(0)))
    ap.add_argument("--sizes", default="512,1024,2048,4096")
    ap.add_argument("--material-points", type=int, default=96)
    ap.add_argument("--work", default=os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                                   "datasets", "out", "response_study"))
    ap.add_argument("--prediction-designs", type=int, default=200)
    ap.add_argument("--skip", default="", help="comma-separated steps to skip: curve,materials,prediction,baselines")
    args = ap.parse_args()
    skip = set(filter(None, args.skip.split(",")))
    import webgear  # noqa: F401
    from webgear.surrogates.response import ResponseSurrogate
    from webgear.surrogates.response_harmonic import HarmonicResponseSurrogate, harmonic_file, with_harmonic
    from webgear.surrogates.response_quality import gate_record
    from webgear.surrogates.response_quality import assess_response, slim_manifest

    hb_kw = {"samples": args.samples, "parametric": args.parametric}
    timing: dict[str, Any] = {}
    frames = {}
    for tag, path in (("train", args.train), ("test", args.test)):
        there = harmonic_file(path, **hb_kw).exists()
        t = time.perf_counter()
        frames[tag] = with_harmonic(path, workers=args.workers, **hb_kw)
        if not there:
            n = int(frames[tag][0]["hb_dlc_1"].notna().sum())
            timing[f"harmonic_balance_{tag}"] = {"designs": n, "s": time.perf_counter() - t,
                                                 "designs_per_s": n / (time.perf_counter() - t)}
    (train, man_tr), (test, man_te) = frames["train"], frames["test"]
    from webgear.surrogates.response_quality import response_frame
    _, _, space, base = response_frame(args.train)
    reach = np.fmax(test["hb_reach_1"].to_numpy(float), test["hb_reach_2"].to_numpy(float))
    result: dict[str, Any] = {"train": man_tr.get("name"), "test": man_te.get("name"), "harmonic_settings": hb_kw,
                              "harmonic_alone": _alone(test),
                              "harmonic_alone_gate_passed": _alone(test, reach <= 1), "timing": timing}
    print("harmonic balance alone:", result["harmonic_alone"], "\n  gate passed:", result["harmonic_alone_gate_passed"],
          flush=True)
    for name, cls, kw in (("fast_tier", ResponseSurrogate, {}), ("harmonic_tier", HarmonicResponseSurrogate, hb_kw)):
        t = time.perf_counter()
        model = cls(space, base, members=args.members, **kw).fit(train, train, manifest=slim_manifest(man_tr))
        train_s = time.perf_counter() - t
        t = time.perf_counter()
        rec = assess_response(model, (test, man_te))
        entry = {"train_s": train_s, "assess_s": time.perf_counter() - t, "headline": rec["headline"],
                 "meets": rec["meets"], "calibration_within_2std": rec["calibration"]["within_2std"],
                 "errors": {k: v["p95"] for k, v in rec["period_1"]["errors"].items()},
                 "n_test_period_1": rec["period_1"]["n"]}
        if cls is HarmonicResponseSurrogate:
            entry["gate"] = gate_record(model, (test, man_te))
        result[name] = entry
        print(name, rec["headline"], flush=True)
        if "gate" in entry:
            print("  trusted:", entry["gate"]["trusted"]["headline"], entry["gate"]["gate_confusion"]["counts"],
                  flush=True)
    harmonic_model = model
    if "baselines" not in skip:
        result["baselines"] = harmonic_baselines(harmonic_model, train, test)
        print("baselines (trusted):", {k: v["trusted"] for k, v in result["baselines"].items() if isinstance(v, dict)},
              flush=True)
    if "prediction" not in skip:
        # the tier's own speed: the balance computed for each design (not read from the frame)
        from webgear.surrogates.response_harmonic import HB_COLUMNS
        rows = test[test["status"] != "infeasible"].head(args.prediction_designs).drop(columns=list(HB_COLUMNS))
        t = time.perf_counter()
        harmonic_model.workers = args.workers
        harmonic_model.predict_all(rows)
        dt = time.perf_counter() - t
        result["prediction"] = {"designs": len(rows), "s": dt, "designs_per_s": len(rows) / dt,
                                "workers": args.workers}
        print("harmonic tier prediction:", result["prediction"], flush=True)
    if "curve" not in skip:
        result["learning_curve"] = []
        for n in [int(x) for x in args.sizes.split(",") if int(x) <= len(train)]:
            part = train.iloc[:n]
            t = time.perf_counter()
            m = HarmonicResponseSurrogate(space, base, members=args.members, **hb_kw).fit(
                part, part, manifest=slim_manifest(man_tr))
            train_s = time.perf_counter() - t
            g = gate_record(m, (test, man_te))
            result["learning_curve"].append({"n_points": n, "n_regression": m.train_info_["n_regression"],
                                             "train_s": train_s, "trusted": g["trusted"]["headline"],
                                             "all_period_1": assess_response(m, (test, man_te))["headline"]})
            print("curve", n, result["learning_curve"][-1]["trusted"], flush=True)
    if "materials" not in skip:
        from pathlib import Path

        from benchmarks.response_study import MATERIALS, material_points
        from webgear.physics.datagen import LocalPoolExecutor, generate, load_spec
        from webgear.physics.materials import library
        spec = load_spec(os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "datasets",
                                      "specs", "web_design.toml"))
        lib = library()
        result["materials"] = {}
        fast = ResponseSurrogate(space, base, members=args.members).fit(train, train, manifest=slim_manifest(man_tr))
        for i, name in enumerate(MATERIALS):
            pts = material_points(space, lib[name], args.material_points, 51000 + i)
            folder = Path(args.work) / f"material_{name}"
            generate(spec.with_points(pts, name=f"web_design_{name}"), folder, LocalPoolExecutor(args.workers),
                     resume=folder.exists(), progress=False)
            frame = with_harmonic(folder, workers=args.workers, progress=False, **hb_kw)
            g = gate_record(harmonic_model, frame)
            result["materials"][name] = {
                "fast_tier": assess_response(fast, frame, parity_points=0)["headline"],
                "harmonic_tier": assess_response(harmonic_model, frame, parity_points=0)["headline"],
                "harmonic_tier_trusted": g["trusted"]["headline"], "n_period_1": g["n_period_1"],
                "n_trusted": g["n_trusted"], "gate_confusion": g["gate_confusion"]["counts"],
                "calibration_trusted": g["trusted"]["calibration_within_2std"]}
            print("material", name, result["materials"][name]["harmonic_tier_trusted"], g["gate_confusion"]["counts"],
                  flush=True)
    write("response_harmonic", result)
    return 0


if __name__ == "__main__":
    sys.exit(main())
