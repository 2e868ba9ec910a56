// SPDX-License-Identifier: Apache-2.0
#include "sensing/identification.hpp"

#include <Eigen/QR>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <sstream>

namespace hfpc::sensing {
namespace {

constexpr int kMinDistinctDirections = 3;  // report section 4.3: H_n has full column rank for n >= 3

std::string refusal(const std::string& why, int distinct, int poses) {
  std::ostringstream out;
  out << "payload identification: " << why << " (" << poses << " poses, " << distinct
      << " distinct orientations of gravity in the sensor frame)";
  if (distinct < kMinDistinctDirections) {
    out << "; the 10 parameters need at least " << kMinDistinctDirections << " distinct orientations: add at least "
        << (kMinDistinctDirections - distinct)
        << " more pose(s) with a different orientation of the sensor w.r.t. gravity";
  } else {
    out << "; add poses whose gravity directions in the sensor frame are spread further apart (tilt the hand"
           " in different directions, including upside down)";
  }
  return out.str();
}

}  // namespace

int count_distinct_directions(const std::vector<PoseSample>& samples, double angle_rad) {
  std::vector<Vector3> directions;
  const double cos_limit = std::cos(angle_rad);
  for (const PoseSample& sample : samples) {
    const double norm = sample.gravity_s.norm();
    if (!(norm > 0.0)) continue;
    const Vector3 direction = sample.gravity_s / norm;
    bool known = false;
    for (const Vector3& d : directions) {
      if (d.dot(direction) > cos_limit) {
        known = true;
        break;
      }
    }
    if (!known) directions.push_back(direction);
  }
  return static_cast<int>(directions.size());
}

namespace {

/// Every sample finite, with a gravity vector of about 1 g (IdentificationError naming the pose otherwise).
void check_samples(const std::vector<PoseSample>& samples) {
  const int n = static_cast<int>(samples.size());
  for (int i = 0; i < n; ++i) {
    const PoseSample& s = samples[static_cast<std::size_t>(i)];
    if (!s.gravity_s.allFinite() || !s.ft_raw_s.allFinite()) {
      throw IdentificationError("payload identification: pose " + std::to_string(i) +
                                " has a non-finite gravity vector or wrench");
    }
    if (s.gravity_s.norm() < 1.0) {
      throw IdentificationError("payload identification: pose " + std::to_string(i) +
                                " has |g_s| = " + std::to_string(s.gravity_s.norm()) + " m/s^2; expected about 9.81");
    }
  }
}

/// The residual RMS per axis group and the parameters' standard deviations (report section 4.3).
void estimate_uncertainty(const Eigen::MatrixXd& H, const Eigen::VectorXd& y, int n, IdentificationResult& result) {
  // Residuals per sensor axis: the noise differs between axes (Mini45: fz noisier than fx, fy), so the
  // parameter covariance is the least-squares sandwich (H'H)^-1 H' Sigma H (H'H)^-1 with Sigma the per-axis
  // residual variances.
  const Eigen::VectorXd residual = y - H * result.theta;
  Vector6 axis_sq = Vector6::Zero();
  for (int i = 0; i < n; ++i) axis_sq += residual.segment<6>(6 * i).cwiseAbs2();
  result.residual_rms_N = std::sqrt(axis_sq.head<3>().sum() / (3.0 * n));
  result.residual_rms_Nm = std::sqrt(axis_sq.tail<3>().sum() / (3.0 * n));

  // Each axis' rows carry 10/6 of the fitted parameters on average.
  const double dof_per_axis = n - kNumPayloadParameters / 6.0;
  const Vector6 axis_var = axis_sq / dof_per_axis;
  const Eigen::MatrixXd pseudo_inverse = (H.transpose() * H).inverse() * H.transpose();
  for (int k = 0; k < kNumPayloadParameters; ++k) {
    double var = 0.0;
    for (int r = 0; r < 6 * n; ++r) var += pseudo_inverse(k, r) * pseudo_inverse(k, r) * axis_var(r % 6);
    result.theta_std(k) = std::sqrt(var);
  }
  const double m = result.params.mass_kg;
  result.mass_std_kg = result.theta_std(0);
  for (int a = 0; a < 3; ++a) {
    const double c = result.params.com_m(a);
    result.com_std_m(a) =
        std::sqrt(result.theta_std(1 + a) * result.theta_std(1 + a) + c * c * result.mass_std_kg * result.mass_std_kg) /
        m;
  }
  result.force_offset_std_N = result.theta_std.segment<3>(4);
  result.torque_offset_std_Nm = result.theta_std.segment<3>(7);
}

}  // namespace

IdentificationResult identify_payload(const std::vector<PoseSample>& samples, const IdentificationOptions& options) {
  check_samples(samples);
  const int n = static_cast<int>(samples.size());
  const int distinct = count_distinct_directions(samples, options.distinct_direction_angle_rad);
  if (distinct < kMinDistinctDirections) {
    throw IdentificationError(refusal("the pose set cannot identify the parameters", distinct, n));
  }

  // Stacked regressor H_n and measurements (report section 4.3).
  Eigen::MatrixXd H(6 * n, kNumPayloadParameters);
  Eigen::VectorXd y(6 * n);
  for (int i = 0; i < n; ++i) {
    const PoseSample& s = samples[static_cast<std::size_t>(i)];
    H.block<6, kNumPayloadParameters>(6 * i, 0) = payload_regressor(s.gravity_s);
    y.segment<6>(6 * i) = s.ft_raw_s;
  }

  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(H);
  const Eigen::VectorXd& sv = svd.singularValues();
  IdentificationResult result;
  result.poses = n;
  result.distinct_directions = distinct;
  result.rank = 0;
  for (Eigen::Index k = 0; k < sv.size(); ++k) {
    if (sv(k) > options.rank_threshold * sv(0)) ++result.rank;
  }
  result.condition_number =
      sv(sv.size() - 1) > 0.0 ? sv(0) / sv(sv.size() - 1) : std::numeric_limits<double>::infinity();
  if (result.rank < kNumPayloadParameters) {
    throw IdentificationError(refusal("H_n has rank " + std::to_string(result.rank) + " < 10", distinct, n));
  }
  if (result.condition_number > options.max_condition_number) {
    std::ostringstream why;
    why << "H_n is ill-conditioned, condition number " << result.condition_number << " > "
        << options.max_condition_number;
    throw IdentificationError(refusal(why.str(), distinct, n));
  }

  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(H);
  result.theta = qr.solve(y);
  result.params = PayloadParameters::from_theta(result.theta);

  estimate_uncertainty(H, y, n, result);
  const double mean_gravity_norm = [&] {
    double sum = 0.0;
    for (const PoseSample& s : samples) sum += s.gravity_s.norm();
    return sum / n;
  }();
  result.offset_mass_equivalent_kg = offset_mass_equivalent_kg(result.params.force_offset_N, mean_gravity_norm);
  return result;
}

}  // namespace hfpc::sensing
