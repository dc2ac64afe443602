"""Elastic-ring stiffness: webgear's fixed Gauss-Legendre quadrature against adaptive
``scipy.integrate.quad`` of the same three compliance integrals (the baseline), for the
reference ring in each seed material. Writes benchmarks/results/ring.json."""

from __future__ import annotations

import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from scipy.integrate import quad  # noqa: E402

from benchmarks._harness import best_time, write  # noqa: E402
from webgear.physics.design import reference_design  # noqa: E402
from webgear.physics.materials import SEED_RING_MATERIALS, builtin_materials  # noqa: E402
from webgear.physics.ring import cowper_kappa, ring_stiffness  # noqa: E402


def quad_stiffness(ring, mat):
    t = math.tan(ring.cone_angle_rad)
    h, L = ring.thickness_m, ring.length_m
    rho = lambda z: ring.big_inner_radius_m - z * t
    area = lambda z: math.pi * ((rho(z) + h) ** 2 - rho(z) ** 2)
    inertia = lambda z: math.pi / 4 * ((rho(z) + h) ** 4 - rho(z) ** 4)
    opts = dict(epsabs=0.0, epsrel=1e-12)
    ca = quad(lambda z: 1 / (mat.E * area(z)), 0, L, **opts)[0]
    ct = quad(lambda z: 1 / (mat.G * 2 * inertia(z)), 0, L, **opts)[0]
    cb = quad(lambda z: (L - z) ** 2 / (mat.E * inertia(z)), 0, L, **opts)[0]
    cs = quad(lambda z: 1 / (float(cowper_kappa(rho(z), rho(z) + h, mat.nu)) * mat.G * area(z)), 0, L, **opts)[0]
    return 1 / ca, 1 / ct, 1 / (cb + cs)


def main() -> None:
    d = reference_design()
    lib = builtin_materials()
    rows = {}
    for name in SEED_RING_MATERIALS:
        mat = lib[name]
        k = ring_stiffness(d.ring, mat)
        kq = quad_stiffness(d.ring, mat)
        ours = (k.axial_N_per_m, k.torsional_Nm_per_rad, k.bending_N_per_m)
        rows[name] = {"axial_N_per_m": ours[0], "torsional_Nm_per_rad": ours[1], "bending_N_per_m": ours[2],
                      "max_rel_diff_vs_quad": max(abs(a / b - 1) for a, b in zip(ours, kq))}
    mat = lib["silicone_rubber"]
    t_gauss = best_time(lambda: ring_stiffness(d.ring, mat), repeat=7, number=200)
    t_quad = best_time(lambda: quad_stiffness(d.ring, mat), repeat=5, number=20)
    write("ring", {"what": "one ring stiffness set (axial, torsion, bending with shear)",
                   "time_gauss24_s": t_gauss, "time_scipy_quad_s": t_quad, "speedup_vs_quad": t_quad / t_gauss,
                   "materials": rows})


if __name__ == "__main__":
    main()
