#!/usr/bin/env bash
# Configures, builds and runs the whole test suite for every target the board
# engine must agree on: host (release), host-asan (ASan + UBSan), aarch64 and
# armhf (cross-built, run under qemu-user), then the libFuzzer targets (fuzz:
# clang, ASan + UBSan, HPE_FUZZ_RUNS executions each, default 10^6, or at most
# HPE_FUZZ_SECONDS seconds each, default 8 (the CI's time budget; the runs
# made are printed), from the seeds in tests/fuzz/corpus/). Stops at the first
# failure. The fuzzers start from seed 1, so a run repeats; long fuzzing from a
# random seed: HPE_FUZZ_SEED=0 HPE_FUZZ_RUNS=100000000 HPE_FUZZ_SECONDS=3600.
#
#   bash toolchains/run-tests.sh                 # all five
#   bash toolchains/run-tests.sh host armhf      # a subset
set -euo pipefail
cd "$(dirname "$0")/.."

presets=("$@")
[ ${#presets[@]} -gt 0 ] || presets=(host host-asan aarch64 armhf fuzz)
jobs=${HPE_JOBS:-$(nproc)}

# The whole run needs about 1.7 GB at its peak (builds, the demo, one rendered
# set at a time: the tests remove a set that passed). Say so before a full disk
# turns into failing tests.
free_kb=$(df -Pk . | awk 'NR == 2 { print $4 }')
if [ -n "$free_kb" ] && [ "$free_kb" -lt 4000000 ]; then
  echo "warning: only $((free_kb / 1024)) MB free under $PWD; the tests need about 2 GB" >&2
fi

summary=()
all_passed=0
all_failed=0
all_skipped=0
for p in "${presets[@]}"; do
  start=$(date +%s)
  echo "==== [$p] configure"
  # armhf is built as the firmware variant (the cascade and a calibration
  # compiled in, HPE_EMBED_ASSETS): the whole suite runs on it too.
  extra=()
  [ "$p" = armhf ] && extra=(-DHPE_EMBED_ASSETS=ON)
  cmake --preset "$p" "${extra[@]}" >"build-$p.configure.log" 2>&1 || { cat "build-$p.configure.log"; exit 1; }
  rm -f "build-$p.configure.log"
  if [ "$p" = fuzz ]; then
    targets=$(sed -n 's/^hpe_fuzz_target(\([a-z0-9_]*\).*/\1/p' tests/fuzz/CMakeLists.txt)
    echo "==== [$p] build: $(echo $targets)"
    # shellcheck disable=SC2086
    cmake --build --preset fuzz -j "$jobs" --target $targets
    for t in $targets; do
      echo "==== [$p] $t: ${HPE_FUZZ_RUNS:-1000000} runs or ${HPE_FUZZ_SECONDS:-8} s"
      work=$(mktemp -d)
      [ -d "tests/fuzz/corpus/$t" ] && cp -r "tests/fuzz/corpus/$t/." "$work/"
      rc=0
      "build/fuzz/tests/$t" -runs="${HPE_FUZZ_RUNS:-1000000}" -max_total_time="${HPE_FUZZ_SECONDS:-8}" \
        -max_len=4096 -print_final_stats=1 -seed="${HPE_FUZZ_SEED:-1}" \
        -artifact_prefix="build/fuzz/$t-" "$work" >"build/fuzz/$t.log" 2>&1 || rc=$?
      grep -E "^(Done|stat::number_of_executed_units|==[0-9]+==ERROR|SUMMARY)" "build/fuzz/$t.log" || true
      rm -rf "$work"
      [ "$rc" -eq 0 ] || { tail -40 "build/fuzz/$t.log"; echo "fuzz target $t failed (artifact under build/fuzz/)"; exit 1; }
    done
    summary+=("$p: $(echo $targets | wc -w) targets x ${HPE_FUZZ_RUNS:-1000000} runs (or ${HPE_FUZZ_SECONDS:-8} s each) clean in $(( $(date +%s) - start )) s")
    continue
  fi
  echo "==== [$p] build"
  cmake --build --preset "$p" -j "$jobs"
  echo "==== [$p] test"
  ctest --preset "$p" -j "$jobs" 2>&1 | tee "build/$p/ctest.log"
  line=$(grep -E "tests passed, [0-9]+ tests failed out of [0-9]+" "build/$p/ctest.log" | tail -1)
  total=$(sed -E 's/.*out of ([0-9]+).*/\1/' <<<"$line")
  failed=$(sed -E 's/.* ([0-9]+) tests failed.*/\1/' <<<"$line")
  skipped=$(grep -c "\*\*\*Skipped" "build/$p/ctest.log" || true)
  all_passed=$((all_passed + total - failed - skipped))
  all_failed=$((all_failed + failed))
  all_skipped=$((all_skipped + skipped))
  summary+=("$p: passed in $(( $(date +%s) - start )) s")
done
echo "==== summary"
printf '  %s\n' "${summary[@]}"
echo "total: $all_passed passed, $all_failed failed, $all_skipped skipped"
