"""A simulation run as numpy arrays over time, saved to and loaded from .npz.

Fields (n ticks; palm frame unless the name says world; quaternions w, x, y, z):

| field | shape | what |
|---|---|---|
| t | (n,) | s, the tick's time (the state is read and the command computed at t) |
| q, qd | (n, 16) | measured joint angles (rad) and estimated velocities (rad/s), what the controller saw |
| q_true, qd_true | (n, 16) | true joint angles and velocities |
| tendon_tension | (n, 32) | measured tensions (N), what the controller saw |
| tendon_tension_true | (n, 32) | true actuator tensions (N) |
| tension_command | (n, 32) | commanded tensions as sent (N; NaN kept as sent) |
| tension_applied | (n, 32) | the command after the checks (N) |
| joint_torque_true | (n, 16) | R T of the true tensions at t (N m): the tendons' torque alone, without the joint damping and the tendon friction |
| joint_torque_applied | (n, 16) | the joint torque pybullet is given for the step from t to t + dt (N m): R T of the tensions after the actuators advanced, - b qd, + the explicit tendon friction (with the implicit friction, pybullet adds its own within joint_friction) |
| joint_friction | (n, 16) | tendon friction torque bound per joint (N m) |
| object_position, object_quaternion | (n, 3), (n, 4) | measured (mocap stand-in) object pose |
| object_position_true, object_quaternion_true | (n, 3), (n, 4) | true object pose |
| object_linear_velocity_true, object_angular_velocity_true | (n, 3) | true twist |
| contact_force_true | (n, 5, 3) | contact force on the object from thumb, index, middle, ring, palm (N) |
| contact_normal_force_true | (n, 5) | summed normal force magnitudes per group (N) |
| contact_count | (n, 5) | contact points per group |
| contact_point_true | (n, 5, 3) | normal-force-weighted mean contact point (m; NaN if none) |
| contact_link_force_true | (n, L + 1, 3) | contact force on the object from each hand link, row 0 the base (palm), row i + 1 pybullet link i (N) |
| contact_link_normal_force_true, contact_link_count | (n, L + 1) | per hand link: summed normal force (N), points |
| extra_object_position_true, extra_object_quaternion_true | (n, m, 3), (n, m, 4) | the m objects beside the loop object (Simulation's extra_objects), true pose |
| extra_object_linear_velocity_true, extra_object_angular_velocity_true | (n, m, 3) | their true twist |
| extra_contact_link_force_true | (n, m, L + 1, 3) | contact force on extra object k from each hand link, rows as contact_link_force_true (N) |
| extra_contact_link_normal_force_true, extra_contact_link_count | (n, m, L + 1) | per extra object and hand link: summed normal force (N), points |
| object_contact_force_true | (n, P, 3) | per object pair (i, j), i < j (object 0 the loop object, k + 1 extra object k; P = (m + 1) m / 2 rows in dexhand.sim.object_pair_index order): the force of object i on object j (N) |
| object_contact_point_true, object_contact_normal_true | (n, P, 3) | the pair's merged contact: the point on i, the unit normal into j (NaN without contact) |
| object_contact_normal_force_true, object_contact_count | (n, P) | the pair's summed normal force (N), points |
| disturbance_force, disturbance_torque | (n, 3) | external wrench on the object, palm frame |
| mode | (n,) | the command's mode (int, -1 if none) |
| command_rejected | (n,) | cumulative count of bad command entries (clamped or rejected) |
| status_<name> | (n, ...) | the controller's status fields, if it has a ``status`` |
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np


class Recording:
    """Arrays over time, accessed as attributes (``rec.t``, ``rec.object_position``) or
    by name (``rec["t"]``); ``meta`` holds the run's settings (JSON-able)."""

    def __init__(self, arrays: dict[str, np.ndarray], meta: dict | None = None):
        object.__setattr__(self, "arrays", dict(arrays))
        object.__setattr__(self, "meta", dict(meta or {}))

    def __getattr__(self, name: str) -> np.ndarray:
        try:
            return self.arrays[name]
        except KeyError:
            raise AttributeError(f"Recording has no field {name!r}; fields: "
                                 f"{', '.join(sorted(self.arrays))}") from None

    def __getitem__(self, name: str) -> np.ndarray:
        return self.__getattr__(name)

    def __contains__(self, name: str) -> bool:
        return name in self.arrays

    def __len__(self) -> int:
        return len(self.arrays.get("t", ()))

    @property
    def fields(self) -> list[str]:
        return sorted(self.arrays)

    def save(self, path: str | Path) -> Path:
        """Write an .npz (the arrays, plus the settings as JSON in '__meta__')."""
        path = Path(path)
        if path.suffix != ".npz":
            path = path.with_suffix(path.suffix + ".npz") if path.suffix else path.with_suffix(".npz")
        np.savez_compressed(path, __meta__=np.array(json.dumps(self.meta)), **self.arrays)
        return path

    @classmethod
    def load(cls, path: str | Path) -> Recording:
        """Read an .npz written by save(), or a stream (read_stream)."""
        path = Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"no recording {path}")
        with open(path, "rb") as f:
            if f.read(len(STREAM_MAGIC)) == STREAM_MAGIC:
                return read_stream(path)
        with np.load(path, allow_pickle=False) as z:
            arrays = {k: z[k] for k in z.files if k != "__meta__"}
            meta = json.loads(str(z["__meta__"])) if "__meta__" in z.files else {}
        return cls(arrays, meta)

    def identical(self, other: Recording) -> bool:
        """Same fields with bit-identical contents (NaNs in the same places)."""
        if set(self.arrays) != set(other.arrays):
            return False
        return all(self.arrays[k].shape == other.arrays[k].shape and
                   self.arrays[k].tobytes() == other.arrays[k].tobytes() for k in self.arrays)

    def __repr__(self) -> str:
        span = f"{self.t[0]:.3f}..{self.t[-1]:.3f} s" if len(self) else "empty"
        return f"<Recording {len(self)} ticks, {span}, {len(self.arrays)} fields>"


STREAM_MAGIC = b"DEXHAND-RECORDING-STREAM 2\n"
INT_FIELDS = ("mode", "command_rejected", "contact_count", "contact_link_count")


def read_stream(path: str | Path) -> Recording:
    """A recording streamed tick by tick (cpp Recorder::open_stream; Simulation.
    stream_recording; dexhand sim --lcm --record): STREAM_MAGIC, one JSON line {"fields":
    {name: [row shape]}, "meta": {...}}, then per tick every field's row in that order as
    little-endian float64. A last, partly written tick (a run that was killed) is dropped."""
    data = Path(path).read_bytes()
    pos = len(STREAM_MAGIC)
    end = data.index(b"\n", pos)
    header = json.loads(data[pos:end])
    fields = {k: tuple(v) for k, v in header["fields"].items()}
    dtype = np.dtype([(k, "<f8", shape) for k, shape in fields.items()])
    body = memoryview(data)[end + 1:]
    n = len(body) // dtype.itemsize
    rows = np.frombuffer(body[:n * dtype.itemsize], dtype=dtype)
    arrays = {}
    for k in fields:
        a = np.array(rows[k])
        arrays[k] = a.astype(np.int64) if k in INT_FIELDS else a
    return Recording(arrays, header.get("meta"))
