// SPDX-License-Identifier: Apache-2.0
// FRI 1.0 datagrams: the layout against hand-built byte arrays at the offsets of friComm.h (an independent route
// from the encoder's field list), round trips, every decoder error, and the remote's command rule.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "io/fri_protocol.hpp"
#include "support/alloc_counter.hpp"

namespace {

using namespace hfpc;
using namespace hfpc::io::fri;
using Bytes = std::vector<std::uint8_t>;

// Little-endian by hand; float bit patterns written out (IEEE 754): 1.0f = 0x3F800000, -2.5f = 0xC0200000,
// 0.5f = 0x3F000000, 3.0f = 0x40400000.
void put16(Bytes& b, std::size_t at, std::uint16_t v) {
  b[at] = static_cast<std::uint8_t>(v & 0xFF);
  b[at + 1] = static_cast<std::uint8_t>(v >> 8);
}
void put32(Bytes& b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
}
std::uint32_t get32(const Bytes& b, std::size_t at) {
  return static_cast<std::uint32_t>(b[at]) | (static_cast<std::uint32_t>(b[at + 1]) << 8) |
         (static_cast<std::uint32_t>(b[at + 2]) << 16) | (static_cast<std::uint32_t>(b[at + 3]) << 24);
}
std::uint16_t get16(const Bytes& b, std::size_t at) { return static_cast<std::uint16_t>(b[at] | (b[at + 1] << 8)); }
constexpr std::uint32_t kOne = 0x3F800000, kMinus2_5 = 0xC0200000, kHalf = 0x3F000000, kThree = 0x40400000;

/// A valid measurement datagram built byte by byte at friComm.h's offsets.
Bytes hand_built_msr() {
  Bytes b(916, 0);
  put16(b, 0, 0xBEEF);                                                                   // sendSeqCount
  put16(b, 2, 0x0102);                                                                   // reflSeqCount
  put16(b, 4, 916);                                                                      // packetSize
  put16(b, 6, 0x2006);                                                                   // datagramId
  put32(b, 8, kHalf);                                                                    // krl.realData[0]
  put32(b, 8 + 15 * 4, kThree);                                                          // krl.realData[15]
  put32(b, 72, 7);                                                                       // krl.intData[0]
  put32(b, 72 + 15 * 4, static_cast<std::uint32_t>(-3));                                 // krl.intData[15]
  put16(b, 136, 0x8001);                                                                 // krl.boolData
  put32(b, 140, kThree);                                                                 // intf.timestamp
  put16(b, 144, 2);                                                                      // intf.state = CMD
  put16(b, 146, 1);                                                                      // intf.quality = BAD
  put32(b, 148, kHalf);                                                                  // desiredMsrSampleTime
  put32(b, 160, kOne);                                                                   // stat.answerRate
  put32(b, 176, 42);                                                                     // stat.missCounter
  put16(b, 180, 0x7F);                                                                   // robot.power
  put16(b, 182, 3);                                                                      // robot.control = JNT_IMP
  put32(b, 188 + 6 * 4, kThree);                                                         // robot.temperature[6]
  for (std::size_t j = 0; j < 7; ++j) put32(b, 216 + 4 * j, j == 0 ? kOne : kMinus2_5);  // msrJntPos
  put32(b, 292, kHalf);                                                                  // cmdJntPos[0]
  put32(b, 320, kOne);                                                                   // cmdJntPosFriOffset[0]
  put32(b, 444 + 3 * 4, kMinus2_5);                                                      // msrJntTrq[3]
  put32(b, 500 + 5 * 4, kOne);                                                           // estExtTcpFT[5] (Tx)
  put32(b, 524 + 41 * 4, kThree);                                                        // jacobian[41], the last
  put32(b, 692, kHalf);                                                                  // massMatrix[0]
  put32(b, 888 + 6 * 4, kMinus2_5);  // gravity[6], the last 4 bytes of the datagram
  return b;
}

float f(std::uint32_t bits) {
  float x;
  std::memcpy(&x, &bits, 4);
  return x;
}

TEST(FriProtocol, SizesAndIdsAreFriCommH) {
  EXPECT_EQ(kMsrDatagramBytes, 916u);
  EXPECT_EQ(kCmdDatagramBytes, 376u);
  EXPECT_EQ(kMsrDatagramId, 0x2006);
  EXPECT_EQ(kCmdDatagramId, 0x1005);
  EXPECT_EQ(kJointImpedanceFlags, 0x0035u);
  // Default headers carry their own size and id.
  EXPECT_EQ(MsrData{}.head.packet_size, 916);
  EXPECT_EQ(CmdData{}.head.datagram_id, 0x1005);
}

TEST(FriProtocol, DecodesAHandBuiltMeasurementAtTheDocumentedOffsets) {
  const Bytes b = hand_built_msr();
  MsrData m;
  ASSERT_EQ(decode(b, m), FriError::ok);
  EXPECT_EQ(m.head.send_seq_count, 0xBEEF);
  EXPECT_EQ(m.head.refl_seq_count, 0x0102);
  EXPECT_EQ(m.krl.real_data[0], 0.5f);
  EXPECT_EQ(m.krl.real_data[15], 3.0f);
  EXPECT_EQ(m.krl.int_data[0], 7);
  EXPECT_EQ(m.krl.int_data[15], -3);
  EXPECT_EQ(m.krl.bool_data, 0x8001);
  EXPECT_EQ(m.intf.timestamp_s, 3.0f);
  EXPECT_EQ(m.intf.state, State::command);
  EXPECT_EQ(m.intf.quality, Quality::bad);
  EXPECT_EQ(m.intf.desired_msr_sample_time_s, 0.5f);
  EXPECT_EQ(m.intf.stat.answer_rate, 1.0f);
  EXPECT_EQ(m.intf.stat.miss_counter, 42u);
  EXPECT_EQ(m.robot.power, 0x7F);
  EXPECT_EQ(m.robot.control, Control::joint_impedance);
  EXPECT_EQ(m.robot.temperature[6], 3.0f);
  EXPECT_EQ(m.data.msr_jnt_pos[0], 1.0f);
  for (std::size_t j = 1; j < 7; ++j) EXPECT_EQ(m.data.msr_jnt_pos[j], -2.5f) << j;
  EXPECT_EQ(m.data.cmd_jnt_pos[0], 0.5f);
  EXPECT_EQ(m.data.cmd_jnt_pos_fri_offset[0], 1.0f);
  EXPECT_EQ(m.data.msr_jnt_trq[3], -2.5f);
  EXPECT_EQ(m.data.est_ext_tcp_ft[5], 1.0f);
  EXPECT_EQ(m.data.jacobian[41], 3.0f);
  EXPECT_EQ(m.data.mass_matrix[0], 0.5f);
  EXPECT_EQ(m.data.gravity[6], -2.5f);
  EXPECT_EQ(m.data.gravity[5], 0.0f);
  // The header's named offsets agree with the bytes written above.
  EXPECT_EQ(offset::msr_jnt_pos, 216u);
  EXPECT_EQ(offset::intf_quality, 146u);
  EXPECT_EQ(offset::gravity + 7 * 4, 916u);
}

TEST(FriProtocol, EncodesACommandAtTheDocumentedOffsets) {
  CmdData c;
  c.head.send_seq_count = 0x0A0B;
  c.head.refl_seq_count = 0xBEEF;
  c.krl.int_data[0] = 1;
  c.krl.bool_data = 0x0004;
  c.cmd.cmd_flags = kJointImpedanceFlags;
  c.cmd.jnt_pos[0] = 1.0f;
  c.cmd.jnt_pos[6] = -2.5f;
  c.cmd.add_jnt_trq[0] = 0.5f;
  c.cmd.add_jnt_trq[6] = -2.5f;
  c.cmd.jnt_stiffness[0] = 3.0f;
  c.cmd.jnt_damping[6] = 1.0f;
  c.cmd.cart_damping[5] = 0.5f;
  Bytes b(376, 0xAA);
  ASSERT_EQ(encode(c, b), FriError::ok);
  EXPECT_EQ(get16(b, 0), 0x0A0B);
  EXPECT_EQ(get16(b, 2), 0xBEEF);
  EXPECT_EQ(get16(b, 4), 376);
  EXPECT_EQ(get16(b, 6), 0x1005);
  EXPECT_EQ(get32(b, 72), 1u);               // krl.intData[0] = $FRI_FRM_INT[1]
  EXPECT_EQ(get16(b, 136), 0x0004);          // krl.boolData
  EXPECT_EQ(get32(b, 140), 0x35u);           // cmdFlags
  EXPECT_EQ(get32(b, 144), kOne);            // jntPos[0]
  EXPECT_EQ(get32(b, 144 + 24), kMinus2_5);  // jntPos[6]
  EXPECT_EQ(get32(b, 220), kHalf);           // addJntTrq[0]
  EXPECT_EQ(get32(b, 220 + 24), kMinus2_5);  // addJntTrq[6]
  EXPECT_EQ(get32(b, 272), kThree);          // jntStiffness[0]
  EXPECT_EQ(get32(b, 300 + 24), kOne);       // jntDamping[6]
  EXPECT_EQ(get32(b, 372), kHalf);           // cartDamping[5], the last 4 bytes
  EXPECT_EQ(get32(b, 248), 0u);              // addTcpFT[0] untouched: zero
  EXPECT_EQ(f(get32(b, 144)), 1.0f);
}

MsrData random_msr(std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-1e3f, 1e3f);
  std::uniform_int_distribution<int> i32(std::numeric_limits<int>::min(), std::numeric_limits<int>::max());
  std::uniform_int_distribution<int> u16(0, 0xFFFF);
  MsrData m;
  m.head.send_seq_count = static_cast<std::uint16_t>(u16(rng));
  m.head.refl_seq_count = static_cast<std::uint16_t>(u16(rng));
  for (auto& x : m.krl.real_data) x = u(rng);
  for (auto& x : m.krl.int_data) x = i32(rng);
  m.krl.bool_data = static_cast<std::uint16_t>(u16(rng));
  m.krl.fill = static_cast<std::uint16_t>(u16(rng));
  m.intf.timestamp_s = u(rng);
  m.intf.state = static_cast<State>(u16(rng) % 3);
  m.intf.quality = static_cast<Quality>(u16(rng) % 4);
  m.intf.safety_limits = u(rng);
  m.intf.stat = {u(rng), u(rng), u(rng), u(rng), static_cast<std::uint32_t>(i32(rng))};
  m.robot.power = static_cast<std::uint16_t>(u16(rng));
  m.robot.control = static_cast<Control>(u16(rng));
  m.robot.error = static_cast<std::uint16_t>(u16(rng));
  m.robot.warning = static_cast<std::uint16_t>(u16(rng));
  for (auto& x : m.robot.temperature) x = u(rng);
  for (auto* a : {&m.data.msr_jnt_pos, &m.data.cmd_jnt_pos, &m.data.cmd_jnt_pos_fri_offset, &m.data.msr_jnt_trq,
                  &m.data.est_ext_jnt_trq, &m.data.gravity})
    for (auto& x : *a) x = u(rng);
  for (auto& x : m.data.msr_cart_pos) x = u(rng);
  for (auto& x : m.data.cmd_cart_pos) x = u(rng);
  for (auto& x : m.data.cmd_cart_pos_fri_offset) x = u(rng);
  for (auto& x : m.data.est_ext_tcp_ft) x = u(rng);
  for (auto& x : m.data.jacobian) x = u(rng);
  for (auto& x : m.data.mass_matrix) x = u(rng);
  return m;
}

CmdData random_cmd(std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-1e3f, 1e3f);
  std::uniform_int_distribution<int> u16(0, 0xFFFF);
  CmdData c;
  c.head.send_seq_count = static_cast<std::uint16_t>(u16(rng));
  c.head.refl_seq_count = static_cast<std::uint16_t>(u16(rng));
  for (auto& x : c.krl.real_data) x = u(rng);
  for (auto& x : c.krl.int_data) x = u16(rng) - 30000;
  c.cmd.cmd_flags = static_cast<std::uint32_t>(u16(rng)) << 3;
  for (auto* a : {&c.cmd.jnt_pos, &c.cmd.add_jnt_trq, &c.cmd.jnt_stiffness, &c.cmd.jnt_damping})
    for (auto& x : *a) x = u(rng);
  for (auto& x : c.cmd.cart_pos) x = u(rng);
  for (auto& x : c.cmd.add_tcp_ft) x = u(rng);
  for (auto& x : c.cmd.cart_stiffness) x = u(rng);
  for (auto& x : c.cmd.cart_damping) x = u(rng);
  return c;
}

TEST(FriProtocol, RoundTripsStructsAndBytes) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const MsrData m = random_msr(rng);
    Bytes b(916);
    ASSERT_EQ(encode(m, b), FriError::ok);
    MsrData back;
    ASSERT_EQ(decode(b, back), FriError::ok);
    EXPECT_EQ(back, m);
    Bytes again(916);
    encode(back, again);
    EXPECT_EQ(again, b);

    const CmdData c = random_cmd(rng);
    Bytes cb(376);
    ASSERT_EQ(encode(c, cb), FriError::ok);
    CmdData cback;
    ASSERT_EQ(decode(cb, cback), FriError::ok);
    EXPECT_EQ(cback, c);
  }
  // The hand-built datagram survives decode -> encode byte for byte.
  const Bytes hand = hand_built_msr();
  MsrData m;
  ASSERT_EQ(decode(hand, m), FriError::ok);
  Bytes out(916);
  encode(m, out);
  EXPECT_EQ(out, hand);
}

TEST(FriProtocol, DecoderRejectsEachFaultWithItsCode) {
  const Bytes good = hand_built_msr();
  MsrData m;
  for (std::size_t n : {0u, 8u, 915u, 917u, 376u, 2000u}) {
    Bytes b = good;
    b.resize(n, 0);
    EXPECT_EQ(decode(b, m), FriError::wrong_size) << n;
  }
  Bytes b = good;
  put16(b, 6, 0x2005);  // an older FRI version
  EXPECT_EQ(decode(b, m), FriError::wrong_datagram_id);
  b = good;
  put16(b, 6, 0x1005);  // a command sent to the remote's port
  EXPECT_EQ(decode(b, m), FriError::wrong_datagram_id);
  b = good;
  put16(b, 4, 915);
  EXPECT_EQ(decode(b, m), FriError::wrong_packet_size);
  b = good;
  put16(b, 144, 3);
  EXPECT_EQ(decode(b, m), FriError::invalid_state);
  b = good;
  put16(b, 146, 4);
  EXPECT_EQ(decode(b, m), FriError::invalid_quality);
  for (std::size_t at : {8u, 140u, 160u, 216u + 24u, 888u + 24u}) {
    b = good;
    put32(b, at, 0x7FC00000);  // quiet NaN
    EXPECT_EQ(decode(b, m), FriError::non_finite) << at;
    put32(b, at, 0xFF800000);  // -infinity
    EXPECT_EQ(decode(b, m), FriError::non_finite) << at;
  }
  // Commands: same checks.
  CmdData c;
  Bytes cb(376);
  encode(CmdData{}, cb);
  EXPECT_EQ(decode(cb, c), FriError::ok);
  Bytes short_cmd(cb.begin(), cb.end() - 1);
  EXPECT_EQ(decode(short_cmd, c), FriError::wrong_size);
  Bytes bad_id = cb;
  put16(bad_id, 6, 0x2006);
  EXPECT_EQ(decode(bad_id, c), FriError::wrong_datagram_id);
  Bytes nan_trq = cb;
  put32(nan_trq, 220 + 8, 0x7FC00000);
  EXPECT_EQ(decode(nan_trq, c), FriError::non_finite);
  // Too small an output buffer.
  Bytes tiny(100);
  EXPECT_EQ(encode(MsrData{}, tiny), FriError::wrong_size);
  EXPECT_EQ(encode(CmdData{}, tiny), FriError::wrong_size);
  EXPECT_STREQ(to_string(FriError::non_finite), "non-finite float field");
}

MsrData measurement(State state, Quality quality) {
  MsrData m;
  m.head.send_seq_count = 1234;
  m.intf.state = state;
  m.intf.quality = quality;
  for (std::size_t j = 0; j < 7; ++j) m.data.msr_jnt_pos[j] = 0.1f * static_cast<float>(j + 1);
  return m;
}

const JointVector kTau = (JointVector() << 1, -2, 3, -4, 5, -6, 7).finished();

void expect_common_rule(const MsrData& m, const CmdData& c, bool request) {
  EXPECT_EQ(c.head.refl_seq_count, m.head.send_seq_count);
  EXPECT_EQ(c.head.packet_size, 376);
  EXPECT_EQ(c.head.datagram_id, 0x1005);
  EXPECT_EQ(c.cmd.cmd_flags, kJointImpedanceFlags);
  EXPECT_EQ(c.cmd.jnt_pos, m.data.msr_jnt_pos);
  EXPECT_EQ(c.cmd.jnt_stiffness, JointFloats{});
  EXPECT_EQ(c.cmd.jnt_damping, JointFloats{});
  EXPECT_EQ(c.krl.int_data[0], request ? 1 : 0);
}

TEST(FriCommandRule, MonitorMirrorsThePositionWithZeroTorque) {
  for (Quality q : {Quality::unacceptable, Quality::bad, Quality::ok, Quality::perfect}) {
    const MsrData m = measurement(State::monitor, q);
    CmdData c;
    EXPECT_EQ(make_command(m, kTau, true, 9, c), TorqueVerdict::monitor);
    expect_common_rule(m, c, true);
    EXPECT_EQ(c.head.send_seq_count, 9);
    EXPECT_EQ(c.cmd.add_jnt_trq, JointFloats{});
  }
  const MsrData off = measurement(State::off, Quality::perfect);
  CmdData c;
  EXPECT_EQ(make_command(off, kTau, false, 1, c), TorqueVerdict::monitor);
  expect_common_rule(off, c, false);
  EXPECT_EQ(c.cmd.add_jnt_trq, JointFloats{});
}

TEST(FriCommandRule, CommandModeSendsTorqueFromQualityBadUp) {
  for (Quality q : {Quality::bad, Quality::ok, Quality::perfect}) {
    const MsrData m = measurement(State::command, q);
    CmdData c;
    EXPECT_EQ(make_command(m, kTau, true, 2, c), TorqueVerdict::sent);
    expect_common_rule(m, c, true);
    for (int j = 0; j < 7; ++j) EXPECT_EQ(c.cmd.add_jnt_trq[static_cast<std::size_t>(j)], kTau[j]);
    EXPECT_TRUE(torque_allowed(m));
  }
  const MsrData m = measurement(State::command, Quality::unacceptable);
  CmdData c;
  EXPECT_EQ(make_command(m, kTau, true, 3, c), TorqueVerdict::monitor);
  expect_common_rule(m, c, true);
  EXPECT_EQ(c.cmd.add_jnt_trq, JointFloats{});
  EXPECT_FALSE(torque_allowed(m));
}

TEST(FriCommandRule, NonFiniteOrHugeTorqueSendsZero) {
  const MsrData m = measurement(State::command, Quality::perfect);
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), 1e40}) {
    JointVector tau = kTau;
    tau[4] = bad;
    CmdData c;
    EXPECT_EQ(make_command(m, tau, true, 4, c), TorqueVerdict::not_finite);
    expect_common_rule(m, c, true);
    EXPECT_EQ(c.cmd.add_jnt_trq, JointFloats{});
  }
}

TEST(FriProtocol, EncodeDecodeAndRuleAllocateNothing) {
  const Bytes hand = hand_built_msr();
  MsrData m;
  CmdData c, back;
  Bytes out(376);
  const hfpc::test::AllocationScope scope;
  for (int i = 0; i < 100; ++i) {
    decode(hand, m);
    make_command(m, kTau, true, static_cast<std::uint16_t>(i), c);
    encode(c, out);
    decode(out, back);
  }
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_EQ(back.head.refl_seq_count, 0xBEEF);
}

// The interface's states and qualities as KRL spells them ($FriState, $FriQuality), every decoder error its own
// message, and a value outside the enum named as such.
TEST(FriProtocol, EveryStateQualityAndErrorHasItsName) {
  EXPECT_STREQ(to_string(State::off), "OFF");
  EXPECT_STREQ(to_string(State::monitor), "MON");
  EXPECT_STREQ(to_string(State::command), "CMD");
  EXPECT_STREQ(to_string(static_cast<State>(7)), "invalid");
  EXPECT_STREQ(to_string(Quality::unacceptable), "UNACCEPTABLE");
  EXPECT_STREQ(to_string(Quality::bad), "BAD");
  EXPECT_STREQ(to_string(Quality::ok), "OK");
  EXPECT_STREQ(to_string(Quality::perfect), "PERFECT");
  EXPECT_STREQ(to_string(static_cast<Quality>(9)), "invalid");
  std::set<std::string> errors;
  for (const FriError e : {FriError::ok, FriError::wrong_size, FriError::wrong_datagram_id, FriError::wrong_packet_size,
                           FriError::invalid_state, FriError::invalid_quality, FriError::non_finite})
    errors.insert(to_string(e));
  EXPECT_EQ(errors.size(), 7u);
  EXPECT_EQ(errors.count("unknown error"), 0u);
  EXPECT_STREQ(to_string(static_cast<FriError>(99)), "unknown error");
}

}  // namespace
