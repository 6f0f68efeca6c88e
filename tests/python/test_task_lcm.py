"""One task script, two hosts (issue 14): the twiddle (object level and with the explicit
roles), the slip, the grasp from an open hand, the stepped pinch and the card's hold run in-process (lock-step or the Python loop)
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

import re
import subprocess
import sys

import numpy as np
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

# Twiddle +-10 deg with the explicit roles (twiddle_roles: thumb FULCRUM, index MOVER,
# middle FOLLOWER on HYBRID; seed 0, one 4 s cycle). Over LCM the role object runs in the
# host's process on the simulator's states and streams its finger tasks as HYBRID
# TASK_COMMANDs (lcm_host.drive_roles); they reach the daemon 1-2 ticks after the state
# they answer (p50 1, p90 2-3, measured from GRASP_STATUS) where in-process they are used
# the next tick. Measured in-process: +9.71 / -9.83 deg, RMS 0.93, off-axis 1.05,
# contact-line estimate within 1.73 deg. Over LCM (5 runs, load 12-16, the simulator at
# 0.4x real time): +9.60..+9.81 / -9.91..-10.03 deg, RMS 0.90-0.94, off-axis 1.23-1.52,
# estimate within 1.49-2.08. Worst differences: extremes 0.20 deg, RMS 0.03, off-axis 0.46
# (always larger over LCM: the late finger tasks at the turnarounds), estimate 0.35.
# Bounds: about twice those (the RMS's rounded up to 0.1 deg: one watchdog trip, 0-2 per
# run, is a tick of pretension in the turn). Before the simulator's recording stream wrote
# in 64 KiB pieces (sim/recorder.cpp), its 1 MiB writes tripped the daemon's watchdog 16
# times a run and the + extreme was 1.3-1.7 deg over: these bounds would have failed.
# The verdict (completed) is not compared: in-process the estimate is 0.27 deg inside its
# 2 deg target and the LCM runs straddle it.
ROLES_ANGLE_TOL_DEG = 0.4
ROLES_RMS_TOL_DEG = 0.1
ROLES_OFF_AXIS_TOL_DEG = 1.0
ROLES_ESTIMATE_TOL_DEG = 0.7

# The grasp from an open hand (grasp_reflex, block, seed 0): the simulator's placer holds
# the block until the first command in HOLD (sim/placer.py), so over LCM the release tick,
# and with it the closing time and the pose the displacement is measured from, is the
# recording's, exact. Measured in-process: closed in 118 ms, force-closed with margin
# 0.0700, thumb 0.20 mm off the fingers' line, final displacement 0.13 mm (max 0.49), tilt
# 0.20 deg, 0 QP failures in 1882 HOLD ticks. Over LCM (4 runs): closed in 120-134 ms,
# margin 0.0696-0.0701, line 0.25-0.36 mm, final 0.07-0.11 mm (max 0.39-0.47), tilt
# 0.27-0.43 deg, 0 QP failures. Worst differences: closing 16 ms (the thumb's closing
# commands arrive a tick or more late and the daemon decides on the estimate it has then),
# margin 0.0003, line 0.15 mm, final 0.07 mm, tilt 0.23 deg. Bounds: about twice those.
GRASP_CLOSING_TOL_S = 0.030
GRASP_MARGIN_TOL = 0.001
GRASP_LINE_TOL_MM = 0.3
GRASP_DISPLACEMENT_TOL_MM = 0.15
GRASP_TILT_TOL_DEG = 0.5


# The stepped pinch (block, seed 0, --steps 0.01,0.02,0.03,0.02,0.01,0: each level in 1 s,
# held 0.5 s). Measured in-process: 9.94, 19.92, 29.89, 20.05, 10.04, 0.04 mm, tilt 0.30
# deg. Over LCM (5 runs, load 1-13): held, every level within 1 mm and the tilt under
# 3 deg (the task's own targets, asserted on both); the levels off the in-process ones by
# -0.23..+0.24 mm, nearly the same within a run (-0.23..-0.17 in one, +0.20..+0.24 in
# another: the pose MANIPULATE starts from, with HOLD's start known to 10 ms and the
# commands a tick or more late, not the steps), tilt 0.32-0.61 deg. Bounds: about twice
# those.
STEPS = (0.01, 0.02, 0.03, 0.02, 0.01, 0.0)
STEP_LEVEL_TOL_M = 0.0005
STEP_TILT_TOL_DEG = 0.6

# The card's hold (`hold --object card --pull 0`, seed 0). In-process: held, final
# displacement 0.05 mm (max 0.12), 303 QP failures in 2969 HOLD ticks (the card's open
# bound, test_tasks_card.py: the distribution is near infeasible on this grasp). Over LCM
# (21 runs with the daemon's 200 us QP budget, load 12-13): held in 13, final 0.06-0.19 mm,
# 123-352 failures; dropped in 8. Traced on 5 of the drops: the thumb stayed 0.13-0.17 mm
# off the index-middle line (inside mu t = 0.23 mm; 2 checked), so not the line bound.
# In 3 the squeeze ramped from 0.32-0.37 s (true normal forces 2.6 -> 6-8 N, the card
# pushed out); in the one whose GRASP_STATUS was kept, the QP stopped at its time limit
# (OSQP status -6) on consecutive samples, each a failure, and the slip reflex raised the
# grip on the fallback forces, 2.0 -> 4.3 N in 0.16 s. In 2 a burst of slip firings at
# 2.36 / 2.48 s did the same. With a 2 ms budget (6 runs): none dropped, 2 slid 3.7 and
# 9.3 mm (2582, 2632 failures). Not met: held in about 2 runs of 3 over LCM on this loaded
# machine; a drop is an xfail with its numbers, everything else is asserted.
CARD_DISPLACEMENT_TOL_MM = 0.3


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


def test_roles_twiddle_over_lcm_matches_in_process(tmp_path):
    """`dexhand run twiddle --roles --lcm`'s path: the same role object, in-process and beside
    the daemon, within the tolerances stated above."""
    from dexhand.tasks.host import using_host
    from dexhand.tasks.twiddle import run_twiddle

    local = run_twiddle(angle=10.0, seed=0, roles=True)
    host = _lcm_host(tmp_path)
    with using_host(host):
        remote = run_twiddle(angle=10.0, seed=0, roles=True, plot=tmp_path / "roles.png")
    assert local.held and remote.held, (local.lines(), remote.lines())
    assert local.roles and remote.roles
    # The daemon ran the roles: it acknowledged the HYBRID role tasks and was in HYBRID.
    run = host.last_run
    assert [w for w, _, _ in run.acks] == ["CLOSE", "HYBRID"], run.acks
    assert len(run.roles_task_ids) > 100, len(run.roles_task_ids)
    assert any(m.mode == 4 for _, m in run.statuses), "the daemon never reported HYBRID"
    # ... from the tick the in-process run began them (HOLD's start is known to 10 ms, the
    # roles begin hold_before_then after it).
    assert abs(remote.t_manipulate - local.t_manipulate) <= 0.05, (local.t_manipulate,
                                                                   remote.t_manipulate)
    diffs = {
        "+extreme": (remote.achieved_pos_deg - local.achieved_pos_deg, ROLES_ANGLE_TOL_DEG),
        "-extreme": (remote.achieved_neg_deg - local.achieved_neg_deg, ROLES_ANGLE_TOL_DEG),
        "rms": (remote.rms_angle_error_deg - local.rms_angle_error_deg, ROLES_RMS_TOL_DEG),
        "off-axis": (remote.off_axis_rotation_max_deg - local.off_axis_rotation_max_deg,
                     ROLES_OFF_AXIS_TOL_DEG),
        "estimate": (remote.estimate_error_deg - local.estimate_error_deg, ROLES_ESTIMATE_TOL_DEG),
    }
    bad = {k: v for k, v in diffs.items() if abs(v[0]) > v[1]}
    assert not bad, (bad, local.lines(), remote.lines())
    assert (tmp_path / "roles.png").stat().st_size > 10_000


def test_grasp_from_an_open_hand_over_lcm_matches_in_process(tmp_path):
    """`dexhand run grasp --lcm`'s path: the simulator's placer lets go at the daemon's
    CLOSE -> HOLD, and the grasp's numbers agree within the tolerances stated above."""
    from dexhand.tasks.grasp_reflex import run_grasp
    from dexhand.tasks.host import using_host

    local = run_grasp(object="block", seed=0)
    host = _lcm_host(tmp_path)
    with using_host(host):
        remote = run_grasp(object="block", seed=0, plot=tmp_path / "grasp.png")
    assert local.ok, local.lines()
    assert remote.ok, remote.lines()
    run = host.last_run
    # The daemon ended CLOSE itself (the thumb's threshold), no HOLD was sent, and the
    # simulator let the placer go at the first tick that applied a command in HOLD: the
    # tick its log names, the run's t_hold.
    assert remote.closed and [w for w, _, _ in run.acks] == ["CLOSE"], run.acks
    m = re.search(r"placer let go at tick (\d+)", run.sim_log)
    assert m, run.sim_log
    assert abs(int(m.group(1)) * 1e-3 - run.t_release) < 1e-9, (m.group(1), run.t_release)
    assert remote.t_hold == run.t_release
    diffs = {
        "closing_s": (remote.closing_time_s - local.closing_time_s, GRASP_CLOSING_TOL_S),
        "margin": (remote.closure_margin - local.closure_margin, GRASP_MARGIN_TOL),
        "line_mm": (remote.thumb_line_offset_mm - local.thumb_line_offset_mm, GRASP_LINE_TOL_MM),
        "final_mm": (remote.final_displacement_mm - local.final_displacement_mm,
                     GRASP_DISPLACEMENT_TOL_MM),
        "tilt_deg": (remote.max_tilt_deg - local.max_tilt_deg, GRASP_TILT_TOL_DEG),
    }
    bad = {k: v for k, v in diffs.items() if abs(v[0]) > v[1]}
    assert not bad, (bad, local.lines(), remote.lines())
    assert remote.hold_qp_failures == local.hold_qp_failures == 0
    assert (tmp_path / "grasp.png").stat().st_size > 10_000


def test_stepped_pinch_over_lcm_matches_in_process(tmp_path):
    """`dexhand run pinch --steps 0.01,0.02,0.03,0.02,0.01,0 --lcm`'s path: the daemon runs
    the stepped trajectory (TASK_COMMAND's steps) and the levels agree with the in-process
    run within the tolerances stated above; both meet the task's targets."""
    from dexhand.tasks.host import using_host
    from dexhand.tasks.pinch import STEP_TILT_DEG, STEP_TOLERANCE_M, run_pinch

    local = run_pinch(object="block", seed=0, steps=STEPS)
    host = _lcm_host(tmp_path)
    with using_host(host):
        remote = run_pinch(object="block", seed=0, steps=STEPS)
    for r in (local, remote):
        assert r.held and r.completed and r.steps_ok(), r.lines()
        assert len(r.reached_levels_m) == len(STEPS)
        assert all(abs(x - lv) <= STEP_TOLERANCE_M for x, lv in zip(r.reached_levels_m, STEPS))
        assert r.max_rotation_deg < STEP_TILT_DEG, r.lines()
    run = host.last_run
    assert [w for w, _, _ in run.acks] == ["CLOSE", "MANIPULATE"], run.acks
    assert any(m.trajectory != 0 for _, m in run.statuses), "the daemon ran no trajectory"
    diffs = [x - y for x, y in zip(remote.reached_levels_m, local.reached_levels_m)]
    assert max(abs(d) for d in diffs) <= STEP_LEVEL_TOL_M, (diffs, local.lines(), remote.lines())
    # The tilt follows the grip, and the daemon's QP has a wall-clock budget (200 us): a run
    # whose QP was cut short has its slip reflex raise the grip, and its tilt is held only to
    # the task's target above. Measured in a fresh-clone CI run (b2f615f): 8 QP failures, 5
    # slip firings, grip to its 10 N cap, tilt 2.26 deg against 0.30 in-process, levels
    # within 0.31 mm.
    if remote.qp_failures == 0:
        assert abs(remote.max_rotation_deg - local.max_rotation_deg) <= STEP_TILT_TOL_DEG, \
            (local.lines(), remote.lines())
    # The start is not a fault (the daemon waits for the first object: test_daemon.py).
    last = run.statuses[-1][1]
    assert last.rejected_inputs == 0, (last.rejected_inputs, last.safe_ticks)


def test_card_hold_over_lcm_matches_in_process(tmp_path):
    """`dexhand run hold --object card --pull 0 --lcm`'s path: the card (its thin-box margin,
    sim/world.py, in the simulator process) through the daemon: held as in-process, or
    (not met, stated above) an xfail naming the QP's budget hits and failures."""
    from dexhand.sim.world import quat_to_matrix, wxyz_to_xyzw
    from dexhand.tasks.hold import hold_summary, run_hold
    from dexhand.tasks.host import using_host

    local = run_hold(object="card", seed=0, pull_force=0.0)
    host = _lcm_host(tmp_path)
    with using_host(host):
        remote = run_hold(object="card", seed=0, pull_force=0.0)
    assert local.held and local.final_displacement_mm < 1.0, local.lines()
    run = host.last_run
    # The daemon ended CLOSE itself (the thumb's threshold): no HOLD was sent.
    assert [w for w, _, _ in run.acks] == ["CLOSE"], run.acks
    assert remote.rejected_inputs == 0, remote.lines()
    a = remote.recording.arrays
    # The simulator's card is the thin-box one: 50 ms into HOLD every grasp finger touches
    # a face, at the half thickness (0.38 mm, urdf/objects/card.urdf) within 0.02 mm
    # (test_tasks_card.py's check, on the LCM run's recording).
    i = int(np.searchsorted(a["t"], remote.t_hold + 0.05))
    R = quat_to_matrix(wxyz_to_xyzw(a["object_quaternion_true"][i]))
    zs = [(R.T @ (a["contact_point_true"][i, f] - a["object_position_true"][i]))[2]
          for f in range(3)]
    assert np.all(np.abs(np.abs(zs) - 0.00038) < 2e-5), zs
    if not (remote.held and remote.final_displacement_mm < 1.0):
        s = hold_summary(remote, 0)
        budget = sum(1 for _, m in run.statuses if m.qp_status == -6)
        pytest.xfail(f"the card over LCM (not met, see CARD_DISPLACEMENT_TOL_MM): "
                     f"{s['outcome']}, {s['hold_qp_failures']} QP failures in {s['hold_ticks']} "
                     f"HOLD ticks, {budget} of {len(run.statuses)} GRASP_STATUS samples at the "
                     f"QP's time limit, peak grip {remote.peak_grip_n:.2f} N")
    assert abs(remote.final_displacement_mm - local.final_displacement_mm) \
        <= CARD_DISPLACEMENT_TOL_MM, (local.lines(), remote.lines())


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


def _text(path) -> str:
    return path.read_text() if path.exists() else ""


def _sim_run(tmp_path, name, spare):
    """A 0.1 s `dexhand sim --lcm` of the tasks' block plant with no daemon on its URL (no
    command: what it applies is the plant's alone), fresh or through a spare process with
    the go after its plant is built; its recording."""
    import numpy as np

    from dexhand.sim.recording import Recording

    rec, log = tmp_path / f"{name}.rec", tmp_path / f"{name}.log"
    extra = ["--task-plant", "--object", "block", "--seed", "0", "--record", str(rec)]
    if spare:
        p = procs.start_sim(lcm_test_url(), duration=0.1, log=log, extra=extra,
                            spare=procs.start_sim_spare(), go_later=True)
        assert procs.wait_for(lambda: "start-up" in _text(log) or p.poll() is not None, 120.0)
        procs.go(p)
    else:
        p = procs.start_sim(lcm_test_url(), duration=0.1, log=log, extra=extra)
    assert p.wait(120.0) == 0, log.read_text()
    text = log.read_text()
    assert ("spare: imports" in text) == spare and "start-up: imports and arguments" in text
    a = Recording.load(rec).arrays
    return {k: np.asarray(a[k]) for k in ("t", "q_true", "object_position_true",
                                         "object_quaternion_true", "tension_applied")}


def test_a_spare_simulator_process_runs_the_plant_a_fresh_one_runs(tmp_path):
    # Issue 14's start-up: the spare imports ahead, is handed its arguments, builds the
    # plant and waits for the go; the run is the fresh process's to the bit (the same
    # arguments, the same plant, no command either way: the truth is pybullet's alone).
    import numpy as np

    fresh = _sim_run(tmp_path, "fresh", spare=False)
    spare = _sim_run(tmp_path, "spare", spare=True)
    assert len(fresh["t"]) >= 100
    for k in fresh:
        np.testing.assert_array_equal(spare[k], fresh[k], err_msg=k)


def test_a_simulator_waiting_for_its_go_exits_cleanly_without_it(tmp_path):
    # The host gone before the go (stdin closed): exit 0, no tick run.
    log = tmp_path / "sim.log"
    p = procs.start_sim(lcm_test_url(), duration=0.1, log=log,
                        extra=["--task-plant", "--object", "block", "--seed", "0"],
                        spare=procs.start_sim_spare(), go_later=True)
    assert procs.wait_for(lambda: "start-up" in _text(log) or p.poll() is not None, 120.0)
    p.stdin.close()
    assert p.wait(120.0) == 0
    assert "serving" not in log.read_text()
