"""`dexhand spy`, `dexhand record` and `dexhand daemon`: the LCM tools with the project's types.

- spy:    lcm-spy from the lcm wheel with dexhand_lcm.jar (installed with the package as
          dexhand/java/dexhand_lcm.jar) on its CLASSPATH, so every channel decodes.
- record: the project's logger (dexhand.bus.logger: the LCM log format, 4 MiB receive
          buffer, received through dexhand.bus.udpm so that no packet crashes it; the wheel's
          lcm-logger writes the same format but two hostile datagrams crash it).
- daemon: runs the dexhand-daemon executable (dexhand/bin/dexhand-daemon in the package,
          or build/cpp/apps/dexhand-daemon) with the bundled hand and config by default.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
from pathlib import Path

from dexhand.bus import procs

JAR_NAMES = ("java/dexhand_lcm.jar",)


def jar_path() -> Path:
    """dexhand_lcm.jar: in the installed package, or in the build tree."""
    pkg = Path(procs.__file__).resolve().parent.parent
    candidates = [pkg / "java" / "dexhand_lcm.jar"]
    candidates += [r / "build" / "lcm_types" / "dexhand_lcm.jar" for r in procs._REPO_GUESS]
    for c in candidates:
        if c.is_file():
            return c
    raise FileNotFoundError("dexhand_lcm.jar not found (looked at " +
                            ", ".join(map(str, candidates)) + "); run scripts/build")


def spy_command(url: str) -> tuple[list[str], dict]:
    env = dict(os.environ)
    env["CLASSPATH"] = str(jar_path()) + (os.pathsep + env["CLASSPATH"] if env.get("CLASSPATH") else "")
    return [str(procs.lcm_bin("lcm-spy")), "--lcm-url", procs.with_recv_buf(url)], env


def add_spy_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--url", default=procs.DEFAULT_URL, help=f"LCM URL with ttl=0 (default {procs.DEFAULT_URL})")


def spy_main(args: argparse.Namespace) -> int:
    """`dexhand spy`: lcm-spy with the dexhand types on its classpath."""
    from dexhand.bus.sim_lcm import check_url

    cmd, env = spy_command(check_url(args.url))
    print(f"[dexhand spy] CLASSPATH={env['CLASSPATH']} {' '.join(cmd)}", file=sys.stderr)
    try:
        return subprocess.call(cmd, env=env)
    except KeyboardInterrupt:
        return 0


def add_record_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("log", help="output log file (overwritten)")
    p.add_argument("--url", default=procs.DEFAULT_URL, help=f"LCM URL with ttl=0 (default {procs.DEFAULT_URL})")
    p.add_argument("--channels", default=".*", help="channel regex (default all)")
    p.add_argument("--duration", type=float, default=None, help="stop after S seconds (default: Ctrl-C)")


def record_main(args: argparse.Namespace) -> int:
    """`dexhand record LOG`: record the bus into an LCM log (fails if LOG cannot be written)."""
    from dexhand.bus import udpm

    udpm.check_url(args.url)
    if args.duration is not None and not args.duration > 0:
        raise ValueError(f"--duration must be > 0 s, got {args.duration}")
    parent = Path(args.log).resolve().parent
    if not parent.is_dir() or not os.access(parent, os.W_OK):
        raise ValueError(f"dexhand record: cannot write {args.log}: {parent} is not a writable "
                         f"directory")
    print(f"[dexhand record] logging {args.channels} on {args.url} to {args.log}", file=sys.stderr)
    try:
        counts = udpm.run_logger(procs.with_recv_buf(args.url), args.log, args.channels,
                                 args.duration)
    except KeyboardInterrupt:
        return 0
    except OSError as e:
        raise ValueError(f"dexhand record: cannot write {args.log}: {e}") from e
    print(f"[dexhand record] {counts.get('events', 0)} events written to {args.log}", file=sys.stderr)
    return 0


def add_daemon_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--urdf", default=None, help="hand URDF (default: the bundled Utah-MIT hand)")
    p.add_argument("--config", default=None, help="daemon YAML (default: the bundled config/daemon.yaml)")
    p.add_argument("--lcm-url", default=None, help="LCM URL with ttl=0 (default from the config)")
    p.add_argument("--rate", type=float, default=None, help="loop rate (Hz)")
    p.add_argument("--duration", type=float, default=None, help="stop after S seconds")


def daemon_main(args: argparse.Namespace) -> int:
    """`dexhand daemon`: run dexhand-daemon (see `dexhand-daemon --help`)."""
    cmd = [str(procs.daemon_path()), "--urdf", str(args.urdf or procs.default_urdf()),
           "--config", str(args.config or procs.default_config())]
    if args.lcm_url:
        cmd += ["--lcm-url", args.lcm_url]
    if args.rate is not None:          # 0 is a value (the daemon refuses it), not "unset"
        cmd += ["--rate", str(args.rate)]
    if args.duration is not None:
        cmd += ["--duration", str(args.duration)]
    try:
        return subprocess.call(cmd)
    except KeyboardInterrupt:
        return 0


def register(sub) -> None:
    """Add daemon, task, spy, record and plot to the `dexhand` sub-command parser."""
    from dexhand.bus import logs, task_client

    for name, add, func in (("daemon", add_daemon_arguments, daemon_main),
                            ("task", task_client.add_arguments, task_client.cli_main),
                            ("spy", add_spy_arguments, spy_main),
                            ("record", add_record_arguments, record_main),
                            ("plot", logs.add_plot_arguments, logs.plot_main)):
        doc = func.__doc__ or name
        p = sub.add_parser(name, help=doc.splitlines()[0], description=doc)
        add(p)
        p.set_defaults(func=func)
