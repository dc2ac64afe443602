"""Involute helical gear geometry of one half of the herringbone pair (ISO 21771 notation).

Both halves are identical apart from the hand of the helix (beta_2 = -beta_1), so one
``HelicalGeometry`` describes either. Lengths in m, angles in rad.

Relations (ISO 21771:2007):
    tan(alpha_t) = tan(alpha_n) / cos(beta)              transverse pressure angle
    tan(beta_b)  = tan(beta) cos(alpha_t)                base helix angle
    d = z m_n / cos(beta),  d_b = d cos(alpha_t)         reference and base diameters
    inv(alpha_wt) = inv(alpha_t) + 2 tan(alpha_n) (x1 + x2) / (z1 + z2)
    a_w = (d1 + d2)/2 * cos(alpha_t) / cos(alpha_wt)     working centre distance
    d_a = d + 2 m_n (h_a* + x),  d_f = d - 2 m_n (h_f* - x)
    eps_alpha = (sqrt(r_a1^2 - r_b1^2) + sqrt(r_a2^2 - r_b2^2) - a_w sin(alpha_wt)) / p_bt
    eps_beta  = b sin(beta) / (pi m_n)
Tip diameters are not shortened for profile-shifted pairs (tip-shortening k = 0).

Plane of action (the plane tangent to both base cylinders): ``s`` runs along the transverse
line of action from the start of active contact A (the gear tip) to its end E (the pinion
tip), 0 <= s <= g_alpha; ``zeta`` runs across the face from the apex end of the half (the
groove side, where the two halves' teeth meet) to its outer end, 0 <= zeta <= b. The contact
lines are straight, inclined at the base helix angle to the axis, one transverse base pitch
apart:

    s_j(zeta) = (tau + j) p_bt - zeta tan(beta_b),      j = 0, 1, 2, ...

with ``tau`` in [0, 1) the mesh position (fraction of a mesh period; tau = 0 when a contact
line passes through A at the apex end). Both halves are described in their own (mirrored)
coordinates, so the same functions serve either hand.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Mapping

import numpy as np
from scipy.optimize import brentq

from ..errors import Problem

if TYPE_CHECKING:
    from ..design import GearPair


def involute(alpha: float) -> float:
    """inv(alpha) = tan(alpha) - alpha."""
    return math.tan(alpha) - alpha


def inverse_involute(value: float) -> float:
    """The pressure angle whose involute function is ``value`` (rad)."""
    return brentq(lambda a: involute(a) - value, 1e-9, math.radians(89.0), xtol=1e-15, rtol=1e-15)


@dataclass(frozen=True)
class HelicalGeometry:
    """Derived geometry of one helical half. Lengths m, angles rad."""

    normal_module_m: float
    transverse_module_m: float
    teeth_pinion: int
    teeth_gear: int
    helix_angle_rad: float
    normal_pressure_angle_rad: float
    transverse_pressure_angle_rad: float
    working_pressure_angle_rad: float
    base_helix_angle_rad: float
    reference_diameter_pinion_m: float
    reference_diameter_gear_m: float
    base_diameter_pinion_m: float
    base_diameter_gear_m: float
    tip_diameter_pinion_m: float
    tip_diameter_gear_m: float
    root_diameter_pinion_m: float
    root_diameter_gear_m: float
    centre_distance_m: float
    face_width_m: float
    transverse_base_pitch_m: float
    path_of_contact_m: float
    contact_ratio_transverse: float
    contact_ratio_overlap: float

    @property
    def contact_ratio_total(self) -> float:
        """Total contact ratio: transverse plus overlap."""
        return self.contact_ratio_transverse + self.contact_ratio_overlap

    @property
    def base_radius_pinion_m(self) -> float:
        """Pinion base radius, m."""
        return 0.5 * self.base_diameter_pinion_m

    @property
    def base_radius_gear_m(self) -> float:
        """Gear base radius, m."""
        return 0.5 * self.base_diameter_gear_m

    def as_dict(self) -> dict[str, float]:
        """Every field and the total contact ratio, SI."""
        d = {k: getattr(self, k) for k in self.__dataclass_fields__}
        d["contact_ratio_total"] = self.contact_ratio_total
        return d


GEOMETRIC_FIELDS = ("normal_module_m", "teeth_pinion", "teeth_gear", "helix_angle_deg", "normal_pressure_angle_deg",
                    "profile_shift_pinion", "profile_shift_gear", "addendum_coef", "dedendum_coef", "face_width_m")
"""The ``GearPair`` fields ``helical_geometry`` reads (not its material, errors or finish)."""


def same_geometry(a: GearPair, b: GearPair) -> bool:
    """Whether two gear pairs have the same ``helical_geometry`` (equal in every ``GEOMETRIC_FIELDS``)."""
    return a is b or all(getattr(a, k) == getattr(b, k) for k in GEOMETRIC_FIELDS)


def helical_geometry(pair: GearPair) -> HelicalGeometry:
    """Geometry of one half from a ``GearPair`` (only its ``GEOMETRIC_FIELDS`` are used)."""
    mn = pair.normal_module_m
    z1, z2 = pair.teeth_pinion, pair.teeth_gear
    beta = math.radians(pair.helix_angle_deg)
    an = math.radians(pair.normal_pressure_angle_deg)
    x1, x2 = pair.profile_shift_pinion, pair.profile_shift_gear
    at = math.atan(math.tan(an) / math.cos(beta))
    bb = math.atan(math.tan(beta) * math.cos(at))
    mt = mn / math.cos(beta)
    d1, d2 = z1 * mt, z2 * mt
    db1, db2 = d1 * math.cos(at), d2 * math.cos(at)
    inv_wt = involute(at) + 2.0 * math.tan(an) * (x1 + x2) / (z1 + z2)
    awt = at if x1 + x2 == 0 else inverse_involute(inv_wt)
    a = 0.5 * (d1 + d2) * math.cos(at) / math.cos(awt)
    da1 = d1 + 2 * mn * (pair.addendum_coef + x1)
    da2 = d2 + 2 * mn * (pair.addendum_coef + x2)
    df1 = d1 - 2 * mn * (pair.dedendum_coef - x1)
    df2 = d2 - 2 * mn * (pair.dedendum_coef - x2)
    pbt = math.pi * mt * math.cos(at)
    ga = (math.sqrt(max(0.0, (da1 / 2) ** 2 - (db1 / 2) ** 2))
          + math.sqrt(max(0.0, (da2 / 2) ** 2 - (db2 / 2) ** 2)) - a * math.sin(awt))
    return HelicalGeometry(
        normal_module_m=mn, transverse_module_m=mt, teeth_pinion=z1, teeth_gear=z2,
        helix_angle_rad=beta, normal_pressure_angle_rad=an, transverse_pressure_angle_rad=at,
        working_pressure_angle_rad=awt, base_helix_angle_rad=bb,
        reference_diameter_pinion_m=d1, reference_diameter_gear_m=d2,
        base_diameter_pinion_m=db1, base_diameter_gear_m=db2,
        tip_diameter_pinion_m=da1, tip_diameter_gear_m=da2,
        root_diameter_pinion_m=df1, root_diameter_gear_m=df2,
        centre_distance_m=a, face_width_m=pair.face_width_m, transverse_base_pitch_m=pbt,
        path_of_contact_m=ga, contact_ratio_transverse=ga / pbt,
        contact_ratio_overlap=pair.face_width_m * math.sin(beta) / (math.pi * mn),
    )


@dataclass(frozen=True)
class PlaneOfAction:
    """The contact zone of one half in its plane of action (lengths m).

    ``start_m`` is T1A, the distance from the pinion's base-circle tangency T1 to the start of
    active contact A; ``line_m`` is T1T2 = a_w sin(alpha_wt).
    """

    length_m: float
    face_width_m: float
    base_pitch_m: float
    tan_base_helix: float
    start_m: float
    line_m: float
    base_radius_pinion_m: float
    base_radius_gear_m: float

    @property
    def overlap_shift_m(self) -> float:
        """b tan(beta_b) = eps_beta p_bt: how far along s a contact line runs across the face."""
        return self.face_width_m * self.tan_base_helix

    @property
    def lines(self) -> int:
        """Number of contact-line indices j that can touch the zone for tau in [0, 1)."""
        return int(math.floor((self.length_m + self.overlap_shift_m) / self.base_pitch_m)) + 1

    @property
    def pitch_point_m(self) -> float:
        """s of the pitch point C."""
        return self.base_radius_pinion_m * (self.line_m / (self.base_radius_pinion_m + self.base_radius_gear_m)) \
            - self.start_m

    def radii_m(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Pinion and gear radii of the contact point at ``s`` (m)."""
        rho1 = self.start_m + np.asarray(s, dtype=float)
        return (np.sqrt(self.base_radius_pinion_m ** 2 + rho1 ** 2),
                np.sqrt(self.base_radius_gear_m ** 2 + (self.line_m - rho1) ** 2))

    def segments(self, tau: float | np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Axial extent [zeta0, zeta1] of each contact line j = 0..lines-1 inside the zone.

        Returns two arrays of shape ``(..., lines)`` (m); zeta1 <= zeta0 means line j is not
        in contact at that position.
        """
        tau = np.asarray(tau, dtype=float)[..., None]
        c = (tau + np.arange(self.lines)) * self.base_pitch_m
        t = self.tan_base_helix
        return (np.clip((c - self.length_m) / t, 0.0, self.face_width_m),
                np.clip(c / t, 0.0, self.face_width_m))

    def contact_length_m(self, tau: float | np.ndarray) -> np.ndarray:
        """Total length of the contact lines at mesh position ``tau`` (m), exact."""
        z0, z1 = self.segments(tau)
        cos_bb = 1.0 / math.sqrt(1.0 + self.tan_base_helix ** 2)
        return np.maximum(z1 - z0, 0.0).sum(axis=-1) / cos_bb


def plane_of_action(g: HelicalGeometry) -> PlaneOfAction:
    """The plane of action of one half (see the module docstring for the coordinates)."""
    ra2, rb1, rb2 = g.tip_diameter_gear_m / 2, g.base_radius_pinion_m, g.base_radius_gear_m
    line = g.centre_distance_m * math.sin(g.working_pressure_angle_rad)
    return PlaneOfAction(length_m=g.path_of_contact_m, face_width_m=g.face_width_m,
                         base_pitch_m=g.transverse_base_pitch_m, tan_base_helix=math.tan(g.base_helix_angle_rad),
                         start_m=line - math.sqrt(ra2 ** 2 - rb2 ** 2), line_m=line,
                         base_radius_pinion_m=rb1, base_radius_gear_m=rb2)


def rigid_fluctuation(eps_alpha: float, eps_beta: float) -> float:
    """Peak-to-peak / mean of the total contact-line length (rigid-tooth limit):
    min(f_a, 1 - f_a, f_b, 1 - f_b) / (eps_alpha eps_beta), f the fractional parts."""
    fa, fb = eps_alpha % 1.0, eps_beta % 1.0
    return min(fa, 1 - fa, fb, 1 - fb) / (eps_alpha * eps_beta)


def tip_land_m(g: HelicalGeometry, which: str, x: float) -> float:
    """Transverse tooth thickness at the tip circle of the pinion or gear (m)."""
    z = g.teeth_pinion if which == "pinion" else g.teeth_gear
    da = g.tip_diameter_pinion_m if which == "pinion" else g.tip_diameter_gear_m
    at = g.transverse_pressure_angle_rad
    d = z * g.transverse_module_m
    aat = math.acos(min(1.0, d * math.cos(at) / da))
    st = g.transverse_module_m * (math.pi / 2 + 2 * x * math.tan(g.normal_pressure_angle_rad))
    return da * (st / d + involute(at) - involute(aat))


def modification_problems(pair: GearPair, prefix: str = "gear_pair",
                          geometry: HelicalGeometry | None = None) -> list[Problem]:
    """Flank modifications and lead slopes larger than the tooth or the flank they are cut on
    (``geometry``: ``helical_geometry(pair)`` when the caller has it)."""
    g = helical_geometry(pair) if geometry is None else geometry
    m = pair.modifications
    out: list[Problem] = []
    key = f"{prefix}.modifications"
    if (m.tip_relief_m > 0) != (m.tip_relief_length_m > 0):
        out.append(Problem(f"{key}.tip_relief_length_m", m.tip_relief_length_m,
                           "tip relief needs both an amount and a length > 0 (or neither)", "m"))
    if m.tip_relief_length_m > g.path_of_contact_m:
        out.append(Problem(f"{key}.tip_relief_length_m", m.tip_relief_length_m,
                           f"is longer than the path of contact g_alpha = {g.path_of_contact_m * 1e3:.4f} mm", "m"))
    # Material removed normal to the flank cannot exceed half the thinnest tip land: beyond
    # that the relieved or crowned flank would cut through the tooth.
    lands = []
    for name, x, da, z in (("pinion", pair.profile_shift_pinion, g.tip_diameter_pinion_m, g.teeth_pinion),
                           ("gear", pair.profile_shift_gear, g.tip_diameter_gear_m, g.teeth_gear)):
        beta_a = math.atan(math.tan(g.helix_angle_rad) * da / (z * g.transverse_module_m))
        lands.append(tip_land_m(g, name, x) * math.cos(beta_a))
    limit = 0.5 * min(lands)
    for section, obj, name in (("modifications", m, "tip_relief_m"), ("modifications", m, "crowning_m"),
                               ("errors", pair.errors, "lead_slope_m"), ("errors", pair.errors, "lead_slope_half2_m")):
        v = getattr(obj, name)
        if abs(v) >= limit:
            out.append(Problem(f"{prefix}.{section}.{name}", v, f"is larger than the tooth: |value| must be < half "
                               f"the normal tip land, {limit * 1e6:.2f} um", "m"))
    return out


def geometry_problems(pair: GearPair, prefix: str = "gear_pair",
                      geometry: HelicalGeometry | None = None) -> list[Problem]:
    """Geometric nonsense: undercut, contact ratio below 1, interference, pointed teeth, and
    flank modifications larger than the tooth (``geometry`` as for ``modification_problems``)."""
    g = helical_geometry(pair) if geometry is None else geometry
    out: list[Problem] = []
    at, beta = g.transverse_pressure_angle_rad, g.helix_angle_rad
    for name, z, x in (("pinion", g.teeth_pinion, pair.profile_shift_pinion),
                       ("gear", g.teeth_gear, pair.profile_shift_gear)):
        # no undercut when the rack's addendum line stays inside the interference point:
        # (h_a* - x) <= z sin^2(alpha_t) / (2 cos(beta))
        limit = z * math.sin(at) ** 2 / (2.0 * math.cos(beta))
        if pair.addendum_coef - x > limit + 1e-12:
            out.append(Problem(f"{prefix}.profile_shift_{name}", x,
                               f"undercuts the {name} (z = {z}): need x >= {pair.addendum_coef - limit:.4f}"))
    # tip of each gear must not reach below the other's base-circle tangency (interference)
    a, awt = g.centre_distance_m, g.working_pressure_angle_rad
    rb1, rb2 = g.base_radius_pinion_m, g.base_radius_gear_m
    for name, ra, rb_other in (("gear", g.tip_diameter_gear_m / 2, rb1), ("pinion", g.tip_diameter_pinion_m / 2, rb2)):
        rb_self = rb2 if name == "gear" else rb1
        if math.sqrt(max(ra ** 2 - rb_self ** 2, 0.0)) > a * math.sin(awt) + 1e-12:
            out.append(Problem(f"{prefix}.addendum_coef", pair.addendum_coef,
                               f"the {name} tip passes the other gear's base-circle tangency (interference)"))
    if g.contact_ratio_transverse < 1.0:
        out.append(Problem(f"{prefix}.addendum_coef", pair.addendum_coef,
                           f"gives a transverse contact ratio {g.contact_ratio_transverse:.3f} < 1"))
    pointed = False
    for name, x in (("pinion", pair.profile_shift_pinion), ("gear", pair.profile_shift_gear)):
        s_tip = tip_land_m(g, name, x)
        if s_tip <= 0.2 * g.normal_module_m:
            pointed = True
            out.append(Problem(f"{prefix}.profile_shift_{name}", x,
                               f"leaves a {name} tip land of {s_tip * 1e3:.3f} mm < 0.2 m_n (pointed tooth)"))
    if not pointed and g.contact_ratio_transverse >= 1.0:
        out += modification_problems(pair, prefix, g)
    return out


def space_span(base: Any, low: Mapping[str, float], high: Mapping[str, float]
               ) -> tuple[tuple[float, float], tuple[float, float]]:
    """The clamp radii (m) and mesh normal loads (N, each half) a design space spans, for tables over
    them (``low``/``high``: the spec's variables; a key left out takes the base's value): radii from
    the smallest ring (d0/2 + h at the smallest aperture and thickness, no cone) up to just inside
    the gear root radius (the LTCA needs r < r_f), loads from the least to the largest input torque,
    widened by 1e-9 relative so the bounds themselves lie inside."""
    def get(m: Mapping[str, float], key: str, default: float) -> float:
        return float(m.get(key, default))
    ring, op = base.ring, base.operating
    g = helical_geometry(base.gear_pair)
    r_lo = 0.5 * get(low, "ring.min_aperture_m", ring.min_aperture_m) + get(low, "ring.thickness_m", ring.thickness_m)
    r_hi = 0.5 * g.root_diameter_gear_m * (1 - 1e-9)
    arm = g.base_radius_pinion_m * math.cos(g.base_helix_angle_rad)

    def load(p_kW: float, rpm: float) -> float:
        return 0.5 * (p_kW * 1e3 / (rpm * 2.0 * math.pi / 60.0)) / arm
    F_lo = load(get(low, "operating.power_kW", op.power_kW), get(high, "operating.speed_rpm", op.speed_rpm))
    F_hi = load(get(high, "operating.power_kW", op.power_kW), get(low, "operating.speed_rpm", op.speed_rpm))
    return (r_lo, r_hi), (F_lo * (1 - 1e-9), F_hi * (1 + 1e-9))
