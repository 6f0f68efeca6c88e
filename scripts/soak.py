#!/usr/bin/env python3
"""Soak: dexhand-daemon and `dexhand sim --lcm` holding the block for --duration seconds
(issue 12's long-run goal), optionally with a core loaded (--load N busy processes) and a
hostile udpm flood alongside (--hostile-rate HZ of scripts/hostile_udpm.py --kind mixed).

It closes the hand (CLOSE, then the daemon's own CLOSE -> HOLD), then watches: the block's
position (OBJECT_STATE) against where it was when HOLD began, the daemon's mode
(GRASP_STATUS), the watchdog state (CONTROLLER_STATS), and the RSS of the daemon and the
simulator every 10 s. At the end it stops both by pid and reads their summaries (watchdog
trips and ride-throughs, the simulator's recording bookkeeping max, its command-watchdog
fall-backs).

Usage: .venv/bin/python scripts/soak.py --duration 3600 --load 1 [--hostile [--hostile-rate HZ]]
       [--sim-priority P] [--out soak.json]
Everything goes to loopback multicast with ttl=0, on a port of its own; bounded in time.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np


def rss_mb(pid: int) -> float:
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return float("nan")


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--duration", type=float, default=600.0, help="seconds of HOLD (max 7200)")
    p.add_argument("--load", type=int, default=0, help="busy-loop processes alongside")
    p.add_argument("--hostile", action="store_true", help="a hostile flood alongside")
    p.add_argument("--hostile-rate", type=float, default=0.0,
                   help="hostile packets per second (0: as fast as this machine sends)")
    p.add_argument("--hostile-count", type=int, default=100_000)
    p.add_argument("--hostile-kind", default="mixed", choices=("mixed", "claim", "unterminated"),
                   help="what scripts/hostile_udpm.py sends (default mixed)")
    p.add_argument("--sim-priority", type=int, default=0, metavar="P",
                   help="run the simulator under SCHED_FIFO priority P (chrt; 0: normal "
                        "scheduling); refused if the machine does not allow it")
    p.add_argument("--logger", action="store_true",
                   help="run the project's logger (dexhand.bus.logger) on the URL too, so a "
                        "hostile flood meets it; its exit code and the log's size are reported "
                        "and the log is deleted")
    p.add_argument("--out", default=None, help="write the result as JSON here")
    args = p.parse_args(argv)
    if not 0 < args.duration <= 7200:
        raise SystemExit("--duration must be in (0, 7200] s")
    from dexhand.bus import procs
    from dexhand.bus.task_client import TaskClient
    from dexhand.bus.udpm import Bus
    from dexhand_lcm import grasp_status_t, object_state_t

    port = 30000 + os.getpid() % 20000
    url = f"udpm://239.255.76.67:{port}?ttl=0"
    tmp = Path(tempfile.mkdtemp(prefix="dexhand_soak_"))
    say = lambda *a: print("[soak]", *a, file=sys.stderr, flush=True)  # noqa: E731
    # SIGTERM, and SIGINT even when started in the background (where the shell ignores it),
    # end the soak through the finally below: its daemon, simulator and busy loops stop
    # with it instead of running on as orphans.
    def stop(signum, _frame):
        raise SystemExit(f"[soak] stopped by signal {signum}")
    signal.signal(signal.SIGTERM, stop)
    signal.signal(signal.SIGINT, stop)
    loads = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(args.load)]
    daemon = procs.start_daemon(url, log=tmp / "daemon.log")
    sim_log = tmp / "sim.log"
    sim = hostile = logger = None
    if args.logger:
        logger = procs.start_logger(url, tmp / "run.lcmlog")
    tc = TaskClient(url)
    bus = Bus(url)
    pos: list = []
    bus.subscribe("OBJECT_STATE", lambda c, d: pos.append(object_state_t.decode(d).position))
    # GRASP_STATUS between samples, so that a drop between two 10 s samples is placed:
    # per window the fewest grasp fingers in contact, each finger's largest slip ratio
    # and the slip/QP/SAFE/saturation counters at its end
    win: dict = {}

    def on_status(_c, d):
        m = grasp_status_t.decode(d)
        win["min_grasp_contacts"] = min(win.get("min_grasp_contacts", 99), m.num_grasp_contacts)
        slip = win.setdefault("slip_max", [0.0] * 4)
        for c in m.contacts[:4]:
            if c.in_contact and 0 <= c.finger < 4:
                slip[c.finger] = max(slip[c.finger], round(float(c.slip_ratio), 3))
        win["grip_min"] = min(win.get("grip_min", 1e9), round(m.grip_force, 3))
        win["counters"] = (m.slip_firings, m.qp_failures, m.safe_ticks, m.rejected_inputs,
                           m.saturated_ticks)
    bus.subscribe("GRASP_STATUS", on_status)
    result: dict = {"url": url, "duration_s": args.duration, "load": args.load,
                    "hostile_rate": args.hostile_rate, "tmp": str(tmp)}
    try:
        if not tc.wait_stats(lambda s: True, 30):
            raise RuntimeError("the daemon did not start: " + (tmp / "daemon.log").read_text())
        tc.mode("CLOSE")
        sim = procs.start_sim(url, log=sim_log)
        if args.sim_priority > 0:
            # every thread of the simulator (-a); the sim started at normal priority for
            # the import and setup, which is not paced
            r = subprocess.run(["chrt", "-a", "-f", "-p", str(args.sim_priority), str(sim.pid)],
                               capture_output=True, text=True)
            if r.returncode != 0:
                raise RuntimeError(f"--sim-priority {args.sim_priority}: chrt: {r.stderr.strip()}")
            result["sim_priority"] = args.sim_priority
        if not tc.wait_status(lambda s: s.mode == 2, 120):
            raise RuntimeError("no HOLD: " + (tmp / "daemon.log").read_text())
        tc.mode("HOLD")
        say(f"holding; daemon {daemon.pid}, sim {sim.pid}, {args.duration:.0f} s, tmp {tmp}")
        while bus.handle_timeout(10) or len(pos) < 50:
            pass
        p0 = np.array(pos[-1])
        pos.clear()
        if args.hostile:
            hostile = subprocess.Popen([sys.executable, str(Path(__file__).with_name("hostile_udpm.py")),
                                        "--url", url, "--kind", args.hostile_kind, "--rate", str(args.hostile_rate),
                                        "--count", str(args.hostile_count),
                                        "--max-seconds", str(args.duration)],
                                       stdout=subprocess.PIPE, text=True)
        win.clear()  # the windows begin with the soak, not with the close
        t0 = time.monotonic()
        rss0 = rss_mb(daemon.pid)
        samples, not_hold, stale, riding = [], 0, 0, 0
        last_pos = None
        max_err = 0.0
        next_sample = t0
        while time.monotonic() - t0 < args.duration:
            if daemon.poll() is not None or sim.poll() is not None:
                raise RuntimeError(f"a process ended: daemon {daemon.poll()}, sim {sim.poll()}")
            bus.handle_timeout(20)
            if pos:
                last_pos = pos[-1]
                e = float(np.linalg.norm(np.array(pos[-1]) - p0))
                max_err = max(max_err, e)
                win["err_max"] = max(win.get("err_max", 0.0), round(e, 5))
                pos.clear()
            if time.monotonic() >= next_sample:
                next_sample += 10.0
                st, stats = tc.status, tc.stats
                not_hold += int(st is None or st.mode != 2)
                # WATCHDOG_RIDING_THROUGH (3): a late state, the last command held; not stale
                riding += int(stats is not None and stats.watchdog_state == 3)
                stale += int(stats is None or stats.watchdog_state not in (0, 3))
                # (s, daemon RSS MB, sim RSS MB, the block's error now (m), 1-min load average,
                err_now = float(np.linalg.norm(np.array(last_pos) - p0)) if last_pos is not None else float("nan")
                # ... then the daemon's counts so far: watchdog trips, ride-throughs, states
                # refused out of range, inputs refused by the controller (when a step happened)
                counts = ((stats.watchdog_trips, stats.ride_throughs, stats.rejected_out_of_range,
                           stats.rejected_by_controller) if stats is not None else (None,) * 4)
                # ... and last the GRASP_STATUS window since the sample before (on_status)
                samples.append((round(time.monotonic() - t0, 1), rss_mb(daemon.pid), rss_mb(sim.pid),
                                round(err_now, 5), os.getloadavg()[0], *counts, dict(win)))
                win.clear()
        result["daemon_rss_mb_before_hostile"] = rss0
        result["daemon_rss_mb_max"] = max(x[1] for x in samples) if samples else None
        st = tc.status
        last = pos[-1] if pos else last_pos
        end_err = float(np.linalg.norm(np.array(last) - p0)) if last is not None else max_err
        result.update(
            held_at_end=bool(st is not None and st.mode == 2 and end_err < 0.005),
            object_error_max_m=max_err, object_error_end_m=end_err,
            load_average_max=max(x[4] for x in samples) if samples else None,
            samples_not_hold=not_hold, samples_watchdog_not_ok=stale,
            samples_riding_through=riding, rss_samples=samples)
        if tc.stats is not None:
            result["daemon_watchdog_trips_stats"] = tc.stats.watchdog_trips
            result["daemon_ride_throughs_stats"] = tc.stats.ride_throughs
            result["daemon_ride_through_max_ms_stats"] = tc.stats.ride_through_max_us * 1e-3
        after = [s for s in samples if s[0] >= 60.0] or samples
        for i, who in ((1, "daemon"), (2, "sim")):
            first, last = after[0][i], after[-1][i]
            result[f"{who}_rss_mb_first_last"] = (first, last)
            result[f"{who}_rss_growth_pct"] = 100.0 * (last - first) / first
    finally:
        tc.close()
        bus.close()
        if hostile is not None:
            hostile.terminate()
            out, _ = hostile.communicate(timeout=10)
            result["hostile"] = out.strip()
        logger_alive = logger is not None and logger.poll() is None
        codes = procs.stop_session(sim, daemon, logger=logger)
        if logger is not None:
            log_file = tmp / "run.lcmlog"
            result["logger"] = {"alive_at_end": logger_alive, "exit_code": logger.returncode,
                                "log_mb": log_file.stat().st_size / 2**20 if log_file.exists() else None}
            log_file.unlink(missing_ok=True)
        for q in loads:
            q.kill()
            q.wait()
        result["exit_codes"] = {"sim": codes[0], "daemon": codes[1]}
        dlog = (tmp / "daemon.log").read_text() if (tmp / "daemon.log").exists() else ""
        slog = sim_log.read_text() if sim_log.exists() else ""
        m = re.search(r"watchdog: (\d+) trips", dlog)
        result["daemon_watchdog_trips"] = int(m.group(1)) if m else None
        m = re.search(r"(\d+) ride-throughs \(longest gap ([\d.]+) ms\)", dlog)
        result["daemon_ride_throughs"] = int(m.group(1)) if m else None
        result["daemon_ride_through_max_ms"] = float(m.group(2)) if m else None
        m = re.search(r"(\d+) host\s+stalls", dlog)
        result["daemon_host_stalls"] = int(m.group(1)) if m else None
        m = re.search(r"allocations in ticks: (\d+)", dlog)
        result["daemon_allocations_in_ticks"] = int(m.group(1)) if m else None
        m = re.findall(r"recording bookkeeping max ([\d.]+) ms", slog)
        result["sim_bookkeeping_max_ms"] = float(m[-1]) if m else None
        m = re.findall(r"(\d+) ticks overrun", slog)
        result["sim_ticks_overrun"] = int(m[-1]) if m else None
        m = re.findall(r"command watchdog: (\d+) fall-backs", slog)
        result["sim_command_fallbacks"] = int(m[-1]) if m else None
        # what the receivers refused, by category (the hostile flood's)
        m = re.search(r"udpm: (\d+) datagrams, (\d+) messages, (\d+) unsubscribed; refused (\d+) "
                      r"\(bad header (\d+), bad channel (\d+), too large (\d+), bad fragment (\d+)\), "
                      r"(\d+) incomplete evicted", dlog)
        if m:
            result["daemon_udpm"] = dict(zip(
                ("datagrams", "messages", "unsubscribed", "refused", "bad_header", "bad_channel",
                 "too_large", "bad_fragment", "incomplete_evicted"), map(int, m.groups())))
        m = re.search(r"inputs: (\d+) states, (\d+) objects, (\d+) tasks; rejected (\d+) \(malformed (\d+), "
                      r"bad size (\d+), non-finite (\d+), out of range (\d+), out of order (\d+)", dlog)
        if m:
            result["daemon_inputs"] = dict(zip(
                ("states", "objects", "tasks", "rejected", "malformed", "bad_size", "non_finite",
                 "out_of_range", "out_of_order"), map(int, m.groups())))
        m = re.findall(r"(\d+) datagrams read \((\d+) refused", slog)
        result["sim_datagrams_read_refused"] = tuple(map(int, m[-1])) if m else None
        result["daemon_summary"] = dlog[dlog.find("[dexhand-daemon] stopped"):].strip()
        result["sim_summary"] = slog.strip().splitlines()[-1] if slog.strip() else ""
        text = json.dumps(result, indent=1)
        print(text)
        if args.out:
            Path(args.out).write_text(text)
    return 0 if result.get("held_at_end") else 1


if __name__ == "__main__":
    sys.exit(main())
