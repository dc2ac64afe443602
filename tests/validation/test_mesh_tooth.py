"""Tooth compliance against independent forms: Tian's closed-form potential-energy integrals,
the bilinear consistency of the fillet term, and the continuum Green's function of the face
coupling.

Tolerances: tabulated integrals vs adaptive quadrature 1e-5 (trapezoid tables of 4001 nodes);
algebraic identities 1e-12; discretised coupling kernel vs continuum 2e-3 at 1/50 of lambda.
"""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import quad

from webgear.physics.mesh.tooth import VirtualTooth, hertz_compliance, sainsot_coefficients

E, NU = 206e9, 0.3
Ep, G = E / (1 - NU ** 2), E / (2 * (1 + NU))


def spur_tooth_rooted_at_base(z: int = 40) -> VirtualTooth:
    """A spur tooth whose root circle is its base circle, Tian's setting (no root segment)."""
    an = math.radians(20.0)
    return VirtualTooth(z, 0.0, 0.002, an, 0.0, 0.0, addendum_coef=1.0, dedendum_coef=z * (1 - math.cos(an)) / 2,
                        E_Pa=E, nu=NU, root_to_bore_ratio=1.6)


@pytest.mark.parametrize("frac", [0.1, 0.5, 0.9])
def test_beam_compliance_matches_tian(frac):
    t = spur_tooth_rooted_at_base()
    a2 = t.alpha2
    r = t.rb + frac * (t.ra - t.rb)
    a1 = math.sqrt((r / t.rb) ** 2 - 1) - a2
    den = lambda a: math.sin(a) + (a2 - a) * math.cos(a)
    opts = dict(epsabs=0.0, epsrel=1e-12)
    kb = quad(lambda a: 3 * (1 + math.cos(a1) * ((a2 - a) * math.sin(a) - math.cos(a))) ** 2 * (a2 - a)
              * math.cos(a) / (2 * Ep * den(a) ** 3), -a1, a2, **opts)[0]
    ks = quad(lambda a: 1.2 * (a2 - a) * math.cos(a) * math.cos(a1) ** 2 / (2 * G * den(a)), -a1, a2, **opts)[0]
    ka = quad(lambda a: (a2 - a) * math.cos(a) * math.sin(a1) ** 2 / (2 * Ep * den(a)), -a1, a2, **opts)[0]
    c = t.self_compliance(np.array([frac]))
    assert_allclose([c["bending"][0], c["shear"][0], c["compression"][0]], [kb, ks, ka], rtol=1e-5)


def test_cross_compliance_is_symmetric_psd_and_matches_diagonal():
    t = VirtualTooth(25, 0.1, 0.002, math.radians(20), math.radians(25), math.radians(23.4), 1.0, 1.25, E, NU, 1.3)
    frac = np.linspace(0.02, 0.98, 30)
    C = t.cross_compliance(t.points(frac))
    assert_allclose(C, C.T, rtol=1e-12)                                    # Maxwell-Betti
    assert np.linalg.eigvalsh(C).min() > -1e-12 * np.abs(C).max()
    diag = sum(t.self_compliance(frac).values())
    assert_allclose(np.diag(C), diag, rtol=1e-12)
    # a load further from the root deflects every point more (monotone influence)
    assert np.all(np.diff(C[0]) >= 0)


def test_sainsot_fillet_formula_form():
    t = spur_tooth_rooted_at_base()
    frac = np.array([0.3])
    p = t.points(frac)
    L, M, P, Q = sainsot_coefficients(1.6, t.S_f / (2 * t.rf))
    u = p.v0 * t.S_f / p.c
    a1 = math.atan2(p.s[0], p.c[0])
    direct = math.cos(a1) ** 2 / E * (L * (u / t.S_f) ** 2 + M * u / t.S_f + P * (1 + Q * math.tan(a1) ** 2))
    assert_allclose(t.self_compliance(frac)["fillet"], direct, rtol=1e-12)   # Sainsot et al. (2004) Eq. (8)


def test_face_kernel_uniform_load_and_uncoupled_limit():
    t = spur_tooth_rooted_at_base()
    for coupled in (True, False):
        Gk = t.face_kernel(30, 1e-3, coupled)
        assert_allclose(Gk @ np.full(30, 1e-3), np.ones(30), rtol=1e-10)   # uniform load: no coupling effect
    assert_allclose(t.face_kernel(30, 1e-3, False), np.eye(30) / 1e-3, rtol=1e-14)


def test_face_kernel_converges_to_continuum_green_function():
    t = spur_tooth_rooted_at_base()
    l1, l2 = (0.8 - NU) * t.h_e ** 2, (11 / 140) * t.h_e ** 4
    lam = math.sqrt(l1)
    d = lam / 50
    n = 1001                                    # +-10 lambda: the face ends are far away
    Gk = t.face_kernel(n, d)
    centre = n // 2
    z = np.array([0.0, 0.5, 1.0, 2.0]) * lam
    cont = [quad(lambda k: math.cos(k * zz) / (1 + l1 * k * k + l2 * k ** 4), 0, np.inf, limit=400)[0] / math.pi
            for zz in z]
    disc = Gk[centre, centre + np.rint(z / d).astype(int)]
    assert_allclose(disc, cont, rtol=2e-3)


def test_hertz_value():
    assert_allclose(hertz_compliance(E, NU), 4 * (1 - NU ** 2) / (math.pi * E), rtol=1e-15)   # Yang & Lin (1987)
