"""The seed's speed sweep with the mesh damping acting always and only in contact.

    PYTHONPATH=. python benchmarks/mesh_damping.py [--points 60] [--located-points 29]
    -> benchmarks/results/mesh_damping.json

The seed's model found chaos and period-2 motion in its speed sweep; this one does not. One
mechanism the seed's model represents differently is the mesh damping during tooth separation
(``ModelOptions.mesh_damping``: 'always' keeps it in the linear part, 'contact' lets it act only
while a half touches). Two sweeps, each at both settings, default solver settings (the Lyapunov
estimate on, as ``webgear sweep``):

* ``reference``: the reference design over 1000-15000 rpm (``--points``, the demo's
  ``webgear sweep --param speed_rpm --from 1000 --to 15000 --points 60 --shared-mesh``);
* ``located_1kW``: the located design at 1 kW over 8000-15000 rpm (``--located-points``), where
  half 1 never touches and the motion stops repeating near the top of the range.

Each record keeps per point the motion label, status, lambda_1 (1/s) and lambda_1 T_m, the
contact-loss fractions and DLC, and the counts of the labels with the speeds of every
non-periodic point.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from collections import Counter

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from benchmarks._harness import write  # noqa: E402
from webgear.physics.design import shipped_design  # noqa: E402
from webgear.physics.dynamics.settings import ModelOptions, SolverSettings  # noqa: E402
from webgear.physics.dynamics.sweep import sweep  # noqa: E402

MODES = ("always", "contact")


def _record(design, speeds, mode: str) -> dict:
    t0 = time.perf_counter()
    sr = sweep(design, "speed_rpm", speeds, options=ModelOptions(mesh_damping=mode),
               settings=SolverSettings(record_series=False), shared_mesh=True)
    wall = time.perf_counter() - t0
    r = sr.response
    z1 = design.gear_pair.teeth_pinion
    rows = []
    for i, v in enumerate(sr.values):
        f_m = float(v) / 60.0 * z1
        lam = float(r.lyapunov_per_s[i])
        rows.append({"speed_rpm": float(v), "motion": r.motion[i], "status": str(r.status[i]),
                     "lyapunov_per_s": lam, "lyapunov_per_mesh_period": lam / f_m,
                     "contact_loss_fraction": [float(x) for x in r.contact_loss_fraction[i]],
                     "dlc": [float(x) for x in r.dlc[i]],
                     "distinct_poincare_points": int(r.distinct_poincare_points[i])})
    periodic = [row for row in rows if row["motion"].startswith("period-")]
    others = [row for row in rows if not row["motion"].startswith("period-")]
    lam_T = [row["lyapunov_per_mesh_period"] for row in rows]
    return {"mesh_damping": mode, "points": len(rows), "failed": [[float(v), m] for v, m in sr.failed],
            "wall_s": round(wall, 1), "motion_counts": dict(Counter(row["motion"] for row in rows)),
            "non_periodic_speeds_rpm": [row["speed_rpm"] for row in others],
            "non_periodic": [{k: row[k] for k in ("speed_rpm", "motion", "lyapunov_per_mesh_period")} for row in others],
            "periodic_lyapunov_per_mesh_period_max": max((row["lyapunov_per_mesh_period"] for row in periodic),
                                                          default=None),
            "lyapunov_per_mesh_period_range": [float(np.nanmin(lam_T)), float(np.nanmax(lam_T))],
            "rows": rows}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--points", type=int, default=60)
    ap.add_argument("--located-points", type=int, default=29)
    args = ap.parse_args()
    cases = {
        "reference": (shipped_design("reference"), list(np.linspace(1000.0, 15000.0, args.points))),
        "located_1kW": (shipped_design("located").updated({"operating.power_kW": 1.0}),
                        list(np.linspace(8000.0, 15000.0, args.located_points))),
    }
    out = {}
    for name, (design, speeds) in cases.items():
        out[name] = {mode: _record(design, speeds, mode) for mode in MODES}
        for mode in MODES:
            rec = out[name][mode]
            print(f"{name} {mode}: {rec['motion_counts']}, non-periodic at {rec['non_periodic_speeds_rpm']}, "
                  f"lambda_1 T_m in {rec['lyapunov_per_mesh_period_range']} ({rec['wall_s']} s)", flush=True)
    write("mesh_damping", {"settings": "SolverSettings(record_series=False), shared mesh", "cases": out}, echo=False)


if __name__ == "__main__":
    main()
