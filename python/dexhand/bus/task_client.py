"""Send tasks to dexhand-daemon over LCM (TASK_COMMAND) and watch what it reports.

    from dexhand.bus.task_client import TaskClient
    with TaskClient("udpm://239.255.76.67:7667?ttl=0") as tc:
        tc.mode("CLOSE")
        tc.wait_status(lambda s: s.mode == 1 and s.grip_force > 0, timeout=5)
        tc.mode("HOLD", grip=2.5)
        tc.estop(); tc.reset()

`dexhand task MODE|estop|reset [--grip N] [--slip-threshold R]` is the command-line form.
"""

from __future__ import annotations

import argparse
import select
import threading
import time

MODES = {"IDLE": 0, "CLOSE": 1, "HOLD": 2, "MANIPULATE": 3, "HYBRID": 4, "SAFE": 5}
MODE_NAMES = {v: k for k, v in MODES.items()}


def make_task(request: int = 0, mode: int = 0, *, grip: float = 0.0, slip_threshold: float = 0.0,
              close_threshold: float = 0.0, position=None, quaternion=None, twist=None):
    """A task_command_t (0 for a number means: keep the daemon's value)."""
    from dexhand_lcm import task_command_t

    t = task_command_t()
    t.utime = int(time.time() * 1e6)
    t.request = request
    t.mode = mode
    t.object_position = list(position) if position is not None else [0.0, 0.0, 0.0]
    t.object_quaternion = list(quaternion) if quaternion is not None else [0.0, 0.0, 0.0, 0.0]
    t.object_twist = list(twist) if twist is not None else [0.0] * 6
    t.grip_force = float(grip)
    t.num_fingers = 0
    t.finger_role = []
    t.selection = []
    t.slip_threshold = float(slip_threshold)
    t.grasp_force_threshold = float(close_threshold)
    return t


class TaskClient:
    """Publishes TASK_COMMAND and keeps the latest GRASP_STATUS and CONTROLLER_STATS."""

    def __init__(self, url: str, *, channel: str = "TASK_COMMAND"):
        from dexhand.bus.udpm import Bus

        self.lc = Bus(url)
        self.channel = channel
        self.status = None
        self.stats = None
        self._lock = threading.Lock()
        self._stop = False
        self.lc.subscribe("GRASP_STATUS", self._on_status)
        self.lc.subscribe("CONTROLLER_STATS", self._on_stats)
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._thread.start()

    def _on_status(self, _ch, data):
        from dexhand_lcm import grasp_status_t

        with self._lock:
            self.status = grasp_status_t.decode(data)

    def _on_stats(self, _ch, data):
        from dexhand_lcm import controller_stats_t

        with self._lock:
            self.stats = controller_stats_t.decode(data)

    def _spin(self):
        while not self._stop:
            r, _, _ = select.select([self.lc.fileno()], [], [], 0.05)
            if r:
                self.lc.handle()

    def send(self, task) -> None:
        self.lc.publish(self.channel, task.encode())

    def mode(self, name: str, **kw) -> None:
        """Switch the daemon's mode (IDLE, CLOSE, HOLD, MANIPULATE, HYBRID)."""
        self.send(make_task(0, MODES[name.upper()], **kw))

    def estop(self) -> None:
        self.send(make_task(1))

    def reset(self) -> None:
        self.send(make_task(2))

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


def check_task_numbers(args: argparse.Namespace) -> None:
    """Refuse a number the daemon could not use: finite and >= 0 (0 keeps the daemon's)."""
    import math

    for flag, v in (("--grip", args.grip), ("--slip-threshold", args.slip_threshold),
                    ("--close-threshold", args.close_threshold)):
        if not (math.isfinite(v) and v >= 0.0):
            raise ValueError(f"{flag} must be a finite number >= 0 (0 keeps the daemon's value), "
                             f"got {v}")


def cli_main(args: argparse.Namespace) -> int:
    """`dexhand task`: send one TASK_COMMAND to dexhand-daemon."""
    from dexhand.bus.udpm import check_url

    t = args.task.upper()
    if t not in MODES and t not in ("ESTOP", "RESET"):
        raise ValueError(f"task {args.task!r}: expected one of {', '.join(MODES)}, estop, reset")
    check_task_numbers(args)
    check_url(args.url)
    with TaskClient(args.url) as tc:
        if t == "ESTOP":
            tc.estop()
        elif t == "RESET":
            tc.reset()
        else:
            tc.mode(t, grip=args.grip, slip_threshold=args.slip_threshold,
                    close_threshold=args.close_threshold)
        time.sleep(0.05)  # let the datagram leave before the socket closes
    print(f"[dexhand task] sent {t} on {args.url}")
    return 0
