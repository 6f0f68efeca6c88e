// UdpmReceiver on real udpm (loopback multicast, ttl=0, a port per process): what real LCM
// publishes (short and fragmented) arrives byte for byte; hostile datagrams (issue 12) are
// refused, counted, and allocate nothing: a fragment header claiming 256 MiB, a channel
// that is not NUL-terminated after a longer datagram, fragments outside their message.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <poll.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "dexhand/io/message_transport.hpp"
#include "dexhand/io/udpm_receiver.hpp"

namespace dexhand {
namespace {

int test_port() { return 20000 + static_cast<int>(getpid() % 20000); }
std::string test_url() {
  return "udpm://239.255.76.67:" + std::to_string(test_port()) + "?ttl=0";
}

void put32(std::vector<std::uint8_t>& b, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) b.push_back(static_cast<std::uint8_t>(v >> s));
}
void put16(std::vector<std::uint8_t>& b, std::uint16_t v) {
  b.push_back(static_cast<std::uint8_t>(v >> 8));
  b.push_back(static_cast<std::uint8_t>(v));
}
std::vector<std::uint8_t> short_datagram(const std::string& channel, bool terminate,
                                         const std::vector<std::uint8_t>& payload) {
  std::vector<std::uint8_t> b;
  put32(b, 0x4c433032);
  put32(b, 1);
  b.insert(b.end(), channel.begin(), channel.end());
  if (terminate) b.push_back(0);
  b.insert(b.end(), payload.begin(), payload.end());
  return b;
}
std::vector<std::uint8_t> fragment(std::uint32_t seqno, std::uint32_t size, std::uint32_t offset,
                                   std::uint16_t no, std::uint16_t count, const std::string& channel,
                                   std::size_t payload_bytes) {
  std::vector<std::uint8_t> b;
  put32(b, 0x4c433033);
  put32(b, seqno);
  put32(b, size);
  put32(b, offset);
  put16(b, no);
  put16(b, count);
  if (no == 0) {
    b.insert(b.end(), channel.begin(), channel.end());
    b.push_back(0);
  }
  b.insert(b.end(), payload_bytes, 0xAB);
  return b;
}

struct Received {
  std::vector<std::vector<std::uint8_t>> messages;
  void add(const void* d, std::size_t n) {
    const auto* p = static_cast<const std::uint8_t*>(d);
    messages.emplace_back(p, p + n);
  }
};

TEST(UdpmReceiver, ReceivesWhatLcmPublishesShortAndFragmented) {
  // Expected: the bytes given to LCM's publish, exactly (LCM fragments above 1400 bytes).
  std::unique_ptr<MessageTransport> t = make_lcm_transport(test_url());
  ASSERT_NE(t->udpm_counters(), nullptr);
  Received got;
  t->subscribe("ABC", [&](const void* d, std::size_t n) { got.add(d, n); });
  std::vector<std::uint8_t> small(200), large(20000);
  for (std::size_t i = 0; i < small.size(); ++i) small[i] = static_cast<std::uint8_t>(i * 7);
  for (std::size_t i = 0; i < large.size(); ++i) large[i] = static_cast<std::uint8_t>(i * 13 + 1);
  ASSERT_EQ(t->publish("ABC", small.data(), small.size()), 0);
  ASSERT_EQ(t->publish("OTHER", small.data(), small.size()), 0);
  ASSERT_EQ(t->publish("ABC", large.data(), large.size()), 0);
  for (int i = 0; i < 50 && got.messages.size() < 2; ++i) t->handle(100);
  ASSERT_EQ(got.messages.size(), 2u);
  EXPECT_EQ(got.messages[0], small);
  EXPECT_EQ(got.messages[1], large);
  EXPECT_EQ(t->udpm_counters()->refused(), 0);
  EXPECT_GE(t->udpm_counters()->unsubscribed.load(), 1);
}

struct Hostile : ::testing::Test {
  UdpmReceiver rx{"239.255.76.67", test_port()};
  Received got;
  sockaddr_in from{};
  void SetUp() override {
    rx.subscribe("HAND_COMMAND", [&](const void* d, std::size_t n) { got.add(d, n); });
    from.sin_family = AF_INET;
    from.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    from.sin_port = htons(4242);
  }
  int feed(const std::vector<std::uint8_t>& b) { return rx.on_datagram(b.data(), b.size(), from); }
};

TEST_F(Hostile, A256MiBClaimIsRefusedWithoutAllocating) {
  // LCM 1.5.3 allocates the claimed size (up to LCM_MAX_MESSAGE_SIZE = 2^28) for this
  // 131-byte datagram; here it must be refused before anything is stored.
  const auto b = fragment(9, 1u << 28, 0, 0, 2, "HAND_COMMAND", 131 - 20 - 13);
  ASSERT_EQ(b.size(), 131u);
  testing::AllocationCounter counter;
  EXPECT_EQ(feed(b), 0);
  EXPECT_EQ(counter.count(), 0);
  EXPECT_EQ(rx.counters().too_large.load(), 1);
  EXPECT_TRUE(got.messages.empty());
}

TEST_F(Hostile, AChannelNotTerminatedInsideItsDatagramIsRefused) {
  // LCM 1.5.3 reads the channel with strlen past the datagram into the previous, longer
  // one's bytes and computes a payload size of (uint32)-1. First a long, valid datagram,
  // then a short one that is only the header and channel bytes, without the NUL.
  EXPECT_EQ(feed(short_datagram("HAND_COMMAND", true, std::vector<std::uint8_t>(300, 1))), 1);
  EXPECT_EQ(feed(short_datagram("HAND_COMMAND", false, {})), 0);
  EXPECT_EQ(feed(short_datagram(std::string(64, 'X'), true, {1, 2})), 0);  // > 63 bytes
  EXPECT_EQ(feed(short_datagram("", true, {1, 2})), 0);                     // empty
  EXPECT_EQ(rx.counters().bad_channel.load(), 3);
  ASSERT_EQ(got.messages.size(), 1u);
  EXPECT_EQ(got.messages[0].size(), 300u);
}

TEST_F(Hostile, FragmentsOutsideTheirMessageOrWithoutFragmentZeroAreRefused) {
  EXPECT_EQ(feed(fragment(1, 1000, 900, 1, 2, "", 200)), 0);  // past the claimed end
  EXPECT_EQ(rx.counters().bad_fragment.load(), 1);
  EXPECT_EQ(feed(fragment(2, 1000, 0, 3, 2, "", 10)), 0);     // fragment_no >= count
  EXPECT_EQ(feed(std::vector<std::uint8_t>{0x4c, 0x43, 0x30, 0x33, 0, 0, 0, 1}), 0);  // short
  EXPECT_EQ(feed(std::vector<std::uint8_t>(40, 0x55)), 0);    // no magic
  EXPECT_EQ(rx.counters().bad_header.load(), 3);
  // Two fragments of a two-fragment message, neither fragment 0: never dispatched.
  EXPECT_EQ(feed(fragment(3, 100, 0, 1, 2, "", 50)), 0);
  EXPECT_EQ(feed(fragment(3, 100, 50, 1, 2, "", 50)), 0);
  EXPECT_EQ(rx.counters().bad_fragment.load(), 2);
  EXPECT_TRUE(got.messages.empty());
  // A well-formed two-fragment message still arrives, in either order.
  EXPECT_EQ(feed(fragment(4, 100, 50, 1, 2, "", 50)), 0);
  EXPECT_EQ(feed(fragment(4, 100, 0, 0, 2, "HAND_COMMAND", 50)), 1);
  ASSERT_EQ(got.messages.size(), 1u);
  EXPECT_EQ(got.messages[0], std::vector<std::uint8_t>(100, 0xAB));
}

TEST_F(Hostile, AFloodOfIncompleteMessagesEvictsWithoutGrowing) {
  // Each claims a full 64 KiB message and never completes: the slots are reused.
  std::vector<std::vector<std::uint8_t>> flood;
  for (std::uint32_t s = 0; s < 1000; ++s) flood.push_back(fragment(s, 65536, 0, 0, 50, "HAND_COMMAND", 1000));
  int dispatched = 0;
  testing::AllocationCounter counter;
  for (const auto& b : flood) dispatched += feed(b);
  EXPECT_EQ(counter.count(), 0);
  EXPECT_EQ(dispatched, 0);
  EXPECT_EQ(rx.counters().evicted.load(), 1000 - 4);
}

TEST(LcmUrl, ParsesWhatLcmParsesAndRefusesWhatItWouldReadOtherwise) {
  const LcmUrl u = parse_lcm_url("udpm://239.255.76.68:7700?ttl=0&recv_buf_size=100");
  EXPECT_EQ(u.group, "239.255.76.68");
  EXPECT_EQ(u.port, 7700);
  EXPECT_EQ(u.options.at("recv_buf_size"), "100");
  EXPECT_NO_THROW(check_lcm_url("memq://"));
  // LCM keeps the last of a repeated option: ttl=0&ttl=1 sends with TTL 1.
  EXPECT_THROW(check_lcm_url("udpm://239.255.76.67:7667?ttl=0&ttl=1"), std::invalid_argument);
  // LCM reads every '?' part as options.
  EXPECT_THROW(check_lcm_url("udpm://239.255.76.67:7667?ttl=0?ttl=1"), std::invalid_argument);
  EXPECT_THROW(check_lcm_url("udpm://239.255.76.67:7667?ttl=00"), std::invalid_argument);
  EXPECT_THROW(check_lcm_url("udpm://239.255.76.67:7667?ttl"), std::invalid_argument);
  EXPECT_THROW(check_lcm_url("udpm://239.255.76.67:7667?ttl=0&mtu=9000"), std::invalid_argument);
  EXPECT_THROW(check_lcm_url("udpm://10.0.0.1:7667?ttl=0"), std::invalid_argument);
  EXPECT_THROW(check_lcm_url("udpm://239.255.76.67:0?ttl=0"), std::invalid_argument);
  EXPECT_THROW(check_lcm_url("udpm://239.255.76.67:7667?ttl=0&recv_buf_size=1e9"),
               std::invalid_argument);
}


TEST(UdpmSender, WhatTheLoopSendsArrivesAsLcmWouldDeliverIt) {
  // Expected: the payload byte for byte on the channel, through the project's receiver on
  // real loopback multicast; without waiting (handle_ready) once the kernel has it; the
  // kernel's receive time stamp set and within a second of this clock (SO_TIMESTAMPNS).
  std::unique_ptr<MessageTransport> t = make_lcm_transport(test_url());
  ASSERT_TRUE(t->can_publish_now());
  ASSERT_GE(t->receive_fd(), 0);
  Received got;
  std::int64_t stamp = 0;
  t->subscribe("HAND_COMMAND", [&](const void* d, std::size_t n) {
    got.add(d, n);
    stamp = t->last_receive_realtime_ns();
  });
  std::vector<std::uint8_t> payload(425);
  for (std::size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<std::uint8_t>(i * 31 + 5);
  got.messages.reserve(4);
  // The first send, outside the counter (the kernel's own first-use work is not ours).
  ASSERT_EQ(t->publish_now("HAND_COMMAND", payload.data(), payload.size()), 0);
  testing::AllocationCounter counter;
  ASSERT_EQ(t->publish_now("HAND_COMMAND", payload.data(), payload.size()), 0);
  ASSERT_EQ(t->publish_now("OTHER", payload.data(), payload.size()), 0);
  const long sends_allocated = counter.count();
  EXPECT_EQ(sends_allocated, 0);
  for (int i = 0; i < 50 && got.messages.size() < 2; ++i) {
    pollfd p{t->receive_fd(), POLLIN, 0};
    poll(&p, 1, 100);
    ASSERT_GE(t->handle_ready(8), 0);
  }
  ASSERT_EQ(got.messages.size(), 2u);
  EXPECT_EQ(got.messages[0], payload);
  EXPECT_EQ(got.messages[1], payload);
  EXPECT_EQ(t->udpm_counters()->refused(), 0);
  timespec now{};
  clock_gettime(CLOCK_REALTIME, &now);
  const std::int64_t now_ns = static_cast<std::int64_t>(now.tv_sec) * 1'000'000'000 + now.tv_nsec;
  EXPECT_GT(stamp, 0);
  EXPECT_LT(std::llabs(now_ns - stamp), 1'000'000'000LL);
  // Nothing queued: returns at once with nothing dispatched.
  EXPECT_EQ(t->handle_ready(8), 0);
}

/// Poll \p t's socket and dispatch until \p done or ~5 s.
template <class Done>
void pump(MessageTransport& t, Done done) {
  for (int i = 0; i < 50 && !done(); ++i) {
    pollfd p{t.receive_fd(), POLLIN, 0};
    poll(&p, 1, 100);
    ASSERT_GE(t.handle_ready(8), 0);
  }
}

TEST(UdpmReceiver, IgnoresExactlyTheGivenSourcePorts) {
  // Three senders on the group; the filter names two. Expected: only the third's
  // datagrams are read (counted), in order; the kernel keeps one socket's datagrams in
  // send order, so once the third's last one is read the others' were dropped, not late.
  UdpmSender a("239.255.76.67", test_port()), b("239.255.76.67", test_port()),
      c("239.255.76.67", test_port());
  ASSERT_NE(a.local_port(), b.local_port());
  UdpmReceiver rx("239.255.76.67", test_port());
  Received got;
  rx.subscribe("X", [&](const void* d, std::size_t n) { got.add(d, n); });
  ASSERT_EQ(rx.ignore_source_ports({a.local_port(), b.local_port()}), 0);
  EXPECT_EQ(rx.ignore_source_ports({}), -EINVAL);
  for (std::uint8_t k = 0; k < 2; ++k) {
    const std::uint8_t ta[] = {'a', k}, tb[] = {'b', k}, tc[] = {'c', k};
    ASSERT_EQ(a.send("X", ta, 2), 0);
    ASSERT_EQ(b.send("X", tb, 2), 0);
    ASSERT_EQ(c.send("X", tc, 2), 0);
  }
  for (int i = 0; i < 50 && got.messages.size() < 2; ++i) {
    pollfd p{rx.fd(), POLLIN, 0};
    poll(&p, 1, 100);
    ASSERT_GE(rx.handle_ready(8), 0);
  }
  ASSERT_EQ(got.messages.size(), 2u);
  EXPECT_EQ(got.messages[0], (std::vector<std::uint8_t>{'c', 0}));
  EXPECT_EQ(got.messages[1], (std::vector<std::uint8_t>{'c', 1}));
  EXPECT_EQ(rx.handle_ready(8), 0);
  EXPECT_EQ(rx.counters().datagrams.load(), 2);
}

TEST(LcmTransport, IgnoresItsOwnDatagramsFromBothSendersAndPeersStillGetThem) {
  // The daemon's case: publish_now (the loop's sender) and publish (the publisher
  // thread's) on channels the transport itself subscribes to here, so an echo would be
  // dispatched. Expected: with the filter nothing of its own is read (0 datagrams), a
  // peer transport on the same URL gets both messages, and what the peer sends still
  // arrives (only the own ports are dropped).
  std::unique_ptr<MessageTransport> self = make_lcm_transport(test_url());
  std::unique_ptr<MessageTransport> peer = make_lcm_transport(test_url());
  Received mine, theirs;
  self->subscribe("OUT", [&](const void* d, std::size_t n) { mine.add(d, n); });
  self->subscribe("IN", [&](const void* d, std::size_t n) { mine.add(d, n); });
  peer->subscribe("OUT", [&](const void* d, std::size_t n) { theirs.add(d, n); });
  ASSERT_EQ(self->ignore_own_datagrams(), "");
  const std::vector<std::uint8_t> one(100, 1), two(200, 2), three(50, 3);
  ASSERT_EQ(self->publish_now("OUT", one.data(), one.size()), 0);
  ASSERT_EQ(self->publish("OUT", two.data(), two.size()), 0);
  pump(*peer, [&] { return theirs.messages.size() >= 2; });
  ASSERT_EQ(theirs.messages.size(), 2u);
  EXPECT_EQ(theirs.messages[0], one);
  EXPECT_EQ(theirs.messages[1], two);
  ASSERT_EQ(peer->publish_now("IN", three.data(), three.size()), 0);
  pump(*self, [&] { return !mine.messages.empty(); });
  ASSERT_EQ(mine.messages.size(), 1u);
  EXPECT_EQ(mine.messages[0], three);
  EXPECT_EQ(self->udpm_counters()->datagrams.load(), 1);
  EXPECT_EQ(self->publish_fallbacks(), 0);
  // memq has no datagrams to filter: it says so.
  EXPECT_NE(make_lcm_transport("memq://")->ignore_own_datagrams(), "");
}

TEST(UdpmSender, RefusesWhatDoesNotFitOneDatagramInsteadOfFragmenting) {
  // LCM fragments above one datagram; the loop's sender never does (its messages are
  // ~0.5 kB): 65507 bytes of UDP minus the 8-byte header and "HAND_COMMAND\0".
  UdpmSender tx("239.255.76.67", test_port());
  EXPECT_EQ(UdpmSender::max_payload("HAND_COMMAND"), 65507u - 8u - 13u);
  std::vector<std::uint8_t> big(UdpmSender::max_payload("HAND_COMMAND") + 1);
  EXPECT_EQ(tx.send("HAND_COMMAND", big.data(), big.size()), -EMSGSIZE);
  EXPECT_EQ(tx.send(std::string(64, 'X'), big.data(), 10), -EINVAL);
  EXPECT_EQ(tx.send("", big.data(), 10), -EINVAL);
}

TEST_F(Hostile, HandleReadyReadsAtMostItsBudgetOfMessages) {
  // Three queued datagrams of the channel, a budget of one message per call: one each time.
  UdpmSender tx("239.255.76.67", test_port());
  const std::vector<std::uint8_t> payload(16, 7);
  for (int i = 0; i < 3; ++i) ASSERT_EQ(tx.send("HAND_COMMAND", payload.data(), payload.size()), 0);
  int total = 0;
  for (int i = 0; i < 100 && total < 1; ++i) {
    pollfd p{rx.fd(), POLLIN, 0};
    poll(&p, 1, 100);
    total += rx.handle_ready(1);
  }
  EXPECT_EQ(total, 1);
  EXPECT_EQ(got.messages.size(), 1u);
  for (int i = 0; i < 100 && total < 3; ++i) {
    pollfd p{rx.fd(), POLLIN, 0};
    poll(&p, 1, 100);
    const int n = rx.handle_ready(1);
    EXPECT_LE(n, 1);
    total += n;
  }
  EXPECT_EQ(total, 3);
}

}  // namespace
}  // namespace dexhand
