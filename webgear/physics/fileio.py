"""Writing files safely, and saying where they came from.

``atomic_output`` is the one way webgear writes a file (designs, datasets, checkpoints, CSVs,
figures, benchmark results): the writer fills a temporary file next to the target, which is
renamed onto it only when the writer succeeds, so a reader never sees a half-written file and an
interrupted run leaves the old file (or none). ``git_revision`` stamps results with the commit
of the code that made them.
"""

from __future__ import annotations

import os
import subprocess
import tempfile
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator

from .errors import InputError, Problem


@contextmanager
def atomic_output(path: str | os.PathLike[str], overwrite: bool = False, field: str = "output",
                  suffix: str = "") -> Iterator[Path]:
    """A temporary path next to ``path`` to write to; renamed onto ``path`` when the block
    finishes, removed if it fails, so a reader never sees a half-written file. Refuses to
    replace an existing file unless ``overwrite`` (an ``InputError`` naming ``field``).
    ``suffix`` keeps the extension for writers that infer the format from it (matplotlib,
    ``numpy.savez``). The parent folder is created."""
    p = Path(path)
    if p.exists() and not overwrite:
        raise InputError(Problem(field, str(p), "exists already; pass --force (overwrite=True) to replace it"))
    p.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=suffix, dir=p.parent)
    os.close(fd)
    mask = os.umask(0)
    os.umask(mask)
    os.chmod(tmp, 0o666 & ~mask)  # mkstemp makes 0600; give the file the usual permissions
    try:
        yield Path(tmp)
        os.replace(tmp, p)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def write_atomic(path: str | os.PathLike[str], text: str, overwrite: bool = False) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically (see ``atomic_output``)."""
    with atomic_output(path, overwrite) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)


def git_revision() -> str:
    """The commit of the source tree webgear runs from (``+dirty`` when tracked files are
    modified), or ``unknown`` outside a git checkout."""
    root = Path(__file__).resolve().parents[2]   # the checkout: webgear/physics/fileio.py
    try:
        rev = subprocess.run(["git", "-C", str(root), "rev-parse", "HEAD"], capture_output=True, text=True,
                             timeout=10, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, timeout=10).stdout.strip()
        return rev + ("+dirty" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"
