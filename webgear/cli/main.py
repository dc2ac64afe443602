"""Entry point of the ``webgear`` command.

Only ``sys`` and ``signal`` are imported at module level: everything else (the command modules import numpy,
scipy and numba, seconds of start-up) is imported inside ``main``, so that a Ctrl-C at any
moment after the interpreter starts ends with one line and exit code 130, not a traceback.
"""

from __future__ import annotations

import signal
import sys

_DESCRIPTION = """\
webgear: dynamics, surrogates and design search for split-torque herringbone gears with
elastic webs. Every command takes --help; most take --json for machine-readable output.
Designs are TOML files or the name of a shipped design ('reference'; see 'webgear design init').
Outputs: an existing file or folder is replaced only with --force; a missing parent folder is
created."""


def build_parser():
    """The parser of every webgear command (no abbreviations; negative numbers as values)."""
    import argparse
    import importlib
    import pkgutil

    import webgear.cli as cli_pkg
    from webgear.cli.common import Parser
    from webgear.physics import __version__

    parser = Parser(prog="webgear", description=_DESCRIPTION, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"webgear {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for info in sorted(pkgutil.iter_modules(cli_pkg.__path__), key=lambda m: m.name):
        if info.name in ("main", "common") or info.name.startswith("_"):
            continue
        module = importlib.import_module(f"webgear.cli.{info.name}")
        if hasattr(module, "register"):
            module.register(sub)
    return parser


def _run(argv: list[str] | None) -> int:
    from webgear.physics.errors import WebgearError
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except WebgearError as err:
        lines = str(err).splitlines()
        print(f"webgear: error: {lines[0]}", file=sys.stderr)
        for line in lines[1:]:
            print(f"webgear: error: {line.strip()}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # output piped into head & co.
        sys.stderr.close()
        return 0


class Interrupted(KeyboardInterrupt):
    """Ctrl-C, raised by our own SIGINT handler. A subclass, so every ``except KeyboardInterrupt``
    (tqdm, concurrent.futures, the dataset store's clean-up) still sees it, but not the exact
    built-in type: CPython marks a process whose bare KeyboardInterrupt escaped any embedded
    evaluation (as during a worker pool's start-up) to exit by SIGINT after our one-line message,
    whatever exit code ``main`` returned."""


def _on_sigint(signum, frame):
    raise Interrupted()


def main(argv: list[str] | None = None) -> int:
    """Run the command of ``argv`` (default: the process's); return its exit code (2 for a user's mistake, one
    line per problem)."""
    try:
        previous = signal.getsignal(signal.SIGINT)
        ours = previous is signal.default_int_handler  # leave an ignored SIGINT (nohup, &) ignored
        if ours:
            signal.signal(signal.SIGINT, _on_sigint)
        try:
            return _run(argv)
        finally:
            if ours:
                signal.signal(signal.SIGINT, previous)
    except KeyboardInterrupt:
        print("webgear: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
