#!/usr/bin/env python3
"""Sweep throughput and per-trial overhead (issue 18's goals), measured in one run:

1. serial: the trials' lock-step runs one after another in this process (no Ray): the
   run itself;
2. Ray, 1 worker: the same trials; overhead = elapsed / sum of the runs' own wall time
   (measured in the worker) - 1, i.e. what scheduling, transport, result handling and
   the journal add per trial;
3. Ray, N workers: throughput ratio trials/s at N over trials/s at 1.

Ray's start-up (ray.init) is timed apart: it is paid once per sweep, not per trial.

On a machine shared with other work, --priority runs the bench (and the Ray processes it
starts) in a session of its own with CPU priority: the kernel's autogroup scheduling
shares the CPU between sessions, not processes, so plain `nice` does not help; the
session's autogroup nice is set to -20 (needs root or CAP_SYS_NICE). That measures what
the cores give, as on an unloaded machine, while the others wait.
Usage: .venv/bin/python scripts/bench_sweep.py [--trials 12] [--duration 6] [--workers 2]
       [--repeat 3] [--priority]
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time


def take_cpu_priority() -> str:
    """A session of our own (forking once if this process leads its group, as under an
    interactive shell) with autogroup nice -20 and process nice -20; what it got."""
    if os.getpgrp() == os.getpid():
        pid = os.fork()
        if pid:
            _, status = os.waitpid(pid, 0)
            os._exit(os.waitstatus_to_exitcode(status))
    os.setsid()
    try:
        with open("/proc/self/autogroup", "w") as f:
            f.write("-20")
        os.nice(-20 - os.nice(0))
    except OSError as e:
        return f"no CPU priority ({e}); figures are shared with the machine's other load"
    with open("/proc/self/autogroup") as f:
        return f"CPU priority: {f.read().strip()}, process nice {os.nice(0)}"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--trials", type=int, default=12)
    ap.add_argument("--duration", type=float, default=6.0, help="simulated s per hold trial")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 2)
    ap.add_argument("--repeat", type=int, default=3, help="runs of the 1 / N comparison")
    ap.add_argument("--priority", action="store_true",
                    help="run with CPU priority over the machine's other sessions (root)")
    args = ap.parse_args()
    if args.priority:
        print(take_cpu_priority(), flush=True)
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

    ratios, overheads = [], []
    for rep in range(args.repeat):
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
        ratios.append(r1["elapsed"] / rn["elapsed"])
        overheads.append(100 * (r1["elapsed"] / r1["wall"] - 1))
        print(f"run {rep + 1}/{args.repeat}: load average {os.getloadavg()[0]:.1f}")
        for n, r in results.items():
            print(f"  ray {n} worker(s): init {r['init']:.1f} s; sweep {r['elapsed']:.1f} s = "
                  f"{args.trials / r['elapsed']:.3f} trials/s; runs' own wall {r['wall']:.1f} s")
        print(f"  throughput {args.workers} workers / 1 worker: {ratios[-1]:.2f}x; per-trial "
              f"overhead at 1 worker: {overheads[-1]:.1f} % of the run")

    print(f"machine: {os.cpu_count()} cores (shared with other engineers)")
    print(f"trials: {args.trials} hold runs of {args.duration:.1f} s simulated; one run "
          f"p50 {statistics.median(runs):.2f} s wall, serial total {serial:.1f} s")
    print(f"throughput {args.workers} workers / 1 worker over {args.repeat} runs: median "
          f"{statistics.median(ratios):.2f}x (min {min(ratios):.2f}, max {max(ratios):.2f}); "
          f"per-trial overhead median {statistics.median(overheads):.1f} % "
          f"(max {max(overheads):.1f} %)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
