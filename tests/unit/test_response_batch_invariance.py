"""A design's prediction does not depend on its batch: not on its position in it, the batch's
size or the other designs in it.

The property, for designs drawn at random from the model's space: the prediction of a design
alone (a batch of one) equals its prediction at several positions -- the first rows, the middle,
the last rows, both sides of a block boundary (``BLOCK``) -- of batches of 1, 63, 64, 65 and
10,000 random designs, through the public path a campaign uses (``predict_all`` on a table of
the space's columns): responses, their std, the class probabilities and the exact static and
ring quantities. Tolerance 1e-12 relative: inference runs in float64 and computes every row with
the same arithmetic (every BLAS call of one shape, ``NumpyEnsemble.__call__``; the statics' sums
in one order), so on one machine the two are the same bits, and on any machine a float64 forward
pass that only summed in another order would still agree to ~1e-15 on the values themselves.

The same for the harmonic tier's networks on ready-made features (its balance costs ~60 ms a
design, too much for batches of 10,000; a batch of three designs goes through its whole
``predict_all``), and for the bearing surrogate's NumPy and torch forward passes."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

import webgear
from webgear.surrogates.bearing import bundled
from webgear.surrogates.response_net import BLOCK

SIZES = (1, 63, 64, 65, 10_000)
TARGETS = 5
RTOL = 1e-12


def _positions(n: int) -> list[int]:
    return sorted({p for p in (0, 1, n // 2, n - 2, n - 1, BLOCK - 1, BLOCK) if 0 <= p < n})


def _placements(n: int) -> list[dict[int, int]]:
    """Batches of ``n`` rows as {target: position}: over them every target visits every position
    (a batch of one: one target a batch)."""
    pos = _positions(n)
    if len(pos) < TARGETS:
        return [{t: pos[t % len(pos)]} for t in range(TARGETS) for _ in range(len(pos))]
    return [{t: pos[(t + r) % len(pos)] for t in range(TARGETS)} for r in range(len(pos))]


def _draw(space, rng, n):
    return space.from_unit(rng.random((n, len(space.continuous))),
                           {v.name: rng.integers(0, len(v.levels), n) for v in space.categorical})


def _rows(X, idx):
    return {k: np.asarray(v)[idx] for k, v in X.items()}


def _batch(fillers, targets, where):
    """``fillers`` with target t's row at position ``where[t]``."""
    B = {k: np.array(v, copy=True) for k, v in fillers.items()}
    for t, p in where.items():
        for k in B:
            B[k][p] = np.asarray(targets[k])[t]
    return B


def _same(a, b, what):
    assert_allclose(a, b, rtol=RTOL, atol=0, err_msg=what)


def test_placements_cover_every_position():
    for n in SIZES:
        seen = {(t, p) for where in _placements(n) for t, p in where.items()}
        assert seen == {(t, p) for t in range(TARGETS) for p in _positions(n)}, n


@pytest.fixture(scope="module")
def fast():
    return webgear.bundled_response()


def test_fast_tier_prediction_does_not_depend_on_the_batch(fast):
    rng = np.random.default_rng(11)
    targets = _draw(fast.space, rng, TARGETS)
    alone = [fast.predict_all(_rows(targets, [t])) for t in range(TARGETS)]
    assert sum(bool(a.feasible[0]) for a in alone) >= 3  # mostly buildable designs: the networks run
    for n in SIZES:
        for r, where in enumerate(_placements(n)):
            p = fast.predict_all(_batch(_draw(fast.space, rng, n), targets, where))
            for t, i in where.items():
                a, what = alone[t], f"design {t} at row {i} of {n} (rotation {r})"
                assert p.feasible[i] == a.feasible[0], what
                _same(p.mean[i], a.mean[0], what + ": mean")
                _same(p.std[i], a.std[0], what + ": std")
                _same(p.proba[i], a.proba[0], what + ": probabilities")
                for k, v in a.exact.items():
                    _same(np.asarray(p.exact[k], float)[i], np.asarray(v, float)[0], f"{what}: {k}")


@pytest.fixture(scope="module")
def harmonic():
    return webgear.bundled_response(tier="harmonic")


def test_harmonic_tier_networks_do_not_depend_on_the_batch(harmonic):
    """Both regression ensembles (trusted, flagged) and the classifier on ready-made features:
    standard normal rows, the features' scale (standardised columns; the encoded ones lie in
    [-1, 1]), which is all the arithmetic sees."""
    m = harmonic
    rng = np.random.default_rng(12)
    d = m.reg_.weights[0].shape[1]
    targets = rng.standard_normal((TARGETS, d))
    nets = ((m.reg_trusted_, m.transform_trusted_, m.std_scale_trusted_),
            (m.reg_, m.transform_, m.std_scale_groups_[1]))

    def predict(F):
        out = [m._ensemble(net, tr, scale, F, None) for net, tr, scale in nets]
        return [v for pair in out for v in pair] + [m._proba(F)]

    alone = [predict(targets[t:t + 1]) for t in range(TARGETS)]
    for n in SIZES:
        for r, where in enumerate(_placements(n)):
            F = rng.standard_normal((n, d))
            for t, i in where.items():
                F[i] = targets[t]
            got = predict(F)
            for t, i in where.items():
                for k, (g, a) in enumerate(zip(got, alone[t])):
                    _same(g[i], a[0], f"design {t} at row {i} of {n} (rotation {r}), output {k}")


def test_harmonic_tier_whole_prediction_does_not_depend_on_the_batch(harmonic, fast):
    rng = np.random.default_rng(13)
    X = _draw(harmonic.space, rng, 3)
    alone = [harmonic.predict_all(_rows(X, [i])) for i in range(3)]
    assert any(a.feasible[0] for a in alone)
    for order in ([0, 1, 2], [2, 0, 1]):
        p = harmonic.predict_all(_rows(X, order))
        for i, t in enumerate(order):
            _same(p.mean[i], alone[t].mean[0], f"design {t} at row {i}: mean")
            _same(p.std[i], alone[t].std[0], f"design {t} at row {i}: std")
            _same(p.proba[i], alone[t].proba[0], f"design {t} at row {i}: probabilities")
            assert p.trusted[i] == alone[t].trusted[0]


@pytest.mark.parametrize("engine", ["numpy", "torch"])
def test_bearing_prediction_does_not_depend_on_the_batch(engine):
    b = bundled()
    rng = np.random.default_rng(14)

    def draw(n):
        return {"ld": rng.uniform(*b.ld_range, n), "eccentricity": rng.uniform(*b.eccentricity_range, n)}

    targets = draw(TARGETS)
    for cavitation in b.cavitation_levels:
        alone = [b.predict_mean_std({**_rows(targets, [t]), "cavitation": cavitation}, engine) for t in range(TARGETS)]
        for n in SIZES:
            for r, where in enumerate(_placements(n)):
                m, s = b.predict_mean_std({**_batch(draw(n), targets, where), "cavitation": cavitation}, engine)
                for t, i in where.items():
                    what = f"{cavitation} point {t} at row {i} of {n} (rotation {r})"
                    _same(m[i], alone[t][0][0], what + ": mean")
                    _same(s[i], alone[t][1][0], what + ": std")
