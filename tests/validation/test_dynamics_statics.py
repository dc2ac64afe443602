"""Statics and conservation of the full model (reference design, real mesh and bearings)."""

import math

import pytest
from numpy.testing import assert_allclose

from webgear.physics.dynamics.model import build_model
from webgear.physics.dynamics.settings import ModelOptions, SolverSettings
from webgear.physics.evaluate import evaluate
from webgear.physics.mesh.geometry import helical_geometry

STATIC = ModelOptions(stiffness_variation=False, transmission_error=False, fluctuations=False)
SHORT = SolverSettings(lyapunov=False, record_series=False, min_window_periods=20, poincare_samples=20)


@pytest.mark.parametrize("material", ["silicone_rubber", "spring_steel", "rigid"])
def test_without_excitation_the_response_is_static(ref, material):
    d = ref.updated({"ring.material": material})
    r = evaluate(d, options=STATIC, settings=SHORT)
    assert r.status == ["ok"], r.message
    # reference: DLC = LSC = 1 exactly; tolerance 1e-3 (the requirement), met to ~1e-8
    assert_allclose(r.dlc[0], 1.0, atol=1e-3)
    assert_allclose(r.lsc[0], 1.0, atol=1e-3)
    g = helical_geometry(d.gear_pair)
    arm = g.base_radius_pinion_m * math.cos(g.base_helix_angle_rad)
    # the mean mesh forces balance the input torque; tolerance 1e-6 relative (round-off level)
    assert_allclose(r.mean_mesh_force_N[0].sum() * arm, d.operating.input_torque_Nm, rtol=1e-6)
    assert_allclose(r.rms_acceleration_m_per_s2[0], 0.0, atol=1e-3)  # m/s^2, against ~300 when excited
    assert r.motion == ["period-1"]


@pytest.mark.parametrize("material", ["silicone_rubber", "beryllium_copper"])
def test_power_balance_at_steady_state(ref, material):
    """<P_in> = <P_out> + <dissipated> once the mesh excitation's power (drawn from the
    prescribed rotation) and the bearings' circulatory power are counted; tolerance 1 %."""
    r = evaluate(ref.updated({"ring.material": material}),
                 settings=SolverSettings(lyapunov=False, record_series=False))
    assert r.status == ["ok"], r.message
    p = {k: v[0] for k, v in r.power_W.items()}
    assert p["dissipated"] > 0.05  # W: a real flow to balance (the vibration's losses)
    lhs = p["input"] - p["output"] + p["mesh_excitation"] + p["circulatory"]
    assert abs(lhs - p["dissipated"]) <= 0.01 * p["dissipated"]
    # input - output cancels 100 kW to ~1e-11 W: compare the residual to 1e-6 absolute
    assert_allclose(r.power_W["residual"][0], (lhs - p["dissipated"]) / p["dissipated"], atol=1e-6)
    # the reducer's mean powers: T_in w_in = T_out w_out exactly (100 kW)
    m = build_model(ref, options=ModelOptions())
    assert_allclose(m.torque_in_Nm * m.omega_in_rad_per_s, m.torque_out_Nm * m.omega_out_rad_per_s, rtol=1e-12)
    assert_allclose(p["input"], 100e3, rtol=1e-4)
