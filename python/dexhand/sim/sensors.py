"""Sensor models of the simulated hand: what the controller sees.

The Utah-MIT hand has Hall-effect joint angle sensors and a tension sensor on each of
its 32 tendons (seed 004 §6); the object pose comes from a motion-capture system (its
stand-in here). Every model draws its noise from a numpy Generator given to it, so a
seeded Simulation is bit-for-bit repeatable. Ground truth never passes through here.

- Joint angles: q_meas = quantise(q + b_q + n), n ~ N(0, joint_noise_std^2) per
  reading, b_q a fixed per-joint bias ~ N(0, joint_bias_std^2) drawn once, quantised
  to multiples of joint_quantum (the Hall sensor's ADC step). Velocities are estimated
  from the measured angles: a backward difference through a first-order low-pass of
  cut-off velocity_cutoff_hz (the hand has no velocity sensors).
- Tendon tensions: T_meas = h(T) + b_T + n: h is a play (backlash) operator of half
  width tension_hysteresis (the reading lags a rising tension by up to that much and a
  falling one likewise: a load/unload cycle shows a loop of height 2 h), b_T a fixed
  per-tendon bias ~ N(0, tension_bias_std^2) drawn once, n ~ N(0, tension_noise_std^2).
- Object: pose and twist in the palm frame with Gaussian position noise (m),
  orientation noise (a random rotation vector, rad) and velocity noise.

Velocity filter: its phase lag matters. At 30 Hz (5 ms) a joint-space D term on the
4.8e-6 kg m^2 dip link (Kd dt / M = 0.1) oscillated and dropped the block when the
tendon friction was off; 100 Hz (1.6 ms) did not.

The default numbers are assumed (no Utah-MIT sensor figures were found): a 12-bit
Hall-sensor reading over ~2 rad gives ~0.5 mrad steps; strain-gauge tendon sensors a
few hundredths of a newton of noise and tenths of bias and hysteresis; motion capture
~0.1 mm and ~1 mrad.

The simulation loop runs these models in C++ (dexhand.SimulatedHand, cpp/include/dexhand/sim/
sensor_models.hpp, the same operations in the same order, on the same numpy noise streams);
the classes here are their readable reference and stay usable on their own
(tests/python/test_sim_plant.py holds the two equal tick by tick).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

import dexhand


@dataclass
class SensorParams:
    """Sensor noise settings (see the module doc); zeros give ideal sensors."""

    joint_noise_std: float = 0.0005      # rad
    joint_bias_std: float = 0.0          # rad
    joint_quantum: float = 0.0005        # rad (0 = no quantisation)
    velocity_cutoff_hz: float = 100.0    # Hz (0 = raw backward difference); see the module doc
    tension_noise_std: float = 0.03      # N
    tension_bias_std: float = 0.1        # N
    tension_hysteresis: float = 0.2      # N (half width of the play operator)
    object_position_noise_std: float = 0.0001     # m
    object_orientation_noise_std: float = 0.001   # rad
    object_velocity_noise_std: float = 0.0        # m/s and rad/s

    def check(self) -> None:
        for name, v in vars(self).items():
            if not (v >= 0) or not np.isfinite(v):
                raise ValueError(f"SensorParams.{name} must be finite and >= 0, got {v!r}")

    @classmethod
    def ideal(cls) -> SensorParams:
        """Noise-free, bias-free, hysteresis-free sensors with a raw velocity difference."""
        return cls(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


def quantise(x: np.ndarray, quantum: float) -> np.ndarray:
    return np.rint(x / quantum) * quantum if quantum > 0 else x


class JointSensors:
    """Hall-effect joint angles and velocities estimated from them."""

    def __init__(self, params: SensorParams, rng: np.random.Generator, dt: float):
        self.p = params
        self.rng = rng
        self.dt = dt
        n = dexhand.NUM_JOINTS
        self.bias = rng.normal(0.0, params.joint_bias_std, n) if params.joint_bias_std > 0 else np.zeros(n)
        fc = params.velocity_cutoff_hz
        self.alpha = 1.0 if fc <= 0 else dt / (dt + 1.0 / (2.0 * np.pi * fc))
        self._last_q: np.ndarray | None = None
        self._qd = np.zeros(n)

    def read(self, q_true: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(q_meas (16, rad), qd_est (16, rad/s)) from the true angles; call once per tick."""
        pr = self.p
        q = q_true + self.bias if pr.joint_bias_std > 0 else q_true
        if pr.joint_noise_std > 0:
            q = q + self.rng.normal(0.0, pr.joint_noise_std, q.shape)
        if pr.joint_quantum > 0:
            q = np.rint(q * (1.0 / pr.joint_quantum)) * pr.joint_quantum
        elif q is q_true:
            q = q_true.copy()
        if self._last_q is not None:
            # qd += alpha ((q - q_last) / dt - qd), a new array each tick (the caller keeps it)
            self._qd = self._qd + self.alpha * ((q - self._last_q) / self.dt - self._qd)
        self._last_q = q
        return q, self._qd


class TensionSensors:
    """Tendon tension sensors with a play-operator hysteresis, a fixed bias and noise."""

    def __init__(self, params: SensorParams, rng: np.random.Generator):
        self.p = params
        self.rng = rng
        n = dexhand.NUM_TENDONS
        self.bias = rng.normal(0.0, params.tension_bias_std, n) if params.tension_bias_std > 0 else np.zeros(n)
        self._play: np.ndarray | None = None

    def hysteresis(self, T_true: np.ndarray) -> np.ndarray:
        """The play operator's output: follows T_true with a dead band of +- h."""
        h = self.p.tension_hysteresis
        if self._play is None:
            self._play = T_true.astype(float).copy()
        elif h > 0:
            self._play = np.minimum(np.maximum(self._play, T_true - h), T_true + h)
        else:
            self._play = T_true.astype(float).copy()
        return self._play

    def read(self, T_true: np.ndarray) -> np.ndarray:
        """Measured tensions (32, N) from the true actuator tensions; call once per tick."""
        T = self.hysteresis(T_true) + self.bias
        if self.p.tension_noise_std > 0:
            T = T + self.rng.normal(0.0, self.p.tension_noise_std, T.shape)
        return T


def _rotvec_to_quat_wxyz(v) -> tuple:
    a = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) ** 0.5
    if a < 1e-15:
        return (1.0, 0.5 * v[0], 0.5 * v[1], 0.5 * v[2])
    s = math.sin(0.5 * a) / a
    return (math.cos(0.5 * a), s * v[0], s * v[1], s * v[2])


def quat_mul_wxyz(a, b) -> tuple:
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return (w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2)


class MotionCapture:
    """Object pose and twist in the palm frame, with optional noise (a mocap stand-in)."""

    def __init__(self, params: SensorParams, rng: np.random.Generator):
        self.p = params
        self.rng = rng

    def read(self, position, quaternion_wxyz, linear, angular):
        """(position, quaternion w x y z, linear velocity, angular velocity) measured, as
        numpy arrays, from 3-, 4-, 3- and 3-sequences (tuples are fastest: plain floats)."""
        pr = self.p
        sp, so, sv = (pr.object_position_noise_std, pr.object_orientation_noise_std,
                      pr.object_velocity_noise_std)
        if sp > 0 or so > 0:
            n = self.rng.standard_normal(6).tolist()  # one draw per tick: position, rotation
            if sp > 0:
                position = (position[0] + sp * n[0], position[1] + sp * n[1], position[2] + sp * n[2])
            if so > 0:
                dq = _rotvec_to_quat_wxyz((so * n[3], so * n[4], so * n[5]))
                quaternion_wxyz = quat_mul_wxyz(dq, quaternion_wxyz)  # unit times unit: unit
        pos = np.array(position, dtype=float)
        quat = np.array(quaternion_wxyz, dtype=float)
        v = np.array(linear, dtype=float)
        w = np.array(angular, dtype=float)
        if sv > 0:
            v += self.rng.normal(0.0, sv, 3)
            w += self.rng.normal(0.0, sv, 3)
        return pos, quat, v, w
