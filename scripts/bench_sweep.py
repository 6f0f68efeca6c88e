#!/usr/bin/env python3
"""Sweep throughput and per-trial overhead (issue 18's goals), measured in one run:

1. serial: the trials' lock-step runs one after another in this process (no Ray): the
   run itself;
2. Ray, 1 worker: the same trials; overhead = elapsed / sum of the runs' own wall time
   (measured in the worker) - 1, i.e. what scheduling, transport, result handling and
   the journal add per trial;
3. Ray, N workers: throughput ratio trials/s at N over trials/s at 1.

Ray's start-up (ray.init) is timed apart: it is paid once per sweep, not per trial.
Usage: .venv/bin/python scripts/bench_sweep.py [--trials 12] [--duration 6] [--workers 2]
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--trials", type=int, default=12)
    ap.add_argument("--duration", type=float, default=6.0, help="simulated s per hold trial")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 2)
    args = ap.parse_args()
    import ray

    import dexhand.sweep as sweep
    from dexhand.tasks import get_task

    space = ["pull_force=0:4", "friction=0.3:1.0"]
    fixed = dict(duration=args.duration, pull_start=1.0, pull_duration=1.0)
    spec = get_task("hold")
    trials = sweep.make_trials(sweep.as_space(space), args.trials, 0)

    t0 = time.perf_counter()
    runs = []
    for v in trials:
        t = time.perf_counter()
        spec.summary(**{**spec.defaults(), **fixed, **v})
        runs.append(time.perf_counter() - t)
    serial = time.perf_counter() - t0

    results = {}
    for n in (1, args.workers):
        t = time.perf_counter()
        ray.init(address="local", num_cpus=n, include_dashboard=False, log_to_driver=False,
                 configure_logging=False, object_store_memory=80 * 1024 * 1024)
        init = time.perf_counter() - t
        with tempfile.TemporaryDirectory() as d:
            t = time.perf_counter()
            table = sweep.run("hold", space, trials=args.trials, fixed=fixed, workers=n,
                              out=os.path.join(d, "b.parquet"))
            elapsed = time.perf_counter() - t
        ray.shutdown()
        wall = sum(table.column("wall_s").to_pylist())
        results[n] = dict(init=init, elapsed=elapsed, wall=wall)

    r1, rn = results[1], results[args.workers]
    print(f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f} "
          f"(shared with other engineers)")
    print(f"trials: {args.trials} hold runs of {args.duration:.1f} s simulated; one run "
          f"p50 {statistics.median(runs):.2f} s wall, serial total {serial:.1f} s")
    for n, r in results.items():
        print(f"ray {n} worker(s): init {r['init']:.1f} s; sweep {r['elapsed']:.1f} s = "
              f"{args.trials / r['elapsed']:.3f} trials/s; runs' own wall {r['wall']:.1f} s")
    print(f"throughput {args.workers} workers / 1 worker: "
          f"{r1['elapsed'] / rn['elapsed']:.2f}x")
    print(f"per-trial overhead at 1 worker: {100 * (r1['elapsed'] / r1['wall'] - 1):.1f} % of "
          f"the run (vs the serial in-process runs: {100 * (r1['elapsed'] / serial - 1):.1f} %)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
