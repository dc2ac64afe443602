"""The paper report (webgear.reports.paper): built from demo CSVs, one section per seed study with a figure
and tables, seed numbers from webgear.reports.paper_claims, webgear numbers from the CSVs.

tests/data/paper_demo/ holds the CSVs of one `make demo` run (the demo's sweep commands, see
webgear.physics.studies.DEMO_SWEEPS); regenerate with `make demo && cp demo/*.csv tests/data/paper_demo/`.
The tests check the report against whatever CSVs are there, so a regenerated set passes unchanged.
"""

from __future__ import annotations

import io
import re
import shlex
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics.dynamics.sweep import SEED_TABLE3
from webgear.reports import paper_claims as pc
from webgear.reports.document import Figure, Section, Table
from webgear.physics.studies import BEARING_SWEEP, DEMO_SWEEPS, make_csv, make_missing
from webgear.reports.paper import paper_report
from webgear.reports.paper_data import read_csv

ROOT = Path(__file__).resolve().parents[2]
DEMO = ROOT / "tests" / "data" / "paper_demo"


@pytest.fixture(scope="module")
def doc():
    return paper_report(DEMO)


def _section(doc, study) -> Section:
    return next(s for s in doc.sections if s.id == study.id)


def _table(section: Section, first_header: str, contains: str = "") -> Table:
    return next(b for b in section.blocks if isinstance(b, Table) and b.headers[0] == first_header
                and contains in " ".join(b.headers))


def _col(t: Table, header: str) -> list:
    j = list(t.headers).index(header)
    return [r[j] for r in t.rows]


def test_claims_agree_with_the_cli_seed_table3():
    # two homes of the same Fig. 10 numbers (the CLI's --json and the report) must agree exactly
    m = pc.MATERIALS
    assert_allclose((m.value("rigid_dlc_1"), m.value("rigid_dlc_2")), SEED_TABLE3["rigid"]["dlc"], rtol=0)
    assert_allclose(m.value("beryllium_copper_dlc_p2g2"), SEED_TABLE3["beryllium_copper"]["dlc_p2g2"], rtol=0)
    for mat, v in pc.TABLE3_IMBALANCE_PERCENT.items():
        assert_allclose(v, SEED_TABLE3[mat]["imbalance_percent"], rtol=0, err_msg=mat)
    with pytest.raises(KeyError):
        m.value("no_such_number")


def test_demo_sweeps_are_the_makefile_demo_commands():
    lines = [ln.strip() for ln in (ROOT / "Makefile").read_text().splitlines() if "--csv demo/" in ln]
    made = {}
    for ln in lines:
        tok = shlex.split(ln.replace("$(BIN)/webgear", "webgear"))
        name = Path(tok[tok.index("--csv") + 1]).stem
        for flag in ("--plot", "--csv"):
            i = tok.index(flag)
            del tok[i:i + 2]
        made[name] = [t for t in tok if t != "--force"]
    assert set(made) == set(DEMO_SWEEPS)
    for name, s in DEMO_SWEEPS.items():
        assert made[name] == shlex.split(s.command)[:-3], name  # less "--csv demo/NAME.csv --force"


def test_every_study_has_a_section_with_figure_and_tables(doc):
    assert doc.provenance["missing_csvs"] == "none"
    assert [s.id for s in doc.sections[1:]] == [s.id for s in pc.STUDIES]
    for study in pc.STUDIES:
        sec = _section(doc, study)
        figs = [b for b in sec.blocks if isinstance(b, Figure)]
        tables = [b for b in sec.blocks if isinstance(b, Table)]
        assert figs and len(tables) >= 2, study.id
        assert any(isinstance(b, str) and ("agree" in b or "differ" in b or "seed" in b) for b in sec.blocks)
        for f in figs:
            w, h = f.fig.get_size_inches()
            assert w <= 6.5 and h <= 8.0, (study.id, w, h)  # fits an A4 page
            assert all(ax.get_ylabel() for ax in f.fig.axes), study.id
            assert any(ax.get_xlabel() for ax in f.fig.axes), study.id  # shared x axes label the bottom one
            assert all(ax.get_legend() is not None for ax in f.fig.axes[:1]), study.id
            f.fig.savefig(io.BytesIO(), format="svg")  # draws without a warning (warnings are errors)


def test_claims_tables_hold_the_data_modules_numbers(doc):
    for study in pc.STUDIES:
        t = _table(_section(doc, study), "seed figure")
        assert len(t.rows) == len(study.claims)
        for row, c in zip(t.rows, study.claims):
            assert row[0] == c.ref and row[1] == c.text
            if c.value is not None:
                assert_allclose(row[2], c.value, rtol=0)


def test_materials_tables_seed_and_webgear_numbers(doc):
    sec = _section(doc, pc.MATERIALS)
    t1 = _table(sec, "ring material", "seed imbalance")
    mats = _col(t1, "ring material")
    seed = dict(zip(mats, _col(t1, "seed imbalance (fraction)")))
    for m, v in pc.TABLE3_IMBALANCE_PERCENT.items():  # the seed states %, the report shows fractions
        assert_allclose(seed[m], v / 100, rtol=1e-15)
    i = mats.index("rigid")
    assert_allclose([t1.rows[i][1], t1.rows[i][2]], SEED_TABLE3["rigid"]["dlc"], rtol=0)
    t2 = _table(sec, "ring material", "floating DLC 1")
    for label, name in (("floating", "fig10_materials"), ("pinion located", "fig10_materials_located"),
                        ("located design", "located_materials")):
        c = read_csv(DEMO / f"{name}.csv")
        row = {m: c["ring_material"].index(m) for m in c["ring_material"]}
        for k in (1, 2):
            got = dict(zip(_col(t2, "ring material"), _col(t2, f"{label} DLC {k} (-)")))
            assert_allclose([got[m] for m in row], [c[f"dlc_{k}"][j] for j in row.values()], rtol=1e-15)
        got = dict(zip(mats, _col(t1, f"webgear {label} imbalance (fraction)")))
        assert_allclose([got[m] for m in row], [c["imbalance"][j] for j in row.values()], rtol=0)


@pytest.mark.parametrize("study, first, names, param, scale", [
    (pc.FLUCTUATION, "sweep", ("fig15_input_fluctuation", "fig16_output_fluctuation"), None, 1.0),
    (pc.GROOVES, "sweep", ("fig17_pinion_groove", "fig18_gear_groove", "fig19_groove_length"), None, 1e3),
    (pc.WEB_MASS, "web mass factor (-)", ("fig20_web_mass",), "web_mass_factor", 1.0),
])
def test_dlc_tables_equal_the_csvs(doc, study, first, names, param, scale):
    t = _table(_section(doc, study), first, "DLC 1")
    want = {k: [] for k in ("x", "dlc_1", "dlc_2", "lsc_1", "lsc_2")}
    for n in names:
        c = read_csv(DEMO / f"{n}.csv")
        p = param or DEMO_SWEEPS[n].param
        want["x"] += [v * scale for v in c[p]]
        for k in ("dlc_1", "dlc_2", "lsc_1", "lsc_2"):
            want[k] += c[k]
    assert_allclose(_col(t, t.headers[1] if first == "sweep" else first), want["x"], rtol=1e-15)
    for k, h in (("dlc_1", "DLC 1 (-)"), ("dlc_2", "DLC 2 (-)"), ("lsc_1", "LSC 1 (-)"), ("lsc_2", "LSC 2 (-)")):
        assert_allclose(_col(t, h), want[k], rtol=1e-15)


def test_speed_and_power_summaries_equal_the_csvs(doc):
    sec = _section(doc, pc.SPEED_POWER)
    for what, names in (("speed", ("fig11_12_speed", "located_speed")), ("power", ("fig13_14_power", "located_power"))):
        t = _table(sec, "design", f"{what} at peak RMS")
        for row, n in zip(t.rows, names):
            c = read_csv(DEMO / f"{n}.csv")
            rms = np.maximum(c["rms_acceleration_1_m_per_s2"], c["rms_acceleration_2_m_per_s2"])
            assert row[1] == len(rms) and row[2] == c["motion"].count("period-1")
            assert_allclose(row[5], rms.max(), rtol=1e-15)
    t = _table(sec, "speed (rpm)")
    assert_allclose(_col(t, "speed (rpm)")[:3], [5000.0, 7000.0, 10000.0], rtol=0)  # the seed's landmarks


def test_bearing_table_equals_the_csv(doc):
    c = read_csv(DEMO / "bearing_sweep.csv")
    t = _table(_section(doc, pc.BEARING), "sweep")
    for row in t.rows:
        idx = [i for i, s in enumerate(c["sweep"]) if s == row[0]]
        assert_allclose(row[3:5], [c["Kyy_N_per_m"][idx[0]] * 1e-6, c["Kyy_N_per_m"][idx[-1]] * 1e-6], rtol=1e-15)
        assert_allclose(row[5:7], [c["Cyy_Ns_per_m"][idx[0]] * 1e-3, c["Cyy_Ns_per_m"][idx[-1]] * 1e-3], rtol=1e-15)
    side = _table(_section(doc, pc.BEARING), "quantity")
    fixed_e = dict((r[0], r[2]) for r in side.rows)
    # Reynolds similarity: at a fixed eccentricity K ~ N and C constant (16000 / 2000 rpm = 8)
    assert_allclose(fixed_e["K_yy last / first speed, fixed eccentricity (-)"], 8.0, rtol=1e-9)
    assert_allclose(fixed_e["C_yy last / first speed, fixed eccentricity (-)"], 1.0, rtol=1e-9)


def test_missing_csvs_are_named_with_their_command(tmp_path):
    d = paper_report(tmp_path)
    assert set(d.provenance["missing_csvs"].split(", ")) == set(DEMO_SWEEPS)
    text = " ".join(b for s in d.sections for b in s.blocks if isinstance(b, str))
    for s in DEMO_SWEEPS.values():
        assert s.command in text
    assert not any(isinstance(b, Figure) for s in d.sections for b in s.blocks)
    assert list(tmp_path.iterdir()) == []  # the report computes and writes nothing


def test_make_csv_writes_what_the_cli_writes(tmp_path):
    # the fallback runs the same sweep as the demo's command: same rows, bit for bit
    from webgear.cli.main import main
    cli = tmp_path / "cli"
    cli.mkdir()
    assert main(["sweep", "--param", "web_mass_factor", "--values", "0.5", "--csv", str(cli / "w.csv")]) == 0
    assert main(["bearing", "sweep", "--design", "reference", "--load-N", "2000", "--points", "2",
                 "--speed-max-rpm", "9000", "--csv", str(cli / "b.csv")]) == 0
    a = read_csv(make_csv(DEMO_SWEEPS["fig20_web_mass"], tmp_path, values=[0.5]))
    b = read_csv(make_csv(BEARING_SWEEP, tmp_path, values=[2000.0, 9000.0]))
    for got, want in ((a, read_csv(cli / "w.csv")), (b, read_csv(cli / "b.csv"))):
        assert list(got) == list(want)
        for k in got:
            if isinstance(want[k][0], str):
                assert got[k] == want[k], k
            else:
                assert_allclose(got[k], want[k], rtol=0, equal_nan=True, err_msg=k)


@pytest.mark.slow
def test_run_missing_computes_every_demo_csv(tmp_path):
    computed = make_missing(tmp_path)
    assert set(computed) == set(DEMO_SWEEPS) and make_missing(tmp_path) == []   # once
    d = paper_report(tmp_path, computed=computed)
    assert d.provenance["missing_csvs"] == "none"
    assert set(d.provenance["computed_csvs"].split(", ")) == set(DEMO_SWEEPS)
    assert all(any(isinstance(b, Figure) for b in _section(d, s).blocks) for s in pc.STUDIES)


def test_cli_run_missing_computes_only_the_missing_csv_then_renders(tmp_path):
    """``webgear report paper --demo-dir DIR --run-missing``: the study (webgear.physics.studies)
    makes the one CSV DIR lacks, the stored demo's values (to 1e-9: the Reynolds solver's last
    digits differ between machines), and the report names it as computed; without the flag nothing
    is computed."""
    import shutil
    from contextlib import redirect_stdout

    from webgear.cli.main import main
    demo = tmp_path / "demo"
    shutil.copytree(DEMO, demo)
    (demo / "bearing_sweep.csv").unlink()
    with redirect_stdout(io.StringIO()):
        assert main(["report", "paper", "--demo-dir", str(demo), "--out", str(tmp_path / "a.html")]) == 0
    assert not (demo / "bearing_sweep.csv").exists()
    assert "demo/bearing_sweep.csv is missing" in (tmp_path / "a.html").read_text(encoding="utf-8")
    with redirect_stdout(io.StringIO()):
        assert main(["report", "paper", "--demo-dir", str(demo), "--run-missing",
                     "--out", str(tmp_path / "b.html")]) == 0
    got, want = read_csv(demo / "bearing_sweep.csv"), read_csv(DEMO / "bearing_sweep.csv")
    assert list(got) == list(want)
    for k in got:
        if isinstance(want[k][0], str):
            assert got[k] == want[k], k
        else:
            assert_allclose(got[k], want[k], rtol=1e-9, equal_nan=True, err_msg=k)
    html = (tmp_path / "b.html").read_text(encoding="utf-8")
    assert "is missing" not in html
    assert re.search(r"computed_csvs</td>\s*<td>bearing_sweep<", html)
