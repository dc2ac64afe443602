"""A real Dask LocalCluster of two worker processes, one killed without warning mid-run: the
harness both Dask datagen tests share."""

from __future__ import annotations

import os
import signal
from pathlib import Path
from typing import Any


def generate_killing_a_worker(spec: Any, folder: Path) -> tuple[Any, dict]:
    """``generate(spec, folder)`` on a two-worker LocalCluster; after the first stored chunk the
    worker with the most tasks in hand is killed (SIGKILL). Returns the result and what was killed
    (``worker``, ``tasks``: empty when no worker was busy, which the caller asserts against)."""
    from distributed import Client, LocalCluster

    from webgear.physics.datagen import DaskExecutor, generate
    killed: dict = {}
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        pids = client.run(os.getpid)

        def kill_one(res):
            if killed:
                return
            busy = {w: len(t) for w, t in client.processing().items() if t}
            if busy:  # a worker with a task in hand: kill it without warning
                victim = max(busy, key=busy.get)
                killed.update(worker=victim, tasks=busy[victim])
                os.kill(pids[victim], signal.SIGKILL)

        res = generate(spec, folder, DaskExecutor(client=client), progress=False, on_chunk=kill_one,
                       check_first_chunk=False)   # the tiny settings never settle: the point is the bookkeeping
    return res, killed
