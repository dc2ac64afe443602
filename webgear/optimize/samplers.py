"""The optuna samplers a campaign may use (``SamplerSpec.name``); optuna does the search.

- ``tpe`` (default): multivariate TPE (models the joint distribution of the variables, which
  matters here: the two grooves' compliances balance each other). Single- and multi-objective.
- ``gp``: optuna's GPSampler (Gaussian-process Bayesian optimisation; optuna 5 handles
  constraints and several objectives with it).
- ``nsga2``: NSGA-II, the multi-objective genetic algorithm (also single-objective).
- ``cmaes``: CMA-ES for the continuous variables (categoricals are sampled independently by
  optuna's fallback sampler). optuna's CmaEsSampler takes no constraints, so it is refused when
  the campaign sets any (exact or learned) rather than penalised: a penalty would make the
  constraint a soft one whose weight nobody chose, and the other samplers handle constraints
  properly. It is single-objective only. Designs that cannot be built still occur: the batch
  evaluator gives them a finite penalty value (``webgear.optimize.search``).
- ``random``: uniform random search (a baseline).

Constraints reach the samplers through ``Trial.set_constraint`` (the batch evaluator calls it
for every constraint): optuna 5 deprecates the samplers' ``constraints_func`` argument (a
FutureWarning) for it, and TPE, GP and NSGA-II read those values without one.
``SamplerSpec.options`` are passed to the sampler's constructor (e.g. ``n_startup_trials``,
``population_size``); an option the sampler does not know is an ``InputError``.
"""

from __future__ import annotations

import inspect
from typing import Any

import optuna

from webgear.physics.errors import InputError, Problem

from .specs import SAMPLERS, SamplerSpec

SINGLE_ONLY = ("cmaes",)
UNCONSTRAINED_ONLY = ("cmaes",)


def sampler_problems(name: str, multi: bool, constrained: bool) -> list[Problem]:
    """Why ``name`` cannot run this campaign (empty when it can)."""
    if name not in SAMPLERS:
        return [Problem("sampler.name", name, "must be one of " + ", ".join(SAMPLERS))]
    out = []
    if constrained and name in UNCONSTRAINED_ONLY:
        out.append(Problem("sampler.name", name, "takes no constraints in optuna (CmaEsSampler has no "
                           "constraints interface): use 'tpe' (or 'gp'), or switch the constraints off"))
    if multi and name in SINGLE_ONLY:
        out.append(Problem("sampler.name", name, "is single-objective only: use 'tpe' or 'nsga2' with a secondary "
                           "objective"))
    return out


def _cmaes(seed: int | None, **options: Any) -> optuna.samplers.BaseSampler:
    try:
        import cmaes  # noqa: F401  (CmaEsSampler needs the cmaes package)
    except ImportError:
        raise InputError(Problem("sampler.name", "cmaes", "needs the 'cmaes' package: pip install cmaes")) from None
    return optuna.samplers.CmaEsSampler(seed=seed, **options)


_MAKERS = {
    "tpe": lambda seed, **o: optuna.samplers.TPESampler(**({"multivariate": True} | o), seed=seed),
    "gp": lambda seed, **o: optuna.samplers.GPSampler(seed=seed, **o),
    "nsga2": lambda seed, **o: optuna.samplers.NSGAIISampler(seed=seed, **o),
    "cmaes": _cmaes,
    "random": lambda seed, **o: optuna.samplers.RandomSampler(seed=seed, **o),
}
_CLASSES = {"tpe": optuna.samplers.TPESampler, "gp": optuna.samplers.GPSampler,
            "nsga2": optuna.samplers.NSGAIISampler, "cmaes": optuna.samplers.CmaEsSampler,
            "random": optuna.samplers.RandomSampler}


def make_sampler(spec: SamplerSpec, multi: bool, constrained: bool, seed: int | None) -> optuna.samplers.BaseSampler:
    """The optuna sampler of ``spec`` for a campaign with several objectives (``multi``) and/or
    constraints (``constrained``), seeded by ``seed``."""
    problems = sampler_problems(spec.name, multi, constrained)
    known = set(inspect.signature(_CLASSES.get(spec.name, object).__init__).parameters) - {"self", "seed"}
    problems += [Problem(f"sampler.options.{k}", v, "is not an option of optuna's " + _CLASSES[spec.name].__name__
                         + ": " + ", ".join(sorted(known)))
                 for k, v in spec.options.items() if spec.name in _CLASSES and k not in known]
    problems += [Problem(f"sampler.options.{k}", v, "is set through Trial.set_constraint by the search, not here")
                 for k, v in spec.options.items() if k == "constraints_func"]
    if problems:
        raise InputError(problems, "sampler")
    return _MAKERS[spec.name](seed, **spec.options)
