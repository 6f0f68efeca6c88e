"""External disturbances on the object: a force (at its centre of mass) and a torque,
as a step, a ramp or a pulse in time. Seed 004 §6.1 pulls the block "by an external
force to the point of slippage" and §6.2 applies "an external torque to the block";
these script that from Python:

    sim.add_disturbance(Ramp(force=(0, 0, -3.0), start=0.5, duration=2.0))

Forces and torques are in the world frame (``frame="world"``) or in the palm frame
(``frame="palm"``, turned with the wrist). N and N m. Piecewise scales one wrench by a
piecewise-linear profile (a torque that rises, holds and falls, as the torque-sensing
task's trials need).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def _kind_name(kind) -> str:
    """A WrenchKind as the string this module compares (STEP -> "step"); a string as is."""
    from dexhand._core import WrenchKind

    return kind.name.lower() if isinstance(kind, WrenchKind) else kind


@dataclass
class Disturbance:
    """A wrench profile: ``wrench(t)`` -> (force (3,), torque (3,)) at time t (s).

    kind: "step" (0 before start, full after), "ramp" (0 before start, rising linearly to
    full over `duration`, then held), "pulse" (full for start <= t < start + duration), or
    the dexhand.sim.WrenchKind that names it (kept as its string: the C++ twin,
    WrenchProfile, takes either).
    """

    force: tuple = (0.0, 0.0, 0.0)
    torque: tuple = (0.0, 0.0, 0.0)
    start: float = 0.0
    duration: float = 0.0
    kind: str = "step"
    frame: str = "world"

    def __post_init__(self):
        self.kind = _kind_name(self.kind)
        self.force = np.asarray(self.force, dtype=float).reshape(3)
        self.torque = np.asarray(self.torque, dtype=float).reshape(3)
        if self.kind not in ("step", "ramp", "pulse"):
            raise ValueError(f"Disturbance.kind must be step, ramp or pulse, got {self.kind!r}")
        if self.frame not in ("world", "palm"):
            raise ValueError(f"Disturbance.frame must be world or palm, got {self.frame!r}")
        if not (np.all(np.isfinite(self.force)) and np.all(np.isfinite(self.torque))):
            raise ValueError(f"Disturbance: force {self.force} and torque {self.torque} must be finite")
        if not (self.duration >= 0 and np.isfinite(self.start)):
            raise ValueError(f"Disturbance: need a finite start and duration >= 0, "
                             f"got start={self.start}, duration={self.duration}")
        if self.kind in ("ramp", "pulse") and self.duration <= 0:
            raise ValueError(f"Disturbance: a {self.kind} needs duration > 0")

    def scale(self, t: float) -> float:
        """The profile in [0, 1] at time t."""
        if t < self.start:
            return 0.0
        if self.kind == "step":
            return 1.0
        if self.kind == "ramp":
            return min(1.0, (t - self.start) / self.duration)
        return 1.0 if t < self.start + self.duration else 0.0

    def wrench(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        s = self.scale(t)
        return s * self.force, s * self.torque

    def wrench_profile(self):
        """The same profile as a dexhand.sim.WrenchProfile, for the C++ lock-step loop."""
        from dexhand._core import WrenchProfile

        times = list(getattr(self, "times", ()))
        values = list(getattr(self, "values", ()))
        return WrenchProfile(self.kind, self.force, self.torque, float(self.start),
                             float(self.duration), self.frame, [float(x) for x in times],
                             [float(x) for x in values])


def Step(force=(0.0, 0.0, 0.0), torque=(0.0, 0.0, 0.0), start: float = 0.0, frame: str = "world") -> Disturbance:
    """A force/torque switched on at `start` and held."""
    return Disturbance(force, torque, start, 0.0, "step", frame)


def Ramp(force=(0.0, 0.0, 0.0), torque=(0.0, 0.0, 0.0), start: float = 0.0, duration: float = 1.0,
         frame: str = "world") -> Disturbance:
    """A force/torque rising linearly from 0 at `start` to full at start + duration, then held."""
    return Disturbance(force, torque, start, duration, "ramp", frame)


def Pulse(force=(0.0, 0.0, 0.0), torque=(0.0, 0.0, 0.0), start: float = 0.0, duration: float = 0.1,
          frame: str = "world") -> Disturbance:
    """A force/torque on for [start, start + duration)."""
    return Disturbance(force, torque, start, duration, "pulse", frame)


@dataclass
class Piecewise(Disturbance):
    """A force/torque scaled by a piecewise-linear profile: ``scale(t)`` interpolates
    ``values`` at the increasing ``times`` (s), and holds the first value before the first
    time and the last after the last (any finite values: a negative one reverses the
    wrench)."""

    times: tuple = (0.0,)
    values: tuple = (0.0,)

    def __post_init__(self):
        self.kind = "piecewise"
        self.force = np.asarray(self.force, dtype=float).reshape(3)
        self.torque = np.asarray(self.torque, dtype=float).reshape(3)
        self.times = np.asarray(self.times, dtype=float).reshape(-1)
        self.values = np.asarray(self.values, dtype=float).reshape(-1)
        if self.frame not in ("world", "palm"):
            raise ValueError(f"Disturbance.frame must be world or palm, got {self.frame!r}")
        if not (np.all(np.isfinite(self.force)) and np.all(np.isfinite(self.torque))):
            raise ValueError(f"Piecewise: force {self.force} and torque {self.torque} must be finite")
        if (len(self.times) == 0 or self.times.shape != self.values.shape
                or not np.all(np.isfinite(self.times)) or not np.all(np.isfinite(self.values))):
            raise ValueError(f"Piecewise: need as many finite times as values (at least one), "
                             f"got times {self.times}, values {self.values}")
        if np.any(np.diff(self.times) <= 0):
            raise ValueError(f"Piecewise: times must increase, got {self.times}")
        self.start = float(self.times[0])
        self.duration = float(self.times[-1] - self.times[0])

    def scale(self, t: float) -> float:
        return float(np.interp(t, self.times, self.values))
