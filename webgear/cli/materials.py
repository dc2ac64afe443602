"""``webgear materials``: the material library."""

from __future__ import annotations

import argparse

from webgear.physics.materials import RIGID, library, load_materials, search_catalogue

from .common import emit_json, flags_named, print_table


def _list(args: argparse.Namespace) -> int:
    with flags_named({"file": "--file"}):
        extra = load_materials(args.file) if args.file else {}
    lib = search_catalogue(extra) if args.search else library(extra)
    if args.json:
        emit_json({"materials": [m.summary() for m in lib.values()], "reserved": [RIGID]})
        return 0
    rows = [(m.name, m.E / 1e9, m.G / 1e9, m.nu, m.rho, m.damping_ratio, m.allowable_shear_stress_Pa / 1e6,
             "+".join(k.split("_")[0] for k in m.defined_by), "yes" if m.physical else "NO")
            for m in lib.values()]
    print_table(["name", "E GPa", "G GPa", "nu", "rho kg/m3", "xi", "tau_allow MPa", "given", "physical"], rows)
    for m in lib.values():
        if not m.physical:
            print(f"\n{m.name} is not a physical material (left out of design searches unless asked): "
                  f"{m.unphysical_reason}")
    print(f"\n'{RIGID}' (ring only): rim and web joined rigidly. Sources: webgear materials --json")
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``webgear materials`` to the command parser."""
    p = sub.add_parser("materials", help="list the material library",
                       description="List built-in materials (and user materials from a TOML file of "
                                   "[materials.NAME] tables with density_kg_per_m3, exactly two of "
                                   "youngs_modulus_Pa / shear_modulus_Pa / poisson_ratio, damping_ratio, "
                                   "allowable_shear_stress_Pa and source; physical = false with an "
                                   "unphysical_reason marks one no real material matches). See docs/materials.md.")
    p.add_argument("--file", help="extra materials TOML file")
    p.add_argument("--search", action="store_true",
                   help="only the search catalogue: the physical materials a design search chooses from")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(func=_list)
