// SPDX-License-Identifier: Apache-2.0
#pragma once
// The two frames hfpc's hand assembly (the ATI Mini45 on its adapter, the soft hand) adds to every arm's URDF: the
// sensor centre S and the palm centre E (report section 1.3). An arm file may name others (frames.sensor,
// frames.contact); these names are only the defaults of the library's configurations, and the one place in src/
// that spells them.
namespace hfpc::model {

inline constexpr const char* kDefaultSensorFrame = "ft_sensor";  ///< S
inline constexpr const char* kDefaultContactFrame = "palm";      ///< E

}  // namespace hfpc::model
