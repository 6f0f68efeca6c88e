"""The torque-sensing task (seed 004 sec. 6.2): "While the block is held, an external
torque is applied to the block. The change in finger forces is used to determine whether
the torque is clockwise or counterclockwise, and the relative magnitude of the torque,
increasing or decreasing."

The grasp is hold.py's (GraspTask: grasp reflex, then HOLD). The torque is about the
grasp's axis: palm x, the thumb's contact normal, through the thumb contact (the twiddle's
axis; twiddle.py). Trials follow one another in the same grasp; each draws (from the task's
seed) a sign, a profile and a peak magnitude, and runs

    rest | baseline (no torque) | lead-in | window | release

where an *increasing* trial has no torque during the lead-in and ramps 0 -> peak over the
window, and a *decreasing* one rises to the peak during the lead-in and ramps peak -> 0
over the window; both release to zero after it. The decision uses the baseline and the
window only, identically for both profiles, and only what the controller estimates: the
fingertip forces F = J^-T tau from the tendon tensions (seed 004 sec. 6) and the contact
points from the joint angles (status.contacts[f].force / .point). The moment those
estimated forces put on the object about the axis through the thumb contact,

    M(t) = sum_f ((p_f - p_thumb) x F_f) . x,

balances the external torque once the grasp has settled (quasi-static), so the torque
estimate is tau_hat(t) = -(M(t) - M_baseline): its mean sign over the window says
clockwise (negative about +x) or counterclockwise (positive), and the mean |tau_hat| over
the window's last third against its first third says increasing or decreasing. The
simulator's ground truth (the applied torque) only scores the answers.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

import dexhand
from dexhand.sim import Piecewise

from .registry import PLANT_PARAMS, TaskParam, TaskSpec, common_summary, register_task
from .report import (ControllerCounters, controller_counters, finish_figure, lock_step_config,
                     run_grasp_hold, task_simulation)

AXIS = np.array([1.0, 0.0, 0.0])  # palm x: the thumb's contact normal (twiddle.py's axis)

#: The task's targets. Seed 004 says only that the direction and the trend were told
#: ("the force measurements have been used qualitatively to assess increasing and
#: decreasing contact forces reliably"); "reliably" is read as 90 % of the trials.
TARGET_SIGN_ACCURACY = 0.9
TARGET_TREND_ACCURACY = 0.9

#: Phases of a trial (s).
REST, BASELINE, LEAD_IN, WINDOW, RELEASE = 0.1, 0.15, 0.1, 0.35, 0.05
TRIAL = REST + BASELINE + LEAD_IN + WINDOW + RELEASE


@dataclasses.dataclass
class Trial:
    """One trial: what was applied and what the task told from the finger forces."""

    start: float            # s, start of the baseline
    peak_nm: float          # N m, peak |torque|
    sign: int               # +1: counterclockwise about palm +x, -1 clockwise
    increasing: bool
    sign_est: int = 0
    increasing_est: bool = False
    peak_est_nm: float = 0.0  # max |tau_hat| over the window

    @property
    def window(self) -> tuple[float, float]:
        w0 = self.start + BASELINE + LEAD_IN
        return w0, w0 + WINDOW

    def disturbance(self) -> Piecewise:
        """The torque profile in the palm frame."""
        b = self.start + BASELINE
        w0, w1 = self.window
        if self.increasing:
            times, values = (b, w0, w1, w1 + RELEASE), (0.0, 0.0, 1.0, 0.0)
        else:
            times, values = (b, w0, w1, w1 + RELEASE), (0.0, 1.0, 0.0, 0.0)
        return Piecewise(torque=tuple(self.sign * self.peak_nm * AXIS), frame="palm",
                         times=times, values=values)

    def as_dict(self) -> dict:
        return {"start_s": self.start, "peak_nm": self.peak_nm, "sign": self.sign,
                "profile": "increasing" if self.increasing else "decreasing",
                "sign_est": self.sign_est,
                "profile_est": "increasing" if self.increasing_est else "decreasing",
                "peak_est_nm": self.peak_est_nm}


@dataclasses.dataclass
class TorqueSenseResult(ControllerCounters):
    """What a torque-sensing run measured (SI units; palm frame)."""

    object: str
    seed: int
    trials: list
    torque_range_nm: tuple
    duration: float
    held: bool
    completed: bool              # every trial ran with the object in the grasp
    sign_accuracy: float
    trend_accuracy: float
    magnitude_ratio_median: float  # median over trials of peak |tau_hat| / peak |tau|
    max_force_ratio: float       # max estimated |f_t|/f_n, grasp fingers, during HOLD
    tendon_saturated_ticks: int
    closing_time_s: float
    real_time_factor: float
    missed: list = dataclasses.field(default_factory=list)
    recording: object = dataclasses.field(repr=False, default=None)
    torque_estimate: np.ndarray = dataclasses.field(repr=False, default=None)  # (n,) N m
    t_hold: float = 0.0

    @property
    def ok(self) -> bool:
        return not self.missed

    def as_dict(self) -> dict:
        """The JSON summary (README: dexhand run torque-sense --json)."""
        keys = ("object", "seed", "duration", "held", "completed", "sign_accuracy",
                "trend_accuracy", "magnitude_ratio_median", "max_force_ratio",
                "tendon_saturated_ticks", "closing_time_s", "slip_firings", "peak_grip_n",
                "safe_ticks", "rejected_inputs", "qp_failures", "compute_us_p50", "compute_us_p99")
        d = {"task": "torque-sense", **{k: getattr(self, k) for k in keys}}
        d["tick_compute_us_p99"] = self.compute_us_p99
        d["num_trials"] = len(self.trials)
        d["torque_range_nm"] = list(self.torque_range_nm)
        d["trials"] = [tr.as_dict() for tr in self.trials]
        d["missed"] = list(self.missed)
        return d

    def lines(self) -> list[str]:
        n = len(self.trials)
        lo, hi = self.torque_range_nm
        return [
            f"torque-sense {self.object}: {'HELD' if self.held else 'DROPPED'}; {n} trial(s), "
            f"torque about palm x {1e3 * lo:.0f}-{1e3 * hi:.0f} mN m, random sign and profile "
            f"({self.duration:.1f} s simulated, {self.real_time_factor:.2f}x real time)"
            + ("" if self.completed else ", NOT COMPLETED"),
            f"  from the estimated finger forces: direction (cw/ccw) right in "
            f"{round(self.sign_accuracy * n)}/{n} ({100 * self.sign_accuracy:.0f}%), "
            f"increasing/decreasing right in {round(self.trend_accuracy * n)}/{n} "
            f"({100 * self.trend_accuracy:.0f}%)",
            f"  magnitude read (peak estimate / peak applied): median {self.magnitude_ratio_median:.2f}",
            f"  slip reflex: {self.slip_firings} firing(s), peak grip {self.peak_grip_n:.2f} N; "
            f"max |f_t|/f_n {self.max_force_ratio:.2f}; tendon allocation saturated on "
            f"{self.tendon_saturated_ticks} tick(s)",
            *self.counter_lines(),
            *(f"  MISSED: {m}" for m in self.missed),
        ]


def check_torque_sense_arguments(trials: int, torque_min: float, torque_max: float,
                                 settle: float) -> None:
    """Raise ValueError naming the first bad number (before anything runs)."""
    if int(trials) != trials or not 1 <= trials <= 10000:
        raise ValueError(f"torque-sense: trials must be an integer in [1, 10000], got {trials!r}")
    for name, v in (("torque_min", torque_min), ("torque_max", torque_max), ("settle", settle)):
        if not np.isfinite(v) or v < 0:
            raise ValueError(f"torque-sense: {name} must be a finite number >= 0, got {v!r}")
    if not 0 < torque_min <= torque_max:
        raise ValueError(f"torque-sense: need 0 < torque_min <= torque_max, got "
                         f"{torque_min!r}, {torque_max!r}")
    if torque_max > 1.0:
        raise ValueError(f"torque-sense: torque_max {torque_max!r} N m is beyond any grasp of "
                         f"this hand (its fingers give about 0.05 N m); use N m, not mN m")


def draw_trials(n: int, torque_min: float, torque_max: float, settle: float,
                seed: int) -> list[Trial]:
    """The trial schedule from ``seed``: sign, profile and peak drawn independently."""
    rng = np.random.default_rng([seed, 14])  # its own stream, apart from the sensor noise
    out = []
    for k in range(n):
        sign = int(rng.choice((-1, 1)))
        increasing = bool(rng.integers(2))
        peak = float(rng.uniform(torque_min, torque_max))
        out.append(Trial(start=settle + k * TRIAL + REST, peak_nm=peak, sign=sign,
                         increasing=increasing))
    return out


def moment_about_axis(a: dict, axis=AXIS) -> np.ndarray:
    """(n,) the moment the estimated fingertip forces of the three grasp fingers put on the
    object about ``axis`` through the estimated thumb contact (N m)."""
    p = a["status_contact_point"][:, :3]
    F = a["status_force"][:, :3]
    r = p - p[:, :1]
    return np.einsum("tfi,i->t", np.cross(r, F), np.asarray(axis, dtype=float))


def classify(t: np.ndarray, tau_hat_of, trial: Trial) -> None:
    """Fill trial's estimates from tau_hat over its window (see the module's doc)."""
    w0, w1 = trial.window
    win = (t >= w0) & (t < w1)
    est = tau_hat_of(win)
    trial.sign_est = 1 if est.mean() > 0 else -1
    third = max(1, len(est) // 3)
    mag = trial.sign_est * est
    trial.increasing_est = bool(mag[-third:].mean() > mag[:third].mean())
    trial.peak_est_nm = float(np.abs(est).max())


def run_torque_sense(object: str = "block", trials: int = 10, torque_min: float = 0.005,
                     torque_max: float = 0.02, settle: float = 0.5, seed: int = 0,
                     config: dexhand.ControllerConfig | None = None,
                     plot: str | Path | None = None, progress: bool = False,
                     mass: float | None = None,
                     tension_noise: float | None = None,
                     size: float | None = None) -> TorqueSenseResult:
    """Hold ``object`` and apply ``trials`` external torques about palm x (peak drawn in
    [torque_min, torque_max] N m, random sign and profile), telling each one's direction
    and trend from the estimated finger forces; score them against the applied torque.

    Targets (``result.missed`` names what was not reached): held through all trials,
    sign_accuracy >= TARGET_SIGN_ACCURACY, trend_accuracy >= TARGET_TREND_ACCURACY.
    ``mass``, ``tension_noise``: the plant's object mass (kg) and tension-sensor noise (N)
    instead of the defaults (report.task_simulation); ``size``: the object's dimensions
    scaled by this (None: 1; the controller is not told).
    """
    check_torque_sense_arguments(trials, torque_min, torque_max, settle)
    schedule = draw_trials(int(trials), torque_min, torque_max, settle, seed)
    duration = settle + int(trials) * TRIAL
    sim = task_simulation(object, seed, mass, tension_noise, size)
    try:
        cfg = config if config is not None else lock_step_config(dexhand.ControllerConfig())
        rec, task, wall = run_grasp_hold(sim, cfg, object, [tr.disturbance() for tr in schedule],
                                         duration, progress)
    finally:
        sim.close()
    a = rec.arrays
    t = a["t"]
    t_hold = task.t_hold if task.t_hold is not None else t[-1]
    i0 = min(int(np.searchsorted(t, t_hold)), len(t) - 1)
    M = moment_about_axis(a)
    tau_hat = np.zeros_like(M)
    for tr in schedule:
        base = (t >= tr.start) & (t < tr.start + BASELINE)
        m0 = M[base].mean()
        classify(t, lambda win: -(M[win] - m0), tr)
        w0, w1 = tr.window
        span = (t >= tr.start) & (t < w1 + RELEASE)
        tau_hat[span] = -(M[span] - m0)
    n = len(schedule)
    sign_acc = sum(tr.sign_est == tr.sign for tr in schedule) / n
    trend_acc = sum(tr.increasing_est == tr.increasing for tr in schedule) / n
    mag = float(np.median([tr.peak_est_nm / tr.peak_nm for tr in schedule]))
    p = a["object_position_true"]
    disp = np.linalg.norm(p[i0:] - p[i0], axis=1)
    in_grasp = a["status_num_contacts"] == 3
    held = bool(disp.max() < 0.010 and np.all(in_grasp[-100:]))
    during = (t >= schedule[0].start) & (t < schedule[-1].window[1] + RELEASE)
    completed = bool(task.t_hold is not None and task.t_hold < settle and np.all(in_grasp[during]))
    missed = []
    if not held:
        missed.append(f"held: the object moved {1e3 * disp.max():.1f} mm from the hold pose "
                      f"(target under 10 mm) or left the grasp")
    if not completed:
        missed.append("completed: the grasp reflex ended late or a finger left the object "
                      "during the trials")
    if sign_acc < TARGET_SIGN_ACCURACY:
        missed.append(f"sign_accuracy {sign_acc:.2f} < {TARGET_SIGN_ACCURACY}")
    if trend_acc < TARGET_TREND_ACCURACY:
        missed.append(f"trend_accuracy {trend_acc:.2f} < {TARGET_TREND_ACCURACY}")
    ratio = a["status_slip_ratio"][i0:, :3]
    result = TorqueSenseResult(
        object=object, seed=seed, trials=schedule, torque_range_nm=(torque_min, torque_max),
        duration=duration, held=held, completed=completed, sign_accuracy=sign_acc,
        trend_accuracy=trend_acc, magnitude_ratio_median=mag,
        max_force_ratio=float(ratio.max()),
        tendon_saturated_ticks=int(np.count_nonzero(a["status_allocation_saturated"])),
        closing_time_s=float(t_hold - t[0]), real_time_factor=float(duration / wall),
        **controller_counters(a, i0), missed=missed, recording=rec, torque_estimate=tau_hat,
        t_hold=float(t_hold))
    if plot is not None:
        plot_torque_sense(result, Path(plot))
    return result


def torque_sense_summary(result: TorqueSenseResult, settle: float, mass: float | None = None,
                         tension_noise: float | None = None, size: float | None = None) -> dict:
    """The torque-sensing run as a JSON-able dict (registry.COMMON_KEYS plus its numbers).

    completed: every target met (held, completed, both accuracies); outcome: dropped (not
    held), missed (held, a target missed) or held. Flat (a CSV takes no lists): missed is
    the targets not reached joined by "; ", and the per-trial list is left to as_dict();
    `dexhand run torque-sense --json` writes this dict plus as_dict()'s "trials"."""
    a = result.recording.arrays
    i0 = min(int(np.searchsorted(a["t"], result.t_hold)), len(a["t"]) - 1)
    outcome = "dropped" if not result.held else "held" if result.ok else "missed"
    d = common_summary("torque-sense", result.object, result.seed, result, a, i0, result.ok,
                       outcome)
    lo, hi = result.torque_range_nm
    d.update(num_trials=len(result.trials), torque_min_mnm=1e3 * lo, torque_max_mnm=1e3 * hi,
             settle=settle, duration=result.duration, mass=mass, tension_noise=tension_noise,
             size=size,
             run_completed=result.completed, sign_accuracy=result.sign_accuracy,
             trend_accuracy=result.trend_accuracy,
             magnitude_ratio_median=result.magnitude_ratio_median,
             closing_time_s=result.closing_time_s, missed="; ".join(result.missed))
    return d


def run_torque_sense_summary(object: str = "block", trials: int = 10, torque_min: float = 5.0,
                             torque_max: float = 20.0, settle: float = 0.5, seed: int = 0,
                             mass: float | None = None,
                             tension_noise: float | None = None, size: float | None = None) -> dict:
    """run_torque_sense with these parameters (no plot; torques in mN m, as the
    `dexhand run torque-sense` flags), as torque_sense_summary's dict."""
    return torque_sense_summary(
        run_torque_sense(object=object, trials=trials, torque_min=1e-3 * torque_min,
                         torque_max=1e-3 * torque_max, settle=settle, seed=seed, mass=mass,
                         tension_noise=tension_noise, size=size), settle, mass, tension_noise, size)


register_task(TaskSpec("torque-sense", run_torque_sense_summary, (
    TaskParam("object", "block", str, "--object"),
    TaskParam("trials", 10, int, "--trials", "torque trials in the one grasp"),
    TaskParam("torque_min", 5.0, float, "--torque-min", "mN m, least peak torque"),
    TaskParam("torque_max", 20.0, float, "--torque-max", "mN m, largest peak torque"),
    TaskParam("settle", 0.5, float, "--settle", "s of holding before the first trial"),
    TaskParam("seed", 0, int, "--seed"),
    *PLANT_PARAMS,
), doc="tell an external torque's direction and trend from the finger forces (seed 004 6.2)"))


def plot_torque_sense(result: TorqueSenseResult, path: Path) -> Path:
    """The applied torque about palm x against the estimate from the finger forces, each
    trial's window shaded green (both answers right) or red; the estimated tangential
    forces of index and middle along palm z, which carry the moment."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    a = result.recording.arrays
    t = a["t"]
    fig, ax = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    ax[0].plot(t, 1e3 * a["disturbance_torque"] @ AXIS, "k", lw=1, label="applied (truth)")
    ax[0].plot(t, 1e3 * result.torque_estimate, "C0", lw=1, label="estimated from finger forces")
    for tr in result.trials:
        w0, w1 = tr.window
        right = tr.sign_est == tr.sign and tr.increasing_est == tr.increasing
        ax[0].axvspan(w0, w1, color="g" if right else "r", alpha=0.12)
    ax[0].set_ylabel("torque about palm x (mN m)")
    ax[0].legend(loc="upper right", fontsize=8)
    names = ["thumb", "index", "middle"]
    for f in range(3):
        ax[1].plot(t, a["status_force"][:, f, 2], label=f"{names[f]} F_z (est.)")
    ax[1].set_ylabel("N")
    ax[1].legend(loc="upper right", fontsize=8)
    ax[1].set_xlabel("time (s)")
    n = len(result.trials)
    title = (f"torque-sense {result.object}: sign {round(result.sign_accuracy * n)}/{n}, "
             f"trend {round(result.trend_accuracy * n)}/{n}")
    return finish_figure(fig, ax, result.t_hold, title, path)
