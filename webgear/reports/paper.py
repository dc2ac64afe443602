"""The paper report: the seed paper's studies re-run with webgear (the sweeps of ``make demo``)
and set beside what the seed states.

``paper_report(demo_dir)`` reads the demo's CSVs (``webgear.physics.studies.DEMO_SWEEPS``) and builds
a ``Document`` with one ``Section`` per seed study (``webgear.reports.paper_claims.STUDIES``): the seed's
statements as a table, webgear's figure(s) re-plotted from the CSVs, a table of the key numbers
side by side, and what agrees and why the rest differs. The report computes nothing: a missing
CSV is named with the command that makes it (``make demo``, or ``webgear report paper
--run-missing``, which runs ``webgear.physics.studies.make_missing`` before it renders).
"""

from __future__ import annotations

from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from . import paper_claims as pc
from .document import Document, Figure, Section, Table
from .paper_figures import Cols, bearing_figure, materials_figure
from .paper_inputs import Inputs, missing_paragraph
from .paper_sections import fluctuation_blocks, groove_blocks, speed_power_blocks, web_mass_blocks


def claims_table(study: pc.Study) -> Table:
    """The seed's statements of one study, with their figure/table and any number they state."""
    rows = [[c.ref, c.text, "–" if c.value is None else c.value, c.unit or "–"] for c in study.claims]
    return Table(["seed figure", "what the seed states (paraphrased)", "value", "unit"], rows,
                 caption=f"The seed's statements ({study.refs}); setting: {study.setting}.", digits=7)


def ratio(a: float, b: float) -> float:
    """b / a (NaN where a is 0)."""
    return float(b / a) if a else float("nan")


# --- Fig. 8 -----------------------------------------------------------------------------------

def _bearing_blocks(inp: Inputs) -> list:
    c = inp.get("bearing_sweep")
    if c is None:
        return [missing_paragraph(["bearing_sweep"])]
    n = np.asarray(c["speed_rpm"], float)
    rows, r, slope = [], {}, {}
    for s in dict.fromkeys(c["sweep"]):
        m = np.flatnonzero([v == s for v in c["sweep"]])
        i, j = m[0], m[-1]
        r[s] = {k: ratio(c[k][i], c[k][j]) for k in ("Kxx_N_per_m", "Kyy_N_per_m", "Cxx_Ns_per_m", "Cyy_Ns_per_m")}
        slope[s] = abs(c["Kyy_N_per_m"][j] - c["Kyy_N_per_m"][i]) / (n[j] - n[i])
        rows.append([s, c["eccentricity"][i], c["eccentricity"][j], c["Kyy_N_per_m"][i] * 1e-6,
                     c["Kyy_N_per_m"][j] * 1e-6, c["Cyy_Ns_per_m"][i] * 1e-3, c["Cyy_Ns_per_m"][j] * 1e-3])
    table = Table(["sweep", "e first (-)", "e last (-)", "K_yy first (MN/m)", "K_yy last (MN/m)",
                   "C_yy first (kN s/m)", "C_yy last (kN s/m)"], rows,
                  caption=f"webgear (demo/bearing_sweep.csv, reference bearing, Reynolds solver) at the first and "
                          f"last speed of each sweep, {n.min():.0f} and {n.max():.0f} rpm.")
    fe = [s for s in r if s.startswith("e=")]
    fl = next((s for s in r if s.startswith("W=")), None)

    def mean(key: str, sweeps: list[str]) -> float:
        return float(np.mean([r[s][key] for s in sweeps])) if sweeps else float("nan")

    steep = float(max(fe, key=lambda s: slope[s])[2:]) if fe else float("nan")
    names = {"Kxx_N_per_m": "K_xx", "Kyy_N_per_m": "K_yy", "Cxx_Ns_per_m": "C_xx", "Cyy_Ns_per_m": "C_yy"}
    side = [[f"{v} last / first speed, fixed eccentricity (-)", "falls (< 1)" if v[0] == "K" else
             "falls, peaks, levels off", mean(k, fe)] for k, v in names.items()]
    side += [[f"{v} last / first speed, fixed load {fl[2:]} (-)", "not run", r[fl][k]] for k, v in names.items()
             if fl]
    side.append(["eccentricity of the steepest curves (-)", pc.BEARING.value("steepest_eccentricity"), steep])
    falling = [v for k, v in names.items() if fl and r[fl][k] < 1]
    why = ("Where they agree: " + ("the curves are steepest at the largest eccentricity, 0.7, and " if steep == 0.7
                                   else "")
           + (f"at a fixed load {', '.join(falling)} fall with speed (the journal rises towards the centre), "
              "the behaviour the seed describes. " if falling else "nothing at a fixed load. ")
           + "Where they differ: at a fixed eccentricity the dimensionless Reynolds solution does not change with "
             "speed, so the load a bearing carries and its stiffness grow in proportion to the speed and its "
             f"damping stays constant (webgear: K ratio {mean('Kyy_N_per_m', fe):.3g}, C ratio "
             f"{mean('Cyy_Ns_per_m', fe):.3g} over the sweep). Falling curves at a fixed eccentricity and the "
             "seed's damping peak cannot come from the Reynolds equation; they are likely artefacts of the seed's "
             "neural-network fit (its bearing parameters, Table 1, are lost).")
    return [Figure(bearing_figure(c), "webgear's Fig. 8: journal-bearing stiffness and damping (global frame) "
                   "against speed at fixed eccentricities and at a fixed 2000 N load."), table,
            Table(["quantity", "seed (Fig. 8)", "webgear"], side, caption="Key numbers side by side."), why]


# --- Fig. 10 / Table 3 ------------------------------------------------------------------------

CONFIGS = (("floating", "fig10_materials"), ("pinion located", "fig10_materials_located"),
           ("located design", "located_materials"))
"""The three material sweeps of the demo: the reference design as shipped, the reference with its
pinion located axially (1e9 N/m), and the located design (errors of ISO class 5)."""


def _seed_dlc(material: str) -> tuple:
    m = pc.MATERIALS
    if material == "rigid":
        return m.value("rigid_dlc_1"), m.value("rigid_dlc_2"), "–"
    imb = pc.TABLE3_IMBALANCE_PERCENT.get(material)
    imb = "–" if imb is None else imb / 100  # stated in %, shown as a fraction like webgear's
    return "–", (m.value("beryllium_copper_dlc_p2g2") if material == "beryllium_copper" else "–"), imb


def _materials_blocks(inp: Inputs) -> list:
    got = [(name, inp.get(csv)) for name, csv in CONFIGS]
    have = [(n, c) for n, c in got if c is not None]
    out = []
    if len(have) < len(got):
        out.append(missing_paragraph([csv for (n, csv), (_, c) in zip(CONFIGS, got) if c is None]))
    if not have:
        return out
    mats = list(dict.fromkeys(m for _, c in have for m in c["ring_material"]))

    def val(c: Cols, m: str, key: str, scale: float = 1.0):
        return c[key][c["ring_material"].index(m)] * scale if m in c["ring_material"] else "–"

    t1 = Table(["ring material", "seed DLC 1 (-)", "seed DLC 2 (-)", "seed imbalance (fraction)"]
               + [f"webgear {n} imbalance (fraction)" for n, _ in have],
               [[m, *_seed_dlc(m)] + [val(c, m, "imbalance") for _, c in have] for m in mats],
               caption="Fig. 10 / Table 3 side by side: imbalance = |DLC_1 - DLC_2| / mean DLC (the seed's "
                       "'difference between the branches'); 100 kW, 8000 rpm.", digits=7)
    t2 = Table(["ring material"] + [f"{n} DLC {k} (-)" for n, _ in have for k in (1, 2)],
               [[m] + [val(c, m, f"dlc_{k}") for _, c in have for k in (1, 2)] for m in mats],
               caption="webgear's DLC = F_max / F_static of both halves (CSV columns dlc_1, dlc_2).")
    out += [Figure(materials_figure(have, pc.TABLE3_IMBALANCE_PERCENT),
                   "webgear's Fig. 10: DLC of both halves and the imbalance per ring material, beside the seed's "
                   "stated imbalances."), t1, t2, _materials_why(dict(have))]
    return out


def _materials_why(by: dict[str, Cols]) -> str:
    c = by.get("pinion located")
    s = ("The seed's rigid-web DLCs of 0.059 cannot be a ratio F_max / F_static (which is at least 1 when the "
         "mean force is the static one), so that row is not comparable. A floating pinion (the reference as "
         "shipped) shares the static load exactly between the opposite helices, so every material shares well; "
         "the seed's imbalances of 0.22 need a pinion that is located axially.")
    if c is not None and all(m in c["ring_material"] for m in pc.TABLE3_IMBALANCE_PERCENT):
        imb = {m: c["imbalance"][c["ring_material"].index(m)] for m in pc.TABLE3_IMBALANCE_PERCENT}
        order = (imb["silicone_rubber"] < imb["ni40cr20co20mo"] < min(imb["beryllium_copper"], imb["spring_steel"]))
        s += (f" With the pinion located webgear finds imbalances of beryllium copper {imb['beryllium_copper']:.3f}, "
              f"Ni40Cr20Co20Mo (as printed, E 1.95 GPa) {imb['ni40cr20co20mo']:.3f}, spring steel "
              f"{imb['spring_steel']:.3f}, silicone {imb['silicone_rubber']:.4f}: "
              + ("the seed's order (silicone < Ni alloy < the two stiff metals)" if order else
                 "not the seed's order (silicone < Ni alloy < the two stiff metals)")
              + ", smaller in size; the rest is the lost gear geometry of the seed's Table 2, and webgear's heavier "
                "half is p1g1 (input end) where the seed finds p2g2.")
    return s


def _study_section(study: pc.Study, build: Callable[[Inputs], list], inp: Inputs) -> Section:
    return Section(study.id, f"{study.title} (seed {study.refs})", [claims_table(study)] + build(inp))


def paper_report(demo_dir: str | Path = "demo", computed: Sequence[str] = ()) -> Document:
    """The paper report built from the demo CSVs in ``demo_dir`` (read only: a missing CSV is
    named with the command that makes it; ``webgear.physics.studies.make_missing`` computes them).

    Parameters
    ----------
    demo_dir : str or Path
        Folder of the CSVs ``make demo`` writes (demo/*.csv).
    computed : sequence of str
        The CSVs computed just before for this report (recorded in its provenance).
    """
    inp = Inputs(Path(demo_dir))
    builders = {pc.BEARING.id: _bearing_blocks, pc.MATERIALS.id: _materials_blocks,
                pc.SPEED_POWER.id: speed_power_blocks, pc.FLUCTUATION.id: fluctuation_blocks,
                pc.GROOVES.id: groove_blocks, pc.WEB_MASS.id: web_mass_blocks}
    intro = Section("about", "About this report", [
        "Each section takes one study of the seed paper: what the seed states (numbers and claims, "
        "paraphrased, with the figure or table), webgear's result re-plotted from the CSVs that `make demo` "
        "writes, the key numbers side by side, and where they agree and why they differ.",
        "Two designs: 'reference' (the seed's stated power, speed and groove diameters; silicone-rubber ring; "
        "pinion floating axially on its squeeze films) and 'located' (both members located axially, ISO 1328 "
        "class 5 errors, beryllium-copper ring). The seed compares a silicone and a Ni40Cr20Co20Mo web in "
        "Fig. 11-20; webgear's demo runs the reference (silicone) everywhere and the located design where "
        "the demo has it. The seed's parameter tables (Table 1, 2) and Table 3 are lost, so only trends "
        "and the few numbers its text states can be compared."])
    sections = [intro] + [_study_section(s, builders[s.id], inp) for s in pc.STUDIES]
    prov = {"demo_dir": str(inp.demo_dir), "computed_csvs": ", ".join(computed) or "none",
            "missing_csvs": ", ".join(dict.fromkeys(inp.missing)) or "none"}
    return Document("webgear and the seed paper", "the seed's studies re-run with webgear", sections, prov)
