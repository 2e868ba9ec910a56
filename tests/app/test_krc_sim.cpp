// SPDX-License-Identifier: Apache-2.0
// `hfpc krc-sim` end to end: the process serves drag_ruler's world over loopback; a remote in the test (FriRemote,
// NetFtClient) asks for command mode, answers with zero added torque, biases the simulated Net F/T, then goes
// quiet: the simulated KRC must stop (MON, zero torque) and say so. Bounded: krc-sim runs 1.2 s of wall time. CMD
// from quality BAD up and a 90 % answer window, so a loaded machine (ctest -j2 next to MuJoCo tests) still gets there.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include "io/fri_remote.hpp"
#include "io/netft_rdt.hpp"
#include "model/kinematics.hpp"
#include "model/robot_model.hpp"
#include "support/text_file.hpp"

namespace {

using namespace hfpc;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

/// Runs hfpc with args, output into a file; returns the exit code and the output.
std::pair<int, std::string> run_hfpc(const std::string& args) {
  const auto out = std::filesystem::temp_directory_path() / ("hfpc_krc_sim_" + std::to_string(::getpid()) + ".txt");
  const int status =
      std::system((std::string("\"") + HFPC_BINARY + "\" " + args + " > \"" + out.string() + "\" 2>&1").c_str());
  std::string text = hfpc::test::read_text_file(out);
  std::filesystem::remove(out);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text};
}

TEST(KrcSim, ServesFriAndNetFtAndStopsWhenTheRemoteGoesQuiet) {
  io::FriRemoteConfig fri_config;
  fri_config.bind_address = "127.0.0.1";
  fri_config.port = 0;
  io::FriRemote remote(fri_config);
  std::uint16_t ft_port = 0;
  {
    io::UdpSocket probe("127.0.0.1", 0);  // a free port for the simulated Net F/T (closed again right away)
    ft_port = probe.local_port();
  }
  const auto out = std::filesystem::temp_directory_path() / ("hfpc_krc_sim_" + std::to_string(::getpid()) + ".txt");
  const std::string command = std::string("\"") + HFPC_BINARY + "\" krc-sim scenarios/drag_ruler.yaml --fri-port " +
                              std::to_string(remote.local_port()) + " --ft-port " + std::to_string(ft_port) +
                              " --duration-s 1.2 --start-quality bad --answer-window 0.9 > \"" + out.string() +
                              "\" 2>&1";
  int status = -1;
  std::thread sim([&] { status = std::system(command.c_str()); });

  io::NetFtConfig ft_config;
  ft_config.sensor_address = "127.0.0.1";
  ft_config.sensor_port = ft_port;
  ft_config.bind_address = "127.0.0.1";
  io::NetFtClient ft(ft_config);
  remote.request_command_mode(true);
  RobotCommand zero;
  // The datagram's model fields against the KRC's own model (the plant's identified inertials) at the decoded q:
  // they agree to float32 (relative 1e-6 of each field's scale; q itself is a float32 of the simulated q).
  const model::RobotModel krc_model =
      model::RobotModel::from_urdf_file(std::string(HFPC_SOURCE_DIR) + "/models/lwr4plus_identified.urdf");
  model::RobotData krc_data(krc_model);
  const model::FrameId tcp = krc_model.frame_id("palm");
  double worst_pose_m = 0.0, worst_rotation = 0.0, worst_jacobian = 0.0, worst_mass = 0.0, worst_gravity_Nm = 0.0,
         worst_external_Nm = 0.0;
  int cmd_cycles = 0, measurements = 0;
  bool saw_stop = false, biased = false;
  double force_before_bias_N = 0.0, force_after_bias_N = 1e9;
  std::uint32_t bias_seq = 0;
  const auto deadline = Clock::now() + 6s;
  while (Clock::now() < deadline) {
    if (!remote.receive(50ms)) continue;
    ++measurements;
    if (ft.counters().records == 0 && measurements % 10 == 1) ft.start_streaming();
    ft.poll(0ns);
    const io::FriMeasurement& m = remote.measurement();
    model::forward_kinematics(krc_model, krc_data, m.q_msr_rad);
    const Pose T_b_tcp = model::frame_pose(krc_model, krc_data, tcp);
    worst_pose_m = std::max(worst_pose_m, (m.T_b_tcp_msr.col(3) - T_b_tcp.translation()).cwiseAbs().maxCoeff());
    worst_rotation = std::max(worst_rotation, (m.T_b_tcp_msr.leftCols<3>() - T_b_tcp.linear()).cwiseAbs().maxCoeff());
    Jacobian J_b;
    model::frame_jacobian(krc_model, krc_data, tcp, J_b);
    Jacobian J_fri;  // FRI's rows: x y z rz ry rx
    J_fri << J_b.topRows<3>(), J_b.row(5), J_b.row(4), J_b.row(3);
    worst_jacobian = std::max(worst_jacobian, (m.jacobian_fri - J_fri).cwiseAbs().maxCoeff());
    const JointVector gravity_Nm = model::compute_gravity(krc_model, krc_data);
    worst_gravity_Nm = std::max(worst_gravity_Nm, (m.gravity_Nm - gravity_Nm).cwiseAbs().maxCoeff());
    worst_external_Nm =
        std::max(worst_external_Nm, (m.tau_ext_est_Nm - (m.tau_msr_Nm - gravity_Nm)).cwiseAbs().maxCoeff());
    worst_mass =
        std::max(worst_mass, (m.mass_matrix - model::compute_mass_matrix(krc_model, krc_data)).cwiseAbs().maxCoeff());
    if (m.state == io::fri::State::command) {
      ++cmd_cycles;
      EXPECT_TRUE(m.torque_allowed);
    } else if (cmd_cycles > 0) {
      saw_stop = true;  // back in MON after CMD, without having asked for it
      break;
    }
    if (ft.latest().valid && !biased && cmd_cycles > 20) {
      force_before_bias_N = ft.latest().ft_s.head<3>().norm();
      ft.bias();
      biased = true;
      bias_seq = ft.latest().rdt_sequence;
    }
    if (biased && ft.latest().rdt_sequence > bias_seq + 20)
      force_after_bias_N = std::min(force_after_bias_N, ft.latest().ft_s.head<3>().norm());
    if (cmd_cycles < 60) remote.send(zero);  // then quiet: the KRC holds, then stops
  }
  sim.join();
  std::ifstream in(out);
  std::stringstream text;
  text << in.rdbuf();
  std::filesystem::remove(out);
  const std::string log = text.str();

  EXPECT_EQ(status, 0) << log;
  EXPECT_TRUE(saw_stop) << log;
  EXPECT_GE(cmd_cycles, 60) << log;
  EXPECT_NE(log.find("MON -> CMD"), std::string::npos) << log;
  // Quiet: 10 missing answers in a row (or, on a machine so loaded that the link was near BAD already, the
  // quality falling below BAD first) stop the arm.
  EXPECT_TRUE(log.find("STOP: too many consecutive missing answers") != std::string::npos ||
              log.find("STOP: link quality below BAD") != std::string::npos)
      << log;
  EXPECT_NE(log.find("command_delay_cycles 1 -> 0"), std::string::npos) << log;
  EXPECT_NE(log.find("Net F/T bias"), std::string::npos) << log;
  // The simulated sensor streamed the hand's weight (about 7 N), then read near zero after the bias.
  EXPECT_GT(ft.counters().records, 50u);
  EXPECT_GT(force_before_bias_N, 3.0);
  EXPECT_LT(force_after_bias_N, 0.5);
  EXPECT_EQ(remote.counters().wrong_size + remote.counters().wrong_datagram_id + remote.counters().non_finite, 0u);
  // Scales: TCP within ~1.2 m, Jacobian entries ~1 m/rad, B_ii up to ~3 kg m^2, gravity and tau up to ~60 Nm.
  EXPECT_LT(worst_pose_m, 1e-6);
  EXPECT_LT(worst_rotation, 1e-6);
  EXPECT_LT(worst_jacobian, 1e-6);
  EXPECT_LT(worst_mass, 1e-5);
  EXPECT_LT(worst_gravity_Nm, 1e-4);
  EXPECT_LT(worst_external_Nm, 1e-4);
  // Not all zero: the fields are filled (the TCP is well away from the base).
  EXPECT_GT(remote.measurement().T_b_tcp_msr.col(3).norm(), 0.3);
  EXPECT_GT(remote.measurement().jacobian_fri.norm(), 0.3);
}

TEST(KrcSim, BadInputIsExitCodeTwoNamingTheOption) {
  auto [code, text] = run_hfpc("krc-sim scenarios/drag_ruler.yaml --cycle-ms 1.25 --duration-s 1");
  EXPECT_EQ(code, 2) << text;
  EXPECT_NE(text.find("--cycle-ms"), std::string::npos) << text;
  EXPECT_NE(text.find("world.physics_timestep_s"), std::string::npos) << text;
  std::tie(code, text) =
      run_hfpc("krc-sim scenarios/drag_ruler.yaml --set world.tabel.height_offset_m=0 --duration-s 1");
  EXPECT_EQ(code, 2) << text;
  EXPECT_NE(text.find("world.tabel"), std::string::npos) << text;
}

TEST(KrcSim, StopsOnSigint) {
  const auto out = std::filesystem::temp_directory_path() / ("hfpc_krc_sigint_" + std::to_string(::getpid()) + ".txt");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::vector<std::string> args = {
      HFPC_BINARY, "krc-sim", "scenarios/drag_ruler.yaml", "--fri-port", "1", "--ft-port", "0", "--duration-s", "30"};
  {
    io::UdpSocket probe("127.0.0.1", 0);
    args[6] = std::to_string(probe.local_port());
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, HFPC_BINARY, &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  std::this_thread::sleep_for(600ms);
  ASSERT_EQ(kill(pid, SIGINT), 0);
  int status = 0;
  const auto deadline = Clock::now() + 10s;
  pid_t done = 0;
  while ((done = waitpid(pid, &status, WNOHANG)) == 0 && Clock::now() < deadline) std::this_thread::sleep_for(10ms);
  if (done == 0) kill(pid, SIGKILL);
  ASSERT_EQ(done, pid) << "krc-sim did not stop within 10 s of SIGINT";
  const std::string text = hfpc::test::read_text_file(out);
  std::filesystem::remove(out);
  ASSERT_TRUE(WIFEXITED(status)) << text;
  EXPECT_EQ(WEXITSTATUS(status), 0) << text;
  EXPECT_NE(text.find("SIGINT"), std::string::npos) << text;
}

}  // namespace
