"""``--solver KEY=VALUE``: any SolverSettings field from the command line, for simulate and sweep
alike (a campaign's settings can then be given to the commands that check its designs)."""

import json

import pytest

from webgear.cli.main import main

CHEAP = ["--mesh", "constant", "--bearing", "short"]
COMMANDS = {"simulate": ["simulate", *CHEAP], "sweep": ["sweep", *CHEAP, "--param", "speed_rpm", "--values", "8000"]}


@pytest.mark.parametrize("command", COMMANDS)
def test_the_settings_reach_the_solve(capsys, command):
    argv = COMMANDS[command] + ["--solver", "min_transient_periods=10", "--solver", "max_transient_periods=60",
                                "--solver", "lyapunov=false", "--solver", "steady_tol=5e-4", "--json"]
    code = main(argv)
    out = json.loads(capsys.readouterr().out)
    assert code in (0, 1)
    st = out["solver_settings"]
    assert (st["min_transient_periods"], st["max_transient_periods"], st["lyapunov"], st["steady_tol"]) == \
        (10, 60, False, 5e-4)
    first = out if command == "simulate" else out["rows"][0]
    assert first["transient_periods"] <= 60 and first["lyapunov_per_s"] is None


@pytest.mark.parametrize("command", COMMANDS)
@pytest.mark.parametrize("items, expect", [
    (["max_transient_periods=x"], "--solver max_transient_periods"),
    (["no_such_setting=1"], "--solver no_such_setting"),
    (["steps_per_mesh=4"], "--solver steps_per_mesh"),
    (["oops"], "must be KEY=VALUE"),
    (["lyapunov=true", "lyapunov=false"], "given twice"),
], ids=["bad value", "unknown key", "out of range", "no value", "twice"])
def test_a_bad_setting_is_one_line_naming_it(capsys, command, items, expect):
    argv = COMMANDS[command] + [a for item in items for a in ("--solver", item)]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and expect in err[0] and err[0].startswith("webgear: error: --solver"), err


@pytest.mark.parametrize("command", COMMANDS)
def test_a_setting_given_by_its_own_flag_too_is_refused(capsys, command):
    assert main(COMMANDS[command] + ["--steps", "48", "--solver", "steps_per_mesh=40"]) == 2
    assert "contradicts --steps" in capsys.readouterr().err
    assert main(COMMANDS[command] + ["--no-lyapunov", "--solver", "lyapunov=false"]) == 2
    assert "contradicts --no-lyapunov" in capsys.readouterr().err


def test_the_harmonic_balance_takes_no_solver_setting(capsys):
    assert main(["simulate", "--harmonic", "--solver", "lyapunov=false"]) == 2
    assert "--harmonic" in capsys.readouterr().err
