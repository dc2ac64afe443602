"""The mesh harmonics of a design space, tabulated once: what a model build needs of the LTCA.

Inside a space of the located design (``datasets/specs/web_design.toml``) the tooth contact
analysis sees two inputs that change (``webgear.physics.statics_table``, ``webgear.physics.mesh.reuse``):
the gear body's clamp radius (the ring's big-end outer radius, ``stiffness.body_radii_m``) and
the nominal normal load per half (``stiffness.nominal_normal_load_N``). ``harmonics_table`` runs the
model's own LTCA (``stiffness.mesh_stiffness`` with the options' harmonics, positions and reuse
flag) on a grid of (clamp radius, ln load) and keeps, for each half,

* the stiffness series k_m, A_n, B_n (N/m): one bicubic spline per coefficient
  (``scipy.interpolate.RectBivariateSpline``, s = 0; FITPACK evaluates every point alone, so a
  row's value does not depend on the rows evaluated with it);
* the unloaded transmission error's series (m): it is min(e) over each mesh position's initial
  separations, set by the flank modifications and lead slopes, never by the bore or the load --
  the table checks at every node that its samples are the same bits, and keeps that one series
  (no interpolation, no error).

``MeshHarmonicsTable.halves(radius, load)`` gives each row two ``TabledHalf`` records, which answer
``stiffness(phi)`` and ``unloaded_te(phi)`` as ``stiffness.MeshStiffness`` does, from the tabled
coefficients. The table applies to a design with the base's contact pair (its teeth, flanks and
lead slopes: ``errors.contact_part()``), gear material and pinion clamp radius, and the options it
was made with (``applies``); anything else needs its own LTCA.

Its error against each row's own LTCA (24 x 6 nodes over the located space's bounds; tested to
5e-7 in ``tests/unit/test_harmonic_build.py``, measured in ``benchmarks/harmonic_batch.py`` on its
176 buildable Sobol' points): the stiffness at the balance's 96 phases within 8.7e-8 of k_m, k_m
within 8.3e-8 relative, the unloaded TE the same bits (``docs/dynamics.md``).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np
from scipy.interpolate import RectBivariateSpline

from ..errors import InputError, Problem
from . import fourier
from .geometry import space_span
from .stiffness import body_radii_m, mesh_stiffness

__all__ = ["MeshHarmonicsTable", "TabledHalf", "harmonics_table", "space_harmonics_table"]


@dataclass(frozen=True, eq=False)
class TabledHalf:
    """One half's mesh from a ``MeshHarmonicsTable``: the stiffness series (N/m) interpolated at
    the row's clamp radius and load, the unloaded TE series (m) of the table, the half's phase
    (fraction of a mesh period), in the names ``stiffness.MeshStiffness`` uses."""

    half: int
    km_N_per_m: float
    A_N_per_m: np.ndarray
    B_N_per_m: np.ndarray
    unloaded_te_mean_m: float
    unloaded_te_A_m: np.ndarray
    unloaded_te_B_m: np.ndarray
    phase: float

    def own_angle(self, phi: np.ndarray | float) -> np.ndarray:
        """This half's own mesh angle at global mesh phase ``phi``: ``phi + 2 pi phase`` (rad)."""
        return np.asarray(phi, dtype=float) + 2.0 * math.pi * self.phase

    def stiffness(self, phi: np.ndarray | float) -> np.ndarray:
        """k at global mesh phase ``phi`` = w_m t (rad), N/m."""
        return fourier.fourier_series_value(self.km_N_per_m, self.A_N_per_m, self.B_N_per_m, self.own_angle(phi))

    def unloaded_te(self, phi: np.ndarray | float) -> np.ndarray:
        """Unloaded (geometric) transmission error at global mesh phase ``phi`` (rad), m."""
        return fourier.fourier_series_value(self.unloaded_te_mean_m, self.unloaded_te_A_m, self.unloaded_te_B_m,
                                            self.own_angle(phi))


@dataclass(frozen=True, eq=False)
class MeshHarmonicsTable:
    """The mesh harmonics on a grid (see the module docstring): ``radius_m`` (n_r,) ascending clamp
    radii, m; ``log_load`` (n_f,) ascending ln of the normal load per half (N); ``coef`` (2, n_r,
    n_f, 1 + 2 n_k): k_m, A_1..n_k, B_1..n_k of each half's stiffness, N/m; ``te`` (2, 1 + 2 n_k):
    each half's unloaded TE mean, A, B, m; ``phase`` (2,); ``key``: what the table was made for
    (the contact pair, gear material, pinion clamp radius, harmonics, positions, reuse)."""

    radius_m: np.ndarray
    log_load: np.ndarray
    coef: np.ndarray
    te: np.ndarray
    phase: tuple[float, float]
    key: tuple

    def __post_init__(self) -> None:
        r, f, c = (np.asarray(a, float) for a in (self.radius_m, self.log_load, self.coef))
        if r.ndim != 1 or f.ndim != 1 or r.size < 4 or f.size < 4 or c.ndim != 4 or c.shape[:3] != (2, r.size, f.size):
            raise InputError(Problem("table", f"shapes {r.shape}, {f.shape}, {c.shape}",
                                     "must be radius (n_r >= 4,), log_load (n_f >= 4,), coef (2, n_r, n_f, 1 + 2 n_k)"))
        splines = tuple(tuple(RectBivariateSpline(r, f, c[i, :, :, j], kx=3, ky=3, s=0) for j in range(c.shape[3]))
                        for i in range(2))
        object.__setattr__(self, "_splines", splines)

    @property
    def n_harmonics(self) -> int:
        """n_k, the harmonics of each series."""
        return (self.coef.shape[3] - 1) // 2

    def applies(self, design: Any, options: Any, geometry: Any = None) -> bool:
        """Whether a design built with ``options`` has this table's LTCA inputs besides the gear's
        clamp radius and the load (``table_key``; ``geometry``: the design's ``helical_geometry``,
        when the caller has it)."""
        return table_key(design, options, geometry) == self.key

    def halves(self, radius_m: np.ndarray, load_N: np.ndarray) -> list[tuple[TabledHalf, TabledHalf] | None]:
        """Both halves of each row at its gear clamp radius (m) and normal load per half (N); None
        for a row outside the grid (the splines are not extrapolated)."""
        r = np.asarray(radius_m, float).reshape(-1)
        F = np.asarray(load_N, float).reshape(-1)
        lf = np.log(np.maximum(F, 1e-300))
        ok = ((r >= self.radius_m[0]) & (r <= self.radius_m[-1]) & (lf >= self.log_load[0])
              & (lf <= self.log_load[-1]) & np.isfinite(r) & np.isfinite(lf))
        idx = np.flatnonzero(ok)
        val = np.array([[s.ev(r[idx], lf[idx]) for s in half] for half in self._splines])  # (2, 1 + 2 n_k, m)
        nk = self.n_harmonics
        te = [(float(t[0]), _readonly(t[1:1 + nk]), _readonly(t[1 + nk:])) for t in self.te]
        out: list[tuple[TabledHalf, TabledHalf] | None] = [None] * r.size
        for m, row in enumerate(idx):
            out[row] = tuple(TabledHalf(i + 1, float(val[i, 0, m]), _readonly(val[i, 1:1 + nk, m]),
                                        _readonly(val[i, 1 + nk:, m]), *te[i], float(self.phase[i]))
                             for i in range(2))
        return out


def _readonly(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


def table_key(design: Any, options: Any, geometry: Any = None) -> tuple:
    """What a design's LTCA depends on besides the gear's clamp radius and the load (``geometry``:
    its pair's ``helical_geometry``, when the caller has it)."""
    pair = design.gear_pair
    return (dataclasses.replace(pair, errors=pair.errors.contact_part()), design.gear_material,
            float(body_radii_m(design, geometry)[0]), int(options.n_harmonics), int(options.mesh_positions),
            bool(options.mesh_reuse))


def _check_options(options: Any) -> None:
    if options.mesh != "ltca" or options.mesh_load_N is not None:
        raise InputError(Problem("options.mesh", options.mesh, "must be 'ltca' at the design's own load "
                                 "(mesh_load_N None) for a mesh harmonics table"))


def harmonics_table(base: Any, options: Any, radius_m: tuple[float, float], load_N: tuple[float, float],
                    n_radius: int = 24, n_load: int = 6) -> MeshHarmonicsTable:
    """Tabulate both halves' mesh harmonics of ``base``'s gear pair over gear clamp radii
    ``radius_m`` (low, high; m) and loads ``load_N`` (low, high; N per half): ``n_radius`` x
    ``n_load`` LTCAs, uniform in radius and in ln load, as ``build_model`` calls the LTCA."""
    _check_options(options)
    r = np.linspace(*radius_m, int(n_radius))
    lf = np.linspace(math.log(load_N[0]), math.log(load_N[1]), int(n_load))
    nk = int(options.n_harmonics)
    coef = np.empty((2, r.size, lf.size, 1 + 2 * nk))
    te, samples, phase = None, None, None
    r_pin = body_radii_m(base)[0]
    for a, rr in enumerate(r):
        for b, ll in enumerate(lf):
            hs = mesh_stiffness(base.gear_pair, base.gear_material, math.exp(ll), (r_pin, float(rr)), nk,
                                options.mesh_positions, reuse=options.mesh_reuse)
            for i, h in enumerate(hs):
                coef[i, a, b] = np.concatenate([[h.km_N_per_m], h.A_N_per_m, h.B_N_per_m])
            u = np.array([h.unloaded_te_m for h in hs])
            if samples is None:
                samples, phase = u, (hs[0].phase, hs[1].phase)
                te = np.array([np.concatenate([[h.unloaded_te_mean_m], h.unloaded_te_A_m, h.unloaded_te_B_m])
                               for h in hs])
            elif not np.array_equal(u, samples):  # the module docstring's claim, checked where it is used
                raise InputError(Problem("table", f"unloaded TE at r = {rr} m, F = {math.exp(ll)} N",
                                         "must be the same at every node: it depends on the bore or load"))
    return MeshHarmonicsTable(r, lf, coef, te, phase, table_key(base, options))


def space_harmonics_table(base: Any, options: Any, low: Mapping[str, float], high: Mapping[str, float],
                          n_radius: int = 24, n_load: int = 6) -> MeshHarmonicsTable:
    """The table spanning a space's bounds (``low``/``high``: the spec's variables; a key left out
    takes the base's value), as ``statics_table.space_table`` spans them: clamp radii from the
    smallest ring (d0/2 + h at the smallest aperture and thickness, no cone) up to the gear root
    radius, loads from the least to the largest input torque."""
    radius_m, load_N = space_span(base, low, high)
    return harmonics_table(base, options, radius_m, load_N, n_radius, n_load)
