"""The model's modules do not drag in the data generator's libraries (pandas, pyarrow, dask).

Checked in a fresh interpreter (this test process has imported them already): import the model's
entry points and build and solve a small model, then look at ``sys.modules``.
"""

import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
HEAVY = ("pandas", "pyarrow", "dask", "distributed", "torch")

CODE = """
import json, sys
import webgear.physics.dynamics, webgear.physics.evaluate, webgear.physics.dynamics.sweep, webgear.physics.bearing.sweep, webgear.physics.summary
from webgear.physics.design import reference_design
from webgear.physics.dynamics.settings import ModelOptions, SolverSettings
from webgear.physics.evaluate import evaluate
s = SolverSettings(lyapunov=False, record_series=False, min_transient_periods=2,
                   max_transient_periods=4, window_periods=2, min_window_periods=2, poincare_samples=2)
evaluate(reference_design(), options=ModelOptions(mesh="contact_line"), settings=s)   # Reynolds bearings, statics, integration
print(json.dumps(sorted({m.split('.')[0] for m in sys.modules})))
"""


def test_model_imports_no_pandas_pyarrow_or_dask():
    out = subprocess.run([sys.executable, "-c", CODE], cwd=ROOT, capture_output=True, text=True, timeout=300,
                         env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"})
    assert out.returncode == 0, out.stderr
    loaded = set(json.loads(out.stdout.strip().splitlines()[-1]))
    assert "webgear" in loaded and "numpy" in loaded   # the check itself sees imports
    assert loaded.isdisjoint(HEAVY), sorted(loaded & set(HEAVY))
