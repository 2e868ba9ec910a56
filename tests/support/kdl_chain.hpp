// SPDX-License-Identifier: Apache-2.0
#pragma once
// A robot description as a KDL 1.5 chain, read from its URDF with urdfdom independently of model::RobotModel's
// own parser: the second library the tests and the benchmarks check this library's kinematics and dynamics
// against. Never part of the libraries under src/ (no KDL there).
#include <filesystem>
#include <string>

#include <kdl/chain.hpp>

namespace hfpc::test {

/// The chain from base_link to tip_link: one segment per link on the path, named after the link (fixed joints as
/// fixed segments), each link's inertia in its own frame, and the links fixed off the path (none of which may
/// move) merged into the inertia of the path link they hang from. Throws std::runtime_error on a URDF that is
/// not such a chain.
KDL::Chain kdl_chain_from_urdf(const std::filesystem::path& urdf_path, const std::string& base_link = "base_link",
                               const std::string& tip_link = "palm");

/// The same from a URDF document in memory (source_name names it in errors).
KDL::Chain kdl_chain_from_urdf_string(const std::string& urdf_xml, const std::string& source_name,
                                      const std::string& base_link = "base_link", const std::string& tip_link = "palm");

/// The LWR4+ of the source tree as a chain, built once per process.
const KDL::Chain& lwr_kdl_chain();

}  // namespace hfpc::test
