"""The README demo: seed 004's experiments on dexhand-daemon over LCM (issue 14).

Each task runs from its own task script (dexhand.tasks: the one `dexhand run <task>` runs
in-process) on the LCM host (dexhand.bus.lcm_host): dexhand-daemon and `dexhand sim --lcm`
as separate processes on loopback (ttl=0), in real time. In order:

0. the grasp reflex from an open hand (sec. 6.1): the fingers open around the block, the
   simulator's placer holding it (dexhand/sim/placer.py), the thumb closing until its
   normal force passes the threshold; the daemon goes to HOLD and the placer lets go;
1. the stepped pinch (seed 004 sec. 4 and 6.1: "down approximately 1 cm at a time, and
   return"): levels 10, 20, 30, 20, 10, 0 mm toward the palm;
2. the slip reflex with a pull (fig. 5): a 3 N tangential ramp; the reflex raises the grip
   when |f_t|/f_n passes 0.35;
3. the 60 deg twiddle (sec. 5): the block turned +-30 deg about the thumb's contact normal
   with explicit roles (thumb fulcrum, index mover, middle follower; tasks/twiddle_roles.py).

A task that misses one of its targets prints `MISSED:` lines, as `dexhand run` does, and
the demo exits 1.

Each prints its summary (the same lines as `dexhand run <task>`), where the wall time went
(the daemon's and the simulator's start, the run's real-time factor) and writes its plot
into --out. A task added to DEMO_TASKS with an LCM plan runs here too.

    from dexhand.bus.demo import run_demo
    run_demo(out_dir="out/demo")

`python -m dexhand.bus.demo --help` (or `dexhand demo`) runs it from the command line.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from pathlib import Path


# Each returns (result, plot, summary): the task run without its plot, the call that
# writes the plot, which run_demo makes in a worker thread while the next task runs (the
# plots cost 2-6 s of wall each, matplotlib's import included, against 4-12 s for a run;
# measured), and the task's summary dict (what `dexhand run <task> --json` writes): its
# "completed" and "missed" are the verdict, the same one `dexhand run` gives.
def _pinch(out_dir: Path, seed: int, twiddle_angle: float):
    from dexhand.tasks.pinch import PINCH_DIRECTION, pinch_summary, plot_pinch, run_pinch

    r = run_pinch(steps=PINCH_STEPS, step_time=1.0, step_dwell=0.5, seed=seed)
    return (r, lambda: plot_pinch(r, out_dir / "pinch.png", PINCH_DIRECTION),
            pinch_summary(r, seed))


def _slip(out_dir: Path, seed: int, twiddle_angle: float):
    from dexhand.tasks.slip import plot_slip, run_slip, slip_summary

    r = run_slip(force=3.0, seed=seed)
    return r, lambda: plot_slip(r, out_dir / "slip.png"), slip_summary(r)


def _grasp(out_dir: Path, seed: int, twiddle_angle: float):
    import dexhand
    from dexhand.tasks.grasp_reflex import grasp_summary, plot_grasp, run_grasp

    r = run_grasp(seed=seed)
    cfg = dexhand.ControllerConfig()
    cfg.close_threshold = r.threshold_n  # what the plot reads of the run's config
    return r, lambda: plot_grasp(r, out_dir / "grasp.png", cfg), grasp_summary(r, seed)


def _twiddle(out_dir: Path, seed: int, twiddle_angle: float):
    from dexhand.tasks.twiddle import plot_twiddle, run_twiddle, twiddle_summary

    # The explicit roles (seed 004 sec. 5) at the goal's period: at 4 s a cycle the +-30 deg
    # swing misses the 1 deg RMS (1.34 deg in-process, seed 0) and the 2 deg estimate
    # (2.90 deg); at 8 s it meets both (0.71 / 0.40 deg; tests/python/test_tasks_twiddle_roles.py)
    r = run_twiddle(angle=twiddle_angle, period=TWIDDLE_PERIOD_S, seed=seed, roles=True)
    return r, lambda: plot_twiddle(r, out_dir / "twiddle.png"), twiddle_summary(r, seed)


#: seed 004 sec. 4 and 6.1: "down approximately 1 cm at a time, and return" (m, palm -z)
PINCH_STEPS = (0.01, 0.02, 0.03, 0.02, 0.01, 0.0)
#: one +-twiddle_angle cycle of the roles twiddle (s); the goal tests' period
TWIDDLE_PERIOD_S = 8.0


#: (name, what it shows, run(out_dir, seed, twiddle_angle) -> (a task result with lines()
#: and held, a call that writes its plot <out_dir>/<name>.png, the task's summary dict with
#: completed and missed)). A task whose controller plan goes through tasks/host.py runs
#: here by adding it.
DEMO_TASKS = [
    ("grasp", "grasp reflex from an open hand: the placer lets go at HOLD", _grasp),
    ("pinch", "stepped pinch 10-20-30-20-10-0 mm toward the palm", _pinch),
    ("slip", "slip reflex under a 3 N tangential pull", _slip),
    ("twiddle", "60 deg twiddle (+-30) with explicit roles: thumb fulcrum, index mover, "
                "middle follower", _twiddle),
]


@dataclasses.dataclass(frozen=True)
class DemoOutcome:
    """One demo task: its result (the task's own result type, with lines() and held) and
    whether it met every target (its summary's completed)."""

    result: object
    completed: bool

    @property
    def held(self) -> bool:
        return bool(self.result.held)


def run_demo(*, url: str | None = None, out_dir: str | Path = "out/demo", seed: int = 0,
             twiddle_angle: float = 30.0, only: list[str] | None = None, out=None) -> dict:
    """Run DEMO_TASKS (or ``only`` those) on the LCM host; returns {name: DemoOutcome}."""
    out = out if out is not None else sys.stdout  # at call time: tests swap sys.stdout
    from dexhand.bus.lcm_host import LcmHost
    from dexhand.bus.udpm import check_url
    from dexhand.tasks.host import using_host

    url = check_url(url or "udpm://239.255.76.67:7671?ttl=0")  # before anything starts
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    say = lambda *a: print("[dexhand demo]", *a, file=out, flush=True)  # noqa: E731
    tasks = [t for t in DEMO_TASKS if only is None or t[0] in only]
    say(f"seed 004's experiments on dexhand-daemon + `dexhand sim --lcm` over {url} (real time): "
        + ", ".join(t[0] for t in tasks))
    results, completed = {}, {}
    wall0 = time.perf_counter()
    # keep_spare: each task's simulator process has done its imports while the task before
    # it was scored (LcmHost; measured in the issue-14 note: the simulator's first state
    # after its start, per task)
    host = LcmHost(url, out=None, keep_spare=True)
    # One worker writes the plots, in order, while the next task runs; it imports
    # matplotlib first, during the first run. The main thread does not touch matplotlib.
    from concurrent.futures import ThreadPoolExecutor

    plots = ThreadPoolExecutor(max_workers=1, thread_name_prefix="demo-plots")
    plots.submit(_import_pyplot)
    written = []
    with host, using_host(host):  # host.close() stops the last spare
        for name, what, fn in tasks:
            say(f"--- {name}: {what}")
            wall = time.perf_counter()
            r, plot, summary = fn(out_dir, seed, twiddle_angle)
            written.append((name, plots.submit(plot)))
            results[name] = r
            completed[name] = bool(summary["completed"])
            for line in r.lines():
                print(line, file=out)
            for m in filter(None, summary["missed"].split("; ")):
                print(f"  MISSED: {m}", file=out)
            print(f"  plot: {out_dir / (name + '.png')} (written in the background)  "
                  f"({time.perf_counter() - wall:.0f} s wall)", file=out, flush=True)
            run = host.last_run
            if run is not None and run.stats is not None:
                s = run.stats
                print(f"  daemon: {s.ticks} ticks, compute p50 {s.compute_p50_us:.0f} us p99 "
                      f"{s.compute_p99_us:.0f} us, {s.late_ticks} late, {s.host_stalls} host "
                      f"stalls, {s.rejected_inputs} rejected inputs; acknowledged: "
                      + ", ".join(f"{w} in {1e3 * d:.0f} ms" for w, _, d in run.acks), file=out)
                print(f"  {run.wall_line()}", file=out)
    wait = time.perf_counter()
    plots.shutdown(wait=True)
    for name, f in written:
        f.result()  # a plot that failed raises here, naming its error
    say(f"plots written ({time.perf_counter() - wait:.1f} s waited for the last): "
        + ", ".join(str(out_dir / (n + ".png")) for n, _ in written))
    def verdict(n: str) -> str:
        if not results[n].held:
            return "NOT held"
        return "held, targets met" if completed[n] else "held, a target MISSED"

    say(f"done in {time.perf_counter() - wall0:.0f} s: " + ", ".join(f"{n} {verdict(n)}"
                                                                     for n in results))
    return {n: DemoOutcome(r, completed[n]) for n, r in results.items()}


def _import_pyplot() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot  # noqa: F401


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--url", default=None, help="LCM URL with ttl=0 (default port 7671)")
    p.add_argument("--out", default="out/demo", help="folder for the plots (default out/demo)")
    p.add_argument("--seed", type=int, default=0, help="simulator seed (default 0)")
    p.add_argument("--twiddle-angle", type=float, default=30.0,
                   help="twiddle amplitude, deg (default 30: seed 004's 60 deg swing)")
    p.add_argument("--only", default="", help="comma-separated subset of: "
                   + ", ".join(t[0] for t in DEMO_TASKS))


def cli_main(args: argparse.Namespace) -> int:
    """`dexhand demo`: the seed 004 set over LCM; 0 when every task met its targets (held
    and the task's own tolerances, as `dexhand run` judges them), else 1."""
    import math

    names = [t[0] for t in DEMO_TASKS]
    only = [x.strip() for x in args.only.split(",") if x.strip()] or None
    for x in only or []:
        if x not in names:
            raise ValueError(f"--only {x!r}: expected some of {', '.join(names)}")
    if not (math.isfinite(args.twiddle_angle) and 0 < args.twiddle_angle <= 90):
        raise ValueError(f"--twiddle-angle must be in (0, 90] deg, got {args.twiddle_angle}")
    if args.seed < 0:
        raise ValueError(f"--seed must be >= 0, got {args.seed}")
    results = run_demo(url=args.url, out_dir=args.out, seed=args.seed,
                       twiddle_angle=args.twiddle_angle, only=only)
    return 0 if all(o.held and o.completed for o in results.values()) else 1


if __name__ == "__main__":
    ap = argparse.ArgumentParser(prog="python -m dexhand.bus.demo", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    add_arguments(ap)
    sys.exit(cli_main(ap.parse_args()))
