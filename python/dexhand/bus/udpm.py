"""LCM on udpm with our own receiving side (the Python twin of cpp/src/io/udpm_receiver.cpp).

Why: LCM 1.5.3's receive path (lcm_udpm.c) crashes any receiver on two datagrams (a
short one whose channel is not NUL-terminated, after a longer one: strlen runs past the
datagram and the payload size becomes (uint32)-1), and allocates whatever size a fragment
header claims, up to 256 MiB (issue 12). Here datagrams are read from our own socket: a
channel must end inside its datagram and be 1..63 bytes, a message above
``max_message_bytes`` is refused before anything is stored, a fragment must fit its
message, and at most ``slots`` messages are reassembled at once (the oldest is evicted).
Every refusal is counted in ``counters``. Publishing stays with LCM: an lcm.LCM that never
subscribes or handles opens no receive socket.

Wire format (LCM's "UDP Multicast Protocol Description"), big-endian:
  short:    "LC02", u32 seqno, channel NUL, payload
  fragment: "LC03", u32 seqno, u32 msg_size, u32 fragment_offset, u16 fragment_no,
            u16 fragments_in_msg, [channel NUL in fragment 0], payload bytes
"""

from __future__ import annotations

import select
import socket
import struct
import time
from collections import Counter
from dataclasses import dataclass, field

DEFAULT_URL = "udpm://239.255.76.67:7667?ttl=0"
RECV_BUF = 4 * 1024 * 1024
MAX_CHANNEL = 63            # lcm.h LCM_MAX_CHANNEL_NAME_LENGTH
_MAGIC_SHORT = 0x4C433032   # "LC02"
_MAGIC_LONG = 0x4C433033    # "LC03"
_LONG = struct.Struct(">IIIIHH")


_TIMEVAL = struct.Struct("@ll")
_SO_TIMESTAMP = getattr(socket, "SO_TIMESTAMP", 29)  # Linux's value; Python 3.11 lacks the name
_CMSG_TIMEVAL = socket.CMSG_SPACE(_TIMEVAL.size)
_SO_ATTACH_FILTER = getattr(socket, "SO_ATTACH_FILTER", 26)  # Linux's value


def _timeval_utime(ancdata) -> int:
    for level, kind, data in ancdata:
        if level == socket.SOL_SOCKET and kind == _SO_TIMESTAMP and len(data) >= _TIMEVAL.size:
            sec, usec = _TIMEVAL.unpack_from(data)
            return sec * 1_000_000 + usec
    return int(time.time() * 1e6)


@dataclass
class LcmUrl:
    provider: str
    group: str = "239.255.76.67"
    port: int = 7667
    options: dict = field(default_factory=dict)


def parse_url(url: str) -> LcmUrl:
    """Parse an LCM URL as LCM 1.5 does (lcm.c lcm_parse_url) and refuse what it would read
    differently from us or what lets a packet leave the machine: only memq:// or
    udpm://GROUP[:PORT]?ttl=0[&recv_buf_size=N]; a repeated option (LCM keeps the last, so
    ``ttl=0&ttl=1`` sends with TTL 1), a second '?', an unknown option, an option without
    '=' and a ttl other than exactly "0" are refused. The same rule as parse_lcm_url in C++.
    """
    def bad(why: str) -> ValueError:
        return ValueError(f"LCM URL {url!r}: {why} (allowed: memq:// or "
                          f"udpm://GROUP:PORT?ttl=0[&recv_buf_size=N], e.g. {DEFAULT_URL})")

    if "://" not in url:
        raise bad("no provider:// part")
    provider, rest = url.split("://", 1)
    if provider == "memq":
        if rest:
            raise bad("memq:// takes no network or options")
        return LcmUrl("memq")
    if provider != "udpm":
        raise bad("only udpm (with ttl=0) or memq are allowed")
    parts = rest.split("?")
    if len(parts) > 2:
        raise bad("more than one '?' (LCM reads each part as options)")
    u = LcmUrl("udpm")
    if parts[0]:
        group, _, port = parts[0].partition(":")
        try:
            packed = socket.inet_aton(group)
        except OSError:
            packed = b"\0"
        if packed[0] >> 4 != 0xE:
            raise bad(f"{group!r} is not an IPv4 multicast group")
        u.group = group
        if _:
            if not (port.isdigit() and len(port) <= 9 and 1 <= int(port) <= 65535):
                raise bad(f"port {port!r} is not a number in 1..65535")
            u.port = int(port)
    if len(parts) == 2:
        for kv in parts[1].split("&"):
            key, eq, value = kv.partition("=")
            if not key or not eq:
                raise bad(f"option {kv!r} is not key=value")
            if key not in ("ttl", "recv_buf_size"):
                raise bad(f"unknown option {key!r}")
            if key in u.options:
                raise bad(f"option {key!r} given twice (LCM would use the last one)")
            if key == "recv_buf_size" and not (value.isdigit() and len(value) <= 9):
                raise bad(f"recv_buf_size {value!r} is not a number of bytes")
            u.options[key] = value
    if u.options.get("ttl") != "0":
        raise bad("must carry ttl=0 (no packet may leave the machine)")
    return u


def check_url(url: str) -> str:
    """parse_url, returning the URL unchanged."""
    parse_url(url)
    return url


class _Slot:
    __slots__ = ("key", "size", "fragments", "remaining", "channel", "data", "age")

    def __init__(self, size: int):
        self.key = None
        self.size = 0
        self.fragments = 0
        self.remaining = 0
        self.channel = None
        self.data = bytearray(size)
        self.age = 0


class UdpmReceiver:
    """Receives LCM udpm messages on our own socket, with bounded buffers (module doc)."""

    def __init__(self, group: str, port: int, *, max_message_bytes: int = 64 * 1024,
                 slots: int = 4, recv_buf: int = RECV_BUF, timestamps: bool = False):
        self.max_message_bytes = max_message_bytes
        # Kernel receive time (SO_TIMESTAMP) of the last datagram read, in us since the
        # epoch, as lcm-logger stamps its events; with timestamps=False, the read time.
        self.timestamps = timestamps
        self.recv_utime = 0
        self.handlers: dict[str, list] = {}
        self.any_handlers: list = []
        self.counters: Counter = Counter()
        self._slots = [_Slot(max_message_bytes) for _ in range(max(1, slots))]
        self._clock = 0
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM, socket.IPPROTO_UDP)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        if hasattr(socket, "SO_REUSEPORT"):
            self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEPORT, 1)
        if recv_buf > 0:
            self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, recv_buf)
        self.sock.bind(("", port))
        mreq = socket.inet_aton(group) + socket.inet_aton("0.0.0.0")
        try:
            self.sock.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP, mreq)
        except OSError as e:
            self.sock.close()
            raise OSError(f"udpm {group}:{port}: cannot join the group ({e}); is multicast "
                          f"routed to lo? scripts/bootstrap does it") from e
        if timestamps:
            self.sock.setsockopt(socket.SOL_SOCKET, _SO_TIMESTAMP, 1)
        self.sock.setblocking(False)

    def subscribe(self, channel: str, handler) -> None:
        """handler(channel, data) for every message on ``channel`` (exact name; '.*' = all)."""
        if channel == ".*":
            self.any_handlers.append(handler)
        else:
            self.handlers.setdefault(channel, []).append(handler)

    def fileno(self) -> int:
        return self.sock.fileno()

    def close(self) -> None:
        self.sock.close()

    def _wanted(self, channel: str) -> bool:
        return bool(self.any_handlers) or channel in self.handlers

    def _dispatch(self, channel: str, data: bytes) -> int:
        self.counters["messages"] += 1
        for h in self.handlers.get(channel, ()):
            h(channel, data)
        for h in self.any_handlers:
            h(channel, data)
        return 1

    @staticmethod
    def _channel(buf, start: int):
        """(channel, end) of the NUL-terminated channel at start, or None."""
        end = buf.find(b"\0", start, start + MAX_CHANNEL + 1)
        if end <= start:
            return None
        try:
            return buf[start:end].decode("ascii"), end
        except UnicodeDecodeError:
            return None

    def on_datagram(self, d: bytes, sender=("127.0.0.1", 0)) -> int:
        """Parse one datagram; 1 if a complete message was dispatched, else 0."""
        c = self.counters
        c["datagrams"] += 1
        if len(d) < 8:
            c["bad_header"] += 1
            return 0
        magic, seqno = struct.unpack_from(">II", d, 0)
        if magic == _MAGIC_SHORT:
            ch = self._channel(d, 8)
            if ch is None:
                c["bad_channel"] += 1
                return 0
            channel, end = ch
            if not self._wanted(channel):
                c["unsubscribed"] += 1
                return 0
            return self._dispatch(channel, bytes(d[end + 1:]))
        if magic != _MAGIC_LONG or len(d) < _LONG.size:
            c["bad_header"] += 1
            return 0
        _, seqno, size, offset, no, count = _LONG.unpack_from(d, 0)
        if count == 0 or no >= count or size == 0:
            c["bad_header"] += 1
            return 0
        if size > self.max_message_bytes:
            c["too_large"] += 1
            return 0
        start = _LONG.size
        channel = None
        if no == 0:
            ch = self._channel(d, start)
            if ch is None:
                c["bad_channel"] += 1
                return 0
            channel, end = ch
            start = end + 1
        n = len(d) - start
        if offset + n > size:
            c["bad_fragment"] += 1
            return 0
        key = (sender, seqno)
        slot = next((s for s in self._slots if s.key == key), None)
        if slot is not None and (slot.size != size or slot.fragments != count):
            slot.key = None
            c["bad_fragment"] += 1
            slot = None
        if slot is None:
            slot = min(self._slots, key=lambda s: (s.key is not None, s.age))
            if slot.key is not None:
                c["evicted"] += 1
            slot.key, slot.size, slot.fragments, slot.remaining = key, size, count, count
            slot.channel = None
        self._clock += 1
        slot.age = self._clock
        if no == 0:
            if not self._wanted(channel):
                slot.key = None
                c["unsubscribed"] += 1
                return 0
            slot.channel = channel
        slot.data[offset:offset + n] = d[start:]
        slot.remaining -= 1
        if slot.remaining > 0:
            return 0
        slot.key = None
        if slot.channel is None:
            c["bad_fragment"] += 1
            return 0
        return self._dispatch(slot.channel, bytes(slot.data[:size]))

    def handle_pending(self, limit: int = 1024) -> int:
        """Read every queued datagram (up to limit) without waiting; messages dispatched."""
        got = 0
        for _ in range(limit):
            try:
                if self.timestamps:
                    d, anc, _flags, sender = self.sock.recvmsg(65536, _CMSG_TIMEVAL)
                    self.recv_utime = _timeval_utime(anc)
                else:
                    d, sender = self.sock.recvfrom(65536)
                    self.recv_utime = int(time.time() * 1e6)
            except (BlockingIOError, InterruptedError):
                break
            got += self.on_datagram(d, sender)
        return got

    def handle_timeout(self, timeout_ms: float) -> int:
        """Wait up to timeout_ms for a datagram, then handle what is queued."""
        ready, _, _ = select.select([self.sock], [], [], max(0.0, timeout_ms) / 1000.0)
        return self.handle_pending() if ready else 0

    def refused(self) -> int:
        c = self.counters
        return c["bad_header"] + c["bad_channel"] + c["too_large"] + c["bad_fragment"]

    def ignore_source_port(self, port: int) -> bool:
        """Have the kernel drop datagrams whose UDP source port is ``port`` before they are
        queued (a classic BPF socket filter; the C++ UdpmReceiver::ignore_source_port): a
        process does not read back what its own UdpmSender sent (multicast loop). False if
        the kernel refused the filter (nothing changes then)."""
        import ctypes

        # ldh [0] (a UDP socket's filter sees the UDP header first: the source port);
        # jeq port ? drop : keep all
        ins = struct.Struct("=HBBI")
        code = b"".join((ins.pack(0x28, 0, 0, 0), ins.pack(0x15, 0, 1, port),
                         ins.pack(0x06, 0, 0, 0), ins.pack(0x06, 0, 0, 0xFFFFFFFF)))
        buf = ctypes.create_string_buffer(code, len(code))
        prog = struct.pack("@HP", 4, ctypes.addressof(buf))  # struct sock_fprog
        try:
            self.sock.setsockopt(socket.SOL_SOCKET, _SO_ATTACH_FILTER, prog)
        except OSError:
            return False
        return True


class UdpmSender:
    """LCM short messages (one datagram, "LC02") from a bound socket with TTL 0 and
    multicast loop on, as LCM's publisher sends them (the C++ UdpmSender's twin); its
    ``port`` is known, so the same process's receiver can ignore what it sent."""

    def __init__(self, group: str, port: int):
        self.to = (group, port)
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM, socket.IPPROTO_UDP)
        self.sock.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 0)
        self.sock.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_LOOP, 1)
        self.sock.bind(("0.0.0.0", 0))
        self.port = self.sock.getsockname()[1]
        self.seqno = 0

    @staticmethod
    def fits(channel: str, size: int) -> bool:
        return 8 + len(channel) + 1 + size <= 65507

    def publish(self, channel: str, data: bytes) -> None:
        head = struct.pack(">II", _MAGIC_SHORT, self.seqno) + channel.encode("ascii") + b"\0"
        self.seqno = (self.seqno + 1) & 0xFFFFFFFF
        self.sock.sendto(head + data, self.to)

    def close(self) -> None:
        self.sock.close()


class Bus:
    """LCM publishing plus receiving: on udpm through UdpmReceiver, on memq through LCM.
    The methods the project used on lcm.LCM: publish, subscribe(channel, handler(channel,
    data)), fileno, handle, handle_timeout(ms)."""

    def __init__(self, url: str = DEFAULT_URL, *, skip_own: bool = False, **receiver_options):
        """skip_own (udpm): publish one-datagram messages through our own UdpmSender and
        have the kernel drop them from our receiver (the simulator does not read back its
        own HAND_STATE and OBJECT_STATE); larger messages still go through LCM."""
        import lcm

        self.url = check_url(url)
        parsed = parse_url(url)
        self._lcm = lcm.LCM(url)
        self.receiver = None
        self.sender = None
        self.own_filtered = False
        if parsed.provider == "udpm":
            opts = dict(receiver_options)
            if "recv_buf_size" in parsed.options:
                opts.setdefault("recv_buf", int(parsed.options["recv_buf_size"]))
            self.receiver = UdpmReceiver(parsed.group, parsed.port, **opts)
            if skip_own:
                self.sender = UdpmSender(parsed.group, parsed.port)
                self.own_filtered = self.receiver.ignore_source_port(self.sender.port)

    def publish(self, channel: str, data: bytes) -> None:
        if self.sender is not None and UdpmSender.fits(channel, len(data)):
            self.sender.publish(channel, data)
        else:
            self._lcm.publish(channel, data)

    def subscribe(self, channel: str, handler) -> None:
        if self.receiver is not None:
            self.receiver.subscribe(channel, handler)
        else:
            self._lcm.subscribe(channel, handler)

    def fileno(self) -> int:
        return self.receiver.fileno() if self.receiver is not None else self._lcm.fileno()

    def handle(self) -> int:
        """Wait for the next datagram (or message on memq), then handle what has arrived."""
        if self.receiver is None:
            self._lcm.handle()
            return 1
        select.select([self.receiver.sock], [], [])
        return self.receiver.handle_pending()

    def handle_timeout(self, timeout_ms: float) -> int:
        if self.receiver is None:
            return self._lcm.handle_timeout(int(timeout_ms))
        return self.receiver.handle_timeout(timeout_ms)

    def refused(self) -> int:
        return self.receiver.refused() if self.receiver is not None else 0

    def close(self) -> None:
        if self.receiver is not None:
            self.receiver.close()
        if self.sender is not None:
            self.sender.close()


def run_logger(url: str, path: str, channels: str = ".*", duration: float | None = None,
               flush_interval: float = 0.05, stop=None) -> dict:
    """Record every message matching the ``channels`` regex into an LCM event log (the
    format lcm-logger writes, through lcm.EventLog), receiving through UdpmReceiver so that
    no packet can crash or bloat it. Stops after ``duration`` s or when stop() is true.
    Returns the counters."""
    import re

    import lcm

    rx_url = parse_url(url)
    if rx_url.provider != "udpm":
        raise ValueError(f"the logger records udpm only, not {url!r}")
    pattern = re.compile(channels)
    rx = UdpmReceiver(rx_url.group, rx_url.port, timestamps=True,
                      recv_buf=int(rx_url.options.get("recv_buf_size", RECV_BUF)))
    # The log appears once the socket has joined the group: a caller may wait for the file.
    try:
        log = lcm.EventLog(path, "w", overwrite=True)
    except Exception:
        rx.close()
        raise
    written = Counter()

    def on_message(channel, data):
        if pattern.fullmatch(channel):
            log.write_event(rx.recv_utime, channel, data)
            written["events"] += 1

    rx.subscribe(".*", on_message)
    end = None if duration is None else time.monotonic() + duration
    try:
        while (end is None or time.monotonic() < end) and not (stop and stop()):
            rx.handle_timeout(flush_interval * 1000.0)
    finally:
        log.close()
        rx.close()
    return dict(rx.counters) | dict(written)
