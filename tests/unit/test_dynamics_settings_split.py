"""Model choices (``ModelOptions``) apart from solver settings (``SolverSettings``): changing a
solver setting solves the same Model again, never rebuilds it; ``status`` says only how the solve
ended, whatever the motion."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics.dynamics import integrate, model as model_module
from webgear.physics.dynamics.components import LinearBearing
from webgear.physics.dynamics.model import build_model
from webgear.physics.dynamics.response import Status
from webgear.physics.dynamics.settings import ModelOptions, SolverSettings
from webgear.physics.errors import InputError

CHEAP = ModelOptions(mesh="contact_line", bearing=LinearBearing(((3e8, 0.0), (0.0, 3e8)), ((2e4, 0.0), (0.0, 2e4))),
                     fluctuations=False)


def test_each_bad_field_is_one_problem_and_the_kinds_do_not_mix():
    with pytest.raises(InputError) as e:
        SolverSettings(steps_per_mesh=2, steady_tol=5.0, initial="random")
    assert [p.field for p in e.value.problems] == ["settings.steps_per_mesh", "settings.steady_tol",
                                                   "settings.initial"]
    with pytest.raises(InputError) as e:
        ModelOptions(n_harmonics=0, mesh="fem", backlash="yes")
    assert sorted(p.field for p in e.value.problems) == ["options.backlash", "options.mesh", "options.n_harmonics"]
    with pytest.raises(InputError, match="settings.mesh.*not a field of SolverSettings"):
        SolverSettings().updated(mesh="constant")      # a model choice is not a solver setting
    with pytest.raises(InputError, match="options.steps_per_mesh.*not a field of ModelOptions"):
        ModelOptions().updated(steps_per_mesh=96)


def test_changing_a_solver_setting_does_not_rebuild_the_model(ref, monkeypatch):
    m = build_model(ref, options=CHEAP)
    K0 = m.K0.copy()

    def no_rebuild(*a, **k):
        raise AssertionError("build_model called by solve")

    monkeypatch.setattr(integrate, "build_model", no_rebuild)
    monkeypatch.setattr(model_module, "build_model", no_rebuild)
    base = SolverSettings(lyapunov=False, record_series=False, min_window_periods=8, poincare_samples=8)
    coarse = integrate.solve(m, base.updated(steps_per_mesh=48))
    fine = integrate.solve(m, base.updated(steps_per_mesh=192))
    assert coarse.status == fine.status == ["ok"]
    assert coarse.steps_per_mesh[0] < fine.steps_per_mesh[0]
    # reference: the 192-step solution of the same orbit; the 48-step run's discretisation error
    # is measured 7.6e-6 (DLC) and 3.0e-6 (LSC) relative (the contact-line mesh has kinks, so
    # less than the 4th order of smooth forcing); tolerance 5e-5
    assert_allclose(coarse.dlc[0], fine.dlc[0], rtol=5e-5)
    assert_allclose(coarse.lsc[0], fine.lsc[0], rtol=5e-5)
    assert np.array_equal(m.K0, K0)                 # the model itself is untouched


@pytest.mark.parametrize("lyapunov", [False, True])
def test_status_does_not_depend_on_the_motion_label(ref, lyapunov):
    """A run cut off before its Poincare samples can repeat is "not_steady" with or without the
    Lyapunov estimate: its orbit is attracting (exponent clearly negative) or unmeasured, so the
    motion is "not settled" (before the split such a run was labelled quasi-periodic and
    reported "ok"). A chaotic or quasi-periodic motion is "ok" (``test_dynamics_ks_chaos``)."""
    m = build_model(ref, options=CHEAP)
    cut = SolverSettings(lyapunov=lyapunov, lyapunov_periods=10, record_series=False, min_transient_periods=3,
                         max_transient_periods=3, steady_tol=1e-15, window_periods=4, poincare_samples=4)
    r = integrate.solve(m, cut)
    assert r.status == [Status.NOT_STEADY] and r.status[0] == "not_steady"
    assert r.to_dict()["status"] == "not_steady" and type(r.to_dict()["status"]) is str
    assert not r.ok[0]
    assert r.motion[0] == "not settled"


def test_a_non_periodic_attractor_is_a_successful_solve():
    """Status from the kernel's code and the evidence: no repetition with a chaotic or
    quasi-periodic motion is "ok" (such an attractor never repeats; the window describes it),
    without that evidence "not_steady"; a thinning film or a runaway state is "diverged"."""
    from webgear.physics.dynamics.kernel import ST_DIVERGED, ST_FILM, ST_NOT_STEADY, ST_STEADY
    from webgear.physics.dynamics.metrics import _status
    assert _status(ST_STEADY, "period-1", 100, None, 0.1)[0] == Status.OK
    for motion in ("chaotic", "quasi-periodic"):
        st, msg = _status(ST_NOT_STEADY, motion, 3000, None, 0.1)
        assert st == Status.OK and motion in msg
    assert _status(ST_NOT_STEADY, "not settled", 3000, None, 0.1)[0] == Status.NOT_STEADY
    assert _status(ST_FILM, "period-1", 100, None, 0.1)[0] == Status.DIVERGED
    assert _status(ST_DIVERGED, "period-1", 100, None, 0.1)[0] == Status.DIVERGED


def test_the_integration_plan_comes_from_the_settings_alone(ref):
    """``System`` declares no plan defaults of its own (they once differed from SolverSettings':
    64 against 200 Poincare samples, no Lyapunov and no series against both): every plan field of
    the packed system is the settings' value."""
    import dataclasses
    from webgear.physics.dynamics.plan import PERIOD_N_MAX, model_system
    from webgear.physics.dynamics.system import System
    plan = ("L0", "p_max", "min_transient", "max_transient", "n_window", "n_poincare", "lyapunov",
            "lyapunov_periods", "record", "tol")
    fields = {f.name: f for f in dataclasses.fields(System)}
    assert all(fields[k].default is dataclasses.MISSING for k in plan)
    m = build_model(ref, options=CHEAP)
    for st in (SolverSettings(), SolverSettings(lyapunov=False, record_series=False, poincare_samples=7,
                                                window_periods=9, min_transient_periods=3, max_transient_periods=40,
                                                lyapunov_periods=11, steady_tol=1e-3)):
        s = model_system(m, st)
        assert (s.lyapunov, s.record, s.lyapunov_periods) == (st.lyapunov, st.record_series, st.lyapunov_periods)
        cap = st.max_transient_periods if st.max_transient_periods is not None else max(3000, 3 * s.L0)
        assert (s.min_transient, s.max_transient, s.tol) == (st.min_transient_periods, cap, st.steady_tol)
        assert s.p_max == PERIOD_N_MAX and s.n_poincare == min(st.poincare_samples, s.n_window)
        if st.window_periods is not None:
            assert s.n_window == st.window_periods
