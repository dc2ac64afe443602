"""``webgear ring``: the elastic ring of a design made of each material, on both load paths."""

from __future__ import annotations

import argparse

from webgear.physics.design import LOAD_PATHS
from webgear.physics.errors import DesignError
from webgear.physics.materials import RIGID
from webgear.physics.summary import ring_summary

from .common import add_design_arg, design_from_args, emit_json, print_table

_KEYS = ("axial_stiffness_N_per_m", "torsional_stiffness_Nm_per_rad", "lateral_stiffness_N_per_m",
         "static_windup_deg", "max_shear_stress_Pa", "shear_stress_margin", "spline_clearance_deg")
_HEADERS = ["material", "k_axial N/m", "k_tors N m/rad", "k_lat N/m", "windup deg", "tau_max MPa", "margin",
            "spline gap deg"]


def _path_results(d, path: str, names: list[str]) -> dict:
    """The ring on ``path`` in every material; a path the design's geometry cannot take is
    reported (its problems, as text) instead of failing the whole comparison."""
    try:
        base = d.updated({"ring.load_path": path})
    except DesignError as err:
        return {"fits": False, "problems": [str(p) for p in err.problems]}
    return {"fits": True, "rings": {n: ring_summary(base.updated({"ring.material": n})) for n in names}}


def _compare(args: argparse.Namespace) -> int:
    d = design_from_args(args)
    names = args.materials or [n for n in d.library if n != d.gear_pair.material] + [RIGID]
    paths = [args.load_path] if args.load_path else list(LOAD_PATHS)
    results = {p: _path_results(d, p, names) for p in paths}
    if args.json:
        own = results.get(d.ring.load_path, {})
        # "rings": the design's own load path (as before there was a choice); "load_paths": each one
        emit_json({"design": d.meta.name, "load_path": d.ring.load_path, "rings": own.get("rings", {}),
                   "load_paths": results})
        return 0
    for path, res in results.items():
        mark = " (the design's)" if path == d.ring.load_path else ""
        print(f"\nload path '{path}'{mark}: ring of design '{d.meta.name}' under its design torque")
        if not res["fits"]:
            print("  does not fit this design: " + "; ".join(res["problems"]))
            continue
        rows = [[n] + (["rigid"] * len(_KEYS) if r["rigid"] else
                       [r[k] / (1e6 if k.endswith("_Pa") else 1.0) for k in _KEYS])
                for n, r in res["rings"].items()]
        print_table(_HEADERS, rows)
    unphysical = [n for n in names if n in d.library and not d.library[n].physical]
    if unphysical:
        print("\nnot physical materials (left out of design searches; see webgear materials): "
              + ", ".join(unphysical))
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``webgear ring`` to the command parser."""
    p = sub.add_parser("ring", help="elastic-ring stiffness, wind-up and stress by material and load path")
    s = p.add_subparsers(dest="action", metavar="ACTION", required=True)
    c = s.add_parser("compare", help="the design's ring made of each material, on both load paths",
                     description="Axial, torsional and lateral stiffness, static wind-up, peak shear stress and "
                                 "margin of the design's ring for each material of the library, on the axial load "
                                 "path (seed Eq. 25-32: a tube loaded end to end, exact annulus, Timoshenko shear) "
                                 "and on the radial one (a bonded layer between web and rim, seed Fig. 1); "
                                 "see docs/ring.md.")
    add_design_arg(c)
    c.add_argument("--materials", nargs="+", help="materials to compare (default: all but the gear material)")
    c.add_argument("--load-path", choices=LOAD_PATHS, help="show only this load path (default: both)")
    c.add_argument("--json", action="store_true", help="machine-readable output")
    c.set_defaults(func=_compare)
