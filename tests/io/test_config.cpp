// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <fstream>

#include "io/config.hpp"
#include "io_test_support.hpp"

namespace hfpc::io {
namespace {

using test::expect_error_containing;

const char* const kScenario = R"(name: drag_ruler
world:
  table:
    height_offset_m: 0.0
    friction: 0.4
  gravity_mps2: [0, 0, -9.81]
controller:
  type: hybrid
  cycles: 5000
  verbose: false
  q_start_rad: [0, 0.5, 0, -1.5, 0, 1.0, 0]
setpoints:
  - {force_N: 2.5, hold_s: 3}
  - {force_N: 1.5, hold_s: 2}
)";

struct Scenario {
  std::string name;
  double height_offset_m = 0, friction = 0;
  Vector3 gravity;
  std::string type;
  int cycles = 0;
  bool verbose = true;
  JointVector q_start_rad;
  std::vector<double> setpoints_N;
};

Scenario read_scenario(const ConfigDocument& doc) {
  ConfigReader root(doc);
  Scenario s;
  s.name = root.get_string("name");
  const ConfigReader world = root.section("world");
  const ConfigReader table = world.section("table");
  s.height_offset_m = table.get_double("height_offset_m", -0.05, 0.05, "m");
  s.friction = table.get_double("friction", 0.0, 2.0, "");
  s.gravity = world.get_vector3("gravity_mps2", -20, 20, "m/s^2");
  const ConfigReader controller = root.section("controller");
  s.type = controller.get_choice("type", {"hybrid", "position"});
  s.cycles = controller.get_int("cycles", 1, 1000000);
  s.verbose = controller.get_bool("verbose");
  s.q_start_rad =
      controller.get_joint_vector("q_start_rad", JointVector::Constant(-3.0), JointVector::Constant(3.0), "rad");
  for (const ConfigReader& entry : root.get_list("setpoints", 1, 10)) {
    s.setpoints_N.push_back(entry.get_double("force_N", 0.0, 10.0, "N"));
    entry.get_double("hold_s", 0.1, 60.0, "s");
  }
  root.finish();
  return s;
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return text.replace(pos, from.size(), to);
}

TEST(Config, ReadsEveryTypedValue) {
  const Scenario s = read_scenario(parse_config_text(kScenario, "drag.yaml"));
  EXPECT_EQ(s.name, "drag_ruler");
  EXPECT_DOUBLE_EQ(s.friction, 0.4);
  EXPECT_DOUBLE_EQ(s.gravity.z(), -9.81);
  EXPECT_EQ(s.type, "hybrid");
  EXPECT_EQ(s.cycles, 5000);
  EXPECT_FALSE(s.verbose);
  EXPECT_DOUBLE_EQ(s.q_start_rad[3], -1.5);
  ASSERT_EQ(s.setpoints_N.size(), 2u);
  EXPECT_DOUBLE_EQ(s.setpoints_N[1], 1.5);
}

TEST(Config, MissingFileNamesTheFile) {
  expect_error_containing<ConfigError>([] { load_config_file("/nonexistent/dir/scenario.yaml"); },
                                       {"/nonexistent/dir/scenario.yaml", "missing"});
}

TEST(Config, LoadsAFileFromDisk) {
  const auto dir = test::make_scratch_dir("config_load");
  const auto path = dir / "s.yaml";
  std::ofstream(path) << kScenario;
  EXPECT_EQ(read_scenario(load_config_file(path)).cycles, 5000);
  std::filesystem::remove_all(dir);
}

TEST(Config, MalformedYamlGivesFileAndLine) {
  const std::string text = "a: 1\nb: [1, 2\nc: 3\n";
  expect_error_containing<ConfigError>([&] { parse_config_text(text, "bad.yaml"); }, {"bad.yaml:", "malformed YAML"});
  try {
    parse_config_text("a: 1\nb: 2\n  c: 3\n", "bad.yaml");
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:3:"), std::string::npos) << e.what();
  }
}

TEST(Config, TopLevelMustBeAMap) {
  expect_error_containing<ConfigError>([] { parse_config_text("- 1\n- 2\n", "list.yaml"); }, {"list.yaml", "map"});
}

TEST(Config, WrongTypeNamesKeyLineAndRange) {
  const std::string text = replace(kScenario, "friction: 0.4", "friction: slippery");
  expect_error_containing<ConfigError>(
      [&] { read_scenario(parse_config_text(text, "drag.yaml")); },
      {"drag.yaml:5: world.table.friction", "expected a number in [0, 2]", "'slippery'"});
  const std::string int_text = replace(kScenario, "cycles: 5000", "cycles: 50.5");
  expect_error_containing<ConfigError>([&] { read_scenario(parse_config_text(int_text, "drag.yaml")); },
                                       {"controller.cycles", "integer"});
  const std::string bool_text = replace(kScenario, "verbose: false", "verbose: 3");
  expect_error_containing<ConfigError>([&] { read_scenario(parse_config_text(bool_text, "drag.yaml")); },
                                       {"controller.verbose", "true or false"});
  const std::string map_text = replace(kScenario, "friction: 0.4", "friction: {a: 1}");
  expect_error_containing<ConfigError>([&] { read_scenario(parse_config_text(map_text, "drag.yaml")); },
                                       {"world.table.friction", "a map"});
}

TEST(Config, OutOfRangeGivesAllowedRangeAndUnit) {
  const std::string text = replace(kScenario, "height_offset_m: 0.0", "height_offset_m: 0.2");
  expect_error_containing<ConfigError>(
      [&] { read_scenario(parse_config_text(text, "drag.yaml")); },
      {"drag.yaml:4: world.table.height_offset_m", "0.2 is out of range", "[-0.05, 0.05] m"});
  const std::string nan_text = replace(kScenario, "height_offset_m: 0.0", "height_offset_m: .nan");
  expect_error_containing<ConfigError>([&] { read_scenario(parse_config_text(nan_text, "drag.yaml")); },
                                       {"world.table.height_offset_m", "out of range"});
  const std::string int_text = replace(kScenario, "cycles: 5000", "cycles: 0");
  expect_error_containing<ConfigError>([&] { read_scenario(parse_config_text(int_text, "drag.yaml")); },
                                       {"controller.cycles", "[1, 1e+06]"});
}

TEST(Config, ChoiceListsTheAllowedValues) {
  const std::string text = replace(kScenario, "type: hybrid", "type: magic");
  expect_error_containing<ConfigError>([&] { read_scenario(parse_config_text(text, "drag.yaml")); },
                                       {"controller.type", "{hybrid, position}", "'magic'"});
}

TEST(Config, UnknownKeyIsRejectedWithKnownKeys) {
  const std::string text = replace(kScenario, "  table:", "  tabel: 1\n  table:");
  expect_error_containing<ConfigError>([&] { read_scenario(parse_config_text(text, "drag.yaml")); },
                                       {"drag.yaml:3: unknown key 'world.tabel'", "did you mean 'world.table'",
                                        "known: world.table, world.gravity_mps2"});
  const std::string in_list = replace(kScenario, "{force_N: 1.5, hold_s: 2}", "{force_N: 1.5, hold_s: 2, ramp: 1}");
  expect_error_containing<ConfigError>([&] { read_scenario(parse_config_text(in_list, "drag.yaml")); },
                                       {"unknown key 'setpoints[1].ramp'"});
  const std::string top = std::string(kScenario) + "extra_section: {a: 1}\n";
  expect_error_containing<ConfigError>([&] { read_scenario(parse_config_text(top, "drag.yaml")); },
                                       {"unknown key 'extra_section'"});
}

TEST(Config, AssigningAReaderRebindsItAndLeavesTheDocumentAlone) {
  // A YAML::Node's own assignment writes the value into the node it views; a reader's must only rebind.
  const ConfigDocument doc = parse_config_text("a: 1.5\nb: 2.5\nsection: {c: 3.5}\n", "assign.yaml");
  const ConfigReader root(doc);
  ConfigReader reader = root.at("a");
  reader = root.at("b");
  EXPECT_EQ(reader.path(), "b");
  EXPECT_EQ(reader.as_double(0.0, 10.0, ""), 2.5);
  EXPECT_EQ(root.get_double("a", 0.0, 10.0, ""), 1.5);
  EXPECT_EQ(doc.root["a"].as<double>(), 1.5);
  reader = root.section("section");  // a map over a scalar's reader
  EXPECT_EQ(reader.get_double("c", 0.0, 10.0, ""), 3.5);
  EXPECT_EQ(doc.root["b"].as<double>(), 2.5);
  EXPECT_TRUE(doc.root["b"].IsScalar());
  ConfigReader moved = root.at("a");
  moved = ConfigReader(root.at("b"));
  EXPECT_EQ(doc.root["a"].as<double>(), 1.5);
  EXPECT_EQ(moved.as_double(0.0, 10.0, ""), 2.5);
  root.finish();
}

TEST(Config, MissingKeyIsNamed) {
  const std::string text = replace(kScenario, "    friction: 0.4\n", "");
  expect_error_containing<ConfigError>([&] { read_scenario(parse_config_text(text, "drag.yaml")); },
                                       {"drag.yaml", "missing key 'world.table.friction'"});
}

TEST(Config, VectorLengthAndElementBounds) {
  const std::string short_vec = replace(kScenario, "[0, 0, -9.81]", "[0, -9.81]");
  expect_error_containing<ConfigError>([&] { read_scenario(parse_config_text(short_vec, "drag.yaml")); },
                                       {"world.gravity_mps2", "expected 3 entries, got 2"});
  const std::string joints = replace(kScenario, "[0, 0.5, 0, -1.5, 0, 1.0, 0]", "[0, 0.5, 0, -1.5, 0, 1.0]");
  expect_error_containing<ConfigError>([&] { read_scenario(parse_config_text(joints, "drag.yaml")); },
                                       {"controller.q_start_rad", "expected 7 entries, got 6"});
  const std::string element = replace(kScenario, "[0, 0.5, 0, -1.5, 0, 1.0, 0]", "[0, 0.5, 0, -4.5, 0, 1.0, 0]");
  expect_error_containing<ConfigError>([&] { read_scenario(parse_config_text(element, "drag.yaml")); },
                                       {"controller.q_start_rad[3]", "-4.5 is out of range", "[-3, 3] rad"});
  const std::string scalar = replace(kScenario, "[0, 0, -9.81]", "9.81");
  expect_error_containing<ConfigError>([&] { read_scenario(parse_config_text(scalar, "drag.yaml")); },
                                       {"world.gravity_mps2", "expected a list"});
  const std::string few =
      replace(kScenario, "  - {force_N: 2.5, hold_s: 3}\n  - {force_N: 1.5, hold_s: 2}\n", "  []\n");
  expect_error_containing<ConfigError>([&] { read_scenario(parse_config_text(few, "drag.yaml")); },
                                       {"setpoints", "expected 1..10 entries, got 0"});
}

TEST(Config, DefaultsApplyOnlyWhenAbsentAndPresentValuesAreChecked) {
  const ConfigDocument doc = parse_config_text("a: 2.0\n", "d.yaml");
  ConfigReader root(doc);
  EXPECT_DOUBLE_EQ(root.get_double_or("a", 1.0, 0.0, 5.0, "s"), 2.0);
  EXPECT_DOUBLE_EQ(root.get_double_or("b", 1.0, 0.0, 5.0, "s"), 1.0);
  EXPECT_EQ(root.get_int_or("n", 7, 0, 9), 7);
  EXPECT_TRUE(root.get_bool_or("flag", true));
  EXPECT_EQ(root.get_choice_or("mode", "x", {"x", "y"}), "x");
  EXPECT_NO_THROW(root.finish());
  expect_error_containing<ConfigError>([&] { root.get_double_or("a", 1.0, 3.0, 5.0, "s"); },
                                       {"d.yaml:1: a", "[3, 5] s"});
}

TEST(Config, FailAddsTheLocation) {
  const ConfigDocument doc = parse_config_text("drag:\n  length_m: 0.9\n", "d.yaml");
  ConfigReader root(doc);
  const ConfigReader length = root.section("drag").at("length_m");
  expect_error_containing<ConfigError>([&] { length.fail("the drag leaves the table"); },
                                       {"d.yaml:2: drag.length_m: the drag leaves the table"});
}

TEST(Overrides, ReplaceExistingValuesByDottedPath) {
  ConfigDocument doc = parse_config_text(kScenario, "drag.yaml");
  apply_overrides(doc, {"world.table.height_offset_m=0.005", "controller.type=position", "setpoints[1].force_N=3.5",
                        "world.gravity_mps2=[0, 0, -1.62]"});
  const Scenario s = read_scenario(doc);
  EXPECT_DOUBLE_EQ(s.height_offset_m, 0.005);
  EXPECT_EQ(s.type, "position");
  EXPECT_DOUBLE_EQ(s.setpoints_N[1], 3.5);
  EXPECT_DOUBLE_EQ(s.gravity.z(), -1.62);
}

TEST(Overrides, UnknownKeyIsAnErrorNamingTheKey) {
  ConfigDocument doc = parse_config_text(kScenario, "drag.yaml");
  expect_error_containing<ConfigError>([&] { apply_override(doc, "world.tabel.height_offset_m=0.005"); },
                                       {"unknown key 'world.tabel'", "known: table, gravity_mps2"});
  expect_error_containing<ConfigError>([&] { apply_override(doc, "world.table.height=0.005"); },
                                       {"unknown key 'world.table.height'"});
  expect_error_containing<ConfigError>([&] { apply_override(doc, "setpoints[5].force_N=1"); },
                                       {"unknown key 'setpoints[5]'", "list has 2 entries"});
  expect_error_containing<ConfigError>([&] { apply_override(doc, "name.sub=1"); }, {"unknown key 'name.sub'"});
  expect_error_containing<ConfigError>([&] { apply_override(doc, "world..table=1"); }, {"empty key"});
  expect_error_containing<ConfigError>([&] { apply_override(doc, "setpoints[x].force_N=1"); }, {"malformed index"});
  // A failed override changes nothing.
  EXPECT_DOUBLE_EQ(read_scenario(doc).height_offset_m, 0.0);
}

TEST(Overrides, BadValueIsAnErrorNamingTheKey) {
  ConfigDocument doc = parse_config_text(kScenario, "drag.yaml");
  expect_error_containing<ConfigError>([&] { apply_override(doc, "world.gravity_mps2=[0, 0"); },
                                       {"world.gravity_mps2", "malformed value"});
  expect_error_containing<ConfigError>([&] { apply_override(doc, "world.table.friction="); },
                                       {"world.table.friction", "empty value"});
  expect_error_containing<ConfigError>([&] { apply_override(doc, "world.table.friction"); }, {"KEY=VALUE"});
  // A well-formed but out-of-range value is caught by the reader, which names the override.
  apply_override(doc, "world.table.height_offset_m=0.5");
  expect_error_containing<ConfigError>([&] { read_scenario(doc); },
                                       {"--set world.table.height_offset_m", "out of range", "[-0.05, 0.05] m"});
  // An element of an overridden list is located at the override, not at a line of the file.
  ConfigDocument vector_doc = parse_config_text(kScenario, "drag.yaml");
  apply_override(vector_doc, "world.gravity_mps2=[0, 0, -99]");
  expect_error_containing<ConfigError>([&] { read_scenario(vector_doc); },
                                       {"drag.yaml: --set world.gravity_mps2: world.gravity_mps2[2]", "-99"});
}

}  // namespace
}  // namespace hfpc::io
