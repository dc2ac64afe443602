"""Given points (``DatasetSpec.with_points``): an active-learning batch or candidates to verify
evaluated through the same resumable, chunked pipeline as a sample."""

from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics.datagen import InProcessExecutor, generate, load_spec
from webgear.physics.datagen.sampling import given_strata, sample
from webgear.physics.errors import InputError

SPEC = Path(__file__).resolve().parents[2] / "datasets" / "specs" / "bearing_ocvirk_demo.toml"


def _spec(n=8):
    s = load_spec(SPEC)
    return type(s)(**{**s.__dict__, "n_points": n, "chunk_size": 3})


def test_given_points_give_the_values_of_the_same_points_sampled(tmp_path):
    spec = _spec()
    pts = sample(spec.space, 8, spec.seed)
    sampled = generate(spec, tmp_path / "a", InProcessExecutor(), progress=False).data
    rev = {k: v[::-1] for k, v in pts.items()}  # the same points, in reverse order
    given = spec.with_points(rev, name="given")
    got = generate(given, tmp_path / "b", InProcessExecutor(), progress=False).data
    assert len(got) == 8
    for k in ("ld", "eccentricity"):
        assert_allclose(got[k].to_numpy(), sampled[k].to_numpy()[::-1], rtol=0, atol=0)
    num = [c for c in sampled.columns if sampled[c].dtype.kind == "f"]
    assert_allclose(got[num].to_numpy(), sampled[num].to_numpy()[::-1], rtol=1e-12, equal_nan=True)
    assert list(got["stratum"]) == list(pts["stratum"][::-1])
    assert given.digest() != spec.digest()


def test_resume_of_given_points_needs_the_same_points(tmp_path):
    spec = _spec()
    pts = sample(spec.space, 8, spec.seed)
    a = spec.with_points(pts)
    generate(a, tmp_path / "d", InProcessExecutor(), progress=False)
    other = spec.with_points({**pts, "ld": pts["ld"] * 1.01})
    with pytest.raises(InputError, match="differs from the spec"):
        generate(other, tmp_path / "d", InProcessExecutor(), resume=True, progress=False)


def test_bad_points_are_refused_naming_the_variable():
    spec = _spec()
    pts = sample(spec.space, 4, spec.seed)
    cases = [({**pts, "ld": np.array([0.5, 0.5, 9.0, 0.5])}, "points.ld"),
             ({k: v for k, v in pts.items() if k != "eccentricity"}, "points.eccentricity"),
             ({**pts, "cavitation": np.array(["reynolds", "x", "gumbel", "gumbel"], dtype=object)}, "points.cavitation"),
             ({**pts, "ld": pts["ld"][:3]}, "same number"),
             ({**pts, "speed": pts["ld"]}, "points.speed")]
    for bad, field in cases:
        with pytest.raises(InputError, match=field.replace(".", r"\.")):
            spec.with_points(bad)


def test_given_strata_match_the_sampler():
    spec = _spec()
    pts = sample(spec.space, 16, 5)
    assert list(given_strata(spec.space, pts)) == list(pts["stratum"])
