"""The compiled kernel against the NumPy reference right-hand side, and the ETDRK4 scheme."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics.dynamics import kernel as K
from webgear.physics.dynamics.etd import etd_matrices, phi_functions, spectral_radius, step_matrix
from webgear.physics.dynamics.model import build_model
from webgear.physics.dynamics.plan import model_system
from webgear.physics.dynamics.reference import ReferenceRHS
from webgear.physics.dynamics.settings import ModelOptions
from webgear.physics.dynamics.system import pack


def test_deadzone():
    assert K.deadzone(2.0, 0.5) == 1.5
    assert K.deadzone(-2.0, 0.5) == -1.5
    assert K.deadzone(0.3, 0.5) == 0.0 and K.deadzone(-0.5, 0.5) == 0.0


ENDPLAY = {"bearing.pinion_axial.stiffness_N_per_m": 1e9, "bearing.pinion_endplay.clearance_m": 1e-7,
           "bearing.pinion_endplay.stiffness_N_per_m": 2e9}
"""A located pinion with end-play stops that the random states engage and open."""


@pytest.mark.parametrize("material,extra,damping", [("silicone_rubber", {}, "always"), ("rigid", {}, "always"),
                                                    ("spring_steel", {"gear_pair.stagger_deg": 3.0}, "always"),
                                                    ("silicone_rubber", ENDPLAY, "always"),
                                                    ("silicone_rubber", {}, "contact")])
def test_kernel_rhs_equals_reference_rhs(ref, material, extra, damping):
    """At random states (teeth apart, back contact, splines engaged, thin films included) the
    kernel's N and the reference's full derivative agree to round-off, with the mesh damping
    always on and only in contact."""
    d = ref.updated({"ring.material": material, **extra})
    m = build_model(d, options=ModelOptions(mesh="contact_line", bearing="short", mesh_damping=damping))
    s = model_system(m)
    pk = pack([s])
    ip, fp = pk.ip[0], pk.fp[0]
    rhs = ReferenceRHS(m)
    rng = np.random.default_rng(7)
    n = 26
    W = np.zeros((3, 2 * n))  # the state in row 0, N into row 2
    G = np.zeros(n)
    aux = np.zeros(16)
    scale = np.abs(s.y0) + 1e-6
    for trial in range(20):
        y = s.y0 + rng.standard_normal(2 * n) * scale * 0.3
        y[~np.isin(np.arange(2 * n) % n, m.alias)] = 0.0  # a rigid joint's absorbed slots stay zero
        j = int(rng.integers(0, s.n_steps))
        t = j * s.h  # a step start: the tables are exact there
        W[0] = y
        K.nonlinear(W, 0, t, 2 * j, ip, fp, 2, aux, G)
        kernel = s.L @ y
        kernel[n:] += W[2, :n]
        ref_ = rhs(t, y)
        assert_allclose(kernel, ref_, rtol=1e-9, atol=1e-9 * np.abs(ref_).max())
        _, F = rhs.forces(t, y)
        assert_allclose(aux[:2], F, rtol=1e-9, atol=1e-9 * max(abs(F[0]), abs(F[1]), 1.0))


def _dense_etdrk4(s, ip, fp, y, t, j):
    """Cox & Matthews' ETDRK4 step with the dense matrices and ``nonlinear``'s N."""
    n = len(y) // 2
    E, E2, Q, F1, F2, F3 = s.mats
    W = np.zeros((3, 2 * n))
    aux, G = np.zeros(16), np.zeros(n)

    def N(z, tt, it):
        W[0] = z
        K.nonlinear(W, 0, tt, it, ip, fp, 2, aux, G)
        return W[2, :n].copy()

    h = s.h
    nu = N(y, t, 2 * j)
    a = E2 @ y + Q @ nu
    na = N(a, t + h / 2, 2 * j + 1)
    b = E2 @ y + Q @ na
    nb = N(b, t + h / 2, 2 * j + 1)
    c = E2 @ a + Q @ (2 * nb - nu)
    nc = N(c, t + h, 2 * j + 2)
    return E @ y + F1 @ nu + F2 @ (2 * (na + nb)) + F3 @ nc, nu


@pytest.mark.parametrize("material,extra,damping", [("silicone_rubber", {}, "always"),
                                                    ("spring_steel", {"gear_pair.stagger_deg": 3.0}, "always"),
                                                    ("silicone_rubber", ENDPLAY, "always"),
                                                    ("silicone_rubber", {}, "contact")])
def test_lowrank_step_equals_dense_etdrk4(ref, material, extra, damping):
    """``etd_step`` (the forces' low-rank form) is the dense ETDRK4 step to round-off (about
    1e-15 of the state's scale measured), at random states with the teeth apart, in back contact
    and the splines engaged."""
    d = ref.updated({"ring.material": material, **extra})
    m = build_model(d, options=ModelOptions(mesh="contact_line", bearing="short", mesh_damping=damping))
    s = model_system(m)
    s.build_mats()
    pk = pack([s])
    ip, fp, mat = pk.ip[0], pk.fp[0], pk.mat[0]
    lr = K._lowrank(ip, fp, mat)
    Z = np.zeros((K.NZROWS, lr.shape[1]))
    rng = np.random.default_rng(11)
    n = 26
    scale = np.abs(s.y0) + 1e-6
    W = np.zeros((K.NROWS, 2 * n))
    aux, aux_s = np.zeros(16), np.zeros(16)
    for trial in range(10):
        y = s.y0 + rng.standard_normal(2 * n) * scale * 0.3
        y[~np.isin(np.arange(2 * n) % n, m.alias)] = 0.0
        j = int(rng.integers(0, s.n_steps))
        t = j * s.h
        W[0] = y
        K.etd_step(W, 0, 1, t, 2 * j, s.h, ip, fp, lr, aux, aux_s, Z)
        dense, nu = _dense_etdrk4(s, ip, fp, y, t, j)
        scale_y = np.abs(dense[:n]).max(), np.abs(dense[n:]).max()
        assert_allclose(W[1, :n], dense[:n], rtol=0, atol=1e-13 * scale_y[0])
        assert_allclose(W[1, n:], dense[n:], rtol=0, atol=1e-13 * scale_y[1])
        for i in range(2):  # the mesh accelerations' N part that the metrics use
            oi, ov = ip[K.O_MIDX] + K.MAXNNZ * i, ip[K.O_MVAL] + K.MAXNNZ * i
            h_nu = sum(fp[ov + k] * nu[ip[oi + k]] for k in range(ip[ip[K.O_MNNZ] + i]))
            assert_allclose(aux[10 + i], h_nu, rtol=1e-10, atol=1e-12 * np.abs(nu).max())


def test_phi_functions_of_a_scalar():
    z = -3.7
    E, p1, p2, p3 = phi_functions(np.array([[z]]), 3)
    assert_allclose(E[0, 0], math.exp(z), rtol=1e-12)  # expm: ~10 ulp
    assert_allclose(p1[0, 0], (math.exp(z) - 1) / z, rtol=1e-12)
    assert_allclose(p2[0, 0], (math.exp(z) - 1 - z) / z ** 2, rtol=1e-12)
    assert_allclose(p3[0, 0], (math.exp(z) - 1 - z - z * z / 2) / z ** 3, rtol=1e-11)


def test_etdrk4_exact_for_a_constant_force():
    """y' = L y + [0; f]: ETDRK4 reproduces the exact solution for any step (stiff L)."""
    L = np.array([[0.0, 1.0], [-4e8, -2e5]])  # a stiff, overdamped oscillator
    f = np.array([3e3])
    h = 1e-2  # 20 time constants of the slow (k/c = 2000 1/s) mode
    mats = etd_matrices(L, h)
    y = np.array([0.0, 0.0])
    E, E2, Q, F1, F2, F3 = mats
    ynew = E @ y + (F1 + 4 * F2 + F3) @ f
    x_inf = f[0] / 4e8
    exact_E = phi_functions(L * h, 1)
    exact = exact_E[0] @ y + h * exact_E[1][:, 1:] @ f
    assert_allclose(ynew, exact, rtol=1e-10, atol=1e-15)  # atol: m and m/s, far below the scales 1e-5, 1e-2
    assert_allclose(ynew[0], x_inf, rtol=1e-6)  # long step: settled on the static deflection


def test_step_matrix_is_stable_only_for_small_explicit_stiffness():
    L = np.array([[0.0, 1.0], [-1.0, -0.1]])
    mats = etd_matrices(L, 0.1)
    soft = np.array([[-0.5, 0.0]])   # explicit extra stiffness 0.5: harmless
    stiff = np.array([[-2e3, 0.0]])  # explicit stiffness 2000 at h = 0.1: unstable
    assert spectral_radius(step_matrix(mats, soft)) < 1
    assert spectral_radius(step_matrix(mats, stiff)) > 1
