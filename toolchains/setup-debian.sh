#!/usr/bin/env bash
# Installs every Debian 12 package the project needs to build, test and
# cross-build. Idempotent: installs only what is missing, runs apt-get update
# once per call when something is missing. Runs as root or through sudo.
#
#   bash toolchains/setup-debian.sh          # everything (host, ARM cross, tests)
#   bash toolchains/setup-debian.sh --host   # host build + tests only
set -euo pipefail

want_cross=1
for a in "$@"; do
  case "$a" in
    --host) want_cross=0 ;;
    -h|--help) sed -n '2,8p' "$0"; exit 0 ;;
    *) echo "setup-debian.sh: unknown option $a" >&2; exit 2 ;;
  esac
done

if [ "$(id -u)" -eq 0 ]; then
  SUDO=()
elif command -v sudo >/dev/null 2>&1; then
  SUDO=(sudo)
else
  echo "setup-debian.sh: run as root or install sudo" >&2
  exit 1
fi

host_pkgs=(
  build-essential cmake ninja-build pkg-config git perl binutils
  libusb-1.0-0-dev libgpiod-dev            # HAL: camera over libusb, GPIO lines
  libeigen3-dev                            # host float geometry (hpe calib), training tool
  libcli11-dev                             # host tools: command line (tools/common/cli)
  libpugixml-dev                           # host tools: OpenCV cascade XML (hpe cascade)
  libpng-dev                               # host tools: PNG pictures
  libcairo2-dev                            # host tools: plots
  googletest libgtest-dev libgmock-dev     # tests (built from /usr/src/googletest)
  libbenchmark-dev valgrind                # benchmarks, callgrind instruction counts
  libopencv-dev opencv-data                # host-only comparisons; trained Haar cascades
  umockdev libumockdev-dev                 # USB device emulation for HAL tests
  clang libclang-rt-14-dev                 # libFuzzer targets (fuzz preset)
  lintian systemd                          # board packages: lintian, systemd-analyze verify
)
cross_pkgs=(
  crossbuild-essential-arm64 crossbuild-essential-armhf qemu-user
  libusb-1.0-0-dev:arm64 libgpiod-dev:arm64
  libusb-1.0-0-dev:armhf libgpiod-dev:armhf
)

if [ "$want_cross" = 1 ]; then
  for arch in arm64 armhf; do
    if ! dpkg --print-foreign-architectures | grep -qx "$arch"; then
      "${SUDO[@]}" dpkg --add-architecture "$arch"
      added_arch=1
    fi
  done
  pkgs=("${host_pkgs[@]}" "${cross_pkgs[@]}")
else
  pkgs=("${host_pkgs[@]}")
fi

missing=()
for p in "${pkgs[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ] && [ -z "${added_arch:-}" ]; then
  echo "setup-debian.sh: all ${#pkgs[@]} packages present"
  exit 0
fi
echo "setup-debian.sh: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${SUDO[@]}" apt-get update -q
"${SUDO[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
echo "setup-debian.sh: done"
