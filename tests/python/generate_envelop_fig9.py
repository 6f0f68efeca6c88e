"""Seed 001 fig. 9, from our construction of the sec. 4.2 example (see
cpp/include/dexhand/envelop/sphere_envelop_example.hpp): writes the data (JSON) and
the figure (PNG).

(a) The torque set T_c of Theorem 1 (eq. 14-18) over a grid of (tau_11, tau_12), the
    same torques on both T-fingers, with torque limits 0 <= tau_11 <= 1 N m and
    0 <= tau_12 <= 0.2 N m: the paper's l = 0.1 m (T_c), and the same hand with the
    T-fingers 0.02 m apart, where Theorem 2 (case 1) also holds (marked).
(b) The T-total force set (eq. 12) at one torque of T_c, projected onto Pi_1 (c_1 and
    t_1 components), inside the desired region F^(d) spanned by t_1 and t_2 = -v_2.

Usage: python tests/python/generate_envelop_fig9.py [--out DIR] [--step-scale K]
(K > 1 coarsens the grid by K; the committed files use K = 1.)
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np

from dexhand import envelop

HERE = Path(__file__).resolve().parent
TAU11_MAX, TAU12_MAX = 1.0, 0.2
CHOSEN = (0.8, 0.04)  # a torque pair inside T_c for panel (b)


def torque_grid(ex: envelop.SphereEnvelopExample, step11: float, step12: float,
                theorem2: bool) -> dict:
    region = envelop.desired_region(ex.planes)
    lo = [np.zeros(2), np.zeros(2)]
    hi = [np.array([TAU11_MAX, TAU12_MAX])] * 2
    t11s = np.round(np.arange(step11, TAU11_MAX + 1e-9, step11), 6)
    t12s = np.round(np.arange(0.0, TAU12_MAX + 1e-9, step12), 6)
    in_tc, thm2 = [], []
    for a in t11s:
        row, row2 = [], []
        for b in t12s:
            taus = ex.torques(float(a), float(b))
            m = envelop.torque_set_membership(ex.fingers, taus, ex.center, region, lo, hi,
                                              ex.sides, "circumscribed")
            row.append(bool(m.in_set))
            ok = False
            if theorem2 and m.in_set:
                ok = envelop.positive_manipulation(ex.fingers, taus, ex.center, ex.planes,
                                                   ex.sides, "circumscribed").holds
            row2.append(bool(ok))
        in_tc.append(row)
        thm2.append(row2)
    return {"tau11": t11s.tolist(), "tau12": t12s.tolist(), "in_torque_set": in_tc,
            "theorem2_holds": thm2}


def projected_force_set(ex: envelop.SphereEnvelopExample, tau: tuple[float, float]) -> dict:
    s = envelop.total_force_set(ex.fingers, ex.torques(*tau), ex.center, ex.sides,
                                "circumscribed")
    plane = ex.planes[0]
    f = s.vertices[:3, :]
    xy = np.vstack([plane.push @ f, plane.up @ f])  # (c_1, t_1) components on Pi_1
    from scipy.spatial import ConvexHull

    hull = ConvexHull(xy.T)
    phi = plane.friction_angle
    return {"tau": list(tau), "vertices_push_up": xy.T.tolist(),
            "hull": xy.T[hull.vertices].tolist(), "bounded": bool(s.bounded),
            "t1": [0.0, 1.0], "t2": [math.cos(phi), math.sin(phi)]}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, default=HERE / "data")
    ap.add_argument("--step-scale", type=float, default=1.0)
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    k = args.step_scale
    paper = envelop.sphere_envelop_example()
    near = envelop.sphere_envelop_example(math.pi / 36, 70 * math.pi / 180, 0.02)
    data = {
        "source": "seed 001 sec. 4.2, fig. 9; our construction (sphere_envelop_example)",
        "radius_m": paper.radius, "friction_angle_rad": paper.friction_angle,
        "sides": paper.sides, "theta": [paper.theta1, paper.theta2],
        "paper_l_0.1": {"finger_distance_m": paper.finger_distance,
                        "base_angle_rad": paper.base_angle,
                        **torque_grid(paper, 0.025 * k, 0.005 * k, theorem2=True)},
        "l_0.02": {"finger_distance_m": near.finger_distance, "base_angle_rad": near.base_angle,
                   **torque_grid(near, 0.05 * k, 0.01 * k, theorem2=True)},
        "force_set": projected_force_set(paper, CHOSEN),
    }
    (args.out / "envelop_fig9.json").write_text(json.dumps(data, indent=1) + "\n")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(1, 3, figsize=(15, 4.6))
    for i, (key, title) in enumerate([("paper_l_0.1", "(a) T_c, l = 0.1 m"),
                                      ("l_0.02", "(a') T_c and Theorem 2, l = 0.02 m")]):
        g = data[key]
        t11, t12 = np.meshgrid(g["tau11"], g["tau12"], indexing="ij")
        tc = np.array(g["in_torque_set"])
        t2 = np.array(g["theorem2_holds"])
        ax[i].scatter(t12[~tc], t11[~tc], s=3, c="0.85", label="not in T_c")
        ax[i].scatter(t12[tc], t11[tc], s=6, c="tab:blue", label="in T_c (Theorem 1)")
        if t2.any():
            ax[i].scatter(t12[t2], t11[t2], s=6, c="tab:red", label="and Theorem 2 holds")
        ax[i].set_xlabel("tau_12 [N m]")
        ax[i].set_ylabel("tau_11 [N m]")
        ax[i].set_title(title)
        ax[i].legend(loc="upper right", fontsize=7)
    fs = data["force_set"]
    hull = np.array(fs["hull"] + fs["hull"][:1])
    ax[2].fill(hull[:, 0], hull[:, 1], alpha=0.4, label="T-total force set on Pi_1")
    R = 1.1 * np.abs(np.array(fs["vertices_push_up"])).max()
    for t, name in [(fs["t1"], "t_1"), (fs["t2"], "t_2 = -v_2")]:
        ax[2].plot([0, R * t[0]], [0, R * t[1]], "k--", lw=1)
        ax[2].annotate(name, (R * t[0], R * t[1]))
    ax[2].set_xlabel("c_1^T f_T [N] (into the P-finger)")
    ax[2].set_ylabel("t_1^T f_T [N] (up along it)")
    ax[2].set_title(f"(b) T-total force set, tau = {fs['tau']} N m")
    ax[2].set_aspect("equal")
    ax[2].legend(loc="lower right", fontsize=7)
    fig.tight_layout()
    fig.savefig(args.out / "envelop_fig9.png", dpi=110)
    n = int(np.array(data["paper_l_0.1"]["in_torque_set"]).sum())
    n2 = int(np.array(data["l_0.02"]["theorem2_holds"]).sum())
    print(f"[fig9] {args.out}: {n} grid torques in T_c (l = 0.1 m), "
          f"{n2} with Theorem 2 (l = 0.02 m)")


if __name__ == "__main__":
    main()
