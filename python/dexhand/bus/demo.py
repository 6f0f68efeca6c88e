"""The README demo over LCM: dexhand-daemon and `dexhand sim --lcm` as two processes.

The daemon starts; CLOSE is sent (the grasp reflex, seed 004 sec. 6.1); the simulator
starts with the block between the fingers; the daemon closes, switches to HOLD when the
thumb's force passes the threshold, and HOLD is sent; then the simulator pulls the block
(a ramp to --pull N) and lets go. the logger (dexhand.bus.logger) records everything. At the end the outcome
(how far the block moved during the pull, slip events, grip) and the daemon's timing
statistics are printed and a plot is written (dexhand.bus.logs.plot_log).

    from dexhand.bus.demo import run_demo
    run_demo(duration=6.0, pull=(1.5, 0.0, 0.0), plot="demo.png")

`python -m dexhand.bus.demo --help` runs it from the command line.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import numpy as np


def run_demo(*, duration: float = 6.0, pull=(1.5, 0.0, 0.0), pull_at: float = 2.0,
             pull_for: float = 1.5, url: str | None = None, plot: str | Path = "dexhand_demo.png",
             log_path: str | Path | None = None, out=None) -> dict:
    """Run the two-process demo; returns the outcome (see the module doc)."""
    out = out if out is not None else sys.stdout  # at call time: tests swap sys.stdout
    from dexhand.bus import logs, procs
    from dexhand.bus.task_client import TaskClient

    from dexhand.bus.udpm import check_url

    url = check_url(url or "udpm://239.255.76.67:7671?ttl=0")  # before anything starts
    tmp = Path(tempfile.mkdtemp(prefix="dexhand_demo_"))
    log_path = Path(log_path) if log_path else tmp / "demo.lcmlog"
    say = lambda *a: print("[dexhand demo]", *a, file=out, flush=True)  # noqa: E731
    logger = daemon = tc = sim = None
    try:
        logger = procs.start_logger(url, log_path, rt_priority=70)
        daemon = procs.start_daemon(url, log=tmp / "daemon.log")
        tc = TaskClient(url)
        say(f"dexhand-daemon ({procs.daemon_path()}) on {url}")
        if not tc.wait_stats(lambda s: True, 15):
            raise RuntimeError("the daemon did not start:\n" + (tmp / "daemon.log").read_text())
        tc.mode("CLOSE")
        say("CLOSE sent; starting `dexhand sim --lcm` with the block "
            f"(pull {tuple(pull)} N at t = {pull_at} s for {pull_for} s)")
        sim = procs.start_sim(url, log=tmp / "sim.log", duration=duration,
                              extra=["--pull", ",".join(str(float(f)) for f in pull),
                                     "--pull-at", str(pull_at), "--pull-for", str(pull_for)])
        if not tc.wait_status(lambda s: s.mode == 2, 60):
            raise RuntimeError("the daemon did not reach HOLD:\n" + (tmp / "daemon.log").read_text())
        tc.mode("HOLD")
        say("closed: the daemon switched to HOLD; HOLD sent; waiting for the pull and the end")
        sim.wait(duration + 60)  # the sim stops itself after `duration` simulated seconds
    finally:
        if tc is not None:
            tc.close()
        procs.stop_session(sim, daemon, logger=logger)
    log = logs.read_log(log_path)
    res = logs.analyse(log)
    obj = log.get("OBJECT_STATE", [])
    z = np.array([m.position[2] for _, m in obj])
    p = np.array([m.position for _, m in obj])
    # The sim's own time: the object messages' utime is the sim clock (us).
    ut = np.array([m.utime for _, m in obj], float)
    ts = (ut - ut[0]) * 1e-6 if len(ut) else ut
    before = p[(ts > pull_at - 0.3) & (ts < pull_at)]
    during = p[(ts >= pull_at) & (ts < pull_at + 0.5 + pull_for)]
    moved = float(np.max(np.linalg.norm(during - before.mean(0), axis=1))) if len(before) and len(during) else float("nan")
    end_contacts = sum(c.in_contact for c in log["GRASP_STATUS"][-1][1].contacts) if log.get("GRASP_STATUS") else 0
    slips = log.get("SLIP_EVENT", [])
    grips = [m.grip_force for _, m in log.get("GRASP_STATUS", [])]
    stats = res.get("stats", {})
    held = bool(len(z) and moved < 0.01 and end_contacts >= 2)
    outcome = {"held": held, "moved_during_pull_mm": 1e3 * moved, "slip_events": len(slips),
               "max_grip_N": max(grips) if grips else 0.0, "contacts_at_end": end_contacts,
               "analysis": res, "log": str(log_path)}
    say(f"outcome: block {'HELD' if held else 'NOT held'} through the pull: moved "
        f"{1e3 * moved:.1f} mm at most, {len(slips)} slip events, grip up to "
        f"{outcome['max_grip_N']:.2f} N, {end_contacts} contacts at the end")
    if stats:
        say(f"daemon timing: {stats['ticks']} ticks, {stats['late_ticks']} late, {stats['overruns']} "
            f"overruns, {stats['host_stalls']} host stalls; compute p50 {stats['compute_p50_us']:.0f} "
            f"us p99 {stats['compute_p99_us']:.0f} us max {stats['compute_max_us']:.0f} us; "
            f"wake-up p50 {stats['wakeup_p50_us']:.0f} us p99 {stats['wakeup_p99_us']:.0f} us max "
            f"{stats['wakeup_max_us']:.0f} us")
    if "rtt_p50_us" in res:
        say(f"round trip HAND_STATE -> HAND_COMMAND: p50 {res['rtt_p50_us']:.0f} us, p99 "
            f"{res['rtt_p99_us']:.0f} us; {res['states']} states, {res['unanswered']} unanswered "
            f"({stats.get('skipped_states', 0)} skipped for a newer one)")
    if plot:
        outcome["plot"] = str(logs.plot_log(log, plot))
        say(f"plot: {outcome['plot']}; log: {log_path}")
    return outcome


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--duration", type=float, default=6.0, help="simulated seconds (default 6)")
    p.add_argument("--pull", default="1.5,0,0", help="pull force FX,FY,FZ (N, world frame; default 1.5,0,0: sideways, 1.1 x the block's weight. Measured: 2 N sideways and 1 N along z are held, 2 N along z is not)")
    p.add_argument("--pull-at", type=float, default=2.0, help="pull start (s, default 2)")
    p.add_argument("--pull-for", type=float, default=1.5, help="pull length (s, default 1.5)")
    p.add_argument("--url", default=None, help="LCM URL with ttl=0 (default port 7671)")
    p.add_argument("--plot", default="dexhand_demo.png", help="PNG to write (default dexhand_demo.png)")


def cli_main(args: argparse.Namespace) -> int:
    """`dexhand demo` over LCM: daemon + sim as two processes, grasp, hold through a pull."""
    pull = tuple(float(x) for x in args.pull.split(","))
    if len(pull) != 3:
        raise ValueError(f"--pull expects FX,FY,FZ, got {args.pull!r}")
    out = run_demo(duration=args.duration, pull=pull, pull_at=args.pull_at, pull_for=args.pull_for,
                   url=args.url, plot=args.plot)
    return 0 if out["held"] else 1


if __name__ == "__main__":
    ap = argparse.ArgumentParser(prog="python -m dexhand.bus.demo", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    add_arguments(ap)
    sys.exit(cli_main(ap.parse_args()))
