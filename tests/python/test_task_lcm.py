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

# Twiddle +-10 deg (seed 0, one 4 s cycle): the extremes the block reaches (deg), the
# angle's tracking RMS (deg) and the off-axis wobble (deg). The reached extremes measured
# in-process 9.7 / -9.9 deg; over LCM on this machine within 0.5 deg of those over 6 runs.
# The bound, 1.5 deg, is 15 % of the amplitude: a run that lost the reference for the
# length of a 140 ms stall at the turn's fastest (26 deg/s at +-10 deg in 1 s legs) would
# be 3.7 deg off, so a host that streamed the reference would fail it; one that samples it
# on the plant's clock does not.
TWIDDLE_ANGLE_TOL_DEG = 1.5
TWIDDLE_RMS_TOL_DEG = 1.0
TWIDDLE_OFF_AXIS_TOL_DEG = 2.0

# Slip (3 N tangential ramp over 1 s, seed 0): the slip distance (m) and the peak
# |f_t|/f_n. In-process: held, 4.1 mm, peak 0.36. The distance is set by the friction the
# grip leaves until the reflex raises it: a few ticks' lag (1-2 ms at 1 kHz) against a
# slide of a few mm/s change it by tens of um; a stall during the slide holds the old
# grip, by up to 140 ms * (the ramp's 3 N/s) = 0.4 N of pull unanswered, ~1 mm more.
# Bound 2 mm (half of the 4.1 mm, a fifth of the 10 mm "held" bound). The peak ratio
# within 0.1 (the reflex holds it near its 0.35 threshold either way; seen at 100 Hz).
SLIP_DISTANCE_TOL_M = 0.002
SLIP_PEAK_RATIO_TOL = 0.1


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
