"""Inputs of the response surrogate: a design (or a dataset point) as one row of features.

The dataset's space (``datasets/specs/web_design.toml``) is the vocabulary: dotted design keys
(``ring.thickness_m``, ``operating.speed_rpm``...) and the ring material as its properties
(``material.youngs_modulus_Pa``, ``material.poisson_ratio``, ``material.density_kg_per_m3``,
``material.damping_ratio``, ``material.allowable_shear_strain``), the convention of
``webgear.physics.datagen.response.design_of``. The network sees every variable but the allowable shear
strain: it enters only the exact stress margin, never the dynamics (``NOT_DYNAMIC``).

A ``Design`` is read back into that vocabulary by ``ResponseEncoder.values_of``: its ring
material's properties are read from the material record (a library material or the user's own
``[materials.NAME]`` table alike), the allowable strain as ``allowable_shear_stress / G`` --
exactly how ``design_of`` made the stress from the strain -- so encoding a dataset point and
encoding the Design it makes give the same row. A material whose properties lie inside the
trained ranges is predicted without retraining; one outside is refused naming the property.

A design whose base differs from the model's base design anywhere outside the space (another
module, another bearing, another error) is refused naming the first key that differs: the
network knows nothing of that key.
"""

from __future__ import annotations

import math
from typing import Any, Iterable, Mapping

import numpy as np

from webgear.physics.errors import InputError, Problem
from webgear.physics.space import Categorical, DesignSpace

MATERIAL_PREFIX = "material."
NOT_DYNAMIC = ("material.allowable_shear_strain",)
"""Space variables left out of the network's inputs (they change no dynamic response)."""
_IGNORED = ("meta.", "materials.", "ring.material")  # a design's name, its material table, the ring's key


def network_space(space: DesignSpace) -> DesignSpace:
    """The dataset's space without the variables the dynamics does not see."""
    return DesignSpace([v for v in space.variables if v.name not in NOT_DYNAMIC])


def flatten(table: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """Nested tables as dotted keys."""
    out: dict[str, Any] = {}
    for k, v in table.items():
        if isinstance(v, Mapping):
            out.update(flatten(v, f"{prefix}{k}."))
        else:
            out[f"{prefix}{k}"] = v
    return out


def _same(a: Any, b: Any) -> bool:
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        return math.isclose(float(a), float(b), rel_tol=1e-12, abs_tol=0.0)
    return a == b


class ResponseEncoder:
    """Designs and dataset points -> network features, with the range and base checks.

    Parameters
    ----------
    space : DesignSpace
        The dataset's space (every variable the data was sampled over).
    base : Design
        The dataset's base design (``settings.base_design``).
    """

    def __init__(self, space: DesignSpace, base: Any):
        self.space, self.base = space, base
        self.net_space = network_space(space)
        self._fixed = {k: v for k, v in flatten(base.to_dict()).items() if not self._covered(k)}

    def _covered(self, key: str) -> bool:
        return key in self.space.names or key.startswith(_IGNORED)

    @property
    def feature_names(self) -> list[str]:
        """Names of the network's input features, in column order."""
        return self.net_space.feature_names()

    # --- designs ------------------------------------------------------------------------
    def check_base(self, design: Any) -> None:
        """Refuse a design that differs from the base outside the space (first key named)."""
        flat = {k: v for k, v in flatten(design.to_dict()).items() if not self._covered(k)}
        for k in sorted(set(flat) | set(self._fixed)):
            a, b = flat.get(k, "<absent>"), self._fixed.get(k, "<absent>")
            if not _same(a, b):
                raise InputError(Problem(k, a, f"must be {b!r} as in the model's base design "
                                         f"'{self.base.meta.name}': the model varies only "
                                         + ", ".join(self.space.names)), "design outside the trained space")

    def values_of(self, design: Any) -> dict[str, Any]:
        """The space's values of one design (the ring material as its properties)."""
        self.check_base(design)
        mat = design.ring_material
        if mat is None and any(n.startswith(MATERIAL_PREFIX) for n in self.space.names):
            raise InputError(Problem("ring.material", design.ring.material, "must be an elastic material: the "
                                     "model was trained on elastic rings, not a rigid joint"))
        out: dict[str, Any] = {}
        for name in self.space.names:
            if not name.startswith(MATERIAL_PREFIX):
                out[name] = _get(design, name)
                continue
            prop = name[len(MATERIAL_PREFIX):]
            if prop == "allowable_shear_strain":
                out[name] = mat.allowable_shear_stress_Pa / mat.shear_modulus_Pa
            else:
                out[name] = float(getattr(mat, prop))
        return out

    def values_of_designs(self, designs: Iterable[Any]) -> dict[str, np.ndarray]:
        """Columns of the space's values for several designs."""
        rows = [self.values_of(d) for d in designs]
        return {n: np.asarray([r[n] for r in rows], dtype=object if isinstance(self.space[n], Categorical)
                              else float) for n in self.space.names}

    # --- checks and features ------------------------------------------------------------
    def check(self, values: Mapping[str, Any], what: str = "") -> None:
        """Every value inside the trained space; a material property is named as one."""
        try:
            self.space.check(values)
        except InputError as err:
            problems = [Problem(_named(p.field), p.value, p.allowed.replace("must be in", "must be in the "
                                "trained range") if p.allowed.startswith("must be in") else p.allowed, p.unit)
                        for p in err.problems]
            raise InputError(problems, what or "outside the trained space") from None

    def columns(self, values: Mapping[str, Any]) -> dict[str, np.ndarray]:
        """The space's columns as arrays of one length (a scalar broadcasts)."""
        n = max((np.size(values[k]) for k in self.space.names if k in values), default=1)
        out: dict[str, np.ndarray] = {}
        for k in self.space.names:
            if k not in values:
                continue
            v = values[k]
            if isinstance(self.space[k], Categorical):
                out[k] = np.asarray([v] * n, dtype=object) if isinstance(v, str) else np.asarray(v, dtype=object)
            else:
                out[k] = np.broadcast_to(np.asarray(v, dtype=float), (n,)).reshape(n)
        return out

    def features(self, values: Mapping[str, Any], checked: bool = False) -> np.ndarray:
        """Rows of network features in [-1, 1] (float64); values outside the space are refused
        (``checked=True``: the caller has run ``check`` on these values already)."""
        if not checked:
            self.check(values)
        n = max(np.size(values[k]) for k in self.net_space.names)
        cols = []
        for v in self.net_space.variables:  # the space's encoding, without its second range check
            if isinstance(v, Categorical):
                raw = values[v.name]
                idx = np.full(n, v.levels.index(raw)) if isinstance(raw, str) else v.index(raw)
                cols.append(np.eye(len(v.levels))[idx] * 2.0 - 1.0)
            else:
                u = v.to_unit(np.broadcast_to(np.asarray(values[v.name], dtype=float), (n,)))
                cols.append((2.0 * u - 1.0)[:, None])
        return np.hstack(cols)


def _get(design: Any, name: str) -> Any:
    node = design
    for part in name.split("."):
        node = getattr(node, part)
    return node


def _named(field: str) -> str:
    """``material.youngs_modulus_Pa`` -> ``ring material youngs_modulus_Pa``."""
    return f"ring material {field[len(MATERIAL_PREFIX):]}" if field.startswith(MATERIAL_PREFIX) else field
