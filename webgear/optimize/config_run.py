"""The parts of a campaign file that say how it runs: ``[budget]`` (and ``[budget.quick]``),
``[sampler]``, ``[storage]``, ``[executor]`` and ``[verification]``."""

from __future__ import annotations

import importlib.util
import inspect
import os
from dataclasses import fields, replace
from typing import Any, Callable, Mapping
from urllib.parse import urlsplit

from webgear.physics.errors import InputError

from .config_read import Reader, near
from .specs import EXECUTOR_KINDS, FLAGGED, SAMPLERS, SEARCH_MODELS, STORAGE_KINDS, Budget, ExecutorSpec, SamplerSpec, StorageSpec, \
    VerificationSpec

# fields that count things (rounds may be 0: no active learning, no refinement)
_COUNTS = {"full_model_evaluations": 1, "dataset_points": 0, "active_rounds": 0, "active_batch": 1, "trials": 1,
           "balance_trials": 1, "batch_size": 1, "top_k": 1, "refine_rounds": 0, "refine_points": 0, "rank_pool": 0,
           "prescreen": 0}
_CHOICES = {"search_model": SEARCH_MODELS, "flagged": FLAGGED}
_FULL_POINT = "a full-model point costs about 2.5 s on one core"
_MAXIMA = {
    "full_model_evaluations": (65_536, f"{_FULL_POINT}: 65,536 points take about 45 h on one core"),
    "balance_trials": (100_000, "each trial solves the harmonic balance at every band point (about 40 ms a design on "
                                "one core with its model's build): 100,000 trials take hours a round"),
    "dataset_points": (65_536, f"{_FULL_POINT}: 65,536 points take about 45 h on one core"),
    "active_batch": (65_536, f"{_FULL_POINT}: 65,536 points take about 45 h on one core"),
    "refine_points": (65_536, f"{_FULL_POINT}: 65,536 points take about 45 h on one core"),
    "trials": (100_000, "the TPE sampler asks about 10-15 trials a second here (its own work, growing with the "
                        "trials before it): 100,000 trials take 2-3 hours a round"),
    "batch_size": (100_000, "at most trials"),
    "top_k": (1_000, f"each candidate is verified on the full model at every band point ({_FULL_POINT})"),
    "rank_pool": (100_000, "at most trials"),
    "prescreen": (100_000, "at most trials"),
    "active_rounds": (100, "each round retrains the surrogate (minutes) and adds active_batch full-model points"),
    "refine_rounds": (100, "each round adds refine_points full-model points and retrains the surrogate"),
}
"""Upper bounds of the budget's counts, from what a round costs on this kind of machine, so a
campaign that could not finish is refused when the file is read, not after hours."""
QUICK = {"full_model_evaluations": 72, "dataset_points": 48, "active_rounds": 0, "trials": 256, "balance_trials": 96,
         "batch_size": 32, "top_k": 2, "refine_rounds": 0, "refine_points": 12}
"""What ``--quick`` changes when a file has no ``[budget.quick]``: a campaign from the shipped
surrogate in about a minute on 2 cores (the baseline and 2 candidates verified on the full model,
no refinement; 54 s measured), from scratch 48 full-model points more."""
_OPTUNA_CLASSES = {"tpe": "TPESampler", "gp": "GPSampler", "nsga2": "NSGAIISampler", "cmaes": "CmaEsSampler",
                   "random": "RandomSampler"}
SINGLE_OBJECTIVE_ONLY = ("cmaes",)
"""optuna 5.1: CmaEsSampler raises on a multi-objective study; TPE (MOTPE), NSGA-II, GPSampler
(log EHVI) and random sampling take several objectives."""
NO_CONSTRAINTS = ("cmaes",)
"""optuna 5.1's CmaEsSampler has no constraints_func (TPE, GP and NSGA-II have)."""
_SET_BY_CAMPAIGN = {"seed": "the campaign's seed ([campaign] seed)",
                    "constraints_func": "the campaign's [constraints]"}


def read_budget(t: Mapping[str, Any], R: Reader, path: str = "budget", base: Budget | None = None) -> Budget:
    """``[budget]``: every field of ``specs.Budget``; absent ones keep ``base``'s value."""
    base = base or Budget()
    names = [f.name for f in fields(Budget)]
    R.keys({k: v for k, v in t.items() if not (path == "budget" and k == "quick")}, path, names)
    vals: dict[str, Any] = {}
    for k in names:
        if k not in t:
            continue
        v = t[k]
        if k in _COUNTS:
            x = R.integer(v, f"{path}.{k}", _COUNTS[k])
            if x is not None and k in _MAXIMA and x > _MAXIMA[k][0]:
                R.add(f"{path}.{k}", x, f"must be <= {_MAXIMA[k][0]:,} ({_MAXIMA[k][1]})")
                x = None
        elif k in _CHOICES:
            x = R.choice(v, f"{path}.{k}", _CHOICES[k])
        elif k == "trust_radius":
            x = R.number(v, f"{path}.{k}", "-", gt=0.0, le=1.0, hint="a half-width in unit-cube coordinates")
        else:
            x = R.number(v, f"{path}.{k}", "-", ge=0.0)
        if x is not None:
            vals[k] = x
    out = replace(base, **vals)
    if out.top_k > out.trials:
        R.add(f"{path}.top_k", out.top_k, f"must be <= trials = {out.trials} (candidates come from the trials)")
    if out.rank_pool and not out.top_k < out.rank_pool <= out.trials:
        R.add(f"{path}.rank_pool", out.rank_pool, f"must be 0 (off) or in ({out.top_k}, {out.trials}]: more than "
              f"top_k = {out.top_k} candidates to rank, at most trials = {out.trials}")
    if out.prescreen > min(out.trials, out.balance_trials):
        R.add(f"{path}.prescreen", out.prescreen, f"must be <= trials = {out.trials} (the fast tier's search) and <= "
              f"balance_trials = {out.balance_trials} (the search it starts)")
    return out


def quick_budget(t: Mapping[str, Any], budget: Budget, R: Reader) -> Budget:
    """The ``--quick`` budget: ``[budget.quick]`` over ``[budget]``, or ``QUICK`` when the file has none."""
    q = t.get("quick")
    if q is None:
        out = replace(budget, **QUICK)
        if out.rank_pool and not out.top_k < out.rank_pool <= out.trials:
            R.add("budget.rank_pool", out.rank_pool, f"must also fit the --quick budget (top_k {out.top_k}, trials "
                  f"{out.trials}): set [budget.quick] rank_pool")
        return out
    if not isinstance(q, Mapping):
        R.add("budget.quick", q, "must be a table ([budget.quick]) of budget fields")
        return budget
    return read_budget(q, R, "budget.quick", budget)


def read_sampler(t: Mapping[str, Any], R: Reader, *, multi: bool, constrained: bool) -> SamplerSpec:
    """The checked ``[sampler]`` table: the name (default tpe), which must take the campaign's constraints and
    objectives, and its optuna options (none that webgear sets itself); every problem goes to ``R``."""
    R.keys(t, "sampler", ("name", "options"))
    name = R.choice(t.get("name", "tpe"), "sampler.name", SAMPLERS) or "tpe"
    options = R.table(t, "options", "sampler.options")
    if name in NO_CONSTRAINTS and constrained:
        R.add("sampler.name", name, "takes no constraints in optuna (CmaEsSampler has no constraints_func) and this "
              "campaign has some", hint="use 'tpe' (or 'gp'), or switch every limit of [constraints] off")
    if name in SINGLE_OBJECTIVE_ONLY and multi:
        R.add("sampler.name", name, "is single-objective only in optuna and objective.secondary makes this search "
              "multi-objective", hint="use 'nsga2' or 'tpe'")
    if name == "cmaes" and importlib.util.find_spec("cmaes") is None:
        R.add("sampler.name", name, "needs the 'cmaes' package, which is not installed", hint="pip install cmaes")
    if options:
        import optuna
        params = [p for p in inspect.signature(getattr(optuna.samplers, _OPTUNA_CLASSES[name])).parameters]
        for k, v in options.items():
            if k in _SET_BY_CAMPAIGN:
                R.add(f"sampler.options.{k}", v, f"is set by webgear from {_SET_BY_CAMPAIGN[k]}")
            elif k not in params:
                R.add(f"sampler.options.{k}", v, f"is not an option of optuna's {_OPTUNA_CLASSES[name]}",
                      hint=near(k, [p for p in params if p not in _SET_BY_CAMPAIGN]))
    return SamplerSpec(name, options)


def redact(url: str) -> str:
    """``url`` without its password (shown in errors instead of the URL itself)."""
    try:
        parts = urlsplit(url)
        if parts.password is None:
            return url
        host = parts.hostname or ""
        netloc = f"{parts.username}:***@{host}" + (f":{parts.port}" if parts.port else "")
        return parts._replace(netloc=netloc).geturl()
    except ValueError:
        return "<unparsable URL>"


def _default_check_url(url: str) -> None:
    """webgear.optimize.storage.check_url, imported only when a campaign names a database."""
    from .storage import check_url
    check_url(url)


_SCHEMES = ("postgresql", "mysql", "sqlite")


def read_storage(t: Mapping[str, Any], R: Reader, check_url: Callable[[str], None] | None,
                 environ: Mapping[str, str] | None) -> StorageSpec:
    """The checked ``[storage]`` table: a journal file (the default) or a database (``url``, or the
    ``WEBGEAR_STORAGE_URL`` variable of ``environ``), the URL checked by ``check_url`` and never holding a
    password from the file; every problem goes to ``R``, every URL in it redacted."""
    R.keys(t, "storage", ("kind", "url", "path"))
    environ = os.environ if environ is None else environ
    url = t.get("url")
    kind = R.choice(t.get("kind", "rdb" if url is not None else "journal"), "storage.kind", STORAGE_KINDS)
    path = R.string(t["path"], "storage.path") if "path" in t else None
    if kind == "journal" and url is not None:
        R.add("storage.url", redact(str(url)), "is for kind = 'rdb' (a database), not a journal file")
        return StorageSpec("journal", None, path)
    if kind != "rdb":
        return StorageSpec(kind or "journal", None, path)
    if path is not None:
        R.add("storage.path", path, "is for kind = 'journal'; a database is given by storage.url")
    target = url
    if url is None:
        target = environ.get("WEBGEAR_STORAGE_URL")
        if not target:
            R.add("storage.url", "<missing>", "kind = 'rdb' needs a url (or the WEBGEAR_STORAGE_URL variable)")
            return StorageSpec("rdb", None, None)
    elif not isinstance(url, str) or not url:
        R.add("storage.url", url, "must be a database URL such as 'postgresql+psycopg://user@host:5432/db'")
        return StorageSpec("rdb", None, None)
    shown = redact(target)
    try:
        parts = urlsplit(target)
        password, scheme = parts.password, parts.scheme.split("+")[0]
    except ValueError:
        R.add("storage.url", shown, "is not a URL")
        return StorageSpec("rdb", None, None)
    if url is not None and password is not None:
        R.add("storage.url", shown, "must not hold a password in the campaign file",
              hint="give it in the environment: PGPASSWORD, ~/.pgpass or WEBGEAR_STORAGE_URL")
        return StorageSpec("rdb", shown, None)
    if scheme not in _SCHEMES:
        R.add("storage.url", shown, "must be a database URL: " + ", ".join(f"{s}[+driver]://" for s in _SCHEMES))
        return StorageSpec("rdb", shown, None)
    try:
        (check_url or _default_check_url)(target)
    except InputError as err:
        R.extend(err.problems)
    except ImportError as err:
        R.add("storage.url", shown, f"cannot be checked: {err}")
    return StorageSpec("rdb", url, None)


def read_executor(t: Mapping[str, Any], R: Reader) -> ExecutorSpec:
    """The checked ``[executor]`` table: kind (default process), workers and a dask scheduler's address;
    every problem goes to ``R``."""
    R.keys(t, "executor", ("kind", "workers", "address"))
    kind = R.choice(t.get("kind", "process"), "executor.kind", EXECUTOR_KINDS) or "process"
    workers = R.integer(t["workers"], "executor.workers") if "workers" in t else None
    address = None
    if "address" in t:
        address = R.string(t["address"], "executor.address")
        if kind != "dask":
            R.add("executor.address", t["address"], "is a Dask scheduler's address: only with kind = 'dask'")
    if kind == "serial" and workers not in (None, 1):
        R.add("executor.workers", workers, "must be 1 (or left out) with kind = 'serial'")
    return ExecutorSpec(kind, workers, address)


BEARINGS = ("surrogate", "reynolds", "short")
"""webgear.physics.datagen.response.BEARINGS (a test keeps them equal; importing it here costs a second of scipy)."""


def read_verification(t: Mapping[str, Any], R: Reader) -> VerificationSpec:
    """The checked ``[verification]`` table: the bearing model of the full-model runs (default reynolds) and
    the ``z`` of the predicted-against-verified check (default 2); every problem goes to ``R``."""
    R.keys(t, "verification", ("bearing", "z"))
    bearing = R.choice(t.get("bearing", "reynolds"), "verification.bearing", BEARINGS) or "reynolds"
    z = R.number(t.get("z", 2.0), "verification.z", "-", gt=0.0)
    return VerificationSpec(bearing, 2.0 if z is None else z)
