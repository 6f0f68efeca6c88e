"""The simulated hand's C++ LCM host (dexhand._core.LcmHandHost, what `dexhand sim --lcm`
runs by default): against the real daemon over loopback udpm (ttl=0, a port of its own),
under hostile datagrams (scripts/hostile_udpm.py's kinds), its real-time levers said at
start when not had, and the Python host as the fall-back where it cannot run. Every wait
is bounded; nothing asserts wall-clock speed."""

from __future__ import annotations

import re
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

from dexhand.bus import procs
from dexhand.bus.sim_lcm import CppSimLcmServer, SimLcmServer, make_server
from dexhand.bus.task_client import TaskClient
from dexhand.sim import Simulation
from dexhand.sim.pybullet_plugin import FastPathWarning

from conftest import lcm_test_url
from sim_lcm_peer import HandListener as Listener
from sim_lcm_peer import close_listeners
from sim_lcm_peer import start_sim as sim_proc
from sim_lcm_peer import stop_sim as stop

HOSTILE = Path(__file__).resolve().parents[2] / "scripts" / "hostile_udpm.py"
TENDON = 10  # index_mcp_flexor (urdf/utah_mit_hand.tendons.yaml's order)


@pytest.fixture(autouse=True)
def _close_listeners():
    yield
    close_listeners()


def test_cpp_host_holds_the_block_for_the_real_daemon(tmp_path):
    """The daemon closes (CLOSE -> HOLD on its own) on the block served by the C++ host and
    holds it: the block stays within 3 mm of where HOLD found it (the Python host's hold in
    test_daemon.py keeps it within the same), every command decoded, exits 0 on SIGINT."""
    url = lcm_test_url()
    daemon = procs.start_daemon(url, log=tmp_path / "daemon.log")
    sim = None
    tc = TaskClient(url)
    seen = Listener(url)
    try:
        assert tc.wait_stats(lambda s: True, 60), (tmp_path / "daemon.log").read_text()
        tc.mode("CLOSE")
        sim = procs.start_sim(url, log=tmp_path / "sim.log")
        assert tc.wait_status(lambda s: s.mode == 2, 120), (tmp_path / "daemon.log").read_text()
        tc.mode("HOLD")
        assert seen.wait(lambda: len(seen.objects) >= 100, 30, sim)
        p0 = np.array(seen.objects[-1].position)
        n0 = len(seen.objects)
        assert seen.wait(lambda: len(seen.objects) >= n0 + 2000, 120, sim)  # 2 s simulated
        drift = max(np.linalg.norm(np.array(o.position) - p0) for o in seen.objects[n0:])
        assert drift < 0.003, drift
        assert tc.status.mode == 2
    finally:
        tc.close()
        codes = procs.stop_session(sim, daemon)
    log = (tmp_path / "sim.log").read_text()
    assert codes == [0, 0], log
    assert "(C++ host)" in log, log
    m = re.search(r"stopped: .* (\d+) commands received \((\d+) malformed", log)
    assert m and int(m.group(1)) >= 2000 and int(m.group(2)) == 0, log


def test_hostile_datagrams_do_not_crash_the_cpp_host():
    """scripts/hostile_udpm.py's three kinds (a mixed flood, fragment headers claiming 256 MiB,
    unterminated channel names after a longer datagram: the pair that crashes LCM 1.5.3's
    receivers) on the host's port: it keeps serving, counts the refusals, and a command
    after the garbage still moves the tendon."""
    url = lcm_test_url()
    seen = Listener(url)
    proc = sim_proc(url, "--object", "none")
    try:
        assert seen.wait(lambda: len(seen.states) >= 20, 60, proc), "no HAND_STATE"
        for kind, count in (("mixed", "20000"), ("claim", "200"), ("unterminated", "200")):
            r = subprocess.run([sys.executable, str(HOSTILE), "--url", url, "--kind", kind,
                                "--count", count, "--rate", "0", "--max-seconds", "60"],
                               capture_output=True, text=True, timeout=120)
            assert r.returncode == 0, r.stderr
            assert proc.poll() is None, f"the host died after the {kind} datagrams: {stop(proc)[1]}"
        n = len(seen.states)
        assert seen.wait(lambda: len(seen.states) >= n + 200, 60, proc), "no HAND_STATE after the flood"
        T = np.ones(32)
        T[TENDON] = 20.0

        def raised():
            seen.command(T, seen.states[-1].seq)
            return seen.states[-1].tendon_tension[TENDON] > 15.0
        assert seen.wait(raised, 30, proc), "HAND_COMMAND did not raise the tendon after the flood"
    finally:
        rc, err = stop(proc)
    assert rc == 0, err
    m = re.search(r"(\d+) datagrams read \((\d+) refused", err)
    assert m, err
    # Of the mixed flood some datagrams are plausible (random channels, unsubscribed) and not
    # refused; the 200 claims (too large) and the 200 unterminated ones (bad channel) are.
    assert int(m.group(2)) >= 400, err


def test_real_time_levers_not_had_are_said_at_start():
    """A CPU this process may not use is said at start (the daemon's rule); what was had is
    not mentioned. (SCHED_FIFO and mlockall are allowed here: root.)"""
    url = lcm_test_url()
    r = subprocess.run([sys.executable, "-m", "dexhand", "sim", "--lcm", "--url", url, "--object",
                        "none", "--duration", "0.3", "--cpu", "4095"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert re.search(r"real-time levers not had: CPU pin \(CPU 4095 is not allowed", r.stderr), r.stderr
    # --duration counts simulated ticks: exactly 300 states.
    assert re.search(r"stopped: t = 0\.300 s, 300 states sent", r.stderr), r.stderr
    r = subprocess.run([sys.executable, "-m", "dexhand", "sim", "--lcm", "--url", url, "--object",
                        "none", "--duration", "0.3", "--rt-priority", "5", "--mlock", "--cpu", "-1"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert "levers not had" not in r.stderr and "(C++ host)" in r.stderr, r.stderr


def test_the_python_host_is_the_fall_back_where_the_cpp_host_cannot_run():
    url = lcm_test_url()

    def kind(server):
        server.close()
        return type(server)

    with Simulation(None) as sim:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            assert kind(make_server(sim, url, log=None)) is CppSimLcmServer
            assert kind(make_server(sim, url, lockstep=True, log=None)) is SimLcmServer
            assert kind(make_server(sim, url, python_host=True, log=None)) is SimLcmServer
        with pytest.warns(FastPathWarning, match="not udpm"):
            assert kind(make_server(sim, "memq://", log=None)) is SimLcmServer
    with Simulation(None, pybullet_capi=False) as sim:  # pybullet's Python API only
        with pytest.warns(FastPathWarning, match="fast path is off"):
            assert kind(make_server(sim, url, log=None)) is SimLcmServer
