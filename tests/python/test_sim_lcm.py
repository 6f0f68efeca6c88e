"""`dexhand sim --lcm` as a real process on a real udpm bus (ttl=0, a port of its own):
HAND_STATE and OBJECT_STATE arrive, a HAND_COMMAND changes the tensions, --lockstep
steps once per answered state, SIGINT stops it cleanly; the wall-clock tests run both
hosts (the C++ LcmHandHost, the default, and --python-host). Every wait is bounded
(seconds, to ride out host stalls); nothing asserts wall-clock speed. The test's own
receiver is dexhand.bus.udpm's (a plain lcm.LCM receiver crashes on two hostile datagrams)."""

from __future__ import annotations

import re
import subprocess
import sys

import numpy as np
import pytest

from dexhand.bus.sim_lcm import check_url

from conftest import lcm_test_url
from sim_lcm_peer import HandListener as Bus
from sim_lcm_peer import close_listeners
from sim_lcm_peer import start_sim as start
from sim_lcm_peer import stop_sim as stop

TENDON = 10  # index_mcp_flexor (tendon order of urdf/utah_mit_hand.tendons.yaml)


HOSTS = {"cpp": (), "python": ("--python-host",)}


@pytest.fixture(autouse=True)
def _close_listeners():
    yield
    close_listeners()


@pytest.mark.parametrize("host", HOSTS)
def test_hand_state_arrives_and_a_command_changes_the_tensions(host):
    url = lcm_test_url()
    bus = Bus(url)
    proc = start(url, *HOSTS[host])
    try:
        assert bus.wait(lambda: len(bus.states) >= 20 and bus.objects, 60, proc), \
            f"no HAND_STATE from dexhand sim; stderr: {proc.stderr and stop(proc)[1]}"
        s = bus.states[-1]
        assert (s.num_joints, len(s.q), s.num_tendons, len(s.tendon_tension)) == (16, 16, 32, 32)
        seqs = [m.seq for m in bus.states]
        assert all(b > a for a, b in zip(seqs, seqs[1:]))
        o = bus.objects[-1]
        assert o.valid and len(o.quaternion) == 4
        # The block starts in the grasp placement, 60 mm in front of the palm face (z = 75 mm,
        # initial_grasp.py), and stays pinned there until the first HAND_COMMAND.
        assert bus.wait(lambda: len(bus.objects) >= 300, 60, proc)
        assert abs(bus.objects[-1].position[2] - 0.075) < 0.002
        # Before any command: all tendons near the 1 N minimum (tendons.yaml).
        assert abs(bus.states[-1].tendon_tension[TENDON] - 1.0) < 0.6
        T = np.ones(32)
        T[TENDON] = 20.0

        def raised():
            bus.command(T, bus.states[-1].seq)
            return bus.states[-1].tendon_tension[TENDON] > 15.0
        assert bus.wait(raised, 30, proc), "HAND_COMMAND did not raise the tendon's tension"
        others = np.delete(np.asarray(bus.states[-1].tendon_tension), TENDON)
        assert np.abs(others - 1.0).max() < 0.6
    finally:
        rc, err = stop(proc)
    assert rc == 0, err
    assert "stopped" in err and "commands received" in err
    assert f"({'C++' if host == 'cpp' else 'Python'} host)" in err, err


def test_lockstep_steps_once_per_answered_state():
    url = lcm_test_url()
    bus = Bus(url)
    proc = start(url, "--lockstep", "--object", "none")
    try:
        assert bus.wait(lambda: bus.states, 60, proc), "no HAND_STATE in lock-step mode"
        first = bus.states[-1].seq
        assert first == 0
        for k in range(25):
            seq = bus.states[-1].seq
            bus.command(np.ones(32), seq, k)
            assert bus.wait(lambda: bus.states[-1].seq == seq + 1, 20, proc)
        # Unanswered, it does not advance: it waits (and re-sends the same state).
        n = len(bus.states)
        bus.wait(lambda: False, 1.2, proc)
        assert all(m.seq == 25 for m in bus.states[n:])
        assert bus.states[-1].utime - bus.states[0].utime == 25 * 1000  # simulated ms
    finally:
        rc, err = stop(proc)
    assert rc == 0, err


def test_urls_without_ttl0_are_refused():
    with pytest.raises(ValueError, match="ttl=0"):
        check_url("udpm://239.255.76.67:7667")
    with pytest.raises(ValueError, match="ttl=0"):
        check_url("udpm://239.255.76.67:7667?ttl=1")
    assert check_url("udpm://239.255.76.67:7667?ttl=0")


def test_sim_help_and_bad_object():
    r = subprocess.run([sys.executable, "-m", "dexhand", "sim", "--help"], capture_output=True,
                       text=True, timeout=60)
    assert r.returncode == 0 and "--lockstep" in r.stdout and "ttl=0" in r.stdout
    r = subprocess.run([sys.executable, "-m", "dexhand", "sim", "--lcm", "--object", "teapot"],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "unknown object 'teapot'" in r.stderr


def test_sim_without_lcm_is_a_clear_error():
    r = subprocess.run([sys.executable, "-m", "dexhand", "sim"], capture_output=True, text=True,
                       timeout=60)
    assert r.returncode == 2 and "pass --lcm" in r.stderr


@pytest.mark.parametrize("host", HOSTS)
def test_command_watchdog_falls_back_to_the_pretension_when_commands_stop(host):
    """Issue 12 item 4: when the daemon died the simulated hand applied its last tensions
    forever; a hardware driver falls back to a safe command. After --command-timeout (0.25 s)
    without a HAND_COMMAND the tensions go to the pretension (2 N, ControllerConfig's)."""
    url = lcm_test_url()
    bus = Bus(url)
    proc = start(url, "--object", "none", *HOSTS[host])
    try:
        assert bus.wait(lambda: len(bus.states) >= 20, 60, proc), "no HAND_STATE"
        T = np.ones(32)
        T[TENDON] = 20.0

        def raised():
            bus.command(T, bus.states[-1].seq)
            return bus.states[-1].tendon_tension[TENDON] > 15.0
        assert bus.wait(raised, 30, proc), "HAND_COMMAND did not raise the tendon's tension"
        # No more commands: every tendon settles at the 2 N pretension (the 1 N ones rise).
        assert bus.wait(lambda: abs(bus.states[-1].tendon_tension[TENDON] - 2.0) < 0.6
                        and abs(bus.states[-1].tendon_tension[0] - 2.0) < 0.6, 30, proc), \
            bus.states[-1].tendon_tension
    finally:
        rc, err = stop(proc)
    assert rc == 0, err
    m = re.search(r"command watchdog: (\d+) fall-backs to 2 N", err)
    assert m and int(m.group(1)) >= 1, err


@pytest.mark.parametrize("host", HOSTS)
def test_sim_does_not_read_back_its_own_states_and_peers_still_get_them(host):
    """Issue 12 (noticed): the simulator received its own HAND_STATE and OBJECT_STATE
    (multicast loop), two useless reads a tick. The kernel now drops datagrams from the
    simulator's own sending port before its receiver reads them (a BPF socket filter), and
    only those: this test's listener on the same URL gets every state, and the simulator
    reads exactly the datagrams this test sent it (its port is its own: nothing else is
    on it)."""
    url = lcm_test_url()
    bus = Bus(url)
    proc = start(url, "--object", "none", *HOSTS[host])
    sent = 0
    try:
        assert bus.wait(lambda: len(bus.states) >= 20, 60, proc), "no HAND_STATE"
        T = np.full(32, 2.0)
        for _ in range(50):
            bus.command(T, bus.states[-1].seq)
            sent += 1
            bus.wait(lambda: False, 0.01)
        assert bus.wait(lambda: len(bus.states) >= 500, 60, proc)
    finally:
        rc, err = stop(proc)
    assert rc == 0, err
    m = re.search(r"(\d+) datagrams read \((\d+) refused, (\d+) on other channels; own states "
                  r"filtered by the kernel\)", err)
    assert m, err
    n_states = int(re.search(r"(\d+) states sent", err).group(1))
    # Before: about 2 datagrams a tick more (its own HAND_STATE and OBJECT_STATE).
    assert int(m.group(1)) == sent and int(m.group(3)) == 0, (m.groups(), sent, n_states)
    assert n_states >= 500 and len(bus.objects) >= 400


@pytest.mark.parametrize("host", HOSTS)
def test_sim_keeps_no_recording_without_record_and_streams_with_it(tmp_path, host):
    """Issue 12 item 3: without --record nothing is kept (the recorder is drained every 100
    ticks); with it the run is streamed and reads back tick for tick."""
    from dexhand.sim.recording import Recording

    url = lcm_test_url()
    bus = Bus(url)
    path = tmp_path / "run.dhrec"
    proc = start(url, "--object", "none", "--record", str(path), *HOSTS[host])
    try:
        assert bus.wait(lambda: len(bus.states) >= 450, 90, proc), "no HAND_STATE"
    finally:
        rc, err = stop(proc)
    assert rc == 0, err
    rec = Recording.load(path)
    n = int(re.search(r"streamed to .* \((\d+) ticks\)", err).group(1))
    assert len(rec) == n >= 400
    assert np.all(np.diff(rec.t) > 0) and rec.t[0] == 0.0
    assert rec.q.shape == (n, 16) and rec.mode.dtype == np.int64


@pytest.mark.parametrize("host", HOSTS)
def test_the_placer_holds_the_object_until_the_first_command_in_hold(tmp_path, host):
    """sim_runner --task-plant --open-hand (the grasp from an open hand over LCM,
    dexhand/sim/placer.py): the hand open around the block, the block held by the placer
    while the commands are CLOSE, let go before the first tick that applies a HOLD command,
    on both hosts. The commands are 1 N on every tendon (the tendons' minimum: no finger
    reaches the block, 2 mm away or more), so the placer alone holds it: it stays within
    0.5 mm while CLOSE (2 weights of force bound against 1 of gravity), and falls (to the
    task table under it) once let go: more than 2 mm below within 0.3 s of simulated time
    (free fall: 441 mm). The recording's command mode is CLOSE before the release tick the
    log names and HOLD from it."""
    from dexhand.sim.recording import Recording
    from dexhand_lcm import hand_command_t

    url = lcm_test_url()
    bus = Bus(url)
    rec = tmp_path / "sim.rec"
    proc = subprocess.Popen([sys.executable, "-m", "dexhand.bus.sim_runner", "--url", url,
                             "--duration", "120", "--task-plant", "--object", "block",
                             "--open-hand", "0.02,0.002", "--record", str(rec), *HOSTS[host]],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    T = np.ones(32)
    try:
        assert bus.wait(lambda: len(bus.objects) >= 20, 60, proc), \
            f"no OBJECT_STATE from dexhand sim; stderr: {proc.stderr and stop(proc)[1]}"
        z0 = bus.objects[-1].position[2]

        def sent(mode, until):
            bus.command(T, bus.states[-1].seq, mode=mode)
            return until()
        n0 = len(bus.objects)
        assert bus.wait(lambda: sent(hand_command_t.MODE_CLOSE, lambda: len(bus.objects) >= n0 + 300),
                        60, proc)
        held = max(abs(o.position[2] - z0) for o in bus.objects[n0:])
        assert held < 5e-4, held
        n1 = len(bus.objects)
        assert bus.wait(lambda: sent(hand_command_t.MODE_HOLD, lambda: len(bus.objects) >= n1 + 300),
                        60, proc)
        fell = z0 - min(o.position[2] for o in bus.objects[n1:])
        assert fell > 2e-3, fell
    finally:
        rc, err = stop(proc)
    assert rc == 0, err
    assert f"({'C++' if host == 'cpp' else 'Python'} host)" in err, err
    m = re.search(r"placer let go at tick (\d+)", err)
    assert m, err
    k = int(m.group(1))
    a = Recording.load(rec).arrays
    ticks = np.round(a["t"] / 1e-3).astype(int)
    i = int(np.searchsorted(ticks, k))
    assert ticks[i] == k
    mode = a["mode"]
    assert mode[i] == hand_command_t.MODE_HOLD, mode[i - 3:i + 3]
    before = mode[:i][mode[:i] >= 0]
    assert len(before) and (before == hand_command_t.MODE_CLOSE).all(), np.unique(before)
