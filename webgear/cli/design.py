"""``webgear design show|check|init``: inspect, validate and start design files."""

from __future__ import annotations

import argparse

from pathlib import Path

from webgear.physics.summary import design_summary

from .common import (add_design_arg, add_force_arg, check_outputs, design_from_args, emit_json, print_tree, updated_by,
                     wrote)


def _show(args: argparse.Namespace) -> int:
    d = design_from_args(args)
    summary = design_summary(d)
    if args.json:
        emit_json({"design": d.to_dict(), **summary})
        return 0
    print(f"design '{d.meta.name}' ({args.design})")
    print_tree(d.to_dict(), "inputs")
    derived = {k: v for k, v in summary.items() if isinstance(v, dict)}
    print_tree(derived, "derived")
    r = summary["ring"]
    if not r["rigid"] and r["shear_stress_margin"] < 0:
        print(f"\nwarning: ring shear stress {r['max_shear_stress_Pa'] / 1e6:.3g} MPa exceeds the allowable "
              f"{r['allowable_shear_stress_Pa'] / 1e6:.3g} MPa of {r['material']} under the design torque")
    mat = d.ring_material
    if mat is not None and not mat.physical:
        print(f"\nwarning: ring material {d.ring.material} is not a physical material: {mat.unphysical_reason}")
    if r["rim_backup_ratio"] < 1.2:
        print(f"note: rim backup ratio {r['rim_backup_ratio']:.3g} < 1.2 (AGMA 2001 rim thickness factor K_B > 1)")
    return 0


def _check(args: argparse.Namespace) -> int:
    d = design_from_args(args)
    if args.json:
        emit_json({"valid": True, "name": d.meta.name, "file": args.design})
    else:
        print(f"{args.design}: valid design '{d.meta.name}'")
    return 0


def _init(args: argparse.Namespace) -> int:
    check_outputs(args.force, ("out", args.out))
    source = args.design or "reference"
    d = design_from_args(args)
    # the new design is its own: named after its file unless --name says otherwise
    name = args.name if args.name is not None else Path(args.out).stem
    d = updated_by("--name", d, {"meta.name": name})
    d.to_toml(args.out, overwrite=args.force)
    wrote(args.out, "design")
    if args.json:
        emit_json({"path": str(args.out), "name": d.meta.name, "from": source})
    else:
        print(f"{args.out}: design '{d.meta.name}', a copy of '{source}' to edit")
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``webgear design`` (show, init, check) to the command parser."""
    p = sub.add_parser("design", help="show, check or start a design file",
                       description="Inspect, validate and start design files (TOML, SI units; degrees and rpm "
                                   "where the key says so).")
    s = p.add_subparsers(dest="action", metavar="ACTION", required=True)
    show = s.add_parser("show", help="print a design and every derived quantity",
                        description="Print the design's inputs and every derived quantity: masses, inertias, "
                                    "gear geometry, contact ratios, ring and groove stiffness and damping, "
                                    "design torques, ring wind-up, shear stress and margin.")
    add_design_arg(show, positional=True)
    show.add_argument("--json", action="store_true", help="machine-readable output")
    show.set_defaults(func=_show)
    chk = s.add_parser("check", help="validate a design file (exit 2 and one line per problem if invalid)")
    add_design_arg(chk, positional=True)
    chk.add_argument("--json", action="store_true", help="machine-readable output")
    chk.set_defaults(func=_check)
    ini = s.add_parser("init", help="write a copy of a shipped design (or any design) to start your own",
                       description="Write a copy of a design (default: the shipped reference) to a new TOML file "
                                   "to edit. The new design is named after the file (meta.name = the file name "
                                   "without .toml) unless --name is given. A missing parent folder is created.")
    ini.add_argument("out", help="path of the new TOML file")
    ini.add_argument("--name", help="meta.name of the new design (default: the file name without .toml)")
    add_design_arg(ini)
    add_force_arg(ini, "an existing file")
    ini.add_argument("--json", action="store_true", help="machine-readable output")
    ini.set_defaults(func=_init)
