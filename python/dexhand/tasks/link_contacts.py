"""Ground-truth contacts of every hand link with an object, read from pybullet (issue 17).

The enveloping and two-object tasks need the contacts on every link (the palm,
proximal, middle and distal links) and between objects: they read pybullet's contact
points of any pair of bodies through its Python API and merge them per link with the
simulator's contact summary (summarise_link_contacts, cpp/src/sim/contact_summary.cpp,
the code that gives the recording's contact_link_* truth). Palm frame, SI units.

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


def body_contacts(world, body_a: int, body_b: int, names: dict[int, str] | None = None,
                  max_distance: float = 1e-4) -> list[LinkContact]:
    """The contacts of body A with body B now, one LinkContact per touching link of A (A's
    base is link -1), merged by the simulator's contact summary
    (dexhand.sim.summarise_link_contacts, cpp/src/sim/contact_summary.cpp: force on B,
    normal-force weighted point on A and normal into B); points farther apart than
    ``max_distance`` m are left out. ``names``: link index -> name (default "link<i>",
    "base" for -1)."""
    from dexhand.sim import summarise_link_contacts
    from dexhand.sim.simulation import contact_rows

    c = world.client
    rows = contact_rows(p.getContactPoints(body_a, body_b, physicsClientId=c))
    rows = rows[rows[:, 14] <= max_distance]
    n_links = p.getNumJoints(body_a, physicsClientId=c)
    s = summarise_link_contacts(rows, n_links, body_b)
    R = world.wrist_rotation.T  # world -> palm
    out = []
    for r in np.flatnonzero(s["count"] > 0):
        link = int(r) - 1
        name = (names or {}).get(link, "base" if link < 0 else f"link{link}")
        out.append(LinkContact(link=name, link_index=link, point=world.to_palm(s["point"][r]),
                               normal=R @ s["normal"][r], force=R @ s["force"][r],
                               normal_force=float(s["normal_force"][r]),
                               num_points=int(s["count"][r])))
    return out


def hand_contacts(world, body: int, names: dict[int, str] | None = None,
                  max_distance: float = 1e-4) -> list[LinkContact]:
    """The hand's contacts with ``body`` now, one LinkContact per touching link (points
    farther apart than ``max_distance`` m are left out), in pybullet's link order."""
    return body_contacts(world, world.hand_id, body,
                         names if names is not None else link_names(world), max_distance)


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


def vector_in_link(world, link_index: int, vector_palm) -> np.ndarray:
    """A palm-frame direction in the URDF frame of hand link ``link_index`` (rotation only)."""
    c = world.client
    if link_index < 0:
        raise ValueError("vector_in_link: the palm (link -1) is the palm frame itself")
    ls = p.getLinkState(world.hand_id, link_index, computeForwardKinematics=True,
                        physicsClientId=c)
    from dexhand.sim.world import quat_to_matrix

    return quat_to_matrix(ls[5]).T @ (world.wrist_rotation @ np.asarray(vector_palm, dtype=float))
