#pragma once
/// \file
/// UdpmReceiver: reads LCM udpm datagrams itself, with every buffer sized and touched
/// once at construction, instead of LCM 1.5.3's receive thread.
///
/// Why not LCM's: in lcm_udpm.c (1.5.3) a fragment header claiming a message of up to
/// LCM_MAX_MESSAGE_SIZE (256 MiB) makes it allocate that much, which the daemon's
/// mlockall(MCL_FUTURE) then faults in under the loop (issue 12: 87 SAFE ticks from one
/// 131-byte packet); and a short datagram whose channel is not NUL-terminated is read with
/// strlen past its end into the previous datagram's bytes, giving a payload size of
/// (uint32)-1 (a crash in any handler that reads it). Here a message larger than
/// max_message_bytes is dropped before anything is stored, a channel must end inside its
/// datagram, and a fragment must fit its claimed message: each case is counted.
///
/// Wire format (LCM's "UDP Multicast Protocol Description"), all integers big-endian:
///   short (one datagram):  u32 magic "LC02", u32 seqno, channel '\0', payload
///   fragment:              u32 magic "LC03", u32 seqno, u32 msg_size, u32 fragment_offset,
///                          u16 fragment_no, u16 fragments_in_msg, [channel '\0' in
///                          fragment 0], payload bytes [offset, offset + n) of the message
/// Publishing stays with LCM (a publish-only lcm_t opens no receive socket), except the
/// daemon's per-tick HAND_COMMAND, sent by UdpmSender from the loop itself.

#include <netinet/in.h>

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace dexhand {

/// What the receiver refused, by reason (read from any thread).
struct UdpmCounters {
  std::atomic<std::int64_t> datagrams{0};        ///< every datagram read
  std::atomic<std::int64_t> messages{0};         ///< complete messages dispatched
  std::atomic<std::int64_t> unsubscribed{0};     ///< complete or first fragment, no handler
  std::atomic<std::int64_t> bad_header{0};       ///< short, unknown magic, bad fragment fields
  std::atomic<std::int64_t> bad_channel{0};      ///< channel empty, > 63 bytes or not terminated
  std::atomic<std::int64_t> too_large{0};        ///< claimed size above max_message_bytes
  std::atomic<std::int64_t> bad_fragment{0};     ///< outside its message, or no fragment 0
  std::atomic<std::int64_t> evicted{0};          ///< incomplete messages pushed out by newer
  std::int64_t refused() const {
    return bad_header.load() + bad_channel.load() + too_large.load() + bad_fragment.load();
  }
};

struct UdpmReceiverOptions {
  /// Largest message accepted (bytes); the reassembly buffers are this size each. The
  /// dexhand messages are under 4 kB.
  std::size_t max_message_bytes = 64 * 1024;
  /// Messages reassembled at once (one per sender and seqno); the oldest is evicted.
  int reassembly_slots = 4;
  /// Kernel receive buffer (SO_RCVBUF, bytes); 0 keeps the kernel's default.
  int receive_buffer_bytes = 4 * 1024 * 1024;
};

/// LCM's channel-name limit (lcm.h LCM_MAX_CHANNEL_NAME_LENGTH).
constexpr std::size_t kLcmMaxChannelLength = 63;

class UdpmReceiver {
 public:
  /// Called on the thread that calls handle(), with the payload of one message.
  using Handler = std::function<void(const void* data, std::size_t size)>;

  /// Binds \p port (SO_REUSEADDR + SO_REUSEPORT, as LCM does, so other LCM processes on
  /// the host receive too) and joins the multicast \p group on the loopback's route.
  /// \throws std::runtime_error naming the group and port if the socket cannot be set up.
  UdpmReceiver(const std::string& group, int port, const UdpmReceiverOptions& options = {});
  ~UdpmReceiver();
  UdpmReceiver(const UdpmReceiver&) = delete;
  UdpmReceiver& operator=(const UdpmReceiver&) = delete;

  /// Deliver messages of \p channel (exact name) to \p handler. Before handle() only.
  void subscribe(const std::string& channel, Handler handler);
  /// Wait up to \p timeout_ms for datagrams, then read all that are queued and dispatch
  /// the complete messages. \return the number dispatched, 0 on timeout, < 0 on an error.
  int handle(int timeout_ms);
  /// Read what is queued without waiting, until \p max_messages complete messages were
  /// dispatched, nothing is queued, or \p max_datagrams were read (bounded time under a
  /// flood; the rest stay in the kernel's buffer). \return the number dispatched, < 0 on an
  /// error.
  /// @note Real-time safe: no allocation, no locks; non-blocking recvmsg only (the handlers
  /// must be real-time safe too).
  int handle_ready(int max_messages, int max_datagrams = 64) noexcept;
  /// The kernel's receive time (CLOCK_REALTIME, ns; SO_TIMESTAMPNS) of the datagram being
  /// dispatched or last read; 0 if the kernel gave none.
  std::int64_t last_receive_realtime_ns() const { return last_stamp_ns_; }
  /// Parse one datagram as if it had been received from \p from (tests, and handle()).
  /// \return 1 if a complete message was dispatched, else 0.
  int on_datagram(const std::uint8_t* data, std::size_t size, const sockaddr_in& from);

  /// Have the kernel drop every datagram whose UDP source port is \p port before it is
  /// queued (a classic BPF socket filter), so a process does not read back what its own
  /// UdpmSender sent (multicast loop: the simulator got its own HAND_STATE and
  /// OBJECT_STATE, two useless reads a tick). Exact: the sender's socket is bound to that
  /// port on every address without SO_REUSEADDR, so no other socket on the host sends
  /// from it; peers on the same URL are not touched. \return 0, or -errno if the kernel
  /// refused the filter (nothing changes then).
  int ignore_source_port(std::uint16_t port);
  /// ignore_source_port for several ports at once (a process with more than one sender:
  /// the daemon's loop and publisher thread; a later call replaces the earlier filter).
  /// \return 0, -EINVAL for no port or more than 64, or -errno if the kernel refused.
  int ignore_source_ports(const std::vector<std::uint16_t>& ports);

  const UdpmCounters& counters() const { return counters_; }
  int fd() const { return fd_; }

 private:
  struct Slot {
    bool used = false;
    std::uint32_t from_addr = 0, seqno = 0, size = 0;
    std::uint16_t from_port = 0, fragments = 0, remaining = 0;
    std::uint64_t age = 0;
    int channel = -1;  // index into subs_, known from fragment 0
    std::vector<std::uint8_t> data;
  };
  struct Subscription {
    std::string channel;
    Handler handler;
  };
  int find_subscription(const char* channel, std::size_t length) const;
  int dispatch(int sub, const std::uint8_t* data, std::size_t size);
  int on_fragment(const std::uint8_t* d, std::size_t n, const sockaddr_in& from);
  /// One non-blocking recvmsg into datagram_, with its kernel time stamp. \return its size,
  /// -1 if nothing is queued, -2 on an error.
  long read_one(sockaddr_in& from) noexcept;

  int fd_ = -1;
  UdpmReceiverOptions options_;
  std::vector<Subscription> subs_;
  std::vector<Slot> slots_;
  std::uint64_t clock_ = 0;
  std::vector<std::uint8_t> datagram_;  // one datagram (64 KiB + 1)
  alignas(8) unsigned char control_[64] = {};  // recvmsg's ancillary data (the time stamp)
  std::int64_t last_stamp_ns_ = 0;
  UdpmCounters counters_;
};

/// UdpmSender: sends LCM short messages (one datagram, "LC02") on a non-blocking UDP socket
/// with TTL 0 and multicast loop on, as LCM's udpm publisher does, from a buffer made once:
/// the daemon's loop sends HAND_COMMAND itself instead of waking a publisher thread.
class UdpmSender {
 public:
  /// \throws std::runtime_error naming the group and port if the socket cannot be set up.
  UdpmSender(const std::string& group, int port);
  ~UdpmSender();
  UdpmSender(const UdpmSender&) = delete;
  UdpmSender& operator=(const UdpmSender&) = delete;

  /// Send \p size bytes on \p channel now. \return 0 when the kernel took the datagram,
  /// -EMSGSIZE if it does not fit one datagram (LCM would fragment it), -EAGAIN if the
  /// socket's buffer is full (never waits), another -errno on an error.
  /// @note Real-time safe: no allocation, no locks; one non-blocking sendto.
  int send(const std::string& channel, const void* data, std::size_t size) noexcept;

  /// Largest payload of one datagram for \p channel (bytes).
  static std::size_t max_payload(const std::string& channel);
  /// The UDP port this socket sends from (bound at construction; see
  /// UdpmReceiver::ignore_source_port).
  std::uint16_t local_port() const { return local_port_; }

 private:
  int fd_ = -1;
  sockaddr_in to_{};
  std::uint32_t seqno_ = 0;
  std::uint16_t local_port_ = 0;
  std::vector<std::uint8_t> buffer_;  // one datagram, made once
};

}  // namespace dexhand
