"""A campaign's search problem: what optuna searches, on which scenarios, and how a candidate
becomes surrogate columns and a full-model Design.

``SearchProblem.from_spec(spec, surrogate_space, base)`` reads a ``CampaignSpec``:

- the searched variables (``distributions()``): the space's non-uncertain variables (or the
  campaign's subset), with the campaign's narrower bounds, on a log scale where the space is
  log; the ring material as one categorical ``ring.material`` over the catalogue
  (``webgear.optimize.catalogue``); variables held fixed are not searched;
- the scenarios: the Cartesian product of the objective's bands (and, for ``envelope``, the
  operating envelope); every other uncertain input at the base design's own value. With no band
  the one scenario is the base design's nominal one;
- ``columns(params_list)``: the surrogate's columns of every (candidate, scenario) row,
  candidate-major (row ``i * S + j`` is candidate i at scenario j);
- ``design(params, scenario)``: the full-model Design of one candidate.

Conditional variables: a variable that a load path ignores would be sampled only where it
matters (``CONDITIONAL``) and filled with the base value elsewhere. Measured for the located
space (tests/unit/test_optimize_problem.py::test_radial_path_uses_every_ring_variable): the
radial path (``webgear.physics.ring_radial``) uses every ring variable of the space -- the length, the
small-end aperture and the cone angle set the bonded layer's bore radius along z, the thickness
its radial extent, and the cone angle also the tan^2 a factors of torsion and axial compression;
the axial path uses the same four. So no ring variable is conditional on the load path and
``CONDITIONAL`` is empty; the mechanism stays for spaces that have one (a test exercises it).
"""

from __future__ import annotations

import itertools
from typing import Any, Mapping, Sequence

import numpy as np
import optuna

from webgear.physics.errors import InputError, Problem
from webgear.physics.space import Categorical, DesignSpace

from .catalogue import MATERIAL_PREFIX, MATERIAL_VAR, build_catalogue, material_columns, material_table, user_materials
from .config_space import is_uncertain
from .evaluation import Evaluation, objective_names, reduce_outputs
from .specs import CampaignSpec


CONDITIONAL: dict[str, tuple[str, tuple[str, ...]]] = {}
"""variable -> (parent variable, the parent's levels where it matters). Empty: see the module docstring."""


def suggest_one(trial: optuna.Trial, name: str, dist: optuna.distributions.BaseDistribution) -> Any:
    """``trial.suggest_*`` for one distribution (the public calls, so every sampler sees them)."""
    if isinstance(dist, optuna.distributions.CategoricalDistribution):
        return trial.suggest_categorical(name, list(dist.choices))
    return trial.suggest_float(name, dist.low, dist.high, log=dist.log)


def base_values(space: DesignSpace, base: Any) -> dict[str, Any]:
    """Every space variable's value in ``base`` (the material as its properties)."""
    out: dict[str, Any] = {}
    mat = base.ring_material
    for name in space.names:
        if name.startswith(MATERIAL_PREFIX):
            if mat is None:
                raise InputError(Problem("ring.material", base.ring.material, "must be an elastic material"))
            out[name] = material_columns(mat)[name]
            continue
        node = base
        for part in name.split("."):
            node = getattr(node, part)
        out[name] = node
    return out


class SearchProblem:
    """See the module docstring. Build with ``from_spec``."""

    def __init__(self, spec: CampaignSpec, space: DesignSpace, base: Any, *,
                 conditions: Mapping[str, tuple[str, tuple[str, ...]]] | None = None):
        self.spec, self.space, self.base = spec, space, base
        self.conditions = dict(CONDITIONAL if conditions is None else conditions)
        self.base_values = base_values(space, base)
        self.own_materials = user_materials(spec.materials)
        self.materials, self.excluded_materials = build_catalogue(
            space, base, self.own_materials, tuple(spec.search.materials), spec.search.include_unphysical)
        self.fixed = self._fixed()
        self.variables = self._variables()
        self._dists = self._distributions()
        self.scenario_variables, self.scenarios, self.nominal_index = self._scenarios()
        self.objectives = objective_names(spec.objective)

    @classmethod
    def from_spec(cls, spec: CampaignSpec, surrogate_space: DesignSpace, base: Any, **kw: Any) -> "SearchProblem":
        """The search problem of the campaign ``spec`` on the surrogate's space and the base design."""
        return cls(spec, surrogate_space, base, **kw)

    # --- the searched variables ----------------------------------------------------------
    def _fixed(self) -> dict[str, Any]:
        fixed = dict(self.spec.search.fixed)
        bad = [k for k in fixed if k != MATERIAL_VAR and k not in self.space.names]
        if bad:
            raise InputError([Problem(f"search.fixed.{k}", fixed[k], "is not a variable of the design space")
                              for k in bad])
        mat = fixed.get(MATERIAL_VAR)
        if mat is None and len(self.materials) == 1:
            fixed[MATERIAL_VAR] = next(iter(self.materials))
        elif mat is not None and mat not in self.materials:
            why = self.excluded_materials.get(mat, "not in the search catalogue")
            raise InputError(Problem(f"search.fixed.{MATERIAL_VAR}", mat, f"cannot be searched: {why}"))
        values = {k: v for k, v in fixed.items() if k != MATERIAL_VAR}
        if values:
            self.space.check({k: [v] for k, v in values.items()} | {n: [self.base_values[n]] for n in
                                                                    self.space.names if n not in values})
        return fixed

    def _variables(self) -> tuple[str, ...]:
        wanted = tuple(self.spec.search.variables) or tuple(n for n in self.space.names if not is_uncertain(n))
        problems, out = [], []
        for name in wanted:
            name = MATERIAL_VAR if name.startswith(MATERIAL_PREFIX) else name
            if name != MATERIAL_VAR and name not in self.space.names:
                problems.append(Problem("search.variables", name, "is not a variable of the design space"))
            elif is_uncertain(name):
                problems.append(Problem("search.variables", name, "is an uncertain input: give it a band, not a search"))
            elif name not in out and name not in self.fixed:
                out.append(name)
        if problems:
            raise InputError(problems)
        if not out:
            raise InputError(Problem("search.variables", list(wanted), "leaves no variable to search after fixing"))
        return tuple(out)

    def _distributions(self) -> dict[str, optuna.distributions.BaseDistribution]:
        out: dict[str, optuna.distributions.BaseDistribution] = {}
        problems = []
        for name in self.variables:
            if name == MATERIAL_VAR:
                out[name] = optuna.distributions.CategoricalDistribution(tuple(self.materials))
                continue
            v = self.space[name]
            if isinstance(v, Categorical):
                out[name] = optuna.distributions.CategoricalDistribution(v.levels)
                continue
            lo, hi = self.spec.search.bounds.get(name, (v.low, v.high))
            if not (v.low <= lo < hi <= v.high):
                problems.append(Problem(f"search.bounds.{name}", [lo, hi],
                                        f"must satisfy {v.low} <= low < high <= {v.high}", v.unit))
                continue
            out[name] = optuna.distributions.FloatDistribution(float(lo), float(hi), log=v.scale == "log")
        if problems:
            raise InputError(problems)
        return out

    def distributions(self) -> dict[str, optuna.distributions.BaseDistribution]:
        """Searched name -> optuna distribution (conditional ones included; see ``active``)."""
        return dict(self._dists)

    def active(self, name: str, params: Mapping[str, Any]) -> bool:
        """Whether ``name`` matters given the values chosen so far (``CONDITIONAL``)."""
        if name not in self.conditions:
            return True
        parent, levels = self.conditions[name]
        return self.value(parent, params) in levels

    def value(self, name: str, params: Mapping[str, Any]) -> Any:
        """A variable's value for a candidate: its param, else the fixed value, else the base's."""
        if name in params:
            return params[name]
        if name in self.fixed:
            return self.fixed[name]
        return self.base.ring.material if name == MATERIAL_VAR else self.base_values[name]

    def suggest(self, trial: optuna.Trial) -> dict[str, Any]:
        """Sample a candidate on an optuna trial: parents first, conditional variables only where active."""
        order = sorted(self.variables, key=lambda n: n in self.conditions)
        params: dict[str, Any] = {}
        for name in order:
            if self.active(name, params):
                params[name] = suggest_one(trial, name, self._dists[name])
        return params

    def unit_params(self, params: Mapping[str, Any]) -> dict[str, float]:
        """The continuous searched params in the unit cube of their distribution (log where log)."""
        out = {}
        for name, d in self._dists.items():
            if isinstance(d, optuna.distributions.FloatDistribution):
                x = float(self.value(name, params))
                f = np.log if d.log else (lambda t: t)
                out[name] = float((f(x) - f(d.low)) / (f(d.high) - f(d.low)))
        return out

    # --- scenarios -----------------------------------------------------------------------
    def _scenarios(self) -> tuple[tuple[str, ...], list[dict[str, Any]], int | None]:
        obj = self.spec.objective
        bands = list(obj.bands) + (list(obj.envelope) if obj.kind == "envelope" else [])
        unc = [n for n in self.space.names if is_uncertain(n)]
        problems = [Problem(f"objective.bands.{b.variable}", b.variable, "is not an uncertain input of the space")
                    for b in bands if b.variable not in unc]
        if problems:
            raise InputError(problems)
        nominal = {n: self.base_values[n] for n in unc}
        grid = [dict(nominal, **{b.variable: float(x) for b, x in zip(bands, combo)})
                for combo in itertools.product(*(b.values() for b in bands))]
        self.space.check({n: [s[n] for s in grid] for n in unc} | {n: [self.base_values[n]] for n in
                                                                   self.space.names if n not in unc})
        idx = next((i for i, s in enumerate(grid) if all(np.isclose(s[n], nominal[n], rtol=1e-12, atol=0)
                                                          for n in unc)), None)
        if obj.kind == "nominal" and idx is None:
            grid.append(nominal)
            idx = len(grid) - 1
        return tuple(b.variable for b in bands), grid, idx

    # --- candidates as columns and designs ----------------------------------------------
    def candidate_columns(self, params_list: Sequence[Mapping[str, Any]]) -> dict[str, np.ndarray]:
        """One row per candidate at the base's nominal uncertain inputs (the space's columns)."""
        n = len(params_list)
        cols: dict[str, np.ndarray] = {}
        for name in self.space.names:
            if name.startswith(MATERIAL_PREFIX):
                continue
            kind = object if isinstance(self.space[name], Categorical) else float
            cols[name] = np.array([self.value(name, p) for p in params_list], dtype=kind).reshape(n)
        names = np.array([self.value(MATERIAL_VAR, p) for p in params_list], dtype=object)
        if any(m not in self.materials for m in set(names.tolist())):
            bad = next(m for m in names if m not in self.materials)
            raise InputError(Problem(MATERIAL_VAR, bad, "must be one of " + ", ".join(self.materials)))
        cols.update({k: v for k, v in material_table(self.materials, names).items() if k in self.space.names})
        return cols

    def columns(self, params_list: Sequence[Mapping[str, Any]]) -> dict[str, np.ndarray]:
        """Surrogate columns of every (candidate, scenario) row, candidate-major (n * S rows)."""
        base = self.candidate_columns(params_list)
        s = len(self.scenarios)
        cols = {k: np.repeat(v, s) for k, v in base.items()}
        for name in self.scenarios[0]:
            cols[name] = np.tile(np.array([sc[name] for sc in self.scenarios], dtype=float), len(params_list))
        return cols

    def design(self, params: Mapping[str, Any], scenario: Mapping[str, Any] | None = None) -> Any:
        """The full-model Design of one candidate: the base updated with the candidate's values,
        the material by name (a campaign material written into ``materials``); ``scenario`` None
        keeps the base's own uncertain inputs (what recommended.toml holds)."""
        changes: dict[str, Any] = {}
        for name in self.space.names:
            if name.startswith(MATERIAL_PREFIX) or is_uncertain(name):
                continue
            v = self.value(name, params)
            changes[name] = v.item() if isinstance(v, np.generic) else v
        mat = self.value(MATERIAL_VAR, params)
        changes[MATERIAL_VAR] = mat
        if mat in self.own_materials and mat not in self.base.materials:
            changes["materials"] = {**{k: m.to_dict() for k, m in self.base.materials.items()},
                                    mat: self.own_materials[mat].to_dict()}
        for name, v in (scenario or {}).items():
            changes[name] = float(v)
        return self.base.updated(changes)

    # --- evaluation ------------------------------------------------------------------------
    def reduce(self, outputs: Mapping[str, np.ndarray], std: Mapping[str, np.ndarray] | None,
               proba_period1: np.ndarray | None, exact: Mapping[str, np.ndarray],
               feasible: np.ndarray, reason: np.ndarray | None = None) -> Evaluation:
        """Objectives and constraints of n candidates from per-scenario values (n, S); see
        ``webgear.optimize.evaluation.reduce_outputs``."""
        return reduce_outputs(self.spec, self.nominal_index, outputs, std, proba_period1, exact, feasible, reason,
                              self.base.operating.input_fluctuation)

    def exact(self, params_list: Sequence[Mapping[str, Any]]) -> tuple[dict[str, np.ndarray], np.ndarray, np.ndarray]:
        """Exact ring quantities at the design torque (+ ``web_mass_kg``), buildable, reason."""
        from .evaluation import exact_of
        return exact_of(self, list(params_list))

    def evaluate_surrogate(self, surrogate: Any, params_list: Sequence[Mapping[str, Any]]) -> Evaluation:
        """Evaluate candidates on the response surrogate: one ``predict_all`` over n * S rows."""
        from .evaluation import from_prediction
        params_list = list(params_list)
        return from_prediction(self, surrogate.predict_all(self.columns(params_list)), params_list)
