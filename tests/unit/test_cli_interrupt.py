"""Class: Ctrl-C. Early in a command (while its modules load), while a worker pool starts and
while it works, it ends with exit code 130 and one line, no traceback (from the parent or a
worker), no process left behind, every finished chunk kept and the run resumable; and
``dataset info`` does not call a run whose process is gone "running"."""

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from webgear.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
SPEC = ROOT / "datasets" / "specs" / "bearing_ocvirk_demo.toml"


def _python(code: str, *argv: str, cwd: Path) -> subprocess.Popen:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.Popen([sys.executable, "-c", textwrap.dedent(code), *argv], cwd=cwd, env=env, text=True,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True,
                            preexec_fn=default_sigint)


def default_sigint() -> None:
    """The child gets SIGINT's default disposition as a terminal's command does: a test runner
    started in the background of a non-interactive shell inherits SIGINT ignored, and a child
    would then ignore the Ctrl-C this file sends."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def test_ctrl_c_while_the_command_starts(tmp_path):
    """SIGINT 0.3 s after the entry point is imported: the parser is still importing the command
    modules (numpy, scipy, numba: seconds)."""
    # the first command module's import is held for up to 30 s, so the signal lands inside the
    # parser's imports whatever the machine's load (on a loaded CI machine the 0.3 s alone could
    # see the command finish first)
    p = _python("""
        import importlib, sys, time
        import webgear.cli.main as m
        real = importlib.import_module
        def held(name, *a, **k):
            if name.startswith("webgear.cli."):
                importlib.import_module = real
                time.sleep(30)
            return real(name, *a, **k)
        importlib.import_module = held
        print("ready", flush=True)
        sys.exit(m.main(sys.argv[1:]))
    """, "design", "show", "--json", cwd=tmp_path)
    assert p.stdout.readline().strip() == "ready"
    time.sleep(0.3)  # past the test's own print, into main (which imports the commands for seconds)
    os.killpg(p.pid, signal.SIGINT)
    out, err = p.communicate(timeout=120)
    assert p.returncode == 130, err
    assert err.strip() == "webgear: interrupted"


def test_ctrl_c_while_the_worker_pool_starts(tmp_path):
    """SIGINT to the whole process group (as a terminal sends it) right after the first task is
    submitted, while the worker processes are being started."""
    p = _python("""
        import concurrent.futures as cf, os, signal, sys
        if __name__ == "__main__":
            submit = cf.ProcessPoolExecutor.submit
            def first(self, *a, **k):
                fut = submit(self, *a, **k)
                cf.ProcessPoolExecutor.submit = submit
                os.killpg(0, signal.SIGINT)
                return fut
            cf.ProcessPoolExecutor.submit = first
            from webgear.cli.main import main
            sys.exit(main(sys.argv[1:]))
    """, "dataset", "generate", str(SPEC), "--workers", "2", "--out", str(tmp_path / "ds"), "--json", cwd=tmp_path)
    out, err = p.communicate(timeout=300)
    assert p.returncode == 130, err
    lines = err.strip().splitlines()
    assert lines[0] == "webgear: interrupted", err
    # on a loaded machine CPython may add its own shutdown note about the pool's management
    # thread ("Exception ignored in: <module 'threading'>", a closed pipe); nothing from webgear
    assert not any("webgear/" in ln or "webgear/physics/" in ln for ln in lines[1:]), err
    manifest = json.loads((tmp_path / "ds" / "manifest.json").read_text())
    assert manifest["status"] == "interrupted"


def test_info_does_not_call_a_dead_run_running(capsys, tmp_path):
    spec = tmp_path / "small.toml"
    spec.write_text(SPEC.read_text().replace("n_points = 1024", "n_points = 64"))
    out = tmp_path / "ds"
    assert main(["dataset", "generate", str(spec), "--in-process", "--out", str(out), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["points"] == 64
    mpath = out / "manifest.json"
    manifest = json.loads(mpath.read_text())
    assert manifest["runs"][-1]["pid"] == os.getpid()  # the run says who ran it
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    manifest["status"] = "running"  # as a run killed with SIGKILL leaves it
    manifest["runs"][-1]["pid"] = dead.pid
    mpath.write_text(json.dumps(manifest))
    assert main(["dataset", "info", str(out), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["status"].startswith("interrupted")
    manifest["runs"][-1]["pid"] = os.getpid()  # a live process on this host is running
    mpath.write_text(json.dumps(manifest))
    assert main(["dataset", "info", str(out), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["status"] == "running"


def test_ctrl_c_in_a_pool_lets_the_callers_work_finish_and_stops_the_workers():
    """In the local pool, Ctrl-C is deferred while the caller stores a result (the chunk being
    written is finished, not torn), then raised as the exception the handler before it raises,
    with that handler back in place and no worker left alive."""
    import multiprocessing as mp

    from webgear.physics.datagen.executors import LocalPoolExecutor

    class Mine(KeyboardInterrupt):
        pass

    def handler(signum, frame):
        raise Mine()
    before = signal.signal(signal.SIGINT, handler)
    stored = []
    try:
        with pytest.raises(Mine):
            with LocalPoolExecutor(2) as ex:
                for task, _ in ex.map_unordered(time.sleep, [0.2] * 8):
                    os.kill(os.getpid(), signal.SIGINT)  # while the caller works on a result
                    time.sleep(0.1)
                    stored.append(task)
        assert signal.getsignal(signal.SIGINT) is handler
    finally:
        signal.signal(signal.SIGINT, before)
    assert stored == [0.2]  # the result in hand was stored, then the interrupt stopped the run
    assert mp.active_children() == []


def _session(sid: int) -> list[str]:
    """The processes of session ``sid`` (the command, its workers, the forkserver, the resource
    tracker: every process the command started, whoever their parent is now), as "pid name"."""
    out = []
    for d in Path("/proc").iterdir():
        if not d.name.isdigit():
            continue
        try:
            stat = (d / "stat").read_text()
        except OSError:  # gone meanwhile
            continue
        name, rest = stat[stat.index("(") + 1: stat.rindex(")")], stat[stat.rindex(")") + 2:].split()
        if int(rest[3]) == sid:
            out.append(f"{d.name} {name}")
    return out


def _left_after(sid: int, seconds: float) -> list[str]:
    """The session's processes still there after up to ``seconds`` (the forkserver and the
    resource tracker end when they see their parent gone: about a second on a loaded machine)."""
    end = time.monotonic() + seconds
    while (left := _session(sid)) and time.monotonic() < end:
        time.sleep(0.05)
    return left


def _wait_for(cond, seconds: float, what: str) -> None:
    end = time.monotonic() + seconds
    while not cond():
        assert time.monotonic() < end, f"no {what} within {seconds} s"
        time.sleep(0.01)


def _pool_opened(folder: Path) -> bool:
    """Whether the run's manifest says its executor is open (the pool is starting)."""
    try:
        runs = json.loads((folder / "manifest.json").read_text()).get("runs") or [{}]
    except (OSError, ValueError):
        return False
    return runs[-1].get("executor") is not None


_CLI = """
    import sys
    if __name__ == "__main__":
        from webgear.cli.main import main
        sys.exit(main(sys.argv[1:]))
"""


@pytest.mark.slow
def test_ctrl_c_during_a_pool_run_twenty_times_in_a_row(tmp_path):
    """``dataset generate --workers 2`` and Ctrl-C to the process group (as a terminal sends it),
    20 times: ten while the pool starts (0-0.9 s after the run's manifest says it opened) and ten while
    it stores chunks (after 1, 6, ... 46 chunks are on disk). Each try is bounded in time; each
    must end with exit code 130 and the one line, no traceback, no process of the command left,
    every chunk the run counted on disk and the manifest "interrupted"; the last folder then
    resumes to the complete dataset."""
    spec = tmp_path / "big.toml"  # 4096 chunks of the closed forms: seconds of work, never done in time
    spec.write_text(SPEC.read_text().replace("n_points = 1024", "n_points = 262144"))
    for i in range(20):
        out = tmp_path / f"ds{i}"
        p = _python(_CLI, "dataset", "generate", str(spec), "--workers", "2", "--out", str(out), "--json", cwd=tmp_path)
        try:
            _wait_for(lambda: _pool_opened(out), 120, "pool")
            if i < 10:
                time.sleep(0.1 * i)
            else:
                n = 1 + 5 * (i - 10)
                _wait_for(lambda: len(list((out / "parts").glob("chunk-*.parquet"))) >= n, 120, f"{n} chunks")
            os.killpg(p.pid, signal.SIGINT)
            _, err = p.communicate(timeout=60)
        finally:
            if p.poll() is None:  # hung: leave nothing running, then fail
                os.killpg(p.pid, signal.SIGKILL)
                p.communicate()
                pytest.fail(f"try {i}: still running 60 s after Ctrl-C")
        assert p.returncode == 130, f"try {i}: {err}"
        assert err.strip() == "webgear: interrupted", f"try {i}: {err}"
        assert _left_after(p.pid, 20) == [], f"try {i}: processes left behind"
        manifest = json.loads((out / "manifest.json").read_text())
        assert manifest["status"] == "interrupted", f"try {i}"
        stored = sorted(f.name for f in (out / "parts").iterdir()) if (out / "parts").is_dir() else []
        assert all(f.startswith("chunk-") and f.endswith(".parquet") for f in stored), stored  # no half-written part
        assert len(stored) == manifest["runs"][-1]["chunks_computed"], f"try {i}: a finished chunk was lost"
        if i >= 10:
            assert len(stored) >= 1 + 5 * (i - 10)
    assert main(["dataset", "info", str(out), "--json"]) == 0
    p = _python(_CLI, "dataset", "generate", str(spec), "--workers", "2", "--out", str(out), "--resume", "--json",
                cwd=tmp_path)
    res, err = p.communicate(timeout=300)
    assert p.returncode == 0, err
    res = json.loads(res)
    assert res["points"] == 262144 and res["skipped_chunks"] == len(stored)
    assert res["computed_chunks"] + res["skipped_chunks"] == 4096
