"""Journal-bearing equilibrium + 8 coefficients: webgear against ROSS, side by side.

The reference bearing of ``webgear/physics/data/reference.toml`` (D 40 mm, L 20 mm, c 40 um,
mu 0.02 Pa s) under W = 2000 N at 2000, 4000, 8000, 12000 rpm, with one 350-degree land
and its 10-degree groove at the top (load down, between... i.e. opposite the groove),
isoviscous, Swift-Stieber cavitation. ROSS (PyPI ``ross-rotordynamics``, needs Python
>= 3.13) runs in its own cached virtual environment ``.venv-ross/``, made on first use with the
interpreter ``ross_python`` finds: ``$ROSS_PYTHON``, else a ``python3.13``/``python3.14`` that
runs (a pyenv shim only runs when a version is selected), else pyenv's versions folder, else
``uv python find``. It is never a webgear dependency; without such an interpreter (or without
network for the first install) the ROSS comparison is skipped with one line saying how to
enable it, and the webgear timings are still written.

webgear solves the four speeds as a sweep owning one ``WarmStarts`` (a fresh one per repeat, so
no repeat benefits from the one before).

Run: ``PYTHONPATH=. python benchmarks/bearing.py``; writes ``benchmarks/results/bearing.json``
with the machine, commands, per-set times, their ratio and the coefficient differences.
"""

from __future__ import annotations

import json
import math
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
VENV = ROOT / ".venv-ross"
OUT = ROOT / "benchmarks" / "results" / "bearing.json"
SPEEDS = [2000.0, 4000.0, 8000.0, 12000.0]
LOAD_N = 2000.0
ROSS_MESH = {"total_ex_film": 120, "total_ey_film": 20, "total_ez_film": 30}

ROSS_SCRIPT = r'''
import json, sys, time
import numpy as np
from ross.bearings.fixed_geometry import FixedGeometryBearing
from ross.units import Q_
cfg = json.loads(sys.argv[1])
lub = {"liquid_viscosity1": cfg["mu"], "temperature1": 313.15, "liquid_viscosity2": cfg["mu"],
       "temperature2": 373.15, "liquid_density": 860.0, "liquid_specific_heat": 1951.0,
       "liquid_thermal_conductivity": 0.13}
def run(speeds):
    return FixedGeometryBearing(
        n=0, speed=Q_(speeds, "RPM"), journal_diameter=cfg["D"], radial_clearance=cfg["c"],
        pad_thickness=0.01, pivot_angle=Q_([270.0], "deg"), pad_arc=Q_([350.0], "deg"),
        pad_axial_length=[cfg["L"]], preload=[0.0], offset=[0.5], lubricant=lub,
        oil_supply_temperature=Q_(40.0, "degC"), oil_flow_v=Q_(5.0, "l/min"),
        fys_load=-cfg["W"], thermal_type=None, **cfg["mesh"])
run([cfg["speeds"][0]])                      # compile (numba) outside the timing
t = time.perf_counter(); b = run(cfg["speeds"]); dt = time.perf_counter() - t
rows = []
for i, n in enumerate(cfg["speeds"]):
    out = b._results.outputs[i]
    g = lambda k: float(getattr(b, k)[i])
    rows.append({"speed_rpm": n, "eccentricity": float(out["eccentricity"][0]),
                 "attitude_deg": float(np.degrees(out["attitude"][0])),
                 "K": [[g("kxx"), g("kxy")], [g("kyx"), g("kyy")]],
                 "C": [[g("cxx"), g("cxy")], [g("cyx"), g("cyy")]]})
print(json.dumps({"seconds_total": dt, "rows": rows}))
'''


ENABLE = ("set ROSS_PYTHON to a Python >= 3.13 interpreter (or install one with pyenv or uv) "
          "to enable the ROSS comparison")


def _runs_313(cand: str | os.PathLike | None) -> bool:
    """Whether ``cand`` is an interpreter that starts and is Python >= 3.13."""
    if not cand:
        return False
    try:
        res = subprocess.run([str(cand), "-c", "import sys; sys.exit(sys.version_info < (3, 13))"],
                             capture_output=True, timeout=30)
    except (OSError, subprocess.SubprocessError):
        return False
    return res.returncode == 0


def find_base_python() -> str | None:
    """A Python >= 3.13 for ROSS: $ROSS_PYTHON, PATH, pyenv's versions, ``uv python find``."""
    env = os.environ.get("ROSS_PYTHON")
    if env:
        return env if _runs_313(env) else None   # asked for explicitly: no silent substitute
    cands: list = [shutil.which(n) for n in ("python3.13", "python3.14")]
    pyenv_root = Path(os.environ.get("PYENV_ROOT", Path.home() / ".pyenv"))
    cands += sorted(pyenv_root.glob("versions/3.1[3-9]*/bin/python3"), reverse=True)
    uv = shutil.which("uv")
    if uv:
        try:
            found = subprocess.run([uv, "python", "find", ">=3.13"], capture_output=True, text=True, timeout=60)
            cands.append(found.stdout.strip() if found.returncode == 0 else None)
        except (OSError, subprocess.SubprocessError):
            pass
    return next((str(c) for c in cands if _runs_313(c)), None)


def ross_python() -> Path | None:
    """The cached ROSS interpreter, creating ``.venv-ross`` on first use; None (after one line
    saying why and how to enable it) when no interpreter or no install is possible."""
    py = VENV / "bin" / "python"
    if py.exists() and subprocess.run([py, "-c", "import ross"], capture_output=True).returncode == 0:
        return py
    base = find_base_python()
    if base is None:
        why = (f"ROSS_PYTHON={os.environ['ROSS_PYTHON']} is not a Python >= 3.13 that runs"
               if os.environ.get("ROSS_PYTHON") else "no Python >= 3.13 found")
        print(f"ROSS comparison skipped: {why}; {ENABLE}", flush=True)
        return None
    print(f"creating {VENV} with {base} and installing ross-rotordynamics ...", flush=True)
    try:
        subprocess.run([base, "-m", "venv", str(VENV)], check=True)
        subprocess.run([py, "-m", "pip", "install", "-q", "ross-rotordynamics"], check=True)
    except (OSError, subprocess.CalledProcessError) as err:
        print(f"ROSS comparison skipped: installing ross-rotordynamics into {VENV} failed ({err}); "
              f"remove {VENV} and retry with network access", flush=True)
        return None
    return py


def run_ross(jb) -> dict | None:
    py = ross_python()
    if py is None:
        return None
    cfg = {"D": jb.diameter_m, "L": jb.length_m, "c": jb.radial_clearance_m, "mu": jb.viscosity_Pa_s,
           "W": LOAD_N, "speeds": SPEEDS, "mesh": ROSS_MESH}
    with tempfile.NamedTemporaryFile("w", suffix=".py", delete=False) as fh:
        fh.write(ROSS_SCRIPT)
    try:
        env = {**os.environ, "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}
        res = subprocess.run([py, fh.name, json.dumps(cfg)], capture_output=True, text=True, env=env)
    finally:
        os.unlink(fh.name)
    if res.returncode != 0:
        raise SystemExit(f"ROSS run failed:\n{res.stderr[-3000:]}")
    return json.loads(res.stdout.strip().splitlines()[-1])


def run_webgear(jb, grid=None, repeats: int = 5) -> dict:
    from webgear.physics.bearing.grid import AxialGrooves
    from webgear.physics.bearing.journal import ReynoldsBearing, journal_coefficients
    from webgear.physics.bearing.warm import WarmStarts
    grooves = AxialGrooves(1, math.radians(10.0), math.pi)  # groove opposite the load
    model = ReynoldsBearing(grooves, grid)  # cold
    t = time.perf_counter()
    journal_coefficients(jb, LOAD_N, SPEEDS[0], model=model)
    cold = time.perf_counter() - t
    times, rows = [], []
    for _ in range(repeats):
        rows = []
        model = ReynoldsBearing(grooves, grid, warm=WarmStarts())  # one sweep of the speeds
        for n in SPEEDS:
            t = time.perf_counter()
            r = journal_coefficients(jb, LOAD_N, n, model=model)
            times.append(time.perf_counter() - t)
            rows.append({"speed_rpm": n, "eccentricity": r.eccentricity, "attitude_deg": math.degrees(r.attitude_rad),
                         "K": r.K_N_per_m.tolist(), "C": r.C_Ns_per_m.tolist()})
    return {"seconds_per_set_median": float(np.median(times)), "seconds_per_set_min": float(np.min(times)),
            "seconds_first_call": cold, "grid": list(model.grid.__dict__.values()), "rows": rows}


def differences(a: list[dict], b: list[dict]) -> list[dict]:
    out = []
    for ra, rb in zip(a, b):
        ka, kb, ca, cb = (np.array(x) for x in (ra["K"], rb["K"], ra["C"], rb["C"]))
        out.append({"speed_rpm": ra["speed_rpm"], "eccentricity": ra["eccentricity"] - rb["eccentricity"],
                    "attitude_deg": ra["attitude_deg"] - rb["attitude_deg"],
                    "K_rel_to_max": (np.abs(ka - kb).max() / np.abs(kb).max()),
                    "C_rel_to_max": (np.abs(ca - cb).max() / np.abs(cb).max()),
                    "K_rel_entrywise": (np.abs(ka - kb) / np.abs(kb)).tolist(),
                    "C_rel_entrywise": (np.abs(ca - cb) / np.abs(cb)).tolist()})
    return out


LADDER = [(48, 8), (60, 10), (80, 12), (100, 14), (120, 16), (140, 20)]


def equal_convergence(jb, fine: dict, ross_err: list[dict]) -> dict:
    """The fastest grid of ``LADDER`` whose mesh error (max |dK|, |dC| over the matrix's largest
    entry, against the 400 x 56 reference) is no larger than ROSS's at every speed."""
    from webgear.physics.bearing.grid import Grid
    tried = []
    best = None
    for nc, na in LADDER:
        run = run_webgear(jb, Grid(nc, na), repeats=3)
        err = differences(run["rows"], fine["rows"])
        ok = all(max(w["K_rel_to_max"], w["C_rel_to_max"]) <= max(r["K_rel_to_max"], r["C_rel_to_max"])
                 for w, r in zip(err, ross_err))
        worst = max(max(w["K_rel_to_max"], w["C_rel_to_max"]) for w in err)
        tried.append({"grid": [nc, na], "seconds_per_set_median": run["seconds_per_set_median"],
                      "worst_mesh_error": worst, "no_worse_than_ross": ok})
        if ok and (best is None or run["seconds_per_set_median"] < best["seconds_per_set_median"]):
            best = {**run, "worst_mesh_error": worst}
    return {"tried": tried, "chosen": best}


def write_result(result: dict) -> None:
    from webgear.physics.fileio import atomic_output, git_revision
    result = {**result, "git_revision": git_revision()}
    with atomic_output(OUT, overwrite=True) as tmp:
        tmp.write_text(json.dumps(result, indent=2) + "\n", encoding="utf-8")


def main() -> None:
    sys.path.insert(0, str(ROOT))
    from webgear.physics.bearing.grid import Grid
    from webgear.physics.design import reference_design
    jb = reference_design().bearing.journal
    ross = run_ross(jb)
    if ross is None:
        web = run_webgear(jb)
        fine = run_webgear(jb, Grid(400, 56), repeats=1)
        write_result({"benchmark": "journal bearing equilibrium + 8 coefficients, reference bearing, W = 2000 N",
                      "ross": {"skipped": ENABLE}, "speeds_rpm": SPEEDS, "webgear": web,
                      "mesh_error_webgear_default_vs_fine": differences(web["rows"], fine["rows"])})
        print(f"webgear {web['seconds_per_set_median'] * 1e3:.1f} ms/set; wrote {OUT}")
        return
    ross_per_set = ross["seconds_total"] / len(SPEEDS)
    web = run_webgear(jb)
    fine = run_webgear(jb, Grid(400, 56), repeats=1)
    ross_err = differences(ross["rows"], fine["rows"])
    equal = equal_convergence(jb, fine, ross_err)
    result = {
        "benchmark": "journal bearing equilibrium + 8 coefficients, reference bearing, W = 2000 N",
        "machine": {"platform": platform.platform(), "processor": platform.processor(), "cpus": os.cpu_count(),
                    "python": sys.version.split()[0]},
        "commands": {"webgear": "webgear.physics.bearing.journal.journal_coefficients (grooves: 1 x 10 deg opposite the load)",
                     "ross": f"ross.FixedGeometryBearing(pad_arc=350 deg, pivot_angle=270 deg, thermal_type=None, "
                             f"{ROSS_MESH})", "run": "PYTHONPATH=. python benchmarks/bearing.py"},
        "speeds_rpm": SPEEDS,
        "ross": {"seconds_per_set": ross_per_set, "mesh": ROSS_MESH, "rows": ross["rows"]},
        "webgear": web,
        "webgear_fine_reference": {"grid": fine["grid"], "rows": fine["rows"]},
        "ratio_ross_over_webgear": ross_per_set / web["seconds_per_set_median"],
        "ratio_note": "ratio_ross_over_webgear uses webgear's default grid, ~10x better converged than ROSS's "
                      "mesh; ratio_at_equal_convergence uses the fastest grid no worse converged than ROSS",
        "equal_convergence": equal,
        "ratio_at_equal_convergence": (ross_per_set / equal["chosen"]["seconds_per_set_median"]
                                       if equal["chosen"] else None),
        "differences_webgear_minus_ross": differences(web["rows"], ross["rows"]),
        "mesh_error_webgear_default_vs_fine": differences(web["rows"], fine["rows"]),
        "mesh_error_ross_vs_webgear_fine": ross_err,
    }
    write_result(result)
    print(f"ROSS {ross_per_set * 1e3:.0f} ms/set, webgear {web['seconds_per_set_median'] * 1e3:.1f} ms/set "
          f"(ratio {result['ratio_ross_over_webgear']:.0f}; at equal convergence "
          f"{result['ratio_at_equal_convergence'] or float('nan'):.0f}); wrote {OUT}")
    for d in result["differences_webgear_minus_ross"]:
        print(f"  {d['speed_rpm']:>6.0f} rpm: de = {d['eccentricity']:+.4f}, dphi = {d['attitude_deg']:+.2f} deg, "
              f"K {100 * d['K_rel_to_max']:.2f} %, C {100 * d['C_rel_to_max']:.2f} % of max")


if __name__ == "__main__":
    main()
