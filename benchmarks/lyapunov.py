"""Convergence study of the kernel's largest Lyapunov exponent.

    PYTHONPATH=. python benchmarks/lyapunov.py [--chaos-starts 8] [--chaos-periods 40000] [--full]
    -> benchmarks/results/lyapunov.json

Three records, each against an independent reference:

* ``ks_periodic``: the Kahraman-Singh oscillator (``oscillator``) on periodic orbits with tooth
  separation (zeta 0.05, F_m 0.1; the two period-1 cases of ``test_dynamics_ks_floquet`` at Omega
  0.8 and the period-2 case of ``test_dynamics_ks_chaos`` at Omega 0.55): the kernel's exponent
  (1000 forcing periods after 100 of alignment) per steps per forcing period, against the largest
  Floquet exponent of the event-located reference's monodromy (``ks_lyapunov_reference(...,
  vectors=2)``, ``floquet_exponents``) and the reference's sum rule lambda_1 + lambda_2 = -2 zeta.
* ``ks_chaotic``: the chaotic case (a_1 0.2, F_1 0.2, Omega 1): the kernel over ``--chaos-periods``
  periods from ``--chaos-starts`` starts 1e-9 apart per step count (mean, one run's std), against
  the reference's mean over 16 runs of 4000 periods (``REF_LAMBDA`` of ``test_dynamics_ks_chaos``);
  ``--full`` recomputes that reference from 4 starts (about 30 s each).
* ``model``: the full model at 8000 rpm (located and reference designs; located at 16 kW, where a
  mesh separates): ``lyapunov_per_s`` per ``lyapunov_periods``, and with stiffness variation and
  transmission error off against the least-damped mode of ``modal``.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from benchmarks._harness import write  # noqa: E402
from webgear.physics.design import shipped_design  # noqa: E402
from webgear.physics.dynamics.integrate import solve  # noqa: E402
from webgear.physics.dynamics.modal import linearise  # noqa: E402
from webgear.physics.dynamics.model import build_model  # noqa: E402
from webgear.physics.dynamics.oscillator import KSParameters, response  # noqa: E402
from webgear.physics.dynamics.reference import floquet_exponents, ks_lyapunov_reference  # noqa: E402
from webgear.physics.dynamics.settings import ModelOptions, SolverSettings  # noqa: E402

STEPS = (48, 64, 128, 256, 512, 1024)
CHAOS = KSParameters(zeta=0.05, Fm=0.1, F=(0.2, 0.0, 0.0), a=(0.2, 0.0, 0.0))
CHAOS_REF = {"mean": 0.03735, "std_one_run_4000": 0.0016, "runs": 16,
             "source": "ks_lyapunov_reference(CASE, 1.0, 4000, transient=200), x0 = 1.1 + k 1e-9, k < 16"}


def _periodic_cases():
    w = 0.8
    yield "alpha 0, F_a 0.12, Omega 0.8", KSParameters(zeta=0.05, Fm=0.1, F=(0.12 / w ** 2, 0, 0), a=(0, 0, 0)), w, 1
    yield "alpha 0.2, F_a 0.15, Omega 0.8", KSParameters(zeta=0.05, Fm=0.1, F=(0.15 / w ** 2, 0, 0), a=(-0.2, 0, 0)), w, 1
    yield "period-2: a_1 0.2, F_1 0.2, Omega 0.55", CHAOS, 0.55, 2


def ks_periodic() -> list[dict]:
    out = []
    for name, p, w, n in _periodic_cases():
        T = 2 * math.pi / w
        ref = ks_lyapunov_reference(p, w, 40, transient=300, vectors=2)
        fl = floquet_exponents(ref["maps"], n, T)
        rows = []
        for N in STEPS:
            k = response(p, w, steps=N, transient=600, window=64, lyapunov_periods=1000, lyapunov_align=100)
            rows.append({"steps": N, "lambda_1": k["lyapunov"], "rel_error": k["lyapunov"] / fl[0] - 1,
                         "steady": k["steady"]})
            print(name, N, f"{k['lyapunov']:.6f}", f"{rows[-1]['rel_error']:+.4f}", flush=True)
        out.append({"case": name, "floquet": fl.tolist(), "reference_pair": [ref["lyapunov"], ref["lyapunov_2"]],
                    "sum_plus_2zeta": float(fl.sum() + 2 * p.zeta), "motion_period": n, "kernel": rows})
    return out


def ks_chaotic(starts: int, periods: int, full: bool) -> dict:
    rows = []
    for N in (64, 128, 256):
        vals = []
        for k in range(starts):
            r = response(CHAOS, 1.0, y0=(1.1 + k * 1e-9, 0.0), steps=N, transient=400, window=64,
                         lyapunov_periods=periods, lyapunov_align=100)
            vals.append(r["lyapunov"])
        v = np.array(vals)
        rows.append({"steps": N, "runs": v.tolist(), "mean": float(v.mean()), "std_one_run": float(v.std(ddof=1)),
                     "rel_error_of_mean": float(v.mean() / CHAOS_REF["mean"] - 1)})
        print("chaotic", N, rows[-1]["mean"], rows[-1]["std_one_run"], flush=True)
    out = {"periods": periods, "starts": starts, "reference": CHAOS_REF, "kernel": rows}
    if full:
        ref = [ks_lyapunov_reference(CHAOS, 1.0, 4000, transient=200, y0=(1.1 + k * 1e-9, 0.0))["lyapunov"]
               for k in range(4)]
        out["reference_recomputed"] = ref
    return out


def model() -> list[dict]:
    out = []
    linear = ModelOptions(stiffness_variation=False, transmission_error=False)
    for name, label, changes, opts in (("located", "as shipped", {}, ModelOptions()),
                                       ("located", "stiffness variation and TE off", {}, linear),
                                       ("located", "16 kW: tooth separation", {"operating.power_kW": 16.0}, ModelOptions()),
                                       ("reference", "as shipped", {}, ModelOptions()),
                                       ("reference", "stiffness variation and TE off", {}, linear)):
        d = shipped_design(name).updated({"operating.speed_rpm": 8000.0, **changes})
        m = build_model(d, options=opts)
        rows = []
        for P in (100, 1000, 3000, 10000, 30000):
            t0 = time.perf_counter()
            r = solve([m], SolverSettings(lyapunov_periods=P, record_series=False))
            rows.append({"lyapunov_periods": P, "lyapunov_per_s": float(r.lyapunov_per_s[0]),
                         "motion": r.motion[0], "seconds": time.perf_counter() - t0})
            print(name, label, P, rows[-1]["lyapunov_per_s"], flush=True)
        out.append({"design": name, "model": label, "least_damped_mode_per_s": float(np.max(linearise(m).eigenvalues.real)),
                    "estimates": rows})
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--chaos-starts", type=int, default=8)
    ap.add_argument("--chaos-periods", type=int, default=40000)
    ap.add_argument("--full", action="store_true", help="recompute the chaotic reference (4 runs, minutes)")
    a = ap.parse_args()
    write("lyapunov", {"ks_periodic": ks_periodic(), "model": model(),
                       "ks_chaotic": ks_chaotic(a.chaos_starts, a.chaos_periods, a.full)}, echo=False)


if __name__ == "__main__":
    main()
