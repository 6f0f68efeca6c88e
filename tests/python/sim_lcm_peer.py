"""The test side of `dexhand sim --lcm` (shared by test_sim_lcm.py and test_sim_lcm_host.py):
a listener for HAND_STATE / OBJECT_STATE that also sends HAND_COMMANDs, on dexhand.bus.udpm
(a plain lcm.LCM receiver crashes on two hostile datagrams), and the simulator as a process
started and stopped by SIGINT. Every wait is bounded (seconds, to ride out host stalls)."""

from __future__ import annotations

import signal
import subprocess
import sys
import time

import pytest
from dexhand_lcm import hand_command_t, hand_state_t, object_state_t

from dexhand.bus.udpm import Bus

_open: list = []


def close_listeners() -> None:
    """Close every listener's receive socket (the receiver keeps its own socket)."""
    while _open:
        _open.pop().close()


class HandListener:
    """HAND_STATE and OBJECT_STATE as they arrive (decoded), and HAND_COMMANDs sent back."""

    def __init__(self, url: str):
        self.bus = Bus(url)
        _open.append(self.bus)
        self.states: list = []
        self.objects: list = []
        self.bus.subscribe("HAND_STATE", lambda c, d: self.states.append(hand_state_t.decode(d)))
        self.bus.subscribe("OBJECT_STATE", lambda c, d: self.objects.append(object_state_t.decode(d)))

    def wait(self, cond, timeout: float, proc=None) -> bool:
        """Until cond() (True), the timeout or ``proc``'s exit (cond() then)."""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if cond():
                return True
            if proc is not None and proc.poll() is not None:
                return cond()
            self.bus.handle_timeout(50)
        return cond()

    def command(self, tension, state_seq: int, seq: int = 0, mode: int | None = None) -> None:
        """A HAND_COMMAND (mode: hand_command_t.MODE_*, default HOLD) with these 32
        tensions, answering ``state_seq``."""
        m = hand_command_t()
        m.seq, m.state_seq = seq, state_seq
        m.num_tendons, m.tendon_tension = 32, list(map(float, tension))
        m.num_joints, m.joint_torque = 16, [0.0] * 16
        m.mode = hand_command_t.MODE_HOLD if mode is None else mode
        self.bus.publish("HAND_COMMAND", m.encode())


def start_sim(url: str, *extra: str, duration: str = "120") -> subprocess.Popen:
    """`dexhand sim --lcm --url URL --duration S ...` as a process (text pipes)."""
    return subprocess.Popen([sys.executable, "-m", "dexhand", "sim", "--lcm", "--url", url,
                             "--duration", duration, *extra],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def stop_sim(proc: subprocess.Popen) -> tuple[int, str]:
    """SIGINT (if still running), then its exit code and stderr; fails the test if it does
    not stop within 30 s."""
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
    try:
        _, err = proc.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        proc.kill()
        _, err = proc.communicate()
        pytest.fail(f"dexhand sim did not stop on SIGINT; stderr: {err}")
    return proc.returncode, err
