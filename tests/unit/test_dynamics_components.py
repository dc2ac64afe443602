"""Adapters to the component models: bearings, thrust films, closed-form meshes."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics.bearing.journal import journal_coefficients
from webgear.physics.bearing.thrust import squeeze_film_force
from webgear.physics.dynamics.analytic_mesh import analytic_mesh, contact_line_length
from webgear.physics.dynamics.components import ShortBearing, journal_state, thrust_film
from webgear.physics.dynamics.settings import ModelOptions
from webgear.physics.mesh.geometry import helical_geometry


def _short_bearing_forces(X, Y, Xd, Yd, mu=0.02, w=800.0, R=0.02, L=0.01, c=40e-6, n=20000):
    """Film force on the journal by direct integration of the short-bearing pressure (Gumbel)."""
    th = np.linspace(0, 2 * np.pi, n + 1)[:-1]
    h = c - X * np.cos(th) - Y * np.sin(th)
    hth = X * np.sin(th) - Y * np.cos(th)
    ht = -Xd * np.cos(th) - Yd * np.sin(th)
    p = np.maximum(-(mu * L ** 3 / (2 * h ** 3)) * (w * hth + 2 * ht), 0.0)
    return -R * np.array([p @ np.cos(th), p @ np.sin(th)]) * (2 * np.pi / n)


def test_short_bearing_model_in_lunds_frame():
    """The Ocvirk closed form against a direct integration of its own pressure field: this
    pins down the frame (x along the load, y ahead in rotation) and every sign."""
    w, R, L, c, e = 800.0, 0.02, 0.01, 40e-6, 0.4
    a0 = 1.0
    X0, Y0 = e * c * math.cos(a0), e * c * math.sin(a0)
    W = -_short_bearing_forces(X0, Y0, 0, 0)
    ang = math.atan2(W[1], W[0])
    xl, yl = np.array([math.cos(ang), math.sin(ang)]), np.array([-math.sin(ang), math.cos(ang)])
    d = 1e-9 * c
    K, C = np.zeros((2, 2)), np.zeros((2, 2))
    for j, v in enumerate((xl, yl)):
        dF = (_short_bearing_forces(X0 + d * v[0], Y0 + d * v[1], 0, 0)
              - _short_bearing_forces(X0 - d * v[0], Y0 - d * v[1], 0, 0)) / (2 * d)
        K[:, j] = -np.array([dF @ xl, dF @ yl])
        dF = (_short_bearing_forces(X0, Y0, d * w * v[0], d * w * v[1])
              - _short_bearing_forces(X0, Y0, -d * w * v[0], -d * w * v[1])) / (2 * d * w)
        C[:, j] = -np.array([dF @ xl, dF @ yl])
    Wm = float(np.hypot(*W))
    dc = ShortBearing().dimensionless(L / (2 * R), e)
    # tolerance: 2e-4 relative, the quadrature and finite-difference error of the direct integration
    assert_allclose(dc.K, K * c / Wm, rtol=2e-4, atol=2e-4)
    assert_allclose(dc.C, C * c * w / Wm, rtol=2e-4, atol=2e-4)
    assert_allclose(dc.attitude_rad, (a0 - ang) % (2 * np.pi), rtol=1e-6)


@pytest.mark.parametrize("angle_deg,rotation", [(-111.88, 1), (68.12, -1), (0.0, 1)])
def test_journal_state_converts_the_load_angle(ref, angle_deg, rotation):
    """Our angle is from +X toward +Y; webgear.physics.bearing.frames measures from straight down."""
    jb = ref.bearing.journal
    st = journal_state(ref, ModelOptions(bearing="reynolds"), 2300.0, math.radians(angle_deg), 838.0, rotation)
    bc = journal_coefficients(jb, 2300.0, 838.0 * 60 / (2 * math.pi), math.radians(angle_deg) + math.pi / 2, rotation)
    assert_allclose(st.K, bc.K_N_per_m, rtol=1e-12)
    # the journal sits at the attitude angle from the load line, turned with the rotation
    u = np.array([math.cos(math.radians(angle_deg)), math.sin(math.radians(angle_deg))])
    off = st.offset_m / np.linalg.norm(st.offset_m)
    assert_allclose((u[0] * off[1] - u[1] * off[0]) * rotation, math.sin(st.attitude_rad), atol=1e-9)
    assert_allclose(np.linalg.norm(st.offset_m), st.eccentricity * jb.radial_clearance_m, rtol=1e-9)


def test_thrust_film_kernel_form_equals_squeeze_film_force(ref):
    """The kernel evaluates W = D0 (h0/h)^3 dh/dt + W_p; seed Eq. 23 through webgear.physics.bearing."""
    th = thrust_film(ref)
    plate, mu = ref.bearing.thrust, ref.bearing.journal.viscosity_Pa_s
    rng = np.random.default_rng(1)
    h = th.h0_m * rng.uniform(0.3, 1.7, 50)
    hd = rng.uniform(-1e-3, 1e-3, 50)
    kernel = th.D0_Ns_per_m * (th.h0_m / h) ** 3 * hd + th.supply_force_N
    assert_allclose(kernel, squeeze_film_force(plate, mu, h, hd), rtol=1e-12)  # the same closed form


def test_contact_line_model_fluctuation(ref):
    """Rigid-tooth limit: peak-to-peak / mean = min(f_a, 1-f_a, f_b, 1-f_b) / (eps_a eps_b)."""
    pair = ref.gear_pair
    g = helical_geometry(pair)
    u = np.linspace(0, 1, 20001)
    L = contact_line_length(pair, u)
    fa, fb = g.contact_ratio_transverse % 1, g.contact_ratio_overlap % 1
    expected = min(fa, 1 - fa, fb, 1 - fb) / (g.contact_ratio_transverse * g.contact_ratio_overlap)
    assert_allclose((L.max() - L.min()) / L.mean(), expected, rtol=1e-3)  # tolerance: the phase grid
    assert_allclose(L.mean(), g.contact_ratio_transverse * pair.face_width_m / math.cos(g.base_helix_angle_rad),
                    rtol=1e-4)
    h1, h2 = analytic_mesh(ref.updated({"gear_pair.stagger_deg": 360 / 25 / 4}), "contact_line")
    phi = np.linspace(0, 2 * np.pi, 400, endpoint=False)
    # a quarter-pitch stagger shifts half 2 by a quarter mesh cycle
    assert_allclose(h2.stiffness(phi), h1.stiffness(phi - np.pi / 2), rtol=1e-12)


def test_ltca_mesh_excites_with_the_unloaded_te(ref):
    from webgear.physics.dynamics.components import mesh_halves
    from webgear.physics.mesh.stiffness import mesh_excitation
    halves = mesh_halves(ref, ModelOptions())
    hm = mesh_excitation(ref)
    phi = np.linspace(0, 2 * np.pi, 33)
    for a, b in zip(halves, hm.halves):
        assert_allclose(a.te(phi), b.unloaded_te(phi), rtol=0, atol=1e-18)
        assert_allclose(a.stiffness(phi), b.stiffness(phi), rtol=1e-14)
