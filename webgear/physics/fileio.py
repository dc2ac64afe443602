"""Writing files safely, and saying where they came from.

``atomic_output`` is the one way webgear writes a file (designs, datasets, checkpoints, CSVs,
figures, benchmark results): the writer fills a temporary file next to the target, which is
renamed onto it only when the writer succeeds, so a reader never sees a half-written file and an
interrupted run leaves the old file (or none). ``git_revision`` stamps results with the commit
of the code that made them.

Reading back: ``read_json``, ``read_parquet`` and ``read_csv`` read a file webgear wrote earlier
(a manifest, a summary, a dataset); a missing, unreadable, truncated or malformed file is an
``InputError`` naming the file, what is wrong with it and how to recover, never a traceback.
``folder_manifest`` reads the manifest of a folder of a given kind (a dataset, a campaign run)
and says what the folder is when it is another kind. ``output_problem`` is the one check of an
output path before any work (every command's file and folder outputs).
"""

from __future__ import annotations

import json
import os
import subprocess
import tempfile
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Iterator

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


# --- reading back ---------------------------------------------------------------------------

def _damaged(field: str, path: Path, why: str, fix: str) -> InputError:
    return InputError(Problem(field, str(path), f"{why}{'; ' + fix if fix else ''}"))


def read_text(path: str | os.PathLike[str], field: str = "file", fix: str = "") -> str:
    """The UTF-8 text of a file webgear wrote; missing, unreadable or not UTF-8: an ``InputError``."""
    p = Path(path)
    if not p.is_file():
        raise _damaged(field, p, "is missing" if not p.exists() else "is not a file", fix)
    try:
        return p.read_text(encoding="utf-8")
    except UnicodeDecodeError as err:
        raise _damaged(field, p, f"is damaged: not UTF-8 text (byte {err.object[err.start]:#04x} at offset "
                       f"{err.start})", fix) from None
    except OSError as err:
        raise _damaged(field, p, f"cannot be read ({err.strerror or type(err).__name__})", fix) from None


def read_json(path: str | os.PathLike[str], field: str = "file", fix: str = "") -> dict[str, Any]:
    """A JSON object webgear wrote (a manifest, a summary); see ``read_text``. Malformed or
    truncated JSON, or JSON that is not an object, is an ``InputError`` saying so and ``fix``."""
    p = Path(path)
    text = read_text(p, field, fix)
    try:
        data = json.loads(text)
    except json.JSONDecodeError as err:
        cut = err.pos >= len(text.rstrip()) or err.msg.startswith("Unterminated")
        raise _damaged(field, p, f"is damaged: {'truncated' if cut else 'malformed'} JSON ({err.msg}, line "
                       f"{err.lineno} column {err.colno})", fix) from None
    if not isinstance(data, dict):
        raise _damaged(field, p, f"is damaged: a JSON {type(data).__name__}, not an object", fix)
    return data


def read_parquet(path: str | os.PathLike[str], field: str = "file", fix: str = "") -> Any:
    """A Parquet table webgear wrote, as a DataFrame; a missing, truncated or foreign file is an
    ``InputError``."""
    import pandas as pd
    p = Path(path)
    if not p.is_file():
        raise _damaged(field, p, "is missing" if not p.exists() else "is not a file", fix)
    try:
        return pd.read_parquet(p)
    except Exception as err:  # pyarrow.ArrowInvalid (truncated, not Parquet), OSError: the file is damaged
        raise _damaged(field, p, f"is damaged: not a readable Parquet file ({type(err).__name__})", fix) from None


def read_csv(path: str | os.PathLike[str], field: str = "file", fix: str = "") -> Any:
    """A CSV table webgear wrote, as a DataFrame; missing, empty or unreadable: an ``InputError``."""
    import pandas as pd
    p = Path(path)
    read_text(p, field, fix)   # missing, unreadable, not UTF-8
    try:
        return pd.read_csv(p)
    except Exception as err:  # pandas.errors.EmptyDataError, ParserError
        raise _damaged(field, p, f"is damaged: not a readable CSV table ({type(err).__name__})", fix) from None


#: the folders webgear makes, by the ``format`` of their manifest.json, and the command that reads each
FOLDER_KINDS = {"webgear-dataset/1": ("a dataset folder", "webgear dataset info"),
                "webgear-campaign/1": ("a campaign run folder", "webgear campaign status")}


def folder_manifest(path: str | os.PathLike[str], field: str, fmt: str, fix: str = "") -> dict[str, Any]:
    """The manifest.json of a folder of kind ``fmt`` (a key of ``FOLDER_KINDS``). A path that does
    not exist, is a file, holds no manifest, holds a damaged one or is a folder of another kind is
    an ``InputError`` naming ``field`` that says which."""
    p = Path(path)
    kind = FOLDER_KINDS[fmt][0]
    if not p.exists():
        raise InputError(Problem(field, str(p), f"does not exist; give {kind}"))
    if not p.is_dir():
        raise InputError(Problem(field, str(p), f"is a file, not {kind}"))
    m = p / "manifest.json"
    if not m.is_file():
        raise InputError(Problem(field, str(p), f"is not {kind} (it holds no manifest.json)"))
    manifest = read_json(m, field, fix)
    got = manifest.get("format")
    if got != fmt:
        if got in FOLDER_KINDS:
            other, cmd = FOLDER_KINDS[got]
            raise InputError(Problem(field, str(p), f"is {other}, not {kind} (read it with '{cmd}')"))
        raise InputError(Problem(field, str(p), f"is not {kind}: its manifest.json has format {got!r}, "
                                 f"not {fmt!r}"))
    return manifest


# --- the check of an output path --------------------------------------------------------------

def output_problem(path: str | os.PathLike[str], folder: bool = False, force: bool = False,
                   reuse: bool = False) -> str | None:
    """What stops ``path`` from being written at the end of a command, or None: a path that is a
    folder (for a file) or a file (for a folder), an existing output without ``force`` (an existing
    folder is continued, not replaced, with ``reuse``), or a place that cannot be written (a parent
    that is a file, a read-only folder). A missing parent folder is created when the output is
    written, so it is accepted if the nearest existing ancestor is a folder this process can write in."""
    p = Path(path)
    if folder:
        if p.exists() and not p.is_dir():
            return "is a file; give a folder path"
        if p.is_dir() and any(p.iterdir()) and not (force or reuse):
            return "exists and is not empty; pass --force to replace it"
    else:
        if p.is_dir():
            return "is a folder; give a file path"
        if p.exists() and not force:
            return "exists already; pass --force to replace it"
    where = p if (folder and p.is_dir()) else p.parent
    anc = where
    while not anc.exists() and anc != anc.parent:
        anc = anc.parent
    if not anc.is_dir():
        return f"cannot be written: {anc} is not a folder"
    if not _writable(anc):
        return f"cannot be written: folder {anc} is read-only for this user"
    return None


def _writable(folder: Path) -> bool:
    """Whether a file can be created in ``folder`` (tried, not guessed from mode bits: root,
    ACLs and read-only mounts all answer correctly)."""
    try:
        fd, tmp = tempfile.mkstemp(prefix=".webgear-probe-", dir=folder)
    except OSError:
        return False
    os.close(fd)
    os.unlink(tmp)
    return True
