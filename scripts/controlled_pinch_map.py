#!/usr/bin/env python3
"""The can's constraint state over the grip (issue 16, seed 000 ch. 6-8): the state the
pinch analysis predicts at each grip (controlled_pinch.predict_pinch, from the grasp
measured in the simulator at the hold) against the state simulated when the grip is
lowered to it and kept there (dexhand run controlled-pinch --slip-grip G --target 0).

Each run: thumb-index pinch, held at 8.3 N, the grip ramped to G over 0.3 s and kept for
0.6 s. Simulated state over the last 0.5 s: [3, 3] when a contact drifted over 2 mm on the
can (SLIDE_DRIFT_M), [2, 2] when the can turned about the pinch line faster on average than
ONSET_RATE_RAD_S (0.1 rad/s: above Bullet's twisting creep; past the onset the spin only
speeds up), else [1, 1]; a run that lost the can by the end is judged by the pen's rule
(what slid on the way to the loss; [4, 4] only if a finger let go without sliding). Prints
the table and the agreement (all runs, and outside +-BAND of a predicted boundary), and
writes the PNG (default docs/controlled_pinch_map.png) and a JSON of the runs beside it.
Every grip runs at each of CAN_SEEDS (one row per seed): the predicted intervals come from
each run's grasp at the hold, which the seed moves, and the simulated state near a boundary
is not the same at every seed.

``--sensors ideal`` runs the same map with noise-free sensors (SensorParams.ideal(),
docs/controlled_pinch_map_ideal.png): the check of the static analysis itself. Bullet's
friction is the analysis's model (btMultiBodyConstraintSolver: the two lateral rows clamped
together to the cone mu N, the spinning row separately to c N, no coupling), and with ideal
sensors every run outside +-BAND agrees (20 of 20; the misses sit 0.4 % under the spin's
onset, where the spin is too slow for the 0.1 rad/s test). With the default sensors the
sensor noise (the joint angles' above all) shakes the fingers: at the hold the thumb's
contact force (pybullet's) varies by 13 % tangentially and 5 % along the normal, tick to
tick, and the can slides up to 7-20 % above the predicted [2, 2] band's bottom by seed
(the map's misses: 4.0 N at every seed, 4.5 N at seed 0).

With ``--object pen``: the map over grip and pull (seed 000 fig. 7.13's two axes: grasp
force and external wrench), the pen between thumb and middle, pulled along its axis
(PULLS) and held at 3 N, lowered to each of PEN_GRIPS over 0.3 s and kept 0.6 s. The
predicted state at each (grip, pull) is the analysis' from the grasp measured in that run
(its intervals over the grip); simulated: a contact slid when it drifted over 2 mm on the
pen from the lowering to the last tick both fingers touched ([3, 3] both), lost ([4, 4])
when a finger let go without that, else held. Writes docs/controlled_pinch_pull_map.png
and its .json, with the closed-form boundary (the grip at which half the load across the
pinch line is mu F at the larger contact force) drawn over it.

Usage: .venv/bin/python scripts/controlled_pinch_map.py [--object soda_can|pen] [--out PNG]
  [--seed N] [--sensors default|ideal] [--jobs N]
  (the can: 10 grips x 4 seeds, about 4 min on one core, 1.6 min with --jobs 2, --seed N
  for one; the pen: 45 runs at seed 0, about 2 min)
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
#: The can's map runs every grip at each of these seeds: the simulated state at a grip is not
#: the same at every seed (4.5 N: [3, 3] at seed 0, [2, 2] at 1-3), and the predicted onset
#: moves with the grasp measured at the hold (5.15-5.31 N at seeds 0-3).
CAN_SEEDS = (0, 1, 2, 3)
#: Runs this close (relative) to a predicted boundary grip count as "near the boundary".
BAND = 0.10
LOWER_S, KEEP_S, WINDOW_S = 0.3, 0.6, 0.5


def simulated_state(r) -> tuple:
    """The can's state over the last WINDOW_S; a run that lost the can by the end is judged
    by the pen's rule (simulated_pen_state): what slid on the way to the loss, [3, 3] when
    both contacts drifted past SLIDE_DRIFT_M first, [4, 4] only when a finger let go without
    that. Both contacts sliding under gravity is how a pinch loses the can: the loss is the
    predicted [3, 3]'s end, not another state."""
    a = r.recording.arrays
    t = a["t"]
    i0 = int(np.searchsorted(t, t[-1] - WINDOW_S))
    axis = np.array([1.0, 0.0, 0.0])
    Q = a["object_quaternion_true"]
    turn = abs(cp.rotation_about(cp._quat_matrix(Q[i0]), cp._quat_matrix(Q[-1]), axis))
    idx = tuple(dexhand.utah_mit_hand().finger_index(f) for f in r.fingers)
    _, drift, _ = cp.simulated_pinch_state(a, i0, len(t) - 1, axis, idx)
    if np.any(~np.isfinite(drift)):
        return simulated_pen_state(r)
    if np.any(drift > cp.SLIDE_DRIFT_M):
        return (3, 3)
    return (2, 2) if turn > cp.ONSET_RATE_RAD_S * WINDOW_S else (1, 1)


PULLS = (0.25, 0.5, 1.0, 1.5, 2.0)  # N along the pen's axis
PEN_GRIPS = (0.5, 0.8, 1.1, 1.4, 1.7, 2.0, 2.3, 2.6, 2.9)  # N
#: The extra runs either side of each pull's predicted onset (relative): the simulated onset
#: was 0.3-3.4 % under the predicted at pull 1 N, seeds 0-3 (test_controlled_pinch.py).
NEAR_REL = 0.05
PEN_WEIGHT_N = dexhand.ObjectModel.bundled("pen").mass * 9.81


def simulated_pen_state(r) -> tuple:
    """The pen's state from the lowering to the last tick both pinch fingers touch: a contact
    slid when its drift on the pen passed SLIDE_DRIFT_M on the way."""
    a = r.recording.arrays
    t = a["t"]
    i0 = int(np.searchsorted(t, r.t_lower))
    idx = tuple(dexhand.utah_mit_hand().finger_index(f) for f in r.fingers)
    both = np.nonzero(np.all(a["contact_count"][:, list(idx)] > 0, axis=1))[0]
    i_e = int(both[both >= i0][-1]) if np.any(both >= i0) else i0
    # The largest drift on the way (every 10 ms): the last ticks before a loss can have a
    # touching finger with no contact point (NaN).
    drifts = np.array([cp.simulated_pinch_state(a, i0, i, np.array([1.0, 0.0, 0.0]), idx)[1]
                       for i in list(range(i0, i_e, 10)) + [i_e]])
    drift = np.nan_to_num(np.nanmax(np.where(np.isfinite(drifts), drifts, -1.0), axis=0), nan=0.0)
    if np.any(drift > cp.SLIDE_DRIFT_M):
        return tuple(3 if d > cp.SLIDE_DRIFT_M else 1 for d in drift)
    return (4, 4) if i_e < len(t) - 1 else (1, 1)


def near_boundary(intervals, grip) -> bool:
    """True when grip lies within BAND (relative) of one of the predicted boundary grips."""
    return any(abs(grip - b) <= BAND * b for _, b, _ in intervals[:-1])


def run_line(head: str, pred, sim, near: bool) -> str:
    return (f"{head}: predicted {list(pred)}, simulated {list(sim)}"
            f"{'' if tuple(pred) == tuple(sim) else '  DIFFERS'}"
            f"{'  (near a boundary)' if near else ''}")


def agreement_line(runs) -> str:
    far = [x for x in runs if not x["near_boundary"]]
    return (f"agreement: {sum(x['agree'] for x in runs)} of {len(runs)}; outside "
            f"+-{100 * BAND:.0f} % of a boundary: {sum(x['agree'] for x in far)} of {len(far)}")


def predicted_at(intervals, grip) -> tuple:
    for a, b, s in intervals:
        if a - 1e-9 <= grip <= b + 1e-9:
            return tuple(int(c) for c in str(int(s)))
    raise ValueError(f"grip {grip} outside the predicted intervals {intervals}")


def pull_map(args) -> int:
    runs, predicted = [], []
    for pull in PULLS:
        grips, k = list(PEN_GRIPS), 0
        while k < len(grips):
            g = grips[k]
            k += 1
            r = cp.run_controlled_pinch(object="pen", pull=pull, slip_grip=g, target=0.0,
                                        lower_s=LOWER_S, duration=0.9 + LOWER_S + KEEP_S,
                                        seed=args.seed)
            pred = predicted_at(r.predicted_intervals, g)
            near = near_boundary(r.predicted_intervals, g)
            sim = simulated_pen_state(r)
            # The closed form (test_controlled_pinch.py): the larger of F1 - l/2 and F2 + l/2
            # (l the load along the line) reaches L_t / (2 mu), F_i = k_i g proportional to
            # the grip as the analysis has them.
            g_on = r.predicted_onset_n if math.isfinite(r.predicted_onset_n) else r.slip_grip_n
            k1, k2 = (F / g_on for F in r.onset_forces_n)
            L = pull + PEN_WEIGHT_N
            Lt = math.sqrt(max(L ** 2 - r.line_load_n ** 2, 0.0))
            half, l2 = Lt / (2 * r.mu), 0.5 * r.line_load_n
            onset_cf = min((half + l2) / k1, (half - l2) / k2)
            runs.append(dict(pull_n=pull, grip_n=g, predicted=list(pred), simulated=list(sim),
                             agree=pred == sim, near_boundary=near))
            if k == 1:
                predicted.append(dict(pull_n=pull, intervals=r.predicted_intervals,
                                      predicted_onset_n=r.predicted_onset_n,
                                      closed_form_onset_n=onset_cf))
                # Two runs NEAR_REL either side of the predicted onset: the boundary itself.
                grips += [round(r.predicted_onset_n * (1 + s_), 3) for s_ in (-NEAR_REL, NEAR_REL)
                          if 0.3 <= r.predicted_onset_n * (1 + s_) <= 2.95]
            print(run_line(f"pull {pull:4.2f} N, grip {g:4.2f} N", pred, sim, near), flush=True)
    print(agreement_line(runs))
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.with_suffix(".json").write_text(json.dumps(dict(seed=args.seed, predicted=predicted,
                                                        runs=runs), indent=2) + "\n")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    colors = {33: "C1", 31: "C4", 13: "C4", 22: "C2", 11: "C0", 44: "C3"}
    fig, ax = plt.subplots(figsize=(8, 4.5))
    dp = 0.5 * min(np.diff(PULLS))
    for pm in predicted:
        pull = pm["pull_n"]
        for a, b, s in pm["intervals"]:
            ax.fill_between([a, b], pull - dp, pull + dp, color=colors.get(int(s), "0.8"),
                            alpha=0.25, lw=0)
    cf = [(x["pull_n"], x["closed_form_onset_n"]) for x in predicted]
    ax.plot([g for _, g in cf], [p_ for p_, _ in cf], "k--", lw=1,
            label="closed form: 2 mu F = load across the line")
    for x in runs:
        c = int("".join(map(str, x["simulated"])))
        ax.plot(x["grip_n"], x["pull_n"], "o" if x["agree"] else "x", color=colors.get(c, "k"),
                ms=8)
    for s, lab in ((33, "[3, 3] slide"), (31, "[3, 1]"), (11, "[1, 1] held")):
        ax.fill_between([], [], [], color=colors[s], alpha=0.25, label=f"predicted {lab}")
    ax.set_xlabel("grip (N)")
    ax.set_ylabel("pull along the pen's axis (N)")
    ax.legend(loc="upper left", fontsize=7)
    ax.set_title(f"pen, thumb-middle pinch (seed {args.seed}): predicted constraint state "
                 f"(bands), simulated (o agrees, x differs)", fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"map: {out}")
    return 0


def can_run(seed: int, grip: float, sensors: str = "default") -> dict:
    """One run of the can's map: lowered to ``grip`` at ``seed``, the predicted and the
    simulated state."""
    from dexhand.sim import SensorParams

    r = cp.run_controlled_pinch(object="soda_can", slip_grip=grip, target=0.0,
                                lower_s=LOWER_S, duration=0.9 + LOWER_S + KEEP_S, seed=seed,
                                sensors=SensorParams.ideal() if sensors == "ideal" else None)
    sim = simulated_state(r)
    a = r.recording.arrays
    idx = [dexhand.utah_mit_hand().finger_index(f) for f in r.fingers]
    return dict(seed=seed, grip_n=grip, predicted=list(r.predicted_state), simulated=list(sim),
                agree=tuple(r.predicted_state) == sim,
                near_boundary=near_boundary(r.predicted_intervals, grip),
                predicted_onset_n=r.predicted_onset_n,
                lost=bool(np.any(a["contact_count"][-1, idx] == 0)),
                intervals=r.predicted_intervals)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--object", choices=("soda_can", "pen"), default="soda_can")
    p.add_argument("--out", default=None,
                   help="PNG (default docs/controlled_pinch_map.png, the pen's "
                        "docs/controlled_pinch_pull_map.png)")
    p.add_argument("--seed", type=int, default=None,
                   help="one seed (default: the can at CAN_SEEDS, the pen at 0)")
    p.add_argument("--sensors", choices=("default", "ideal"), default="default",
                   help="the simulator's sensors (ideal: no noise, bias or filter lag; the "
                        "can's map, default PNG docs/controlled_pinch_map_ideal.png)")
    p.add_argument("--jobs", type=int, default=1, help="the can's runs in this many processes")
    args = p.parse_args(argv)
    if args.object == "pen":
        args.seed = 0 if args.seed is None else args.seed
        args.out = args.out or "docs/controlled_pinch_pull_map.png"
        return pull_map(args)
    args.out = args.out or ("docs/controlled_pinch_map.png" if args.sensors == "default"
                            else "docs/controlled_pinch_map_ideal.png")
    seeds = CAN_SEEDS if args.seed is None else (args.seed,)
    jobs = [(seed, g, args.sensors) for seed in seeds for g in GRIPS]
    if args.jobs > 1:
        import multiprocessing

        with multiprocessing.get_context("spawn").Pool(args.jobs) as pool:
            runs = pool.starmap(can_run, jobs)
    else:
        runs = [can_run(*j) for j in jobs]
    ints = {}
    for x in runs:
        ints.setdefault(x["seed"], x.pop("intervals"))
        x.pop("intervals", None)
    for seed in seeds:
        for x in (x for x in runs if x["seed"] == seed):
            print(run_line(f"seed {seed} grip {x['grip_n']:5.2f} N", x["predicted"],
                           x["simulated"], x["near_boundary"])
                  + ("  (lost by the end)" if x["lost"] else ""))
        print(f"predicted intervals (seed {seed}, run 1): "
              + ", ".join(f"{a:.2f}-{b:.2f} N {s}" for a, b, s in ints[seed]))
        print(f"seed {seed} " + agreement_line([x for x in runs if x["seed"] == seed]))
    print(f"sensors {args.sensors}, seeds {', '.join(map(str, seeds))}: " + agreement_line(runs))
    lost = [x for x in runs if x["lost"]]
    print(f"lost by the end: {len(lost)} runs, {sum(x['simulated'] == [3, 3] for x in lost)} of "
          f"them slid at both contacts first ({sum(x['agree'] for x in lost)} as predicted)")
    # The grips whose simulated state is not the same at every seed.
    split = [g for g in GRIPS if len({tuple(x["simulated"]) for x in runs if x["grip_n"] == g}) > 1]
    print("simulated state differs between seeds at: "
          + (", ".join(f"{g:.1f} N" for g in split) or "none"))
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.with_suffix(".json").write_text(json.dumps(
        dict(seeds=list(seeds), intervals={str(k): v for k, v in ints.items()}, runs=runs,
             seed_dependent_grips_n=split, sensors=args.sensors), indent=2) + "\n")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    colors = {33: "C1", 22: "C2", 11: "C0", 44: "C3"}
    fig, ax = plt.subplots(figsize=(8, 1.4 + 0.6 * len(seeds)))
    for row, seed in enumerate(seeds):
        for a, b, s in ints[seed]:
            ax.fill_between([a, b], row - 0.4, row + 0.4, color=colors.get(int(s), "0.8"),
                            alpha=0.25, lw=0)
            if b - a > 0.5:
                ax.text(0.5 * (a + b), row + 0.2, f"[{str(s)[0]}, {str(s)[1]}]", ha="center",
                        fontsize=8)
        for x in (x for x in runs if x["seed"] == seed):
            c = int("".join(map(str, x["simulated"])))
            ax.plot(x["grip_n"], row - 0.1, "o" if x["agree"] else "x", color=colors.get(c, "k"),
                    ms=8)
    ax.set_xlabel("grip (N)")
    ax.set_yticks(range(len(seeds)), [f"seed {s}" for s in seeds])
    ax.set_ylim(-0.5, len(seeds) - 0.5)
    ax.set_title(f"soda can, thumb-index pinch, {args.sensors} sensors: predicted state per "
                 "seed (bands), simulated (o agrees, x differs)", fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"map: {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
