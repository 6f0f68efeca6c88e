"""The ``dexhand`` command: ``dexhand info`` and ``dexhand demo`` (more as the stack grows)."""

from __future__ import annotations

import argparse
import sys

import numpy as np

import dexhand


def _load(args: argparse.Namespace) -> dexhand.HandModel:
    return dexhand.HandModel.from_urdf(args.urdf) if args.urdf else dexhand.utah_mit_hand()


def cmd_info(args: argparse.Namespace) -> int:
    """Print the hand: joints with limits, tendons with their routing, fingertip poses."""
    hand = _load(args)
    lower, upper = hand.joint_limits()
    R = hand.tendon_matrix()
    tmin, tmax = hand.tension_limits()
    print(f"hand: {hand.urdf_path}")
    print(f"  {hand.num_fingers} fingers ({', '.join(hand.fingers)}), "
          f"{hand.num_joints} joints, {hand.num_tendons} tendons")
    print("\njoints (limits in deg):")
    for i, name in enumerate(hand.joint_names):
        print(f"  {i:2d} {name:11s} [{np.degrees(lower[i]):7.1f}, {np.degrees(upper[i]):6.1f}]")
    print("\ntendons (moment arms in mm at the joints they cross; tension limits in N):")
    for k, name in enumerate(hand.tendon_names):
        arms = ", ".join(f"{hand.joint_names[j]} {1e3 * R[j, k]:+.1f}"
                         for j in np.flatnonzero(R[:, k]))
        print(f"  {k:2d} {name:20s} [{tmin[k]:.1f}, {tmax[k]:.1f}]  {arms}")
    q = 0.5 * (lower + upper) if args.posture == "mid" else np.zeros(hand.num_joints)
    print(f"\nfingertip positions in the palm frame at the {args.posture} posture (mm):")
    for f in hand.fingers:
        p = hand.fingertip_pose(f, q)[:3, 3]
        print(f"  {f:7s} ({1e3 * p[0]:7.1f}, {1e3 * p[1]:7.1f}, {1e3 * p[2]:7.1f})  "
              f"tip radius {1e3 * hand.fingertip_radius(f):.1f} mm")
    M = hand.mass_matrix(q)
    g = hand.gravity(q)
    print(f"\nmass matrix at that posture: trace {np.trace(M):.3e} kg m^2, "
          f"eigenvalues [{np.linalg.eigvalsh(M).min():.2e}, {np.linalg.eigvalsh(M).max():.2e}]")
    print(f"gravity torques (palm up): max |g_i| = {np.abs(g).max() * 1e3:.2f} mN m")
    return 0


def cmd_run(args: argparse.Namespace) -> int:
    """Run a task in-process against the simulated hand and print what it measured."""
    from dexhand.tasks import run_hold, run_pinch, run_twiddle  # pybullet loads only when a task runs

    if args.plot is None:
        args.plot = f"out/{args.task}.png"
    if args.task == "hold":
        print(f"dexhand run hold: {args.object}, {args.duration:.1f} s simulated, "
              f"{args.pull:.1f} N pull from {args.pull_start:.1f} s for {args.pull_duration:.1f} s",
              flush=True)
        result = run_hold(object=args.object, duration=args.duration, pull_force=args.pull,
                          pull_start=args.pull_start, pull_duration=args.pull_duration,
                          seed=args.seed, friction=args.friction, plot=args.plot or None,
                          progress=True, mass=args.mass, tension_noise=args.tension_noise)
    elif args.task == "pinch":
        args.period = args.period or 2.0
        print(f"dexhand run pinch: {args.object}, {1e3 * args.depth:.1f} mm toward the palm and "
              f"back in {args.period:.1f} s, {args.cycles} cycle(s)", flush=True)
        result = run_pinch(object=args.object, depth=args.depth, period=args.period,
                           cycles=args.cycles, seed=args.seed, plot=args.plot or None,
                           progress=True)
    else:
        args.period = args.period or 4.0
        print(f"dexhand run twiddle: {args.object}, +-{args.angle:.0f} deg, {args.period:.1f} s "
              f"per cycle, {args.cycles} cycle(s)", flush=True)
        result = run_twiddle(object=args.object, angle=args.angle, period=args.period,
                             cycles=args.cycles, seed=args.seed, plot=args.plot or None,
                             progress=True)
    print("\n".join(result.lines()))
    if args.plot:
        print(f"  plot: {args.plot}")
    if args.save:
        result.recording.save(args.save)
        print(f"  recording: {args.save}")
    if args.json:
        _write_json(args, result)
    return 0 if result.held else 1


def _write_json(args: argparse.Namespace, result) -> None:
    """--json FILE: the run's summary dict (dexhand.tasks.registry; what dexhand sweep
    records per trial)."""
    import json
    from pathlib import Path

    from dexhand.tasks import hold_summary, pinch_summary, twiddle_summary

    summary = {"hold": hold_summary, "pinch": pinch_summary, "twiddle": twiddle_summary}[args.task]
    path = Path(args.json)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(summary(result, args.seed), indent=1) + "\n")
    print(f"  summary: {path}")


def _add_run_arguments(p: argparse.ArgumentParser, task: bool) -> None:
    if task:
        p.add_argument("task", choices=("hold", "pinch", "twiddle"), help="the task to run")
    p.add_argument("--object", default="block",
                   help="bundled object (block, cassette, card, sphere, pen) or URDF path")
    p.add_argument("--duration", type=float, default=3.0, help="simulated seconds (default 3)")
    p.add_argument("--pull", type=float, default=2.0,
                   help="pull on the object along palm -x, N (default 2; 0 = none)")
    p.add_argument("--pull-start", type=float, default=1.0, help="s (default 1)")
    p.add_argument("--pull-duration", type=float, default=1.0, help="s (default 1)")
    p.add_argument("--seed", type=int, default=0, help="simulator seed (default 0)")
    p.add_argument("--friction", type=float, default=None,
                   help="hold: the object's lateral friction, the effective fingertip mu "
                        "(default: the object URDF's)")
    p.add_argument("--mass", type=float, default=None,
                   help="hold: the object's simulated mass, kg (default: the URDF's)")
    p.add_argument("--tension-noise", type=float, default=None,
                   help="hold: tension sensors' noise std, N (default 0.03)")
    p.add_argument("--depth", type=float, default=0.01, help="pinch: travel toward the palm, m (default 0.01)")
    p.add_argument("--angle", type=float, default=10.0, help="twiddle: amplitude, deg (default 10)")
    p.add_argument("--period", type=float, default=None,
                   help="pinch, twiddle: s per cycle (default 2 for pinch, 4 for twiddle)")
    p.add_argument("--cycles", type=int, default=1, help="pinch, twiddle: cycles (default 1)")
    p.add_argument("--plot", default=None, help="PNG to write (default out/<task>.png; '' for none)")
    p.add_argument("--save", default="", help="also save the recording (.npz)")
    p.add_argument("--json", default="", metavar="FILE",
                   help="also write the run's summary as JSON (task, object, seed, held, "
                        "completed, outcome, max_force_ratio, qp_failures, "
                        "tendon_saturated_ticks, tick_compute_us_p99 and the task's numbers)")


def _add_sim(sub) -> None:
    """`dexhand sim`: the Bullet hand as a hardware stand-in (issue 5, dexhand/bus/sim_lcm.py)."""
    from dexhand.bus import sim_lcm  # light: pybullet and lcm load only when it runs

    p = sub.add_parser("sim", help="the simulated hand as LCM hardware (dexhand sim --lcm)",
                       description=sim_lcm.__doc__.split("\n\n")[0])
    sim_lcm.add_arguments(p)
    p.set_defaults(func=sim_lcm.cli_main)


def _add_sweep(sub) -> None:
    """`dexhand sweep`: a task over many trials on Ray (issue 18, dexhand/sweep/cli.py)."""
    from dexhand.sweep import cli as sweep_cli  # light: ray loads only when it runs

    p = sub.add_parser("sweep", help="a task over many randomized trials on Ray, with a "
                       "results table, success rate and map",
                       description=sweep_cli.__doc__,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    sweep_cli.add_arguments(p)
    p.set_defaults(func=sweep_cli.cli_main)


#: `dexhand run <task>` tasks with their own parsers (dexhand/tasks/task_cli.py).
RUN_OWN_OPTIONS = ("slip", "torque-sense", "envelop", "two-objects")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="dexhand",
        description="dexhand: grasp control for the Utah-MIT hand (C++ core, Python tasks).")
    parser.add_argument("--version", action="version", version=dexhand.__version__)
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    p = sub.add_parser("info", help=cmd_info.__doc__.splitlines()[0], description=cmd_info.__doc__)
    p.add_argument("--urdf", help="hand URDF (default: the bundled Utah-MIT hand)")
    p.add_argument("--posture", choices=("zero", "mid"), default="mid",
                   help="posture for the fingertip poses: all joints zero, or mid-range")
    p.set_defaults(func=cmd_info)
    p = sub.add_parser("run", help=cmd_run.__doc__.splitlines()[0], description=cmd_run.__doc__,
                       epilog="also: " + ", ".join(f"dexhand run {t} --help"
                                                   for t in RUN_OWN_OPTIONS + ("controlled-slip",)))
    _add_run_arguments(p, task=True)
    p.set_defaults(func=cmd_run)
    from dexhand.bus import demo as bus_demo  # the README demo: daemon + sim over LCM (issue 6)

    p = sub.add_parser("demo", help="the README demo: dexhand-daemon and the simulated hand as "
                       "two processes over LCM; the block grasped and held through a pull",
                       description=bus_demo.__doc__.split("\n\n")[0] if bus_demo.__doc__ else None)
    bus_demo.add_arguments(p)
    p.set_defaults(func=bus_demo.cli_main)
    _add_sim(sub)
    _add_sweep(sub)
    from dexhand.bus import tools as bus_tools  # daemon, task, spy, record, plot (issue 6)

    bus_tools.register(sub)
    argv = sys.argv[1:] if argv is None else list(argv)
    if len(argv) >= 2 and argv[0] == "run" and argv[1] == "controlled-slip":
        from dexhand.tasks import controlled_slip  # issue 16: its own options

        return controlled_slip.cli_main(argv[2:])
    if len(argv) >= 2 and argv[0] == "run" and argv[1] in RUN_OWN_OPTIONS:
        from dexhand.tasks import task_cli  # issue 14: tasks with their own options

        return task_cli.main(argv[1], argv[2:])
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except (RuntimeError, ValueError, FileNotFoundError) as e:
        print(f"dexhand {args.command}: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
