"""Fourier series of a periodic curve sampled at P equally spaced points (seed Eq. 14).

    f(phi) = f_m + sum_{i=1..n} (A_i cos(i phi) + B_i sin(i phi)),   phi in [0, 2 pi) per period

The coefficients are the exact Fourier coefficients of the periodic cubic-spline interpolant
of the samples, so any number of harmonics is defined, also n > P/2 (the seed's n_k = 50 from a
64-position sweep): with Y_k the discrete Fourier transform of the samples divided by P,

    c_k = Y_{k mod P} sinc^4(pi k / P) * 3 / (2 + cos(2 pi k / P))

(the cardinal cubic B-spline: its transform sinc^4 over the sampled B-spline's symbol
(2 + cos) / 3). f_m = Y_0 is the sample mean exactly; A_i = 2 Re c_i, B_i = -2 Im c_i.
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError, Problem


def spline_fourier(samples: np.ndarray, n_harmonics: int) -> tuple[float, np.ndarray, np.ndarray]:
    """(mean, A, B) of the periodic cubic spline through ``samples`` (taken at phi = 2 pi m / P)."""
    y = np.asarray(samples, dtype=float)
    if y.ndim != 1 or y.size < 4 or not np.all(np.isfinite(y)):
        raise InputError(Problem("samples", f"shape {y.shape}", "must be at least 4 finite values of one period"))
    if isinstance(n_harmonics, bool) or int(n_harmonics) != n_harmonics or n_harmonics < 1:
        raise InputError(Problem("n_harmonics", n_harmonics, "must be an integer >= 1"))
    P = y.size
    Y = np.fft.fft(y) / P
    k = np.arange(1, int(n_harmonics) + 1)
    x = np.pi * k / P
    phi = (np.sin(x) / x) ** 4 * 3.0 / (2.0 + np.cos(2.0 * x))
    c = Y[k % P] * phi
    return float(Y[0].real), 2.0 * c.real, -2.0 * c.imag


def fourier_series_value(mean: float, A: np.ndarray, B: np.ndarray, phi: np.ndarray | float,
                         chunk: int = 65536) -> np.ndarray:
    """The series at phase ``phi`` (rad; any shape), evaluated in chunks to bound memory."""
    phi = np.asarray(phi, dtype=float)
    flat = phi.reshape(-1)
    out = np.empty(flat.size)
    i = np.arange(1, len(A) + 1)
    for a in range(0, flat.size, chunk):
        arg = np.outer(flat[a:a + chunk], i)
        out[a:a + chunk] = mean + np.cos(arg) @ A + np.sin(arg) @ B
    return out.reshape(phi.shape)


def rms_error(samples: np.ndarray, mean: float, A: np.ndarray, B: np.ndarray) -> float:
    """RMS of (series - samples) at the sample points, relative to the mean of the samples."""
    y = np.asarray(samples, dtype=float)
    phi = 2.0 * np.pi * np.arange(y.size) / y.size
    scale = abs(float(np.mean(y))) or float(np.max(np.abs(y))) or 1.0
    return float(np.sqrt(np.mean((fourier_series_value(mean, A, B, phi) - y) ** 2)) / scale)
