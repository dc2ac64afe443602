"""The campaign report's first section, the answer: the recommended design against the baseline
and the base geometry with the best catalogue material, the robust objective predicted (+- std)
and verified, every limit with its margin, and one figure comparing the three. All from
summary.json and baseline.json (the senses of the limits)."""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.figure import Figure as MplFigure

from .campaign_data import RunRecords
from .document import Figure, Section, Table

WHO = (("baseline", "baseline (base design)"), ("best_material", "base geometry, best material"),
       ("recommended", "recommended"))
LIMIT_UNITS = {"max_windup_deg": "deg"}


def _senses(R: RunRecords) -> dict[str, str]:
    return {c["name"]: c.get("sense", "<=") for c in R.baseline.baseline.constraints_verified}


def margin(value: float | None, limit: float | None, sense: str) -> float | None:
    """How far a verified value lies inside its limit, in the limit's unit (negative: broken)."""
    if value is None or limit is None:
        return None
    return limit - value if sense == "<=" else value - limit


def answer_section(R: RunRecords) -> Section:
    """The report's answer: the recommended design (or why there is none), the objective predicted and
    verified for the baseline, the best material and the recommendation, every verified limit with its margin,
    and their comparison figure; a note to resume when summary.json is missing."""
    s = R.summary
    if not s:
        return Section("answer", "The answer", ["The campaign has not finished (summary.json is missing): there is no "
                                                "answer yet; continue it with 'webgear campaign run --resume'."])
    designs = {k: s.get(k) for k, _ in WHO if s.get(k)}
    obj_name = s.get("objective_name", R.spec.objective.output)
    base_v = (designs["baseline"].get("objective") or {}).get("verified")
    blocks: list[Any] = []
    rec = designs.get("recommended")
    if rec is None:
        blocks.append("No candidate verified feasible: the campaign recommends no design. The baseline's values are "
                      "below for reference.")
    else:
        v = (rec.get("objective") or {}).get("verified")
        change = f" ({(v / base_v - 1):+.0%} against the baseline's {base_v:.4g})" if v is not None and base_v else ""
        met = "yes" if all(c["satisfied"] for c in rec["constraints"]) else "NO"
        blocks.append(f"Recommended: ring {rec.get('label') or '-'}, from round {_round(s)}; verified {obj_name} "
                      f"{v:.4g}{change}; every limit met: {met}. "
                      f"The design file is {R.path.name}/recommended.toml.")
    rows = []
    for key, label in WHO:
        d = designs.get(key)
        if d is None:
            continue
        o = d.get("objective") or {}
        v = o.get("verified")
        rows.append([label, d.get("label") or "-", o.get("predicted"), o.get("predicted_std"), v,
                     None if v is None or not base_v else v / base_v - 1])
    blocks.append(Table(["design", "ring material", f"{obj_name} predicted (-)", "predicted std (-)",
                         f"{obj_name} verified (-)", "change to baseline (-)"], rows,
                        "The objective predicted by the surrogate (mean and std) and verified with the full model "
                        f"({R.spec.verification.bearing} bearings) over the objective's scenarios.", digits=4))
    senses = _senses(R)
    names = [c["name"] for c in designs["baseline"]["constraints"]]
    lim_rows = []
    for n in names:
        per = {k: next((c for c in d["constraints"] if c["name"] == n), None) for k, d in designs.items()}
        limit = next((c["limit"] for c in per.values() if c), None)
        sense = senses.get(n, "<=")
        row: list[Any] = [f"{n} ({LIMIT_UNITS.get(n, '-')})", f"{sense}\u00a0{limit:g}" if limit is not None else "-"]
        for key, _ in WHO:
            if key in designs:
                c = per.get(key)
                row += [None if c is None else c["value"], None if c is None else margin(c["value"], limit, sense)]
        lim_rows.append(row)
    heads = ["limit (unit)", "must be"]
    for key, label in WHO:
        if key in designs:
            heads += [f"{label}: value", f"{label}: margin"]
    blocks.append(Table(heads, lim_rows, "Every limit verified with the full model at its worst scenario, and its "
                                         "margin (how far inside the limit, in its unit; negative: broken).",
                        digits=4))
    blocks.append(Figure(comparison_figure(designs, senses, obj_name),
                         f"Left: {obj_name}, verified (bars) and predicted +- 2 std (markers). Right: each limit's "
                         "use (value over limit for an upper limit, limit over value for a lower one; 1 = at the "
                         "limit)."))
    return Section("answer", "The answer", blocks)


def _round(s: dict[str, Any]) -> str:
    rounds = s.get("rounds") or []
    return str(rounds[-1].get("round")) if rounds else "?"


def comparison_figure(designs: dict[str, Any], senses: dict[str, str], obj_name: str) -> MplFigure:
    """Left, the verified objective of each design (bars) with its prediction +- 2 std; right, the use of
    each limit (value over limit for an upper limit, limit over value for a lower one; 1 = at the limit)."""
    labels = dict(WHO)
    keys = list(designs)
    colours = {"baseline": "0.55", "best_material": "tab:blue", "recommended": "tab:red"}
    fig = MplFigure(figsize=(6.5, 3.2), constrained_layout=True)
    a1, a2 = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1, 1.6]})
    for i, k in enumerate(keys):
        o = designs[k].get("objective") or {}
        a1.bar(i, o.get("verified") or np.nan, color=colours[k], alpha=0.85)
        if o.get("predicted") is not None:
            a1.errorbar(i, o["predicted"], yerr=2 * (o.get("predicted_std") or 0.0), fmt="o", color="k", ms=3, lw=0.8)
    short = {"baseline": "baseline", "best_material": "best material", "recommended": "recommended"}
    a1.set_xticks(range(len(keys)), [short[k] for k in keys], fontsize=6.5, rotation=20, ha="right")
    a1.set_ylabel(f"{obj_name} (-)", fontsize=7)
    names = [c["name"] for c in designs[keys[0]]["constraints"] if c["name"] != "buildable"]
    w = 0.8 / len(keys)
    for i, k in enumerate(keys):
        use = []
        for n in names:
            c = next((c for c in designs[k]["constraints"] if c["name"] == n), None)
            v, lim = (c or {}).get("value"), (c or {}).get("limit")
            if v is None or lim is None or (v == 0 if senses.get(n) == ">=" else lim == 0):
                use.append(np.nan)
            else:
                use.append(v / lim if senses.get(n, "<=") == "<=" else lim / v)
        a2.barh(np.arange(len(names)) + (i - (len(keys) - 1) / 2) * w, use, w, color=colours[k], label=labels[k])
    a2.axvline(1.0, color="k", lw=0.8, ls="--")
    a2.set_yticks(range(len(names)), names, fontsize=6.5)
    a2.invert_yaxis()
    a2.set_xlabel("use of the limit (-); 1 = at the limit", fontsize=7)
    a2.legend(fontsize=6, loc="upper center", bbox_to_anchor=(0.5, -0.22), ncol=3, frameon=False)
    for a in (a1, a2):
        a.tick_params(labelsize=6.5)
        a.grid(alpha=0.3, axis="x" if a is a2 else "y")
    return fig
