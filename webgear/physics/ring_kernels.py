"""The ring's section formulas and quadratures, written once for floats, arrays and compiled loops.

Each section formula below is plain arithmetic, so the same function serves a float, a NumPy
array (``webgear.physics.ring``, ``webgear.physics.ring_radial`` call them on the quadrature nodes) and, compiled
by numba, the row loops ``axial_sums`` and ``layer_sums`` that every ring stiffness comes from: the
scalar path (one design, ``conical_ring_stiffness``, ``conical_layer_stiffness``) and the batch
(``webgear.physics.ring_batch``) run the same code on the same Gauss-Legendre nodes. A loop over rows
with the nodes inside keeps each row's 24 nodes in registers; NumPy's broadcasting would stream
(rows x 24) temporaries through memory for every operation, about 8 times slower.

Formulas (m, -): ``section`` area pi (r_o^2 - rho^2) and second moment A (r_o^2 + rho^2) / 4 of
an annulus, written without the cancellation of a thin wall; ``cowper_inverse`` 1 / Cowper's (1966)
shear coefficient of a hollow circle; per unit length and unit shear modulus of a bonded annulus
r_i..r_o (``webgear.physics.ring_radial``): ``torsion_unit`` 4 pi / (1/r_i^2 - 1/r_o^2),
``axial_shear_unit`` 2 pi / ln(r_o / r_i), ``radial_unit`` the plane-strain 4 pi / D,
``rocking_unit`` pi r_i^2 (r_i^2 + r_o^2) / (r_o^2 - r_i^2).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from numba import njit


@lru_cache(maxsize=8)
def _legendre(n: int) -> tuple[np.ndarray, np.ndarray]:
    return np.polynomial.legendre.leggauss(n)


def gauss_nodes(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes q on [0, 1] (z = L q from the big end) and weights w summing to 2:
    int_0^L f dz = L / 2 sum w f(L q)."""
    x, w = _legendre(n)
    return 0.5 * (x + 1.0), w


def section(rho, h):
    """(area m^2, second moment m^4) of the annulus rho..rho + h."""
    ro = rho + h
    area = math.pi * (ro - rho) * (ro + rho)
    return area, 0.25 * area * (ro * ro + rho * rho)


def cowper_inverse(r_in, r_out, nu):
    """1 / kappa of Cowper's (1966) shear coefficient of a hollow circular section, -:
    kappa = 6 (1 + nu) (1 + m^2)^2 / ((7 + 6 nu)(1 + m^2)^2 + (20 + 12 nu) m^2), m = r_in / r_out,
    divided out: m^2 / (1 + m^2)^2 = t^2 with t = r_in r_out / (r_in^2 + r_out^2)."""
    t = r_in * r_out / (r_in * r_in + r_out * r_out)
    return ((7 + 6 * nu) + (20 + 12 * nu) * t * t) / (6 * (1 + nu))


def torsion_unit(a, b):
    """Torsional stiffness per unit length and unit G of a bonded annulus a..b, m^2 (N m/rad per m per Pa)."""
    return 4.0 * math.pi * a * a * b * b / ((b - a) * (b + a))


def axial_shear_unit(a, b, lam=None):
    """Axial shear stiffness per unit length and unit G of a bonded annulus a..b, - (``lam``: ln(b/a))."""
    return 2.0 * math.pi / (np.log(b / a) if lam is None else lam)


def rocking_unit(a, b):
    """Rocking moment per unit length, unit rotation and unit G of a bonded annulus a..b, m^2."""
    return math.pi * a * a * (a * a + b * b) / ((b - a) * (b + a))


def radial_unit(a, b, nu, lam=None):
    """Plane-strain radial stiffness per unit length and unit G of a bonded annulus a..b, -
    (derivation in ``webgear.physics.ring_radial.radial_per_length``; ``lam``: ln(b/a))."""
    eta = (1.0 - 2.0 * nu) / (2.0 * (1.0 - nu))
    p, m = 1.0 + eta, 1.0 - eta
    den = p * (np.log(b / a) if lam is None else lam) - m * m * ((b - a) * (b + a)) / (p * (a * a + b * b))
    return 4.0 * math.pi / den


_section, _cowper_inverse = njit(cache=True)(section), njit(cache=True)(cowper_inverse)
_torsion, _axial_shear = njit(cache=True)(torsion_unit), njit(cache=True)(axial_shear_unit)
_rocking, _radial = njit(cache=True)(rocking_unit), njit(cache=True)(radial_unit)


@njit(cache=True)
def axial_sums(L, rho_big, h, tan_a, nu, q, w, shear):  # pragma: no cover - compiled
    """Node sums of the axial path's compliance integrals, one row per tube (1-D arrays, m, -):
    columns sum w / A, sum w / J, sum w (1 - q)^2 / I, sum w / (kappa A) (0 without ``shear``);
    int_0^L f dz = L / 2 sum w f at z = L q from the big end."""
    n, k = L.shape[0], q.shape[0]
    out = np.zeros((n, 4))
    for i in range(n):
        s0 = s1 = s2 = s3 = 0.0
        tl = L[i] * tan_a[i]
        for j in range(k):
            rho = rho_big[i] - tl * q[j]
            area, inertia = _section(rho, h[i])
            arm = 1.0 - q[j]
            ia, ii = w[j] / area, w[j] / inertia
            s0 += ia
            s1 += 0.5 * ii
            s2 += arm * arm * ii
            if shear:
                s3 += ia * _cowper_inverse(rho, rho + h[i], nu[i])
        out[i, 0], out[i, 1], out[i, 2], out[i, 3] = s0, s1, s2, s3
    return out


@njit(cache=True)
def layer_sums(L, rho_big, h, tan_a, nu, q, w):  # pragma: no cover - compiled
    """Node sums of the radial path's slice integrals, one row per layer (1-D arrays, m, -):
    columns sum w k_t', sum w k_z', sum w k_r', sum w k_r' q, sum w k_r' q^2, sum w m' (per unit G)."""
    n, k = L.shape[0], q.shape[0]
    out = np.zeros((n, 6))
    for i in range(n):
        s0 = s1 = s2 = s3 = s4 = s5 = 0.0
        tl = L[i] * tan_a[i]
        for j in range(k):
            a = rho_big[i] - tl * q[j]
            b = a + h[i]
            lam = np.log(b / a)
            kr = w[j] * _radial(a, b, nu[i], lam)
            s0 += w[j] * _torsion(a, b)
            s1 += w[j] * _axial_shear(a, b, lam)
            s2 += kr
            s3 += kr * q[j]
            s4 += kr * q[j] * q[j]
            s5 += w[j] * _rocking(a, b)
        out[i, 0], out[i, 1], out[i, 2], out[i, 3], out[i, 4], out[i, 5] = s0, s1, s2, s3, s4, s5
    return out
