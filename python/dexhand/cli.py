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
    from dexhand.tasks import task_cli

    return task_cli.main(args.task, args.rest)


def _add_run_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("task", choices=RUN_OWN_OPTIONS,
                   help="the task to run; each has its own options (dexhand run TASK --help)")
    p.add_argument("rest", nargs=argparse.REMAINDER, help="the task's options")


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
RUN_OWN_OPTIONS = ("hold", "grasp", "pinch", "twiddle", "slip", "torque-sense", "envelop", "two-objects",
                   "controlled-slip", "controlled-pinch", "controlled-pivot", "wrist-turn")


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
                       epilog="options: " + ", ".join(f"dexhand run {t} --help"
                                                      for t in RUN_OWN_OPTIONS))
    _add_run_arguments(p)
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
