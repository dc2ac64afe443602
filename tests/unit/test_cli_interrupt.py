"""Class: Ctrl-C. Early in a command (while its modules load) and while a worker pool starts,
it ends with exit code 130 and one line, no traceback (from the parent or a worker); and
``dataset info`` does not call a run whose process is gone "running"."""

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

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
