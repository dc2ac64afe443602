"""Where a campaign's optuna study lives: a journal file in the run folder, or a database.

``journal`` (the default) is optuna's JournalStorage with a file backend at
``RUN_DIR/optuna.journal``: several worker processes on one machine share it, no server.
``rdb`` is optuna's RDBStorage on a database URL (``postgresql+psycopg://user@host:5432/db``)
with heartbeats, so that the trials of a worker that dies on any machine are failed after the
grace period and retried (optuna's RetryHeartbeatStaleTrialCallback).

Credentials never land in a file or a log. A URL given in a campaign file or on a command line
must not hold a password (``check_no_password`` refuses it); the password comes from the
environment: libpq's own ``PGPASSWORD`` or ``~/.pgpass``, or ``WEBGEAR_STORAGE_URL`` holding
the full URL. ``redact`` gives the URL as every record and message shows it.
"""

from __future__ import annotations

import os
import re
import warnings
from pathlib import Path
from typing import Any, Mapping

from webgear.physics.errors import InputError, Problem
from webgear.optimize.specs import StorageSpec

ENV_URL = "WEBGEAR_STORAGE_URL"
"""Environment variable that may hold the full database URL, password included."""

JOURNAL_NAME = "optuna.journal"
HEARTBEAT_INTERVAL_S = 60
"""Default heartbeat interval of a database study; a dead worker's trial is failed after the
grace period (default three intervals: one missed beat on a busy database is not a death)."""
MAX_RETRY = 3

_EXAMPLE = "postgresql+psycopg://user@host:5432/db"
_WHERE = f"put the password in PGPASSWORD, ~/.pgpass or the {ENV_URL} variable"
# user:password@ up to the last "@" before the query: an unescaped "@" in a password is cut whole
_NETLOC_PASSWORD = re.compile(r"(?P<head>^[A-Za-z][A-Za-z0-9+.\-]*://[^:/?#@]*):[^?#]*@")
_QUERY_PASSWORD = re.compile(r"(?P<sep>[?&])password=[^&#]*&?", re.IGNORECASE)


def _parsed(url: str) -> Any | None:
    from sqlalchemy.engine import make_url
    from sqlalchemy.exc import ArgumentError

    try:
        return make_url(url)
    except (ArgumentError, ValueError):
        return None


def _passwords(url: str) -> list[str]:
    """Every password ``url`` carries (in the authority part or as a ``password=`` query)."""
    found = []
    parsed = _parsed(url)
    if parsed is not None:
        if parsed.password:
            found.append(str(parsed.password))
        query = parsed.query.get("password")
        found += [query] if isinstance(query, str) else list(query or ())
    return [p for p in found if p]


def has_password(url: str) -> bool:
    """True when ``url`` carries a password (``user:secret@host`` or ``?password=secret``)."""
    return bool(_passwords(url)) or bool(_NETLOC_PASSWORD.search(url) or _QUERY_PASSWORD.search(url))


def redact(url: str | None) -> str | None:
    """``url`` without any password: what manifests, reports, status and logs show.

    ``postgresql+psycopg://me:secret@db:5432/opt`` -> ``postgresql+psycopg://me@db:5432/opt``;
    a ``password=`` query parameter is dropped as well. Strings that are not URLs are returned
    with anything between ``user:`` and ``@`` removed.
    """
    if url is None:
        return None
    # the text itself, so that the URL reads as the user wrote it ...
    text = _NETLOC_PASSWORD.sub(lambda m: m.group("head") + "@", url)
    text = _QUERY_PASSWORD.sub(lambda m: m.group("sep"), text).rstrip("?&")
    if not _passwords(text):
        return text
    # ... unless an odd form (an unescaped "@" in the password) survived: SQLAlchemy's parse
    parsed = _parsed(url)
    # URL.set(password=None) means "unchanged"; the URL is a named tuple
    parsed = parsed._replace(password=None).difference_update_query(["password"])
    return parsed.render_as_string(hide_password=False)


def _same_database(a: str, b: str) -> bool:
    pa, pb = _parsed(a), _parsed(b)
    if pa is None or pb is None:
        return a == b
    return pa.render_as_string(hide_password=False) == pb.render_as_string(hide_password=False)


def scrub(text: str, url: str | None) -> str:
    """``text`` (an error message) with every password of ``url`` replaced by ``***``."""
    if not url:
        return text
    from urllib.parse import quote, quote_plus

    for secret in _passwords(url):
        for form in {secret, quote(secret, safe=""), quote_plus(secret)}:
            text = text.replace(form, "***")
    return text.replace(url, redact(url) or "")


def check_no_password(url: str, field: str = "storage.url") -> None:
    """Refuse a URL that holds a password (from a campaign file or a command line)."""
    if has_password(url):
        raise InputError(Problem(field, redact(url), "a database URL without its password",
                                 hint=_WHERE))


def _normalised(url: str) -> str:
    """``postgresql://`` and ``postgres://`` mean psycopg 3 (SQLAlchemy would pick psycopg2,
    which webgear does not install)."""
    for scheme in ("postgresql://", "postgres://"):
        if url.startswith(scheme):
            return "postgresql+psycopg://" + url[len(scheme):]
    return url


def resolve_url(url: str | None, environ: Mapping[str, str] | None = None) -> str:
    """The URL to connect with: ``url`` (no password allowed in it) or ``WEBGEAR_STORAGE_URL``.

    When both are given and name the same database, the environment's URL is used, so that a
    run folder that records the redacted URL still connects with the password of the
    environment. Otherwise a password comes from libpq (``PGPASSWORD``, ``~/.pgpass``).
    """
    environ = os.environ if environ is None else environ
    env = environ.get(ENV_URL) or None
    if url is None:
        if env is None:
            raise InputError(Problem("storage.url", None, f"a database URL ({_EXAMPLE})",
                                     hint=f"or the full URL in the {ENV_URL} variable"))
        return _normalised(env)
    check_no_password(url)
    if env is not None and _same_database(redact(_normalised(env)) or "", _normalised(url)):
        return _normalised(env)
    return _normalised(url)


def _engine_kwargs(url: str) -> dict[str, Any]:
    # pool_pre_ping: a worker that waited long on a busy study finds a dropped connection
    # renewed instead of failing its next write.
    kwargs: dict[str, Any] = {"pool_pre_ping": True}
    if url.startswith("postgresql"):
        kwargs["connect_args"] = {"connect_timeout": 10}
    return kwargs


def check_url(url: str | None, environ: Mapping[str, str] | None = None) -> str:
    """Connect once to the database of ``url`` (password from the environment, see
    ``resolve_url``); return the redacted URL, or raise InputError naming it when the database
    cannot be reached (the message never holds the password)."""
    full = resolve_url(url, environ)
    import sqlalchemy

    try:
        engine = sqlalchemy.create_engine(full, **_engine_kwargs(full))
        try:
            with engine.connect() as connection:
                connection.execute(sqlalchemy.text("SELECT 1"))
        finally:
            engine.dispose()
    except Exception as err:  # any driver or network error: one line for the user
        reason = scrub(" ".join(str(err).split()), full)[:300]
        raise InputError(Problem("storage.url", redact(full), "a database webgear can connect to",
                                 hint=reason)) from None
    return redact(full) or ""


def journal_path(spec: StorageSpec, run_dir: str | os.PathLike[str]) -> Path:
    """The journal file: ``spec.path`` (relative to ``run_dir``) or ``RUN_DIR/optuna.journal``."""
    path = Path(spec.path) if spec.path else Path(JOURNAL_NAME)
    return path if path.is_absolute() else Path(run_dir) / path


def open_storage(spec: StorageSpec, run_dir: str | os.PathLike[str], *,
                 heartbeat_interval_s: int = HEARTBEAT_INTERVAL_S,
                 grace_period_s: int | None = None, max_retry: int | None = MAX_RETRY) -> Any:
    """The optuna storage of ``spec``.

    Parameters
    ----------
    spec : StorageSpec
        ``kind`` "journal" (file in ``run_dir``) or "rdb" (``url``, password from the
        environment).
    run_dir : path
        The campaign's run folder (created if missing for a journal).
    heartbeat_interval_s : int
        RDB only: seconds between a running trial's heartbeats, s (optuna takes whole seconds).
    grace_period_s : int, optional
        RDB only: a trial without a heartbeat for this long is failed and retried, s
        (default 3 x the interval).
    max_retry : int, optional
        How often one trial's parameters are retried after its worker died (None: always).
    """
    from webgear.optimize import recovery

    if spec.kind == "journal" and spec.url is not None:
        raise InputError(Problem("storage.url", redact(spec.url), "a URL only with kind = \"rdb\"",
                                 hint="the journal is a file in the run folder"))
    if spec.kind == "rdb" and spec.path is not None:
        raise InputError(Problem("storage.path", spec.path, "a path only with kind = \"journal\""))
    if spec.kind == "journal":
        from optuna.storages.journal import JournalFileBackend, JournalFileOpenLock, JournalStorage

        path = journal_path(spec, run_dir)
        path.parent.mkdir(parents=True, exist_ok=True)
        storage = JournalStorage(JournalFileBackend(str(path), lock_obj=JournalFileOpenLock(str(path))))
        recovery.register(storage, claim=recovery.FileClaim(path.with_name(path.name + ".claim")),
                         retry=recovery.RetryDead(max_retry))
        return storage
    if spec.kind == "rdb":
        return _open_rdb(spec, heartbeat_interval_s, grace_period_s, max_retry)
    raise InputError(Problem("storage.kind", spec.kind, "journal or rdb"))


def _open_rdb(spec: StorageSpec, interval_s: int, grace_s: int | None, max_retry: int | None) -> Any:
    import optuna
    from webgear.optimize import recovery

    for name, value in (("heartbeat_interval_s", interval_s), ("grace_period_s", grace_s)):
        if value is not None and (not isinstance(value, int) or value <= 0):
            raise InputError(Problem(f"storage.{name}", value, "a positive whole number", "s"))
    full = resolve_url(spec.url)
    grace_s = 3 * interval_s if grace_s is None else grace_s
    retry = recovery.RetryDead(max_retry)
    try:
        with warnings.catch_warnings():
            # heartbeats are an experimental optuna feature; webgear pins the behaviour in tests
            warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
            storage = optuna.storages.RDBStorage(
                full, engine_kwargs=_engine_kwargs(full), heartbeat_interval=interval_s,
                grace_period=grace_s, heartbeat_stale_trial_callback=retry)
    except Exception as err:
        reason = scrub(" ".join(str(err).split()), full)[:300]
        raise InputError(Problem("storage.url", redact(full), "a database webgear can connect to",
                                 hint=reason)) from None
    recovery.register(storage, claim=recovery.claim_for_engine(storage.engine), retry=retry)
    return storage


def close_storage(storage: Any) -> None:
    """Close a database storage's connections (a journal holds none open)."""
    engine = getattr(storage, "engine", None)
    if engine is not None:
        storage.remove_session()
        engine.dispose()


class StorageNotUsedWarning(UserWarning):
    """``WEBGEAR_STORAGE_URL`` is set, but the campaign's storage is its journal file."""


def warn_unused_env(storage: Any, environ: Mapping[str, str] | None = None) -> None:
    """A ``StorageNotUsedWarning`` when ``WEBGEAR_STORAGE_URL`` is set and ``storage`` is a journal:
    the variable gives a database its URL, it never turns a journal campaign into a database one."""
    environ = os.environ if environ is None else environ
    if storage.kind == "journal" and environ.get(ENV_URL):
        warnings.warn(f"{ENV_URL} is set but not used: the campaign's [storage] is kind = 'journal' (a file in the "
                      "run folder); give --storage URL, or [storage] kind = 'rdb', to run the search on the database",
                      StorageNotUsedWarning, stacklevel=3)
