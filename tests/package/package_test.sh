#!/usr/bin/env bash
# The board package as a robot builder gets it (toolchains/package.sh):
#   - dpkg-deb --info / --contents: the architecture, the dependencies, the files;
#   - built twice: the same bytes;
#   - extracted into a temporary root (dpkg-deb -x): the installed hpe, run
#     under qemu from that root on the host build's demo, prints the host
#     build's per-frame lines (timing columns aside), with the packaged
#     cascade and the built-in model;
#   - the installed hpe installs the packaged model into a state directory
#     and runs on it with the packaged configuration file;
#   - lintian reports nothing, systemd-analyze verify accepts the unit (where
#     they are installed).
# Usage: package_test.sh TARGET BOARD_BUILD_DIR SOURCE_DIR QEMU SYSROOT
# Exit 77 (ctest: skipped) without the host build.
set -euo pipefail
target=$1 board=$2 src=$3 qemu=$4 sysroot=$5
host=$src/build/host
case "$target" in
  aarch64) arch=arm64 ;;
  armhf) arch=armhf ;;
  *) echo "unknown target $target"; exit 2 ;;
esac
if [ ! -x "$host/bin/hpe" ] || [ ! -f "$host/demo/frames.csv" ] || [ ! -f "$host/cascades/frontalface_default.blob" ]; then
  echo "SKIP: no host build with its demo at $host (cmake --workflow --preset host first)"
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

bash "$src/toolchains/package.sh" "$target" --no-build --board-build "$board" --out "$work/one" >/dev/null
bash "$src/toolchains/package.sh" "$target" --no-build --board-build "$board" --out "$work/two" >/dev/null
deb=$(ls "$work"/one/hpe_*_"$arch".deb)
cmp "$deb" "$work/two/$(basename "$deb")" || fail "two builds of the package differ"
echo "reproducible: $(basename "$deb"), $(stat -c %s "$deb") bytes, twice the same"

info=$(dpkg-deb --info "$deb")
grep -q "^ Architecture: $arch$" <<<"$info" || fail "architecture is not $arch: $info"
for dep in 'libusb-1.0-0 (>= ' 'libgpiod2 (>= ' 'libc6 (>= ' 'libstdc++6 (>= ' 'adduser'; do
  grep -q "^ Depends: .*$dep" <<<"$info" || fail "Depends lacks $dep: $info"
done
[ "$(dpkg-deb --ctrl-tarfile "$deb" | tar -xO ./conffiles)" = /etc/hpe/hpe.conf ] || fail "conffiles is not /etc/hpe/hpe.conf"
contents=$(dpkg-deb --contents "$deb")
for f in ./usr/bin/hpe ./usr/share/hpe/default_pose.blob ./usr/share/hpe/frontalface_default.blob \
         ./usr/share/hpe/example_calib.blob ./etc/hpe/hpe.conf ./lib/systemd/system/hpe.service \
         ./lib/udev/rules.d/60-hpe.rules ./usr/share/man/man1/hpe.1.gz ./usr/share/doc/hpe/copyright \
         ./usr/share/doc/hpe/changelog.gz; do
  grep -q " root/root .* $f$" <<<"$contents" || fail "$f missing (or not root/root): $contents"
done
echo "contents: every file, root/root; Depends: $(sed -n 's/^ Depends: //p' <<<"$info")"

if command -v lintian >/dev/null; then
  tags=$(lintian --tag-display-limit 0 "$deb" 2>&1 | grep -v "running with root privileges" || true)
  [ -z "$tags" ] || fail "lintian: $tags"
  echo "lintian: no tags (the one override is explained in toolchains/package/lintian-overrides)"
else
  echo "lintian not installed: not checked"
fi

root=$work/root
dpkg-deb -x "$deb" "$root"
cmp "$root/usr/share/hpe/default_pose.blob" "$src/tools/train/models/default_pose.blob" || fail "packaged model differs"
cmp "$root/usr/share/hpe/frontalface_default.blob" "$host/cascades/frontalface_default.blob" || fail "packaged cascade differs"

# Per-frame lines without the five timing columns (stereo_ms .. total_ms).
strip_times() { cut -d, -f1-21,27-; }
board_hpe() { env -u HPE_CASCADE_BLOB "$qemu" -L "$sysroot" "$root/usr/bin/hpe" "$@"; }
"$host/bin/hpe" run --source "$host/demo" 2>/dev/null | strip_times >"$work/host.txt"
board_hpe run --source "$host/demo" 2>"$work/board.log" | strip_times >"$work/board.txt" ||
  { cat "$work/board.log"; fail "the installed hpe failed on the demo"; }
[ "$(wc -l <"$work/host.txt")" -gt 50 ] || fail "the host run printed too few lines"
cmp "$work/host.txt" "$work/board.txt" || { diff "$work/host.txt" "$work/board.txt" | head; fail "installed hpe differs from the host build"; }
echo "installed hpe on the demo: $(($(wc -l <"$work/board.txt") - 1)) frames, the host build's lines"

# hpe install with the installed program, then the packaged configuration
# (its camera overridden by --source) running on the installed slot.
state=$work/state
board_hpe install model "$root/usr/share/hpe/default_pose.blob" --state-dir "$state" >"$work/install.log" 2>&1 ||
  { cat "$work/install.log"; fail "hpe install refused the packaged model"; }
[ "$(readlink "$state/model/current")" = a.blob ] || fail "no current slot after install"
board_hpe run --config "$root/etc/hpe/hpe.conf" --source "$host/demo" --state-dir "$state" --frames 24 \
  2>"$work/conf.log" | strip_times >"$work/conf.txt" || { cat "$work/conf.log"; fail "the packaged configuration fails"; }
grep -q "pose ($state/model/current)" "$work/conf.log" || { cat "$work/conf.log"; fail "the installed slot was not used"; }
cmp "$work/conf.txt" <(head -25 "$work/host.txt") || fail "the run on the installed slot differs from the host's"
echo "hpe install + hpe run --config hpe.conf --state-dir: the installed slot used, the same 24 frames"

if command -v systemd-analyze >/dev/null; then
  sed "s|/usr/bin/hpe|$root/usr/bin/hpe|" "$root/lib/systemd/system/hpe.service" >"$work/hpe.service"
  man_opt=()
  command -v man >/dev/null || man_opt=(--man=no)
  MANPATH=$root/usr/share/man systemd-analyze verify "${man_opt[@]}" "$work/hpe.service" ||
    fail "systemd-analyze verify refuses the unit"
  echo "systemd-analyze verify: the unit is accepted"
else
  echo "systemd-analyze not installed: the unit was not verified"
fi
echo PASS
