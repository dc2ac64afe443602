"""Option parsing of every command: no abbreviations (``--speed`` is not ``--speed-rpm``) and
negative numbers, with exponents and comma lists, taken as values after an option."""

import argparse

import pytest

from webgear.cli.main import build_parser, main

PARSER = build_parser()


def _leaves(parser, path=()):
    """(command words, parser) of every parser in the tree."""
    yield path, parser
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                yield from _leaves(sub, path + (name,))


LEAVES = {" ".join(p) or "webgear": parser for p, parser in _leaves(PARSER)}
COMMANDS = sorted(k for k, p in LEAVES.items() if not any(isinstance(a, argparse._SubParsersAction) for a in p._actions))


def _long_options(parser):
    return [(s, a) for a in parser._actions for s in a.option_strings
            if s.startswith("--") and s not in ("--help", "--version") and a.help != argparse.SUPPRESS]


def test_the_tree_is_complete():
    assert {"simulate", "sweep", "mesh", "bearing thrust", "train response", "campaign run", "predict"} <= set(COMMANDS)


@pytest.mark.parametrize("command", sorted(LEAVES))
def test_no_parser_allows_abbreviations(command):
    assert LEAVES[command].allow_abbrev is False


@pytest.mark.parametrize("command", COMMANDS)
def test_every_long_option_must_be_written_in_full(command):
    """Each long option cut short by one letter or more is an unknown option of that command."""
    parser = LEAVES[command]
    names = {s for s, _ in _long_options(parser)}
    for opt, _ in _long_options(parser):
        for cut in {opt[:-1], opt[: max(3, len(opt) // 2)]}:
            if cut in names or len(cut) < 3:
                continue
            assert parser._parse_optional(cut) is None or parser._parse_optional(cut)[0] is None, (command, cut)


@pytest.mark.parametrize("argv", [["simulate", "--speed", "5"], ["simulate", "--mat", "peek", "--pow", "50"],
                                  ["mesh", "--pos", "8"]])
def test_abbreviation_is_an_unknown_option(capsys, argv):
    with pytest.raises(SystemExit) as ex:
        PARSER.parse_args(argv)
    assert ex.value.code == 2
    err = capsys.readouterr().err
    assert "unrecognized arguments" in err and argv[1] in err


NEGATIVE = {float: ["-5", "-0.5", "-.5", "-1e-5", "-1.5E+3"], int: ["-5"], None: ["-5,1000", "-1e-5,2e3", "-5"]}


@pytest.mark.parametrize("command", COMMANDS)
def test_negative_numbers_are_values(command):
    """After every option that takes a value, a negative number (with an exponent, or a comma
    list) is that value, never read as an option."""
    parser = LEAVES[command]
    checked = 0
    for opt, action in _long_options(parser):
        if action.nargs == 0 or action.choices is not None:
            continue
        for text in NEGATIVE.get(action.type, NEGATIVE[None] if action.type in (None, str) else []):
            assert parser._parse_optional(text) is None, (command, opt, text)
            checked += 1
    if any(a.nargs != 0 and a.choices is None for _, a in _long_options(parser)):
        assert checked


def test_negative_values_reach_the_command_checks(capsys):
    """``--film-m -1e-5`` is refused by the command for its value, not by the parser."""
    assert main(["bearing", "thrust", "--film-m", "-1e-5"]) == 2
    err = capsys.readouterr().err
    assert "expected one argument" not in err and "--film-m = -1e-05 m: must be" in err
    args = PARSER.parse_args(["sweep", "--param", "speed_rpm", "--values", "-5,1000"])
    assert args.values == "-5,1000"
    args = PARSER.parse_args(["bearing", "sweep", "--load-angle-deg", "-1.5e1"])
    assert args.load_angle_deg == -15.0
