"""Motion labels from the Poincare section, the largest Lyapunov exponent and the section's spectrum.

The section is once per mesh period (``docs/dynamics.md``): s_k = (delta_1, delta_2)(t0 + k T_m)
over the verified periodic stretch of a run (``kernel``), scaled by the static mesh deflection.

* ``distinct_points``: the samples clustered greedily with a radius of ``RADIUS`` static
  deflections (max-norm); the count of clusters, every sample kept (no cap).
* ``section_period``: for a motion that the kernel verified to repeat after p forcing periods
  (lag p L0 mesh periods), the smallest n dividing p L0 after which the section samples repeat
  within the same radius: the motion has n section points per period, and that is the count
  (``distinct_poincare_points``) the Response reports for it and what the bifurcation figure
  draws (the samples of the verified stretch, which repeat every n).
* the label counts the motion's period in periods of the forcing, k = lcm(n, L0) / L0
  (``forcing_periods``): "period-1" is a motion synchronous with the forcing (the n = 425
  section points of the reference design at 1000 rpm lie on one closed curve, traced once per
  forcing period), "period-2" a sub-harmonic that needs two forcing periods to repeat, and so
  on. With a single-frequency forcing (L0 = 1, the Kahraman-Singh oscillator) k = n.
* ``section_peaks``: the strongest peaks of the spectrum of delta_1's section sequence, in cycles
  per mesh period (the section aliases every mesh harmonic to 0, so what is left is the slow
  motion: the forcing's sub-harmonics and any frequency of the motion's own).

Labels (``classify``):

* "period-k": the run repeated (steady state: the kernel's test, and every sample of the section
  against the one p L0 earlier within the same ``steady_tol``), k = lcm(n, L0) / L0 forcing periods;
* "chaotic": no repetition and lambda T_m > ``CHAOS_THRESHOLD`` (neighbouring orbits separate
  e-fold within 200 mesh periods; a window's estimate of a stable orbit scatters well below it);
* "quasi-periodic": no repetition, |lambda T_m| <= ``CHAOS_THRESHOLD`` (a torus has a zero largest
  exponent), and a section-spectrum peak off every harmonic of the forcing's fundamental 1/L0,
  resolved by at least ``MIN_FORCING_PERIODS`` forcing periods of samples;
* "not settled": anything else without repetition: no exponent, an exponent clearly negative
  (an attracting orbit not reached yet), or too few forcing periods to resolve a second frequency.
  A mode that decays slower than the threshold (lambda T_m > -0.005) with an off-harmonic frequency
  is indistinguishable from a torus by these tests and is called quasi-periodic.
"""

from __future__ import annotations

import math

import numpy as np

CHAOS_THRESHOLD = 0.005
"""|lambda T_m| below which the largest exponent counts as zero; above it (positive) chaotic."""

RADIUS = 1e-3
"""Cluster and repetition radius of the section samples, in static mesh deflections."""

MIN_FORCING_PERIODS = 4
"""Forcing periods of section samples needed before a second frequency is believed."""

N_PEAKS = 3


def distinct_points(samples: np.ndarray, scale: float, radius: float = RADIUS) -> int:
    """Number of clusters of radius ``radius * scale`` (max-norm) among the finite rows of ``samples``."""
    pts = samples[np.all(np.isfinite(samples), axis=1)] / scale
    centres = np.empty((0, pts.shape[1]))
    for p in pts:
        if not centres.shape[0] or np.min(np.max(np.abs(centres - p), axis=1)) >= radius:
            centres = np.vstack([centres, p])
    return int(centres.shape[0])


def section_period(samples: np.ndarray, scale: float, lag: int, radius: float = RADIUS,
                   steady_tol: float | None = None) -> int:
    """Smallest n dividing ``lag`` for which the samples of every residue class k mod n lie within
    ``radius * scale`` of each other (peak-to-peak of each coordinate, so each class is one cluster
    of ``distinct_points``: a slow drift that moves each sample a little does not pass); needs
    more than n finite rows to test n. When none passes, n = ``lag`` itself: with ``steady_tol``
    each of the section's last ``lag`` samples (all of them after the first ``lag``, when fewer)
    is compared with the one ``lag`` earlier, as the kernel's steady test compares them
    (max |s_k - s_(k - lag)| below ``steady_tol * scale``), and 0 is returned when one pair
    differs by more (the section does not repeat at the kernel's lag); ``lag`` when it repeats or
    when the section holds too few samples to tell (the kernel's own test then stands)."""
    pts = samples[np.all(np.isfinite(samples), axis=1)] / scale
    for n in range(1, lag):
        if lag % n or pts.shape[0] <= n:
            continue
        m = pts.shape[0] // n * n
        cls = pts[:m].reshape(-1, n, pts.shape[1])
        if np.max(np.ptp(cls, axis=0)) < radius:
            return n
    # the latest lag of pairs: a transient still decaying through the window's first samples (the
    # kernel confirms 10 periods, a slow oscillatory decay leaves later pairs a few steady_tol
    # apart: 4.2e-4 at 2e-4 on located, 4818 rpm, 9.7 kW, in a window of two forcing periods)
    # is periodic when it has decayed; a drift or a second frequency is not
    if steady_tol is not None and pts.shape[0] > lag \
            and not np.max(np.abs(pts[lag:] - pts[:-lag])[-lag:]) < steady_tol:
        return 0
    return lag


def forcing_periods(n: int, L0: int) -> int:
    """Forcing periods in one period of a motion whose section repeats every ``n`` mesh periods
    under a forcing of period ``L0`` mesh periods: lcm(n, L0) / L0. The equations are
    L0-periodic, so a periodic motion's true period is a whole number of forcing periods; a
    section that repeats sooner (n dividing L0: a forcing component below the radius) is still
    synchronous with the forcing, period-1."""
    return n // math.gcd(n, L0)


def section_peaks(x: np.ndarray, n_peaks: int = N_PEAKS) -> np.ndarray:
    """Frequencies (cycles per sample) of the ``n_peaks`` strongest local maxima of the
    Hann-windowed amplitude spectrum of the finite values of ``x`` (NaN where fewer)."""
    x = x[np.isfinite(x)]
    out = np.full(n_peaks, np.nan)
    if x.size < 8:
        return out
    a = np.abs(np.fft.rfft((x - x.mean()) * np.hanning(x.size)))
    f = np.fft.rfftfreq(x.size)
    if not a.max() > 0:
        return out
    k = np.nonzero((a[1:-1] > a[:-2]) & (a[1:-1] >= a[2:]) & (a[1:-1] > 1e-3 * a.max()))[0] + 1
    k = k[np.argsort(a[k])[::-1]][:n_peaks]
    out[:k.size] = f[k]
    return out


def off_harmonic(peaks: np.ndarray, L0: int, n_samples: int) -> bool:
    """Whether a peak lies more than two bins (1/n_samples) from every harmonic j / L0, with at
    least ``MIN_FORCING_PERIODS`` forcing periods of samples to resolve them."""
    if n_samples < MIN_FORCING_PERIODS * L0:
        return False
    p = peaks[np.isfinite(peaks)]
    return bool(np.any(np.abs(p * L0 - np.round(p * L0)) / L0 > 2.0 / n_samples))


def classify(steady: bool, lag: int, L0: int, lyapunov_per_s: float, mesh_period_s: float, lyap_done: bool,
             section: np.ndarray, scale: float, steady_tol: float | None = None) -> tuple[str, int, np.ndarray]:
    """(label, n, section peaks) of one run.

    Parameters
    ----------
    steady, lag : whether the kernel found repetition, and after how many forcing periods
    L0 : forcing period, mesh periods
    lyapunov_per_s : largest Lyapunov exponent, 1/s (used when ``lyap_done``)
    mesh_period_s : T_m, s
    section : (k, 2) section samples of delta_1, delta_2, m (NaN rows ignored)
    scale : static mesh deflection, m
    steady_tol : the kernel's steady-state tolerance (fraction of ``scale``); given, a steady run's
        section must itself repeat at the kernel's lag within it (``section_period``), else the run
        is labelled as one without repetition
    """
    peaks = section_peaks(section[:, 0])
    if steady and lag >= 1:
        n = section_period(section, scale, lag * L0, steady_tol=steady_tol)
        if n > 0:
            return f"period-{forcing_periods(n, L0)}", n, peaks
    if lyap_done and np.isfinite(lyapunov_per_s):
        lt = lyapunov_per_s * mesh_period_s
        if lt > CHAOS_THRESHOLD:
            return "chaotic", 0, peaks
        n_s = int(np.sum(np.all(np.isfinite(section), axis=1)))
        if abs(lt) <= CHAOS_THRESHOLD and off_harmonic(peaks, L0, n_s):
            return "quasi-periodic", 0, peaks
    return "not settled", 0, peaks
