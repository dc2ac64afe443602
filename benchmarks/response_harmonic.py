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
prediction of the held-out set.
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
    args = ap.parse_args()
    import webgear  # noqa: F401
    from surrogates.response import ResponseSurrogate
    from surrogates.response_harmonic import HarmonicResponseSurrogate, gate_record, harmonic_file, with_harmonic
    from surrogates.response_quality import assess_response, slim_manifest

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
    from surrogates.response_quality import response_frame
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
    write("response_harmonic", result)
    return 0


if __name__ == "__main__":
    sys.exit(main())
