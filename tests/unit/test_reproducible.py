"""Same input, same output: bit for bit, whatever ran before, in this process or another.

The Reynolds solver remembers nothing between calls unless the caller passes a ``WarmStarts``
(``webgear.physics.bearing.warm``); a sweep owns one. So a solve, a model evaluation and a sweep repeat
exactly (``np.array_equal`` / ``==`` on the float bits), not just to the search tolerance.
"""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from webgear.physics.bearing.journal import journal_coefficients
from webgear.physics.bearing.sweep import speed_sweep
from webgear.physics.dynamics.settings import ModelOptions, SolverSettings
from webgear.physics.dynamics.sweep import sweep
from webgear.physics.evaluate import evaluate

ROOT = Path(__file__).resolve().parents[2]
# Reynolds bearings (the warm-started solver) in a model that is cheap to integrate
OPTS = ModelOptions(mesh="contact_line")
# the variables that choose the numeric kernels (BLAS core type and cache sizes, threads, numpy's
# and torch's CPU features, numba's target): the other process must compute the same way as this
# one for its bits to be comparable, so it gets this process's values of them
KERNEL_ENV = ("OPENBLAS_", "GOTO", "OMP_", "MKL_", "KMP_", "NUMBA_", "NPY_", "ATEN_CPU_CAPABILITY")
CHEAP = SolverSettings(lyapunov=False, record_series=False, min_transient_periods=5,
                       max_transient_periods=40, window_periods=8, min_window_periods=8, poincare_samples=8)


def _bearing(jb) -> list[float]:
    r = journal_coefficients(jb, 2000.0, 8000.0)
    return [r.eccentricity, r.attitude_rad, *r.K_N_per_m.ravel(), *r.C_Ns_per_m.ravel()]


def _evaluate(d) -> list[float]:
    r = evaluate(d, options=OPTS, settings=CHEAP)
    return [*np.ravel(r.dlc), *np.ravel(r.lsc), *np.ravel(r.rms_acceleration_m_per_s2), *np.ravel(r.imbalance)]


def _sweeps(d) -> list[float]:
    rows = speed_sweep(d.bearing.journal, [6000.0, 8000.0, 10000.0], eccentricities=(), load_N=2000.0)
    sr = sweep(d, "speed_rpm", [7000.0, 9000.0], options=OPTS, settings=CHEAP, chunk=None)
    return [r["Kxy_N_per_m"] for r in rows] + [r["eccentricity"] for r in rows] + list(np.ravel(sr.response.dlc))


def _all(d) -> dict:
    return {"bearing": _bearing(d.bearing.journal), "evaluate": _evaluate(d), "sweeps": _sweeps(d)}


def _hex(values: dict) -> dict:
    return {k: [float(x).hex() for x in v] for k, v in values.items()}


@pytest.fixture(scope="module")
def first():
    from webgear.physics.design import reference_design
    return _all(reference_design())


def test_same_input_same_bits_after_other_solves(ref, first):
    # before warm starts were explicit, the bearing's K differed by 3.6e-7 (relative) here
    # solve other points in between: before, a module-global solver carried their starts over
    journal_coefficients(ref.bearing.journal, 3100.0, 5200.0)
    speed_sweep(ref.bearing.journal, [3000.0, 12000.0], eccentricities=(), load_N=2500.0)
    evaluate(ref.updated({"operating.speed_rpm": 9500.0}), options=OPTS, settings=CHEAP)
    again = _all(ref)
    assert _hex(first) == _hex(again)


def test_same_bits_in_another_process(first):
    code = ("import json; from webgear.physics.design import reference_design; import tests.unit.test_reproducible as t; "
            "print(json.dumps(t._hex(t._all(reference_design()))))")
    env = {k: v for k, v in os.environ.items() if k.startswith(KERNEL_ENV)}
    env.update({"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin", "PYTHONHASHSEED": "123"})
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=600, env=env)
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout.strip().splitlines()[-1]) == _hex(first)
