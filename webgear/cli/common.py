"""Helpers shared by the command modules: output, tables, design loading, option checks and
the checks of every output path before any work starts."""

from __future__ import annotations

import argparse
import difflib
import json
import math
import os
import re
import sys
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable, Iterator

import numpy as np

from webgear.physics.design import Design, load_design, shipped_designs
from webgear.physics.errors import InputError, Problem
from webgear.physics.fileio import output_problem

_UNITS = (  # key suffix -> printed unit, longest first
    ("_Nms_per_rad", "N m s/rad"), ("_Nm_per_rad", "N m/rad"), ("_Ns_per_m", "N s/m"), ("_N_per_m", "N/m"),
    ("_m_per_N", "m/N"), ("_m_per_s2", "m/s^2"), ("_rad_per_s", "rad/s"), ("_per_s", "1/s"),
    ("_kg_per_m3", "kg/m^3"), ("_kgm2", "kg m^2"), ("_Pa_s", "Pa s"), ("_Nm", "N m"), ("_Hz", "Hz"),
    ("_rpm", "rpm"), ("_deg", "deg"), ("_kW", "kW"), ("_Pa", "Pa"), ("_kg", "kg"), ("_N", "N"), ("_m", "m"),
    ("_s", "s"),
)


def unit_of(key: str) -> str:
    """The unit of a key by its suffix (``_m``, ``_N_per_m``, ...), or "-" when it has none."""
    for suffix, unit in _UNITS:
        if key.endswith(suffix):
            return unit
    return "-"


def to_jsonable(obj: Any) -> Any:
    """Plain JSON types; NaN/inf become null (never a silent number)."""
    if isinstance(obj, dict):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return to_jsonable(obj.tolist())
    if isinstance(obj, (np.floating, float)):
        v = float(obj)
        return v if math.isfinite(v) else None
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    return obj


IMBALANCE = "imbalance (fraction)"
"""The header of an imbalance column. Every output gives the imbalance |DLC_1 - DLC_2| / mean DLC
as a fraction (0.0093, not 0.93 %): the unit the datasets, the campaign files (objective values,
limits) and every JSON key ``imbalance`` use, so a number read on the screen can be written into
a campaign file as it is."""


def imbalance_text(value: Any) -> str:
    """An imbalance in running text: the fraction and its unit, e.g. "0.00934 (fraction)"."""
    return "-" if value is None else f"{value:.4g} (fraction)"


def lyapunov_text(value: Any) -> str:
    """The Lyapunov exponent in running text: 4 significant digits with its unit, or "not computed"
    (``--no-lyapunov``; null in the JSON)."""
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "not computed"
    return f"{value:.4g} 1/s"


def wrote(path: Any, what: str) -> None:
    """Say that a command wrote an output: one line per file (or folder) on stderr, the same in
    every command and with --json too (stdout stays the command's answer)."""
    print(f"webgear: wrote {path} ({what})", file=sys.stderr)


def without_series(obj: Any) -> Any:
    """``obj`` without the whole-array keys of a full-model result (``LARGE_KEYS``: time series,
    spectrum, Poincare samples), at any depth: what a summary on stdout leaves to the files."""
    from webgear.physics.dynamics.response import LARGE_KEYS
    if isinstance(obj, dict):
        return {k: without_series(v) for k, v in obj.items() if k not in LARGE_KEYS}
    if isinstance(obj, (list, tuple)):
        return [without_series(v) for v in obj]
    return obj


def emit_json(obj: Any) -> None:
    """Print ``obj`` as JSON on stdout (numpy values as plain numbers, non-finite as null)."""
    json.dump(to_jsonable(obj), sys.stdout, indent=2)
    sys.stdout.write("\n")


def fmt(value: Any) -> str:
    """A table cell: floats with 6 significant digits, integers as they are, booleans as true/false, None as "-"."""
    if isinstance(value, bool) or value is None:
        return str(value).lower() if isinstance(value, bool) else "-"
    if isinstance(value, (int, np.integer)):
        return str(value)
    if isinstance(value, (float, np.floating)):
        return f"{value:.6g}"
    return str(value)


def print_tree(data: dict[str, Any], title: str = "", indent: int = 0) -> None:
    """A nested dict as aligned 'key  value  unit' rows under section headings."""
    if title:
        print(("  " * indent) + title)
    rows = [(k, v) for k, v in data.items() if not isinstance(v, dict)]
    width = max((len(k) for k, _ in rows), default=0)
    for k, v in rows:
        print(f"{'  ' * (indent + 1)}{k:<{width}}  {fmt(v):>14}  {'' if isinstance(v, (str, bool)) else unit_of(k)}")
    for k, v in data.items():
        if isinstance(v, dict):
            print_tree(v, f"[{k}]", indent + 1)


def print_table(headers: list[str], rows: Iterable[Iterable[Any]]) -> None:
    """Print rows under a header as aligned columns."""
    rows = [[fmt(c) for c in r] for r in rows]
    widths = [max(len(h), *(len(r[i]) for r in rows)) if rows else len(h) for i, h in enumerate(headers)]
    print("  ".join(h.ljust(w) for h, w in zip(headers, widths)))
    print("  ".join("-" * w for w in widths))
    for r in rows:
        print("  ".join(c.rjust(w) if i else c.ljust(w) for i, (c, w) in enumerate(zip(r, widths))))


def add_design_arg(p: argparse.ArgumentParser, positional: bool = False) -> None:
    """``--design FILE|NAME`` (and, for ``design show``/``check``, the same as a positional),
    plus ``--set KEY=VALUE`` overrides. NAME is a design shipped in ``webgear/physics/data``."""
    names = ", ".join(shipped_designs())
    text = f"design TOML file, or the name of a shipped design ({names}; default reference)"
    if positional:
        p.add_argument("design_pos", nargs="?", metavar="DESIGN", help=text + "; same as --design")
    p.add_argument("--design", metavar="FILE|NAME", help=text)
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="override a design value, e.g. --set ring.material=spring_steel; a key of an optional "
                        "section adds it, e.g. --set bearing.pinion_axial.stiffness_N_per_m=1e9 (repeatable)")


def parse_value(text: str) -> Any:
    """A ``--set``/``--solver`` value as its TOML value (1e-3, true, \"peek\"), else the text itself."""
    import tomllib
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def design_from_args(args: argparse.Namespace) -> Design:
    """The design of ``--design`` (or the positional) with every ``--set`` applied."""
    pos, opt = getattr(args, "design_pos", None), args.design
    if pos is not None and opt is not None and pos != opt:
        raise InputError(Problem("--design", opt, f"contradicts the positional design {pos!r}: give the design once"))
    args.design = opt or pos or "reference"
    names = shipped_designs()
    with flags_named({"design": "--design", "file": "--design"}):
        try:
            d = load_design(args.design)
        except InputError as err:
            if all(p.field == "design" for p in err.problems) and not Path(args.design).exists():
                near = difflib.get_close_matches(args.design, names, n=1)
                if near:
                    raise type(err)([Problem(p.field, p.value, p.allowed, hint=f"did you mean '{near[0]}'?")
                                     for p in err.problems], err.context) from None
            raise
    changes = {}
    for item in getattr(args, "set", []) or []:
        if "=" not in item:
            raise InputError(Problem("--set", item, "must be KEY=VALUE, e.g. ring.thickness_m=0.004"))
        key, value = item.split("=", 1)
        if key.strip() in changes:
            raise InputError(Problem("--set", item, f"sets {key.strip()} a second time; give each key once"))
        changes[key.strip()] = parse_value(value.strip())
    return updated_by("--set", d, changes)


def updated_by(flag: str, design: Design, changes: dict[str, Any]) -> Design:
    """``design.updated(changes)`` whose problems say which option asked for the change."""
    if not changes:
        return design
    try:
        return design.updated(changes)
    except InputError as err:
        raise type(err)(err.problems, context=flag) from None


@contextmanager
def flags_named(names: dict[str, str]) -> Iterator[None]:
    """Within the block, an ``InputError`` whose problem names a library argument (``positions``)
    names the command's flag (``--positions``) instead: messages name what the user typed."""
    try:
        yield
    except InputError as err:
        if not any(p.field in names for p in err.problems):
            raise
        raise type(err)([Problem(names.get(p.field, p.field), p.value, p.allowed, p.unit, p.hint)
                         for p in err.problems], err.context) from None


# --- options ------------------------------------------------------------------------------

_NUMBER = r"-?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?"
_NEGATIVE_NUMBERS = re.compile(rf"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?(,{_NUMBER})*$")
"""A negative number (``-5``, ``-1e-5``, ``-.5``) or a comma list starting with one (``-5,1000``)."""


class Parser(argparse.ArgumentParser):
    """The parser of every webgear command and subcommand (``add_subparsers`` makes its
    subparsers of the parser's own class):

    * no abbreviations: ``--speed 5`` is an unknown option, never ``--speed-rpm 5``;
    * a value after an option may be a negative number, with an exponent or a comma list
      (``--film-m -1e-5``, ``--values -5,1000``), not only ``-5`` and ``-0.5``;
    * a one-line error (the usage is one ``--help`` away)."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs["allow_abbrev"] = False
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = _NEGATIVE_NUMBERS

    def error(self, message: str):  # noqa: D401 (argparse API)
        """argparse's own complaint (an unknown or malformed option): one line with a pointer to
        ``--help``, exit 2."""
        self.exit(2, f"{self.prog}: error: {message} (see '{self.prog} --help')\n")


class _Deprecated(argparse.Action):
    """A hidden old spelling of a flag: works, and says once which flag to use."""

    def __call__(self, parser, namespace, values, option_string=None):  # noqa: D401 (argparse API)
        print(f"webgear: note: {option_string} is deprecated; use {self.metavar}", file=sys.stderr)
        setattr(namespace, self.dest, True)


def add_force_arg(p: argparse.ArgumentParser, what: str = "existing output files") -> None:
    """``--force``: the one flag, on every command, that lets an output replace what is there
    (``--overwrite`` is kept as a hidden deprecated spelling)."""
    p.add_argument("--force", action="store_true", help=f"replace {what}")
    p.add_argument("--overwrite", dest="force", nargs=0, action=_Deprecated, metavar="--force",
                   help=argparse.SUPPRESS)


class Refusals:
    """Collects what is wrong with a command's options, to refuse them together before any work."""

    def __init__(self) -> None:
        self.problems: list[Problem] = []

    def add(self, flag: str, value: Any, allowed: str, unit: str = "") -> None:
        """Record one problem."""
        self.problems.append(Problem(flag, value, allowed, unit))

    def number(self, flag: str, value: Any, lo: float | None = None, hi: float | None = None,
               lo_open: bool = False, unit: str = "") -> None:
        """A finite number (None: not given, fine) in [lo, hi] ((lo, hi] with ``lo_open``)."""
        if value is None:
            return
        low = "" if lo is None else (f"> {lo:g}" if lo_open else f">= {lo:g}")
        high = "" if hi is None else f"<= {hi:g}"
        rule = " and ".join(x for x in (low, high) if x)
        ok = math.isfinite(value) and (lo is None or (value > lo if lo_open else value >= lo)) \
            and (hi is None or value <= hi)
        if not ok:
            self.add(flag, value, f"must be a finite number{' ' + rule if rule else ''}", unit)

    def integer(self, flag: str, value: Any, lo: int, hi: int | None = None, why: str = "") -> None:
        """An integer in [lo, hi]; ``why``: the reason for ``hi`` (what that many costs)."""
        if value is not None and not (lo <= value and (hi is None or value <= hi)):
            self.add(flag, value, f"must be an integer >= {lo}" + (f" and <= {hi}" if hi is not None else "")
                     + (f" ({why})" if why else ""))

    def needs(self, flag: str, given: bool, other: str, why: str = "", value: Any = "given") -> None:
        """``flag`` (given) means something only together with ``other``."""
        if given:
            self.add(flag, value, f"has an effect only with {other}{'; ' + why if why else ''}")

    def conflict(self, a: str, b: str, given: bool, why: str = "", value: Any = "given") -> None:
        """``a`` and ``b`` both given, and they cannot both hold."""
        if given:
            self.add(a, value, f"contradicts {b}: give one{'; ' + why if why else ''}")

    def done(self) -> None:
        """Raise the collected problems, if any, as one ``InputError``."""
        if self.problems:
            raise InputError(self.problems)


def warn(line: str) -> None:
    """One ``webgear: warning:`` line on stderr (the output itself is unchanged)."""
    print(f"webgear: warning: {line}", file=sys.stderr, flush=True)


def suggest(name: str, options: Iterable[str]) -> str:
    """'did you mean ...?' for a misspelt name, or the list of valid names."""
    opts = sorted(options)
    near = difflib.get_close_matches(name, opts, n=1, cutoff=0.6)
    return f"did you mean '{near[0]}'?" if near else "valid: " + ", ".join(opts)


# --- outputs ------------------------------------------------------------------------------

@dataclass(frozen=True)
class Output:
    """An output a command will write: its flag, path (None: option not given) and kind.
    ``folder``: a directory of files (dataset, checkpoints); ``reuse``: an existing folder is
    continued, not replaced (checkpoints, ``--resume``), so it is not refused without --force."""

    flag: str
    path: str | os.PathLike[str] | None
    folder: bool = False
    reuse: bool = False


def check_outputs(force: bool, *outputs: Output | tuple[str, Any]) -> None:
    """Refuse, before any work, every output that could not be written at the end: a path that
    is a folder (for a file) or a file (for a folder), an existing output without ``--force``,
    two outputs on one path, and a folder that cannot be written (read-only, not a folder).

    The rule for a missing parent folder, the same for every command: it is created (with its
    parents) when the output is written, so it is accepted here if the nearest existing
    ancestor is a folder this process can write in."""
    problems: list[Problem] = []
    seen: dict[Path, str] = {}
    for o in outputs:
        o = o if isinstance(o, Output) else Output(*o)
        if o.path is None or str(o.path) == "":
            continue
        p = Path(o.path)
        key = p.resolve()
        if key in seen:
            problems.append(Problem(o.flag, str(p), f"is also the {seen[key]} output; give each output its own path"))
            continue
        seen[key] = o.flag
        problem = _output_problem(o, p, force)
        if problem:
            problems.append(Problem(o.flag, str(p), problem))
    if problems:
        raise InputError(problems)


def _output_problem(o: Output, p: Path, force: bool) -> str | None:
    return output_problem(p, folder=o.folder, force=force, reuse=o.reuse)


def load_model(flag: str, path: str) -> Any:
    """A bearing surrogate from a model file (or ``bundled``); a missing, corrupt or foreign
    file is one problem naming ``flag``."""
    from webgear.surrogates.bearing import BearingSurrogate
    with flags_named({"model": flag}):
        sur = BearingSurrogate.load(path)
    missed = (getattr(sur.model, "train_info_", None) or {}).get("missed_targets")
    if missed:
        warn(f"model {path} did not meet its accuracy targets in training: {', '.join(missed)} (webgear train "
             "bearing's report)")
    return sur
