"""What every task summary and plot shares: the controller's counters from a recording,
the grip panel, and finishing a figure."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np


@dataclasses.dataclass(kw_only=True)
class ControllerCounters:
    """The controller's counters of a task run, which every task result carries (filled
    from controller_counters())."""

    slip_firings: int
    peak_grip_n: float
    safe_ticks: int
    rejected_inputs: int
    qp_failures: int
    compute_us_p50: float
    compute_us_p99: float

    def counter_lines(self, tick_share: bool = False) -> list[str]:
        """The summary's compute and fault lines (tick_share: the compute as % of 1 ms)."""
        compute = (f"  controller step(): p50 {self.compute_us_p50:.1f} us, "
                   f"p99 {self.compute_us_p99:.1f} us")
        if tick_share:
            compute += (f" ({100 * self.compute_us_p50 / 1000:.1f}% / "
                        f"{100 * self.compute_us_p99 / 1000:.1f}% of the 1 ms tick)")
        faults = (f"  faults: {self.safe_ticks} safe ticks, {self.rejected_inputs} rejected inputs, "
                  f"{self.qp_failures} QP failures")
        return [compute, faults]


def lock_step_config(cfg):
    """A task's default controller config for a lock-step run: no wall-clock bound on
    the force-distribution QP (qp_time_limit_us = 0; OSQP stays bounded by max_iter), so
    the same seed gives the same run on an idle or a loaded machine (DESIGN.md,
    Determinism). Measured: with the 200 us default, two pinch runs of seed 3 on this
    loaded machine differed (1 QP failure against 0, reached depth 10.862 vs 10.863 mm)."""
    cfg.qp_time_limit_us = 0.0
    return cfg


#: Which loop the tasks run in. "auto": the C++ lock-step loop (Simulation.run_sequence)
#: where Simulation.lock_step_available() says it can, for the tasks whose C++ run is the
#: Python run bit for bit: hold, slip, torque-sense (run_grasp_hold), pinch and twiddle
#: (manipulate.run_trajectory_task: both loops start from dexhand.sim.manipulation_base and
#: sample the one C++ trajectory); else the Python per-tick loop (Simulation.run). "cpp":
#: the C++ loop for a task that says it is not bit-identical (use_lock_step(sim,
#: bit_identical=False); none does now). "python": every task in the Python loop (the
#: reference the C++ loop is tested against, tests/python/test_task_lock_step.py, and the
#: baseline of scripts/bench_sim.py --tasks).
TASK_LOOP = "auto"


def use_lock_step(sim, bit_identical: bool = True) -> bool:
    """Whether a task runs in the C++ loop here (TASK_LOOP, sim.lock_step_available());
    bit_identical: whether the task's C++ run is its Python run bit for bit."""
    if TASK_LOOP not in ("auto", "cpp", "python"):
        raise ValueError(f"report.TASK_LOOP must be 'auto', 'cpp' or 'python', got {TASK_LOOP!r}")
    wanted = TASK_LOOP == "cpp" or (TASK_LOOP == "auto" and bit_identical)
    return wanted and sim.lock_step_available() is None


@dataclasses.dataclass
class SequenceRun:
    """What a task reads from a GraspTask after a run in the C++ loop: when HOLD (and
    MANIPULATE) began and the slip reflex's events, each with its tick time ``t`` as
    GraspTask.events has it (the event's ``time`` is the t of the controller's step)."""

    t_hold: float | None
    t_manipulate: float | None
    base: np.ndarray | None
    events: list
    reference: list = dataclasses.field(default_factory=list)  # (t, 4x4 pose), see manipulate


def run_sequence_task(sim, ctrl, duration: float, progress: bool = False, **kw):
    """``sim.run_sequence(ctrl, duration, **kw)`` in tenths when ``progress`` (printed to
    stderr as Simulation.run does; any cut into calls is the same run). Returns (the
    recording, a SequenceRun)."""
    import sys
    import time

    n = int(round(duration / sim.dt))
    events: list = []  # each call makes a new LockStepLoop: take its events after each
    if not progress or n < 10:
        rec = sim.run_sequence(ctrl, duration, **kw)
        events += sim.lock_step.slip_events()
    else:
        wall0, done, seq = time.perf_counter(), 0, None
        for k in range(1, 11):
            upto = n * k // 10
            rec = sim.run_sequence(ctrl, (upto - done) * sim.dt, sequence=seq, **kw)
            events += sim.lock_step.slip_events()
            done, seq = upto, sim.sequence
            wall = time.perf_counter() - wall0
            print(f"[sim] t = {sim.time:7.3f} s  ({done}/{n} ticks, "
                  f"{done * sim.dt / max(wall, 1e-9):.1f}x real time, C++ loop)", file=sys.stderr)
    seq = sim.sequence
    events = [dict(e, t=e["time"]) for e in events]
    return rec, SequenceRun(t_hold=seq.t_hold, t_manipulate=seq.t_manipulate,
                            base=seq.base if seq.t_manipulate is not None else None, events=events)


def run_grasp_hold(sim, cfg, object: str, disturbances, duration: float,
                   progress: bool = False):
    """The run the hold, slip and torque-sense tasks share: ``cfg`` set to the object and
    the world's palm-frame gravity, a GraspController driven CLOSE, then HOLD, the
    disturbances added, ``duration`` simulated seconds; in the C++ lock-step loop
    (dexhand.sim.GraspSequence) where use_lock_step(sim), else through a GraspTask in the Python
    loop: the same recording bit for bit (tests/python/test_task_lock_step.py). Returns
    (recording, task, wall seconds of the run); task: the GraspTask or a SequenceRun (both
    have t_hold and events). The caller closes ``sim``."""
    import time

    import dexhand

    from .host import current_host

    cfg.object = object
    cfg.gravity = sim.gravity_palm
    ctrl = dexhand.GraspController(sim.hand, cfg)
    for d in disturbances:
        sim.add_disturbance(d)
    wall = time.perf_counter()
    # The host (tasks/host.py): in-process lock-step by default, or the daemon and the
    # simulator over LCM (`--lcm URL`): the same plan, the same analysis after.
    rec, task = current_host().run_hold(sim, ctrl, duration, progress)
    return rec, task, time.perf_counter() - wall


#: The table of the tasks' Simulation (its ``table``): "below" puts one 12 cm under the
#: object's start, clear of the hand, so that a dropped object lands on it and the verdict
#: says dropped (not a fall of metres); None: no table (the object falls forever).
TASK_TABLE: str | float | None = "below"


def task_simulation(object: str, seed: int, mass: float | None = None,
                    tension_noise: float | None = None, size: float | None = None,
                    grasp_center=None):
    """The Simulation a task runs in, with the three plant parameters a sweep varies:
    ``mass`` (kg; the object's mass in pybullet, World.set_object_mass; None: the URDF's)
    and ``tension_noise`` (N; SensorParams.tension_noise_std, the tension sensors' white
    noise; None: its default). The controller keeps the URDF's mass either way. A table
    under the object (TASK_TABLE) catches a drop.
    ``size``: the object's dimensions scaled by this (sim/object_scale.py; None: 1), the
    grasp placed on the scaled object, the controller keeps the URDF's size.
    ``grasp_center``: where the object's centre is placed (palm frame, m; None: the
    Simulation's default); the roles twiddle places nearer the palm (twiddle.py); in
    ``task_plant`` so that a host in another process builds the same placement."""
    center = {} if grasp_center is None else {"grasp_center": tuple(float(v) for v in grasp_center)}
    import tempfile

    from dexhand.sim import SensorParams, Simulation

    for name, v in (("mass", mass), ("tension_noise", tension_noise)):
        if v is not None and not (np.isfinite(v) and v >= 0 and (name != "mass" or v > 0)):
            raise ValueError(f"{name} must be a finite number {'> 0' if name == 'mass' else '>= 0'}"
                             f", got {v!r}")
    sensors = None
    if tension_noise is not None:
        sensors = SensorParams(tension_noise_std=float(tension_noise))
    if size is not None and size != 1.0:
        from dexhand.sim.object_scale import scaled_object_urdf

        # the scaled file is read once, by the Simulation's constructor (its object model
        # and pybullet's body), and removed after it
        with tempfile.TemporaryDirectory(prefix="dexhand-size-") as d:
            sim = Simulation(object=scaled_object_urdf(object, float(size), d), seed=seed,
                             sensors=sensors, table=TASK_TABLE, **center)
        sim.object_name = f"{object} x{float(size)!r}"  # the recording's metadata
    else:
        sim = Simulation(object=object, seed=seed, sensors=sensors, table=TASK_TABLE, **center)
    if mass is not None:
        try:
            sim.world.set_object_mass(sim.object_id, float(mass))
        except Exception:
            sim.close()
            raise
        sim.object_mass = float(mass)
    # What a host in another process needs to build the same plant (bus/lcm_host.py).
    sim.task_plant = {"object": object, "seed": seed, "mass": mass,
                      "tension_noise": tension_noise, "size": size, "table": TASK_TABLE,
                      "grasp_center": center.get("grasp_center")}
    return sim


def controller_counters(a: dict, i0: int) -> dict:
    """Slip, fault and timing counters of a recording's controller status; the compute
    percentiles over the ticks from ``i0`` on."""
    compute = a["status_compute_us"][i0:]
    if "host_compute_us_p50" in a:  # an LCM run: the daemon's own step() percentiles
        compute = np.array([a["host_compute_us_p50"], a["host_compute_us_p99"]])
        p50, p99 = float(compute[0]), float(compute[1])
    else:
        p50, p99 = float(np.percentile(compute, 50)), float(np.percentile(compute, 99))
    return dict(
        slip_firings=int(a["status_slip_firings"][-1]), peak_grip_n=float(a["status_grip"].max()),
        safe_ticks=int(a["status_safe_ticks"][-1]),
        rejected_inputs=int(a["status_rejected_inputs"][-1]),
        qp_failures=int(a["status_qp_failures"][-1]),
        compute_us_p50=p50, compute_us_p99=p99)


def grip_panel(ax, a: dict) -> None:
    """The commanded grip against the true mean normal force of the three grasp fingers."""
    ax.plot(a["t"], a["status_grip"], "C3", label="grip")
    ax.plot(a["t"], a["contact_normal_force_true"][:, :3].sum(axis=1) / 3, "k:", lw=1,
            label="true normal force (mean of 3)")
    ax.set_ylabel("N")
    ax.legend(loc="upper right", fontsize=8)


def finish_figure(fig, axes, t_mark: float, title: str, path: Path) -> Path:
    """Mark the phase change on every axis, grid, title, save as PNG and close."""
    import matplotlib.pyplot as plt

    for x in axes:
        x.axvline(t_mark, color="gray", lw=0.8)
        x.grid(alpha=0.3)
    fig.suptitle(title)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path
