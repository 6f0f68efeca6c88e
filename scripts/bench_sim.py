#!/usr/bin/env python3
"""Benchmark of the lock-step loop (not a test).

Default (--loop cpp): each task (hold, pinch, twiddle: the block, the C++ GraspController
and the task's reference, the tasks' default parameters) runs in the C++ lock-step loop
(dexhand.sim.LockStepLoop through Simulation.run_sequence), and the bench prints, in one run,
each task's tick time against the bare physics step of the same run (torque commands +
stepSimulation, timed inside the loop on the thread's CPU clock, so that preemption on a
shared machine is not charged to a part; each part less one clock read, measured) and their
ratio (issue 15's goal: >= 0.85), and a table of what fills the rest of the tick against
the 15 % (the controller's step; pybullet's queries, the sensor models, the status
recording, the reference, the actuators and the tick's recording).

--loop python: the block held by thumb, index and middle through Simulation.run, the
simulator + a controller + the Python glue, every simulated millisecond.

Prints the real-time factor (simulated time / wall time), one tick's wall time (p50,
p99) as a fraction of the 1 ms tick, and how a tick splits between pybullet's
stepSimulation (physics, with the torque command that precedes it), the controller's
step() and the rest (the pybullet queries, the C++ plant models of dexhand.sim.SimulatedHand,
the Python of Simulation.run). The loop's pybullet calls go through pybullet's C API on
the client pybullet hands the simulator's plugin (dexhand.sim.PybulletPhysics) unless --python-api.
Goal (issue 5): >= 5x real time. The controller is dexhand's C++ GraspController through
the grasp sequence (--controller cpp, the default), the Python GripController of
dexhand.sim (python), or a replay of the latter's commands (the simulator's share alone).

--loop tasks: the tasks' own run functions (hold, slip, torque-sense, pinch, twiddle at
their defaults) in the Python per-tick loop and in the C++ loop, in the same run.

Usage: .venv/bin/python scripts/bench_sim.py [--loop cpp|python|tasks] [--duration S] [--repeat N]
           [--controller cpp|python|replay] [--no-contacts] [--no-friction]
           [--solver-iterations N] [--rolling-friction R] [--python-api]
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

import dexhand
from dexhand.sim import ActuatorParams, GripController, Simulation


class Replay:
    """Replays the commands another controller sent in an identical earlier run (the
    simulation is deterministic, so the scene is the same): the loop with a controller
    that costs nothing, i.e. the simulator's own share."""

    def __init__(self, commands):
        self.commands = commands
        self.k = 0

    def step(self, hand_state, object_state, t):
        cmd = self.commands[self.k]
        self.k += 1
        return cmd


def make_sim(args) -> Simulation:
    sim = Simulation("block", seed=0, record_contacts=not args.no_contacts,
                     actuators=actuator_params(args), solver_iterations=args.solver_iterations,
                     pybullet_capi=not args.python_api)
    if args.rolling_friction is not None:
        import pybullet as pb
        pb.changeDynamics(sim.object_id, -1, rollingFriction=args.rolling_friction,
                          physicsClientId=sim.world.client)
    return sim


def record_commands(args) -> list:
    sim = make_sim(args)
    ctrl = make_controller("python", sim)
    n = int(round(args.duration / sim.dt))
    cmds = []
    for _ in range(n):
        hs, os_ = sim.observe()
        cmd = ctrl.step(hs, os_, sim.time)
        cmds.append(cmd)
        sim.step(cmd)
    sim.close()
    return cmds


def actuator_params(args) -> ActuatorParams:
    if args.no_friction:
        return ActuatorParams(friction_offset=0.0, friction_coefficient=0.0)
    return ActuatorParams(friction_model="implicit" if args.implicit_friction else "explicit")


def make_controller(kind: str, sim: Simulation, commands=None):
    if kind == "replay":
        return Replay(commands)
    if kind == "cpp":
        from dexhand.tasks import GraspTask

        cfg = dexhand.ControllerConfig()
        cfg.object = "block"
        cfg.gravity = sim.gravity_palm
        # The C++ controller through the grasp sequence (CLOSE -> HOLD), as the tasks run it.
        return GraspTask(dexhand.GraspController(sim.hand, cfg))
    return GripController(sim.hand, sim.placement, grip=3.0, object_mass=sim.object_mass,
                          gravity_palm=sim.gravity_palm)


class Timed:
    """The controller under test, its step() timed; status passed through (as run() sees it)."""

    def __init__(self, ctrl):
        self.ctrl = ctrl
        self.seconds = 0.0
        if hasattr(ctrl, "status"):
            self.status = ctrl.status

    def step(self, hs, os_, t):
        t0 = time.perf_counter()
        cmd = self.ctrl.step(hs, os_, t)
        self.seconds += time.perf_counter() - t0
        return cmd


def run_once(args, commands=None) -> dict:
    sim = make_sim(args)
    ctrl = Timed(make_controller(args.controller, sim, commands))
    world = sim.world
    physics = [0.0]
    ends: list[float] = []
    inner_step = world.step

    def timed_step():
        t0 = time.perf_counter()
        inner_step()
        t1 = time.perf_counter()
        physics[0] += t1 - t0
        ends.append(t1)

    world.step = timed_step
    n = int(round(args.duration / sim.dt))
    cpu0 = time.process_time()
    wall0 = time.perf_counter()
    # Simulation.run, the loop the tasks use, in five pieces for progress output.
    for _ in range(5):
        sim.run(ctrl, args.duration / 5)
        print(f"  ... {sim.time:.2f} s simulated", file=sys.stderr)
    wall = time.perf_counter() - wall0
    cpu = time.process_time() - cpu0
    tick = np.diff(np.r_[wall0, ends])
    t_ctrl = ctrl.seconds
    # Reference for the machine's speed now: pybullet alone, the bare hand (no object, no
    # torques, a new client), 1000 steps. The brief's 84 us was the hand holding a box.
    import pybullet as p
    from dexhand.sim import World
    with World(sim.hand) as bare:
        t0 = time.perf_counter()
        for _ in range(1000):
            p.stepSimulation(physicsClientId=bare.client)
        alone = (time.perf_counter() - t0) / 1000
    rec = sim.recording()
    drop = 1e3 * (rec.object_position_true[0, 2] - rec.object_position_true[-1, 2])
    contacts = rec.contact_count[-1, :3].sum() if "contact_count" in rec else -1
    sim.close()
    return {"wall": wall, "physics": physics[0], "controller": t_ctrl, "n": n, "drop_mm": drop,
            "contacts": contacts, "alone": alone, "cpu": cpu,
            "p50": float(np.percentile(tick, 50)), "p99": float(np.percentile(tick, 99))}


def task_runs(args):
    """(name, Simulation, controller, run_sequence kwargs) of each task, as the tasks set
    them up (their default parameters), the motion fitted into --duration."""
    from dexhand.tasks.manipulate import manipulation_config
    from dexhand.tasks.pinch import PINCH_DIRECTION
    from dexhand.tasks.report import lock_step_config

    def setup(manipulate: bool):
        sim = Simulation("block", seed=0, record_contacts=not args.no_contacts,
                         actuators=actuator_params(args), solver_iterations=args.solver_iterations)
        cfg = lock_step_config(manipulation_config() if manipulate else dexhand.ControllerConfig())
        cfg.object = "block"
        cfg.gravity = sim.gravity_palm
        return sim, dexhand.GraspController(sim.hand, cfg)

    motion = max(0.5, args.duration - 1.5)  # closing < 0.5 s, then 0.5 s of HOLD first
    sim, ctrl = setup(False)
    yield "hold", sim, ctrl, {}
    sim, ctrl = setup(True)
    yield "pinch", sim, ctrl, {"trajectory": dexhand.sim.MinJerkThereAndBack(PINCH_DIRECTION, 0.01, motion, 1)}
    sim, ctrl = setup(True)
    pivot = np.asarray(sim.placement.contact_points[0], dtype=float)  # the thumb's contact
    yield "twiddle", sim, ctrl, {"trajectory": dexhand.sim.TurnBackAndForth((1.0, 0.0, 0.0), np.radians(10.0),
                                                                         pivot, motion, 1)}


def bench_tasks(args) -> int:
    print(f"bench_sim: tasks in the C++ lock-step loop, block, {args.duration} s simulated each, "
          f"contacts {'off' if args.no_contacts else 'on'}, {args.solver_iterations} solver iterations")
    rows = []
    for name, sim, ctrl, kw in task_runs(args):
        if sim.lock_step_available() is not None:
            print(f"  {name}: the C++ loop is unavailable: {sim.lock_step_available()}")
            sim.close()
            return 1
        best = None
        for r in range(args.repeat):
            if r:
                sim.close()
                sim, ctrl, kw = next((s, c, k) for n, s, c, k in task_runs(args) if n == name)
            wall0 = time.perf_counter()
            rec = sim.run_sequence(ctrl, args.duration, timed=True, **kw)
            wall = time.perf_counter() - wall0
            t = dict(sim.lock_step.timing)
            t["wall_s"] = wall
            t["drop_mm"] = 1e3 * (rec.object_position_true[0, 2] - rec.object_position_true[-1, 2])
            t["manipulated"] = sim.sequence.t_manipulate is not None or name == "hold"
            if best is None or t["total_s"] < best["total_s"]:
                best = t
        sim.close()
        rows.append((name, best))
    clock = min(t["clock_read_s"] for _, t in rows) * 1e6
    print(f"  (us of the loop thread's CPU time per tick, best of --repeat; each part less one read "
          f"of the thread's CPU clock, {clock:.2f} us, which an untimed run does not make)")
    print(f"  {'task':8s} {'tick us':>8s} {'physics us':>11s} {'ratio':>6s}   the rest of the tick, us: "
          f"controller  sense  actuate+record+reference")
    worst = 1.0
    for name, t in rows:
        n = t["ticks"]
        tick, phys = t["total_s"] / n * 1e6, t["physics_s"] / n * 1e6
        ctrl_us, sense = t["controller_s"] / n * 1e6, t["sense_s"] / n * 1e6
        other = tick - phys - ctrl_us - sense
        ratio = phys / tick
        worst = min(worst, ratio)
        print(f"  {name:8s} {tick:8.1f} {phys:11.1f} {ratio:6.3f}   {ctrl_us:10.1f} {sense:6.1f} {other:6.1f}"
              f"   ({1e-3 / (t['wall_s'] / n):.1f}x real time; block {'held' if t['drop_mm'] < 5 else 'DROPPED'},"
              f" dropped {t['drop_mm']:.2f} mm)")
    print(f"ratio line: worst task at {worst:.3f} of the bare physics step's speed "
          f"(goal >= 0.85: {'met' if worst >= 0.85 else 'NOT met'})")
    # What is left in the 15 %: the goal's tick budget (physics / 0.85) against what fills
    # the tick beside the physics, per task and part.
    parts = (("controller", "controller_s"), ("queries", "queries_s"), ("sensors", "sensors_s"),
             ("status", "status_s"), ("reference", "reference_s"), ("actuate+record", "actuate_s"))
    print("  the 15 % beside the physics, us per tick (queries: pybullet's state and contact reads; "
          "sensors: the plant's sensor models and contact summary; status: recording the "
          "controller's status; reference: the sequence and disturbances; actuate+record: "
          "actuators, tendon friction, the tick's recording):")
    print(f"  {'task':8s} {'budget':>7s}" + "".join(f" {p:>14s}" for p, _ in parts) + f" {'simulator':>10s} {'over':>6s}")
    for name, t in rows:
        n = t["ticks"]
        tick, phys = t["total_s"] / n * 1e6, t["physics_s"] / n * 1e6
        budget = phys / 0.85 - phys
        us = {p: t[k] / n * 1e6 for p, k in parts}
        simulator = sum(v for p, v in us.items() if p != "controller")
        over = tick - phys / 0.85
        print(f"  {name:8s} {budget:7.1f}" + "".join(f" {us[p]:14.1f}" for p, _ in parts)
              + f" {simulator:10.1f} {over:6.1f}"
              + (f"   (the controller alone {us['controller'] / budget:.1f}x the budget)" if over > 0 else "   within"))
    try:
        import os
        print(f"  machine load average: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    except OSError:
        pass
    return 0


def bench_task_functions(args) -> int:
    """Each task's run function at its defaults through report.TASK_LOOP "python" (the
    per-tick Python loop, what the tasks ran before) and "auto" (the C++ loop: every task
    here is its Python run bit for bit, tests/python/test_task_lock_step.py), interleaved, --repeat times; prints the median real-time factor of the run (the task's
    own wall-clock measure, set-up excluded) and of the process CPU time of the whole call
    (set-up and analysis included), and the ratios against the Python loop."""
    import os

    from dexhand.tasks import report
    from dexhand.tasks.hold import run_hold
    from dexhand.tasks.pinch import run_pinch
    from dexhand.tasks.slip import run_slip
    from dexhand.tasks.torque_sense import run_torque_sense
    from dexhand.tasks.twiddle import run_twiddle

    tasks = (("hold", run_hold, "auto"), ("slip", run_slip, "auto"),
             ("torque-sense", run_torque_sense, "auto"), ("pinch", run_pinch, "auto"),
             ("twiddle", run_twiddle, "auto"))
    reps = max(1, args.repeat)
    print(f"bench_sim --loop tasks: each task's run function at its defaults, {reps} interleaved "
          f"run(s) per loop, medians; load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    print(f"  {'task':13s}{'loop':8s}{'sim s':>7s}{'rtf (run)':>11s}{'ratio':>7s}"
          f"{'rtf (CPU of call)':>19s}{'ratio':>7s}")
    try:
        for name, run, fast in tasks:
            rtf = {"python": [], fast: []}
            cpu = {"python": [], fast: []}
            for _ in range(reps):
                for loop in ("python", fast):
                    report.TASK_LOOP = loop
                    c0 = time.process_time()
                    r = run()
                    c = time.process_time() - c0
                    rtf[loop].append(r.real_time_factor)
                    cpu[loop].append(r.duration / c)
            base_rtf, base_cpu = np.median(rtf["python"]), np.median(cpu["python"])
            for loop in ("python", fast):
                m_rtf, m_cpu = np.median(rtf[loop]), np.median(cpu[loop])
                print(f"  {name:13s}{loop:8s}{r.duration:7.1f}{m_rtf:10.2f}x{m_rtf / base_rtf:7.2f}"
                      f"{m_cpu:18.2f}x{m_cpu / base_cpu:7.2f}")
    finally:
        report.TASK_LOOP = "auto"
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--loop", choices=("cpp", "python", "tasks"), default="cpp",
                    help="cpp (default): every task in the C++ lock-step loop, against the bare physics "
                         "step; python: Simulation.run with a Python-stepped controller; tasks: the "
                         "tasks' own run functions (dexhand.tasks) at their defaults, Python loop "
                         "against C++ loop (report.TASK_LOOP) in the same run")
    ap.add_argument("--duration", type=float, default=5.0, help="simulated seconds per run (default 5)")
    ap.add_argument("--controller", choices=("cpp", "python", "replay"), default="cpp",
                    help="cpp (default): dexhand.GraspController through CLOSE -> HOLD; python: "
                         "dexhand.sim.GripController; replay: the Python controller's commands from an "
                         "identical untimed run, so the controller costs nothing and the "
                         "loop is the simulator's share alone")
    ap.add_argument("--no-contacts", action="store_true", help="do not record ground-truth contacts")
    ap.add_argument("--no-friction", action="store_true", help="tendon friction off")
    ap.add_argument("--implicit-friction", action="store_true",
                    help="tendon friction as Bullet velocity-motor constraints (exact sticking, "
                         "slower) instead of the explicit elasto-plastic model")
    ap.add_argument("--solver-iterations", type=int, default=50,
                    help="Bullet solver iterations per step (default 50, pybullet's default)")
    ap.add_argument("--rolling-friction", type=float, default=None, metavar="R",
                    help="override the block's rolling friction (m; its URDF has 0.0001): 0 shows "
                         "what that part of Bullet's contact model costs")
    ap.add_argument("--python-api", action="store_true",
                    help="the loop's pybullet calls through pybullet's Python API instead of its C "
                         "API (the same run, slower)")
    ap.add_argument("--repeat", type=int, default=1, help="runs; the fastest is reported")
    args = ap.parse_args(argv)
    if args.loop == "cpp":
        return bench_tasks(args)
    if args.loop == "tasks":
        return bench_task_functions(args)
    print(f"bench_sim: block held by thumb, index, middle; {args.duration} s simulated, "
          f"controller {args.controller}, contacts {'off' if args.no_contacts else 'on'}, "
          f"tendon friction {'off' if args.no_friction else ('implicit' if args.implicit_friction else 'explicit')}, "
          f"{args.solver_iterations} solver iterations, pybullet {'Python' if args.python_api else 'C'} API"
          + ("" if args.rolling_friction is None else f", block rolling friction {args.rolling_friction} m"))
    commands = record_commands(args) if args.controller == "replay" else None
    best = None
    for _ in range(args.repeat):
        r = run_once(args, commands)
        if best is None or r["wall"] < best["wall"]:
            best = r
    r = best
    us = 1e6 / r["n"]
    glue = r["wall"] - r["physics"] - r["controller"]
    print(f"real-time factor: {r['n'] * 1e-3 / r['wall']:.2f}x  ({r['wall'] * us:.0f} us per 1 ms tick)")
    print(f"  one tick's wall time: p50 {r['p50'] * 1e6:.0f} us = {r['p50'] / 1e-3:.3f} of the 1 ms tick, "
          f"p99 {r['p99'] * 1e6:.0f} us = {r['p99'] / 1e-3:.3f}")
    print(f"  CPU time of this process: {r['cpu'] * us:.0f} us per tick = "
          f"{r['n'] * 1e-3 / r['cpu']:.2f}x real time if it had a core to itself")
    for label, sec in (("physics (torques + stepSimulation)", r["physics"]),
                       ("controller step()", r["controller"]),
                       ("the rest (pybullet queries, C++ plant models, Python)", glue)):
        print(f"  {label + ':':55s}{sec * us:5.0f} us  ({100 * sec / r['wall']:4.1f} %)")
    print(f"  reference (machine speed now): stepSimulation of the bare hand alone: "
          f"{r['alone'] * 1e6:.0f} us per step = {1e-3 / r['alone']:.1f}x real time")
    try:
        import os
        print(f"  machine load average: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    except OSError:
        pass
    print(f"  sanity: block dropped {r['drop_mm']:.2f} mm over the run, "
          f"{r['contacts']} fingertip contact points at the end")
    return 0


if __name__ == "__main__":
    sys.exit(main())
