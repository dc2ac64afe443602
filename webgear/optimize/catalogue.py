"""The ring materials a search may choose, and their surrogate columns.

A search offers the ring material as one categorical variable (``ring.material``) over a
catalogue: the library's physical materials plus the campaign's own (``webgear.physics.materials.
search_catalogue``), narrowed to the campaign's list. The response surrogate knows a material
only by its five properties (the ``material.*`` columns of its space); a material whose
properties lie outside the trained ranges cannot be predicted, so it is left out of the search
and listed with the reason (``excluded``) rather than extrapolated.
"""

from __future__ import annotations

from typing import Any, Mapping

import numpy as np

from webgear.physics.errors import InputError, Problem
from webgear.physics.materials import Material, material_from_table, search_catalogue
from webgear.physics.space import Continuous, DesignSpace

MATERIAL_VAR = "ring.material"
MATERIAL_PREFIX = "material."
MATERIAL_COLUMNS = ("material.youngs_modulus_Pa", "material.poisson_ratio", "material.density_kg_per_m3",
                    "material.damping_ratio", "material.allowable_shear_strain")


def material_columns(mat: Material) -> dict[str, float]:
    """The five ``material.*`` surrogate columns of a material (Pa, -, kg/m^3, -, -); the
    allowable shear strain is tau_allow / G (``webgear.physics.datagen.response.design_of`` inverts it)."""
    return {"material.youngs_modulus_Pa": float(mat.youngs_modulus_Pa),
            "material.poisson_ratio": float(mat.poisson_ratio),
            "material.density_kg_per_m3": float(mat.density_kg_per_m3),
            "material.damping_ratio": float(mat.damping_ratio),
            "material.allowable_shear_strain": float(mat.allowable_shear_stress_Pa / mat.shear_modulus_Pa)}


def material_outside(mat: Any, space: DesignSpace) -> list[str]:
    """Each property of ``mat`` outside the space's trained range, as 'property = v, outside [lo, hi]'."""
    out = []
    for col, v in material_columns(mat).items():
        if col not in space.names:
            continue
        var = space[col]
        if isinstance(var, Continuous) and not var.low <= v <= var.high:
            out.append(f"{col.split('.', 1)[1]} = {v:.4g} {var.unit}, outside the trained [{var.low:.4g}, "
                       f"{var.high:.4g}]".replace(" -,", ","))
    return out


def outside_reason(mat: Material, space: DesignSpace) -> str:
    """Why ``mat`` lies outside the space's trained material ranges ("" when inside)."""
    return "; ".join(material_outside(mat, space))


def user_materials(tables: Mapping[str, Any]) -> dict[str, Material]:
    """The campaign's own ``[materials.NAME]`` tables as Materials (every problem at once)."""
    out: dict[str, Material] = {}
    problems: list[Problem] = []
    for name, table in tables.items():
        if isinstance(table, Material):
            out[name] = table
            continue
        try:
            out[name] = material_from_table(name, dict(table))
        except InputError as err:
            problems += err.problems
    if problems:
        raise InputError(problems, "campaign materials")
    return out


def build_catalogue(space: DesignSpace, base: Any, own: Mapping[str, Material], names: tuple[str, ...],
                    include_unphysical: bool) -> tuple[dict[str, Material], dict[str, str]]:
    """(the materials a search may pick, name -> Material; the excluded ones, name -> reason).

    ``names`` narrows the catalogue (empty: all of it); an unknown name is an ``InputError``.
    The base design's own ``[materials]`` count as the user's."""
    extra = {**dict(base.materials), **dict(own)}
    every = search_catalogue(extra, include_unphysical=True)
    allowed = search_catalogue(extra, include_unphysical=include_unphysical)
    unknown = [n for n in names if n not in every]
    if unknown:
        raise InputError([Problem("search.materials", n, "is not a material of the library or the campaign; "
                                  "known: " + ", ".join(sorted(every))) for n in unknown])
    excluded: dict[str, str] = {}
    chosen: dict[str, Material] = {}
    for name in (names or tuple(every)):
        mat = every[name]
        if name not in allowed:
            excluded[name] = "not physical (" + mat.unphysical_reason + "); include_unphysical puts it back"
            continue
        why = outside_reason(mat, space)
        if why:
            excluded[name] = why
            continue
        chosen[name] = mat
    if not chosen:
        raise InputError(Problem("search.materials", list(names) or "<catalogue>",
                                 "leaves no material inside the surrogate's trained ranges: "
                                 + "; ".join(f"{k}: {v}" for k, v in excluded.items())))
    return chosen, excluded


def material_table(mats: Mapping[str, Material], names: np.ndarray) -> dict[str, np.ndarray]:
    """The ``material.*`` columns of an array of material names."""
    props = {n: material_columns(m) for n, m in mats.items()}
    return {c: np.array([props[str(n)][c] for n in names], dtype=float) for c in MATERIAL_COLUMNS}
