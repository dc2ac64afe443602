"""Single-threaded BLAS for the film solves.

The film matrices are small banded systems (a few thousand unknowns, bandwidth ~30).
A multi-threaded OpenBLAS spends more on waking and syncing threads than on the
arithmetic, and on a machine whose cores are shared it is 5-20 times slower than one
thread (measured for LAPACK dpbtrf on the 2-core development machine). Every public
entry point of the solver therefore runs inside ``single_threaded_blas``; nesting costs
nothing, and the process's own thread settings are restored on exit.
"""

from __future__ import annotations

import functools
import threading
from contextlib import contextmanager

_local = threading.local()
_controller = None


@contextmanager
def single_threaded_blas():
    """Within the block BLAS runs on one thread (nested blocks cost nothing): the bearing solver's small
    products are faster so, and the result does not depend on the thread count."""
    global _controller
    if getattr(_local, "active", False):
        yield
        return
    from threadpoolctl import ThreadpoolController
    if _controller is None:
        _controller = ThreadpoolController()
    _local.active = True
    try:
        with _controller.limit(limits=1, user_api="blas"):
            yield
    finally:
        _local.active = False


def blas_single(fn):
    """Decorator form of ``single_threaded_blas``."""
    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        with single_threaded_blas():
            return fn(*args, **kwargs)
    return wrapper
