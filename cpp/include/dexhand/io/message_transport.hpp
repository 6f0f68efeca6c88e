#pragma once
/// \file
/// MessageTransport: the publish / subscribe interface the daemon talks through
/// (Drake's DrakeLcmInterface idea). The one implementation is LCM
/// (make_lcm_transport); unit tests use it on memq://, end-to-end tests on udpm with
/// ttl=0. Nothing outside cpp/src/io includes LCM. On udpm the receiving side is ours
/// (UdpmReceiver, bounded buffers), LCM only publishes.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <map>
#include <string>

namespace dexhand {

struct UdpmCounters;

class MessageTransport {
 public:
  /// Called on the thread that calls handle(), with the raw bytes of one message.
  using Handler = std::function<void(const void* data, std::size_t size)>;

  virtual ~MessageTransport() = default;
  /// Publish raw bytes. \return 0 on success, < 0 on a transport error.
  virtual int publish(const std::string& channel, const void* data, std::size_t size) = 0;
  /// Deliver the messages of \p channel (exact name) to \p handler.
  virtual void subscribe(const std::string& channel, Handler handler) = 0;
  /// Wait up to \p timeout_ms for messages and dispatch them. \return > 0 if some were
  /// handled, 0 on timeout, < 0 on an error.
  virtual int handle(int timeout_ms) = 0;
  /// The URL the transport was opened with (with the options it added).
  virtual const std::string& url() const = 0;
  /// The udpm receiver's counters of refused datagrams (nullptr on memq).
  virtual const UdpmCounters* udpm_counters() const { return nullptr; }

  // The real-time side: what a loop may call itself instead of handing off to a thread.
  // A transport without it (memq, whose LCM queues allocate) returns -1 / false.

  /// The file descriptor to wait on for input (poll), or -1 if the loop cannot receive.
  virtual int receive_fd() const { return -1; }
  /// Dispatch up to \p max_messages queued messages without waiting (see
  /// UdpmReceiver::handle_ready). \return the number dispatched, < 0 if unsupported.
  /// @note Real-time safe on udpm: no allocation, no locks, non-blocking reads.
  virtual int handle_ready(int /*max_messages*/) noexcept { return -1; }
  /// The kernel's receive time (CLOCK_REALTIME, ns) of the message being dispatched, 0
  /// when unknown.
  virtual std::int64_t last_receive_realtime_ns() const { return 0; }
  /// Whether publish_now() works on this transport.
  virtual bool can_publish_now() const { return false; }
  /// Publish one small message now from the calling thread, never waiting (udpm: one
  /// non-blocking sendto from a buffer made once). \return 0 on success, < 0 (-errno) if
  /// the kernel did not take it or the transport cannot.
  /// @note Real-time safe on udpm: no allocation, no locks.
  virtual int publish_now(const std::string& /*channel*/, const void* /*data*/,
                          std::size_t /*size*/) noexcept {
    return -1;
  }
  /// Have the kernel drop, before the receive socket reads them, the datagrams this
  /// transport sent itself (udpm's multicast loop hands every one back; the daemon does
  /// not subscribe to its outputs). Peers on the same URL still get them. Call before
  /// the loop. \return "" when filtered, else why not (memq, or the kernel refused).
  virtual std::string ignore_own_datagrams() { return "this transport has no datagrams"; }
  /// Messages publish() handed to LCM (fragmented or waiting) because its own sender
  /// could not take them; their echo is not filtered.
  virtual std::int64_t publish_fallbacks() const { return 0; }
};

struct LcmTransportOptions {
  /// Kernel receive buffer for udpm (bytes); LCM's default 212 kB overflows in a burst
  /// after a host stall at 1 kHz. Added to the URL as recv_buf_size unless it has one.
  int receive_buffer_bytes = 4 * 1024 * 1024;
  /// Messages LCM may queue per subscription before it drops (LCM's default: 30).
  int queue_capacity = 1000;
};

/// An LCM URL as LCM 1.5 reads it (lcm.c lcm_parse_url, lcm_udpm.c): provider "://"
/// network, then options after '?' split on '&' into key=value.
struct LcmUrl {
  std::string provider;           ///< "udpm" or "memq"
  std::string group = "239.255.76.67";  ///< udpm multicast group (LCM's default)
  int port = 7667;                ///< udpm port (LCM's default)
  std::map<std::string, std::string> options;
};

/// Parse \p url and refuse what LCM would read differently from us or what could let a
/// packet leave the machine: only memq:// or udpm://GROUP[:PORT]?ttl=0[&recv_buf_size=N];
/// an option given twice is refused (LCM keeps the last one, so "?ttl=0&ttl=1" sends with
/// TTL 1), as is a second '?' (LCM reads every '?' part as options), an unknown option, an
/// option without '=' and a ttl other than exactly "0".
/// \throws std::invalid_argument naming the URL and what is wrong.
LcmUrl parse_lcm_url(const std::string& url);

/// parse_lcm_url, discarding the result.
void check_lcm_url(const std::string& url);

/// An LCM transport on \p url (checked by check_lcm_url).
/// \throws std::invalid_argument on a bad URL, std::runtime_error if LCM cannot open it.
std::unique_ptr<MessageTransport> make_lcm_transport(const std::string& url,
                                                     const LcmTransportOptions& options = {});

}  // namespace dexhand
