"""The campaign report's records (webgear.optimize.report_records): every record survives its
JSON round trip; ``webgear report campaign`` computes the missing ones once
(webgear.optimize.report_data) and stores them in the run folder as manifest stages; a report is
then rebuilt from the stored records with no solver at all (every model, search problem and
sampler made to raise), and a damaged or outdated record is named and made again."""

from __future__ import annotations

import io
import json
import shutil
from contextlib import redirect_stderr, redirect_stdout

import pytest

from webgear.optimize import report_records as RR


def _round_trip(record):
    again = type(record).from_dict(json.loads(json.dumps(record.to_dict())))
    assert again == record
    assert again.to_dict() == record.to_dict()
    return again


def test_every_record_survives_its_round_trip():
    trial = RR.TrialRow(3, "complete", (0.25, None), {"ring.material": "peek", "ring.length_m": 0.01}, "dlc_max")
    failed = RR.TrialRow(4, "fail", None, {}, "")
    study = RR.StudyTable("c-r0", 2, (trial, failed), {"ring.length_m": 0.75, "ring.material": 0.25}, "")
    bare = RR.StudyTable("c-r1", 1, (), None, "ValueError: too few trials")
    bound = RR.BoundRow("ring.length_m", "linear", "", 0.005, 0.025, "m")
    cat = RR.BoundRow("ring.material", "categorical", "peek, gear_steel")
    tables = RR.ProblemTables((bound, cat), ("ring.length_m", "ring.material"),
                              {"trials c-r0": ((0.5, 1.0), (None, 0.0))}, {"initial": {"ok": 40, "failed": 2}},
                              (study, bare), {"source": "shipped", "quality": {"headline": {"dlc_rel_p95": 0.1}}},
                              None)
    sobol = RR.SobolRecord(("a", "b"), (0.5, 0.2), (0.05, 0.02), (0.7, 0.3), (0.1, 0.03), 1024, 3, 0.7, 0.2, 307,
                           0.12, 0.04)
    series = RR.DesignSeries("baseline", "period-1", (1.3, 1.2), (0.0, 0.1, 0.2), ((1.0, 1.1, 0.9), (1.0, 0.9, 1.1)),
                             (0.0, 1.5), ((1.0, 2.0), (3.0, 4.0)))
    sweep = RR.SpeedSweep("recommended", (1000.0, 1100.0), ((1.2, None), (1.3, 1.1)), (0.1, None),
                          ("period-1", "not settled"), ((1200.0, "the pinion touches its thrust plate"),))
    design = RR.DesignRecord(("baseline", "recommended"), (("ring material", "-", "peek", "gear_steel"),
                                                          ("ring mass", "kg", 0.1, None)), 1000.0, (series,), (sweep,))
    for record in (trial, failed, study, bare, bound, cat, tables, sobol, series, sweep, design,
                   RR.DesignRecord(("baseline",), (), 900.0)):
        _round_trip(record)
    # a record is frozen: what was read is what is shown
    with pytest.raises(AttributeError):
        sobol.n_candidates = 1


@pytest.fixture(scope="module")
def stored_run(campaign_run, tmp_path_factory):
    """A copy of the session's campaign run with every report record computed and stored by the
    CLI (the full model included), and the report it wrote."""
    from webgear.cli.main import main
    out = tmp_path_factory.mktemp("stored")
    run = shutil.copytree(campaign_run.run_dir, out / "run")
    buf, err = io.StringIO(), io.StringIO()
    with redirect_stdout(buf), redirect_stderr(err):
        assert main(["report", "campaign", str(run), "--json"]) == 0
    return run, json.loads(buf.getvalue()), err.getvalue()


def test_the_report_stores_its_records_as_stages(stored_run):
    from webgear.optimize.campaign_status import campaign_status
    run, result, err = stored_run
    # every file the report wrote is named (the records, the manifest, the report)
    for name in ["report/problem.json", "report/sobol.json", "report/design.json", "manifest.json", "report.html"]:
        assert f"webgear: wrote {run / name} (" in err, name
    m = json.loads((run / "manifest.json").read_text())
    for stage, (name, record) in RR.REPORT_STAGES.items():
        st = m["stages"][stage]
        assert st["status"] == "done" and list(st["files"]) == [name]
        assert st["info"]["inputs"] == RR.inputs_digest(m)
        got = RR.stored(run, m, stage)
        assert isinstance(got, record)
        _round_trip(got)
    design = RR.stored(run, m, "report-design")
    assert design.names == ("baseline", "recommended") and len(design.series) == 2 and len(design.sweeps) == 2
    assert all(len(s.time_ms) > 10 and len(s.frequency_kHz) <= 2000 for s in design.series)
    problem = RR.stored(run, m, "report-problem")
    assert problem.studies and all(len(t.trials) > 0 for t in problem.studies)
    assert len(problem.bounds) == len(problem.variables)
    st = campaign_status(run)
    assert st["state"] == "complete" and st["stages"]["report-sobol"]["status"] == "done"
    assert result["sections"][0] == "The answer"


def test_a_report_is_rebuilt_from_stored_records_without_any_solver(stored_run, monkeypatch, tmp_path):
    """With the records stored, nothing is computed again: the full model, the sweeps, the search
    problem, the surrogate's loading and SALib all raise, and the CLI still writes the same
    report's sections, every figure included; the records are not rewritten."""
    import SALib.analyze.sobol
    import webgear.optimize.problem
    import webgear.physics.dynamics.sweep
    import webgear.physics.evaluate
    import webgear.surrogates.response_io
    from webgear.cli.main import main

    def boom(*a, **k):
        raise AssertionError("a solver was called while rebuilding the report")

    run, first, _ = stored_run
    monkeypatch.setattr(webgear.physics.evaluate, "evaluate", boom)
    monkeypatch.setattr(webgear.physics.dynamics.sweep, "sweep", boom)
    monkeypatch.setattr(webgear.optimize.problem.SearchProblem, "from_spec", boom)
    monkeypatch.setattr(webgear.surrogates.response_io, "bundled_response", boom)
    monkeypatch.setattr(webgear.surrogates.response_io, "load_response", boom)
    monkeypatch.setattr(SALib.analyze.sobol, "analyze", boom)
    before = (run / "manifest.json").read_bytes()
    buf, err = io.StringIO(), io.StringIO()
    with redirect_stdout(buf), redirect_stderr(err):
        assert main(["report", "campaign", str(run), "--json", "--force", "--out", str(tmp_path / "r.html")]) == 0
    again = json.loads(buf.getvalue())
    assert "(report record)" not in err.getvalue() and "computing" not in err.getvalue()
    assert again["sections"] == first["sections"]
    assert (run / "manifest.json").read_bytes() == before
    html = (tmp_path / "r.html").read_text(encoding="utf-8")
    assert html.count("<figure") >= 14   # answer, coverage, surrogate's 5, search's 4, Sobol', design's 3
    assert "not stored in the run folder" not in html
    # the answer comes before the problem's tables
    assert html.index('id="answer"') < html.index('id="problem"')
    answer = html[html.index('id="answer"'):html.index('id="problem"')]
    for words in ("recommended", "base geometry, best material", "predicted", "verified", "margin", "<figure"):
        assert words in answer


def test_a_report_without_its_records_names_how_to_make_them(campaign_run, tmp_path):
    """campaign_report alone computes nothing: from a run folder without stored records, each
    section that needs one says so (and the rest is there)."""
    from webgear.reports.campaign import campaign_report
    run = shutil.copytree(campaign_run.run_dir, tmp_path / "run")
    doc = campaign_report(run)
    text = " ".join(b for s in doc.sections for b in s.blocks if isinstance(b, str))
    assert text.count("'webgear report campaign RUN_DIR' computes it") >= 4
    assert [s.id for s in doc.sections][:2] == ["answer", "problem"]
    assert not (run / "report").exists()


def test_a_damaged_or_outdated_record_is_named_and_made_again(stored_run, tmp_path):
    from webgear.optimize.campaign_status import campaign_status
    from webgear.optimize.report_data import report_data
    from webgear.physics.errors import InputError
    from webgear.reports.campaign import campaign_report
    run = shutil.copytree(stored_run[0], tmp_path / "run")
    f = run / "report" / "sobol.json"
    good = f.read_bytes()
    f.write_text(f.read_text().replace('"n_scenarios": 3', '"n_scenarios": 4'))
    st = campaign_status(run)
    assert st["state"] == "damaged" and st["stages"]["report-sobol"]["status"] == "damaged"
    assert any("report/sobol.json has changed" in p for p in st["problems"])
    with pytest.raises(InputError) as err:
        campaign_report(run)
    assert "report/sobol.json has changed" in str(err.value) and "webgear report campaign" in str(err.value)
    made = report_data(run)   # the next report makes only that one again, the same as before
    assert f.read_bytes() == good and campaign_status(run)["state"] == "complete"
    assert isinstance(made["report-sobol"], RR.SobolRecord)
    # a record computed from another state of the run is not shown, and is made again
    m = json.loads((run / "manifest.json").read_text())
    m["stages"]["finish"]["wall_s"] += 1.0          # not part of the inputs: still current
    assert RR.stored(run, m, "report-problem") is not None
    m["stages"]["verify-r0"]["files"]["verification/r0.json"]["sha256"] = "0" * 64   # as a resumed run would
    assert RR.stored(run, m, "report-problem") is None
