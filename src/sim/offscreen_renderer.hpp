// SPDX-License-Identifier: Apache-2.0
#pragma once
// Headless rendering of a MuJoCo scene through an OSMesa context, from a named camera or from a free camera that
// looks at a point (e.g. the hand), optionally with the contact forces as arrows (mjVIS_CONTACTFORCE) and text
// overlays (mjr_overlay); and PNG output (libpng). Configuration-time tool (allocates); not for the control loop.
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

struct mjModel_;
struct mjData_;

namespace hfpc::sim {

struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< row-major, top row first, 3 bytes per pixel
};

/// MuJoCo's free camera (mjCAMERA_FREE): at distance_m from lookat_m (world frame), turned azimuth_deg about the
/// world z axis and elevation_deg above the horizontal (negative: looking down).
struct LookAtCamera {
  std::array<double, 3> lookat_m{0.0, 0.0, 0.0};
  double distance_m = 1.0;
  double azimuth_deg = 90.0;
  double elevation_deg = -20.0;
};

/// Two columns of text in one corner of the frame (mjr_overlay: titles left, values right).
struct OverlayText {
  enum class Corner { top_left, top_right, bottom_left, bottom_right };
  Corner corner = Corner::top_left;
  std::string titles;  ///< lines separated by '\n'
  std::string values;  ///< as many lines as titles
};

struct RenderOptions {
  bool contact_forces = false;  ///< arrows of the contact forces (mjVIS_CONTACTFORCE)
  std::vector<OverlayText> overlays;
};

class OffscreenRenderer {
 public:
  /// Throws std::runtime_error when no GL context can be made or the size exceeds the model's offscreen buffer.
  /// The renderer keeps its own copy of the model, whose force arrows it scales to force_arrow_m_per_N.
  OffscreenRenderer(const mjModel_* model, int width, int height, double force_arrow_m_per_N = 0.08);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  /// Render the present state of `data` from the camera `camera_name` (std::runtime_error if unknown).
  RgbImage render(mjData_* data, const std::string& camera_name);
  /// Render the present state of `data` (of the model given at construction; only read) from a free camera into
  /// image, reusing its buffer.
  void render(mjData_* data, const LookAtCamera& camera, const RenderOptions& options, RgbImage& image);

 private:
  void draw_and_read(mjData_* data, const RenderOptions& options, RgbImage& image);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Write an 8-bit RGB PNG; throws std::runtime_error naming the file.
void write_png(const std::filesystem::path& path, const RgbImage& image);

}  // namespace hfpc::sim
