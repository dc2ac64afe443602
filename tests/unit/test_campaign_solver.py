"""One set of solver settings for a whole campaign (``[solver]``, webgear.optimize.solver): read and
checked with the file, and reaching every stage that runs the full model.

References: ``webgear simulate`` of the base design at the same ``--solver`` setting (the located
design's nominal +5 um point is a band point of the baseline's verification), the default-settings
run of the shared campaign, and the exact command the run folder writes, run again."""

import csv
import json
import shlex
from dataclasses import replace

import pytest
from numpy.testing import assert_allclose

from webgear.cli.main import main
from webgear.optimize.campaign import load, run_campaign
from webgear.optimize.campaign_parts import space_spec_of
from webgear.optimize.config import DEFAULT_CAMPAIGN, load_campaign
from webgear.optimize.config_space import SPECS_DIR
from webgear.optimize.solver import simulate_command
from webgear.physics.design import shipped_design
from webgear.physics.errors import InputError

STEPS = 32   # not the default 48: the located design's imbalance moves from 0.13313 to 0.13333 (measured)


def _file(tmp_path, extra, space=None, name="c.toml"):
    text = DEFAULT_CAMPAIGN.read_text(encoding="utf-8")
    if space is not None:
        text = text.replace('space = "web_design"', f'space = "{space}"')
    path = tmp_path / name
    path.write_text(text + "\n" + extra, encoding="utf-8")
    return path


def test_solver_table_is_read_and_checked(tmp_path):
    assert load_campaign(DEFAULT_CAMPAIGN).solver == {}
    assert load_campaign(_file(tmp_path, f"[solver]\nsteps_per_mesh = {STEPS}\n")).solver == {"steps_per_mesh": STEPS}
    with pytest.raises(InputError) as e:
        load_campaign(_file(tmp_path, "[solver]\nsteps_per_mesh = 3\nlyapunov = true\nmax_transient_period = 5\n"))
    text = str(e.value)
    assert "3 problems" in text
    assert "solver.steps_per_mesh = 3: must be an integer >= 8" in text
    assert "solver.lyapunov = True: is chosen by each stage" in text
    assert "solver.max_transient_period = 5: is not a key of [solver] (did you mean 'max_transient_periods'?)" in text


def test_space_settings_reach_the_campaign_and_the_campaign_wins(tmp_path):
    """A space file's [settings.solver] (less the Lyapunov estimate and the series, which each stage
    chooses) are the campaign's settings; [solver] overrides them key by key; the dataset spec of
    the campaign keeps the space's own data switches and takes the campaign's settings."""
    spec_text = (SPECS_DIR / "web_design.toml").read_text(encoding="utf-8")
    spec_text = spec_text.replace("record_series = false", "record_series = false\nmin_window_periods = 128\n"
                                  "steps_per_mesh = 40")
    (tmp_path / "space.toml").write_text(spec_text, encoding="utf-8")
    spec = load_campaign(_file(tmp_path, f"[solver]\nsteps_per_mesh = {STEPS}\n", space="space.toml"))
    assert spec.solver == {"min_window_periods": 128, "steps_per_mesh": STEPS}
    ds = space_spec_of(spec, shipped_design("located"))
    assert ds.settings["solver"] == {"lyapunov": False, "record_series": False, "min_window_periods": 128,
                                     "steps_per_mesh": STEPS}
    bad = spec_text.replace("min_window_periods = 128", "min_window_periods = 0")
    (tmp_path / "space.toml").write_text(bad, encoding="utf-8")
    with pytest.raises(InputError, match=r"space settings\.solver\.min_window_periods = 0"):
        load_campaign(_file(tmp_path, "", space="space.toml"))


def test_the_command_names_only_what_differs():
    assert simulate_command("r/recommended.toml", "reynolds", {"steps_per_mesh": 48}) == \
        "webgear simulate --design r/recommended.toml"
    assert simulate_command("my run/recommended.toml", "short", {"steps_per_mesh": STEPS, "initial": "static"}) == \
        f"webgear simulate --design 'my run/recommended.toml' --bearing short --solver steps_per_mesh={STEPS} " \
        "--solver initial=static"


SOLVES: list[tuple[str, int, int]] = []   # filled by the solver_run fixture
"""(who, designs, steps per mesh) of every full-model batch the solver run made."""


@pytest.fixture(scope="module")
def solver_run(tmp_path_factory):
    """The shared test campaign (located, --quick, the shipped surrogate) at steps_per_mesh = 32,
    with every full-model batch of the pre-flight, the verification and the bearing effect recorded."""
    import webgear.optimize.preflight as pre
    import webgear.optimize.verify as ver
    spec = replace(load("located", quick=True), solver={"steps_per_mesh": STEPS})

    def spy(who, real):
        def run_full(designs, scenarios, *a, settings=None, **k):
            SOLVES.append((who, len(designs), settings.steps_per_mesh))
            return real(designs, scenarios, *a, settings=settings, **k)
        return run_full
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(pre, "run_full", spy("preflight", pre.run_full))
        mp.setattr(ver, "run_full", spy("verify", ver.run_full))
        return run_campaign(spec, out=tmp_path_factory.mktemp("solver") / "run", progress=False)


@pytest.mark.slow   # the solver run: a --quick campaign of its own, about a minute on 2 cores
def test_the_base_design_is_solved_once_before_the_search(solver_run):
    """The pre-flight is the first full-model batch (the base design alone); the baseline's verification
    reuses it and solves only the best catalogue material; every batch at the campaign's 32 steps."""
    assert SOLVES[0] == ("preflight", 1, STEPS)
    assert sum(who == "preflight" for who, _, _ in SOLVES) == 1
    base = json.loads((solver_run.run_dir / "baseline.json").read_text())
    assert base["best_material"] is not None and SOLVES[1] == ("verify", 1, STEPS)   # not 2: the base is reused
    assert {steps for _, _, steps in SOLVES} == {STEPS}
    # the baseline's base row is the pre-flight's run: ok at every band point
    with open(solver_run.run_dir / "verification" / "baseline.csv", newline="") as fh:
        rows = [r for r in csv.DictReader(fh) if r["candidate"] == "0"]
    assert [r["status"] for r in rows] == ["ok"] * 3


def test_a_base_design_that_does_not_solve_is_refused_before_any_work(tmp_path, capsys):
    """60 transient periods cannot verify the located design periodic (its runouts repeat after 850
    mesh periods): exit 2, one line naming the status, the scenario and the solver's message, and
    nothing left in the run folder."""
    path = _file(tmp_path, "[solver]\nmax_transient_periods = 60\n")
    out = tmp_path / "run"
    assert main(["campaign", "run", str(path), "--quick", "--out", str(out)]) == 2
    err = [line for line in capsys.readouterr().err.splitlines() if line.startswith("webgear: error")]
    assert len(err) == 1, err
    assert "campaign.base_design = 'located': does not solve ok on the full model (reynolds bearings, solver " \
           "settings max_transient_periods = 60): not_steady at gear_pair.errors.timing_error_m = -5e-06" in err[0]
    assert "(3 of 3 scenarios)" in err[0] and "[solver]" in err[0]
    assert not out.exists()


def _simulate(argv, capsys):
    capsys.readouterr()
    assert main(argv + ["--json"]) == 0
    return json.loads(capsys.readouterr().out)


@pytest.mark.slow   # the solver run: a --quick campaign of its own, about a minute on 2 cores
def test_every_stage_runs_at_the_campaigns_settings(solver_run, campaign_run, capsys):
    run, s = solver_run.run_dir, solver_run.summary
    assert solver_run.status == "complete"
    assert s["solver"] == {"steps_per_mesh": STEPS} and s["settings"]["steps_per_mesh"] == STEPS
    assert s["bearing"] == "reynolds"
    # the shipped surrogate still guides the search, and the run says its data were made at 48 steps
    manifest = json.loads((run / "manifest.json").read_text(encoding="utf-8"))
    assert manifest["stages"]["surrogate"]["info"]["solver_differs"] == {"steps_per_mesh": [48, STEPS]}
    # the verification of each round ran at the campaign's settings
    assert json.loads((run / "verification" / "r0.json").read_text())["settings"]["solver"]["steps_per_mesh"] == STEPS
    # the baseline (the pre-flight's run of the base design) at +5 um, the located design's own point, is
    # webgear simulate of the located design at --solver steps_per_mesh=32, not at the defaults
    ref = _simulate(["simulate", "--design", "located", "--no-lyapunov", "--solver", f"steps_per_mesh={STEPS}"], capsys)
    default = _simulate(["simulate", "--design", "located", "--no-lyapunov"], capsys)
    assert abs(ref["imbalance"] - default["imbalance"]) > 1e-5
    for folder, expected in ((run, ref), (campaign_run.run_dir, default)):
        with open(folder / "verification" / "baseline.csv", newline="") as fh:
            row = next(r for r in csv.DictReader(fh) if r["candidate"] == "0"
                       and float(r["scenario.gear_pair.errors.timing_error_m"]) == pytest.approx(5e-6))
        assert_allclose(float(row["verified.imbalance"]), expected["imbalance"], rtol=1e-6)
        assert_allclose([float(row["verified.dlc_1"]), float(row["verified.dlc_2"])], expected["dlc"], rtol=1e-6)


@pytest.mark.slow   # the solver run: a --quick campaign of its own, about a minute on 2 cores
def test_the_written_command_reproduces_the_verified_values(solver_run, capsys):
    run, s = solver_run.run_dir, solver_run.summary
    command = s["simulate_command"]
    assert f"--solver steps_per_mesh={STEPS}" in command
    assert f"verified values reproduced by: {command}" in (run / "recommended.toml").read_text(encoding="utf-8")
    argv = shlex.split(command)
    assert argv[:2] == ["webgear", "simulate"]
    out = _simulate(argv[1:], capsys)
    rec = s["recommended"]["verified"]
    for k in ("imbalance", "dlc", "lsc", "rms_acceleration_m_per_s2", "mean_mesh_force_N"):
        assert_allclose(out[k], rec[k], rtol=1e-6, err_msg=k)
    assert out["solver_settings"]["steps_per_mesh"] == STEPS
    # at the defaults the same file gives other values: the command is needed
    plain = _simulate(["simulate", "--design", str(run / "recommended.toml")], capsys)
    assert abs(plain["imbalance"] - rec["imbalance"]) > 1e-6


def test_a_default_campaign_writes_the_plain_command(campaign_run):
    s = campaign_run.summary
    assert s["solver"] == {} and s["bearing"] == "reynolds"
    assert s["simulate_command"] == shlex.join(["webgear", "simulate", "--design",
                                                str((campaign_run.run_dir / "recommended.toml").resolve())])


def test_the_command_reproduces_the_summarys_verified_dict_with_another_bearing(capsys):
    """What the summary's verified dicts are (``simulate_dict`` at the campaign's settings and
    bearing) is what the written command prints: the short-bearing closed forms at 32 steps."""
    from webgear.optimize.results import simulate_dict
    from webgear.optimize.solver import simulate_settings
    solver = {"steps_per_mesh": STEPS}
    verified = simulate_dict(shipped_design("located"), simulate_settings(solver), "short")
    argv = shlex.split(simulate_command("located", "short", solver))
    assert argv[2:] == ["--design", "located", "--bearing", "short", "--solver", f"steps_per_mesh={STEPS}"]
    out = _simulate(argv[1:], capsys)
    for k in ("imbalance", "dlc", "lsc", "rms_acceleration_m_per_s2", "status", "motion"):
        assert out[k] == verified[k], k
    reynolds = simulate_dict(shipped_design("located"), simulate_settings(solver))
    assert abs(reynolds["imbalance"] - verified["imbalance"]) > 1e-6   # the bearing matters: the command names it
