"""Initial grasp placement: an object in front of the palm and a hand posture in which
the thumb, index and middle fingertips touch it (the three-finger grasp of seed 004
§6.1, which found two fingers unstable for the block).

The object is turned so that its thinnest dimension lies along the palm's x axis; the
thumb presses on its near face (-x side, pushing +x) and index and middle on its far
face (pushing -x), at the object's centre height. With the thumb at y = -13.5 mm,
halfway between the index (-27 mm) and the middle (0 mm) fingers, the three normal
forces balance without a moment when the thumb's is twice each finger's. The joint
angles come from damped least squares on the fingertip-sphere centres with
HandModel.fingertip_jacobian, clamped to the joint limits, with seeded restarts
(the same procedure urdf/check_urdf.py §5c uses, there with pybullet's FK).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

import dexhand

#: Palm-frame y of the three contacts (urdf/README.md: index at -27 mm, middle at 0).
CONTACT_Y = {"thumb": -0.0135, "index": -0.027, "middle": 0.0}
GRASP_FINGERS = ("thumb", "index", "middle")


@dataclass
class GraspPlacement:
    """Where the object goes and how the hand holds it (palm frame, SI units).

    q : (16,) joint angles; object_position : (3,); object_quaternion : (4,) w, x, y, z;
    fingers : the contacting fingers; tip_targets : (3, 3) fingertip-sphere centres;
    contact_points : (3, 3) points on the object's surface; normals : (3, 3) unit
    directions in which each finger pushes the object (inward normals);
    ik_error : (3,) m, distance of each tip centre from its target.
    """

    q: np.ndarray
    object_position: np.ndarray
    object_quaternion: np.ndarray
    fingers: tuple
    tip_targets: np.ndarray
    contact_points: np.ndarray
    normals: np.ndarray
    ik_error: np.ndarray


def _rotation_thin_along_x(half: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(R, quaternion wxyz) of a cyclic axis permutation putting the smallest half extent
    along palm x and the largest along palm y (so the object spans the fingers)."""
    order = np.argsort(half)              # smallest, middle, largest object axes
    R = np.zeros((3, 3))
    R[0, order[0]] = 1.0                  # palm x <- thinnest object axis
    R[1, order[2]] = 1.0                  # palm y <- longest
    R[2, order[1]] = 1.0                  # palm z <- middle
    if np.linalg.det(R) < 0:              # keep it a rotation: flip the z column's axis
        R[2] *= -1.0
    w = np.sqrt(max(0.0, 1.0 + np.trace(R))) / 2.0
    if w > 1e-6:
        quat = np.array([w, (R[2, 1] - R[1, 2]) / (4 * w), (R[0, 2] - R[2, 0]) / (4 * w),
                         (R[1, 0] - R[0, 1]) / (4 * w)])
    else:  # 180 degree turn
        i = int(np.argmax(np.diag(R)))
        v = np.sqrt(np.maximum(0.0, (np.diag(R) + 1.0) / 2.0))
        v[[j for j in range(3) if j != i]] *= np.sign(R[i, [j for j in range(3) if j != i]] + 1e-300)
        quat = np.array([0.0, *v])
    return R, quat / np.linalg.norm(quat)


def finger_ik(hand: dexhand.HandModel, finger: str, target: np.ndarray, q0: np.ndarray,
              rng: np.random.Generator, tries: int = 12, iterations: int = 200,
              damping: float = 1e-5, start: np.ndarray | None = None) -> tuple[np.ndarray, float]:
    """Joint angles of one finger putting its tip-sphere centre at `target` (palm frame).

    Damped least squares dq = J^T (J J^T + damping I)^-1 e on the linear rows of
    HandModel.fingertip_jacobian, clamped to the joint limits; restarts from random
    postures (rng) when the first, from mid-range, does not converge to 0.1 mm.
    ``start`` (4, rad): the first try's posture of this finger instead of mid-range (the
    finger has one redundant joint: a start picks the branch).
    Returns (q (16,) with only this finger's joints changed, error in m).
    """
    fi = hand.finger_index(finger)
    idx = np.arange(4 * fi, 4 * fi + 4)
    lower, upper = hand.joint_limits()
    lo, hi = lower[idx], upper[idx]
    best_err, best_q = np.inf, q0.copy()
    for k in range(tries):
        q = q0.copy()
        q[idx] = ((0.5 * (lo + hi) if start is None else np.asarray(start, dtype=float))
                  if k == 0 else rng.uniform(lo, hi))
        for _ in range(iterations):
            e = target - hand.fingertip_pose(finger, q)[:3, 3]
            if np.linalg.norm(e) < 1e-7:
                break
            J = hand.fingertip_jacobian(finger, q)[:3]
            q[idx] = np.clip(q[idx] + J.T @ np.linalg.solve(J @ J.T + damping * np.eye(3), e), lo, hi)
        err = float(np.linalg.norm(target - hand.fingertip_pose(finger, q)[:3, 3]))
        if err < best_err:
            best_err, best_q = err, q.copy()
        if err < 1e-4:
            break
    return best_q, best_err


def three_finger_grasp(hand: dexhand.HandModel, obj: dexhand.ObjectModel, *,
                       center=(0.085, -0.0135, 0.075), seed: int = 0,
                       squeeze: float = 0.0) -> GraspPlacement:
    """Place `obj` with its centre at `center` (palm frame, m; default 6 cm in front of
    the palm face, as in check_urdf.py §5c) and find a posture with the thumb, index and
    middle tips touching it. `squeeze` (m) moves the tip targets that far into the object
    (0: touching). Raises RuntimeError if the tips cannot reach to within 1 mm.
    """
    center = np.asarray(center, dtype=float)
    half = np.asarray(obj.half_extents, dtype=float)
    shape = obj.shape
    if shape == dexhand.ObjectModel.Shape.BOX:
        R, quat = _rotation_thin_along_x(half)
        w = (R @ half)[0]                 # half width along palm x (R is a permutation)
        w = abs(w)
    elif shape == dexhand.ObjectModel.Shape.SPHERE:
        R, quat, w = np.eye(3), np.array([1.0, 0, 0, 0]), half[0]
    else:  # cylinder: axis (object z) along palm y, so the fingers press on its side
        quat = np.array([np.cos(np.pi / 4), np.sin(np.pi / 4), 0.0, 0.0])  # object z -> palm -y
        w = half[0]
    r_tip = hand.fingertip_radius("index")
    targets, points, normals = [], [], []
    for f in GRASP_FINGERS:
        side = -1.0 if f == "thumb" else 1.0
        y = CONTACT_Y[f]
        if shape == dexhand.ObjectModel.Shape.SPHERE:
            dy = y - center[1]
            d = np.array([side * np.sqrt(max(w * w - dy * dy, 1e-8)), dy, 0.0])
            d /= np.linalg.norm(d)
            pt = center + w * d
            n = -d
        else:
            pt = np.array([center[0] + side * w, y, center[2]])
            n = np.array([-side, 0.0, 0.0])
        points.append(pt)
        normals.append(n)
        targets.append(pt - n * (r_tip - squeeze))
    rng = np.random.default_rng(seed)
    q = np.zeros(hand.num_joints)
    errors = []
    for f, tgt in zip(GRASP_FINGERS, targets):
        q, err = finger_ik(hand, f, tgt, q, rng)
        errors.append(err)
    errors = np.array(errors)
    if errors.max() > 1e-3:
        raise RuntimeError(f"three_finger_grasp: {obj.name} at {center} is out of reach "
                           f"(tip errors {np.round(errors * 1e3, 2)} mm for {GRASP_FINGERS})")
    return GraspPlacement(q, center.copy(), quat, GRASP_FINGERS, np.array(targets),
                          np.array(points), np.array(normals), errors)


#: Seed 004 sec. 6.1: "the three fingers are spread wide enough to accommodate objects
#: less than about 5 cm in width". The open start's defaults: the thumb's tip 20 mm from
#: the object, index and middle 2 mm (the object placed against the spread fingers, the
#: thumb closing on it). The thumb cannot back off much further at the grasp's centre:
#: 30 mm is the most it reaches for the block (tip error 8.9 mm at 30 mm, 0 at 20 mm;
#: cassette and card reach 30 mm).
OPEN_THUMB_M = 0.02
OPEN_FINGER_M = 0.002


def open_hand_grasp(hand: dexhand.HandModel, obj: dexhand.ObjectModel, *,
                    center=(0.085, -0.0135, 0.075), seed: int = 0,
                    thumb_opening: float = OPEN_THUMB_M,
                    finger_opening: float = OPEN_FINGER_M) -> GraspPlacement:
    """An open hand around `obj` (seed 004 sec. 6.1's start of the grasp reflex): the
    object where three_finger_grasp puts it, each grasp finger's tip backed off from its
    contact along that contact's normal, the thumb by `thumb_opening` and index and middle
    by `finger_opening` (m, tip surface to object surface).

    Why along the normal: the grasp reflex (control/grasp_reflex.hpp) moves each tip's
    set-point toward the object's centre; the thumb's contact lies on the line from the
    centre along its normal (palm -x at the centre's y and z), so from here its set-point
    closes on the fingers' contact line, not 10 mm off it (the thumb opened by its joints
    instead, issue 14). Index and middle close toward the centre too and land a few mm
    nearer it along y, on the same line.

    Returns a GraspPlacement whose q is the open posture and tip_targets the open tip
    centres; contact_points and normals are the planned contacts (the closed grasp's).
    The IK starts from the closed grasp's posture, so the open one is on its branch.
    Raises ValueError for a negative or non-finite opening, RuntimeError if a tip cannot
    reach its open target to within 1 mm.
    """
    for name, v in (("thumb_opening", thumb_opening), ("finger_opening", finger_opening)):
        if not (np.isfinite(v) and 0.0 <= v <= 0.1):
            raise ValueError(f"open_hand_grasp: {name} must be in [0, 0.1] m, got {v!r}")
    closed = three_finger_grasp(hand, obj, center=center, seed=seed)
    rng = np.random.default_rng(seed)
    q = closed.q.copy()
    targets, errors = [], []
    for f, tgt, n in zip(closed.fingers, closed.tip_targets, closed.normals):
        back = thumb_opening if f == "thumb" else finger_opening
        target = tgt - n * back
        q, err = finger_ik(hand, f, target, q, rng)
        targets.append(target)
        errors.append(err)
    errors = np.array(errors)
    if errors.max() > 1e-3:
        raise RuntimeError(f"open_hand_grasp: {obj.name}: the tips cannot open that far "
                           f"(thumb {1e3 * thumb_opening:.1f} mm, fingers "
                           f"{1e3 * finger_opening:.1f} mm): tip errors "
                           f"{np.round(errors * 1e3, 2)} mm for {closed.fingers}")
    return GraspPlacement(q, closed.object_position, closed.object_quaternion, closed.fingers,
                          np.array(targets), closed.contact_points, closed.normals, errors)
