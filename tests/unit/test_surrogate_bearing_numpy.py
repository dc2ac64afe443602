"""The bearing surrogate's NumPy forward pass against the model's own torch path.

Reference: ``MLPSurrogate.predict_mean_std`` (torch, float64 copy of the weights). The NumPy path
is the same arithmetic in another library: equal to rounding, tolerance 1e-12 relative on the
means (observed ~1e-14) and 1e-9 relative on the calibrated std (a difference of five nearly
equal members: observed ~2e-12)."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics.errors import InputError
from webgear.surrogates.bearing import bundled


@pytest.fixture(scope="module")
def surrogate():
    return bundled()


@pytest.mark.parametrize("cavitation", ["reynolds", "gumbel"])
def test_numpy_forward_equals_torch(surrogate, cavitation):
    rng = np.random.default_rng(3)
    ld = rng.uniform(*surrogate.ld_range, 300)
    e = rng.uniform(*surrogate.eccentricity_range, 300)
    X = {"ld": ld, "eccentricity": e, "cavitation": cavitation}
    m_t, s_t = surrogate.predict_mean_std(X, engine="torch")
    m_n, s_n = surrogate.predict_mean_std(X)
    assert_allclose(m_n, m_t, rtol=1e-12, atol=0)
    assert_allclose(s_n, s_t, rtol=1e-9, atol=0)


def test_dimensionless_uses_the_numpy_path_and_single_points_agree(surrogate):
    r = surrogate.dimensionless(0.7, 0.45)
    m_t, s_t = surrogate.model.predict_mean_std({"ld": [0.7], "eccentricity": [0.45], "cavitation": "reynolds"})
    assert_allclose(r.sommerfeld, m_t[0, 0], rtol=1e-12)
    assert_allclose(r.K.reshape(-1), m_t[0, 2:6], rtol=1e-12)
    assert_allclose(r.std["C"].reshape(-1), s_t[0, 6:10], rtol=1e-9)
    assert surrogate.predict_mean_std({"ld": np.empty(0), "eccentricity": np.empty(0),
                                       "cavitation": "reynolds"})[0].shape == (0, 10)


def test_torch_engine_surrogate_answers_alike():
    from webgear.surrogates.bearing import bundled_torch
    a, b = bundled_torch().dimensionless([0.6, 1.1], [0.2, 0.7]), bundled().dimensionless([0.6, 1.1], [0.2, 0.7])
    assert_allclose(a.K, b.K, rtol=1e-12)
    assert_allclose(a.attitude_rad, b.attitude_rad, rtol=1e-12)
    with pytest.raises(InputError, match="engine"):
        bundled(engine="cuda")


def test_unknown_engine_is_refused(surrogate):
    with pytest.raises(InputError, match="engine"):
        surrogate.predict_mean_std({"ld": [0.7], "eccentricity": [0.4], "cavitation": "reynolds"}, engine="jax")
