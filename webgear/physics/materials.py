"""Material records and the built-in library.

A ``Material`` is isotropic linear elastic: density plus exactly two of Young's modulus E,
shear modulus G and Poisson's ratio nu (the third follows from G = E / (2 (1 + nu))), a
damping ratio for the ring/shaft dampers of seed Eq. 33 and an allowable shear stress for
the ring's stress margin. Each carries a note saying where its numbers come from.

The seed paper's four ring materials are given as printed, including the Ni40Cr20Co20Mo
modulus of 1950 MPa, which is a strength-level figure (the ultimate strength of such
Co-Cr-Ni-Mo spring alloys), not a modulus; ``ni40cr20co20mo_physical`` carries the modulus
of the real alloy family (about 210 GPa). The printed entry is kept to reproduce the seed's
studies but marked ``physical = False``: a 1.95 GPa modulus with a superalloy's 450 MPa
allowable is a combination no real material has, and a design search would pick it for being
impossibly good. ``search_catalogue`` (the materials a design search chooses from) leaves such
entries out unless asked.

Between rubber (MPa) and metals (100 GPa) the library has four sourced engineering materials:
a cast polyurethane elastomer (30 MPa), PEEK (3.7 GPa), a quasi-isotropic E-glass/epoxy
laminate (19 GPa) and Ti-6Al-4V (114 GPa).

Damping ratios and allowables (sources):

* Metals, xi = 0.02: assembly-level damping of bolted/clamped steel and copper-alloy
  connections as used in gear-dynamics models (the material loss factor alone is ~1e-3;
  joints dominate). Kahraman & Singh (1991) and most lumped gear-rotor models use 0.01-0.05.
* Stiff polymers and composites (PEEK, glass/epoxy), xi = 0.025: the same 0.02 of the joints
  plus the material's own xi = eta / 2 with loss factor eta ~ 0.01 (the energies dissipated
  per cycle add, and the ring stores most of the strain energy).
* Elastomers (bonded, no joint of their own), xi = tan(delta) / 2: silicone rubber
  tan(delta) ~ 0.1-0.4 at room temperature and 10-1000 Hz (Gent, *Engineering with Rubber*,
  3rd ed., 2012, ch. 3), xi = 0.15; the polyurethane's from its rebound resilience R
  (ASTM D2632), R = exp(-pi tan(delta)) (the energy returned in one half cycle of a
  viscously damped oscillator, exp(-2 pi xi)), xi = 0.10.
* Allowable shear stresses are static design values: half the torsional yield
  tau_y = sigma_y / sqrt(3) (von Mises) for the metals and PEEK, with sigma_y from the supplier
  data or standard named per entry; for the elastomers, the shear stress at the 50 % design
  shear strain commonly used for bonded rubber springs (Gent 2012, ch. 8), tau = G * 0.5; for
  the laminate, half its first-ply failure stress in in-plane shear (maximum-stress criterion).
  Creep, temperature and fatigue are not in these numbers: a campaign's safety factor covers
  them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from .errors import DesignError, InputError, Problem

RIGID = "rigid"
"""Reserved ring-material name: rim and web joined rigidly (the seed's case without elastic web)."""

_MODULI = ("youngs_modulus_Pa", "shear_modulus_Pa", "poisson_ratio")


@dataclass(frozen=True)
class Material:
    """An isotropic elastic material.

    Parameters
    ----------
    name : str
        Library key.
    density_kg_per_m3 : float
        Mass density, kg/m^3.
    youngs_modulus_Pa, shear_modulus_Pa, poisson_ratio : float or None
        Give exactly two; the third is derived. Pa, Pa, dimensionless.
    damping_ratio : float
        Viscous damping ratio of dampers made of this material (seed Eq. 33), -.
    allowable_shear_stress_Pa : float
        Static allowable shear stress for margins, Pa.
    source : str
        Where the numbers come from.
    physical : bool
        False for an entry no real material matches (kept to reproduce a study, as the seed's
        as-printed Ni alloy); ``search_catalogue`` leaves it out unless asked.
    unphysical_reason : str
        Why it is not physical; required when ``physical`` is False, empty otherwise.
    """

    name: str
    density_kg_per_m3: float
    youngs_modulus_Pa: float | None = None
    shear_modulus_Pa: float | None = None
    poisson_ratio: float | None = None
    damping_ratio: float = 0.02
    allowable_shear_stress_Pa: float = 0.0
    source: str = ""
    physical: bool = True
    unphysical_reason: str = ""
    defined_by: tuple[str, str] = field(default=("", ""), compare=False, repr=False)

    def __post_init__(self) -> None:
        problems: list[Problem] = []
        given = [k for k in _MODULI if getattr(self, k) is not None]
        for k in ("density_kg_per_m3", *given, "damping_ratio", "allowable_shear_stress_Pa"):
            v = getattr(self, k)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                problems.append(Problem(k, v, "must be a finite number", _unit(k)))
        problems += _flag_problems(self.physical, self.unphysical_reason)
        if problems:
            raise DesignError(problems, context=f"material '{self.name}'")
        if len(given) != 2:
            raise DesignError(Problem(
                "moduli", ", ".join(given) or "none",
                "give exactly two of youngs_modulus_Pa, shear_modulus_Pa, poisson_ratio"),
                context=f"material '{self.name}'")
        E, G, nu = self.youngs_modulus_Pa, self.shear_modulus_Pa, self.poisson_ratio
        if "poisson_ratio" not in given:
            nu = E / (2.0 * G) - 1.0
        elif "shear_modulus_Pa" not in given:
            G = E / (2.0 * (1.0 + nu))
        else:
            E = 2.0 * G * (1.0 + nu)
        rho, tau = self.density_kg_per_m3, self.allowable_shear_stress_Pa
        for k, v, ok, allowed in (
            ("density_kg_per_m3", rho, 0 < rho <= 25_000,
             "must be > 0" if rho <= 0 else "must be <= 25000 (osmium, the densest element, is 22,590)"),
            ("youngs_modulus_Pa", E, 0 < E <= 1.2e12,
             "must be > 0" if E <= 0 else "must be <= 1.2e12 (diamond, the stiffest solid, is about 1.1e12)"),
            ("shear_modulus_Pa", G, G > 0, "must be > 0"),
            ("poisson_ratio", nu, -1.0 < nu < 0.5, "must be in (-1, 0.5) for a stable isotropic solid"),
            ("damping_ratio", self.damping_ratio, 0 <= self.damping_ratio < 1, "must be in [0, 1)"),
            ("allowable_shear_stress_Pa", tau, 0 < tau and (tau <= G or not self.physical),
             "must be > 0" if tau <= 0 else f"must be <= the shear modulus {G:.4g} Pa: an allowable shear strain "
             "above 1 (45 deg of shear) is far outside the linear-elastic ring model (or mark the material "
             "physical = false)"),
        ):
            if not ok:
                problems.append(Problem(k, v, allowed, _unit(k)))
        if problems:
            raise DesignError(problems, context=f"material '{self.name}'")
        object.__setattr__(self, "defined_by", tuple(given))
        object.__setattr__(self, "youngs_modulus_Pa", float(E))
        object.__setattr__(self, "shear_modulus_Pa", float(G))
        object.__setattr__(self, "poisson_ratio", float(nu))
        object.__setattr__(self, "density_kg_per_m3", float(self.density_kg_per_m3))

    @property
    def E(self) -> float:
        """Young's modulus, Pa."""
        return float(self.youngs_modulus_Pa)

    @property
    def G(self) -> float:
        """Shear modulus, Pa."""
        return float(self.shear_modulus_Pa)

    @property
    def nu(self) -> float:
        """Poisson's ratio, -."""
        return float(self.poisson_ratio)

    @property
    def rho(self) -> float:
        """Density, kg/m^3."""
        return self.density_kg_per_m3

    def to_dict(self) -> dict[str, Any]:
        """The TOML table of this material, with the two moduli it was defined by."""
        out: dict[str, Any] = {"density_kg_per_m3": self.density_kg_per_m3}
        for k in self.defined_by:
            out[k] = getattr(self, k)
        out["damping_ratio"] = self.damping_ratio
        out["allowable_shear_stress_Pa"] = self.allowable_shear_stress_Pa
        if self.source:
            out["source"] = self.source
        if not self.physical:
            out["physical"] = False
            out["unphysical_reason"] = self.unphysical_reason
        return out

    def summary(self) -> dict[str, Any]:
        """All properties, derived ones included (for listings and JSON)."""
        return {"name": self.name, "density_kg_per_m3": self.rho, "youngs_modulus_Pa": self.E,
                "shear_modulus_Pa": self.G, "poisson_ratio": self.nu, "damping_ratio": self.damping_ratio,
                "allowable_shear_stress_Pa": self.allowable_shear_stress_Pa,
                "defined_by": list(self.defined_by), "source": self.source,
                "physical": self.physical, "unphysical_reason": self.unphysical_reason}


def _flag_problems(physical: Any, reason: Any) -> list[Problem]:
    """The ``physical`` flag is a bool, and an unphysical entry says why (a physical one does not)."""
    if not isinstance(physical, bool):
        return [Problem("physical", physical, "must be true or false")]
    if not isinstance(reason, str):
        return [Problem("unphysical_reason", reason, "must be a string")]
    if not physical and not reason.strip():
        return [Problem("unphysical_reason", reason, "is required with physical = false: say why no real "
                        "material has these properties")]
    if physical and reason:
        return [Problem("unphysical_reason", reason, "applies only with physical = false")]
    return []


def _unit(key: str) -> str:
    return {"density_kg_per_m3": "kg/m^3", "youngs_modulus_Pa": "Pa", "shear_modulus_Pa": "Pa",
            "allowable_shear_stress_Pa": "Pa"}.get(key, "-")


_TABLE_KEYS = ("density_kg_per_m3", *_MODULI, "damping_ratio", "allowable_shear_stress_Pa", "source",
               "physical", "unphysical_reason")


def material_from_table(name: str, table: Any) -> Material:
    """A ``Material`` from a TOML table ``[materials.NAME]``; errors name the key."""
    if not isinstance(table, dict):
        raise DesignError(Problem(f"materials.{name}", table, "must be a table"))
    import difflib
    unknown = [Problem(f"materials.{name}.{k}", table[k], "is not a known key",
                       hint=(lambda c: f"did you mean '{c[0]}'?" if c else "valid keys: " + ", ".join(_TABLE_KEYS))(
                           difflib.get_close_matches(k, _TABLE_KEYS, n=1, cutoff=0.5)))
               for k in table if k not in _TABLE_KEYS]
    if unknown:
        raise DesignError(unknown)
    if "density_kg_per_m3" not in table:
        raise DesignError(Problem(f"materials.{name}.density_kg_per_m3", "<missing>", "is required", "kg/m^3"))
    if "allowable_shear_stress_Pa" not in table:
        raise DesignError(Problem(f"materials.{name}.allowable_shear_stress_Pa", "<missing>", "is required", "Pa"))
    try:
        return Material(name=name, **table)
    except DesignError as err:
        raise err.prefixed(f"materials.{name}") from None


def _builtin() -> dict[str, Material]:
    metal = ("assembly damping ratio 0.02 (bolted/clamped metal joints, typical of lumped "
             "gear-rotor models); allowable shear = 0.5 * sigma_y / sqrt(3)")
    return {m.name: m for m in (
        Material("beryllium_copper", 8300.0, youngs_modulus_Pa=130e9, poisson_ratio=0.35,
                 damping_ratio=0.02, allowable_shear_stress_Pa=300e6,
                 source="seed paper (E, nu, rho); C17200 TH04 sigma_y ~ 1040 MPa (Materion data); " + metal),
        Material("ni40cr20co20mo", 8400.0, youngs_modulus_Pa=1950e6, poisson_ratio=0.25,
                 damping_ratio=0.02, allowable_shear_stress_Pa=450e6,
                 source="seed paper as printed: 1950 MPa is a strength-level figure, not a modulus; "
                        "allowable from sigma_y ~ 1560 MPa (0.8 R_m of a 1950 MPa alloy); " + metal,
                 physical=False,
                 unphysical_reason="the seed's modulus as printed (1.95 GPa, a strength-level figure) with a "
                                   "superalloy's 450 MPa allowable: no real material is this compliant and this "
                                   "strong (allowable shear strain 0.58); kept to reproduce the seed's studies, "
                                   "ni40cr20co20mo_physical is the real alloy"),
        Material("ni40cr20co20mo_physical", 8400.0, youngs_modulus_Pa=210e9, poisson_ratio=0.29,
                 damping_ratio=0.02, allowable_shear_stress_Pa=450e6,
                 source="corrected modulus of Co-Cr-Ni-Mo spring alloys (Elgiloy/MP35N family, "
                        "E 200-235 GPa, nu ~0.29); allowable as for the printed entry; " + metal),
        Material("spring_steel", 7850.0, youngs_modulus_Pa=200e9, shear_modulus_Pa=74.1e9,
                 damping_ratio=0.02, allowable_shear_stress_Pa=470e6,
                 source="seed paper (E, G, rho); 60Si2MnA quenched and tempered sigma_y ~ 1630 MPa "
                        "(GB/T 1222); " + metal),
        Material("silicone_rubber", 1100.0, youngs_modulus_Pa=6e6, poisson_ratio=0.47,
                 damping_ratio=0.15, allowable_shear_stress_Pa=1.0e6,
                 source="seed paper (E, nu, rho); damping ratio = tan(delta)/2 with tan(delta) ~ 0.3 "
                        "and allowable = G * 0.5 design shear strain (Gent, Engineering with Rubber, 2012)"),
        Material("gear_steel", 7850.0, youngs_modulus_Pa=206e9, poisson_ratio=0.30,
                 damping_ratio=0.02, allowable_shear_stress_Pa=250e6,
                 source="case-hardened gear steel (18CrNiMo7-6 core sigma_y ~ 850 MPa, ISO 6336-5); " + metal),
        *_engineering_materials(metal),
    )}


def _engineering_materials(metal: str) -> tuple[Material, ...]:
    """The sourced materials between rubber and metals (they fill the MPa-to-100 GPa gap)."""
    joints = ("damping ratio 0.025 = 0.02 of the joints (as the metals) + eta/2 of the material with "
              "loss factor eta ~ 0.01")
    return (
        Material("polyurethane_93a", 1150.0, youngs_modulus_Pa=30e6, poisson_ratio=0.498,
                 damping_ratio=0.10, allowable_shear_stress_Pa=5.0e6,
                 source="cast polyether/TDI polyurethane elastomer, 93 Shore A (ASTM D2240). E: small-strain "
                        "Young's modulus from hardness by Gent's relation (Trans. IRI 34, 1958, 46) "
                        "E = 0.0981 (56 + 7.62 S) / (0.1375 (254 - 2.54 S)) MPa = 30.7 MPa at S = 93, 30 MPa used (21 MPa at "
                        "90 A, 44 MPa at 95 A); datasheets give only secant moduli (100 % modulus 8-14 MPa). "
                        "nu = 0.5 - E / (6 K) with the bulk modulus of elastomers K ~ 2-3 GPa (Gent, "
                        "Engineering with Rubber, 2012, ch. 3): 0.4975-0.4983. rho: specific gravity 1.10-1.20 "
                        "of cast polyether PU 90-95 A (manufacturers' datasheets, e.g. Lanxess Adiprene). "
                        "Damping ratio = tan(delta)/2 = 0.10 with tan(delta) = -ln(R)/pi = 0.20 from a Bashore "
                        "rebound R ~ 53 % (ASTM D2632; datasheets of 90-95 A cast PU give 40-60 %). Allowable = "
                        "G * 0.5 static design shear strain, the rule of the library's silicone (Gent 2012, ch. 8)"),
        Material("peek", 1300.0, youngs_modulus_Pa=3.7e9, poisson_ratio=0.40,
                 damping_ratio=0.025, allowable_shear_stress_Pa=28.3e6,
                 source="unfilled PEEK (Victrex PEEK 450G datasheet: density 1.30 g/cm^3, tensile modulus "
                        "3.5-4.0 GPa by edition (ISO 527), 3.7 GPa used; tensile yield stress 98 MPa at 23 C; "
                        "Tg 143 C); nu = 0.40 (typical of unfilled PEEK, 0.38-0.40), so G = 1.32 GPa; "
                        + joints + " (DMA of semicrystalline PEEK at 23 C, below Tg); allowable = 0.5 * "
                        "sigma_y / sqrt(3) = 28.3 MPa, the metals' rule (the datasheet's shear strength, "
                        "53 MPa, is close to sigma_y / sqrt(3) = 56.6 MPa). Creep and the fall of yield with "
                        "temperature (about 2/3 of it at 100 C) are for a campaign's safety factor"),
        Material("glass_epoxy_qi", 1800.0, youngs_modulus_Pa=18.96e9, poisson_ratio=0.2695,
                 damping_ratio=0.025, allowable_shear_stress_Pa=37e6,
                 source="quasi-isotropic [0/+45/-45/90]s E-glass/epoxy laminate, Scotchply 1002 lamina "
                        "(Tsai & Hahn, Introduction to Composite Materials, 1980: E1 38.6, E2 8.27, G12 4.14 "
                        "GPa, nu12 0.26, Vf 0.45, rho 1.80 g/cm^3; strengths Y 31, S 72 MPa). E and nu are the "
                        "in-plane laminate values from the Tsai-Pagano invariants, E = (U1^2 - U4^2)/U1, "
                        "nu = U4/U1 (so G = (U1 - U4)/2 = 7.47 GPa). The isotropic model is an approximation: "
                        "torsion of the ring shears the laminate in its plane (G right), but the through-"
                        "thickness moduli are matrix-dominated (E3 ~ E2, G13 ~ G12), so the ring's radial and "
                        "transverse-shear stiffness are overestimated, up to about 2x. " + joints
                        + " (glass/epoxy laminates, Gibson, Principles of Composite Material Mechanics, "
                        "ch. 8); allowable = 0.5 * first-ply failure in in-plane shear, 74.6 MPa (transverse "
                        "tension Y in the -45 plies, maximum-stress criterion)"),
        Material("ti6al4v", 4430.0, youngs_modulus_Pa=113.8e9, poisson_ratio=0.342,
                 damping_ratio=0.02, allowable_shear_stress_Pa=239e6,
                 source="Ti-6Al-4V (grade 5), annealed: E 113.8 GPa, nu 0.342, rho 4430 (ASM Handbook vol. 2 / "
                        "MatWeb), G = E / 2(1 + nu) = 42.4 GPa (MMPDS: 42.7 GPa); sigma_y = 828 MPa, the "
                        "minimum of ASTM B265 grade 5 / AMS 4911 (typical 880); " + metal),
    )


def builtin_materials() -> dict[str, Material]:
    """A fresh copy of the built-in library, keyed by name."""
    return _builtin()


SEED_RING_MATERIALS = ("beryllium_copper", "ni40cr20co20mo", "spring_steel", "silicone_rubber")
"""The four ring materials the seed compares (Fig. 10, Table 3)."""


def library(extra: dict[str, Material] | None = None) -> dict[str, Material]:
    """The built-in library plus user materials (a user entry may not shadow a built-in)."""
    lib = _builtin()
    for name, mat in (extra or {}).items():
        if name in lib or name == RIGID:
            raise DesignError(Problem(f"materials.{name}", name,
                                      "shadows a built-in material; choose another name"))
        lib[name] = mat
    return lib


def search_catalogue(extra: dict[str, Material] | None = None, *,
                     include_unphysical: bool = False) -> dict[str, Material]:
    """The materials a design search may choose a ring from, keyed by name.

    The library's physical materials plus the user's own (``extra``, e.g. a design's
    ``[materials.NAME]`` tables, ``Design.materials``; a user entry may not shadow a built-in).
    Entries marked ``physical = False`` (the seed's as-printed ``ni40cr20co20mo``, or a user's)
    are left out: an optimiser would pick them for being impossibly good. ``include_unphysical``
    puts them back (to reproduce the seed's studies). ``"rigid"`` is not a material: a search
    that offers it adds it itself.
    """
    from .argcheck import mapping_or_none
    mapping_or_none(extra, "extra", "Material by name (e.g. Design.materials)")
    if extra and not all(isinstance(m, Material) for m in extra.values()):
        raise InputError(Problem("extra", "<dict>", "must map names to Material objects (e.g. Design.materials)"))
    if not isinstance(include_unphysical, bool):
        raise InputError(Problem("include_unphysical", include_unphysical, "must be True or False"))
    return {n: m for n, m in library(extra).items() if include_unphysical or m.physical}


def load_materials(path: str) -> dict[str, Material]:
    """User materials from a TOML file of ``[materials.NAME]`` (or top-level ``[NAME]``) tables."""
    from .tomlio import read_toml
    data = read_toml(path)
    tables = data.get("materials", data)
    problems: list[Problem] = []
    out: dict[str, Material] = {}
    for name, table in tables.items():
        try:
            out[name] = material_from_table(name, table)
        except DesignError as err:
            problems.extend(err.problems)
    if problems:
        raise DesignError(problems, context=str(path))
    return out
