"""Classes: what the commands print. Each test runs over every entry point of its kind:

* one convention for the imbalance: a fraction, with "(fraction)" beside it, the same number as
  the JSON's ``imbalance`` (a percentage on screen would be 100 times it);
* the Lyapunov exponent: four significant digits with its unit, "not computed" (JSON null)
  when it was not estimated;
* every file a command writes is named on stderr, one "webgear: wrote PATH (what)" line each,
  and nothing else appears in the output folder;
* --json is a summary of a few kB: the whole arrays (time series, spectrum, Poincare samples)
  only behind --series;
* ``predict --json`` has the same keys whichever source answers, and names the source.
"""

import json
import re
import shutil
from pathlib import Path
from types import SimpleNamespace

import pytest

from webgear.cli.main import main
from webgear.physics.dynamics.response import LARGE_KEYS

from response_helpers import TINY_TRAIN, run_cli, tiny_spec

ROOT = Path(__file__).resolve().parents[2]
OCVIRK = ROOT / "datasets" / "specs" / "bearing_ocvirk_demo.toml"
CHEAP = ["--mesh", "constant", "--bearing", "short", "--no-lyapunov"]  # seconds a run, the same outputs
NUMBER = r"(-?[0-9][0-9.e+-]*)"


def _json(capsys, argv):
    code, out, err = run_cli(capsys, argv + ["--json"])
    assert code in (0, 1), err
    return json.loads(out)


def _column(text: str, header: str) -> float:
    """The first row's value under ``header`` in a table print_table drew."""
    lines = text.splitlines()
    i = next(k for k, line in enumerate(lines) if header in line)
    start = lines[i].index(header)
    rule = lines[i + 1]
    end = rule.find(" ", start)  # the column's dashes end where the next column's gap begins
    return float(lines[i + 2][start:end if end > 0 else None].strip())


def _fake_campaign(monkeypatch, run: Path, imbalance=0.0093):
    """``run_campaign`` replaced by a finished run of its shape: it makes the run folder ``run``
    with its files, and its summary's verified designs carry whole arrays, as a run folder
    written before they were left out of the summary does (the command must not print them)."""
    import webgear.optimize.campaign as oc
    big = {"frequency_Hz": list(range(20000)), "amplitude_N": [list(range(20000))] * 2}
    verified = {"imbalance": imbalance, "dlc": [1.01, 1.02], "lsc": [1.0, 1.0], "motion": "period-1",
                "spectrum": big, "poincare_delta_m": [[0.0] * 5000] * 2}
    design = {"label": "beryllium_copper", "objective": {"predicted": 0.011, "predicted_std": 0.002,
                                                         "verified": 0.012},
              "verified": verified, "constraints": [{"name": "dlc_max", "satisfied": True}]}
    summary = {"objective_name": "imbalance", "baseline": design, "recommended": design, "timings_s": {"search": 1.0}}

    def run_campaign(*args, **kwargs):
        run.mkdir()
        for name in ("recommended.toml", "summary.json", "verification.csv"):
            (run / name).write_text("x")
        return SimpleNamespace(run_dir=run, status="complete", summary=summary,
                               to_dict=lambda: {"run_dir": str(run), "status": "complete", "summary": summary})
    monkeypatch.setattr(oc, "run_campaign", run_campaign)


# --- the imbalance: a fraction everywhere -------------------------------------------------------------

def _simulate_text(text, js):
    return float(re.search(r"imbalance " + NUMBER + r" \(fraction\)", text).group(1)), js["imbalance"]


IMBALANCE_OUTPUTS = {
    "simulate": (["simulate", *CHEAP], _simulate_text),
    "simulate --harmonic": (["simulate", "--harmonic", "--mesh", "constant", "--bearing", "short"], _simulate_text),
    "simulate --ics": (["simulate", *CHEAP, "--ics", "2"],
                       lambda t, js: (_column(t, "imbalance (fraction)"), js["initial_conditions"][0]["imbalance"])),
    "sweep": (["sweep", *CHEAP, "--param", "speed_rpm", "--values", "8000"],
              lambda t, js: (_column(t, "imbalance (fraction)"), js["rows"][0]["imbalance"])),
    "predict": (["predict", "--model", "bundled", "--design", "located"],
                lambda t, js: (float(re.search(r" imbalance " + NUMBER + r" \(fraction\)", t).group(1)),
                               js["imbalance"])),
    "campaign run": (["campaign", "run", "located"],
                     lambda t, js: (_column(t, "imbalance (fraction), nominal"),
                                    js["summary"]["recommended"]["verified"]["imbalance"])),
}


@pytest.mark.parametrize("name", IMBALANCE_OUTPUTS)
def test_imbalance_is_a_fraction_in_every_output(name, capsys, monkeypatch, tmp_path):
    argv, read = IMBALANCE_OUTPUTS[name]
    if name == "campaign run":
        _fake_campaign(monkeypatch, tmp_path / "run")
    code, text, err = run_cli(capsys, argv)
    assert code in (0, 1), err
    assert "%" not in "".join(line for line in text.splitlines() if "imbalance" in line), text
    if name == "campaign run":
        _fake_campaign(monkeypatch, tmp_path / "run2")
    shown, value = read(text, _json(capsys, argv))
    assert 0 <= value < 1  # a fraction in the JSON (every imbalance here is below 100 %)
    assert shown == pytest.approx(value, rel=5e-4, abs=5e-10), text  # a percentage would be 100 times it


# --- the Lyapunov exponent -------------------------------------------------------------------------

@pytest.mark.parametrize("estimated", [False, True], ids=["--no-lyapunov", "estimated"])
def test_lyapunov_is_rounded_or_not_computed(estimated, capsys):
    argv = ["simulate", "--mesh", "constant", "--bearing", "short"] + ([] if estimated else ["--no-lyapunov"])
    code, text, err = run_cli(capsys, argv)
    assert code == 0, err
    js = _json(capsys, argv)
    line = next(line for line in text.splitlines() if "Lyapunov" in line)
    if not estimated:
        assert js["lyapunov_per_s"] is None and "Lyapunov not computed" in line and "None" not in line
        return
    shown = re.search(r"Lyapunov " + NUMBER + r" 1/s", line).group(1)
    assert len(re.sub(r"e.*|[-.]", "", shown).lstrip("0")) <= 4, line  # four significant digits at most
    assert float(shown) == pytest.approx(js["lyapunov_per_s"], rel=5e-4)


# --- files written ---------------------------------------------------------------------------------

def _fake_report(monkeypatch):
    import webgear.optimize.report_data as rd
    import webgear.reports.campaign as rc
    from webgear.reports.document import Document, Section
    monkeypatch.setattr(rd, "needs_full_model", lambda run: False)
    monkeypatch.setattr(rd, "report_data", lambda run, **kw: {})   # its files are named in test_report_records
    monkeypatch.setattr(rc, "campaign_report", lambda run, full_model=True, progress=None: Document(
        "campaign", "a report", [Section("s", "section", ["text"])]))


WRITERS = {  # argv with {tmp} for the test's folder; the outputs it must name
    "design init": (["design", "init", "{tmp}/g.toml"], ["g.toml"]),
    "mesh --plot": (["mesh", "--positions", "16", "--plot", "{tmp}/m.png"], ["m.png"]),
    "bearing sweep": (["bearing", "sweep", "--load-N", "2000", "--points", "2", "--speed-max-rpm", "9000",
                       "--csv", "{tmp}/b.csv", "--plot", "{tmp}/b.png"], ["b.csv", "b.png"]),
    "simulate --plot": (["simulate", *CHEAP, "--plot", "{tmp}/s.png"], ["s.png"]),
    "sweep": (["sweep", *CHEAP, "--param", "speed_rpm", "--values", "8000", "--csv", "{tmp}/w.csv",
               "--plot", "{tmp}/w.png", "--checkpoint", "{tmp}/ck"], ["w.csv", "w.png", "ck"]),
    "dataset generate": (["dataset", "generate", str(OCVIRK), "--in-process", "--out", "{tmp}/ds"], ["ds"]),
    "train bearing": (["train", "bearing", "--data", "{data}", "--members", "1", "--epochs", "2", "--hidden", "4",
                       "--out", "{tmp}/b.pt"], ["b.pt"]),
    "train bearing --learning-curve": (["train", "bearing", "--data", "{data}", "--test", "{data}", "--members", "1",
                                        "--epochs", "2", "--hidden", "4", "--learning-curve", "64,128",
                                        "--out", "{tmp}/c.json"], ["c.json"]),
    "dataset harmonic": (["dataset", "harmonic", "{tmp}/dyn", "--workers", "1"], ["dyn/harmonic_s96_p8.parquet"]),
    "train response": (["train", "response", "--data", "{tmp}/dyn", *TINY_TRAIN, "--out", "{tmp}/r.pt"], ["r.pt"]),
    "campaign run": (["campaign", "run", "located", "--out", "{tmp}/run"],
                     ["run", "run/recommended.toml", "run/summary.json", "run/verification.csv"]),
    "report campaign": (["report", "campaign", "{run}", "--out", "{tmp}/r.html"], ["r.html"]),
    "report paper": (["report", "paper", "--out", "{tmp}/p.html"], ["p.html"]),
}


@pytest.fixture(scope="module")
def dynamics_data(tmp_path_factory):
    """Ten points of the tiny dynamics.full spec of the response tests (seconds)."""
    from webgear.physics.datagen import InProcessExecutor, generate
    from webgear.physics.datagen.spec import DatasetSpec
    out = tmp_path_factory.mktemp("dynamics") / "ds"
    generate(DatasetSpec.from_dict(tiny_spec("tiny_outputs", seed=7)), out, InProcessExecutor(), progress=False)
    return out


@pytest.fixture(scope="module")
def ocvirk_data(tmp_path_factory):
    out = tmp_path_factory.mktemp("ocvirk") / "ds"
    assert main(["dataset", "generate", str(OCVIRK), "--in-process", "--out", str(out), "--json"]) == 0
    return out


@pytest.mark.parametrize("json_mode", [False, True], ids=["text", "--json"])
@pytest.mark.parametrize("name", WRITERS)
def test_every_written_file_is_named(name, json_mode, capsys, monkeypatch, tmp_path, ocvirk_data, dynamics_data):
    argv, expect = WRITERS[name]
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    if "{tmp}/dyn" in argv:  # a copy of the dataset: dataset harmonic writes into it
        shutil.copytree(dynamics_data, out_dir / "dyn")
    run = tmp_path / "run"
    if name == "campaign run":
        _fake_campaign(monkeypatch, out_dir / "run")
    if name == "report campaign":
        _fake_report(monkeypatch)
        run.mkdir()
    argv = [a.format(tmp=out_dir, data=ocvirk_data, run=run) for a in argv] + (["--json"] if json_mode else [])
    capsys.readouterr()
    code, out, err = run_cli(capsys, argv)
    assert code == 0, err
    named = [m.group(1) for m in re.finditer(r"^webgear: wrote (\S+) \([^)]+\)$", err, re.M)]
    assert named == [str(out_dir / e) for e in expect], err
    assert all(Path(p).exists() for p in named)
    assert sorted(p.name for p in out_dir.iterdir() if p.name != "dyn") == sorted(
        {e.split("/")[0] for e in expect} - {"dyn"})
    if json_mode:
        json.loads(out)  # stdout stays the JSON answer alone


# --- --json is a summary ---------------------------------------------------------------------------

def _large_keys(obj) -> set[str]:
    if isinstance(obj, dict):
        return {k for k in obj if k in LARGE_KEYS} | {x for v in obj.values() for x in _large_keys(v)}
    if isinstance(obj, list):
        return {x for v in obj for x in _large_keys(v)}
    return set()


JSON_OUTPUTS = {
    "simulate": ["simulate", *CHEAP],
    "simulate --ics": ["simulate", *CHEAP, "--ics", "2"],
    "sweep": ["sweep", *CHEAP, "--param", "speed_rpm", "--values", "7000,8000"],
    "campaign run": ["campaign", "run", "located"],
}


@pytest.mark.parametrize("name", JSON_OUTPUTS)
def test_json_is_a_summary_and_the_arrays_come_with_series(name, capsys, monkeypatch, tmp_path):
    if name == "campaign run":
        _fake_campaign(monkeypatch, tmp_path / "run")
    code, out, err = run_cli(capsys, JSON_OUTPUTS[name] + ["--json"])
    assert code in (0, 1), err
    assert len(out) < 20_000 and _large_keys(json.loads(out)) == set(), len(out)
    if name.startswith("campaign"):
        return
    code, out, err = run_cli(capsys, JSON_OUTPUTS[name] + ["--json", "--series"])
    assert code in (0, 1), err
    full = json.loads(out)
    if name == "sweep":
        assert len(full["poincare_delta_1_m"]) == 2 and len(full["poincare_delta_1_m"][0]) > 10
    else:
        one = full["initial_conditions"][1] if name == "simulate --ics" else full
        assert _large_keys(one) == {"poincare_delta_m", "spectrum", "series"}
        assert len(one["series"]["t_s"]) > 1000


# --- predict: the same keys from every source --------------------------------------------------------

PREDICT = {
    "fast tier": (["--model", "bundled", "--design", "located"], "surrogate"),
    "harmonic tier": (["--model", "bundled-harmonic", "--design", "located"], "surrogate"),
    "full model": (["--model", "bundled", "--design", "located", "--set", "bearing.journal.length_m=0.03",
                    "--fallback", "full"],
                   "full model"),
}


@pytest.mark.parametrize("name", PREDICT)
def test_predict_keys_are_the_same_whichever_source_answers(name, capsys):
    from webgear.cli.predict import ANSWER_KEYS
    argv, source = PREDICT[name]
    got = _json(capsys, ["predict", *argv])
    assert tuple(got) == ANSWER_KEYS
    assert got["source"] == source and (got["source_reason"] is None) == (source == "surrogate")
    assert len(got["dlc"]) == 2 and 0 <= got["imbalance"] < 1 and got["motion"]
    assert set(got["std"]) >= {"dlc", "imbalance"}
    assert abs(sum(got["motion_probabilities"].values()) - 1) < 1e-6  # float32 probabilities
    if source == "full model":
        assert "bearing.journal.length_m" in got["source_reason"] and got["std"]["imbalance"] is None
        assert got["full_model"]["imbalance"] == got["imbalance"] and _large_keys(got) == set()
