// SPDX-License-Identifier: Apache-2.0
// io::FriRobot, the RobotInterface over FRI 1.0 and Net F/T, against a KRC and a Net F/T box played by the test
// on loopback sockets, one datagram at a time: what measure() carries, the answer to each measurement (torque only
// in CMD with quality >= BAD), every datagram fault counted and kept out of the loop, the supervisor's stops when
// the quality drops below BAD or the F/T stream stalls, the loop's end when the link is lost, and no allocation
// per cycle. Every wait is bounded (100 ms at most per datagram).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include "app/control_loop.hpp"
#include "io/fri_robot.hpp"
#include "model/robot_model.hpp"
#include "support/alloc_counter.hpp"
#include "support/robot_files.hpp"
#include "task/supervisor.hpp"

namespace {

using namespace hfpc;
using namespace hfpc::io;
using namespace std::chrono_literals;

constexpr double kCycle_s = 0.003;
const JointVector kStartQ = (JointVector() << 0.525, 0.800, -0.272, -1.391, -1.549, 1.266, -0.949).finished();

/// The KRC's FRI side and the Net F/T box, both driven by the test.
class FakeRobotSide {
 public:
  FakeRobotSide() {
    msr_.robot.control = fri::Control::joint_impedance;
    msr_.intf.desired_msr_sample_time_s = static_cast<float>(kCycle_s);
    for (std::size_t j = 0; j < 7; ++j) msr_.data.msr_jnt_pos[j] = static_cast<float>(kStartQ[static_cast<int>(j)]);
  }
  FriRobotConfig robot_config() const {
    FriRobotConfig c;
    c.fri.bind_address = "127.0.0.1";
    c.fri.port = 0;
    c.ft.sensor_address = "127.0.0.1";
    c.ft.sensor_port = box_.local_port();
    c.ft.bind_address = "127.0.0.1";
    c.control_period_s = kCycle_s;
    c.measurement_timeout = 100ms;
    c.link_timeout = 200ms;
    c.ft_wait = 0ns;  // the test sends the record before the measurement
    c.max_cycles = 1000;
    return c;
  }
  void attach(const FriRobot& robot) {
    fri_to_ = {0x7F000001, robot.fri().local_port()};
    ft_to_ = {0x7F000001, robot.ft().local_port()};
  }
  /// The next measurement's bytes (sequence +1, time +1 cycle).
  const std::array<std::uint8_t, fri::kMsrDatagramBytes>& next_measurement(fri::State state, fri::Quality quality) {
    ++seq_;
    msr_.head = {seq_, 0, static_cast<std::uint16_t>(fri::kMsrDatagramBytes), fri::kMsrDatagramId};
    msr_.intf.state = state;
    msr_.intf.quality = quality;
    msr_.intf.timestamp_s = static_cast<float>(kCycle_s * seq_);
    msr_.data.msr_jnt_trq[0] = 0.001f * static_cast<float>(seq_);
    fri::encode(msr_, last_);
    return last_;
  }
  void send(std::span<const std::uint8_t> bytes) { krc_.send_to(bytes, fri_to_); }
  void send_record(const Wrench& ft_s) {
    netft::Record r;
    r.rdt_sequence = ++rdt_;
    r.ft_sequence = rdt_;
    r.counts = netft::to_counts(ft_s, counts_);
    std::array<std::uint8_t, netft::kRecordBytes> b{};
    netft::encode(r, b);
    box_.send_to(b, ft_to_);
  }
  /// The robot's answer to the last measurement, decoded; false when none came within 100 ms.
  bool answer(fri::CmdData& cmd) {
    UdpEndpoint from;
    const UdpResult r = krc_.receive_from(in_, from, 100ms);
    return r.ok() && fri::decode(std::span<const std::uint8_t>(in_.data(), r.bytes), cmd) == fri::FriError::ok;
  }
  fri::MsrData& msr() { return msr_; }
  const std::array<std::uint8_t, fri::kMsrDatagramBytes>& last() const { return last_; }

 private:
  UdpSocket krc_{"127.0.0.1", 0};
  UdpSocket box_{"127.0.0.1", 0};
  UdpEndpoint fri_to_, ft_to_;
  fri::MsrData msr_;
  std::array<std::uint8_t, fri::kMsrDatagramBytes> last_{};
  std::array<std::uint8_t, 2048> in_{};
  std::uint16_t seq_ = 0;
  std::uint32_t rdt_ = 0;
  netft::CountsPerUnit counts_;
};

Wrench wrench_of(int k) { return (Wrench() << 0.1 * k, -0.2, 3.0, 0.01, -0.02, 0.003 * k).finished(); }

TEST(FriRobot, MeasuresTheLatestDatagramsAndAnswersEachWithoutAllocating) {
  FakeRobotSide side;
  FriRobot robot(side.robot_config());
  side.attach(robot);
  RobotCommand command;
  command.tau_add_Nm << 1.5, -2.0, 0.25, 0.0, 0.125, -0.5, 3.0;
  fri::CmdData cmd;
  RobotMeasurement m;
  int answered_with_torque = 0;
  const auto one_cycle = [&](int k) {
    side.send_record(wrench_of(k));
    side.send(side.next_measurement(fri::State::command, fri::Quality::perfect));
    robot.step_cycle();
    m = robot.measure();
    robot.command(command);
    if (side.answer(cmd) && cmd.cmd.add_jnt_trq[6] == 3.0f) ++answered_with_torque;
  };
  one_cycle(0);  // the first cycle outside the allocation count
  const hfpc::test::AllocationScope scope;
  for (int k = 1; k <= 200; ++k) one_cycle(k);
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_EQ(answered_with_torque, 201);
  // The measurement as sent: the cycle, the time stamp, q and tau (float32), the Net F/T record of the cycle.
  EXPECT_EQ(m.cycle, 201u);
  EXPECT_DOUBLE_EQ(m.time_s, static_cast<double>(static_cast<float>(kCycle_s * 201)));
  EXPECT_DOUBLE_EQ(m.q_msr_rad[1], static_cast<double>(static_cast<float>(kStartQ[1])));
  EXPECT_DOUBLE_EQ(m.tau_msr_Nm[0], static_cast<double>(0.001f * 201.0f));
  EXPECT_NEAR(m.ft_raw_s[0], 0.1 * 200, 1e-6);  // counts at 1e6 per N: 1 uN
  EXPECT_NEAR(m.ft_raw_s[5], 0.003 * 200, 1e-6);
  EXPECT_TRUE(m.torque_accepted);
  // The answer: the sequence reflected, K = D = 0, jntPos = msrJntPos.
  EXPECT_EQ(cmd.head.refl_seq_count, 201u);
  EXPECT_EQ(cmd.cmd.jnt_stiffness[2], 0.0f);
  EXPECT_EQ(cmd.cmd.jnt_pos[3], static_cast<float>(kStartQ[3]));
  EXPECT_EQ(robot.applied_command_Nm(), command.tau_add_Nm);
  EXPECT_EQ(robot.round_trips_us().size(), 201u);
  EXPECT_EQ(robot.counters().ft_stale_cycles, 0u);
}

TEST(FriRobot, FaultyDuplicateAndLateDatagramsAreCountedAndNeverReachTheLoop) {
  FakeRobotSide side;
  FriRobot robot(side.robot_config());
  side.attach(robot);
  fri::CmdData cmd;
  const auto valid_cycle = [&] {
    side.send_record(wrench_of(1));
    side.send(side.next_measurement(fri::State::command, fri::Quality::perfect));
    robot.step_cycle();
    robot.command(RobotCommand{});
    return side.answer(cmd);
  };
  ASSERT_TRUE(valid_cycle());
  const auto first = side.last();
  ASSERT_TRUE(valid_cycle());
  const std::uint64_t cycle_before = robot.measure().cycle;

  // Each fault, then a valid measurement: step_cycle() returns the valid one only.
  side.send(std::span<const std::uint8_t>(first.data(), 100));  // wrong size
  auto wrong_id = side.next_measurement(fri::State::command, fri::Quality::perfect);
  wrong_id[6] = 0x05;  // datagramId 0x2005
  side.send(wrong_id);
  side.msr().data.msr_jnt_pos[2] = std::numeric_limits<float>::quiet_NaN();
  side.send(side.next_measurement(fri::State::command, fri::Quality::perfect));  // NaN field
  side.msr().data.msr_jnt_pos[2] = static_cast<float>(kStartQ[2]);
  side.send(first);  // late: older than the last one taken
  ASSERT_TRUE(valid_cycle());
  side.send(side.last());  // duplicate of the one just answered
  ASSERT_TRUE(valid_cycle());
  side.next_measurement(fri::State::command, fri::Quality::perfect);  // lost: never sent
  ASSERT_TRUE(valid_cycle());

  const FriRemoteCounters& c = robot.fri().counters();
  EXPECT_EQ(c.wrong_size, 1u);
  EXPECT_EQ(c.wrong_datagram_id, 1u);
  EXPECT_EQ(c.non_finite, 1u);
  EXPECT_EQ(c.sequence.out_of_order, 1u);
  EXPECT_EQ(c.sequence.duplicates, 1u);
  EXPECT_EQ(c.sequence.lost, 3u);  // the wrong-id, NaN and never-sent sequence numbers
  EXPECT_EQ(c.answers, 5u);
  const RobotMeasurement m = robot.measure();
  EXPECT_TRUE(m.q_msr_rad.allFinite());
  EXPECT_GT(m.cycle, cycle_before);
  EXPECT_EQ(robot.counters().cycles, 5u);
}

TEST(FriRobot, TheSupervisorStopsWhenQualityDropsBelowBadAndNoTorqueGoesOut) {
  FakeRobotSide side;
  FriRobot robot(side.robot_config());
  side.attach(robot);
  const model::RobotModel model = model::RobotModel::from_urdf_file(hfpc::test::lwr_urdf_path());
  task::Supervisor supervisor;
  supervisor.configure(model, task::SupervisorConfig{});
  RobotCommand command;
  command.tau_add_Nm.setConstant(0.5);
  fri::CmdData cmd;
  const auto cycle = [&](int k, fri::State state, fri::Quality quality) {
    side.send_record(wrench_of(k));
    side.send(side.next_measurement(state, quality));
    robot.step_cycle();
    const RobotMeasurement m = robot.measure();
    const task::SupervisorVerdict v = supervisor.check(m.time_s, kCycle_s, m, task::TaskStatus{}, command);
    robot.command(command);
    EXPECT_TRUE(side.answer(cmd));
    return v;
  };
  for (int k = 0; k < 10; ++k) {
    const task::SupervisorVerdict v = cycle(k, fri::State::command, fri::Quality::bad);
    EXPECT_TRUE(v.ok()) << v.reason;
    EXPECT_EQ(cmd.cmd.add_jnt_trq[0], 0.5f);  // BAD still commands
  }
  const task::SupervisorVerdict v = cycle(10, fri::State::command, fri::Quality::unacceptable);
  EXPECT_EQ(v.code, task::FaultCode::robot_not_commanding);
  EXPECT_FALSE(robot.measure().torque_accepted);
  for (float tau : cmd.cmd.add_jnt_trq) EXPECT_EQ(tau, 0.0f);
  EXPECT_EQ(robot.applied_command_Nm(), JointVector::Zero());
  EXPECT_EQ(robot.counters().cycles_without_torque, 1u);
}

TEST(FriRobot, AStalledFtStreamRepeatsTheLastRecordUntilTheSupervisorStops) {
  FakeRobotSide side;
  FriRobot robot(side.robot_config());
  side.attach(robot);
  const model::RobotModel model = model::RobotModel::from_urdf_file(hfpc::test::lwr_urdf_path());
  task::SupervisorConfig config;
  config.ft_stale_s = 0.015;  // 5 cycles at 3 ms
  task::Supervisor supervisor;
  supervisor.configure(model, config);
  fri::CmdData cmd;
  std::optional<int> stopped_at;
  for (int k = 0; k < 20 && !stopped_at; ++k) {
    if (k < 8) side.send_record(wrench_of(k));  // then the box goes quiet
    side.send(side.next_measurement(fri::State::command, fri::Quality::perfect));
    robot.step_cycle();
    const RobotMeasurement m = robot.measure();
    const task::SupervisorVerdict v = supervisor.check(m.time_s, kCycle_s, m, task::TaskStatus{}, RobotCommand{});
    robot.command(RobotCommand{});
    ASSERT_TRUE(side.answer(cmd));
    if (!v.ok()) {
      EXPECT_EQ(v.code, task::FaultCode::stale_ft) << v.reason;
      stopped_at = k;
    }
  }
  ASSERT_TRUE(stopped_at.has_value());
  // Record 7 is the last; cycles 8.. repeat it: the fifth identical reading in a row is cycle 11.
  EXPECT_EQ(*stopped_at, 11);
  EXPECT_EQ(robot.counters().ft_stale_cycles, 4u);
  EXPECT_EQ(robot.ft().counters().records, 8u);
}

/// Zero torque for ever.
class ZeroTorque final : public app::CycleHandler {
 public:
  std::optional<RobotCommand> update(const app::CycleContext&) override { return RobotCommand{}; }
};

TEST(FriRobot, TheLoopEndsWhenNoMeasurementComesForTheLinkTimeout) {
  FakeRobotSide side;
  FriRobotConfig config = side.robot_config();
  config.measurement_timeout = 5ms;
  config.link_timeout = 30ms;
  FriRobot robot(config);
  side.attach(robot);
  side.send_record(wrench_of(0));
  side.send(side.next_measurement(fri::State::command, fri::Quality::perfect));
  robot.step_cycle();
  ASSERT_TRUE(robot.connected());
  ZeroTorque handler;
  const app::LoopResult r = app::run_control_loop(robot, handler);  // nothing more is sent
  EXPECT_EQ(r.end, app::LoopEnd::robot_lost);
  EXPECT_FALSE(robot.connected());
  EXPECT_GT(robot.counters().measurement_timeouts, 0u);
}

}  // namespace
