"""Fixtures for the peer tests: the public ur_rtde client (PyPI ur-rtde==1.6.5) against lava-sim.

Each test starts lava-sim on its own loopback address (127.0.0.N, N in 10..60) and runs
the ur_rtde side in a child Python process (the test file itself, run as a script). The
child has a hard timeout, so a simulator that hangs or crashes ur_rtde gives a failed
test with ur_rtde's own messages, never a hung or crashed pytest.
"""

from __future__ import annotations

import ctypes
import faulthandler
import json
import os
import signal
import socket
import subprocess
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[2]
SIM_PORTS = (30004, 29999, 30002, 30003)
ADDRESS_RANGE = range(10, 61)
READY_MARKER = "lava-sim ready"
READY_TIMEOUT_S = 20.0
# Last-resort guard for the pytest process itself: past this, faulthandler prints every
# thread's stack and exits. Every child run has a much shorter timeout of its own.
TEST_HARD_LIMIT_S = 180.0
RESULT_PREFIX = "PEER_RESULT "  # the child scripts print this prefix too

# A home pose away from zero on every joint, so that "actual_q equals home" means the sim
# really reports the configured pose (not a default of zeros or its built-in home).
HOME_Q = [0.15, -1.45, 1.35, -1.25, -1.50, 0.35]


def sim_binary() -> Path:
    env = os.environ.get("LAVA_SIM_BIN")
    if env:
        return Path(env)
    return REPO_ROOT / "target" / "release" / "lava-sim"


def _ports_free(host: str) -> bool:
    for port in SIM_PORTS:
        s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        try:
            s.bind((host, port))
        except OSError:
            return False
        finally:
            s.close()
    return True


_used_hosts: set[str] = set()
_host_lock = threading.Lock()


def pick_host() -> str:
    """A 127.0.0.N address whose four controller ports are all free."""
    n = len(ADDRESS_RANGE)
    start = os.getpid() % n  # spread concurrent pytest runs over the range
    with _host_lock:
        for k in range(n):
            host = f"127.0.0.{ADDRESS_RANGE[(start + k) % n]}"
            if host in _used_hosts:
                continue
            if _ports_free(host):
                _used_hosts.add(host)
                return host
    pytest.fail(f"no free loopback address in 127.0.0.{ADDRESS_RANGE[0]}..{ADDRESS_RANGE[-1]}")
    raise AssertionError  # unreachable


def _die_with_parent() -> None:
    # Linux: the simulator gets SIGKILL if pytest dies (e.g. by the faulthandler guard).
    try:
        libc = ctypes.CDLL("libc.so.6", use_errno=True)
        libc.prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except OSError:
        pass


@dataclass
class Sim:
    host: str
    home_q: list[float]
    proc: subprocess.Popen
    stderr_path: Path
    stdout_lines: list[str] = field(default_factory=list)

    def alive(self) -> bool:
        return self.proc.poll() is None

    def stderr_text(self, limit: int = 6000) -> str:
        try:
            text = self.stderr_path.read_text(errors="replace")
        except OSError:
            return ""
        return text[-limit:]

    def diagnostics(self) -> str:
        state = "running" if self.alive() else f"exited with {self.proc.returncode}"
        out = "".join(self.stdout_lines[-40:])
        return (
            f"lava-sim on {self.host}: {state}\n"
            f"--- lava-sim stdout (tail) ---\n{out}\n"
            f"--- lava-sim stderr (tail) ---\n{self.stderr_text()}"
        )

    def stop(self) -> None:
        if self.alive():
            self.proc.terminate()
            try:
                self.proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(timeout=5)


def start_sim(tmp_dir: Path) -> Sim:
    binary = sim_binary()
    if not binary.is_file():
        pytest.fail(
            f"lava-sim binary not found at {binary}: build it with "
            f"`cargo build --release -p lava-sim` or set LAVA_SIM_BIN"
        )
    host = pick_host()
    config = tmp_dir / f"sim-{host}.toml"
    config.write_text("[arm]\nhome_q = [" + ", ".join(repr(v) for v in HOME_Q) + "]\n")
    stderr_path = tmp_dir / f"sim-{host}.stderr"
    stderr_file = open(stderr_path, "w")
    cmd = [str(binary), "serve", "--bind", host, "--config", str(config), "--no-world"]
    proc = subprocess.Popen(
        cmd,
        stdout=subprocess.PIPE,
        stderr=stderr_file,
        stdin=subprocess.DEVNULL,
        text=True,
        bufsize=1,
        cwd=REPO_ROOT,
        preexec_fn=_die_with_parent,
    )
    stderr_file.close()
    sim = Sim(host=host, home_q=list(HOME_Q), proc=proc, stderr_path=stderr_path)
    ready = threading.Event()

    def drain() -> None:
        assert proc.stdout is not None
        for line in proc.stdout:
            sim.stdout_lines.append(line)
            if READY_MARKER in line:
                ready.set()

    threading.Thread(target=drain, daemon=True).start()
    deadline = time.monotonic() + READY_TIMEOUT_S
    while not ready.is_set():
        if not sim.alive():
            time.sleep(0.1)  # let the drain thread pick up the last output
            pytest.fail(f"lava-sim exited before it was ready: {' '.join(cmd)}\n{sim.diagnostics()}")
        if time.monotonic() > deadline:
            sim.stop()
            pytest.fail(f"lava-sim printed no '{READY_MARKER}' within {READY_TIMEOUT_S} s\n{sim.diagnostics()}")
        ready.wait(0.05)
    return sim


def _finish_sim(sim: Sim) -> None:
    died = not sim.alive()
    sim.stop()
    with _host_lock:
        _used_hosts.discard(sim.host)
    if died:
        pytest.fail(f"lava-sim died during the test\n{sim.diagnostics()}")


@pytest.fixture(scope="module")
def sim(tmp_path_factory):
    """One simulator for the whole test module."""
    s = start_sim(tmp_path_factory.mktemp("sim"))
    yield s
    _finish_sim(s)


@pytest.fixture
def fresh_sim(tmp_path_factory):
    """A simulator of its own for one test (a clean arm at home, no script running)."""
    s = start_sim(tmp_path_factory.mktemp("sim"))
    yield s
    _finish_sim(s)


@pytest.fixture(autouse=True)
def _hard_limit():
    faulthandler.dump_traceback_later(TEST_HARD_LIMIT_S, exit=True)
    yield
    faulthandler.cancel_dump_traceback_later()


def _python_for_peer() -> str:
    return os.environ.get("LAVA_PEER_PYTHON", sys.executable)


@pytest.fixture
def peer():
    """run(sim, script, scenario, timeout_s, *args) -> dict

    Runs `python script scenario host *args` in a child process. The child runs ur_rtde and
    prints one line `PEER_RESULT {json}`. A timeout, a crash, a Python exception or a
    missing result fails the test, with the child's output (ur_rtde's complaints) and the
    simulator's stderr in the message.
    """

    def run(sim: Sim, script: str, scenario: str, timeout_s: float, *args: str) -> dict:
        cmd = [_python_for_peer(), "-u", script, scenario, sim.host, *[str(a) for a in args]]
        t0 = time.monotonic()
        try:
            cp = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout_s, cwd=REPO_ROOT)
        except subprocess.TimeoutExpired as e:
            out = (e.stdout or b"").decode(errors="replace") if isinstance(e.stdout, bytes) else (e.stdout or "")
            err = (e.stderr or b"").decode(errors="replace") if isinstance(e.stderr, bytes) else (e.stderr or "")
            pytest.fail(
                f"ur_rtde client '{scenario}' did not finish within {timeout_s} s (hung)\n"
                f"--- client stdout ---\n{out[-6000:]}\n--- client stderr ---\n{err[-6000:]}\n"
                f"{sim.diagnostics()}"
            )
        wall = time.monotonic() - t0
        result = None
        for line in cp.stdout.splitlines():
            if line.startswith(RESULT_PREFIX):
                result = json.loads(line[len(RESULT_PREFIX):])
        if cp.returncode != 0 or result is None:
            how = f"signal {-cp.returncode}" if cp.returncode < 0 else f"exit code {cp.returncode}"
            pytest.fail(
                f"ur_rtde client '{scenario}' failed ({how}, {wall:.1f} s)\n"
                f"--- client stdout ---\n{cp.stdout[-6000:]}\n--- client stderr ---\n{cp.stderr[-6000:]}\n"
                f"{sim.diagnostics()}"
            )
        if not sim.alive():
            pytest.fail(f"lava-sim died while ur_rtde client '{scenario}' ran\n{sim.diagnostics()}")
        result["_client_output"] = (cp.stdout + cp.stderr)[-4000:]
        return result

    return run

