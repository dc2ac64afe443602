"""Samplers: seeded, stratified over categoricals, space-filling."""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.stats import qmc

from webgear.physics.datagen.sampling import sample
from webgear.physics.space import DesignSpace

SPACE = DesignSpace.from_dict({"a": {"low": 0.0, "high": 1.0}, "b": {"low": 1.0, "high": 100.0, "scale": "log"},
                               "c": {"levels": ["p", "q", "r"]}})


@pytest.mark.parametrize("method", ["sobol", "lhs"])
def test_same_seed_same_points_other_seed_other_points(method):
    x, y, z = (sample(SPACE, 96, s, method) for s in (3, 3, 4))
    assert_allclose(x["a"], y["a"], rtol=0, atol=0)  # bit-identical
    assert not np.allclose(x["a"], z["a"])


def test_strata_are_balanced_and_interleaved():
    pts = sample(SPACE, 100, 0)
    counts = {lv: int(np.sum(pts["c"] == lv)) for lv in "pqr"}
    assert counts == {"p": 34, "q": 33, "r": 33}
    assert list(pts["c"][:6]) == ["p", "q", "r", "p", "q", "r"]
    assert list(pts["stratum"][:4]) == [0, 1, 2, 0]


def test_sobol_prefix_of_a_stratum_is_the_smaller_sample():
    big, small = sample(SPACE, 3 * 256, 9), sample(SPACE, 3 * 64, 9)
    assert_allclose(big["a"][: 3 * 64], small["a"], rtol=0, atol=0)


def test_sobol_fills_space_better_than_random_and_lhs_stratifies():
    pts = sample(SPACE, 3 * 256, 5)
    m = pts["c"] == "p"
    U = np.column_stack([SPACE["a"].to_unit(pts["a"][m]), SPACE["b"].to_unit(pts["b"][m])])
    rand = np.random.default_rng(5).random(U.shape)
    # scrambled Sobol' centred L2 discrepancy is several times below i.i.d. uniform at n = 256
    assert qmc.discrepancy(U) < 0.5 * qmc.discrepancy(rand)
    lhs = sample(SPACE, 3 * 50, 5, "lhs")
    m = lhs["c"] == "q"
    for name in ("a", "b"):
        bins = np.floor(SPACE[name].to_unit(lhs[name][m]) * 50).astype(int)
        assert sorted(bins) == list(range(50))  # one point in each of the 50 equal-probability bins
