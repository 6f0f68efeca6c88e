"""dexhand-daemon end to end: the daemon and `dexhand sim --lcm` as separate processes on
udpm with ttl=0 on loopback (each test on its own port), recorded with the project logger (dexhand.bus.logger).

Timing bounds and why (this host stalls 10-140 ms at random; 2 shared cores):
- every wait is bounded (process start-up: pybullet loads in 1-3 s; 30 s bound);
- SAFE after the sim is killed in HOLD: the watchdog rides through (the last HOLD command
  held) to timeout + ride_through = 170 ms after the last state, then trips, plus one
  tick; measured at the logger, which itself may be delayed by a stall, so the bound is
  170 ms + 2 ms when no host stall was counted, else 170 ms + 150 ms (the worst stall);
- overruns: a tick overruns only if the host stalls inside it (compute p99 ~80 us, the
  state wait ends at 0.85 of the period); the bare 1 kHz loop here is late in up to ~7 %
  of periods, so overruns are bounded by 10 % of ticks (and reported).
"""

from __future__ import annotations

import os
import random
import re
import shutil
import signal
import struct
import subprocess
import sys
import time
import zipfile

import numpy as np
import pytest

import dexhand
from dexhand.bus import logs, procs
from dexhand.bus.task_client import TaskClient

from conftest import lcm_test_url



def _built() -> bool:
    try:
        procs.daemon_path()
        return True
    except FileNotFoundError:
        return False


pytestmark = pytest.mark.skipif(not _built(), reason="dexhand-daemon not built")

def new_url() -> str:
    return lcm_test_url()


class Pair:
    """logger + daemon (+ sim), all stopped at the end by pid."""

    def __init__(self, tmp_path, url=None):
        self.url = url or new_url()
        self.tmp = tmp_path
        self.log_path = tmp_path / "run.lcmlog"
        self.logger = procs.start_logger(self.url, self.log_path)
        self.daemon = procs.start_daemon(self.url, log=tmp_path / "daemon.log")
        self.sims: list[subprocess.Popen] = []
        self.tc = TaskClient(self.url)
        assert self.tc.wait_stats(lambda s: True, 15), self.daemon_log()

    def start_sim(self, extra=None):
        p = procs.start_sim(self.url, log=self.tmp / f"sim{len(self.sims)}.log", extra=extra)
        self.sims.append(p)
        return p

    def daemon_log(self) -> str:
        return (self.tmp / "daemon.log").read_text() if (self.tmp / "daemon.log").exists() else ""

    def grasp(self):
        """CLOSE before the sim starts (the block falls in IDLE), HOLD once the daemon held."""
        self.tc.mode("CLOSE")
        self.start_sim()
        assert self.tc.wait_status(lambda s: s.mode == 2, 30), self.daemon_log()
        self.tc.mode("HOLD")

    def stop(self):
        self.tc.close()
        return procs.stop_session(*self.sims, self.daemon, logger=self.logger, linger=0.2)[-1]


@pytest.fixture
def pair(tmp_path):
    p = Pair(tmp_path)
    yield p
    p.stop()


def test_daemon_help_and_bad_config(tmp_path):
    r = subprocess.run([str(procs.daemon_path()), "--help"], capture_output=True, text=True, timeout=10)
    assert r.returncode == 0 and "--urdf" in r.stdout and "--config" in r.stdout
    bad = tmp_path / "bad.yaml"
    bad.write_text("controller:\n  kp_position: -3\n")
    r = subprocess.run([str(procs.daemon_path()), "--urdf", str(procs.default_urdf()), "--config",
                        str(bad)], capture_output=True, text=True, timeout=20)
    assert r.returncode == 2
    assert "bad.yaml:2" in r.stderr and "controller.kp_position" in r.stderr and "allowed" in r.stderr
    bad.write_text("daemon:\n  lcm_url: 'udpm://239.255.76.67:7667'\n")
    r = subprocess.run([str(procs.daemon_path()), "--urdf", str(procs.default_urdf()), "--config",
                        str(bad)], capture_output=True, text=True, timeout=20)
    assert r.returncode == 2 and "ttl=0" in r.stderr


def test_close_then_hold_holds_the_block_and_answers_every_state(pair):
    from dexhand.bus.udpm import Bus

    pair.grasp()
    assert pair.tc.wait_status(lambda s: s.mode == 2, 5)
    # Hold for 3000 of the sim's states (3 s of its time at 1 kHz), counted here, not 3 s
    # of wall time: under load the sim ran at 0.2x real time (674 states in 3 s). At least
    # 3 s of wall time too, as before; bounded at 120 s.
    seen = [0]
    bus = Bus(pair.url)
    bus.subscribe("HAND_STATE", lambda ch, data: seen.__setitem__(0, seen[0] + 1))
    t0 = time.monotonic()
    while (seen[0] < 3000 or time.monotonic() < t0 + 3.0) and time.monotonic() < t0 + 120:
        bus.handle_timeout(50)
    bus.close()
    assert seen[0] >= 3000, (seen[0], pair.daemon_log())
    st = pair.tc.status
    assert st.mode == 2
    assert sum(c.in_contact for c in st.contacts) >= 3
    rc = pair.stop()
    assert rc == 0, pair.daemon_log()
    log = logs.read_log(pair.log_path)
    res = logs.analyse(log)
    stats = res["stats"]
    # The block is held: from the switch to HOLD to the end it moved by less than 5 mm.
    hold_t = next(u for u, m in log["GRASP_STATUS"] if m.mode == 2)
    z_hold = next(m.position[2] for u, m in log["OBJECT_STATE"] if u >= hold_t)
    z_end = log["OBJECT_STATE"][-1][1].position[2]
    assert abs(z_end - z_hold) < 0.005, (z_hold, z_end)
    # HAND_COMMAND answers every HAND_STATE: those not answered are the ones the daemon
    # counted as skipped (a newer one came first) or lost (none here with 4 MiB buffers).
    assert res["states"] > 1000
    assert res["unanswered"] <= stats["skipped_states"] + 2, (res, stats)
    assert res["command_seq_gaps"] == 0
    assert stats["overruns"] <= 0.1 * stats["ticks"], stats
    # At start-up the first HAND_STATE may come before the first OBJECT_STATE, and CLOSE
    # needs the object: the controller rejects that tick (safe command). Under load also:
    # the sim sends HAND_STATE then OBJECT_STATE each tick, so after a pause of the sim
    # longer than stale_after (20 ms) the first fresh state meets an object received over
    # 20 ms ago, and the controller's input check rejects that one tick (object stale,
    # input_check.cpp); a stall of the daemon's loop past 20 ms (a host stall) does the
    # same to the state. Each such event (pauses of OBJECT_STATE over 18 ms at the logger:
    # 20 ms less the logger's and the daemon's receive-time jitter; the daemon's host
    # stalls) may explain one rejection. Nothing else. (Measured at load ~13: 8
    # rejections after start-up, each within 15 ms of an object pause of 20.5-47.6 ms;
    # 23 such pauses in that run.)
    obj_t = [u for u, _ in log["OBJECT_STATE"]]
    pauses = sum(1 for a, b in zip(obj_t, obj_t[1:]) if b - a > 18_000)
    assert stats["rejected_inputs"] <= 5 + pauses + stats["host_stalls"], \
        ({k: v for k, v in stats.items() if k.startswith("rejected")}, pauses, stats["host_stalls"])
    # The loop allocated nothing in any tick (the daemon's own malloc guard, self-checked).
    text = pair.daemon_log()
    assert "allocations in ticks: 0" in text and "allocation guard is not active" not in text, text
    print(f"\n[e2e] {res['states']} states, {res['unanswered']} unanswered "
          f"(skipped {stats['skipped_states']}), round trip p50 {res.get('rtt_p50_us', 0):.0f} us "
          f"p99 {res.get('rtt_p99_us', 0):.0f} us; overruns {stats['overruns']} / {stats['ticks']}; "
          f"z {z_hold:.4f} -> {z_end:.4f}; rejected {stats['rejected_inputs']} (sim pauses > 18 ms "
          f"{pauses}, host stalls {stats['host_stalls']})")


def test_watchdog_safe_when_the_sim_dies_and_recovers_with_a_new_one(pair):
    pair.grasp()
    assert pair.tc.wait_stats(lambda s: s.watchdog_state == 0, 5)
    assert pair.tc.wait_status(lambda s: s.mode == 2, 10)  # HOLD: the mode that rides through
    time.sleep(0.5)
    pair.sims[0].kill()
    pair.sims[0].wait(10)
    assert pair.tc.wait_stats(lambda s: s.watchdog_state == 1, 5)
    time.sleep(0.5)  # > resume_within: the task is not resumed
    pair.start_sim()
    assert pair.tc.wait_stats(lambda s: s.watchdog_state == 0, 30), pair.daemon_log()
    assert pair.tc.wait_status(lambda s: s.mode == 0, 5)  # long gap -> IDLE
    time.sleep(0.3)
    assert pair.stop() == 0
    log = logs.read_log(pair.log_path)
    states = log["HAND_STATE"]
    cmds = log["HAND_COMMAND"]
    # The last state of the first sim: the first seq drop marks the new sim.
    seqs = [m.seq for _, m in states]
    cut = next(i for i in range(1, len(seqs)) if seqs[i] < seqs[i - 1])
    t_last = states[cut - 1][0]
    first_safe = next(u for u, m in cmds if u > t_last and m.mode == 5)
    delay_ms = (first_safe - t_last) * 1e-3
    stats = log["CONTROLLER_STATS"][-1][1]
    # config/daemon.yaml: timeout 20 ms + ride_through 150 ms, in HOLD (the sim was killed
    # holding the block): the last HOLD command is held until then.
    window = 20.0 + 150.0
    bound = window + (150.0 if stats.host_stalls else 2.0)
    assert delay_ms <= bound, (delay_ms, stats.host_stalls)
    assert delay_ms >= window - 1.0, delay_ms  # not before the ride-through ends
    # Until then: the command that answered the last state, repeated unchanged (HOLD).
    t_answer, answer = next((u, m) for u, m in cmds if m.state_seq == seqs[cut - 1])
    held = [m for u, m in cmds if t_answer < u < first_safe]
    assert held and all(
        m.mode == 2 and m.state_seq == seqs[cut - 1] and
        list(m.tendon_tension) == list(answer.tendon_tension) for m in held), \
        sorted({(m.mode, m.state_seq) for m in held})
    assert stats.watchdog_trips >= 1 and stats.ride_throughs >= 0
    # Every command between the trip and the new sim is the safe one (pretension).
    t_new = states[cut][0]
    between = [m for u, m in cmds if first_safe <= u < t_new]
    assert between and all(m.mode == 5 and max(m.tendon_tension) <= 2.0 + 1e-9 for m in between)
    # While the new sim runs (it is stopped first at the end): commands in IDLE.
    t_end = states[-1][0]
    after = [m for u, m in cmds if t_new + 100_000 < u < t_end]
    modes, in_pauses = _modes_outside_pauses(log, t_new + 100_000, t_end, t_new)
    assert len(after) > 100 and modes == {0} and in_pauses <= {0, 5}, (modes, in_pauses)
    print(f"\n[watchdog] SAFE {delay_ms:.1f} ms after the last state (timeout 20 ms + ride "
          f"through 150 ms; {len(held)} HOLD commands held); "
          f"host stalls {stats.host_stalls}")


def _state_gaps(log, since_utime: int, min_us: int = 30_000):
    """(utime before, utime after, seq before) of each pause in the sim's HAND_STATEs longer
    than min_us from 100 ms before since_utime, by the logger's kernel receive times (SO_TIMESTAMP: a
    stall of the logger itself does not move them). Forged states (out of range) are not
    the sim's and are left out."""
    real = [(u, m) for u, m in log["HAND_STATE"]
            if u >= since_utime - 100_000 and all(abs(q) < 10.0 for q in m.q)]
    return [(a, b, ma.seq) for (a, ma), (b, _) in zip(real, real[1:]) if b - a > min_us]


def _modes_outside_pauses(log, t_from: int, t_to: int, since: int) -> tuple[set, set]:
    """(modes of the commands in (t_from, t_to), modes of those among them sent inside a
    pause of the sim's states long enough for the watchdog: from 18 ms in to 5 ms after its
    end). Under load the simulator stalls 20 ms or more at random; in IDLE a stall goes
    SAFE at the 20 ms timeout (no ride-through there), so SAFE there is right, not a fault."""
    pauses = [(a, b) for a, b, _ in _state_gaps(log, since, min_us=18_000)]
    out, excused = set(), set()
    for u, m in log["HAND_COMMAND"]:
        if not t_from < u < t_to:
            continue
        if any(a + 18_000 <= u <= b + 5_000 for a, b in pauses):
            excused.add(m.mode)
        else:
            out.add(m.mode)
    return out, excused


def _stall_sim(pid: int, seconds: float) -> None:
    """A VM stall of the simulator alone: SIGSTOP, then SIGCONT (at least seconds later)."""
    os.kill(pid, signal.SIGSTOP)
    try:
        time.sleep(seconds)
    finally:
        os.kill(pid, signal.SIGCONT)


def test_watchdog_rides_through_a_stalled_sim_holding_the_last_hold_command(pair):
    """The soak's trips (issue 12): the simulator stalled ~100 ms and the daemon sent the
    pretension alone for the stall. With watchdog.ride_through (150 ms) the daemon holds
    its last HOLD command, as a hand driver holds a late packet's set-point.

    The sim is SIGSTOPped for 100 ms, up to 6 times. A stall of this test's process can
    lengthen a pause, so each pause is measured at the logger (kernel receive times) and
    only pauses of 40-140 ms are judged: the daemon sees at most one timeout (20 ms, else
    it counts a host stall and extends) later, below its 170 ms window. Nothing here is a
    wall-clock pass criterion: a longer pause is skipped, not failed."""
    pair.grasp()
    assert pair.tc.wait_status(lambda s: s.mode == 2, 10)
    time.sleep(0.5)
    sim = pair.sims[0]
    since = int(time.time() * 1e6)
    for _ in range(6):
        _stall_sim(sim.pid, 0.1)
        time.sleep(0.4)  # the grasp settles; > resume_within between pauses
    stats = pair.tc.stats
    assert pair.stop() == 0, pair.daemon_log()
    log = logs.read_log(pair.log_path)
    gaps = _state_gaps(log, since)
    judged = [(a, b, seq) for a, b, seq in gaps if 40_000 <= b - a <= 140_000]
    assert judged, [(b - a) * 1e-3 for a, b, _ in gaps]
    cmds = log["HAND_COMMAND"]
    for a, b, seq in judged:
        inside = [(u, m) for u, m in cmds if a < u < b]
        # No SAFE: every command in the pause is the answer to the last state, in HOLD,
        # and some came past the 20 ms timeout (where SAFE was sent before).
        assert inside and all(m.mode == 2 and m.state_seq == seq for _, m in inside), \
            sorted({(m.mode, m.state_seq - seq) for _, m in inside})
        assert any(u > a + 25_000 for u, _ in inside)
        answer = next(m for u, m in cmds if m.state_seq == seq)
        assert all(list(m.tendon_tension) == list(answer.tendon_tension) for _, m in inside)
    assert stats.ride_throughs >= len(judged), (stats.ride_throughs, len(judged))
    # Each ridden-through gap is at most the window (20 + 150 ms).
    assert 0.0 < stats.ride_through_max_us <= 170_000.0 + 1000.0
    # The block stayed held: within 5 mm of where it was before the pauses.
    obj = [(u, m) for u, m in log["OBJECT_STATE"] if all(abs(x) < 10 for x in m.position)]
    z0 = next(m.position[2] for u, m in obj if u >= since)
    assert abs(obj[-1][1].position[2] - z0) < 0.005, (z0, obj[-1][1].position[2])
    print(f"\n[ride-through] pauses {[round((b - a) * 1e-3) for a, b, _ in gaps]} ms, "
          f"{len(judged)} judged; daemon: {stats.ride_throughs} ride-throughs (longest "
          f"{stats.ride_through_max_us * 1e-3:.1f} ms), {stats.watchdog_trips} trips, "
          f"{stats.host_stalls} host stalls")


def test_watchdog_goes_safe_when_a_stall_outlasts_the_ride_through_forged_states_or_not(pair):
    """Stale beyond the window still goes SAFE: the sim is stopped for 400 ms while this
    test floods out-of-range HAND_STATEs with far-future seqs (issue 12 item 6's forgeries).
    They are refused and must not extend the ride-through: the last HOLD command is held
    from the last valid state until timeout + ride_through (170 ms), then SAFE, and the gap
    (> resume_within) ends in IDLE. The lower bound is exact (the daemon cannot send SAFE
    before 170 ms after it took the state the logger stamped); SAFE must come before the
    sim resumes (400 ms: a daemon stall of up to 230 ms is allowed for)."""
    import lcm
    from dexhand_lcm import hand_state_t

    pair.grasp()
    assert pair.tc.wait_status(lambda s: s.mode == 2, 10)
    time.sleep(0.5)
    sim = pair.sims[0]
    lc = lcm.LCM(pair.url)
    last_seq = pair.tc.stats.ticks  # any number: the forged seqs are far ahead of the sim's
    forged = hand_state_t()
    forged.num_joints, forged.num_tendons = 16, 32
    forged.q = [1e9] * 16
    forged.qd = [0.0] * 16
    forged.tendon_tension = [3.0] * 32
    since = int(time.time() * 1e6)
    os.kill(sim.pid, signal.SIGSTOP)
    sent = 0
    try:
        t_end = time.monotonic() + 0.4
        while time.monotonic() < t_end:
            forged.seq = last_seq + 10**9 + sent
            forged.utime = int(time.time() * 1e6) + 10**9
            lc.publish("HAND_STATE", forged.encode())
            sent += 1
            time.sleep(0.001)
    finally:
        os.kill(sim.pid, signal.SIGCONT)
    time.sleep(0.6)
    stats = pair.tc.stats
    assert pair.stop() == 0, pair.daemon_log()
    log = logs.read_log(pair.log_path)
    all_gaps = _state_gaps(log, since)
    gaps = [g for g in all_gaps if g[1] - g[0] >= 400_000]
    assert len(gaps) == 1, [(b - a) * 1e-3 for a, b, _ in all_gaps]
    a, b, seq = gaps[0]
    inside = [(u, m) for u, m in log["HAND_COMMAND"] if a < u < b]
    first_safe = next(u for u, m in inside if m.mode == 5)
    before = [m for u, m in inside if u < first_safe]
    after = [m for u, m in inside if u >= first_safe]
    assert (first_safe - a) * 1e-3 >= 170.0 - 1.0, (first_safe - a) * 1e-3
    assert before and all(m.mode == 2 and m.state_seq == seq for m in before)
    assert after and all(m.mode == 5 and max(m.tendon_tension) <= 2.0 + 1e-9 for m in after)
    assert stats.watchdog_trips >= 1 and stats.rejected_out_of_range >= sent // 2, \
        (stats.watchdog_trips, stats.rejected_out_of_range, sent)
    # The gap was longer than resume_within (200 ms): IDLE once the sim is back (up to its
    # last state: the daemon's last command at shut-down is SAFE).
    t_end = log["HAND_STATE"][-1][0]
    modes, in_pauses = _modes_outside_pauses(log, b + 100_000, t_end, b)
    assert modes == {0} and in_pauses <= {0, 5}, (modes, in_pauses)
    print(f"\n[ride-through] SAFE {(first_safe - a) * 1e-3:.1f} ms after the last valid state "
          f"(window 170 ms), {sent} forged states sent, {stats.rejected_out_of_range} refused")


def test_estop_during_a_ride_through_is_safe_at_once(pair):
    """ESTOP while the daemon rides through a late state: SAFE from the tick that takes it,
    not at the end of the window (a ride-through repeats the last HOLD command). The sim is
    stopped for 300 ms and the ESTOP sent 50 ms in; a try is judged only if the logger saw
    the TASK_COMMAND within 100 ms of the last state (a stall of this test can send it
    later, where the trip at 170 ms would make SAFE anyway): then a SAFE command comes
    before the trip could have made one, and no HOLD command after it."""
    pair.grasp()
    assert pair.tc.wait_status(lambda s: s.mode == 2, 10)
    time.sleep(0.5)
    sim = pair.sims[0]
    since = int(time.time() * 1e6)
    os.kill(sim.pid, signal.SIGSTOP)
    try:
        time.sleep(0.05)
        pair.tc.estop()
        time.sleep(0.25)
    finally:
        os.kill(sim.pid, signal.SIGCONT)
    time.sleep(0.3)
    assert pair.stop() == 0, pair.daemon_log()
    log = logs.read_log(pair.log_path)
    gaps = [g for g in _state_gaps(log, since) if g[1] - g[0] >= 290_000]
    assert len(gaps) == 1, gaps
    a, b, seq = gaps[0]
    t_estop = next(u for u, m in log["TASK_COMMAND"] if m.request == 1)
    if not a < t_estop < a + 100_000:
        pytest.skip(f"the ESTOP left {(t_estop - a) * 1e-3:.0f} ms after the last state (a stall)")
    after = [(u, m) for u, m in log["HAND_COMMAND"] if t_estop < u < b]
    first_safe = next(u for u, m in after if m.mode == 5)
    assert first_safe < a + 165_000, (first_safe - a) * 1e-3  # the trip is at 170 ms
    assert all(m.mode == 5 for u, m in after if u >= first_safe)
    print(f"\n[ride-through] ESTOP {(t_estop - a) * 1e-3:.0f} ms into the pause, SAFE "
          f"{(first_safe - t_estop) * 1e-3:.1f} ms after it")


def test_estop_latches_until_reset(pair):
    pair.grasp()
    time.sleep(0.3)
    pair.tc.estop()
    assert pair.tc.wait_stats(lambda s: s.watchdog_state == 2, 5)
    assert pair.tc.wait_status(lambda s: s.mode == 5, 5)
    pair.tc.mode("CLOSE")  # refused while estopped
    time.sleep(0.3)
    assert pair.tc.status.mode == 5
    pair.tc.reset()
    assert pair.tc.wait_status(lambda s: s.mode == 0, 5)
    assert pair.tc.wait_stats(lambda s: s.watchdog_state == 0, 5)
    pair.tc.mode("CLOSE")
    assert pair.tc.wait_status(lambda s: s.mode in (1, 2), 5)
    assert pair.stop() == 0
    log = logs.read_log(pair.log_path)
    t_estop = next(u for u, m in log.get("TASK_COMMAND", []) if m.request == 1)
    safe = [m for u, m in log["HAND_COMMAND"] if u > t_estop + 50_000][:200]
    assert safe and all(m.mode == 5 for m in safe)


def _fuzz_bytes(rng: random.Random, valid: list[bytes]) -> bytes:
    kind = rng.randrange(4)
    base = rng.choice(valid)
    if kind == 0:
        return bytes(rng.randrange(256) for _ in range(rng.randrange(0, 700)))
    if kind == 1:
        return base[: rng.randrange(len(base))]
    if kind == 2:  # flip bytes inside a valid message (sizes, values, fingerprint)
        b = bytearray(base)
        for _ in range(rng.randrange(1, 8)):
            b[rng.randrange(len(b))] = rng.randrange(256)
        return bytes(b)
    return base + bytes(rng.randrange(1, 16))  # trailing bytes


def _out_of_range_messages(rng: random.Random):
    from dexhand_lcm import hand_state_t, object_state_t

    from dexhand.bus.task_client import make_task

    out = []
    for _ in range(50):
        m = hand_state_t()
        m.utime = rng.randrange(1 << 40)
        m.seq = rng.randrange(-5, 1 << 20)
        m.num_joints = 16
        m.q = [rng.choice([float("nan"), float("inf"), 1e9, -1e9, rng.uniform(-10, 10)]) for _ in range(16)]
        m.qd = [rng.uniform(-1e4, 1e4) for _ in range(16)]
        m.num_tendons = 32
        m.tendon_tension = [rng.choice([1e6, -50.0, float("nan"), 3.0]) for _ in range(32)]
        out.append(("HAND_STATE", m.encode()))
        o = object_state_t()
        o.utime, o.seq, o.valid = rng.randrange(1 << 40), rng.randrange(1 << 20), True
        o.position = [rng.choice([float("nan"), 1e3, 0.0]) for _ in range(3)]
        o.quaternion = [rng.uniform(-3, 3) for _ in range(4)]
        o.linear_velocity = [0.0] * 3
        o.angular_velocity = [1e9, 0.0, 0.0]
        out.append(("OBJECT_STATE", o.encode()))
        t = make_task(rng.randrange(-3, 6), rng.randrange(-3, 9), grip=rng.choice([float("nan"), -1.0, 1e9, 3.0]),
                      slip_threshold=rng.choice([float("inf"), -0.1, 0.3]))
        out.append(("TASK_COMMAND", t.encode()))
    return out


def test_fuzz_on_every_subscribed_channel_keeps_the_loop_and_the_limits(pair):
    import lcm
    from dexhand_lcm import hand_state_t

    pair.grasp()
    time.sleep(0.3)
    rng = random.Random(6)
    lc = lcm.LCM(pair.url)
    # Valid-format messages to mutate.
    m = hand_state_t()
    m.utime, m.seq, m.num_joints, m.q, m.qd = 1, 1, 16, [0.0] * 16, [0.0] * 16
    m.num_tendons, m.tendon_tension = 32, [2.0] * 32
    from dexhand.bus.task_client import make_task
    valid = [m.encode(), make_task(0, 2).encode()]
    oor = _out_of_range_messages(rng)
    sent = 0
    t_end = time.monotonic() + 3.0  # bounded: 3 s at up to ~1.5 kHz of bad messages
    while time.monotonic() < t_end:
        ch = rng.choice(["HAND_STATE", "OBJECT_STATE", "TASK_COMMAND"])
        if rng.random() < 0.3:
            ch, data = rng.choice(oor)
        else:
            data = _fuzz_bytes(rng, valid)
        lc.publish(ch, data)
        sent += 1
        if sent % 20 == 0:
            time.sleep(0.01)
    time.sleep(0.5)
    assert pair.daemon.poll() is None, pair.daemon_log()
    assert pair.tc.wait_stats(lambda s: s.rejected_inputs > 0, 5)
    s0 = pair.tc.stats.ticks
    time.sleep(0.3)
    assert pair.tc.stats.ticks > s0  # the loop still ticks
    assert pair.stop() == 0, pair.daemon_log()
    log = logs.read_log(pair.log_path)
    stats = log["CONTROLLER_STATS"][-1][1]
    hand = dexhand.utah_mit_hand()
    tmin, tmax = hand.tension_limits()
    T = np.array([m.tendon_tension for _, m in log["HAND_COMMAND"]])
    assert np.isfinite(T).all()
    assert (T >= tmin - 1e-9).all() and (T <= tmax + 1e-9).all()
    # Most bad messages are counted (a few may be lost on the way, or be accepted as a
    # harmless in-range task).
    assert stats.rejected_inputs >= 0.5 * sent, (stats.rejected_inputs, sent)
    print(f"\n[fuzz] {sent} bad messages sent, {stats.rejected_inputs} rejected; "
          f"{len(T)} commands within [{tmin.min():.1f}, {tmax.max():.1f}] N")


def test_lcm_spy_jar_has_every_type_and_spy_starts_under_xvfb(tmp_path):
    from dexhand.bus import tools

    jar = tools.jar_path()
    names = set(zipfile.ZipFile(jar).namelist())
    for t in logs.TYPES.values():
        assert f"dexhand_lcm/{t}.class" in names, t
    assert "dexhand_lcm/contact_status_t.class" in names
    if not shutil.which("Xvfb") or not shutil.which("java"):
        pytest.skip("Xvfb or java missing (scripts/bootstrap installs xvfb)")
    display = f":{90 + os.getpid() % 50}"
    xvfb = subprocess.Popen(["Xvfb", display, "-screen", "0", "1280x800x24", "-nolisten", "tcp"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        # Wait on events, not a fixed time (under load the JVM took over 6 s to print
        # anything): Xvfb's socket, then lcm-spy's scan result, each bounded generously.
        sock = f"/tmp/.X11-unix/X{display[1:]}"
        end = time.monotonic() + 30
        while not os.path.exists(sock) and xvfb.poll() is None and time.monotonic() < end:
            time.sleep(0.1)
        assert os.path.exists(sock), f"Xvfb {display} did not start (rc {xvfb.poll()})"
        cmd, env = tools.spy_command(new_url())
        env["DISPLAY"] = display
        out = tmp_path / "spy.log"
        found = f"Found {len(logs.TYPES) + 1} LCM types"  # + contact_status_t
        with open(out, "w") as f:
            spy = subprocess.Popen(cmd, env=env, stdout=f, stderr=subprocess.STDOUT)
        end = time.monotonic() + 120
        while found not in out.read_text() and spy.poll() is None and time.monotonic() < end:
            time.sleep(0.2)
        time.sleep(1.0)  # it keeps running past the scan (its window is up)
        alive = spy.poll() is None
        procs.stop(spy)
        text = out.read_text()
        assert alive, text
        # lcm-spy scans every jar on its classpath; its ClassDiscoverer reports classes of
        # the wheel's own third-party jars (jide, xmlgraphics) whose dependencies are not
        # there: diagnostics of the scan, not errors. Anything else must be clean.
        own = [ln for ln in text.splitlines()
               if not ln.startswith(("ClassDiscoverer", " ")) and ln.strip()]
        assert not [ln for ln in own if "Exception" in ln or "Error" in ln], own
        assert found in text, text
    finally:
        xvfb.terminate()
        xvfb.wait(5)


def test_demo_runs_its_tasks_on_the_daemon_and_writes_their_plots(tmp_path):
    # The README demo (dexhand.bus.demo) over LCM; the slip alone here (the twiddle over
    # LCM is test_task_lcm.py's): held through the 3 N pull, its summary and plot out.
    import io

    from dexhand.bus.demo import run_demo

    text = io.StringIO()
    out = run_demo(url=new_url(), out_dir=tmp_path, only=["slip"], out=text)
    assert out["slip"].held, text.getvalue()
    # the verdict is the task summary's (slip_summary: completed and held), as `dexhand run`'s
    assert out["slip"].completed and "MISSED" not in text.getvalue(), text.getvalue()
    assert "slip block: HELD" in text.getvalue() and "acknowledged: CLOSE in" in text.getvalue()
    assert (tmp_path / "slip.png").stat().st_size > 10_000


def test_sigterm_sends_a_last_safe_command_and_final_stats(tmp_path):
    import signal

    url = new_url()
    logger = procs.start_logger(url, tmp_path / "t.lcmlog")
    daemon = procs.start_daemon(url, log=tmp_path / "d.log")
    try:
        with TaskClient(url) as tc:
            assert tc.wait_stats(lambda s: True, 15)
        daemon.send_signal(signal.SIGTERM)
        assert daemon.wait(10) == 0, (tmp_path / "d.log").read_text()
        time.sleep(0.3)
    finally:
        procs.stop(daemon)
        procs.stop(logger)
    log = logs.read_log(tmp_path / "t.lcmlog")
    last_cmd = log["HAND_COMMAND"][-1]
    last_stats = log["CONTROLLER_STATS"][-1]
    assert last_cmd[1].mode == 5 and max(last_cmd[1].tendon_tension) <= 2.0 + 1e-9
    assert last_stats[0] >= last_cmd[0]  # the final stats come after the last command
    assert "stopped:" in (tmp_path / "d.log").read_text()


def test_counters_mean_what_they_say_and_count_by_category(tmp_path):
    """Issue 12 item 8. At 5 kHz with no input every tick waits 85 % of its 200 us period
    for a state: before, "overruns" counted those ticks (4,862 of 4,909); now overruns are
    ticks whose compute ran past the period (the no-input tick computes a repeated command,
    microseconds), and the wait shows in deadline_misses. Rejected inputs come by category
    (one malformed, one out of range, one out of order sent here) and so do dropped tasks.

    The out-of-order state is a seq one below an accepted one, sent right after it. A
    source silent for watchdog.resume_within (200 ms; before, the 20 ms timeout) may
    restart (InputBridge's OrderRules), and this back step (seq under 1000, utime going
    on) looks like a restart, so a stall of 200 ms of this process between the two sends,
    or of the daemon's receiver between taking them, turns it into a counted source
    restart. At 20 ms that was this test's flake under load (1 in ~11 runs). The pair is
    sent again (higher seqs) until one is judged out of order, and every back step is
    accounted for: out of order + source restarts (the daemon's log) = pairs sent."""
    from dexhand_lcm import hand_state_t

    from dexhand.bus.udpm import Bus

    def rejected(stats):
        return None if stats is None else {k: getattr(stats, k) for k in stats.__slots__
                                           if k.startswith("rejected")}

    url = new_url()
    logger = procs.start_logger(url, tmp_path / "c.lcmlog")
    daemon = procs.start_daemon(url, rate=5000, log=tmp_path / "d.log")
    pairs = 0
    try:
        with TaskClient(url) as tc:
            assert tc.wait_stats(lambda s: True, 15), (tmp_path / "d.log").read_text()
            bus = Bus(url)
            m = hand_state_t()
            m.num_joints, m.q, m.qd = 16, [0.0] * 16, [0.0] * 16
            m.num_tendons, m.tendon_tension = 32, [2.0] * 32
            while pairs < 5:
                pairs += 1
                base = 100 * pairs
                m.seq, m.utime = base, base
                bus.publish("HAND_STATE", m.encode())        # accepted
                m.seq, m.utime = base - 1, base + 1
                bus.publish("HAND_STATE", m.encode())        # out of order (or a restart)
                if tc.wait_stats(lambda s: s.rejected_out_of_order >= 1, 5):
                    break
            m.seq, m.utime, m.q = 1000, 1000, [50.0] * 16
            bus.publish("HAND_STATE", m.encode())            # out of range (q far past limits)
            bus.publish("HAND_STATE", b"\x00" * 7)           # malformed
            bus.close()
            assert tc.wait_stats(lambda s: s.rejected_malformed >= 1 and s.rejected_out_of_order >= 1
                                 and s.rejected_out_of_range >= 1, 30), (pairs, rejected(tc.stats))
            time.sleep(1.0)
        daemon.send_signal(__import__("signal").SIGINT)
        assert daemon.wait(10) == 0, (tmp_path / "d.log").read_text()
        time.sleep(0.3)
    finally:
        procs.stop(daemon)
        procs.stop(logger)
    s = logs.read_log(tmp_path / "c.lcmlog")["CONTROLLER_STATS"][-1][1]
    text = (tmp_path / "d.log").read_text()
    restarts = int(re.search(r"source restarts (\d+)", text).group(1))
    # Each pair's back step: judged out of order, or (the source silent 200 ms between the
    # two, by the daemon's clock) a restart. A pair whose out_of_order was slow to show
    # in the stats (5 s) adds to out_of_order, not restarts: hence >= 1, not == 1.
    assert s.rejected_out_of_order >= 1 and s.rejected_out_of_order + restarts == pairs, \
        (pairs, restarts, rejected(s))
    assert (s.rejected_malformed, s.rejected_out_of_range) == (1, 1), rejected(s)
    assert s.rejected_inputs == (s.rejected_malformed + s.rejected_bad_size + s.rejected_non_finite
                                 + s.rejected_out_of_range + s.rejected_out_of_order
                                 + s.rejected_by_controller + s.limit_violations)
    assert s.tasks_dropped == 0
    assert s.ticks > 1000
    # The designed wait makes most 5 kHz ticks end past their deadline; compute does not.
    assert s.overruns <= 0.1 * s.ticks, vars(s)
    assert s.deadline_misses >= s.overruns
    assert "deadline misses (state wait included)" in text and "tasks dropped 0" in text


def test_a_replayed_stream_after_a_pause_is_refused_and_the_real_one_goes_on(tmp_path):
    """The seq-restart hole (issue 12): the daemon took any back step after a 20 ms
    silence of the hand (watchdog.timeout) as a restart of its source, so a replayed
    HAND_STATE (a log played on the hand's URL) arriving in one of this VM's 20-190 ms
    stalls was stepped, and the real stream was then refused as out of order (its seq
    jumped by more than 1000 from the replay's) for another 20 ms. Now a restart must look
    like one (InputBridge's OrderRules: seq from the start, or utime going on by the
    silence) and is judged only after watchdog.resume_within (200 ms).

    A stream of real states (wall-clock utime, as the simulator sends), a pause of at least
    60 ms, 20 replayed states (seq 2000-2019 and utime 10 s in the past: a log from
    mid-run), then the real stream goes on. Expected, from what this test sent and
    whatever the pause's real length: no replayed seq is ever answered, all 20 are counted
    out of order, no restart, and every real state is answered or counted skipped. The old
    binary answers the replay (checked)."""
    from dexhand_lcm import hand_command_t, hand_state_t

    from dexhand.bus.udpm import Bus

    url = new_url()
    daemon = procs.start_daemon(url, log=tmp_path / "d.log")
    bus = Bus(url)
    answered: set[int] = set()
    bus.subscribe("HAND_COMMAND", lambda ch, data: answered.add(hand_command_t.decode(data).state_seq))
    m = hand_state_t()
    m.num_joints, m.q, m.qd = 16, [0.0] * 16, [0.0] * 16
    m.num_tendons, m.tendon_tension = 32, [2.0] * 32

    def send(seq, utime):
        m.seq, m.utime = seq, utime
        bus.publish("HAND_STATE", m.encode())
        time.sleep(0.001)
        while bus.handle_timeout(0) > 0:
            pass

    real = list(range(5000, 5050)) + list(range(5050, 5100))
    replay = list(range(2000, 2020))
    try:
        with TaskClient(url) as tc:
            assert tc.wait_stats(lambda s: True, 15), (tmp_path / "d.log").read_text()
            for seq in real[:50]:
                send(seq, int(time.time() * 1e6))
            time.sleep(0.06)  # past the old 20 ms window; its real length does not matter
            past = int(time.time() * 1e6) - 10_000_000
            for k, seq in enumerate(replay):
                send(seq, past + 1000 * k)
            for seq in real[50:]:
                send(seq, int(time.time() * 1e6))
            end = time.monotonic() + 15
            while real[-1] not in answered and time.monotonic() < end:
                bus.handle_timeout(50)
            assert real[-1] in answered, (tmp_path / "d.log").read_text()
            time.sleep(0.3)  # a CONTROLLER_STATS after the last answer (10 Hz)
            stats = tc.stats
            assert tc.wait_stats(lambda s: s.ticks > stats.ticks, 5)
            stats = tc.stats
        daemon.send_signal(signal.SIGINT)
        assert daemon.wait(10) == 0, (tmp_path / "d.log").read_text()
    finally:
        bus.close()
        procs.stop(daemon)
    text = (tmp_path / "d.log").read_text()
    assert not answered & set(replay), sorted(answered & set(replay))
    assert stats.rejected_out_of_order == len(replay), vars(stats)
    # Refused as restarts too when this process stalled past resume_within before them
    # (then judged as restarts that do not look like one), else as plain out of order.
    restarts = re.search(r"source restarts (\d+) \(refused (\d+)\)", text)
    assert restarts and int(restarts.group(1)) == 0 and int(restarts.group(2)) <= len(replay), text
    assert len(answered & set(real)) + stats.skipped_states == len(real), (len(answered), vars(stats))


def test_a_directory_as_config_and_zero_rate_or_duration_are_refused(tmp_path):
    """Issue 12 item 7: a directory given as --config started the daemon on every default;
    `dexhand daemon --rate 0 --duration 0` silently dropped both zeros (`if args.rate:`)."""
    r = subprocess.run([str(procs.daemon_path()), "--urdf", str(procs.default_urdf()), "--config",
                        str(tmp_path)], capture_output=True, text=True, timeout=20)
    assert r.returncode == 2 and "regular file" in r.stderr, r.stderr
    for flag, want in (("--rate", "--rate 0 is out of range"), ("--duration", "--duration must be > 0")):
        r = subprocess.run([sys.executable, "-m", "dexhand", "daemon", flag, "0", "--lcm-url",
                            new_url()], capture_output=True, text=True, timeout=30)
        assert r.returncode == 2 and want in r.stderr, (flag, r.returncode, r.stderr)
    r = subprocess.run([str(procs.daemon_path()), "--urdf", str(procs.default_urdf()), "--config",
                        str(procs.default_config()), "--lcm-url",
                        "udpm://239.255.76.67:7667?ttl=0&ttl=1"], capture_output=True, text=True,
                       timeout=20)
    assert r.returncode == 2 and "given twice" in r.stderr, r.stderr


def _rss_mb(pid: int) -> float:
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    return float("nan")


def test_packets_claiming_256_mib_do_not_grow_the_daemon(tmp_path):
    """Issue 12 item 1: LCM 1.5.3 allocated the size a fragment header claims (up to 256 MiB)
    and mlockall(MCL_FUTURE) faulted it in (one 131-byte packet: RSS +150 MB, 87 SAFE
    ticks). The daemon's own udpm receiver refuses the claim before storing anything:
    RSS within 20 MB (the issue's bound) after 200 such packets, each one counted."""
    url = new_url()
    daemon = procs.start_daemon(url, log=tmp_path / "d.log")
    try:
        with TaskClient(url) as tc:
            assert tc.wait_stats(lambda s: True, 15), (tmp_path / "d.log").read_text()
            before = _rss_mb(daemon.pid)
            r = subprocess.run([sys.executable, "scripts/hostile_udpm.py", "--url", url, "--kind",
                                "claim", "--count", "200", "--rate", "2000"],
                               capture_output=True, text=True, timeout=60)
            assert r.returncode == 0, r.stderr
            assert tc.wait_stats(lambda s: s.rejected_datagrams >= 150, 10), vars(tc.stats)
            r = subprocess.run([sys.executable, "scripts/hostile_udpm.py", "--url", url, "--kind",
                                "unterminated", "--count", "100"], capture_output=True, text=True,
                               timeout=60)
            assert r.returncode == 0, r.stderr
            time.sleep(0.5)
            after = _rss_mb(daemon.pid)
        assert daemon.poll() is None, (tmp_path / "d.log").read_text()
        assert after - before < 20.0, (before, after)
    finally:
        assert procs.stop(daemon) == 0
    text = (tmp_path / "d.log").read_text()
    m = re.search(r"too large (\d+), bad fragment", text)
    assert m and int(m.group(1)) >= 150, text  # loopback may drop a few under load
    m = re.search(r"bad channel (\d+)", text)
    assert m and int(m.group(1)) >= 50, text


def _config_with(tmp_path, **daemon_keys) -> "Path":
    """config/daemon.yaml with some daemon.* keys changed (top-level daemon keys only)."""
    text = procs.default_config().read_text()
    for key, value in daemon_keys.items():
        text, n = re.subn(rf"^(  {key}:)[^#\n]*", rf"\g<1> {value} ", text, count=1, flags=re.MULTILINE)
        assert n == 1, key
    path = tmp_path / "daemon.yaml"
    path.write_text(text)
    return path


@pytest.mark.parametrize("direct_io", ["true", "false"])
def test_every_state_is_answered_or_counted_skipped_on_both_io_paths(tmp_path, direct_io):
    """Issue 19: with direct I/O the loop reads the socket and sends HAND_COMMAND itself;
    without, a receive thread and a publisher thread do. Either way each accepted
    HAND_STATE is answered by a HAND_COMMAND echoing its seq, or counted as skipped (a newer
    one came before the loop took it): answered + skipped = sent, exactly, however the
    machine stalls (a stall only turns answers into skips). Expected counts come from what
    this test sent."""
    from dexhand_lcm import hand_command_t, hand_state_t

    from dexhand.bus.udpm import Bus

    url = new_url()
    config = _config_with(tmp_path, direct_io=direct_io)
    daemon = procs.start_daemon(url, config=config, log=tmp_path / "d.log")
    bus = Bus(url)
    answered: set[int] = set()
    bus.subscribe("HAND_COMMAND", lambda ch, data: answered.add(hand_command_t.decode(data).state_seq))
    n = 200
    try:
        with TaskClient(url) as tc:
            assert tc.wait_stats(lambda s: True, 15), (tmp_path / "d.log").read_text()
            m = hand_state_t()
            m.num_joints, m.q, m.qd = 16, [0.0] * 16, [0.0] * 16
            m.num_tendons, m.tendon_tension = 32, [2.0] * 32
            for k in range(1, n + 1):
                m.utime, m.seq = 1000 * k, k
                bus.publish("HAND_STATE", m.encode())
                time.sleep(0.001)
                while bus.handle_timeout(0) > 0:
                    pass
            # The last state cannot be skipped (nothing came after it): wait for its answer.
            end = time.monotonic() + 15
            while n not in answered and time.monotonic() < end:
                bus.handle_timeout(50)
            assert n in answered, (tmp_path / "d.log").read_text()
            assert tc.wait_stats(lambda s: s.utime > 0, 5)
            time.sleep(0.3)  # a CONTROLLER_STATS after the last answer (10 Hz)
            stats = tc.stats
            assert tc.wait_stats(lambda s: s.ticks > stats.ticks, 5)
            stats = tc.stats
        daemon.send_signal(__import__("signal").SIGINT)
        assert daemon.wait(10) == 0, (tmp_path / "d.log").read_text()
    finally:
        bus.close()
        procs.stop(daemon)
    text = (tmp_path / "d.log").read_text()
    mine = {s for s in answered if 1 <= s <= n}
    assert (stats.rejected_malformed, stats.rejected_bad_size, stats.rejected_non_finite,
            stats.rejected_out_of_range, stats.rejected_out_of_order) == (0, 0, 0, 0, 0), vars(stats)
    assert len(mine) + stats.skipped_states == n, (len(mine), vars(stats))
    assert len(mine) >= 1
    assert ("direct I/O (the loop reads the socket" in text) == (direct_io == "true"), text
    assert "allocations in ticks: 0" in text, text


def test_a_real_time_lever_not_granted_is_reported_at_start_and_in_the_stats(tmp_path):
    """Issue 19: each lever the daemon asks for and does not get is named at start and set
    in CONTROLLER_STATS.realtime_missing. A loop CPU no process may use (1023) cannot be
    granted on any machine: the pinning bit (16) must be set and the log must name it; the
    bits of the levers the log reports as granted must be clear."""
    url = new_url()
    config = _config_with(tmp_path, loop_cpu=1023)
    daemon = procs.start_daemon(url, config=config, log=tmp_path / "d.log")
    try:
        with TaskClient(url) as tc:
            assert tc.wait_stats(lambda s: True, 15), (tmp_path / "d.log").read_text()
            missing = tc.stats.realtime_missing
    finally:
        procs.stop(daemon)
    text = (tmp_path / "d.log").read_text()
    assert missing & 16, (missing, text)
    assert "loop CPU 1023 is not one this process may use" in text, text
    assert f"real-time levers missing (bits {missing}," in text, text
    if "0 us held" in text:
        assert not missing & 8, (missing, text)
    if "SCHED_FIFO 80, memory locked" in text:
        assert not missing & 3, (missing, text)


@pytest.mark.parametrize("direct_io", ["true", "false"])
def test_daemon_does_not_read_back_its_own_outputs_and_peers_still_get_them(tmp_path, direct_io):
    """Issues 12/19: the daemon read back its own HAND_COMMAND, GRASP_STATUS and
    CONTROLLER_STATS over the multicast loop (an hour's soak: 4.0 M of its 11.2 M datagrams
    read). The kernel now drops datagrams from the daemon's own sending ports (the loop's
    and the publisher's: both paths, direct I/O or not) before its receiver reads them, and
    only those: a plain LCM subscriber on the same URL gets every output, and the daemon
    reads exactly the datagrams this test sent it (the port is this test's own, by pid:
    nothing else is on it). Without the filter it would read one more datagram per
    HAND_COMMAND it sent, each counted as unsubscribed."""
    import lcm
    from dexhand_lcm import hand_command_t, hand_state_t

    from dexhand.bus.udpm import Bus

    url = new_url()
    config = _config_with(tmp_path, direct_io=direct_io)
    daemon = procs.start_daemon(url, config=config, log=tmp_path / "d.log")
    peer = lcm.LCM(procs.with_recv_buf(url))  # LCM's own receiver: independent of ours
    got = {"HAND_COMMAND": [], "GRASP_STATUS": 0, "CONTROLLER_STATS": 0}

    def on_command(ch, data):
        c = hand_command_t.decode(data)
        got["HAND_COMMAND"].append((c.seq, c.state_seq))

    def on_other(ch, data):
        got[ch] += 1

    peer.subscribe("HAND_COMMAND", on_command)
    peer.subscribe("GRASP_STATUS", on_other)
    peer.subscribe("CONTROLLER_STATS", on_other)
    bus = Bus(url)  # sends the states only (subscribes to nothing)
    n = 200
    try:
        m = hand_state_t()
        m.num_joints, m.q, m.qd = 16, [0.0] * 16, [0.0] * 16
        m.num_tendons, m.tendon_tension = 32, [2.0] * 32
        end = time.monotonic() + 20
        while got["CONTROLLER_STATS"] == 0 and time.monotonic() < end:
            peer.handle_timeout(50)
        assert got["CONTROLLER_STATS"] > 0, (tmp_path / "d.log").read_text()
        for k in range(1, n + 1):
            m.utime, m.seq = 1000 * k, k
            bus.publish("HAND_STATE", m.encode())
            time.sleep(0.001)
            while peer.handle_timeout(0) > 0:
                pass
        # The last state cannot be skipped (nothing came after it): once it is answered
        # the daemon has read all n.
        end = time.monotonic() + 15
        while all(s != n for _, s in got["HAND_COMMAND"]) and time.monotonic() < end:
            peer.handle_timeout(50)
        assert any(s == n for _, s in got["HAND_COMMAND"]), (tmp_path / "d.log").read_text()
        end = time.monotonic() + 0.5  # more outputs while the daemon runs on
        while time.monotonic() < end:
            peer.handle_timeout(50)
        daemon.send_signal(signal.SIGINT)
        assert daemon.wait(10) == 0, (tmp_path / "d.log").read_text()
    finally:
        bus.close()
        procs.stop(daemon)
    text = (tmp_path / "d.log").read_text()
    assert "own datagrams filtered by the kernel (its senders' ports" in text, text
    u = re.search(r"udpm: (\d+) datagrams, (\d+) messages, (\d+) unsubscribed; refused (\d+).*; own "
                  r"datagrams filtered by the kernel; (\d+) published through LCM", text)
    assert u, text
    datagrams, messages, unsubscribed, refused, fallbacks = map(int, u.groups())
    assert (datagrams, messages, unsubscribed, refused) == (n, n, 0, 0), (u.groups(), text)
    assert fallbacks == 0, text
    # The peer got the daemon's outputs from both senders: every HAND_COMMAND from the
    # first it saw to the last (seq counts each one the daemon sent; the loop's sender with
    # direct I/O, the publisher's without), GRASP_STATUS and CONTROLLER_STATS from the
    # publisher thread (100 Hz, 10 Hz; the test ran for > 0.7 s of states and waits).
    seqs = [c for c, _ in got["HAND_COMMAND"]]
    assert seqs == list(range(seqs[0], seqs[0] + len(seqs))), "HAND_COMMAND seq gaps at the peer"
    assert len(seqs) >= 500 and got["GRASP_STATUS"] >= 50, (len(seqs), got["GRASP_STATUS"])
    assert ("direct I/O (the loop reads the socket" in text) == (direct_io == "true"), text


def test_states_before_the_first_object_get_idles_command_not_a_fault(tmp_path):
    """Issue 14 (noticed at the last stop): in CLOSE before the simulator's first tick, the
    daemon stepped the first HAND_STATE when the tick's OBJECT_STATE (sent right after it)
    had not landed yet, and the controller's input check refused the object never received:
    one SAFE tick and one refusal "by the controller" in about half the task starts over LCM
    (measured with the logger: the command answering state 0 left 44-61 us after the state,
    before its object, in those runs; the others had the object first and no refusal). Now
    the states before the first object are answered with IDLE's command (mode IDLE, the
    pretension) and not stepped, for at most the states of controller.stale_after (20 at
    1 kHz: an object that old would be refused as stale anyway), after which a missing
    tracker is refused by the controller as before.

    Here this process is the hand: CLOSE, then 30 HAND_STATEs with no object, each sent
    after the previous one's answer (so the daemon skips none), then an OBJECT_STATE and a
    state. Expected, from the rule: the first 20 answered IDLE with the pretension, the 10
    after refused by the controller (10 rejections, the safe command), and the state after
    the object stepped in CLOSE. The old binary answers all 30 refused (30 rejections)."""
    from dexhand_lcm import hand_command_t, hand_state_t, object_state_t

    from dexhand.bus.task_client import MODES, make_task
    from dexhand.bus.udpm import Bus

    url = new_url()
    daemon = procs.start_daemon(url, log=tmp_path / "d.log")
    bus = Bus(url)
    answers: dict[int, object] = {}

    def on_command(_ch, data):
        m = hand_command_t.decode(data)
        answers.setdefault(m.state_seq, m)  # the first command for a state is its answer

    bus.subscribe("HAND_COMMAND", on_command)
    m = hand_state_t()
    m.num_joints, m.q, m.qd = 16, [0.0] * 16, [0.0] * 16
    m.num_tendons, m.tendon_tension = 32, [2.0] * 32

    def state(seq):
        m.seq, m.utime = seq, int(time.time() * 1e6)
        bus.publish("HAND_STATE", m.encode())
        end = time.monotonic() + 30
        while seq not in answers and time.monotonic() < end:
            bus.handle_timeout(20)
        assert seq in answers, (seq, (tmp_path / "d.log").read_text())
        return answers[seq]

    try:
        with TaskClient(url) as tc:
            assert tc.wait_stats(lambda s: True, 15), (tmp_path / "d.log").read_text()
            st = tc.send(make_task(0, MODES["CLOSE"]), wait=30)
            assert st.task_result == 0, st
            before = [state(k) for k in range(30)]
            o = object_state_t()
            o.seq, o.utime, o.valid = 30, int(time.time() * 1e6), True
            o.position, o.quaternion = (0.085, -0.0135, 0.075), (1.0, 0.0, 0.0, 0.0)
            o.linear_velocity, o.angular_velocity = (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
            bus.publish("OBJECT_STATE", o.encode())
            # The state right after it, as the simulator sends them (the object must be
            # under stale_after, 20 ms, old at the step: input_check.cpp)
            after = state(30)
            assert tc.wait_stats(lambda s: s.ticks > 0 and tc.status is not None
                                 and tc.status.state_seq >= 30, 15)
            stats, status = tc.stats, tc.status
        daemon.send_signal(signal.SIGINT)
        assert daemon.wait(10) == 0, (tmp_path / "d.log").read_text()
    finally:
        bus.close()
        procs.stop(daemon)
    text = (tmp_path / "d.log").read_text()
    pretension = 2.0  # config/daemon.yaml controller.pretension, on every tendon
    waited, refused = before[:20], before[20:]
    assert all(c.mode == hand_command_t.MODE_IDLE for c in waited), [c.mode for c in before]
    assert all(np.allclose(c.tendon_tension, pretension) for c in waited + refused)
    # Past the bound the controller's input check refuses the missing object: its SAFE.
    assert all(c.mode == hand_command_t.MODE_CLOSE for c in refused), [c.mode for c in before]
    assert "awaiting the first object 20 " in text, text
    assert re.search(r"by the controller 10\)", text), text
    assert status.rejected_inputs == 10 and status.safe_ticks == 10, (status.rejected_inputs,
                                                                      status.safe_ticks)
    # With the object, CLOSE is stepped: the grasp reflex's command, not the pretension.
    assert after.mode == hand_command_t.MODE_CLOSE and status.mode == MODES["CLOSE"]
    assert not np.allclose(after.tendon_tension, pretension), after.tendon_tension
