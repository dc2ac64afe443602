"""Accuracy and calibration measures of a journal-bearing surrogate.

- Sommerfeld number: relative error ``|S_pred / S - 1|``.
- Attitude angle: absolute error in degrees.
- Each of the 8 coefficients: error divided by the Frobenius norm of its 2x2 matrix at that
  point, ``|K_ij,pred - K_ij| / ||K||`` -- a plain relative error means nothing where a
  coefficient crosses zero, the matrix norm is the scale the dynamics feels.
- Calibration: the fraction of errors inside two predicted standard deviations.

Targets: S and every coefficient within 2 % at the 99th percentile and 5 % at worst,
attitude within 0.5 degree, calibration between 90 % and 99 %.
"""

from __future__ import annotations

from typing import Any

import numpy as np

COEFFS = ["Kxx", "Kxy", "Kyx", "Kyy", "Cxx", "Cxy", "Cyx", "Cyy"]
TARGETS = {"p99": 0.02, "max": 0.05, "attitude_deg": 0.5, "coverage": (0.90, 0.99)}


def bearing_errors(pred: dict[str, np.ndarray], truth: Any) -> dict[str, np.ndarray]:
    """Per-point error of each output (the measure of the module docstring)."""
    out = {"sommerfeld": np.abs(pred["sommerfeld"] / np.asarray(truth["sommerfeld"], float) - 1.0),
           "attitude_deg": np.degrees(np.abs(pred["attitude_rad"] - np.asarray(truth["attitude_rad"], float)))}
    for g in "KC":
        cols = [c for c in COEFFS if c[0] == g]
        T = np.column_stack([np.asarray(truth[c], float) for c in cols])
        norm = np.linalg.norm(T, axis=1)
        for j, c in enumerate(cols):
            out[c] = np.abs(pred[c] - T[:, j]) / norm
    return out


def coverage(pred: dict[str, np.ndarray], std: dict[str, np.ndarray], truth: Any) -> dict[str, float]:
    """Fraction of points with ``|pred - truth| <= 2 std``, per output and over all."""
    out = {}
    hits = []
    for k in ["sommerfeld", "attitude_rad", *COEFFS]:
        h = np.abs(pred[k] - np.asarray(truth[k], float)) <= 2.0 * std[k]
        out[k] = float(h.mean())
        hits.append(h)
    out["all"] = float(np.concatenate(hits).mean())
    return out


def summarise(errors: dict[str, np.ndarray]) -> dict[str, dict[str, float]]:
    """99th percentile and worst of each error, and whether it meets the targets."""
    out = {}
    for k, e in errors.items():
        p99, worst = float(np.percentile(e, 99)), float(np.max(e))
        if k == "attitude_deg":
            ok = worst <= TARGETS["attitude_deg"]
        else:
            ok = p99 <= TARGETS["p99"] and worst <= TARGETS["max"]
        out[k] = {"p99": p99, "max": worst, "mean": float(np.mean(e)), "meets_target": bool(ok)}
    return out
