"""`dexhand sim --lcm`: the simulated hand as a stand-in for the hardware on LCM.

It publishes HAND_STATE (hand_state_t) and OBJECT_STATE (object_state_t) every tick
(1 kHz) and applies the latest HAND_COMMAND (hand_command_t) it has received, so a
controller on the other side (dexhand-daemon) cannot tell it from a hand driver.

Pacing:
- wall clock (default): one tick per millisecond of wall time; commands are applied as
  they arrive (the latest one wins). If the host stalls, the simulation does not try to
  catch up more than 50 ms (it counts the skipped ticks as overruns) and carries on.
- lock-step (--lockstep): after publishing the state of tick k it waits for the
  HAND_COMMAND whose state_seq is k, applies it and steps (simulated time, as fast as
  the controller answers). If none comes within 0.5 s it publishes the same state again.

Until the first HAND_COMMAND arrives the object is pinned where it was placed (as in a
fixture), so a controller that starts late still finds it in the grasp; at the first
command it is released and the actuators start at that command's tensions (--no-pin: the
object is free from the start and falls if nothing holds it). With a placer instead (the
grasp from an open hand: sim_runner --open-hand, dexhand/sim/placer.py) the object is
held by its force-bounded constraint until the first tick that applies a command in
HOLD, MANIPULATE or HYBRID, and let go before that tick's physics. Both hosts record each
tick's command mode (the recording's ``mode``).

Command watchdog (wall-clock pacing, as a hardware driver would): when no HAND_COMMAND
has arrived for --command-timeout seconds (default 0.25) after the first one, the tensions
fall back to the pretension (--fallback-tension, default ControllerConfig().pretension =
2 N, clamped to the tendon limits) until commands come again; each fall-back is counted.
Why 0.25 s: the daemon rides through a late HAND_STATE for up to 20 + 150 ms
(daemon.watchdog), and this VM stalls its processes by up to ~190 ms (issue 12's soak:
with 0.1 s each such stall dropped the grip to 2 N); 0.25 s is above both and still a
quarter of a second from a dead daemon to the safe tensions.

Recording: nothing is kept without --record (the simulator's rows are dropped every
100 ticks, their memory reused); with --record PATH every tick is written to PATH as it
goes (C++ Recorder stream, 64 KiB buffered; Recording.load reads it) and only the current
tick is kept. Either way memory is bounded for runs of hours; the longest drop of the
rows is reported (max, ms).

The LCM URL must carry ttl=0 (DESIGN.md: no packet leaves the machine). SIGINT or SIGTERM
stop it cleanly (exit status 0) with a summary.

Two hosts, the same channels, options and summary:
- the C++ host (default for wall-clock pacing on udpm: CppSimLcmServer, dexhand._core.
  LcmHandHost, cpp/include/dexhand/sim/lcm_hand_host.hpp): one call from Python with the GIL
  released; each tick senses, publishes, reads the queued HAND_COMMANDs through the C++
  UdpmReceiver (bounded per tick), steps the plant and pybullet (its C API), paced with
  absolute deadlines (clock_nanosleep). --rt-priority P (SCHED_FIFO), --mlock (mlockall)
  and --cpu N (pin) are asked for at start; what could not be had is said. Its sensor
  noise comes from a C++ generator seeded with --seed (not numpy's streams).
- the Python host (SimLcmServer: stepping in Python each tick, receiving through
  dexhand.bus.udpm): for --lockstep, memq://, --python-host, and wherever the C++ host
  cannot run (pybullet's fast path off, the implicit tendon friction), then with a
  FastPathWarning saying why. Neither can be crashed by a packet.
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
import time

import numpy as np

DEFAULT_URL = "udpm://239.255.76.67:7667?ttl=0"


def check_url(url: str) -> str:
    """Accept only LCM URLs with ttl=0 (or in-process memq://): dexhand.bus.udpm.parse_url."""
    from dexhand.bus.udpm import check_url as check

    return check(url)


# s without HAND_COMMAND before the command watchdog falls back (the module docstring says
# why 0.25; the C++ host's LcmHandHostOptions::command_timeout_s has the same default).
DEFAULT_COMMAND_TIMEOUT = 0.25


def fallback_tensions(sim, fallback_tension: float | None) -> np.ndarray:
    """The command watchdog's tensions: fallback_tension (default the controller's
    pretension) on every tendon, clamped to the tendon limits."""
    import dexhand

    pre = dexhand.ControllerConfig().pretension if fallback_tension is None else fallback_tension
    lo, hi = (np.asarray(a, float) for a in sim.hand.tension_limits())
    return np.clip(np.full(sim.hand.num_tendons, float(pre)), lo, hi)


def report_line(server, what: str, extra: str = "", time_s: float | None = None) -> str:
    """The summary line of either host (soak.py and the tests read its fields)."""
    t = server.sim.time if time_s is None else time_s
    return (f"[dexhand sim] {what}: t = {t:.3f} s, {server.sent} states sent, "
            f"{server.received} commands received ({server.malformed} malformed, "
            f"{server.clamped} bad tension entries clamped), {server.overruns} ticks overrun"
            + (f", {server.resent} states re-sent" if server.lockstep else "")
            + f"; command watchdog: {server.fallbacks} fall-backs to {server.fallback[0]:g} N"
            + (" (now)" if server.in_fallback else "")
            + f"; recording bookkeeping max {server.bookkeeping_max * 1e3:.2f} ms"
            + (f"; placer let go at tick {server.placer_released_tick}"
               if getattr(server, "placer_released_tick", -1) >= 0 else "") + extra)


class SimLcmServer:
    """Runs a dexhand.sim.Simulation as LCM hardware, stepping in Python (the module doc)."""

    CHUNK_TICKS = 100  # rows drained (streamed or dropped) at a time

    def __init__(self, sim, url: str = DEFAULT_URL, *, lockstep: bool = False,
                 log=sys.stderr, progress_every: float = 5.0, pin: bool = True,
                 record=None, command_timeout: float = DEFAULT_COMMAND_TIMEOUT,
                 fallback_tension: float | None = None, placer=None):
        """record: None (keep nothing: drop the rows every CHUNK_TICKS), "stream" (the
        Simulation streams to a file: see Simulation.stream_recording), or "memory" (keep
        everything in the Simulation, for short in-process runs). placer: a
        dexhand.sim.placer.Placer holding the object, let go before the first tick that
        applies a command in HOLD, MANIPULATE or HYBRID (placer.releases)."""
        from dexhand.bus.udpm import Bus

        self.sim = sim
        self.url = check_url(url)
        # Receives through UdpmReceiver (no packet crashes it); its own HAND_STATE and
        # OBJECT_STATE are dropped by the kernel before they are read (skip_own).
        self.lc = Bus(self.url, skip_own=True)
        self.lockstep = lockstep
        self.log = log
        self.progress_every = progress_every
        self.stop_requested = False
        self.command: np.ndarray | None = None
        self.command_mode = -1         # of the command applied (-1: none, or the fall-back)
        self.command_state_seq = -1
        self.placer = placer
        self.placer_released_tick = -1
        self.received = 0
        self.malformed = 0
        self.overruns = 0
        self.sent = 0
        self.resent = 0
        if not (command_timeout > 0):
            raise ValueError(f"command_timeout must be > 0 s, got {command_timeout}")
        self.record = record
        self.command_timeout = command_timeout
        self.fallback = fallback_tensions(sim, fallback_tension)
        self.last_command_wall = None
        self.fallbacks = 0           # times the watchdog fell back to the pretension
        self.in_fallback = False
        self.bookkeeping_max = 0.0   # s, the longest drain of the recording
        self.lc.subscribe("HAND_COMMAND", self._on_command)
        self.utime0 = int(time.time() * 1e6)
        self.pinned = bool(pin and sim.object_id is not None)
        if self.pinned:
            sim.pin_object()

    def _on_command(self, channel, data) -> None:
        from dexhand_lcm import hand_command_t

        try:
            msg = hand_command_t.decode(data)
        except (ValueError, IndexError, Exception):  # decode raises ValueError on a bad fingerprint
            self.malformed += 1
            return
        if msg.num_tendons != self.sim.hand.num_tendons or len(msg.tendon_tension) != msg.num_tendons:
            self.malformed += 1
            return
        self.received += 1
        self.command = np.asarray(msg.tendon_tension, dtype=float)
        self.command_mode = int(msg.mode)
        self.command_state_seq = msg.state_seq
        self.last_command_wall = time.perf_counter()
        self.in_fallback = False

    def _publish_state(self) -> int:
        from dexhand_lcm import hand_state_t, object_state_t

        sim = self.sim
        hs, os_ = sim.observe()
        utime = self.utime0 + int(round(hs.time * 1e6))
        m = hand_state_t()
        m.utime = utime
        m.seq = hs.seq
        m.num_joints = len(hs.q)
        m.q = hs.q.tolist()
        m.qd = hs.qd.tolist()
        m.num_tendons = len(hs.tension)
        m.tendon_tension = hs.tension.tolist()
        self.lc.publish("HAND_STATE", m.encode())
        o = object_state_t()
        o.utime = utime
        o.seq = hs.seq
        o.valid = bool(os_.valid)
        o.position = os_.position.tolist()
        o.quaternion = os_.quaternion.tolist()
        o.linear_velocity = os_.linear_velocity.tolist()
        o.angular_velocity = os_.angular_velocity.tolist()
        self.lc.publish("OBJECT_STATE", o.encode())
        self.sent += 1
        return hs.seq

    def _handle(self, timeout: float) -> bool:
        """Handle one pending message, waiting up to timeout seconds; True if one came."""
        return self.lc.handle_timeout(max(0.0, timeout) * 1000.0) > 0

    def request_stop(self, *_args) -> None:
        self.stop_requested = True

    def close(self) -> None:
        """Close the receive socket."""
        self.lc.close()

    def run(self, duration: float | None = None) -> int:
        """Serve until `duration` simulated seconds have passed (None: until stopped)."""
        sim = self.sim
        dt = sim.dt
        n_end = None if duration is None else int(round(duration / dt))
        wall0 = time.perf_counter()
        next_progress = self.progress_every
        deadline = wall0
        while not self.stop_requested and (n_end is None or sim.tick < n_end):
            seq = self._publish_state()
            if self.lockstep:
                waited = time.perf_counter()
                while not self.stop_requested and self.command_state_seq != seq:
                    if not self._handle(0.05) and time.perf_counter() - waited > 0.5:
                        self._publish_state()  # the state may have been lost: send it again
                        self.resent += 1
                        waited = time.perf_counter()
                if self.stop_requested:
                    break
            else:
                while self._handle(0.0):  # drain what has arrived
                    pass
            if (not self.lockstep and self.last_command_wall is not None and not self.in_fallback
                    and time.perf_counter() - self.last_command_wall > self.command_timeout):
                self.command = self.fallback   # commands stopped: the safe tensions
                self.command_mode = -1
                self.in_fallback = True
                self.fallbacks += 1
            if self.placer is not None and self.command is not None:
                from dexhand.sim.placer import releases

                if self.command_mode >= 0 and releases(self.command_mode):
                    self.placer.release()  # the grasp is made: the object is the fingers' alone
                    self.placer = None
                    self.placer_released_tick = sim.tick
            # The command's mode goes in the recording (as the C++ host records it).
            command = (None if self.command is None else
                       _Command(self.command, self.command_mode))
            if self.pinned and self.command is not None:
                sim.step(command)
                sim.release_object(preload=True)
                self.pinned = False
            else:
                sim.step(command)
            if self.record is None and sim.tick % self.CHUNK_TICKS == 0:
                self._drain()
            if not self.lockstep:
                deadline += dt
                now = time.perf_counter()
                if now - deadline > 0.05:          # a stall: do not try to catch it all up
                    skipped = int((now - deadline) / dt)
                    self.overruns += skipped
                    deadline = now
                while True:                         # wait for the next tick, handling commands
                    left = deadline - time.perf_counter()
                    if left <= 0 or not self._handle(left):
                        break
            if self.log is not None and sim.time >= next_progress:
                next_progress += self.progress_every
                self._report("running")
        if self.record is None:
            self._drain()
        self._report("stopped")
        return 0

    def _drain(self) -> None:
        """Drop the recorded rows (their memory is kept for the next ones)."""
        t0 = time.perf_counter()
        self.sim.drop_recording()
        self.bookkeeping_max = max(self.bookkeeping_max, time.perf_counter() - t0)

    @property
    def clamped(self) -> int:
        return self.sim.command_counters.total

    def _report(self, what: str) -> None:
        if self.log is None:
            return
        rx = self.lc.receiver
        extra = "" if rx is None else (
            f"; {rx.counters['datagrams']} datagrams read ({rx.refused()} refused, "
            f"{rx.counters['unsubscribed']} on other channels; own states "
            f"{'filtered by the kernel' if self.lc.own_filtered else 'read back'})")
        print(report_line(self, what, extra), file=self.log, flush=True)


class _Command:
    """A command for Simulation.step: the tensions and the mode (recorded)."""

    __slots__ = ("tension", "mode")

    def __init__(self, tension, mode: int):
        self.tension, self.mode = tension, mode


class CppSimLcmServer:
    """Runs a dexhand.sim.Simulation as LCM hardware through the C++ host (LcmHandHost):
    no Python per tick (the module doc). The same constructor options, run() and summary as
    SimLcmServer, wall-clock pacing only, plus the real-time levers (rt_priority: SCHED_FIFO
    priority, 0 none; mlock: mlockall; cpu: >= 0 that CPU, -1 the first allowed, -2 none).
    Raises CppHostUnavailable (saying why) where it cannot run."""

    lockstep = False
    resent = 0

    def __init__(self, sim, url: str = DEFAULT_URL, *, log=sys.stderr, progress_every: float = 5.0,
                 pin: bool = True, record=None, command_timeout: float = DEFAULT_COMMAND_TIMEOUT,
                 fallback_tension: float | None = None, rt_priority: int = 0, mlock: bool = False,
                 cpu: int = -2, placer=None):
        from dexhand.bus.udpm import parse_url

        why = cpp_host_unavailable(sim, url, record)
        if why is not None:
            raise CppHostUnavailable(why)
        if not (command_timeout > 0):
            raise ValueError(f"command_timeout must be > 0 s, got {command_timeout}")
        from dexhand._core import LcmHandHost

        u = parse_url(url)
        self.sim = sim
        self.url = url
        self.log = log
        self.progress_every = progress_every
        self.record = record
        self.fallback = fallback_tensions(sim, fallback_tension)
        self.utime0 = int(time.time() * 1e6)
        w = sim.world
        self.host = LcmHandHost(
            w.capi, sim.plant, group=u.group, port=u.port, dt=sim.dt, substeps=w.substeps,
            contacts=bool(sim.record_contacts), command_timeout=float(command_timeout),
            fallback_tension=self.fallback, pin_object=bool(pin and sim.object_id is not None),
            utime0=self.utime0, seed=sim.seed,
            disturbances=[d.wrench_profile() for d in sim.disturbances],
            wrist_rotation=np.asarray(w.wrist_rotation, float), realtime_priority=int(rt_priority),
            lock_memory=bool(mlock), cpu=int(cpu), handle_signals=True,
            placer_constraint=-1 if placer is None or placer.id is None else int(placer.id))
        if placer is not None:
            placer.forget()  # the C++ host removes it (lcm_hand_host.hpp)
        self._counters = self.host.counters

    # the fields report_line reads, from the host's counters
    def _c(self, key):
        return self._counters[key]

    sent = property(lambda self: self._c("sent"))
    received = property(lambda self: self._c("received"))
    malformed = property(lambda self: self._c("malformed"))
    overruns = property(lambda self: self._c("overruns"))
    fallbacks = property(lambda self: self._c("fallbacks"))
    in_fallback = property(lambda self: self._c("in_fallback"))
    clamped = property(lambda self: self._c("clamped"))
    bookkeeping_max = property(lambda self: self._c("bookkeeping_max_s"))
    placer_released_tick = property(lambda self: self._c("placer_released_tick"))

    def request_stop(self, *_args) -> None:
        self.host.stop()

    def close(self) -> None:
        """Close the sockets (the host is gone after this)."""
        self.host = None

    def run(self, duration: float | None = None) -> int:
        """Serve until `duration` simulated seconds have passed (None: until stopped, SIGINT
        or SIGTERM). One call into C++ without the GIL; a Python thread prints the progress."""
        import threading

        sim = self.sim
        end = -1 if duration is None else int(round(duration / sim.dt))
        missing = self.host.acquire_realtime()
        if missing and self.log is not None:
            print(f"[dexhand sim] warning: real-time levers not had: {missing}", file=self.log, flush=True)
        done = threading.Event()
        progress = threading.Thread(target=self._progress, args=(done,), daemon=True)
        progress.start()
        try:
            _, sim.tick = self.host.run(sim.tick, end)
        finally:
            done.set()
            progress.join()
            self.host.release_realtime()
            sim._obs = None
            self._counters = self.host.counters
        self._report("stopped")
        return 0

    def _progress(self, done) -> None:
        next_progress = self.progress_every
        while not done.wait(0.2):
            self._counters = self.host.counters
            if self.log is not None and self._counters["tick"] * self.sim.dt >= next_progress:
                next_progress += self.progress_every
                print(report_line(self, "running", time_s=self._counters["tick"] * self.sim.dt),
                      file=self.log, flush=True)

    def _report(self, what: str) -> None:
        if self.log is None:
            return
        t = self.host.timing
        c = self._counters
        print(report_line(self, what,
                          f"; C++ host: tick p50 {t['compute_p50_us']:.0f} us, p99 {t['compute_p99_us']:.0f} us, "
                          f"max {t['compute_max_us']:.0f} us; wake-up late p99 {t['wakeup_p99_us']:.0f} us, "
                          f"max {t['wakeup_max_us']:.0f} us; {c['late_ticks']} late ticks; "
                          f"{c['datagrams']} datagrams read ({c['datagrams_refused']} refused, "
                          f"{c['datagrams_unsubscribed']} on other channels; own states "
                          f"{'filtered by the kernel' if c['own_filtered'] else 'read back'}), "
                          f"{c['send_errors']} send errors"),
              file=self.log, flush=True)


class CppHostUnavailable(RuntimeError):
    """The C++ host cannot run here (the message says why)."""


def cpp_host_unavailable(sim, url: str, record=None) -> str | None:
    """None when CppSimLcmServer can serve `sim` on `url`, else why not."""
    from dexhand.bus.udpm import parse_url

    try:
        from dexhand._core import LcmHandHost  # noqa: F401
    except ImportError:
        return "this dexhand._core has no LcmHandHost"
    if parse_url(url).provider != "udpm":
        return f"{url} is not udpm:// (the C++ host reads udpm datagrams itself)"
    if record == "memory":
        return "it keeps no recording in memory (stream it, or use the Python host)"
    if sim._pinned is not None:
        return "the object was pinned from Python"
    return sim.lock_step_available()


def make_server(sim, url: str = DEFAULT_URL, *, lockstep: bool = False, python_host: bool = False,
                rt_priority: int = 0, mlock: bool = False, cpu: int = -2, **kwargs):
    """The host for `sim`: the C++ one where it can run, else the Python one (with a
    FastPathWarning saying why, unless the Python host was asked for: lockstep or
    python_host). kwargs: SimLcmServer's (pin, record, command_timeout, fallback_tension, log)."""
    if not (lockstep or python_host):
        why = cpp_host_unavailable(sim, url, kwargs.get("record"))
        if why is None:
            return CppSimLcmServer(sim, url, rt_priority=rt_priority, mlock=mlock, cpu=cpu, **kwargs)
        import warnings

        from dexhand.sim.pybullet_plugin import FastPathWarning

        warnings.warn(f"dexhand sim --lcm: the C++ host cannot run ({why}); stepping in Python "
                      f"each tick instead", FastPathWarning, stacklevel=2)
    if rt_priority or mlock or cpu != -2:
        print("[dexhand sim] warning: --rt-priority, --mlock and --cpu apply to the C++ host "
              "only; the Python host ignores them", file=kwargs.get("log") or sys.stderr, flush=True)
    return SimLcmServer(sim, url, lockstep=lockstep, **kwargs)


# ------------------------------------------------------------------------ command line
def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of `dexhand sim` (registered by dexhand.cli)."""
    parser.add_argument("--lcm", action="store_true",
                        help="serve the simulated hand on LCM as a hardware stand-in (required)")
    parser.add_argument("--url", default=DEFAULT_URL,
                        help=f"LCM URL, must carry ttl=0 (default {DEFAULT_URL})")
    parser.add_argument("--object", default="block",
                        help="bundled object (block, cassette, card, soda_can, sphere, pen), "
                             "a .urdf path, or 'none' (default block)")
    parser.add_argument("--no-grasp", action="store_true",
                        help="do not place the object in a three-finger grasp")
    parser.add_argument("--seed", type=int, default=0, help="seed of the sensor noise (default 0)")
    parser.add_argument("--duration", type=float, default=None,
                        help="stop after this many simulated seconds (default: until SIGINT)")
    parser.add_argument("--lockstep", action="store_true",
                        help="step only when the HAND_COMMAND answering the last HAND_STATE "
                             "(state_seq) arrives, instead of pacing to the wall clock")
    parser.add_argument("--no-pin", action="store_true",
                        help="do not hold the object in place until the first HAND_COMMAND")
    parser.add_argument("--record", metavar="PATH", default=None,
                        help="stream the run's Recording to PATH as it goes (Recording.load "
                             "reads it); without it nothing is kept")
    parser.add_argument("--command-timeout", type=float, default=DEFAULT_COMMAND_TIMEOUT, metavar="S",
                        help="fall back to the pretension when no HAND_COMMAND came for S "
                             f"seconds (default {DEFAULT_COMMAND_TIMEOUT}: above the daemon's "
                             "ride-through and this VM's stalls; wall-clock pacing only)")
    parser.add_argument("--fallback-tension", type=float, default=None, metavar="N",
                        help="the fall-back tension (default ControllerConfig().pretension, 2 N)")
    parser.add_argument("--gui", action="store_true", help="pybullet GUI (if a display exists)")
    parser.add_argument("--rt-priority", type=int, default=0, metavar="P",
                        help="run the C++ host's loop under SCHED_FIFO priority P (1-99; default 0: "
                             "normal scheduling); said at start if not allowed")
    parser.add_argument("--mlock", action="store_true",
                        help="lock the process's memory (mlockall) while the C++ host runs")
    parser.add_argument("--cpu", type=int, default=-2, metavar="N",
                        help="pin the C++ host's loop to CPU N (-1: the first allowed; default -2: "
                             "no pin)")
    parser.add_argument("--python-host", action="store_true",
                        help="step in Python each tick (the fall-back host) even where the C++ "
                             "host can run")


def cli_main(args: argparse.Namespace) -> int:
    """`dexhand sim --lcm ...`: see the module doc."""
    if not args.lcm:
        raise ValueError("dexhand sim: only the LCM host exists so far: pass --lcm "
                         "(in-process runs: dexhand.sim.Simulation from Python)")
    if args.duration is not None and not args.duration > 0:
        raise ValueError(f"--duration must be > 0 seconds, got {args.duration}")
    check_url(args.url)
    if not args.command_timeout > 0:
        raise ValueError(f"--command-timeout must be > 0 s, got {args.command_timeout}")
    if not 0 <= args.rt_priority <= 99:
        raise ValueError(f"--rt-priority must be in [0, 99], got {args.rt_priority}")
    if args.cpu < -2:
        raise ValueError(f"--cpu must be a CPU number, -1 (the first allowed) or -2 (no pin), "
                         f"got {args.cpu}")
    if args.fallback_tension is not None and not (np.isfinite(args.fallback_tension)
                                                  and args.fallback_tension >= 0):
        raise ValueError(f"--fallback-tension must be a finite number >= 0 N, got "
                         f"{args.fallback_tension}")
    from pathlib import Path

    from dexhand.sim import Simulation

    if args.record:
        parent = Path(args.record).resolve().parent
        if not parent.is_dir() or not os.access(parent, os.W_OK):
            raise ValueError(f"--record {args.record}: {parent} is not a writable directory")
    obj = None if args.object.lower() == "none" else args.object
    sim = Simulation(obj, seed=args.seed, grasp=not args.no_grasp, gui=args.gui)
    try:
        if args.record:
            try:
                sim.stream_recording(args.record)
            except OSError as e:
                raise ValueError(f"--record {args.record}: {e}") from e
        server = make_server(sim, args.url, lockstep=args.lockstep, python_host=args.python_host,
                             rt_priority=args.rt_priority, mlock=args.mlock, cpu=args.cpu,
                             pin=not args.no_pin, record="stream" if args.record else None,
                             command_timeout=args.command_timeout,
                             fallback_tension=args.fallback_tension)
        old_int = signal.signal(signal.SIGINT, server.request_stop)
        old_term = signal.signal(signal.SIGTERM, server.request_stop)
        print(f"[dexhand sim] serving {obj or 'no object'} (seed {args.seed}) on {args.url}, "
              f"{'lock-step on state_seq' if args.lockstep else 'paced to the wall clock'} "
              f"({'C++' if isinstance(server, CppSimLcmServer) else 'Python'} host); "
              f"HAND_STATE, OBJECT_STATE out, HAND_COMMAND in; Ctrl-C stops",
              file=sys.stderr, flush=True)
        try:
            status = server.run(args.duration)
        finally:
            signal.signal(signal.SIGINT, old_int)
            signal.signal(signal.SIGTERM, old_term)
        if args.record:
            n = sim.close_recording_stream()
            print(f"[dexhand sim] recording streamed to {args.record} ({n} ticks)", file=sys.stderr)
        return status
    finally:
        sim.close()
