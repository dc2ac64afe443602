"""The integrator's per-step cost of this tree against an earlier commit, interleaved.

    PYTHONPATH=. python benchmarks/dynamics_regression.py [--against REV] [--repeats N] [--periods P]

``--against`` (default ``c8c62e0^``, the tree before the dynamic model was assembled from element
records) is checked out into a temporary ``git worktree`` inside a temporary folder, removed at the
end (on Ctrl-C too) and pruned. Then ``--repeats`` (default 12, at least 10) repeats alternate the
two trees: each repeat runs one subprocess per tree (this interpreter, ``PYTHONPATH`` that tree,
``NUMBA_CACHE_DIR`` a temporary folder of its own per tree, so that the compiled kernels never
mix), (now, before) in even repeats and (before, now) in odd ones. A subprocess builds each case's model
(the shipped designs ``located`` and ``reference``, the two that c8c62e0^ ships, at their own
operating point: ``build_model(shipped_design(name))``), solves it once to warm up, and then
times, in CPU time (``time.process_time``; a batch of one runs on one thread):

* ``solve``: ``solve(model, settings)`` with the transient fixed to P - 1 mesh periods and a
  window of one (``min_transient_periods = max_transient_periods = P - 1``, ``window_periods``
  and ``poincare_samples`` 1, no Lyapunov estimate, no series), so every solve integrates
  exactly P mesh periods: the plan, the packing, the kernel and the response together;
* ``kernel``: the compiled kernel alone on the same packed system (``system.pack`` of
  ``plan.model_system``, run by ``run_packed``, which lived in ``kernel`` before it moved to
  ``system``);

each ``--inner`` times (default 5; the subprocess reports the median), per integration step:
steps = P x the steps per mesh period the plan chose (``Response.steps_per_mesh``, recorded
for each tree). Per case and measure the JSON holds the median per-step cost of each tree over
the repeats, the ratio now / before of each repeat (the two subprocesses of one repeat ran next
to each other in time, under the same load) with its median, min and max, and the verdict on
"median within 5 %, never worse than 10 %": median ratio <= 1.05, and "never" read strictly as
every repeat's ratio <= 1.10 (the median of the worse half of the ratios is given beside it).
The load averages (``os.getloadavg``) before and after are recorded. Writes
``benchmarks/results/dynamics_regression.json`` (``--out NAME`` another name).

The two trees need not model the same physics (the shipped designs and elements may have changed
between them): the DLC of each tree's last solve is recorded to show what was integrated.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CASES = ("located", "reference")   # marine and aero are not shipped in c8c62e0^


def _settings(periods: int):
    from webgear.physics.dynamics.settings import SolverSettings
    return SolverSettings(lyapunov=False, record_series=False, steady_tol=1e-15,
                          min_transient_periods=periods - 1, max_transient_periods=periods - 1,
                          window_periods=1, poincare_samples=1)


def _run_packed():
    """``run_packed`` where the tree has it (``system`` now, ``kernel`` before)."""
    try:
        from webgear.physics.dynamics.system import run_packed
    except ImportError:
        from webgear.physics.dynamics.kernel import run_packed
    return run_packed


def child(cases: list[str], periods: int, inner: int) -> dict:
    """One tree's measurement (run with ``PYTHONPATH`` = that tree): per case, the median over
    ``inner`` timings of the CPU time per step of the solve and of the kernel alone."""
    import numpy as np

    import webgear
    from webgear.physics.design import shipped_design
    from webgear.physics.dynamics.integrate import solve
    from webgear.physics.dynamics.model import build_model
    from webgear.physics.dynamics.plan import model_system
    from webgear.physics.dynamics.system import pack
    run_packed = _run_packed()
    st = _settings(periods)
    out: dict = {"webgear": str(Path(webgear.__file__).resolve().parents[1]), "cases": {}}
    for name in cases:
        m = build_model(shipped_design(name))
        r = solve(m, st)   # warm-up: loads (or compiles) the kernel
        n_periods = int(r.transient_periods[0] + r.window_periods[0])
        steps = n_periods * int(r.steps_per_mesh[0])
        solves = []
        for _ in range(inner):
            t0 = time.process_time()
            r = solve(m, st)
            solves.append((time.process_time() - t0) / steps)
        s = model_system(m, st)
        pk = pack([s])
        run_packed(pk, 1)
        kernels = []
        for _ in range(inner):
            t0 = time.process_time()
            run_packed(pk, 1)
            kernels.append((time.process_time() - t0) / steps)
        out["cases"][name] = {"solve_s_per_step": float(np.median(solves)),
                              "kernel_s_per_step": float(np.median(kernels)),
                              "mesh_periods": n_periods, "steps_per_mesh": int(r.steps_per_mesh[0]), "steps": steps,
                              "status": str(getattr(r.status[0], "value", r.status[0])),
                              "dlc": [float(x) for x in r.dlc[0]]}
    return out


def _spawn(tree: Path, cache: Path, cases: list[str], periods: int, inner: int) -> dict:
    env = {**os.environ, "PYTHONPATH": str(tree), "NUMBA_CACHE_DIR": str(cache)}
    cmd = [sys.executable, str(Path(__file__).resolve()), "--child", "--cases", ",".join(cases),
           "--periods", str(periods), "--inner", str(inner)]
    p = subprocess.run(cmd, env=env, cwd=str(tree), capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"the measurement in {tree} failed:\n{p.stderr[-4000:]}")
    res = json.loads(p.stdout.strip().splitlines()[-1])
    if Path(res["webgear"]) != tree.resolve():
        raise RuntimeError(f"the subprocess for {tree} imported webgear from {res['webgear']}")
    return res


def summarize(now: list[float], before: list[float]) -> dict:
    """Medians of each tree, the paired ratios now / before and the verdict (module docstring)."""
    ratios = sorted(a / b for a, b in zip(now, before))
    worse_half = ratios[len(ratios) // 2:]
    med = statistics.median(ratios)
    return {"now_median_s_per_step": statistics.median(now), "before_median_s_per_step": statistics.median(before),
            "ratio_median": med, "ratio_min": ratios[0], "ratio_max": ratios[-1],
            "ratio_median_of_worse_half": statistics.median(worse_half),
            "ratios": [a / b for a, b in zip(now, before)],
            "median_within_5_percent": med <= 1.05, "every_repeat_within_10_percent": ratios[-1] <= 1.10,
            "meets_target": med <= 1.05 and ratios[-1] <= 1.10}


def _git(*args: str) -> str:
    return subprocess.run(["git", "-C", str(ROOT), *args], check=True, capture_output=True, text=True).stdout.strip()


def measure(against: str, repeats: int, periods: int, inner: int, cases: list[str]) -> dict:
    import shutil
    rev = _git("rev-parse", "--verify", against + "^{commit}")
    tmp = Path(tempfile.mkdtemp(prefix="webgear-regression-"))
    base = tmp / "before"
    load_before = list(os.getloadavg())
    try:
        _git("worktree", "add", "--detach", str(base), rev)
        trees = {"now": ROOT, "before": base}
        caches = {k: tmp / f"numba-{k}" for k in trees}
        runs: dict = {k: [] for k in trees}
        t_start = time.perf_counter()
        for i in range(repeats):
            order = ("now", "before") if i % 2 == 0 else ("before", "now")
            for k in order:
                runs[k].append(_spawn(trees[k], caches[k], cases, periods, inner))
            print(f"repeat {i + 1}/{repeats} done ({time.perf_counter() - t_start:.0f} s)", file=sys.stderr)
    finally:
        subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(base)], capture_output=True)
        shutil.rmtree(tmp, ignore_errors=True)
        subprocess.run(["git", "-C", str(ROOT), "worktree", "prune"], capture_output=True)
    load_after = list(os.getloadavg())
    result: dict = {}
    for name in cases:
        first = {k: runs[k][0]["cases"][name] for k in runs}
        result[name] = {
            "mesh_periods": first["now"]["mesh_periods"],
            "steps_per_mesh": {k: v["steps_per_mesh"] for k, v in first.items()},
            "steps": {k: v["steps"] for k, v in first.items()}, "status": {k: v["status"] for k, v in first.items()},
            "dlc": {k: v["dlc"] for k, v in first.items()},
            **{measure_: summarize([r["cases"][name][f"{measure_}_s_per_step"] for r in runs["now"]],
                                   [r["cases"][name][f"{measure_}_s_per_step"] for r in runs["before"]])
               for measure_ in ("solve", "kernel")}}
    return {"against": against, "against_commit": rev, "now_commit": _git("rev-parse", "HEAD"),
            "repeats": repeats, "periods": periods, "inner": inner,
            "timing": ("CPU time (process_time) per integration step, steps = periods x steps per mesh period; "
                       "per subprocess the median of `inner` timings after one warm-up solve; one subprocess per "
                       "tree and repeat, the order alternating (now, before), (before, now), ..."),
            "verdict_rule": ("median ratio now/before <= 1.05, and never worse than 10 % read as every repeat's "
                             "ratio <= 1.10 (ratio_median_of_worse_half given beside it)"),
            "cases": result, "load_average_before": load_before, "load_average_after": load_after}


def main() -> None:
    import argparse
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--against", default="c8c62e0^", help="the baseline revision (default c8c62e0^)")
    ap.add_argument("--repeats", type=int, default=12, help="interleaved repeats (>= 10; default 12)")
    ap.add_argument("--periods", type=int, default=1000, help="mesh periods each solve integrates (default 1000)")
    ap.add_argument("--inner", type=int, default=5, help="timings per subprocess, median reported (default 5)")
    ap.add_argument("--cases", default=",".join(CASES), help="shipped designs, comma-separated")
    ap.add_argument("--out", default="dynamics_regression", help="results/NAME.json")
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    cases = [c for c in args.cases.split(",") if c]
    if args.child:
        print(json.dumps(child(cases, args.periods, args.inner)))
        return
    if args.repeats < 10 or args.periods < 2 or args.inner < 1:
        ap.error("--repeats must be >= 10, --periods >= 2, --inner >= 1")
    sys.path.insert(0, str(ROOT))
    from benchmarks._harness import write
    write(args.out, measure(args.against, args.repeats, args.periods, args.inner, cases))


if __name__ == "__main__":
    main()
