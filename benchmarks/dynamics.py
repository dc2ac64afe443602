"""Speed of the full dynamic model, each figure a ratio against a baseline measured in this run.

1. Backend: the compiled ETDRK4 step (numba) against the same step batched in torch on the CPU
   (the linear part and the mesh elements, the bulk of the work), per step and item.
2. Single design at the reference operating point to steady state: webgear against
   scipy.integrate.solve_ivp (DOP853) on the same right-hand side; accuracy of DLC/LSC against a
   converged reference run (4x the steps, 10x tighter steady-state test). The scipy baseline is
   timed over BASELINE_PERIODS mesh periods and scaled to the periods webgear integrated (its
   cost is linear in the periods); the same-span ratio is reported too.
3. Throughput: 256 designs drawn at random within sensible bounds, solved as one batch.
4. A 400-point speed sweep 1000-15000 rpm with 200 Poincare samples per point.
5. Floating-point work per step against the machine's peak.
6. Errors (``[gear_pair.errors]``): the kernel's cost per step without errors, with a timing
   error and with runouts, against the kernel of a checkout without the errors code
   (``--baseline DIR``), and the whole solve with a gear runout (850-mesh-cycle forcing period).
7. Long forcing periods: hunting-tooth pairs 25/34, 29/43, 31/67, 47/97 (the located design with
   those tooth counts, both runouts: L0 = z1 z2 = 850, 1247, 2077, 4559 mesh cycles), solve time
   and mesh periods integrated at the default settings, and what a shorter analysis window than
   the whole forcing period would miss (each metric over every window of one pinion revolution,
   one gear revolution and 256 mesh periods that tiles the full window, against the full one).
Writes benchmarks/results/dynamics.json; ``--errors`` runs only section 6 (under a minute) and
``--periods`` only section 7 (about a minute), each updating its section of the file.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numpy as np  # noqa: E402

from benchmarks._harness import best_time, write  # noqa: E402
from webgear.physics.design import reference_design  # noqa: E402
from webgear.physics.dynamics.integrate import solve  # noqa: E402
from webgear.physics.dynamics.model import build_model  # noqa: E402
from webgear.physics.dynamics.plan import model_system  # noqa: E402
from webgear.physics.dynamics.reference import ReferenceRHS  # noqa: E402
from webgear.physics.dynamics.settings import SolverSettings  # noqa: E402
from webgear.physics.dynamics.sweep import sweep  # noqa: E402

BASELINE_PERIODS = 6
FAST = SolverSettings(lyapunov=False, record_series=False)


def backend_choice() -> dict:
    """Per-step cost of the numba kernel vs a batched torch (CPU) ETDRK4 step."""
    import torch
    from webgear.physics.dynamics.system import pack, run_packed
    m = build_model(reference_design())
    s = model_system(m, FAST)
    s.min_transient = s.max_transient = 200
    s.n_window = 1
    s.n_poincare = 1
    pk = pack([s])
    run_packed(pk, 1)
    t_numba = best_time(lambda: run_packed(pk, 1), repeat=3) / (201 * s.n_steps)
    E, E2, Q, F1, F2, F3 = (torch.tensor(a) for a in s.mats)
    idx = [torch.tensor(i) for i, *_ in s.meshes]
    val = [torch.tensor(v) for _, v, *_ in s.meshes]
    Pa = torch.tensor(np.diag(s.minv) - np.outer(s.phi, s.phi) * s.inv_mr)
    f0 = torch.tensor(s.f0)
    kt = torch.tensor(s.ktab)
    out = {"numba_s_per_step_item": t_numba}
    torch.set_num_threads(1)
    for B in (1, 256):
        y = torch.tensor(np.tile(s.y0, (B, 1)))

        def N(y, it):
            G = f0.expand(y.shape[0], -1).clone()
            for i, (ix, v) in enumerate(zip(idx, val)):
                d = y[:, ix] @ v
                x = d
                b = s.meshes[i][3]
                fx = torch.where(x > b, x - b, torch.where(x < -b, x + b, torch.zeros_like(x)))
                fnl = kt[i, it] * fx - s.meshes[i][2] * (d - b)
                G.index_add_(1, ix, -fnl[:, None] * v[None, :])
            return G @ Pa.T

        def step(y, it):
            nu = N(y, it)
            e2y = y @ E2.T
            a = e2y + nu @ Q.T
            na = N(a, it + 1)
            b = e2y + na @ Q.T
            nb = N(b, it + 1)
            c = a @ E2.T + (2 * nb - nu) @ Q.T
            nc = N(c, it + 2)
            return y @ E.T + nu @ F1.T + 2 * (na + nb) @ F2.T + nc @ F3.T

        def run(y=y):
            for j in range(100):
                y = step(y, 2 * (j % s.n_steps))
            return y
        t = best_time(run, repeat=3) / 100
        out[f"torch_cpu_B{B}_s_per_step_item"] = t / B
    out["torch_over_numba_B1"] = out["torch_cpu_B1_s_per_step_item"] / t_numba
    out["torch_over_numba_B256"] = out["torch_cpu_B256_s_per_step_item"] / t_numba
    # torch's step here leaves out splines, films, harmonic loads and the metrics (more small ops)
    out["choice"] = ("numba: as fast per item as torch at a batch of 256 and ~100x faster for one design"
                     if t_numba < 1.5 * out["torch_cpu_B256_s_per_step_item"] else "torch")
    return out


def single_design() -> dict:
    d = reference_design()
    t0 = time.perf_counter()
    m = build_model(d)
    t_build_first = time.perf_counter() - t0
    t_build = best_time(lambda: build_model(d), repeat=3)
    ref = solve(m, FAST.updated(steps_per_mesh=192, steady_tol=2e-5))
    r = solve(m, FAST)
    t_fast = best_time(lambda: solve(m, FAST), repeat=3)
    periods = int(r.transient_periods[0] + r.window_periods[0])
    err_dlc = float(np.max(np.abs(r.dlc[0] - ref.dlc[0]) / ref.dlc[0]))
    err_lsc = float(np.max(np.abs(r.lsc[0] - ref.lsc[0]) / ref.lsc[0]))
    from scipy.integrate import solve_ivp
    rhs = ReferenceRHS(m)
    y0 = model_system(m, FAST).y0
    Tm = m.mesh_period_s
    t0 = time.perf_counter()
    sol = solve_ivp(rhs, (0.0, BASELINE_PERIODS * Tm), y0, method="DOP853", rtol=1e-8, atol=1e-8 * (np.abs(y0) + 1e-9))
    t_scipy_span = time.perf_counter() - t0
    short = FAST.updated(min_transient_periods=BASELINE_PERIODS - 1, max_transient_periods=BASELINE_PERIODS - 1,
                         steady_tol=1e-15, window_periods=1, poincare_samples=1)
    solve(m, short)
    t_fast_span = best_time(lambda: solve(m, short), repeat=3)
    t_scipy = t_scipy_span / BASELINE_PERIODS * periods
    solve(m)
    t_default = best_time(lambda: solve(m), repeat=2)
    return {
        "operating_point": "reference design, 100 kW, 8000 rpm, silicone rubber ring, 5 % torque fluctuations",
        "settings_fast": "SolverSettings(lyapunov=False, record_series=False): 48 steps per mesh period",
        "mesh_periods_integrated": periods, "transient_periods": int(r.transient_periods[0]),
        "window_periods": int(r.window_periods[0]), "steps_per_mesh": int(r.steps_per_mesh[0]),
        "time_solve_s": t_fast, "time_build_model_s": t_build, "time_build_model_first_s": t_build_first,
        "time_solve_default_settings_s": t_default,
        "dlc": r.dlc[0].tolist(), "dlc_reference": ref.dlc[0].tolist(), "lsc": r.lsc[0].tolist(),
        "lsc_reference": ref.lsc[0].tolist(), "dlc_rel_error": err_dlc, "lsc_rel_error": err_lsc,
        "scipy_method": "DOP853 rtol 1e-8", "scipy_nfev_per_mesh_period": sol.nfev / BASELINE_PERIODS,
        "scipy_time_per_mesh_period_s": t_scipy_span / BASELINE_PERIODS,
        "scipy_time_projected_s": t_scipy, "speedup_vs_scipy": t_scipy / t_fast,
        "same_span_periods": BASELINE_PERIODS, "same_span_webgear_s": t_fast_span, "same_span_scipy_s": t_scipy_span,
        "same_span_speedup": t_scipy_span / t_fast_span,
        "targets": {"speedup_vs_scipy": ">= 100", "time_solve_s": "< 0.2", "dlc_rel_error": "< 0.005"},
    }


def random_designs(n: int, seed: int = 3) -> list:
    rng = np.random.default_rng(seed)
    base = reference_design()
    mats = ["silicone_rubber", "beryllium_copper", "spring_steel", "ni40cr20co20mo", "ni40cr20co20mo_physical",
            "rigid"]
    speeds, powers = (4000.0, 6000.0, 8000.0, 12000.0), (50.0, 100.0)
    out = []
    for _ in range(n):
        out.append(base.updated({
            "ring.material": mats[rng.integers(len(mats))], "ring.thickness_m": float(rng.uniform(0.004, 0.006)),
            "ring.cone_angle_deg": float(rng.uniform(1.0, 6.0)), "groove.pinion.diameter_m": float(rng.uniform(0.025, 0.04)),
            "groove.gear.diameter_m": float(rng.uniform(0.04, 0.06)), "groove.pinion.length_m": float(rng.uniform(0.01, 0.03)),
            "web.mass_factor": float(np.exp(rng.uniform(np.log(0.3), np.log(3.0)))),
            "gear_pair.backlash_m": float(rng.uniform(20e-6, 100e-6)),
            "gear_pair.mesh_damping_ratio": float(rng.uniform(0.03, 0.1)),
            "operating.speed_rpm": speeds[rng.integers(len(speeds))], "operating.power_kW": powers[rng.integers(2)]}))
    return out


def throughput(n: int = 256, fluctuations: bool = True) -> dict:
    designs = random_designs(n)
    if not fluctuations:
        designs = [d.updated({"operating.input_fluctuation": 0.0, "operating.output_fluctuation": 0.0})
                   for d in designs]
    t0 = time.perf_counter()
    models = [build_model(d) for d in designs]
    t_build = time.perf_counter() - t0
    t0 = time.perf_counter()
    r = solve(models, FAST, chunk=32)
    t_solve = time.perf_counter() - t0
    ok = int(sum(s == "ok" for s in r.status))
    return {"designs": n, "time_build_s": t_build, "time_solve_s": t_solve,
            "designs_per_s_solve": n / t_solve, "designs_per_s_including_build": n / (t_solve + t_build),
            "status_ok": ok, "status_counts": {s: r.status.count(s) for s in set(r.status)},
            "mean_mesh_periods": float(np.mean(r.transient_periods + r.window_periods)),
            "torque_fluctuations": fluctuations, "target": ">= 10 designs per s (solve)"}


def speed_sweep(points: int = 400) -> dict:
    d = reference_design()
    speeds = np.linspace(1000, 15000, points)
    st = SolverSettings(record_series=False, poincare_samples=200)
    t0 = time.perf_counter()
    sr = sweep(d, "speed_rpm", list(speeds), settings=st, shared_mesh=True, chunk=32)
    t = time.perf_counter() - t0
    r = sr.response
    return {"points": points, "poincare_samples": 200, "lyapunov": True, "shared_mesh": True, "time_s": t,
            "status_counts": {s: r.status.count(s) for s in set(r.status)},
            "motion_counts": {s: r.motion.count(s) for s in set(r.motion)},
            "mean_steps_per_mesh": float(np.mean(r.steps_per_mesh)), "target": "< 120 s"}


def flops(single: dict) -> dict:
    n, m = 26, 52
    matvec = 2 * (3 * m * m + 6 * m * n)  # E y, E2 y, E2 a; Q x3, F1, F2, F3 on the velocity half
    nonlinear = 4 * 450  # per stage: 2 meshes (32 mult-adds + dead zone), projection 2n, splines, films, sines
    per_step = matvec + nonlinear
    steps = single["mesh_periods_integrated"] * single["steps_per_mesh"]
    achieved = per_step * steps / single["time_solve_s"]
    peak = 2.6e9 * 2 * 8 * 2  # 2.6 GHz, two 512-bit FMA units, 8 doubles, 2 flop per FMA (one core)
    return {"flop_per_step": per_step, "flop_per_step_matvec": matvec, "achieved_flop_per_s": achieved,
            "peak_flop_per_s_one_core": peak, "fraction_of_peak": achieved / peak,
            "bound": ("the ETD matrices (2 x 52^2 + 4 x 52 x 26 doubles = 86 kB) exceed the 48 kB L1 and are streamed "
                      "from L2 every step; the 9 matrix-vector products of a step are short (52) dependent chains, so "
                      "loop overhead and latency, not the FMA units, bound a single trajectory")}


ERROR_CASES = {"none": {}, "timing_10um": {"gear_pair.errors.timing_error_m": 10e-6},
               "runout_pinion_and_gear": {"gear_pair.errors.runout_pinion_m": 2e-6,
                                          "gear_pair.errors.runout_gear_m": 2e-6}}


def _baseline_kernel(checkout: Path):
    """The compiled kernel of a checkout without the errors code, loaded beside this one: it reads
    the same packed header (the errors' entries come after the ones it knows), so both run the very
    same packed system in one process."""
    import importlib.util
    path = checkout / "webgear" / "physics" / "dynamics" / "kernel.py"
    if not path.exists():   # a checkout from before the packages moved under webgear/
        path = checkout / "physics" / "dynamics" / "kernel.py"
    spec = importlib.util.spec_from_file_location("baseline_kernel", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _packed(changes: dict, periods: int):
    from webgear.physics.dynamics.system import pack
    m = build_model(reference_design().updated(changes))
    s = model_system(m, FAST)
    s.min_transient = s.max_transient = periods - 1
    s.n_window = 1
    s.n_poincare = 1
    return pack([s]), periods * s.n_steps


def errors_speed(baseline: Path | None = None, rounds: int = 60, periods: int = 40) -> dict:
    """Section 6 (module docstring). Kernel CPU time per step (time.process_time; the batch of one
    runs single-threaded) over ``periods`` mesh periods, in ``rounds`` rounds in which every case
    and the baseline kernel run once in turn. On a loaded machine the best and the median of each
    case scatter by tens of per cent; the slowdowns are the median over the rounds of the ratio of
    runs next to each other in time (which see the same load), with its interquartile range."""
    from webgear.physics.dynamics import kernel as K
    from webgear.physics.dynamics.system import run_packed
    kernels = {name: (K, *_packed(c, periods)) for name, c in ERROR_CASES.items()}
    out: dict = {"timing": "CPU time per step (process_time), one process, cases interleaved round by round",
                 "rounds": rounds, "mesh_periods_per_run": periods}
    if baseline is not None:
        KB = _baseline_kernel(baseline)
        kernels["baseline_none"] = (KB, *kernels["none"][1:])
        out["baseline_checkout"] = str(baseline)
        new, old = run_packed(*kernels["none"][1:2], 1), run_packed(*kernels["none"][1:2], 1, kernel=KB)
        out["baseline_results_identical_without_errors"] = all(np.array_equal(a, b) for a, b in zip(new, old))
    for kern, pk, _ in kernels.values():
        run_packed(pk, 1, kernel=kern)  # compile / load
    times: dict = {k: [] for k in kernels}
    for _ in range(rounds):
        for name, (kern, pk, steps) in kernels.items():
            t0 = time.process_time()
            run_packed(pk, 1, kernel=kern)
            times[name].append((time.process_time() - t0) / steps)
    ps = {k: min(v) for k, v in times.items()}
    out["per_step_cpu_s"] = ps
    out["per_step_cpu_s_median"] = {k: float(np.median(v)) for k, v in times.items()}

    def paired(a: str, b: str) -> dict:
        r = np.array(times[a]) / np.array(times[b]) - 1.0
        return {"median": float(np.median(r)), "quartiles": [float(np.percentile(r, 25)), float(np.percentile(r, 75))]}

    if baseline is not None:
        out["slowdown_without_runout_vs_baseline"] = paired("none", "baseline_none")
        out["slowdown_with_runout_per_step_vs_baseline"] = paired("runout_pinion_and_gear", "baseline_none")
    out["slowdown_timing_error_per_step"] = paired("timing_10um", "none")
    out["slowdown_runout_per_step"] = paired("runout_pinion_and_gear", "none")
    d = reference_design()
    solves = {}
    for name, changes in ERROR_CASES.items():
        m = build_model(d.updated(changes))
        r = solve(m, FAST)
        t_cpu = float("inf")
        for _ in range(3):
            t0 = time.process_time()
            solve(m, FAST)
            t_cpu = min(t_cpu, time.process_time() - t0)
        solves[name] = {"cpu_time_solve_s": t_cpu,
                        "forcing_period_mesh_cycles": int(r.forcing_period_mesh_cycles[0]),
                        "mesh_periods_integrated": int(r.transient_periods[0] + r.window_periods[0]),
                        "status": r.status[0], "dlc": r.dlc[0].tolist()}
    out["solve"] = solves
    out["slowdown_solve_with_runout"] = (solves["runout_pinion_and_gear"]["cpu_time_solve_s"]
                                         / solves["none"]["cpu_time_solve_s"] - 1.0)
    out["target"] = "slowdown without runout < 10 %"
    return out


HUNTING_PAIRS = ((25, 34), (29, 43), (31, 67), (47, 97))


def _window_metrics(F: np.ndarray, acc: np.ndarray, Fs: float) -> dict:
    """DLC, LSC (max of the halves), imbalance and RMS acceleration (mean of the halves) of a
    stretch of the recorded series, as the kernel forms them step by step (F, acc: (n, 2))."""
    dlc = F.max(axis=0) / Fs
    tot = F.sum(axis=1)
    shared = tot > 0.01 * 2 * Fs
    lsc = (2 * F[shared] / tot[shared, None]).max(axis=0)
    rms = np.sqrt(np.maximum((acc ** 2).mean(axis=0) - acc.mean(axis=0) ** 2, 0))
    return {"dlc": float(dlc.max()), "lsc": float(lsc.max()), "imbalance": float(abs(dlc[0] - dlc[1]) / dlc.mean()),
            "rms_acceleration": float(rms.mean())}


def long_periods() -> dict:
    """Section 7 (module docstring): the located design, 100 kW, 8000 rpm, ISO 1328-1 class 5
    errors (both runouts), Reynolds bearings, with each pair's tooth counts (valid as they are:
    the design validator accepts the same module, ring and grooves for all four)."""
    import os
    from webgear.physics.design import shipped_design
    base = shipped_design("located")
    out: dict = {"design": "located (100 kW, 8000 rpm, class 5 errors, both runouts), teeth changed",
                 "settings": "SolverSettings(lyapunov=False, record_series=False), defaults otherwise",
                 "load_average_before": list(os.getloadavg()), "pairs": {}}
    for z1, z2 in HUNTING_PAIRS:
        d = base.updated({"gear_pair.teeth_pinion": z1, "gear_pair.teeth_gear": z2})
        m = build_model(d)
        r = solve(m, FAST)
        t = best_time(lambda: solve(m, FAST), repeat=3)
        L0 = int(r.forcing_period_mesh_cycles[0])
        integrated = int(r.transient_periods[0] + r.window_periods[0])
        rec = solve(m, FAST.updated(record_series=True))
        N = int(rec.steps_per_mesh[0])
        F = np.stack([rec.series["mesh_force_1_N"][0], rec.series["mesh_force_2_N"][0]], axis=1)
        acc = np.stack([rec.series["acceleration_1_m_per_s2"][0], rec.series["acceleration_2_m_per_s2"][0]], axis=1)
        Fs = float(rec.static_mesh_force_N[0])
        full = _window_metrics(F, acc, Fs)
        assert abs(full["dlc"] - float(np.max(rec.dlc[0]))) <= 1e-12 * full["dlc"]   # the kernel's own window
        short = {}
        for name, w in (("pinion_revolution", z1), ("gear_revolution", z2), ("256_mesh_periods", 256)):
            tiles = [_window_metrics(F[a * N:(a + w) * N], acc[a * N:(a + w) * N], Fs) for a in range(0, L0 - w + 1, w)]
            short[name] = {"window_periods": w, "windows": len(tiles),
                           "worst_rel_error": {k: max(abs(tl[k] - full[k]) / abs(full[k]) for tl in tiles) for k in full}}
        out["pairs"][f"{z1}/{z2}"] = {
            "forcing_period_mesh_cycles": L0, "status": r.status[0], "motion": r.motion[0],
            "mesh_periods_integrated": integrated, "transient_periods": int(r.transient_periods[0]),
            "beyond_one_forcing_period": integrated - L0, "steps_per_mesh": N, "time_solve_s": t,
            "time_per_mesh_period_us": 1e6 * t / integrated, "metrics_full_window": full, "shorter_windows": short}
    out["load_average_after"] = list(os.getloadavg())
    return out


def main() -> None:
    import argparse
    import json
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--errors", action="store_true", help="run only section 6 (errors) and update it in the JSON")
    ap.add_argument("--baseline", type=Path, help="checkout without the errors code, for section 6's baseline")
    ap.add_argument("--periods", action="store_true", help="run only section 7 (long forcing periods) and update it")
    args = ap.parse_args()
    if args.periods:
        from benchmarks._harness import RESULTS
        path = RESULTS / "dynamics.json"
        old = json.loads(path.read_text()) if path.exists() else {}
        old = {k: v for k, v in old.items() if k not in ("benchmark", "machine", "command")}
        write("dynamics", {**old, "long_periods": long_periods()})
        return
    if args.errors:
        from benchmarks._harness import RESULTS
        path = RESULTS / "dynamics.json"
        old = json.loads(path.read_text()) if path.exists() else {}
        old = {k: v for k, v in old.items() if k not in ("benchmark", "machine", "command")}
        write("dynamics", {**old, "errors": errors_speed(args.baseline)})
        return
    out = {"backend": backend_choice()}
    out["single_design"] = single_design()
    out["flops"] = flops(out["single_design"])
    out["throughput"] = throughput()
    out["throughput_without_torque_fluctuation"] = throughput(fluctuations=False)
    out["speed_sweep"] = speed_sweep()
    out["long_periods"] = long_periods()
    write("dynamics", out)  # sections 1-5 are kept even if section 6 fails
    # section 6 against a baseline checkout loads a second compiled kernel; in the process that
    # ran sections 1-5 numba's cache can fail to load it, so run `--errors --baseline DIR` on its own
    out["errors"] = errors_speed(args.baseline)
    write("dynamics", out)


if __name__ == "__main__":
    main()
