"""Run `dexhand sim --lcm` (dexhand.bus.sim_lcm) as a process, optionally with a pull on
the object, or with a task's plant and disturbances: the demo's and the tests' stand-in
for the hand.

    python -m dexhand.bus.sim_runner --url URL [sim options] [--pull FX,FY,FZ --pull-at S --pull-for S]
    python -m dexhand.bus.sim_runner --url URL [sim options] --task-plant [--mass KG]
        [--tension-noise N] [--size X] [--disturbances FILE.json]

The pull is a ramp (dexhand.sim.disturbances.Ramp) in the world frame over --pull-ramp
seconds starting at --pull-at (simulated s), held for --pull-for, then removed.

--task-plant builds the Simulation the in-process tasks build (tasks/report.py
task_simulation: the table under the object, --mass, --tension-noise, --size), so a task
run over LCM (dexhand.bus.lcm_host) has the plant its in-process run has;
--disturbances adds the task's wrenches (a JSON list written by disturbances_to_json);
--open-hand THUMB,FINGERS opens the hand around the object, held by the placer (--placer
WEIGHTS) until the first command in HOLD (the grasp from an open hand, sim/placer.py).
These options are the Python host's; a C++ host of `dexhand sim --lcm` (issue 12) needs
them too for the tasks over LCM.
"""

from __future__ import annotations

import argparse
import json
import math
import signal
import sys
import time

_T_IMPORT = time.perf_counter()  # this module's import: the start-up's first mark

from dexhand.bus import sim_lcm  # noqa: E402


def disturbances_to_json(disturbances) -> str:
    """dexhand.sim Disturbance / Piecewise objects as JSON (disturbances_from_json reads it)."""
    out = []
    for d in disturbances:
        row = {"force": [float(x) for x in d.force], "torque": [float(x) for x in d.torque],
               "frame": d.frame}
        if d.kind == "piecewise":
            row.update(kind="piecewise", times=[float(x) for x in d.times],
                       values=[float(x) for x in d.values])
        else:
            row.update(kind=d.kind, start=float(d.start), duration=float(d.duration))
        out.append(row)
    return json.dumps(out)


def disturbances_from_json(text: str, where: str = "--disturbances") -> list:
    """The Disturbance objects of disturbances_to_json's text; ValueError naming ``where``."""
    from dexhand.sim.disturbances import Disturbance, Piecewise

    try:
        rows = json.loads(text)
    except json.JSONDecodeError as e:
        raise ValueError(f"{where}: not JSON ({e})") from None
    if not isinstance(rows, list):
        raise ValueError(f"{where}: expected a JSON list of disturbances")
    out = []
    for i, r in enumerate(rows):
        try:
            if r.get("kind") == "piecewise":
                out.append(Piecewise(force=r["force"], torque=r["torque"], frame=r["frame"],
                                     times=r["times"], values=r["values"]))
            else:
                out.append(Disturbance(force=r["force"], torque=r["torque"], start=r["start"],
                                       duration=r["duration"], kind=r["kind"], frame=r["frame"]))
        except (KeyError, TypeError, ValueError, AttributeError) as e:
            raise ValueError(f"{where}: disturbance {i}: {e}") from None
    return out


def open_hand(sim, args):
    """--open-hand THUMB,FINGERS [--placer W]: grasp_reflex.open_hand_plant on ``sim``; the
    Placer."""
    from dexhand.sim.placer import PLACER_WEIGHTS
    from dexhand.tasks.grasp_reflex import open_hand_plant

    try:
        thumb, fingers = (float(x) for x in args.open_hand.split(","))
    except ValueError:
        raise SystemExit(f"--open-hand expects THUMB,FINGERS (m), got {args.open_hand!r}") from None
    for name, v in (("thumb", thumb), ("fingers", fingers)):
        if not (math.isfinite(v) and 0 <= v <= 0.05):
            raise SystemExit(f"--open-hand: {name} {v} m must be in [0, 0.05]")
    weights = PLACER_WEIGHTS if args.placer is None else args.placer
    if not (math.isfinite(weights) and weights > 0):
        raise SystemExit(f"--placer must be a finite number of weights > 0, got {weights}")
    return open_hand_plant(sim, args.seed, thumb, fingers, weights)


def await_args() -> int:
    """A spare simulator (LcmHost's, procs.start_sim_spare): import what a run needs ahead
    (while the daemon starts, or while the task before it is scored), then read one JSON
    line {"argv": [...], "log": PATH} from stdin and run main(argv) with its output in the
    log. The run itself is a fresh process's, built from its arguments as before; only the
    imports are done ahead. An empty stdin (the host gone or closed) ends it with 0."""
    import os

    import pybullet  # noqa: F401  (the imports a task plant's run makes)

    import dexhand  # noqa: F401
    import dexhand.sim  # noqa: F401
    import dexhand.sim.placer  # noqa: F401
    import dexhand.tasks.grasp_reflex  # noqa: F401
    import dexhand.tasks.report  # noqa: F401

    t_ready = time.perf_counter()
    line = sys.stdin.readline()
    if not line.strip():
        return 0
    global _T_IMPORT  # main's start-up line then counts from the arguments
    imports, waited, _T_IMPORT = t_ready - _T_IMPORT, time.perf_counter() - t_ready, time.perf_counter()
    msg = json.loads(line)
    if msg.get("log"):
        fd = os.open(msg["log"], os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
        os.dup2(fd, 1)
        os.dup2(fd, 2)
        os.close(fd)
    print(f"[dexhand sim] spare: imports {imports:.2f} s, done {waited:.2f} s before the "
          f"arguments came",
          file=sys.stderr, flush=True)
    return main(list(msg["argv"]))


def main(argv=None) -> int:
    if (sys.argv[1:] if argv is None else list(argv)) == ["--await-args"]:
        return await_args()
    p = argparse.ArgumentParser(prog="python -m dexhand.bus.sim_runner", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    sim_lcm.add_arguments(p)
    p.add_argument("--pull", default=None, help="pull force on the object FX,FY,FZ (N, world frame)")
    p.add_argument("--pull-at", type=float, default=2.0, help="start of the pull (simulated s)")
    p.add_argument("--pull-ramp", type=float, default=0.5, help="ramp time of the pull (s)")
    p.add_argument("--pull-for", type=float, default=1.5, help="how long the pull lasts (s)")
    p.add_argument("--task-plant", action="store_true",
                   help="the tasks' Simulation (tasks/report.py task_simulation: a table under "
                        "the object, --mass, --tension-noise, --size)")
    p.add_argument("--mass", type=float, default=None, help="--task-plant: object mass (kg)")
    p.add_argument("--tension-noise", type=float, default=None,
                   help="--task-plant: tension sensors' noise std (N)")
    p.add_argument("--size", type=float, default=None,
                   help="--task-plant: the object's dimensions scaled by this")
    p.add_argument("--grasp-center", default=None, metavar="X,Y,Z",
                   help="--task-plant: the object's centre in the palm frame (m; default the "
                        "Simulation's), e.g. the roles twiddle's twiddle.ROLES_GRASP_CENTER")
    p.add_argument("--open-hand", default=None, metavar="THUMB,FINGERS",
                   help="--task-plant: the hand open around the object, the thumb's tip THUMB m "
                        "and index and middle FINGERS m from it (tasks/grasp_reflex.py "
                        "open_hand_plant), the object held by the placer")
    p.add_argument("--go-on-stdin", action="store_true",
                   help="build the plant and the server, then wait for a line on stdin before "
                        "the first tick (EOF: exit 0 without running); LcmHost builds the "
                        "plant while the daemon starts")
    p.add_argument("--placer", type=float, default=None, metavar="WEIGHTS",
                   help="with --open-hand: the placer's force bound in object weights (default "
                        "sim/placer.py PLACER_WEIGHTS); it lets go before the first tick that "
                        "applies a HAND_COMMAND in HOLD, MANIPULATE or HYBRID")
    p.add_argument("--disturbances", default=None, metavar="FILE",
                   help="JSON list of wrenches on the object (sim_runner.disturbances_to_json)")
    args = p.parse_args(argv)
    args.lcm = True
    if (args.open_hand is not None or args.placer is not None
            or args.grasp_center is not None) and not args.task_plant:
        raise SystemExit("--open-hand, --placer and --grasp-center go with --task-plant")
    center = None
    if args.grasp_center is not None:
        try:
            center = tuple(float(x) for x in args.grasp_center.split(","))
        except ValueError:
            center = ()
        if len(center) != 3 or not all(math.isfinite(v) for v in center):
            raise SystemExit(f"--grasp-center expects X,Y,Z (m, finite), got {args.grasp_center!r}")
    if args.placer is not None and args.open_hand is None:
        raise SystemExit("--placer goes with --open-hand")
    if args.pull is None and not args.task_plant and args.disturbances is None:
        return sim_lcm.cli_main(args)
    from dexhand.sim import Simulation
    from dexhand.sim.disturbances import Disturbance

    sim_lcm.check_url(args.url)
    if args.duration is not None and not args.duration > 0:
        raise SystemExit(f"--duration must be > 0 seconds, got {args.duration}")
    extra = []
    if args.disturbances:
        try:
            with open(args.disturbances) as f:
                extra = disturbances_from_json(f.read())
        except (OSError, ValueError) as e:
            raise SystemExit(f"--disturbances {args.disturbances}: {e}") from None
    obj = None if args.object.lower() == "none" else args.object
    placer = None
    if args.task_plant:
        for flag, v in (("--mass", args.mass), ("--tension-noise", args.tension_noise),
                        ("--size", args.size)):
            if v is not None and not (math.isfinite(v) and v >= 0):
                raise SystemExit(f"{flag} must be a finite number >= 0, got {v}")
        from dexhand.tasks.report import task_simulation

        t_plant, cpu_plant = time.perf_counter(), time.process_time()
        sim = task_simulation(obj, args.seed, args.mass, args.tension_noise, args.size,
                              grasp_center=center)
        if args.open_hand is not None:
            placer = open_hand(sim, args)
    else:
        sim = Simulation(obj, seed=args.seed, grasp=not args.no_grasp, gui=args.gui)
    what = f"{obj}"
    if args.pull is not None:
        force = tuple(float(x) for x in args.pull.split(","))
        if len(force) != 3:
            raise SystemExit(f"--pull expects FX,FY,FZ, got {args.pull!r}")
        n = 20  # the ramp up and down as small steps (pulses would not ramp)
        for i in range(n):
            sim.add_disturbance(Disturbance(force=tuple(f / n for f in force),
                                            start=args.pull_at + args.pull_ramp * i / n,
                                            duration=args.pull_ramp * (1 - i / n) + args.pull_for,
                                            kind="pulse"))
        what += f" with a pull of {force} N at t = {args.pull_at} s for {args.pull_for} s"
    for d in extra:
        sim.add_disturbance(d)
    if extra:
        what += f" with {len(extra)} disturbance(s)"
    if placer is not None:
        thumb, fingers = args.open_hand.split(",")
        what += (f", the hand open (thumb {float(thumb) * 1e3:g} mm, index and middle "
                 f"{float(fingers) * 1e3:g} mm from it) and the object held by the placer "
                 f"({placer.weights:g} weights) until HOLD")
    try:
        if args.record:
            sim.stream_recording(args.record)
        t_server, cpu_server = time.perf_counter(), time.process_time()
        server = sim_lcm.make_server(sim, args.url, lockstep=args.lockstep,
                                     python_host=args.python_host, rt_priority=args.rt_priority,
                                     mlock=args.mlock, cpu=args.cpu,
                                     pin=not args.no_pin and placer is None,
                                     record="stream" if args.record else None,
                                     command_timeout=args.command_timeout,
                                     fallback_tension=args.fallback_tension,
                                     placer=placer)
        if args.task_plant:  # where the start-up went (issue 14), on this process's clock
            # Wall and this process's CPU: on a loaded machine the plant's wall time is
            # mostly the wait for a CPU (block: 1.0 s wall, 0.10 s CPU at load 14).
            now, cpu = time.perf_counter(), time.process_time()
            print(f"[dexhand sim] start-up: imports and arguments {t_plant - _T_IMPORT:.2f} s, "
                  f"the plant {t_server - t_plant:.2f} s ({cpu_server - cpu_plant:.2f} s CPU), "
                  f"the server {now - t_server:.2f} s ({cpu - cpu_server:.2f} s CPU)",
                  file=sys.stderr, flush=True)
        if args.go_on_stdin:  # before the signal handlers: a SIGINT here ends the process
            wait = time.perf_counter()
            if not sys.stdin.readline().strip():
                return 0
            print(f"[dexhand sim] ready {time.perf_counter() - wait:.2f} s before the go",
                  file=sys.stderr, flush=True)
        signal.signal(signal.SIGINT, server.request_stop)
        signal.signal(signal.SIGTERM, server.request_stop)
        kind = "C++" if isinstance(server, sim_lcm.CppSimLcmServer) else "Python"
        print(f"[dexhand sim] serving {what} on {args.url} ({kind} host)", file=sys.stderr,
              flush=True)
        return server.run(args.duration)
    finally:
        if args.record:
            sim.close_recording_stream()
        sim.close()


if __name__ == "__main__":
    sys.exit(main())
