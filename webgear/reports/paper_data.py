"""The demo's CSVs read back for the paper report (``read_csv``). Which CSVs there are and what
makes each (``DEMO_SWEEPS``, ``make_csv``) is ``webgear.physics.studies``: this module reads,
it computes nothing."""

from __future__ import annotations

import csv
import io
import math
from pathlib import Path
from typing import Any

from webgear.physics.errors import InputError, Problem


def _number(text: str) -> Any:
    if text == "":
        return math.nan
    try:
        return float(text)
    except ValueError:
        return text


def read_csv(path: str | Path) -> dict[str, list[Any]]:
    """A demo CSV as columns: numbers as floats (empty and "nan" as NaN), words as strings."""
    from webgear.physics.fileio import read_text
    fix = f"delete it and run 'webgear report paper --run-missing' to make it again ({Path(path).stem})"
    rows = list(csv.DictReader(io.StringIO(read_text(path, "csv", fix), newline="")))
    if not rows:
        raise InputError(Problem("csv", str(path), "must hold at least one row"))
    if any(None in r or any(v is None for v in r.values()) for r in rows):   # a cut line, or one too long
        raise InputError(Problem("csv", str(path), f"is damaged: a row with another number of fields; {fix}"))
    return {k: [_number(r[k]) for r in rows] for k in rows[0]}
