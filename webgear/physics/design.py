"""The design: a frozen dataclass tree in SI units, read from and written to TOML.

Field names carry their unit (``face_width_m``); angles people type are in degrees and
speeds in rpm (``helix_angle_deg``, ``speed_rpm``), converted once by the ``*_rad`` /
``*_rad_per_s`` properties. Every dataclass validates itself in ``__post_init__``;
``Design.from_toml`` reports every problem of a file together (unknown keys with the
nearest valid name, missing keys, wrong types, out-of-range values, parts that do not fit).
Derived quantities (masses, stiffnesses) are computed by the component modules, never stored.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

from . import schema
from .errors import DesignError, Problem
from .materials import RIGID, Material, library, material_from_table
from .schema import between, int_within, nonempty, nonneg, positive, spec, within
from .fileio import write_atomic
from .argcheck import changes as check_changes, path as check_path, shown
from .fit import fit_problems
from .tomlio import dumps, read_toml


_HEAVY = "above any gearbox part: the largest marine and mill gear wheels weigh tens of tonnes"
_LARGE = "5 m, above the largest gear wheels and bearings built"
_STIFF = "above a solid steel block of gear size; a stiffer joint only shortens the integrator's step"


class _Section:
    """Validation hook shared by all sections."""

    def __post_init__(self) -> None:
        schema.validate(self)

    def to_dict(self) -> dict[str, Any]:
        return schema.to_dict(self)


@dataclass(frozen=True)
class Meta(_Section):
    """The design's name and a free-text description."""

    name: str = spec(check=nonempty, doc="design name")
    description: str = spec(default="", doc="free text")


@dataclass(frozen=True)
class Operating(_Section):
    """Operating point: input power and speed, and the external torque fluctuations (seed Eq. 34-35)."""

    power_kW: float = spec("kW", positive, "input power; the range follows from the teeth: a unit load F_t / (b m_n) in [1e-3, 1000] N/mm^2 (webgear/physics/limits.py)")
    speed_rpm: float = spec("rpm", positive, "input (pinion) speed; the range follows from the pinion: a pitch-line speed in [0.1, 200] m/s (webgear/physics/limits.py)")
    input_fluctuation: float = spec("-", between(0, 1, hi_open=True), "bd1, seed Eq. 34")
    output_fluctuation: float = spec("-", between(0, 1, hi_open=True), "bd2, seed Eq. 35")
    blades: int = spec("-", int_within(1, 100, "propellers and rotors have 2-7 blades, fans up to about 50"), "b, propeller blades")
    blade_harmonic: int = spec("-", int_within(1, 100, "a harmonic above 100 of the blade pass is far above the model's modes"), "m, harmonic of the blade-pass frequency")

    @property
    def power_W(self) -> float:
        """Input power, W."""
        return self.power_kW * 1e3

    @property
    def speed_rad_per_s(self) -> float:
        """Input (pinion) speed, rad/s."""
        return self.speed_rpm * 2.0 * math.pi / 60.0

    @property
    def input_torque_Nm(self) -> float:
        """Mean input torque T_m1 = P / omega_in, N m."""
        return self.power_W / self.speed_rad_per_s


@dataclass(frozen=True)
class Modifications(_Section):
    """Flank modifications that enter the loaded tooth contact as initial separations.

    All amounts are normal to the flank, in m; the default of every one is none (0). See
    ``webgear/physics/mesh/separations.py`` for the shapes and ``geometry.modification_problems`` for
    the limits (an amount of half the normal tip land or more is larger than the tooth). The
    lead slopes (misalignments) are errors, not modifications: they live in ``Errors``.
    """

    tip_relief_m: float = spec("m", nonneg, "linear tip relief at the tip, both gears", default=0.0)
    tip_relief_length_m: float = spec("m", nonneg, "roll length of the tip relief along the path of contact",
                                      default=0.0)
    crowning_m: float = spec("m", nonneg, "parabolic lead crowning: extra separation at each face end", default=0.0)


MOVED_TO_ERRORS = ("lead_slope_m", "lead_slope_half2_m")
"""Keys that moved from ``[gear_pair.modifications]`` to ``[gear_pair.errors]`` (still read, with a
``FutureWarning``)."""


@dataclass(frozen=True)
class Errors(_Section):
    """Manufacturing and assembly errors of the pair (``docs/dynamics.md``, "Errors").

    Every amount is along the normal line of action of the half it acts on (where the mesh
    spring acts), m; each is a separation added to the unloaded flanks' separation e_i(t), so
    a positive value opens the flanks. Default: none (0).

    * ``timing_error_m`` T: half 2's flank stands ahead of half 1's by T (positive: half 2
      engages first): e_2 -= T.
    * runout of the pinion (a_p, phase p_p) and of the gear (a_g, p_g): a once-per-revolution
      transmission error on both halves of that member, e_i += a_p sin(w_in t + p_p)
      + a_g sin(w_out t + p_g) (w_out = w_in z_1 / z_2; t = 0 is the start of the run).
    * lead slopes (misalignment) of each half, seen by the tooth contact analysis
      (``webgear/physics/mesh/separations.py``).

    Limits (``GearPair``): the timing error and the runouts close the backlash: an eccentric
    member's tight point takes twice its transmission-error amplitude off the backlash, and the
    lagging half's back flanks stand |T| closer, so |T| + 2 (a_p + a_g) must be < backlash_m
    (else the pair binds, or cannot be assembled with both halves located).
    """

    timing_error_m: float = spec("m", lambda v: None, "timing (apex) error: half 2's flank ahead of half 1's "
                                 "along the normal line of action (signed; > 0: half 2 engages first)", default=0.0)
    runout_pinion_m: float = spec("m", nonneg, "pinion runout: amplitude of its once-per-revolution transmission "
                                  "error along the normal line of action, both halves", default=0.0)
    runout_pinion_phase_deg: float = spec("deg", between(0, 360, hi_open=True), "phase of the pinion runout "
                                          "at t = 0: e = a sin(w_in t + phase)", default=0.0)
    runout_gear_m: float = spec("m", nonneg, "gear runout: amplitude of its once-per-revolution transmission "
                                "error along the normal line of action, both halves", default=0.0)
    runout_gear_phase_deg: float = spec("deg", between(0, 360, hi_open=True), "phase of the gear runout "
                                        "at t = 0: e = a sin(w_out t + phase)", default=0.0)
    lead_slope_m: float = spec("m", lambda v: None, "lead slope / misalignment of half 1: separation growing "
                               "by this much from the apex end to the outer end (signed)", default=0.0)
    lead_slope_half2_m: float = spec("m", lambda v: None, "lead slope / misalignment of half 2, same convention "
                                     "in its own (mirrored) coordinates", default=0.0)

    @property
    def runout_pinion_phase_rad(self) -> float:
        """Phase of the pinion runout at t = 0, rad."""
        return math.radians(self.runout_pinion_phase_deg)

    @property
    def runout_gear_phase_rad(self) -> float:
        """Phase of the gear runout at t = 0, rad."""
        return math.radians(self.runout_gear_phase_deg)

    @property
    def has_runout(self) -> bool:
        """Whether the pinion or the gear has a runout (amplitude > 0)."""
        return self.runout_pinion_m > 0 or self.runout_gear_m > 0

    def contact_part(self) -> "Errors":
        """The errors the tooth contact analysis sees (the lead slopes): the cache key of the
        LTCA, so a timing error or runout does not repeat it."""
        return Errors(lead_slope_m=self.lead_slope_m, lead_slope_half2_m=self.lead_slope_half2_m)


@dataclass(frozen=True)
class GearPair(_Section):
    """One helical half of the herringbone pair; the two halves have opposite hands."""

    normal_module_m: float = spec("m", within(5e-5, 0.05, "0.05 to 50 mm: fine-pitch instrument gears to the largest mill and marine gears (ISO 54 ends at 50 mm)"), "normal module m_n")
    teeth_pinion: int = spec("-", int_within(6, 1000, "below 6 teeth the involute undercuts past use; above 1000, more than any girth gear"), "z_1")
    teeth_gear: int = spec("-", int_within(6, 1000, "below 6 teeth the involute undercuts past use; above 1000, more than any girth gear"), "z_2")
    normal_pressure_angle_deg: float = spec("deg", between(10, 35), "alpha_n")
    helix_angle_deg: float = spec("deg", between(0, 45, lo_open=True), "beta (half 1; half 2 is -beta)")
    face_width_m: float = spec("m", within(0, 2.0, "up to 2 m, wider than any marine or mill gear face", lo_open=True), "face width b of one half")
    addendum_coef: float = spec("-", between(0.5, 1.5), "h_a* (in m_n)")
    dedendum_coef: float = spec("-", between(0.8, 2.0), "h_f* (in m_n)")
    profile_shift_pinion: float = spec("-", between(-1, 1), "x_1")
    profile_shift_gear: float = spec("-", between(-1, 1), "x_2")
    backlash_m: float = spec("m", within(0, 0.01, "up to 10 mm, the backlash of the coarsest open gearing"), "total normal backlash")
    mesh_damping_ratio: float = spec("-", between(0, 1, hi_open=True), "mesh damping ratio")
    stagger_deg: float = spec("deg", between(-360, 360, True, True), "rotation of half 2's teeth vs half 1")
    material: str = spec("-", nonempty, "gear body material (library key)")
    pinion_mass_kg: float | None = spec("kg", within(0, 1e5, _HEAVY, lo_open=True), "override: mass of one pinion half node", default=None)
    pinion_inertia_kgm2: float | None = spec("kg m^2", within(0, 1e5, _HEAVY, lo_open=True), "override: polar inertia of one pinion half",
                                             default=None)
    rim_mass_kg: float | None = spec("kg", within(0, 1e5, _HEAVY, lo_open=True), "override: mass of one gear rim", default=None)
    rim_inertia_kgm2: float | None = spec("kg m^2", within(0, 1e5, _HEAVY, lo_open=True), "override: polar inertia of one gear rim",
                                          default=None)
    modifications: Modifications = spec(doc="flank modifications", default_factory=Modifications)
    errors: Errors = spec(doc="manufacturing and assembly errors", default_factory=Errors)

    def __post_init__(self) -> None:
        schema.validate(self)
        problems = []
        if self.dedendum_coef <= self.addendum_coef:
            problems.append(Problem("dedendum_coef", self.dedendum_coef,
                                    f"must exceed addendum_coef = {self.addendum_coef} (root clearance)"))
        e = self.errors
        closed = abs(e.timing_error_m) + 2.0 * (e.runout_pinion_m + e.runout_gear_m)
        if closed >= self.backlash_m and closed > 0:
            problems.append(Problem(
                "errors.timing_error_m" if e.timing_error_m else "errors.runout_pinion_m" if e.runout_pinion_m
                else "errors.runout_gear_m", e.timing_error_m or e.runout_pinion_m or e.runout_gear_m,
                f"closes the backlash: |timing_error_m| + 2 (runout_pinion_m + runout_gear_m) = {closed * 1e6:.3f} um "
                f"must be < backlash_m = {self.backlash_m * 1e6:.3f} um (the pair would bind)", "m"))
        schema.fail(problems)

    @property
    def helix_angle_rad(self) -> float:
        """Helix angle beta of half 1, rad."""
        return math.radians(self.helix_angle_deg)

    @property
    def normal_pressure_angle_rad(self) -> float:
        """Normal pressure angle alpha_n, rad."""
        return math.radians(self.normal_pressure_angle_deg)

    @property
    def gear_ratio(self) -> float:
        """z_2 / z_1."""
        return self.teeth_gear / self.teeth_pinion


@dataclass(frozen=True)
class ReliefGroove(_Section):
    """The shaft section joining the two halves (pinion) or the two web halves (gear)."""

    diameter_m: float = spec("m", within(0, 5.0, _LARGE, lo_open=True), "outer diameter of the groove section")
    length_m: float = spec("m", within(0, 5.0, _LARGE, lo_open=True), "axial length of the groove section")
    bore_m: float = spec("m", within(0, 5.0, _LARGE), "bore (0 for a solid section)")

    def __post_init__(self) -> None:
        schema.validate(self)
        if self.bore_m >= self.diameter_m:
            raise DesignError(Problem("bore_m", self.bore_m, f"must be < diameter_m = {self.diameter_m}", "m"))


@dataclass(frozen=True)
class Grooves(_Section):
    """The relief grooves between the pinion halves and between the web halves."""

    pinion: ReliefGroove = spec(doc="relief groove between the pinion halves")
    gear: ReliefGroove = spec(doc="relief groove between the web halves")


LOAD_PATHS = ("axial", "radial")
"""How the ring carries the load between rim and web (``ring.load_path``); see docs/ring.md."""


@dataclass(frozen=True)
class ElasticRing(_Section):
    """The conical elastic ring between rim and web, one per half (seed Fig. 9)."""

    material: str = spec("-", nonempty, f"library key, or '{RIGID}' to join rim and web rigidly")
    length_m: float = spec("m", within(0, 5.0, _LARGE, lo_open=True), "L, axial length")
    min_aperture_m: float = spec("m", within(0, 5.0, _LARGE, lo_open=True), "d0, smallest bore of the ring (small end)")
    thickness_m: float = spec("m", within(0, 5.0, _LARGE, lo_open=True), "h, radial wall thickness")
    cone_angle_deg: float = spec("deg", between(0, 30, hi_open=True), "alpha, bore wall inclination to the axis")
    spline_engage_load_ratio: float = spec("-", between(1, 10), "spline gap closes at this multiple of design torque")
    spline_stiffness_Nm_per_rad: float | None = spec(
        "N m/rad", within(0, 1e12, _STIFF, lo_open=True), "torsional stiffness of the engaged rim-web spline (default 2e6: n c' b r^2 with "
        "~12 teeth in contact, c' = 14 N/(mm um), b = 15 mm, r = 30 mm)", default=None)
    load_path: str = spec("-", lambda v: None if v in LOAD_PATHS else "must be 'axial' or 'radial'",
                          "'axial': a tube loaded end to end (seed Eq. 26-32); 'radial': a bonded layer "
                          "between web and rim (seed Fig. 1, webgear/physics/ring_radial.py)", default="axial")

    @property
    def cone_angle_rad(self) -> float:
        """Cone angle alpha of the bore wall, rad."""
        return math.radians(self.cone_angle_deg)

    @property
    def small_inner_radius_m(self) -> float:
        """Bore radius at the small end, d0/2, m."""
        return 0.5 * self.min_aperture_m

    @property
    def big_inner_radius_m(self) -> float:
        """Bore radius at the big (fixed) end, d0/2 + L tan(alpha)."""
        return 0.5 * self.min_aperture_m + self.length_m * math.tan(self.cone_angle_rad)

    @property
    def outer_diameter_m(self) -> float:
        """Largest outer diameter of the ring (big end), which must fit inside the rim."""
        return 2.0 * (self.big_inner_radius_m + self.thickness_m)


@dataclass(frozen=True)
class Web(_Section):
    """The web (with its isolation plate) of one gear half: mass, polar inertia and a factor scaling both."""

    mass_kg: float = spec("kg", within(0, 1e5, _HEAVY, lo_open=True), "web + isolation plate, per half")
    inertia_kgm2: float = spec("kg m^2", within(0, 1e5, _HEAVY, lo_open=True), "polar inertia of web + plate, per half")
    mass_factor: float = spec("-", between(1e-3, 1e3), "scales web mass and inertia (seed Fig. 20)")


@dataclass(frozen=True)
class JournalBearing(_Section):
    """Plain cylindrical sliding bearing (pinion halves and webs; seed Eq. 15-17)."""

    diameter_m: float = spec("m", within(0, 5.0, _LARGE, lo_open=True), "journal diameter D")
    length_m: float = spec("m", within(0, 5.0, _LARGE, lo_open=True), "bearing length L")
    radial_clearance_m: float = spec("m", within(1e-6, 0.05, "from 1 um, about the roughness of a ground journal (a thinner clearance holds no film), to 50 mm"), "radial clearance c")
    viscosity_Pa_s: float = spec("Pa s", within(1e-4, 10.0, "from hot water (3.5e-4 Pa s) to a cold heavy gear oil (about 5 Pa s)"), "dynamic viscosity mu")
    cavitation: str = spec("-", lambda v: None if v in ("reynolds", "gumbel") else "must be 'reynolds' or 'gumbel'",
                           "cavitation model", default="reynolds")
    grooves: int = spec("-", int_within(0, 12, "journal bearings have 1 to 4 axial supply grooves; 12 leave lands of under 30 deg"), "number of equally spaced axial supply grooves", default=0)
    groove_width_deg: float = spec("deg", between(0, 90, lo_open=True), "angular width of each groove", default=20.0)
    groove_angle_deg: float = spec("deg", between(-360, 360), "centre of the first groove from the load line, "
                                   "in the direction of rotation", default=90.0)

    def __post_init__(self) -> None:
        schema.validate(self)
        if self.radial_clearance_m >= 0.05 * self.diameter_m:
            raise DesignError(Problem("radial_clearance_m", self.radial_clearance_m,
                                      f"must be < 5 % of diameter_m = {self.diameter_m} (c/R is ~1e-3)", "m"))
        if self.grooves * self.groove_width_deg >= 360:
            raise DesignError(Problem("groove_width_deg", self.groove_width_deg,
                                      f"times grooves = {self.grooves} must be < 360", "deg"))


@dataclass(frozen=True)
class ThrustPlate(_Section):
    """Annular squeeze-film thrust plate (seed Eq. 18-24, Fig. 7); one at each pinion end."""

    inner_radius_m: float = spec("m", within(0, 5.0, _LARGE, lo_open=True), "R1")
    outer_radius_m: float = spec("m", within(0, 5.0, _LARGE, lo_open=True), "R2")
    film_m: float = spec("m", within(1e-7, 1e-3, "0.1 um, the roughness of lapped faces, to 1 mm, where a squeeze film carries next to nothing"), "nominal film thickness h0")
    supply_pressure_Pa: float = spec("Pa", within(0, 1e8, "up to 1000 bar, above any lubricant supply"), "supply pressure at R1")

    def __post_init__(self) -> None:
        schema.validate(self)
        if self.outer_radius_m <= self.inner_radius_m:
            raise DesignError(Problem("outer_radius_m", self.outer_radius_m,
                                      f"must exceed inner_radius_m = {self.inner_radius_m}", "m"))


@dataclass(frozen=True)
class AxialSupport(_Section):
    """A linear axial locating support: stiffness, N/m, and damping ratio."""

    stiffness_N_per_m: float = spec("N/m", within(0, 1e13, _STIFF, lo_open=True), "axial locating stiffness")
    damping_ratio: float = spec("-", between(0, 1, hi_open=True), "damping ratio of the support", default=0.02)


@dataclass(frozen=True)
class EndPlay(_Section):
    """Axial end-play stop of the located pinion: each half moves freely within +-clearance_m of
    its undeformed axial position, and beyond it a stop of stiffness_N_per_m pushes back (a
    piecewise-linear element beside the locating spring, like the ring's spline stop)."""

    clearance_m: float = spec("m", within(0, 0.01, "10 mm, far beyond any bearing's end play"), "end play each way")
    stiffness_N_per_m: float = spec("N/m", within(0, 1e13, _STIFF, lo_open=True), "stiffness of the engaged stop")


@dataclass(frozen=True)
class Bearings(_Section):
    """The bearings: the four journal bearings, the pinion's thrust plates, the webs' axial supports, and
    the pinion's optional axial location and end-play stop."""

    journal: JournalBearing = spec(doc="the four sliding bearings")
    thrust: ThrustPlate = spec(doc="squeeze-film thrust plates of the pinion")
    web_axial: AxialSupport = spec(doc="axial location of the gear webs")
    pinion_axial: AxialSupport | None = spec(doc="locate the pinion axially instead of floating", default=None)
    pinion_endplay: EndPlay | None = spec(doc="axial end-play stop of the located pinion (needs pinion_axial)",
                                          default=None)

    def __post_init__(self) -> None:
        schema.validate(self)
        if self.pinion_endplay is not None and self.pinion_axial is None:
            raise DesignError(Problem("pinion_endplay", "set on a floating pinion", "needs [bearing.pinion_axial]: the "
                                      "end-play stop acts on a located pinion (a floating one rides on its thrust "
                                      "films)"))


@dataclass(frozen=True)
class Shafts(_Section):
    """The input and output shafts: their disks' polar inertias, torsional stiffnesses and damping ratio."""

    input_inertia_kgm2: float = spec("kg m^2", within(0, 1e6, _HEAVY, lo_open=True), "input disk")
    output_inertia_kgm2: float = spec("kg m^2", within(0, 1e6, _HEAVY, lo_open=True), "output disk")
    input_stiffness_Nm_per_rad: float = spec("N m/rad", within(0, 1e12, _STIFF, lo_open=True), "input shaft torsion")
    output_stiffness_Nm_per_rad: float = spec("N m/rad", within(0, 1e12, _STIFF, lo_open=True), "output shaft torsion")
    damping_ratio: float = spec("-", between(0, 1, hi_open=True), "input/output shaft damping ratio")


@dataclass(frozen=True)
class Design(_Section):
    """A complete elastic-web herringbone gear design; see ``webgear/physics/data/reference.toml``."""

    meta: Meta = spec()
    operating: Operating = spec()
    gear_pair: GearPair = spec()
    groove: Grooves = spec()
    ring: ElasticRing = spec()
    web: Web = spec()
    bearing: Bearings = spec()
    shafts: Shafts = spec()
    materials: dict[str, Material] = spec(doc="user materials, [materials.NAME]", default_factory=dict)

    def __post_init__(self) -> None:
        types = {"meta": Meta, "operating": Operating, "gear_pair": GearPair, "groove": Grooves,
                 "ring": ElasticRing, "web": Web, "bearing": Bearings, "shafts": Shafts}
        wrong = [Problem(k, type(getattr(self, k)).__name__, f"must be a {t.__name__}")
                 for k, t in types.items() if not isinstance(getattr(self, k), t)]
        schema.fail(wrong or fit_problems(self))

    # -- materials --------------------------------------------------------------------------
    @property
    def library(self) -> dict[str, Material]:
        """The material library of the design: the built-in materials plus its own ``[materials.NAME]``."""
        return library(self.materials)

    @property
    def gear_material(self) -> Material:
        """The material of the gear bodies (``gear_pair.material``)."""
        return self.library[self.gear_pair.material]

    @property
    def ring_material(self) -> Material | None:
        """The ring's material, or ``None`` for a rigid rim-web joint."""
        return None if self.ring.material == RIGID else self.library[self.ring.material]

    # -- I/O --------------------------------------------------------------------------------
    @classmethod
    def from_dict(cls, data: dict[str, Any], source: str = "design") -> "Design":
        """The design of a parsed TOML table; every problem (moved keys, materials, sections) is gathered
        and raised at once as a ``DesignError`` naming ``source``."""
        problems: list[Problem] = []
        data = _moved_keys(dict(data), source, problems)
        mats_raw = data.pop("materials", {})
        mats: dict[str, Material] = {}
        if not isinstance(mats_raw, dict):
            problems.append(Problem("materials", mats_raw, "must be a table of [materials.NAME] tables"))
            mats_raw = {}
        for name, table in mats_raw.items():
            try:
                mats[name] = material_from_table(name, table)
            except DesignError as err:
                problems.extend(err.problems)
        kwargs = schema.from_dict(Design, data, "", problems, construct=False)
        if problems:
            raise DesignError(problems, context=source)
        try:
            return cls(**{**kwargs, "materials": mats})
        except DesignError as err:
            raise DesignError(err.problems, context=source) from None

    @classmethod
    def from_toml(cls, path: str | Path) -> "Design":
        """The design read from the TOML file at ``path``."""
        return cls.from_dict(read_toml(path), source=str(path))

    def to_dict(self) -> dict[str, Any]:
        """The design's table form: one table per section, and the user materials when there are any."""
        out = {k: getattr(self, k).to_dict() for k in _SECTIONS}
        if self.materials:
            out["materials"] = {k: m.to_dict() for k, m in self.materials.items()}
        return out

    def to_toml(self, path: str | Path | None = None, overwrite: bool = False) -> str:
        """The TOML text of this design; written atomically to ``path`` when given."""
        text = dumps(self.to_dict())
        if path is not None:
            check_path(path, "path", "a file path")
            write_atomic(path, text, overwrite=overwrite)
        return text

    def updated(self, changes: dict[str, Any]) -> "Design":
        """A new design with dotted keys changed, e.g. ``{"ring.material": "spring_steel"}``;
        validated like a file. A key inside an optional section the design does not have
        (``bearing.pinion_axial.stiffness_N_per_m``) adds that section, its other keys taking
        their defaults."""
        data = self.to_dict()
        for dotted, value in check_changes(changes).items():
            node, cls = data, Design
            *parents, leaf = dotted.split(".")
            for p in parents:
                sub = _section_class(cls, p)
                if not isinstance(node.get(p), dict):
                    if sub is None or node.get(p) is not None:
                        raise DesignError(Problem(dotted, value, f"'{p}' is not a section of the design"))
                    node[p] = {}  # an optional section the design leaves out
                node, cls = node[p], sub
            node[leaf] = value
        return Design.from_dict(data, source="updated design")


def _section_class(cls: type | None, name: str) -> type | None:
    """The dataclass of section ``name`` of ``cls`` (``None`` if it is not a section)."""
    import dataclasses
    import typing
    if cls is None or not dataclasses.is_dataclass(cls) or name not in {f.name for f in dataclasses.fields(cls)}:
        return None
    tp = schema.type_hints(cls)[name]
    args = [a for a in typing.get_args(tp) if a is not type(None)] or [tp]
    return args[0] if len(args) == 1 and dataclasses.is_dataclass(args[0]) else None


_SECTIONS = ("meta", "operating", "gear_pair", "groove", "ring", "web", "bearing", "shafts")


def _moved_keys(data: dict[str, Any], source: str, problems: list[Problem]) -> dict[str, Any]:
    """Read the keys that moved from ``[gear_pair.modifications]`` to ``[gear_pair.errors]`` from
    their old place, with a ``FutureWarning`` naming the new key; two different nonzero values in
    both places are a problem (a zero in the new place is the default a round trip writes)."""
    gp = data.get("gear_pair")
    mods = gp.get("modifications") if isinstance(gp, dict) else None
    if not isinstance(mods, dict) or not any(k in mods for k in MOVED_TO_ERRORS):
        return data
    gp, mods = dict(gp), dict(mods)
    errs = gp.get("errors", {})
    errs = dict(errs) if isinstance(errs, dict) else errs
    for key in MOVED_TO_ERRORS:
        if key not in mods:
            continue
        value = mods.pop(key)
        if isinstance(errs, dict) and errs.get(key, 0.0) not in (0.0, value):
            problems.append(Problem(f"gear_pair.modifications.{key}", value,
                                    f"is also given as gear_pair.errors.{key} = {errs[key]}: give it once, "
                                    "in [gear_pair.errors]"))
            continue
        warnings.warn(f"{source}: gear_pair.modifications.{key} is deprecated: it is an error, not a modification; "
                      f"write it as gear_pair.errors.{key} (read from the old place this time)", FutureWarning,
                      stacklevel=4)
        if isinstance(errs, dict):
            errs[key] = value
    gp["modifications"], gp["errors"] = mods, errs
    return {**data, "gear_pair": gp}


def shipped_designs() -> list[str]:
    """Names of the designs shipped in ``webgear/physics/data`` (the file stems: ``reference``, ...)."""
    root = resources.files("webgear.physics") / "data"
    return sorted(f.name[: -len(".toml")] for f in root.iterdir()
                  if f.name.endswith(".toml") and f.is_file() and "[meta]" in f.read_text(encoding="utf-8"))


def shipped_design(name: str) -> Design:
    """A shipped design by name (``webgear/physics/data/NAME.toml``), freshly loaded."""
    names = shipped_designs()
    if name not in names:
        raise DesignError(Problem("design", name, "is not a shipped design; shipped: " + ", ".join(names)))
    with resources.as_file(resources.files("webgear.physics") / "data" / f"{name}.toml") as p:
        return Design.from_toml(p)


def reference_design() -> Design:
    """The shipped reference design (``webgear/physics/data/reference.toml``), freshly loaded."""
    return shipped_design("reference")


def load_design(which: str | Path) -> Design:
    """A shipped design by name (``"reference"``; see ``shipped_designs``), else a path to a
    TOML file (a string or ``os.PathLike``). A name wins over a file of the same name in the
    working folder (write ``./reference`` for that file)."""
    import os
    if not isinstance(which, (str, os.PathLike)):
        raise DesignError(Problem("design", shown(which), "must be a shipped design's name ("
                                  + ", ".join(shipped_designs()) + ") or a path to a design TOML file"))
    text = str(which)
    if isinstance(which, str) and text in shipped_designs():
        return shipped_design(text)
    if not Path(text).exists() and "/" not in text and "\\" not in text and not text.endswith(".toml"):
        raise DesignError(Problem("design", text, "is neither a design file nor a shipped design ("
                                  + ", ".join(shipped_designs()) + ")"))
    return Design.from_toml(which)
