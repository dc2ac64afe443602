"""One worker process of tests/unit/test_optimize_storage.py: joins a study and runs
``webgear.optimize.workers.run_trials`` on a cheap analytic objective.

Usage: python optimize_storage_worker.py CONFIG_JSON SUMMARY_FILE. With ``hang`` set, the worker writes the
numbers of its first batch's trials to that file and then sleeps (to be killed mid-trial).
"""

import time

T0 = time.time()

import json  # noqa: E402
import logging  # noqa: E402
import os  # noqa: E402
import sys  # noqa: E402
from pathlib import Path

import optuna

from webgear.optimize.specs import StorageSpec
from webgear.optimize.storage import open_storage
from webgear.optimize.workers import run_trials


def objective(x: float, y: float) -> float:
    """The test objective (minimum 0 at x = 1, y = -2)."""
    return (x - 1.0) ** 2 + (y + 2.0) ** 2


def main(cfg: dict, summary_path: str) -> None:
    # everything at DEBUG, so that the test's "no password in the logs" check sees it all
    logging.basicConfig(level=logging.DEBUG, stream=sys.stderr)
    logging.getLogger("sqlalchemy").setLevel(int(os.environ.get("T_SQL", "20")))  # every SQL statement, not every row
    optuna.logging.set_verbosity(optuna.logging.DEBUG)
    storage = open_storage(StorageSpec(kind=cfg["kind"], url=cfg.get("url")), cfg["run_dir"],
                           heartbeat_interval_s=1, grace_period_s=3)
    study = optuna.load_study(study_name=cfg["study"], storage=storage,
                              sampler=optuna.samplers.RandomSampler(seed=cfg["seed"]))

    def evaluate(trials):
        values = [objective(t.suggest_float("x", -5, 5), t.suggest_float("y", -5, 5)) for t in trials]
        if cfg.get("hang"):
            tmp = Path(cfg["hang"] + ".tmp")
            tmp.write_text(json.dumps([t.number for t in trials]))
            os.replace(tmp, cfg["hang"])
            time.sleep(120)
        time.sleep(cfg.get("sleep_s", 0.0))
        return values

    started = time.time()
    summary = run_trials(study, cfg["n"], evaluate, cfg["batch"], progress=False,
                         worker_id=cfg["name"], poll_s=0.1)
    Path(summary_path).write_text(json.dumps({**summary.__dict__, "started_s": started - T0,
                                              "run_s": time.time() - started}))


if __name__ == "__main__":
    main(json.loads(sys.argv[1]), sys.argv[2])
