"""Speed of webgear.physics.dynamics.harmonic_batch against the per-design balance, in one run.

    PYTHONPATH=. python benchmarks/harmonic_batch.py [--designs 256] [--long 48] [--warm 64]
    -> benchmarks/results/harmonic_batch.json

On one core (BLAS and numba threads 1); designs per second on 2 cores are twice the one-core
figure (the rows split over two processes, as the dataset's workers do). The designs are Sobol'
points of the located design's space (``datasets/specs/web_design.toml``) built with the dataset's
own settings (the bundled bearing surrogate, the LTCA with mesh reuse), at the default balance
(96 samples a mesh cycle, 8 Hill harmonics). Timed on the same built models: ``harmonic_batch``
(best of 3) and ``harmonic_response`` one model at a time (best of 2), their largest relative
difference beside; and, apart, what building a row's model costs (``design_of`` and the first
``build_model``, whose tooth contact analysis is the row's own), and the build of the first
``--warm`` rows again with their LTCA in the process's cache (what a table of the mesh harmonics
would leave: the bearings, the statics, the elements), with the dataset's bearing surrogate and the
closed-form short bearing. The long forcing period: the
located design with 47/97 teeth and a 1 mm module (both runouts: L0 = 4559 mesh cycles), the same
space points applied to it. The window alone: the former inverse FFT of the 850-cycle window's
spectrum (four rows, 81,600 points) against the bounded sums of ``harmonic_window``. Tabled mesh
harmonics, tried (``mesh_table_tried``): k_m and the stiffness series of each half by the LTCA on a
12 x 4 grid of clamp radius and ln load, splines between; their error against each row's own LTCA
and what they change in the balance.
"""

from __future__ import annotations

import os

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import argparse  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from benchmarks._harness import write  # noqa: E402

LONG = {"gear_pair.teeth_pinion": 47, "gear_pair.teeth_gear": 97, "gear_pair.normal_module_m": 0.001}
FIELDS = ("dlc", "lsc", "rms_acceleration_m_per_s2", "mean_share", "mesh_periodic_peak", "extra_amplitude",
          "stop_reach")


def _build(base, rows, opts):
    from webgear.physics.datagen.response import design_of
    from webgear.physics.dynamics.model import build_model
    from webgear.physics.errors import WebgearError
    models, t_design, t_build = [], 0.0, 0.0
    for row in rows:
        t = time.perf_counter()
        try:
            d = design_of(base, row)
        except WebgearError:
            continue
        t_design += time.perf_counter() - t
        t = time.perf_counter()
        try:
            models.append(build_model(d, options=opts))
        except WebgearError:
            pass
        t_build += time.perf_counter() - t
    return models, t_design / max(1, len(models)), t_build / max(1, len(models))


def _compare(models, repeat_batch: int = 3, repeat_single: int = 2) -> dict:
    from webgear.physics.dynamics.harmonic import harmonic_response
    from webgear.physics.dynamics.harmonic_batch import harmonic_batch
    from webgear.physics.errors import SolverError
    harmonic_batch(models[:2])  # the compiled window pass
    batch = np.inf
    for _ in range(repeat_batch):
        t = time.perf_counter()
        hb = harmonic_batch(models)
        batch = min(batch, time.perf_counter() - t)
    single, ref = np.inf, []
    for _ in range(repeat_single):
        t = time.perf_counter()
        ref = []
        for m in models:
            try:
                ref.append(harmonic_response(m))
            except SolverError:
                ref.append(None)
        single = min(single, time.perf_counter() - t)
    worst = 0.0
    for i, r in enumerate(ref):
        if r is None:
            assert hb.status[i] != "ok"
            continue
        got = hb.response(i)
        for f in FIELDS:
            x, y = np.asarray(getattr(r, f)), np.asarray(getattr(got, f))
            if x.size:
                worst = max(worst, float(np.max(np.abs(x - y) / np.abs(x))))
    n = len(models)
    return {"designs": n, "ok": int((hb.status == "ok").sum()),
            "window_cycles": sorted({int(c) for c in hb.window_cycles}),
            "batch_s_per_design": batch / n, "per_design_s": single / n,
            "batch_designs_per_s_one_core": n / batch, "batch_designs_per_s_two_cores": 2 * n / batch,
            "per_design_designs_per_s_two_cores": 2 * n / single, "speedup": single / batch,
            "max_relative_difference": worst}


def _window(model) -> dict:
    """The former window (one inverse FFT of the N-point spectrum) against the block sums."""
    from webgear.physics.dynamics.harmonic_window import window_extremes
    rng = np.random.default_rng(0)
    L0, S, K = 850, 96, 4
    N = L0 * S
    P = 1000 + rng.normal(0, 50, (4, S))
    A = rng.normal(0, 50, (4, K)) + 1j * rng.normal(0, 50, (4, K))
    q = np.array([34, 34, 25, 100], np.int64)
    X = np.zeros((4, N // 2 + 1), complex)
    X[:, L0 * np.arange(1, S // 2)] = rng.normal(0, 1, (4, S // 2 - 1))
    window_extremes(P, A, q, L0, 20.0)
    out = {}
    for name, fn in (("fft_s", lambda: np.fft.irfft(X, n=N, axis=1).max(axis=1)),
                     ("block_sums_s", lambda: window_extremes(P, A, q, L0, 20.0))):
        best = np.inf
        for _ in range(5):
            t = time.perf_counter()
            fn()
            best = min(best, time.perf_counter() - t)
        out[name] = best
    out["speedup"] = out["fft_s"] / out["block_sums_s"]
    return out


def _mesh_table(base, opts, models, n_radius: int = 12, n_load: int = 4) -> dict:
    """Tabled mesh harmonics, tried: each half's k_m and stiffness series (A_n, B_n) by the LTCA on a
    grid of the gear's clamp radius and ln load spanning these models (``statics_table``'s axes), a
    bicubic spline per coefficient; against each model's own LTCA: the stiffness at the balance's
    96 phases, and the balance with the tabled series in place of the model's (its k_m, statics and
    TE kept)."""
    from dataclasses import replace

    from scipy.interpolate import RectBivariateSpline

    from webgear.physics.dynamics.analytic_mesh import MeshHalf
    from webgear.physics.dynamics.elements import MeshLine
    from webgear.physics.dynamics.harmonic_batch import harmonic_batch
    from webgear.physics.mesh.fourier import fourier_series_value
    from webgear.physics.mesh.stiffness import body_radii_m, mesh_stiffness, nominal_normal_load_N
    r = np.array([body_radii_m(m.design)[1] for m in models])
    lf = np.log([nominal_normal_load_N(m.design) for m in models])
    R = np.linspace(r.min() * (1 - 1e-9), r.max() * (1 + 1e-9), n_radius)
    L = np.linspace(lf.min() - 1e-9, lf.max() + 1e-9, n_load)
    r_pin = body_radii_m(base)[0]
    t = time.perf_counter()
    nodes = np.empty((2, n_radius, n_load, 1 + 2 * opts.n_harmonics))
    for a, rr in enumerate(R):
        for b, ll in enumerate(L):
            for i, h in enumerate(mesh_stiffness(base.gear_pair, base.gear_material, float(np.exp(ll)), (r_pin, rr),
                                                 opts.n_harmonics, opts.mesh_positions, reuse=opts.mesh_reuse)):
                nodes[i, a, b] = np.concatenate([[h.km_N_per_m], h.A_N_per_m, h.B_N_per_m])
    t_table = time.perf_counter() - t
    splines = [[RectBivariateSpline(R, L, nodes[i, :, :, j], kx=3, ky=3, s=0) for j in range(nodes.shape[3])]
               for i in range(2)]
    t = time.perf_counter()
    coef = np.array([[[sp.ev(r, lf) for sp in half] for half in splines]])[0].transpose(2, 0, 1)  # (n, 2, 1 + 2n_k)
    t_eval = (time.perf_counter() - t) / len(models)
    phi = np.arange(96) * (2 * np.pi / 96)
    n_k = opts.n_harmonics
    err_k, err_km, tabled = 0.0, 0.0, []
    for m, c in zip(models, coef):
        lines = []
        for i, me in enumerate(m.meshes):
            own = me.half.stiffness.__self__
            A, B = c[i, 1:1 + n_k], c[i, 1 + n_k:]

            def k_of(p, own=own, A=A, B=B, km=me.km_N_per_m):
                return fourier_series_value(km, A, B, own._own(p))
            err_k = max(err_k, float(np.max(np.abs(k_of(phi) - me.half.stiffness(phi))) / me.km_N_per_m))
            err_km = max(err_km, abs(c[i, 0] / me.km_N_per_m - 1))
            lines.append(replace(me, half=MeshHalf(me.km_N_per_m, k_of, me.half.te, me.half.te_mean_m, "table")))
        it = iter(lines)
        tabled.append(replace(m, elements=tuple(next(it) if type(e) is MeshLine else e for e in m.elements)))
    exact, tab = harmonic_batch(models), harmonic_batch(tabled)
    ok = (exact.status == "ok") & (tab.status == "ok")
    rel = {f: float(np.nanmax(np.abs(getattr(tab, f)[ok] / getattr(exact, f)[ok] - 1)))
           for f in ("dlc", "lsc", "rms_acceleration_m_per_s2", "stop_reach")}
    return {"grid": [n_radius, n_load], "ltca_calls": n_radius * n_load, "table_build_s": t_table,
            "table_eval_s_per_design": t_eval, "max_stiffness_error_over_km": err_k,
            "max_km_error": float(err_km), "balance_max_relative_difference": rel, "designs": int(ok.sum())}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--designs", type=int, default=256)
    ap.add_argument("--long", type=int, default=48)
    ap.add_argument("--warm", type=int, default=64)
    args = ap.parse_args()
    import webgear  # noqa: F401
    from webgear.physics.datagen.sampling import sample
    from webgear.physics.datagen.spec import load_spec
    from webgear.physics.design import shipped_design
    from webgear.surrogates.response_harmonic import _options_of
    spec = load_spec("datasets/specs/web_design.toml")
    base, opts = _options_of(spec.settings)
    X = {k: v for k, v in sample(spec.space, args.designs, seed=7).items() if k != "stratum"}
    rows = [{k: (v[i].item() if hasattr(v[i], "item") else v[i]) for k, v in X.items()} for i in range(args.designs)]
    models, t_design, t_build = _build(base, rows, opts)
    out = {"settings": {"samples": 96, "parametric": 8, "bearing": "bundled surrogate (the dataset's)",
                        "space": "datasets/specs/web_design.toml"},
           "space_points": args.designs, "built": len(models),
           "design_of_s_per_design": t_design, "build_model_s_per_design": t_build}
    out["located_space"] = _compare(models)
    per = out["located_space"]["batch_s_per_design"]
    out["located_space"]["with_build_designs_per_s_two_cores"] = 2.0 / (per + t_design + t_build)
    # the build without the row's tooth contact analysis (its LTCA already in this process's
    # cache: what a table of the mesh harmonics over clamp radius and load would leave), with the
    # dataset's bearing surrogate and with the closed-form short bearing
    warm = rows[:args.warm]
    for name, o in (("bearing_surrogate", opts), ("short_bearing", opts.updated(bearing="short"))):
        _build(base, warm, o)  # every row's LTCA in the cache
        _, td, tb = _build(base, warm, o)
        out[f"build_without_ltca_{name}"] = {"design_of_s_per_design": td, "build_model_s_per_design": tb,
                                             "with_batch_designs_per_s_two_cores": 2.0 / (per + td + tb)}
    out["mesh_table_tried"] = _mesh_table(base, opts, models)
    long_base = shipped_design("located").updated(LONG)
    long_models, _, t_long = _build(long_base, rows[:args.long], opts)
    out["long_period_47_97"] = {**_compare(long_models), "build_model_s_per_design": t_long}
    out["window_850_cycles"] = _window(models[0])
    out["note"] = ("one core, machine shared with other jobs; two cores = twice one core. The build is the row's own "
                   "LTCA and bearing equilibria, one design at a time")
    print(out, flush=True)
    write("harmonic_batch", out, echo=False)
    return 0


if __name__ == "__main__":
    sys.exit(main())
