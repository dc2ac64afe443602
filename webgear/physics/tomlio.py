"""Reading and writing the TOML webgear uses (tables, numbers, strings, booleans, arrays).

Reading is ``tomllib`` (standard library); writing is ``tomli_w``, which quotes every key that
is not a bare TOML key (a user material ``gummi_ö``), so a written file always reads back to
the same dict. Floats are written as ``repr`` and read back bit-identically; NaN and infinity
are refused (no design value may be non-finite).

Writing files atomically is ``webgear.physics.fileio``'s job.
"""

from __future__ import annotations

import math
import os
import tomllib
from pathlib import Path
from typing import Any

import tomli_w

from .errors import InputError, Problem
__all__ = ["read_toml", "dumps"]


def read_toml(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Parse a TOML file; a missing file or a syntax error is an ``InputError``."""
    p = Path(path)
    if not p.is_file():
        raise InputError(Problem("file", str(p), "must be an existing TOML file"))
    try:
        return tomllib.loads(p.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as err:
        raise InputError(Problem("file", str(p), f"is not valid TOML: {err}")) from None
    except UnicodeDecodeError as err:  # binary data, or text saved in another encoding (latin-1, UTF-16)
        raise InputError(Problem("file", str(p), f"is not UTF-8 text (byte {err.object[err.start]:#04x} at "
                                 f"offset {err.start}); TOML files must be UTF-8")) from None
    except OSError as err:  # unreadable: permissions, a FIFO, an I/O error
        raise InputError(Problem("file", str(p), f"cannot be read ({err.strerror or type(err).__name__})")) from None


def _check_finite(value: Any, where: str) -> None:
    if isinstance(value, dict):
        for k, v in value.items():
            _check_finite(v, f"{where}.{k}" if where else str(k))
    elif isinstance(value, (list, tuple)):
        for v in value:
            _check_finite(v, where)
    elif isinstance(value, float) and not math.isfinite(value):
        raise ValueError(f"cannot write non-finite float {value} to a design file ({where})")


def dumps(data: dict[str, Any]) -> str:
    """TOML text of a nested dict (scalars first, then sub-tables); non-finite floats are a
    ``ValueError``."""
    _check_finite(data, "")
    return tomli_w.dumps(data)
