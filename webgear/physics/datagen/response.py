"""``dynamics.full``: the full dynamic model over a design space around a shipped design.

Each point is a set of dotted design keys (``ring.thickness_m``, ``groove.gear.bore_m``,
``gear_pair.errors.timing_error_m``, ``operating.power_kW``...) and, optionally, a *virtual
ring material* given by its properties (``material.youngs_modulus_Pa``, ``material.poisson_ratio``,
``material.density_kg_per_m3``, ``material.damping_ratio``, ``material.allowable_shear_strain``):
it is added to the design as the user material ``[materials.virtual]`` and made the ring's. The
point becomes a Design through ``Design.updated`` -- the same path and validation as a file --,
the model is built (``build_model``, ``ModelOptions`` from ``[settings.options]`` and the bearing
of ``settings.bearing``) and the batch is solved (``solve``, ``SolverSettings`` from
``[settings.solver]``; the Lyapunov estimate and the series are off unless asked for: a
dataset stores the window's metrics, and the shadow trajectory costs 2 x 100 mesh periods more).
The options default to ``mesh_reuse = true``: a worker keeps the parts of the tooth contact
analysis that no rim bore or load changes (``webgear.physics.mesh.reuse``; the same mesh to round-off),
and the resolved settings -- so the dataset manifest -- say so.

Nothing is dropped. Every point gets a ``status``:

* ``infeasible`` -- the design cannot be built (a ``DesignError``/``InputError``: a ring that does
  not fit inside the rim, a groove wider than the root circle, a radial layer that does not fit);
  the error column holds the problem text; the outputs are null;
* ``ok`` / ``not_steady`` / ``diverged`` -- how the solve ended (``webgear.physics.dynamics.Status``; the
  solver's message is kept); a diverged point's non-finite outputs are null;
* ``failed`` -- the model or the solve raised (``SolverError``), or an ok solve gave a non-finite
  output that must be finite.

The analytic ring quantities (``webgear.physics.summary.ring_summary``: stiffness, static wind-up, shear
stress and margin) are stored beside the responses, for every buildable point.

``settings.bearing``: ``"surrogate"`` (default, the seed's approach: a registered learned bearing,
``webgear.physics.plugins``; ``import webgear`` registers the bundled one), ``"reynolds"`` (the
finite-difference solver) or ``"short"`` (Ocvirk). The resolved settings carry the surrogate's
import target and the base design's digest, so a worker rebuilds exactly this evaluator.
"""

from __future__ import annotations

import hashlib
import math
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from ..errors import InputError, Problem
from ..space import Categorical, Continuous, DesignSpace
from .evaluator import checked_settings

MATERIAL = "virtual"
"""Name of the user material a point's material properties become."""

_MAT_KEYS = ("material.youngs_modulus_Pa", "material.poisson_ratio", "material.density_kg_per_m3",
             "material.damping_ratio", "material.allowable_shear_strain")

# the domain the evaluator accepts: what the design validation and the models allow (a spec
# narrows it; the reasons for its bounds are the spec's). Lengths reach 1 m: the rings and grooves
# of marine and industrial gears a metre across (the shipped marine design's ring is 257 mm).
DOMAIN = [
    Continuous("ring.length_m", 1e-4, 1.0, unit="m"), Continuous("ring.min_aperture_m", 1e-3, 1.0, unit="m"),
    Continuous("ring.thickness_m", 1e-4, 0.2, unit="m"), Continuous("ring.cone_angle_deg", 0.0, 29.9, unit="deg"),
    Categorical("ring.load_path", ("axial", "radial")),
    Continuous("ring.spline_engage_load_ratio", 1.0, 10.0),
    Continuous("groove.pinion.diameter_m", 1e-3, 1.0, unit="m"), Continuous("groove.pinion.length_m", 1e-4, 1.0, unit="m"),
    Continuous("groove.gear.diameter_m", 1e-3, 1.0, unit="m"), Continuous("groove.gear.length_m", 1e-4, 1.0, unit="m"),
    Continuous("groove.gear.bore_m", 0.0, 1.0, unit="m"),
    Continuous("web.mass_factor", 1e-3, 1e3),
    Continuous("gear_pair.errors.timing_error_m", -1e-4, 1e-4, unit="m"),
    Continuous("operating.speed_rpm", 100.0, 30000.0, unit="rpm"),
    Continuous("operating.power_kW", 1.0, 5000.0, unit="kW"),
    Continuous("material.youngs_modulus_Pa", 1e5, 1e12, unit="Pa"),
    Continuous("material.poisson_ratio", 0.0, 0.499),
    Continuous("material.density_kg_per_m3", 100.0, 25000.0, unit="kg/m^3"),  # a material's own bound
    Continuous("material.damping_ratio", 0.0, 0.99),
    Continuous("material.allowable_shear_strain", 1e-5, 1.0, doc="allowable shear stress / G"),
]

RESPONSE_OUTPUTS = {
    "dlc_1": "-", "dlc_2": "-", "lsc_1": "-", "lsc_2": "-", "imbalance": "-", "mean_load_imbalance": "-",
    "rms_acceleration_1_m_per_s2": "m/s^2", "rms_acceleration_2_m_per_s2": "m/s^2",
    "contact_loss_fraction_1": "-", "contact_loss_fraction_2": "-",
    "spline_engagement_fraction_1": "-", "spline_engagement_fraction_2": "-",
    "thrust_film_min_ratio": "-", "static_mesh_share_1": "-",
    "motion_period_forcing_periods": "-", "lyapunov_per_s": "1/s",
    "transient_periods": "-", "window_periods": "-",
}
ANALYTIC_OUTPUTS = {
    "ring_axial_stiffness_N_per_m": "N/m", "ring_torsional_stiffness_Nm_per_rad": "N m/rad",
    "ring_lateral_stiffness_N_per_m": "N/m", "ring_static_windup_rad": "rad",
    "ring_max_shear_stress_Pa": "Pa", "ring_shear_stress_margin": "-",
}
LABELS = {"motion": "period-k, quasi-periodic, chaotic or not settled"}
# null where the quantity does not exist: no thrust films on a located pinion, no Lyapunov
# estimate unless asked for, no period for a motion that is not periodic
NULLABLE = frozenset({"thrust_film_min_ratio", "lyapunov_per_s", "motion_period_forcing_periods"})
GROUPS = {"dlc": ["dlc_1", "dlc_2"], "lsc": ["lsc_1", "lsc_2"],
          "rms_acceleration": ["rms_acceleration_1_m_per_s2", "rms_acceleration_2_m_per_s2"],
          "analytic": list(ANALYTIC_OUTPUTS)}
BEARINGS = ("surrogate", "reynolds", "short")
_SETTING_DEFAULTS = {"base_design": "located", "base_design_digest": None, "bearing": "surrogate",
                     "bearing_loader": None, "options": {}, "solver": {}}
SOLVER_DEFAULTS = {"lyapunov": False, "record_series": False}
# the LTCA from its bore- and load-independent parts kept per worker (webgear.physics.mesh.reuse): the same
# mesh to round-off (tests/validation/test_mesh_reuse.py), 0.1 s instead of 0.45 s per design
OPTIONS_DEFAULTS = {"mesh_reuse": True}


def design_digest(design: Any) -> str:
    """A short hash of a design's TOML text (a dataset records its base design by it)."""
    return hashlib.sha256(design.to_toml().encode()).hexdigest()[:16]


def material_problems(space: DesignSpace) -> list[Problem]:
    """A virtual material is all five properties or none."""
    given = [k for k in _MAT_KEYS if k in space.names]
    if not given or len(given) == len(_MAT_KEYS):
        return []
    return [Problem(f"variables.{k}", "<missing>", "must be declared with the other material properties "
                    "(a virtual ring material needs all of " + ", ".join(_MAT_KEYS) + ")")
            for k in _MAT_KEYS if k not in given]


def base_design_of(which: str) -> Any:
    """A dataset's base design: a shipped design's name, or a design file (an absolute path, or
    one relative to the working folder; a campaign writes its base there, RUN_DIR/base.toml)."""
    from ..design import Design, shipped_design, shipped_designs
    if which in shipped_designs() or not which.endswith(".toml"):
        return shipped_design(which)
    if not Path(which).is_file():
        raise InputError(Problem("settings.base_design", which, "is not a shipped design and no such design file exists"))
    return Design.from_toml(which)


def resolve_settings(settings: Mapping[str, Any]) -> tuple[dict[str, Any], Any, Any, Any]:
    """Checked, resolved settings and (base design, ModelOptions, SolverSettings)."""
    from ..dynamics.settings import ModelOptions, SolverSettings
    s = checked_settings("dynamics.full", settings, _SETTING_DEFAULTS)
    problems: list[Problem] = []
    try:
        base = base_design_of(s["base_design"]) if isinstance(s["base_design"], str) else None
    except InputError as err:
        base = None
        problems += [Problem("settings.base_design", s["base_design"], p.allowed) for p in err.problems]
    if base is None and not problems:
        problems.append(Problem("settings.base_design", s["base_design"], "must name a shipped design or a design file"))
    if base is not None and s["base_design_digest"] not in (None, design_digest(base)):
        problems.append(Problem("settings.base_design_digest", s["base_design_digest"], f"differs from the design "
                                f"'{s['base_design']}' here ({design_digest(base)}): another physics version or "
                                "another file"))
    if s["bearing"] not in BEARINGS:
        problems.append(Problem("settings.bearing", s["bearing"], "must be one of " + ", ".join(BEARINGS)))
    loader = s["bearing_loader"]
    if s["bearing"] == "surrogate" and loader is None:
        from ..plugins import bearing_target
        try:
            loader = bearing_target("surrogate", "settings.bearing")
        except InputError as err:
            problems += err.problems
    opts = sol = None
    for key, cls, extra in (("options", ModelOptions, OPTIONS_DEFAULTS), ("solver", SolverSettings, SOLVER_DEFAULTS)):
        t = s[key]
        if not isinstance(t, Mapping) or (key == "options" and "bearing" in t):
            problems.append(Problem(f"settings.{key}", t, f"must be a table of {cls.__name__} fields"
                                    + (" (the bearing is settings.bearing)" if key == "options" else "")))
            continue
        try:
            obj = cls().updated(**{**extra, **t})
        except InputError as err:
            problems += [Problem(f"settings.{key}.{p.field.split('.', 1)[-1]}", p.value, p.allowed, p.unit)
                         for p in err.problems]
            continue
        if key == "options":
            opts = obj
        else:
            sol = obj
    if problems:
        raise InputError(problems, "dataset spec")
    from dataclasses import asdict
    resolved = {"base_design": s["base_design"], "base_design_digest": design_digest(base), "bearing": s["bearing"],
                "bearing_loader": loader if s["bearing"] == "surrogate" else None,
                "options": {k: v for k, v in asdict(opts).items() if k != "bearing"}, "solver": asdict(sol)}
    return resolved, base, opts, sol


def design_of(base: Any, point: Mapping[str, Any]) -> Any:
    """The Design of one point: ``base`` updated with the point's design keys and, when it has
    material properties, the virtual material ``[materials.virtual]`` as its ring's material.
    A design that cannot be built raises ``DesignError`` (or ``InputError``)."""
    plain = {k: (v.item() if isinstance(v, np.generic) else v) for k, v in point.items()}
    changes = {k: v for k, v in plain.items() if not k.startswith("material.")}
    if "material.youngs_modulus_Pa" in plain:
        E, nu = float(plain["material.youngs_modulus_Pa"]), float(plain["material.poisson_ratio"])
        G = E / (2.0 * (1.0 + nu))
        table = {"density_kg_per_m3": float(plain["material.density_kg_per_m3"]), "youngs_modulus_Pa": E,
                 "poisson_ratio": nu, "damping_ratio": float(plain["material.damping_ratio"]),
                 "allowable_shear_stress_Pa": float(plain["material.allowable_shear_strain"]) * G,
                 "source": "virtual material of a dataset point (allowable = allowable shear strain x G)"}
        changes["materials"] = {**{k: m.to_dict() for k, m in base.materials.items()}, MATERIAL: table}
        changes["ring.material"] = MATERIAL
    return base.updated(changes)


def analytic_of(design: Any) -> dict[str, float]:
    """The exact ring quantities of ``design`` (``ring_summary``)."""
    from ..summary import ring_summary
    r = ring_summary(design)
    if r["rigid"]:
        return {k: math.nan for k in ANALYTIC_OUTPUTS}
    return {"ring_axial_stiffness_N_per_m": r["axial_stiffness_N_per_m"],
            "ring_torsional_stiffness_Nm_per_rad": r["torsional_stiffness_Nm_per_rad"],
            "ring_lateral_stiffness_N_per_m": r["lateral_stiffness_N_per_m"],
            "ring_static_windup_rad": math.radians(r["static_windup_deg"]),
            "ring_max_shear_stress_Pa": r["max_shear_stress_Pa"], "ring_shear_stress_margin": r["shear_stress_margin"]}


def response_columns(r: Any) -> dict[str, np.ndarray]:
    """The stored outputs of a batch Response."""
    mean = np.asarray(r.mean_mesh_force_N, float)
    with np.errstate(invalid="ignore", divide="ignore"):
        mli = np.abs(mean[:, 0] - mean[:, 1]) / (0.5 * (mean[:, 0] + mean[:, 1]))
        period = np.where(r.motion_period_forcing_periods > 0, r.motion_period_forcing_periods, np.nan)
    out = {"dlc_1": r.dlc[:, 0], "dlc_2": r.dlc[:, 1], "lsc_1": r.lsc[:, 0], "lsc_2": r.lsc[:, 1],
           "imbalance": r.imbalance, "mean_load_imbalance": mli,
           "rms_acceleration_1_m_per_s2": r.rms_acceleration_m_per_s2[:, 0],
           "rms_acceleration_2_m_per_s2": r.rms_acceleration_m_per_s2[:, 1],
           "contact_loss_fraction_1": r.contact_loss_fraction[:, 0],
           "contact_loss_fraction_2": r.contact_loss_fraction[:, 1],
           "spline_engagement_fraction_1": r.spline_engagement_fraction[:, 0],
           "spline_engagement_fraction_2": r.spline_engagement_fraction[:, 1],
           "thrust_film_min_ratio": r.thrust_film_min_ratio, "static_mesh_share_1": r.static_mesh_share[:, 0],
           "motion_period_forcing_periods": period, "lyapunov_per_s": r.lyapunov_per_s,
           "transient_periods": r.transient_periods, "window_periods": r.window_periods}
    return {k: np.asarray(v, dtype=float).reshape(-1) for k, v in out.items()}
