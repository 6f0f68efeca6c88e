#!/usr/bin/env python3
"""Benchmark dexhand-daemon against `dexhand sim --lcm` on loopback (udpm, ttl=0).

For each load case (the other core idle; the other core loaded by a busy process) it
runs, at the same time:
  - dexhand-daemon and the simulator, the block grasped (CLOSE -> HOLD) for --duration s;
  - the logger (dexhand.bus.logger, 4 MiB buffer, SCHED_FIFO 70 via chrt when allowed) recording every channel;
  - dexhand-loop-baseline: a bare clock_nanosleep loop at the same rate and priority.
and reports: round trip HAND_STATE -> HAND_COMMAND at the logger (kernel receive stamps;
p50/p99/p99.9), dropped messages (states the sim sent that the daemon did not receive,
commands the daemon sent that the sim did not receive), late ticks (woke > 1 period late)
and the ratio to the bare loop's, wake-up latency, compute time, overruns, and the three
parts of the round trip the daemon measures itself: state age at step (kernel receive ->
step start), compute (step start -> command ready) and publish delay (command ready ->
the kernel took it).

Where the late ticks come from (issue 19): both loops log their late ticks (deadline,
wake-up, the previous tick's end, CPU), and a bare loop pinned to each CPU runs beside the
floating one. Each run says how many of the daemon's late ticks were shared with the bare
loop (the same host stall), and of the others how many ran long (its own previous tick
ended past the deadline) or woke late (its sleep); the late ratio to the bare loop pinned
to the daemon's loop CPU (the floating bare loop is pushed off that CPU by the scheduler,
so it samples the other vCPU's stalls); and per CPU the host's steal, the interrupt and
the softirq time over the window (/proc/stat).

Which loops were late in the same stall: per loop (the daemon, the floating bare loop, the
bare loop on each CPU) its late ticks that overlap a late tick of each other loop, and those
that overlap none ("alone": the loop's own cause, not the host's).

--swap S (the experiment of issue 19's follow-up): the daemon's loop thread is moved between
the CPUs every S s (its other threads to the other CPU, as if it had chosen that CPU at
start), while the bare loops pinned to each CPU and the floating one run through every
window. Per CPU the daemon was on: its late ticks (CONTROLLER_STATS deltas inside each
window), the bare loops' in the same windows, the bare loop on that CPU with and without the
daemon on it, with the Poisson z of each difference: whether the late-tick excess follows
the CPU or the daemon.

It runs every case --runs times (default 3), prints the load average with each run, the
spread (min / median / max) of every figure per case, whether each run met issue 19's
goals (round trip p50 < 120 us and p99 < 300 us, late ticks within 1.1x of the bare
loop's or within two standard deviations of its count (the sd of the difference of the two
Poisson counts), 0 states lost, block held, 0 allocations in ticks), and which part of the round trip moved between the fastest and
slowest run of a case and between idle and loaded.

Usage: .venv/bin/python scripts/bench_daemon.py [--duration 60] [--runs 3] [--rate 1000]
           [--set daemon.KEY=VALUE ...] [--peers-cpu N] [--swap S] [--json OUT]
--set overrides a daemon.* key of config/daemon.yaml (e.g. daemon.direct_io=false, the
path through the receive and publisher threads; daemon.SECTION.KEY for a key of a section,
e.g. daemon.constraint_state.enable=false, no analysis thread), to measure one lever at a time.
Run it with nothing else running (no build): it measures the host.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


GOAL_P50_US, GOAL_P99_US, GOAL_LATE_RATIO = 120.0, 300.0, 1.1
PARTS = ("state_age_p50_us", "compute_p50_us", "publish_delay_p50_us", "outside_p50_us")


def write_config(tmp: Path, overrides: list[str]) -> Path | None:
    """config/daemon.yaml with daemon.KEY=VALUE overrides (top-level daemon keys only)."""
    if not overrides:
        return None
    from dexhand.bus import procs

    text = Path(procs.default_config()).read_text()
    for o in overrides:
        key, sep, value = o.partition("=")
        if not sep or not key.startswith("daemon.") or key.count(".") not in (1, 2):
            raise SystemExit(f"--set {o!r}: expected daemon.KEY=VALUE or daemon.SECTION.KEY=VALUE")
        parts = key.split(".")[1:]
        # daemon.SECTION.KEY (e.g. daemon.constraint_state.enable): the key under "  SECTION:".
        start = 0
        if len(parts) == 2:
            sec = re.search(rf"^  {re.escape(parts[0])}:", text, flags=re.MULTILINE)
            start = sec.end() if sec else len(text)
        indent = "  " * len(parts)
        tail, n = re.subn(rf"^({indent}{re.escape(parts[-1])}:)[^#\n]*", rf"\g<1> {value} ",
                          text[start:], count=1, flags=re.MULTILINE)
        text = text[:start] + tail
        if n != 1:
            raise SystemExit(f"--set {o!r}: no key {key} in {procs.default_config()}")
    path = tmp / "daemon.yaml"
    path.write_text(text)
    return path


def cpu_seconds(pid: int) -> float:
    """User + system CPU time of a process so far (s; /proc/PID/stat fields 14 and 15)."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
    except (OSError, IndexError, ValueError):
        return float("nan")


def cpu_times() -> dict:
    """Per CPU: irq, softirq and steal time so far (s; /proc/stat). Steal is time the host
    ran something else while this vCPU had work: the VM stalls of one vCPU."""
    out = {}
    hz = os.sysconf("SC_CLK_TCK")
    for line in Path("/proc/stat").read_text().splitlines():
        f = line.split()
        if f and f[0].startswith("cpu") and f[0] != "cpu":
            out[f[0][3:]] = {"irq": int(f[6]) / hz, "softirq": int(f[7]) / hz, "steal": int(f[8]) / hz}
    return out


def pin_process(pid: int, cpu: int) -> None:
    """Every thread of a process on one CPU (threads made later inherit it)."""
    for tid in os.listdir(f"/proc/{pid}/task"):
        try:
            os.sched_setaffinity(int(tid), {cpu})
        except OSError:
            pass


def daemon_threads(pid: int, loop_priority: int) -> tuple[list[int], list[int]]:
    """The daemon's loop thread (SCHED_FIFO at loop_priority: /proc/PID/task/TID/stat field
    40, rt_priority) and its other threads (the receive/stop and publisher threads)."""
    loop, other = [], []
    for tid in os.listdir(f"/proc/{pid}/task"):
        try:
            fields = Path(f"/proc/{pid}/task/{tid}/stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        (loop if int(fields[37]) == loop_priority else other).append(int(tid))
    return loop, other


def place_daemon(pid: int, loop_priority: int, loop_cpu: int, io_cpu: int) -> None:
    """Move the daemon's loop thread to loop_cpu and its other threads to io_cpu, as if it
    had chosen them at start (the --swap experiment)."""
    loop, other = daemon_threads(pid, loop_priority)
    if len(loop) != 1:
        raise RuntimeError(f"daemon {pid}: {len(loop)} threads at FIFO {loop_priority}, expected 1")
    os.sched_setaffinity(loop[0], {loop_cpu})
    for tid in other:
        os.sched_setaffinity(tid, {io_cpu})


def run_case(name: str, duration: float, rate: float, loaded: bool, port: int, tmp: Path,
             config: Path | None = None, peers_cpu: int | None = None, swap: float = 0.0) -> dict:
    from dexhand.bus import logs, procs
    from dexhand.bus.task_client import TaskClient

    url = f"udpm://239.255.76.67:{port}?ttl=0"
    log_path = tmp / f"{name}.lcmlog"
    burner = None
    if loaded:
        burner = subprocess.Popen([sys.executable, "-c", "while True: pass"])
    logger = procs.start_logger(url, log_path, rt_priority=70)
    daemon = procs.start_daemon(url, rate=rate, log=tmp / f"{name}_daemon.log", config=config)
    load_before = os.getloadavg()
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
        if peers_cpu is not None:
            for pid in (sim.pid, logger.pid):
                pin_process(pid, peers_cpu)
        base_bin = procs.daemon_path().parent / "dexhand-loop-baseline"
        if not base_bin.exists():
            base_bin = ROOT / "build" / "cpp" / "apps" / "dexhand-loop-baseline"
        # The measured window starts now: the baseline runs alongside for the same time.
        t0 = time.time()
        cpu0 = cpu_seconds(daemon.pid)
        times0 = cpu_times()
        base = subprocess.Popen([str(base_bin), "--rate", str(rate), "--duration", str(duration)],
                                stdout=subprocess.PIPE, text=True)
        # And one bare loop pinned to each CPU: the floating one sits on whichever CPU the
        # daemon's loop does not (the scheduler pushes it off the busy one), so only the
        # one on the loop's CPU sees the same vCPU's stalls.
        pinned = {c: subprocess.Popen([str(base_bin), "--rate", str(rate), "--duration", str(duration),
                                       "--cpu", str(c)], stdout=subprocess.PIPE, text=True)
                  for c in sorted(os.sched_getaffinity(0))}
        # --swap: the daemon's loop alternates between the CPUs every `swap` s (its other
        # threads on the other CPU), while the bare loops pinned to each CPU and the floating
        # one run through all windows: each CPU's stalls are sampled by the daemon and by a
        # bare loop in the same windows, and by a bare loop with and without the daemon on it.
        swaps = []
        if swap > 0:
            cpus = sorted(os.sched_getaffinity(0))
            start_cpu = cpus[0]
            m = re.search(r"loop: [^;\n]*on CPU (\d+);", (tmp / f"{name}_daemon.log").read_text())
            if m and int(m.group(1)) in cpus:
                start_cpu = int(m.group(1))
            order = [start_cpu] + [c for c in cpus if c != start_cpu]
            m = re.search(r"loop: SCHED_FIFO (\d+)", (tmp / f"{name}_daemon.log").read_text())
            if not m:
                raise RuntimeError(f"{name}: --swap needs the daemon's loop at SCHED_FIFO (see its log)")
            loop_priority = int(m.group(1))
            k = 0
            while base.poll() is None:
                c = order[k % len(order)]
                io = order[(k + 1) % len(order)]
                place_daemon(daemon.pid, loop_priority, c, io)
                swaps.append((time.time(), c, cpu_times()))
                k += 1
                t_next = t0 + k * swap
                while base.poll() is None and time.time() < t_next:
                    time.sleep(0.02)
        out, _ = base.communicate(timeout=duration + 30)
        baseline = json.loads(out)
        bare_on = {c: json.loads(p.communicate(timeout=30)[0]) for c, p in pinned.items()}
        t1 = time.time()
        cpu1 = cpu_seconds(daemon.pid)
        times1 = cpu_times()
        held = tc.status.mode == 2 and sum(c.in_contact for c in tc.status.contacts) >= 3
        load_after = os.getloadavg()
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

    m = re.search(r"allocations in ticks: (\d+)", d_text)
    allocations = int(m.group(1)) if m else -1
    direct = "direct I/O (the loop" in d_text
    m = re.search(r"state received -> command sent p50 ([\d.]+) us, p99 ([\d.]+) us", d_text)
    if m:
        inside.update({"in_daemon_p50_us": float(m.group(1)), "in_daemon_p99_us": float(m.group(2))})
    m = re.search(r"state arrival after the deadline p1 (-?[\d.]+) us, p50 (-?[\d.]+) us, p99 (-?[\d.]+) us"
                  r".*?; (\d+) phase acquisitions; ([\d.]+) spin polls per tick; spun in (\d+) ticks, slept in "
                  r"(\d+) \(phase scatter ([\d.]+) us\); realtime missing (\d+)", d_text)
    if m:
        inside.update({"arrival_p1_us": float(m.group(1)), "arrival_p50_us": float(m.group(2)),
                       "arrival_p99_us": float(m.group(3)), "phase_acquisitions": int(m.group(4)),
                       "spin_polls_per_tick": float(m.group(5)), "spin_ticks": int(m.group(6)),
                       "sleep_ticks": int(m.group(7)), "phase_scatter_us": float(m.group(8)),
                       "realtime_missing": int(m.group(9))})
    m = re.search(r"warm steps (\d+) \(p50 ([\d.]+) us, p99 ([\d.]+) us\)", d_text)
    if m:
        inside.update({"warm_steps": int(m.group(1)), "warm_p50_us": float(m.group(2)),
                       "warm_p99_us": float(m.group(3))})
    m = re.search(r"compute p50 in ticks that slept ([\d.]+) us \((\d+)\), spun ([\d.]+) us \((\d+)\), "
                  r"spun after a warm step ([\d.]+) us \((\d+)\)", d_text)
    if m:
        for i, k in enumerate(("slept", "spun", "warmed")):
            inside.update({f"compute_{k}_p50_us": float(m.group(2 * i + 1)), f"compute_{k}_n": int(m.group(2 * i + 2))})
    # The receive path (issue 12/19): every datagram the daemon's socket read, and those on
    # channels it does not subscribe to (its own outputs over the multicast loop, unless
    # the kernel filters them), per tick of the whole run (the final stats' ticks).
    m = re.search(r"udpm: (\d+) datagrams, (\d+) messages, (\d+) unsubscribed", d_text)
    if m:
        inside.update({"udpm_datagrams": int(m.group(1)), "udpm_messages": int(m.group(2)),
                       "udpm_unsubscribed": int(m.group(3))})
    inside["own_filtered"] = "own datagrams filtered by the kernel" in d_text
    m = re.search(r"late ticks \(deadline ns, woke us after it, previous tick ended us after it, cpu\):(.*)", d_text)
    daemon_late_log = [[float(x) for x in item.split(",")] for item in m.group(1).split()] if m else []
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
        "load_average": {"before": [round(x, 2) for x in load_before],
                         "after": [round(x, 2) for x in load_after]},
        "direct_io": direct,
        # The daemon's CPU use in the window (% of one core; the busy-polling shows here).
        "daemon_cpu_percent": round(100.0 * (cpu1 - cpu0) / max(1e-9, t1 - t0), 1),
        "allocations_in_ticks": allocations,
        "window_s": round(t1 - t0, 2),
        "held": bool(held),
        "round_trip_us": {k: round(res.get(f"rtt_{k}_us", float("nan")), 1) for k in ("p50", "p99", "p999")},
        "states_in_window": res["states"],
        # The Python simulator's speed: states it sent per period of the window (1 = real
        # time). Below ~0.7 (a loaded host starves it) the block may not be held at the end.
        "sim_real_time_factor": round(res["states"] / max(1.0, (t1 - t0) * rate), 2),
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
            "ticks": ticks, "ticks_total": final.ticks, "late_ticks": late, "late_rate": late / max(1, ticks),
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
    m = re.search(r"loop: [^;\n]*on CPU (\d+);", d_text)
    loop_cpu = int(m.group(1)) if m else -1
    r["loop_cpu"] = loop_cpu
    r["bare_on_cpu"] = {str(c): {"ticks": b["ticks"], "late": b["late"], "wakeup_p99_us": b["wakeup_p99_us"]}
                        for c, b in bare_on.items()}
    same = bare_on.get(loop_cpu)
    r["late_ratio_to_same_cpu"] = (
        (r["daemon"]["late_rate"] / (same["late"] / max(1, same["ticks"]))) if same and same["late"] > 0
        else float("nan") if not same else 0.0 if r["daemon"]["late_rate"] == 0 else float("inf"))
    # Per CPU over the window, ms per s: the host's steal, interrupts and softirqs.
    r["cpu_ms_per_s"] = {c: {k: round(1e3 * (times1[c][k] - times0[c][k]) / max(1e-9, t1 - t0), 1)
                             for k in times0[c]} for c in times0 if c in times1}
    floating_log = list(baseline.get("late_log", []))
    r["late_breakdown"] = late_breakdown(daemon_late_log, baseline.pop("late_log", []), t0, t1, 1e9 / rate)
    # Which loops were late in the same stall: per loop, its late ticks in the window and how
    # many overlap none of the other loops' (its own cause, not the host's).
    loops = {"daemon": daemon_late_log, "floating": floating_log,
             **{f"bare CPU {c}": b.get("late_log", []) for c, b in bare_on.items()}}
    r["late_overlap"] = late_overlap(loops, t0, t1, 1e9 / rate)
    r["late_logs"] = loops
    if swaps:
        r["swap"] = swap_table(swaps, t1, times1, log["CONTROLLER_STATS"],
                               {str(c): b.get("late_log", []) for c, b in bare_on.items()}, floating_log, rate)
    b = r["baseline"]["late_rate"]
    r["late_ratio_to_baseline"] = (r["daemon"]["late_rate"] / b) if b > 0 else (
        0.0 if r["daemon"]["late_rate"] == 0 else float("inf"))
    # The parts: the daemon's whole-run p50s. What is left of the window's round trip p50
    # is outside the daemon (the kernel's loopback delivery to the logger and to us, the
    # logger's own stamps): the round trip minus the daemon's kernel-to-sent p50 where
    # it measures that (direct I/O), else minus the sum of the three parts' p50s.
    d = r["daemon"]
    d["compute_p50_us"] = d["compute_us_run"]["p50"]
    if "in_daemon_p50_us" in d:
        d["outside_p50_us"] = round(r["round_trip_us"]["p50"] - d["in_daemon_p50_us"], 1)
    elif "state_age_p50_us" in d:
        d["outside_p50_us"] = round(r["round_trip_us"]["p50"] - d["state_age_p50_us"] - d["compute_p50_us"]
                                    - d["publish_delay_p50_us"], 1)
    r["goals"] = goals(r)
    # The judgement before issue 19's follow-up, for comparison: the bare count's sd alone.
    bare = r["baseline"]["late"] * d["ticks"] / max(1, r["baseline"]["ticks"])
    # The same test against the bare loop pinned to the daemon's loop CPU (the same vCPU's
    # stalls; the floating one mostly runs on the other CPU).
    same = r["bare_on_cpu"].get(str(r["loop_cpu"]))
    r["late_ok_same_cpu"] = bool(same is not None and (
        (same["late"] > 0 and d["late_rate"] <= GOAL_LATE_RATIO * same["late"] / max(1, same["ticks"])) or
        late_within_two_sd(d["late_ticks"], d["ticks"], same["late"], same["ticks"])))
    r["late_ok_bare_sd_only"] = bool(r["late_ratio_to_baseline"] <= GOAL_LATE_RATIO or
                                     d["late_ticks"] <= bare + 2 * math.sqrt(max(bare, 1.0)))
    return r


def late_breakdown(daemon_log: list, bare_log: list, t0: float, t1: float, period_ns: float) -> dict:
    """Where the daemon's late ticks of the window come from (issue 19). Each entry is
    [deadline ns (CLOCK_MONOTONIC), woke us after it, previous tick ended us after it, cpu].
    shared: the bare loop was late in an overlapping stall (the host, both loops alike);
    ran long: of the others, those whose own previous tick ended past their deadline (the
    tick's wait or work, not the sleep); woke late: the others (the sleep woke late on
    the daemon's CPU while the bare loop's did not)."""
    # The logs are CLOCK_MONOTONIC, the window wall time (t0, t1).
    shift = time.clock_gettime(time.CLOCK_MONOTONIC) - time.time()
    lo_w, hi_w = (t0 + shift) * 1e9, (t1 + shift) * 1e9
    ivals = [(b[0] + min(b[2], 0.0) * 1e3, b[0] + b[1] * 1e3) for b in bare_log]
    out = {"shared": 0, "ran_long": 0, "woke_late": 0, "by_cpu": {}, "bare_by_cpu": {},
           "daemon_only_us": []}
    for b in bare_log:
        out["bare_by_cpu"][str(int(b[3]))] = out["bare_by_cpu"].get(str(int(b[3])), 0) + 1
    for d in daemon_log:
        if not (lo_w <= d[0] <= hi_w):
            continue
        # The stall lay between the sleep's start (or, for a tick that ran long, the
        # deadline before) and the wake-up.
        a0 = d[0] + d[2] * 1e3 if d[2] < 0 else d[0] - period_ns
        a1 = d[0] + d[1] * 1e3
        if any(b0 <= a1 and a0 <= b1 for b0, b1 in ivals):
            out["shared"] += 1
            continue
        out["ran_long" if d[2] > 0 else "woke_late"] += 1
        out["by_cpu"][str(int(d[3]))] = out["by_cpu"].get(str(int(d[3])), 0) + 1
        out["daemon_only_us"].append([round(d[1]), round(d[2])])
    return out


def late_overlap(loops: dict, t0: float, t1: float, period_ns: float) -> dict:
    """Per loop (name -> late log, [deadline ns, woke us after it, previous tick ended us
    after it, cpu]): its late ticks in the window (t0, t1 wall s), those overlapping a late
    tick of each other loop (the stalled stretch: from the previous tick's end, or for a
    tick whose previous one ran past the deadline the deadline before, to the wake-up), and
    those overlapping none (alone), with their CPUs and how many ran long."""
    shift = time.clock_gettime(time.CLOCK_MONOTONIC) - time.time()
    lo_w, hi_w = (t0 + shift) * 1e9, (t1 + shift) * 1e9

    def stretch(e):
        return (e[0] + e[2] * 1e3 if e[2] < 0 else e[0] - period_ns, e[0] + e[1] * 1e3)

    iv = {k: [stretch(e) for e in v] for k, v in loops.items()}
    out = {}
    for k, v in loops.items():
        o = {"late": 0, "with": {j: 0 for j in loops if j != k}, "alone": 0, "alone_by_cpu": {},
             "alone_ran_long": 0}
        for e in v:
            if not (lo_w <= e[0] <= hi_w):
                continue
            o["late"] += 1
            a0, a1 = stretch(e)
            hit = False
            for j in o["with"]:
                if any(b0 <= a1 and a0 <= b1 for b0, b1 in iv[j]):
                    o["with"][j] += 1
                    hit = True
            if not hit:
                o["alone"] += 1
                c = str(int(e[3]))
                o["alone_by_cpu"][c] = o["alone_by_cpu"].get(c, 0) + 1
                o["alone_ran_long"] += e[2] > 0
        out[k] = o
    return out


def swap_table(swaps: list, t1: float, times1: dict, stats: list, bare_logs: dict, floating_log: list,
               rate: float) -> dict:
    """The --swap experiment's cells, per CPU the daemon's loop was on: the daemon's late
    ticks and ticks (CONTROLLER_STATS deltas inside each window, so the log ring's size does
    not matter), each pinned bare loop's and the floating bare loop's late ticks in the same
    stretches (by their deadlines), and the host's steal per CPU (ms per s)."""
    shift = time.clock_gettime(time.CLOCK_MONOTONIC) - time.time()
    cells: dict = {}
    bounds = [(w[0], w[1], w[2]) for w in swaps]
    for i, (a, cpu, times_a) in enumerate(bounds):
        b, times_b = (bounds[i + 1][0], bounds[i + 1][2]) if i + 1 < len(bounds) else (t1, times1)
        inside = [(u, m) for u, m in stats if a * 1e6 <= u < b * 1e6]
        if len(inside) < 2:
            continue
        (u0, s0), (u1, s1) = inside[0], inside[-1]
        lo, hi = (u0 * 1e-6 + shift) * 1e9, (u1 * 1e-6 + shift) * 1e9
        c = cells.setdefault(str(cpu), {"windows": 0, "seconds": 0.0, "daemon_late": 0, "daemon_ticks": 0,
                                        "bare_late": {k: 0 for k in bare_logs}, "bare_ticks": 0,
                                        "floating_late": 0, "floating_late_by_cpu": {},
                                        "steal_s": {k: 0.0 for k in times_a}, "irq_s": {k: 0.0 for k in times_a}})
        c["windows"] += 1
        c["seconds"] += (hi - lo) * 1e-9
        c["daemon_late"] += s1.late_ticks - s0.late_ticks
        c["daemon_ticks"] += s1.ticks - s0.ticks
        c["bare_ticks"] += int(round((hi - lo) * 1e-9 * rate))
        for k, lg in bare_logs.items():
            c["bare_late"][k] += sum(1 for e in lg if lo <= e[0] < hi)
        for e in floating_log:
            if lo <= e[0] < hi:
                c["floating_late"] += 1
                fc = str(int(e[3]))
                c["floating_late_by_cpu"][fc] = c["floating_late_by_cpu"].get(fc, 0) + 1
        for k in times_a:
            if k in times_b:
                c["steal_s"][k] += times_b[k]["steal"] - times_a[k]["steal"]
                c["irq_s"][k] += (times_b[k]["irq"] + times_b[k]["softirq"]) - (times_a[k]["irq"] + times_a[k]["softirq"])
    for c in cells.values():
        c["seconds"] = round(c["seconds"], 2)
        c["steal_ms_per_s"] = {k: round(1e3 * v / max(1e-9, c["seconds"]), 1) for k, v in c.pop("steal_s").items()}
        c["irq_ms_per_s"] = {k: round(1e3 * v / max(1e-9, c["seconds"]), 1) for k, v in c.pop("irq_s").items()}
    return cells


def poisson_z(a: int, na: int, b: int, nb: int) -> float:
    """z of the difference of two Poisson rates a/na - b/nb (pooled rate under equal rates)."""
    lam = (a + b) / max(1, na + nb)
    sd = math.sqrt(lam / max(1, na) + lam / max(1, nb))
    return (a / max(1, na) - b / max(1, nb)) / sd if sd > 0 else 0.0


def swap_lines(cells: dict, label: str) -> list[str]:
    """What the --swap cells say: does the late-tick excess follow the CPU or the daemon?"""
    lines = []
    cpus = sorted(cells)
    for c in cpus:
        x = cells[c]
        dt, bt = x["daemon_ticks"], x["bare_ticks"]
        bare = ", ".join(f"CPU {k} {v}" for k, v in sorted(x["bare_late"].items()))
        same = x["bare_late"].get(c, 0)
        lines.append(
            f"[bench] {label} daemon's loop on CPU {c} ({x['windows']} windows, {x['seconds']:.0f} s): daemon late "
            f"{x['daemon_late']}/{dt}; in the same windows bare loops pinned: {bare} (/{bt} each); floating "
            f"{x['floating_late']} (on CPUs {x['floating_late_by_cpu']}); daemon vs the bare loop on its CPU "
            f"{x['daemon_late'] / max(1, dt) / max(1e-12, same / max(1, bt)):.2f}x "
            f"(z {poisson_z(x['daemon_late'], dt, same, bt):+.1f}), vs the floating one "
            f"{x['daemon_late'] / max(1, dt) / max(1e-12, x['floating_late'] / max(1, bt)):.2f}x "
            f"(z {poisson_z(x['daemon_late'], dt, x['floating_late'], bt):+.1f}); steal ms/s {x['steal_ms_per_s']}, "
            f"irq+softirq ms/s {x['irq_ms_per_s']}")
    if len(cpus) == 2:
        a, b = cpus
        for c, o in ((a, b), (b, a)):
            w, wo = cells[c], cells[o]
            lines.append(
                f"[bench] {label} bare loop on CPU {c}: late {w['bare_late'].get(c, 0)}/{w['bare_ticks']} with the daemon's "
                f"loop on its CPU, {wo['bare_late'].get(c, 0)}/{wo['bare_ticks']} with it on CPU {o} "
                f"(z {poisson_z(w['bare_late'].get(c, 0), w['bare_ticks'], wo['bare_late'].get(c, 0), wo['bare_ticks']):+.1f}: "
                f"> +2 = the daemon's presence makes its CPU late)")
        da, db = cells[a], cells[b]
        lines.append(
            f"[bench] {label} daemon on CPU {a} vs on CPU {b}: {da['daemon_late']}/{da['daemon_ticks']} vs "
            f"{db['daemon_late']}/{db['daemon_ticks']} (z {poisson_z(da['daemon_late'], da['daemon_ticks'], db['daemon_late'], db['daemon_ticks']):+.1f}); "
            f"bare loops over all windows: CPU {a} {da['bare_late'].get(a, 0) + db['bare_late'].get(a, 0)}, CPU {b} "
            f"{da['bare_late'].get(b, 0) + db['bare_late'].get(b, 0)} of {da['bare_ticks'] + db['bare_ticks']} each")
    return lines


def late_within_two_sd(late: int, ticks: int, bare_late: int, bare_ticks: int) -> bool:
    """The daemon's late count within two standard deviations of the bare loop's, scaled to
    its ticks (a two-sample Poisson comparison: the sd of the difference, both counts'
    noise, at the pooled rate; one-sided: fewer is never a miss)."""
    k = ticks / max(1, bare_ticks)
    lam = (late + bare_late) / max(1, ticks + bare_ticks)  # per tick, pooled
    sd = math.sqrt(lam * (ticks + k * k * bare_ticks))
    return late <= k * bare_late + 2.0 * sd


def goals(r: dict) -> dict:
    """Issue 19's goals for one case of one run."""
    d, b = r["daemon"], r["baseline"]
    # Late ticks: within 1.1x of the bare loop's rate, or (small counts) within two standard
    # deviations. Both counts are Poisson samples of their loops' rates, so the difference
    # of the two has the variance of both: under "the daemon is no worse" (one rate, the
    # pooled estimate) sd = sqrt(lam * (n_d + k^2 n_b)), k = n_d / n_b the scale of the bare
    # count to the daemon's ticks. (The bare count's sd alone, sqrt(bare), treats it as the
    # true rate: a daemon exactly as good as the bare loop then misses ~10 % of runs.)
    late_ok = r["late_ratio_to_baseline"] <= GOAL_LATE_RATIO or late_within_two_sd(
        d["late_ticks"], d["ticks"], b["late"], b["ticks"])
    g = {
        "rtt_p50": r["round_trip_us"]["p50"] < GOAL_P50_US,
        "rtt_p99": r["round_trip_us"]["p99"] < GOAL_P99_US,
        "late_ticks": bool(late_ok),
        "no_state_lost": r["dropped"]["states_lost"] == 0,
        "held": r["held"],
        "no_allocation": r["allocations_in_ticks"] == 0,
    }
    g["all"] = all(g.values())
    return g


FIGURES = [
    ("round trip p50 (us)", lambda r: r["round_trip_us"]["p50"]),
    ("round trip p99 (us)", lambda r: r["round_trip_us"]["p99"]),
    ("round trip p99.9 (us)", lambda r: r["round_trip_us"]["p999"]),
    ("state age p50 (us)", lambda r: r["daemon"].get("state_age_p50_us", float("nan"))),
    ("state age p99 (us)", lambda r: r["daemon"].get("state_age_p99_us", float("nan"))),
    ("compute p50 (us)", lambda r: r["daemon"]["compute_us_run"]["p50"]),
    ("compute p99 (us)", lambda r: r["daemon"]["compute_us_run"]["p99"]),
    ("publish delay p50 (us)", lambda r: r["daemon"].get("publish_delay_p50_us", float("nan"))),
    ("publish delay p99 (us)", lambda r: r["daemon"].get("publish_delay_p99_us", float("nan"))),
    ("in the daemon p50 (kernel -> sent, us)", lambda r: r["daemon"].get("in_daemon_p50_us", float("nan"))),
    ("in the daemon p99 (kernel -> sent, us)", lambda r: r["daemon"].get("in_daemon_p99_us", float("nan"))),
    ("outside the daemon p50 (us)", lambda r: r["daemon"].get("outside_p50_us", float("nan"))),
    ("state arrival after deadline p50 (us)", lambda r: r["daemon"].get("arrival_p50_us", float("nan"))),
    ("spin polls per tick", lambda r: r["daemon"].get("spin_polls_per_tick", float("nan"))),
    ("datagrams read per tick", lambda r: r["daemon"].get("udpm_datagrams", float("nan")) / max(
        1, r["daemon"].get("ticks_total", 0))),
    ("datagrams on other channels per tick", lambda r: r["daemon"].get("udpm_unsubscribed", float("nan")) / max(
        1, r["daemon"].get("ticks_total", 0))),
    ("ticks that spun (%)", lambda r: 100.0 * r["daemon"].get("spin_ticks", float("nan")) / max(
        1, r["daemon"].get("spin_ticks", 0) + r["daemon"].get("sleep_ticks", 0))),
    ("compute p50, ticks that slept (us)", lambda r: r["daemon"].get("compute_slept_p50_us", float("nan"))),
    ("compute p50, ticks that spun (us)", lambda r: r["daemon"].get("compute_spun_p50_us", float("nan"))),
    ("compute p50, spun after a warm step (us)", lambda r: r["daemon"].get("compute_warmed_p50_us", float("nan"))),
    ("ticks that spun after a warm step", lambda r: r["daemon"].get("compute_warmed_n", float("nan"))),
    ("warm steps per tick", lambda r: r["daemon"].get("warm_steps", float("nan")) / max(
        1, r["daemon"].get("ticks_total", 0))),
    ("warm step p50 (us)", lambda r: r["daemon"].get("warm_p50_us", float("nan"))),
    ("phase scatter (us)", lambda r: r["daemon"].get("phase_scatter_us", float("nan"))),
    ("wake-up p50 (us)", lambda r: r["daemon"]["wakeup_us_run"]["p50"]),
    ("wake-up p99 (us)", lambda r: r["daemon"]["wakeup_us_run"]["p99"]),
    ("bare loop wake-up p50 (us)", lambda r: r["baseline"]["wakeup_p50_us"]),
    ("bare loop wake-up p99 (us)", lambda r: r["baseline"]["wakeup_p99_us"]),
    ("late ticks", lambda r: r["daemon"]["late_ticks"]),
    ("bare loop late ticks", lambda r: r["baseline"]["late"]),
    ("late ratio to bare", lambda r: r["late_ratio_to_baseline"]),
    ("bare loop on the loop's CPU: late ticks", lambda r: r["bare_on_cpu"].get(str(r["loop_cpu"]), {}).get("late", float("nan"))),
    ("bare loop on the other CPU: late ticks", lambda r: next((b["late"] for c, b in r["bare_on_cpu"].items()
                                                                if c != str(r["loop_cpu"])), float("nan"))),
    ("late ratio to the bare loop on its CPU", lambda r: r["late_ratio_to_same_cpu"]),
    ("late ticks shared with the bare loop", lambda r: r["late_breakdown"]["shared"]),
    ("late ticks, daemon only: ran long", lambda r: r["late_breakdown"]["ran_long"]),
    ("late ticks, daemon only: woke late", lambda r: r["late_breakdown"]["woke_late"]),
    ("overruns", lambda r: r["daemon"]["overruns"]),
    ("states lost", lambda r: r["dropped"]["states_lost"]),
    ("allocations in ticks", lambda r: r["allocations_in_ticks"]),
    ("simulator real-time factor", lambda r: r.get("sim_real_time_factor", float("nan"))),
    ("daemon CPU (% of a core)", lambda r: r.get("daemon_cpu_percent", float("nan"))),
    ("load average (1 min, after)", lambda r: r["load_average"]["after"][0]),
]


def spread(values: list[float]) -> str:
    v = sorted(x for x in values if not (isinstance(x, float) and math.isnan(x)))
    if not v:
        return "-"
    med = v[len(v) // 2] if len(v) % 2 else 0.5 * (v[len(v) // 2 - 1] + v[len(v) // 2])
    return f"{v[0]:.1f} / {med:.1f} / {v[-1]:.1f}"


def moved(a: dict, b: dict) -> str:
    """Which part of the round trip p50 changed most from run a to run b."""
    da, db = a["daemon"], b["daemon"]
    if not all(k in da and k in db for k in PARTS):
        return "parts not measured"
    deltas = {k: db[k] - da[k] for k in PARTS}
    big = max(deltas, key=lambda k: abs(deltas[k]))
    names = {"state_age_p50_us": "state age", "compute_p50_us": "compute",
             "publish_delay_p50_us": "publish delay", "outside_p50_us": "outside the daemon"}
    parts = ", ".join(f"{names[k]} {deltas[k]:+.0f}" for k in PARTS)
    return (f"round trip p50 {a['round_trip_us']['p50']:.0f} -> {b['round_trip_us']['p50']:.0f} us "
            f"({parts} us): {names[big]} moved most")


def summarize(results: list[dict]) -> list[str]:
    lines = []
    cases = list(dict.fromkeys(r["case"] for r in results))
    for case in cases:
        rs = [r for r in results if r["case"] == case]
        lines.append(f"[bench] {case}: {len(rs)} runs, min / median / max:")
        for name, f in FIGURES:
            vals = [f(r) for r in rs]
            lines.append(f"[bench]   {name:40s} {spread(vals):>26s}   runs: " +
                         ", ".join(f"{v:.1f}" if isinstance(v, float) else str(v) for v in vals))
        met = [r["goals"]["all"] for r in rs]
        lines.append(f"[bench]   goals met in {sum(met)}/{len(rs)} runs" + "".join(
            f"; run {i + 1} missed " + ", ".join(k for k, v in r["goals"].items() if not v and k != "all")
            for i, r in enumerate(rs) if not r["goals"]["all"]))
        lines.append(f"[bench]   late-tick goal met in {sum(r['goals']['late_ticks'] for r in rs)}/{len(rs)} runs "
                     f"(by the bare count's sd alone, the judgement before: "
                     f"{sum(r.get('late_ok_bare_sd_only', False) for r in rs)}/{len(rs)}; against the bare "
                     f"loop pinned to the loop's CPU: {sum(r.get('late_ok_same_cpu', False) for r in rs)}/{len(rs)})")
        if any("swap" in r for r in rs):
            pooled: dict = {}
            for r in rs:
                for c, x in r.get("swap", {}).items():
                    p = pooled.setdefault(c, {"windows": 0, "seconds": 0.0, "daemon_late": 0, "daemon_ticks": 0,
                                              "bare_late": {}, "bare_ticks": 0, "floating_late": 0,
                                              "floating_late_by_cpu": {}, "steal_ms_per_s": {}, "irq_ms_per_s": {}})
                    for k in ("windows", "seconds", "daemon_late", "daemon_ticks", "bare_ticks", "floating_late"):
                        p[k] += x[k]
                    for k, v in x["bare_late"].items():
                        p["bare_late"][k] = p["bare_late"].get(k, 0) + v
                    for k, v in x["floating_late_by_cpu"].items():
                        p["floating_late_by_cpu"][k] = p["floating_late_by_cpu"].get(k, 0) + v
                    for key in ("steal_ms_per_s", "irq_ms_per_s"):  # time-weighted mean
                        for k, v in x[key].items():
                            p[key][k] = p[key].get(k, 0.0) + v * x["seconds"]
            for p in pooled.values():
                for key in ("steal_ms_per_s", "irq_ms_per_s"):
                    p[key] = {k: round(v / max(1e-9, p["seconds"]), 1) for k, v in p[key].items()}
            lines.extend(swap_lines(pooled, f"{case}, {len(rs)} runs pooled, swap:"))
        if len(rs) > 1:
            fast = min(rs, key=lambda r: r["round_trip_us"]["p50"])
            slow = max(rs, key=lambda r: r["round_trip_us"]["p50"])
            lines.append(f"[bench]   fastest -> slowest run: {moved(fast, slow)}")
    if len(cases) == 2:
        med = {}
        for case in cases:
            rs = sorted((r for r in results if r["case"] == case), key=lambda r: r["round_trip_us"]["p50"])
            med[case] = rs[len(rs) // 2]
        lines.append(f"[bench] {cases[0]} -> {cases[1]} (median runs): {moved(med[cases[0]], med[cases[1]])}")
    return lines


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--duration", type=float, default=60.0, help="measured seconds per case (default 60)")
    p.add_argument("--rate", type=float, default=1000.0, help="loop rate (Hz, default 1000)")
    p.add_argument("--cases", default="idle,loaded", help="comma list of idle, loaded")
    p.add_argument("--runs", type=int, default=3, help="runs of every case (default 3)")
    p.add_argument("--set", action="append", default=[], metavar="daemon.KEY=VALUE",
                   help="override a daemon key of config/daemon.yaml (repeatable)")
    p.add_argument("--peers-cpu", type=int, default=None, metavar="N",
                   help="pin the simulator and the logger to CPU N (to measure what they do to the loop's CPU)")
    p.add_argument("--swap", type=float, default=0.0, metavar="S",
                   help="move the daemon's loop between the CPUs every S s (its other threads to the other "
                        "CPU) while bare loops pinned to each CPU run through: does the late-tick excess "
                        "follow the CPU or the daemon? (0: off)")
    p.add_argument("--json", default=None, help="also write the results here")
    args = p.parse_args(argv)
    if not args.duration > 0:
        p.error("--duration must be > 0")
    if args.runs < 1:
        p.error("--runs must be >= 1")
    if args.swap < 0 or (0 < args.swap and args.swap * 2 > args.duration):
        p.error("--swap must be 0 or at most half of --duration")
    cases = [c.strip() for c in args.cases.split(",")]
    for case in cases:
        if case not in ("idle", "loaded"):
            p.error(f"unknown case {case!r}")
    results = []
    with tempfile.TemporaryDirectory(prefix="bench_daemon_") as tmpd:
        tmp = Path(tmpd)
        config = write_config(tmp, args.set)
        for run in range(args.runs):
            for i, case in enumerate(cases):
                print(f"[bench] run {run + 1}/{args.runs}, {case}: daemon + sim, {args.duration:.0f} s at "
                      f"{args.rate:.0f} Hz (load average {os.getloadavg()[0]:.2f}) ...",
                      file=sys.stderr, flush=True)
                r = run_case(case, args.duration, args.rate, case == "loaded", 7760 + i, tmp, config,
                             args.peers_cpu, args.swap)
                r["run"] = run + 1
                r["settings"] = args.set
                results.append(r)
                d, b = r["daemon"], r["baseline"]
                print(f"[bench] run {run + 1} {case} (load {r['load_average']['before'][0]:.2f} -> "
                      f"{r['load_average']['after'][0]:.2f}, {'direct I/O' if r['direct_io'] else 'I/O threads'}): "
                      f"round trip p50 {r['round_trip_us']['p50']} us, p99 "
                      f"{r['round_trip_us']['p99']} us, p99.9 {r['round_trip_us']['p999']} us; "
                      f"states lost {r['dropped']['states_lost']}, command seq gaps "
                      f"{r['dropped']['command_seq_gaps_at_logger']}, commands lost ~{r['dropped']['commands_lost_approx']}; late ticks {d['late_ticks']}/"
                      f"{d['ticks']} ({100 * d['late_rate']:.2f} %) vs bare loop {b['late']}/{b['ticks']} "
                      f"({100 * b['late_rate']:.2f} %): ratio {r['late_ratio_to_baseline']:.2f}; "
                      f"(shared with the bare loop {r['late_breakdown']['shared']}, daemon only: ran long "
                      f"{r['late_breakdown']['ran_long']}, woke late {r['late_breakdown']['woke_late']}, "
                      f"on CPUs {r['late_breakdown']['by_cpu']}, bare loop's on {r['late_breakdown']['bare_by_cpu']}); "
                      f"bare loops pinned: " + ", ".join(f"CPU {c} {b['late']}" for c, b in r['bare_on_cpu'].items()) +
                      f" (the loop on CPU {r['loop_cpu']}: ratio {r['late_ratio_to_same_cpu']:.2f}); "
                      f"steal/irq/softirq ms per s: " + ", ".join(f"CPU {c} {v['steal']}/{v['irq']}/{v['softirq']}" for c, v in r['cpu_ms_per_s'].items()) +
                      f"; overruns {d['overruns']}; wake-up p50/p99/max {d['wakeup_us_run']['p50']:.0f}/"
                      f"{d['wakeup_us_run']['p99']:.0f}/{d['wakeup_us_run']['max']:.0f} us (bare "
                      f"{b['wakeup_p50_us']:.0f}/{b['wakeup_p99_us']:.0f}/{b['wakeup_max_us']:.0f}); "
                      f"state age p50/p99 {d.get('state_age_p50_us', 0):.0f}/{d.get('state_age_p99_us', 0):.0f} us, "
                      f"compute p50/p99 {d['compute_us_run']['p50']:.0f}/{d['compute_us_run']['p99']:.0f} us, "
                      f"publish delay p50/p99 {d.get('publish_delay_p50_us', 0):.0f}/"
                      f"{d.get('publish_delay_p99_us', 0):.0f} us, outside the daemon p50 "
                      f"{d.get('outside_p50_us', float('nan')):.0f} us; allocations in ticks "
                      f"{r['allocations_in_ticks']}; daemon CPU {r['daemon_cpu_percent']:.0f} %; simulator at "
                      f"{r['sim_real_time_factor']:.2f}x real time; held {r['held']}; goals "
                      f"{'met' if r['goals']['all'] else 'missed'}", flush=True)
                print(f"[bench] run {run + 1} {case} late ticks in the same stall: " + "; ".join(
                    f"{k} {o['late']} (alone {o['alone']} on CPUs {o['alone_by_cpu']}, of them ran long "
                    f"{o['alone_ran_long']}; with " + ", ".join(f"{j} {n}" for j, n in o["with"].items()) + ")"
                    for k, o in r["late_overlap"].items()), flush=True)
                for line in swap_lines(r.get("swap", {}), f"run {run + 1} {case} swap:"):
                    print(line, flush=True)
    print(json.dumps(results, indent=1))
    for line in summarize(results):
        print(line, flush=True)
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
