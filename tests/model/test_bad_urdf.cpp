// SPDX-License-Identifier: Apache-2.0
// Bad robot descriptions give a ModelError naming the file and the problem. The bad files are made here from
// the real URDF text.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "model_test_support.hpp"
#include "support/robot_files.hpp"

namespace hfpc::model {
namespace {

std::string good_urdf_text() {
  std::ifstream in(hfpc::test::lwr_urdf_path());
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "the test's URDF edit did not apply: " << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// A URDF written to a temporary file for one test; removed afterwards.
class TempUrdf {
 public:
  TempUrdf(const std::string& name, const std::string& text)
      : path_(std::filesystem::temp_directory_path() / ("hfpc_test_" + name + ".urdf")) {
    std::ofstream(path_) << text;
  }
  ~TempUrdf() { std::filesystem::remove(path_); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// The message of the ModelError thrown when loading `path`, or "" when nothing was thrown.
std::string load_error(const std::filesystem::path& path, const ModelOptions& options = {}) {
  try {
    RobotModel::from_urdf_file(path, options);
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}

void expect_error(const std::filesystem::path& path, const std::string& problem, const ModelOptions& options = {}) {
  const std::string message = load_error(path, options);
  EXPECT_NE(message.find(path.string()), std::string::npos) << "the error does not name the file: " << message;
  EXPECT_NE(message.find(problem), std::string::npos) << "expected '" << problem << "' in: " << message;
}

TEST(BadUrdf, GoodFileLoads) {
  const TempUrdf file("good", good_urdf_text());
  EXPECT_EQ(load_error(file.path()), "");
}

TEST(BadUrdf, MissingFile) {
  expect_error(std::filesystem::temp_directory_path() / "hfpc_no_such_robot.urdf", "cannot open");
}

TEST(BadUrdf, MalformedXml) {
  const std::string text = good_urdf_text();
  const TempUrdf file("malformed", text.substr(0, text.size() / 2));
  expect_error(file.path(), "not a valid URDF");
}

TEST(BadUrdf, UnknownTip) {
  const TempUrdf file("unknown_tip", good_urdf_text());
  ModelOptions options;
  options.tip_link = "gripper";
  expect_error(file.path(), "no link named 'gripper'", options);
}

TEST(BadUrdf, UnknownBase) {
  const TempUrdf file("unknown_base", good_urdf_text());
  ModelOptions options;
  options.base_link = "world";
  expect_error(file.path(), "no link named 'world'", options);
}

TEST(BadUrdf, TipNotBelowBase) {
  const TempUrdf file("tip_above_base", good_urdf_text());
  ModelOptions options;
  options.base_link = "link_3";
  options.tip_link = "link_1";
  expect_error(file.path(), "the tip is not below the base", options);
}

TEST(BadUrdf, NotASevenJointChain) {
  const TempUrdf file("five_joints", good_urdf_text());
  ModelOptions options;
  options.tip_link = "link_5";
  expect_error(file.path(), "not a 7-joint chain: 5 moving joints", options);
}

TEST(BadUrdf, PrismaticJoint) {
  const TempUrdf file("prismatic", replaced(good_urdf_text(), R"(<joint name="joint_a3" type="revolute">)",
                                            R"(<joint name="joint_a3" type="prismatic">)"));
  expect_error(file.path(), "joint 'joint_a3' is prismatic");
}

TEST(BadUrdf, MovingLinkWithoutInertial) {
  std::string text = good_urdf_text();
  const std::size_t link = text.find(R"(<link name="link_4">)");
  ASSERT_NE(link, std::string::npos);
  const std::size_t begin = text.find("<inertial>", link);
  const std::size_t end = text.find("</inertial>", begin);
  ASSERT_NE(end, std::string::npos);
  text.erase(begin, end + std::string("</inertial>").size() - begin);
  const TempUrdf file("no_inertial", text);
  expect_error(file.path(), "link 'link_4' after moving joint 'joint_a3' has no <inertial>");
}

/// link_4's <inertia .../> replaced by `inertia` (its mass and CoM stay).
std::string with_link4_inertia(const std::string& inertia) {
  std::string text = good_urdf_text();
  const std::size_t begin = text.find("<inertia ", text.find(R"(<link name="link_4">)"));
  const std::size_t end = text.find("/>", begin);
  EXPECT_NE(end, std::string::npos);
  text.replace(begin, end + 2 - begin, inertia);
  return text;
}

TEST(BadUrdf, InertiaNotPositiveDefinite) {
  // Diagonal entries all positive, but ixy = 0.01 > sqrt(ixx iyy): one principal moment is negative.
  const TempUrdf file("inertia_not_pd", with_link4_inertia(R"(<inertia ixx="0.016058" ixy="0.01" ixz="0" )"
                                                           R"(iyy="0.003525" iyz="0" izz="0.013943"/>)"));
  expect_error(file.path(), "link 'link_4': inertia tensor is not positive-definite");
}

TEST(BadUrdf, InertiaBreaksTheTriangleInequality) {
  // Positive-definite, but 0.003 + 0.004 < 0.012: no mass distribution has these principal moments.
  const TempUrdf file("inertia_triangle", with_link4_inertia(R"(<inertia ixx="0.003" ixy="0" ixz="0" )"
                                                             R"(iyy="0.004" iyz="0" izz="0.012"/>)"));
  expect_error(file.path(), "link 'link_4': inertia breaks the triangle inequality");
}

TEST(BadUrdf, InertiaTriangleInequalityIsJudgedOnThePrincipalMoments) {
  // The moments (0.003, 0.004, 0.012) turned 45 deg about x: the diagonal 0.003, 0.008, 0.008 passes
  // Ixx + Iyy >= Izz in every order, the principal moments do not.
  const TempUrdf file("inertia_rotated", with_link4_inertia(R"(<inertia ixx="0.003" ixy="0" ixz="0" )"
                                                            R"(iyy="0.008" iyz="0.004" izz="0.008"/>)"));
  expect_error(file.path(), "link 'link_4': inertia breaks the triangle inequality");
}

TEST(BadUrdf, LaminaOnTheTriangleBoundLoads) {
  // A flat plate: Izz = Ixx + Iyy exactly, the limit of the inequality, physically possible.
  const TempUrdf file("inertia_lamina", with_link4_inertia(R"(<inertia ixx="0.004" ixy="0" ixz="0" )"
                                                           R"(iyy="0.009" iyz="0" izz="0.013"/>)"));
  EXPECT_EQ(load_error(file.path()), "");
}

TEST(BadUrdf, MovingBranch) {
  const std::string branch = R"(
  <joint name="extra_joint" type="revolute">
    <parent link="link_3"/>
    <child link="extra_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="10"/>
  </joint>
  <link name="extra_link">
    <inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial>
  </link>
</robot>)";
  const TempUrdf file("moving_branch", replaced(good_urdf_text(), "</robot>", branch));
  expect_error(file.path(), "moving joint 'extra_joint' branches off at link 'link_3'");
}

TEST(BadUrdf, UnknownFrameNamesTheKnownOnes) {
  const std::string message = [] {
    try {
      test::lwr().frame_id("elbow");
    } catch (const ModelError& e) {
      return std::string(e.what());
    }
    return std::string();
  }();
  EXPECT_NE(message.find("no frame named 'elbow'"), std::string::npos) << message;
  EXPECT_NE(message.find("palm"), std::string::npos) << message;
}

}  // namespace
}  // namespace hfpc::model
