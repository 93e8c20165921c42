#!/usr/bin/env bash
# hpe bench board on this cross build: the instruction counts attributed to
# frames and stages are
#   - for the engine, the same in two runs (the point of counting
#     instructions; the loop around it, dataset reading and the clock's
#     system calls included, moves by some tens of instructions);
#   - consistent: each frame's engine count is the sum of its five stages, the
#     searching frames without a skin model run the detector, the frames
#     with one (searching) do not;
#   - the same total as the independent counting plugin of ../shared/tools
#     (qemu_insn_count.c, built here), both loaded in one run, where that
#     is present;
#   - attributed to functions (--functions, in the first run only) exactly:
#     the functions' engine instructions add up to the frames' engine counts,
#     which are the same as in the run without it.
# Usage: board_bench_test.sh ARCH BOARD_BUILD_DIR SOURCE_DIR QEMU SYSROOT
# Exit 77 (ctest: skipped) without the host build.
set -euo pipefail
arch=$1 board=$2 src=$3 qemu=$4 sysroot=$5
host=$src/build/host
if [ ! -x "$host/bin/hpe-bench-board" ] || [ ! -f "$host/lib/hpe-insn-marks.so" ] || [ ! -f "$host/demo/frames.csv" ]; then
  echo "SKIP: no host build with hpe-bench-board and its demo at $host (cmake --workflow --preset host first)"
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

run() {
  local name=$1
  shift
  "$host/bin/hpe" bench board --board-build "$board" --arch "$arch" --set "$host/demo" --frames 10 \
    --work "$work/w$name" --csv "$work/$name.csv" "$@" >"$work/$name.out" 2>&1 ||
    { cat "$work/$name.out"; fail "hpe bench board failed"; }
}
run one --functions 5
run two
cat "$work/one.out"
cmp <(cut -d, -f1-9 "$work/one.csv") <(cut -d, -f1-9 "$work/two.csv") ||
  fail "two runs counted different instructions in the engine"
[ "$(wc -l <"$work/one.csv")" -eq 11 ] || fail "not 10 frames in $(cat "$work/one.csv")"
grep -q "^  no_person  *8 " "$work/one.out" || fail "no row for the 8 frames without a person"
awk -F, 'NR > 1 {
  if ($9 != $4 + $5 + $6 + $7 + $8) { print "frame " $2 ": engine " $9 " is not the sum of its stages"; bad = 1 }
  if ($4 <= 0 || $5 <= 0 || $9 <= 0) { print "frame " $2 ": no rectify/stereo count"; bad = 1 }
  if ($3 == "no_person" && $6 <= 0) { print "frame " $2 ": searching without a model, no detector"; bad = 1 }
  if ($3 == "searching" && $6 != 0) { print "frame " $2 ": a skin model, yet the detector counted"; bad = 1 }
  if ($10 != "" && $10 < $9) { print "frame " $2 ": the loop counted less than its engine"; bad = 1 }
} END { exit bad }' "$work/one.csv" || fail "inconsistent counts"
funcs="$work/wone/demo-$arch.functions"
[ -s "$funcs" ] || fail "no per-function counts in $funcs"
grep -q "functions with the most engine instructions" "$work/one.out" || fail "no function table printed"
by_function=$(awk '{ t += $1 } END { printf "%.0f", t }' "$funcs")
by_frame=$(awk -F, 'NR > 1 { t += $9 } END { printf "%.0f", t }' "$work/one.csv")
[ "$by_function" = "$by_frame" ] || fail "the functions add up to $by_function engine instructions, the frames to $by_frame"
echo "functions: $by_function engine instructions, the same as the frames' sum"

shared_plugin=$src/../shared/tools/qemu_insn_count.c
if [ -f "$shared_plugin" ]; then
  cc -shared -fPIC -O2 -fvisibility=hidden -o "$work/oracle.so" "$shared_plugin"
  # Both plugins in one run: the same instructions seen by both.
  HPE_INSN_MARKS=1 "$qemu" -plugin "$work/oracle.so" -plugin "$host/lib/hpe-insn-marks.so,out=$work/both.marks" \
    -d plugin -L "$sysroot" "$board/bin/hpe" run --source "$host/demo" --frames 10 --quiet -o "$work/oracle.csv" \
    2>"$work/oracle.log"
  theirs=$(sed -n "s/^guest_insns=//p" "$work/oracle.log")
  ours=$(sed -n 's/^end //p' "$work/both.marks")
  [ -n "$theirs" ] && [ "$theirs" = "$ours" ] || fail "the independent counter says $theirs instructions, ours $ours"
  echo "total $ours instructions, the same as ../shared/tools/qemu_insn_count.c"
else
  echo "no $shared_plugin: the total is not compared with the independent counter"
fi
echo PASS
