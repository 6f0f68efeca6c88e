"""One task script, two hosts (issue 14): the twiddle and the slip run in-process (lock-step)
and over LCM against the real dexhand-daemon and the real `dexhand sim --lcm` as separate
processes (loopback, ttl=0, each test on its own port: conftest.lcm_test_url), from the
same task function (tasks/host.py, bus/lcm_host.py); `dexhand task` without a daemon
reports that nothing acknowledged it.

The LCM run is real time, not lock-step, so its numbers are not the in-process run's
bits. The tolerances below bound what that changes, each from what differs:
- the daemon's QP has its 200 us wall-clock budget (the lock-step run has none): on this
  loaded machine some solves stop early, and their forces differ a little;
- commands reach the plant one tick late or later (UDP both ways, the simulator applies
  the newest command it has; a stall of 10-140 ms of either process holds the last
  command that long, and the daemon's watchdog may go SAFE, the pretension, for a few
  ticks);
- the controller's status is seen at 100 Hz (GRASP_STATUS): a peak between samples is
  missed, and HOLD's start is known to 10 ms.
None of these is a wall-clock deadline: every wait is bounded generously, and nothing in
the asserts depends on how long anything took.
"""

from __future__ import annotations

import subprocess
import sys

import pytest

from dexhand.bus import procs

from conftest import lcm_test_url


def _built() -> bool:
    try:
        procs.daemon_path()
        return True
    except FileNotFoundError:
        return False


pytestmark = [pytest.mark.skipif(not _built(), reason="dexhand-daemon not built"),
              pytest.mark.slow]

# Twiddle +-10 deg (seed 0, one 4 s cycle). Measured in-process: +10.3 / -10.3 deg
# reached, angle RMS 0.28 deg, off-axis 2.88 deg. Over LCM (4 runs on this machine, load
# ~20, the simulator at 0.2x real time): +10.1..+10.4 / -10.0..-10.3 deg, RMS 0.21-0.25 deg,
# off-axis 1.5-2.2 deg. The extremes' bound, 1.5 deg (15 % of the amplitude), is 5x the
# spread seen; a host that streamed the reference and lost it for a 140 ms stall at the
# turn's fastest (+-10 deg legs of 1 s: 19 deg/s peak) would be 2.6 deg off. The off-axis
# wobble is the least repeatable number (the turnarounds' transient, which the QP's budget
# and the command lag shape): bound 2.5 deg, against 1.4 seen.
TWIDDLE_ANGLE_TOL_DEG = 1.5
TWIDDLE_RMS_TOL_DEG = 0.5
TWIDDLE_OFF_AXIS_TOL_DEG = 2.5

# Slip (3 N tangential ramp over 1 s, seed 0). In-process: held, 4.09 mm, peak |f_t|/f_n
# 0.36, 5 firings. Over LCM (4 runs): held, 4.4-5.6 mm, peak 0.40-0.47, 6-9 firings. The
# LCM runs slide more: each command reaches the plant a tick or more late, and on a stall
# of either process (10-140 ms here; the daemon's watchdog then sends the pretension for a
# few ticks, 1-16 safe ticks per run) the grip the reflex raised is not applied while the
# ramp goes on (3 N/s: 0.4 N unanswered over 140 ms), so friction lets the block go
# further and the ratio peaks higher before the reflex catches it. Bounds: 3 mm on the
# distance (2x the worst 1.5 mm seen; the verdict's own bound, held under 10 mm, is
# asserted on both), 0.2 on the peak ratio (2x the worst 0.11 seen).
SLIP_DISTANCE_TOL_M = 0.003
SLIP_PEAK_RATIO_TOL = 0.2


def _lcm_host(tmp_path):
    from dexhand.bus.lcm_host import LcmHost

    return LcmHost(lcm_test_url(), work_dir=tmp_path / "lcm", out=sys.stderr)


def test_twiddle_over_lcm_matches_in_process(tmp_path):
    from dexhand.tasks.host import using_host
    from dexhand.tasks.twiddle import run_twiddle, twiddle_summary

    local = run_twiddle(angle=10.0, seed=0)
    host = _lcm_host(tmp_path)
    with using_host(host):
        remote = run_twiddle(angle=10.0, seed=0, plot=tmp_path / "twiddle.png")
    # The task's verdict: the same on both hosts.
    assert local.held and local.completed, local.lines()
    assert remote.held and remote.completed, remote.lines()
    s_local, s_remote = twiddle_summary(local, 0), twiddle_summary(remote, 0)
    assert s_remote["completed"] == s_local["completed"], (s_local, s_remote)
    # The daemon ran the turn: it acknowledged MANIPULATE and started the trajectory.
    run = host.last_run
    assert [w for w, _, _ in run.acks] == ["CLOSE", "MANIPULATE"], run.acks
    assert remote.t_manipulate > 0
    # Its numbers, within the tolerances stated above.
    assert abs(remote.achieved_pos_deg - local.achieved_pos_deg) <= TWIDDLE_ANGLE_TOL_DEG, \
        (local.lines(), remote.lines())
    assert abs(remote.achieved_neg_deg - local.achieved_neg_deg) <= TWIDDLE_ANGLE_TOL_DEG, \
        (local.lines(), remote.lines())
    assert abs(remote.rms_angle_error_deg - local.rms_angle_error_deg) <= TWIDDLE_RMS_TOL_DEG
    assert abs(remote.off_axis_rotation_max_deg - local.off_axis_rotation_max_deg) \
        <= TWIDDLE_OFF_AXIS_TOL_DEG
    assert (tmp_path / "twiddle.png").stat().st_size > 10_000


def test_slip_over_lcm_matches_in_process(tmp_path):
    from dexhand.tasks.host import using_host
    from dexhand.tasks.slip import run_slip

    local = run_slip(force=3.0, seed=0)
    with using_host(_lcm_host(tmp_path)):
        remote = run_slip(force=3.0, seed=0)
    assert local.held and not local.missed, local.lines()
    assert remote.held and not remote.missed, remote.lines()
    assert abs(remote.slip_distance_m - local.slip_distance_m) <= SLIP_DISTANCE_TOL_M, \
        (local.lines(), remote.lines())
    assert abs(remote.peak_ratio - local.peak_ratio) <= SLIP_PEAK_RATIO_TOL, \
        (local.lines(), remote.lines())
    # The reflex fired on the daemon as in-process (its counter, from GRASP_STATUS).
    assert local.slip_firings > 0 and remote.slip_firings > 0, (local.lines(), remote.lines())


def _dexhand_task(*args, timeout=120):
    return subprocess.run([sys.executable, "-m", "dexhand.cli", "task", *args],
                          capture_output=True, text=True, timeout=timeout)


def test_dexhand_task_without_a_daemon_says_not_acknowledged():
    r = _dexhand_task("HOLD", "--url", lcm_test_url(), "--timeout", "1")
    assert r.returncode == 1, (r.stdout, r.stderr)
    assert "NOT acknowledged" in r.stdout and "no GRASP_STATUS" in r.stdout, r.stdout


def test_dexhand_task_is_acknowledged_by_the_daemon_and_hybrid_roles_are_taken(tmp_path):
    from dexhand.bus.task_client import MODES, TaskClient, make_task

    url = lcm_test_url()
    daemon = procs.start_daemon(url, log=tmp_path / "daemon.log")
    try:
        with TaskClient(url) as tc:
            assert tc.wait_stats(lambda s: True, 60), (tmp_path / "daemon.log").read_text()
            r = _dexhand_task("CLOSE", "--url", url, "--timeout", "30")
            assert r.returncode == 0, (r.stdout, r.stderr)
            # No hand (no HAND_STATE): the daemon's watchdog holds it SAFE, and it says so.
            assert "acknowledged by the daemon" in r.stdout and "applied" in r.stdout, r.stdout
            assert "mode now SAFE (no fresh HAND_STATE" in r.stdout, r.stdout
            # HYBRID with a role per finger: the daemon applies them (set_finger_task), says so.
            fingers = [{"role": "FULCRUM", "selection": (1, 1, 1), "position": (0.0, -0.0135, 0.07)},
                       {"role": "MOVER", "selection": (0, 1, 1), "position": (0.02, -0.027, 0.07),
                        "force": (1.0, 0, 0)},
                       {"role": "FOLLOWER", "selection": (0, 0, 0), "force": (1.0, 0, 0)},
                       {"role": "FREE"}]
            st = tc.send(make_task(0, MODES["HYBRID"], fingers=fingers), wait=30)
            assert st.task_result == 0, st
            # A trajectory for a mode that is not MANIPULATE is refused by the decoder: no
            # acknowledgment comes (the daemon counts it in CONTROLLER_STATS).
            bad = make_task(0, MODES["HOLD"], trajectory={"kind": "steps", "vector": (0, 0, -1),
                                                         "period": 1.0, "levels": (0.01,)})
            with pytest.raises(Exception, match="no daemon acknowledged"):
                tc.send(bad, wait=1.0)
            assert tc.wait_stats(lambda s: s.rejected_out_of_range >= 1, 30)
    finally:
        procs.stop(daemon)
