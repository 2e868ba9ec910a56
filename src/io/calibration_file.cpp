// SPDX-License-Identifier: Apache-2.0
#include "io/calibration_file.hpp"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>
#include <system_error>

#include "io/version.hpp"

namespace hfpc::io {
namespace {

void write_atomic(const std::filesystem::path& path, const std::string& contents) {
  std::string temp_name(".");
  temp_name += path.filename().string();
  temp_name += ".tmp.";
  temp_name += std::to_string(::getpid());
  const std::filesystem::path temp = path.parent_path() / temp_name;
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) throw CalibrationFileError(temp.string() + ": cannot open for writing");
    out << contents;
    out.flush();
    if (!out) throw CalibrationFileError(temp.string() + ": write failed");
  }
  std::error_code ec;
  std::filesystem::rename(temp, path, ec);
  if (ec) {
    std::filesystem::remove(temp);
    throw CalibrationFileError(path.string() + ": cannot rename the temporary file: " + ec.message());
  }
}

std::string vec_yaml(const Vector3& v) {
  std::ostringstream out;
  out << std::setprecision(10) << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return out.str();
}

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (const char ch : text) {
    if (ch == '"' || ch == '\\') out += '\\';
    out += (ch == '\n') ? ' ' : ch;
  }
  return out + "\"";
}

nlohmann::json vec_json(const Vector3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& key, const std::string& what) {
  throw CalibrationFileError(path.string() + ": key '" + key + "': " + what);
}

double read_double(const YAML::Node& root, const std::filesystem::path& path, const std::string& key, double lo,
                   double hi, bool required) {
  const YAML::Node node = root[key];
  if (!node) {
    if (required) fail(path, key, "missing");
    return 0.0;
  }
  if (!node.IsScalar()) fail(path, key, "expected a number");
  double value = 0.0;
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    fail(path, key, "expected a number, got '" + node.Scalar() + "'");
  }
  if (!std::isfinite(value) || value < lo || value > hi) {
    std::ostringstream what;
    what << "value " << value << " outside [" << lo << ", " << hi << "]";
    fail(path, key, what.str());
  }
  return value;
}

int read_int(const YAML::Node& root, const std::filesystem::path& path, const std::string& key, int lo, int hi,
             bool required) {
  const YAML::Node node = root[key];
  if (!node) {
    if (required) fail(path, key, "missing");
    return 0;
  }
  int value = 0;
  try {
    value = node.as<int>();
  } catch (const YAML::Exception&) {
    fail(path, key, "expected an integer, got '" + (node.IsScalar() ? node.Scalar() : std::string("a list")) + "'");
  }
  if (value < lo || value > hi) {
    fail(path, key,
         "value " + std::to_string(value) + " outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return value;
}

Vector3 read_vec3(const YAML::Node& root, const std::filesystem::path& path, const std::string& key, double bound,
                  bool required) {
  const YAML::Node node = root[key];
  if (!node) {
    if (required) fail(path, key, "missing");
    return Vector3::Zero();
  }
  if (!node.IsSequence() || node.size() != 3) fail(path, key, "expected a list of 3 numbers [x, y, z]");
  Vector3 v;
  for (std::size_t i = 0; i < 3; ++i) {
    try {
      v(static_cast<Eigen::Index>(i)) = node[i].as<double>();
    } catch (const YAML::Exception&) {
      fail(path, key, "entry " + std::to_string(i) + " is not a number");
    }
  }
  if (!v.allFinite() || v.cwiseAbs().maxCoeff() > bound) {
    std::ostringstream what;
    what << "entries must be finite with magnitude <= " << bound << ", got " << vec_yaml(v);
    fail(path, key, what.str());
  }
  return v;
}

}  // namespace

void write_calibration_yaml(const std::filesystem::path& path, const CalibrationRecord& r) {
  std::ostringstream out;
  out << std::setprecision(10);
  out << "# F/T payload calibration (report section 4.3), sensor frame {s} = '" << r.sensor_frame << "'.\n"
      << "# raw reading (hand on sensor) = m g_s + f_off, c x (m g_s) + tau_off for a still hand without contact.\n"
      << "sensor_frame: " << r.sensor_frame << "\n"
      << "mass_kg: " << r.mass_kg << "\n"
      << "com_m: " << vec_yaml(r.com_m) << "\n"
      << "force_offset_N: " << vec_yaml(r.force_offset_N) << "\n"
      << "torque_offset_Nm: " << vec_yaml(r.torque_offset_Nm) << "\n"
      << "mass_std_kg: " << r.mass_std_kg << "\n"
      << "com_std_m: " << vec_yaml(r.com_std_m) << "\n"
      << "force_offset_std_N: " << vec_yaml(r.force_offset_std_N) << "\n"
      << "torque_offset_std_Nm: " << vec_yaml(r.torque_offset_std_Nm) << "\n"
      << "residual_rms_N: " << r.residual_rms_N << "\n"
      << "residual_rms_Nm: " << r.residual_rms_Nm << "\n"
      << "rank: " << r.rank << "\n"
      << "condition_number: " << r.condition_number << "\n"
      << "poses: " << r.poses << "\n"
      << "offset_mass_equivalent_kg: " << r.offset_mass_equivalent_kg << "\n"
      << "source: " << quoted(r.source) << "\n";
  write_atomic(path, out.str());
}

void write_calibration_json(const std::filesystem::path& path, const CalibrationRecord& r) {
  nlohmann::json j;
  j["sensor_frame"] = r.sensor_frame;
  j["mass_kg"] = r.mass_kg;
  j["com_m"] = vec_json(r.com_m);
  j["force_offset_N"] = vec_json(r.force_offset_N);
  j["torque_offset_Nm"] = vec_json(r.torque_offset_Nm);
  j["mass_std_kg"] = r.mass_std_kg;
  j["com_std_m"] = vec_json(r.com_std_m);
  j["force_offset_std_N"] = vec_json(r.force_offset_std_N);
  j["torque_offset_std_Nm"] = vec_json(r.torque_offset_std_Nm);
  j["residual_rms_N"] = r.residual_rms_N;
  j["residual_rms_Nm"] = r.residual_rms_Nm;
  j["rank"] = r.rank;
  j["condition_number"] = r.condition_number;
  j["poses"] = r.poses;
  j["offset_mass_equivalent_kg"] = r.offset_mass_equivalent_kg;
  j["source"] = r.source;
  j["hfpc"] = hfpc_version_json();
  write_atomic(path, j.dump(2) + "\n");
}

void write_calibration_files(const std::filesystem::path& dir, const CalibrationRecord& record) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw CalibrationFileError(dir.string() + ": cannot create the directory: " + ec.message());
  write_calibration_json(dir / "calibration.json", record);
  write_calibration_yaml(dir / "calibration.yaml", record);
}

CalibrationRecord read_calibration_yaml(const std::filesystem::path& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path.string());
  } catch (const YAML::BadFile&) {
    throw CalibrationFileError(path.string() + ": cannot open the calibration file");
  } catch (const YAML::Exception& e) {
    throw CalibrationFileError(path.string() + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap()) throw CalibrationFileError(path.string() + ": expected a YAML mapping of calibration keys");
  CalibrationRecord r;
  if (root["sensor_frame"]) {
    if (!root["sensor_frame"].IsScalar()) fail(path, "sensor_frame", "expected a frame name");
    r.sensor_frame = root["sensor_frame"].Scalar();
  }
  r.mass_kg = read_double(root, path, "mass_kg", 0.0, 20.0, true);
  if (!(r.mass_kg > 0.0)) fail(path, "mass_kg", "must be positive");
  r.com_m = read_vec3(root, path, "com_m", 1.0, true);
  r.force_offset_N = read_vec3(root, path, "force_offset_N", 1000.0, true);
  r.torque_offset_Nm = read_vec3(root, path, "torque_offset_Nm", 100.0, true);
  r.mass_std_kg = read_double(root, path, "mass_std_kg", 0.0, 20.0, false);
  r.com_std_m = read_vec3(root, path, "com_std_m", 1.0, false);
  r.force_offset_std_N = read_vec3(root, path, "force_offset_std_N", 1000.0, false);
  r.torque_offset_std_Nm = read_vec3(root, path, "torque_offset_std_Nm", 100.0, false);
  r.residual_rms_N = read_double(root, path, "residual_rms_N", 0.0, 1000.0, false);
  r.residual_rms_Nm = read_double(root, path, "residual_rms_Nm", 0.0, 100.0, false);
  r.rank = read_int(root, path, "rank", 0, 10, false);
  r.condition_number = read_double(root, path, "condition_number", 0.0, 1.0e300, false);
  r.poses = read_int(root, path, "poses", 0, 1000000, false);
  r.offset_mass_equivalent_kg = read_double(root, path, "offset_mass_equivalent_kg", 0.0, 1000.0, false);
  if (root["source"] && root["source"].IsScalar()) r.source = root["source"].Scalar();
  return r;
}

}  // namespace hfpc::io
