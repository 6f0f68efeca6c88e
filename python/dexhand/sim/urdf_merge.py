"""A URDF with its fixed-joint leaf links merged into their parents, for pybullet.

Why: the hand's fingertip links hang on fixed joints. Each is a link of its own in Bullet's
articulated-body and constraint-row loops and a collision object of its own in the
broadphase, though it moves rigidly with its distal link. Merged, the simulated bodies are
the same and a step costs 14 us less (146 -> 132 us, the held block). pybullet's own
URDF_MERGE_FIXED_LINKS cannot be used: it puts the merged centre of mass as if the parent's
were at its link origin (pybullet 3.2.x; the index distal's COM at 7.7 mm instead of
13.9 mm), which changes the dynamics; test_sim_world checks ours against KDL on the
original file.

The merge is rigid-body algebra: the masses add, the centre of mass is their weighted mean,
and the inertias, turned into the parent's frame (R I R^T), move to the common centre by the
parallel-axis theorem, I + m (|d|^2 1 - d d^T). Visuals and collisions keep their poses.

What does change: Bullet keeps one set of contact coefficients per link, so the merged link
takes the leaf's <contact> (the fingertip rubber's spinning friction, 0.3 mm) for its
parent's shapes too. On the hand that is the distal phalanx's cylinder, which had 0:
contacts on it get the fingertip's torsional friction. Keeping the parent's instead would
take the soft-finger torsion away from every fingertip (the twiddle's contact-line angle
then reads 0.65 of the true one instead of 0.9).
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np


@dataclass
class MergedLink:
    """A link folded into `parent`: its frame in the parent's frame (4 x 4)."""

    name: str
    parent: str
    transform: np.ndarray


def rpy_matrix(rpy) -> np.ndarray:
    """URDF's roll-pitch-yaw: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def matrix_rpy(R: np.ndarray) -> np.ndarray:
    """The inverse of rpy_matrix (pitch in [-pi/2, pi/2])."""
    pitch = np.arcsin(-np.clip(R[2, 0], -1.0, 1.0))
    if abs(R[2, 0]) < 1.0 - 1e-12:
        return np.array([np.arctan2(R[2, 1], R[2, 2]), pitch, np.arctan2(R[1, 0], R[0, 0])])
    return np.array([0.0, pitch, np.arctan2(-R[0, 1], R[1, 1])])  # gimbal lock: roll folded into yaw


def _origin(elem) -> np.ndarray:
    T = np.eye(4)
    o = None if elem is None else elem.find("origin")
    if o is not None:
        T[:3, :3] = rpy_matrix([float(v) for v in o.get("rpy", "0 0 0").split()])
        T[:3, 3] = [float(v) for v in o.get("xyz", "0 0 0").split()]
    return T


def _set_origin(elem, T: np.ndarray) -> None:
    o = elem.find("origin")
    if o is None:
        o = ET.Element("origin")
        elem.insert(0, o)
    o.set("xyz", " ".join(repr(float(v)) for v in T[:3, 3]))
    o.set("rpy", " ".join(repr(float(v)) for v in matrix_rpy(T[:3, :3])))


_INERTIA_KEYS = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")


def _inertial(link, where: str):
    """(mass, COM (3,), inertia about the COM (3, 3)) in the link frame."""
    inertial = link.find("inertial")
    if inertial is None:
        return 0.0, np.zeros(3), np.zeros((3, 3))
    try:
        m = float(inertial.find("mass").get("value"))
        i = inertial.find("inertia")
        xx, xy, xz, yy, yz, zz = (float(i.get(k, "0")) for k in _INERTIA_KEYS)
    except (AttributeError, TypeError, ValueError) as e:
        raise ValueError(f"{where}: link '{link.get('name')}' has a malformed <inertial> ({e})") from None
    T = _origin(inertial)
    R = T[:3, :3]
    return m, T[:3, 3], R @ np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]]) @ R.T


def _merge_inertial(parent, child, T_pc: np.ndarray, where: str) -> None:
    mp, cp, Ip = _inertial(parent, where)
    mc, cc, Ic = _inertial(child, where)
    cc = T_pc[:3, :3] @ cc + T_pc[:3, 3]
    Ic = T_pc[:3, :3] @ Ic @ T_pc[:3, :3].T
    m = mp + mc
    if m <= 0.0:
        return
    com = (mp * cp + mc * cc) / m
    inertia = np.zeros((3, 3))
    for mi, ci, Ii in ((mp, cp, Ip), (mc, cc, Ic)):
        d = ci - com
        inertia += Ii + mi * (d @ d * np.eye(3) - np.outer(d, d))
    for old in parent.findall("inertial"):
        parent.remove(old)
    inertial = ET.SubElement(parent, "inertial")
    ET.SubElement(inertial, "origin", xyz=" ".join(repr(float(v)) for v in com), rpy="0 0 0")
    ET.SubElement(inertial, "mass", value=repr(float(m)))
    (xx, xy, xz), (_, yy, yz), (_, _, zz) = inertia
    ET.SubElement(inertial, "inertia", **{k: repr(float(v)) for k, v in zip(_INERTIA_KEYS, (xx, xy, xz, yy, yz, zz))})


def merge_fixed_leaf_links(urdf_path: str | os.PathLike) -> tuple[str, list[MergedLink]]:
    """(URDF text, merged links) of the file with every link that hangs on a fixed joint
    and carries nothing else merged into its parent, repeatedly (a fixed chain folds up).
    Relative mesh paths are made absolute, so the text can be written anywhere."""
    path = Path(urdf_path)
    where = f"URDF {path}"
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as e:
        raise ValueError(f"{where}: cannot read it as XML ({e})") from None
    for mesh in root.iter("mesh"):
        name = mesh.get("filename", "")
        if name and "://" not in name and not os.path.isabs(name):
            mesh.set("filename", str((path.parent / name).resolve()))
    links = {link.get("name"): link for link in root.findall("link")}
    merged: list[MergedLink] = []
    while True:
        parents = {j.find("parent").get("link") for j in root.findall("joint") if j.find("parent") is not None}
        joint = next((j for j in root.findall("joint")
                      if j.get("type") == "fixed" and j.find("child") is not None
                      and j.find("child").get("link") not in parents), None)
        if joint is None:
            break
        parent = links[joint.find("parent").get("link")]
        child_name = joint.find("child").get("link")
        child = links.pop(child_name)
        T_pc = _origin(joint)
        _merge_inertial(parent, child, T_pc, where)
        for tag in ("visual", "collision"):
            for elem in child.findall(tag):
                _set_origin(elem, T_pc @ _origin(elem))
                parent.append(elem)
        # One link has one set of contact coefficients in Bullet: the leaf's (the fingertip's
        # rubber: the soft finger's spinning friction) win over the parent's.
        if child.find("contact") is not None:
            for old in parent.findall("contact"):
                parent.remove(old)
            parent.append(child.find("contact"))
        # A link merged earlier into this child now hangs on the parent.
        for m in merged:
            if m.parent == child_name:
                m.parent, m.transform = parent.get("name"), T_pc @ m.transform
        merged.append(MergedLink(child_name, parent.get("name"), T_pc))
        root.remove(joint)
        root.remove(child)
    return ET.tostring(root, encoding="unicode"), merged
