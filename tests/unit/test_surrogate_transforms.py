"""Output transforms: chosen from the data, exactly invertible."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics.errors import InputError
from webgear.physics.space import DesignSpace
from webgear.surrogates.model import MLPSurrogate
from webgear.surrogates.transforms import InputScaler, OutputTransform, choose_transforms


def _data(n=200, seed=0):
    rng = np.random.default_rng(seed)
    s = np.exp(rng.uniform(-5, 5, n))                  # positive, spans decades -> log
    a = rng.uniform(-1, 1, n)                         # crosses zero -> identity
    b = rng.uniform(2, 3, n)                          # positive, narrow -> identity
    scale = np.exp(rng.uniform(0, 4, n))[:, None]     # a 2x2 matrix whose norm spans decades -> norm
    K = scale * rng.uniform(-1, 1, (n, 4))
    return np.column_stack([s, a, b, K]), ["s", "a", "b", "k1", "k2", "k3", "k4"]


def test_transforms_are_chosen_from_the_spread_of_the_data():
    Y, names = _data()
    T = choose_transforms(Y, names, {"K": ["k1", "k2", "k3", "k4"], "missing": ["x", "y"]})
    assert T.kinds == {"s": "log", "a": "identity", "b": "identity"}
    assert T.groups == {"K": ["k1", "k2", "k3", "k4"]}
    assert T.latent_names() == ["log(s)", "a", "b", "log|K|", "k1/|K|", "k2/|K|", "k3/|K|", "k4/|K|"]
    Z = T.forward(Y)
    assert_allclose(Z.mean(axis=0), 0.0, atol=1e-12)
    assert_allclose(Z.std(axis=0), 1.0, rtol=1e-12)


def test_inverse_undoes_forward_and_survives_serialisation():
    Y, names = _data()
    T = choose_transforms(Y, names, {"K": ["k1", "k2", "k3", "k4"]})
    T2 = OutputTransform.from_dict(T.to_dict())
    # exp/log and the norm split are exact to rounding: relative 1e-12
    assert_allclose(T2.inverse(T.forward(Y)), Y, rtol=1e-12, atol=1e-12 * np.abs(Y).max())
    narrow = np.column_stack([np.full(10, 2.0), np.linspace(1, 2, 10)])
    assert choose_transforms(narrow, ["c", "d"]).kinds == {"c": "identity", "d": "identity"}


def test_input_scaling_is_the_space_encoding_on_minus_one_to_one():
    space = DesignSpace.from_dict({"x": {"low": 1.0, "high": 100.0, "scale": "log"}, "c": {"levels": ["u", "v"]}})
    F = InputScaler(space).transform({"x": [1.0, 10.0, 100.0], "c": ["u", "v", "u"]})
    assert_allclose(F, [[-1, 1, -1], [0, -1, 1], [1, 1, -1]], atol=1e-12)


def test_fit_checks_its_inputs():
    space = DesignSpace.from_dict({"x": {"low": 0.0, "high": 1.0}})
    x = np.linspace(0, 1, 20)
    with pytest.raises(InputError, match="drop failed points"):
        MLPSurrogate(space, ["y"]).fit({"x": x}, {"y": np.where(x > 0.5, np.nan, x)})
    with pytest.raises(InputError, match="members = 0"):
        MLPSurrogate(space, ["y"], members=0).fit({"x": x}, {"y": x})
    with pytest.raises(InputError, match="is a column the model needs"):
        MLPSurrogate(space, ["y"]).fit({"x": x}, {"z": x})
    with pytest.raises(InputError, match="must be fitted"):
        MLPSurrogate(space, ["y"]).predict({"x": x})
