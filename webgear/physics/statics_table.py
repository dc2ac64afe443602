"""The mean mesh stiffness of a design space, tabulated once for ``webgear.physics.statics_batch``.

Inside a space of the located design (``datasets/specs/web_design.toml``) the LTCA sees two
inputs that change (``webgear.physics.mesh.reuse``): the gear body's clamp radius -- the ring's big-end
outer radius, ``stiffness.body_radii_m`` -- and the nominal normal load per half
F = 0.5 T_in / (r_bp cos beta_b) (``stiffness.nominal_normal_load_N``). The mean stiffness k_m of
each half is tabulated on a grid of (clamp radius, ln F) by the model's own call
(``stiffness.mesh_stiffness`` with the options' harmonics, positions and reuse flag) and
interpolated by a bicubic spline (``scipy.interpolate.RectBivariateSpline``, s = 0).

The unloaded TE mean of each half (the static separation besides the timing error) is the mean
of min(e) over the mesh positions, e the initial separations: it depends on the flank
modifications and lead slopes only, not on the bore or the load, so the table keeps it as one
number per half -- and checks at every grid node that it is that number.

Measured on the located design (docs/dynamics.md, tests/unit/test_statics_batch.py): k_m does
not depend on the load in 1000-5200 N (every contact point is active from the lightest load, so
the contact problem is linear and F / (delta - delta_0) constant: equal to 2e-16), and varies
by 5 % over the clamp radii, smoothly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np
from scipy.interpolate import RectBivariateSpline

from .errors import InputError, Problem
from .mesh.geometry import space_span
from .mesh.stiffness import body_radii_m, mesh_stiffness


@dataclass(frozen=True, eq=False)
class MeshStiffnessTable:
    """k_m of both halves on a grid: ``radius_m`` (n_r,) ascending clamp radii, m; ``log_load``
    (n_f,) ascending ln of the normal load per half (N); ``km_N_per_m`` (2, n_r, n_f);
    ``te_mean_m`` (2,) the unloaded TE means, m (``MeshHalf.te_mean_m``)."""

    radius_m: np.ndarray
    log_load: np.ndarray
    km_N_per_m: np.ndarray
    te_mean_m: np.ndarray

    def __post_init__(self) -> None:
        r, f, k = (np.asarray(a, float) for a in (self.radius_m, self.log_load, self.km_N_per_m))
        if r.ndim != 1 or f.ndim != 1 or r.size < 4 or f.size < 4 or k.shape != (2, r.size, f.size):
            raise InputError(Problem("table", f"shapes {r.shape}, {f.shape}, {k.shape}",
                                     "must be radius (n_r >= 4,), log_load (n_f >= 4,), km (2, n_r, n_f)"))
        if not (np.all(np.diff(r) > 0) and np.all(np.diff(f) > 0) and np.all(np.isfinite(k))):
            raise InputError(Problem("table", "<grid>", "must have ascending axes and finite stiffness"))
        splines = tuple(RectBivariateSpline(r, f, k[i], kx=3, ky=3, s=0) for i in range(2))
        object.__setattr__(self, "_splines", splines)

    def inside(self, radius_m: np.ndarray, load_N: np.ndarray) -> np.ndarray:
        """Rows whose clamp radius (m) and load (N) lie in the grid (the spline is not extrapolated)."""
        lf = np.log(np.maximum(load_N, 1e-300))
        return ((radius_m >= self.radius_m[0]) & (radius_m <= self.radius_m[-1])
                & (lf >= self.log_load[0]) & (lf <= self.log_load[-1]))

    def km(self, radius_m: np.ndarray, load_N: np.ndarray) -> np.ndarray:
        """k_m (2, n) of both halves at clamp radii (m) and loads per half (N); NaN outside the grid."""
        r, F = np.broadcast_arrays(np.asarray(radius_m, float), np.asarray(load_N, float))
        ok = self.inside(r, F)
        out = np.full((2,) + r.shape, np.nan)
        lf = np.log(F[ok])
        for i, s in enumerate(self._splines):
            out[i][ok] = s.ev(r[ok], lf)
        return out

    def to_dict(self) -> dict[str, np.ndarray]:
        """The table's nodes and values as arrays (a model file's record)."""
        return {"radius_m": np.array(self.radius_m), "log_load": np.array(self.log_load),
                "km_N_per_m": np.array(self.km_N_per_m), "te_mean_m": np.array(self.te_mean_m)}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> "MeshStiffnessTable":
        """The table of its ``to_dict`` form; a missing key is an ``InputError``."""
        missing = [k for k in ("radius_m", "log_load", "km_N_per_m", "te_mean_m") if k not in d]
        if missing:
            raise InputError([Problem(k, "<missing>", "is a key of a MeshStiffnessTable dict") for k in missing])
        return cls(*(np.asarray(d[k], float) for k in ("radius_m", "log_load", "km_N_per_m", "te_mean_m")))


def direct_km(base: Any, options: Any, radius_m: float, load_N: float) -> tuple[np.ndarray, np.ndarray]:
    """(k_m, unloaded TE mean) of both halves by the LTCA itself, as ``build_model`` calls it for a
    design of ``base``'s gear pair with gear clamp radius ``radius_m`` (m) at ``load_N`` (N per half)."""
    _check_options(options)
    halves = mesh_stiffness(base.gear_pair, base.gear_material, float(load_N),
                            (body_radii_m(base)[0], float(radius_m)), options.n_harmonics, options.mesh_positions,
                            reuse=options.mesh_reuse)
    return (np.array([h.km_N_per_m for h in halves], float), np.array([h.unloaded_te_mean_m for h in halves], float))


def build_table(base: Any, options: Any, radius_m: tuple[float, float], load_N: tuple[float, float],
                n_radius: int = 24, n_load: int = 6) -> MeshStiffnessTable:
    """Tabulate k_m over clamp radii ``radius_m`` (low, high; m) and loads ``load_N`` (low, high; N
    per half), ``n_radius`` x ``n_load`` LTCAs (uniform in radius and in ln load)."""
    r = np.linspace(*radius_m, int(n_radius))
    lf = np.linspace(math.log(load_N[0]), math.log(load_N[1]), int(n_load))
    km = np.empty((2, r.size, lf.size))
    te = None
    for a, rr in enumerate(r):
        for b, ll in enumerate(lf):
            k, t = direct_km(base, options, rr, math.exp(ll))
            km[:, a, b] = k
            if te is None:
                te = t
            elif not np.array_equal(t, te):  # the module docstring's claim, checked where it is used
                raise InputError(Problem("table", f"unloaded TE mean {t} at r = {rr} m, F = {math.exp(ll)} N",
                                         f"must be the same at every node ({te}): it depends on the bore or load"))
    return MeshStiffnessTable(r, lf, km, te)


def space_table(base: Any, options: Any, low: Mapping[str, float], high: Mapping[str, float],
                n_radius: int = 24, n_load: int = 6) -> MeshStiffnessTable:
    """The table spanning a space's bounds (``low``/``high``: the spec's variables, keys of
    ``webgear.physics.ring_batch_columns``; a key left out takes the base's value): clamp radii from the
    smallest ring (d0/2 + h at the smallest aperture and thickness, no cone) up to the gear root
    radius (a ring reaching it is infeasible), loads from the least to the largest input torque."""
    radius_m, load_N = space_span(base, low, high)
    return build_table(base, options, radius_m, load_N, n_radius, n_load)


def _check_options(options: Any) -> None:
    if options.mesh != "ltca" or options.mesh_load_N is not None:
        raise InputError(Problem("options.mesh", options.mesh, "must be 'ltca' at the design's own load "
                                 "(mesh_load_N None) for a mesh stiffness table"))
