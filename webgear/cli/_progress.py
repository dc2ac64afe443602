"""What a long command says on stderr while it works, so that stdout (and --json) stays clean:
that this run compiles the dynamics kernels first (numba's on-disk cache is cold), and one line
per stage of a command made of several."""

from __future__ import annotations

import sys
import time

COLD_NOTE = ("webgear: compiling the dynamics kernels first (numba; once after installing, about a minute on 2 cores; "
             "later runs reuse them)")


def kernels_cached() -> bool | None:
    """Whether numba's on-disk cache holds the dynamics kernels (the batch driver and its serial
    twin) for this source; None when the cache cannot be asked (no message rather than a wrong one)."""
    try:
        from webgear.physics.dynamics import kernel
        return all(bool(f._cache._cache_file._load_index()) for f in (kernel.run_batch, kernel.run_batch_serial))
    except Exception:  # numba's cache internals changed, or the cache folder cannot be read
        return None


def note_cold_kernels() -> None:
    """One line on stderr when the next integration will compile the kernels first."""
    if kernels_cached() is False:
        print(COLD_NOTE, file=sys.stderr, flush=True)


class Stages:
    """``webgear: [  12 s] <what>`` on stderr as each stage starts (seconds since the first)."""

    def __init__(self, enabled: bool = True) -> None:
        self.enabled = enabled
        self.t0 = time.perf_counter()

    def __call__(self, what: str) -> None:
        if self.enabled:
            print(f"webgear: [{time.perf_counter() - self.t0:4.0f} s] {what}", file=sys.stderr, flush=True)
