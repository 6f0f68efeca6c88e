#!/usr/bin/env python3
"""Trace what resists the roles twiddle (issue 14), from pybullet's own contact forces per
tick (getContactPoints on the object, every body), not from the controller's estimates.

Prints, over MANIPULATE:
- the object's linear balance m a - sum f - m g (checks the signs: ~1e-15 N);
- the moment budget about the twiddle axis through the fulcrum's contact: d/dt L_P
  (inertia), gravity, each contact's r x f, and the residual that no reported force
  explains: Bullet's torsional (spinning) friction, bounded per contact by c F_n with
  c = s_tip mu_obj + s_obj mu_tip (btManifoldResult's combined spinning friction), which
  it prints next to it;
- per finger the friction ratio |f_t|/f_n and its palm-y and palm-z parts;
- the abduction joint's torque balance: J^T f_contact against the applied joint torque
  and the tendon-friction bound of that joint (sim/actuators.py).

Usage: .venv/bin/python scripts/twiddle_trace.py [--object block] [--angle 30]
       [--cycles 1] [--no-lateral-free] [--tasks-placement]
--tasks-placement: the other tasks' placement instead of twiddle.ROLES_GRASP_CENTER (where
the block's contacts lie on the abduction axes: the issue-14 numbers in twiddle_roles.py).
"""

from __future__ import annotations

import argparse

import numpy as np
import pybullet as p

import dexhand
from dexhand.tasks import twiddle as tw
from dexhand.tasks.manipulate import quat_to_matrix
from dexhand.tasks.twiddle_roles import RolesTwiddleTask


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--object", default="block")
    ap.add_argument("--angle", type=float, default=30.0)
    ap.add_argument("--cycles", type=int, default=1)
    ap.add_argument("--period", type=float, default=8.0)
    ap.add_argument("--no-lateral-free", action="store_true")
    ap.add_argument("--tasks-placement", action="store_true")
    a = ap.parse_args()
    if a.tasks_placement:
        tw.ROLES_GRASP_CENTER = None
    log, meta = [], {}

    def traced(sim, ctrl, plan, axis, amp, period, cycles, duration, progress=False):
        task = RolesTwiddleTask(ctrl, sim.hand, plan, axis, amp,
                                   lambda s: tw.back_and_forth(s, period, cycles), dt=sim.dt)
        w, o = sim.world, sim.object_id
        c = w.client
        link = {j: p.getJointInfo(w.hand_id, j, physicsClientId=c)[12].decode()
                for j in range(p.getNumJoints(w.hand_id, physicsClientId=c))}
        applied = {}
        set_tau = w.set_joint_torques

        def record_tau(tau, *args, **kw):
            applied["tau"] = np.array(tau, dtype=float)
            return set_tau(tau, *args, **kw)

        w.set_joint_torques = record_tau
        inner = task.step

        def step(hs, os_, t):
            pos, orn = p.getBasePositionAndOrientation(o, physicsClientId=c)
            v, om = p.getBaseVelocity(o, physicsClientId=c)
            rows = [(link.get(k[4], "other") if k[2] == w.hand_id else f"body{k[2]}",
                     np.array(k[6]), np.array(k[7]), k[9], k[10], np.array(k[11]), k[12],
                     np.array(k[13])) for k in p.getContactPoints(bodyA=o, physicsClientId=c)]
            cmd = inner(hs, os_, t)
            log.append(dict(t=t, pos=np.array(pos), orn=np.array(orn), v=np.array(v),
                            om=np.array(om), rows=rows, q=np.asarray(hs.q).copy(),
                            tau=applied.get("tau"), jf=np.asarray(sim.plant.joint_friction).copy()))
            return cmd

        task.step = step
        rec = sim.run(task, duration=duration, progress=progress)
        info = p.getDynamicsInfo(o, -1, physicsClientId=c)
        meta.update(W=w.wrist_rotation.copy(), g=w.wrist_rotation @ np.asarray(sim.gravity_palm),
                    m=info[0], I=np.diag(info[2]), dt=sim.dt, t0=task.t_manipulate,
                    P=w.wrist_rotation @ np.asarray(sim.placement.contact_points[0]),
                    mu_obj=info[1], spin_obj=info[7],
                    spin_tip=p.getDynamicsInfo(w.hand_id, next(j for j, n in link.items()
                                                              if n == "index_distal"),
                                               physicsClientId=c)[7])
        return rec, task

    tw.run_roles_task = traced
    plan = tw.roles_plan(a.object)
    plan.lateral_free = not a.no_lateral_free
    r = tw.run_twiddle(object=a.object, angle=a.angle, period=a.period, cycles=a.cycles,
                       roles=True, plan=plan)
    print("\n".join(r.lines()))
    W, P, dt = meta["W"], meta["P"], meta["dt"]
    axis = W @ np.array([1.0, 0.0, 0.0])
    c_spin = meta["spin_tip"] * meta["mu_obj"] + meta["spin_obj"] * 1.0  # hand links' mu = 1
    hand = dexhand.utah_mit_hand()
    t = np.array([e["t"] for e in log])
    i0 = int(np.searchsorted(t, meta["t0"]))
    print(f"combined spinning friction c = {1e3 * c_spin:.3f} mm (torsion bound c F_n per contact)")
    budget = []
    for k in range(max(i0, 1), len(log)):
        e0, e1 = log[k - 1], log[k]
        acc, alpha = (e1["v"] - e0["v"]) / dt, (e1["om"] - e0["om"]) / dt
        R = quat_to_matrix(np.r_[e1["orn"][3], e1["orn"][:3]])
        Iw = R @ meta["I"] @ R.T
        rc = e1["pos"] - P
        inertia = (Iw @ alpha + np.cross(e1["om"], Iw @ e1["om"]) + np.cross(rc, meta["m"] * acc)) @ axis
        gravity = np.cross(rc, meta["m"] * meta["g"]) @ axis
        F, Mc, fn_sum, per = np.zeros(3), 0.0, 0.0, {}
        for name, pos, n, fn, f1, d1, f2, d2 in e1["rows"]:
            f = fn * n - (f1 * d1 + f2 * d2)        # on the object (the sign the balance checks)
            F += f
            Mc += np.cross(pos - P, f) @ axis
            fn_sum += fn
            fp = W.T @ f
            per[name] = (fn, abs(fp[1]), abs(fp[2]), np.hypot(f1, f2) / max(fn, 1e-9), -W.T @ f)
        lin = np.linalg.norm(meta["m"] * acc - F - meta["m"] * meta["g"])
        budget.append((e1["t"], inertia, gravity, Mc, inertia - Mc - gravity, c_spin * fn_sum, lin, per, e1))
    res = np.array([b[4] for b in budget])
    bound = np.array([b[5] for b in budget])
    lin = np.array([b[6] for b in budget])
    print(f"linear balance residual: max {lin.max():.2e} N")
    print(f"unreported moment about the axis (torsion): |.| p50 {1e3 * np.median(np.abs(res)):.2f}, "
          f"p95 {1e3 * np.percentile(np.abs(res), 95):.2f} mN m; bound sum c F_n p50 "
          f"{1e3 * np.median(bound):.2f} mN m; |residual| / bound p95 "
          f"{np.percentile(np.abs(res) / bound, 95):.2f}")
    for name in ("index_distal", "middle_distal", "thumb_distal"):
        rows = [b[7][name] for b in budget if name in b[7]]
        if not rows:
            continue
        rat = np.array([x[3] for x in rows])
        fy, fz = np.array([x[1] for x in rows]), np.array([x[2] for x in rows])
        print(f"{name}: |f_t|/f_n p95 {np.percentile(rat, 95):.2f} max {rat.max():.2f}; |f_y| p50 "
              f"{np.median(fy):.2f} N, |f_z| p50 {np.median(fz):.2f} N")
    print("t, angle, moments (mN m): inertia gravity contacts torsion bound | abduction (N m): "
          "J^T f  applied  friction bound")
    for tt in np.arange(meta["t0"], t[-1], 0.5):
        k = min(int(np.searchsorted([b[0] for b in budget], tt)), len(budget) - 1)
        b = budget[k]
        e = b[8]
        abd = []
        for fi, name in ((1, "index_distal"), (2, "middle_distal")):
            if name not in b[7]:
                continue
            J = np.asarray(hand.fingertip_jacobian(hand.fingers[fi], e["q"]))[:3]
            abd.append(f"{hand.fingers[fi]} {(J.T @ b[7][name][4])[0]:+.4f} "
                       f"{e['tau'][4 * fi]:+.4f} {e['jf'][4 * fi]:.4f}")
        ang = np.interp(b[0], r.recording.arrays["t"], r.angle)
        print(f"{b[0]:5.2f} {ang:+6.1f} | {1e3 * b[1]:+6.2f} {1e3 * b[2]:+6.2f} {1e3 * b[3]:+6.2f} "
              f"{1e3 * b[4]:+6.2f} {1e3 * b[5]:5.2f} | " + "; ".join(abd))


if __name__ == "__main__":
    main()
