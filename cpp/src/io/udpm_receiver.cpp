#include "dexhand/io/udpm_receiver.hpp"

#include <arpa/inet.h>
#include <linux/filter.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace dexhand {

namespace {

constexpr std::uint32_t kMagicShort = 0x4c433032;  // "LC02"
constexpr std::uint32_t kMagicLong = 0x4c433033;   // "LC03"
constexpr std::size_t kShortHeader = 8;
constexpr std::size_t kLongHeader = 20;
constexpr std::size_t kMaxDatagram = 65536;
constexpr int kMaxDatagramsPerHandle = 1024;  // then return, so the caller sees its stop flag

std::uint32_t be32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}
std::uint16_t be16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>((p[0] << 8) | p[1]);
}

/// Length of the NUL-terminated channel at \p p within \p n bytes, or -1 if it does not end
/// there, is empty or is longer than LCM allows.
long channel_length(const std::uint8_t* p, std::size_t n) {
  const std::size_t limit = n < kLcmMaxChannelLength + 1 ? n : kLcmMaxChannelLength + 1;
  const void* nul = std::memchr(p, 0, limit);
  if (nul == nullptr) return -1;
  const long len = static_cast<const std::uint8_t*>(nul) - p;
  return len > 0 ? len : -1;
}

std::string errno_text() { return std::strerror(errno); }

}  // namespace

UdpmReceiver::UdpmReceiver(const std::string& group, int port, const UdpmReceiverOptions& options)
    : options_(options), datagram_(kMaxDatagram + 1, 0) {
  const std::string where = "udpm " + group + ":" + std::to_string(port);
  in_addr group_addr{};
  if (inet_aton(group.c_str(), &group_addr) == 0) {
    throw std::runtime_error(where + ": not an IPv4 address");
  }
  if (port <= 0 || port > 65535) throw std::runtime_error(where + ": port out of 1..65535");
  fd_ = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd_ < 0) throw std::runtime_error(where + ": socket: " + errno_text());
  auto fail = [&](const char* what) {
    const std::string msg = where + ": " + what + ": " + errno_text();
    close(fd_);
    fd_ = -1;
    throw std::runtime_error(msg);
  };
  const int one = 1;
  if (setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one)) < 0) fail("SO_REUSEADDR");
  if (setsockopt(fd_, SOL_SOCKET, SO_REUSEPORT, &one, sizeof(one)) < 0) fail("SO_REUSEPORT");
  if (options_.receive_buffer_bytes > 0) {
    // The kernel caps it at net.core.rmem_max (the daemon warns about that).
    setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &options_.receive_buffer_bytes,
               sizeof(options_.receive_buffer_bytes));
  }
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_ANY);
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  if (bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) < 0) fail("bind");
  // The kernel's receive time of each datagram: the daemon's state age starts there.
  if (setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof(one)) < 0) fail("SO_TIMESTAMPNS");
  ip_mreq mreq{};
  mreq.imr_multiaddr = group_addr;
  mreq.imr_interface.s_addr = htonl(INADDR_ANY);
  if (setsockopt(fd_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &mreq, sizeof(mreq)) < 0) {
    fail("IP_ADD_MEMBERSHIP (is multicast routed to lo? scripts/bootstrap does it)");
  }
  // Every buffer now, written once so its pages exist before mlockall and the loop.
  slots_.resize(static_cast<std::size_t>(options_.reassembly_slots > 0 ? options_.reassembly_slots : 1));
  for (Slot& s : slots_) s.data.assign(options_.max_message_bytes, 0);
}

UdpmReceiver::~UdpmReceiver() {
  if (fd_ >= 0) close(fd_);
}

void UdpmReceiver::subscribe(const std::string& channel, Handler handler) {
  subs_.push_back(Subscription{channel, std::move(handler)});
}

int UdpmReceiver::find_subscription(const char* channel, std::size_t length) const {
  for (std::size_t i = 0; i < subs_.size(); ++i) {
    if (subs_[i].channel.size() == length && std::memcmp(subs_[i].channel.data(), channel, length) == 0) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

int UdpmReceiver::dispatch(int sub, const std::uint8_t* data, std::size_t size) {
  ++counters_.messages;
  subs_[static_cast<std::size_t>(sub)].handler(data, size);
  return 1;
}

long UdpmReceiver::read_one(sockaddr_in& from) noexcept {
  iovec iov{datagram_.data(), kMaxDatagram};
  msghdr msg{};
  msg.msg_name = &from;
  msg.msg_namelen = sizeof(from);
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control_;
  msg.msg_controllen = sizeof(control_);
  const ssize_t n = recvmsg(fd_, &msg, MSG_DONTWAIT);
  if (n < 0) {
    return (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) ? -1 : -2;
  }
  last_stamp_ns_ = 0;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMPNS) {
      timespec ts{};
      std::memcpy(&ts, CMSG_DATA(c), sizeof(ts));
      last_stamp_ns_ = static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
    }
  }
  return static_cast<long>(n);
}

int UdpmReceiver::handle(int timeout_ms) {
  pollfd p{fd_, POLLIN, 0};
  const int ready = poll(&p, 1, timeout_ms);
  if (ready < 0) return errno == EINTR ? 0 : -1;
  if (ready == 0) return 0;
  int dispatched = 0;
  for (int i = 0; i < kMaxDatagramsPerHandle; ++i) {
    sockaddr_in from{};
    const long n = read_one(from);
    if (n == -1) break;
    if (n < 0) return -1;
    dispatched += on_datagram(datagram_.data(), static_cast<std::size_t>(n), from);
  }
  return dispatched;
}

int UdpmReceiver::handle_ready(int max_messages, int max_datagrams) noexcept {
  int dispatched = 0;
  for (int i = 0; i < max_datagrams && dispatched < max_messages; ++i) {
    sockaddr_in from{};
    const long n = read_one(from);
    if (n == -1) break;
    if (n < 0) return -1;
    dispatched += on_datagram(datagram_.data(), static_cast<std::size_t>(n), from);
  }
  return dispatched;
}

int UdpmReceiver::on_datagram(const std::uint8_t* d, std::size_t n, const sockaddr_in& from) {
  ++counters_.datagrams;
  if (n < kShortHeader) {
    ++counters_.bad_header;
    return 0;
  }
  const std::uint32_t magic = be32(d);
  if (magic == kMagicLong) return on_fragment(d, n, from);
  if (magic != kMagicShort) {
    ++counters_.bad_header;
    return 0;
  }
  const long clen = channel_length(d + kShortHeader, n - kShortHeader);
  if (clen < 0) {
    ++counters_.bad_channel;
    return 0;
  }
  const int sub = find_subscription(reinterpret_cast<const char*>(d + kShortHeader),
                                    static_cast<std::size_t>(clen));
  if (sub < 0) {
    ++counters_.unsubscribed;
    return 0;
  }
  const std::size_t start = kShortHeader + static_cast<std::size_t>(clen) + 1;
  return dispatch(sub, d + start, n - start);
}

int UdpmReceiver::on_fragment(const std::uint8_t* d, std::size_t n, const sockaddr_in& from) {
  if (n < kLongHeader) {
    ++counters_.bad_header;
    return 0;
  }
  const std::uint32_t seqno = be32(d + 4);
  const std::uint32_t size = be32(d + 8);
  const std::uint32_t offset = be32(d + 12);
  const std::uint16_t fragment_no = be16(d + 16);
  const std::uint16_t fragments = be16(d + 18);
  if (fragments == 0 || fragment_no >= fragments || size == 0) {
    ++counters_.bad_header;
    return 0;
  }
  if (size > options_.max_message_bytes) {
    ++counters_.too_large;  // refused before anything is stored
    return 0;
  }
  const std::uint8_t* payload = d + kLongHeader;
  std::size_t length = n - kLongHeader;
  int sub = -1;
  if (fragment_no == 0) {
    const long clen = channel_length(payload, length);
    if (clen < 0) {
      ++counters_.bad_channel;
      return 0;
    }
    sub = find_subscription(reinterpret_cast<const char*>(payload), static_cast<std::size_t>(clen));
    payload += clen + 1;
    length -= static_cast<std::size_t>(clen) + 1;
  }
  if (static_cast<std::uint64_t>(offset) + length > size) {
    ++counters_.bad_fragment;
    return 0;
  }
  // The slot of this (sender, seqno), or the free or oldest one.
  const std::uint32_t addr = from.sin_addr.s_addr;
  const std::uint16_t port = from.sin_port;
  Slot* slot = nullptr;
  Slot* victim = &slots_[0];
  for (Slot& s : slots_) {
    if (s.used && s.from_addr == addr && s.from_port == port && s.seqno == seqno) {
      slot = &s;
      break;
    }
    if (!s.used) {
      if (victim->used) victim = &s;
    } else if (victim->used && s.age < victim->age) {
      victim = &s;
    }
  }
  if (slot != nullptr && (slot->size != size || slot->fragments != fragments)) {
    slot->used = false;  // the same seqno with another shape: start again (as LCM does)
    ++counters_.bad_fragment;
    slot = nullptr;
    victim = &slots_[0];
    for (Slot& s : slots_) {
      if (!s.used) { victim = &s; break; }
      if (s.age < victim->age) victim = &s;
    }
  }
  if (slot == nullptr) {
    if (victim->used) ++counters_.evicted;
    slot = victim;
    slot->used = true;
    slot->from_addr = addr;
    slot->from_port = port;
    slot->seqno = seqno;
    slot->size = size;
    slot->fragments = fragments;
    slot->remaining = fragments;
    slot->channel = -1;
  }
  slot->age = ++clock_;
  if (fragment_no == 0) {
    if (sub < 0) {
      slot->used = false;
      ++counters_.unsubscribed;
      return 0;
    }
    slot->channel = sub;
  }
  std::memcpy(slot->data.data() + offset, payload, length);
  if (--slot->remaining > 0) return 0;
  slot->used = false;
  if (slot->channel < 0) {
    ++counters_.bad_fragment;  // every fragment counted but fragment 0 never came
    return 0;
  }
  return dispatch(slot->channel, slot->data.data(), slot->size);
}

int UdpmReceiver::ignore_source_port(std::uint16_t port) {
  return ignore_source_ports(std::vector<std::uint16_t>{port});
}

int UdpmReceiver::ignore_source_ports(const std::vector<std::uint16_t>& ports) {
  // One program for all ports (a second SO_ATTACH_FILTER replaces the first). A UDP
  // socket's filter sees the datagram from its UDP header: bytes 0-1 are the source port
  // (big-endian, as BPF_H loads it). Port k's test jumps, on equal, over the remaining
  // tests and the "keep" to the "drop" at the end.
  if (ports.empty() || ports.size() > 64) return -EINVAL;
  const auto n = static_cast<unsigned char>(ports.size());
  std::vector<sock_filter> code;
  code.push_back(BPF_STMT(BPF_LD | BPF_H | BPF_ABS, 0));
  for (unsigned char k = 0; k < n; ++k) {
    // From test k, "drop" is n - 1 - k tests and the keep ahead.
    code.push_back(BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, ports[k], static_cast<unsigned char>(n - k), 0));
  }
  code.push_back(BPF_STMT(BPF_RET | BPF_K, 0xFFFFFFFFu));  // keep all of it
  code.push_back(BPF_STMT(BPF_RET | BPF_K, 0));            // drop
  sock_fprog prog{static_cast<unsigned short>(code.size()), code.data()};
  if (setsockopt(fd_, SOL_SOCKET, SO_ATTACH_FILTER, &prog, sizeof(prog)) < 0) return -errno;
  return 0;
}

// ------------------------------------------------------------------------ UdpmSender

UdpmSender::UdpmSender(const std::string& group, int port) : buffer_(kMaxDatagram, 0) {
  const std::string where = "udpm sender " + group + ":" + std::to_string(port);
  in_addr group_addr{};
  if (inet_aton(group.c_str(), &group_addr) == 0) {
    throw std::runtime_error(where + ": not an IPv4 address");
  }
  if (port <= 0 || port > 65535) throw std::runtime_error(where + ": port out of 1..65535");
  fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
  if (fd_ < 0) throw std::runtime_error(where + ": socket: " + errno_text());
  auto fail = [&](const char* what) {
    const std::string msg = where + ": " + what + ": " + errno_text();
    close(fd_);
    fd_ = -1;
    throw std::runtime_error(msg);
  };
  // As lcm_udpm.c's send socket: TTL 0 (no packet leaves the machine), loop on (the
  // receivers on this host get it).
  const unsigned char ttl = 0, loop = 1;
  if (setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof(ttl)) < 0) fail("IP_MULTICAST_TTL");
  if (setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof(loop)) < 0) fail("IP_MULTICAST_LOOP");
  to_.sin_family = AF_INET;
  to_.sin_addr = group_addr;
  to_.sin_port = htons(static_cast<std::uint16_t>(port));
  // Bound now (the first sendto would pick the same kind of port), so the port is known.
  sockaddr_in any{};
  any.sin_family = AF_INET;
  any.sin_addr.s_addr = htonl(INADDR_ANY);
  any.sin_port = 0;
  if (bind(fd_, reinterpret_cast<const sockaddr*>(&any), sizeof(any)) < 0) fail("bind");
  socklen_t len = sizeof(any);
  if (getsockname(fd_, reinterpret_cast<sockaddr*>(&any), &len) < 0) fail("getsockname");
  local_port_ = ntohs(any.sin_port);
}

UdpmSender::~UdpmSender() {
  if (fd_ >= 0) close(fd_);
}

std::size_t UdpmSender::max_payload(const std::string& channel) {
  // LCM's short-message limit: one datagram of at most 65507 bytes (IPv4 UDP).
  constexpr std::size_t kMaxUdp = 65507;
  const std::size_t head = kShortHeader + channel.size() + 1;
  return head < kMaxUdp ? kMaxUdp - head : 0;
}

int UdpmSender::send(const std::string& channel, const void* data, std::size_t size) noexcept {
  if (channel.empty() || channel.size() > kLcmMaxChannelLength) return -EINVAL;
  if (size > max_payload(channel)) return -EMSGSIZE;
  std::uint8_t* b = buffer_.data();
  const std::uint32_t seq = seqno_++;
  const std::uint32_t words[2] = {kMagicShort, seq};
  for (int w = 0; w < 2; ++w) {
    for (int i = 0; i < 4; ++i) b[4 * w + i] = static_cast<std::uint8_t>(words[w] >> (24 - 8 * i));
  }
  std::memcpy(b + kShortHeader, channel.data(), channel.size());
  b[kShortHeader + channel.size()] = 0;
  const std::size_t head = kShortHeader + channel.size() + 1;
  if (size > 0) std::memcpy(b + head, data, size);
  const ssize_t n = sendto(fd_, b, head + size, MSG_DONTWAIT,
                           reinterpret_cast<const sockaddr*>(&to_), sizeof(to_));
  if (n < 0) return -errno;
  return 0;
}

}  // namespace dexhand
