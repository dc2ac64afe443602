"""What a long command says on stderr while it works, so that stdout (and --json) stays clean:
that this run compiles the dynamics kernels first (numba's on-disk cache is cold), and one line
per stage of a command made of several."""

from __future__ import annotations

import sys
import time

COLD_NOTE = ("webgear: compiling the dynamics kernels first (numba; once after installing, up to a minute or two on "
             "2 cores; later runs reuse them)")

DRIVERS = ("run_batch", "run_batch_serial")
"""The kernel's two drivers: a batch runs in parallel, a single run serially; each is compiled
(with everything it inlines) the first time it runs."""


def kernels_cached(drivers: tuple[str, ...] = DRIVERS) -> bool | None:
    """Whether numba's on-disk cache holds these drivers of the dynamics kernel for this source;
    None when the cache cannot be asked (no message rather than a wrong one)."""
    try:
        from webgear.physics.dynamics import kernel
        return all(bool(getattr(kernel, d)._cache._cache_file._load_index()) for d in drivers)
    except Exception:  # numba's cache internals changed, or the cache folder cannot be read
        return None


def note_cold_kernels(batch: bool | None = None) -> None:
    """One line on stderr when the next integration will compile first: of a ``batch`` (True),
    a single run (False) or either (None)."""
    drivers = DRIVERS if batch is None else DRIVERS[:1] if batch else DRIVERS[1:]
    if kernels_cached(drivers) is False:
        print(COLD_NOTE, file=sys.stderr, flush=True)


class Stages:
    """``webgear: [  12 s] <what>`` on stderr as each stage starts (seconds since the first)."""

    def __init__(self) -> None:
        self.t0 = time.perf_counter()

    def __call__(self, what: str) -> None:
        print(f"webgear: [{time.perf_counter() - self.t0:4.0f} s] {what}", file=sys.stderr, flush=True)
