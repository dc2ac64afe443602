"""Class: files that are not UTF-8 TOML (binary garbage, latin-1) or not a model (a corrupt .pt),
in every command that reads one: exit 2, one line naming the option, the file and what is
wrong, no traceback."""

import pytest

from webgear.cli.main import main

SPEC = "datasets/specs/bearing_ocvirk_demo.toml"


@pytest.fixture
def bad_files(tmp_path):
    binary = tmp_path / "binary.toml"
    binary.write_bytes(b"\x00\xff\xfe\x89PNG\r\n\x1a\n" + bytes(range(256)))
    latin = tmp_path / "latin1.toml"
    latin.write_bytes('[meta]\nname = "Zahnrad Gr\xf6\xdfe"\n'.encode("latin-1"))
    model = tmp_path / "corrupt.pt"
    model.write_bytes(b"PK\x03\x04 this is no torch checkpoint" * 50)
    return {"binary": binary, "latin1": latin, "model": model}


def _one_line(capsys, argv, flag, path):
    assert main([str(a) for a in argv]) == 2
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert flag in lines[0] and str(path) in lines[0] and "Traceback" not in err
    return lines[0]


# every command that reads a design, with the design given as --design FILE
DESIGN_COMMANDS = [
    ["design", "show", "--design"], ["design", "check", "--design"], ["design", "show"], ["design", "check"],
    ["ring", "compare", "--design"], ["mesh", "--design"], ["bearing", "solve", "--load-N", "1000", "--design"],
    ["bearing", "sweep", "--design"], ["bearing", "thrust", "--design"], ["simulate", "--design"],
    ["sweep", "--param", "speed_rpm", "--values", "1000", "--design"],
]


@pytest.mark.parametrize("kind", ["binary", "latin1"])
@pytest.mark.parametrize("cmd", DESIGN_COMMANDS, ids=lambda c: " ".join(c))
def test_design_file_not_utf8(capsys, bad_files, cmd, kind, tmp_path):
    path = bad_files[kind]
    line = _one_line(capsys, cmd + [path], "--design", path)
    assert "not UTF-8" in line


def test_design_init_from_a_bad_design(capsys, bad_files, tmp_path):
    line = _one_line(capsys, ["design", "init", tmp_path / "new.toml", "--design", bad_files["latin1"]], "--design",
                     bad_files["latin1"])
    assert "not UTF-8" in line and not (tmp_path / "new.toml").exists()


@pytest.mark.parametrize("kind", ["binary", "latin1"])
@pytest.mark.parametrize("cmd,flag", [(["dataset", "check"], "spec"), (["dataset", "generate", "--in-process"], "spec"),
                                      (["materials", "--file"], "--file")])
def test_spec_and_material_files_not_utf8(capsys, bad_files, cmd, flag, kind):
    line = _one_line(capsys, cmd + [bad_files[kind]], flag, bad_files[kind])
    assert "not UTF-8" in line


def test_toml_syntax_error_is_one_line(capsys, tmp_path):
    bad = tmp_path / "syntax.toml"
    bad.write_text("[meta\nname = 1\n", encoding="utf-8")
    line = _one_line(capsys, ["design", "check", bad], "--design", bad)
    assert "not valid TOML" in line


@pytest.mark.parametrize("cmd,flag", [
    (["bearing", "coefficients", "--ld", "0.5", "--eccentricity", "0.5", "--model"], "--model"),
    (["simulate", "--bearing-model"], "--bearing-model"),
])
def test_corrupt_model_file(capsys, bad_files, cmd, flag):
    line = _one_line(capsys, cmd + [bad_files["model"]], flag, bad_files["model"])
    assert "not a webgear model file" in line


def test_loader_is_shared(bad_files):
    """Designs, specs and materials (and later campaigns) read TOML through one loader."""
    from webgear.physics.errors import InputError
    from webgear.physics.tomlio import read_toml
    with pytest.raises(InputError, match="not UTF-8"):
        read_toml(bad_files["binary"])
