"""The table of the optimize benchmark over its parts: per gearbox and budget, each method's seeds,
medians and the targets, with the reference optimum.

    python benchmarks/optimize_table.py [FILE.json ...] [--reference FILE.json ...] [--out NAME] [--docs FILE.md]
    -> benchmarks/results/optimize_summary.json, and the markdown table on stdout (``--docs``: also
       between the ``<!-- optimize_table -->`` and ``<!-- /optimize_table -->`` lines of that page)

The parts are the ``benchmarks/optimize.py`` results (default: results/optimize_located.json,
optimize_located_shipped.json, optimize_located_prescreen.json, optimize_located_dataset.json,
optimize_aero.json and
optimize_marine.json where they exist), one
gearbox each, direct methods with their run's history. ``--reference`` adds files whose runs and
reference run count for the reference only (default: results/optimize.json, the earlier record
with its 1500-evaluation TPE run on located).

Per gearbox the reference is the best verified feasible robust objective over every run of every
part and reference file of that campaign, at any budget (a direct run's best over its whole
history). The targets, per gearbox and budget:

- the campaign's median <= 0.7 x the best direct method's median (direct: tpe, cmaes, random, gp);
- its worst seed no worse than that median;
- at budget 1000: its median within 0.001 (0.1 percentage points) of the reference;
- located, from scratch: its median within 0.001 of the shipped-surrogate campaign's median.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from benchmarks._harness import RESULTS, write  # noqa: E402

DIRECT = ("tpe", "cmaes", "random", "gp")
ORDER = ("campaign", "prescreen", "shipped", "tpe", "cmaes", "random", "gp")
PARTS = ("optimize_located", "optimize_located_shipped", "optimize_located_prescreen", "optimize_located_dataset", "optimize_aero", "optimize_marine")
WITHIN = 0.001


def _best(run: dict[str, Any]) -> float:
    return math.inf if run.get("best") is None else float(run["best"])


def summarise(parts: list[dict[str, Any]], refs: list[dict[str, Any]]) -> dict[str, Any]:
    """Per campaign: the runs by method and budget, the medians, the worst seeds, the reference and the
    targets (module docstring)."""
    out: dict[str, Any] = {}
    for p in parts:
        g = out.setdefault(p["campaign"]["name"], {"runs": [], "files": [], "wall_s": 0.0, "cpu_s": 0.0})
        g["runs"] += p["runs"]
        g["files"].append(p["benchmark"])
    for name, g in out.items():
        cands = [(_best(r), f"{r['method']}@{r['budget']} seed {r['seed']}") for r in g["runs"]]
        for p in refs:
            if p.get("campaign", {"name": "located"})["name"] != name:   # the earliest record: located
                continue
            cands += [(_best(r), f"{r['method']}@{r['budget']} seed {r['seed']} ({p['benchmark']})") for r in p["runs"]]
            ref = p.get("reference") or {}
            if ref.get("best") is not None:
                cands.append((float(ref["best"]), f"tpe@{ref['budget']} reference ({p['benchmark']})"))
        value, where = min(cands)
        g["reference"] = {"best": value, "from": where}
        cells: dict[str, list[dict[str, Any]]] = {}
        for r in g["runs"]:
            cells.setdefault(f"{r['method']}@{r['budget']}", []).append(r)
        g["cells"] = {}
        for k, v in cells.items():
            v = sorted(v, key=lambda r: r["seed"])
            g["cells"][k] = {"seeds": [r["seed"] for r in v], "best": [r.get("best") for r in v],
                             "median": float(np.median([_best(r) for r in v])), "worst": max(_best(r) for r in v),
                             **{f: [r.get(f) for r in v] for f in ("wall_s", "cpu_s", "evals")}}
        targets: dict[str, Any] = {}
        budgets = sorted({r["budget"] for r in g["runs"] if r["method"] == "campaign"})
        for b in budgets:
            c = g["cells"][f"campaign@{b}"]
            direct = {m: g["cells"][f"{m}@{b}"]["median"] for m in DIRECT if f"{m}@{b}" in g["cells"]}
            if direct:
                m, d = min(direct.items(), key=lambda kv: kv[1])
                targets[f"{b}"] = {"best_direct": m, "best_direct_median": d, "ratio": c["median"] / d,
                                   "median_le_0.7x": c["median"] <= 0.7 * d, "worst_seed_le_direct_median":
                                   c["worst"] <= d}
            if b >= 1000:
                targets.setdefault(f"{b}", {})["within_0.001_of_reference"] = c["median"] - value <= WITHIN
            s = g["cells"].get(f"shipped@{b}")
            if s is not None:
                targets.setdefault(f"{b}", {})["within_0.001_of_shipped"] = c["median"] - s["median"] <= WITHIN
        g["targets"] = targets
    return out


def _pct(v: Any) -> str:
    return "-" if v is None or not math.isfinite(float(v)) else f"{100 * float(v):.3g}"


def markdown(summary: dict[str, Any]) -> str:
    """One table row per gearbox, budget and method (verified best feasible robust objective, %), and
    the targets below each gearbox."""
    lines = []
    for name, g in summary.items():
        lines += [f"**{name}** (reference {_pct(g['reference']['best'])} %: {g['reference']['from']})", "",
                  "| budget | method | seeds | best per seed (%) | median (%) | wall s (median) | CPU s (median) |",
                  "| --- | --- | --- | --- | --- | --- | --- |"]
        def order(k: str) -> tuple[int, int, int]:
            m, b = k.split("@")
            if m in ORDER:
                return int(b), ORDER.index(m), 0
            return int(b), len(ORDER), int(m[len("campaign_d"):]) if m.startswith("campaign_d") else 0
        keys = sorted(g["cells"], key=order)
        for k in keys:
            c = g["cells"][k]
            m, b = k.split("@")
            wall = [w for w in c["wall_s"] if w is not None]
            cpu = [w for w in c["cpu_s"] if w is not None]
            cost = f"{np.median(wall):.0f} | " + (f"{np.median(cpu):.0f}" if cpu else "-") if wall else \
                "(its run at the largest budget) | -"
            lines.append(f"| {b} | {m} | {len(c['seeds'])} | {' / '.join(_pct(v) for v in c['best'])} | "
                         f"**{_pct(c['median'])}** | {cost} |")
        lines.append("")
        for b, t in g["targets"].items():
            parts = []
            if "ratio" in t:
                parts.append(f"campaign / best direct ({t['best_direct']}) {t['ratio']:.2f}: "
                             f"{'met' if t['median_le_0.7x'] else 'missed'} (<= 0.7); worst seed <= its median: "
                             f"{'yes' if t['worst_seed_le_direct_median'] else 'no'}")
            if "within_0.001_of_reference" in t:
                parts.append(f"within 0.1 pp of the reference: {'yes' if t['within_0.001_of_reference'] else 'no'}")
            if "within_0.001_of_shipped" in t:
                parts.append(f"within 0.1 pp of the shipped-surrogate campaign: "
                             f"{'yes' if t['within_0.001_of_shipped'] else 'no'}")
            lines.append(f"- budget {b}: " + "; ".join(parts))
        lines.append("")
    return "\n".join(lines)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("parts", nargs="*", type=Path)
    ap.add_argument("--reference", nargs="*", type=Path, default=[RESULTS / "optimize.json"])
    ap.add_argument("--out", default="optimize_summary")
    ap.add_argument("--docs", type=Path, help="a page whose <!-- optimize_table --> block gets the table")
    a = ap.parse_args()
    files = a.parts or [RESULTS / f"{n}.json" for n in PARTS if (RESULTS / f"{n}.json").exists()]
    parts = [json.loads(f.read_text()) for f in files]
    refs = [json.loads(f.read_text()) for f in a.reference if f.exists()]
    summary = summarise(parts, refs)
    write(a.out, {"parts": [str(f.name) for f in files], "reference_files": [str(f.name) for f in a.reference],
                  "gearboxes": summary}, echo=False)
    md = markdown(summary)
    print(md)
    if a.docs is not None:
        text = a.docs.read_text(encoding="utf-8")
        start, end = "<!-- optimize_table -->\n", "<!-- /optimize_table -->"
        if start not in text or end not in text:
            ap.error(f"--docs {a.docs}: no '<!-- optimize_table -->' ... '<!-- /optimize_table -->' block")
        head, rest = text.split(start, 1)
        a.docs.write_text(head + start + md + "\n" + end + rest.split(end, 1)[1], encoding="utf-8")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
