"""The paper report's inputs: the demo's CSVs, read, and what was missing (computing them is
``webgear.physics.studies``'s: ``make demo`` or ``webgear report paper --run-missing``)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from webgear.physics.studies import DEMO_SWEEPS

from .paper_data import read_csv
from .paper_figures import Cols


@dataclass
class Inputs:
    """Where the CSVs come from, and what was missing."""

    demo_dir: Path
    missing: list[str] = field(default_factory=list)

    def get(self, name: str) -> Cols | None:
        """Columns of demo/NAME.csv; None if absent."""
        path = self.demo_dir / f"{name}.csv"
        if not path.is_file():
            self.missing.append(name)
            return None
        return read_csv(path)


def missing_paragraph(names: list[str]) -> str:
    """The paragraph that stands in for missing demo CSVs: which are missing and the commands that write
    them."""
    cmds = "; ".join(DEMO_SWEEPS[n].command for n in names)
    what = ", ".join(f"demo/{n}.csv" for n in names)
    return (f"Not shown: {what} {'is' if len(names) == 1 else 'are'} missing. `make demo` writes "
            f"{'it' if len(names) == 1 else 'them'}, or run: {cmds} (or build this report with "
            "'webgear report paper --run-missing').")
