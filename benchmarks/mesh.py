"""LTCA of one full mesh period for both halves: the fast active-set contact path against the
cvxpy (Clarabel) path on the same compliance matrices (the baseline), for the reference design
and for a modified one (tip relief, crowning, lead slope: many contact constraints active).
Target: under 1 s for 64 positions x 2 halves. Writes benchmarks/results/mesh.json."""

from __future__ import annotations

import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numpy as np  # noqa: E402

from benchmarks._harness import best_time, write  # noqa: E402
from webgear.physics.design import reference_design  # noqa: E402
from webgear.physics.mesh.ltca import MeshModel, MeshSettings  # noqa: E402
from webgear.physics.mesh.stiffness import body_radii_m, nominal_normal_load_N  # noqa: E402

POSITIONS = 64
MODS = {"gear_pair.modifications.tip_relief_m": 15e-6, "gear_pair.modifications.tip_relief_length_m": 2e-3,
        "gear_pair.modifications.crowning_m": 8e-6, "gear_pair.errors.lead_slope_m": 10e-6,
        "gear_pair.errors.lead_slope_half2_m": -10e-6}


def both_halves(design, solver: str):
    """Build the model and sweep half 1 and half 2 separately (no reuse, no cache)."""
    m = MeshModel(design.gear_pair, design.gear_material, *body_radii_m(design), MeshSettings(solver=solver))
    P = nominal_normal_load_N(design)
    return m.sweep(POSITIONS, P, half=1), m.sweep(POSITIONS, P, half=2)


def case(design) -> dict:
    fast = both_halves(design, "active-set")
    slow = both_halves(design, "cvxpy")
    P = nominal_normal_load_N(design)
    diff = max(float(np.max(np.abs(a.load_N - b.load_N))) / P for a, b in zip(fast, slow))
    t_fast = best_time(lambda: both_halves(design, "active-set"), repeat=5)
    t_cvx = best_time(lambda: both_halves(design, "cvxpy"), repeat=2)
    m = MeshModel(design.gear_pair, design.gear_material, *body_radii_m(design))
    pts = m.points(np.arange(POSITIONS) / POSITIONS)
    t0 = time.perf_counter()
    for i in range(POSITIONS):
        mask = pts.in_contact[i]
        line, slc = np.nonzero(mask)
        m.compliance(line, slc, pts.s_m[i][mask], pts.length_m[i][mask])
    t_assembly = time.perf_counter() - t0
    return {"time_fast_both_halves_s": t_fast, "time_cvxpy_both_halves_s": t_cvx, "speedup_vs_cvxpy": t_cvx / t_fast,
            "time_compliance_assembly_one_half_s": t_assembly,
            "points_per_position_mean": float(pts.in_contact.sum(axis=(1, 2)).mean()),
            "max_load_difference_rel": diff, "target_s": 1.0, "target_met": t_fast < 1.0}


def main() -> None:
    ref = reference_design()
    results = {"reference": case(ref), "modified": case(ref.updated(MODS))}
    write("mesh", {"what": f"LTCA over one mesh period, {POSITIONS} positions x 2 halves, "
                           f"{MeshSettings().slices} slices; fast active set vs cvxpy/Clarabel",
                   "cases": results})


if __name__ == "__main__":
    main()
