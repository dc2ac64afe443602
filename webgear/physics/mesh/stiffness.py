"""Mesh stiffness and transmission error of both halves as Fourier series (seed Eq. 13-14).

``mesh_excitation(design)`` runs the LTCA of each half over one mesh period at the design's
nominal normal mesh force per half, F_n = T_half / (r_b1 cos(beta_b)), and fits

    k(phi) = k_m + sum_i (A_i cos(i phi) + B_i sin(i phi)),   phi = w_m t,  w_m = 2 pi n_in z_1 / 60

and the same for the loaded transmission error. Everything is along the normal line of action
(where the dynamics' mesh spring acts); N/m and m.

Mesh phase. Each half's curves are sampled over its own mesh position tau in [0, 1) (see
``geometry``); tau = 0 when a contact line passes through the start of active contact at the
apex end of that half. Half 2 is the mirror image of half 1 about the groove plane (opposite
hand), so in its own mirrored coordinates it has the same contact pattern and, for equal lead
slopes, the same curves. Its teeth are turned by ``stagger_deg`` (positive in the pinion's
direction of rotation) relative to half 1, which advances its contact lines by r_b1 times that
angle along the line of action:

    phase = (stagger_deg / (360 / z_1)) mod 1,     tau_2 = tau_1 + phase,

so a stagger of one base pitch of pinion rotation, 360 / z_1 deg, is one full mesh period.
``stiffness(phi)`` and ``te(phi)`` take the global mesh phase phi = w_m t (that of half 1, tau_1 =
phi / 2 pi) and evaluate this half's series at its own position tau = phi / 2 pi + phase. The
stored coefficients ``A``/``B`` are in the half's own phase. The halves differ only in this
phase and in their lead slope (``[gear_pair.errors]`` ``lead_slope_m`` / ``lead_slope_half2_m``);
the timing error and the runouts are rigid offsets of a whole half added by the dynamics.

Results are cached per (gear pair, material, body radii, load, settings, harmonics,
positions): repeated dynamics runs of the same design reuse them. The arrays are read-only.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from ..design import Design, GearPair
from ..dynamics.settings import MAXIMA
from ..limits import MAX_UNIT_LOAD_N_PER_MM2
from ..errors import InputError, Problem
from ..materials import Material
from . import fourier
from .geometry import HelicalGeometry, helical_geometry
from .iso6336 import IsoStiffness, iso6336_stiffness
from .ltca import LtcaSweep, MeshModel, MeshSettings


@dataclass(frozen=True, eq=False)
class MeshStiffness:
    """Mesh stiffness and loaded transmission error of one half (normal line of action)."""

    half: int
    km_N_per_m: float                 # mean stiffness = the mean of the samples
    A_N_per_m: np.ndarray             # (n_k,) cosine coefficients, own phase
    B_N_per_m: np.ndarray             # (n_k,) sine coefficients, own phase
    te_mean_m: float                  # mean loaded static transmission error, m
    te_A_m: np.ndarray
    te_B_m: np.ndarray
    unloaded_te_mean_m: float         # unloaded (geometric) TE delta_0 = min e: the displacement
    unloaded_te_A_m: np.ndarray       # excitation of a mesh force k(t) (delta - delta_0(t)), m
    unloaded_te_B_m: np.ndarray
    phase: float                      # tau of this half minus tau of half 1, fraction of a mesh period
    fourier_rms_error: float          # RMS(series - samples) / k_m at the samples
    te_fourier_rms_error: float       # RMS(series - samples) / te_mean at the samples
    position: np.ndarray              # (P,) own mesh positions tau of the samples
    stiffness_N_per_m: np.ndarray     # (P,) Eq. 13 stiffness samples
    te_m: np.ndarray                  # (P,) loaded transmission error samples, m
    unloaded_te_m: np.ndarray         # (P,) unloaded (geometric) transmission error samples, m
    load_per_point_N: np.ndarray      # (P, lines, slices) contact force of every point, N
    contact_length_m: np.ndarray      # (P,) total contact-line length, m
    load_N: float                     # normal load of the half, N
    iso6336_N_per_m: float            # ISO 6336-1 c_gamma_alpha b converted to the normal line
    iso6336_transverse_N_per_m: float  # ISO 6336-1 c_gamma_alpha b as the standard defines it
    residual: float                   # largest KKT residual of the contact solutions

    @property
    def n_harmonics(self) -> int:
        """The number of harmonics of the stiffness's Fourier series."""
        return int(self.A_N_per_m.size)

    @property
    def peak_to_peak_ratio(self) -> float:
        """(max - min) / mean of the sampled stiffness."""
        k = self.stiffness_N_per_m
        return float((k.max() - k.min()) / k.mean())

    def own_angle(self, phi: np.ndarray | float) -> np.ndarray:
        """This half's own mesh angle at global mesh phase ``phi``: ``phi + 2 pi phase`` (rad)."""
        return np.asarray(phi, dtype=float) + 2.0 * math.pi * self.phase

    def stiffness(self, phi: np.ndarray | float) -> np.ndarray:
        """k at global mesh phase ``phi`` = w_m t (rad), N/m."""
        return fourier.fourier_series_value(self.km_N_per_m, self.A_N_per_m, self.B_N_per_m, self.own_angle(phi))

    def te(self, phi: np.ndarray | float) -> np.ndarray:
        """Loaded static transmission error at global mesh phase ``phi`` (rad), m."""
        return fourier.fourier_series_value(self.te_mean_m, self.te_A_m, self.te_B_m, self.own_angle(phi))

    def unloaded_te(self, phi: np.ndarray | float) -> np.ndarray:
        """Unloaded (geometric) transmission error at global mesh phase ``phi`` (rad), m.

        With k(t) of Eq. 13, the mesh force k(t) (delta - unloaded_te(t)) equals the load at the
        static solution delta = te(t)."""
        return fourier.fourier_series_value(self.unloaded_te_mean_m, self.unloaded_te_A_m, self.unloaded_te_B_m,
                                self.own_angle(phi))


@dataclass(frozen=True, eq=False)
class HerringboneMesh:
    """Both halves' mesh excitation of a design."""

    halves: tuple[MeshStiffness, MeshStiffness]
    mesh_frequency_rad_per_s: float   # w_m = 2 pi n_in z_1 / 60
    geometry: HelicalGeometry
    iso6336: IsoStiffness
    settings: MeshSettings = field(default_factory=MeshSettings)


def stagger_phase(stagger_deg: float, teeth_pinion: int) -> float:
    """Mesh-cycle fraction of half 2 relative to half 1: (stagger / (360 / z_1)) mod 1."""
    return float((stagger_deg * teeth_pinion / 360.0) % 1.0)


def nominal_normal_load_N(design: Design, geometry: HelicalGeometry | None = None) -> float:
    """T_half / (r_b1 cos(beta_b)): the design's normal mesh force per half, N (``geometry``: the
    pair's ``helical_geometry``, when the caller has it)."""
    from ..summary import design_torques
    g = helical_geometry(design.gear_pair) if geometry is None else geometry
    torque = design_torques(design)["pinion_half_torque_Nm"]
    return torque / (g.base_radius_pinion_m * math.cos(g.base_helix_angle_rad))


def line_load_N_per_mm(pair: GearPair, load_N: float) -> float:
    """F_t / b of ISO 6336 (K_A = 1) for a normal load per half: F_t = F_n cos(alpha_n) cos(beta)."""
    ft = load_N * math.cos(pair.normal_pressure_angle_rad) * math.cos(pair.helix_angle_rad)
    return ft / (pair.face_width_m * 1e3)


def body_radii_m(design: Design, geometry: HelicalGeometry | None = None) -> tuple[float, float]:
    """Clamp radii of the fillet-foundation model: the pinion half's journal radius (its shaft
    seat) and the gear rim's bore, which sits on the elastic ring (the ring's big-end outer
    radius). The ring and shafts are separate springs of the dynamics. ``geometry`` as for
    ``nominal_normal_load_N``."""
    g = helical_geometry(design.gear_pair) if geometry is None else geometry
    r1, r2 = 0.5 * design.bearing.journal.diameter_m, 0.5 * design.ring.outer_diameter_m
    problems = [Problem(key, value, f"must be < the {name} root diameter {root * 1e3:.4f} mm: the mesh model "
                        f"clamps the {name} body there (fillet foundation)", "m")
                for key, value, r, root, name in (
                    ("bearing.journal.diameter_m", 2 * r1, r1, g.root_diameter_pinion_m, "pinion"),
                    ("ring.thickness_m", design.ring.thickness_m, r2, g.root_diameter_gear_m, "gear"))
                if not 2 * r < root]
    if problems:
        raise InputError(problems)
    return r1, r2


def _readonly(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


def _record(half: int, sw: LtcaSweep, n_harmonics: int, phase: float, iso: IsoStiffness) -> MeshStiffness:
    km, A, B = fourier.spline_fourier(sw.stiffness_N_per_m, n_harmonics)
    tm, tA, tB = fourier.spline_fourier(sw.approach_m, n_harmonics)
    um, uA, uB = fourier.spline_fourier(sw.unloaded_te_m, n_harmonics)
    return MeshStiffness(
        half=half, km_N_per_m=km, A_N_per_m=_readonly(A), B_N_per_m=_readonly(B), te_mean_m=tm,
        te_A_m=_readonly(tA), te_B_m=_readonly(tB), unloaded_te_mean_m=um, unloaded_te_A_m=_readonly(uA),
        unloaded_te_B_m=_readonly(uB), phase=phase,
        fourier_rms_error=fourier.rms_error(sw.stiffness_N_per_m, km, A, B),
        te_fourier_rms_error=fourier.rms_error(sw.approach_m, tm, tA, tB),
        position=_readonly(sw.tau), stiffness_N_per_m=_readonly(sw.stiffness_N_per_m), te_m=_readonly(sw.approach_m),
        unloaded_te_m=_readonly(sw.unloaded_te_m), load_per_point_N=_readonly(sw.load_N),
        contact_length_m=_readonly(sw.contact_length_m), load_N=sw.load, iso6336_N_per_m=iso.mesh_normal_N_per_m,
        iso6336_transverse_N_per_m=iso.mesh_transverse_N_per_m, residual=sw.residual)


@lru_cache(maxsize=64)
def _halves(pair, material: Material, radii: tuple[float, float], load_N: float, settings: MeshSettings,
            n_harmonics: int, positions: int, reuse: bool, g: HelicalGeometry) -> tuple[MeshStiffness, MeshStiffness]:
    # g (the pair's geometry, a function of the pair) is in the key only because it is handed in
    iso = iso6336_stiffness(pair, line_load_N_per_mm(pair, load_N), geometry=g)
    phase = stagger_phase(pair.stagger_deg, pair.teeth_pinion)
    errs = pair.errors
    if reuse:  # the same sweep from the bore- and load-independent parts kept per process
        from .reuse import contact_basis, reused_sweep

        def sweep(half: int) -> LtcaSweep:
            return reused_sweep(contact_basis(pair, material, radii[0], settings, positions, half, g),
                                radii[1], load_N, half)
    else:
        model = MeshModel(pair, material, *radii, settings=settings, geometry=g)

        def sweep(half: int) -> LtcaSweep:
            return model.sweep(positions, load_N, half=half)
    sw1 = sweep(1)
    # the mirrored half is the same model; only a different lead slope changes its curves
    sw2 = sw1 if errs.lead_slope_half2_m == errs.lead_slope_m else sweep(2)
    return _record(1, sw1, n_harmonics, 0.0, iso), _record(2, sw2, n_harmonics, phase, iso)


MAX_POSITIONS, _POSITIONS_WHY = MAXIMA["mesh_positions"]
MAX_HARMONICS, _HARMONICS_WHY = MAXIMA["n_harmonics"]


def max_normal_load_N(pair: GearPair) -> float:
    """The normal mesh force per half at the unit-load limit of ``webgear.physics.limits``:
    F_n = U b m_n / (cos alpha_n cos beta)."""
    from ..limits import MAX_UNIT_LOAD_N_PER_MM2
    return (MAX_UNIT_LOAD_N_PER_MM2 * 1e6 * pair.face_width_m * pair.normal_module_m
            / (math.cos(pair.normal_pressure_angle_rad) * math.cos(pair.helix_angle_rad)))


def mesh_stiffness(pair: GearPair, material: Material, load_N: float, body_radii: tuple[float, float],
                   n_harmonics: int = 50, positions: int = 64, settings: MeshSettings = MeshSettings(),
                   reuse: bool = False, geometry: HelicalGeometry | None = None) -> tuple[MeshStiffness, MeshStiffness]:
    """Both halves of a gear pair (``GearPair``) at normal load ``load_N`` (N per half).

    ``body_radii`` are the fillet-foundation clamp radii of pinion and gear (m). ``reuse``: solve
    from the parts of the LTCA that neither the gear bore nor the load changes, kept per process
    (``webgear.physics.mesh.reuse``: the same result to round-off, about 4x faster for the next bore or load).
    ``geometry``: ``helical_geometry(pair)`` when the caller has it (a model build does).
    """
    if not (isinstance(load_N, (int, float)) and math.isfinite(load_N) and load_N > 0):
        raise InputError(Problem("load_N", load_N, "must be a finite normal load per half > 0", "N"))
    max_load = max_normal_load_N(pair)
    if load_N > max_load:
        raise InputError(Problem("load_N", load_N, f"must be <= {max_load:.6g} for these teeth: a unit load F_t / (b m_n) "
                                 f"above {MAX_UNIT_LOAD_N_PER_MM2:g} N/mm^2 is a root stress above any gear steel's "
                                 "strength (docs/dynamics.md, 'Operating range')", "N"))
    if isinstance(positions, bool) or int(positions) != positions or not 8 <= positions <= MAX_POSITIONS:
        raise InputError(Problem("positions", positions, f"must be an integer in [8, {MAX_POSITIONS}] (mesh positions "
                                 f"per period; {_POSITIONS_WHY})"))
    if isinstance(n_harmonics, bool) or int(n_harmonics) != n_harmonics or not 1 <= n_harmonics <= MAX_HARMONICS:
        raise InputError(Problem("n_harmonics", n_harmonics, f"must be an integer in [1, {MAX_HARMONICS}] "
                                 f"({_HARMONICS_WHY})"))
    # the timing error and the runouts do not change the contact pattern (a rigid offset of a
    # half's flank): they are left out of the cache key, so they do not repeat the LTCA
    pair = dataclasses.replace(pair, errors=pair.errors.contact_part())
    if not isinstance(reuse, bool):
        raise InputError(Problem("reuse", reuse, "must be true or false"))
    g = helical_geometry(pair) if geometry is None else geometry  # the errors do not enter the geometry
    return _halves(pair, material, tuple(float(r) for r in body_radii), float(load_N), settings,
                   int(n_harmonics), int(positions), reuse, g)


def mesh_excitation(design: Design, n_harmonics: int = 50, positions: int = 64, load_N: float | None = None,
                    settings: MeshSettings = MeshSettings(), reuse: bool = False,
                    geometry: HelicalGeometry | None = None) -> HerringboneMesh:
    """Mesh stiffness and transmission error of both halves of ``design`` (cached).

    Parameters
    ----------
    design : Design
    n_harmonics : int
        n_k, harmonics of the mesh frequency in each series (seed: 50).
    positions : int
        Mesh positions of the LTCA sweep over one period.
    load_N : float, optional
        Normal mesh force per half, N; default the design's nominal ``nominal_normal_load_N``.
    settings : MeshSettings
    reuse : bool
        Keep the bore- and load-independent parts of the LTCA per process (``webgear.physics.mesh.reuse``):
        for many designs that differ in rim bore and load; the same result to round-off.
    geometry : HelicalGeometry, optional
        ``helical_geometry(design.gear_pair)`` when the caller has it (a model build does).
    """
    pair = design.gear_pair
    g = helical_geometry(pair) if geometry is None else geometry
    load = nominal_normal_load_N(design, g) if load_N is None else load_N
    halves = mesh_stiffness(pair, design.gear_material, load, body_radii_m(design, g), n_harmonics, positions, settings,
                            reuse, g)
    w_m = 2.0 * math.pi * design.operating.speed_rpm * pair.teeth_pinion / 60.0
    iso = iso6336_stiffness(pair, line_load_N_per_mm(pair, load), geometry=g)
    return HerringboneMesh(halves=halves, mesh_frequency_rad_per_s=w_m, geometry=g, iso6336=iso, settings=settings)
