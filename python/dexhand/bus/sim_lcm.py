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
object is free from the start and falls if nothing holds it).

Command watchdog (wall-clock pacing, as a hardware driver would): when no HAND_COMMAND
has arrived for --command-timeout seconds (default 0.1) after the first one, the tensions
fall back to the pretension (--fallback-tension, default ControllerConfig().pretension =
2 N, clamped to the tendon limits) until commands come again; each fall-back is counted.

Recording: nothing is kept without --record (the simulator's rows are dropped every
100 ticks, their memory reused); with --record PATH every tick is written to PATH as it
goes (C++ Recorder stream, 1 MiB buffered; Recording.load reads it) and only the current
tick is kept. Either way memory is bounded for runs of hours; the longest drop of the
rows is reported (max, ms).

The LCM URL must carry ttl=0 (DESIGN.md: no packet leaves the machine); commands are
received through dexhand.bus.udpm (no packet can crash it). SIGINT or SIGTERM stop it
cleanly (exit status 0) with a summary.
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


class SimLcmServer:
    """Runs a dexhand.sim.Simulation as LCM hardware (see the module doc)."""

    CHUNK_TICKS = 100  # rows drained (streamed or dropped) at a time

    def __init__(self, sim, url: str = DEFAULT_URL, *, lockstep: bool = False,
                 log=sys.stderr, progress_every: float = 5.0, pin: bool = True,
                 record=None, command_timeout: float = 0.1,
                 fallback_tension: float | None = None):
        """record: None (keep nothing: drop the rows every CHUNK_TICKS), "stream" (the
        Simulation streams to a file: see Simulation.stream_recording), or "memory" (keep
        everything in the Simulation, for short in-process runs)."""
        import dexhand
        from dexhand.bus.udpm import Bus

        self.sim = sim
        self.url = check_url(url)
        self.lc = Bus(self.url)  # receives through UdpmReceiver: no packet crashes it
        self.lockstep = lockstep
        self.log = log
        self.progress_every = progress_every
        self.stop_requested = False
        self.command: np.ndarray | None = None
        self.command_state_seq = -1
        self.received = 0
        self.malformed = 0
        self.overruns = 0
        self.sent = 0
        self.resent = 0
        if not (command_timeout > 0):
            raise ValueError(f"command_timeout must be > 0 s, got {command_timeout}")
        self.record = record
        self.command_timeout = command_timeout
        pre = dexhand.ControllerConfig().pretension if fallback_tension is None else fallback_tension
        lo, hi = (np.asarray(a, float) for a in sim.hand.tension_limits())
        self.fallback = np.clip(np.full(sim.hand.num_tendons, float(pre)), lo, hi)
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
                self.in_fallback = True
                self.fallbacks += 1
            if self.pinned and self.command is not None:
                sim.step(self.command)
                sim.release_object(preload=True)
                self.pinned = False
            else:
                sim.step(self.command)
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

    def _report(self, what: str) -> None:
        if self.log is None:
            return
        c = self.sim.command_counters
        print(f"[dexhand sim] {what}: t = {self.sim.time:.3f} s, {self.sent} states sent, "
              f"{self.received} commands received ({self.malformed} malformed, "
              f"{c.total} bad tension entries clamped), {self.overruns} ticks overrun"
              + (f", {self.resent} states re-sent" if self.lockstep else "")
              + f"; command watchdog: {self.fallbacks} fall-backs to {self.fallback[0]:g} N"
              + (" (now)" if self.in_fallback else "")
              + f"; recording bookkeeping max {self.bookkeeping_max * 1e3:.2f} ms",
              file=self.log, flush=True)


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
    parser.add_argument("--command-timeout", type=float, default=0.1, metavar="S",
                        help="fall back to the pretension when no HAND_COMMAND came for S "
                             "seconds (default 0.1; wall-clock pacing only)")
    parser.add_argument("--fallback-tension", type=float, default=None, metavar="N",
                        help="the fall-back tension (default ControllerConfig().pretension, 2 N)")
    parser.add_argument("--gui", action="store_true", help="pybullet GUI (if a display exists)")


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
        server = SimLcmServer(sim, args.url, lockstep=args.lockstep, pin=not args.no_pin,
                              record="stream" if args.record else None,
                              command_timeout=args.command_timeout,
                              fallback_tension=args.fallback_tension)
        old_int = signal.signal(signal.SIGINT, server.request_stop)
        old_term = signal.signal(signal.SIGTERM, server.request_stop)
        print(f"[dexhand sim] serving {obj or 'no object'} (seed {args.seed}) on {args.url}, "
              f"{'lock-step on state_seq' if args.lockstep else 'paced to the wall clock'}; "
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
