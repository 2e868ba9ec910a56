// SPDX-License-Identifier: Apache-2.0
// ATI Net F/T RDT: request and record bytes by hand (big-endian), counts per unit, the sequence tracker, the
// stream's fault counting (loss, duplicates, reordering, wrong size, status errors) and a loopback exchange with a
// box socket in the same thread. Also the UDP socket's setup errors and timeouts.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "io/netft_rdt.hpp"
#include "io/sequence_tracker.hpp"
#include "io/udp_socket.hpp"
#include "support/alloc_counter.hpp"

namespace {

using namespace hfpc;
using namespace hfpc::io;
using Bytes = std::vector<std::uint8_t>;
using namespace std::chrono_literals;

void put32be(Bytes& b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (24 - 8 * i));
}

Bytes record_bytes(std::uint32_t rdt_seq, std::uint32_t status = 0, std::int32_t fz_counts = 3'000'000) {
  Bytes b(36, 0);
  put32be(b, 0, rdt_seq);
  put32be(b, 4, 1000 + rdt_seq);  // ft_sequence
  put32be(b, 8, status);
  put32be(b, 12, static_cast<std::uint32_t>(-1'500'000));  // Fx
  put32be(b, 16, 250'000);                                 // Fy
  put32be(b, 20, static_cast<std::uint32_t>(fz_counts));   // Fz
  put32be(b, 24, 1);                                       // Tx
  put32be(b, 28, static_cast<std::uint32_t>(-2));          // Ty
  put32be(b, 32, 2'000'000);                               // Tz
  return b;
}

TEST(SequenceTracker, CountsGapsDuplicatesReorderingAndWraps) {
  SequenceTracker<std::uint16_t> t(1000);
  EXPECT_EQ(t.observe(65533), SequenceVerdict::first);
  EXPECT_EQ(t.observe(65534), SequenceVerdict::in_order);
  EXPECT_EQ(t.observe(1), SequenceVerdict::gap);  // 65535 and 0 never came (wrapped)
  EXPECT_EQ(t.observe(1), SequenceVerdict::duplicate);
  EXPECT_EQ(t.observe(0), SequenceVerdict::out_of_order);
  EXPECT_EQ(t.observe(2), SequenceVerdict::in_order);
  EXPECT_EQ(t.observe(40000), SequenceVerdict::resync);  // the sender restarted
  EXPECT_EQ(t.observe(40001), SequenceVerdict::in_order);
  const SequenceCounts& c = t.counts();
  EXPECT_EQ(c.accepted, 6u);
  EXPECT_EQ(c.lost, 2u);
  EXPECT_EQ(c.duplicates, 1u);
  EXPECT_EQ(c.out_of_order, 1u);
  EXPECT_EQ(c.resyncs, 1u);

  SequenceTracker<std::uint32_t> r(100);
  r.observe(0xFFFFFFFEu);
  EXPECT_EQ(r.observe(0u), SequenceVerdict::gap);  // 0xFFFFFFFF lost across the wrap
  EXPECT_EQ(r.counts().lost, 1u);
  r.restart();
  EXPECT_EQ(r.observe(5u), SequenceVerdict::first);
}

TEST(NetFtRdt, RequestBytesAreBigEndian) {
  Bytes b(8, 0xEE);
  ASSERT_EQ(netft::encode(netft::Request{netft::Command::start_realtime, 0}, b), netft::RdtError::ok);
  EXPECT_EQ(b, (Bytes{0x12, 0x34, 0x00, 0x02, 0x00, 0x00, 0x00, 0x00}));
  netft::encode(netft::Request{netft::Command::set_bias, 0}, b);
  EXPECT_EQ(b, (Bytes{0x12, 0x34, 0x00, 0x42, 0x00, 0x00, 0x00, 0x00}));
  netft::encode(netft::Request{netft::Command::stop, 0x01020304}, b);
  EXPECT_EQ(b, (Bytes{0x12, 0x34, 0x00, 0x00, 0x01, 0x02, 0x03, 0x04}));

  netft::Request r;
  ASSERT_EQ(netft::parse(Bytes{0x12, 0x34, 0x00, 0x02, 0x00, 0x00, 0x01, 0x00}, r), netft::RdtError::ok);
  EXPECT_EQ(r.command, netft::Command::start_realtime);
  EXPECT_EQ(r.sample_count, 256u);
  EXPECT_EQ(netft::parse(Bytes{0x12, 0x34, 0x00, 0x02, 0x00, 0x00, 0x01}, r), netft::RdtError::wrong_size);
  EXPECT_EQ(netft::parse(Bytes{0x34, 0x12, 0x00, 0x02, 0x00, 0x00, 0x00, 0x00}, r), netft::RdtError::wrong_header);
  EXPECT_EQ(netft::parse(Bytes{0x12, 0x34, 0x00, 0x03, 0x00, 0x00, 0x00, 0x00}, r), netft::RdtError::unknown_command);
  Bytes tiny(7);
  EXPECT_EQ(netft::encode(netft::Request{}, tiny), netft::RdtError::wrong_size);
}

TEST(NetFtRdt, RecordBytesAndCountsPerUnit) {
  netft::Record rec;
  ASSERT_EQ(netft::parse(record_bytes(0x01020304, 0x80000000u), rec), netft::RdtError::ok);
  EXPECT_EQ(rec.rdt_sequence, 0x01020304u);
  EXPECT_EQ(rec.ft_sequence, 1000u + 0x01020304u);
  EXPECT_EQ(rec.status, 0x80000000u);
  EXPECT_EQ(rec.counts, (std::array<std::int32_t, 6>{-1'500'000, 250'000, 3'000'000, 1, -2, 2'000'000}));
  Bytes again(36);
  netft::encode(rec, again);
  EXPECT_EQ(again, record_bytes(0x01020304, 0x80000000u));
  EXPECT_EQ(netft::parse(Bytes(35), rec), netft::RdtError::wrong_size);
  EXPECT_EQ(netft::parse(Bytes(37), rec), netft::RdtError::wrong_size);

  const netft::CountsPerUnit def;
  EXPECT_EQ(def.force_counts_per_N, 1e6);
  EXPECT_EQ(def.torque_counts_per_Nm, 1e6);
  const Wrench w = netft::to_wrench(rec.counts, def);
  EXPECT_DOUBLE_EQ(w[0], -1.5);
  EXPECT_DOUBLE_EQ(w[2], 3.0);
  EXPECT_DOUBLE_EQ(w[5], 2.0);
  const netft::CountsPerUnit fine{1e6, 1e9};
  EXPECT_DOUBLE_EQ(netft::to_wrench(rec.counts, fine)[5], 2e-3);
  // Back to counts: rounded, saturated, NaN -> 0.
  Wrench big = Wrench::Zero();
  big << 1.2345674, -3000.0, std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0, 2.5e-7;
  const auto c = netft::to_counts(big, def);
  EXPECT_EQ(c[0], 1'234'567);
  EXPECT_EQ(c[1], std::numeric_limits<std::int32_t>::min());
  EXPECT_EQ(c[2], 0);
  EXPECT_EQ(c[5], 0);
  EXPECT_THROW((netft::CountsPerUnit{0.0, 1e6}.validate()), std::invalid_argument);
  EXPECT_THROW((netft::CountsPerUnit{1e6, std::numeric_limits<double>::quiet_NaN()}.validate()), std::invalid_argument);
}

TEST(NetFtRdt, StreamCountsEveryFaultAndKeepsTheNewestHealthyRecord) {
  RdtStream s(netft::CountsPerUnit{});
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_TRUE(std::isinf(s.age_s(t0)));
  EXPECT_TRUE(s.on_datagram(record_bytes(1), t0));
  EXPECT_TRUE(s.on_datagram(record_bytes(2), t0));
  EXPECT_TRUE(s.on_datagram(record_bytes(5, 0, 4'000'000), t0 + 2ms));  // 3 and 4 lost (for now)
  EXPECT_FALSE(s.on_datagram(record_bytes(5), t0 + 3ms));               // duplicate
  EXPECT_FALSE(s.on_datagram(record_bytes(4), t0 + 3ms));               // reordered: late
  EXPECT_FALSE(s.on_datagram(Bytes(35, 0), t0 + 3ms));                  // wrong size
  EXPECT_FALSE(s.on_datagram(Bytes(916, 0), t0 + 3ms));                 // an FRI datagram on the wrong port
  EXPECT_FALSE(s.on_datagram(record_bytes(6, 0x00010000u), t0 + 4ms));  // status error: not used
  EXPECT_EQ(s.latest().rdt_sequence, 5u);
  EXPECT_DOUBLE_EQ(s.latest().ft_s[2], 4.0);
  EXPECT_NEAR(s.age_s(t0 + 12ms), 0.010, 1e-9);
  EXPECT_TRUE(s.on_datagram(record_bytes(7), t0 + 5ms));
  const NetFtCounters& c = s.counters();
  EXPECT_EQ(c.datagrams, 9u);
  EXPECT_EQ(c.records, 4u);
  EXPECT_EQ(c.wrong_size, 2u);
  EXPECT_EQ(c.status_errors, 1u);
  EXPECT_EQ(c.sequence.lost, 2u);
  EXPECT_EQ(c.sequence.duplicates, 1u);
  EXPECT_EQ(c.sequence.out_of_order, 1u);
  EXPECT_EQ(s.latched_status(), 0x00010000u);
}

TEST(NetFtRdt, TheCycleMeanAveragesTheRecordsTakenSinceTheLastCall) {
  RdtStream s(netft::CountsPerUnit{});
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_TRUE(s.take_mean().array().isNaN().all()) << "no record yet";
  // Fz counts 3, 4 and 8 N (CountsPerUnit 1e6): taken in one cycle, their mean is 5 N; the other axes are equal.
  EXPECT_TRUE(s.on_datagram(record_bytes(1, 0, 3'000'000), t0));
  EXPECT_TRUE(s.on_datagram(record_bytes(2, 0, 4'000'000), t0 + 1ms));
  EXPECT_FALSE(s.on_datagram(record_bytes(2, 0, 90'000'000), t0 + 1ms));            // a duplicate is not averaged
  EXPECT_FALSE(s.on_datagram(record_bytes(3, 0x00010000u, 90'000'000), t0 + 1ms));  // nor a faulted record
  EXPECT_TRUE(s.on_datagram(record_bytes(4, 0, 8'000'000), t0 + 2ms));
  const Wrench mean_s = s.take_mean();
  EXPECT_DOUBLE_EQ(mean_s[2], 5.0);
  EXPECT_DOUBLE_EQ(mean_s[0], s.latest().ft_s[0]);
  // No record in the next cycle: the latest one; one record: that record.
  EXPECT_EQ(s.take_mean(), s.latest().ft_s);
  EXPECT_TRUE(s.on_datagram(record_bytes(5, 0, 2'000'000), t0 + 3ms));
  EXPECT_DOUBLE_EQ(s.take_mean()[2], 2.0);
}

TEST(NetFtRdt, BoxSideStreamsToTheRequesterAndRejectsMalformedRequests) {
  RdtStreamer box(netft::CountsPerUnit{});
  std::array<std::uint8_t, 36> out{};
  const Wrench w = (Wrench() << 1, 2, 3, 0.1, 0.2, 0.3).finished();
  EXPECT_FALSE(box.next_record(w, 0, 0, out));  // nobody asked
  const UdpEndpoint pc{0x7F000001, 40000};
  Bytes start(8);
  netft::encode(netft::Request{netft::Command::start_realtime, 2}, start);
  EXPECT_EQ(box.on_request(start, pc), RdtStreamer::Action::start);
  EXPECT_EQ(box.client(), pc);
  ASSERT_TRUE(box.next_record(w, 10, 0, out));
  netft::Record r;
  netft::parse(out, r);
  EXPECT_EQ(r.rdt_sequence, 1u);
  EXPECT_EQ(r.ft_sequence, 10u);
  EXPECT_EQ(r.counts[2], 3'000'000);
  EXPECT_EQ(r.counts[5], 300'000);
  ASSERT_TRUE(box.next_record(w, 11, 0, out));
  EXPECT_FALSE(box.next_record(w, 12, 0, out));  // the two requested records went out
  EXPECT_EQ(box.on_request(Bytes{1, 2, 3}, pc), RdtStreamer::Action::rejected);
  Bytes bias(8);
  netft::encode(netft::Request{netft::Command::set_bias, 0}, bias);
  EXPECT_EQ(box.on_request(bias, pc), RdtStreamer::Action::bias);
  EXPECT_EQ(box.requests(), 3u);
  EXPECT_EQ(box.rejected_requests(), 1u);
  EXPECT_EQ(box.records_sent(), 2u);
}

TEST(UdpSocket, SetupErrorsNameTheAddressAndPort) {
  EXPECT_THROW(make_endpoint("localhost", 1), UdpError);  // dotted IPv4 only
  EXPECT_THROW(make_endpoint("300.1.1.1", 1), UdpError);
  UdpSocket a("127.0.0.1", 0);
  ASSERT_NE(a.local_port(), 0);
  try {
    UdpSocket b("127.0.0.1", a.local_port());
    ADD_FAILURE() << "bound the same port twice";
  } catch (const UdpError& e) {
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:" + std::to_string(a.local_port())), std::string::npos) << e.what();
  }
  EXPECT_EQ(to_string(UdpEndpoint{0x7F000001, 49938}), "127.0.0.1:49938");
}

TEST(UdpSocket, TimeoutsAreBoundedAndTruncationShowsTheRealSize) {
  UdpSocket a("127.0.0.1", 0), b("127.0.0.1", 0);
  std::array<std::uint8_t, 64> buf{};
  UdpEndpoint from;
  const auto t0 = std::chrono::steady_clock::now();
  const UdpResult none = a.receive_from(buf, from, 2ms);
  const double waited_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(none.status, UdpStatus::timeout);
  EXPECT_GE(waited_s, 0.0015);
  EXPECT_LT(waited_s, 0.5);
  const Bytes big(100, 7);
  ASSERT_TRUE(b.send_to(big, UdpEndpoint{0x7F000001, a.local_port()}).ok());
  const UdpResult got = a.receive_from(buf, from, 100ms);
  ASSERT_TRUE(got.ok());
  EXPECT_EQ(got.bytes, 100u);  // more than the 64-byte buffer: truncated
  EXPECT_EQ(from.port, b.local_port());
  EXPECT_EQ(wait_readable(a, b, 0ns), 0);
}

TEST(NetFtClient, LoopbackWithABoxCountsFaultsAndAllocatesNothingPerPoll) {
  UdpSocket box_socket("127.0.0.1", 0);
  NetFtConfig config;
  config.sensor_address = "127.0.0.1";
  config.sensor_port = box_socket.local_port();
  config.bind_address = "127.0.0.1";
  NetFtClient client(config);
  const UdpEndpoint client_ep{0x7F000001, client.local_port()};
  UdpSocket stranger("127.0.0.1", 0);

  ASSERT_TRUE(client.start_streaming());
  std::array<std::uint8_t, 64> buf{};
  UdpEndpoint from;
  const UdpResult req = box_socket.receive_from(buf, from, 500ms);
  ASSERT_TRUE(req.ok());
  RdtStreamer box(netft::CountsPerUnit{});
  ASSERT_EQ(box.on_request(std::span<const std::uint8_t>(buf.data(), req.bytes), from), RdtStreamer::Action::start);
  EXPECT_EQ(box.client(), client_ep);

  // Records 1, 2, 2 (duplicate), 4, 3 (reordered), a 20-byte datagram, a record from a stranger.
  for (std::uint32_t seq : {1u, 2u, 2u, 4u, 3u}) box_socket.send_to(record_bytes(seq), box.client());
  box_socket.send_to(Bytes(20, 0), box.client());
  stranger.send_to(record_bytes(99), box.client());
  int accepted = 0;
  for (int i = 0; i < 100 && client.counters().datagrams < 6; ++i) accepted += client.poll(20ms);
  EXPECT_EQ(accepted, 3);
  const NetFtCounters& c = client.counters();
  EXPECT_EQ(c.records, 3u);
  EXPECT_EQ(c.sequence.duplicates, 1u);
  EXPECT_EQ(c.sequence.out_of_order, 1u);
  EXPECT_EQ(c.sequence.lost, 1u);
  EXPECT_EQ(c.wrong_size, 1u);
  for (int i = 0; i < 10 && c.foreign == 0; ++i) client.poll(5ms);
  EXPECT_EQ(c.foreign, 1u);
  EXPECT_EQ(client.latest().rdt_sequence, 4u);
  EXPECT_DOUBLE_EQ(client.latest().ft_s[2], 3.0);
  EXPECT_LT(client.age_s(std::chrono::steady_clock::now()), 5.0);

  // Bias and stop reach the box.
  ASSERT_TRUE(client.bias());
  const UdpResult bias = box_socket.receive_from(buf, from, 500ms);
  ASSERT_TRUE(bias.ok());
  EXPECT_EQ(box.on_request(std::span<const std::uint8_t>(buf.data(), bias.bytes), from), RdtStreamer::Action::bias);
  // The records taken before the bias request (three of 3 N) leave the cycle's mean: after it only record 5 counts.
  box_socket.send_to(record_bytes(5, 0, 5'000'000), box.client());
  for (int i = 0; i < 100 && c.records < 4; ++i) client.poll(20ms);
  ASSERT_EQ(c.records, 4u);
  EXPECT_DOUBLE_EQ(client.take_mean()[2], 5.0);

  // Streaming again restarts the sequences on both sides; then per cycle: poll and read, no heap.
  ASSERT_TRUE(client.start_streaming());
  const UdpResult again = box_socket.receive_from(buf, from, 500ms);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(box.on_request(std::span<const std::uint8_t>(buf.data(), again.bytes), from), RdtStreamer::Action::start);
  std::array<std::uint8_t, 36> rec{};
  const hfpc::test::AllocationScope scope;
  for (int i = 0; i < 200; ++i) {
    box.next_record(Wrench::Constant(0.5), static_cast<std::uint32_t>(i), 0, rec);
    box_socket.send_to(rec, box.client());
    client.poll(2ms);
    (void)client.take_mean();
    (void)client.age_s(std::chrono::steady_clock::now());
  }
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_GT(client.counters().records, 3u + 150u);
  EXPECT_EQ(client.counters().sequence.resyncs, 0u);
  EXPECT_EQ(client.counters().sequence.out_of_order, 1u);  // rdt_sequence restarted at 1 without counting as late
}

// Every request command and parse error its own name; a value outside the enum named as such.
TEST(NetFtRdt, EveryCommandAndErrorHasItsName) {
  EXPECT_STREQ(to_string(netft::Command::stop), "stop");
  EXPECT_STREQ(to_string(netft::Command::start_realtime), "start real-time streaming");
  EXPECT_STREQ(to_string(netft::Command::set_bias), "set software bias");
  EXPECT_STREQ(to_string(static_cast<netft::Command>(0x7)), "unknown");
  std::set<std::string> errors;
  for (const netft::RdtError e : {netft::RdtError::ok, netft::RdtError::wrong_size, netft::RdtError::wrong_header,
                                  netft::RdtError::unknown_command})
    errors.insert(to_string(e));
  EXPECT_EQ(errors.size(), 4u);
  EXPECT_EQ(errors.count("unknown error"), 0u);
  EXPECT_STREQ(to_string(static_cast<netft::RdtError>(99)), "unknown error");
}

}  // namespace
