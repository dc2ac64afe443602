"""The design's errors (``[gear_pair.errors]``) in the statics and the dynamics, against
geometric and independent linear references."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics.dynamics import build_model
from webgear.physics.dynamics.plan import linear_part
from webgear.physics.dynamics.settings import ModelOptions, SolverSettings
from webgear.physics.evaluate import evaluate
from webgear.physics.groove import groove_stiffness
from webgear.physics.mesh.geometry import helical_geometry

FAST = SolverSettings(lyapunov=False)


def _timing(design, T):
    return design.updated({"gear_pair.errors.timing_error_m": T})


def _located_rigid(ref):
    return ref.updated({"bearing.pinion_axial": {"stiffness_N_per_m": 1e9, "damping_ratio": 0.02},
                        "ring.material": "rigid"})


@pytest.mark.parametrize("T", [-20e-6, -10e-6, 5e-6, 10e-6, 20e-6])
def test_floating_pinion_absorbs_timing_error_by_its_axial_shift(ref, T):
    """Floating pinion (no axial stiffness but the meshes'): the halves keep equal shares and the
    pinion shifts axially by the geometric value.

    Derivation. Mesh i compresses by delta_i = ... - s_i sin(beta_b) (z_pi - z_gi) with s_1 = +1,
    s_2 = -1 (opposite hands), and carries F_i = k_m (delta_i - e_i - b/2). The axial balance of
    a pinion held by nothing but the meshes (the squeeze films have no static stiffness) is
    sin(beta_b) (F_1 - F_2) = 0, so F_1 = F_2 whatever the error; with equal forces every elastic
    deflection is that of the error-free pair and the only new displacement is the zero-energy
    one, a rigid axial shift dz of the pinion: it changes delta_1 by -sin(beta_b) dz and delta_2
    by +sin(beta_b) dz. Equal forces need delta_2 - delta_1 = e_2 - e_1 = -T (the timing error T
    makes half 2's separation e_2 smaller by T), so 2 sin(beta_b) dz = -T:

        dz = -T / (2 sin(beta_b)),   |dz| = T / (2 sin(beta_b)),

    towards half 1 (-Z) for T > 0. Reference: that value, exact in statics (1e-9 relative);
    the dynamic mean shares equal to 1e-3 (the reference's tolerance)."""
    sb = math.sin(helical_geometry(ref.gear_pair).base_helix_angle_rad)
    m0, m = build_model(ref), build_model(_timing(ref, T))
    assert min(m.static["thrust_film_m"]) > 0  # the films stay open
    dz = np.subtract(m.static["pinion_axial_m"], m0.static["pinion_axial_m"])
    assert_allclose(dz, -T / (2 * sb) * np.ones(2), rtol=1e-9)
    assert_allclose(m.static["mesh_share"], [0.5, 0.5], atol=1e-9)
    if abs(T) == 10e-6:  # the dynamic mean shares (two runs keep the test short)
        r = evaluate(_timing(ref, T), settings=FAST)
        F = r.mean_mesh_force_N[0]
        assert r.status[0] == "ok"
        assert_allclose(F / F.sum(), [0.5, 0.5], atol=1e-3)


def _independent_share_change_per_m(design, model):
    """Static change of half 2's share per metre of timing error of a located pinion on a rigid
    web ring, by superposition of the compliances of the differential load path, from the
    spring values alone (not the model's assembly).

    An extra force dF on mesh 1 and -dF on mesh 2 (the sum is fixed by the input torque) loads
    (a) every pinion half axially by +dF sin(beta_b) (its locating spring k_pa, one per half) and
    every gear half by -dF sin(beta_b) (web axial support k_wa per half; the symmetric loads leave
    the relief grooves' axial springs unloaded), (b) the pinion's relief groove in torsion by
    dF cos(beta_b) r_bp and the gear web's by dF cos(beta_b) r_bg (the shafts carry the external
    torques only), (c) no lateral motion: the journals are the static reference (held in
    statics) and a rigid ring joins rim and web. delta_1 - delta_2 changes by -dF C_s with

        C_s = 2 sin^2(beta_b) (1/k_pa + 1/k_wa) + (cos(beta_b) r_bp)^2 / k_pt + (cos(beta_b) r_bg)^2 / k_gt,

    and compatibility delta_i = e_i + b/2 + F_i / k_i with e_1 - e_2 = +T gives
    dF = -T / (C_s + 1/k_1 + 1/k_2); half 2's share changes by -dF / (F_1 + F_2)."""
    g = helical_geometry(design.gear_pair)
    sb, cb = math.sin(g.base_helix_angle_rad), math.cos(g.base_helix_angle_rad)
    k_pa = design.bearing.pinion_axial.stiffness_N_per_m
    k_wa = design.bearing.web_axial.stiffness_N_per_m
    k_pt = groove_stiffness(design.groove.pinion, design.gear_material).torsional_Nm_per_rad
    k_gt = groove_stiffness(design.groove.gear, design.gear_material).torsional_Nm_per_rad
    k1, k2 = (ml.km_N_per_m for ml in model.meshes)
    C_s = (2 * sb ** 2 * (1 / k_pa + 1 / k_wa) + (cb * g.base_radius_pinion_m) ** 2 / k_pt
           + (cb * g.base_radius_gear_m) ** 2 / k_gt)
    dF_per_m = -1.0 / (C_s + 1 / k1 + 1 / k2)
    F_total = design.operating.input_torque_Nm / (g.base_radius_pinion_m * cb)
    return -dF_per_m / F_total


def test_located_pinion_share_change_matches_independent_statics(ref):
    """Located pinion, rigid ring: the static share change per micrometre of timing error against
    the superposition of compliances above (reference), 1 % (the reference's tolerance)."""
    d = _located_rigid(ref)
    m0 = build_model(d)
    expected = _independent_share_change_per_m(d, m0) * 1e-6
    for T in (-4e-6, 4e-6):
        m = build_model(_timing(d, T))
        got = (m.static["mesh_share"][1] - m0.static["mesh_share"][1]) / (T * 1e6)
        assert_allclose(got, expected, rtol=0.01)
    assert abs(expected) > 0.01  # 2.04 % of the load per micrometre here: a real effect, not round-off


def test_sign_of_timing_error_flips_the_heavier_half(ref):
    """Located pinion, rigid ring (19 % imbalance without error, half 1 heavier): +10 um puts the
    load on half 2 (it engages first), -10 um on half 1, in statics and in the dynamic DLC."""
    d = _located_rigid(ref)
    for T, heavy in ((10e-6, 1), (-10e-6, 0)):
        dT = _timing(d, T)
        share = build_model(dT).static["mesh_share"]
        assert int(np.argmax(share)) == heavy
        r = evaluate(dT, settings=FAST)
        assert r.status[0] == "ok"
        assert int(np.argmax(r.dlc[0])) == heavy
        assert int(np.argmax(r.mean_mesh_force_N[0])) == heavy


def _linear_force_amplitude(model, w, amp, phase):
    """|F_i| at w (rad/s) of the linearised model for a separation amp sin(w t + phase) on both
    meshes: the frequency response of y' = L y + b, F_i = k_m (delta_i - e) + c_m d(delta_i)/dt."""
    lp = linear_part(model)
    n = lp["m"].size
    T = lp["T"]
    f = sum(ml.km_N_per_m * (T.T @ ml.h) for ml in model.meshes)
    b = np.zeros(2 * n, complex)
    b[n:] = lp["Pa"] @ f * amp * np.exp(1j * phase)
    y = np.linalg.solve(1j * w * np.eye(2 * n) - lp["L"], b)
    out = []
    for ml in model.meshes:
        d = (T.T @ ml.h) @ y[:n]
        out.append(abs(ml.km_N_per_m * (d - amp * np.exp(1j * phase)) + ml.c_Ns_per_m * 1j * w * d))
    return np.array(out)


@pytest.mark.parametrize("ring", ["silicone_rubber", "rigid"])
def test_runout_lines_in_the_spectrum_match_the_linear_response(ref, ring):
    """Pinion runout 1 um and gear runout 1.5 um on a constant-stiffness mesh without torque
    fluctuation: the mesh-force spectrum has lines at the pinion and gear rotation frequencies
    whose amplitudes are the linearised model's frequency response (reference), 1 %. The window
    covers the combined period lcm(z1, z2) = 850 mesh cycles, so both lines fall on bins. The
    silicone ring absorbs the runout (a line of ~0.07 N: the rim turns on the soft ring), a rigid
    web passes it on (~ N)."""
    d = ref.updated({"ring.material": ring, "gear_pair.errors.runout_pinion_m": 1e-6, "gear_pair.errors.runout_pinion_phase_deg": 30.0,
                     "gear_pair.errors.runout_gear_m": 1.5e-6, "gear_pair.errors.runout_gear_phase_deg": 200.0})
    opts = ModelOptions(mesh="constant", fluctuations=False)
    st = SolverSettings(lyapunov=False, record_series=True)
    m = build_model(d, options=opts)
    assert m.common_period_mesh_cycles() == 850
    r = evaluate(d, options=opts, settings=st)
    assert r.status[0] == "ok"
    f, A = r.spectrum["frequency_Hz"], r.spectrum["amplitude_N"][0]
    for amp, w, ph in m.runout:
        k = int(np.argmin(np.abs(f - w / (2 * math.pi))))
        assert_allclose(f[k], w / (2 * math.pi), rtol=1e-9)
        ref_amp = _linear_force_amplitude(m, w, amp, ph)
        assert_allclose(A[:, k], ref_amp, rtol=0.01)
        assert A[:, k].min() > 1e3 * np.median(A)  # a line far above the integration noise


@pytest.mark.parametrize("ring", ["silicone_rubber", "rigid"])
def test_gear_runout_line_in_the_full_model(ref, ring):
    """The full model (LTCA stiffness variation, torque fluctuations, squeeze films): a gear runout
    of 2 um gives the line at the gear rotation frequency (no other forcing has it: the blade pass
    is 4 w_out and 425 mesh cycles hold 12.5 gear revolutions) with the linearised model's
    amplitude (reference), 1 % (measured 1e-4: the parametric terms sit at the mesh frequency)."""
    d = ref.updated({"ring.material": ring, "gear_pair.errors.runout_gear_m": 2e-6,
                     "gear_pair.errors.runout_gear_phase_deg": 90.0})
    m = build_model(d)
    r = evaluate(d, settings=FAST)
    assert r.status[0] == "ok" and r.forcing_period_mesh_cycles[0] == 850
    assert r.window_periods[0] % 850 == 0  # DLC, LSC and the spectrum cover the whole forcing period
    f, A = r.spectrum["frequency_Hz"], r.spectrum["amplitude_N"][0]
    (amp, w, ph), = m.runout
    k = int(np.argmin(np.abs(f - w / (2 * math.pi))))
    assert_allclose(A[:, k], _linear_force_amplitude(m, w, amp, ph), rtol=0.01)



def test_light_load_with_a_timing_error_unloads_one_half_at_rest(ref):
    """Located pinion, 5 um timing error, 5 kW: the mesh deflection under the light load (about
    1 um) is smaller than the error, so half 1 stands open at rest and half 2 carries all of the
    input torque (reference: the torque balance F_2 r_bp cos(beta_b) = T_in, to 1e-9). The
    journal bearings are linear here, to keep the statics apart from the bearing model (with
    Reynolds bearings the unloaded half's journal sits concentric: test_bearing_light_models)."""
    from webgear.physics.dynamics.components import LinearBearing
    from webgear.physics.mesh.geometry import helical_geometry
    d = ref.updated({"ring.material": "rigid", "operating.power_kW": 5.0,
                     "bearing.pinion_axial.stiffness_N_per_m": 2e8, "gear_pair.errors.timing_error_m": 5e-6})
    lin = LinearBearing(((3e8, 0.0), (0.0, 3e8)), ((2e4, 0.0), (0.0, 2e4)))
    m = build_model(d, options=ModelOptions(bearing=lin))
    assert m.static["mesh_contact"] == [0, 1]
    g = helical_geometry(d.gear_pair)
    arm = g.base_radius_pinion_m * math.cos(g.base_helix_angle_rad)
    f1, f2 = m.static["mesh_forces_N"]
    assert f1 == 0.0
    assert_allclose(f2 * arm, d.operating.input_torque_Nm, rtol=1e-9)
