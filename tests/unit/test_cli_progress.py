"""What long commands say while they work, on stderr only: the cold numba cache on a first run,
a sweep's bars over its models and its runs (also for a batch of a few points), and the end of a
dataset run where no point came out ok (exit 1 with the status counts)."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from numpy.testing import assert_array_equal

from webgear.cli import _progress
from webgear.cli.main import main
from webgear.physics.dynamics import integrate
from webgear.physics.dynamics.settings import ModelOptions, SolverSettings
from webgear.physics.dynamics.sweep import sweep

ROOT = Path(__file__).resolve().parents[2]
FAST = SolverSettings(lyapunov=False, record_series=False)
STEADY = ModelOptions(fluctuations=False, mesh="constant")


def test_progress_chunks_are_an_eighth_of_the_batch_and_never_fewer_than_the_threads(monkeypatch):
    import numba
    monkeypatch.setattr(numba, "get_num_threads", lambda: 2)
    assert [integrate.progress_chunk(n) for n in (1, 4, 7, 16, 60, 400)] == [2, 2, 2, 2, 8, 50]


def test_a_small_sweep_shows_both_bars_and_gives_the_same_numbers(ref, capsys, monkeypatch):
    import numba
    values = [4000.0, 6000.0, 8000.0, 10000.0]
    quiet = sweep(ref, "speed_rpm", values, options=STEADY, settings=FAST)
    assert "dynamics" not in capsys.readouterr().err
    calls = []
    real = integrate.run_packed
    monkeypatch.setattr(integrate, "run_packed", lambda pk, n: calls.append(len(pk.y0)) or real(pk, n))
    monkeypatch.setattr(numba, "get_num_threads", lambda: 2)
    shown = sweep(ref, "speed_rpm", values, options=STEADY, settings=FAST, progress=True)
    err = capsys.readouterr().err
    assert calls == [2, 2]                  # two kernel calls of two runs, not one of four
    assert "models: 100%" in err and "4/4" in err and "dynamics: 100%" in err
    # the items are independent: the same numbers whatever the kernel calls
    assert_array_equal(shown.response.dlc, quiet.response.dlc)
    assert_array_equal(shown.response.final_state, quiet.response.final_state)
    assert shown.response.status == quiet.response.status


def test_cold_cache_is_detected_in_an_empty_numba_cache(tmp_path):
    code = "from webgear.cli._progress import kernels_cached; print(kernels_cached())"
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "empty")}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_warm_cache_after_a_run(ref):
    sweep(ref, "speed_rpm", [8000.0, 9000.0], options=STEADY, settings=FAST)   # the parallel driver
    sweep(ref, "speed_rpm", [8000.0], options=STEADY, settings=FAST)           # the serial one
    assert _progress.kernels_cached() is True
    assert _progress.kernels_cached(("run_batch",)) is True and _progress.kernels_cached(("run_batch_serial",)) is True


@pytest.mark.parametrize("cached,noted", [(False, True), (True, False), (None, False)])
def test_simulate_notes_a_cold_cache_on_stderr_only(capsys, monkeypatch, cached, noted):
    asked = []
    monkeypatch.setattr(_progress, "kernels_cached", lambda drivers: asked.append(drivers) or cached)
    assert main(["simulate", "--mesh", "constant", "--no-lyapunov", "--json"]) == 0
    out, err = capsys.readouterr()
    assert json.loads(out)["status"] == "ok"        # stdout stays one JSON document
    assert (_progress.COLD_NOTE in err) == noted
    assert asked == [("run_batch_serial",)]         # one run: the serial driver is the one compiled


@pytest.mark.parametrize("cmd", [["simulate", "--ics", "2"], ["sweep", "--param", "speed_rpm", "--values", "7000,9000"]])
def test_a_batch_asks_for_the_parallel_driver(capsys, monkeypatch, cmd):
    asked = []
    monkeypatch.setattr(_progress, "kernels_cached", lambda drivers: asked.append(drivers) or False)
    assert main(cmd + ["--mesh", "constant", "--no-lyapunov", "--json"]) == 0
    out, err = capsys.readouterr()
    json.loads(out)
    assert asked == [("run_batch",)] and _progress.COLD_NOTE in err


def _no_ok_spec(tmp_path):
    """The test spec cut to one chunk, with the short-bearing closed forms (no torch): its 60
    transient periods are fewer than the 850 of the runouts' common period, so no point settles."""
    text = (ROOT / "datasets/specs/web_design_test.toml").read_text()
    assert "n_points = 24" in text and 'bearing = "surrogate"' in text
    path = tmp_path / "spec.toml"
    path.write_text(text.replace("n_points = 24", "n_points = 6").replace('bearing = "surrogate"', 'bearing = "short"'))
    return path


def test_a_dataset_without_an_ok_point_exits_1_with_the_status_counts(tmp_path, capsys):
    spec, out = _no_ok_spec(tmp_path), tmp_path / "ds"
    assert main(["dataset", "generate", str(spec), "--in-process", "--out", str(out)]) == 1
    stdout, err = capsys.readouterr()
    counts = json.loads((out / "manifest.json").read_text())["status_counts"]
    assert "ok" not in counts and sum(counts.values()) == 6
    listed = ", ".join(f"{v} {k}" for k, v in sorted(counts.items()))
    assert f"6 points in {out}" in stdout and listed in stdout
    assert f"webgear: error: no point of 'web_design_test' is ok ({listed})" in err
    # the rows are kept (the reasons are in them), and --json says the same with exit 1
    assert main(["dataset", "generate", str(spec), "--in-process", "--out", str(out), "--resume", "--json"]) == 1
    stdout, err = capsys.readouterr()
    assert json.loads(stdout)["status_counts"] == counts and "is ok" in err


@pytest.mark.parametrize("cmd", [["report", "campaign", "RUN"], ["report", "paper", "--out", "OUT/p.html"]])
def test_a_pdf_without_a_browser_is_refused_before_any_work(tmp_path, capsys, monkeypatch, cmd):
    monkeypatch.setenv("WEBGEAR_CHROMIUM", str(tmp_path / "no-such-browser"))
    import webgear.reports.campaign
    import webgear.reports.paper

    def work(*a, **k):
        raise AssertionError("the report was built")
    monkeypatch.setattr(webgear.reports.campaign, "campaign_report", work)
    monkeypatch.setattr(webgear.reports.paper, "paper_report", work)
    (tmp_path / "RUN").mkdir()
    args = [a.replace("RUN", str(tmp_path / "RUN")).replace("OUT", str(tmp_path)) for a in cmd]
    assert main(args + ["--pdf", str(tmp_path / "r.pdf")]) == 2
    err = capsys.readouterr().err
    assert "--pdf" in err and "apt-get install chromium" in err and "WEBGEAR_CHROMIUM" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["RUN"] and not any((tmp_path / "RUN").iterdir())


def test_campaign_report_names_each_section_before_building_it(monkeypatch):
    import types

    import webgear.reports.campaign as rc
    said, built = [], []
    run = types.SimpleNamespace(spec=types.SimpleNamespace(name="c", description="d"), path=Path("RUN"),
                                status="complete")
    monkeypatch.setattr(rc, "load_run", lambda d: said.append("read") or run)
    monkeypatch.setattr(rc, "_provenance", lambda R, s: {})
    names = ["answer_section", "problem_section", "data_section", "surrogate_section", "search_section", "verification_section",
             "recommended_section", "provenance_section"]
    for name in names:
        monkeypatch.setattr(rc, name, lambda *a, _n=name: built.append((_n, len(said))) or _n)
    doc = rc.campaign_report("RUN", progress=said.append)
    assert doc.sections == names
    assert said[:2] == ["reading the run folder", "read"]
    # each section is announced just before it is built: section i is built after i + 1 lines (and the read)
    assert [n for n, _ in built] == names
    assert [k for _, k in built] == list(range(3, 3 + len(names)))
    assert said[2] == "the answer" and said[-2] == "the recommended design" and said[-1] == "the provenance"


def test_stage_lines_go_to_stderr_with_the_seconds_since_the_first(capsys, monkeypatch):
    clock = iter([100.0, 100.4, 112.6])
    monkeypatch.setattr(_progress.time, "perf_counter", lambda: next(clock))
    stage = _progress.Stages()
    stage("the data")
    stage("the search")
    out, err = capsys.readouterr()
    assert out == "" and err.splitlines() == ["webgear: [   0 s] the data", "webgear: [  13 s] the search"]
