"""From per-scenario values to what optuna is told: objectives, constraints, feasibility.

``reduce_outputs`` takes, for n candidates at S scenarios, the learned outputs (n, S) with their
std (or None for full-model values), the period-1 probability (n, S), the exact ring quantities
at the design torque (n,) and the buildability (n,), and gives an ``Evaluation``:

- derived outputs per scenario: ``dlc_max`` = max of the halves, likewise ``lsc_max``,
  ``rms_acceleration_max``, ``contact_loss_max``, ``spline_engagement_max``; the std of a
  maximum is the std of the half that is larger;
- objectives reduced over the scenarios: robust and envelope the maximum, mean the mean,
  nominal the nominal scenario. Their std: robust/envelope the std of the worst scenario's
  value; mean the mean of the scenarios' stds (the ensemble's errors at neighbouring inputs are
  strongly correlated, and the mean of the stds is the fully correlated value: independent
  errors would give the smaller sqrt(sum std^2) / S); ``web_mass_kg`` is exact (std 0);
- exact constraints (``ExactLimits``) from the exact quantities, learned ones pessimistically:
  the worst over the scenarios of mean + k std ("<=") or mean - k std (">="); with std None
  the plain values (how the verification reuses it);
- ``violations`` (n, c) in optuna's convention (<= 0 feasible): (value - limit) / |limit|
  ("<="), (limit - value) / |limit| (">="), unscaled for a zero limit; a design that cannot be
  built has the violation 1 in ``buildable``, in its exact constraints the values of its
  geometry (a graded distance for the sampler) and 1 in every learned one (no prediction).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Mapping

import numpy as np

from webgear.physics.errors import InputError, Problem

from .specs import CampaignSpec, ObjectiveSpec

DERIVED = {"dlc_max": ("dlc_1", "dlc_2"), "lsc_max": ("lsc_1", "lsc_2"),
           "rms_acceleration_max": ("rms_acceleration_1_m_per_s2", "rms_acceleration_2_m_per_s2"),
           "contact_loss_max": ("contact_loss_fraction_1", "contact_loss_fraction_2"),
           "spline_engagement_max": ("spline_engagement_fraction_1", "spline_engagement_fraction_2")}
EXACT_OBJECTIVES = ("web_mass_kg",)
PERIOD1 = "period1_probability"
UNBUILDABLE_VIOLATION = 1.0


def objective_names(obj: ObjectiveSpec) -> tuple[str, ...]:
    """The objectives of ``obj``: its output, and its secondary when it has one."""
    return (obj.output,) + ((obj.secondary,) if obj.secondary else ())


@dataclass
class ConstraintValue:
    """One constraint for n candidates: ``value`` (n,), ``limit``, ``sense`` ("<=" or ">="),
    ``satisfied`` (n,), and whether it is ``exact`` or learned."""

    name: str
    value: np.ndarray
    limit: float
    sense: str
    satisfied: np.ndarray
    exact: bool

    def violation(self) -> np.ndarray:
        """The relative violation (n,) of each candidate: (value - limit) / |limit| for "<=", the reverse for
        ">=" (by 1 when the limit is 0); <= 0 is satisfied, and a non-finite value counts as
        ``UNBUILDABLE_VIOLATION``."""
        scale = abs(self.limit) if self.limit != 0 else 1.0
        v = (self.value - self.limit if self.sense == "<=" else self.limit - self.value) / scale
        return np.where(np.isfinite(v), v, UNBUILDABLE_VIOLATION)


@dataclass
class Evaluation:
    """Objectives (n, m) with std, constraints by name, violations (n, c) (<= 0 feasible) in
    ``constraint_names`` order, feasibility (buildable and every constraint met) and reason."""

    objective_names: tuple[str, ...]
    objectives: np.ndarray
    objectives_std: np.ndarray
    constraints: dict[str, ConstraintValue]
    violations: np.ndarray
    buildable: np.ndarray
    feasible: np.ndarray
    reason: np.ndarray
    outputs: dict[str, np.ndarray] = field(default_factory=dict)   # derived + learned, per scenario (n, S)

    @property
    def constraint_names(self) -> list[str]:
        """The constraints' names, in the order of the columns of ``violations``."""
        return list(self.constraints)

    def __len__(self) -> int:
        return len(self.feasible)


def with_derived(values: Mapping[str, np.ndarray], std: Mapping[str, np.ndarray] | None
                 ) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray] | None]:
    """The values (and std) with the derived maxima of the two halves added."""
    out = {k: np.asarray(v, float) for k, v in values.items()}
    sd = None if std is None else {k: np.asarray(v, float) for k, v in std.items()}
    for name, (a, b) in DERIVED.items():
        if a in out and b in out:
            second = out[b] > out[a]
            out[name] = np.where(second, out[b], out[a])
            if sd is not None:
                sd[name] = np.where(second, sd[b], sd[a])
    return out, sd


def _reduce(kind: str, v: np.ndarray, s: np.ndarray, nominal: int | None) -> tuple[np.ndarray, np.ndarray]:
    if kind == "nominal":
        return v[:, nominal], s[:, nominal]
    if kind == "mean":
        return v.mean(axis=1), s.mean(axis=1)
    j = np.argmax(np.where(np.isnan(v), -np.inf, v), axis=1)   # robust, envelope: the worst scenario
    rows = np.arange(len(v))
    return v[rows, j], s[rows, j]


def _exact_constraints(spec: CampaignSpec, exact: Mapping[str, np.ndarray], fluctuation: float) -> list[tuple]:
    lim = spec.constraints.exact
    out = []
    if lim.shear_safety_factor is not None:
        out.append(("shear_safety_factor", exact["ring_allowable_shear_stress_Pa"] / exact["ring_max_shear_stress_Pa"],
                    lim.shear_safety_factor, ">="))
    if lim.max_windup_deg is not None:
        out.append(("max_windup_deg", np.degrees(np.abs(exact["ring_static_windup_rad"])), lim.max_windup_deg, "<="))
    if lim.ring_fits:
        # (gear root circle - ring outer diameter) / 2 over the tooth depth: >= 0 is "fits"
        out.append(("ring_fits", np.asarray(exact["ring_rim_backup_ratio"], float), 0.0, ">="))
    if lim.spline_free:
        # the spline engages at the clearance wind-up; the static torque peaks at (1 + input
        # fluctuation) x the design torque, and the wind-up is linear in torque
        peak = np.abs(exact["ring_static_windup_rad"]) * (1.0 + fluctuation)
        out.append(("spline_free", exact["ring_spline_clearance_rad"] / peak, 1.0, ">="))
    return out


def reduce_outputs(spec: CampaignSpec, nominal: int | None, outputs: Mapping[str, np.ndarray],
                   std: Mapping[str, np.ndarray] | None, proba_period1: np.ndarray | None,
                   exact: Mapping[str, np.ndarray], buildable: np.ndarray, reason: np.ndarray | None = None,
                   fluctuation: float = 0.0) -> Evaluation:
    """See the module docstring. ``fluctuation``: the base's ``operating.input_fluctuation`` (-)."""
    buildable = np.asarray(buildable, bool)
    n = len(buildable)
    vals, sd = with_derived(outputs, std)
    zeros = {k: np.zeros_like(v) for k, v in vals.items()}
    sd_or0 = zeros if sd is None else sd
    obj = spec.objective
    cols, cols_sd = [], []
    for name in objective_names(obj):
        if name in EXACT_OBJECTIVES:
            cols.append(np.asarray(exact[name], float))
            cols_sd.append(np.zeros(n))
            continue
        if name not in vals:
            raise InputError(Problem("objective.output", name, "is not an output of the model: "
                                     + ", ".join(sorted(vals))))
        v, s = _reduce(obj.kind, vals[name], sd_or0[name], nominal)
        cols.append(v)
        cols_sd.append(s)
    table: dict[str, ConstraintValue] = {}
    for name, value, limit, sense in _exact_constraints(spec, exact, fluctuation):
        # kept for a design that cannot be built (the values of its geometry): a graded violation
        # tells the sampler how far off it is
        table[name] = ConstraintValue(name, value, float(limit), sense, _ok(value, limit, sense), True)
    k = spec.constraints.k_std
    for c in spec.constraints.learned:
        value = _learned(c.name, c.sense, vals, sd, proba_period1, k)
        value = np.where(buildable, value, np.nan)
        table[c.name] = ConstraintValue(c.name, value, float(c.limit), c.sense, _ok(value, c.limit, c.sense), False)
    viol = [np.where(buildable, 0.0, UNBUILDABLE_VIOLATION)] + [c.violation() for c in table.values()]
    table = {"buildable": ConstraintValue("buildable", buildable.astype(float), 1.0, ">=", buildable.copy(), True),
             **table}
    violations = np.column_stack(viol)
    ok = buildable & np.all(violations <= 0, axis=1)
    why = np.array(["" if r is None else str(r) for r in (reason if reason is not None else [""] * n)], dtype=object)
    for i in np.flatnonzero(~ok & buildable):
        why[i] = "; ".join(f"{c.name} = {c.value[i]:.4g} (must be {c.sense} {c.limit:.4g})"
                           for c in table.values() if not c.satisfied[i])
    for i in np.flatnonzero(~buildable):
        why[i] = why[i] or "cannot be built"
    return Evaluation(objective_names(obj), np.column_stack(cols), np.column_stack(cols_sd), table, violations,
                      buildable, ok, why, vals)


def _ok(value: np.ndarray, limit: float, sense: str) -> np.ndarray:
    with np.errstate(invalid="ignore"):
        return np.asarray(value <= limit if sense == "<=" else value >= limit) & np.isfinite(value)


def _learned(name: str, sense: str, vals: Mapping[str, np.ndarray], sd: Mapping[str, np.ndarray] | None,
             proba: np.ndarray | None, k: float) -> np.ndarray:
    if name == PERIOD1:
        if proba is None:
            raise InputError(Problem("constraints.learned.period1_probability", "no probabilities",
                                     "needs proba_period1 (the verification passes 1.0 for period-1 motion, else 0.0)"))
        p = np.asarray(proba, float)
        return np.min(p, axis=1) if sense == ">=" else np.max(p, axis=1)
    if name not in vals:
        raise InputError(Problem("constraints.learned", name, "is not an output of the model: "
                                 + ", ".join(sorted(vals))))
    v = vals[name]
    s = np.zeros_like(v) if sd is None else sd[name]
    pess = v + k * s if sense == "<=" else v - k * s
    with np.errstate(invalid="ignore"):
        return np.max(pess, axis=1) if sense == "<=" else np.min(pess, axis=1)


def web_mass_kg(base: Any, cols: Mapping[str, np.ndarray]) -> np.ndarray:
    """The web node's mass of each row (``webgear.physics.bodies.web_node``): web x mass factor + the
    ring (a conical annulus: its area is linear in z, so the volume is pi h L (h + 2 rho_mean)
    exactly) + the gear-side groove shaft (half its length, as ``web_node``), kg. A quantity the
    space does not vary (no column) is the base design's."""
    def col(key: str) -> Any:
        if key in cols:
            return cols[key]
        if key == "material.density_kg_per_m3":
            mat = base.ring_material
            return 0.0 if mat is None else mat.rho
        node = base
        for part in key.split("."):
            node = getattr(node, part)
        return node

    L, d0, h = col("ring.length_m"), col("ring.min_aperture_m"), col("ring.thickness_m")
    tan_a = np.tan(np.radians(col("ring.cone_angle_deg")))
    rho_big = 0.5 * d0 + L * tan_a
    ring = col("material.density_kg_per_m3") * math.pi * h * L * (h + 2.0 * rho_big - L * tan_a)
    r_o, r_i = 0.5 * col("groove.gear.diameter_m"), 0.5 * col("groove.gear.bore_m")
    shaft = base.gear_material.rho * math.pi * (r_o ** 2 - r_i ** 2) * 0.5 * col("groove.gear.length_m")
    return base.web.mass_kg * col("web.mass_factor") + ring + shaft


def exact_of(problem: Any, params_list: list) -> tuple[dict[str, np.ndarray], np.ndarray, np.ndarray]:
    """The exact ring quantities of the candidates at the base's own operating point (the design
    torque) plus ``web_mass_kg``: (quantities, buildable, reason); one batch (``webgear.physics.ring_batch``)."""
    from webgear.physics.ring_batch import exact_batch
    cols = problem.candidate_columns(params_list)
    full = dict(problem.base_values)
    full.update(cols)
    n = len(params_list)
    full = {k: (v if np.ndim(v) else np.full(n, v, dtype=object if isinstance(v, str) else float))
            for k, v in full.items()}
    q, ok, reason = exact_batch(problem.base, full)
    q = {k: np.asarray(v, float) for k, v in q.items()}
    q["web_mass_kg"] = web_mass_kg(problem.base, full)
    return q, np.asarray(ok, bool), np.asarray(reason, dtype=object)


def from_prediction(problem: Any, pred: Any, params_list: list) -> Evaluation:
    """The Evaluation of n candidates from one ``ResponsePrediction`` of their n * S rows."""
    n, s = len(params_list), len(problem.scenarios)
    outputs = {name: pred.mean[:, j].reshape(n, s) for j, name in enumerate(pred.outputs)}
    std = {name: pred.std[:, j].reshape(n, s) for j, name in enumerate(pred.outputs)}
    exact, ok, reason = exact_of(problem, params_list)
    buildable = ok & np.asarray(pred.feasible, bool).reshape(n, s).all(axis=1)
    rs = np.asarray(pred.reason, dtype=object).reshape(n, s)
    reason = np.array([reason[i] or next((r for r in rs[i] if r), "") for i in range(n)], dtype=object)
    return reduce_outputs(problem.spec, problem.nominal_index, outputs, std, pred.proba[:, 0].reshape(n, s),
                          exact, buildable, reason, problem.base.operating.input_fluctuation)
