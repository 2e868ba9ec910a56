#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# scripts/check_arm_names on a made-up tree: a link name in src/ must be reported, the hand frames' header not.
set -euo pipefail
checker="$1"
tree=$(mktemp -d)
trap 'rm -rf "$tree"' EXIT
mkdir -p "$tree/src/model" "$tree/src/control" "$tree/arms"
echo 'inline constexpr const char* kDefaultContactFrame = "palm";' > "$tree/src/model/hand_frames.hpp"
"$checker" "$tree" > /dev/null
echo 'const char* elbow = "link_4";' > "$tree/src/control/elbow.cpp"
if "$checker" "$tree" > "$tree/out.txt"; then
  echo "check_arm_names missed src/control/elbow.cpp"; exit 1
fi
grep -q 'src/control/elbow.cpp' "$tree/out.txt"
rm "$tree/src/control/elbow.cpp"
mkdir -p "$tree/src/sensing" "$tree/src/sim"
echo '  grid.home_q_rad << 0.0, 0.0, 0.0, 0.9, 0.0, -0.9, 0.0;' > "$tree/src/sensing/home.cpp"
if "$checker" "$tree" > "$tree/out.txt"; then
  echo "check_arm_names missed the joint pose in src/sensing/home.cpp"; exit 1
fi
grep -q 'src/sensing/home.cpp' "$tree/out.txt"
rm "$tree/src/sensing/home.cpp"
echo '  std::array<int, 7> steps = {0, 0, 0, 4, 4, 6, 4};' > "$tree/src/sensing/steps.cpp"
if "$checker" "$tree" > /dev/null; then
  echo "check_arm_names missed the braced list in src/sensing/steps.cpp"; exit 1
fi
rm "$tree/src/sensing/steps.cpp"
echo '  JointVector joint_coulomb_Nm = (JointVector() << 0.5, 0.5, 0.4, 0.4, 0.3, 0.2, 0.2).finished();' \
  > "$tree/src/sim/world_config.hpp"
"$checker" "$tree" > /dev/null
echo "check_arm_names reports a link or a joint pose named in src/, not the plant's defaults"
