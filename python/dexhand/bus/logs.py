"""Read LCM event logs (dexhand record, lcm-logger) of the dexhand channels, measure them, and plot them.

    from dexhand.bus.logs import read_log, analyse, plot_log
    log = read_log("run.lcmlog")          # channel -> list of (receive utime, message)
    print(analyse(log))                   # answers, round trip, held block, stats
    plot_log(log, "run.png")              # `dexhand plot run.lcmlog`

Round trip is measured at the logger: the time from its receiving HAND_STATE seq k to its
receiving the HAND_COMMAND with state_seq k (one clock, no synchronisation needed).
"""

from __future__ import annotations

import argparse
from collections import defaultdict
from pathlib import Path

import numpy as np

TYPES = {
    "HAND_STATE": "hand_state_t",
    "OBJECT_STATE": "object_state_t",
    "HAND_COMMAND": "hand_command_t",
    "TASK_COMMAND": "task_command_t",
    "GRASP_STATUS": "grasp_status_t",
    "SLIP_EVENT": "slip_event_t",
    "CONTROLLER_STATS": "controller_stats_t",
    "CONSTRAINT_STATE": "constraint_state_t",  # dexhand run controlled-slip --lcm
    "PREDICTED_CONSTRAINT_STATE": "predicted_constraint_state_t",  # dexhand-daemon's analysis thread
}


def read_log(path: str | Path, channels=None) -> dict[str, list]:
    """channel -> [(receive utime, decoded message)], undecodable events counted under 'bad'."""
    import importlib

    import lcm

    mod = importlib.import_module("dexhand_lcm")
    log: dict[str, list] = defaultdict(list)
    bad = 0
    for ev in lcm.EventLog(str(path), "r"):
        name = TYPES.get(ev.channel)
        if name is None or (channels and ev.channel not in channels):
            continue
        try:
            log[ev.channel].append((ev.timestamp, getattr(mod, name).decode(ev.data)))
        except Exception:  # lcm's decode raises ValueError on a bad fingerprint, others on truncation
            bad += 1
    log["bad"] = [bad]  # type: ignore[list-item]
    return dict(log)


def analyse(log: dict, *, t_from: float | None = None) -> dict:
    """Numbers of a daemon + sim run: answered states, round trip, object motion, stats."""
    states = log.get("HAND_STATE", [])
    cmds = log.get("HAND_COMMAND", [])
    out: dict = {"states": len(states), "commands": len(cmds)}
    state_rx = {m.seq: t for t, m in states}
    answered = {}
    for t, m in cmds:
        if m.state_seq not in answered:
            answered[m.state_seq] = t
    rtt = [answered[s] - state_rx[s] for s in state_rx if s in answered]
    out["answered"] = sum(1 for s in state_rx if s in answered)
    out["unanswered"] = len(state_rx) - out["answered"]
    if rtt:
        r = np.asarray(rtt, float)
        out["rtt_p50_us"] = float(np.percentile(r, 50))
        out["rtt_p99_us"] = float(np.percentile(r, 99))
        out["rtt_p999_us"] = float(np.percentile(r, 99.9))
    seqs = [m.seq for _, m in cmds]
    out["command_seq_gaps"] = int(sum(max(0, b - a - 1) for a, b in zip(seqs, seqs[1:])))
    tmax = max((max(m.tendon_tension) for _, m in cmds), default=0.0)
    tmin = min((min(m.tendon_tension) for _, m in cmds), default=0.0)
    out["tension_range"] = (tmin, tmax)
    stats = log.get("CONTROLLER_STATS", [])
    if stats:
        s = stats[-1][1]
        out["stats"] = {k: getattr(s, k) for k in s.__slots__}
    objs = log.get("OBJECT_STATE", [])
    if objs:
        p = np.array([m.position for _, m in objs])
        out["object_z_first"] = float(p[0, 2])
        out["object_z_last"] = float(p[-1, 2])
        out["object_drift_m"] = float(np.linalg.norm(p[-1] - p[0]))
    return out


def _status_arrays(log):
    st = log.get("GRASP_STATUS", [])
    if not st:
        return None
    t = np.array([u for u, _ in st], float)
    t = (t - t[0]) * 1e-6
    ratio = np.array([[c.slip_ratio if c.in_contact else np.nan for c in m.contacts] for _, m in st])
    force = np.array([[np.linalg.norm(c.force) for c in m.contacts] for _, m in st])
    perr = np.array([np.linalg.norm(m.object_position_error) for _, m in st])
    rerr = np.array([np.linalg.norm(m.object_orientation_error) for _, m in st])
    mode = np.array([m.mode for _, m in st])
    grip = np.array([m.grip_force for _, m in st])
    return t, ratio, force, perr, rerr, mode, grip


def plot_log(log: dict, out: str | Path, *, threshold: float | None = None) -> Path:
    """PNG: slip ratio with the threshold (seed 004 fig. 5), contact forces, object pose
    error, and the loop timing (round trip histogram; wake-up / compute percentiles)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out)
    fingers = ["thumb", "index", "middle", "ring"]
    fig, ax = plt.subplots(2, 2, figsize=(12, 8))
    arrays = _status_arrays(log)
    if threshold is None:
        ev = log.get("SLIP_EVENT", [])
        threshold = ev[0][1].threshold if ev else 0.35
    if arrays is not None:
        t, ratio, force, perr, rerr, mode, grip = arrays
        a = ax[0, 0]
        for f in range(4):
            a.plot(t, ratio[:, f], label=fingers[f], lw=0.8)
        a.axhline(threshold, color="k", ls="--", lw=1, label=f"threshold {threshold:.2f}")
        for u, e in log.get("SLIP_EVENT", []):
            a.axvline((u - log["GRASP_STATUS"][0][0]) * 1e-6, color="r", alpha=0.3, lw=0.8)
        a.set(xlabel="time (s)", ylabel="|f_t| / f_n", title="slip ratio (estimated; red: SLIP_EVENT)")
        a.set_ylim(0, max(1.0, 1.5 * threshold))
        a.legend(fontsize=7)
        a = ax[0, 1]
        for f in range(4):
            a.plot(t, force[:, f], label=fingers[f], lw=0.8)
        a.plot(t, grip, "k--", lw=1, label="grip command")
        a.set(xlabel="time (s)", ylabel="N", title="estimated contact force |f|")
        a.legend(fontsize=7)
        a = ax[1, 0]
        a.plot(t, 1e3 * perr, label="position (mm)")
        a.plot(t, np.degrees(rerr), label="orientation (deg)")
        a2 = a.twinx()
        a2.step(t, mode, "k:", lw=0.8, where="post")
        a2.set_ylabel("mode (0 idle 1 close 2 hold 5 safe)")
        a.set(xlabel="time (s)", title="object pose error (desired - measured)")
        a.legend(fontsize=7)
    a = ax[1, 1]
    res = analyse(log)
    states = log.get("HAND_STATE", [])
    rx = {m.seq: t for t, m in states}
    rtt = []
    seen = set()
    for t, m in log.get("HAND_COMMAND", []):
        if m.state_seq in rx and m.state_seq not in seen:
            seen.add(m.state_seq)
            rtt.append(t - rx[m.state_seq])
    if rtt:
        a.hist(np.clip(rtt, 0, 2000), bins=100, log=True)
        a.set(xlabel="HAND_STATE -> HAND_COMMAND round trip (us, clipped at 2 ms)", ylabel="count")
    s = res.get("stats")
    title = "loop timing"
    if s:
        title += (f": wake-up p50 {s['wakeup_p50_us']:.0f} p99 {s['wakeup_p99_us']:.0f} us; "
                  f"compute p50 {s['compute_p50_us']:.0f} p99 {s['compute_p99_us']:.0f} us\n"
                  f"{s['ticks']} ticks, {s['late_ticks']} late, {s['overruns']} overruns")
    a.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    plt.close(fig)
    return out


def add_plot_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("log", help="an lcm-logger log of a daemon run (dexhand record)")
    p.add_argument("-o", "--output", default=None, help="PNG path (default LOG.png)")
    p.add_argument("--threshold", type=float, default=None,
                   help="slip threshold to draw (default: from SLIP_EVENT, else 0.35)")


def plot_main(args: argparse.Namespace) -> int:
    """`dexhand plot LOG`: PNG plots of an lcm-logger log."""
    log = read_log(args.log)
    out = plot_log(log, args.output or (str(args.log) + ".png"), threshold=args.threshold)
    res = analyse(log)
    print(f"[dexhand plot] {out}: {res['states']} states, {res['commands']} commands, "
          f"{res['unanswered']} states unanswered"
          + (f", round trip p50 {res['rtt_p50_us']:.0f} us" if "rtt_p50_us" in res else ""))
    return 0
