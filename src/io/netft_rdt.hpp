// SPDX-License-Identifier: Apache-2.0
#pragma once
// ATI Net F/T, Raw Data Transfer (RDT) over UDP: the PC sends an 8-byte request to port 49152, the box streams
// 36-byte records back to the requester. Big-endian throughout:
//   request: uint16 header 0x1234, uint16 command (0 stop, 2 start high-speed real-time streaming, 0x42 set
//            software bias), uint32 sample count (0 = until stopped);
//   record:  uint32 rdt_sequence, uint32 ft_sequence, uint32 status, int32 Fx Fy Fz Tx Ty Tz in counts.
// Checked against ATI's Net F/T manual (9620-05-NET FT, RDT section) as used by the public ROS driver
// ros-drivers/ati_netft_ros_driver (netft_rdt_driver/src/netft_rdt_driver.cpp: RDTRecord::unpack, RDTCommand,
// HEADER 0x1234, CMD_START_HIGH_SPEED_STREAMING 2, a signed sequence difference for lost and out-of-order
// records); the bias command 0x0042 is CMD_SET_SOFTWARE_BIAS of its fork ARC-2018/netft. That driver packs only
// the low 16 bits of the sample count, twice; here it is a full uint32, as the manual has it.
//
// Counts per unit come from configuration (the box's calibration page: "counts per force/torque"); the default
// 1 000 000 counts/N and counts/Nm is the common Net F/T setting, but some calibrations use 1e9 counts/Nm
// (hard-coded in the ROS driver above): always check the box.
#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>

#include "io/sequence_tracker.hpp"
#include "io/udp_socket.hpp"
#include "model/types.hpp"

namespace hfpc::io::netft {

inline constexpr std::uint16_t kRdtPort = 49152;
inline constexpr std::size_t kRequestBytes = 8;
inline constexpr std::size_t kRecordBytes = 36;
inline constexpr std::uint16_t kRequestHeader = 0x1234;

enum class Command : std::uint16_t {
  stop = 0x0000,
  start_realtime = 0x0002,  ///< high-speed real-time streaming
  set_bias = 0x0042,        ///< software bias: the present reading becomes zero
};
const char* to_string(Command command) noexcept;

struct Request {
  Command command = Command::stop;
  std::uint32_t sample_count = 0;  ///< records to send; 0 = until stopped
  friend bool operator==(const Request&, const Request&) = default;
};

struct Record {
  std::uint32_t rdt_sequence = 0;        ///< +1 per record sent
  std::uint32_t ft_sequence = 0;         ///< the box's internal sample counter
  std::uint32_t status = 0;              ///< 0: healthy; anything else: a status code of the box
  std::array<std::int32_t, 6> counts{};  ///< Fx Fy Fz Tx Ty Tz
  friend bool operator==(const Record&, const Record&) = default;
};

enum class RdtError {
  ok,
  wrong_size,       ///< not 8 (request) / 36 (record) bytes; an output buffer too small
  wrong_header,     ///< request header is not 0x1234
  unknown_command,  ///< a request command other than stop, start real-time, set bias
};
const char* to_string(RdtError error) noexcept;

RdtError encode(const Request& request, std::span<std::uint8_t> out) noexcept;
RdtError parse(std::span<const std::uint8_t> datagram, Request& out) noexcept;
RdtError encode(const Record& record, std::span<std::uint8_t> out) noexcept;
RdtError parse(std::span<const std::uint8_t> datagram, Record& out) noexcept;

/// Scale of the counts (the box's calibration).
struct CountsPerUnit {
  double force_counts_per_N = 1'000'000.0;
  double torque_counts_per_Nm = 1'000'000.0;
  /// Throws std::invalid_argument naming the value unless both are in [1, 1e10].
  void validate() const;
};

/// Counts to [f; tau] in N and Nm, axes of the sensor (the box reports what the tool exerts on the sensor).
Wrench to_wrench(const std::array<std::int32_t, 6>& counts, const CountsPerUnit& scale) noexcept;
/// N and Nm to counts, rounded and saturated at the int32 range (non-finite: 0).
std::array<std::int32_t, 6> to_counts(const Wrench& ft, const CountsPerUnit& scale) noexcept;

}  // namespace hfpc::io::netft

namespace hfpc::io {

using SteadyTime = std::chrono::steady_clock::time_point;

/// The newest healthy record, in N and Nm.
struct NetFtSample {
  Wrench ft_s = Wrench::Zero();
  std::uint32_t rdt_sequence = 0;
  std::uint32_t ft_sequence = 0;
  SteadyTime received{};
  bool valid = false;  ///< false until the first healthy record
};

struct NetFtCounters {
  std::uint64_t datagrams = 0;      ///< everything that arrived (from the sensor)
  std::uint64_t records = 0;        ///< healthy, new records taken as the latest
  std::uint64_t wrong_size = 0;     ///< not 36 bytes
  std::uint64_t status_errors = 0;  ///< records with a non-zero status: not used (latched in status())
  std::uint64_t foreign = 0;        ///< datagrams from another address than the sensor's: ignored
  std::uint64_t receive_errors = 0;
  std::uint64_t requests_sent = 0;
  std::uint64_t send_errors = 0;
  SequenceCounts sequence;  ///< lost (gaps), duplicates, out of order (reordered/late), resyncs of rdt_sequence
};

/// The receiving side without a socket: bytes in, the latest healthy wrench and the counters out. A record older
/// than or equal to the latest (duplicate, reordered) is counted and dropped; a gap is counted as lost. Never
/// throws, never allocates.
class RdtStream {
 public:
  explicit RdtStream(const netft::CountsPerUnit& scale, std::int64_t resync_window = 100000);
  /// One datagram from the sensor: true when it became the latest sample.
  bool on_datagram(std::span<const std::uint8_t> datagram, SteadyTime received) noexcept;
  /// Start counting sequences afresh (after a start request: the box restarts rdt_sequence).
  void restart() noexcept { sequence_.restart(); }

  const NetFtSample& latest() const noexcept { return latest_; }
  /// The mean of the records that became the latest since the previous call (RobotMeasurement::ft_cycle_mean_s),
  /// the latest one when none did; NaN before the first record.
  Wrench take_mean() noexcept;
  /// Seconds since the latest healthy record arrived; +infinity before the first one.
  double age_s(SteadyTime now) const noexcept;
  /// The last non-zero status word seen (0: never).
  std::uint32_t latched_status() const noexcept { return latched_status_; }
  const NetFtCounters& counters() const noexcept { return counters_; }
  NetFtCounters& mutable_counters() noexcept { return counters_; }

 private:
  netft::CountsPerUnit scale_;
  SequenceTracker<std::uint32_t> sequence_;
  NetFtSample latest_;
  Wrench sum_since_take_s_ = Wrench::Zero();
  std::uint32_t records_since_take_ = 0;
  std::uint32_t latched_status_ = 0;
  NetFtCounters counters_;
};

struct NetFtConfig {
  std::string sensor_address = "192.168.1.1";  ///< the box's factory address
  std::uint16_t sensor_port = netft::kRdtPort;
  std::string bind_address = "0.0.0.0";
  std::uint16_t local_port = 0;  ///< 0: any free port (the box answers to the requester)
  netft::CountsPerUnit counts;
};

/// The PC side of RDT: start/stop/bias requests, and per cycle poll() then latest() and age_s() for the
/// supervisor's F/T health check (a stale or missing stream stops safely). Allocation-free after construction;
/// only the constructor throws (UdpError, std::invalid_argument).
class NetFtClient {
 public:
  explicit NetFtClient(const NetFtConfig& config);

  /// Requests. UDP may lose them: call start_streaming() again while no record arrives.
  bool start_streaming(std::uint32_t sample_count = 0) noexcept;
  bool stop_streaming() noexcept;
  bool bias() noexcept;

  /// Waits up to timeout for a datagram (zero: only what is waiting), then drains the rest; returns the number of
  /// records that became the latest (0 or more).
  int poll(std::chrono::nanoseconds timeout) noexcept;
  const NetFtSample& latest() const noexcept { return stream_.latest(); }
  /// The mean of the records taken since the previous call or bias request (RdtStream::take_mean).
  Wrench take_mean() noexcept { return stream_.take_mean(); }
  double age_s(SteadyTime now) const noexcept { return stream_.age_s(now); }
  std::uint32_t latched_status() const noexcept { return stream_.latched_status(); }
  const NetFtCounters& counters() const noexcept { return stream_.counters(); }
  std::uint16_t local_port() const noexcept { return socket_.local_port(); }

 private:
  bool request(netft::Command command, std::uint32_t sample_count) noexcept;

  UdpSocket socket_;
  UdpEndpoint sensor_;
  RdtStream stream_;
  std::array<std::uint8_t, 512> buffer_{};
};

/// The box side without a socket (the simulated Net F/T of `hfpc krc-sim`): requests in, records out.
class RdtStreamer {
 public:
  enum class Action { none, start, stop, bias, rejected };
  explicit RdtStreamer(const netft::CountsPerUnit& scale);

  /// A request from `from`: start streams to it (replacing any previous requester), stop ends the stream, bias
  /// asks the caller to bias the sensor. Malformed requests are counted and change nothing.
  Action on_request(std::span<const std::uint8_t> datagram, const UdpEndpoint& from) noexcept;
  bool streaming() const noexcept { return streaming_; }
  const UdpEndpoint& client() const noexcept { return client_; }
  /// The next record of the stream (rdt_sequence from 1 after each start) when streaming; false otherwise or when
  /// the requested sample count has been sent.
  bool next_record(const Wrench& ft_s, std::uint32_t ft_sequence, std::uint32_t status,
                   std::span<std::uint8_t, netft::kRecordBytes> out) noexcept;

  std::uint64_t requests() const noexcept { return requests_; }
  std::uint64_t rejected_requests() const noexcept { return rejected_; }
  std::uint64_t records_sent() const noexcept { return records_; }

 private:
  netft::CountsPerUnit scale_;
  bool streaming_ = false;
  UdpEndpoint client_;
  std::uint32_t remaining_ = 0;  ///< 0 = unlimited
  std::uint32_t rdt_sequence_ = 0;
  std::uint64_t requests_ = 0, rejected_ = 0, records_ = 0;
};

}  // namespace hfpc::io
