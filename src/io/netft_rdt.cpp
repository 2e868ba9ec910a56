// SPDX-License-Identifier: Apache-2.0
#include "io/netft_rdt.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "model/bound.hpp"
#include "model/enum_names.hpp"
#include "model/require.hpp"

namespace hfpc::io::netft {

namespace {

void put16(std::uint8_t* p, std::uint16_t x) noexcept {
  p[0] = static_cast<std::uint8_t>(x >> 8);
  p[1] = static_cast<std::uint8_t>(x & 0xFFu);
}
void put32(std::uint8_t* p, std::uint32_t x) noexcept {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>((x >> (24 - 8 * i)) & 0xFFu);
}
std::uint16_t get16(const std::uint8_t* p) noexcept { return static_cast<std::uint16_t>((p[0] << 8) | p[1]); }
std::uint32_t get32(const std::uint8_t* p) noexcept {
  return (static_cast<std::uint32_t>(p[0]) << 24) | (static_cast<std::uint32_t>(p[1]) << 16) |
         (static_cast<std::uint32_t>(p[2]) << 8) | static_cast<std::uint32_t>(p[3]);
}

bool known(std::uint16_t command) noexcept {
  return command == static_cast<std::uint16_t>(Command::stop) ||
         command == static_cast<std::uint16_t>(Command::start_realtime) ||
         command == static_cast<std::uint16_t>(Command::set_bias);
}

std::int32_t saturated_count(double value) noexcept {
  if (!std::isfinite(value)) return 0;
  const double r = std::round(value);
  if (r >= 2147483647.0) return std::numeric_limits<std::int32_t>::max();
  if (r <= -2147483648.0) return std::numeric_limits<std::int32_t>::min();
  return static_cast<std::int32_t>(r);
}

}  // namespace

constexpr std::array<EnumName<Command>, 3> kCommandNames{{
    {Command::stop, "stop"},
    {Command::start_realtime, "start real-time streaming"},
    {Command::set_bias, "set software bias"},
}};

const char* to_string(Command command) noexcept { return enum_name(kCommandNames, command, "unknown"); }

constexpr std::array<EnumName<RdtError>, 4> kRdtErrorNames{{
    {RdtError::ok, "ok"},
    {RdtError::wrong_size, "wrong size"},
    {RdtError::wrong_header, "wrong header (expected 0x1234)"},
    {RdtError::unknown_command, "unknown command"},
}};

const char* to_string(RdtError error) noexcept { return enum_name(kRdtErrorNames, error, "unknown error"); }

RdtError encode(const Request& request, std::span<std::uint8_t> out) noexcept {
  if (out.size() < kRequestBytes) return RdtError::wrong_size;
  put16(out.data(), kRequestHeader);
  put16(out.data() + 2, static_cast<std::uint16_t>(request.command));
  put32(out.data() + 4, request.sample_count);
  return RdtError::ok;
}

RdtError parse(std::span<const std::uint8_t> datagram, Request& out) noexcept {
  if (datagram.size() != kRequestBytes) return RdtError::wrong_size;
  if (get16(datagram.data()) != kRequestHeader) return RdtError::wrong_header;
  const std::uint16_t command = get16(datagram.data() + 2);
  if (!known(command)) return RdtError::unknown_command;
  out.command = static_cast<Command>(command);
  out.sample_count = get32(datagram.data() + 4);
  return RdtError::ok;
}

RdtError encode(const Record& record, std::span<std::uint8_t> out) noexcept {
  if (out.size() < kRecordBytes) return RdtError::wrong_size;
  put32(out.data(), record.rdt_sequence);
  put32(out.data() + 4, record.ft_sequence);
  put32(out.data() + 8, record.status);
  for (std::size_t i = 0; i < 6; ++i) put32(out.data() + 12 + 4 * i, static_cast<std::uint32_t>(record.counts[i]));
  return RdtError::ok;
}

RdtError parse(std::span<const std::uint8_t> datagram, Record& out) noexcept {
  if (datagram.size() != kRecordBytes) return RdtError::wrong_size;
  out.rdt_sequence = get32(datagram.data());
  out.ft_sequence = get32(datagram.data() + 4);
  out.status = get32(datagram.data() + 8);
  for (std::size_t i = 0; i < 6; ++i) out.counts[i] = static_cast<std::int32_t>(get32(datagram.data() + 12 + 4 * i));
  return RdtError::ok;
}

void CountsPerUnit::validate() const {
  constexpr Require require{"io::netft::CountsPerUnit"};
  require(Bound{.lo = 1.0, .hi = 1e10, .unit = "counts/N"}, "force_counts_per_N", force_counts_per_N);
  require(Bound{.lo = 1.0, .hi = 1e10, .unit = "counts/Nm"}, "torque_counts_per_Nm", torque_counts_per_Nm);
}

Wrench to_wrench(const std::array<std::int32_t, 6>& counts, const CountsPerUnit& scale) noexcept {
  Wrench w;
  for (int i = 0; i < 3; ++i) {
    w[i] = static_cast<double>(counts[static_cast<std::size_t>(i)]) / scale.force_counts_per_N;
    w[i + 3] = static_cast<double>(counts[static_cast<std::size_t>(i + 3)]) / scale.torque_counts_per_Nm;
  }
  return w;
}

std::array<std::int32_t, 6> to_counts(const Wrench& ft, const CountsPerUnit& scale) noexcept {
  std::array<std::int32_t, 6> c{};
  for (int i = 0; i < 3; ++i) {
    c[static_cast<std::size_t>(i)] = saturated_count(ft[i] * scale.force_counts_per_N);
    c[static_cast<std::size_t>(i + 3)] = saturated_count(ft[i + 3] * scale.torque_counts_per_Nm);
  }
  return c;
}

}  // namespace hfpc::io::netft

namespace hfpc::io {

RdtStream::RdtStream(const netft::CountsPerUnit& scale, std::int64_t resync_window)
    : scale_(scale), sequence_(resync_window) {
  scale_.validate();
}

bool RdtStream::on_datagram(std::span<const std::uint8_t> datagram, SteadyTime received) noexcept {
  ++counters_.datagrams;
  netft::Record record;
  if (netft::parse(datagram, record) != netft::RdtError::ok) {
    ++counters_.wrong_size;
    return false;
  }
  const SequenceVerdict verdict = sequence_.observe(record.rdt_sequence);
  counters_.sequence = sequence_.counts();
  if (!is_new(verdict)) return false;
  if (record.status != 0) {
    // A faulted record is not used: the stream goes stale and the supervisor stops safely.
    ++counters_.status_errors;
    latched_status_ = record.status;
    return false;
  }
  latest_.ft_s = netft::to_wrench(record.counts, scale_);
  latest_.rdt_sequence = record.rdt_sequence;
  latest_.ft_sequence = record.ft_sequence;
  latest_.received = received;
  latest_.valid = true;
  sum_since_take_s_ += latest_.ft_s;
  ++records_since_take_;
  ++counters_.records;
  return true;
}

Wrench RdtStream::take_mean() noexcept {
  if (!latest_.valid) return Wrench::Constant(std::numeric_limits<double>::quiet_NaN());
  const Wrench mean_s =
      records_since_take_ > 1 ? Wrench(sum_since_take_s_ / static_cast<double>(records_since_take_)) : latest_.ft_s;
  sum_since_take_s_.setZero();
  records_since_take_ = 0;
  return mean_s;
}

double RdtStream::age_s(SteadyTime now) const noexcept {
  if (!latest_.valid) return std::numeric_limits<double>::infinity();
  return std::chrono::duration<double>(now - latest_.received).count();
}

NetFtClient::NetFtClient(const NetFtConfig& config)
    : socket_(config.bind_address, config.local_port),
      sensor_(make_endpoint(config.sensor_address, config.sensor_port)),
      stream_(config.counts) {}

bool NetFtClient::request(netft::Command command, std::uint32_t sample_count) noexcept {
  std::array<std::uint8_t, netft::kRequestBytes> out{};
  netft::encode(netft::Request{command, sample_count}, out);
  if (command == netft::Command::start_realtime) stream_.restart();
  NetFtCounters& c = stream_.mutable_counters();
  if (!socket_.send_to(out, sensor_).ok()) {
    ++c.send_errors;
    return false;
  }
  ++c.requests_sent;
  return true;
}

bool NetFtClient::start_streaming(std::uint32_t sample_count) noexcept {
  return request(netft::Command::start_realtime, sample_count);
}
bool NetFtClient::stop_streaming() noexcept { return request(netft::Command::stop, 0); }
bool NetFtClient::bias() noexcept {
  (void)stream_.take_mean();  // the records taken before the request carry the old offset: not in the next mean
  return request(netft::Command::set_bias, 0);
}

int NetFtClient::poll(std::chrono::nanoseconds timeout) noexcept {
  int accepted = 0;
  bool first = true;
  for (;;) {
    UdpEndpoint from;
    const UdpResult r = socket_.receive_from(buffer_, from, first ? timeout : std::chrono::nanoseconds(0));
    first = false;
    if (r.status == UdpStatus::error) ++stream_.mutable_counters().receive_errors;
    if (!r.ok()) break;
    if (from.address != sensor_.address || from.port != sensor_.port) {
      ++stream_.mutable_counters().foreign;
      continue;
    }
    // A datagram larger than the buffer was truncated to the buffer's size, which is not a record's either.
    const std::span<const std::uint8_t> datagram(buffer_.data(), std::min(r.bytes, buffer_.size()));
    if (stream_.on_datagram(datagram, std::chrono::steady_clock::now())) ++accepted;
  }
  return accepted;
}

RdtStreamer::RdtStreamer(const netft::CountsPerUnit& scale) : scale_(scale) { scale_.validate(); }

RdtStreamer::Action RdtStreamer::on_request(std::span<const std::uint8_t> datagram, const UdpEndpoint& from) noexcept {
  ++requests_;
  netft::Request request;
  if (netft::parse(datagram, request) != netft::RdtError::ok) {
    ++rejected_;
    return Action::rejected;
  }
  switch (request.command) {
    case netft::Command::start_realtime:
      streaming_ = true;
      client_ = from;
      remaining_ = request.sample_count;
      rdt_sequence_ = 0;
      return Action::start;
    case netft::Command::stop:
      streaming_ = false;
      return Action::stop;
    case netft::Command::set_bias:
      return Action::bias;
  }
  ++rejected_;
  return Action::rejected;
}

bool RdtStreamer::next_record(const Wrench& ft_s, std::uint32_t ft_sequence, std::uint32_t status,
                              std::span<std::uint8_t, netft::kRecordBytes> out) noexcept {
  if (!streaming_) return false;
  netft::Record record;
  record.rdt_sequence = ++rdt_sequence_;
  record.ft_sequence = ft_sequence;
  record.status = status;
  record.counts = netft::to_counts(ft_s, scale_);
  netft::encode(record, out);
  ++records_;
  if (remaining_ > 0 && --remaining_ == 0) streaming_ = false;  // the requested number of records went out
  return true;
}

}  // namespace hfpc::io
