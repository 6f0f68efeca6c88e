// The LCM implementation of MessageTransport (the only file that includes lcm-cpp).
// udpm: LCM publishes, UdpmReceiver receives (bounded buffers, see udpm_receiver.hpp);
// memq: LCM does both (in-process, no packet from outside).
#include <lcm/lcm-cpp.hpp>

#include <arpa/inet.h>

#include <atomic>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "dexhand/io/message_transport.hpp"
#include "dexhand/io/udpm_receiver.hpp"

namespace dexhand {

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (true) {
    const std::size_t end = s.find(sep, pos);
    out.push_back(s.substr(pos, end == std::string::npos ? std::string::npos : end - pos));
    if (end == std::string::npos) return out;
    pos = end + 1;
  }
}

bool is_decimal(const std::string& s) {
  if (s.empty() || s.size() > 9) return false;
  for (char ch : s) {
    if (ch < '0' || ch > '9') return false;
  }
  return true;
}

class LcmTransport final : public MessageTransport {
 public:
  LcmTransport(const std::string& url, const LcmUrl& parsed, const LcmTransportOptions& options)
      : url_(url), options_(options), lcm_(url) {
    if (!lcm_.good()) {
      throw std::runtime_error("LCM: cannot open " + url +
                               " (is multicast routed to lo? scripts/bootstrap does it)");
    }
    if (parsed.provider == "udpm") {
      UdpmReceiverOptions ro;
      ro.receive_buffer_bytes = options.receive_buffer_bytes;
      const auto it = parsed.options.find("recv_buf_size");
      if (it != parsed.options.end()) ro.receive_buffer_bytes = std::atoi(it->second.c_str());
      receiver_ = std::make_unique<UdpmReceiver>(parsed.group, parsed.port, ro);
      sender_ = std::make_unique<UdpmSender>(parsed.group, parsed.port);
      // publish() has its own sender (a UdpmSender is one thread's: publish_now is the
      // loop's), so every datagram of ours leaves from a port we know (LCM's send socket
      // takes an ephemeral port at its first sendto and does not say which).
      publish_sender_ = std::make_unique<UdpmSender>(parsed.group, parsed.port);
    }
  }

  int publish(const std::string& channel, const void* data, std::size_t size) override {
    if (publish_sender_) {
      std::lock_guard<std::mutex> lock(publish_mutex_);
      // A message over one datagram (none of dexhand's) or a full socket buffer goes
      // through LCM instead, which fragments and waits: its echo is not filtered (read
      // and counted as unsubscribed).
      if (publish_sender_->send(channel, data, size) == 0) return 0;
      ++publish_fallbacks_;
    }
    return lcm_.publish(channel, data, static_cast<unsigned int>(size));
  }

  std::string ignore_own_datagrams() override {
    if (!receiver_) return "memq: no datagrams";
    const int rc = receiver_->ignore_source_ports({sender_->local_port(), publish_sender_->local_port()});
    return rc == 0 ? std::string() : std::string("the kernel refused the socket filter: ") + std::strerror(-rc);
  }
  std::int64_t publish_fallbacks() const override { return publish_fallbacks_.load(); }

  void subscribe(const std::string& channel, Handler handler) override {
    if (receiver_) {
      receiver_->subscribe(channel, std::move(handler));
      return;
    }
    handlers_.push_back(std::make_unique<Entry>(Entry{std::move(handler)}));
    Entry* entry = handlers_.back().get();
    lcm::Subscription* sub = lcm_.subscribe(channel, &Entry::on_message, entry);
    if (sub == nullptr) throw std::runtime_error("LCM: cannot subscribe to " + channel);
    sub->setQueueCapacity(options_.queue_capacity);
  }

  int handle(int timeout_ms) override {
    return receiver_ ? receiver_->handle(timeout_ms) : lcm_.handleTimeout(timeout_ms);
  }
  const std::string& url() const override { return url_; }
  const UdpmCounters* udpm_counters() const override {
    return receiver_ ? &receiver_->counters() : nullptr;
  }
  int receive_fd() const override { return receiver_ ? receiver_->fd() : -1; }
  int handle_ready(int max_messages) noexcept override {
    return receiver_ ? receiver_->handle_ready(max_messages) : -1;
  }
  std::int64_t last_receive_realtime_ns() const override {
    return receiver_ ? receiver_->last_receive_realtime_ns() : 0;
  }
  bool can_publish_now() const override { return sender_ != nullptr; }
  int publish_now(const std::string& channel, const void* data, std::size_t size) noexcept override {
    return sender_ ? sender_->send(channel, data, size) : -1;
  }

 private:
  struct Entry {
    Handler handler;
    void on_message(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
      handler(rbuf->data, rbuf->data_size);
    }
  };
  std::string url_;
  LcmTransportOptions options_;
  lcm::LCM lcm_;
  std::unique_ptr<UdpmReceiver> receiver_;
  std::unique_ptr<UdpmSender> sender_;          // publish_now (the loop)
  std::unique_ptr<UdpmSender> publish_sender_;  // publish (any thread, under publish_mutex_)
  std::mutex publish_mutex_;
  std::atomic<std::int64_t> publish_fallbacks_{0};
  std::vector<std::unique_ptr<Entry>> handlers_;
};

}  // namespace

LcmUrl parse_lcm_url(const std::string& url) {
  auto bad = [&](const std::string& why) {
    return std::invalid_argument("LCM URL '" + url + "': " + why +
                                 " (allowed: memq:// or udpm://GROUP:PORT?ttl=0[&recv_buf_size=N],"
                                 " e.g. udpm://239.255.76.67:7667?ttl=0)");
  };
  LcmUrl u;
  const std::size_t sep = url.find("://");
  if (sep == std::string::npos) throw bad("no provider:// part");
  u.provider = url.substr(0, sep);
  const std::string rest = url.substr(sep + 3);
  if (u.provider == "memq") {
    if (!rest.empty()) throw bad("memq:// takes no network or options");
    return u;
  }
  if (u.provider != "udpm") throw bad("only udpm (with ttl=0) or memq are allowed");
  const std::vector<std::string> parts = split(rest, '?');
  if (parts.size() > 2) throw bad("more than one '?' (LCM reads each part as options)");
  const std::string& network = parts[0];
  if (!network.empty()) {
    const std::size_t colon = network.find(':');
    u.group = network.substr(0, colon);
    in_addr a{};
    if (inet_aton(u.group.c_str(), &a) == 0 || (ntohl(a.s_addr) >> 28) != 0xE) {
      throw bad("'" + u.group + "' is not an IPv4 multicast group");
    }
    if (colon != std::string::npos) {
      const std::string p = network.substr(colon + 1);
      if (!is_decimal(p) || std::atoi(p.c_str()) < 1 || std::atoi(p.c_str()) > 65535) {
        throw bad("port '" + p + "' is not a number in 1..65535");
      }
      u.port = std::atoi(p.c_str());
    }
  }
  if (parts.size() == 2) {
    for (const std::string& kv : split(parts[1], '&')) {
      const std::size_t eq = kv.find('=');
      if (kv.empty() || eq == std::string::npos || eq == 0) {
        throw bad("option '" + kv + "' is not key=value");
      }
      const std::string key = kv.substr(0, eq), value = kv.substr(eq + 1);
      if (key != "ttl" && key != "recv_buf_size") throw bad("unknown option '" + key + "'");
      if (!u.options.emplace(key, value).second) {
        throw bad("option '" + key + "' given twice (LCM would use the last one)");
      }
      if (key == "recv_buf_size" && !is_decimal(value)) {
        throw bad("recv_buf_size '" + value + "' is not a number of bytes");
      }
    }
  }
  const auto ttl = u.options.find("ttl");
  if (ttl == u.options.end() || ttl->second != "0") {
    throw bad("must carry ttl=0 (no packet may leave the machine)");
  }
  return u;
}

void check_lcm_url(const std::string& url) { (void)parse_lcm_url(url); }

std::unique_ptr<MessageTransport> make_lcm_transport(const std::string& url,
                                                     const LcmTransportOptions& options) {
  const LcmUrl parsed = parse_lcm_url(url);
  std::string full = url;
  if (parsed.provider == "udpm" && parsed.options.count("recv_buf_size") == 0 &&
      options.receive_buffer_bytes > 0) {
    full += "&recv_buf_size=" + std::to_string(options.receive_buffer_bytes);
  }
  return std::make_unique<LcmTransport>(full, parsed, options);
}

}  // namespace dexhand
