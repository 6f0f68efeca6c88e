"""Send tasks to dexhand-daemon over LCM (TASK_COMMAND) and watch what it reports.

    from dexhand.bus.task_client import TaskClient
    with TaskClient("udpm://239.255.76.67:7667?ttl=0") as tc:
        tc.mode("CLOSE")
        tc.wait_status(lambda s: s.mode == 1 and s.grip_force > 0, timeout=5)
        tc.mode("HOLD", grip=2.5)
        tc.estop(); tc.reset()

`dexhand task MODE|estop|reset [--grip N] [--slip-threshold R]` is the command-line form.

Acknowledgment: every task carries a task_id (one per task, from this process's counter
and clock); the daemon echoes the last one it applied in GRASP_STATUS (task_id,
task_result). ``send(..., wait=S)`` / ``request(...)`` wait up to S seconds for it and
raise NoAcknowledgment when no daemon answers; `dexhand task` says so and exits 1.
"""

from __future__ import annotations

import argparse
import itertools
import os
import select
import threading
import time

MODES = {"IDLE": 0, "CLOSE": 1, "HOLD": 2, "MANIPULATE": 3, "HYBRID": 4, "SAFE": 5}
MODE_NAMES = {v: k for k, v in MODES.items()}
ROLES = {"FREE": 0, "MOVER": 1, "FOLLOWER": 2, "FULCRUM": 3, "P_FINGER": 4, "T_FINGER": 5}
#: task_command_t.TRAJECTORY_*
TRAJECTORIES = {"none": 0, "there_and_back": 1, "turn_back_and_forth": 2, "steps": 3}

#: s a task waits for the daemon's acknowledgment by default (GRASP_STATUS comes at 100 Hz;
#: this bounds a start-up of the daemon or a stall of the machine, not the usual 10 ms)
ACK_TIMEOUT = 5.0


class NoAcknowledgment(RuntimeError):
    """No daemon acknowledged a task within the timeout."""


_ids = itertools.count(1)


def new_task_id() -> int:
    """A task_id no other task of this or another process uses at the same time: the
    process's microsecond clock at start, its pid and a counter (non-zero)."""
    return (_ID_BASE + next(_ids)) & 0x7FFFFFFFFFFFFFFF or 1


_ID_BASE = (int(time.time() * 1e6) << 8) ^ (os.getpid() << 40)


def make_task(request: int = 0, mode: int = 0, *, grip: float = 0.0, slip_threshold: float = 0.0,
              close_threshold: float = 0.0, position=None, quaternion=None, twist=None,
              fingers=None, trajectory: dict | None = None, task_id: int | None = None):
    """A task_command_t (0 for a number means: keep the daemon's value).

    fingers: HYBRID's per-finger tasks, four dicts (thumb, index, middle, ring) with
    ``role`` (a ROLES name or number), ``selection`` (3, 1 = position-controlled axis of
    [n, t, o]), ``position`` (desired fingertip, palm frame, m) and ``force`` (desired
    force along the force axes, task frame, N); None: no finger tasks.
    trajectory: MANIPULATE's trajectory as parameters (TaskTrajectory.lcm_fields: kind, a
    TRAJECTORIES name, vector, point, amplitude, period, cycles, dwell, levels)."""
    from dexhand_lcm import task_command_t

    t = task_command_t()
    t.utime = int(time.time() * 1e6)
    t.request = request
    t.mode = mode
    t.object_position = list(position) if position is not None else [0.0, 0.0, 0.0]
    t.object_quaternion = list(quaternion) if quaternion is not None else [0.0, 0.0, 0.0, 0.0]
    t.object_twist = list(twist) if twist is not None else [0.0] * 6
    t.grip_force = float(grip)
    fingers = list(fingers) if fingers is not None else []
    if fingers and len(fingers) != 4:
        raise ValueError(f"make_task: fingers needs 4 entries (thumb, index, middle, ring), got {len(fingers)}")
    t.num_fingers = len(fingers)
    t.finger_role = [int(ROLES[f["role"].upper()] if isinstance(f["role"], str) else f["role"])
                     for f in fingers]
    t.selection = [[float(x) for x in f.get("selection", (0.0, 0.0, 0.0))] for f in fingers]
    t.finger_position = [[float(x) for x in f.get("position", (0.0, 0.0, 0.0))] for f in fingers]
    t.finger_force = [[float(x) for x in f.get("force", (0.0, 0.0, 0.0))] for f in fingers]
    t.slip_threshold = float(slip_threshold)
    t.grasp_force_threshold = float(close_threshold)
    t.task_id = int(task_id) if task_id is not None else new_task_id()
    tr = trajectory or {}
    kind = tr.get("kind", "none")
    t.trajectory = TRAJECTORIES[kind] if isinstance(kind, str) else int(kind)
    t.trajectory_vector = [float(x) for x in tr.get("vector", (0.0, 0.0, 0.0))]
    t.trajectory_point = [float(x) for x in tr.get("point", (0.0, 0.0, 0.0))]
    t.trajectory_amplitude = float(tr.get("amplitude", 0.0))
    t.trajectory_period = float(tr.get("period", 0.0))
    t.trajectory_cycles = int(tr.get("cycles", 0))
    t.trajectory_dwell = float(tr.get("dwell", 0.0))
    t.levels = [float(x) for x in tr.get("levels", ())]
    t.num_levels = len(t.levels)
    return t


class TaskClient:
    """Publishes TASK_COMMAND and keeps the latest GRASP_STATUS and CONTROLLER_STATS."""

    def __init__(self, url: str, *, channel: str = "TASK_COMMAND", keep: bool = False):
        """keep: also keep every GRASP_STATUS (``statuses``) and SLIP_EVENT (``slip_events``)
        with the wall time it arrived (time.time()), for a host that scores a run from
        them (dexhand.bus.lcm_host)."""
        from dexhand.bus.udpm import Bus

        self.lc = Bus(url)
        self.url = url
        self.channel = channel
        self.status = None
        self.stats = None
        self.keep = keep
        self.statuses: list = []
        self.slip_events: list = []
        self._lock = threading.Lock()
        self._stop = False
        self.lc.subscribe("GRASP_STATUS", self._on_status)
        self.lc.subscribe("CONTROLLER_STATS", self._on_stats)
        if keep:
            self.lc.subscribe("SLIP_EVENT", self._on_slip)
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._thread.start()

    def _on_status(self, _ch, data):
        from dexhand_lcm import grasp_status_t

        m = grasp_status_t.decode(data)
        with self._lock:
            self.status = m
            if self.keep:
                self.statuses.append((time.time(), m))

    def _on_slip(self, _ch, data):
        from dexhand_lcm import slip_event_t

        m = slip_event_t.decode(data)
        with self._lock:
            self.slip_events.append((time.time(), m))

    def _on_stats(self, _ch, data):
        from dexhand_lcm import controller_stats_t

        with self._lock:
            self.stats = controller_stats_t.decode(data)

    def _spin(self):
        while not self._stop:
            r, _, _ = select.select([self.lc.fileno()], [], [], 0.05)
            if r:
                self.lc.handle()

    def send(self, task, wait: float | None = None, resend_every: float = 0.5):
        """Publish ``task``. With ``wait`` (s): until GRASP_STATUS says the daemon applied
        it (its task_id), re-sending every ``resend_every`` s (a datagram can be lost; a
        task is idempotent); returns that status, or raises NoAcknowledgment after
        ``wait`` s with none. Without: returns None at once."""
        data = task.encode()
        self.lc.publish(self.channel, data)
        if wait is None:
            return None
        end = time.monotonic() + wait
        next_send = time.monotonic() + resend_every
        while True:
            with self._lock:
                s = self.status
            if s is not None and s.task_id == task.task_id:
                return s
            now = time.monotonic()
            if now >= end:
                raise NoAcknowledgment(
                    f"no daemon acknowledged the task (task_id {task.task_id}) on {self.url} "
                    f"within {wait:g} s" + ("" if self.status is not None else
                                             ": no GRASP_STATUS at all (is dexhand-daemon running?)"))
            if now >= next_send:
                self.lc.publish(self.channel, data)
                next_send = now + resend_every
            time.sleep(0.005)

    def mode(self, name: str, wait: float | None = None, **kw):
        """Switch the daemon's mode (IDLE, CLOSE, HOLD, MANIPULATE, HYBRID); ``wait``: see
        send(); the keywords are make_task's."""
        return self.send(make_task(0, MODES[name.upper()], **kw), wait=wait)

    def estop(self, wait: float | None = None):
        return self.send(make_task(1), wait=wait)

    def reset(self, wait: float | None = None):
        return self.send(make_task(2), wait=wait)

    def wait_status(self, predicate, timeout: float) -> bool:
        """Wait (bounded) until predicate(latest GRASP_STATUS) holds."""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            with self._lock:
                s = self.status
            if s is not None and predicate(s):
                return True
            time.sleep(0.01)
        return False

    def wait_stats(self, predicate, timeout: float) -> bool:
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            with self._lock:
                s = self.stats
            if s is not None and predicate(s):
                return True
            time.sleep(0.01)
        return False

    def close(self) -> None:
        self._stop = True
        self._thread.join(1.0)
        self.lc.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def add_arguments(p: argparse.ArgumentParser) -> None:
    from dexhand.bus.procs import DEFAULT_URL

    p.add_argument("task", help="a mode (IDLE, CLOSE, HOLD, MANIPULATE, HYBRID), estop or reset")
    p.add_argument("--url", default=DEFAULT_URL, help=f"LCM URL with ttl=0 (default {DEFAULT_URL})")
    p.add_argument("--grip", type=float, default=0.0, help="grip force (N); 0 keeps the daemon's")
    p.add_argument("--slip-threshold", type=float, default=0.0,
                   help="slip reflex threshold |f_t|/f_n; 0 keeps the daemon's")
    p.add_argument("--close-threshold", type=float, default=0.0,
                   help="CLOSE ends when the thumb's normal force passes this (N); 0 keeps")
    p.add_argument("--timeout", type=float, default=ACK_TIMEOUT,
                   help=f"s to wait for the daemon's acknowledgment in GRASP_STATUS (default "
                        f"{ACK_TIMEOUT:g}); without one the command says so and exits 1")


def check_task_numbers(args: argparse.Namespace) -> None:
    """Refuse a number the daemon could not use: finite and >= 0 (0 keeps the daemon's)."""
    import math

    for flag, v in (("--grip", args.grip), ("--slip-threshold", args.slip_threshold),
                    ("--close-threshold", args.close_threshold)):
        if not (math.isfinite(v) and v >= 0.0):
            raise ValueError(f"{flag} must be a finite number >= 0 (0 keeps the daemon's value), "
                             f"got {v}")
    timeout = getattr(args, "timeout", ACK_TIMEOUT)
    if not (math.isfinite(timeout) and 0.0 < timeout <= 3600.0):
        raise ValueError(f"--timeout must be a number of seconds in (0, 3600], got {timeout}")


def cli_main(args: argparse.Namespace) -> int:
    """`dexhand task`: send one TASK_COMMAND to dexhand-daemon."""
    from dexhand.bus.udpm import check_url

    t = args.task.upper()
    if t not in MODES and t not in ("ESTOP", "RESET"):
        raise ValueError(f"task {args.task!r}: expected one of {', '.join(MODES)}, estop, reset")
    check_task_numbers(args)
    check_url(args.url)
    timeout = getattr(args, "timeout", ACK_TIMEOUT)
    with TaskClient(args.url) as tc:
        try:
            if t == "ESTOP":
                st = tc.estop(wait=timeout)
            elif t == "RESET":
                st = tc.reset(wait=timeout)
            else:
                st = tc.mode(t, wait=timeout, grip=args.grip, slip_threshold=args.slip_threshold,
                             close_threshold=args.close_threshold)
        except NoAcknowledgment as e:
            print(f"[dexhand task] sent {t} on {args.url}: NOT acknowledged: {e}")
            return 1
    result = "applied" if st.task_result == 0 else "REFUSED"
    why = ""
    if st.mode == MODES["SAFE"] and t not in ("SAFE", "ESTOP"):
        why = (" (no fresh HAND_STATE: the watchdog holds the safe command until a hand "
               "answers; or e-stopped: `dexhand task reset`)")
    print(f"[dexhand task] {t} acknowledged by the daemon on {args.url}: {result}; mode now "
          f"{MODE_NAMES.get(st.mode, st.mode)}{why}")
    return 0 if st.task_result == 0 else 1
