// SPDX-License-Identifier: Apache-2.0
#include "io/fri_protocol.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <type_traits>

#include "model/enum_names.hpp"

namespace hfpc::io::fri {

namespace {

// One list of fields per structure, in wire order (friComm.h), walked by three visitors: a byte counter
// (compile-time sizes and offsets), a little-endian writer and a little-endian reader.

template <class V, class S>
constexpr void visit_header(V& v, S& h) {
  v.field(h.send_seq_count);
  v.field(h.refl_seq_count);
  v.field(h.packet_size);
  v.field(h.datagram_id);
}

template <class V, class S>
constexpr void visit_krl(V& v, S& k) {
  v.field(k.real_data);
  v.field(k.int_data);
  v.field(k.bool_data);
  v.field(k.fill);
}

template <class V, class S>
constexpr void visit_intf(V& v, S& i) {
  v.field(i.timestamp_s);
  v.field(i.state);
  v.field(i.quality);
  v.field(i.desired_msr_sample_time_s);
  v.field(i.desired_cmd_sample_time_s);
  v.field(i.safety_limits);
  v.field(i.stat.answer_rate);
  v.field(i.stat.latency_s);
  v.field(i.stat.jitter_s);
  v.field(i.stat.miss_rate);
  v.field(i.stat.miss_counter);
}

template <class V, class S>
constexpr void visit_robot_state(V& v, S& r) {
  v.field(r.power);
  v.field(r.control);
  v.field(r.error);
  v.field(r.warning);
  v.field(r.temperature);
}

template <class V, class S>
constexpr void visit_robot_data(V& v, S& d) {
  v.field(d.msr_jnt_pos);
  v.field(d.msr_cart_pos);
  v.field(d.cmd_jnt_pos);
  v.field(d.cmd_jnt_pos_fri_offset);
  v.field(d.cmd_cart_pos);
  v.field(d.cmd_cart_pos_fri_offset);
  v.field(d.msr_jnt_trq);
  v.field(d.est_ext_jnt_trq);
  v.field(d.est_ext_tcp_ft);
  v.field(d.jacobian);
  v.field(d.mass_matrix);
  v.field(d.gravity);
}

template <class V, class S>
constexpr void visit_msr(V& v, S& m) {
  visit_header(v, m.head);
  visit_krl(v, m.krl);
  visit_intf(v, m.intf);
  visit_robot_state(v, m.robot);
  visit_robot_data(v, m.data);
}

template <class V, class S>
constexpr void visit_robot_command(V& v, S& c) {
  v.field(c.cmd_flags);
  v.field(c.jnt_pos);
  v.field(c.cart_pos);
  v.field(c.add_jnt_trq);
  v.field(c.add_tcp_ft);
  v.field(c.jnt_stiffness);
  v.field(c.jnt_damping);
  v.field(c.cart_stiffness);
  v.field(c.cart_damping);
}

template <class V, class S>
constexpr void visit_cmd(V& v, S& c) {
  visit_header(v, c.head);
  visit_krl(v, c.krl);
  visit_robot_command(v, c.cmd);
}

template <class T>
concept Scalar = std::is_same_v<T, std::uint16_t> || std::is_same_v<T, std::uint32_t> ||
    std::is_same_v<T, std::int32_t> || std::is_same_v<T, float> || std::is_enum_v<T>;

template <class T>
constexpr std::size_t wire_size() {
  if constexpr (std::is_enum_v<T>) {
    static_assert(sizeof(std::underlying_type_t<T>) == 2);
    return 2;
  } else {
    return sizeof(T);
  }
}

/// Counts bytes; remembers the offset of one target field (compile-time layout checks).
struct ByteCounter {
  std::size_t bytes = 0;
  const void* target = nullptr;
  std::size_t target_offset = static_cast<std::size_t>(-1);

  template <Scalar T>
  constexpr void field(const T& x) {
    mark(&x);
    bytes += wire_size<T>();
  }
  template <Scalar T, std::size_t N>
  constexpr void field(const std::array<T, N>& a) {
    mark(&a);
    bytes += N * wire_size<T>();
  }
  constexpr void mark(const void* p) {
    if (p == target) target_offset = bytes;
  }
};

template <class S, class Visit>
constexpr std::size_t wire_bytes(Visit visit) {
  ByteCounter c;
  const S s{};
  visit(c, s);
  return c.bytes;
}

constexpr std::size_t kMsrBytes = wire_bytes<MsrData>([](auto& v, const auto& s) { visit_msr(v, s); });
constexpr std::size_t kCmdBytes = wire_bytes<CmdData>([](auto& v, const auto& s) { visit_cmd(v, s); });
static_assert(wire_bytes<Header>([](auto& v, const auto& s) { visit_header(v, s); }) == 8, "FRI_HEADER_SIZE");
static_assert(wire_bytes<KrlData>([](auto& v, const auto& s) { visit_krl(v, s); }) == 132, "FRI_KRL_DATA_SIZE");
static_assert(wire_bytes<IntfState>([](auto& v, const auto& s) { visit_intf(v, s); }) == 40, "FRI_INTF_STATE_SIZE");
static_assert(wire_bytes<RobotState>([](auto& v, const auto& s) { visit_robot_state(v, s); }) == 36,
              "FRI_ROBOT_STATE_SIZE");
static_assert(wire_bytes<RobotData>([](auto& v, const auto& s) { visit_robot_data(v, s); }) == 175 * 4,
              "FRI_ROBOT_DATA_SIZE");
static_assert(wire_bytes<RobotCommand>([](auto& v, const auto& s) { visit_robot_command(v, s); }) == 59 * 4,
              "FRI_ROBOT_COMMAND_SIZE");
static_assert(kMsrBytes == kMsrDatagramBytes, "tFriMsrData must be 916 bytes");
static_assert(kCmdBytes == kCmdDatagramBytes, "tFriCmdData must be 376 bytes");

// The documented offsets (fri_protocol.hpp, docs/fri.md) against the field list.
template <class S, class Visit, class Member>
constexpr std::size_t offset_of(Visit visit, Member member) {
  ByteCounter c;
  const S s{};
  c.target = &member(s);
  visit(c, s);
  return c.target_offset;
}
constexpr auto kVisitMsr = [](auto& v, const auto& s) { visit_msr(v, s); };
constexpr auto kVisitCmd = [](auto& v, const auto& s) { visit_cmd(v, s); };
static_assert(offset_of<MsrData>(
                  kVisitMsr, [](const MsrData& m) -> const auto& { return m.krl.int_data; }) == offset::krl_int_data);
static_assert(offset_of<MsrData>(
                  kVisitMsr, [](const MsrData& m) -> const auto& { return m.krl.bool_data; }) == offset::krl_bool_data);
static_assert(offset_of<MsrData>(
                  kVisitMsr, [](const MsrData& m) -> const auto& { return m.intf.state; }) == offset::intf_state);
static_assert(offset_of<MsrData>(
                  kVisitMsr, [](const MsrData& m) -> const auto& { return m.intf.quality; }) == offset::intf_quality);
static_assert(offset_of<MsrData>(
                  kVisitMsr, [](const MsrData& m) -> const auto& { return m.intf.stat.answer_rate; }) ==
              offset::intf_stat);
static_assert(offset_of<MsrData>(
                  kVisitMsr, [](const MsrData& m) -> const auto& { return m.robot.control; }) == offset::robot_control);
static_assert(offset_of<MsrData>(
                  kVisitMsr, [](const MsrData& m) -> const auto& { return m.data.msr_jnt_pos; }) ==
              offset::msr_jnt_pos);
static_assert(offset_of<MsrData>(
                  kVisitMsr, [](const MsrData& m) -> const auto& { return m.data.cmd_jnt_pos; }) ==
              offset::cmd_jnt_pos);
static_assert(offset_of<MsrData>(
                  kVisitMsr, [](const MsrData& m) -> const auto& { return m.data.msr_jnt_trq; }) ==
              offset::msr_jnt_trq);
static_assert(offset_of<MsrData>(
                  kVisitMsr, [](const MsrData& m) -> const auto& { return m.data.est_ext_tcp_ft; }) ==
              offset::est_ext_tcp_ft);
static_assert(offset_of<MsrData>(
                  kVisitMsr, [](const MsrData& m) -> const auto& { return m.data.jacobian; }) == offset::jacobian);
static_assert(offset_of<MsrData>(
                  kVisitMsr, [](const MsrData& m) -> const auto& { return m.data.mass_matrix; }) ==
              offset::mass_matrix);
static_assert(offset_of<MsrData>(
                  kVisitMsr, [](const MsrData& m) -> const auto& { return m.data.gravity; }) == offset::gravity);
static_assert(offset_of<CmdData>(
                  kVisitCmd, [](const CmdData& c) -> const auto& { return c.cmd.cmd_flags; }) == offset::cmd_flags);
static_assert(offset_of<CmdData>(
                  kVisitCmd, [](const CmdData& c) -> const auto& { return c.cmd.jnt_pos; }) == offset::jnt_pos);
static_assert(offset_of<CmdData>(
                  kVisitCmd, [](const CmdData& c) -> const auto& { return c.cmd.add_jnt_trq; }) == offset::add_jnt_trq);
static_assert(offset_of<CmdData>(
                  kVisitCmd, [](const CmdData& c) -> const auto& { return c.cmd.jnt_stiffness; }) ==
              offset::jnt_stiffness);
static_assert(offset_of<CmdData>(
                  kVisitCmd, [](const CmdData& c) -> const auto& { return c.cmd.jnt_damping; }) == offset::jnt_damping);
static_assert(offset_of<CmdData>(
                  kVisitCmd, [](const CmdData& c) -> const auto& { return c.cmd.cart_damping; }) ==
              offset::cart_damping);

/// Little-endian writer.
struct Writer {
  std::uint8_t* p;

  void put16(std::uint16_t x) noexcept {
    p[0] = static_cast<std::uint8_t>(x & 0xFFu);
    p[1] = static_cast<std::uint8_t>(x >> 8);
    p += 2;
  }
  void put32(std::uint32_t x) noexcept {
    for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>((x >> (8 * i)) & 0xFFu);
    p += 4;
  }
  void field(std::uint16_t x) noexcept { put16(x); }
  void field(std::uint32_t x) noexcept { put32(x); }
  void field(std::int32_t x) noexcept { put32(static_cast<std::uint32_t>(x)); }
  void field(float x) noexcept { put32(std::bit_cast<std::uint32_t>(x)); }
  template <class E>
  requires std::is_enum_v<E>
  void field(E e) noexcept { put16(static_cast<std::uint16_t>(e)); }
  template <Scalar T, std::size_t N>
  void field(const std::array<T, N>& a) noexcept {
    for (const T& x : a) field(x);
  }
};

/// Little-endian reader; notes any non-finite float.
struct Reader {
  const std::uint8_t* p;
  bool all_finite = true;

  std::uint16_t get16() noexcept {
    const auto x = static_cast<std::uint16_t>(p[0] | (p[1] << 8));
    p += 2;
    return x;
  }
  std::uint32_t get32() noexcept {
    std::uint32_t x = 0;
    for (int i = 0; i < 4; ++i) x |= static_cast<std::uint32_t>(p[i]) << (8 * i);
    p += 4;
    return x;
  }
  void field(std::uint16_t& x) noexcept { x = get16(); }
  void field(std::uint32_t& x) noexcept { x = get32(); }
  void field(std::int32_t& x) noexcept { x = static_cast<std::int32_t>(get32()); }
  void field(float& x) noexcept {
    x = std::bit_cast<float>(get32());
    all_finite = all_finite && std::isfinite(x);
  }
  template <class E>
  requires std::is_enum_v<E>
  void field(E& e) noexcept { e = static_cast<E>(get16()); }
  template <Scalar T, std::size_t N>
  void field(std::array<T, N>& a) noexcept {
    for (T& x : a) field(x);
  }
};

FriError check_header(const Header& h, std::uint16_t id, std::size_t bytes) noexcept {
  if (h.datagram_id != id) return FriError::wrong_datagram_id;
  if (h.packet_size != bytes) return FriError::wrong_packet_size;
  return FriError::ok;
}

}  // namespace

constexpr std::array<EnumName<State>, 3> kStateNames{{
    {State::off, "OFF"},
    {State::monitor, "MON"},
    {State::command, "CMD"},
}};

const char* to_string(State state) noexcept { return enum_name(kStateNames, state, "invalid"); }

constexpr std::array<EnumName<Quality>, 4> kQualityNames{{
    {Quality::unacceptable, "UNACCEPTABLE"},
    {Quality::bad, "BAD"},
    {Quality::ok, "OK"},
    {Quality::perfect, "PERFECT"},
}};

const char* to_string(Quality quality) noexcept { return enum_name(kQualityNames, quality, "invalid"); }

constexpr std::array<EnumName<FriError>, 7> kFriErrorNames{{
    {FriError::ok, "ok"},
    {FriError::wrong_size, "wrong size"},
    {FriError::wrong_datagram_id, "wrong datagramId"},
    {FriError::wrong_packet_size, "packetSize disagrees with the datagram's length"},
    {FriError::invalid_state, "invalid interface state"},
    {FriError::invalid_quality, "invalid interface quality"},
    {FriError::non_finite, "non-finite float field"},
}};

const char* to_string(FriError error) noexcept { return enum_name(kFriErrorNames, error, "unknown error"); }

FriError decode(std::span<const std::uint8_t> datagram, MsrData& out) noexcept {
  if (datagram.size() != kMsrDatagramBytes) return FriError::wrong_size;
  Reader r{datagram.data()};
  visit_msr(r, out);
  if (const FriError e = check_header(out.head, kMsrDatagramId, kMsrDatagramBytes); e != FriError::ok) return e;
  if (static_cast<std::uint16_t>(out.intf.state) > static_cast<std::uint16_t>(State::command))
    return FriError::invalid_state;
  if (static_cast<std::uint16_t>(out.intf.quality) > static_cast<std::uint16_t>(Quality::perfect))
    return FriError::invalid_quality;
  return r.all_finite ? FriError::ok : FriError::non_finite;
}

FriError decode(std::span<const std::uint8_t> datagram, CmdData& out) noexcept {
  if (datagram.size() != kCmdDatagramBytes) return FriError::wrong_size;
  Reader r{datagram.data()};
  visit_cmd(r, out);
  if (const FriError e = check_header(out.head, kCmdDatagramId, kCmdDatagramBytes); e != FriError::ok) return e;
  return r.all_finite ? FriError::ok : FriError::non_finite;
}

FriError encode(const MsrData& msr, std::span<std::uint8_t> out) noexcept {
  if (out.size() < kMsrDatagramBytes) return FriError::wrong_size;
  Writer w{out.data()};
  visit_msr(w, msr);
  return FriError::ok;
}

FriError encode(const CmdData& cmd, std::span<std::uint8_t> out) noexcept {
  if (out.size() < kCmdDatagramBytes) return FriError::wrong_size;
  Writer w{out.data()};
  visit_cmd(w, cmd);
  return FriError::ok;
}

bool torque_allowed(const MsrData& msr) noexcept {
  return msr.intf.state == State::command &&
         static_cast<std::uint16_t>(msr.intf.quality) >= static_cast<std::uint16_t>(Quality::bad) &&
         static_cast<std::uint16_t>(msr.intf.quality) <= static_cast<std::uint16_t>(Quality::perfect);
}

TorqueVerdict make_command(const MsrData& msr, const JointVector& tau_add_Nm, bool request_command_mode,
                           std::uint16_t send_seq_count, CmdData& out) noexcept {
  out = CmdData{};
  out.head.send_seq_count = send_seq_count;
  out.head.refl_seq_count = msr.head.send_seq_count;
  out.krl.int_data[kKrlRequestIndex] = request_command_mode ? kKrlRequestCommand : kKrlRequestMonitor;
  out.cmd.cmd_flags = kJointImpedanceFlags;
  out.cmd.jnt_pos = msr.data.msr_jnt_pos;  // q_FRI = q_msr: with K = 0 the set point adds no torque
  // jnt_stiffness and jnt_damping stay 0 (K = 0, D = 0), add_jnt_trq 0 unless allowed below.
  if (!torque_allowed(msr)) return TorqueVerdict::monitor;
  JointFloats tau{};
  for (int j = 0; j < kJoints; ++j) {
    tau[static_cast<std::size_t>(j)] = static_cast<float>(tau_add_Nm[j]);
    // NaN, infinity, or beyond float32's range: the KRC would reject the datagram, so nothing is sent.
    if (!std::isfinite(tau[static_cast<std::size_t>(j)])) return TorqueVerdict::not_finite;
  }
  out.cmd.add_jnt_trq = tau;
  return TorqueVerdict::sent;
}

}  // namespace hfpc::io::fri
