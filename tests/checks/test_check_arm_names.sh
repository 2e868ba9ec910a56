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
echo "check_arm_names reports a link named in src/"
