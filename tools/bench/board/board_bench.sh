#!/usr/bin/env bash
# hpe bench board: the board's cost of every frame, as guest instructions of the cross-built hpe
# run under qemu-user with the plugin hpe-insn-marks.so (tools/bench/board/insn_marks.c). Exact
# and the same from run to run, unlike time under qemu. Installed as bin/hpe-bench-board of a
# host build; `hpe bench board --help` for the options.
set -euo pipefail

bindir=$(cd "$(dirname "$0")" && pwd)
usage() {
  cat <<EOF
usage: hpe bench board [options]

Runs the board build's hpe (cross-built; nothing is built here) under qemu-user with the
instruction-marking plugin, on the built-in demo and on a rendered robot-scenario set at 640x480
and 320x240, and prints the guest instructions per frame of the engine (Pipeline::Process):
searching without a skin model (no_person), searching with one (searching), tracking, the
largest single frame, and per stage. Beside them, this machine's x86 times of the same frames
(host hpe run, single thread). The frames' outputs are compared between the two builds.

options:
  --board-build DIR  the cross build (default: $bindir/../../aarch64)
  --arch ARCH        aarch64 (default) or armhf
  --set DIR          a dataset to measure (repeatable); replaces the default sets
  --frames N         at most N frames of each set (default: all)
  --seed N           the robot-scenario sets' seed (default 7301)
  --work DIR         where rendered sets and raw counts are kept (default: \$XDG_CACHE_HOME/hpe/board-bench)
  --csv FILE         every frame's counts: set,frame,status,rectify,stereo,detect,face,pose,engine,loop
  --run-arg ARG      an option for both hpe runs (repeatable), e.g. --run-arg --cost --run-arg census
  --functions N      also the N functions with the most engine instructions over each set, and
                     their share (the plugin's functions= output: every translation block's
                     executions inside Pipeline::Process, by the symbol of its first instruction)
  -h, --help         this text
EOF
}

board=""
arch=aarch64
sets=()
frames=0
seed=7301
work="${XDG_CACHE_HOME:-${HOME:-/tmp}/.cache}/hpe/board-bench"
csv=""
run_args=()
functions=0
die() { echo "hpe bench board: $*" >&2; exit 1; }
while [ $# -gt 0 ]; do
  case "$1" in
    --board-build) [ $# -ge 2 ] || die "--board-build needs a directory"; board=$2; shift 2 ;;
    --arch) [ $# -ge 2 ] || die "--arch needs aarch64 or armhf"; arch=$2; shift 2 ;;
    --set) [ $# -ge 2 ] || die "--set needs a directory"; sets+=("$2"); shift 2 ;;
    --frames) [ $# -ge 2 ] || die "--frames needs a number"; frames=$2; shift 2 ;;
    --seed) [ $# -ge 2 ] || die "--seed needs a number"; seed=$2; shift 2 ;;
    --work) [ $# -ge 2 ] || die "--work needs a directory"; work=$2; shift 2 ;;
    --csv) [ $# -ge 2 ] || die "--csv needs a file"; csv=$2; shift 2 ;;
    --run-arg) [ $# -ge 2 ] || die "--run-arg needs an argument"; run_args+=("$2"); shift 2 ;;
    --functions) [ $# -ge 2 ] || die "--functions needs a number"; functions=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) usage >&2; exit 2 ;;
  esac
done
[[ "$frames" =~ ^[0-9]+$ ]] || die "--frames takes a whole number, not '$frames'"
[[ "$seed" =~ ^[0-9]+$ ]] || die "--seed takes a whole number, not '$seed'"
[[ "$functions" =~ ^[0-9]+$ ]] || die "--functions takes a whole number, not '$functions'"
case "$arch" in
  aarch64) qemu=qemu-aarch64; sysroot=/usr/aarch64-linux-gnu ;;
  armhf) qemu=qemu-arm; sysroot=/usr/arm-linux-gnueabihf ;;
  *) die "--arch is aarch64 or armhf, not '$arch'" ;;
esac
[ -n "$board" ] || board="$bindir/../../$arch"
host_hpe="$bindir/hpe"
board_hpe="$board/bin/hpe"
plugin="$bindir/../lib/hpe-insn-marks.so"
[ -x "$host_hpe" ] || die "no host hpe at $host_hpe"
[ -x "$board_hpe" ] || die "no board hpe at $board_hpe: cross-build it first (cmake --preset $arch && cmake --build --preset $arch)"
[ -f "$plugin" ] || die "no plugin at $plugin (built by the host build)"
command -v "$qemu" >/dev/null || qemu="$qemu-static"
command -v "$qemu" >/dev/null || die "no $qemu: install Debian's qemu-user (toolchains/setup-debian.sh)"
[ -d "$sysroot" ] || die "no $sysroot: install the $arch cross libraries (toolchains/setup-debian.sh)"
mkdir -p "$work" || die "cannot make $work"

if [ ${#sets[@]} -eq 0 ]; then
  demo="$bindir/../demo"
  [ -f "$demo/frames.csv" ] || die "no demo sequence at $demo (the host build renders it)"
  sets+=("$demo")
  for size in 640x480 320x240; do
    d="$work/robot-$size-seed$seed"
    if [ ! -f "$d/frames.csv" ]; then
      echo "hpe bench board: rendering a robot-scenario set at $size into $d" >&2
      rm -rf "$d"
      "$host_hpe" synth --scenario robot --persons 2 --frames 40 --empty 8 --size "$size" --lighting both \
        --seed "$seed" -o "$d" >/dev/null || die "hpe synth failed"
    fi
    sets+=("$d")
  done
fi

frame_args=()
[ "$frames" -gt 0 ] && frame_args=(--frames "$frames")
[ -z "$csv" ] || echo "set,frame,status,rectify,stereo,detect,face,pose,engine,loop" >"$csv"

# Every frame's counts from the plugin's marks and the frames' CSV of the same run: rows of
# frame,status,rectify,stereo,detect,face,pose,engine,loop (loop: this frame's whole loop in hpe
# run, from its start to the next frame's, dataset reading included; empty for the last frame).
per_frame() {  # marks csv
  awk -v marks="$1" '
    BEGIN {
      FS = " "; f = 0; k = 0
      while ((getline line < marks) > 0) {
        split(line, a, " ")
        if (a[1] == "1") { fs[++f] = a[2]; k = 0 }
        else if (a[1] == "2") { c[f, k++] = a[2] }
      }
      FS = ","
    }
    NR == 1 { next }
    {
      i = NR - 1
      loop = (i < f) ? fs[i + 1] - fs[i] : ""
      printf "%s,%s,%d,%d,%d,%d,%d,%d,%s\n", $1, $3, c[i,1]-c[i,0], c[i,2]-c[i,1], c[i,3]-c[i,2], c[i,4]-c[i,3],
             c[i,5]-c[i,4], c[i,5]-c[i,0], loop
    }' "$2"
}

# Summary of per-frame rows on stdin (with the host's x86 milliseconds joined as field 10): one
# line per status and one for all frames: frames, mean and max engine instructions (M), per-stage
# means, the median x86 ms.
summarise() {
  awk -F, '
    function median(arr, n,   i, j, t) {
      for (i = 2; i <= n; ++i) { t = arr[i]; for (j = i - 1; j >= 1 && arr[j] > t; --j) arr[j+1] = arr[j]; arr[j+1] = t }
      return n == 0 ? 0 : (n % 2 ? arr[(n+1)/2] : (arr[n/2] + arr[n/2+1]) / 2)
    }
    function add(s) {
      n[s]++; for (k = 3; k <= 8; ++k) sum[s, k] += $k
      if ($8 > mx[s]) { mx[s] = $8; mxf[s] = $1 }
      ms[s, n[s]] = $10
    }
    { add($2); add("all") }
    END {
      printf "  %-10s %6s %9s %9s %7s %8s %8s %8s %8s %8s  %8s\n", "frames", "count", "mean M", "max M", "(frame)",
             "rectify", "stereo", "detect", "face", "pose", "x86 ms"
      split("no_person searching tracking all", order, " ")
      for (o = 1; o <= 4; ++o) {
        s = order[o]; if (!(s in n)) continue
        for (i = 1; i <= n[s]; ++i) m[i] = ms[s, i]
        printf "  %-10s %6d %9.1f %9.1f %7s %8.1f %8.1f %8.1f %8.1f %8.1f  %8.2f\n", s, n[s], sum[s,8]/n[s]/1e6,
               mx[s]/1e6, mxf[s], sum[s,3]/n[s]/1e6, sum[s,4]/n[s]/1e6, sum[s,5]/n[s]/1e6, sum[s,6]/n[s]/1e6,
               sum[s,7]/n[s]/1e6, median(m, n[s])
      }
    }'
}

for d in "${sets[@]}"; do
  [ -f "$d/frames.csv" ] || die "$d is not a dataset (no frames.csv)"
  name=$(basename "$(cd "$d" && pwd)")
  key="$work/$name-$arch"
  echo "hpe bench board: $arch instructions on $d (under $qemu; a searching frame takes about a second)" >&2
  plugin_args="$plugin,out=$key.marks"
  [ "$functions" -eq 0 ] || plugin_args="$plugin_args,functions=$key.blocks"
  HPE_INSN_MARKS=1 "$qemu" -plugin "$plugin_args" -L "$sysroot" "$board_hpe" run --source "$d" \
    "${frame_args[@]}" "${run_args[@]}" --quiet -o "$key.board.csv" 2>"$key.board.log" || { cat "$key.board.log" >&2; die "the board run failed"; }
  "$host_hpe" run --source "$d" "${frame_args[@]}" "${run_args[@]}" --quiet -o "$key.host.csv" 2>"$key.host.log" ||
    { cat "$key.host.log" >&2; die "the host run failed"; }
  # The same frames must give the same outputs on both (times aside: columns 22-26).
  if ! cmp -s <(cut -d, -f1-21,27- "$key.board.csv") <(cut -d, -f1-21,27- "$key.host.csv"); then
    die "the $arch and x86 outputs differ on $d (see $key.board.csv, $key.host.csv)"
  fi
  marks=$(grep -c '^1 ' "$key.marks" || true)
  rows=$(($(wc -l <"$key.board.csv") - 1))
  [ "$marks" -eq "$rows" ] || die "$marks frame marks for $rows frames on $d: is $board_hpe a build with the marks?"
  per_frame "$key.marks" "$key.board.csv" >"$key.frames"
  [ -z "$csv" ] || sed "s|^|$name,|" "$key.frames" >>"$csv"
  w=$(sed -n 's/.*(\([0-9]*x[0-9]*\),.*/\1/p' "$key.host.log" | head -1)
  echo
  echo "$name ($w, $rows frames): $arch instructions per frame of the engine, millions; x86 ms median"
  paste -d, "$key.frames" <(tail -n +2 "$key.host.csv" | cut -d, -f26) | summarise
  if [ "$functions" -gt 0 ]; then
    # The blocks summed per symbol, demangled where c++filt is installed (binutils).
    demangle=cat
    command -v c++filt >/dev/null && demangle=c++filt
    awk '{ n = $1; $1 = ""; c[substr($0, 2)] += n } END { for (s in c) printf "%.0f %s\n", c[s], s }' "$key.blocks" |
      sort -k1,1nr >"$key.functions"
    total=$(awk '{ t += $1 } END { printf "%.0f", t }' "$key.functions")
    echo
    echo "$name: the $functions functions with the most engine instructions (of $(awk -v t="$total" 'BEGIN { printf "%.1f", t / 1e6 }') M over $rows frames)"
    head -n "$functions" "$key.functions" | $demangle |
      awk -v t="$total" '{ n = $1; $1 = ""; s = substr($0, 2); if (s == "?") s = "(no symbol: shared libraries, e.g. libc, libgcc)"
                           printf "  %9.2f M %5.1f %%  %s\n", n / 1e6, 100 * n / t, s }'
  fi
done
