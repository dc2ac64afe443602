"""An interrupted batch resumes from its checkpoint: finished chunks are read back, not rerun."""

from numpy.testing import assert_allclose, assert_array_equal

from webgear.physics.dynamics import integrate
from webgear.physics.dynamics.settings import ModelOptions, SolverSettings
from webgear.physics.dynamics.sweep import sweep

FAST = SolverSettings(lyapunov=False, record_series=False)
STEADY = ModelOptions(fluctuations=False, mesh="constant")


def test_sweep_resumes_from_checkpoint(ref, tmp_path, monkeypatch):
    values = [4000.0, 6000.0, 8000.0, 10000.0]
    first = sweep(ref, "speed_rpm", values, options=STEADY, settings=FAST, chunk=2, checkpoint=tmp_path)
    # in the order they were written (the names are digests, in no particular order)
    parts = sorted(tmp_path.glob("chunk-*.npz"), key=lambda p: p.stat().st_mtime_ns)
    assert len(parts) == 2
    parts[1].unlink()                       # as if interrupted during the second chunk
    calls = []
    real = integrate.run_packed
    monkeypatch.setattr(integrate, "run_packed", lambda pk, n: calls.append(1) or real(pk, n))
    again = sweep(ref, "speed_rpm", values, options=STEADY, settings=FAST, chunk=2, checkpoint=tmp_path)
    assert len(calls) == 1                  # only the missing chunk was integrated
    # the stored chunk comes back bit for bit; the recomputed one agrees to the bearing search's
    # tolerance (its equilibrium starts from earlier solutions, 1e-8 in ln S)
    assert_array_equal(again.response.dlc[:2], first.response.dlc[:2])
    assert_array_equal(again.response.final_state[:2], first.response.final_state[:2])
    assert_allclose(again.response.dlc[2:], first.response.dlc[2:], rtol=1e-9)
    # other inputs (another speed) are not confused with stored chunks
    other = sweep(ref, "speed_rpm", [5000.0, 7000.0], options=STEADY, settings=FAST, chunk=2, checkpoint=tmp_path)
    assert len(calls) == 2 and other.response.status == ["ok", "ok"]
