"""Natural frequencies of the linearised model against the peaks of the computed response."""

import numpy as np
import pytest

from webgear.physics.dynamics.integrate import solve
from webgear.physics.dynamics.modal import linearise
from webgear.physics.dynamics.model import build_model
from webgear.physics.dynamics.plan import linear_part, model_system
from webgear.physics.dynamics.settings import ModelOptions, SolverSettings

FREE = ModelOptions(stiffness_variation=False, transmission_error=False, fluctuations=False)
WINDOW = SolverSettings(lyapunov=False, min_transient_periods=0, max_transient_periods=0, window_periods=40,
                        poincare_samples=40, steps_per_mesh=96)


@pytest.mark.parametrize("material", ["rigid", "beryllium_copper"])
def test_impulse_response_peaks_sit_on_natural_frequencies(ref, material):
    """An impulse along mesh line 1 (linear model: constant mesh, no fluctuation): every clear
    peak of the mesh-force spectrum above 500 Hz is a damped natural frequency Im(lambda)/2 pi;
    tolerance 3 bins of the 40-mesh-period window (250 Hz), the resolution the decay allows."""
    m = build_model(ref.updated({"ring.material": material}), options=FREE)
    s, lp = model_system(m, WINDOW), linear_part(m)
    kick = np.zeros(52)
    kick[26:] = lp["Pa"] @ (lp["T"].T @ m.meshes[0].h) * 2e-4  # 2e-4 N s along the mesh
    r = solve(m, WINDOW, initial=(np.array([s.y0 + kick]), np.array([0.0])))
    f, A = r.spectrum["frequency_Hz"], r.spectrum["amplitude_N"][0, 0]
    df = f[1]
    peaks = [f[i] for i in range(1, len(A) - 1)
             if A[i] > A[i - 1] and A[i] >= A[i + 1] and A[i] > 0.2 * A.max() and f[i] > 500]
    fn = linearise(m).natural_frequencies_Hz
    assert len(peaks) >= 3
    for fp in peaks:
        assert np.min(np.abs(fn - fp)) <= 3 * df, (fp, fn[np.argmin(np.abs(fn - fp))])
