"""The tasks of ``dexhand run`` as machine-readable runs: one summary dict per run, and a
registry that ``dexhand sweep`` reads (a new task plugs in by calling register_task).

Each task registers a TaskSpec: its name, its parameters (name, default, type, the
``dexhand run`` flag) and a function ``summary(**params) -> dict`` that runs it lock-step
and returns a JSON-able dict. The dict carries at least the COMMON_KEYS; the keys in
TIMING_KEYS are wall-clock measurements (the controller's step() compute time, the run's
real-time factor): they differ between two runs of the same seed, and everything else
is the same bit for bit (tests/python/test_sweep.py checks it).
"""

from __future__ import annotations

import dataclasses
import math
import shlex
from collections.abc import Callable

import numpy as np

#: Every task's summary has these (outcome: "held", "slid", "missed" or "dropped").
COMMON_KEYS = ("task", "object", "seed", "held", "completed", "outcome", "max_force_ratio",
               "qp_failures", "tendon_saturated_ticks", "safe_ticks", "rejected_inputs",
               "slip_firings", "peak_grip_n")
#: Wall-clock keys: measured, not deterministic; left out when runs are compared.
TIMING_KEYS = ("tick_compute_us_p50", "tick_compute_us_p99", "real_time_factor")


@dataclasses.dataclass(frozen=True)
class TaskParam:
    """One parameter of a task: its keyword in the summary function, default, type, and
    the ``dexhand run`` flag that sets it (None: not settable from the command line)."""

    name: str
    default: object
    type: type
    flag: str | None
    help: str = ""
    #: other names a sweep may give it (``--vary noise.tension=...`` for tension_noise)
    aliases: tuple = ()


@dataclasses.dataclass(frozen=True)
class TaskSpec:
    """A task that ``dexhand sweep`` can run: ``summary(**params)`` returns its dict."""

    name: str
    summary: Callable[..., dict]
    params: tuple[TaskParam, ...]
    doc: str = ""

    def param(self, name: str) -> TaskParam:
        for p in self.params:
            if p.name == name or name in p.aliases:
                return p
        raise ValueError(f"task {self.name!r} has no parameter {name!r}; it has: "
                         f"{', '.join(p.name for p in self.params)}")

    def defaults(self) -> dict:
        return {p.name: p.default for p in self.params}

    def command(self, params: dict, json_path: str | None = None) -> str:
        """The ``dexhand run`` command that reruns these parameters (floats written with
        repr, which reads back to the same double). A bool parameter's flag is a switch,
        written when the value differs from the default (``--no-reflex`` for reflex=False)."""
        words = ["dexhand", "run", self.name]
        for p in self.params:
            v = params.get(p.name, p.default)
            if p.flag is None:
                if v != p.default:
                    raise ValueError(f"{self.name}: parameter {p.name} has no dexhand run flag")
                continue
            if v is None:
                continue
            if p.type is bool:
                if bool(v) != bool(p.default):
                    words.append(p.flag)
                continue
            text = repr(float(v)) if p.type is float else str(v)
            # "--direction=-1,0,0": argparse would read a word starting "-" as an option
            words += [f"{p.flag}={text}"] if text.startswith("-") and p.type is str else [p.flag, text]
        words += ["--plot", ""]
        if json_path is not None:
            words += ["--json", json_path]
        return shlex.join(words)


#: The plant parameters a task run through report.task_simulation takes (hold, slip,
#: torque-sense, pinch, twiddle): the object's simulated mass and size and the tension
#: sensors' noise; the controller is told none of them (an unknown payload and size).
PLANT_PARAMS = (
    TaskParam("mass", None, float, "--mass", "object mass, kg (None: the URDF's)"),
    TaskParam("tension_noise", None, float, "--tension-noise",
              "tension sensor noise std, N (None: 0.03)", aliases=("noise.tension",)),
    TaskParam("size", None, float, "--size", "object dimensions scaled by this (None: 1)"),
)

TASKS: dict[str, TaskSpec] = {}


def register_task(spec: TaskSpec) -> TaskSpec:
    """Make a task known to ``dexhand sweep`` (its module calls this at import)."""
    TASKS[spec.name] = spec
    return spec


def get_task(name: str) -> TaskSpec:
    import dexhand.tasks  # noqa: F401  (the bundled tasks register on import)

    if name not in TASKS:
        raise ValueError(f"unknown task {name!r}; known: {', '.join(sorted(TASKS))}")
    return TASKS[name]


def common_summary(task: str, object: str, seed: int, result, a: dict, i0: int,
                   completed: bool, outcome: str) -> dict:
    """The COMMON_KEYS and TIMING_KEYS of a run from its result (ControllerCounters) and
    recording arrays ``a``; ``i0``: the tick from which the task's phase of interest runs
    (HOLD for the hold, MANIPULATE for pinch and twiddle)."""
    slip = a["status_slip_ratio"][i0:, :3]
    finite = slip[np.isfinite(slip)]
    return dict(
        task=task, object=object, seed=int(seed), held=bool(result.held),
        completed=bool(completed), outcome=outcome,
        # estimated |f_t| / f_n of the three grasp fingers, max over the phase
        max_force_ratio=float(finite.max()) if finite.size else math.nan,
        qp_failures=int(result.qp_failures),
        tendon_saturated_ticks=int(np.count_nonzero(a["status_allocation_saturated"])),
        safe_ticks=int(result.safe_ticks), rejected_inputs=int(result.rejected_inputs),
        slip_firings=int(result.slip_firings), peak_grip_n=float(result.peak_grip_n),
        tick_compute_us_p50=float(result.compute_us_p50),
        tick_compute_us_p99=float(result.compute_us_p99),
        real_time_factor=float(result.real_time_factor))


def without_timing(d: dict) -> dict:
    """The summary without its wall-clock keys (what two runs of one seed share)."""
    return {k: v for k, v in d.items() if k not in TIMING_KEYS}


def controller_free_summary(task: str, object: str, seed: int, held: bool, ok: bool,
                            max_force_ratio: float, peak_grip_n: float,
                            real_time_factor: float, rejected_inputs: int = 0) -> dict:
    """The COMMON_KEYS and TIMING_KEYS of a task that runs its own control law instead of
    a GraspController (envelop and two-objects on their "torque" plants; issue 17): the
    controller's counters are 0, its step() timing NaN (on their "tendon" plants the tasks
    put their GraspController's counters and timing over these). completed: every target
    met; outcome: held (completed), dropped (not held) or missed (held, a target missed)."""
    return dict(task=task, object=object, seed=int(seed), held=bool(held), completed=bool(ok),
                outcome="held" if ok else ("dropped" if not held else "missed"),
                max_force_ratio=float(max_force_ratio), qp_failures=0,
                tendon_saturated_ticks=0, safe_ticks=0, rejected_inputs=int(rejected_inputs),
                slip_firings=0, peak_grip_n=float(peak_grip_n), tick_compute_us_p50=math.nan,
                tick_compute_us_p99=math.nan, real_time_factor=float(real_time_factor))
