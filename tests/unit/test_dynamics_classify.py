"""Motion labels on the mesh-period section (``classify``), on sequences whose answer is known."""

import numpy as np

from webgear.physics.dynamics.classify import classify, distinct_points, section_period

K = np.arange(400)


def _pts(x):
    return np.column_stack([x, 0.5 * x])


def test_period_3_sequence_has_3_points_and_label_period_3():
    x = 1.0 + 0.01 * np.array([0.0, 1.0, -0.7])[K % 3]
    label, n, _ = classify(True, 3, 1, -5.0, 1e-3, True, _pts(x), 1.0)
    assert (label, n) == ("period-3", 3)
    assert distinct_points(_pts(x), 1.0) == 3


def test_the_label_counts_forcing_periods():
    """L0 = 425 (the reference design's forcing): a section repeating every 25 mesh periods (a
    forcing component below the radius) or every 425 is synchronous with the forcing, period-1;
    one repeating every 850 needs two forcing periods, period-2; every 50 (incommensurate with
    425) repeats together with the forcing only after lcm(50, 425) = 850, period-2 as well."""
    for n, k in ((25, 1), (425, 1), (850, 2), (50, 2)):
        x = 1.0 + 0.01 * np.sin(2 * np.pi * np.arange(2 * 850) / n)
        label, n_found, _ = classify(True, 2, 425, -5.0, 1e-3, True, _pts(x), 1.0)
        assert (label, n_found) == (f"period-{k}", n), (n, k)


def test_a_slow_drift_is_not_period_1():
    """Consecutive samples differ by 1e-5 (< the 1e-3 radius) but drift by 4e-3 over the run: the
    residue-class test refuses n = 1, so the label does not claim one section point."""
    x = 1.0 + 1e-5 * K
    assert section_period(_pts(x), 1.0, 425) == 425
    assert distinct_points(_pts(x), 1.0) == 4     # centres at 1.000, 1.001, 1.002, 1.003


def test_the_section_itself_must_repeat_at_the_kernel_lag():
    """n = L0 (no shorter period): every sample is compared with the one L0 earlier within the
    kernel's steady_tol. A section repeating every 40 samples to 1e-6 is period-1 with n = 40; one
    that drifts by 1e-5 a sample (4e-4 a lag) fails steady_tol 2e-4 and is labelled as a run without
    repetition (not settled with a negative exponent), although the kernel reported it steady; a
    section of no more than one lag cannot be tested and keeps the kernel's verdict."""
    L0 = 40
    x = 1.0 + 0.01 * np.sin(2 * np.pi * np.arange(3 * L0) / L0) + 1e-6 * np.cos(np.arange(3 * L0))
    assert section_period(_pts(x), 1.0, L0, steady_tol=2e-4) == L0
    assert classify(True, 1, L0, -5.0, 1e-3, True, _pts(x), 1.0, 2e-4)[:2] == ("period-1", L0)
    drift = x + 1e-5 * np.arange(3 * L0)
    assert section_period(_pts(drift), 1.0, L0, steady_tol=2e-4) == 0
    assert classify(True, 1, L0, -5.0, 1e-3, True, _pts(drift), 1.0, 2e-4)[:2] == ("not settled", 0)
    assert classify(True, 1, L0, -5.0, 1e-3, True, _pts(drift), 1.0)[:2] == ("period-1", L0)
    assert section_period(_pts(drift[:L0]), 1.0, L0, steady_tol=2e-4) == L0
    # a transient decaying through the section's first lag (5e-4 apart at first, 1e-9 in the
    # last lag) repeats: the latest pairs decide
    decay = x + 5e-4 * np.exp(-np.arange(3 * L0) / 4.0) * np.cos(np.arange(3 * L0))
    assert np.max(np.abs(decay[L0:] - decay[:-L0])) > 2e-4
    assert section_period(_pts(decay), 1.0, L0, steady_tol=2e-4) == L0
    assert classify(True, 1, L0, -5.0, 1e-3, True, _pts(decay), 1.0, 2e-4)[:2] == ("period-1", L0)


def test_quasi_periodic_chaotic_and_not_settled():
    """No repetition (steady False), L0 = 1. A second frequency 0.2371 per mesh period with a zero
    exponent is quasi-periodic; the same with lambda T_m = 0.1 is chaotic, with -0.1 (still
    converging) or without an exponent 'not settled'; a sequence on the forcing's harmonics only
    with a zero exponent is 'not settled' too (nothing shows a second frequency)."""
    qp = _pts(1.0 + 0.01 * np.cos(2 * np.pi * 0.2371 * K))
    label, n, peaks = classify(False, 0, 1, 0.0, 1e-3, True, qp, 1.0)
    assert label == "quasi-periodic" and abs(peaks[0] - 0.2371) < 2.0 / K.size
    assert classify(False, 0, 1, 100.0, 1e-3, True, qp, 1.0)[0] == "chaotic"
    assert classify(False, 0, 1, -100.0, 1e-3, True, qp, 1.0)[0] == "not settled"
    assert classify(False, 0, 1, np.nan, 1e-3, False, qp, 1.0)[0] == "not settled"
    harmonic = _pts(1.0 + 0.01 * np.cos(2 * np.pi * K / 8))
    assert classify(False, 0, 8, 0.0, 1e-3, True, harmonic, 1.0)[0] == "not settled"
