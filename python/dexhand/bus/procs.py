"""Start and stop the LCM processes: dexhand-daemon, `dexhand sim --lcm` and the logger.

Used by the demo, the benchmark and the end-to-end tests. Every wait is bounded; every
process is stopped by its own pid (SIGINT first, then SIGKILL after a timeout).
"""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

DEFAULT_URL = "udpm://239.255.76.67:7667?ttl=0"
RECV_BUF = 4 * 1024 * 1024

_PKG = Path(__file__).resolve().parent.parent          # site-packages/dexhand or python/dexhand
_REPO_GUESS = [Path.cwd(), Path(__file__).resolve().parents[3]]


def daemon_path() -> Path:
    """The dexhand-daemon executable: $DEXHAND_DAEMON, the package's bin/, or build/."""
    env = os.environ.get("DEXHAND_DAEMON")
    candidates = [Path(env)] if env else []
    candidates.append(_PKG / "bin" / "dexhand-daemon")
    candidates += [r / "build" / "cpp" / "apps" / "dexhand-daemon" for r in _REPO_GUESS]
    for c in candidates:
        if c.is_file() and os.access(c, os.X_OK):
            return c
    raise FileNotFoundError("dexhand-daemon not found (looked at " +
                            ", ".join(str(c) for c in candidates) + "); run scripts/build")


def default_config() -> Path:
    """config/daemon.yaml: installed with the package (dexhand/config) or in the repository."""
    candidates = [_PKG / "config" / "daemon.yaml"] + [r / "config" / "daemon.yaml" for r in _REPO_GUESS]
    for c in candidates:
        if c.is_file():
            return c
    raise FileNotFoundError("config/daemon.yaml not found (looked at " +
                            ", ".join(str(c) for c in candidates) + ")")


def default_urdf() -> Path:
    import dexhand

    return Path(dexhand.utah_mit_hand().urdf_path)


def lcm_bin(name: str) -> Path:
    """An executable of the lcm wheel (lcm-logger, lcm-spy, ...)."""
    import lcm

    p = Path(lcm.LCM_BIN_DIR).resolve() / name
    if not p.exists():
        found = shutil.which(name)
        if found:
            return Path(found)
        raise FileNotFoundError(f"{name} not found in the lcm wheel ({p.parent})")
    return p


def with_recv_buf(url: str) -> str:
    if url.startswith("udpm://") and "recv_buf_size" not in url:
        return url + ("&" if "?" in url else "?") + f"recv_buf_size={RECV_BUF}"
    return url


def start_daemon(url: str, *, config: str | Path | None = None, urdf: str | Path | None = None,
                 rate: float | None = None, duration: float | None = None,
                 log: str | Path | None = None, extra: list[str] | None = None) -> subprocess.Popen:
    cmd = [str(daemon_path()), "--urdf", str(urdf or default_urdf()),
           "--config", str(config or default_config()), "--lcm-url", url]
    if rate is not None:
        cmd += ["--rate", str(rate)]
    if duration is not None:
        cmd += ["--duration", str(duration)]
    cmd += extra or []
    return _popen(cmd, log)


def _popen(cmd: list[str], log, stdin=None) -> subprocess.Popen:
    if not log:
        return subprocess.Popen(cmd, stdin=stdin, stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL)
    with open(log, "w") as out:  # the child keeps its own descriptor
        return subprocess.Popen(cmd, stdin=stdin, stdout=out, stderr=subprocess.STDOUT)


def start_sim_spare() -> subprocess.Popen:
    """A spare `dexhand sim --lcm` (sim_runner.await_args): it imports and waits for its
    arguments on stdin; start_sim(..., spare=it) hands them over. Its parent's exit closes
    its stdin and it ends."""
    return subprocess.Popen([sys.executable, "-m", "dexhand.bus.sim_runner", "--await-args"],
                            stdin=subprocess.PIPE, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)


def start_sim(url: str, *, duration: float | None = None, log: str | Path | None = None,
              extra: list[str] | None = None, spare: subprocess.Popen | None = None,
              go_later: bool = False) -> subprocess.Popen:
    """`dexhand sim --lcm` as its own process (through dexhand.bus.sim_runner, which runs
    dexhand.bus.sim_lcm and can add a pull; it works whether or not the cli has `sim`).
    ``spare`` (start_sim_spare, still waiting): that process runs it, its imports done.
    ``go_later``: it builds its plant and server and waits for go(proc) before its first
    tick (sim_runner --go-on-stdin)."""
    cmd = [sys.executable, "-m", "dexhand.bus.sim_runner", "--url", url]
    if duration is not None:
        cmd += ["--duration", str(duration)]
    cmd += extra or []
    if go_later:
        cmd.append("--go-on-stdin")
    if spare is not None and spare.poll() is None:
        import json

        try:
            spare.stdin.write((json.dumps({"argv": cmd[3:], "log": str(log) if log else None})
                               + "\n").encode())
            spare.stdin.flush()
            if not go_later:
                spare.stdin.close()
            return spare
        except OSError:  # it died: a fresh one
            stop(spare)
    return _popen(cmd, log, stdin=subprocess.PIPE if go_later else None)


def go(proc: subprocess.Popen) -> None:
    """The first tick for a simulator started with go_later (its stdin's line, then EOF)."""
    proc.stdin.write(b"go\n")
    proc.stdin.close()


def start_logger(url: str, path: str | Path, channels: str = ".*", *,
                 rt_priority: int = 0) -> subprocess.Popen:
    """The project's logger (python -m dexhand.bus.logger: the LCM log format, received
    through dexhand.bus.udpm so that no packet crashes it, unlike the wheel's lcm-logger) on
    url into path (overwritten), with a 4 MiB receive buffer. With rt_priority > 0 it runs
    under SCHED_FIFO (chrt) if allowed, so that its receive time stamps measure the daemon,
    not the logger's own wait for a CPU."""
    cmd = [sys.executable, "-m", "dexhand.bus.logger", "--url", with_recv_buf(url),
           "--channels", channels, str(path)]
    if rt_priority > 0 and shutil.which("chrt"):
        probe = subprocess.run(["chrt", "-f", str(rt_priority), "true"], capture_output=True)
        if probe.returncode == 0:
            cmd = ["chrt", "-f", str(rt_priority)] + cmd
    path = Path(path)
    path.unlink(missing_ok=True)
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    # Ready when the log exists (it is created after the socket joined the group): what is
    # published after this returns is recorded. Bounded; a logger that died is an error.
    if not wait_for(lambda: path.exists() or proc.poll() is not None, 60.0):
        stop(proc)
        raise RuntimeError(f"the logger did not start within 60 s ({' '.join(cmd)})")
    if proc.poll() is not None:
        raise RuntimeError(f"the logger exited with status {proc.returncode} ({' '.join(cmd)})")
    return proc


def stop(proc: subprocess.Popen | None, timeout: float = 5.0) -> int | None:
    """SIGINT, wait up to timeout, then SIGKILL. Returns the exit status."""
    if proc is None:
        return None
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(timeout)
    return proc.returncode


def stop_session(*procs: subprocess.Popen | None, logger: subprocess.Popen | None = None,
                 linger: float = 0.3) -> list[int | None]:
    """Stop the publishers in order, give the logger ``linger`` s for their last messages,
    then stop it. Returns the publishers' exit statuses."""
    codes = [stop(p) for p in procs]
    time.sleep(linger)
    stop(logger)
    return codes


def wait_for(predicate, timeout: float, interval: float = 0.02) -> bool:
    """Poll predicate until true or timeout (s) passed. Returns its last value."""
    end = time.monotonic() + timeout
    while True:
        if predicate():
            return True
        if time.monotonic() > end:
            return False
        time.sleep(interval)
