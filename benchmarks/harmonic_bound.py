"""How fast could a batched harmonic balance be? Its linear algebra alone, against the per-design path.

    PYTHONPATH=. python benchmarks/harmonic_bound.py [--designs 2000]
    -> benchmarks/results/harmonic_bound.json

The response surrogate's harmonic tier computes ``webgear.physics.dynamics.harmonic`` per design: a
``build_model`` and the balance's own solves. A batched balance (the rows' dynamic matrices from
patterns, as ``webgear.physics.statics_batch`` does for the stiffness) would remove the model building;
what it cannot remove is the arithmetic of the solves. This measures that floor on the located
design's real matrices (perturbed per row so that nothing is cached): per design the 16 Hill
blocks and the 39 other mesh harmonics of the default settings
(``samples=96, parametric=8``), each a 26 x 26 complex solve, stacked over all designs into one
``numpy.linalg.solve`` per chunk on one thread (three right-hand sides each: the blocks need them, the others one), and the same for the cheaper settings (48 samples,
4 Hill harmonics: 8 blocks and 15 others; and 32 samples at the mean stiffness: 15 solves). The
baseline in the same run: ``harmonic_response`` of one built model (no ``build_model``), and with
its ``build_model``. Designs per second on 2 cores = twice the one-thread figure (the rows split).
The window's inverse FFT (850 x 96 points, two 4-row transforms) is left out of the floor, and it is
about 5 ms a design by itself.
"""

from __future__ import annotations

import argparse
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from benchmarks._harness import write  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--designs", type=int, default=2000)
    args = ap.parse_args()
    from threadpoolctl import threadpool_limits
    threadpool_limits(1)
    import webgear  # noqa: F401
    from webgear.physics.design import shipped_design
    from webgear.physics.dynamics.harmonic import harmonic_response
    from webgear.physics.dynamics.model import build_model
    from webgear.physics.dynamics.modal import linear_matrices
    from webgear.physics.dynamics.settings import ModelOptions
    from webgear.physics.dynamics.statics import reduce, used_slots

    d = shipped_design("located")
    opts = ModelOptions(mesh_reuse=True, bearing="short")
    model = build_model(d, options=opts)
    harmonic_response(model)
    t = time.perf_counter()
    for _ in range(20):
        harmonic_response(model)
    per_design = (time.perf_counter() - t) / 20
    t = time.perf_counter()
    for _ in range(10):
        harmonic_response(build_model(d, options=opts))
    with_build = (time.perf_counter() - t) / 10

    K, C = linear_matrices(model)
    T = reduce(model)[0][:, used_slots(model)]
    K, C = T.T @ K @ T, T.T @ C @ T
    M = T.T @ np.diag(model.M) @ T
    H = np.array([me.h for me in model.meshes]) @ T
    w_m = model.omega_mesh_rad_per_s
    rng = np.random.default_rng(0)
    out = {"per_design_harmonic_response_s": per_design, "per_design_with_build_model_s": with_build,
           "designs": args.designs, "n_dof": int(len(K))}
    for name, blocks, others in (("samples96_parametric8", 16, 39), ("samples48_parametric4", 8, 15),
                                 ("samples32_parametric0", 0, 15)):
        n_solve = blocks + others
        chunk = max(1, 4096 // n_solve)
        t = time.perf_counter()
        done = 0
        while done < args.designs:
            m = min(chunk, args.designs - done)
            scale = 1.0 + 0.1 * rng.random((m, 1, 1))
            ns = np.arange(1, n_solve + 1)
            w = np.tile(ns * w_m, m)
            Z = (np.repeat(scale, n_solve, axis=0) * K[None] - (w * w)[:, None, None] * M[None]
                 + 1j * w[:, None, None] * C[None])
            rhs = np.zeros((m * n_solve, len(K), 3), complex)
            rhs[:, :, 0] = H[0] + H[1]
            rhs[:, :, 1:] = H.T
            np.linalg.solve(Z, rhs)
            done += m
        dt = (time.perf_counter() - t) / args.designs
        out[name] = {"solves_per_design": n_solve, "floor_s_per_design_one_thread": dt,
                     "floor_designs_per_s_two_cores": 2.0 / dt,
                     "ratio_to_per_design_path": with_build / dt}
        print(name, out[name], flush=True)
    out["target_designs_per_s"] = 100_000
    write("harmonic_bound", out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
