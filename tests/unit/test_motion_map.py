"""The motion map's bookkeeping (label changes, refinement points, regions, coexisting starts, the
stored files) on hand-made rows, its refusals, and the CLI on a hand-made study folder; the study
itself on a 2 x 2 grid (slow)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from webgear.physics import motion_map as mm
from webgear.physics.errors import InputError


def _row(case, s, p, motion, which="grid", start=0, dlc=1.0, lam=None, status="ok"):
    r = {c: None for c in mm.COLUMNS}
    r.update(case=case, design="located", ring="peek", errors=True, speed_rpm=float(s), power_kW=float(p),
             start=start, status=status, motion=motion, lyapunov_per_s=lam, dlc_1=dlc, dlc_2=dlc, message="")
    r["pass"] = which
    return r


def test_changes_give_the_midpoints_and_the_neighbours_of_a_label_change():
    rows = [_row("c", s, p, "period-1") for s in (1000, 2000, 3000) for p in (1.0, 100.0)]
    rows[2]["motion"] = "chaotic"   # (2000, 1.0)
    mids, near = mm._changes(rows)
    # speed line at 1 kW: 1000|2000 and 2000|3000 change; power line at 2000 rpm: 1|100 changes
    assert mids == [(1500.0, 1.0), (2000.0, 10.0), (2500.0, 1.0)]
    assert near == {(1000.0, 1.0), (2000.0, 1.0), (3000.0, 1.0), (2000.0, 100.0)}


def test_no_change_no_midpoint():
    rows = [_row("c", s, p, "period-1") for s in (1000, 2000) for p in (1.0, 2.0)]
    assert mm._changes(rows) == ([], set())


def test_final_prefers_the_exponent_row_and_regions_count_labels():
    rows = [_row("c", 1000, 1, "not settled"), _row("c", 2000, 1, "period-1"), _row("c", 3000, 1, "period-1"),
            _row("c", 1000, 1, "chaotic", which="exponent", lam=12.5)]
    m = mm.MotionMap(rows)
    fin = {(r["speed_rpm"]): r["motion"] for r in m.final()}
    assert fin == {1000.0: "chaotic", 2000.0: "period-1", 3000.0: "period-1"}
    regs = {r["motion"]: r for r in mm.regions(m)}
    assert regs["chaotic"]["points"] == 1 and regs["chaotic"]["lyapunov_per_s_max"] == 12.5
    assert regs["period-1"]["points"] == 2 and regs["period-1"]["speed_rpm"] == [2000.0, 3000.0]


def test_coexisting_starts_are_found_by_label_and_by_amplitude():
    rows = [_row("c", 1000, 1, "period-1"), _row("c", 2000, 1, "period-1")]
    rows += [_row("c", 1000, 1, m, which="starts", start=k) for k, m in enumerate(("period-1", "period-1", "period-2"))]
    rows += [_row("c", 2000, 1, "period-1", which="starts", start=k, dlc=d) for k, d in enumerate((1.0, 1.005, 1.3))]
    co = mm.regions(mm.MotionMap(rows))[0]["coexisting"]
    assert [(c["speed_rpm"], c["motions"]) for c in co] == [(1000.0, ["period-1", "period-1", "period-2"]),
                                                             (2000.0, ["period-1"] * 3)]
    rows[-1]["dlc_1"] = rows[-1]["dlc_2"] = 1.005   # within 1 %: one attractor
    co = mm.regions(mm.MotionMap(rows))[0]["coexisting"]
    assert [c["speed_rpm"] for c in co] == [1000.0]


def test_the_sample_is_a_tenth_and_the_same_every_time():
    c = mm.MapCase("located", "peek")
    pts = [(s, p) for s in np.linspace(1000, 15000, 40) for p in np.geomspace(1, 200, 25)]
    picked = [mm._sampled(c, s, p, 0.1) for s, p in pts]
    assert picked == [mm._sampled(c, s, p, 0.1) for s, p in pts]
    assert abs(sum(picked) / len(pts) - 0.1) < 0.03   # 1000 points: 3 standard deviations is 0.028
    assert not any(mm._sampled(c, s, p, 0.0) for s, p in pts)


def test_files_round_trip(tmp_path):
    rows = [_row("c", 1000, 1, "period-1", lam=-3.5), _row("c", 2000, 1, "none", status="failed", dlc=None)]
    m = mm.MotionMap(rows, {"labels": {"c": {"period-1": 1}}})
    mm._write(tmp_path, m)
    back = mm.load_motion_map(tmp_path)
    assert back.meta == m.meta
    assert back.points[0]["lyapunov_per_s"] == -3.5 and back.points[0]["speed_rpm"] == 1000.0
    assert back.points[1]["dlc_1"] is None and back.points[1]["errors"] is True


def test_bad_arguments_are_refused_before_any_work(tmp_path):
    with pytest.raises(InputError) as e:
        mm.run_motion_map(tmp_path / "x", speeds_rpm=[3000.0, 2000.0], powers_kW=[], ics=0, refine=9,
                          sample_fraction=1.5, lyapunov_periods=3)
    text = str(e.value)
    for field in ("speeds_rpm", "powers_kW", "ics", "refine", "sample_fraction", "lyapunov_periods"):
        assert field in text
    assert not (tmp_path / "x").exists()


def test_a_missing_study_is_named(tmp_path):
    with pytest.raises(InputError, match="points.csv"):
        mm.load_motion_map(tmp_path)


def test_cli_show_and_plot_a_study_folder(tmp_path, capsys):
    from webgear.cli.main import main
    rows = [_row("located/peek", s, p, "period-1" if s < 3000 else "chaotic", lam=(5.0 if s >= 3000 else -2.0))
            for s in (1000, 2000, 3000) for p in (1.0, 10.0)]
    mm._write(tmp_path, mm.MotionMap(rows, {"labels": {}}))
    assert main(["motion-map", "show", "--data", str(tmp_path), "--json"]) == 0
    regs = json.loads(capsys.readouterr().out)["regions"]
    assert {r["motion"]: r["points"] for r in regs} == {"chaotic": 2, "period-1": 4}
    png = tmp_path / "map.png"
    assert main(["motion-map", "plot", "--data", str(tmp_path), "--plot", str(png)]) == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert main(["motion-map", "plot", "--data", str(tmp_path), "--plot", str(png)]) == 2   # exists, no --force
    assert main(["motion-map", "run", "--out", str(tmp_path / "r"), "--ics", "0"]) == 2
    assert not (tmp_path / "r").exists()


@pytest.mark.slow
def test_a_small_study_runs_and_resumes(tmp_path):
    import time
    kw = dict(cases=[mm.MapCase("located", "beryllium_copper")], speeds_rpm=(6000.0, 10000.0),
              powers_kW=(50.0, 150.0), lyapunov_periods=200, ics=2)
    first = mm.run_motion_map(tmp_path, **kw)
    grid = [r for r in first.points if r["pass"] == "grid"]
    assert len(grid) == 4 and all(r["status"] == "ok" and r["motion"] == "period-1" for r in grid)
    # a stable periodic orbit: the sampled exponents, if any, are negative
    assert all(r["lyapunov_per_s"] < 0 for r in first.points if r["pass"] == "exponent")
    t = time.perf_counter()
    again = mm.run_motion_map(tmp_path, **kw)
    assert time.perf_counter() - t < 0.5 * sum(first.meta["seconds"].values()) + 5
    assert [r["dlc_1"] for r in again.points] == [r["dlc_1"] for r in first.points]
    assert math.isfinite(again.points[0]["imbalance"])


def test_the_shipped_study_is_the_default_study_and_agrees_with_its_docs():
    """The stored map: every default case on the whole default grid, its recorded settings, and the
    findings docs/motion_map.md states (non-periodic motion only on located with its errors, below
    2.2 kW and above 10,500 rpm; the reference design and the error-free cases all period-1)."""
    m = mm.load_motion_map()
    assert [c["name"] for c in m.meta["cases"]] == [c.name for c in mm.DEFAULT_CASES]
    assert m.meta["speeds_rpm"] == list(mm.DEFAULT_SPEEDS_RPM) and m.meta["powers_kW"] == list(mm.DEFAULT_POWERS_KW)
    assert m.meta["refine"] == 2 and m.meta["ics"] == 3 and m.meta["lyapunov_periods"] == 3000
    fin = m.final()
    for c in mm.DEFAULT_CASES:
        grid = {(r["speed_rpm"], r["power_kW"]) for r in m.points if r["case"] == c.name and r["pass"] == "grid"}
        assert grid == {(s, p) for s in mm.DEFAULT_SPEEDS_RPM for p in mm.DEFAULT_POWERS_KW}
    other = [r for r in fin if r["status"] != "failed" and r["motion"] != "period-1"]
    assert other and all(r["design"] == "located" and r["errors"] for r in other)
    assert all(r["power_kW"] < 2.2 and r["speed_rpm"] > 10_500 for r in other)
    chaotic = {(r["case"], r["speed_rpm"], r["power_kW"]) for r in fin if r["motion"] == "chaotic"}
    assert chaotic == {("located/rigid", mm.DEFAULT_SPEEDS_RPM[9], 1.0), ("located/peek", 15000.0, 1.0)}
    assert all(r["lyapunov_per_mesh_period"] > 0.005 for r in fin if r["motion"] == "chaotic")
    failed = {(r["speed_rpm"], r["power_kW"]) for r in fin if r["status"] == "failed"}
    assert failed == {(1000.0, 200.0)}
