// SPDX-License-Identifier: Apache-2.0
#include "model/collision_geometry.hpp"

#include <algorithm>
#include <cmath>

namespace hfpc::model {

double point_box_distance_m(const Vector3& p_m, const AlignedBox& box) {
  const Vector3 outside = (box.min_m - p_m).cwiseMax(p_m - box.max_m).cwiseMax(0.0);
  return outside.norm();
}

double segment_box_distance_m(const Vector3& a_m, const Vector3& b_m, const AlignedBox& box) {
  // f(t) = dist(a + t (b - a), box) is convex (distance to a convex set along a line): golden-section search.
  const auto f = [&](double t) { return point_box_distance_m(a_m + t * (b_m - a_m), box); };
  constexpr double kInvPhi = 0.6180339887498949;
  constexpr int kIterations = 48;  // 0.618^48 = 1e-10 of the segment length
  double lo = 0.0, hi = 1.0;
  double t1 = hi - kInvPhi * (hi - lo), t2 = lo + kInvPhi * (hi - lo);
  double f1 = f(t1), f2 = f(t2);
  for (int i = 0; i < kIterations; ++i) {
    if (f1 <= f2) {
      hi = t2;
      t2 = t1;
      f2 = f1;
      t1 = hi - kInvPhi * (hi - lo);
      f1 = f(t1);
    } else {
      lo = t1;
      t1 = t2;
      f1 = f2;
      t2 = lo + kInvPhi * (hi - lo);
      f2 = f(t2);
    }
  }
  return std::min({f(0.0), f(1.0), f1, f2});
}

}  // namespace hfpc::model
