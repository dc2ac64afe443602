"""The shipped bearing surrogate against the Reynolds solver it was trained on.

Tolerances are the reference's worst-case targets (S within 5 % relative, each coefficient within
5 % of its matrix norm, attitude within 0.5 degree); the held-out test set of 2048 points
(benchmarks/surrogate_bearing.py, docs/surrogates.md) shows the model an order of magnitude
inside them.
"""

import json
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics.bearing.journal import ReynoldsBearing, journal_coefficients
from webgear.physics.bearing.protocol import BearingModel
from webgear.physics.datagen import load_spec
from webgear.physics.design import reference_design
from webgear.physics.errors import InputError
from webgear.surrogates.bearing import bundled
from webgear.cli.main import main

ROOT = __import__("pathlib").Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def sur():
    return bundled()


def test_bundled_model_is_small_and_trained_on_the_shipped_spec(sur):
    assert isinstance(sur, BearingModel)
    spec = load_spec(ROOT / "datasets" / "specs" / "bearing_reynolds.toml")
    assert sur.model.space == spec.space
    m = sur.model.manifest_
    assert m["spec_digest"] == spec.digest() and m["evaluator"]["name"] == "bearing.reynolds"
    size = (ROOT / "webgear" / "surrogates" / "data" / "bearing_reynolds.pt").stat().st_size
    assert size < 400_000  # "a few hundred kB at most"
    assert sur.model.members == 5


POINTS = [(0.5, 0.05), (0.5, 0.5), (0.5, 0.9), (0.3, 0.3), (1.0, 0.7), (1.9, 0.2), (1.5, 0.94), (0.26, 0.8)]


@pytest.mark.parametrize("cavitation", ["reynolds", "gumbel"])
def test_agrees_with_the_solver(sur, cavitation):
    ld, e = map(np.array, zip(*POINTS))
    ref = ReynoldsBearing().dimensionless(ld, e, cavitation)
    got = sur.dimensionless(ld, e, cavitation)
    assert_allclose(got.sommerfeld, ref.sommerfeld, rtol=0.05)
    assert_allclose(np.degrees(got.attitude_rad), np.degrees(ref.attitude_rad), atol=0.5)
    for a, b in ((got.K, ref.K), (got.C, ref.C)):
        norm = np.linalg.norm(b, axis=(-2, -1))[:, None, None]
        assert np.all(np.abs(a - b) <= 0.05 * norm)


def test_equilibrium_through_the_protocol_matches_the_solver(sur):
    """journal_coefficients finds the equilibrium by a root find on S(e) with any BearingModel."""
    bearing = reference_design().bearing.journal
    for load_N in (500.0, 2000.0, 8000.0):
        ref = journal_coefficients(bearing, load_N, 8000.0)
        got = journal_coefficients(bearing, load_N, 8000.0, model=sur)
        assert got.model == "surrogate"
        # S within 2 % (p99 of the test set) moves e by |dln S/dln e|^-1 * 2 %: ~1 % of e here
        assert_allclose(got.eccentricity, ref.eccentricity, rtol=0.01)
        assert_allclose(math.degrees(got.attitude_rad), math.degrees(ref.attitude_rad), atol=0.5)
        for a, b in ((got.K_N_per_m, ref.K_N_per_m), (got.C_Ns_per_m, ref.C_Ns_per_m)):
            assert np.all(np.abs(a - b) <= 0.05 * np.linalg.norm(b))


def test_cli_model_bundled_has_the_solver_keys_plus_std(capsys):
    base = ["bearing", "coefficients", "--ld", "0.5", "--eccentricity", "0.6", "--json"]
    assert main(base) == 0
    solver = json.loads(capsys.readouterr().out)
    assert main(base + ["--model", "bundled"]) == 0
    surr = json.loads(capsys.readouterr().out)
    assert set(surr) == set(solver) | {"std", "model"}
    assert set(surr["std"]) == {"sommerfeld", "attitude_deg", "K", "C"}
    assert_allclose(surr["sommerfeld"], solver["sommerfeld"], rtol=0.05)
    assert_allclose(surr["K"], solver["K"], atol=0.05 * np.linalg.norm(solver["K"]))
    assert main(["bearing", "coefficients", "--ld", "0.5", "--eccentricity", "0.97", "--model", "bundled"]) == 2
    assert "surrogate's trained range" in capsys.readouterr().err


def test_outside_the_range_is_an_error(sur):
    with pytest.raises(InputError, match="ld = 2.5"):
        sur.dimensionless(2.5, 0.5)
