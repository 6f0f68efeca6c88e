"""`python -m dexhand.bus.logger`: the project's LCM logger (what `dexhand record`, the demo
and the end-to-end tests run instead of the wheel's lcm-logger, whose LCM 1.5.3 receive path
two hostile datagrams crash; see dexhand.bus.udpm). It writes the LCM event-log format
(lcm.EventLog), so lcm-logplayer, lcm-spy and dexhand.bus.logs read its logs.

Usage: python -m dexhand.bus.logger --url URL [--channels REGEX] [--duration S] LOG
SIGINT / SIGTERM: close the log and exit 0 (exit 2 on a bad URL or an unwritable LOG).
"""

from __future__ import annotations

import argparse
import signal
import sys

from dexhand.bus import udpm


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m dexhand.bus.logger", description=__doc__.split("\n\n")[0])
    p.add_argument("log")
    p.add_argument("--url", default=udpm.DEFAULT_URL)
    p.add_argument("--channels", default=".*")
    p.add_argument("--duration", type=float, default=None)
    args = p.parse_args(argv)
    stop = {"now": False}

    def on_signal(*_):
        stop["now"] = True

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    try:
        udpm.check_url(args.url)
        counts = udpm.run_logger(args.url, args.log, args.channels, args.duration,
                                 stop=lambda: stop["now"])
    except (ValueError, OSError) as e:
        print(f"dexhand logger: error: {e}", file=sys.stderr)
        return 2
    print(f"[dexhand logger] {args.log}: {counts.get('events', 0)} events; "
          f"{counts.get('datagrams', 0)} datagrams, refused "
          + ", ".join(f"{k} {counts.get(k, 0)}" for k in ("bad_header", "bad_channel", "too_large",
                                                         "bad_fragment")),
          file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
