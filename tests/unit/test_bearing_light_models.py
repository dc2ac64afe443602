"""Zero and light bearing loads through the other bearing models (the shipped surrogate, the
short bearing) and through the dynamics (the located design, whose half 1 stands open at rest
under a light load)."""

import math

import pytest
from numpy.testing import assert_allclose

from webgear.physics.bearing.analytic import ShortBearing
from webgear.physics.bearing.journal import journal_coefficients
from webgear.physics.design import JournalBearing, shipped_design
from webgear.physics.dynamics.model import build_model
from webgear.physics.dynamics.response import Status
from webgear.physics.dynamics.settings import SolverSettings
from webgear.physics.errors import InputError
from webgear.physics.evaluate import evaluate
from webgear.surrogates.bearing import SurrogateRangeWarning, bundled

JB = JournalBearing(diameter_m=0.04, length_m=0.02, radial_clearance_m=40e-6, viscosity_Pa_s=0.02)
RPM = 3000.0


@pytest.mark.parametrize("load", [0.0, 0.05])  # concentric; e ~ 1e-4, below the trained e >= 0.02
def test_surrogate_refuses_a_light_load_outside_its_range(load):
    with pytest.raises(InputError, match="eccentricity = .*trained range"):
        journal_coefficients(JB, load, RPM, model=bundled())


@pytest.mark.parametrize("load", [0.0, 0.05])
def test_surrogate_with_fallback_answers_a_light_load_with_the_fallback(load):
    # The points below the trained range are the fallback's (here the short bearing); the result
    # equals the short bearing's own (tolerance 1e-6: both searches end within 1e-9 in ln S).
    sur = bundled(on_out_of_range="fallback", fallback=ShortBearing())
    with pytest.warns(SurrogateRangeWarning):
        b = journal_coefficients(JB, load, RPM, model=sur)
    ref = journal_coefficients(JB, load, RPM, model=ShortBearing())
    assert_allclose(b.eccentricity, ref.eccentricity, rtol=1e-6)
    assert_allclose(b.K_N_per_m, ref.K_N_per_m, rtol=1e-6, atol=1e-9 * abs(ref.K_N_per_m).max())
    assert_allclose(b.C_Ns_per_m, ref.C_Ns_per_m, rtol=1e-6, atol=1e-9 * abs(ref.C_Ns_per_m).max())


def test_located_design_at_5_kW_builds_and_runs():
    # The 5 um timing error leaves half 1 open at rest: its pinion journal carries no static
    # load and sits concentric, with the concentric bearing's coefficients (cross stiffness
    # ~ 1.1e7 N/m, direct damping ~ 7.2e4 N s/m for this 40 x 20 mm bearing at the input speed).
    d = shipped_design("located").updated({"operating.power_kW": 5.0})
    m = build_model(d)
    assert m.static["mesh_contact"] == [0, 1]
    p1 = m.bearings["p1"]
    assert p1.load_N == 0.0 and p1.eccentricity == 0.0
    assert p1.K[0, 1] == -p1.K[1, 0] and p1.K[0, 1] > 0 and p1.C[0, 0] == p1.C[1, 1] > 0
    assert m.bearings["p2"].load_N > 0
    s = SolverSettings(lyapunov=False, record_series=False, window_periods=8, min_window_periods=8)
    r = evaluate(d, settings=s)
    assert r.status == [Status.OK]
    assert math.isfinite(float(r.imbalance[0]))
