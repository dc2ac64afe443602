"""Bearing surrogate: accuracy, calibration and speed against the Reynolds solver, and against
scikit-learn baselines (a Gaussian process and gradient boosting) on the same split.

    PYTHONPATH=. python benchmarks/surrogate_bearing.py [--model bundled|FILE] [--train DIR] [--test DIR]

The datasets default to datasets/out/bearing_reynolds{,_test}; missing ones are generated first
from the shipped specs (datasets/specs/bearing_reynolds{,_test}.toml) on a local process pool.
The baselines see the same training points as the model (the first n points of the training
set; the GP at most --gp-max of them, its cost being cubic), the same input scaling and the
same output transforms, one regressor per latent output. Writes
benchmarks/results/surrogate_bearing.json.
"""

from __future__ import annotations

import argparse
import sys
import time
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from benchmarks._harness import best_time, write  # noqa: E402
from webgear.physics.datagen import LocalPoolExecutor, generate, get_evaluator, load_spec  # noqa: E402
from webgear.surrogates.bearing import OUTPUTS, BearingSurrogate  # noqa: E402
from webgear.surrogates.metrics import bearing_errors, coverage, summarise  # noqa: E402
from webgear.surrogates.train import assess_bearing, bearing_frame  # noqa: E402
from webgear.surrogates.transforms import InputScaler  # noqa: E402


def ensure(data: Path, spec: Path) -> Path:
    if not (data / "data.parquet").is_file():
        print(f"generating {data} from {spec} ...", flush=True)
        generate(load_spec(spec), data, LocalPoolExecutor(), resume=data.exists())
    return data


def _summary(pred: dict, std: dict | None, df) -> dict:
    s = summarise(bearing_errors(pred, df))
    out = {"errors": s, "coefficients_p99": max(s[k]["p99"] for k in OUTPUTS[2:]),
           "coefficients_max": max(s[k]["max"] for k in OUTPUTS[2:])}
    if std is not None:
        out["coverage"] = coverage(pred, std, df)["all"]
    return out


def baseline(kind: str, model, train_df, test_df) -> dict:
    """One scikit-learn regressor per latent output, with the surrogate's scaling and transforms."""
    from sklearn.ensemble import HistGradientBoostingRegressor
    from sklearn.exceptions import ConvergenceWarning
    from sklearn.gaussian_process import GaussianProcessRegressor
    from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel
    scaler, T = InputScaler(model.space), model.transform_
    F = scaler.transform({k: train_df[k].to_numpy() for k in model.space.names})
    Z = T.forward(np.column_stack([train_df[c].to_numpy(float) for c in OUTPUTS]))
    Ft = scaler.transform({k: test_df[k].to_numpy() for k in model.space.names})
    regs = []
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ConvergenceWarning)
        for j in range(Z.shape[1]):
            if kind == "gp":
                kernel = ConstantKernel(1.0) * RBF(np.ones(F.shape[1]), (1e-2, 1e2)) + WhiteKernel(1e-6, (1e-10, 1e-1))
                reg = GaussianProcessRegressor(kernel, normalize_y=True, random_state=0)
            else:
                reg = HistGradientBoostingRegressor(max_iter=2000, learning_rate=0.05, max_leaf_nodes=31,
                                                    early_stopping=True, random_state=0)
            regs.append(reg.fit(F, Z[:, j]))
    train_s = time.perf_counter() - t0
    t0 = time.perf_counter()
    if kind == "gp":
        outs = [r.predict(Ft, return_std=True) for r in regs]
        Zm, Zs = np.column_stack([o[0] for o in outs]), np.column_stack([o[1] for o in outs])
    else:
        Zm, Zs = np.column_stack([r.predict(Ft) for r in regs]), None
    infer_s = time.perf_counter() - t0
    Y = T.inverse(Zm)
    pred = dict(zip(OUTPUTS, Y.T))
    std = None
    if Zs is not None:  # latent std to physical by sampling the latent Gaussian (64 draws)
        rng = np.random.default_rng(0)
        draws = T.inverse(Zm[None] + Zs[None] * rng.standard_normal((64,) + Zm.shape))
        std = dict(zip(OUTPUTS, draws.std(axis=0).T))
    return {"n_train": len(train_df), "train_s": train_s, "inference_s_per_set": infer_s / len(test_df),
            **_summary(pred, std, test_df)}


def speed(sur: BearingSurrogate, n: int, n_solver: int) -> dict:
    rng = np.random.default_rng(0)
    (l0, l1), (e0, e1) = sur.ld_range, sur.eccentricity_range
    ld, e = np.exp(rng.uniform(np.log(l0), np.log(l1), n)), rng.uniform(e0, e1, n)
    sur.dimensionless(ld[:1000], e[:1000])  # warm up torch
    t_sur = best_time(lambda: sur.dimensionless(ld, e, "reynolds"), repeat=5)
    # the physics the model was trained on, built as the dataset built it
    ev_info = sur.model.manifest_.get("evaluator") or {}
    ev = get_evaluator(ev_info.get("name", "bearing.reynolds"), _settings(ev_info.get("settings") or {}), fresh=True)
    m = slice(0, n_solver)
    t0 = time.perf_counter()
    ev({"ld": ld[m], "eccentricity": e[m], "cavitation": np.array(["reynolds"] * n_solver, dtype=object)})
    t_solver = (time.perf_counter() - t0) / n_solver
    return {"batch": n, "surrogate_sets_per_s": n / t_sur, "surrogate_s_per_set": t_sur / n,
            "solver": ev.name, "solver_settings": ev.settings, "solver_s_per_set": t_solver,
            "solver_sets_per_s": 1.0 / t_solver, "solver_points_timed": n_solver,
            "ratio_surrogate_over_solver": t_solver / (t_sur / n), "target_sets_per_s": 100_000}


def _settings(settings: dict) -> dict:
    """Resolved settings as recorded in a manifest, less the unset ones."""
    return {k: v for k, v in settings.items() if v not in (None, [], {})}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--model", default="bundled")
    ap.add_argument("--train", default=str(ROOT / "datasets" / "out" / "bearing_reynolds"))
    ap.add_argument("--test", default=str(ROOT / "datasets" / "out" / "bearing_reynolds_test"))
    ap.add_argument("--gp-max", type=int, default=1024)
    ap.add_argument("--batch", type=int, default=100_000)
    ap.add_argument("--solver-points", type=int, default=64)
    args = ap.parse_args()
    specs = ROOT / "datasets" / "specs"
    train = ensure(Path(args.train), specs / "bearing_reynolds.toml")
    test = ensure(Path(args.test), specs / "bearing_reynolds_test.toml")
    sur = BearingSurrogate.load(args.model)
    info = sur.model.train_info_
    acc = assess_bearing(sur, test)
    train_df, _, _ = bearing_frame(train)
    test_df, _, _ = bearing_frame(test)
    n_used = info["n_train"] + info["n_val"]
    t0 = time.perf_counter()
    sur.dimensionless(test_df["ld"].to_numpy(), test_df["eccentricity"].to_numpy(), "reynolds")
    mlp_infer = (time.perf_counter() - t0) / len(test_df)
    result = {
        "model": args.model, "model_train_points": n_used, "model_train_s": info["train_s"],
        "model_epochs": info["epochs_run"], "model_inference_s_per_set": mlp_infer,
        "accuracy": acc, "speed": speed(sur, args.batch, args.solver_points),
        "baselines": {"gaussian_process": baseline("gp", sur.model, train_df.iloc[:min(n_used, args.gp_max)], test_df),
                      "gradient_boosting": baseline("gbr", sur.model, train_df.iloc[:n_used], test_df)},
    }
    write("surrogate_bearing", result)


if __name__ == "__main__":
    main()
