"""``webgear motion-map``: where the full model's motion is not period-1 (run the study, show its
table, draw it)."""

from __future__ import annotations

import argparse
import sys

from .common import Output, Refusals, add_force_arg, check_outputs, emit_json, print_table, wrote


def _mm():
    from webgear.physics import motion_map
    return motion_map


def _run(args: argparse.Namespace) -> int:
    mm = _mm()
    ref = Refusals()
    ref.integer("--ics", args.ics, 1, 16)
    ref.integer("--refine", args.refine, 0, 4)
    ref.integer("--lyapunov-periods", args.lyapunov_periods, 10, 1_000_000)
    ref.done()
    check_outputs(True, Output("--out", args.out, folder=True, reuse=True))
    kw = {}
    if args.quick:
        kw = {"cases": [mm.MapCase("located", "peek"), mm.MapCase("reference", "silicone_rubber")],
              "speeds_rpm": (2000.0, 8000.0, 14000.0), "powers_kW": (1.0, 14.0, 200.0)}
    say = None if args.json else (lambda line: print(line, file=sys.stderr))
    res = mm.run_motion_map(args.out, ics=args.ics, refine=args.refine, lyapunov_periods=args.lyapunov_periods,
                            progress=not args.json, report=say, **kw)
    return _show_map(res, args.json)


def _show_map(res, as_json: bool) -> int:
    regs = _mm().regions(res)
    if as_json:
        emit_json({"regions": regs, "labels": res.meta.get("labels", {}), "seconds": res.meta.get("seconds", {})})
        return 0
    print_table(["case", "motion", "points", "speed rpm", "power kW", "max lambda 1/s", "starts disagree at"],
                [(r["case"], r["motion"], r["points"], f"{r['speed_rpm'][0]:.0f}-{r['speed_rpm'][1]:.0f}",
                  f"{r['power_kW'][0]:.3g}-{r['power_kW'][1]:.3g}",
                  "" if r["lyapunov_per_s_max"] is None else f"{r['lyapunov_per_s_max']:.3g}",
                  "; ".join(f"{c['speed_rpm']:.0f} rpm {c['power_kW']:.3g} kW: " + "/".join(c["motions"])
                            for c in r["coexisting"])) for r in regs])
    return 0


def _show(args: argparse.Namespace) -> int:
    res = _mm().load_motion_map(args.data) if args.data else _mm().load_motion_map()
    return _show_map(res, args.json)


def _plot(args: argparse.Namespace) -> int:
    check_outputs(args.force, ("--plot", args.plot))
    res = _mm().load_motion_map(args.data) if args.data else _mm().load_motion_map()
    from webgear.reports.figures.motion_map import plot_motion_map
    plot_motion_map(res, args.plot, overwrite=args.force)
    wrote(args.plot, "figure")
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``webgear motion-map`` to the command parser."""
    p = sub.add_parser("motion-map", help="where the motion is not period-1: a map over speed and power per ring",
                       description="The motion map of the full model (docs/dynamics.md, 'Where the non-periodic "
                                   "motion is'): 'run' solves the study into a folder (resumable), 'show' prints "
                                   "its regions, 'plot' draws it. Without --data, show and plot read the shipped "
                                   "study.")
    s = p.add_subparsers(dest="action", metavar="ACTION")
    r = s.add_parser("run", help="run the study into a folder (an interrupted run resumes)")
    r.add_argument("--out", required=True, help="output folder (points.csv, meta.json, checkpoints/)")
    r.add_argument("--quick", action="store_true", help="two cases on a 3 x 3 grid (a minute or two)")
    r.add_argument("--ics", type=int, default=3, help="starts at the points next to a change of label (default 3)")
    r.add_argument("--refine", type=int, default=1, help="midpoint refinements where a label changes (default 1)")
    r.add_argument("--lyapunov-periods", type=int, default=3000,
                   help="mesh periods of the exponent where a run does not settle (default 3000)")
    r.add_argument("--json", action="store_true", help="machine-readable output")
    r.set_defaults(func=_run)
    for name, fn, hlp in (("show", _show, "print the regions of each label"), ("plot", _plot, "draw the map")):
        q = s.add_parser(name, help=hlp)
        q.add_argument("--data", help="a study folder (default: the shipped study)")
        if name == "plot":
            q.add_argument("--plot", required=True, help="PNG file")
            add_force_arg(q)
        else:
            q.add_argument("--json", action="store_true", help="machine-readable output")
        q.set_defaults(func=fn)
    p.set_defaults(func=lambda a: (p.print_help(), 2)[1])
