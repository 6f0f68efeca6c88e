#!/usr/bin/env python3
"""The can's constraint state over the grip (issue 16, seed 000 ch. 6-8): the state the
pinch analysis predicts at each grip (controlled_pinch.predict_pinch, from the grasp
measured in the simulator at the hold) against the state simulated when the grip is
lowered to it and kept there (dexhand run controlled-pinch --slip-grip G --target 0).

Each run: thumb-index pinch, held at 8.3 N, the grip ramped to G over 0.3 s and kept for
0.6 s. Simulated state over the last 0.5 s: [3, 3] when a contact drifted over 2 mm on the
can (SLIDE_DRIFT_M), [2, 2] when the can turned about the pinch line faster on average than
ONSET_RATE_RAD_S (0.1 rad/s: above Bullet's twisting creep; past the onset the spin only
speeds up), else [1, 1]. Prints the table and the agreement (all runs, and outside +-BAND
of a predicted boundary), and writes the PNG (default docs/controlled_pinch_map.png) and a
JSON of the runs beside it.

Usage: .venv/bin/python scripts/controlled_pinch_map.py [--out PNG] [--seed N]
  (10 grips, about 2 min on one core)
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np

import dexhand

from dexhand.tasks import controlled_pinch as cp

GRIPS = (8.0, 7.0, 6.5, 6.0, 5.5, 5.0, 4.5, 4.0, 3.5, 3.0)  # N
#: Runs this close (relative) to a predicted boundary grip count as "near the boundary".
BAND = 0.10
LOWER_S, KEEP_S, WINDOW_S = 0.3, 0.6, 0.5


def simulated_state(r) -> tuple:
    a = r.recording.arrays
    t = a["t"]
    i0 = int(np.searchsorted(t, t[-1] - WINDOW_S))
    axis = np.array([1.0, 0.0, 0.0])
    Q = a["object_quaternion_true"]
    turn = abs(cp.rotation_about(cp._quat_matrix(Q[i0]), cp._quat_matrix(Q[-1]), axis))
    idx = tuple(dexhand.utah_mit_hand().finger_index(f) for f in r.fingers)
    _, drift, _ = cp.simulated_pinch_state(a, i0, len(t) - 1, axis, idx)
    if np.any(~np.isfinite(drift)):
        return (4, 4)
    if np.any(drift > cp.SLIDE_DRIFT_M):
        return (3, 3)
    return (2, 2) if turn > cp.ONSET_RATE_RAD_S * WINDOW_S else (1, 1)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", default="docs/controlled_pinch_map.png")
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args(argv)
    runs, ints = [], None
    for g in GRIPS:
        r = cp.run_controlled_pinch(object="soda_can", slip_grip=g, target=0.0, lower_s=LOWER_S,
                                    duration=0.9 + LOWER_S + KEEP_S, seed=args.seed)
        ints = ints or r.predicted_intervals
        bounds = [b for _, b, _ in r.predicted_intervals[:-1]]
        near = any(abs(g - b) <= BAND * b for b in bounds)
        sim = simulated_state(r)
        runs.append(dict(grip_n=g, predicted=list(r.predicted_state), simulated=list(sim),
                         agree=tuple(r.predicted_state) == sim, near_boundary=near,
                         predicted_onset_n=r.predicted_onset_n))
        print(f"grip {g:5.2f} N: predicted {list(r.predicted_state)}, simulated {list(sim)}"
              f"{'' if tuple(r.predicted_state) == sim else '  DIFFERS'}"
              f"{'  (near a boundary)' if near else ''}", flush=True)
    agree = sum(x["agree"] for x in runs)
    far = [x for x in runs if not x["near_boundary"]]
    print(f"predicted intervals (seed {args.seed}, run 1): "
          + ", ".join(f"{a:.2f}-{b:.2f} N {s}" for a, b, s in ints))
    print(f"agreement: {agree} of {len(runs)}; outside +-{100 * BAND:.0f} % of a boundary: "
          f"{sum(x['agree'] for x in far)} of {len(far)}")
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.with_suffix(".json").write_text(json.dumps(dict(intervals=ints, runs=runs), indent=2) + "\n")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    colors = {33: "C1", 22: "C2", 11: "C0", 44: "C3"}
    fig, ax = plt.subplots(figsize=(8, 2.6))
    for a, b, s in ints:
        ax.axvspan(a, b, color=colors.get(int(s), "0.8"), alpha=0.25)
        ax.text(0.5 * (a + b), 0.8, f"[{str(s)[0]}, {str(s)[1]}]", ha="center")
    for x in runs:
        c = int("".join(map(str, x["simulated"])))
        ax.plot(x["grip_n"], 0.4, "o" if x["agree"] else "x", color=colors.get(c, "k"), ms=9)
    ax.set_xlabel("grip (N)")
    ax.set_yticks([])
    ax.set_ylim(0, 1)
    ax.set_title("soda can, thumb-index pinch: predicted constraint state (bands), "
                 "simulated (o agrees, x differs)", fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"map: {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
