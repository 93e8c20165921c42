#!/usr/bin/env bash
# Configures, builds and runs the whole test suite for every target the board
# engine must agree on: host (release), host-asan (ASan + UBSan), aarch64 and
# armhf (cross-built, run under qemu-user). Stops at the first failure.
#
#   bash toolchains/run-tests.sh                 # all four
#   bash toolchains/run-tests.sh host armhf      # a subset
set -euo pipefail
cd "$(dirname "$0")/.."

presets=("$@")
[ ${#presets[@]} -gt 0 ] || presets=(host host-asan aarch64 armhf)
jobs=${HPE_JOBS:-$(nproc)}

summary=()
for p in "${presets[@]}"; do
  start=$(date +%s)
  echo "==== [$p] configure"
  cmake --preset "$p" >"build-$p.configure.log" 2>&1 || { cat "build-$p.configure.log"; exit 1; }
  rm -f "build-$p.configure.log"
  echo "==== [$p] build"
  cmake --build --preset "$p" -j "$jobs"
  echo "==== [$p] test"
  ctest --preset "$p" -j "$jobs"
  summary+=("$p: passed in $(( $(date +%s) - start )) s")
done
echo "==== summary"
printf '  %s\n' "${summary[@]}"
