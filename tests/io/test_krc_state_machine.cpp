// SPDX-License-Identifier: Apache-2.0
// The KRC side of FRI without sockets: quality levels from answer rate and latency, MON -> CMD on the remote's
// request, hold-last-command, stop after N misses, the stops FRI forbids in CMD, and every datagram fault
// (loss, late, duplicate, wrong size, wrong id, NaN) counted, never crashing.
#include <gtest/gtest.h>

#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/fri_protocol.hpp"
#include "io/krc_state_machine.hpp"
#include "io/netft_rdt.hpp"
#include "support/alloc_counter.hpp"

namespace {

using namespace hfpc;
using namespace hfpc::io;
using Bytes = std::array<std::uint8_t, fri::kCmdDatagramBytes>;

constexpr double kT = 0.003;

/// A scripted remote and the KRC on one clock: cycle k starts at k T.
struct Rig {
  explicit Rig(KrcConfig config = {}) : krc(config) {
    for (std::size_t j = 0; j < 7; ++j) msr.data.msr_jnt_pos[j] = 0.2f * static_cast<float>(j);
  }

  /// Starts the cycle: the measurement as the remote would decode it.
  const fri::MsrData& begin() {
    t = static_cast<double>(k++) * kT;
    krc.begin_cycle(t, msr);
    return msr;
  }
  /// The remote's answer by the rule (optionally altered), delivered `latency_cycles` after the cycle start.
  AnswerVerdict answer(const JointVector& tau, bool request, double latency_cycles = 0.1,
                       void (*alter)(fri::CmdData&) = nullptr) {
    fri::CmdData c;
    fri::make_command(msr, tau, request, ++remote_seq, c);
    if (alter != nullptr) alter(c);
    fri::encode(c, bytes);
    return krc.on_datagram(bytes, t + latency_cycles * kT);
  }
  const KrcCycleResult& end() { return krc.end_cycle(); }
  /// n ordinary cycles answered (or not) by the rule.
  void cycles(int n, bool answered, bool request, const JointVector& tau = JointVector::Zero(),
              double latency_cycles = 0.1) {
    for (int i = 0; i < n; ++i) {
      begin();
      if (answered) answer(tau, request, latency_cycles);
      end();
    }
  }

  KrcStateMachine krc;
  fri::MsrData msr;
  Bytes bytes{};
  double t = 0.0;
  std::uint64_t k = 0;
  std::uint16_t remote_seq = 0;
};

const JointVector kTau = (JointVector() << 1, -2, 3, -4, 5, -6, 0.5).finished();

TEST(KrcStateMachine, QualityLevelsFromAnswerRate) {
  struct Case {
    int answered_of_100;
    fri::Quality expected;
  };
  for (const Case c : {Case{100, fri::Quality::perfect}, Case{99, fri::Quality::perfect}, Case{97, fri::Quality::ok},
                       Case{95, fri::Quality::ok}, Case{90, fri::Quality::bad}, Case{80, fri::Quality::bad},
                       Case{79, fri::Quality::unacceptable}, Case{0, fri::Quality::unacceptable}}) {
    Rig rig;
    for (int i = 0; i < 300; ++i) {  // three windows, the misses spread evenly
      rig.begin();
      if ((i % 100) < c.answered_of_100) rig.answer(JointVector::Zero(), false);
      rig.end();
    }
    EXPECT_EQ(rig.krc.quality(), c.expected) << c.answered_of_100 << " of 100";
    EXPECT_NEAR(rig.krc.statistics().answer_rate, c.answered_of_100 / 100.0, 1e-6);
    EXPECT_NEAR(rig.krc.statistics().miss_rate, 1.0 - c.answered_of_100 / 100.0, 1e-6);
    EXPECT_EQ(rig.krc.statistics().miss_counter, 3u * static_cast<unsigned>(100 - c.answered_of_100));
    // The measurement reports what the KRC rated.
    const fri::MsrData& m = rig.begin();
    EXPECT_EQ(m.intf.quality, c.expected);
    EXPECT_EQ(m.intf.stat.answer_rate, rig.krc.statistics().answer_rate);
  }
}

TEST(KrcStateMachine, QualityLevelsFromLatency) {
  struct Case {
    double latency_cycles;
    fri::Quality expected;
  };
  for (const Case c :
       {Case{0.05, fri::Quality::perfect}, Case{0.29, fri::Quality::perfect}, Case{0.5, fri::Quality::ok},
        Case{0.8, fri::Quality::bad}, Case{0.95, fri::Quality::unacceptable}}) {
    Rig rig;
    rig.cycles(150, true, false, JointVector::Zero(), c.latency_cycles);
    EXPECT_EQ(rig.krc.quality(), c.expected) << c.latency_cycles;
    EXPECT_NEAR(rig.krc.statistics().latency_s, c.latency_cycles * kT, 1e-7);
    EXPECT_NEAR(rig.krc.statistics().jitter_s, 0.0, 1e-6);
  }
  // Before any answer: UNACCEPTABLE.
  Rig fresh;
  EXPECT_EQ(fresh.begin().intf.quality, fri::Quality::unacceptable);
  EXPECT_EQ(fresh.msr.intf.state, fri::State::monitor);
}

TEST(KrcStateMachine, SwitchesToCommandOnRequestOnlyFromTheStartQuality) {
  Rig rig;
  // Requests while the window still rates UNACCEPTABLE (nobody answered before): stays MON until PERFECT.
  rig.cycles(50, false, false);
  rig.begin();
  rig.answer(kTau, true);
  EXPECT_EQ(rig.end().state, fri::State::monitor);  // 1 of 51 answered
  rig.cycles(60, true, false);                      // answers without the request: MON
  EXPECT_EQ(rig.krc.state(), fri::State::monitor);
  rig.cycles(100, true, true);  // the request, once the window is full of answers: PERFECT -> CMD
  EXPECT_EQ(rig.krc.state(), fri::State::command);
  EXPECT_EQ(rig.krc.counters().entered_command, 1u);
  // The answers so far carried zero torque (MON by the rule, CMD by the script), and the KRC applied none.
  EXPECT_EQ(rig.krc.last_result().tau_add_Nm, JointVector::Zero());
  // In CMD the measurement says so and the answer's torque is applied from the next cycle.
  const fri::MsrData& m = rig.begin();
  EXPECT_EQ(m.intf.state, fri::State::command);
  EXPECT_TRUE(fri::torque_allowed(m));
  rig.answer(kTau, true);
  const KrcCycleResult& r = rig.end();
  EXPECT_TRUE(r.answered);
  for (int j = 0; j < 7; ++j) EXPECT_FLOAT_EQ(static_cast<float>(r.tau_add_Nm[j]), static_cast<float>(kTau[j]));
  // Back to MON on the remote's request (friStop in the KRL program).
  rig.begin();
  rig.answer(kTau, false);
  const KrcCycleResult& back = rig.end();
  EXPECT_EQ(back.event, KrcEvent::left_command);
  EXPECT_EQ(back.state, fri::State::monitor);
  EXPECT_EQ(back.tau_add_Nm, JointVector::Zero());
}

TEST(KrcStateMachine, StartQualityOkIsConfigurable) {
  KrcConfig config;
  config.min_quality_to_start = fri::Quality::ok;
  Rig rig(config);
  for (int i = 0; i < 200; ++i) {  // 97 % answered: OK, never PERFECT
    rig.begin();
    if (i % 33 != 0) rig.answer(JointVector::Zero(), true);
    rig.end();
  }
  EXPECT_EQ(rig.krc.quality(), fri::Quality::ok);
  EXPECT_EQ(rig.krc.state(), fri::State::command);
  KrcConfig bad = config;
  bad.min_quality_to_start = fri::Quality::unacceptable;
  EXPECT_THROW(KrcStateMachine{bad}, std::invalid_argument);
  bad = KrcConfig{};
  bad.cycle_s = 0.0005;
  EXPECT_THROW(KrcStateMachine{bad}, std::invalid_argument);
}

/// A rig already in CMD.
Rig in_command(KrcConfig config = {}) {
  Rig rig(config);
  rig.cycles(120, true, true);
  EXPECT_EQ(rig.krc.state(), fri::State::command);
  return rig;
}

TEST(KrcStateMachine, HoldsTheLastCommandThenStopsAfterTooManyMisses) {
  Rig rig = in_command();
  rig.cycles(1, true, true, kTau);
  for (int miss = 1; miss <= 9; ++miss) {
    rig.begin();
    const KrcCycleResult& r = rig.end();
    EXPECT_TRUE(r.held) << miss;
    EXPECT_EQ(r.state, fri::State::command);
    EXPECT_EQ(r.tau_add_Nm, rig.krc.last_result().tau_add_Nm);
    for (int j = 0; j < 7; ++j) EXPECT_FLOAT_EQ(static_cast<float>(r.tau_add_Nm[j]), static_cast<float>(kTau[j]));
  }
  rig.begin();
  const KrcCycleResult& stop = rig.end();  // the 10th in a row
  EXPECT_EQ(stop.event, KrcEvent::stopped);
  EXPECT_EQ(stop.stop_reason, KrcStopReason::missed_answers);
  EXPECT_EQ(stop.state, fri::State::monitor);
  EXPECT_EQ(stop.tau_add_Nm, JointVector::Zero());
  EXPECT_EQ(rig.krc.counters().held_cycles, 9u);
  EXPECT_EQ(rig.krc.counters().stops, 1u);
  // The request still standing does not restart: it must go back to 0 first (an acknowledged stop).
  rig.cycles(150, true, true, kTau);
  EXPECT_EQ(rig.krc.state(), fri::State::monitor);
  rig.cycles(1, true, false);
  rig.cycles(2, true, true);
  EXPECT_EQ(rig.krc.state(), fri::State::command);
}

TEST(KrcStateMachine, MissesWithAnAnswerBetweenDoNotStop) {
  Rig rig = in_command();
  for (int i = 0; i < 200; ++i) {  // 5 missing in a row every 50 cycles: 90 % answered, BAD
    rig.begin();
    if (i % 50 >= 5) rig.answer(kTau, true);
    rig.end();
  }
  EXPECT_EQ(rig.krc.state(), fri::State::command);
  EXPECT_EQ(rig.krc.counters().stops, 0u);
  EXPECT_EQ(rig.krc.quality(), fri::Quality::bad);
}

TEST(KrcStateMachine, StopsWhenQualityFallsBelowBad) {
  KrcConfig config;
  config.max_consecutive_misses = 1000;
  Rig rig = in_command(config);
  int cycles = 0;
  while (rig.krc.state() == fri::State::command && cycles < 100) {
    rig.begin();
    rig.end();
    ++cycles;
  }
  EXPECT_EQ(rig.krc.last_result().stop_reason, KrcStopReason::quality_unacceptable);
  EXPECT_EQ(cycles, 21);  // 79 of the last 100 answered
}

TEST(KrcStateMachine, StopsOnWhatFriForbidsInCommandMode) {
  {
    Rig rig = in_command();
    rig.begin();
    rig.answer(kTau, true, 0.1, [](fri::CmdData& c) { c.cmd.cmd_flags = fri::cmd_flag::jnt_pos; });
    EXPECT_EQ(rig.end().stop_reason, KrcStopReason::flags_changed);
  }
  {
    Rig rig = in_command();
    rig.begin();
    rig.answer(kTau, true, 0.1, [](fri::CmdData& c) { c.cmd.jnt_stiffness[2] = 100.0f; });
    EXPECT_EQ(rig.end().stop_reason, KrcStopReason::not_zero_impedance);
  }
  {
    Rig rig = in_command();
    rig.begin();
    rig.answer(kTau, true, 0.1, [](fri::CmdData& c) { c.cmd.jnt_pos[6] += 0.2f; });
    const KrcCycleResult& r = rig.end();
    EXPECT_EQ(r.stop_reason, KrcStopReason::position_jump);
    EXPECT_EQ(r.tau_add_Nm, JointVector::Zero());
  }
  // Asking for CMD with a stiffness krc-sim does not simulate is refused (counted once), not granted.
  Rig rig;
  for (int i = 0; i < 150; ++i) {
    rig.begin();
    rig.answer(JointVector::Zero(), true, 0.1, [](fri::CmdData& c) { c.cmd.jnt_damping[0] = 0.7f; });
    rig.end();
  }
  EXPECT_EQ(rig.krc.state(), fri::State::monitor);
  EXPECT_EQ(rig.krc.counters().start_refused, 1u);
  EXPECT_NE(std::string(rig.krc.last_refusal()).find("damping"), std::string::npos);
}

TEST(KrcStateMachine, CountsEveryDatagramFaultAndHolds) {
  Rig rig = in_command();
  const std::uint64_t answers0 = rig.krc.counters().answers;
  rig.cycles(1, true, true, kTau);

  // A late answer: the remote answers cycle k during cycle k + 1.
  rig.begin();
  fri::CmdData late;
  fri::make_command(rig.msr, kTau * 2.0, true, ++rig.remote_seq, late);
  KrcCycleResult r = rig.end();
  EXPECT_TRUE(r.held);
  rig.begin();
  fri::encode(late, rig.bytes);
  EXPECT_EQ(rig.krc.on_datagram(rig.bytes, rig.t + 0.001), AnswerVerdict::late);
  EXPECT_EQ(rig.krc.on_datagram(rig.bytes, rig.t + 0.001), AnswerVerdict::duplicate);  // and again
  // This cycle's answer twice: the second is a duplicate.
  EXPECT_EQ(rig.answer(kTau, true), AnswerVerdict::accepted);
  EXPECT_EQ(rig.krc.on_datagram(rig.bytes, rig.t + 0.001), AnswerVerdict::duplicate);
  // Wrong size, wrong id, NaN, unknown reflSeqCount.
  EXPECT_EQ(rig.krc.on_datagram(std::span<const std::uint8_t>(rig.bytes.data(), 375), rig.t),
            AnswerVerdict::bad_datagram);
  std::array<std::uint8_t, fri::kMsrDatagramBytes> msr_bytes{};
  fri::encode(rig.msr, msr_bytes);
  EXPECT_EQ(rig.krc.on_datagram(msr_bytes, rig.t), AnswerVerdict::bad_datagram);  // its own measurement echoed
  fri::CmdData c;
  fri::make_command(rig.msr, kTau, true, 1, c);
  c.cmd.add_jnt_trq[3] = std::numeric_limits<float>::quiet_NaN();
  fri::encode(c, rig.bytes);
  EXPECT_EQ(rig.krc.on_datagram(rig.bytes, rig.t), AnswerVerdict::bad_datagram);
  c.cmd.add_jnt_trq[3] = 0.0f;
  c.head.datagram_id = 0x1004;
  fri::encode(c, rig.bytes);
  EXPECT_EQ(rig.krc.on_datagram(rig.bytes, rig.t), AnswerVerdict::bad_datagram);
  c.head.datagram_id = fri::kCmdDatagramId;
  c.head.refl_seq_count = static_cast<std::uint16_t>(rig.msr.head.send_seq_count + 500);
  fri::encode(c, rig.bytes);
  EXPECT_EQ(rig.krc.on_datagram(rig.bytes, rig.t), AnswerVerdict::unexpected);
  r = rig.end();
  EXPECT_TRUE(r.answered);  // the one good answer of this cycle is used
  for (int j = 0; j < 7; ++j) EXPECT_FLOAT_EQ(static_cast<float>(r.tau_add_Nm[j]), static_cast<float>(kTau[j]));

  const KrcCounters& n = rig.krc.counters();
  EXPECT_EQ(n.answers - answers0, 2u);
  EXPECT_EQ(n.late, 1u);
  EXPECT_EQ(n.duplicates, 2u);
  EXPECT_EQ(n.wrong_size, 2u);  // 375 bytes and the 916-byte measurement
  EXPECT_EQ(n.non_finite, 1u);
  EXPECT_EQ(n.wrong_datagram_id, 1u);
  EXPECT_EQ(n.unexpected, 1u);
  EXPECT_EQ(rig.krc.state(), fri::State::command);
}

TEST(KrcStateMachine, RandomDatagramsNeverCrashOrCommand) {
  Rig rig = in_command();
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> byte(0, 255), len(0, 400);
  std::vector<std::uint8_t> junk;
  for (int cycle = 0; cycle < 200; ++cycle) {
    rig.begin();
    for (int i = 0; i < 20; ++i) {
      junk.resize(static_cast<std::size_t>(i == 0 ? 376 : len(rng)));
      for (auto& b : junk) b = static_cast<std::uint8_t>(byte(rng));
      const AnswerVerdict v = rig.krc.on_datagram(junk, rig.t + 0.001);
      EXPECT_NE(v, AnswerVerdict::accepted);
    }
    rig.end();
  }
  EXPECT_EQ(rig.krc.state(), fri::State::monitor);
  EXPECT_EQ(rig.krc.last_result().tau_add_Nm, JointVector::Zero());
  EXPECT_EQ(rig.krc.counters().stops, 1u);
}

TEST(KrcStateMachine, CyclesAllocateNothing) {
  Rig rig = in_command();
  const hfpc::test::AllocationScope scope;
  rig.cycles(500, true, true, kTau);
  rig.cycles(5, false, true);
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_EQ(rig.krc.state(), fri::State::command);
}

// Every event and stop reason its own name; a value outside the enum named as such.
TEST(KrcStateMachine, EveryEventAndStopReasonHasItsName) {
  std::set<std::string> events;
  for (const KrcEvent e : {KrcEvent::none, KrcEvent::entered_command, KrcEvent::left_command, KrcEvent::stopped})
    events.insert(to_string(e));
  EXPECT_EQ(events.size(), 4u);
  EXPECT_EQ(events.count("unknown"), 0u);
  EXPECT_STREQ(to_string(KrcEvent::entered_command), "MON -> CMD (the remote's request)");
  std::set<std::string> reasons;
  for (const KrcStopReason r :
       {KrcStopReason::none, KrcStopReason::missed_answers, KrcStopReason::quality_unacceptable,
        KrcStopReason::flags_changed, KrcStopReason::not_zero_impedance, KrcStopReason::position_jump})
    reasons.insert(to_string(r));
  EXPECT_EQ(reasons.size(), 6u);
  EXPECT_EQ(reasons.count("unknown"), 0u);
  EXPECT_STREQ(to_string(static_cast<KrcStopReason>(99)), "unknown");
}

// The KRC's and the Net F/T's configuration checks in the one format of model/require.hpp.
TEST(KrcStateMachine, ABadConfigurationNamesTheFieldValueAndRange) {
  const auto error = [](const auto& validate) -> std::string {
    try {
      validate();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no error";
  };
  KrcConfig config;
  EXPECT_EQ(error([&] { config.validate(); }), "no error");
  config.cycle_s = 0.5;
  EXPECT_EQ(error([&] { config.validate(); }),
            "io::KrcConfig: cycle_s = 0.5 is invalid; allowed: [0.001, 0.1] s (FRI: 1-100 ms)");
  config = KrcConfig{};
  config.min_quality_to_start = fri::Quality::unacceptable;
  EXPECT_EQ(error([&] { config.validate(); }),
            "io::KrcConfig: min_quality_to_start is invalid; allowed: BAD, OK or PERFECT (commanding needs >= BAD)");
  netft::CountsPerUnit scale;
  scale.torque_counts_per_Nm = 0.5;
  EXPECT_EQ(error([&] { scale.validate(); }),
            "io::netft::CountsPerUnit: torque_counts_per_Nm = 0.5 is invalid; allowed: [1, 1e+10] counts/Nm");
}

}  // namespace
