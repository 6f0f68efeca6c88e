"""The tasks' LCM host (issue 14, tasks/host.py): a task's plan run against dexhand-daemon
and `dexhand sim --lcm` as separate processes over LCM (loopback, ttl=0), on the wall
clock, scored by the task's own analysis.

    from dexhand.bus.lcm_host import LcmHost
    from dexhand.tasks.host import using_host
    from dexhand.tasks.twiddle import run_twiddle
    with using_host(LcmHost("udpm://239.255.76.67:7681?ttl=0")):
        r = run_twiddle(angle=10.0)

`dexhand run <task> --lcm URL` is the command-line form.

What it does, for the plan the task gave (its Simulation's plant and disturbances, its
controller config, its trajectory):
1. writes a daemon config: the shipped daemon section, the task's controller section
   (every key of controller_parameters(), so the daemon runs the task's gains), except the
   QP's wall-clock budget, which is the daemon's (DESIGN.md, Determinism);
2. starts dexhand-daemon, waits for it (CONTROLLER_STATS), sends CLOSE and waits for the
   acknowledgment (GRASP_STATUS.task_id);
3. starts `dexhand sim --lcm` (sim_runner --task-plant: the task's Simulation, its
   disturbances, --record PATH: the plant's truth, streamed);
4. waits for the daemon's CLOSE -> HOLD; with a trajectory, after hold_before_then s of the
   simulator's time (HAND_STATE seq, as GRASP_STATUS.state_seq echoes it) sends MANIPULATE
   with the trajectory's parameters and waits for the acknowledgment;
5. when the simulator has run the task's duration, stops both and merges: the plant's
   recording, with the controller's status_* columns from GRASP_STATUS (100 Hz, each
   sample held over the ticks to the next, on the tick of the state it answered), the
   counters from its counters (exact), the tendon-saturated ticks spread to keep their
   count, the step() timing from CONTROLLER_STATS.

What differs from the lock-step run, and bounds the agreement of the numbers: the
controller runs on the wall clock (a stall of either process delays commands: the
simulator goes on with the last one, the daemon's watchdog may go SAFE for a few ticks);
the status is seen at 100 Hz (peaks between samples, t_hold to 10 ms); the QP has its
200 us wall-clock budget. tests/python/test_task_lcm.py states the tolerances.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

#: s: bounds on waits (generous: they bound a broken run, they are not deadlines)
START_TIMEOUT = 60.0
MODE_TIMEOUT = 60.0
#: s of the plant's time after which a CLOSE that did not end goes to HOLD (GraspTask's)
CLOSE_TIMEOUT = 1.0
#: SCHED_FIFO priority the simulator's C++ host asks for (below the daemon's loop, 80; said
#: in its log when not had): a hardware stand-in starved of CPU stalls past the daemon's
#: 20 ms watchdog, whose safe commands then reach the plant (the roles twiddle under the
#: full test suite's load: + extreme 1.16 deg off, measured); as a hand driver would run.
SIM_RT_PRIORITY = 70


def _yaml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    if isinstance(v, str):
        return json.dumps(v)
    a = np.asarray(v, dtype=float).reshape(-1)
    return "[" + ", ".join(repr(float(x)) for x in a) + "]"


def controller_yaml(cfg, qp_time_limit_us: float | None = None) -> str:
    """The ``controller:`` section of a daemon config for ``cfg`` (every key of
    dexhand.controller_parameters() that the file takes), nested as the file nests them.
    qp_time_limit_us: the daemon's QP budget instead of cfg's (None: the shipped default;
    a lock-step config has 0 = no wall-clock limit, which is not for a wall-clock loop)."""
    import dexhand

    default = dexhand.ControllerConfig()
    lines = ["controller:"]
    groups: dict[str, list[str]] = {}
    for p in dexhand.controller_parameters():
        if not p.get("in_file", True):
            continue
        name = p["name"]
        if name == "qp_time_limit_us":
            v = default.qp_time_limit_us if qp_time_limit_us is None else qp_time_limit_us
        else:
            obj = cfg
            for part in name.split("."):
                obj = getattr(obj, part)
            v = obj
            if hasattr(v, "value") and isinstance(getattr(v, "value"), int):
                v = v.value
        if "." in name:
            g, k = name.split(".", 1)
            groups.setdefault(g, []).append(f"    {k}: {_yaml_value(v)}")
        else:
            lines.append(f"  {name}: {_yaml_value(v)}")
    for g, rows in groups.items():
        lines.append(f"  {g}:")
        lines += rows
    return "\n".join(lines) + "\n"


def daemon_yaml(cfg, qp_time_limit_us: float | None = None) -> str:
    """A daemon config: the shipped file's daemon section, ``cfg``'s controller section."""
    from dexhand.bus.procs import default_config

    text = default_config().read_text()
    i = text.index("\ncontroller:")
    return text[:i + 1] + controller_yaml(cfg, qp_time_limit_us)


class LcmRun:
    """What the LCM host saw of the run (the fields the tasks read of a report.SequenceRun)."""

    def __init__(self):
        self.t_hold = None
        self.t_release = None
        self.closed_by_threshold = False
        self.t_manipulate = None
        self.base = None
        self.events: list = []
        self.reference: list = []
        self.acks: list = []          # (what, task_id, wall s waited)
        self.roles_task_ids: set = set()  # the HYBRID role tasks sent (run_roles)
        self.roles_task_seq: dict = {}    # task_id -> the tick of the newest state it used
        self.roles_skipped = 0            # states the roles loop skipped (fell behind)
        self.roles_first_wall = 0.0
        self.stats = None             # the daemon's last CONTROLLER_STATS
        self.statuses: list = []      # (wall s, grasp_status_t) as they arrived
        #: time.time() at: begin, daemon_up (its first CONTROLLER_STATS), sim_started (its go,
        #: procs.go), first_state (the first GRASP_STATUS answering a state), sim_done, end
        self.wall: dict = {}
        self.duration = 0.0           # s of the simulator's time
        self.daemon_log = ""
        self.sim_log = ""

    def wall_line(self) -> str:
        """Where the wall time went: the daemon's start, the simulator's start (its first
        state answered), the run (its real-time factor) and the stop."""
        w = self.wall
        if not {"begin", "daemon_up", "sim_started", "first_state", "sim_done", "end"} <= set(w):
            return "wall: incomplete"
        run = w["sim_done"] - w["first_state"]
        return (f"wall {w['end'] - w['begin']:.1f} s: daemon up {w['daemon_up'] - w['begin']:.1f} s, "
                f"simulator's first state {w['first_state'] - w['begin']:.1f} s "
                f"({w['first_state'] - w['sim_started']:.1f} s after its go), the run {run:.1f} s ({self.duration / run if run > 0 else 0:.2f}x real "
                f"time), "
                f"stop {w['end'] - w['sim_done']:.1f} s")

    def angle_at(self, t: np.ndarray) -> np.ndarray:
        """run_roles: the reference angle (rad) the controller was sent for each time of
        ``t`` (0 before), the lookup of twiddle_roles.RolesTwiddleTask.angle_at over the
        same (time, angle) list."""
        from dexhand.tasks.twiddle_roles import RolesTwiddleTask

        return RolesTwiddleTask.angle_at(self, t)


class LcmHost:
    """Runs the tasks' plans on dexhand-daemon + `dexhand sim --lcm` (see the module doc).

    url: an LCM URL with ttl=0 (each run uses it; tests give each host its own port).
    work_dir: where the config, the recording and the logs go (default: a new temp dir).
    out: progress lines ("[lcm host] ...") go here (None: quiet).
    keep_spare: start the next run's simulator process ahead (procs.start_sim_spare: here and
    after each run, so that its imports, ~2 s of the ~3 s start-up on a loaded machine, are
    done while a task plans or is scored); close() stops the last. Without it each run
    starts its spare as the daemon starts (less ahead). Every run's simulator is still a
    fresh process built from its arguments; only the imports are done before them.
    """

    name = "lcm"

    def __init__(self, url: str, *, work_dir: str | Path | None = None, out=sys.stderr,
                 ack_timeout: float | None = None, qp_time_limit_us: float | None = None,
                 keep_spare: bool = False):
        from dexhand.bus.task_client import ACK_TIMEOUT
        from dexhand.bus.udpm import check_url

        self.url = check_url(url)
        self.work_dir = Path(work_dir) if work_dir else None
        self.out = out
        self.ack_timeout = ACK_TIMEOUT if ack_timeout is None else ack_timeout
        self.qp_time_limit_us = qp_time_limit_us
        self.last_run: LcmRun | None = None
        self.keep_spare = keep_spare
        self._spare = None
        if keep_spare:
            from dexhand.bus import procs

            self._spare = procs.start_sim_spare()  # its imports while the first task plans

    def close(self) -> None:
        """Stop the spare simulator process, if one waits."""
        from dexhand.bus import procs

        spare, self._spare = self._spare, None
        if spare is not None:
            if spare.stdin is not None:
                try:
                    spare.stdin.close()  # EOF: it ends by itself
                except OSError:
                    pass
            procs.stop(spare)

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def _say(self, *a) -> None:
        if self.out is not None:
            print("[lcm host]", *a, file=self.out, flush=True)

    # ------------------------------------------------------------------ the two plans
    def run_hold(self, sim, ctrl, duration: float, progress: bool = False):
        """CLOSE -> HOLD for ``duration`` s of the simulator's time (report.run_grasp_hold)."""
        return self._run(sim, ctrl, duration, None)

    def run_trajectory(self, sim, ctrl, trajectory, duration: float, progress: bool = False):
        """CLOSE -> HOLD -> MANIPULATE along ``trajectory`` (tasks/host.py TaskTrajectory)."""
        return self._run(sim, ctrl, duration, trajectory)

    def run_placed(self, sim, ctrl, placer, duration: float, close_timeout: float,
                   progress: bool = False):
        """CLOSE -> HOLD from an open hand (tasks/grasp_reflex.py): `dexhand sim --lcm`
        builds the same open hand and placer (sim_runner --open-hand, --placer) and lets the
        object go before the first tick that applies a command in HOLD (sim/placer.py);
        after ``close_timeout`` s of the plant's time without the daemon's CLOSE -> HOLD,
        HOLD is sent. The run's t_hold is the tick the placer let go (the recording's
        command mode), closed_by_threshold whether the daemon ended CLOSE itself."""
        placer.forget()  # this process's copy of the plant is not the one that runs
        return self._run(sim, ctrl, duration, None, close_timeout=close_timeout, placed=True)

    def run_roles(self, sim, ctrl, roles, duration: float, progress: bool = False):
        """CLOSE -> HOLD -> HYBRID with per-finger roles (tasks/host.py RolesPlan): the
        task's own role object (e.g. twiddle_roles.TwiddleRoles) runs here, in this process,
        on the HAND_STATE / OBJECT_STATE the simulator publishes and the daemon's
        GRASP_STATUS, and its finger tasks go to the daemon as HYBRID TASK_COMMANDs
        (RemoteRoles), which applies them with set_finger_task (see _drive_roles)."""
        return self._run(sim, ctrl, duration, None, roles=roles)

    # ------------------------------------------------------------------ the run
    def _run(self, sim, ctrl, duration: float, trajectory, hold_before_then: float | None = None,
             roles=None, close_timeout: float = CLOSE_TIMEOUT, placed: bool = False):
        from dexhand.bus import procs, sim_runner
        from dexhand.bus.task_client import MODES, TaskClient, make_task
        from dexhand.tasks.manipulate import HOLD_BEFORE_MANIPULATE

        hold_before = HOLD_BEFORE_MANIPULATE if hold_before_then is None else hold_before_then
        plant = getattr(sim, "task_plant", None)
        if plant is None:
            raise RuntimeError("LcmHost: the task's Simulation was not made by "
                               "report.task_simulation (its plant is unknown)")
        dt = float(sim.dt)
        work = self.work_dir or Path(tempfile.mkdtemp(prefix="dexhand_lcm_task_"))
        work.mkdir(parents=True, exist_ok=True)
        cfg_path = work / "daemon.yaml"
        cfg_path.write_text(daemon_yaml(ctrl.config, self.qp_time_limit_us))
        rec_path = work / "sim.rec"
        dist_path = work / "disturbances.json"
        dist_path.write_text(sim_runner.disturbances_to_json(sim.disturbances))
        daemon_log, sim_log = work / "daemon.log", work / "sim.log"
        run = LcmRun()
        run.duration = float(duration)
        run.wall["begin"] = time.time()
        daemon = simp = tc = None
        if self._spare is None or self._spare.poll() is not None:
            self._spare = procs.start_sim_spare()  # its imports while the daemon starts
        try:
            # The simulator builds its plant and server while the daemon starts, and waits
            # for the go (procs.go) after CLOSE is acknowledged: nothing ticks before it.
            extra = ["--task-plant", "--object", str(plant["object"]), "--seed", str(plant["seed"]),
                     "--record", str(rec_path), "--disturbances", str(dist_path),
                     "--rt-priority", str(SIM_RT_PRIORITY)]
            for k, flag in (("mass", "--mass"), ("tension_noise", "--tension-noise"),
                            ("size", "--size"), ("placer", "--placer")):
                if plant.get(k) is not None:
                    extra += [flag, repr(float(plant[k]))]
            if plant.get("grasp_center") is not None:
                extra += ["--grasp-center", ",".join(repr(float(x)) for x in plant["grasp_center"])]
            if plant.get("open_hand") is not None:
                extra += ["--open-hand", ",".join(repr(float(x)) for x in plant["open_hand"])]
            simp = procs.start_sim(self.url, duration=duration, log=sim_log, extra=extra,
                                   spare=self._spare, go_later=True)
            self._spare = None
            daemon = procs.start_daemon(self.url, config=cfg_path, log=daemon_log)
            tc = TaskClient(procs.with_recv_buf(self.url), keep=True)
            if not tc.wait_stats(lambda s: True, START_TIMEOUT):
                raise RuntimeError(f"dexhand-daemon did not start within {START_TIMEOUT:g} s:\n"
                                   + _tail(daemon_log))
            run.wall["daemon_up"] = time.time()
            wall = time.monotonic()
            st = tc.send(make_task(0, MODES["CLOSE"]), wait=self.ack_timeout)
            run.acks.append(("CLOSE", st.task_id, time.monotonic() - wall))
            self._say(f"dexhand-daemon up on {self.url}; CLOSE acknowledged "
                      f"(task {st.task_id}); `dexhand sim --lcm` goes ({plant['object']}, "
                      f"seed {plant['seed']}, {duration:.2f} s, {len(sim.disturbances)} "
                      f"disturbance(s))")
            procs.go(simp)
            run.wall["sim_started"] = time.time()
            # The daemon switches CLOSE -> HOLD when the grasp reflex ends (hold_after_close);
            # after close_timeout s of the plant's time without that, HOLD is sent, as the
            # in-process GraspTask / GraspSequence do.
            close_ticks = int(round(close_timeout / dt))
            if not tc.wait_status(lambda s: s.state_seq >= 0 and (s.mode == MODES["HOLD"]
                                                                  or s.state_seq >= close_ticks),
                                  MODE_TIMEOUT):
                raise RuntimeError("the simulator's states did not reach the daemon:\n"
                                   + _tail(daemon_log) + _tail(sim_log))
            if tc.status.mode != MODES["HOLD"]:
                st = tc.send(make_task(0, MODES["HOLD"]), wait=self.ack_timeout)
                run.acks.append(("HOLD", st.task_id, 0.0))
                self._say(f"the grasp reflex did not end in {close_timeout:g} s: HOLD sent")
            hold_seq = tc.status.state_seq
            self._say(f"closed: HOLD from the simulator's t = {hold_seq * dt:.3f} s")
            if trajectory is not None:
                # hold_before_then s of the plant's time in HOLD, as the in-process sequence
                target = hold_seq + int(round(hold_before / dt))
                if not tc.wait_status(lambda s: s.state_seq >= target or s.mode != MODES["HOLD"],
                                      MODE_TIMEOUT + hold_before * 100):
                    raise RuntimeError("the simulator stopped before MANIPULATE:\n" + _tail(sim_log))
                task = make_task(0, MODES["MANIPULATE"], trajectory=trajectory.lcm_fields())
                wall = time.monotonic()
                st = tc.send(task, wait=self.ack_timeout)
                run.acks.append(("MANIPULATE", st.task_id, time.monotonic() - wall))
                if st.task_result != 0:
                    raise RuntimeError(f"the daemon refused the MANIPULATE task ({trajectory})")
                self._say(f"MANIPULATE ({trajectory.kind}) acknowledged (task {st.task_id})")
            if roles is not None:
                drive_roles(self, tc, simp, roles, sim.hand, dt,
                            hold_seq + int(round(hold_before / dt)), run)
            # The simulator stops itself after `duration` simulated seconds; the bound is
            # for a broken run (the sim runs near real time; stalls add to it).
            try:
                simp.wait(timeout=duration * 20 + START_TIMEOUT)
            except subprocess.TimeoutExpired:
                raise RuntimeError(f"`dexhand sim --lcm` did not finish {duration:g} s of "
                                   f"simulated time within {duration * 20 + START_TIMEOUT:g} s "
                                   f"of wall time:\n" + _tail(sim_log)) from None
            run.wall["sim_done"] = time.time()
            time.sleep(0.1)  # the last GRASP_STATUS
        finally:
            codes = procs.stop_session(simp, daemon, linger=0.0)  # no logger to wait for
            if tc is not None:
                tc.close()
            if self._spare is not None and self._spare is not simp:  # the run failed first
                self.close()
            if self.keep_spare:
                self._spare = procs.start_sim_spare()
        run.wall["end"] = time.time()
        first = [w for w, m in tc.statuses if m.state_seq >= 0]
        if first:
            run.wall["first_state"] = first[0]
        run.daemon_log, run.sim_log = _read(daemon_log), _read(sim_log)
        if codes and codes[0] not in (0, None):
            raise RuntimeError(f"`dexhand sim --lcm` exited with status {codes[0]}:\n" + _tail(sim_log))
        from dexhand.sim.recording import Recording

        rec = Recording.load(rec_path)
        rec = merge_status(rec, tc.statuses, tc.stats, dt)
        a = rec.arrays
        t = a["t"]
        seqs = np.array([m.state_seq for _, m in tc.statuses])
        modes = np.array([m.mode for _, m in tc.statuses])
        hold = seqs[(modes == MODES["HOLD"]) & (seqs >= 0)]
        t0 = float(t[0])
        run.t_hold = float(hold.min() * dt) if len(hold) else None
        run.closed_by_threshold = not any(w == "HOLD" for w, _, _ in run.acks)
        if placed:
            # The tick the placer let go: the first that applied a command in a mode that
            # releases it (the recording's command mode, sim/placer.py), exact.
            from dexhand.sim.placer import RELEASE_MODES

            released = np.flatnonzero(np.isin(a["mode"], RELEASE_MODES))
            if not len(released):
                raise RuntimeError("the simulator's placer never let go (no command in HOLD "
                                   "was applied):\n" + _tail(sim_log))
            run.t_hold = run.t_release = float(t[released[0]])
        traj = [m for _, m in tc.statuses if m.trajectory != 0 and m.trajectory_start_seq >= 0]
        if traj and trajectory is not None:
            m = traj[0]
            # The daemon's first MANIPULATE step sampled s = dt: the in-process sequence's
            # t_manipulate is the tick before it (GraspSequence: s = t + dt - t_manipulate).
            run.t_manipulate = float((m.trajectory_start_seq - 1) * dt)
            from dexhand.tasks.manipulate import quat_to_matrix

            base = np.eye(4)
            base[:3, :3] = quat_to_matrix(np.array(m.trajectory_base_quaternion))
            base[:3, 3] = m.trajectory_base_position
            run.base = base
            sample = trajectory.sampler()
            run.reference = [(tk + dt, sample(tk + dt - run.t_manipulate, base)[0])
                             for tk in t[t >= run.t_manipulate]]
        if roles is not None:
            acked = [(w, m) for w, m in tc.statuses if m.task_id in run.roles_task_ids]
            if not acked:
                raise RuntimeError("the daemon acknowledged none of the HYBRID role tasks "
                                   f"({len(run.roles_task_ids)} sent):\n" + _tail(daemon_log))
            if any(m.task_result != 0 for _, m in acked):
                raise RuntimeError("the daemon refused a HYBRID role task (a finger task it "
                                   "did not take):\n" + _tail(daemon_log))
            run.acks.append(("HYBRID", acked[0][1].task_id, acked[0][0] - run.roles_first_wall))
        run.statuses = tc.statuses
        run.events = slip_events(tc.slip_events, tc.statuses, dt)
        run.stats = tc.stats
        self.last_run = run
        self._say(f"done: {len(t)} ticks recorded from t = {t0:.3f} s, {len(tc.statuses)} "
                  f"GRASP_STATUS, {len(run.events)} slip events")
        return rec, run


class RemoteRoles:
    """What a task's role object (twiddle_roles.TwiddleRoles) calls on its controller,
    for a controller in dexhand-daemon: ``status()`` from the latest GRASP_STATUS (the
    contacts' points and normals), ``set_mode`` and ``set_finger_task`` (the binding's
    arguments and defaults: the role's selection, dexhand.role_selection) kept, and sent
    as one HYBRID TASK_COMMAND for the four fingers by ``task()``. The ring, with no task,
    is FREE, as the controller's HybridTasks default."""

    def __init__(self, hand, tc):
        self.fingers_names = list(hand.fingers)
        self.tc = tc
        self.mode = None
        self.fingers = [{"role": "FREE"} for _ in self.fingers_names]
        self.tasks: dict = {}

    def status(self):
        import types

        s = self.tc.status
        return types.SimpleNamespace(
            contact_point=np.array([c.point for c in s.contacts], dtype=float),
            contact_normal=np.array([c.normal for c in s.contacts], dtype=float))

    def set_mode(self, mode) -> None:
        self.mode = mode

    def set_finger_task(self, finger: str, role, selection=None, position=(0.0, 0.0, 0.0),
                        force=(0.0, 0.0, 0.0)) -> None:
        # Kept as given (called every tick): checked and converted once per task().
        self.tasks[finger] = (role, selection, position, force)

    def task(self):
        """The HYBRID TASK_COMMAND of the finger tasks set so far. ValueError, as the
        binding's set_finger_task, for a selection outside [0, 1] or a non-finite number."""
        import dexhand
        from dexhand.bus.task_client import MODES, make_task

        for finger, (role, selection, position, force) in self.tasks.items():
            sel = np.asarray(dexhand.role_selection(role) if selection is None else selection,
                             float)
            pos, f = np.asarray(position, float), np.asarray(force, float)
            if not (np.isfinite(sel).all() and np.isfinite(pos).all() and np.isfinite(f).all()
                    and (sel >= 0).all() and (sel <= 1).all()):
                raise ValueError(f"set_finger_task ({finger}): selection must be in [0, 1], "
                                 f"all finite")
            self.fingers[self.fingers_names.index(finger)] = {
                "role": int(role), "selection": tuple(sel), "position": tuple(pos),
                "force": tuple(f)}
        return make_task(0, MODES["HYBRID"], fingers=self.fingers)


#: States the roles' loop may fall behind the simulator before it skips to the newest
#: (each skipped state is an integral step of the role object not taken; counted)
ROLES_MAX_BACKLOG = 50
#: SCHED_FIFO priority asked for the roles' loop thread (below the daemon's loop, 80):
#: on a loaded machine, a loop at normal priority fell 243 ticks behind the simulator
#: (p50, measured); without the permission it runs at normal priority and says so.
ROLES_RT_PRIORITY = 10


def drive_roles(host: "LcmHost", tc, simp, roles, hand, dt: float, start_seq: int, run) -> None:
    """The HYBRID plan's loop (LcmHost.run_roles): from the state of tick ``start_seq``
    on, for every HAND_STATE / OBJECT_STATE pair the simulator publishes, in order, what the
    in-process RolesTwiddleTask does at that tick: ``roles.start`` at the first, then
    ``roles.update`` with the reference of the next tick (the profile at t + dt); after
    each batch of states read at once, the newest finger tasks go out as one HYBRID
    TASK_COMMAND (a new task_id each: the daemon applies each once). Every state is used,
    in order, even when the loop falls behind (a stall): the role object's integral then
    takes the same steps as in-process; only the newest tasks are sent. Until the simulator
    exits."""
    from dexhand.bus import procs
    from dexhand.bus.udpm import Bus
    from dexhand_lcm import hand_state_t, object_state_t

    remote = RemoteRoles(hand, tc)
    obj = roles.make(remote, hand, dt)
    bus = Bus(procs.with_recv_buf(host.url))
    last_hand = [None]
    pairs: list = []

    def on_hand(_ch, data):
        last_hand[0] = hand_state_t.decode(data)

    def on_object(_ch, data):
        o = object_state_t.decode(data)
        h = last_hand[0]
        if h is not None and h.seq == o.seq:
            pairs.append((h, o))

    bus.subscribe("HAND_STATE", on_hand)
    bus.subscribe("OBJECT_STATE", on_object)
    t_start = None
    run.reference = []
    run.roles_skipped = 0
    old_sched = _raise_priority(ROLES_RT_PRIORITY)
    if old_sched is None:
        host._say(f"the roles' loop runs at normal priority (SCHED_FIFO {ROLES_RT_PRIORITY} "
                  f"not allowed)")
    # A bound for a broken run, as the plain wait for the simulator (not a deadline).
    give_up = time.monotonic() + run.duration * 20 + START_TIMEOUT
    try:
        while simp.poll() is None:
            if time.monotonic() > give_up:
                raise RuntimeError(f"`dexhand sim --lcm` did not finish {run.duration:g} s of "
                                   f"simulated time within {run.duration * 20 + START_TIMEOUT:g} s "
                                   f"of wall time (the roles' loop)")
            bus.handle_timeout(20.0)
            if not pairs:
                continue
            batch = pairs[:]
            del pairs[:]
            if len(batch) > ROLES_MAX_BACKLOG and t_start is not None:
                run.roles_skipped += len(batch) - ROLES_MAX_BACKLOG
                batch = batch[-ROLES_MAX_BACKLOG:]
            for h, o in batch:
                if h.seq < start_seq:
                    continue
                t = h.seq * dt
                if t_start is None:
                    obj.start(h, o)
                    t_start = t
                    run.t_manipulate = t
                    host._say(f"HYBRID roles from the simulator's t = {t:.3f} s")
                angle = roles.angle(t + dt - t_start)
                obj.update(angle, o, h)
                run.reference.append((t + dt, angle))
            if t_start is not None:
                task = remote.task()
                if not run.roles_task_ids:
                    run.roles_first_wall = time.time()
                run.roles_task_ids.add(task.task_id)
                run.roles_task_seq[task.task_id] = batch[-1][0].seq
                tc.send(task)
    finally:
        bus.close()
        if old_sched is not None:
            _restore_priority(old_sched)
    if run.roles_skipped:
        host._say(f"the roles' loop fell behind: {run.roles_skipped} state(s) skipped")
    if t_start is None:
        raise RuntimeError(f"the simulator stopped before the roles began (tick {start_seq})")



def _raise_priority(priority: int):
    """SCHED_FIFO ``priority`` for the calling thread; the old (policy, param), or None
    when not allowed."""
    import os

    try:
        old = (os.sched_getscheduler(0), os.sched_getparam(0))
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))
        return old
    except (OSError, AttributeError):
        return None


def _restore_priority(old) -> None:
    import os

    try:
        os.sched_setscheduler(0, old[0], old[1])
    except OSError:
        pass


def _read(p: Path) -> str:
    try:
        return p.read_text()
    except OSError:
        return ""


def _tail(p: Path, n: int = 20) -> str:
    return "\n".join(_read(p).splitlines()[-n:]) + "\n"


def merge_status(rec, statuses, stats, dt: float):
    """The plant's recording with the controller's status_* columns from GRASP_STATUS
    samples (wall time, grasp_status_t): each held from the tick of the state it answered
    (state_seq) to the next sample; the cumulative counters as reported; the ticks with a
    saturated allocation spread over the ticks between two samples (their count kept); the
    step() percentiles from the last CONTROLLER_STATS (host_compute_us_*)."""
    from dexhand.sim.recording import Recording

    a = dict(rec.arrays)
    t = a["t"]
    n = len(t)
    tick0 = int(round(t[0] / dt)) if n else 0
    samples = sorted(((m.state_seq, m) for _, m in statuses if m.state_seq >= 0),
                     key=lambda x: x[0])
    idx = np.array([s - tick0 for s, _ in samples], dtype=np.int64)
    # For each tick, the last sample at or before it (before the first: the first).
    which = np.searchsorted(idx, np.arange(n), side="right") - 1 if len(idx) else np.zeros(n, int)
    which = np.clip(which, 0, max(len(samples) - 1, 0))

    def col(get, shape=(), dtype=float):
        if not samples:
            return np.zeros((n,) + shape, dtype)
        vals = np.array([get(m) for _, m in samples], dtype=dtype)
        return vals[which]

    a["status_slip_ratio"] = col(lambda m: [c.slip_ratio for c in m.contacts], (4,))
    a["status_force"] = col(lambda m: [c.force for c in m.contacts], (4, 3))
    a["status_contact_normal"] = col(lambda m: [c.normal for c in m.contacts], (4, 3))
    a["status_contact_point"] = col(lambda m: [c.point for c in m.contacts], (4, 3))
    a["status_in_contact"] = col(lambda m: [c.in_contact for c in m.contacts], (4,))
    a["status_num_contacts"] = col(lambda m: m.num_grasp_contacts)
    a["status_grip"] = col(lambda m: m.grip_force)
    a["status_mode"] = col(lambda m: m.mode)
    a["status_position_error"] = col(lambda m: m.object_position_error, (3,))
    a["status_rotation_error"] = col(lambda m: m.object_orientation_error, (3,))
    a["status_qp_feasible"] = col(lambda m: m.qp_feasible)
    for k in ("slip_firings", "qp_failures", "safe_ticks", "rejected_inputs"):
        a[f"status_{k}"] = col(lambda m, k=k: getattr(m, k))
    sat = np.zeros(n, bool)
    prev_i, prev_count = 0, 0
    for (s, m) in samples:
        i = int(np.clip(s - tick0, 0, n))
        k = int(m.saturated_ticks) - prev_count
        if k > 0:
            lo = max(min(prev_i, n - 1), 0)
            hi = max(i, lo + 1)
            span = np.arange(lo, min(hi, n))
            sat[span[:k]] = True  # k <= the ticks between samples, unless ticks were lost
        prev_i, prev_count = i, int(m.saturated_ticks)
    a["status_allocation_saturated"] = sat
    a["status_compute_us"] = np.full(n, np.nan)
    if stats is not None:
        a["host_compute_us_p50"] = np.float64(stats.compute_p50_us)
        a["host_compute_us_p99"] = np.float64(stats.compute_p99_us)
    else:
        a["host_compute_us_p50"] = a["host_compute_us_p99"] = np.float64(math.nan)
    meta = dict(rec.meta)
    meta["host"] = "lcm"
    meta["grasp_status_samples"] = len(samples)
    return Recording(a, meta)


def slip_events(events, statuses, dt: float) -> list:
    """SLIP_EVENTs as the tasks' event dicts (finger, ratio, threshold, action, grip_before,
    grip_after, t): t is the simulator's time of the GRASP_STATUS nearest in arrival (the
    event's own utime is the daemon's wall clock)."""
    if not events or not statuses:
        return []
    walls = np.array([w for w, _ in statuses])
    seqs = np.array([m.state_seq for _, m in statuses])
    out = []
    for w, e in events:
        i = int(np.clip(np.searchsorted(walls, w), 0, len(walls) - 1))
        t = float(max(seqs[i], 0) * dt)
        out.append({"finger": int(e.finger), "ratio": float(e.ratio), "threshold": float(e.threshold),
                    "action": int(e.action), "grip_before": float(e.grip_before),
                    "grip_after": float(e.grip_after), "time": t, "t": t})
    return out
