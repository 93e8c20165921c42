// hpe bench stereo|detect|face|pose|kalman|board [options]: the engine against its peer
// (OpenCV, Eigen) or alone (Google Benchmark), measured in one run. The
// benchmarks link OpenCV, Eigen or Google Benchmark, which the hpe program
// itself must not, so each is its own program next to hpe, bin/hpe-bench-NAME,
// and this subcommand hands over to it. A new bench is one line in kBenches and
// one hpe_bench_program() in CMake.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "tools/common/cli.h"
#include "tools/hpe/commands.h"

namespace hpe::tools {
namespace {

struct Bench {
  const char* name;  // the program is bin/hpe-bench-NAME
  const char* summary;
};

constexpr Bench kBenches[] = {
    {"stereo", "engine block matcher vs OpenCV StereoBM: time ratio, bad-pixel rates on the Middlebury pairs"},
    {"detect", "engine Viola-Jones vs OpenCV detectMultiScale: time ratio, detection agreement"},
    {"face", "skin + closing + blobs + head, and the depth silhouette, per frame (Google Benchmark)"},
    {"pose", "engine int8 networks vs an Eigen float forward pass of each shape: time ratio; pattern builder time"},
    {"kalman", "fixed-point Kalman filter vs an Eigen float one: time ratio (Google Benchmark)"},
    {"board", "aarch64/armhf instructions per frame and per stage of a cross build, under qemu-user"},
};

void Usage(FILE* out) {
  std::fprintf(out,
               "usage: hpe bench BENCH [options]    (hpe bench BENCH --help for its options)\n\n"
               "Times the engine, single thread: against its OpenCV or Eigen peer in the same run\n"
               "(stereo, detect, pose), or alone (face). Each bench is the program bin/hpe-bench-BENCH.\n\nbenches:\n");
  for (const Bench& b : kBenches) std::fprintf(out, "  %-8s %s\n", b.name, b.summary);
}

}  // namespace

int RunBench(int argc, char** argv) {
  if (argc < 2) {
    Usage(stderr);
    return cli::kExitUsage;
  }
  const std::string which = argv[1];
  if (which == "--help" || which == "-h") {
    Usage(stdout);
    return cli::kExitOk;
  }
  for (const Bench& b : kBenches) {
    if (which != b.name) continue;
    const std::string path = cli::ExecutableDir() + "/hpe-bench-" + b.name;
    if (access(path.c_str(), X_OK) != 0) {
      std::fprintf(stderr,
                   "hpe bench %s: %s is not built (it needs OpenCV, Eigen or Google Benchmark: Debian's "
                   "libopencv-dev, libeigen3-dev, libbenchmark-dev, then reconfigure with -DHPE_BUILD_BENCHMARKS=ON)\n",
                   b.name, path.c_str());
      return cli::kExitFailure;
    }
    std::vector<char*> args;
    std::string arg0 = path;
    args.push_back(arg0.data());
    for (int i = 2; i < argc; ++i) args.push_back(argv[i]);
    args.push_back(nullptr);
    execv(path.c_str(), args.data());
    std::fprintf(stderr, "hpe bench %s: cannot run %s: %s\n", b.name, path.c_str(), std::strerror(errno));
    return cli::kExitFailure;
  }
  std::fprintf(stderr, "hpe bench: unknown bench '%s'\n\n", which.c_str());
  Usage(stderr);
  return cli::kExitUsage;
}

}  // namespace hpe::tools
