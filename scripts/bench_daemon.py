#!/usr/bin/env python3
"""Benchmark dexhand-daemon against `dexhand sim --lcm` on loopback (udpm, ttl=0).

For each load case (the other core idle; the other core loaded by a busy process) it
runs, at the same time:
  - dexhand-daemon and the simulator, the block grasped (CLOSE -> HOLD) for --duration s;
  - the logger (dexhand.bus.logger, 4 MiB buffer, SCHED_FIFO 70 via chrt when allowed) recording every channel;
  - dexhand-loop-baseline: a bare clock_nanosleep loop at the same rate and priority.
and reports: round trip HAND_STATE -> HAND_COMMAND at the logger (p50/p99/p99.9), dropped
messages (states the sim sent that the daemon did not receive, commands the daemon sent
that the sim did not receive), late ticks (woke > 1 period late) and the ratio to the bare
loop's, wake-up latency, compute time, overruns.

Usage: .venv/bin/python scripts/bench_daemon.py [--duration 60] [--rate 1000] [--json OUT]
Run it with nothing else running (no build): it measures the host.
"""

from __future__ import annotations

import argparse
import json
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def run_case(name: str, duration: float, rate: float, loaded: bool, port: int, tmp: Path) -> dict:
    from dexhand.bus import logs, procs
    from dexhand.bus.task_client import TaskClient

    url = f"udpm://239.255.76.67:{port}?ttl=0"
    log_path = tmp / f"{name}.lcmlog"
    burner = None
    if loaded:
        burner = subprocess.Popen([sys.executable, "-c", "while True: pass"])
    logger = procs.start_logger(url, log_path, rt_priority=70)
    daemon = procs.start_daemon(url, rate=rate, log=tmp / f"{name}_daemon.log")
    tc = TaskClient(url)
    sim = base = None
    try:
        if not tc.wait_stats(lambda s: True, 15):
            raise RuntimeError(f"{name}: the daemon did not start: " +
                               (tmp / f"{name}_daemon.log").read_text())
        tc.mode("CLOSE")
        sim = procs.start_sim(url, log=tmp / f"{name}_sim.log")
        if not tc.wait_status(lambda s: s.mode == 2, 60):
            raise RuntimeError(f"{name}: no HOLD within 60 s")
        tc.mode("HOLD")
        base_bin = procs.daemon_path().parent / "dexhand-loop-baseline"
        if not base_bin.exists():
            base_bin = ROOT / "build" / "cpp" / "apps" / "dexhand-loop-baseline"
        # The measured window starts now: the baseline runs alongside for the same time.
        t0 = time.time()
        base = subprocess.Popen([str(base_bin), "--rate", str(rate), "--duration", str(duration)],
                                stdout=subprocess.PIPE, text=True)
        out, _ = base.communicate(timeout=duration + 30)
        baseline = json.loads(out)
        t1 = time.time()
        held = tc.status.mode == 2 and sum(c.in_contact for c in tc.status.contacts) >= 3
    finally:
        tc.close()
        procs.stop_session(sim, daemon, logger=logger)
        if burner:
            burner.kill()
            burner.wait()
    sim_text = (tmp / f"{name}_sim.log").read_text()
    d_text = (tmp / f"{name}_daemon.log").read_text()
    m = re.findall(r"(\d+) states sent, (\d+) commands received", sim_text)
    sim_sent, sim_recv = (int(m[-1][0]), int(m[-1][1])) if m else (0, 0)
    m = re.search(r"inputs: (\d+) states", d_text)
    daemon_states = int(m.group(1)) if m else 0
    m = re.search(r"state age at step p50 ([\d.]+) us, p99 ([\d.]+) us.*publish delay p50 ([\d.]+) us, "
                  r"p99 ([\d.]+) us", d_text)
    inside = ({"state_age_p50_us": float(m.group(1)), "state_age_p99_us": float(m.group(2)),
               "publish_delay_p50_us": float(m.group(3)), "publish_delay_p99_us": float(m.group(4))}
              if m else {})

    m = re.search(r"state arrival after the deadline p1 (-?[\d.]+) us, p50 (-?[\d.]+) us, p99 (-?[\d.]+) us"
                  r".*?; (\d+) phase acquisitions; ([\d.]+) spin polls per tick; realtime missing (\d+)", d_text)
    if m:
        inside.update({"arrival_p1_us": float(m.group(1)), "arrival_p50_us": float(m.group(2)),
                       "arrival_p99_us": float(m.group(3)), "phase_acquisitions": int(m.group(4)),
                       "spin_polls_per_tick": float(m.group(5)), "realtime_missing": int(m.group(6))})
    log = logs.read_log(log_path)
    # HAND_COMMAND seq counts every command the daemon published (the last is its exit's).
    daemon_commands = log["HAND_COMMAND"][-1][1].seq if log.get("HAND_COMMAND") else 0
    # The measured window only (the baseline's).
    win = {ch: [(u, msg) for u, msg in v if t0 * 1e6 <= u <= t1 * 1e6]
           for ch, v in log.items() if ch != "bad"}
    res = logs.analyse(win)
    stats = [s for u, s in log["CONTROLLER_STATS"]]
    first = next(s for u, s in log["CONTROLLER_STATS"] if u >= t0 * 1e6)
    last = [s for u, s in log["CONTROLLER_STATS"] if u <= t1 * 1e6][-1]
    final = stats[-1]
    ticks = last.ticks - first.ticks
    late = last.late_ticks - first.late_ticks
    r = {
        "case": name,
        "window_s": round(t1 - t0, 2),
        "held": bool(held),
        "round_trip_us": {k: round(res.get(f"rtt_{k}_us", float("nan")), 1) for k in ("p50", "p99", "p999")},
        "states_in_window": res["states"],
        "unanswered_in_window": res["unanswered"],
        "skipped_states_in_window": last.skipped_states - first.skipped_states,
        "dropped": {
            "states_sent_by_sim": sim_sent, "states_received_by_daemon": daemon_states,
            "states_lost": sim_sent - daemon_states,
            "commands_sent_by_daemon": daemon_commands, "commands_received_by_sim": sim_recv,
            # Commands the logger saw while the sim still sent states, minus what the sim got
            # (approximate at the edges: a few commands cross its stop).
            "commands_lost_approx": max(0, sum(1 for u, _ in log.get("HAND_COMMAND", [])
                                               if log["HAND_STATE"][0][0] <= u <= log["HAND_STATE"][-1][0])
                                        - sim_recv),
            "command_seq_gaps_at_logger": res["command_seq_gaps"],
        },
        "daemon": {
            "ticks": ticks, "late_ticks": late, "late_rate": late / max(1, ticks),
            "overruns": last.overruns - first.overruns,
            "host_stalls": last.host_stalls - first.host_stalls,
            "wakeup_us_run": {"p50": final.wakeup_p50_us, "p99": final.wakeup_p99_us,
                              "max": final.wakeup_max_us},
            "compute_us_run": {"p50": final.compute_p50_us, "p99": final.compute_p99_us,
                               "max": final.compute_max_us},
            **inside,
        },
        "baseline": {**baseline, "late_rate": baseline["late"] / max(1, baseline["ticks"])},
    }
    b = r["baseline"]["late_rate"]
    r["late_ratio_to_baseline"] = (r["daemon"]["late_rate"] / b) if b > 0 else (
        0.0 if r["daemon"]["late_rate"] == 0 else float("inf"))
    return r


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--duration", type=float, default=60.0, help="measured seconds per case (default 60)")
    p.add_argument("--rate", type=float, default=1000.0, help="loop rate (Hz, default 1000)")
    p.add_argument("--cases", default="idle,loaded", help="comma list of idle, loaded")
    p.add_argument("--json", default=None, help="also write the results here")
    args = p.parse_args(argv)
    if not args.duration > 0:
        p.error("--duration must be > 0")
    results = []
    with tempfile.TemporaryDirectory(prefix="bench_daemon_") as tmpd:
        tmp = Path(tmpd)
        for i, case in enumerate(c.strip() for c in args.cases.split(",")):
            if case not in ("idle", "loaded"):
                p.error(f"unknown case {case!r}")
            print(f"[bench] {case}: daemon + sim, {args.duration:.0f} s at {args.rate:.0f} Hz ...",
                  file=sys.stderr, flush=True)
            r = run_case(case, args.duration, args.rate, case == "loaded", 7760 + i, tmp)
            results.append(r)
            d, b = r["daemon"], r["baseline"]
            print(f"[bench] {case}: round trip p50 {r['round_trip_us']['p50']} us, p99 "
                  f"{r['round_trip_us']['p99']} us, p99.9 {r['round_trip_us']['p999']} us; "
                  f"states lost {r['dropped']['states_lost']}, command seq gaps "
                  f"{r['dropped']['command_seq_gaps_at_logger']}, commands lost ~{r['dropped']['commands_lost_approx']}; late ticks {d['late_ticks']}/"
                  f"{d['ticks']} ({100 * d['late_rate']:.2f} %) vs bare loop {b['late']}/{b['ticks']} "
                  f"({100 * b['late_rate']:.2f} %): ratio {r['late_ratio_to_baseline']:.2f}; "
                  f"overruns {d['overruns']}; wake-up p50/p99/max {d['wakeup_us_run']['p50']:.0f}/"
                  f"{d['wakeup_us_run']['p99']:.0f}/{d['wakeup_us_run']['max']:.0f} us (bare "
                  f"{b['wakeup_p50_us']:.0f}/{b['wakeup_p99_us']:.0f}/{b['wakeup_max_us']:.0f}); "
                  f"compute p50/p99 {d['compute_us_run']['p50']:.0f}/{d['compute_us_run']['p99']:.0f} us; "
                  f"state age p50/p99 {d.get('state_age_p50_us', 0):.0f}/{d.get('state_age_p99_us', 0):.0f} us, "
                  f"publish delay p50/p99 {d.get('publish_delay_p50_us', 0):.0f}/"
                  f"{d.get('publish_delay_p99_us', 0):.0f} us; held {r['held']}", flush=True)
    print(json.dumps(results, indent=1))
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
