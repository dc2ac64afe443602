"""webgear.physics.dynamics.harmonic_batch and harmonic_window against their references.

* The window (``harmonic_window``): the superposed signals summed as a rank-(1 + 2K) product over
  blocks of cycles against the former method, the inverse real FFT of the window's whole spectrum
  (written out here), on signals of the located design's form (850 cycles; the pinion runout and
  the input fluctuation at one bin) and of 47/97 and 97/103 pairs (4559 and 9991 cycles, 959,136
  samples a row): peaks, load-share peaks
  and wind-up reach to 1e-13 relative, the mean square to 1e-12 (measured at most 9e-16; 2e-14 on a
  load share where the total force comes near zero), with parts of the located design's size and
  up to five times the mesh ripple (the bounds then leave more groups to sum).
* The batch against ``harmonic_response`` of the same models: every output to 1e-10 relative
  (measured at most 3e-15, the runout and torque amplitudes 8e-13: a blocked force less a nearly
  equal response), the imbalance, a difference of two DLCs, to 1e-10 relative or 1e-13 absolute
  (2e-15 measured), the harmonics to 1e-10 of the largest one; the rows it refuses are those
  harmonic_response refuses.
* Batch independence: a design alone and in a batch of 1000 gives the same bits.
* A long forcing period: the 47/97 pair (L0 = 4559 mesh cycles, above the 1000 the balance once
  stopped at) against harmonic_response; and the bound both fall back to above the longest window.
"""

from __future__ import annotations

import numpy as np
import pytest

import webgear  # noqa: F401
from webgear.physics.design import shipped_design
from webgear.physics.dynamics.harmonic import harmonic_response
from webgear.physics.dynamics.harmonic_batch import HarmonicBatch, harmonic_batch
from webgear.physics.dynamics.harmonic_window import window_extremes, window_mean_square
from webgear.physics.dynamics.model import build_model
from webgear.physics.dynamics.settings import ModelOptions
from webgear.physics.errors import InputError, SolverError

OPTS = ModelOptions(mesh_reuse=True, bearing="short")
FIELDS = ("dlc", "lsc", "rms_acceleration_m_per_s2", "mean_share", "mesh_periodic_peak", "extra_amplitude",
          "stop_reach", "frequencies_rad_per_s")
VARIANTS = (("located", {}), ("reference", {}), ("located", {"ring.material": "rigid"}),
            ("reference", {"ring.material": "rigid"}), ("located", {"operating.speed_rpm": 6500.0}),
            # a spline stop engaged at rest (half 2 carries more than its share)
            ("located", {"gear_pair.errors.timing_error_m": 10e-6, "ring.spline_engage_load_ratio": 1.0}),
            ("located", {"ring.thickness_m": 0.004, "web.mass_factor": 3.0}))
LONG = {"gear_pair.teeth_pinion": 47, "gear_pair.teeth_gear": 97, "gear_pair.normal_module_m": 0.001}


def _model(name, changes):
    d = shipped_design(name)
    return build_model(d.updated(changes) if changes else d, options=OPTS)


@pytest.fixture(scope="module")
def models():
    return [_model(n, c) for n, c in VARIANTS]


def _fft_window(P, A, q, L0):
    """The former window: the spectrum of the N = L0 S samples (mean and mesh harmonic n at bin
    n L0, a part at its bin, halved), one inverse real FFT."""
    R, S = P.shape
    N = L0 * S
    Pf = np.fft.rfft(P, axis=1)  # the periodic part's spectrum, bin n -> n L0
    X = np.zeros((R, N // 2 + 1), complex)
    X[:, L0 * np.arange(S // 2)] = Pf[:, :S // 2] * L0
    for k, b in enumerate(q):
        X[:, b] += A[:, k] * (N / 2)
    return np.fft.irfft(X, n=N, axis=1)


@pytest.mark.parametrize("L0, q", [(850, [34, 34, 25, 100]), (4559, [97, 47, 97, 188]),
                                   (9991, [103, 97, 103, 388]), (1, [])],
                         ids=["located_850", "pair_47_97", "pair_97_103", "no_parts"])
@pytest.mark.parametrize("scale", [50.0, 400.0])
def test_window_equals_the_inverse_fft(L0, q, scale):
    """Parts of 5-15 % of the mean (as the located design's) and of the size of the mesh ripple and
    more, where the bounds leave most groups to sum: the same extremes."""
    rng = np.random.default_rng(L0 + int(scale))
    S, K = 96, len(q)
    s = np.arange(S) * 2 * np.pi / S
    P = np.vstack([1000 + 80 * np.cos(s + 0.3) + 20 * np.sin(3 * s), 1100 + 60 * np.sin(s) - 10 * np.cos(2 * s),
                   2e-3 + 1e-4 * np.cos(s)])
    A = np.vstack([rng.normal(0, scale, K) + 1j * rng.normal(0, scale, K),
                   rng.normal(0, scale, K) + 1j * rng.normal(0, scale, K),
                   rng.normal(0, 4e-6 * scale, K) + 1j * rng.normal(0, 4e-6 * scale, K)])
    x = _fft_window(P, A, q, L0)
    peak, lsc, reach = window_extremes(P, A, np.array(q, np.int64), L0, 0.02 * 1000)
    tot = x[0] + x[1]
    shared = tot > 0.02 * 1000
    np.testing.assert_allclose(peak, x[:2].max(axis=1), rtol=1e-13)
    np.testing.assert_allclose(lsc, (2 * x[:2, shared] / tot[shared]).max(axis=1), rtol=1e-13)
    np.testing.assert_allclose(reach, np.abs(x[2:]).max(axis=1), rtol=1e-13)
    # the mean square by Parseval: mesh harmonics 1 .. S/2 - 1 of the periodic part, and the parts
    harm = np.fft.rfft(P, axis=1)[:, 1:S // 2] / S
    ms = window_mean_square(harm[None], A[None], np.array(q, np.int64).reshape(1, K), np.array([L0]))[0]
    np.testing.assert_allclose(ms, np.mean((x - x.mean(axis=1, keepdims=True)) ** 2, axis=1), rtol=1e-12)


def test_window_sees_no_shared_instant_and_nan():
    P = np.vstack([np.full(8, -1.0), np.full(8, -2.0)])
    A = np.zeros((2, 0), complex)
    peak, lsc, reach = window_extremes(P, A, np.zeros(0, np.int64), 1, 0.0)
    np.testing.assert_array_equal(peak, [-1.0, -2.0])
    assert np.all(np.isnan(lsc)) and reach.shape == (0,)
    P[0, 3] = np.nan
    assert np.all(np.isnan(window_extremes(P, A, np.zeros(0, np.int64), 1, 0.0)[0]))


def _assert_equal_to_single(hb: HarmonicBatch, i: int, single, rtol: float = 1e-10):
    got = hb.response(i)
    assert got.window_cycles == single.window_cycles
    for f in FIELDS:
        np.testing.assert_allclose(getattr(got, f), getattr(single, f), rtol=rtol, atol=0, err_msg=f)
    np.testing.assert_allclose(got.imbalance, single.imbalance, rtol=rtol, atol=1e-13)
    np.testing.assert_allclose(got.harmonics, single.harmonics, rtol=0, atol=rtol * single.harmonics.max())


@pytest.mark.parametrize("samples, parametric", [(96, 8), (48, 4), (32, 0)])
def test_batch_equals_harmonic_response(models, samples, parametric):
    hb = harmonic_batch(models, samples=samples, parametric=parametric)
    assert list(hb.status) == ["ok"] * len(models)
    assert hb.response(5).stop_reach.size == 2 and hb.response(2).stop_reach.size == 0  # rigid ring: no stops
    for i, m in enumerate(models):
        _assert_equal_to_single(hb, i, harmonic_response(m, samples=samples, parametric=parametric))


def test_a_design_gives_the_same_bits_alone_and_in_a_batch_of_1000(models):
    rng = np.random.default_rng(3)
    batch = [models[i] for i in rng.integers(0, len(models), 1000)]
    batch[537], batch[901] = models[0], models[5]
    many = harmonic_batch(batch)
    for target, at in ((0, 537), (5, 901)):
        alone = harmonic_batch([models[target]])
        for f in FIELDS + ("imbalance", "harmonics", "window_cycles"):
            np.testing.assert_array_equal(getattr(many, f)[at], getattr(alone, f)[0], err_msg=f)


def test_long_forcing_period_against_harmonic_response():
    m = _model("located", LONG)
    single = harmonic_response(m)
    assert single.window_cycles == 47 * 97  # both runouts: lcm(47, 97), the blade harmonic's 97/4 inside it
    hb = harmonic_batch([m, _model("located", {})])
    _assert_equal_to_single(hb, 0, single)
    assert hb.window_cycles.tolist() == [4559, 850]


def test_the_bound_without_a_window_against_harmonic_response(models, monkeypatch):
    """Above the longest window summed (here lowered below the located design's 850 cycles) both
    paths fall back to the bound: the parts' amplitudes added to the mesh cycle's peak, their mean
    squares to the RMS; equal, and above the windowed peak."""
    from webgear.physics.dynamics import harmonic as hm
    from webgear.physics.dynamics import harmonic_batch as hbm
    windowed = harmonic_batch(models[:2])
    monkeypatch.setattr(hm, "_MAX_WINDOW_CYCLES", 400)
    monkeypatch.setattr(hbm, "_MAX_WINDOW_CYCLES", 400)
    hb = harmonic_batch(models[:2])
    assert hb.window_cycles.tolist() == [0, 0]
    for i in range(2):
        single = harmonic_response(models[i])
        assert single.window_cycles is None
        _assert_equal_to_single(hb, i, single)
    assert np.all(hb.dlc > windowed.dlc)


def test_designs_are_built_and_refusals_are_rows():
    """Designs are built with the options; a design build_model refuses and one with a half open
    at rest (which harmonic_response refuses) are rows with their status, NaN and the reason."""
    base = shipped_design("located")
    designs = [base, base.updated({"operating.speed_rpm": 40.0, "operating.power_kW": 5.0}),
               base.updated({"gear_pair.errors.timing_error_m": 10e-6, "operating.power_kW": 1.0})]
    hb = harmonic_batch(designs, options=OPTS)
    assert list(hb.status) == ["ok", "refused", "open_mesh"]
    assert "too slow for the journal bearings" in hb.message[1] and "drive contact" in hb.message[2]
    assert np.all(np.isnan(hb.dlc[1:])) and np.all(np.isnan(hb.stop_reach[1:]))
    _assert_equal_to_single(hb, 0, harmonic_response(build_model(base, options=OPTS)))
    with pytest.raises(SolverError, match="drive contact"):
        hb.response(2)
    with pytest.raises(SolverError, match="drive contact"):
        harmonic_response(build_model(designs[2], options=OPTS))


def test_space_points_are_made_designs_of_their_base():
    """A design space's points with their base: the designs a dataset makes of them
    (``design_of``), built with the options; a point whose design is refused is a row."""
    from webgear.physics.datagen.response import design_of
    base = shipped_design("located")
    points = [{"ring.thickness_m": 0.004, "operating.speed_rpm": 7000.0}, {"ring.thickness_m": 0.5},
              {"gear_pair.errors.timing_error_m": -4e-6}]
    hb = harmonic_batch(points, options=OPTS, base=base)
    assert list(hb.status) == ["ok", "refused", "ok"] and "ring.thickness_m" in hb.message[1]
    for i in (0, 2):
        _assert_equal_to_single(hb, i, harmonic_response(build_model(design_of(base, points[i]), options=OPTS)))
    with pytest.raises(InputError, match="needs base="):
        harmonic_batch(points)
    with pytest.raises(InputError, match="base = 'str'"):
        harmonic_batch(points, base="located")


def test_bad_input_is_refused_by_name(models):
    with pytest.raises(InputError, match="samples = 7"):
        harmonic_batch(models[:1], samples=7)
    with pytest.raises(InputError, match="parametric = 12"):
        harmonic_batch(models[:1], samples=48, parametric=12)
    with pytest.raises(InputError, match=r"items\[1\] = 'str'"):
        harmonic_batch([models[0], "located"])
    with pytest.raises(InputError, match="items = 'Model'"):
        harmonic_batch(models[0])
    with pytest.raises(InputError, match="items = 'dict'"):
        harmonic_batch({"ring.thickness_m": 0.004}, base=shipped_design("located"))
    with pytest.raises(InputError, match="options = 'ModelOptions'"):
        harmonic_batch(models[:1], options=OPTS)  # a built model's options cannot be changed here
    assert len(harmonic_batch([])) == 0
