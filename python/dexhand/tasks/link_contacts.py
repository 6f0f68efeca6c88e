"""Ground-truth contacts of every hand link with an object, read from pybullet (issue 17).

The simulator's contact summary (dexhand.sim, cpp/src/sim) reports fingertip contacts
only; the enveloping and two-object tasks need the contacts on every link (the palm,
proximal, middle and distal links), so they read pybullet's contact points here, through
its Python API, and merge them per link. Palm frame, SI units.

pybullet's getContactPoints(A = hand, B = object) gives, per point, contactNormalOnB
(unit, from B toward A: out of the object), the normal force (>= 0) that pushes A away
from B, and two lateral friction forces along lateralFrictionDir1/2 acting on A (the
tasks' static balance check, tau = J^T f within 1e-3 N m, fixes these signs). The force
of the hand link on the object is therefore f = -(f_n n_B + f_1 d_1 + f_2 d_2).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pybullet as p


@dataclasses.dataclass
class LinkContact:
    """The contact points of one hand link with the object, merged (palm frame)."""

    #: URDF link name ("palm" for the base; a distal link carries the merged tip)
    link: str
    link_index: int       #: pybullet link index (-1: the palm)
    point: np.ndarray     #: (3,) m, on the hand link's surface, normal-force weighted mean
    normal: np.ndarray    #: (3,) unit, into the object (inward, grasp/ convention)
    force: np.ndarray     #: (3,) N, the force of the link on the object
    normal_force: float   #: N, sum over the points
    num_points: int       #: pybullet contact points merged

    @property
    def tangential_ratio(self) -> float:
        """|f_t| / f_n of the merged force (NaN without normal force)."""
        fn = float(self.force @ self.normal)
        ft = np.linalg.norm(self.force - fn * self.normal)
        return float(ft / fn) if fn > 0 else float("nan")


def link_names(world) -> dict[int, str]:
    """pybullet link index -> URDF link name of the world's hand (-1: "palm")."""
    c = world.client
    names = {-1: "palm"}
    for i in range(p.getNumJoints(world.hand_id, physicsClientId=c)):
        names[i] = p.getJointInfo(world.hand_id, i, physicsClientId=c)[12].decode()
    return names


def hand_contacts(world, body: int, names: dict[int, str] | None = None,
                  max_distance: float = 1e-4) -> list[LinkContact]:
    """The hand's contacts with ``body`` now, one LinkContact per touching link (points
    farther apart than ``max_distance`` m are left out), in pybullet's link order."""
    c = world.client
    names = names if names is not None else link_names(world)
    R = world.wrist_rotation.T  # world -> palm
    per_link: dict[int, list] = {}
    for cp in p.getContactPoints(world.hand_id, body, physicsClientId=c):
        if cp[8] > max_distance:
            continue
        per_link.setdefault(cp[3], []).append(cp)
    out = []
    for link in sorted(per_link):
        pts = per_link[link]
        fn = np.array([cp[9] for cp in pts])
        nB = np.array([cp[7] for cp in pts])
        f = -(fn[:, None] * nB
              + np.array([cp[10] for cp in pts])[:, None] * np.array([cp[11] for cp in pts])
              + np.array([cp[12] for cp in pts])[:, None] * np.array([cp[13] for cp in pts]))
        w = fn / fn.sum() if fn.sum() > 0 else np.full(len(pts), 1.0 / len(pts))
        point_w = (w[:, None] * np.array([cp[5] for cp in pts])).sum(axis=0)
        normal_w = -(w[:, None] * nB).sum(axis=0)
        normal_w /= np.linalg.norm(normal_w)
        out.append(LinkContact(link=names[link], link_index=int(link),
                               point=world.to_palm(point_w), normal=R @ normal_w,
                               force=R @ f.sum(axis=0), normal_force=float(fn.sum()),
                               num_points=len(pts)))
    return out


def point_in_link(world, link_index: int, point_palm) -> np.ndarray:
    """A palm-frame point in the URDF frame of hand link ``link_index`` (m)."""
    c = world.client
    if link_index < 0:
        raise ValueError("point_in_link: the palm (link -1) is the palm frame itself")
    ls = p.getLinkState(world.hand_id, link_index, computeForwardKinematics=True,
                        physicsClientId=c)
    from dexhand.sim.world import quat_to_matrix

    Rl = quat_to_matrix(ls[5])
    return Rl.T @ (world.to_world(point_palm) - np.asarray(ls[4]))
