"""The shipped marine and aero gearboxes (webgear/physics/data/marine.toml, aero.toml), their design
spaces (datasets/specs/marine_design.toml, aero_design.toml) and campaigns
(webgear/optimize/campaigns/marine.toml, aero.toml): each number the files justify in their
comments is recomputed here from its stated reference (ISO 1328-1:2013, Palmgren's ball
deflection, ISO/TR 10064-2's backlash, the model's operating range), the spaces hold their base
designs, and each design solves on the full model."""

import math
from pathlib import Path

import pytest
from numpy.testing import assert_allclose

from webgear.physics.design import load_design, shipped_designs
from webgear.physics.limits import (MAX_PITCH_LINE_SPEED_M_PER_S, MAX_UNIT_LOAD_N_PER_MM2, pitch_line_speed_m_per_s,
                                    unit_load_N_per_mm2)
from webgear.physics.mesh.geometry import helical_geometry

ROOT = Path(__file__).resolve().parents[2]
CAMPAIGNS = ROOT / "webgear" / "optimize" / "campaigns"

# name: ISO 1328-1 flank tolerance class, pitch-line speed m/s, unit load N/mm^2 (the files' comments)
GEARBOXES = {"marine": (6, 13.49, 108.1), "aero": (4, 38.09, 145.9)}
# name: bearing preload N, balls, ball diameter mm, contact angle deg (the files' [bearing.web_axial])
BALL_PAIRS = {"marine": (8000.0, 15, 28.575, 40.0), "aero": (600.0, 12, 9.525, 40.0)}


def test_the_gearboxes_are_shipped_by_name():
    assert {"marine", "aero"} <= set(shipped_designs())
    for name in GEARBOXES:
        assert load_design(name).meta.name == name


@pytest.mark.parametrize("name", GEARBOXES)
def test_operating_point_inside_the_model_range(name):
    d = load_design(name)
    g = helical_geometry(d.gear_pair)
    _, v, u = GEARBOXES[name]
    assert_allclose(pitch_line_speed_m_per_s(d, g), v, rtol=1e-3)
    assert_allclose(unit_load_N_per_mm2(d, g), u, rtol=1e-3)
    assert 0.1 <= v <= MAX_PITCH_LINE_SPEED_M_PER_S and u <= MAX_UNIT_LOAD_N_PER_MM2


def test_marine_is_larger_and_aero_faster_than_the_located_design():
    loc, mar, aer = (load_design(n) for n in ("located", "marine", "aero"))
    assert mar.operating.power_kW >= 300 and mar.gear_pair.normal_module_m > loc.gear_pair.normal_module_m
    assert aer.operating.speed_rpm > 10_000
    assert helical_geometry(aer.gear_pair).reference_diameter_gear_m < helical_geometry(loc.gear_pair).reference_diameter_gear_m


@pytest.mark.parametrize("name", GEARBOXES)
def test_errors_are_the_iso_1328_tolerances_of_the_class(name):
    """f_pT = (0.001 d + 0.4 m_n + 5) sqrt(2)^(A-5) um and F_rT = 0.9 F_pT,
    F_pT = (0.002 d + 0.55 sqrt(d) + 0.7 m_n + 12) sqrt(2)^(A-5) um (ISO 1328-1:2013), along the normal
    line of action: the timing error f_pT cos(alpha_t) cos(beta_b) of the pinion, a runout the
    eccentricity F_rT / 2 times cos(beta_b)."""
    d = load_design(name)
    gp, g = d.gear_pair, helical_geometry(d.gear_pair)
    f = math.sqrt(2.0) ** (GEARBOXES[name][0] - 5)
    m = gp.normal_module_m * 1e3
    ct, cb = math.cos(g.transverse_pressure_angle_rad), math.cos(g.base_helix_angle_rad)
    dp, dg = g.reference_diameter_pinion_m * 1e3, g.reference_diameter_gear_m * 1e3
    fpt = (0.001 * dp + 0.4 * m + 5) * f
    assert_allclose(gp.errors.timing_error_m * 1e6, fpt * ct * cb, rtol=0.01)
    for dia, runout in ((dp, gp.errors.runout_pinion_m), (dg, gp.errors.runout_gear_m)):
        frt = 0.9 * (0.002 * dia + 0.55 * math.sqrt(dia) + 0.7 * m + 12) * f
        assert_allclose(runout * 1e6, frt / 2 * cb, rtol=0.005)
    # ISO/TR 10064-2 minimum backlash, and the errors cannot close it
    jn = 2 / 3 * (0.06 + 0.0005 * g.centre_distance_m * 1e3 + 0.03 * m) * 1e-3
    assert jn <= gp.backlash_m <= 1.1 * jn
    assert abs(gp.errors.timing_error_m) + 2 * (gp.errors.runout_pinion_m + gp.errors.runout_gear_m) < gp.backlash_m


@pytest.mark.parametrize("name", GEARBOXES)
def test_axial_supports_follow_palmgren(name):
    """delta_a = 0.00044 / sin(alpha) (Q^2 / D_w)^(1/3) mm, Q = F / (Z sin alpha): one bearing
    1.5 F / delta, the preloaded pair twice that, each half's node half the pair (within the
    files' rounding for housing and shoulders, at most 5 % softer)."""
    d = load_design(name)
    f, z, dw, alpha = BALL_PAIRS[name]
    s = math.sin(math.radians(alpha))
    delta = 0.00044 / s * ((f / (z * s)) ** 2 / dw) ** (1 / 3) * 1e-3
    per_half = 1.5 * f / delta
    for k in (d.bearing.web_axial.stiffness_N_per_m, d.bearing.pinion_axial.stiffness_N_per_m):
        assert 0.95 * per_half <= k <= per_half
    # a 30 % imbalance's axial force stays below the 2.8 x preload at which a row unloads
    g = helical_geometry(d.gear_pair)
    fn = d.operating.input_torque_Nm / 2 / (g.base_diameter_pinion_m / 2 * math.cos(g.base_helix_angle_rad))
    assert 0.3 * fn * math.sin(g.base_helix_angle_rad) < f < 2.8 * f


@pytest.mark.parametrize("name", GEARBOXES)
def test_the_ring_and_grooves_fit_with_margins(name):
    from webgear.physics.summary import ring_summary
    d = load_design(name)
    r = ring_summary(d)
    assert r["rim_backup_ratio"] >= 1.2                     # AGMA 2001: no rim thickness penalty
    assert r["shear_stress_margin"] > 10 and abs(r["static_windup_deg"]) < 0.01
    jn = d.bearing.journal
    assert d.ring.min_aperture_m > max(jn.diameter_m, d.groove.gear.bore_m)   # the radial path needs both


def test_hunting_pairs_and_their_forcing_periods():
    """Coprime tooth counts: with both runouts the forcing repeats after z_1 z_2 mesh cycles,
    2077 for the marine pair (2.4 x the located pair's 850) and 840 for aero."""
    from webgear.physics.dynamics.excitation import common_period
    from webgear.physics.dynamics.model import build_model
    for name, period in (("marine", 2077), ("aero", 840)):
        d = load_design(name)
        gp = d.gear_pair
        assert math.gcd(gp.teeth_pinion, gp.teeth_gear) == 1
        assert common_period(build_model(d), 10 ** 6) == gp.teeth_pinion * gp.teeth_gear == period


def _solve(name, **settings):
    import webgear
    from webgear.physics.dynamics.settings import SolverSettings
    return webgear.evaluate(load_design(name), settings=SolverSettings(lyapunov=False, **settings))


def test_aero_solves_ok_at_the_default_settings():
    r = _solve("aero")
    assert r.status[0].value == "ok" and r.motion[0] == "period-1"
    assert r.forcing_period_mesh_cycles[0] == 840 and r.window_periods[0] == 840
    # the imbalance the campaign's band comment states for the +3.25 um end
    assert_allclose(r.imbalance[0], 0.026, atol=0.002)


def test_marine_solves_ok_at_the_default_settings_with_its_long_forcing_period():
    """The 2077-cycle forcing is inside the default max_common_period: the steady test and the
    window use the true period."""
    r = _solve("marine")
    assert r.status[0].value == "ok" and r.motion[0] == "period-1"
    assert r.forcing_period_mesh_cycles[0] == 2077 and r.window_periods[0] == 2077
    assert_allclose(r.imbalance[0], 0.052, atol=0.002)


@pytest.mark.parametrize("name", GEARBOXES)
def test_space_holds_the_base_design_and_the_campaign_its_band(name):
    """The campaign file loads; its space is the gearbox's spec, whose settings name the same base
    design; the base design's own point (every variable, its ring material's properties
    included) and the campaign's band lie inside the space."""
    from webgear.optimize.campaign import load
    from webgear.optimize.campaign_parts import space_spec_of
    from webgear.optimize.problem import SearchProblem
    from webgear.physics.datagen.spec import load_spec
    spec = load(CAMPAIGNS / f"{name}.toml")
    assert spec.name == name and spec.base_design == name and spec.space == f"{name}_design"
    assert spec.budget.rank_pool == 0                    # the shipped harmonic tier is the located space's
    ds = load_spec(ROOT / "datasets" / "specs" / f"{name}_design.toml")
    assert ds.settings["base_design"] == name
    base = load_design(name)
    space = space_spec_of(spec, base).space
    assert space == ds.space
    problem = SearchProblem.from_spec(spec, space, base)
    cols = problem.columns([{}])                         # the base design at every band point
    space.check(cols)
    band = spec.objective.bands[0]
    assert band.variable == "gear_pair.errors.timing_error_m"
    assert_allclose(band.high, base.gear_pair.errors.timing_error_m, rtol=1e-9)
    assert band.low == -band.high
    v = space[band.variable]
    assert v.low <= 2 * band.low and 2 * band.high <= v.high   # the space covers the band twice over


@pytest.mark.parametrize("name", ["marine", "aero"])
def test_the_campaigns_are_shipped_by_name(name):
    from webgear.optimize.campaign_files import resolve_config
    p = resolve_config(name)
    assert p.name == f"{name}.toml" and p.is_file() and "base_design" in p.read_text()
