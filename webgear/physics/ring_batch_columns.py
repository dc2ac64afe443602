"""The columns of a batch of designs for ``webgear.physics.ring_batch``: checked, completed from the base.

A batch is a mapping of dotted design keys (the variables of ``datasets/specs/web_design.toml``)
to 1-D arrays of one length. A key the batch leaves out takes the base design's value. The ring
material is either the base's, a column ``ring.material`` of material names (the library and the
base's own ``[materials.NAME]``), or the five virtual-material columns ``material.*`` exactly as
``webgear.physics.datagen.response.design_of`` turns them into a material (G = E / (2 (1 + nu)), allowable
shear stress = allowable shear strain x G).

Bad input -- an unknown key, a column of another length or shape, text where a number belongs, a
non-finite number, a load path other than 'axial'/'radial', an unknown material name, some but
not all virtual-material columns -- raises ``InputError`` naming the key. Values a design would
refuse (a negative length, a Poisson ratio of 0.5) are not bad input here: ``feasibility`` reports
them as the design's problems.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np

from .errors import InputError, Problem
from .materials import RIGID

MATERIAL_KEYS = ("material.youngs_modulus_Pa", "material.poisson_ratio", "material.density_kg_per_m3",
                 "material.damping_ratio", "material.allowable_shear_strain")
"""The virtual ring material's columns (``webgear.physics.datagen.response``)."""

# numeric design keys a batch may vary, and how the base design gives each
_NUMERIC = {
    "ring.length_m": lambda d: d.ring.length_m,
    "ring.min_aperture_m": lambda d: d.ring.min_aperture_m,
    "ring.thickness_m": lambda d: d.ring.thickness_m,
    "ring.cone_angle_deg": lambda d: d.ring.cone_angle_deg,
    "ring.spline_engage_load_ratio": lambda d: d.ring.spline_engage_load_ratio,
    **{f"groove.{g}.{k}": (lambda d, g=g, k=k: getattr(getattr(d.groove, g), k))
       for g in ("pinion", "gear") for k in ("diameter_m", "length_m", "bore_m")},
    "web.mass_factor": lambda d: d.web.mass_factor,
    "gear_pair.errors.timing_error_m": lambda d: d.gear_pair.errors.timing_error_m,
    "operating.speed_rpm": lambda d: d.operating.speed_rpm,
    "operating.power_kW": lambda d: d.operating.power_kW,
}
_TEXT = ("ring.load_path", "ring.material")
KEYS = (*_NUMERIC, *_TEXT, *MATERIAL_KEYS)
"""Every key a batch may hold."""


@dataclass(frozen=True)
class Columns:
    """A checked batch: ``n`` rows; ``value(key)`` an array of length n or the base's scalar."""

    n: int
    given: Mapping[str, np.ndarray]
    base: Any
    radial: np.ndarray | bool
    E: np.ndarray | float
    G: np.ndarray | float
    nu: np.ndarray | float
    density: np.ndarray | float
    damping: np.ndarray | float
    allowable: np.ndarray | float
    rigid: np.ndarray | bool

    def value(self, key: str) -> np.ndarray | float:
        """The batch's column ``key``, or the base design's value where the batch does not vary it."""
        got = self.given.get(key)
        return got if got is not None else float(_NUMERIC[key](self.base))


def columns(base: Any, X: Mapping[str, Any]) -> Columns:
    """Check the batch ``X`` against ``base`` (a ``webgear.physics.design.Design``); see the module docstring."""
    if not isinstance(X, Mapping):
        raise InputError(Problem("X", type(X).__name__, "must be a mapping of design keys to 1-D arrays"))
    unknown = [k for k in X if k not in KEYS]
    if unknown:
        raise InputError([Problem(str(k), "<column>", "is not a key a ring batch can vary; known: " + ", ".join(KEYS))
                          for k in unknown])
    arrays = {k: np.asarray(v) for k, v in X.items()}
    n = _length(arrays)
    given = {k: _numeric(k, a) for k, a in arrays.items() if k in _NUMERIC or k in MATERIAL_KEYS}
    radial = _load_path(arrays.get("ring.load_path"), base)
    mat = _material(base, arrays, given)
    return Columns(n, given, base, radial, *mat)


def _length(arrays: Mapping[str, np.ndarray]) -> int:
    bad = [Problem(k, f"shape {a.shape}", "must be a 1-D array") for k, a in arrays.items() if a.ndim != 1]
    if bad:
        raise InputError(bad)
    if not arrays:
        return 0
    n = len(next(iter(arrays.values())))
    first = next(iter(arrays))
    wrong = [Problem(k, f"length {len(a)}", f"must have the length of '{first}', {n}")
             for k, a in arrays.items() if len(a) != n]
    if wrong:
        raise InputError(wrong)
    return n


def _numeric(key: str, a: np.ndarray) -> np.ndarray:
    if a.dtype.kind not in "fiu":
        raise InputError(Problem(key, f"dtype {a.dtype}", "must be an array of numbers"))
    a = a.astype(float, copy=False)
    finite = np.isfinite(a)
    if not finite.all():
        i = int(np.argmin(finite))
        raise InputError(Problem(key, float(a[i]), f"must be finite (row {i}, {int((~finite).sum())} rows)"))
    return a


def _text(key: str, a: np.ndarray, allowed: tuple[str, ...] | list[str]) -> tuple[np.ndarray, np.ndarray]:
    """Level index of each entry of ``a`` in ``allowed``; unknown levels raise naming ``key``."""
    if a.dtype.kind not in "UO":
        raise InputError(Problem(key, f"dtype {a.dtype}", "must be an array of strings"))
    idx = np.full(len(a), -1)
    for j, level in enumerate(allowed):
        idx[a == level] = j
    if (idx < 0).any():
        bad = sorted({repr(v) for v in a[idx < 0]})
        raise InputError(Problem(key, ", ".join(bad[:5]), "must be one of " + ", ".join(map(repr, allowed))))
    return idx, np.asarray(allowed, dtype=object)


def _load_path(a: np.ndarray | None, base: Any) -> np.ndarray | bool:
    if a is None:
        return base.ring.load_path == "radial"
    idx, _ = _text("ring.load_path", a, ("axial", "radial"))
    return idx == 1


def _material(base: Any, arrays: Mapping[str, np.ndarray], given: Mapping[str, np.ndarray]) -> tuple:
    """(E, G, nu, density, damping ratio, allowable shear stress, rigid) of each row."""
    virtual = [k for k in MATERIAL_KEYS if k in given]
    if virtual and "ring.material" in arrays:
        raise InputError(Problem("ring.material", "<column>", "cannot be given with the virtual material columns "
                                 + ", ".join(virtual)))
    if virtual:
        missing = [k for k in MATERIAL_KEYS if k not in given]
        if missing:
            raise InputError([Problem(k, "<missing>", "must be given with the other virtual-material columns "
                                      "(all of " + ", ".join(MATERIAL_KEYS) + ")") for k in missing])
        E, nu = given["material.youngs_modulus_Pa"], given["material.poisson_ratio"]
        G = E / (2.0 * (1.0 + nu))  # as design_of and Material derive it
        return (E, G, nu, given["material.density_kg_per_m3"], given["material.damping_ratio"],
                given["material.allowable_shear_strain"] * G, False)
    lib = base.library
    if "ring.material" in arrays:
        names = [RIGID, *sorted(lib)]
        idx, _ = _text("ring.material", arrays["ring.material"], names)
    else:
        names, idx = [base.ring.material], None
    props = np.array([[np.nan] * 6 if m == RIGID else
                      [lib[m].E, lib[m].G, lib[m].nu, lib[m].rho, lib[m].damping_ratio, lib[m].allowable_shear_stress_Pa]
                      for m in names])
    rigid = np.array([m == RIGID for m in names])
    if idx is None:
        return (*(float(v) for v in props[0]), bool(rigid[0]))
    return (*(props[idx, j] for j in range(6)), rigid[idx])
