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

The simulation loop runs these models in C++ (dexhand.sim.SimulatedHand, cpp/include/dexhand/sim/
sensor_models.hpp, on numpy noise streams); their numpy reference, for the tests only, is
tests/python/plant_reference.py (test_sim_plant.py holds the two equal tick by tick, the
same operations in the same order on the same streams).
"""

from __future__ import annotations

from dataclasses import dataclass

from dexhand._core import sensor_parameters


def check_against_table(params: object, struct_name: str, rows: list[dict]) -> None:
    """Raise ValueError naming the first field of `params` outside its row's range (rows:
    dexhand.sim.actuator_parameters() or sensor_parameters(), the C++ table)."""
    for row in rows:
        name = row["name"]
        v = float(getattr(params, name))
        hi_ok = v <= row["hi"] if row["hi_closed"] else v < row["hi"]
        if not (v >= row["lo"] and hi_ok):
            raise ValueError(f"{struct_name}.{name} must be in {row['range']}, got {v!r}")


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
        # The ranges are the C++ table's (cpp/include/dexhand/sim/sim_parameters.hpp).
        check_against_table(self, "SensorParams", sensor_parameters())

    @classmethod
    def ideal(cls) -> SensorParams:
        """Noise-free, bias-free, hysteresis-free sensors with a raw velocity difference."""
        return cls(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
