"""`dexhand sweep TASK`: a task of `dexhand run` over many trials on Ray (local by default,
a cluster with --address), one row per trial in a Parquet or CSV table, a summary and a map.

  dexhand sweep hold --vary pull_force=0:5 --vary friction=0.2:1.0 --trials 200 \\
      --out out/hold.parquet --plot out/hold_map.png

--vary name=lo:hi (uniform), name=lo:hi:log (log-uniform), name=a,b,c (a list); --grid K
crosses K points per range instead of drawing --trials random trials. Trial i draws its
values and its simulator seed from (--seed, i); the summary prints each worst trial's
`dexhand run` command, which reproduces its row alone, bit for bit (but for the wall-clock
keys tick_compute_us_*, real_time_factor, wall_s). Parameter names are the task's
keywords (python names: pull_force for --pull; noise.tension for tension_noise, as the
issue writes it); --set name=value holds one fixed. hold, slip, torque-sense, pinch and
twiddle take mass (kg), tension_noise (N) and size (a scale of the object's dimensions), the
plant's object mass, tension-sensor noise and object size; the controller is told none.
"""

from __future__ import annotations

import argparse
import json


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("task", help="a task of dexhand run (hold, pinch, twiddle, slip, "
                   "torque-sense, and those that register: dexhand.tasks.register_task)")
    p.add_argument("--vary", action="append", default=[], metavar="NAME=RANGE",
                   help="a varied parameter: name=lo:hi, name=lo:hi:log or name=a,b,c (repeat)")
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="a task parameter held fixed for every trial (repeat)")
    p.add_argument("--trials", type=int, default=None, help="random trials (default 100)")
    p.add_argument("--grid", type=int, default=None, metavar="K",
                   help="a grid of K points per range (lists: every value) instead")
    p.add_argument("--seed", type=int, default=0, help="the sweep's seed (default 0)")
    p.add_argument("--workers", type=int, default=None,
                   help="local Ray CPUs, one trial each (default: the machine's cores)")
    p.add_argument("--address", default=None,
                   help="a Ray cluster to run on: HOST:PORT of its head (`ray start --head`), "
                        "'auto', or 'ray://host:10001'; default a local Ray of our own")
    p.add_argument("--timeout", type=float, default=None, metavar="S",
                   help="time limit per trial, s (over it: killed, recorded as 'timeout')")
    p.add_argument("--out", default="out/sweep.parquet",
                   help="results table, .parquet or .csv (default out/sweep.parquet); rows "
                        "are journalled to <out>.journal.jsonl as they finish")
    p.add_argument("--resume", action="store_true",
                   help="skip the trials already in --out (same sweep definition)")
    p.add_argument("--plot", default=None,
                   help="outcome map over the first one or two varied parameters (PNG; "
                        "default <out>.png; '' for none)")
    p.add_argument("--summary-json", default="", metavar="FILE", help="also write the summary")
    p.add_argument("--quiet", action="store_true", help="no progress line")


def _fixed(pairs: list[str], spec) -> dict:
    out = {}
    for s in pairs:
        name, eq, v = s.partition("=")
        if not eq:
            raise ValueError(f"--set {s!r}: expected name=value")
        prm = spec.param(name.strip())
        if prm.type is bool:
            if v.strip().lower() not in ("true", "false", "1", "0"):
                raise ValueError(f"--set {s!r}: {v!r} is not true or false")
            out[prm.name] = v.strip().lower() in ("true", "1")
            continue
        try:
            out[prm.name] = prm.type(v)
        except ValueError:
            raise ValueError(f"--set {s!r}: {v!r} is not a {prm.type.__name__}") from None
    return out


def cli_main(args: argparse.Namespace) -> int:
    from pathlib import Path

    import dexhand.sweep as sweep
    from dexhand.tasks import get_task

    spec = get_task(args.task)
    if args.grid is None and args.trials is None:
        args.trials = 100
    table = sweep.run(args.task, args.vary, trials=args.trials, address=args.address,
                      seed=args.seed, grid=args.grid, fixed=_fixed(args.set, spec),
                      workers=args.workers, timeout=args.timeout, out=args.out,
                      resume=args.resume, progress=not args.quiet)
    s = sweep.summarize(table, args.task)
    print("\n".join(sweep.summary_lines(s)))
    print(f"  table: {args.out} ({table.num_rows} rows)")
    plot = Path(args.out).with_suffix(".png") if args.plot is None else args.plot
    if plot and s["varied"]:
        try:
            print(f"  map: {sweep.plot_map(table, plot)}")
        except ValueError as e:
            print(f"  map: none ({e})")
    if args.summary_json:
        Path(args.summary_json).write_text(json.dumps(s, indent=1) + "\n")
    return 0

