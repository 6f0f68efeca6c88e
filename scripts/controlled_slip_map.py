#!/usr/bin/env python3
"""The constraint state map of the controlled-slip task against simulation (issue 16):
the state dexhand.slip predicts over grip x pull, computed from the grasp measured in the
simulator under each pull, with the task's runs (dexhand run controlled-slip
--slip-grip G --pull P) marked where the simulated state agreed and where it did not.

Each run: hold at 4 N, the pull ramped on, the grip lowered to G, raised back after 10 mm
of slide; predicted and simulated state as the task reports them. Prints the table, the
agreement rate (all runs, and outside a band of +-BAND of the predicted boundary grip),
and writes the PNG (default docs/controlled_slip_map.png) and a JSON of the runs.

Usage: .venv/bin/python scripts/controlled_slip_map.py [--out PNG] [--seed N] [--desired D]
  (coarse grid: 8 grips x 6 pulls, 48 runs; about 2 min on one core)
  --desired slide-y: the slide along palm -y with the wrist turned by the gravity strategy
  (eq. 3.7, theta 90 deg), default PNG docs/controlled_slip_map_slide_y.png
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from dexhand.slip.plot import plot_constraint_state_map
from dexhand.tasks.controlled_slip import (SLIDE_OBJECTS, measure_under_load, predict,
                                           run_controlled_slip)

GRIPS = (0.5, 0.75, 1.0, 1.25, 1.5, 2.0, 2.5, 3.0)  # N
PULLS = (0.0, 0.5, 1.0, 1.5, 2.0, 2.5)  # N along palm -z, with gravity (1.38 N)
#: Runs this close (relative) to the predicted boundary grip count as "near the boundary".
BAND = 0.15


def code(state) -> int:
    return int("".join(str(c) for c in state))


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", default=None)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--desired", default="slide", choices=("slide", "slide-y"))
    args = p.parse_args(argv)
    if args.out is None:
        args.out = ("docs/controlled_slip_map.png" if args.desired == "slide"
                    else "docs/controlled_slip_map_slide_y.png")
    obj = SLIDE_OBJECTS[args.desired]
    fine = np.linspace(0.3, 3.5, 161)
    rows, boundary = [], {}
    for P in PULLS:
        m = measure_under_load(pull=P, seed=args.seed, desired=args.desired)
        row = [code(predict(m, g, P * obj.slide_palm).state) for g in fine]
        rows.append(row)
        held = [g for g, c in zip(fine, row) if c == 22]
        boundary[P] = min(held) if held else float("nan")
    runs = []
    for P in PULLS:
        for G in GRIPS:
            r = run_controlled_slip(pull=P, slip_grip=G, seed=args.seed, desired=args.desired)
            near = abs(G - boundary[P]) <= BAND * boundary[P]
            runs.append(dict(pull=P, grip=G, predicted=list(r.predicted_state),
                             outcome=r.predicted_outcome, simulated=list(r.simulated_state),
                             agree=r.simulated_state == r.predicted_state, near_boundary=bool(near),
                             onset_N=r.onset_n, predicted_onset_N=r.predicted_onset_n,
                             twist_axis_error_deg=r.twist_axis_error_deg,
                             drift_mm=r.drift_mm))
            print(f"pull {P:.1f} N grip {G:.2f} N: predicted {list(r.predicted_state)} "
                  f"simulated {list(r.simulated_state)} {'ok' if runs[-1]['agree'] else 'DISAGREE'}"
                  f"{' (near boundary)' if near else ''}; drift "
                  + ", ".join(f"{d:.1f}" for d in r.drift_mm) + " mm", flush=True)
    agree = [r for r in runs if r["agree"]]
    far = [r for r in runs if not r["near_boundary"]]
    far_ok = [r for r in far if r["agree"]]
    print(f"agreement: {len(agree)}/{len(runs)} = {len(agree) / len(runs):.0%}; outside +-"
          f"{BAND:.0%} of the boundary: {len(far_ok)}/{len(far)} = {len(far_ok) / max(len(far), 1):.0%}")
    print("predicted boundary grip (held at or above), N: "
          + ", ".join(f"pull {P:.1f}: {b:.2f}" for P, b in boundary.items()))
    marks = {
        "run agrees": ([r["grip"] for r in agree], [r["pull"] for r in agree], "k."),
        "run disagrees": ([r["grip"] for r in runs if not r["agree"]],
                          [r["pull"] for r in runs if not r["agree"]], "rx"),
    }
    out = Path(args.out)
    along = "-z" if args.desired == "slide" else "-y (wrist turned by eq. 3.7)"
    plot_constraint_state_map(np.array(rows), fine, np.array(PULLS), out, xlabel="grip (N)",
                              ylabel=f"pull along palm {along} (N), plus gravity 1.38 N",
                              title=f"controlled slip, block, {args.desired}: predicted state, "
                                    f"simulated runs ({len(agree)}/{len(runs)} agree)",
                              marks=marks)
    out.with_suffix(".json").write_text(json.dumps(dict(runs=runs, boundary=boundary,
                                                        band=BAND), indent=1) + "\n")
    print(f"wrote {out} and {out.with_suffix('.json')}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
