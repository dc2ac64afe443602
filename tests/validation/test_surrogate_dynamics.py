"""The dynamics with its bearing coefficients from the shipped surrogate instead of the solver.

The accuracy target: for the reference design at 8000 rpm the DLC and LSC differ by less than 0.5 %
between ``settings.bearing = "reynolds"`` and the surrogate. For this design the mesh dominates:
halving every bearing coefficient moves the DLC by only 0.05 % (measured), so the DLC check
alone cannot tell a good bearing model from a poor one. The test therefore also compares what
the bearings decide directly -- the static eccentricity of each journal, which carries the
surrogate's Sommerfeld error (0.65 % at the 99th percentile) -- and the RMS acceleration.
"""

import numpy as np
from numpy.testing import assert_allclose

from webgear.physics.design import reference_design
from webgear.physics.dynamics.settings import ModelOptions
from webgear.physics.evaluate import evaluate
from webgear.surrogates import bundled


def test_reference_design_at_8000_rpm_reynolds_vs_surrogate():
    d = reference_design()
    assert_allclose(d.operating.speed_rpm, 8000.0, rtol=0)
    ref = evaluate(d, options=ModelOptions(bearing="reynolds")).to_dict()
    sur = evaluate(d, options=ModelOptions(bearing=bundled())).to_dict()
    assert ref["status"] == sur["status"] == "ok"
    # measured: DLC 3.0e-7, LSC 6.7e-9 relative (the accuracy target is 0.5 %). The tolerances sit
    # about 30x above the measured values, far above round-off (1e-12), so a surrogate that drifts
    # toward the target fails here first; a retrained bearing surrogate re-measures them
    assert_allclose(sur["dlc"], ref["dlc"], rtol=1e-5)
    assert_allclose(sur["lsc"], ref["lsc"], rtol=2e-7)
    # measured: 0.06 % (pinion journals), 0.02 % (webs); tolerance 1 %, twice the S error at
    # the 99th percentile divided by |dln S / dln e| > 1
    assert_allclose(sur["eccentricity_static"], ref["eccentricity_static"], rtol=1e-2)
    # measured 4.0e-6 relative; tolerance 30x that (the target is 0.5 %)
    assert_allclose(sur["rms_acceleration_m_per_s2"], ref["rms_acceleration_m_per_s2"], rtol=1.2e-4)
    assert np.all(np.isfinite(sur["dlc"]))
