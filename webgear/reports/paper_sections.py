"""The paper report's sections for seed Fig. 11-20 (speed and power, torque fluctuations, relief
grooves, web mass); ``webgear.reports.paper`` assembles them."""

from __future__ import annotations

from collections import Counter

import numpy as np

from . import paper_claims as pc
from .document import Figure, Table
from .paper_inputs import Inputs, missing_paragraph
from .paper_figures import Cols, dlc_lsc_figure, response_figure


def nearest(c: Cols, param: str, x: float) -> int:
    """Row of the CSV whose ``param`` is closest to ``x``."""
    return int(np.argmin(np.abs(np.asarray(c[param], float) - x)))


def _motion_at(c: Cols, rpm: float) -> str:
    i = nearest(c, "speed_rpm", rpm)
    return f"{c['motion'][i]} at {c['speed_rpm'][i]:.0f}"


def _have(inp: Inputs, names: dict[str, str]) -> tuple[list[tuple[str, Cols]], list]:
    got = [(label, name, inp.get(name)) for label, name in names.items()]
    missing = [n for _, n, c in got if c is None]
    return [(label, c) for label, _, c in got if c is not None], ([missing_paragraph(missing)] if missing else [])


def _summary_rows(series: list[tuple[str, Cols]], param: str, unit: str, scale: float = 1.0) -> list:
    rows = []
    for name, c in series:
        rms = np.nanmax(np.asarray([c["rms_acceleration_1_m_per_s2"], c["rms_acceleration_2_m_per_s2"]], float), 0)
        i = int(np.nanargmax(rms))
        counts = Counter(str(m) for m in c["motion"])
        rows.append([name, len(rms), counts.get("period-1", 0),
                     ", ".join(f"{k} x{v}" for k, v in sorted(counts.items()) if k != "period-1") or "none",
                     c[param][i] * scale, float(rms[i]), float(rms[0]), float(rms[-1])])
    return rows


def _summary_table(series, param: str, unit: str, what: str, scale: float = 1.0) -> Table:
    return Table(["design", "points", "period-1 points", "other motion labels", f"{what} at peak RMS ({unit})",
                  "peak RMS (m/s^2)", f"RMS at the first {what} (m/s^2)", f"RMS at the last {what} (m/s^2)"],
                 _summary_rows(series, param, unit, scale),
                 caption="webgear: RMS relative acceleration (the larger of the two mesh lines) and motion labels.")


def speed_power_blocks(inp: Inputs) -> list:
    """The paper report's blocks for seed Fig. 11-14: the speed and power sweeps' RMS acceleration and
    motion figures, the motion at the seed's landmark speeds, the summary tables and what they show (a missing
    paragraph for each absent CSV)."""
    speed, out = _have(inp, {"reference": "fig11_12_speed", "located": "located_speed"})
    power, miss = _have(inp, {"reference": "fig13_14_power", "located": "located_power"})
    out += miss
    sp = pc.SPEED_POWER
    if speed:
        out.append(Figure(response_figure(speed, "speed_rpm", "input speed (rpm)"),
                          "webgear's Fig. 11-12: RMS relative acceleration along both mesh lines and the motion "
                          "label of every speed (the full bifurcation diagram is demo/fig11_12_speed.png)."))
        checks = [(sp.value("chaotic_rpm"), "chaotic"), (sp.value("period2_rpm"), "period-2"),
                  (sp.value("period1_from_rpm"), "periodic window"), (12000.0, "period-1"),
                  (15000.0, "period-1")]
        rows = [[x, seed] + [_motion_at(c, x) for _, c in speed] for x, seed in checks]
        out.append(Table(["speed (rpm)", "seed motion (Fig. 12)"] + [f"webgear {n} (rpm)" for n, _ in speed], rows,
                         caption="Motion at the seed's landmark speeds; webgear's label at the nearest speed of "
                                 "its sweep."))
        out.append(_summary_table(speed, "speed_rpm", "rpm", "speed"))
    if power:
        out.append(Figure(response_figure(power, "power_kW", "input power (kW)", log=True),
                          "webgear's Fig. 13-14: RMS relative acceleration and motion labels against the input "
                          "power (logarithmic axis)."))
        out.append(_summary_table(power, "power_kW", "kW", "power"))
    if speed or power:
        out.append(_speed_why(speed, power))
    return out


def _speed_why(speed, power) -> str:
    labels = Counter(str(m) for _, c in speed + power for m in c["motion"])
    p1 = labels.get("period-1", 0)
    grow = [c["rms_acceleration_1_m_per_s2"][-1] > c["rms_acceleration_1_m_per_s2"][0] for _, c in power]
    s = (f"webgear labels {p1} of its {sum(labels.values())} speed and power points period-1 "
         f"({', '.join(f'{k}: {v}' for k, v in sorted(labels.items()) if k != 'period-1') or 'no other label'}). ")
    if power:
        s += ("As in the seed, the RMS acceleration is larger at the highest power than at the lowest. " if all(grow)
              else "Unlike the seed, the RMS acceleration is not larger at the highest power than at the lowest. ")
    for name, c in power:
        lost = [p for p, a, b in zip(c["power_kW"], c["contact_loss_fraction_1"], c["contact_loss_fraction_2"])
                if max(a, b) > 0]
        if lost:
            s += (f"One mesh half of the {name} design loses contact at {len(lost)} of its powers "
                  f"(up to {max(lost):.3g} kW: the timing error exceeds the mesh deflection at so light a load), "
                  "and it still moves periodically. ")
    s += ("The seed's chaotic bands at 5000 and 7000-10000 rpm are not reproduced where webgear finds periodic "
          "motion: its period counts the forcing period (the torque fluctuations repeat only after 425 mesh "
          "periods) and its bearings are Reynolds solutions about the static journal position; the seed's gear "
          "geometry and damping (Table 2) are lost, so its resonance speeds cannot be placed, and the seed's second "
          "material is Ni40Cr20Co20Mo where webgear's located design uses beryllium copper. ")
    s += _map_why()
    return s


def _map_why() -> str:
    """What the stored motion map (``webgear.physics.motion_map``, docs/motion_map.md) says about where
    this model's motion is not periodic, and the mechanism switched to test it."""
    from webgear.physics.motion_map import load_motion_map
    fin = [r for r in load_motion_map().final() if r["status"] != "failed"]
    other = [r for r in fin if r["motion"] != "period-1"]
    chaotic = [r for r in other if r["motion"] == "chaotic"]
    designs = sorted({r["design"] for r in other})
    s = (f"Over 1000-15,000 rpm and 1-200 kW, 10 ring and error cases of the located and reference designs "
         f"(the motion map, {len(fin)} points), {len(other)} points are not period-1 ({len(chaotic)} chaotic)")
    if other:
        s += (f", all on the {' and '.join(designs)} design with its errors, at "
              f"{min(r['power_kW'] for r in other):.3g}-{max(r['power_kW'] for r in other):.3g} kW and "
              f"{min(r['speed_rpm'] for r in other):.0f}-{max(r['speed_rpm'] for r in other):.0f} rpm, where one "
              "half is out of contact and the other strikes")
    s += (". Chaos in a gear pair with backlash needs tooth separation, and the reference design's teeth never "
          "separate at its design power at any speed. The seed's model must therefore have had a larger "
          "excitation against its static mesh deflection (larger transmission errors or a lighter mesh load: its "
          "gear data are lost) rather than a different damping law: webgear's mesh damping acts during separation "
          "by default, and with it acting only in contact (--mesh-damping contact, docs/dynamics.md) the seed's "
          "speed sweep is unchanged (60 of 60 points period-1, no separation), while where teeth do separate "
          "(located, 1 kW) it makes the motion markedly more chaotic.")
    return s


def _dlc_rows(label: str, c: Cols, param: str, scale: float) -> list:
    return [[label, x * scale, c["dlc_1"][i], c["dlc_2"][i], c["lsc_1"][i], c["lsc_2"][i], c["imbalance"][i],
             c["motion"][i]] for i, x in enumerate(c[param])]


_DLC_HEAD = ["sweep", "value", "DLC 1 (-)", "DLC 2 (-)", "LSC 1 (-)", "LSC 2 (-)", "imbalance (fraction)", "motion"]


def _span(c: Cols, key: str) -> float:
    v = np.asarray(c[key], float)
    return float(np.nanmax(v) - np.nanmin(v))


def fluctuation_blocks(inp: Inputs) -> list:
    """The blocks for seed Fig. 15-16: DLC and LSC against the input and output torque fluctuation rates,
    their tables, the key numbers beside the seed's and what they show (a missing paragraph for each absent
    CSV)."""
    have, out = _have(inp, {"input bd1": "fig15_input_fluctuation", "output bd2": "fig16_output_fluctuation"})
    if not have:
        return out
    keys = {"input bd1": "input_fluctuation", "output bd2": "output_fluctuation"}
    panels = [(f"{n} (seed Fig. {15 if n.startswith('in') else 16})", [("", c)], keys[n], f"{n} (-)", 1.0, False)
              for n, c in have]
    rows = [r for n, c in have for r in _dlc_rows(n, c, keys[n], 1.0)]
    rise = {n: max(c["dlc_1"][-1] - c["dlc_1"][0], c["dlc_2"][-1] - c["dlc_2"][0]) for n, c in have}
    dlsc = {n: max(_span(c, "lsc_1"), _span(c, "lsc_2")) for n, c in have}
    side = Table(["quantity", "seed", "webgear"], [
        [f"DLC rise over the {n} sweep (-)", "small" if n.startswith("in") else "larger than for the input", rise[n]]
        for n in rise] + [[f"LSC span over the {n} sweep (-)", "little effect", dlsc[n]] for n in dlsc],
        caption="Key numbers side by side (reference design, rates 0 to 0.3).")
    out += [Figure(dlc_lsc_figure(panels), "webgear's Fig. 15-16: DLC and LSC of both halves against the input "
                   "and the output torque fluctuation rate (reference design)."),
            Table(_DLC_HEAD, rows, caption="webgear, demo/fig15_input_fluctuation.csv and "
                  "demo/fig16_output_fluctuation.csv (value: the fluctuation rate, -)."), side]
    if len(rise) == 2:
        more = rise["output bd2"] > rise["input bd1"]
        out.append(("As in the seed" if more else "Unlike the seed") +
                   f", the output fluctuation raises the DLC {'more' if more else 'less'} than the input one "
                   f"({rise['output bd2']:.3g} against {rise['input bd1']:.3g} over 0 to 0.3), and the LSC hardly "
                   f"moves (spans {dlsc['input bd1']:.2g} and {dlsc['output bd2']:.2g}): the floating pinion shares "
                   "the load between the halves whatever the torque does. The small output effect is likely the "
                   "load side's inertia and shaft (webgear's own guesses; the seed's are lost), which filter the "
                   "blade-pass excitation before it reaches the mesh. webgear's output torque uses the ratio "
                   "z_g / z_p (Eq. 35 prints z_p / z_g, which would not balance the mean torques).")
    return out


_GROOVES = {"pinion groove diameter": ("fig17_pinion_groove", "pinion_groove_diameter_m", 17),
            "gear groove diameter": ("fig18_gear_groove", "gear_groove_diameter_m", 18),
            "pinion groove length": ("fig19_groove_length", "pinion_groove_length_m", 19)}


def groove_blocks(inp: Inputs) -> list:
    """The blocks for seed Fig. 17-19: DLC and LSC against the relief groove dimensions, their table, the key
    numbers beside the seed's and what they show (a missing paragraph for each absent CSV)."""
    have, out = _have(inp, {k: v[0] for k, v in _GROOVES.items()})
    if not have:
        return out
    panels = [(f"{n} (seed Fig. {_GROOVES[n][2]})", [("", c)], _GROOVES[n][1], f"{n} (mm)", 1e3, False)
              for n, c in have]
    rows = [r for n, c in have for r in _dlc_rows(n, c, _GROOVES[n][1], 1e3)]
    by = dict(have)
    side = []
    for n, c in have:
        imb = np.asarray(c["imbalance"], float)
        side.append([f"{n}: imbalance at first / last value (fraction)", _GROOVE_SEED[n],
                     f"{imb[0]:.3g} / {imb[-1]:.3g}"])
    out += [Figure(dlc_lsc_figure(panels), "webgear's Fig. 17-19: DLC and LSC of both halves against the relief "
                   "groove dimensions (reference design, silicone ring, pinion located axially)."),
            Table([*_DLC_HEAD[:1], "value (mm)", *_DLC_HEAD[2:]], rows,
                  caption="webgear, demo/fig17-19 CSVs (pinion located with 1e9 N/m)."),
            Table(["quantity", "seed (silicone web)", "webgear (silicone, pinion located)"], side,
                  caption="Key numbers side by side.")]
    span = max(max(_span(c, "lsc_1"), _span(c, "lsc_2")) for c in by.values())
    out.append(f"As the seed finds for its silicone web, webgear's silicone ring makes the grooves almost "
               f"irrelevant to the load sharing (largest LSC span over all three sweeps {span:.2g}): the soft ring, "
               "not the shaft section between the halves, sets how the load divides. The seed's superalloy "
               "trends (the larger share moving between the halves, equal LSCs at 70 mm, the root diameter of "
               "its gear) need a stiff web, which these demo sweeps do not run; the demo's gear groove stops at "
               "65 mm, below the reference gear's root diameter of about 70 mm.")
    return out


_GROOVE_SEED = {"pinion groove diameter": "unchanged", "gear groove diameter": "good sharing throughout",
                "pinion groove length": "good; dynamic load up for very short grooves"}


def web_mass_blocks(inp: Inputs) -> list:
    """The blocks for seed Fig. 20: DLC and LSC against the web mass factor beside the seed's statements at
    its factors, and what they show (a missing paragraph when the CSV is absent)."""
    have, out = _have(inp, {"reference": "fig20_web_mass"})
    if not have:
        return out
    c = have[0][1]
    w = pc.WEB_MASS
    seed_at = {w.value("unchanged_down_to"): "DLC, LSC as at 1", w.value("worse_at"): "DLC up sharply, sharing worse",
               1.0: "the design's web", 10.0: "shown, no statement"}
    rows = []
    for i, f in enumerate(c["web_mass_factor"]):
        s = next((t for x, t in seed_at.items() if abs(np.log(f / x)) < 1e-6), "–")
        rows.append([f, s, c["dlc_1"][i], c["dlc_2"][i], c["lsc_1"][i], c["lsc_2"][i], c["motion"][i]])
    out += [Figure(dlc_lsc_figure([("web mass factor (seed Fig. 20)", [("", c)], "web_mass_factor",
                                    "web mass factor (-)", 1.0, True)]),
                   "webgear's Fig. 20: DLC and LSC of both halves against the web mass factor (reference design)."),
            Table(["web mass factor (-)", "seed (Fig. 20)", "DLC 1 (-)", "DLC 2 (-)", "LSC 1 (-)", "LSC 2 (-)",
                   "motion"], rows, caption="Side by side: webgear, demo/fig20_web_mass.csv.")]
    i1, i01, i001 = (nearest(c, "web_mass_factor", x) for x in (1.0, 0.1, 0.01))
    d = {k: max(c["dlc_1"][i], c["dlc_2"][i]) for k, i in (("1", i1), ("0.1", i01), ("0.01", i001))}
    rise = 100 * (d["0.01"] / d["1"] - 1)
    flat = abs(100 * (d["0.1"] / d["1"] - 1))
    out.append(f"webgear's larger DLC: {d['1']:.4g} at the design's web mass, {d['0.1']:.4g} at 0.1 and "
               f"{d['0.01']:.4g} at 0.01 times it ({flat:.2g} % and {rise:+.2g} %). "
               + ("As in the seed, nothing changes down to 0.1 " if flat < 1 else "Unlike the seed, the DLC moves "
                  "already at 0.1 ")
               + ("and the DLC rises at 0.01. " if rise > 1 else "but, unlike the seed, the DLC does not rise "
                  "sharply at 0.01: ")
               + "the web sits behind the elastic ring, so its mass enters the mesh only through the ring; with the "
                 "reference's soft silicone ring the web is almost decoupled from the rim, and where a lighter "
                 "web starts to matter depends on the ring-web resonance against the mesh frequency, which the "
                 "seed's lost web and ring parameters decide.")
    return out
