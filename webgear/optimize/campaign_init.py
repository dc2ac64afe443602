"""``webgear campaign init``: the design space and the campaign of a user's own gearbox, derived
from its design file as the shipped space (datasets/specs/web_design.toml) is from the located
design, but so that every sampled design can be built.

The shipped space keeps designs that cannot be built (they teach the surrogate where the edge
is); a first campaign on an unknown gearbox should not spend its points there, so here:

- ``ring.length_m`` from a quarter of the rim width (the face width b of one half: shorter makes a
  washer) to b (the radial layer is bonded inside the rim's bore, so it is no longer than the rim);
- ``ring.min_aperture_m`` above the web journal (a radial ring's bore is bonded to a hub outside it;
  ``ring_radial.radial_fit_problems``) and the web bore (``fit.fit_problems``), and
  ``ring.thickness_m`` and ``ring.cone_angle_deg`` around the design's own, with their upper ends
  shrunk together until the largest ring (its big end, d0 + 2 L tan(alpha) + 2 h) stays inside the
  gear's root circle and passes the tooth model's fillet-foundation check
  (``webgear.physics.ring_batch_fit``);
- the relief grooves below each member's root circle, the web bore below the smallest groove and
  ring aperture, the web mass factor over the seed's Fig. 20 decade each way;
- the operating envelope +-25 % around the design point in speed and power, inside the models'
  operating range (``webgear.physics.limits``: pitch-line speed, unit load);
- the timing error: the ISO 1328-1:2013 single-pitch tolerance of the pinion at the given class,
  f_pT = (0.001 d + 0.4 m_n + 5) sqrt(2)^(A - 5) um, along the normal line of action
  (x cos(alpha_t) cos(beta_b)), as the located design's comments compute it (class 5: 4.99 um);
  the objective's band is +- that, the space twice that (two classes coarser), capped by the
  backlash less the runouts.

Every design variable's value in the base design lies inside its range (a campaign's check
requires it), and a Sobol' sample of the space is checked with the batched feasibility of the
ring and grooves before anything is written (``InitResult.feasible``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from webgear.physics.errors import InputError, Problem

if TYPE_CHECKING:
    from webgear.physics.design import Design
    from webgear.physics.mesh.geometry import HelicalGeometry
    from webgear.physics.space import DesignSpace

BoundTable = dict[str, float | str | list[str] | None]
"""A bound's table: ``low``, ``high``, ``unit``, ``scale`` (or ``levels``) and ``why``."""

ENVELOPE = 0.25
"""The operating envelope's half-width, a fraction of the design point's speed and power."""
CHECK_POINTS = 1024
"""Sobol' points of the space checked for buildability before the files are written."""
MATERIAL_BOUNDS = {   # the shipped space's (web_design.toml), with its reasons
    "material.youngs_modulus_Pa": (2.0e6, 4.0e11, "log", "Pa", "soft polyurethane / silicone foams to tungsten-class "
                                                               "stiffness: the library's three clusters and beyond"),
    "material.poisson_ratio": (0.20, 0.49, None, "-", "ceramics and beryllium-like metals to elastomers (0.5 is "
                                                      "incompressible, singular for the radial layer)"),
    "material.density_kg_per_m3": (800.0, 2.0e4, "log", "kg/m^3", "foamed and light polymers to tungsten"),
    "material.damping_ratio": (0.005, 0.30, "log", "-", "an undamped metal joint to high-damping elastomers"),
    "material.allowable_shear_strain": (0.003, 0.6, "log", "-", "below the metals' 0.0055 to above silicone's 0.5 "
                                                                "(the allowable shear stress over G)"),
}


@dataclass
class Bound:
    """One variable of the written space: its range (or levels), unit, scale and why."""

    name: str
    low: float | None
    high: float | None
    unit: str
    why: str
    scale: str | None = None
    levels: tuple[str, ...] = ()

    def to_dict(self) -> BoundTable:
        """The bound's JSON form (``campaign init --json``)."""
        if self.levels:
            return {"levels": list(self.levels), "why": self.why}
        return {"low": self.low, "high": self.high, "unit": self.unit, "scale": self.scale, "why": self.why}


@dataclass
class InitResult:
    """What ``derive`` found: the bounds of the space, the objective's band (m), the ISO class, and
    how many of ``checked`` sampled designs can be built (``feasible``)."""

    bounds: list[Bound]
    band_m: float
    iso_class: int
    checked: int = 0
    feasible: int = 0
    notes: list[str] = field(default_factory=list)


def single_pitch_tolerance_m(design: Design, iso_class: int) -> float:
    """ISO 1328-1:2013 single-pitch tolerance f_pT of the pinion at ``iso_class``, along the normal
    line of action (m): (0.001 d + 0.4 m_n + 5) sqrt(2)^(A - 5) um x cos(alpha_t) cos(beta_b)."""
    from webgear.physics.mesh.geometry import helical_geometry
    g = helical_geometry(design.gear_pair)
    d_mm, mn_mm = g.reference_diameter_pinion_m * 1e3, g.normal_module_m * 1e3
    f_um = (0.001 * d_mm + 0.4 * mn_mm + 5.0) * math.sqrt(2.0) ** (iso_class - 5)
    return f_um * 1e-6 * math.cos(g.transverse_pressure_angle_rad) * math.cos(g.base_helix_angle_rad)


def _around(low: float, high: float, own: float) -> tuple[float, float]:
    """``[low, high]`` widened to hold the design's own value."""
    return min(low, own), max(high, own)


def derive(design: Design, iso_class: int = 5) -> InitResult:
    """The space and band of ``design`` (module docstring); an ``InputError`` when its own ring leaves
    no room to vary (the bounds would be empty)."""
    from webgear.physics.mesh.geometry import helical_geometry
    g = helical_geometry(design.gear_pair)
    b, R, Dp = design.gear_pair.face_width_m, g.root_diameter_gear_m, g.root_diameter_pinion_m
    J = design.bearing.journal.diameter_m
    r, gp, gg = design.ring, design.groove.pinion, design.groove.gear
    notes: list[str] = []
    bounds = [Bound(n, lo, hi, unit, why, scale) for n, (lo, hi, scale, unit, why) in _materials(design, notes).items()]
    radial = r.min_aperture_m > J and r.length_m <= b
    if not radial:
        notes.append(f"ring.load_path: axial only (the design's ring, d0 = {r.min_aperture_m} m over a {J} m journal and "
                     f"L = {r.length_m} m on a {b} m rim, cannot sit radially)")
    L_lo, L_hi = _around(0.25 * b, b, r.length_m)
    d0_floor = max(1.02 * J if radial else 0.6 * r.min_aperture_m, 1.05 * gg.bore_m)
    d0_lo = min(max(0.6 * r.min_aperture_m, d0_floor), r.min_aperture_m)
    h_lo = min(0.4 * r.thickness_m, r.thickness_m)
    gg_lo = min(max(0.43 * R, 1.05 * gg.bore_m), gg.diameter_m)
    bore_hi = max(gg.bore_m, 0.8 * min(d0_lo, gg_lo))
    t, hi = _ring_room(design, L_hi, radial)
    d0_hi, h_hi, a_hi = hi
    for name, lo_, hi_ in (("ring.min_aperture_m", d0_lo, d0_hi), ("ring.thickness_m", h_lo, h_hi)):
        if not hi_ > lo_:
            raise InputError(Problem("--design", name, f"leaves no room inside the gear root circle {R * 1e3:.3f} mm "
                                     "to vary the ring: make the ring smaller, or write the space by hand"))
    bounds += [
        Bound("ring.length_m", L_lo, L_hi, "m", f"a quarter of the rim width b = {b * 1e3:g} mm (shorter makes a "
              "washer) to b: the radial layer is bonded inside the rim's bore"),
        Bound("ring.min_aperture_m", d0_lo, d0_hi, "m",
              (f"above the {J * 1e3:g} mm web journal (a radial ring's bore is bonded to a hub outside it)" if radial
               else "0.6 x the design's") + f"; the upper end with thickness and cone angle keeps the largest "
              f"ring's big end inside the {R * 1e3:.2f} mm gear root circle and the fillet-foundation check"),
        Bound("ring.thickness_m", h_lo, h_hi, "m", "0.4 x the design's (a thinner tube is not machinable) up to the "
              "room the root circle leaves"),
        Bound("ring.cone_angle_deg", 0.0, max(a_hi, r.cone_angle_deg, 1e-3), "deg",
              "a plain tube to a shallow cone (steeper is a disc spring, another model), within the room the root "
              "circle leaves"),
        Bound("ring.load_path", None, None, "-", "both load paths" if radial else notes[-1],
              levels=("axial", "radial") if radial else (r.load_path,)),
        Bound("groove.pinion.diameter_m", *_around(max(0.4 * Dp, 1.2 * gp.bore_m), 0.9 * Dp, gp.diameter_m), "m",
              f"0.4-0.9 x the pinion root diameter {Dp * 1e3:.2f} mm (a relief groove is cut below the teeth; the "
              "seed's Fig. 17 sweep)"),
        Bound("groove.pinion.length_m", *_around(0.25 * b, 2.0 * b, gp.length_m), "m",
              "a quarter to twice the rim width (the seed's Fig. 19 sweep, 5-40 mm on a 20 mm rim)"),
        Bound("groove.gear.diameter_m", *_around(gg_lo, 0.97 * R, gg.diameter_m), "m",
              f"0.43-0.97 x the gear root diameter {R * 1e3:.2f} mm, above the web bore (the seed's Fig. 18 sweep)"),
        Bound("groove.gear.length_m", *_around(0.25 * b, 2.0 * b, gg.length_m), "m",
              "a quarter to twice the rim width"),
        Bound("groove.gear.bore_m", 0.0, bore_hi, "m", "a solid web shaft to 0.8 x the smallest groove diameter "
              "and ring aperture of the space"),
        Bound("web.mass_factor", *_around(0.1, 10.0, design.web.mass_factor), "-",
              "the seed's Fig. 20 sweep, a decade each way", "log"),
    ]
    band = round(single_pitch_tolerance_m(design, iso_class), 8)
    bounds += [_timing(design, band, iso_class, notes), *_envelope(design, g, notes)]
    bounds = [_rounded(bd, design) for bd in bounds]
    res = InitResult(bounds, band, iso_class, notes=notes)
    if t < 1.0:
        notes.append(f"ring upper bounds shrunk to {t:.2f} of their first choice to keep every ring inside the rim")
    res.checked, res.feasible = _check(design, bounds)
    return res


_QUANTUM = {"m": 1e-4, "deg": 0.01, "rpm": 1.0, "kW": 0.1}
"""The steps a written bound is rounded to (inward, so a rounded space stays inside the derived one):
0.1 mm, 0.01 deg, 1 rpm, 0.1 kW; a timing error to 0.01 um."""


def _rounded(bd: Bound, design: Design) -> Bound:
    """``bd`` rounded inward to its unit's step, still holding the design's own value."""
    q = 1e-8 if bd.name.startswith("gear_pair.errors.") else _QUANTUM.get(bd.unit)
    if q is None or bd.levels:
        return bd
    lo, hi = math.ceil(bd.low / q - 1e-9) * q, math.floor(bd.high / q + 1e-9) * q
    node = design
    for part in bd.name.split("."):
        node = getattr(node, part)
    lo, hi = _around(round(lo, 10), round(hi, 10), float(node))
    return Bound(bd.name, lo, hi, bd.unit, bd.why, bd.scale)


def _materials(design: Design, notes: list[str]) -> dict[str, tuple[float, float, str | None, str, str]]:
    """The shipped space's material ranges, widened to hold the design's own ring material."""
    from .catalogue import material_columns
    out = dict(MATERIAL_BOUNDS)
    mat = design.library.get(design.ring.material)
    if mat is None:
        return out
    for col, v in material_columns(mat).items():
        lo, hi, scale, unit, why = out[col]
        if not lo <= v <= hi:
            lo, hi = min(lo, v), max(hi, v)
            why += f"; widened to the design's own {design.ring.material} ({v:.4g})"
            notes.append(f"{col} widened to hold {design.ring.material}")
        out[col] = (lo, hi, scale, unit, why)
    return out


def _corner(design: Design, L: float, d0: float, h: float, alpha: float, radial: bool) -> dict[str, np.ndarray]:
    return {"ring.length_m": np.array([L]), "ring.min_aperture_m": np.array([d0]), "ring.thickness_m": np.array([h]),
            "ring.cone_angle_deg": np.array([alpha]),
            "ring.load_path": np.array(["radial" if radial else design.ring.load_path], dtype=object)}


def _ring_room(design: Design, L_hi: float, radial: bool) -> tuple[float, tuple[float, float, float]]:
    """The upper ends of aperture, thickness and cone angle: 1.2 x, 1.6 x and 10 deg (at least the
    design's), shrunk together toward the design's own until the largest ring can be built."""
    from webgear.physics.ring_batch_fit import feasibility
    r = design.ring
    target = (1.2 * r.min_aperture_m, 1.6 * r.thickness_m, max(10.0, r.cone_angle_deg))
    own = (r.min_aperture_m, r.thickness_m, r.cone_angle_deg)
    for t in np.linspace(1.0, 0.0, 41):
        hi = tuple(o + t * (x - o) for o, x in zip(own, target))
        ok, _ = feasibility(design, _corner(design, L_hi, *hi, radial=False))
        if ok[0]:
            return float(t), (float(hi[0]), float(hi[1]), float(hi[2]))
    return 0.0, own


def _timing(design: Design, band: float, iso_class: int, notes: list[str]) -> Bound:
    e = design.gear_pair.errors
    cap = 0.5 * (design.gear_pair.backlash_m - 2.0 * (abs(e.runout_pinion_m) + abs(e.runout_gear_m)))
    half = max(min(2.0 * band, cap), abs(e.timing_error_m), band)
    if half > cap > 0:
        notes.append(f"gear_pair.errors.timing_error_m: +-{half:.3g} m exceeds half the backlash less the runouts "
                     f"({cap:.3g} m)")
    return Bound("gear_pair.errors.timing_error_m", -half, half, "m",
                 f"twice the ISO 1328-1 class {iso_class} single-pitch tolerance ({band * 1e6:.2f} um along the line "
                 "of action: two classes coarser), within half the backlash less twice the runouts")


def _envelope(design: Design, g: HelicalGeometry, notes: list[str]) -> list[Bound]:
    from webgear.physics import limits
    op = design.operating
    per_rpm = 2.0 * math.pi / 60.0 * 0.5 * g.reference_diameter_pinion_m
    n_max, n_min = 0.99 * limits.MAX_PITCH_LINE_SPEED_M_PER_S / per_rpm, 1.01 * limits.MIN_PITCH_LINE_SPEED_M_PER_S / per_rpm
    n_lo, n_hi = max((1 - ENVELOPE) * op.speed_rpm, n_min, 100.0), min((1 + ENVELOPE) * op.speed_rpm, n_max, 30000.0)
    u_per_kw_rpm = limits.unit_load_N_per_mm2(design, g) * op.speed_rpm / op.power_kW   # u = k P / n
    # the design's own power must stay inside the range over the speeds: that bounds the speeds first
    n_lo = max(n_lo, u_per_kw_rpm * op.power_kW / (0.99 * limits.MAX_UNIT_LOAD_N_PER_MM2))
    n_hi = min(n_hi, u_per_kw_rpm * op.power_kW / (1.01 * limits.MIN_UNIT_LOAD_N_PER_MM2))
    p_hi = min((1 + ENVELOPE) * op.power_kW, 0.99 * limits.MAX_UNIT_LOAD_N_PER_MM2 * n_lo / u_per_kw_rpm, 5000.0)
    p_lo = max((1 - ENVELOPE) * op.power_kW, 1.01 * limits.MIN_UNIT_LOAD_N_PER_MM2 * n_hi / u_per_kw_rpm, 1.0)
    if (n_lo, n_hi, p_lo, p_hi) != tuple(op.speed_rpm * (1 + s * ENVELOPE) for s in (-1, 1)) + tuple(
            op.power_kW * (1 + s * ENVELOPE) for s in (-1, 1)):
        notes.append("the operating envelope is cut to the models' operating range")
    pct = f"+-{ENVELOPE:.0%}"
    return [Bound("operating.speed_rpm", *_around(n_lo, n_hi, op.speed_rpm), "rpm",
                  f"{pct} around the design point's {op.speed_rpm:g} rpm, pitch-line speed inside "
                  f"[{limits.MIN_PITCH_LINE_SPEED_M_PER_S:g}, {limits.MAX_PITCH_LINE_SPEED_M_PER_S:g}] m/s"),
            Bound("operating.power_kW", *_around(p_lo, p_hi, op.power_kW), "kW",
                  f"{pct} around the design point's {op.power_kW:g} kW, unit load inside "
                  f"[{limits.MIN_UNIT_LOAD_N_PER_MM2:g}, {limits.MAX_UNIT_LOAD_N_PER_MM2:g}] N/mm^2 over the speeds")]


def space_of(bounds: list[Bound]) -> DesignSpace:
    """The ``DesignSpace`` of the bounds."""
    from webgear.physics.space import DesignSpace
    return DesignSpace.from_dict(variables_table(bounds), "campaign init")


def variables_table(bounds: list[Bound]) -> dict[str, BoundTable]:
    """The ``[variables.NAME]`` tables of the bounds."""
    out: dict[str, BoundTable] = {}
    for bd in bounds:
        if bd.levels:
            out[bd.name] = {"levels": list(bd.levels)}
        else:
            out[bd.name] = {"low": bd.low, "high": bd.high, "unit": bd.unit, **({"scale": bd.scale} if bd.scale else {})}
    return out


def _check(design: Design, bounds: list[Bound]) -> tuple[int, int]:
    """(points checked, points that can be built) of a Sobol' sample of the space, through the
    batched feasibility of the ring and the grooves (the operating point through the design's own
    limits at the envelope's corners)."""
    from webgear.physics.datagen.sampling import sample
    from webgear.physics.ring_batch_fit import feasibility
    pts = sample(space_of(bounds), CHECK_POINTS, seed=0, method="sobol")
    pts.pop("stratum", None)
    ok, _ = feasibility(design, pts)
    env = {b.name: (b.low, b.high) for b in bounds if b.name.startswith("operating.")}
    for n in env["operating.speed_rpm"]:
        for p in env["operating.power_kW"]:
            try:
                design.updated({"operating.speed_rpm": n, "operating.power_kW": p})
            except InputError:
                ok[:] = False   # an envelope corner outside the models' range: nothing counts as buildable
    return int(len(ok)), int(ok.sum())
