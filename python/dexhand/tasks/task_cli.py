"""`dexhand run hold|pinch|twiddle|slip|torque-sense` (issue 14): each task with its own
options, every number and output path checked before anything starts (a message naming
the option, exit 2), the summary printed, `--json FILE` written, and an honest exit code
(1 when a target was missed, naming it).

cli.py hands ``dexhand run <task> ...`` for the tasks in TASKS to main(); each task's
add_arguments / cli_main pair also fits a per-task subparser as is.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path


class ArgumentError(ValueError):
    """A bad option value (exit 2)."""


def number(args: argparse.Namespace, name: str, *, positive: bool = False) -> float:
    """The option's value, checked finite and >= 0 (> 0 with positive)."""
    v = getattr(args, name.lstrip("-").replace("-", "_"))
    if not math.isfinite(v) or v < 0 or (positive and v == 0):
        raise ArgumentError(f"{name} must be a finite number {'> 0' if positive else '>= 0'}, got {v!r}")
    return v


def output_path(args: argparse.Namespace, name: str) -> Path | None:
    """The output file the option names (None if empty), checked writable before the run:
    not a directory, its folder creatable."""
    v = getattr(args, name.lstrip("-").replace("-", "_"))
    if not v:
        return None
    p = Path(v)
    if p.is_dir():
        raise ArgumentError(f"{name} {v!r} is a directory, not a file")
    parent = p.parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        raise ArgumentError(f"{name} {v!r}: {parent} is not a directory")
    # A trial write, not os.access: root passes os.access on /proc and read-only mounts,
    # and the run would then fail at its end, after the work was done.
    import tempfile

    try:
        if p.exists():
            with open(p, "ab"):
                pass
        else:
            with tempfile.NamedTemporaryFile(dir=parent, prefix=".dexhand-write-check-"):
                pass
    except OSError as e:
        raise ArgumentError(f"{name} {v!r}: {parent if not p.exists() else p} is not "
                            f"writable ({e.strerror})") from None
    return p


def check_seed(args: argparse.Namespace) -> None:
    if args.seed < 0:
        raise ArgumentError(f"--seed must be a non-negative integer, got {args.seed}")


def task_outputs(args: argparse.Namespace) -> dict:
    """The files a task writes (--plot, --json, --save), each checked by output_path; None for
    an option the task does not have."""
    return {k: output_path(args, f"--{k}") if hasattr(args, k) else None
            for k in ("plot", "json", "save")}


def _common(p: argparse.ArgumentParser, task: str) -> None:
    p.add_argument("--object", default="block",
                   help="bundled object (block, cassette, card, sphere, pen) or URDF path")
    p.add_argument("--seed", type=int, default=0, help="simulator and task seed (default 0)")
    p.add_argument("--plot", default=f"out/{task}.png",
                   help=f"PNG to write (default out/{task}.png; '' for none)")
    p.add_argument("--json", default="", metavar="FILE", help="write the summary as JSON")
    p.add_argument("--save", default="", metavar="FILE", help="also save the recording (.npz)")
    p.add_argument("--mass", type=float, default=None,
                   help="the object's mass in the simulator, kg (default: the URDF's; the "
                        "controller is not told)")
    p.add_argument("--tension-noise", type=float, default=None,
                   help="tension sensors' noise std, N (default 0.03)")
    p.add_argument("--size", type=float, default=None,
                   help="the object's dimensions scaled by this in the simulator (default 1; "
                        "the controller is not told)")
    p.add_argument("--lcm", default="", metavar="URL",
                   help="run the task against dexhand-daemon and `dexhand sim --lcm` as separate "
                        "processes over LCM on URL (ttl=0, e.g. udpm://239.255.76.67:7681?ttl=0), "
                        "in real time, instead of in-process lock-step (the same task; "
                        "dexhand/bus/lcm_host.py)")


def _check_common(args: argparse.Namespace) -> dict:
    check_seed(args)
    if getattr(args, "mass", None) is not None:
        number(args, "--mass", positive=True)
    if getattr(args, "tension_noise", None) is not None:
        number(args, "--tension-noise")
    if getattr(args, "size", None) is not None:
        number(args, "--size", positive=True)
    if getattr(args, "lcm", ""):
        from dexhand.bus.udpm import check_url

        try:
            check_url(args.lcm)
        except ValueError as e:
            raise ArgumentError(f"--lcm {args.lcm!r}: {e}") from None
    return task_outputs(args)


def _finish(result, outputs: dict, summary: dict, ok: bool | None = None) -> int:
    """Print, plot, save; --json writes ``summary`` (the sweep registry's dict, so a sweep
    row and the run that reproduces it carry the same keys)."""
    print("\n".join(result.lines()))
    if outputs["plot"]:
        print(f"  plot: {outputs['plot']}")
    if outputs["save"]:
        outputs["save"].parent.mkdir(parents=True, exist_ok=True)
        result.recording.save(outputs["save"])
        print(f"  recording: {outputs['save']}")
    if outputs["json"]:
        outputs["json"].parent.mkdir(parents=True, exist_ok=True)
        outputs["json"].write_text(json.dumps(summary, indent=2) + "\n")
        print(f"  summary: {outputs['json']}")
    return 0 if (result.ok if ok is None else ok) else 1


# ------------------------------------------------------------------ slip
def add_slip_arguments(p: argparse.ArgumentParser) -> None:
    _common(p, "slip")
    p.add_argument("--force", type=float, default=3.0, help="pull, N (default 3)")
    p.add_argument("--direction", default="tangential",
                   help="pull direction: tangential (palm -z, tangent to the thumb's contact, "
                        "the default), out (palm +z), normal (palm -x, the thumb's normal, as "
                        "`run hold`), or --direction=X,Y,Z in the palm frame")
    p.add_argument("--profile", choices=("ramp", "step"), default="ramp",
                   help="ramp from --pull-start over --ramp s, or a step at --pull-start")
    p.add_argument("--pull-start", type=float, default=0.5, help="s (default 0.5)")
    p.add_argument("--ramp", type=float, default=1.0, help="ramp's rise time, s (default 1)")
    p.add_argument("--duration", type=float, default=2.5, help="simulated seconds (default 2.5)")
    p.add_argument("--no-reflex", action="store_true",
                   help="the slip reflex never raises the grip (it still judges the ratio)")


def _direction(text: str):
    if "," not in text:
        return text
    try:
        v = [float(x) for x in text.split(",")]
    except ValueError:
        raise ArgumentError(f"--direction {text!r}: expected tangential, out, normal or X,Y,Z") from None
    if len(v) != 3 or not all(map(math.isfinite, v)) or not any(v):
        raise ArgumentError(f"--direction {text!r}: need three finite numbers, not all zero")
    return v


def cli_slip(args: argparse.Namespace) -> int:
    from .slip import DIRECTIONS, run_slip  # pybullet loads only when the task runs

    force = number(args, "--force")
    start = number(args, "--pull-start")
    ramp = number(args, "--ramp", positive=args.profile == "ramp")
    duration = number(args, "--duration", positive=True)
    end = start + (ramp if args.profile == "ramp" else 0.0)
    if duration <= end:
        raise ArgumentError(f"--duration {duration} s must be longer than the pull's rise, "
                            f"which ends at {end} s (--pull-start + --ramp)")
    direction = _direction(args.direction)
    if isinstance(direction, str) and direction not in DIRECTIONS:
        raise ArgumentError(f"--direction {direction!r}: expected {', '.join(DIRECTIONS)} or X,Y,Z")
    out = _check_common(args)
    print(f"dexhand run slip: {args.object}, {force:.1f} N {args.profile} pull ({args.direction}) "
          f"from {start:.1f} s, reflex {'off' if args.no_reflex else 'on'}, "
          f"{duration:.1f} s simulated", flush=True)
    result = run_slip(object=args.object, force=force, direction=direction, profile=args.profile,
                      pull_start=start, ramp=ramp, duration=duration, reflex=not args.no_reflex,
                      seed=args.seed, plot=out["plot"], progress=duration >= 10,
                      mass=args.mass, tension_noise=args.tension_noise, size=args.size)
    from .slip import slip_summary

    return _finish(result, out, slip_summary(result, args.direction, args.mass, args.tension_noise,
                                             args.size))


# ------------------------------------------------------------------ torque-sense
def add_torque_sense_arguments(p: argparse.ArgumentParser) -> None:
    _common(p, "torque-sense")
    p.add_argument("--trials", type=int, default=10, help="torque trials (default 10)")
    p.add_argument("--torque-min", type=float, default=5.0,
                   help="least peak torque, mN m (default 5)")
    p.add_argument("--torque-max", type=float, default=20.0,
                   help="largest peak torque, mN m (default 20)")
    p.add_argument("--settle", type=float, default=0.5,
                   help="s of holding before the first trial (default 0.5)")


def cli_torque_sense(args: argparse.Namespace) -> int:
    from .torque_sense import TRIAL, run_torque_sense

    if not 1 <= args.trials <= 10000:
        raise ArgumentError(f"--trials must be in [1, 10000], got {args.trials}")
    lo = number(args, "--torque-min", positive=True)
    hi = number(args, "--torque-max", positive=True)
    if lo > hi:
        raise ArgumentError(f"--torque-min {lo} must not exceed --torque-max {hi}")
    if hi > 1000.0:
        raise ArgumentError(f"--torque-max {hi} mN m is beyond any grasp of this hand "
                            f"(its fingers give about 50 mN m)")
    settle = number(args, "--settle", positive=True)
    out = _check_common(args)
    duration = settle + args.trials * TRIAL
    print(f"dexhand run torque-sense: {args.object}, {args.trials} trial(s) of {lo:.0f}-{hi:.0f} "
          f"mN m about palm x, {duration:.1f} s simulated", flush=True)
    result = run_torque_sense(object=args.object, trials=args.trials, torque_min=1e-3 * lo,
                              torque_max=1e-3 * hi, settle=settle, seed=args.seed,
                              plot=out["plot"], progress=duration >= 10, mass=args.mass,
                              tension_noise=args.tension_noise, size=args.size)
    from .torque_sense import torque_sense_summary

    summary = torque_sense_summary(result, settle, args.mass, args.tension_noise, args.size)
    summary["trials"] = result.as_dict()["trials"]  # each trial's truth and answers
    return _finish(result, out, summary)


# ------------------------------------------------------------------ hold, pinch, twiddle
def with_missed(summary: dict) -> dict:
    """``summary`` with its "missed" key: the targets not met, as `dexhand run` prints them."""
    summary["missed"] = "; ".join(summary_missed(summary))
    return summary


def summary_missed(summary: dict) -> list[str]:
    """The targets a hold/pinch/twiddle summary did not meet (registry: completed means held
    and every target met), one line each."""
    task = summary["task"]
    if summary["completed"]:
        return []
    if not summary["held"]:
        return ["held: the object was dropped"]
    if task == "hold":
        from .grasp_reflex import MAX_QP_FAILURE_SHARE

        out = []
        if summary["hold_qp_failures"] > MAX_QP_FAILURE_SHARE * max(summary["hold_ticks"], 1):
            out.append(f"forces: the distribution failed on {summary['hold_qp_failures']} of "
                       f"{summary['hold_ticks']} HOLD ticks, held on the fallback forces (at "
                       f"most {100 * MAX_QP_FAILURE_SHARE:.0f} %)")
        if summary["pull_force"] > 0 and (summary["pull_start"] + summary["pull_duration"]
                                          > summary["duration"]):
            out.append("completed: the pull outlasts the run (--pull-start + --pull-duration > --duration)")
        return out
    if task == "pinch":
        from .pinch import PINCH_REACHED_SHARE

        if not summary["trajectory_ran"]:
            return ["completed: the trajectory did not run to its end"]
        if summary["steps_m"]:
            from .pinch import STEP_TILT_DEG, STEP_TOLERANCE_M

            steps = [float(x) for x in summary["steps_m"].split(",")]
            levels = [float(x) for x in summary["levels_m"].split(",")]
            out = [f"level {1e3 * lv:.0f} mm: reached {1e3 * r:.2f} mm (target within "
                   f"{1e3 * STEP_TOLERANCE_M:.0f} mm)"
                   for lv, r in zip(steps, levels)
                   if abs(r - lv) > STEP_TOLERANCE_M]
            if summary["max_tilt_deg"] >= STEP_TILT_DEG:
                out.append(f"tilt: {summary['max_tilt_deg']:.2f} deg (target under {STEP_TILT_DEG:.0f} deg)")
            return out
        return [f"depth: reached {summary['reached_depth_mm']:.2f} mm of {summary['depth_mm']:.1f} mm "
                f"(target {100 * PINCH_REACHED_SHARE:.0f} %)"]
    from .twiddle import TWIDDLE_REACHED_SHARE

    from .twiddle import TWIDDLE_ESTIMATE_DEG, TWIDDLE_OFF_AXIS_DEG, TWIDDLE_RMS_DEG

    if not summary["trajectory_ran"]:
        return ["completed: the trajectory did not run to its end"]
    out = []
    if summary["ratio"] < TWIDDLE_REACHED_SHARE:
        out.append(f"angle: reached {summary['achieved_pos_deg']:+.1f} / "
                   f"{summary['achieved_neg_deg']:+.1f} deg of +-{summary['amplitude_deg']:.1f} "
                   f"({100 * summary['ratio']:.0f} %, target {100 * TWIDDLE_REACHED_SHARE:.0f} %)")
    if summary["off_axis_deg"] >= TWIDDLE_OFF_AXIS_DEG:
        out.append(f"off-axis: {summary['off_axis_deg']:.2f} deg (target under "
                   f"{TWIDDLE_OFF_AXIS_DEG:.0f} deg)")
    if summary["rms_angle_error_deg"] >= TWIDDLE_RMS_DEG:
        out.append(f"angle error RMS: {summary['rms_angle_error_deg']:.2f} deg (target under "
                   f"{TWIDDLE_RMS_DEG:.0f} deg)")
    if not summary["estimate_error_deg"] < TWIDDLE_ESTIMATE_DEG:
        out.append(f"contact estimate: off the true angle by up to "
                   f"{summary['estimate_error_deg']:.2f} deg (target within "
                   f"{TWIDDLE_ESTIMATE_DEG:.0f} deg)")
    return out


def _finish_summary(result, outputs: dict, summary: dict) -> int:
    """_finish for the tasks whose verdict is the summary's completed: MISSED lines, exit 1."""
    missed = summary_missed(summary)
    summary["missed"] = "; ".join(missed)  # also set by the summary functions
    rc = _finish(result, outputs, summary, ok=not missed)
    for m in missed:
        print(f"  MISSED: {m}")
    return 1 if missed else rc


def _cycles(args: argparse.Namespace) -> int:
    if not 1 <= args.cycles <= 1000:
        raise ArgumentError(f"--cycles must be an integer in [1, 1000], got {args.cycles}")
    return args.cycles


def add_hold_arguments(p: argparse.ArgumentParser) -> None:
    _common(p, "hold")
    p.add_argument("--duration", type=float, default=3.0, help="simulated seconds (default 3)")
    p.add_argument("--pull", type=float, default=2.0,
                   help="pull on the object along palm -x, N (default 2; 0 = none)")
    p.add_argument("--pull-start", type=float, default=1.0, help="s (default 1)")
    p.add_argument("--pull-duration", type=float, default=1.0, help="s (default 1)")
    p.add_argument("--friction", type=float, default=None,
                   help="the object's lateral friction, the effective fingertip mu (default: "
                        "the object URDF's)")


def cli_hold(args: argparse.Namespace) -> int:
    from .hold import hold_summary, run_hold

    duration = number(args, "--duration", positive=True)
    if duration > 3600:
        raise ArgumentError(f"--duration {duration} s: at most 3600 s simulated")
    pull = number(args, "--pull")
    start = number(args, "--pull-start")
    length = number(args, "--pull-duration")
    if args.friction is not None:
        number(args, "--friction", positive=True)
    out = _check_common(args)
    print(f"dexhand run hold: {args.object}, {duration:.1f} s simulated, {pull:.1f} N pull from "
          f"{start:.1f} s for {length:.1f} s", flush=True)
    result = run_hold(object=args.object, duration=duration, pull_force=pull, pull_start=start,
                      pull_duration=length, seed=args.seed, friction=args.friction,
                      plot=out["plot"], progress=duration >= 10, mass=args.mass,
                      tension_noise=args.tension_noise, size=args.size)
    return _finish_summary(result, out, hold_summary(result, args.seed))


def add_pinch_arguments(p: argparse.ArgumentParser) -> None:
    _common(p, "pinch")
    p.add_argument("--depth", type=float, default=0.01,
                   help="travel toward the palm, m (default 0.01, at most 0.05)")
    p.add_argument("--period", type=float, default=2.0, help="s per cycle (default 2)")
    p.add_argument("--cycles", type=int, default=1, help="cycles (default 1)")
    p.add_argument("--steps", default="", metavar="L1,L2,...",
                   help="stepped pinch instead: levels toward the palm, m (e.g. "
                        "0.01,0.02,0.03,0.02,0.01,0; each in [0, 0.05]); --depth, --period, "
                        "--cycles are then unused")
    p.add_argument("--step-time", type=float, default=1.0, help="s per step's move (default 1)")
    p.add_argument("--step-dwell", type=float, default=0.5, help="s held at each level (default 0.5)")


def _steps(text: str):
    if not text:
        return None
    try:
        v = [float(x) for x in text.split(",")]
    except ValueError:
        raise ArgumentError(f"--steps {text!r}: expected levels in m separated by commas") from None
    if not v or len(v) > 100 or not all(math.isfinite(x) and 0.0 <= x <= 0.05 for x in v):
        raise ArgumentError(f"--steps {text!r}: 1 to 100 levels, each in [0, 0.05] m")
    return v


def cli_pinch(args: argparse.Namespace) -> int:
    from .pinch import pinch_summary, run_pinch

    depth = number(args, "--depth", positive=True)
    if depth > 0.05:
        raise ArgumentError(f"--depth {depth} m: at most 0.05 m (the fingers' reach; the unit is m)")
    period = number(args, "--period", positive=True)
    cycles = _cycles(args)
    steps = _steps(args.steps)
    step_time = number(args, "--step-time", positive=True)
    step_dwell = number(args, "--step-dwell")
    out = _check_common(args)
    if steps:
        print(f"dexhand run pinch: {args.object}, steps {', '.join(f'{1e3 * x:.0f}' for x in steps)} mm "
              f"toward the palm, {step_time:.1f} s each + {step_dwell:.1f} s held", flush=True)
    else:
        print(f"dexhand run pinch: {args.object}, {1e3 * depth:.1f} mm toward the palm and back in "
              f"{period:.1f} s, {cycles} cycle(s)", flush=True)
    result = run_pinch(object=args.object, depth=depth, period=period, cycles=cycles,
                       seed=args.seed, plot=out["plot"], progress=True, steps=steps,
                       step_time=step_time, step_dwell=step_dwell, mass=args.mass,
                       tension_noise=args.tension_noise, size=args.size)
    return _finish_summary(result, out, pinch_summary(result, args.seed, args.mass,
                                                      args.tension_noise, args.size))


def add_twiddle_arguments(p: argparse.ArgumentParser) -> None:
    _common(p, "twiddle")
    p.add_argument("--angle", type=float, default=10.0,
                   help="amplitude, deg (default 10, at most 90)")
    p.add_argument("--period", type=float, default=4.0, help="s per cycle (default 4)")
    p.add_argument("--cycles", type=int, default=1, help="cycles (default 1)")
    p.add_argument("--roles", action="store_true",
                   help="explicit finger roles (seed 004 sec. 5): thumb fulcrum, index mover, "
                        "middle follower on the HYBRID law (Python loop); default: the "
                        "object-level MANIPULATE (C++ lock-step loop)")


def cli_twiddle(args: argparse.Namespace) -> int:
    from .twiddle import run_twiddle, twiddle_summary

    angle = number(args, "--angle", positive=True)
    if angle > 90:
        raise ArgumentError(f"--angle {angle} deg: at most 90 deg (the unit is deg)")
    period = number(args, "--period", positive=True)
    cycles = _cycles(args)
    out = _check_common(args)
    print(f"dexhand run twiddle: {args.object}, +-{angle:.0f} deg, {period:.1f} s per cycle, "
          f"{cycles} cycle(s), {'explicit roles (HYBRID)' if args.roles else 'object level'}",
          flush=True)
    result = run_twiddle(object=args.object, angle=angle, period=period, cycles=cycles,
                         seed=args.seed, plot=out["plot"], progress=True, mass=args.mass,
                         tension_noise=args.tension_noise, size=args.size, roles=args.roles)
    return _finish_summary(result, out, twiddle_summary(result, args.seed, args.mass,
                                                        args.tension_noise, args.size))


#: The tasks `--lcm URL` runs on the daemon (their plan goes through tasks/host.py; every
#: task with _common's --lcm must be here, or --lcm would run it in-process. controlled-slip's
#: own --lcm publishes its CONSTRAINT_STATE instead).
LCM_TASKS = ("hold", "pinch", "twiddle", "slip", "torque-sense", "grasp")

#: task name -> (help, add_arguments, cli_main)
TASKS = {
    "hold": ("grasp the block (grasp reflex), hold it through a pull along palm -x",
             add_hold_arguments, cli_hold),
    "pinch": ("grasp the object, move it toward the palm and back (seed 004 sec. 5)",
              add_pinch_arguments, cli_pinch),
    "twiddle": ("grasp the object, rotate it back and forth about the thumb's contact normal "
                "(seed 004 sec. 5)", add_twiddle_arguments, cli_twiddle),
    "slip": ("hold the block and pull it tangentially, with or without the slip reflex "
             "(seed 004 fig. 5)", add_slip_arguments, cli_slip),
    "torque-sense": ("hold the block and tell an external torque's direction and trend from "
                     "the estimated finger forces (seed 004 sec. 6.2)",
                     add_torque_sense_arguments, cli_torque_sense),
}

# issue 17: the enveloping and two-object tasks (seeds 001, 002)
from .envelop import add_envelop_arguments, cli_envelop  # noqa: E402
from .two_objects import add_two_objects_arguments, cli_two_objects  # noqa: E402

TASKS["envelop"] = ("an enveloping grasp of a sphere: T-finger torques from Theorem 1's "
                    "torque set move it along the palm (seed 001)", add_envelop_arguments,
                    cli_envelop)
TASKS["two-objects"] = ("two cylinders rolling on each other in one hand, moved by seed 002's "
                        "controller (eq. 22-23), Conditions 1-3 beside the outcome",
                        add_two_objects_arguments, cli_two_objects)

# issue 14: the grasp reflex from an open hand (seed 004 sec. 6.1)
from .grasp_reflex import add_grasp_arguments, cli_grasp  # noqa: E402

TASKS["grasp"] = ("open hand around the object, close with the grasp reflex until the thumb's "
                  "normal force passes the threshold, then hold (seed 004 sec. 6.1)",
                  add_grasp_arguments, cli_grasp)

# issue 16: seed 000's controlled slip (the analysis' predicted slip against the simulated one)
from . import controlled_pinch, controlled_pivot, controlled_slip  # noqa: E402

TASKS["controlled-slip"] = (controlled_slip.__doc__.split("\n\n")[0],
                            controlled_slip.add_arguments, controlled_slip.cli_run)
TASKS["controlled-pinch"] = (controlled_pinch.__doc__.split("\n\n")[0],
                             controlled_pinch.add_arguments, controlled_pinch.cli_run)
TASKS["wrist-turn"] = ("the can pinched while the hand's base turns toward eq. 3.7's palm up: "
                       "the spin's onset against the analysis run every 10 ms",
                       controlled_pinch.add_wrist_turn_arguments, controlled_pinch.cli_wrist_turn)
TASKS["controlled-pivot"] = (controlled_pivot.__doc__.split("\n\n")[0],
                             controlled_pivot.add_arguments, controlled_pivot.cli_run)


def main(task: str, argv: list[str]) -> int:
    """``dexhand run <task> argv...``: parse, check, run; 2 on a bad option."""
    help_, add, run = TASKS[task]
    p = argparse.ArgumentParser(prog=f"dexhand run {task}", description=help_)
    add(p)
    args = p.parse_args(argv)
    try:
        if getattr(args, "lcm", "") and task in LCM_TASKS:
            # The same task on the daemon and the simulator over LCM (tasks/host.py).
            from dexhand.bus.lcm_host import LcmHost
            from dexhand.bus.udpm import check_url

            from .host import using_host

            try:
                check_url(args.lcm)
            except ValueError as e:
                raise ArgumentError(f"--lcm {args.lcm!r}: {e}") from None
            print(f"dexhand run {task}: on dexhand-daemon and `dexhand sim --lcm` over {args.lcm} "
                  f"(real time)", flush=True)
            with using_host(LcmHost(args.lcm)):
                return run(args)
        return run(args)
    except (ArgumentError, RuntimeError, ValueError, FileNotFoundError) as e:
        print(f"dexhand run {task}: error: {e}", file=sys.stderr)
        return 2
