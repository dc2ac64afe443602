"""The bearing surrogate's NumPy forward pass against the model's own torch path.

Reference: ``MLPSurrogate.predict_mean_std`` (torch, float64 copy of the weights). The NumPy path
is the same network in another library, whose kernels sum in another order (and write SiLU their
own way): two float64 forward passes that differ only in rounding. Such a difference is a few
roundings of the largest terms, i.e. relative to an output's scale, not to its value (a
cross-coupling K_xy passes near zero, where a relative difference means nothing): tolerance
1e-12 of each output's largest magnitude over the points, on the means (observed <= 3e-15 on
3,000 points, rtol up to 6e-13 where a value is near zero) and on the calibrated std (a
difference of five nearly equal members: its error is the members' rounding, ~1e-16 of the
mean, not of the std; observed <= 2e-12 of the std, <= 2e-12 of the mean)."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics.errors import InputError
from webgear.surrogates.bearing import bundled


def _close(got, want, scale):
    """Equal to 1e-12 of each output's scale (``scale``: one value per column)."""
    s = np.max(np.abs(np.atleast_1d(scale)), axis=0)
    assert_allclose(np.asarray(got) / s, np.asarray(want) / s, rtol=0, atol=1e-12)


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
    _close(m_n, m_t, m_t)
    _close(s_n, s_t, m_t)


def test_dimensionless_uses_the_numpy_path_and_single_points_agree(surrogate):
    r = surrogate.dimensionless(0.7, 0.45)
    m_t, s_t = surrogate.model.predict_mean_std({"ld": [0.7], "eccentricity": [0.45], "cavitation": "reynolds"})
    _close(r.sommerfeld, m_t[0, 0], m_t[0, 0])
    _close(r.K.reshape(-1), m_t[0, 2:6], np.abs(m_t[0, 2:6]).max())
    _close(r.std["C"].reshape(-1), s_t[0, 6:10], np.abs(m_t[0, 6:10]).max())
    assert surrogate.predict_mean_std({"ld": np.empty(0), "eccentricity": np.empty(0),
                                       "cavitation": "reynolds"})[0].shape == (0, 10)


def test_torch_engine_surrogate_answers_alike():
    from webgear.surrogates.bearing import bundled_torch
    a, b = bundled_torch().dimensionless([0.6, 1.1], [0.2, 0.7]), bundled().dimensionless([0.6, 1.1], [0.2, 0.7])
    for i in range(2):
        _close(a.K[i], b.K[i], np.abs(b.K[i]).max())
    _close(a.attitude_rad, b.attitude_rad, b.attitude_rad)
    with pytest.raises(InputError, match="engine"):
        bundled(engine="cuda")


def test_unknown_engine_is_refused(surrogate):
    with pytest.raises(InputError, match="engine"):
        surrogate.predict_mean_std({"ld": [0.7], "eccentricity": [0.4], "cavitation": "reynolds"}, engine="jax")
