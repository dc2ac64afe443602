"""DesignSpace: encoding round trips, scales, and bad declarations."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics.design import reference_design
from webgear.physics.errors import InputError
from webgear.physics.space import Categorical, Continuous, DesignSpace

TABLE = {"ld": {"low": 0.25, "high": 2.0, "scale": "log"},
         "eccentricity": {"low": 0.02, "high": 0.95, "scale": "logit"},
         "width_m": {"low": 0.01, "high": 0.03, "unit": "m"},
         "cavitation": {"levels": ["reynolds", "gumbel"]}}


def test_encode_decode_round_trip():
    space = DesignSpace.from_dict(TABLE)
    rng = np.random.default_rng(1)
    vals = {"ld": np.exp(rng.uniform(np.log(0.25), np.log(2.0), 50)), "eccentricity": rng.uniform(0.02, 0.95, 50),
            "width_m": rng.uniform(0.01, 0.03, 50), "cavitation": rng.choice(["reynolds", "gumbel"], 50)}
    X = space.encode(vals)
    assert X.shape == (50, 5)  # 3 continuous + 2 one-hot columns
    assert X[:, :3].min() >= 0 and X[:, :3].max() <= 1
    back = space.decode(X)
    for k in ("ld", "eccentricity", "width_m"):
        assert_allclose(back[k], vals[k], rtol=1e-12)  # float round trip of exp/log
    assert list(back["cavitation"]) == list(vals["cavitation"])
    Xi = space.encode(vals, categorical="index")
    assert list(space.decode(Xi, categorical="index")["cavitation"]) == list(vals["cavitation"])


def test_scales_put_the_bounds_at_0_and_1_and_the_mid_point_where_the_scale_says():
    log = Continuous("a", 0.1, 10.0, "log")
    logit = Continuous("e", 0.1, 0.9, "logit")
    lin = Continuous("w", 2.0, 4.0)
    for v in (log, logit, lin):
        assert_allclose(v.to_unit([v.low, v.high]), [0.0, 1.0], atol=1e-15)
    assert_allclose(log.from_unit(0.5), 1.0, rtol=1e-12)    # geometric mean of 0.1 and 10
    assert_allclose(logit.from_unit(0.5), 0.5, rtol=1e-12)  # logit symmetric about 1/2
    assert_allclose(lin.from_unit(0.25), 2.5, rtol=1e-15)


def test_a_single_level_string_broadcasts():
    space = DesignSpace.from_dict(TABLE)
    X = space.encode({"ld": [0.5, 1.0], "eccentricity": [0.3, 0.6], "width_m": 0.02, "cavitation": "gumbel"})
    assert_allclose(X[:, 3:], [[0, 1], [0, 1]])


@pytest.mark.parametrize("table, field, text", [
    ({"x": {"low": 1.0, "high": 1.0}}, "variables.x.high", "empty range"),
    ({"x": {"low": 2.0, "high": 1.0}}, "variables.x.low", "bounds reversed"),
    ({"x": {"low": 0.0, "high": 1.0, "scale": "log"}}, "variables.x.low", "log scale"),
    ({"x": {"low": 0.0, "high": 0.5, "scale": "logit"}}, "variables.x", "logit"),
    ({"x": {"low": 0.1, "high": 0.5, "scale": "cubic"}}, "variables.x.scale", "must be one of"),
    ({"x": {"low": 0.1, "hihg": 0.5}}, "variables.x.hihg", "did you mean 'high'"),
    ({"x": {"levels": []}}, "variables.x.levels", "empty range"),
    ({"x": {"levels": ["a", "a"]}}, "variables.x.levels", "repeat"),
    ({"x": {"kind": "integer", "low": 1, "high": 2}}, "variables.x.kind", "continuous"),
    ({"x": {"low": "a", "high": 2.0}}, "variables.x.low", "finite number"),
])
def test_bad_declarations_name_the_field(table, field, text):
    with pytest.raises(InputError) as err:
        DesignSpace.from_dict(table)
    assert any(p.field == field and text in str(p) for p in err.value.problems), str(err.value)


def test_values_outside_are_refused_not_clipped():
    space = DesignSpace.from_dict(TABLE)
    with pytest.raises(InputError, match="eccentricity = 0.97"):
        space.encode({"ld": 1.0, "eccentricity": 0.97, "width_m": 0.02, "cavitation": "gumbel"})
    with pytest.raises(InputError, match="cavitation = 'swift'"):
        space.encode({"ld": 1.0, "eccentricity": 0.5, "width_m": 0.02, "cavitation": "swift"})
    with pytest.raises(InputError, match="ld = nan"):
        space.encode({"ld": np.nan, "eccentricity": 0.5, "width_m": 0.02, "cavitation": "gumbel"})


def test_spaces_compare_by_value_and_apply_to_designs(ref):
    a = DesignSpace.from_dict(TABLE)
    assert a == DesignSpace.from_dict(dict(TABLE))
    assert a != DesignSpace.from_dict({**TABLE, "ld": {"low": 0.25, "high": 2.5, "scale": "log"}})
    space = DesignSpace([Continuous("ring.thickness_m", 0.003, 0.006, unit="m"),
                         Categorical("ring.material", ("silicone_rubber", "spring_steel"))])
    assert space.values_of(ref) == {"ring.thickness_m": ref.ring.thickness_m, "ring.material": ref.ring.material}
    d = space.apply(ref, {"ring.thickness_m": 0.004, "ring.material": "spring_steel"})
    assert_allclose(d.ring.thickness_m, 0.004, rtol=0)
    assert d.ring.material == "spring_steel"
    with pytest.raises(InputError, match="ring.thickness_m = 0.01"):
        space.apply(reference_design(), {"ring.thickness_m": 0.01, "ring.material": "spring_steel"})
