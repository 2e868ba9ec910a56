#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# scripts/check_sizes on a made-up tree: it passes files and functions within the limits and a declared table,
# and fails naming exactly the 401-line file and the 81-line functions (one-line and wrapped signatures).
set -euo pipefail
checker="$1"
tree=$(mktemp -d)
trap 'rm -rf "$tree"' EXIT
mkdir -p "$tree/src/model" "$tree/src/app"

function_of() {  # NAME BODY_LINES: a definition of BODY_LINES + 2 lines
  echo "int $1(int x) {"
  for ((i = 0; i < $2; ++i)); do echo "  x += $i;"; done
  echo "}"
}
{
  echo "namespace hfpc {"
  function_of short 78
  echo "int wrapped(int x,"
  echo "            int y) {"
  for ((i = 0; i < 77; ++i)); do echo "  x += y;"; done
  echo "}"
  echo "}  // namespace hfpc"
} >"$tree/src/model/ok.cpp"
{
  echo "// The keys' declarations; a table, exempt from the function length rule."
  function_of table 200
} >"$tree/src/app/table.cpp"

status=0
output=$("$checker" "$tree" 2>&1) || status=$?
fail() { echo "test_check_sizes: $1"; echo "$output"; exit 1; }
((status == 0)) || fail "the clean tree failed"

function_of long 79 >"$tree/src/model/long.cpp"
{
  echo "int wrapped_long(int x,"
  echo "                 int y) {"
  for ((i = 0; i < 80; ++i)); do echo "  x += y;"; done
  echo "}"
} >"$tree/src/model/wrapped.cpp"
for ((i = 0; i < 401; ++i)); do echo "// line $i"; done >"$tree/src/app/big.hpp"
status=0
output=$("$checker" "$tree" 2>&1) || status=$?
((status == 1)) || fail "expected exit 1, got $status"
grep -q "^src/model/long.cpp:1: function of 81 lines" <<<"$output" || fail "long() was not reported"
grep -q "^src/model/wrapped.cpp:1: function of 83 lines" <<<"$output" || fail "wrapped_long() was not reported"
grep -q "^src/app/big.hpp: 401 lines" <<<"$output" || fail "big.hpp was not reported"
grep -q "check_sizes: 3 file(s) or function(s)" <<<"$output" || fail "expected exactly 3 offenders"
echo "test_check_sizes: ok"
