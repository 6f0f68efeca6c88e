"""The placer: what holds the object between the open fingers until the grasp takes it, as
an experimenter's hand would (seed 004 sec. 6.1's grasp from an open hand; issue 14).

A pybullet fixed constraint of the object to the world at its pose when placed, its force
bounded by ``weights`` times the object's weight (N; the bound applies to each of the
constraint's rows): it holds the object up against gravity but gives way to the closing
fingers (they push it into the thumb's path), so that letting go does not release a
squeeze built against an immovable object.

When it lets go:
- in-process (tasks/grasp_reflex.py OpenHandGrasp): on the tick the task switches CLOSE ->
  HOLD, before that tick's physics;
- `dexhand sim --lcm` (both hosts; sim_runner --placer): before the physics of the first
  tick that applies a HAND_COMMAND whose mode says the grasp is made (``releases(mode)``:
  HOLD, MANIPULATE or HYBRID; the daemon's CLOSE -> HOLD), the same tick in the
  recording's ``mode`` channel. The C++ host (LcmHandHost) removes the same constraint
  through pybullet's C API (PybulletPhysics::remove_constraint).
"""

from __future__ import annotations

import numpy as np

#: The placer's force bound, in the object's weights (grasp_reflex's default).
PLACER_WEIGHTS = 2.0

#: hand_command_t modes at which the placer lets go: the grasp is made (HOLD) or used
#: (MANIPULATE, HYBRID). Not CLOSE, IDLE or SAFE (a watchdog's pretension is no grasp).
RELEASE_MODES = (2, 3, 4)


def releases(mode) -> bool:
    """True when a command of controller mode ``mode`` (an int or a dexhand.Mode) lets the
    placer go."""
    return int(getattr(mode, "value", mode)) in RELEASE_MODES


class Placer:
    """A force-bounded fixed constraint of ``sim``'s object to the world at its current
    pose (the module doc). ``release()`` removes it (again: nothing); ``id`` is pybullet's
    constraint id (None once released)."""

    def __init__(self, sim, weights: float = PLACER_WEIGHTS):
        import pybullet as p

        if sim.object_id is None:
            raise ValueError("Placer: the simulation has no object to hold")
        if not (np.isfinite(weights) and weights > 0):
            raise ValueError(f"Placer: weights must be a finite number > 0, got {weights!r}")
        w = sim.world
        self._p, self._client = p, w.client
        pos, orn = w.body_pose(sim.object_id)
        self.id = p.createConstraint(sim.object_id, -1, -1, -1, p.JOINT_FIXED, [0, 0, 0],
                                     [0, 0, 0], pos.tolist(), childFrameOrientation=orn.tolist(),
                                     physicsClientId=w.client)
        self.weights = float(weights)
        self.max_force = self.weights * sim.object_mass * float(np.linalg.norm(sim.gravity_palm))
        p.changeConstraint(self.id, maxForce=self.max_force, physicsClientId=w.client)

    def release(self) -> None:
        if self.id is not None:
            self._p.removeConstraint(self.id, physicsClientId=self._client)
            self.id = None

    def forget(self) -> None:
        """The constraint was removed by another owner (the C++ host): do not remove it again."""
        self.id = None
