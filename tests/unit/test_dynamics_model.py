"""Assembly of the 26-DOF model: symmetry, the free rotation, torque balance, rigid joints."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics.dynamics import dofs
from webgear.physics.dynamics.components import LinearBearing
from webgear.physics.dynamics.modal import linearise
from webgear.physics.dynamics.model import build_model
from webgear.physics.dynamics.settings import ModelOptions, SolverSettings
from webgear.physics.errors import InputError

ISO_BEARING = LinearBearing(((3e8, 0.0), (0.0, 3e8)), ((2e4, 0.0), (0.0, 2e4)))
FAST = ModelOptions(mesh="contact_line", bearing=ISO_BEARING)


def test_dof_order_documented_in_one_place():
    names = dofs.names()
    assert len(names) == 26
    assert names[dofs.dof("in", "theta")] == "theta_in" and names[dofs.dof("out", "theta")] == "theta_out"
    assert names[dofs.dof("eg2", "z")] == "z_eg2"


def test_mass_positive_stiffness_and_damping_symmetric(ref):
    m = build_model(ref, options=FAST)
    assert np.all(m.M > 0)
    # symmetric linear bearings: K0 and C0 must be exactly symmetric (to round-off)
    assert_allclose(m.K0, m.K0.T, rtol=0, atol=1e-9 * np.abs(m.K0).max())
    assert_allclose(m.C0, m.C0.T, rtol=0, atol=1e-12 * np.abs(m.C0).max())


def test_only_the_bearings_make_K0_unsymmetric(ref):
    m = build_model(ref, options=ModelOptions(mesh="contact_line", bearing="short"))
    skew = m.K0 - m.K0.T
    expected = np.zeros_like(skew)
    for node, b in m.bearings.items():
        i = [dofs.dof(node, "x"), dofs.dof(node, "y")]
        expected[np.ix_(i, i)] = b.K - b.K.T
    assert_allclose(skew, expected, rtol=0, atol=1e-9 * np.abs(m.K0).max())


@pytest.mark.parametrize("material", ["silicone_rubber", "spring_steel", "rigid"])
def test_rigid_body_mode_removed_exactly(ref, material):
    m = build_model(ref.updated({"ring.material": material}), options=FAST)
    scale = np.abs(m.K0).max() * np.abs(m.phi).max()
    assert_allclose(m.K0 @ m.phi, 0.0, atol=1e-12 * scale)  # tolerance: round-off of the assembly
    assert_allclose(m.C0 @ m.phi, 0.0, atol=1e-12 * np.abs(m.C0).max())
    for ml in m.meshes:
        assert abs(ml.h @ m.phi) < 1e-15
    lin = linearise(m)
    n_free = 25 if material != "rigid" else 17
    assert lin.M.shape == (n_free, n_free)
    # no zero eigenvalue is left: the smallest |lambda| is a physical (slow) mode, > 0
    assert np.min(np.abs(lin.eigenvalues)) > 1e-3
    assert np.all(lin.eigenvalues.real < 0)


def test_mean_torques_balance_only_with_z2_over_z1(ref):
    m = build_model(ref, options=FAST)
    rbp, rbg = m.base_radii_m
    net = m.torque_in_Nm * 1.0 + m.torque_out_Nm * (-rbp / rbg)
    assert abs(net) < 1e-9 * m.torque_in_Nm
    printed = m.torque_in_Nm * ref.gear_pair.teeth_pinion / ref.gear_pair.teeth_gear  # seed Eq. 35 as printed
    assert abs(m.torque_in_Nm - printed * rbp / rbg) > 0.4 * m.torque_in_Nm
    assert abs(m.static["net_torque_Nm"]) < 1e-9 * m.torque_in_Nm


def test_static_mesh_forces_carry_the_input_torque(ref):
    m = build_model(ref, options=FAST)
    from webgear.physics.mesh.geometry import helical_geometry
    g = helical_geometry(ref.gear_pair)
    arm = g.base_radius_pinion_m * math.cos(g.base_helix_angle_rad)
    assert_allclose(sum(m.static["mesh_forces_N"]) * arm, m.torque_in_Nm, rtol=1e-9)
    # the floating pinion shares the load exactly in statics (axial balance of the helices)
    assert_allclose(m.static["mesh_forces_N"][0], m.static["mesh_forces_N"][1], rtol=1e-9)
    assert_allclose(m.static["mesh_forces_N"][0], m.F_static_N, rtol=1e-9)


def test_located_pinion_shares_unequally(ref):
    """Located axially, the pinion no longer equalises the halves: the torsional paths differ
    (input at p1, output at eg2), so with a stiff rim-web joint half 1 carries more."""
    d = ref.updated({"bearing.pinion_axial": {"stiffness_N_per_m": 1e9}, "ring.material": "rigid"})
    m = build_model(d, options=FAST)
    F = m.static["mesh_forces_N"]
    assert F[0] > 1.1 * F[1]
    assert_allclose(sum(F), 2 * m.F_static_N, rtol=1e-9)
    # the soft silicone ring makes the path difference negligible again
    m2 = build_model(d.updated({"ring.material": "silicone_rubber"}), options=FAST)
    F2 = m2.static["mesh_forces_N"]
    assert abs(F2[0] - F2[1]) < 1e-3 * F2[0]


def test_ring_windup_matches_ring_summary(ref):
    from webgear.physics.summary import ring_summary
    m = build_model(ref, options=FAST)
    assert_allclose(np.degrees(np.abs(m.static["ring_windup_rad"])), ring_summary(ref)["static_windup_deg"],
                    rtol=1e-6)
    assert m.splines and m.static["spline_engaged"] == [0, 0]


def test_rigid_ring_joins_rim_and_web(ref):
    m = build_model(ref.updated({"ring.material": "rigid"}), options=FAST)
    assert not m.splines
    for ax in dofs.AXES:
        assert m.alias[dofs.dof("g1", ax)] == dofs.dof("eg1", ax)
    assert_allclose(m.static["ring_windup_rad"], 0.0, atol=0)


def test_mesh_damping_from_the_damping_ratio(ref):
    m = build_model(ref, options=FAST)
    ml = m.meshes[0]
    assert_allclose(ml.c_Ns_per_m, 2 * ref.gear_pair.mesh_damping_ratio * math.sqrt(ml.km_N_per_m * ml.m_eq_kg))


def test_operating_argument_rebuilds(ref):
    op = ref.operating.__class__(**{**ref.operating.to_dict(), "speed_rpm": 4000.0})
    m = build_model(ref, op, FAST)
    assert_allclose(m.omega_in_rad_per_s, 4000 * 2 * math.pi / 60)
    assert_allclose(m.torque_in_Nm, 100e3 / m.omega_in_rad_per_s)


def test_bad_settings_name_the_field():
    with pytest.raises(InputError, match="settings.steps_per_mesh"):
        SolverSettings(steps_per_mesh=2)
    with pytest.raises(InputError, match="options.mesh"):
        ModelOptions(mesh="fem")
    with pytest.raises(InputError, match="options.bearing"):
        build_model(__import__("webgear.physics.design", fromlist=["x"]).reference_design(),
                    options=ModelOptions(mesh="constant", bearing="surrogate"))
