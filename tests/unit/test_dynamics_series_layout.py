"""Series and spectra stay per item: the thrust-film retry with finer steps and
batches whose items have different step sizes or windows."""

import numpy as np
from numpy.testing import assert_allclose

from webgear.physics.dynamics import build_model, integrate, solve
from webgear.physics.dynamics.kernel import ST_FILM
from webgear.physics.dynamics.settings import ModelOptions, SolverSettings

OPTS = ModelOptions(fluctuations=False, mesh="constant", bearing="short")
FAST = SolverSettings(lyapunov=False, record_series=True, min_transient_periods=5, max_transient_periods=20,
                      window_periods=8, poincare_samples=8)


def _check_item(r, i, steps_per_mesh, window):
    """Item i's series and spectrum: one sample per step of its own window, frequencies of its own step."""
    t, ser = r.item_series(i)
    n = steps_per_mesh * window
    h = r.series_step_s[i]
    assert t.shape == (n,) and ser["mesh_force_1_N"].shape == (n,)
    assert_allclose(np.diff(t), h, rtol=1e-9)  # differences of times up to 2e4 steps: round-off ~1e-12 of t
    assert np.all(np.isfinite(ser["mesh_force_1_N"]))
    f, amp = r.item_spectrum(i)
    assert_allclose(f, np.fft.rfftfreq(n, h), rtol=1e-12)
    assert amp.shape == (2, f.size)


def test_thrust_film_retry_keeps_its_own_series(ref, monkeypatch):
    """Reach the retry: the first kernel call reports a film event for item 0 (as a thinning film
    does); ``solve`` repeats that item with 4x the steps. Its series must be the retried run's
    whole window (4x as many samples), with t_s and the spectrum frequencies of the new step."""
    real = integrate.run_packed
    calls = []

    def film_event_once(pk, n):
        out = real(pk, n)
        if not calls:
            out[4][0, 0] = ST_FILM
        calls.append(pk.y0.shape[0])
        return out

    monkeypatch.setattr(integrate, "run_packed", film_event_once)
    models = [build_model(ref, options=OPTS), build_model(ref.updated({"operating.speed_rpm": 6000.0}), options=OPTS)]
    r = solve(models, FAST)
    assert calls == [2, 1]                      # the batch, then the one retried item
    n0 = int(r.steps_per_mesh[0])
    n1 = int(r.steps_per_mesh[1])
    assert n0 >= 4 * 48 and n1 < n0             # item 0 ran again with 4x the steps
    _check_item(r, 0, n0, 8)
    _check_item(r, 1, n1, 8)
    # the retried item's series is a converged run of the same steady motion: its DLC is the series' maximum
    t, ser = r.item_series(0)
    assert_allclose(ser["mesh_force_1_N"].max() / r.static_mesh_force_N[0], r.dlc[0, 0], rtol=1e-12)
    assert r.status == ["ok", "ok"]


def test_batch_with_different_steps_and_windows_keeps_every_series(ref):
    """One batch, two windows: without torque fluctuations the forcing period is one mesh period
    (window: the 8 periods asked for), with them it is 425 (window: one forcing period). Steps
    that differ between items come from the retry above; here the windows differ."""
    a = build_model(ref, options=OPTS)
    b = build_model(ref, options=OPTS.updated(fluctuations=True))
    r = solve([a, b], FAST.updated(window_periods=None, min_window_periods=8))
    win = [int(w) for w in r.window_periods]
    assert win[0] == 8 and win[1] == 425
    _check_item(r, 0, int(r.steps_per_mesh[0]), win[0])
    _check_item(r, 1, int(r.steps_per_mesh[1]), win[1])
    # item views and JSON carry each item's own samples, nothing padded
    n0 = int(r.steps_per_mesh[0]) * win[0]
    one = r[0]
    assert one.series["t_s"].shape == (n0,)
    d = r.item_dict(0, series=True)
    assert len(d["series"]["t_s"]) == n0 == len(d["series"]["mesh_force_1_N"])
    assert len(d["spectrum"]["frequency_Hz"]) == len(d["spectrum"]["amplitude_N"][0]) == n0 // 2 + 1
