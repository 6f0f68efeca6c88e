"""dexhand daemon / task / spy / record / plot: --help on each, and `dexhand plot` on a
log written with lcm.EventLog (the format lcm-logger writes)."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from dexhand import cli
from conftest import lcm_test_url


@pytest.mark.parametrize("command", ["daemon", "task", "spy", "record", "plot"])
def test_help(command, capsys):
    with pytest.raises(SystemExit) as e:
        cli.main([command, "--help"])
    assert e.value.code == 0
    assert "usage: dexhand " + command in capsys.readouterr().out


def test_bench_and_demo_help():
    for args in (["scripts/bench_daemon.py", "--help"], ["-m", "dexhand.bus.demo", "--help"],
                 ["-m", "dexhand.bus.sim_runner", "--help"]):
        r = subprocess.run([sys.executable, *args], capture_output=True, text=True, timeout=60)
        assert r.returncode == 0 and "usage" in r.stdout, r.stderr


def _write_log(path):
    import lcm
    from dexhand_lcm import (contact_status_t, controller_stats_t, grasp_status_t, hand_command_t,
                             hand_state_t, object_state_t, slip_event_t)

    log = lcm.EventLog(str(path), "w", overwrite=True)
    t0 = 1_000_000
    for k in range(300):
        u = t0 + 1000 * k
        s = hand_state_t()
        s.utime, s.seq, s.num_joints, s.q, s.qd = u, k, 16, [0.0] * 16, [0.0] * 16
        s.num_tendons, s.tendon_tension = 32, [2.0] * 32
        log.write_event(u, "HAND_STATE", s.encode())
        o = object_state_t()
        o.utime, o.seq, o.valid = u, k, True
        o.position, o.quaternion = [0.0, 0.0, 0.07 - 1e-5 * k], [1.0, 0.0, 0.0, 0.0]
        o.linear_velocity, o.angular_velocity = [0.0] * 3, [0.0] * 3
        log.write_event(u, "OBJECT_STATE", o.encode())
        c = hand_command_t()
        c.utime, c.seq, c.state_seq, c.num_tendons = u + 120, k + 1, k, 32
        c.tendon_tension, c.num_joints, c.joint_torque, c.mode = [2.0] * 32, 16, [0.0] * 16, 2
        log.write_event(u + 120, "HAND_COMMAND", c.encode())
        if k % 10 == 0:
            g = grasp_status_t()
            g.utime, g.mode, g.num_contacts = u, 2, 4
            g.contacts = []
            for f in range(4):
                cs = contact_status_t()
                cs.finger, cs.in_contact = f, f < 3
                cs.point, cs.normal, cs.force = [0.0] * 3, [1.0, 0, 0], [1.0, 0.1 * f, 0]
                cs.slip_ratio = 0.1 * f + k / 1000
                g.contacts.append(cs)
            g.grip_force = 2.0
            g.object_position_error, g.object_orientation_error = [0.001, 0, 0], [0.0] * 3
            g.qp_status, g.qp_feasible, g.qp_iterations = 1, True, 25
            log.write_event(u, "GRASP_STATUS", g.encode())
        if k % 100 == 0:
            st = controller_stats_t()
            st.utime, st.ticks = u, k
            st.overruns = st.late_ticks = st.host_stalls = 0
            st.compute_p50_us = st.compute_p99_us = st.compute_max_us = 50.0
            st.wakeup_p50_us = st.wakeup_p99_us = st.wakeup_max_us = 10.0
            st.rejected_inputs = st.skipped_states = 0
            st.watchdog_state = 0
            log.write_event(u, "CONTROLLER_STATS", st.encode())
    e = slip_event_t()
    e.utime, e.finger, e.ratio, e.threshold, e.action, e.grip_before, e.grip_after = t0 + 2e5, 1, 0.4, 0.35, 1, 2.0, 2.2
    e.utime = int(e.utime)
    log.write_event(e.utime, "SLIP_EVENT", e.encode())
    log.close()


def test_plot_writes_a_png_and_analyse_counts(tmp_path, capsys):
    from dexhand.bus import logs

    path = tmp_path / "run.lcmlog"
    _write_log(path)
    log = logs.read_log(path)
    res = logs.analyse(log)
    assert res["states"] == 300 and res["unanswered"] == 0 and res["command_seq_gaps"] == 0
    assert abs(res["rtt_p50_us"] - 120) < 1e-9
    assert cli.main(["plot", str(path), "-o", str(tmp_path / "p.png")]) == 0
    png = (tmp_path / "p.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10_000
    assert "300 states" in capsys.readouterr().out


# ---------------------------------------------------------------- issue 12: edges, udpm
def test_task_refuses_bad_numbers(capsys):
    """Before: `dexhand task HOLD --grip -5` (and nan) printed "sent"."""
    for flag, value in (("--grip", "-5"), ("--grip", "nan"), ("--slip-threshold", "inf"),
                        ("--close-threshold", "-1")):
        assert cli.main(["task", "HOLD", flag, value, "--url",
                         "udpm://239.255.76.67:7699?ttl=0"]) == 2
        err = capsys.readouterr().err
        assert flag in err and "finite number >= 0" in err and "sent" not in err


def test_record_fails_when_it_cannot_write(tmp_path, capsys):
    """Before: `dexhand record /nonexistent/dir/x.lcmlog` exited 0 and recorded nothing."""
    assert cli.main(["record", str(tmp_path / "no" / "such" / "x.lcmlog"), "--duration", "0.2"]) == 2
    assert "cannot write" in capsys.readouterr().err


def test_record_writes_a_log_that_reads_back(tmp_path):
    """dexhand record (our logger): what LCM publishes is in the log, byte for byte."""
    import threading

    import lcm

    url = lcm_test_url()  # a port of this process only: a fixed one read another suite's datagrams (40 events for 20)
    path = tmp_path / "r.lcmlog"
    t = threading.Thread(target=cli.main, args=(["record", str(path), "--url", url,
                                                 "--duration", "3"],))
    t.start()
    lc = lcm.LCM(url)
    deadline = __import__("time").monotonic() + 2.5
    while not path.exists() and __import__("time").monotonic() < deadline:
        __import__("time").sleep(0.02)
    for i in range(20):
        lc.publish("ABC", bytes([i]) * 100)
    t.join(10)
    events = [(e.channel, e.data) for e in lcm.EventLog(str(path))]
    assert events == [("ABC", bytes([i]) * 100) for i in range(20)]


def test_demo_with_a_url_without_ttl_starts_nothing():
    """Before: exit 2 but an orphaned lcm-logger went on writing."""
    url = "udpm://239.255.76.67:7697"
    r = subprocess.run([sys.executable, "-m", "dexhand", "demo", "--url", url],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "ttl=0" in r.stderr
    left = subprocess.run(["pgrep", "-f", f"dexhand.bus.logger --url {url}"], capture_output=True,
                          text=True)
    assert left.stdout.strip() == "", left.stdout
    left = subprocess.run(["pgrep", "-f", f"lcm-logger.*{url}"], capture_output=True, text=True)
    assert left.stdout.strip() == "", left.stdout


def test_urls_are_read_as_lcm_reads_them():
    """Issue 12 item 5: LCM keeps the last of a repeated option, so ttl=0&ttl=1 sends with
    TTL 1; the same cases as the C++ parse_lcm_url test."""
    from dexhand.bus.udpm import parse_url

    u = parse_url("udpm://239.255.76.68:7700?ttl=0&recv_buf_size=100")
    assert (u.group, u.port, u.options["recv_buf_size"]) == ("239.255.76.68", 7700, "100")
    assert parse_url("memq://").provider == "memq"
    for bad in ("udpm://239.255.76.67:7667?ttl=0&ttl=1", "udpm://239.255.76.67:7667?ttl=0?ttl=1",
                "udpm://239.255.76.67:7667?ttl=00", "udpm://239.255.76.67:7667?ttl",
                "udpm://239.255.76.67:7667?ttl=0&mtu=9000", "udpm://10.0.0.1:7667?ttl=0",
                "udpm://239.255.76.67:0?ttl=0", "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=1e9",
                "udpm://239.255.76.67:7667", "tcpq://localhost"):
        with pytest.raises(ValueError):
            parse_url(bad)


def test_udpm_receiver_refuses_what_crashes_lcm_1_5_3():
    """The two datagrams that crash LCM 1.5.3's Python receivers (a channel not NUL-terminated
    after a longer datagram) and a fragment claiming 256 MiB: refused, counted; nothing
    dispatched, nothing of the claimed size stored. Then real LCM traffic still arrives."""
    import struct

    import lcm

    from dexhand.bus.udpm import UdpmReceiver

    port = 24000 + __import__("os").getpid() % 20000
    rx = UdpmReceiver("239.255.76.67", port)
    got = []
    rx.subscribe("HAND_COMMAND", lambda c, d: got.append(d))
    assert rx.on_datagram(struct.pack(">II", 0x4C433032, 1) + b"HAND_COMMAND\0" + b"\1" * 300) == 1
    assert rx.on_datagram(struct.pack(">II", 0x4C433032, 2) + b"HAND_COMMAND") == 0
    assert rx.on_datagram(struct.pack(">IIIIHH", 0x4C433033, 3, 1 << 28, 0, 0, 2)
                          + b"HAND_COMMAND\0" + b"\xab" * 98) == 0
    assert (rx.counters["bad_channel"], rx.counters["too_large"]) == (1, 1)
    assert [len(d) for d in got] == [300]
    assert all(len(s.data) == 64 * 1024 for s in rx._slots)
    lc = lcm.LCM(f"udpm://239.255.76.67:{port}?ttl=0")
    lc.publish("HAND_COMMAND", b"\2" * 50)
    for _ in range(100):
        if rx.handle_timeout(50) or len(got) > 1:
            break
    assert got[-1] == b"\2" * 50
    rx.close()


def _bench_module():
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[2] / "scripts" / "bench_daemon.py"
    spec = importlib.util.spec_from_file_location("bench_daemon", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _bench_result(rtt50, rtt99, late, bare_late, parts=(40.0, 30.0, 20.0, 5.0)):
    ticks = 20000
    r = {"case": "idle", "round_trip_us": {"p50": rtt50, "p99": rtt99, "p999": rtt99},
         "dropped": {"states_lost": 0}, "held": True, "allocations_in_ticks": 0,
         "daemon": {"ticks": ticks, "late_ticks": late, "late_rate": late / ticks,
                    "compute_us_run": {"p50": parts[1]}, "state_age_p50_us": parts[0],
                    "compute_p50_us": parts[1], "publish_delay_p50_us": parts[2],
                    "outside_p50_us": parts[3]},
         "baseline": {"ticks": ticks, "late": bare_late, "late_rate": bare_late / ticks}}
    r["late_ratio_to_baseline"] = (late / bare_late) if bare_late else (0.0 if late == 0 else float("inf"))
    return r


def test_bench_daemon_sorts_the_late_ticks():
    """Where the daemon's late ticks come from, as bench_daemon sorts them (logs made here;
    the expected classes follow from the intervals: a daemon stall overlapping the bare
    loop's is shared, else it ran long when its previous tick ended past its deadline, else
    its sleep woke late; a tick outside the window is not counted)."""
    import time

    b = _bench_module()
    now = time.time()
    m = time.clock_gettime(time.CLOCK_MONOTONIC) * 1e9
    bare = [[m, 5000.0, -900.0, 0]]                  # a 5 ms stall of the bare loop
    daemon = [[m + 1e6, 2000.0, -800.0, 1],          # inside it: shared
              [m + 1e9, 1200.0, 1150.0, 1],          # its previous tick ended 1.15 ms late
              [m + 2e9, 1500.0, -850.0, 1],          # slept, woke 1.5 ms late
              [m + 100e9, 1500.0, -850.0, 1]]        # after the window
    out = b.late_breakdown(daemon, bare, now - 10.0, now + 10.0, 1e6)
    assert (out["shared"], out["ran_long"], out["woke_late"]) == (1, 1, 1), out
    assert out["by_cpu"] == {"1": 2} and out["bare_by_cpu"] == {"0": 1}, out


def test_bench_daemon_goals_spread_and_the_part_that_moved(tmp_path):
    """Issue 19's goals as bench_daemon judges them (numbers made here, the expected verdicts
    from the issue's rules): p50 < 120 us and p99 < 300 us; late ticks within 1.1x of the bare
    loop's, or, for small counts, within two standard deviations of the bare count (the sd of
    the difference of two Poisson counts at their pooled rate: sqrt(d + b) for equal ticks)."""
    b = _bench_module()
    ok = b.goals(_bench_result(80.0, 200.0, late=33, bare_late=31))
    assert ok["all"], ok
    assert not b.goals(_bench_result(121.0, 200.0, 10, 10))["rtt_p50"]
    assert not b.goals(_bench_result(80.0, 300.0, 10, 10))["rtt_p99"]
    # 8 vs 2: ratio 4, but 8 - 2 = 6 <= 2 sqrt(8 + 2) = 6.32 -> met; 9 vs 2: 7 > 2 sqrt(11) = 6.63.
    assert b.goals(_bench_result(80.0, 200.0, 8, 2))["late_ticks"]
    assert not b.goals(_bench_result(80.0, 200.0, 9, 2))["late_ticks"]
    # 125 vs 39: ratio 3.2, and 125 - 39 = 86 > 2 sqrt(164) = 25.6 -> missed; 0 vs 0 met.
    assert not b.goals(_bench_result(80.0, 200.0, 125, 39))["late_ticks"]
    assert b.goals(_bench_result(80.0, 200.0, 0, 0))["late_ticks"]
    # Unequal ticks: 10 vs 5 bare late in half the daemon's ticks (scaled 10): met at once.
    assert b.late_within_two_sd(10, 20000, 5, 10000) and not b.late_within_two_sd(40, 20000, 5, 10000)
    # What two sd means: a daemon exactly as good as the bare loop (the same Poisson rate,
    # seeded draws) misses one-sided at about the normal tail's 2.3 %, at small and large
    # counts alike; the bare count's sd alone (the earlier judgement) missed ~10 %.
    rng = np.random.default_rng(19)
    for lam in (3.0, 30.0):
        d, bl = rng.poisson(lam, 4000), rng.poisson(lam, 4000)
        miss = np.mean([not b.late_within_two_sd(int(x), 20000, int(y), 20000) for x, y in zip(d, bl)])
        assert 0.003 < miss < 0.04, (lam, miss)
    assert b.spread([3.0, 1.0, 2.0]) == "1.0 / 2.0 / 3.0"
    assert b.spread([1.0, 4.0]) == "1.0 / 2.5 / 4.0"
    fast = _bench_result(70.0, 200.0, 1, 1, parts=(40.0, 30.0, 20.0, -20.0))
    slow = _bench_result(95.0, 200.0, 1, 1, parts=(42.0, 52.0, 21.0, -20.0))
    assert "compute moved most" in b.moved(fast, slow), b.moved(fast, slow)
    # --set rewrites one daemon key of the shipped config, and refuses an unknown one.
    cfg = b.write_config(tmp_path, ["daemon.direct_io=false", "daemon.state_spin_us=0"])
    text = cfg.read_text()
    assert "  direct_io: false " in text and "  state_spin_us: 0 " in text
    with pytest.raises(SystemExit):
        b.write_config(tmp_path, ["daemon.no_such_key=1"])


def test_bench_daemon_sorts_late_ticks_by_the_loops_they_share_a_stall_with():
    """bench_daemon's late_overlap (logs made here; the expected counts follow from the
    stretches: from the previous tick's end, or the deadline before for a tick whose
    previous one ran past its deadline, to the wake-up): a late tick overlapping another
    loop's is counted with it, one overlapping none is alone, with its CPU."""
    import time

    b = _bench_module()
    now = time.time()
    m = time.clock_gettime(time.CLOCK_MONOTONIC) * 1e9
    loops = {"daemon": [[m + 1e9, 1500.0, -850.0, 0],        # overlaps the bare loop's stall
                        [m + 3e9, 1200.0, 1150.0, 0],        # ran long, no one else late
                        [m + 100e9, 1500.0, -850.0, 0]],     # after the window
             "floating": [[m + 5e9, 1300.0, -900.0, 1]],
             "bare CPU 0": [[m + 1e9 + 0.5e6, 1200.0, -900.0, 0]]}
    out = b.late_overlap(loops, now - 1.0, now + 10.0, 1e6)
    d = out["daemon"]
    assert (d["late"], d["alone"], d["alone_ran_long"]) == (2, 1, 1), d
    assert d["with"] == {"floating": 0, "bare CPU 0": 1} and d["alone_by_cpu"] == {"0": 1}, d
    assert (out["floating"]["late"], out["floating"]["alone"]) == (1, 1), out
    assert out["bare CPU 0"]["with"]["daemon"] == 1 and out["bare CPU 0"]["alone"] == 0, out


def test_bench_daemon_swap_cells():
    """bench_daemon --swap's cells (windows, stats and logs made here): per CPU the daemon's
    loop was on, its late ticks and ticks from the first to the last CONTROLLER_STATS inside
    each window, the bare loops' late ticks with deadlines in that stretch, and the steal per
    CPU over it. Expected: window 0 (CPU 0) stats at 0.05..1.95 s hold 1 late tick (at 0.5 s),
    window 1 (CPU 1) at 2.05..3.95 s hold 2; the bare and floating entries below fall one by
    one into the stretches by their deadlines; 0.01 s of steal over 1.9 s is 5.3 ms/s."""
    import time
    from types import SimpleNamespace

    b = _bench_module()
    now = time.time()
    m = time.clock_gettime(time.CLOCK_MONOTONIC) * 1e9

    def times(steal0, steal1):
        return {"0": {"irq": 0.0, "softirq": 0.0, "steal": steal0},
                "1": {"irq": 0.0, "softirq": 0.0, "steal": steal1}}

    swaps = [(now, 0, times(0.0, 0.0)), (now + 2.0, 1, times(0.01, 0.0))]
    stats = []
    for k in range(40):
        t = 0.05 + 0.1 * k
        late = sum(t > x for x in (0.5, 2.5, 2.7))
        stats.append((int((now + t) * 1e6), SimpleNamespace(ticks=int(1000 * t), late_ticks=late)))
    bare = {"0": [[m + 1.0e9, 1200.0, -900.0, 0], [m + 3.0e9, 1200.0, -900.0, 0]],
            "1": [[m + 2.5e9, 1200.0, -900.0, 1], [m + 4.5e9, 1200.0, -900.0, 1]]}  # the last: after
    floating = [[m + 0.7e9, 1300.0, -900.0, 1]]
    cells = b.swap_table(swaps, now + 4.0, times(0.01, 0.02), stats, bare, floating, 1000.0)
    c0, c1 = cells["0"], cells["1"]
    assert (c0["windows"], c0["daemon_late"], c0["daemon_ticks"]) == (1, 1, 1900), c0
    assert (c1["windows"], c1["daemon_late"], c1["daemon_ticks"]) == (1, 2, 1900), c1
    assert c0["bare_late"] == {"0": 1, "1": 0} and c1["bare_late"] == {"0": 1, "1": 1}, cells
    assert c0["floating_late"] == 1 and c0["floating_late_by_cpu"] == {"1": 1} and c1["floating_late"] == 0
    assert abs(c0["bare_ticks"] - 1900) <= 1 and c0["steal_ms_per_s"] == {"0": 5.3, "1": 0.0}, c0
    assert c1["steal_ms_per_s"] == {"0": 0.0, "1": 10.5}, c1
    # The z of the difference of two Poisson rates: equal rates 0; 40 vs 10 in equal ticks
    # 30 / sqrt(50) = 4.24 (pooled rate).
    assert b.poisson_z(10, 1000, 10, 1000) == 0.0
    assert abs(b.poisson_z(40, 1000, 10, 1000) - 30 / 50 ** 0.5) < 1e-9
    assert any("bare loop on CPU 0" in line for line in b.swap_lines(cells, "t"))
