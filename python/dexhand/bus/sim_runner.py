"""Run `dexhand sim --lcm` (dexhand.bus.sim_lcm) as a process, optionally with a pull on
the object: the demo's and the tests' stand-in for the hand.

    python -m dexhand.bus.sim_runner --url URL [sim options] [--pull FX,FY,FZ --pull-at S --pull-for S]

The pull is a ramp (dexhand.sim.disturbances.Ramp) in the world frame over --pull-ramp
seconds starting at --pull-at (simulated s), held for --pull-for, then removed.
"""

from __future__ import annotations

import argparse
import signal
import sys

from dexhand.bus import sim_lcm


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m dexhand.bus.sim_runner", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    sim_lcm.add_arguments(p)
    p.add_argument("--pull", default=None, help="pull force on the object FX,FY,FZ (N, world frame)")
    p.add_argument("--pull-at", type=float, default=2.0, help="start of the pull (simulated s)")
    p.add_argument("--pull-ramp", type=float, default=0.5, help="ramp time of the pull (s)")
    p.add_argument("--pull-for", type=float, default=1.5, help="how long the pull lasts (s)")
    args = p.parse_args(argv)
    args.lcm = True
    if args.pull is None:
        return sim_lcm.cli_main(args)
    from dexhand.sim import Simulation
    from dexhand.sim.disturbances import Disturbance

    force = tuple(float(x) for x in args.pull.split(","))
    if len(force) != 3:
        raise SystemExit(f"--pull expects FX,FY,FZ, got {args.pull!r}")
    sim_lcm.check_url(args.url)
    obj = None if args.object.lower() == "none" else args.object
    sim = Simulation(obj, seed=args.seed, grasp=not args.no_grasp, gui=args.gui)
    n = 20  # the ramp up and down as small steps (pulses would not ramp)
    for i in range(n):
        sim.add_disturbance(Disturbance(force=tuple(f / n for f in force),
                                        start=args.pull_at + args.pull_ramp * i / n,
                                        duration=args.pull_ramp * (1 - i / n) + args.pull_for,
                                        kind="pulse"))
    try:
        if args.record:
            sim.stream_recording(args.record)
        server = sim_lcm.make_server(sim, args.url, lockstep=args.lockstep,
                                     python_host=args.python_host, rt_priority=args.rt_priority,
                                     mlock=args.mlock, cpu=args.cpu,
                                     record="stream" if args.record else None,
                                     command_timeout=args.command_timeout,
                                     fallback_tension=args.fallback_tension)
        signal.signal(signal.SIGINT, server.request_stop)
        signal.signal(signal.SIGTERM, server.request_stop)
        print(f"[dexhand sim] serving {obj} on {args.url} with a pull of {force} N at "
              f"t = {args.pull_at} s for {args.pull_for} s", file=sys.stderr, flush=True)
        return server.run(args.duration)
    finally:
        if args.record:
            sim.close_recording_stream()
        sim.close()

if __name__ == "__main__":
    sys.exit(main())
