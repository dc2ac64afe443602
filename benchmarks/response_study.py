"""The shipped response surrogate's study: learning curve, baselines, held-out materials, active
learning against Sobol' at equal budget, and the model file itself.

    python benchmarks/response_study.py --train datasets/out/web_design --test datasets/out/web_design_holdout \
        [--work datasets/out/response_study] [--ship webgear/surrogates/data/response_located.pt]

(``make response-model`` generates both datasets -- ``webgear dataset generate`` resumes -- and
runs this.) Steps, each written to ``benchmarks/results/response_study.json``:

1. learning curve: models on the first n points of the Sobol' training set (a prefix of a
   scrambled Sobol' sequence is itself a Sobol' set), errors on the held-out set;
2. the shipped model: every training point, its quality record on the held-out set (stored in
   the file), training time, batch prediction speed (100,000 designs);
3. baselines on the same split: gradient boosting and a Gaussian process (``baselines``);
4. materials no training point had: the library's PEEK, glass/epoxy and titanium rings on
   Sobol' points of the space (geometry, grooves, web, timing, operating point), solved by the
   full model here and predicted;
5. active learning (``webgear.surrogates.active``) from the first ``--al-initial`` points, against the
   first ``al_initial + rounds * batch`` Sobol' points: errors on the held-out set, overall and
   in the lowest-imbalance tenth.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

MATERIALS = ("peek", "glass_epoxy_qi", "ti6al4v")


def _headline(rec: dict) -> dict:
    return {**rec["headline"], "n_period_1": rec["period_1"]["n"], "within_2std": rec["calibration"]["within_2std"],
            "balanced_accuracy": rec["classifier"]["balanced_accuracy"], "class_counts": rec["classifier"]["counts"]}


def material_points(space, material, n: int, seed: int) -> dict:
    """Sobol' points of ``space`` with the virtual material set to a library material's properties."""
    from webgear.physics.datagen import sample
    pts = sample(space, n, seed)
    pts.pop("stratum")
    props = {"material.youngs_modulus_Pa": material.E, "material.poisson_ratio": material.nu,
             "material.density_kg_per_m3": material.density_kg_per_m3, "material.damping_ratio": material.damping_ratio,
             "material.allowable_shear_strain": material.allowable_shear_stress_Pa / material.G}
    for k, v in props.items():
        pts[k] = np.full(n, float(v))
    return pts


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--train", required=True)
    ap.add_argument("--test", required=True)
    ap.add_argument("--spec", default=str(ROOT / "datasets/specs/web_design.toml"))
    ap.add_argument("--work", default=str(ROOT / "datasets/out/response_study"))
    ap.add_argument("--ship", default=None, help="write the shipped model here (e.g. webgear/surrogates/data/response_located.pt)")
    ap.add_argument("--sizes", default="512,1024,2048,4096")
    ap.add_argument("--material-points", type=int, default=96)
    ap.add_argument("--al-initial", type=int, default=512)
    ap.add_argument("--al-batch", type=int, default=256)
    ap.add_argument("--al-rounds", type=int, default=2)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--skip", default="", help="comma-separated steps to skip: curve,baselines,materials,active")
    a = ap.parse_args()
    skip = set(filter(None, a.skip.split(",")))

    import webgear  # noqa: F401 -- registers the bundled bearing surrogate for the evaluations
    from _harness import write
    from webgear.physics.datagen import LocalPoolExecutor, generate, load_spec
    from webgear.physics.materials import library
    from webgear.surrogates.active import run_active
    from webgear.surrogates.response import ResponseSurrogate
    from webgear.surrogates.response_io import slim_manifest
    from webgear.surrogates.response_quality import assess_response, baselines, learning_curve, response_frame, train_response
    from surrogate_response import _speed

    work = Path(a.work)
    work.mkdir(parents=True, exist_ok=True)
    df, manifest, space, base = response_frame(a.train)
    test = response_frame(a.test)
    out: dict = {"train": manifest.get("name"), "test": test[1].get("name"), "n_train_points": len(df),
                 "n_test_points": len(test[0]), "train_status": df["status"].value_counts().to_dict(),
                 "test_status": test[0]["status"].value_counts().to_dict(),
                 "test_motion": test[0]["motion"].value_counts().to_dict()}
    sizes = [int(s) for s in a.sizes.split(",") if int(s) <= len(df)]
    if "curve" not in skip:
        out["learning_curve"] = learning_curve(a.train, a.test, sizes, progress=lambda n: print("curve", n, flush=True))
    t = time.perf_counter()
    model = train_response(a.train)
    train_wall = time.perf_counter() - t
    rec = assess_response(model, a.test)
    out["shipped"] = {"n_train": len(df), "train_wall_s": train_wall, "train": model.train_info_,
                      "headline": _headline(rec), "period_1_errors": rec["period_1"]["errors"],
                      "other_motion": rec["other_motion"], "classifier": rec["classifier"],
                      "calibration": rec["calibration"], "feasibility": rec["feasibility"],
                      "speed": _speed(model, space), "load_average": os.getloadavg()}
    print("shipped", json.dumps(out["shipped"]["headline"]), flush=True)
    if "baselines" not in skip:
        out["baselines"] = baselines(model, a.train, a.test)
    spec = load_spec(a.spec)
    if "materials" not in skip:
        lib = library()
        out["materials"] = {}
        for i, name in enumerate(MATERIALS):
            pts = material_points(space, lib[name], a.material_points, 51000 + i)
            mspec = spec.with_points(pts, name=f"web_design_{name}")
            folder = work / f"material_{name}"
            res = generate(mspec, folder, LocalPoolExecutor(a.workers), resume=folder.exists(), progress=False)
            r = assess_response(model, folder, parity_points=0)
            out["materials"][name] = {"status": res.data["status"].value_counts().to_dict(), "headline": _headline(r)}
            print("material", name, json.dumps(out["materials"][name]["headline"]), flush=True)
    if "active" not in skip:
        budget = a.al_initial + a.al_rounds * a.al_batch
        slim = slim_manifest(manifest)

        def fit(data):
            return ResponseSurrogate(space, base).fit(data, data, manifest=slim)

        t = time.perf_counter()
        act = run_active(spec, df.iloc[:a.al_initial].reset_index(drop=True), fit, work / "active",
                         batch=a.al_batch, rounds=a.al_rounds, seed=11,
                         executor_factory=lambda: LocalPoolExecutor(a.workers), progress=False)
        al_model = fit(act.data)
        al_s = time.perf_counter() - t
        sobol_model = train_response(a.train, n_train=budget)
        out["active_learning"] = {
            "budget": budget, "initial": a.al_initial, "batch": a.al_batch, "rounds": act.rounds, "wall_s": al_s,
            "active": _headline(assess_response(al_model, a.test, parity_points=0)),
            "sobol": _headline(assess_response(sobol_model, a.test, parity_points=0))}
        print("active", json.dumps(out["active_learning"]), flush=True)
    model.quality_ = {**rec, "learning_curve": out.get("learning_curve"), "baselines": out.get("baselines"),
                      "materials": out.get("materials"), "active_learning": out.get("active_learning")}
    if a.ship:
        model.save(a.ship, overwrite=True)
        out["shipped"]["file"] = str(a.ship)
        out["shipped"]["file_bytes"] = Path(a.ship).stat().st_size
    write("response_study", out, echo=False)
    print("wrote benchmarks/results/response_study.json")
    return 0


if __name__ == "__main__":
    sys.exit(main())
