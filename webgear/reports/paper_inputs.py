"""The paper report's inputs: the demo's CSVs, read (or computed when asked) and what was missing."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from .paper_data import DEMO_SWEEPS, make_csv, read_csv
from .paper_figures import Cols


@dataclass
class Inputs:
    """Where the CSVs come from, and what was missing or computed on the way."""

    demo_dir: Path
    run_missing: bool = False
    missing: list[str] = field(default_factory=list)
    computed: list[str] = field(default_factory=list)

    def get(self, name: str) -> Cols | None:
        """Columns of demo/NAME.csv; computed first when missing and ``run_missing``; None if absent."""
        path = self.demo_dir / f"{name}.csv"
        if not path.is_file() and self.run_missing:
            make_csv(DEMO_SWEEPS[name], self.demo_dir)
            self.computed.append(name)
        if not path.is_file():
            self.missing.append(name)
            return None
        return read_csv(path)


def missing_paragraph(names: list[str]) -> str:
    cmds = "; ".join(DEMO_SWEEPS[n].command for n in names)
    what = ", ".join(f"demo/{n}.csv" for n in names)
    return (f"Not shown: {what} {'is' if len(names) == 1 else 'are'} missing. `make demo` writes "
            f"{'it' if len(names) == 1 else 'them'}, or run: {cmds} (or build this report with run_missing=True).")
