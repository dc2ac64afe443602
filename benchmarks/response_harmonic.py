"""Does the linear harmonic balance help the response surrogate? A study on the shipped datasets.

    PYTHONPATH=. python benchmarks/response_harmonic.py --train datasets/out/web_design \\
        --test datasets/out/web_design_holdout [--cache DIR] [--members 5]
    -> benchmarks/results/response_harmonic.json

For every buildable point of both datasets the model is built (``build_model``, the dataset's own
settings: learned bearing, LTCA reuse) and solved by ``physics.dynamics.harmonic`` (one build,
Hill's method over 8 mesh harmonics and the higher ones alone: about 50 ms a design, where the
full model's time integration takes 0.3-0.7 s). Then, on
the same training and held-out sets, with ``assess_response``'s measures:

1. ``harmonic_alone``: the harmonic balance's own DLC, LSC, imbalance and RMS acceleration
   against the full model (no learning);
2. ``shipped_features``: the response surrogate as shipped (encoded space, exact ring
   stiffnesses, exact static share; imbalances over the static mean-load imbalance);
3. ``harmonic_features``: the same networks with the harmonic balance's outputs as 21 more
   inputs (log of the positive ones, standardised);
4. ``harmonic_features_and_offset``: 3, and the imbalance learned over the harmonic balance's
   imbalance instead of the static one;
5. ``harmonic_residual``: 4, and DLC, LSC and RMS acceleration learned as their ratio to the
   harmonic balance's (the prediction is the harmonic value times the learned ratio).

The harmonic features are computed per design here, so 3 and 4 are not yet a shippable
surrogate: prediction would need them batched (see docs/response.md, "Next").
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from benchmarks._harness import write  # noqa: E402

HB_COLUMNS = tuple(f"hb_{k}_{i}" for i in (1, 2) for k in ("dlc", "lsc", "rms", "mean", "peak", "extra", "h1", "h2",
                                                         "h3")) + ("hb_imbalance",)
_POSITIVE = ("hb_dlc", "hb_lsc", "hb_rms", "hb_mean", "hb_peak", "hb_extra", "hb_h")


def _features_of(h) -> dict[str, float]:
    out: dict[str, float] = {"hb_imbalance": float(h.imbalance)}
    for i in (0, 1):
        s = f"_{i + 1}"
        out["hb_dlc" + s], out["hb_lsc" + s] = float(h.dlc[i]), float(h.lsc[i])
        out["hb_rms" + s], out["hb_mean" + s] = float(h.rms_acceleration_m_per_s2[i]), float(h.mean_share[i])
        out["hb_peak" + s], out["hb_extra" + s] = float(h.mesh_periodic_peak[i]), float(h.extra_amplitude[i])
        for n in range(3):
            out[f"hb_h{n + 1}" + s] = float(h.harmonics[i, n])
    return out


def _chunk(args: tuple[list[dict[str, Any]], dict[str, Any]]) -> list[dict[str, float]]:
    import webgear  # noqa: F401 -- registers the bearing surrogate
    from physics.datagen.response import design_of, resolve_settings
    from physics.dynamics.harmonic import harmonic_response
    from physics.dynamics.model import build_model
    from physics.plugins import load_target
    rows, settings = args
    resolved, base, opts, _ = resolve_settings(settings)
    if resolved["bearing"] == "surrogate":
        opts = opts.updated(bearing=load_target(resolved["bearing_loader"]))
    else:
        opts = opts.updated(bearing=resolved["bearing"])
    out = []
    for r in rows:
        try:
            out.append(_features_of(harmonic_response(build_model(design_of(base, r), options=opts))))
        except Exception:  # noqa: BLE001 -- a design the model refuses gets no features (NaN)
            out.append({})
    return out


def harmonic_frame(data: str, cache: Path | None, workers: int):
    """The dataset's frame with the harmonic-balance columns (NaN on infeasible rows), its
    manifest, space and base design."""
    import pandas as pd

    from surrogates.response_quality import response_frame
    df, manifest, space, base = response_frame(data)
    path = None if cache is None else cache / f"{manifest.get('name')}_harmonic.parquet"
    if path is not None and path.exists():
        hb = pd.read_parquet(path)
    else:
        todo = np.flatnonzero(df["status"].to_numpy(object) != "infeasible")
        rows = [{k: df[k].iloc[i] for k in space.names} for i in todo]
        settings = manifest["evaluator"]["settings"]
        chunks = [rows[s:s + 64] for s in range(0, len(rows), 64)]
        from concurrent.futures import ProcessPoolExecutor

        from tqdm import tqdm
        res: list[dict[str, float]] = []
        with ProcessPoolExecutor(workers) as pool:
            for part in tqdm(pool.map(_chunk, [(c, settings) for c in chunks]), total=len(chunks),
                             desc=f"harmonic balance {manifest.get('name')}", unit="chunk"):
                res += part
        hb = pd.DataFrame(index=range(len(df)), columns=list(HB_COLUMNS), dtype=float)
        hb.iloc[todo] = pd.DataFrame(res, columns=list(HB_COLUMNS)).to_numpy(float)
        if path is not None:
            path.parent.mkdir(parents=True, exist_ok=True)
            hb.to_parquet(path)
    return pd.concat([df.reset_index(drop=True), hb.reset_index(drop=True)], axis=1), manifest, space, base


def harmonic_surrogate_class():
    from surrogates.response import ResponseSurrogate

    class HarmonicFeatureSurrogate(ResponseSurrogate):
        """The response surrogate with the harmonic-balance columns of its input frame as extra
        inputs (and, with ``hb_offset``, the imbalance learned over the harmonic one)."""

        hb_offset = False
        hb_ratio = False
        RATIO = {f"{k}_{i}": f"hb_{h}_{i}" for i in (1, 2) for k, h in (("dlc", "dlc"), ("lsc", "lsc"),
                                                                       ("rms_acceleration", "rms"))}

        def _ratio_col(self, out: str) -> str | None:
            key = out.replace("_m_per_s2", "")
            return self.RATIO.get(key) if self.hb_ratio else None

        def _grab(self, X: Any) -> None:
            self._hb_now = np.column_stack([np.asarray(X[c], float) for c in HB_COLUMNS])

        def fit(self, X, Y=None, manifest=None, on_epoch=None):
            self._grab(X)
            H = self._hb_raw()
            self.hb_mean_ = np.nanmean(H, axis=0)
            sd = np.nanstd(H, axis=0)
            self.hb_scale_ = np.where(sd > 0, sd, 1.0)
            Y = X if Y is None else Y
            if self.hb_ratio:
                Y = Y.copy()
                for c in Y.columns:
                    r = self._ratio_col(c)
                    if r is not None:
                        Y[c] = Y[c] / Y[r]
            return super().fit(X, Y, manifest, on_epoch)

        def predict_all(self, X):
            p = super().predict_all(X)
            if self.hb_ratio:
                for j, c in enumerate(self.outputs_):
                    r = self._ratio_col(c)
                    if r is not None:
                        v = self._hb_now[:, HB_COLUMNS.index(r)]
                        p.mean[:, j] *= v
                        p.std[:, j] *= v
            return p

        def values(self, X):
            self._grab(X)
            return super().values(X)

        def _hb_raw(self) -> np.ndarray:
            H = self._hb_now.copy()
            for j, c in enumerate(HB_COLUMNS):
                if c.startswith(_POSITIVE):
                    with np.errstate(divide="ignore", invalid="ignore"):
                        H[:, j] = np.log(H[:, j])
                else:
                    H[:, j] = np.arcsinh(H[:, j] / 0.01)
            return H

        def _features(self, cols, exact, statics, checked=False):
            F = super()._features(cols, exact, statics, checked)
            Z = (self._hb_raw() - self.hb_mean_) / self.hb_scale_
            return np.hstack([F, np.nan_to_num(Z, nan=0.0, posinf=0.0, neginf=0.0).astype(np.float32)])

        def _offsets(self, st):
            out = super()._offsets(st)
            if self.hb_offset:
                j = self.outputs_.index("imbalance")
                out[:, j] = np.nan_to_num(self._hb_now[:, HB_COLUMNS.index("hb_imbalance")])
            return out

    return HarmonicFeatureSurrogate


def _alone(test_df) -> dict[str, Any]:
    ok = (test_df["status"] == "ok") & (test_df["motion"] == "period-1") & test_df["hb_dlc_1"].notna()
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
    ap.add_argument("--cache", type=Path, help="folder for the harmonic-balance columns (reused when present)")
    ap.add_argument("--members", type=int, default=5)
    ap.add_argument("--workers", type=int, default=len(os.sched_getaffinity(0)))
    args = ap.parse_args()
    import webgear  # noqa: F401
    from surrogates.response import ResponseSurrogate
    from surrogates.response_quality import assess_response, slim_manifest

    t = time.perf_counter()
    train, man_tr, space, base = harmonic_frame(args.train, args.cache, args.workers)
    test, man_te, _, _ = harmonic_frame(args.test, args.cache, args.workers)
    t_hb = time.perf_counter() - t
    n_hb = int(train["hb_dlc_1"].notna().sum() + test["hb_dlc_1"].notna().sum())
    result: dict[str, Any] = {"train": man_tr.get("name"), "test": man_te.get("name"),
                              "harmonic_balance_s": t_hb, "harmonic_balance_designs": n_hb,
                              "harmonic_alone": _alone(test)}
    print("harmonic balance alone:", result["harmonic_alone"], flush=True)
    HB = harmonic_surrogate_class()
    for name, cls, offset, ratio in (("shipped_features", ResponseSurrogate, False, False),
                                     ("harmonic_features", HB, False, False),
                                     ("harmonic_features_and_offset", HB, True, False),
                                     ("harmonic_residual", HB, True, True)):
        t = time.perf_counter()
        model = cls(space, base, members=args.members)
        if offset:
            model.hb_offset = True
        if ratio:
            model.hb_ratio = True
        model.fit(train, train, manifest=slim_manifest(man_tr))
        rec = assess_response(model, (test, man_te))
        result[name] = {"train_s": time.perf_counter() - t, "headline": rec["headline"],
                        "calibration_within_2std": rec["calibration"]["within_2std"],
                        "errors": {k: v["p95"] for k, v in rec["period_1"]["errors"].items()},
                        "n_test_period_1": rec["period_1"]["n"]}
        print(name, rec["headline"], flush=True)
    write("response_harmonic", result)
    return 0


if __name__ == "__main__":
    sys.exit(main())
