// SPDX-License-Identifier: Apache-2.0
#pragma once
// Collision capsules of an arm, its F/T sensor and the hand (issue 17): the one description both the simulator
// (src/sim/mjcf_builder.cpp: MuJoCo geoms) and the supervisor (src/task/supervisor.cpp: its own clearance from the
// controller's model) use, and the distances the supervisor needs. Allocation-free. Each arm file (arms/*.yaml)
// gives its capsules and their sources.
#include <array>
#include <string>

#include "model/types.hpp"

namespace hfpc::model {

/// What a capsule is to the clearance checks.
enum class CapsuleRole {
  /// Links 1-5, the wrist, the flange and the F/T sensor: the simulator measures their clearance to the table,
  /// the objects and the button housing (issue 17: >= 3 cm in the scenarios, no contact), and the supervisor
  /// keeps them supervisor.link_clearance_min_m clear of the believed table. The wedge palm (the hand part of
  /// each URDF) lifts the wrist side off the pressed surface.
  arm,
  /// The hand body: it carries the pad and is the tool, like the pad and the fingers (both excluded by the
  /// issue); >= 13 mm behind the palm's plane by construction, so it collides but is not measured.
  hand,
};

/// A capsule fixed to a URDF link: the segment a-b in that link's frame, swept by a sphere of radius_m.
struct LinkCapsule {
  std::string name;  ///< geom name, also the name the supervisor and the summary report
  std::string link;  ///< the URDF link whose frame a and b are given in
  Vector3 a_link_m = Vector3::Zero();
  Vector3 b_link_m = Vector3::Zero();
  double radius_m = 0.0;
  CapsuleRole role = CapsuleRole::arm;
  /// Measured by the simulator's ground truth and checked by the supervisor (every capsule but the hand).
  bool measured() const { return role == CapsuleRole::arm && !link.empty(); }
  bool present() const { return !link.empty(); }
};

inline constexpr int kNumLinkCapsules = 9;

/// An arm's capsules in chain order (links 1-5, the wrist, the flange, the F/T sensor, the hand: arms/*.yaml). A
/// capsule with an empty link is absent (the default: a world or supervisor without an arm file has none).
using LinkCapsules = std::array<LinkCapsule, kNumLinkCapsules>;

/// An axis-aligned box given by its lower and upper corners.
struct AlignedBox {
  Vector3 min_m;
  Vector3 max_m;
};

/// Euclidean distance from point p to the box (0 inside).
double point_box_distance_m(const Vector3& p_m, const AlignedBox& box);
/// Distance from the segment a-b to the box (0 when they intersect): the minimum over the segment of the
/// point-box distance, a convex function of the segment parameter, found by golden-section search to well below
/// a micrometre for segments up to a metre long.
double segment_box_distance_m(const Vector3& a_m, const Vector3& b_m, const AlignedBox& box);
/// Capsule surface to box: segment_box_distance_m - radius (negative: penetration, down to -radius).
inline double capsule_box_clearance_m(const Vector3& a_m, const Vector3& b_m, double radius_m, const AlignedBox& box) {
  return segment_box_distance_m(a_m, b_m, box) - radius_m;
}

}  // namespace hfpc::model
