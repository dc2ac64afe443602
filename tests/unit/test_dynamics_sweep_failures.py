"""A sweep value whose model cannot be built is recorded as failed, not fatal to the sweep."""

import math

import pytest

from webgear.physics.dynamics.settings import ModelOptions, SolverSettings
from webgear.physics.dynamics.sweep import sweep
from webgear.physics.errors import InputError

FAST = SolverSettings(lyapunov=False, record_series=False)
STEADY = ModelOptions(fluctuations=False)


def test_failed_point_is_reported_and_others_run(ref):
    # at 1800 kW (a unit load of 974 N/mm^2, near the 1000 the models allow) the static axial load
    # pushes the floating pinion onto a thrust plate
    sr = sweep(ref, "power_kW", [100.0, 1800.0], options=STEADY, settings=FAST, shared_mesh=True)
    assert sr.values == [100.0] and sr.response.status == ["ok"]
    assert [v for v, _ in sr.failed] == [1800.0] and "thrust plate" in sr.failed[0][1]
    rows = sr.rows()
    assert [r["status"] for r in rows] == ["ok", "failed"]
    assert rows[1]["dlc_1"] is None and math.isfinite(rows[0]["dlc_1"])


def test_all_failed_is_an_error(ref):
    with pytest.raises(InputError, match="no value could be run"):
        sweep(ref, "power_kW", [1800.0, 1840.0], options=STEADY, settings=FAST, shared_mesh=True)
