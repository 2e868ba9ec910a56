// SPDX-License-Identifier: Apache-2.0
// `hfpc calibrate` end to end (issue 5): on the simulated robot (the realistic plant) it recovers the true hand,
// the URDF's load data (0.6848 kg, CoM (0.0032, 0.0028, 0.112) m in {s}) plus the plant's payload error in mass,
// and writes both files with the documented keys; offline from a CSV it
// identifies what the CSV holds; bad input exits 2 and writes nothing; a degenerate pose set exits 1 saying why.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "model/kinematics.hpp"
#include "sensing/calibration.hpp"
#include "sensing/payload.hpp"
#include "sim/world_config.hpp"
#include "support/robot_files.hpp"
#include "support/text_file.hpp"

namespace {

std::filesystem::path fresh(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("hfpc_calibrate_" + name);
  std::filesystem::remove_all(dir);
  return dir;
}

int hfpc(const std::string& args, const std::filesystem::path& output) {
  const int status = std::system((std::string(HFPC_BINARY) + " " + args + " > " + output.string() + " 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// The simulated hand: the URDF hand, heavier by the realistic plant's default payload error.
const double kTrueHandMass_kg = 0.6848 + hfpc::sim::PlantConfig{}.krc_payload_error_kg;

TEST(CalibrateCommand, RecoversTheTrueHandInSimulationAndWritesBothFiles) {
  const std::filesystem::path out = fresh("sim");
  ASSERT_EQ(hfpc("calibrate --quiet --out " + out.string(), fresh("sim_log")), 0);
  ASSERT_TRUE(std::filesystem::exists(out / "calibration.yaml"));
  std::ifstream in(out / "calibration.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_NEAR(j["mass_kg"].get<double>(), kTrueHandMass_kg, 0.01 * kTrueHandMass_kg);
  const double c[3] = {0.0032, 0.0028, 0.112};
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(j["com_m"][i].get<double>(), c[i], 0.002);
  for (const char* key : {"force_offset_N", "torque_offset_Nm"}) EXPECT_EQ(j[key].size(), 3u) << key;
  for (const char* key : {"residual_rms_N", "residual_rms_Nm", "condition_number"})
    EXPECT_TRUE(j[key].is_number()) << key;
  EXPECT_EQ(j["rank"].get<int>(), 10);
  EXPECT_EQ(j["poses"].get<int>(), hfpc::sensing::kDefaultOptimalPoseCount);
}

TEST(CalibrateCommand, ReportPoseSetOnRequest) {
  // The report's set instead of the optimal poses: its first 12, the same hand.
  const std::filesystem::path out = fresh("report60");
  ASSERT_EQ(hfpc("calibrate --quiet --pose-set report60 --pose-count 12 --out " + out.string(), fresh("report60_log")),
            0);
  std::ifstream in(out / "calibration.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["poses"].get<int>(), 12);
  EXPECT_NEAR(j["mass_kg"].get<double>(), kTrueHandMass_kg, 0.01 * kTrueHandMass_kg);
  const double c[3] = {0.0032, 0.0028, 0.112};
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(j["com_m"][i].get<double>(), c[i], 0.002);
}

TEST(CalibrateCommand, UnknownPoseSetExitsTwo) {
  EXPECT_EQ(hfpc("calibrate --quiet --pose-set grid --out " + fresh("bad_set").string(), fresh("bad_set_log")), 2);
  EXPECT_FALSE(std::filesystem::exists(fresh("bad_set")));
}

TEST(CalibrateCommand, IdentifiesOfflineFromARecordedCsv) {
  // Readings of a 0.5 kg payload with its CoM at (0.01, -0.02, 0.08) m and known offsets, at the default poses.
  const hfpc::model::RobotModel model = hfpc::model::RobotModel::from_urdf_file(hfpc::test::lwr_urdf_path());
  hfpc::model::RobotData data(model);
  hfpc::sensing::PayloadParameters truth;
  truth.mass_kg = 0.5;
  truth.com_m = hfpc::Vector3(0.01, -0.02, 0.08);
  truth.force_offset_N = hfpc::Vector3(0.3, -0.2, 1.0);
  truth.torque_offset_Nm = hfpc::Vector3(0.01, 0.02, -0.03);
  const std::filesystem::path dir = fresh("csv");
  std::filesystem::create_directories(dir);
  {
    std::ofstream csv(dir / "readings.csv");
    csv.precision(17);
    csv << "q1,q2,q3,q4,q5,q6,q7,fx,fy,fz,tx,ty,tz\n";
    for (const hfpc::JointVector& q : hfpc::sensing::default_calibration_poses()) {
      const hfpc::Vector3 g_s = hfpc::sensing::gravity_in_frame(model, data, model.frame_id("ft_sensor"), q);
      const hfpc::Wrench w = hfpc::sensing::predict_static_reading(truth, g_s);
      for (int k = 0; k < 7; ++k) csv << q[k] << ",";
      for (int k = 0; k < 6; ++k) csv << w[k] << (k < 5 ? "," : "\n");
    }
  }
  const std::filesystem::path out = dir / "out";
  ASSERT_EQ(hfpc("calibrate --quiet --from-csv " + (dir / "readings.csv").string() + " --out " + out.string(),
                 dir / "log.txt"),
            0)
      << hfpc::test::read_text_file(dir / "log.txt");
  std::ifstream in(out / "calibration.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_NEAR(j["mass_kg"].get<double>(), 0.5, 1e-9);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(j["com_m"][i].get<double>(), truth.com_m[i], 1e-9);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(j["force_offset_N"][i].get<double>(), truth.force_offset_N[i], 1e-9);
}

TEST(CalibrateCommand, MalformedCsvExitsTwoWithTheLineAndWritesNothing) {
  const std::filesystem::path dir = fresh("bad_csv");
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "bad.csv") << "gx,gy,gz,fx,fy,fz,tx,ty,tz\n0,0,-9.81,1,2,3,4,5,6\n0,0,-9.81,1,2,three,4,5,6\n";
  const std::filesystem::path out = dir / "out";
  EXPECT_EQ(
      hfpc("calibrate --quiet --from-csv " + (dir / "bad.csv").string() + " --out " + out.string(), dir / "log.txt"),
      2);
  EXPECT_NE(hfpc::test::read_text_file(dir / "log.txt").find(":3"), std::string::npos)
      << hfpc::test::read_text_file(dir / "log.txt");
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CalibrateCommand, TooFewDistinctOrientationsAreRefusedSayingWhy) {
  const std::filesystem::path dir = fresh("degenerate");
  std::filesystem::create_directories(dir);
  // Three rows, one gravity direction: the ten parameters cannot be identified.
  std::ofstream(dir / "one_direction.csv")
      << "gx,gy,gz,fx,fy,fz,tx,ty,tz\n0,0,-9.81,0,0,-6,0,0,0\n0,0,-9.81,0,0,-6,0,0,0\n0,0,-9.81,0,0,-6,0,0,0\n";
  const std::filesystem::path out = dir / "out";
  EXPECT_EQ(hfpc("calibrate --quiet --from-csv " + (dir / "one_direction.csv").string() + " --out " + out.string(),
                 dir / "log.txt"),
            1);
  EXPECT_NE(hfpc::test::read_text_file(dir / "log.txt").find("distinct"), std::string::npos)
      << hfpc::test::read_text_file(dir / "log.txt");
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
