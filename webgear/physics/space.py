"""Design spaces: the named variables a data generator samples and an optimiser searches.

A ``DesignSpace`` is an ordered set of variables, each either

- ``Continuous``: a closed interval ``[low, high]`` in the variable's unit, sampled and encoded
  on a linear, a logarithmic or a logit scale. Log suits quantities whose interesting range
  spans decades (a viscosity); logit, ``log(x / (1 - x))``, suits ratios confined to (0, 1)
  whose physics is singular at both ends, as the eccentricity ratio is (the Sommerfeld number
  grows like 1/e as e -> 0, the film coefficients like powers of 1/(1 - e) as e -> 1): equal
  steps of the scale then resolve both ends alike. Or
- ``Categorical``: a finite set of named levels (a material, a cavitation model).

The numeric encoding every surrogate is trained on maps each continuous variable to [0, 1]
on its own scale and each categorical to a one-hot block (or to its level index, for models
that embed categories). ``decode`` inverts it. Spaces are declared in TOML tables
(``[variables.NAME]``) and compared by value, so a trained model can refuse a space it was
not trained on.
"""

from __future__ import annotations

import difflib
import math
from dataclasses import dataclass
from typing import Any, Iterable, Mapping

import numpy as np
from numpy.typing import ArrayLike

from .errors import InputError, Problem

SCALES = ("linear", "log", "logit")
_CONT_KEYS = {"kind", "low", "high", "scale", "unit", "doc"}
_CAT_KEYS = {"kind", "levels", "doc"}


@dataclass(frozen=True)
class Continuous:
    """A real variable on ``[low, high]`` (unit ``unit``), linear, log or logit scale."""

    name: str
    low: float
    high: float
    scale: str = "linear"
    unit: str = "-"
    doc: str = ""

    def problems(self, path: str) -> list[Problem]:
        """What is wrong with this variable's definition (``path`` names it in the spec), as ``Problem``
        records."""
        out = []
        for key in ("low", "high"):
            v = getattr(self, key)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                out.append(Problem(f"{path}.{key}", v, "must be a finite number", self.unit))
        if out:
            return out
        if self.scale not in SCALES:
            out.append(Problem(f"{path}.scale", self.scale, "must be one of " + ", ".join(SCALES)))
        if self.low > self.high:
            out.append(Problem(f"{path}.low", self.low, f"must be < high = {self.high} (bounds reversed)", self.unit))
        elif self.low == self.high:
            out.append(Problem(f"{path}.high", self.high, f"must be > low = {self.low} (empty range)", self.unit))
        if self.scale == "log" and self.low <= 0:
            out.append(Problem(f"{path}.low", self.low, "must be > 0 on a log scale", self.unit))
        if self.scale == "logit" and not (0 < self.low and self.high < 1):
            out.append(Problem(path, [self.low, self.high], "must lie inside (0, 1) on a logit scale", self.unit))
        return out

    def _fwd(self, x: np.ndarray | float) -> np.ndarray:
        if self.scale == "log":
            return np.log(x)
        if self.scale == "logit":
            return np.log(x) - np.log1p(-np.asarray(x))
        return np.asarray(x, dtype=float)

    def to_unit(self, x: np.ndarray) -> np.ndarray:
        """Position in [0, 1] on the variable's scale."""
        x = np.asarray(x, dtype=float)
        lo, hi = self._fwd(self.low), self._fwd(self.high)
        return (self._fwd(x) - lo) / (hi - lo)

    def from_unit(self, u: np.ndarray) -> np.ndarray:
        """Values of the unit cube [0, 1] mapped onto the variable's range on its scale (linear, log or
        logit)."""
        u = np.asarray(u, dtype=float)
        lo, hi = self._fwd(self.low), self._fwd(self.high)
        t = lo + u * (hi - lo)
        if self.scale == "log":
            x = np.exp(t)
        elif self.scale == "logit":
            x = 1.0 / (1.0 + np.exp(-t))
        else:
            x = t
        # the end points come back exactly, so a decoded corner is inside the bounds
        return np.clip(x, self.low, self.high)

    def to_dict(self) -> dict[str, Any]:
        """The spec's table of this variable (``from_dict`` reads it back)."""
        d = {"kind": "continuous", "low": float(self.low), "high": float(self.high), "scale": self.scale,
             "unit": self.unit}
        return d | ({"doc": self.doc} if self.doc else {})


@dataclass(frozen=True)
class Categorical:
    """A variable taking one of ``levels`` (strings)."""

    name: str
    levels: tuple[str, ...]
    doc: str = ""

    unit = "-"

    def problems(self, path: str) -> list[Problem]:
        """What is wrong with this variable's definition (``path`` names it in the spec), as ``Problem``
        records."""
        if not self.levels:
            return [Problem(f"{path}.levels", list(self.levels), "must list at least one level (empty range)")]
        bad = [lv for lv in self.levels if not isinstance(lv, str) or not lv]
        if bad:
            return [Problem(f"{path}.levels", list(self.levels), "must be non-empty strings")]
        if len(set(self.levels)) != len(self.levels):
            return [Problem(f"{path}.levels", list(self.levels), "must not repeat a level")]
        return []

    def index(self, values: ArrayLike) -> np.ndarray:
        """Level index of each value; an unknown level is an ``InputError``."""
        arr = np.atleast_1d(np.asarray(values, dtype=object)).reshape(-1)
        # one vectorised comparison per level (a handful), not a sort of the rows or a lookup per row
        idx = np.full(arr.shape, -1, dtype=np.int64)
        for i, lv in enumerate(self.levels):
            idx[arr == lv] = i
        if np.any(idx < 0):
            bad = sorted({str(v) for v in arr[idx < 0].tolist()})
            raise InputError(Problem(self.name, bad[0], "must be one of " + ", ".join(self.levels)))
        return idx

    def to_dict(self) -> dict[str, Any]:
        """The spec's table of this variable (``from_dict`` reads it back)."""
        return {"kind": "categorical", "levels": list(self.levels)} | ({"doc": self.doc} if self.doc else {})


Variable = Continuous | Categorical


class DesignSpace:
    """An ordered set of named variables with a numeric encoding.

    Parameters
    ----------
    variables : iterable of Continuous or Categorical
        In encoding order. Names must be unique.
    """

    def __init__(self, variables: Iterable[Variable]):
        self.variables: tuple[Variable, ...] = tuple(variables)
        problems: list[Problem] = []
        names = [v.name for v in self.variables]
        if not names:
            problems.append(Problem("variables", [], "must declare at least one variable"))
        for dup in sorted({n for n in names if names.count(n) > 1}):
            problems.append(Problem(f"variables.{dup}", dup, "is declared twice"))
        for v in self.variables:
            problems += v.problems(f"variables.{v.name}")
        if problems:
            raise InputError(problems, "design space")

    # --- construction -------------------------------------------------------------------
    @classmethod
    def from_dict(cls, table: Mapping[str, Any], path: str = "variables") -> "DesignSpace":
        """Build from a ``[variables.NAME]`` TOML table; reports every problem at once."""
        if not isinstance(table, Mapping) or not table:
            raise InputError(Problem(path, table, "must be a table of [variables.NAME] tables"), "design space")
        problems: list[Problem] = []
        out: list[Variable] = []
        for name, t in table.items():
            p = f"{path}.{name}"
            if not isinstance(t, Mapping):
                problems.append(Problem(p, t, "must be a table with kind, low/high or levels"))
                continue
            kind = t.get("kind", "categorical" if "levels" in t else "continuous")
            keys = _CONT_KEYS if kind == "continuous" else _CAT_KEYS if kind == "categorical" else None
            if keys is None:
                problems.append(Problem(f"{p}.kind", kind, "must be 'continuous' or 'categorical'"))
                continue
            for k in t:
                if k not in keys:
                    close = difflib.get_close_matches(k, sorted(keys), n=1, cutoff=0.5)
                    problems.append(Problem(f"{p}.{k}", t[k], f"is not a key of a {kind} variable",
                                            hint=f"did you mean '{close[0]}'?" if close else
                                            "valid keys: " + ", ".join(sorted(keys))))
            if kind == "continuous":
                missing = [k for k in ("low", "high") if k not in t]
                problems += [Problem(f"{p}.{k}", "<missing>", "is required") for k in missing]
                if not missing:
                    out.append(Continuous(name, t["low"], t["high"], t.get("scale", "linear"),
                                          t.get("unit", "-"), t.get("doc", "")))
            else:
                levels = t.get("levels")
                if not isinstance(levels, list):
                    problems.append(Problem(f"{p}.levels", levels, "must be a list of level names"))
                else:
                    out.append(Categorical(name, tuple(levels), t.get("doc", "")))
        for v in out:
            problems += v.problems(f"{path}.{v.name}")
        if problems:
            raise InputError(problems, "design space")
        return cls(out)

    def to_dict(self) -> dict[str, Any]:
        """The spec's table of this variable (``from_dict`` reads it back)."""
        return {v.name: v.to_dict() for v in self.variables}

    # --- queries ------------------------------------------------------------------------
    @property
    def names(self) -> list[str]:
        """The variables' names in order."""
        return [v.name for v in self.variables]

    @property
    def continuous(self) -> list[Continuous]:
        """The continuous variables."""
        return [v for v in self.variables if isinstance(v, Continuous)]

    @property
    def categorical(self) -> list[Categorical]:
        """The categorical variables."""
        return [v for v in self.variables if isinstance(v, Categorical)]

    def __getitem__(self, name: str) -> Variable:
        for v in self.variables:
            if v.name == name:
                return v
        raise InputError(Problem("variable", name, "is not in the design space; known: " + ", ".join(self.names)))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, DesignSpace) and self.to_dict() == other.to_dict()

    def __hash__(self) -> int:
        return hash(repr(self.to_dict()))

    def __repr__(self) -> str:
        return f"DesignSpace({', '.join(self.names)})"

    def feature_names(self, categorical: str = "onehot") -> list[str]:
        """Names of the encoded features: one per continuous variable, one per level of a categorical one
        (``onehot``) or one for it (``index``)."""
        out: list[str] = []
        for v in self.variables:
            if isinstance(v, Categorical) and categorical == "onehot":
                out += [f"{v.name}={lv}" for lv in v.levels]
            else:
                out.append(v.name)
        return out

    def check(self, values: Mapping[str, ArrayLike]) -> None:
        """Raise ``InputError`` naming the first value of each variable that lies outside the space."""
        problems: list[Problem] = []
        missing = [n for n in self.names if n not in values]
        problems += [Problem(n, "<missing>", "is a variable of the space and must be given") for n in missing]
        for v in self.continuous:
            if v.name not in values:
                continue
            x = np.asarray(values[v.name], dtype=float)
            bad = ~((x >= v.low) & (x <= v.high))  # NaN is outside too
            if bad.any():
                problems.append(Problem(v.name, float(x.reshape(-1)[np.argmax(bad.reshape(-1))]),
                                        f"must be in [{v.low}, {v.high}]", v.unit))
        for v in self.categorical:
            if v.name in values:
                try:
                    v.index(values[v.name])
                except InputError as err:
                    problems += err.problems
        if problems:
            raise InputError(problems, "outside the design space")

    # --- encoding -----------------------------------------------------------------------
    def encode(self, values: Mapping[str, ArrayLike], categorical: str = "onehot") -> np.ndarray:
        """Rows of features: continuous in [0, 1] on their scale, categoricals one-hot
        (``categorical="onehot"``) or as the level index (``"index"``). Values outside the
        space are an ``InputError``."""
        if categorical not in ("onehot", "index"):
            raise InputError(Problem("categorical", categorical, "must be 'onehot' or 'index'"))
        self.check(values)
        shape = np.broadcast_shapes(*(np.shape(values[k]) for k in self.names))
        n = int(np.prod(shape))
        cols: list[np.ndarray] = []
        for v in self.variables:
            raw = values[v.name]
            if isinstance(v, Continuous):
                cols.append(v.to_unit(np.broadcast_to(np.asarray(raw, dtype=float), shape).reshape(n, 1)))
                continue
            if isinstance(raw, str):  # one level for every row: skip the per-row lookup
                idx = np.full(n, v.levels.index(raw))
            else:
                idx = np.broadcast_to(v.index(raw).reshape(np.shape(raw)), shape).reshape(n)
            cols.append(np.eye(len(v.levels))[idx] if categorical == "onehot" else idx[:, None].astype(float))
        return np.hstack(cols)

    def decode(self, X: ArrayLike, categorical: str = "onehot") -> dict[str, np.ndarray]:
        """Inverse of ``encode``: a dict of value arrays (continuous clipped to the bounds;
        a one-hot block decodes to its largest entry)."""
        X = np.atleast_2d(np.asarray(X, dtype=float))
        width = len(self.feature_names(categorical))
        if X.shape[1] != width:
            raise InputError(Problem("X", f"{X.shape[1]} columns", f"must have {width} columns "
                                     f"({', '.join(self.feature_names(categorical))})"))
        out: dict[str, np.ndarray] = {}
        j = 0
        for v in self.variables:
            if isinstance(v, Continuous):
                out[v.name] = v.from_unit(np.clip(X[:, j], 0.0, 1.0))
                j += 1
            elif categorical == "onehot":
                k = len(v.levels)
                out[v.name] = np.array(v.levels, dtype=object)[np.argmax(X[:, j:j + k], axis=1)]
                j += k
            else:
                idx = np.clip(np.rint(X[:, j]).astype(int), 0, len(v.levels) - 1)
                out[v.name] = np.array(v.levels, dtype=object)[idx]
                j += 1
        return out

    def from_unit(self, U: np.ndarray, levels: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
        """Values from unit-cube coordinates of the continuous variables (columns in order) and
        level indices of the categoricals; used by the samplers."""
        out: dict[str, np.ndarray] = {}
        j = 0
        for v in self.variables:
            if isinstance(v, Continuous):
                out[v.name] = v.from_unit(U[:, j])
                j += 1
            else:
                out[v.name] = np.array(v.levels, dtype=object)[np.asarray(levels[v.name], dtype=int)]
        return out

    # --- designs ------------------------------------------------------------------------
    def values_of(self, design: Any) -> dict[str, Any]:
        """The value of each variable read from a design; variable names are dotted design keys
        (``ring.thickness_m``)."""
        out: dict[str, Any] = {}
        for name in self.names:
            node = design
            for part in name.split("."):
                if isinstance(node, Mapping) and part in node:
                    node = node[part]
                elif hasattr(node, part):
                    node = getattr(node, part)
                else:
                    raise InputError(Problem(f"variables.{name}", name, "is not a key of the design"))
            out[name] = node
        return out

    def apply(self, design: Any, values: Mapping[str, Any]) -> Any:
        """A new design with the variables set to ``values`` (one point), validated like a file."""
        self.check({k: [v] for k, v in values.items()})
        plain = {k: (v.item() if isinstance(v, np.generic) else v) for k, v in values.items()}
        return design.updated(plain)
