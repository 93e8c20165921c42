#!/bin/bash
# Issue 13's bad-input campaign, kept as a test: every case must end with the
# expected exit status (1 failure, 2 bad usage) and a message naming the
# problem, never by a signal (std::terminate is 134) or a hang (60 s each),
# and a failing command must leave its outputs as they were.
# (LIMIT=S before expect: a longer bound for a case that renders.)
#   bash bad_inputs.sh HPE DEMO_DIR
set -u
HPE=$1
DEMO=$2
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
fails=0
cases=0

# expect STATUS "MESSAGE PART" -- COMMAND...
expect() {
  local want=$1 part=$2
  shift 3
  cases=$((cases + 1))
  local err rc
  err=$(timeout "${LIMIT:-60}" "$@" 2>&1 >/dev/null)
  rc=$?
  if [ "$rc" -ne "$want" ] || [[ "$err" != *"$part"* ]]; then
    echo "FAIL: $* -> exit $rc (want $want), message: ${err:0:300} (want '$part')"
    fails=$((fails + 1))
  fi
}
check() {  # check "WHAT" CONDITION...
  local what=$1
  shift
  cases=$((cases + 1))
  if ! "$@"; then
    echo "FAIL: $what"
    fails=$((fails + 1))
  fi
}

L=$DEMO/left/000012.pgm
R=$DEMO/right/000012.pgm
INI=$DEMO/calib.ini
mkdir -p "$W/dir" "$W/out"

# Inputs that are not regular files, or too large.
expect 1 "is a directory" -- "$HPE" stereo "$W/dir" "$W/dir" -o "$W/out/x.pfm"
expect 1 "is a directory" -- "$HPE" blob info "$W/dir"
expect 1 "is a directory" -- "$HPE" detect "$W/dir"
expect 1 "is a directory" -- "$HPE" cascade "$W/dir" -o "$W/out/c.blob"
expect 1 "is a directory" -- "$HPE" calib "$W/dir" -o "$W/out/c.blob"
expect 1 "is a directory" -- "$HPE" run --source "$DEMO" --calib "$W/dir" --frames 1 --quiet
expect 1 "is a directory" -- "$HPE" run --source "$DEMO" --cascade "$W/dir" --frames 1 --quiet
expect 1 "not a regular file" -- "$HPE" blob info /dev/zero
truncate -s 2G "$W/huge.blob"
expect 1 "more than an input may be" -- "$HPE" blob info "$W/huge.blob"
mkdir -p "$W/ds"
cp "$INI" "$W/ds/calib.ini"
mkdir "$W/ds/frames.csv"
expect 1 "is a directory" -- "$HPE" run --source "$W/ds" --quiet

# Outputs: all or none, devices stay devices, links are followed.
expect 1 "/nonexistent/p.png" -- "$HPE" stereo "$L" "$R" -o "$W/out/a.pfm" --png /nonexistent/p.png
check "stereo wrote a.pfm although --png failed" test ! -e "$W/out/a.pfm"
expect 1 "/nonexistent/z.cpp" -- "$HPE" calib "$INI" -o "$W/out/z.blob" --cpp /nonexistent/z.cpp
check "calib wrote z.blob although --cpp failed" test ! -e "$W/out/z.blob"
if [ -e /dev/full ]; then
  expect 1 "space" -- "$HPE" stereo "$L" "$R" -o /dev/full
  check "/dev/full is no longer a character device" test -c /dev/full
fi
"$HPE" calib "$INI" -o "$W/out/target.blob" >/dev/null
ln -s target.blob "$W/out/link.blob"
chmod 0444 "$W/out/target.blob"
"$HPE" calib "$INI" -o "$W/out/link.blob" >/dev/null
check "the output symlink was replaced instead of followed" test -L "$W/out/link.blob"
check "the read-only output lost its mode" test "$(stat -c %a "$W/out/target.blob")" = 444
check "a temporary was left behind" test "$(ls -A "$W/out" | wc -l)" -eq 2
expect 1 "does not exist" -- "$HPE" train "$DEMO" -o /nonexistent/m.blob

# Unbounded work and contradictions.
expect 2 "1.01" -- "$HPE" detect "$L" --scale-factor 1.0001
expect 2 "C identifier" -- "$HPE" calib "$INI" -o "$W/out/s.blob" --cpp "$W/out/s.cpp" --symbol 123abc
expect 2 "C identifier" -- "$HPE" cascade /usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml \
  --cpp "$W/out/s.cpp" --symbol int
check "calib wrote outputs on a usage error" test ! -e "$W/out/s.blob"
expect 2 "--source" -- "$HPE" run --source ""
expect 2 "--turn-gate: must be in 0..64, not 65" -- "$HPE" run --turn-gate 65 --quiet

# hpe synth: an old dataset is not mixed into, a preview past the end is
# refused before rendering.
"$HPE" synth -o "$W/set" --persons 1 --frames 2 --quiet
expect 1 "not empty" -- "$HPE" synth -o "$W/set" --persons 1 --frames 3 --quiet
check "synth rewrote the old dataset" test "$(wc -l < "$W/set/frames.csv")" -eq 3
expect 1 "frames 0..1" -- "$HPE" synth -o "$W/new" --persons 1 --frames 2 --preview 5 --quiet
check "synth wrote a dataset before refusing --preview" test ! -e "$W/new"

# An installed hpe (no build tree's demo beside it) renders its demo into the
# user's cache, never beside its binary.
mkdir -p "$W/inst/bin" "$W/home"
cp "$HPE" "$W/inst/bin/hpe"
LIMIT=600 expect 0 "rendering the demo sequence into $W/home/.cache/hpe/demo" -- \
  env HOME="$W/home" XDG_CACHE_HOME= "$W/inst/bin/hpe" run --frames 1 --no-pose --quiet
check "the demo was not rendered into the cache" test -f "$W/home/.cache/hpe/demo/frames.csv"
check "the demo was rendered beside the binary" test ! -e "$W/inst/demo"

# Blobs the engine would refuse: bytes after the blob, a payload version or a
# kind this build does not read (hpe blob info says so and fails); a PGM
# sample above its maxval; an absurd number in frames.csv.
"$HPE" calib "$INI" -o "$W/out/good.blob" >/dev/null
cp "$W/out/good.blob" "$W/out/trailing.blob" && printf 'x' >>"$W/out/trailing.blob"
expect 1 "1 trailing bytes after the blob" -- "$HPE" blob info "$W/out/trailing.blob"
expect 1 "blob_trailing_bytes" -- "$HPE" run --source "$DEMO" --calib "$W/out/trailing.blob" --frames 1 --quiet
printf 'payload' >"$W/out/payload.bin"
"$HPE" blob pack "$W/out/payload.bin" --kind mlp --version 2 -o "$W/out/v2.blob"
expect 1 "mlp payload version 2: this build reads version 1" -- "$HPE" blob info "$W/out/v2.blob"
cp "$W/out/v2.blob" "$W/out/kind99.blob" && printf '\x63\x00' | dd of="$W/out/kind99.blob" bs=1 seek=6 conv=notrunc 2>/dev/null
expect 1 "kind 99 is not one this build knows" -- "$HPE" blob info "$W/out/kind99.blob"
printf 'P5\n2 1\n1\n\x00\x02' >"$W/maxval1.pgm"
# Contradictory options are usage errors.
expect 2 "--min-size 100 is larger than --max-size 50" -- "$HPE" detect "$L" --min-size 100 --max-size 50
expect 2 "--lr and --no-lr contradict each other" -- "$HPE" stereo "$L" "$R" -o "$W/out/lr.pfm" --lr full --no-lr
expect 2 "--no-pose and --model contradict each other" -- "$HPE" run --no-pose --model "$W/out/good.blob" --quiet
printf '\x1b[2J\x07garbage' >"$W/escape.pgm"
expect 1 "magic '\\x1b[2J\\x07g" -- "$HPE" detect "$W/escape.pgm"
expect 1 "sample 2 above the maxval 1 at pixel 1,0" -- "$HPE" detect "$W/maxval1.pgm"
mkdir -p "$W/absurd"
cp "$INI" "$W/absurd/calib.ini"
cp "$L" "$W/absurd/l.pgm" && cp "$R" "$W/absurd/r.pgm" && cp "$DEMO/colour/000012.ppm" "$W/absurd/c.ppm"
printf 'frame,time_us,left,right,colour,z_mm\n0,0,l.pgm,r.pgm,c.ppm,1e300\n' >"$W/absurd/frames.csv"
expect 1 "'z_mm' is 1e+300, outside -1000000..1000000" -- "$HPE" run --source "$W/absurd" --quiet

# Head scans for hpe synth --mesh/--texture (from the fuzz corpora: a valid one-triangle glTF, a
# 4x3 PPM, a 16x8 JPEG), made bad: no triangle, a BIN chunk length of 0xFFFFFFFF, a truncated JPEG.
SRC=$(cd "$(dirname "$0")/../.." && pwd)
GLB=$SRC/tests/fuzz/corpus/fuzz_glb/seed_0
PPM=$SRC/tests/fuzz/corpus/fuzz_texture/seed_0
JPG=$SRC/tests/fuzz/corpus/fuzz_texture/seed_1
LC_ALL=C sed 's/"componentType":5123,"count":3/"componentType":5123,"count":0/' "$GLB" >"$W/none.glb"
expect 1 "none.glb: 3 vertices and 0 indices: a head needs at least one triangle" -- \
  "$HPE" synth --mesh "$W/none.glb" --texture "$PPM" -o "$W/scan1" --persons 1 --frames 1
cp "$GLB" "$W/binlen.glb"
jlen=$(od -An -t u4 -j 12 -N 4 "$GLB" | tr -d ' ')
printf '\xff\xff\xff\xff' | dd of="$W/binlen.glb" bs=1 seek=$((20 + jlen)) conv=notrunc 2>/dev/null
expect 1 "binlen.glb: BIN chunk of 4294967295 bytes" -- \
  "$HPE" synth --mesh "$W/binlen.glb" --texture "$PPM" -o "$W/scan2" --persons 1 --frames 1
head -c $(($(stat -c %s "$JPG") / 2)) "$JPG" >"$W/cut.jpg"
expect 1 "cut.jpg: JPEG" -- "$HPE" synth --mesh "$GLB" --texture "$W/cut.jpg" -o "$W/scan3" --persons 1 --frames 1
check "a refused scan leaves no output directory" test ! -e "$W/scan1" -a ! -e "$W/scan2" -a ! -e "$W/scan3"

# A library's exception ends in a message, not std::terminate.
BENCH=$(dirname "$HPE")/hpe-bench-detect
if [ -x "$BENCH" ]; then
  "$HPE" cascade /usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml -o "$W/out/f.blob" >/dev/null
  expect 1 "hpe-bench-detect:" -- "$BENCH" "$L" --cascade "$W/out/f.blob" --repeat 1
fi

echo "bad inputs: $cases cases, $fails failed"
[ "$fails" -eq 0 ]
