"""A campaign run folder's state comes from its stages' files: a done stage whose file is missing
or changed makes the run "damaged" in ``campaign status`` (naming the file and the --resume that
makes it again), ``report campaign`` refuses it, and --resume makes the file again. The worker
joins a run through the command line. References: the shared tiny campaign's own files."""

import json
import shutil

import pytest

from webgear.optimize.campaign import run_campaign

from response_helpers import run_cli
from test_cli_damaged_files import refused

DAMAGE = {
    "deleted": lambda f: f.unlink(),
    "truncated": lambda f: f.write_bytes(f.read_bytes()[: f.stat().st_size // 2]),
}
FILES = {"summary.json": "finish", "verification.csv": "finish", "verification/r0.json": "verify-r0",
         "baseline.json": "baseline", "optuna.journal": "search-r0"}
# the journal grows after its stage (verified trials, workers): only its presence is checked
CASES = [(name, damage) for name in FILES for damage in DAMAGE
         if not (name == "optuna.journal" and damage != "deleted")]


@pytest.fixture
def run_copy(campaign_run, tmp_path):
    return shutil.copytree(campaign_run.run_dir, tmp_path / "run")


@pytest.mark.parametrize("name, damage", CASES)
def test_a_damaged_run_is_not_reported_complete(capsys, tmp_path, run_copy, name, damage):
    DAMAGE[damage](run_copy / name)
    code, out, err = run_cli(capsys, ["campaign", "status", str(run_copy), "--json"])
    st = json.loads(out)
    assert code == 0 and st["state"] == "damaged", st
    assert st["stages"][FILES[name]]["status"] == "damaged"
    assert any(p.startswith(name) and f"(stage {FILES[name]})" in p for p in st["problems"]), st["problems"]
    assert "--resume" in st["recover"]
    code, out, _ = run_cli(capsys, ["campaign", "status", str(run_copy)])
    assert "damaged" in out.splitlines()[0] and name in out and "--resume" in out
    refused(capsys, ["report", "campaign", str(run_copy), "--out", str(tmp_path / "r.html")], "is damaged", name,
            "--resume")
    assert not (tmp_path / "r.html").exists()


def test_resume_makes_the_missing_files_again(campaign_run, run_copy):
    (run_copy / "summary.json").unlink()
    DAMAGE["truncated"](run_copy / "verification.csv")
    res = run_campaign("located", out=run_copy, resume=True, quick=True, progress=False)
    assert res.status == "complete"
    assert res.summary["recommended"]["objective"] == campaign_run.summary["recommended"]["objective"]
    assert (run_copy / "verification.csv").read_bytes() == (campaign_run.run_dir / "verification.csv").read_bytes()
    m = json.loads((run_copy / "manifest.json").read_text())
    assert m["stages"]["finish"]["attempts"] == 2 and m["stages"]["verify-r0"]["attempts"] == 1   # only finish again
    from webgear.optimize.campaign import campaign_status
    st = campaign_status(run_copy)
    assert st["state"] == "complete" and st["problems"] == []


def test_the_worker_joins_through_the_command_line(capsys, run_copy):
    m = json.loads((run_copy / "manifest.json").read_text())
    m["current_search"]["budget"] += 8
    (run_copy / "manifest.json").write_text(json.dumps(m))
    code, out, err = run_cli(capsys, ["campaign", "worker", str(run_copy), "--json"])
    assert code == 0, err
    res = json.loads(out)
    assert res["complete"] == res["budget"] == m["current_search"]["budget"] and res["evaluated"] == 8
    assert res["study"] == m["current_search"]["study"]
    # --study names another study on --storage; alone it has nothing to choose from
    refused(capsys, ["campaign", "worker", str(run_copy), "--study", "other"], "--study", "only with --storage")


def test_the_worker_help_names_only_options_it_has(capsys):
    with pytest.raises(SystemExit):
        run_cli(capsys, ["campaign", "worker", "--help"])
    text = capsys.readouterr().out
    assert "--run " not in text and "--run\n" not in text and "--storage" in text and "--study" in text


def test_a_killed_run_is_interrupted_not_running(capsys, run_copy):
    """A run whose process was killed (SIGKILL: no chance to write its end) is not "running"."""
    import platform
    import subprocess
    import sys
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    m = json.loads((run_copy / "manifest.json").read_text())
    m["runs"][-1].update(status="running", pid=int(dead.stdout), host=platform.node())
    m["runs"][-1]["argv"] = ["campaign", "run", "located", "--quick", "--out", str(run_copy)]
    (run_copy / "manifest.json").write_text(json.dumps(m))
    code, out, _ = run_cli(capsys, ["campaign", "status", str(run_copy), "--json"])
    st = json.loads(out)
    assert st["state"] == "interrupted" and st["problems"] == []
    assert st["recover"] == f"continue it with 'webgear campaign run located --quick --out {run_copy} --resume'"


@pytest.mark.parametrize("form", ["--storage", "--storage --study"])
def test_the_worker_joins_by_another_storage_url(capsys, tmp_path, run_copy, form):
    """The run's study copied onto a database (sqlite here), reached with --storage (and under
    another name, with --study): the worker completes the raised budget there."""
    import optuna

    from webgear.optimize.storage import journal_path
    from webgear.optimize.specs import StorageSpec
    m = json.loads((run_copy / "manifest.json").read_text())
    m["current_search"]["budget"] += 8
    (run_copy / "manifest.json").write_text(json.dumps(m))
    url = f"sqlite:///{tmp_path / 'db.sqlite'}"
    name = m["current_search"]["study"] if form == "--storage" else "other"
    journal = optuna.storages.JournalStorage(optuna.storages.journal.JournalFileBackend(
        str(journal_path(StorageSpec(), run_copy))))
    optuna.copy_study(from_study_name=m["current_search"]["study"], from_storage=journal, to_storage=url,
                      to_study_name=name)
    argv = ["campaign", "worker", str(run_copy), "--storage", url, "--json"] + (
        ["--study", name] if form != "--storage" else [])
    code, out, err = run_cli(capsys, argv)
    assert code == 0, err
    res = json.loads(out)
    assert res["study"] == name and res["complete"] == m["current_search"]["budget"] and res["evaluated"] == 8
    refused(capsys, ["campaign", "worker", str(run_copy), "--storage", url, "--study", "missing"], "--study",
            "is not a study on that storage", name)


def test_a_run_made_before_files_were_recorded_is_checked_by_its_stages_files(capsys, run_copy):
    m = json.loads((run_copy / "manifest.json").read_text())
    for st in m["stages"].values():
        st.pop("files")
    (run_copy / "manifest.json").write_text(json.dumps(m))
    code, out, _ = run_cli(capsys, ["campaign", "status", str(run_copy), "--json"])
    assert json.loads(out)["state"] == "complete"
    (run_copy / "summary.json").write_text('{"baseline": ')
    (run_copy / "verification" / "r0.csv").unlink()
    code, out, _ = run_cli(capsys, ["campaign", "status", str(run_copy), "--json"])
    st = json.loads(out)
    assert st["state"] == "damaged" and st["stages"]["finish"]["status"] == "damaged"
    assert st["problems"] == [
        "verification/r0.csv is missing (stage verify-r0)",
        "summary.json is damaged: truncated JSON (Expecting value, line 1 column 14) (stage finish)"]
