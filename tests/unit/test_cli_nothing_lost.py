"""Nothing finished is lost and a refusal leaves nothing: every resource is checked before an
existing output is touched, every output path of a command is checked against the others, a
refused run writes nothing, and --resume with nothing to resume is refused. One test per kind
of input, over every entry point that takes it."""

import json
from pathlib import Path

import pandas as pd
import pytest

from webgear.physics.datagen import DatasetSpec, InProcessExecutor, generate, load_dataset
from webgear.physics.errors import InputError, Problem

from response_helpers import run_cli
from test_cli_damaged_files import SPEC, _toml, refused

LOCATED = Path(__file__).resolve().parents[2] / "webgear" / "optimize" / "campaigns" / "located.toml"


@pytest.fixture
def spec_file(tmp_path):
    f = tmp_path / "spec.toml"
    f.write_text(_toml(SPEC))
    return f


@pytest.fixture
def finished(tmp_path):
    """A complete 40-point dataset folder and its points."""
    out = tmp_path / "d"
    generate(DatasetSpec.from_dict(SPEC), out, InProcessExecutor(), progress=False)
    return out, load_dataset(out)[0]


class Unreachable(InProcessExecutor):
    """An executor whose start fails as an unreachable scheduler does."""

    def __enter__(self):
        raise InputError(Problem("scheduler", "tcp://127.0.0.1:1", "could not be reached (refused)"))


@pytest.mark.parametrize("entry", ["python", "cli"])
def test_force_keeps_a_finished_dataset_when_the_new_run_cannot_start(tmp_path, capsys, monkeypatch, spec_file,
                                                                      finished, entry):
    out, before = finished
    if entry == "python":
        with pytest.raises(InputError, match="could not be reached"):
            generate(DatasetSpec.from_dict(SPEC), out, Unreachable(), overwrite=True, progress=False)
    else:
        import webgear.physics.datagen as datagen
        monkeypatch.setattr(datagen.DaskExecutor, "__enter__", Unreachable.__enter__)
        refused(capsys, ["dataset", "generate", str(spec_file), "--out", str(out), "--scheduler",
                         "tcp://127.0.0.1:1", "--force"], "--scheduler", "could not be reached")
    pd.testing.assert_frame_equal(load_dataset(out)[0], before)   # all 40 points still there


def test_a_new_dataset_refused_at_its_executor_leaves_nothing(tmp_path):
    with pytest.raises(InputError, match="could not be reached"):
        generate(DatasetSpec.from_dict(SPEC), tmp_path / "new", Unreachable(), progress=False)
    assert not (tmp_path / "new").exists()


def test_a_campaign_refused_before_any_work_leaves_nothing(tmp_path, capsys):
    """On a network, budget.rank_pool needs the shipped harmonic tier, which serves only the located base
    design (a campaign on its own balance ranks with it); and a budget its parts exceed."""
    f = tmp_path / "c.toml"
    f.write_text(LOCATED.read_text().replace('base_design = "located"', 'base_design = "reference"', 1)
                 .replace('search_model = "balance"', 'search_model = "network"', 1))
    for _ in range(2):   # the same refusal again: no "already holds a campaign run"
        refused(capsys, ["campaign", "run", str(f), "--quick", "--out", str(tmp_path / "run")], "budget.rank_pool")
        assert not (tmp_path / "run").exists()
    (tmp_path / "empty").mkdir()
    refused(capsys, ["campaign", "run", str(f), "--quick", "--out", str(tmp_path / "empty")], "budget.rank_pool")
    assert list((tmp_path / "empty").iterdir()) == []
    f.write_text(LOCATED.read_text().replace('full_model_evaluations = 72', 'full_model_evaluations = 40', 1))
    refused(capsys, ["campaign", "run", str(f), "--quick", "--from-scratch", "--out", str(tmp_path / "empty")],
            "budget.full_model_evaluations")
    assert list((tmp_path / "empty").iterdir()) == []


# --- every output-folder option refuses a file, and a path under a file --------------------

FOLDER_OPTIONS = {
    "campaign run --out": lambda p, spec: ["campaign", "run", "located", "--quick", "--out", p],
    "dataset generate --out": lambda p, spec: ["dataset", "generate", spec, "--out", p, "--in-process"],
    "sweep --checkpoint": lambda p, spec: ["sweep", "--param", "speed_rpm", "--from", "1000", "--to", "2000",
                                           "--points", "2", "--checkpoint", p],
}


@pytest.mark.parametrize("where", ["an existing file", "a path under a file"])
@pytest.mark.parametrize("option", list(FOLDER_OPTIONS))
def test_every_output_folder_option_refuses_a_file(tmp_path, capsys, spec_file, option, where):
    f = tmp_path / "file"
    f.write_text("keep me")
    path = f if where == "an existing file" else f / "x"
    words = ("is a file",) if where == "an existing file" else ("cannot be written", "is not a folder")
    refused(capsys, FOLDER_OPTIONS[option](str(path), str(spec_file)), option.split()[-1], *words)
    assert f.read_text() == "keep me"


# --- --resume with nothing to resume ---------------------------------------------------------

RESUMERS = {
    "dataset generate": lambda p, spec: ["dataset", "generate", spec, "--out", p, "--resume", "--in-process"],
    "campaign run": lambda p, spec: ["campaign", "run", "located", "--quick", "--out", p, "--resume"],
}


@pytest.mark.parametrize("where", ["does not exist", "is empty"])
@pytest.mark.parametrize("command", list(RESUMERS))
def test_resume_with_nothing_to_resume_is_refused(tmp_path, capsys, spec_file, command, where):
    p = tmp_path / "out"
    if where == "is empty":
        p.mkdir()
    refused(capsys, RESUMERS[command](str(p), str(spec_file)), "--resume", "nothing to resume")
    assert (not p.exists()) if where == "does not exist" else list(p.iterdir()) == []


# --- report outputs: one check of --out and --pdf together -------------------------------------

@pytest.mark.parametrize("case", ["same --out and --pdf", "--pdf on the default report", "default report exists"])
def test_report_campaign_outputs_are_checked_together(tmp_path, capsys, case):
    run = tmp_path / "run"
    run.mkdir()
    (run / "report.html").write_text("an earlier report")
    argv = ["report", "campaign", str(run)]
    if case == "same --out and --pdf":
        argv += ["--out", str(tmp_path / "r.x"), "--pdf", str(tmp_path / "r.x")]
        words = ("--pdf", "is also the --out output")
    elif case == "--pdf on the default report":
        (run / "report.html").unlink()
        argv += ["--pdf", str(run / "report.html")]
        words = ("--pdf", "is also the --out output")
    else:
        words = ("--out", "exists already", "--force")
    refused(capsys, argv, *words)
    assert not (tmp_path / "r.x").exists()
    if case == "default report exists":
        assert (run / "report.html").read_text() == "an earlier report"


def test_report_paper_refuses_the_same_path_twice(tmp_path, capsys):
    refused(capsys, ["report", "paper", "--out", str(tmp_path / "r.x"), "--pdf", str(tmp_path / "r.x")],
            "is also the --out output")


# --- the storage variable a journal campaign does not use ------------------------------------

def test_an_unused_storage_variable_is_said(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("WEBGEAR_STORAGE_URL", "postgresql+psycopg://u:secret@db.example/x")
    f = tmp_path / "file"
    f.write_text("")
    err = refused(capsys, ["campaign", "run", "located", "--quick", "--out", str(f)], "--out")
    assert "webgear: warning: WEBGEAR_STORAGE_URL is set but not used" in err and "kind = 'journal'" in err
    assert "secret" not in err
    import webgear
    from webgear.optimize.storage import StorageNotUsedWarning
    with pytest.warns(StorageNotUsedWarning), pytest.raises(InputError, match="is a file"):
        webgear.campaign("located", out=f, quick=True, progress=False)
    # the worker of a journal run says the same (here before it finds no search in the folder)
    run = tmp_path / "run"
    run.mkdir()
    (run / "manifest.json").write_text('{"format": "webgear-campaign/1", "stages": {}, "runs": []}')
    (run / "campaign.json").write_text(json.dumps({"spec": webgear.load_campaign(LOCATED, quick=True).to_dict()}))
    err = refused(capsys, ["campaign", "worker", str(run)], "has no search running")
    assert "webgear: warning: WEBGEAR_STORAGE_URL is set but not used" in err and "secret" not in err


@pytest.mark.parametrize("where", ["an existing file", "a path under a file"])
def test_the_python_generate_refuses_a_file_for_its_folder(tmp_path, where):
    f = tmp_path / "file"
    f.write_text("keep me")
    out = f if where == "an existing file" else f / "x"
    with pytest.raises(InputError, match="is a file" if where == "an existing file" else "is not a folder"):
        generate(DatasetSpec.from_dict(SPEC), out, InProcessExecutor(), progress=False)
    assert f.read_text() == "keep me"
