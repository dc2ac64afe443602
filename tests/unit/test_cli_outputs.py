"""Class: every output path (plots, CSVs, checkpoints, models, dataset folders, design files) is
checked before any work: a folder where a file goes (and the reverse), an existing output
without --force, a folder that cannot be written, two outputs on one path. The one rule for a
missing parent folder, for every command: it is created."""

from pathlib import Path

import pytest

from webgear.cli.common import Output, check_outputs
from webgear.cli.main import main

UNWRITABLE = Path("/proc/webgear-no-such-dir")  # /proc refuses new files, even to root

# (argv before the path, flag): each command's file outputs; none of them gets to its work
FILE_OUTPUTS = [
    (["mesh", "--plot"], "--plot"),
    (["bearing", "sweep", "--plot"], "--plot"),
    (["bearing", "sweep", "--csv"], "--csv"),
    (["simulate", "--plot"], "--plot"),
    (["sweep", "--param", "speed_rpm", "--values", "1000", "--csv"], "--csv"),
    (["sweep", "--param", "speed_rpm", "--values", "1000", "--plot"], "--plot"),
    (["train", "bearing", "--data", "nowhere", "--out"], "--out"),
    (["design", "init"], "out"),
]


def _refused(capsys, argv, flag, expect):
    assert main([str(a) for a in argv]) == 2
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and flag in lines[0] and expect in lines[0] and "Traceback" not in err, err


@pytest.mark.parametrize("argv,flag", FILE_OUTPUTS, ids=lambda a: " ".join(a) if isinstance(a, list) else a)
def test_output_is_a_folder(capsys, tmp_path, argv, flag):
    _refused(capsys, argv + [tmp_path], flag, "is a folder; give a file path")


@pytest.mark.parametrize("argv,flag", FILE_OUTPUTS, ids=lambda a: " ".join(a) if isinstance(a, list) else a)
def test_output_exists_without_force(capsys, tmp_path, argv, flag):
    f = tmp_path / "there.out"
    f.write_text("keep me")
    _refused(capsys, argv + [f], flag, "exists already; pass --force to replace it")
    assert f.read_text() == "keep me"


@pytest.mark.parametrize("argv,flag", FILE_OUTPUTS, ids=lambda a: " ".join(a) if isinstance(a, list) else a)
def test_output_folder_not_writable(capsys, argv, flag):
    _refused(capsys, argv + [UNWRITABLE / "x.png"], flag, "cannot be written")


@pytest.mark.parametrize("argv,flag", [
    (["dataset", "generate", "--in-process", "datasets/specs/bearing_ocvirk_demo.toml", "--out"], "--out"),
    (["sweep", "--param", "speed_rpm", "--values", "1000", "--checkpoint"], "--checkpoint"),
])
def test_folder_outputs(capsys, tmp_path, argv, flag):
    f = tmp_path / "file"
    f.write_text("x")
    _refused(capsys, argv + [f], flag, "is a file; give a folder path")
    _refused(capsys, argv + [UNWRITABLE / "d"], flag, "cannot be written")


def test_dataset_folder_not_empty_needs_force_or_resume(capsys, tmp_path):
    (tmp_path / "old").write_text("x")
    _refused(capsys, ["dataset", "generate", "--in-process", "datasets/specs/bearing_ocvirk_demo.toml", "--out",
                      tmp_path], "--out", "pass --force")


def test_two_outputs_on_one_path(capsys, tmp_path):
    p = tmp_path / "same"
    _refused(capsys, ["bearing", "sweep", "--csv", p, "--plot", p], "--plot", "is also the --csv output")


def test_missing_parent_is_created(capsys, tmp_path):
    out = tmp_path / "new" / "deeper" / "gear.toml"
    assert main(["design", "init", str(out)]) == 0
    assert out.is_file()
    check_outputs(False, ("--plot", tmp_path / "a" / "b" / "c.png"), Output("--out", tmp_path / "x" / "y", folder=True))


@pytest.mark.parametrize("argv", [["mesh", "--positions", "16", "--plot"],
                                  ["bearing", "sweep", "--load-N", "2000", "--points", "3", "--plot"]],
                         ids=lambda a: a[0])
def test_a_figure_is_drawn_into_a_missing_folder(capsys, tmp_path, argv):
    out = tmp_path / "new" / "deeper" / "figure.png"
    assert main([*argv, str(out)]) == 0, capsys.readouterr().err
    assert out.is_file() and out.stat().st_size > 0


def test_force_and_deprecated_overwrite(capsys, tmp_path):
    out = tmp_path / "g.toml"
    assert main(["design", "init", str(out)]) == 0
    assert main(["design", "init", str(out), "--force"]) == 0
    capsys.readouterr()
    assert main(["design", "init", str(out), "--overwrite"]) == 0
    assert "--overwrite is deprecated; use --force" in capsys.readouterr().err


def test_every_command_uses_force_not_overwrite():
    """One name for one meaning: no command documents --overwrite."""
    import argparse

    from webgear.cli.main import build_parser

    def walk(p):
        for a in p._actions:
            if isinstance(a, argparse._SubParsersAction):
                for sp in a.choices.values():
                    yield from walk(sp)
            else:
                yield p, a
    for p, a in walk(build_parser()):
        if "--overwrite" in a.option_strings:
            assert a.help == argparse.SUPPRESS and a.dest == "force", p.prog
