"""mesh_excitation: the contract the dynamics uses (record fields, phase, load, cache) and the
Fourier series against LTCA solutions between the samples.

Tolerances: Fourier reconstruction 1 % RMS (the reference's stated value) on off-grid LTCA positions; identities
1e-12; the stagger phase exact.
"""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics.mesh.geometry import helical_geometry
from webgear.physics.mesh.ltca import MeshModel, MeshSettings
from webgear.physics.mesh.stiffness import body_radii_m, mesh_excitation, nominal_normal_load_N, stagger_phase
from webgear.physics.summary import design_torques


def test_record_contract(ref):
    mesh = mesh_excitation(ref)
    h1, h2 = mesh.halves
    assert (h1.half, h2.half) == (1, 2) and h1.n_harmonics == 50 and h1.position.size == 64
    assert_allclose(h1.km_N_per_m, h1.stiffness_N_per_m.mean(), rtol=1e-14)      # k_m = sampled mean
    assert_allclose(h1.te_mean_m, h1.te_m.mean(), rtol=1e-14)
    assert h1.fourier_rms_error < 0.01 and h1.te_fourier_rms_error < 0.01
    assert_allclose(mesh.mesh_frequency_rad_per_s, 2 * math.pi * 8000 * 25 / 60, rtol=1e-15)
    assert h1.load_per_point_N.shape[0] == 64 and not h1.stiffness_N_per_m.flags.writeable
    # equal lead slopes and zero stagger: the mirrored half has the same curves
    assert h2.phase == 0.0
    assert_allclose(h2.stiffness(np.linspace(0, 6, 50)), h1.stiffness(np.linspace(0, 6, 50)), rtol=1e-14)
    assert_allclose(h1.stiffness(2 * np.pi * h1.position), h1.stiffness_N_per_m, rtol=0.01)
    assert_allclose(h1.iso6336_transverse_N_per_m, 3.256e8, rtol=1e-4)


def test_nominal_load(ref):
    g = helical_geometry(ref.gear_pair)
    T = design_torques(ref)["pinion_half_torque_Nm"]
    Fn = nominal_normal_load_N(ref)
    assert_allclose(Fn, T / (g.base_radius_pinion_m * math.cos(g.base_helix_angle_rad)), rtol=1e-15)
    # the same force from the tangential force at the reference circle (not the seed's product form)
    Ft = T / (g.reference_diameter_pinion_m / 2)
    assert_allclose(Fn, Ft / (math.cos(g.normal_pressure_angle_rad) * math.cos(g.helix_angle_rad)), rtol=1e-12)
    # and a hand number: T_half = 1e5 W / (2 * 837.758 rad/s) = 59.6831 N m, r_1 = 2 mm * 25 / (2 cos 25)
    # = 27.5844 mm, F_t = 2163.65 N, F_n = F_t / (cos 20 cos 25) = 2540.537 N (rtol 1e-6: digits carried)
    assert_allclose(Fn, 2540.537, rtol=1e-6)
    assert mesh_excitation(ref).halves[0].load_N == pytest.approx(Fn, rel=1e-15)
    assert mesh_excitation(ref, load_N=1500.0).halves[0].load_N == 1500.0


def test_cache_returns_the_same_records(ref):
    a = mesh_excitation(ref)
    # half the speed at half the power: the same torque and load, only w_m changes
    b = mesh_excitation(ref.updated({"operating.speed_rpm": 4000.0, "operating.power_kW": 50.0}))
    assert a.halves[0] is b.halves[0]
    assert_allclose(b.mesh_frequency_rad_per_s, a.mesh_frequency_rad_per_s / 2, rtol=1e-15)


def test_stagger_phase_definition(ref):
    z1 = ref.gear_pair.teeth_pinion
    assert stagger_phase(360.0 / z1, z1) == pytest.approx(0.0, abs=1e-12)   # one base pitch = one period
    assert stagger_phase(360.0 / z1 / 4, z1) == pytest.approx(0.25, abs=1e-12)
    assert stagger_phase(-360.0 / z1 / 4, z1) == pytest.approx(0.75, abs=1e-12)
    d = ref.updated({"gear_pair.stagger_deg": 360.0 / z1 / 2})
    h1, h2 = mesh_excitation(d).halves
    assert h2.phase == pytest.approx(0.5, abs=1e-12)
    phi = np.linspace(0, 2 * np.pi, 37)
    assert_allclose(h2.stiffness(phi), h1.stiffness(phi + np.pi), rtol=1e-12)
    assert_allclose(h2.te(phi), h1.te(phi + np.pi), rtol=1e-12)


def test_lead_slope_is_per_half(ref):
    d = ref.updated({"gear_pair.errors.lead_slope_half2_m": 6e-6})
    h1, h2 = mesh_excitation(d, positions=32).halves
    assert_allclose(h1.km_N_per_m, mesh_excitation(ref, positions=32).halves[0].km_N_per_m, rtol=1e-14)
    assert h2.km_N_per_m < 0.95 * h1.km_N_per_m
    assert h2.unloaded_te_m.min() == pytest.approx(-3e-6, rel=0.05)       # e = f (zeta/b - 1/2) >= -f/2
    # k(t) (delta - delta_0(t)) returns the load at the static solution (Eq. 13)
    phi = 2 * np.pi * h2.position
    assert_allclose(h2.stiffness_N_per_m * (h2.te_m - h2.unloaded_te_m), h2.load_N, rtol=1e-12)
    assert_allclose(h2.unloaded_te(phi), h2.unloaded_te_m, atol=0.02 * np.ptp(h2.unloaded_te_m))


def test_fourier_series_between_samples(ref):
    h1 = mesh_excitation(ref).halves[0]
    m = MeshModel(ref.gear_pair, ref.gear_material, *body_radii_m(ref), MeshSettings())
    tau = (np.arange(64) + 0.5) / 64                                      # midway between the samples
    sw = m.sweep(tau, nominal_normal_load_N(ref))
    rms = lambda a, b, s: float(np.sqrt(np.mean((a - b) ** 2)) / s)
    assert rms(h1.stiffness(2 * np.pi * tau), sw.stiffness_N_per_m, h1.km_N_per_m) < 0.01   # observed 0.2 %
    assert rms(h1.te(2 * np.pi * tau), sw.approach_m, h1.te_mean_m) < 0.01
