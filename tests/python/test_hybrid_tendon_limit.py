"""HYBRID (seed 004 eq. 1) within the tendon limits: the soda-can pinch of
controlled_pinch.py (thumb and middle MOVERs, 11 N, tangential stiffness 2000 N/m, the can
pinned by the simulator), 50 ms on the real hand in pybullet.

The bug (issue 16, seed 0): the middle tip walked +10.9 mm along palm y into the +20 deg
abduction limit within 30 ms. Cause, measured: on the Utah-MIT routing every flexor of a
finger also crosses its abduction joint with the same 6 mm arm (urdf tendon matrix), so the
allocator balances the flexors' abduction torque with the abduction extensor. Pressing
the middle along palm -x at 11 N (16.5 N with the force loop's first correction) needs
that extensor at 2 + 9.37 N per N of normal force, above its 50 N limit past 5.1 N; the
allocator clips that one tendon, and the flexors' unbalanced pull puts +0.35 N m on the
abduction, which no axis asked for (the law asked -0.55 N m). A FULCRUM pressing by
stiffness (its target 5.5 mm inside the can) walked the same way (+10.96 mm). The law now
scales its push along the normal to what the tendons can pull (hybrid_force_scale), so the finger
presses at most ~5.1 N here: a limit of the finger's tendons in this posture, not of the
law. What was left (1.0-1.3 mm) was the command shaper's per-tendon rate limit during the
first ~12 ms (all tendons rose 4 N/ms alike, the abduction extensor's larger step cut
short); the shaper now scales each finger's change as a whole (command_shaper.hpp) and
the walk is 0.003 mm, the abduction within 0.006 deg (measured, seed 0, issue 14).
"""

from __future__ import annotations

import numpy as np
import pytest

import dexhand
from dexhand.sim import Simulation
from dexhand.tasks.controlled_pinch import FREE_FINGERS, PINCH_FINGERS, pinch_placement


def _pinch(grip: float, role: str = "MOVER"):
    """role MOVER: the grip as a force along the normal; FULCRUM: the same grip as a
    stiffness press (the target grip / K inside the object, as the twiddle's fulcrum)."""
    hand = dexhand.utah_mit_hand()
    om = dexhand.ObjectModel.bundled("soda_can")
    q, pos, quat = pinch_placement(hand, om, 0.001, 0)
    mi = hand.fingers.index("middle")
    out = {"dy": [], "abd": [], "fn": [], "fault": []}
    with Simulation(object="soda_can", seed=0, object_position=pos, object_quaternion=quat,
                    q0=q, table="below", hand=hand) as sim:
        cfg = dexhand.ControllerConfig()
        cfg.object = "soda_can"
        cfg.gravity = sim.gravity_palm
        cfg.hybrid_stiffness = 2000.0
        ctrl = dexhand.GraspController(sim.hand, cfg)
        ctrl.set_mode(dexhand.Mode.HYBRID)
        for f in FREE_FINGERS:
            ctrl.set_finger_task(f, dexhand.FingerRole.FREE)
        tips = {f: hand.fingertip_pose(f, q)[:3, 3].copy() for f in PINCH_FINGERS}
        sim.pin_object()
        for _ in range(50):
            hs, ob = sim.observe()
            for f in PINCH_FINGERS:
                n = np.array([1.0, 0.0, 0.0]) if f == "thumb" else np.array([-1.0, 0.0, 0.0])
                press = grip / cfg.hybrid_stiffness if role == "FULCRUM" else 0.0
                ctrl.set_finger_task(f, getattr(dexhand.FingerRole, role),
                                     position=tips[f] + press * n, force=(grip, 0.0, 0.0))
            cmd = ctrl.step(hs, ob, sim.time)
            out["fault"].append(ctrl.status().faults)
            sim.step(cmd)
            tr = sim.truth()
            qq = np.asarray(tr["q"])
            out["dy"].append(hand.fingertip_pose("middle", qq)[1, 3] - tips["middle"][1])
            out["abd"].append(np.degrees(qq[4 * mi]))
            out["fn"].append(float(np.asarray(tr["contact_normal_force"])[mi]))
    return {k: np.asarray(v) for k, v in out.items()}, hand, q


def _middle_force_limit(hand, q) -> float:
    """The largest normal force (N) the middle can push along palm -x at q within its
    tendon limits, from the allocator's closed form (T = pretension + |A^-1 J^T f| per
    pair, linear in f): the allocator itself, bisected on its own 'within limits' flag."""
    al = dexhand.TendonAllocator(hand)
    mi = hand.fingers.index("middle")
    J = np.asarray(hand.fingertip_jacobian("middle", q))[:3]
    lo, hi = 0.0, 50.0
    for _ in range(50):
        F = 0.5 * (lo + hi)
        tau = np.zeros(hand.num_joints)
        tau[4 * mi:4 * mi + 4] = J.T @ np.array([-F, 0.0, 0.0])
        _, ok = al.allocate(tau)
        lo, hi = (F, hi) if ok else (lo, F)
    return lo


@pytest.fixture(scope="module")
def pinch11():
    return _pinch(11.0)


@pytest.mark.parametrize("role", ["MOVER", "FULCRUM"])
def test_middle_tip_holds_palm_y_under_an_infeasible_grip(role, pinch11):
    r, _, _ = pinch11 if role == "MOVER" else _pinch(11.0, role)
    # Before the force scale: +10.85 mm (MOVER) and +10.96 mm (FULCRUM), the abduction at
    # its +20.1 deg limit; with it and the per-tendon rate limit: 1.3 mm, 2.5 deg; with the
    # per-finger rate limit: 0.0027 / 0.0029 mm, 0.005 deg (measured). 0.1 mm allowed.
    assert np.abs(r["dy"]).max() < 1e-4
    assert np.abs(r["abd"]).max() < 0.5
    assert not r["fault"].any()


def test_the_grip_is_bounded_by_the_tendons_not_the_walk(pinch11):
    r, hand, q = pinch11
    fmax = _middle_force_limit(hand, q)
    # The allocator's closed form: the abduction extensor reaches 50 N at ~5.1 N.
    assert 4.5 < fmax < 5.5
    # Bullet's own contact force on the middle over the last 10 ms: the tendons' bound,
    # not the 11 N asked (gravity and the posture share the headroom: within 25 %).
    fn = r["fn"][-10:].mean()
    assert fn == pytest.approx(fmax, rel=0.25)
