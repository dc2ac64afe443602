"""Dataset specs: what to sample, how many points, from which physics, with which settings.

A spec is a TOML file (``datasets/specs/*.toml``)::

    [dataset]
    name = "bearing_reynolds"        # also the default output folder datasets/out/<name>
    evaluator = "bearing.reynolds"   # see webgear.physics.datagen.evaluators
    n_points = 4096
    seed = 6001
    sampler = "sobol"                # or "lhs"
    chunk_size = 64                  # points per task and per stored part

    [settings]                       # physics settings of the evaluator (optional)
    grid = [120, 30]

    [variables.ld]
    low = 0.25
    high = 2.0
    scale = "log"

Every problem -- unknown keys, an empty or reversed range, a variable the physics does not
know or one it needs that is missing, bounds outside what the physics accepts -- is reported
together by ``load_spec`` / ``DatasetSpec.from_dict`` before any point is evaluated.
"""

from __future__ import annotations

import difflib
import hashlib
import json
import os
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

from ..errors import InputError, Problem
from ..space import Categorical, Continuous, DesignSpace
from ..tomlio import read_toml
from .evaluators import REGISTRY, Evaluator, get_evaluator
from .sampling import SAMPLERS

_TOP = {"dataset", "settings", "variables"}
_DATASET = {"name": str, "description": str, "evaluator": str, "n_points": int, "seed": int,
            "sampler": str, "chunk_size": int}
_DEFAULTS = {"description": "", "sampler": "sobol", "chunk_size": 64}


@dataclass(frozen=True)
class DatasetSpec:
    """A checked dataset spec (build with ``from_dict`` or ``load_spec``)."""

    name: str
    evaluator: str
    n_points: int
    seed: int
    space: DesignSpace
    sampler: str = "sobol"
    chunk_size: int = 64
    settings: dict[str, Any] = field(default_factory=dict)
    description: str = ""
    points: Mapping[str, Any] | None = None
    """Given points instead of a sample (``with_points``): the variables' values, one list each."""

    def to_dict(self) -> dict[str, Any]:
        """The spec's TOML tables ([dataset], [settings], [variables]) as a dict; ``from_dict`` reads it
        back."""
        ds = {"name": self.name, "description": self.description, "evaluator": self.evaluator,
              "n_points": self.n_points, "seed": self.seed, "sampler": self.sampler, "chunk_size": self.chunk_size}
        out = {"dataset": ds, "settings": dict(self.settings), "variables": self.space.to_dict()}
        if self.points is not None:
            out["points"] = {k: list(v) for k, v in self.points.items()}
        return out

    def with_points(self, points: Mapping[str, Any], name: str | None = None) -> "DatasetSpec":
        """This spec with the given points (e.g. an active-learning batch or candidates to
        verify) in place of its sample: every variable of the space, one value per point, inside
        its range (checked here, before any evaluation). The points enter the digest, so a resumed
        run must be given the same points."""
        import numpy as np
        problems: list[Problem] = []
        cols: dict[str, list] = {}
        lengths = set()
        for v in self.space.variables:
            if v.name not in points:
                problems.append(Problem(f"points.{v.name}", "<missing>", "every variable of the space needs a value"))
                continue
            a = np.asarray(points[v.name]).reshape(-1)
            lengths.add(len(a))
            if isinstance(v, Categorical):
                bad = [x for x in a.tolist() if x not in v.levels]
                if bad:
                    problems.append(Problem(f"points.{v.name}", bad[0], "must be one of " + ", ".join(map(str, v.levels))))
                cols[v.name] = [str(x) for x in a.tolist()]
            else:
                x = a.astype(float)
                out = ~np.isfinite(x) | (x < v.low) | (x > v.high)
                if out.any():
                    problems.append(Problem(f"points.{v.name}", float(x[out][0]), f"must lie in [{v.low:g}, {v.high:g}]",
                                            v.unit))
                cols[v.name] = x.tolist()
        extra = [k for k in points if k not in self.space.names and k != "stratum"]
        problems += [Problem(f"points.{k}", "<given>", "is not a variable of the space") for k in extra]
        if len(lengths) > 1:
            problems.append(Problem("points", sorted(lengths), "every variable needs the same number of values"))
        n = lengths.pop() if len(lengths) == 1 else 0
        if not problems and n < 1:
            problems.append(Problem("points", n, "must hold at least one point"))
        if problems:
            raise InputError(problems, f"points of {self.name}")
        from dataclasses import replace
        return replace(self, name=name or self.name, n_points=n, points=cols)

    def digest(self) -> str:
        """A hash of everything that determines the points and their values."""
        text = json.dumps(self.to_dict(), sort_keys=True, default=str)
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    def build_evaluator(self) -> Evaluator:
        """The evaluator the spec names, built with its settings (cached per process)."""
        return get_evaluator(self.evaluator, self.settings)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], source: str = "dataset spec") -> "DatasetSpec":
        """A checked spec from its tables; every problem at once in one ``InputError`` (``source`` names
        the file)."""
        problems: list[Problem] = []
        for k in data:
            if k not in _TOP:
                problems.append(Problem(k, data[k], "is not a section of a dataset spec", hint=_near(k, _TOP)))
        ds = data.get("dataset")
        if not isinstance(ds, Mapping):
            raise InputError(problems + [Problem("dataset", ds, "must be a [dataset] table")], source)
        vals = {**_DEFAULTS, **ds}
        for k in ds:
            if k not in _DATASET:
                problems.append(Problem(f"dataset.{k}", ds[k], "is not a key of [dataset]", hint=_near(k, _DATASET)))
        for k, tp in _DATASET.items():
            v = vals.get(k)
            if v is None:
                problems.append(Problem(f"dataset.{k}", "<missing>", "is required"))
            elif isinstance(v, bool) or not isinstance(v, tp):
                problems.append(Problem(f"dataset.{k}", v, f"must be {'an integer' if tp is int else 'a string'}"))
        _positive(vals, "n_points", problems)
        if isinstance(vals.get("name"), str):
            problems += name_problems(vals["name"])
        _positive(vals, "chunk_size", problems)
        if isinstance(vals.get("seed"), int) and vals["seed"] < 0:
            problems.append(Problem("dataset.seed", vals["seed"], "must be >= 0"))
        if isinstance(vals.get("sampler"), str) and vals["sampler"] not in SAMPLERS:
            problems.append(Problem("dataset.sampler", vals["sampler"], "must be one of " + ", ".join(SAMPLERS)))
        if isinstance(vals.get("evaluator"), str) and vals["evaluator"] not in REGISTRY:
            problems.append(Problem("dataset.evaluator", vals["evaluator"],
                                    "is not a known evaluator; choose one of " + ", ".join(sorted(REGISTRY))))
        settings = data.get("settings", {})
        if not isinstance(settings, Mapping):
            problems.append(Problem("settings", settings, "must be a [settings] table"))
            settings = {}
        space = None
        try:
            space = DesignSpace.from_dict(data.get("variables", {}))
        except InputError as err:
            problems += err.problems
            problems += _name_problems(data.get("variables"), vals.get("evaluator"), settings)
        if problems:
            raise InputError(problems, source)
        spec = cls(vals["name"], vals["evaluator"], vals["n_points"], vals["seed"], space, vals["sampler"],
                   vals["chunk_size"], dict(settings), vals["description"])
        try:
            evaluator = spec.build_evaluator()
        except InputError as err:
            raise InputError(err.problems, source) from None
        problems = space_problems(space, evaluator) + size_problems(spec, evaluator)
        if problems:
            raise InputError(problems, source)
        return spec


def load_spec(path: str | Path) -> DatasetSpec:
    """Read and check a dataset spec file."""
    return DatasetSpec.from_dict(read_toml(path), source=f"dataset spec {path}")


_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9._-]{0,99}")


def name_problems(name: str) -> list[Problem]:
    """A dataset's name is also its folder's name (``datasets/out/<name>``): only a plain name
    that cannot leave that folder is accepted (no separator, no ``..``, not absolute, no leading
    dot, at most 100 characters)."""
    if _NAME.fullmatch(name):
        return []
    return [Problem("dataset.name", name, "must be a plain folder name: letters, digits, '.', '_' and '-', starting "
                    "with a letter or digit, at most 100 characters (no '/', '\\', '..' or absolute path: the "
                    "name becomes the folder datasets/out/<name>)")]


_SOBOL_MAX = 2 ** 30  # scipy's Sobol' engine draws at most 2^30 points (30 bits)


def memory_bytes(spec: "DatasetSpec", evaluator: Evaluator) -> int:
    """Estimated peak memory of generating ``spec``, bytes.

    Every point is sampled at once (Sobol' draws the next power of two of each stratum, then the
    unit points are scaled: two arrays of 8 bytes a value), and the finished parts are joined in
    memory to write ``data.parquet`` (an Arrow table and its pandas frame: twice 8 bytes a number
    and about 64 bytes a string cell). An estimate to refuse what cannot fit, not a promise."""
    n = spec.n_points
    n_cont = sum(isinstance(v, Continuous) for v in spec.space.variables)
    n_str = len(spec.space.variables) - n_cont + 2 + len(evaluator.labels)  # categoricals, status, error, labels
    n_num = n_cont + len(evaluator.outputs) + 2  # point, stratum
    strata = _n_strata(spec.space)
    per_stratum = -(-n // strata)
    drawn = (1 << max(0, (per_stratum - 1).bit_length())) * strata if spec.sampler == "sobol" else n
    sampling = 2 * 8 * n_cont * drawn
    stored = 2 * n * (8 * n_num + 64 * n_str)
    return sampling + stored


def _n_strata(space: DesignSpace) -> int:
    """Combinations of categorical levels (each is sampled as its own stratum)."""
    n = 1
    for v in space.categorical:
        n *= len(v.levels)
    return n


def total_memory_bytes() -> int | None:
    """Physical memory of this machine, bytes (None where the OS does not say)."""
    try:
        return int(os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):
        return None


def size_problems(spec: "DatasetSpec", evaluator: Evaluator, total: int | None = None) -> list[Problem]:
    """A dataset too big to generate on this machine (``total`` bytes of memory, default the
    physical memory), or one the sampler cannot draw."""
    out = []
    n_cat = _n_strata(spec.space)
    if spec.sampler == "sobol" and -(-spec.n_points // n_cat) > _SOBOL_MAX:
        out.append(Problem("dataset.n_points", spec.n_points, f"must be <= {_SOBOL_MAX * n_cat} with sampler "
                           "'sobol' (2^30 points per stratum); use sampler = 'lhs' or fewer points"))
    need = memory_bytes(spec, evaluator)
    total = total_memory_bytes() if total is None else total
    if total is not None and need > total:
        out.append(Problem("dataset.n_points", spec.n_points, f"needs about {_bytes(need)} of memory to sample and "
                           f"store ({need / spec.n_points:.0f} bytes a point); this machine has {_bytes(total)}: "
                           "lower n_points or split the dataset"))
    return out


def _bytes(n: float) -> str:
    for unit in ("B", "KiB", "MiB", "GiB", "TiB", "PiB"):
        if n < 1024 or unit == "PiB":
            return f"{n:.3g} {unit}"
        n /= 1024
    return f"{n:.3g} PiB"


def space_problems(space: DesignSpace, evaluator: Evaluator) -> list[Problem]:
    """What is wrong with ``space`` as inputs of ``evaluator``: unknown or missing variables,
    the wrong kind, bounds or levels the physics does not accept."""
    known = evaluator.inputs
    out: list[Problem] = []
    for v in space.variables:
        p = f"variables.{v.name}"
        if v.name not in known.names:
            out.append(Problem(p, v.name, f"is not an input of evaluator '{evaluator.name}'",
                               hint=_near(v.name, known.names)))
            continue
        k = known[v.name]
        if type(v) is not type(k):
            out.append(Problem(f"{p}.kind", "continuous" if isinstance(v, Continuous) else "categorical",
                               f"must be {'continuous' if isinstance(k, Continuous) else 'categorical'}"))
        elif isinstance(v, Continuous) and (v.low < k.low or v.high > k.high):
            out.append(Problem(p, [v.low, v.high], f"must lie within [{k.low}, {k.high}], the range "
                               f"'{evaluator.name}' accepts", v.unit))
        elif isinstance(v, Categorical):
            bad = [lv for lv in v.levels if lv not in k.levels]
            if bad:
                out.append(Problem(f"{p}.levels", bad[0], "must be among " + ", ".join(k.levels)))
    required = known.names if evaluator.required is None else evaluator.required
    for name in required:
        if name not in space.names:
            out.append(Problem(f"variables.{name}", "<missing>",
                               f"is an input of evaluator '{evaluator.name}' and must be declared"))
    if evaluator.check_space is not None:
        out += evaluator.check_space(space)
    return out


def _name_problems(table: Any, evaluator: Any, settings: Mapping[str, Any]) -> list[Problem]:
    """Unknown and missing variable names, even when the space itself is broken."""
    if not isinstance(table, Mapping) or evaluator not in REGISTRY:
        return []
    try:
        ev = get_evaluator(evaluator, settings)
    except InputError as err:
        return err.problems
    known = ev.inputs.names
    required = known if ev.required is None else ev.required
    out = [Problem(f"variables.{k}", k, f"is not an input of evaluator '{evaluator}'", hint=_near(k, known))
           for k in table if k not in known]
    return out + [Problem(f"variables.{k}", "<missing>", f"is an input of evaluator '{evaluator}' and must be "
                          "declared") for k in required if k not in table]


def _positive(vals: Mapping[str, Any], key: str, problems: list[Problem]) -> None:
    v = vals.get(key)
    if isinstance(v, int) and not isinstance(v, bool) and v < 1:
        problems.append(Problem(f"dataset.{key}", v, "must be >= 1"))


def _near(key: str, options: Any) -> str:
    close = difflib.get_close_matches(key, sorted(options), n=1, cutoff=0.5)
    return f"did you mean '{close[0]}'?" if close else "valid: " + ", ".join(sorted(options))
