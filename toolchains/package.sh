#!/usr/bin/env bash
# Builds the board's Debian packages into build/packages/ (or --out DIR):
#   hpe_<version>_arm64.deb (aarch64 build), hpe_<version>_armhf.deb (armhf build)
# holding the board's `hpe` (stripped), the default pose model, face cascade
# and an example calibration as blobs under /usr/share/hpe/, the service's
# configuration /etc/hpe/hpe.conf (a conffile), the systemd unit, a udev rule,
# the man page and the copyright file. Dependencies come from dpkg-shlibdeps
# on the cross-built binary (Debian's multiarch -dev:arm64/armhf packages).
# Reproducible: every timestamp is SOURCE_DATE_EPOCH (default: the commit's
# time), owners root:root, files in a fixed order; the same commit and builds
# give the same bytes.
#
#   bash toolchains/package.sh [aarch64|armhf|all] [--out DIR] [--no-build] [--board-build DIR]
#
# The host build (preset host) makes the cascade blob and the demo whose
# calibration is the example; the board build (preset aarch64 / armhf) makes
# `hpe`. Both are configured and built here unless --no-build (then they must
# exist; --board-build DIR: the one board build to package, instead of
# build/aarch64 or build/armhf). The files the package installs are in
# toolchains/package/.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD

targets=()
out=build/packages
build=1
while [ $# -gt 0 ]; do
  case "$1" in
    aarch64|armhf) targets+=("$1") ;;
    all) targets+=(aarch64 armhf) ;;
    --out) out=$2; shift ;;
    --no-build) build=0 ;;
    --board-build) board_build=$2; shift ;;
    -h|--help) sed -n '2,21p' "$0"; exit 0 ;;
    *) echo "package.sh: unknown argument '$1' (aarch64, armhf, all, --out DIR, --no-build, --board-build DIR)" >&2
       exit 2 ;;
  esac
  shift
done
[ ${#targets[@]} -gt 0 ] || targets=(aarch64 armhf)
for t in dpkg-deb dpkg-shlibdeps; do
  command -v "$t" >/dev/null || { echo "package.sh: $t missing: bash toolchains/setup-debian.sh" >&2; exit 1; }
done

if [ -z "${SOURCE_DATE_EPOCH:-}" ]; then
  SOURCE_DATE_EPOCH=$(git log -1 --format=%ct 2>/dev/null || echo 0)
fi
export SOURCE_DATE_EPOCH
sha=$(git rev-parse --short=12 HEAD 2>/dev/null || echo unknown)
base=$(sed -n 's/^project(hpe VERSION \([0-9.]*\).*/\1/p' CMakeLists.txt)
version="$base+git$sha"
# The Maintainer field: $DEBFULLNAME <$DEBEMAIL> as Debian's tools take it.
maintainer="${DEBFULLNAME:-hpe maintainers} <${DEBEMAIL:-hpe-maintainers@users.noreply.github.com}>"
if [ -n "$(git status --porcelain --untracked-files=no 2>/dev/null)" ]; then
  version="$version~dirty"  # sorts below the clean commit's package
fi

build_preset() {
  local p=$1
  shift
  if [ "$build" = 1 ]; then
    [ -f "build/$p/build.ninja" ] || cmake --preset "$p" >/dev/null
    cmake --build --preset "$p" --target "$@"
  fi
}
build_preset host hpe cascade_blobs synth_demo
cascade=build/host/cascades/frontalface_default.blob
model=tools/train/models/default_pose.blob
for f in "$cascade" build/host/demo/calib.ini build/host/bin/hpe "$model"; do
  [ -e "$f" ] || { echo "package.sh: $f missing (the host build makes it; drop --no-build)" >&2; exit 1; }
done
example=$(mktemp)
trap 'rm -f "$example"' EXIT
build/host/bin/hpe calib build/host/demo/calib.ini -o "$example" >/dev/null

mkdir -p "$out"
for t in "${targets[@]}"; do
  case "$t" in
    aarch64) arch=arm64; triple=aarch64-linux-gnu ;;
    armhf) arch=armhf; triple=arm-linux-gnueabihf ;;
  esac
  if [ -n "${board_build:-}" ]; then
    [ ${#targets[@]} -eq 1 ] || { echo "package.sh: --board-build packages one target" >&2; exit 2; }
    bin=$board_build/bin/hpe
  else
    build_preset "$t" hpe
    bin=build/$t/bin/hpe
  fi
  [ -x "$bin" ] || { echo "package.sh: $bin missing (drop --no-build)" >&2; exit 1; }
  stage=$(mktemp -d)
  pkg=$stage/hpe
  install -d "$pkg/DEBIAN" "$pkg/usr/bin" "$pkg/usr/share/hpe" "$pkg/etc/hpe" "$pkg/lib/systemd/system" \
    "$pkg/lib/udev/rules.d" "$pkg/usr/share/man/man1" "$pkg/usr/share/doc/hpe" "$pkg/usr/share/lintian/overrides"
  "$triple-strip" --strip-unneeded --remove-section=.comment --remove-section=.note -o "$pkg/usr/bin/hpe" "$bin"
  chmod 755 "$pkg/usr/bin/hpe"
  install -m 644 "$model" "$pkg/usr/share/hpe/default_pose.blob"
  install -m 644 "$cascade" "$pkg/usr/share/hpe/frontalface_default.blob"
  install -m 644 "$example" "$pkg/usr/share/hpe/example_calib.blob"
  install -m 644 toolchains/package/hpe.conf "$pkg/etc/hpe/hpe.conf"
  install -m 644 toolchains/package/hpe.service "$pkg/lib/systemd/system/hpe.service"
  install -m 644 toolchains/package/60-hpe.rules "$pkg/lib/udev/rules.d/60-hpe.rules"
  gzip -9n <toolchains/package/hpe.1 >"$pkg/usr/share/man/man1/hpe.1.gz"
  chmod 644 "$pkg/usr/share/man/man1/hpe.1.gz"
  {
    echo "hpe ($version) unstable; urgency=medium"
    echo
    echo "  * Board build of commit $sha."
    echo
    echo " -- $maintainer  $(date -u -R -d "@$SOURCE_DATE_EPOCH")"
  } | gzip -9n >"$pkg/usr/share/doc/hpe/changelog.gz"
  chmod 644 "$pkg/usr/share/doc/hpe/changelog.gz"
  {
    echo "Format: https://www.debian.org/doc/packaging-manuals/copyright-format/1.0/"
    echo "Upstream-Name: hpe"
    echo
    echo "Files: *"
    echo "Copyright: the hpe authors"
    echo "License: no-licence-granted"
    echo " The hpe project has not chosen a licence yet: no rights are granted beyond"
    echo " using this package on your own robot."
    echo
    echo "Files: usr/share/hpe/frontalface_default.blob"
    echo "Copyright: Intel Corporation and the OpenCV authors"
    echo "License: opencv-haarcascade"
    echo " OpenCV's haarcascade_frontalface_default.xml (Debian's opencv-data),"
    echo " converted to the engine's integer blob by hpe cascade. Its licence, from"
    echo " the file's header:"
    xml=/usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml
    if [ -r "$xml" ]; then
      sed -n '/<!--/,/-->/p' "$xml" | sed -e 's/<!--//; s/-->//' -e 's/^[[:space:]]*$/./' -e 's/^/ /'
    else
      echo " (see /usr/share/doc/opencv-data/copyright on a Debian system)"
    fi
  } >"$pkg/usr/share/doc/hpe/copyright"
  chmod 644 "$pkg/usr/share/doc/hpe/copyright"
  install -m 644 toolchains/package/lintian-overrides "$pkg/usr/share/lintian/overrides/hpe"
  install -m 755 toolchains/package/postinst toolchains/package/prerm toolchains/package/postrm "$pkg/DEBIAN/"
  echo /etc/hpe/hpe.conf >"$pkg/DEBIAN/conffiles"
  # Dependencies from the binary's NEEDED libraries.
  mkdir -p "$stage/debian"
  printf 'Source: hpe\n\nPackage: hpe\nArchitecture: any\n' >"$stage/debian/control"
  deps=$(cd "$stage" && DEB_HOST_ARCH=$arch DEB_HOST_MULTIARCH=$triple dpkg-shlibdeps -O -e hpe/usr/bin/hpe 2>/dev/null |
         sed -n 's/^shlibs:Depends=//p')
  [ -n "$deps" ] || { echo "package.sh: dpkg-shlibdeps found no dependencies for $bin" >&2; exit 1; }
  size=$(du -sk --exclude=DEBIAN "$pkg" | cut -f1)
  cat >"$pkg/DEBIAN/control" <<CONTROL
Package: hpe
Version: $version
Architecture: $arch
Maintainer: $maintainer
Installed-Size: $size
Depends: $deps, adduser
Section: science
Priority: optional
Description: head orientation from a stereo camera, for robots
 An integer-only engine that finds a person's head in a stereo camera's
 images and estimates where it points (pan, tilt, roll), with its board
 program hpe, a systemd service (hpe.service) reading /etc/hpe/hpe.conf,
 and hpe install for checked model and calibration updates with rollback.
CONTROL
  (cd "$pkg" && find . -path ./DEBIAN -prune -o -type f -printf '%P\0' | LC_ALL=C sort -z | xargs -0 md5sum) \
    >"$pkg/DEBIAN/md5sums"
  chmod 644 "$pkg/DEBIAN/control" "$pkg/DEBIAN/conffiles" "$pkg/DEBIAN/md5sums"
  find "$pkg" -exec touch -h -d "@$SOURCE_DATE_EPOCH" {} +
  deb="$out/hpe_${version}_${arch}.deb"
  dpkg-deb --root-owner-group -Zxz --build "$pkg" "$deb" >/dev/null
  rm -rf "$stage"
  echo "package.sh: $deb ($(stat -c %s "$deb") bytes): Depends: $deps, adduser"
done
