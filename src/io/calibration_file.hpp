// SPDX-License-Identifier: Apache-2.0
#pragma once
// The F/T payload calibration on disk: `calibration.yaml` (what scenarios load) and `calibration.json` (the
// same numbers for scripts), both written atomically (temporary file + rename). Plain data: the sensing
// layer's IdentificationResult maps onto CalibrationRecord field by field.
#include <filesystem>
#include <stdexcept>
#include <string>

#include "model/hand_frames.hpp"
#include "model/types.hpp"

namespace hfpc::io {

/// Bad or unreadable calibration file: the message names the file and the key.
class CalibrationFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CalibrationRecord {
  std::string sensor_frame = model::kDefaultSensorFrame;
  double mass_kg = 0.0;
  Vector3 com_m = Vector3::Zero();             ///< c, from S to the CoM, in {s}
  Vector3 force_offset_N = Vector3::Zero();    ///< f_off (the report's -m g0), {s}
  Vector3 torque_offset_Nm = Vector3::Zero();  ///< tau_off (the report's g0~ m c), {s}
  double mass_std_kg = 0.0;
  Vector3 com_std_m = Vector3::Zero();
  Vector3 force_offset_std_N = Vector3::Zero();
  Vector3 torque_offset_std_Nm = Vector3::Zero();
  double residual_rms_N = 0.0;
  double residual_rms_Nm = 0.0;
  int rank = 0;
  double condition_number = 0.0;
  int poses = 0;
  double offset_mass_equivalent_kg = 0.0;  ///< ||f_off|| / 9.81, the report's check against mass_kg
  std::string source;                      ///< what produced it (e.g. "simulation seed 1", a CSV file name)
};

/// Writes dir/calibration.json, then dir/calibration.yaml (creates dir), each atomically: the YAML, the file that is
/// read back, exists only when both are complete. Throws CalibrationFileError.
void write_calibration_files(const std::filesystem::path& dir, const CalibrationRecord& record);
void write_calibration_yaml(const std::filesystem::path& path, const CalibrationRecord& record);
void write_calibration_json(const std::filesystem::path& path, const CalibrationRecord& record);

/// Reads calibration.yaml with typed, bounded checks (mass in (0, 20] kg, |c| <= 1 m, |offsets| <= 1000 N /
/// 100 Nm, finite numbers, rank 0..10, poses >= 0). Missing optional statistics default to zero.
CalibrationRecord read_calibration_yaml(const std::filesystem::path& path);

}  // namespace hfpc::io
