"""The parts of a campaign file that depend on the design space: the space itself, the base
design, the campaign's own materials and the ``[search]`` table.

A space's material is five virtual property columns (``material.youngs_modulus_Pa``, ...; see
``webgear.physics.datagen.response``); a search does not move those columns one by one (a point between
two materials is no material one can buy) but chooses ``ring.material`` from a catalogue, whose
entries must therefore lie inside the columns' trained ranges.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Mapping

from webgear.physics.errors import InputError
from webgear.physics.space import Categorical, Continuous, DesignSpace

from .catalogue import material_outside
from .config_read import Reader, near
from .specs import SearchSpec

SPECS_DIR = Path(__file__).resolve().parents[2] / "datasets" / "specs"   # the checkout's datasets/specs/
MATERIAL_VARIABLE = "ring.material"
"""The searched choice of ring material (a catalogue name), standing for the material columns."""
MATERIAL_COLUMNS = ("material.youngs_modulus_Pa", "material.poisson_ratio", "material.density_kg_per_m3",
                    "material.damping_ratio", "material.allowable_shear_strain")
UNCERTAIN_PREFIXES = ("gear_pair.errors.", "operating.")
"""Inputs a production gearbox does not choose: manufacturing errors and the operating point.
They are varied by the objective's bands and envelope, never searched."""
VIRTUAL = "virtual"   # webgear.physics.datagen.response.MATERIAL: the name a point's material takes


def is_uncertain(name: str) -> bool:
    """Whether the variable ``name`` is an uncertain input (a manufacturing error or the operating point)."""
    return name.startswith(UNCERTAIN_PREFIXES)


def searchable(space: DesignSpace) -> list[str]:
    """The names a ``[search]`` may list: the space's design variables (not uncertain, not a
    material column) and ``ring.material`` when the space has the material columns."""
    out = [n for n in space.names if not is_uncertain(n) and not n.startswith("material.")]
    if all(c in space.names for c in MATERIAL_COLUMNS):
        out.append(MATERIAL_VARIABLE)
    return out


def searched_variables(search: SearchSpec, space: DesignSpace) -> list[str]:
    """The variables a search moves: ``search.variables`` (all searchable names when empty)
    without the fixed ones, in the space's order."""
    names = list(search.variables) or searchable(space)
    return [n for n in searchable(space) if n in names and n not in search.fixed]


# --- the space --------------------------------------------------------------------------------
def read_space(value: Any, base_dir: Path, R: Reader) -> tuple[str, dict[str, Any], DesignSpace | None]:
    """``space = "NAME"`` (datasets/specs/NAME.toml), a path (relative to the campaign file) to a
    spec, or an inline ``[space.variables.*]`` table."""
    if isinstance(value, Mapping):
        extra = [k for k in value if k != "variables"]
        R.keys({k: value[k] for k in extra}, "space", ["variables"])
        table = value.get("variables")
        if not isinstance(table, Mapping) or not table:
            R.add("space.variables", table if table is not None else "<missing>",
                  "an inline space must declare at least one [space.variables.NAME] table (empty space)")
            return "inline", {}, None
        return "inline", dict(table), _space(table, "space.variables", R)
    if not isinstance(value, str) or not value:
        R.add("campaign.space", value, "must be a spec name in datasets/specs/ or a path to a spec")
        return str(value), {}, None
    path = SPECS_DIR / f"{value}.toml" if "/" not in value and not value.endswith(".toml") else base_dir / value
    if not path.is_file():
        names = sorted(p.stem for p in SPECS_DIR.glob("*.toml"))
        R.add("campaign.space", value, "is neither a spec in datasets/specs/ nor a spec file (relative to the "
              "campaign file)", hint=near(value, names))
        return value, {}, None
    from webgear.physics.tomlio import read_toml
    try:
        data = read_toml(path)
    except InputError as err:
        R.extend(err.problems, "campaign.space")
        return value, {}, None
    table = data.get("variables")
    if not isinstance(table, Mapping) or not table:
        R.add("campaign.space", value, f"{path.name} has no [variables.NAME] tables (empty space)")
        return value, {}, None
    # a path is kept resolved against the campaign file's folder, so the run finds it from any folder
    label = value if path.parent == SPECS_DIR else str(path.resolve())
    return label, dict(table), _space(table, "space.variables", R)


def space_file(label: str) -> Path | None:
    """The spec file a campaign's space label names (a name in datasets/specs/ or a resolved path);
    None for an inline space."""
    if label == "inline":
        return None
    p = Path(label)
    if p.is_file():
        return p
    root = SPECS_DIR / f"{label}.toml"
    return root if root.is_file() else None


def space_solver(label: str, R: Reader) -> dict[str, Any]:
    """The ``[settings.solver]`` table of the space's spec file (empty for an inline space or a
    file without one); a malformed one is a problem in ``R``."""
    src = space_file(label)
    if src is None:
        return {}
    from webgear.physics.tomlio import read_toml
    try:
        settings = read_toml(src).get("settings", {})
    except InputError:
        return {}   # read_space has reported the file
    solver = settings.get("solver", {}) if isinstance(settings, Mapping) else {}
    if not isinstance(solver, Mapping):
        R.add("campaign.space", label, f"{src.name}: [settings.solver] must be a table of solver settings")
        return {}
    return dict(solver)


def _space(table: Mapping[str, Any], path: str, R: Reader) -> DesignSpace | None:
    try:
        space = DesignSpace.from_dict(table, path)
    except InputError as err:
        R.extend(err.problems)
        return None
    given = [c for c in MATERIAL_COLUMNS if c in space.names]
    if given and len(given) != len(MATERIAL_COLUMNS):
        for c in MATERIAL_COLUMNS:
            if c not in given:
                R.add(f"{path}.{c}", "<missing>", "a virtual ring material needs all five material columns")
        return None
    return space


# --- base design and materials -----------------------------------------------------------------
def read_base(value: Any, base_dir: Path, R: Reader) -> Any:
    """The base design ``campaign.base_design`` names (a shipped design, or a file relative to ``base_dir``),
    None with its problems in ``R``."""
    from webgear.physics.design import load_design, shipped_designs
    if not isinstance(value, str) or not value:
        R.add("campaign.base_design", value, "must be a shipped design name or a path to a design file")
        return None
    target: str | Path = value if value in shipped_designs() else base_dir / value
    if isinstance(target, Path) and not target.is_file():
        R.add("campaign.base_design", value, "is neither a shipped design nor a design file (relative to the "
              "campaign file)", hint=near(value, shipped_designs()))
        return None
    try:
        return load_design(target)
    except InputError as err:
        R.extend(err.problems, "campaign.base_design")
        return None


def read_materials(table: Mapping[str, Any], R: Reader) -> dict[str, Any]:
    """The campaign's own ``[materials.NAME]`` tables as ``Material`` records."""
    from webgear.physics.materials import RIGID, builtin_materials, material_from_table
    out: dict[str, Any] = {}
    builtin = builtin_materials()
    for name, t in table.items():
        if name in builtin or name in (RIGID, VIRTUAL):
            R.add(f"materials.{name}", name, "shadows a built-in or reserved material name; choose another name")
            continue
        try:
            out[name] = material_from_table(name, t)
        except InputError as err:
            R.extend(err.problems)
    return out


def base_problems(space: DesignSpace, base: Any, library: Mapping[str, Any], R: Reader) -> None:
    """The base design's own values (the nominal scenario, and every variable not searched) lie
    inside the space."""
    for var in space.variables:
        if var.name.startswith("material."):
            continue
        node = base
        for part in var.name.split("."):
            node = getattr(node, part, None)
        if isinstance(var, Continuous) and not (isinstance(node, (int, float)) and var.low <= node <= var.high):
            R.add("campaign.base_design", f"{var.name} = {node}", f"must lie in the space's [{var.low}, {var.high}]",
                  var.unit)
        elif isinstance(var, Categorical) and node not in var.levels:
            R.add("campaign.base_design", f"{var.name} = {node}", "must be one of " + ", ".join(var.levels))
    if MATERIAL_VARIABLE in searchable(space) and base.ring.material in library:
        for text in material_outside(library[base.ring.material], space):
            R.add("campaign.base_design", f"ring.material = {base.ring.material}", f"its {text}")


# --- [search] ------------------------------------------------------------------------------
_SEARCH = ("variables", "materials", "include_unphysical", "bounds", "fixed")


def read_search(t: Mapping[str, Any], space: DesignSpace, library: Mapping[str, Any], R: Reader) -> SearchSpec:
    """``[search]`` checked against the space and the material library (built-in + own)."""
    R.keys(t, "search", _SEARCH)
    ok = searchable(space)
    inc = R.boolean(t.get("include_unphysical", False), "search.include_unphysical") or False
    variables = R.names(t.get("variables", []), "search.variables") or []
    for n in variables:
        if n not in ok:
            R.add("search.variables", n, _why_not_searchable(n, space), hint="" if n in space.names else near(n, ok))
    fixed = _fixed(R.table(t, "fixed", "search.fixed"), space, library, inc, R)
    for n in sorted(set(variables) & set(fixed)):
        R.add("search.fixed", n, "is also listed in search.variables: search it or fix it, not both")
    search = SearchSpec(tuple(variables), {}, fixed, (), inc)
    moved = searched_variables(search, space)
    if not moved and all(n in ok for n in variables):
        R.add("search", "<no variable>", "leaves no variable to search (every one fixed or left out): the search "
              "space is empty")
    bounds = _bounds(R.table(t, "bounds", "search.bounds"), space, moved, R)
    materials = R.names(t.get("materials", []), "search.materials") or []
    if materials and MATERIAL_VARIABLE not in moved:
        R.add("search.materials", materials, "needs ring.material among the searched variables (it is "
              + ("fixed" if MATERIAL_VARIABLE in fixed else "not searched") + ")")
    for name in materials:
        _material_ok(name, "search.materials", space, library, inc, R)
    return SearchSpec(tuple(variables), bounds, fixed, tuple(materials), inc)


def _why_not_searchable(n: str, space: DesignSpace) -> str:
    if is_uncertain(n):
        return "is an uncertain input, not a design variable: vary it with [objective.bands] or [objective.envelope]"
    if n.startswith("material.") and n in space.names:
        return "is a material property column: search the ring material as ring.material (see search.materials)"
    return "is not a design variable of the space"


def _material_ok(name: Any, path: str, space: DesignSpace, library: Mapping[str, Any], inc: bool, R: Reader) -> bool:
    if name not in library:
        R.add(path, name, "is not a material of the library or of this campaign's [materials]",
              hint=near(str(name), library))
        return False
    mat = library[name]
    if not mat.physical and not inc:
        R.add(path, name, f"is marked unphysical ({mat.unphysical_reason})",
              hint="set search.include_unphysical = true to search it anyway")
        return False
    bad = material_outside(mat, space)
    for text in bad:
        R.add(path, name, f"its {text}: the surrogate cannot predict it")
    return not bad


def _fixed(t: Mapping[str, Any], space: DesignSpace, library: Mapping[str, Any], inc: bool,
           R: Reader) -> dict[str, Any]:
    ok, out = searchable(space), {}
    for n, v in t.items():
        p = f"search.fixed.{n}"
        if n not in ok:
            R.add(p, v, _why_not_searchable(n, space), hint="" if n in space.names else near(n, ok))
        elif n == MATERIAL_VARIABLE:
            if _material_ok(v, p, space, library, inc, R):
                out[n] = v
        elif isinstance(space[n], Categorical):
            if R.choice(v, p, space[n].levels) is not None:
                out[n] = v
        else:
            var = space[n]
            x = R.number(v, p, var.unit, ge=var.low, le=var.high)
            if x is not None:
                out[n] = x
    return out


def _bounds(t: Mapping[str, Any], space: DesignSpace, moved: list[str], R: Reader) -> dict[str, tuple[float, float]]:
    out = {}
    for n, b in t.items():
        p = f"search.bounds.{n}"
        if n == MATERIAL_VARIABLE or n not in space.names or not isinstance(space[n], Continuous):
            why = ("is not a variable of the space" if n not in space.names and n != MATERIAL_VARIABLE else
                   "is categorical: restrict the levels with search.fixed, the materials with search.materials")
            R.add(p, shown_bounds(b), why, hint="" if n in space.names or n == MATERIAL_VARIABLE else near(n, moved))
            continue
        if not isinstance(b, Mapping):
            R.add(p, b, "must be a table with low and high")
            continue
        R.keys(b, p, ("low", "high"))
        var = space[n]
        lo = R.number(b.get("low", "<missing>"), f"{p}.low", var.unit)
        hi = R.number(b.get("high", "<missing>"), f"{p}.high", var.unit)
        if lo is None or hi is None:
            continue
        if lo >= hi:
            R.add(f"{p}.low", lo, f"must be < high = {hi} (bounds reversed or empty)", var.unit)
        elif lo < var.low or hi > var.high:
            R.add(p, [lo, hi], f"must lie inside the space's [{var.low}, {var.high}]", var.unit)
        elif n not in moved:
            R.add(p, [lo, hi], "is not a searched variable (an uncertain input, fixed, or not in search.variables)")
        else:
            out[n] = (lo, hi)
    return out


def shown_bounds(b: Any) -> Any:
    """A bounds table as a problem line shows it: ``[low, high]`` (anything else as it is)."""
    return [b.get("low"), b.get("high")] if isinstance(b, Mapping) else b
