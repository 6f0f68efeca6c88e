#!/usr/bin/env python3
"""Hostile LCM udpm traffic against dexhand's receivers (issue 12), to a multicast group on
this machine only: IP_MULTICAST_TTL 0 (no packet leaves the host), loopback delivery on,
bounded in count and in time.

Kinds (--kind):
  claim         fragment headers (131 bytes) claiming --claim bytes (default 256 MiB) on
                --channel: LCM 1.5.3 allocates the claimed size per packet
  unterminated  a valid 300-byte message, then a short datagram whose channel is not
                NUL-terminated: LCM 1.5.3 computes a payload size of (uint32)-1 and its
                Python receivers crash
  mixed         both, plus random bytes, bad magic, fragments outside their message,
                over-long channels, truncated headers (a flood)

Usage: .venv/bin/python scripts/hostile_udpm.py --url 'udpm://239.255.76.67:7667?ttl=0' --kind mixed \\
         --count 100000 [--rate HZ (0: as fast as it goes)] [--max-seconds 120]
Prints what it sent (packets, seconds, rate).
"""

from __future__ import annotations

import argparse
import random
import socket
import struct
import sys
import time

MAGIC_SHORT, MAGIC_LONG = 0x4C433032, 0x4C433033


def claim_packet(seqno: int, claim: int, channel: bytes) -> bytes:
    head = struct.pack(">IIIIHH", MAGIC_LONG, seqno, claim, 0, 0, 2) + channel + b"\0"
    return head + b"\xab" * max(0, 131 - len(head))


def unterminated_pair(seqno: int, channel: bytes) -> list[bytes]:
    good = struct.pack(">II", MAGIC_SHORT, seqno) + channel + b"\0" + b"\x01" * 300
    bad = struct.pack(">II", MAGIC_SHORT, seqno + 1) + channel  # no NUL, nothing after
    return [good, bad]


def mixed(rng: random.Random, seqno: int, claim: int, channel: bytes) -> list[bytes]:
    k = rng.randrange(8)
    if k == 0:
        return [claim_packet(seqno, claim, channel)]
    if k == 1:
        return unterminated_pair(seqno, channel)
    if k == 2:
        return [rng.randbytes(rng.randrange(1, 1400))]
    if k == 3:
        return [struct.pack(">II", 0xDEADBEEF, seqno) + channel + b"\0" + rng.randbytes(64)]
    if k == 4:  # a fragment past the end of its claimed message
        return [struct.pack(">IIIIHH", MAGIC_LONG, seqno, 1000, 990, 1, 2) + rng.randbytes(100)]
    if k == 5:  # a channel longer than 63 bytes
        return [struct.pack(">II", MAGIC_SHORT, seqno) + b"X" * 80 + b"\0" + rng.randbytes(32)]
    if k == 6:  # truncated headers
        return [struct.pack(">I", MAGIC_LONG) + rng.randbytes(rng.randrange(0, 15))]
    # a fragment 0 of a never-completed message of plausible size (fills reassembly slots)
    return [struct.pack(">IIIIHH", MAGIC_LONG, seqno, 60000, 0, 0, 50) + channel + b"\0" +
            rng.randbytes(1000)]


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--url", default="udpm://239.255.76.67:7667?ttl=0")
    p.add_argument("--kind", choices=("claim", "unterminated", "mixed"), default="mixed")
    p.add_argument("--count", type=int, default=1, help="packets (or pairs) to send")
    p.add_argument("--rate", type=float, default=0.0, help="per second (0: as fast as possible)")
    p.add_argument("--claim", type=int, default=1 << 28, help="claimed message size (bytes)")
    p.add_argument("--channel", default="HAND_COMMAND")
    p.add_argument("--max-seconds", type=float, default=120.0, help="stop after this long")
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args(argv)
    from dexhand.bus.udpm import parse_url  # the same URL rule: ttl=0 only

    u = parse_url(args.url)
    if u.provider != "udpm":
        raise SystemExit("hostile_udpm: a udpm URL is needed")
    if not (0 < args.count <= 10_000_000 and 0 < args.max_seconds <= 7200):
        raise SystemExit("hostile_udpm: --count in 1..1e7 and --max-seconds in (0, 7200]")
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM, socket.IPPROTO_UDP)
    s.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 0)
    s.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_LOOP, 1)
    s.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_IF, socket.inet_aton("127.0.0.1"))
    dest = (u.group, u.port)
    rng = random.Random(args.seed)
    channel = args.channel.encode()
    t0 = time.perf_counter()
    end = t0 + args.max_seconds
    sent = errors = 0
    for i in range(args.count):
        if args.kind == "claim":
            pkts = [claim_packet(i, args.claim, channel)]
        elif args.kind == "unterminated":
            pkts = unterminated_pair(2 * i, channel)
        else:
            pkts = mixed(rng, i, args.claim, channel)
        for b in pkts:
            try:
                s.sendto(b, dest)
                sent += 1
            except OSError:
                errors += 1  # ENOBUFS under a flood: counted, not fatal
        if args.rate > 0:
            wait = t0 + (i + 1) / args.rate - time.perf_counter()
            if wait > 0:
                time.sleep(wait)
        if time.perf_counter() > end:
            break
    dt = time.perf_counter() - t0
    print(f"[hostile_udpm] {args.kind}: {sent} packets to {dest[0]}:{dest[1]} in {dt:.2f} s "
          f"({sent / max(dt, 1e-9):.0f}/s), {errors} send errors")
    return 0


if __name__ == "__main__":
    sys.exit(main())
