// hpe: one program, one subcommand per tools/ folder (DESIGN.md section 7).
#include <cstdio>
#include <cstring>
#include <exception>
#include <new>
#include <string>

#include "tools/hpe/commands.h"

namespace {

struct Command {
  const char* name;
  const char* summary;
  int (*run)(int, char**);
};

constexpr Command kCommands[] = {
    {"run", "the main job: head pose per frame from a stereo source (default: the built-in demo)",
     hpe::tools::RunRun},
    {"stereo", "disparity of a rectified pair (SAD or census block matching) -> PFM", hpe::tools::RunStereo},
    {"info", "build profile, SIMD path, static memory per stage, blob format, self-test hash",
     hpe::tools::RunInfo},
    {"blob", "inspect, check, pack a blob, or emit it as C++ source for the firmware",
     hpe::tools::RunBlob},
    {"calib", "SVS .ini -> calibration blob (rectification tables + geometry); --check a blob", hpe::tools::RunCalib},
#if HPE_CASCADE_ON
    {"cascade", "convert an OpenCV Haar cascade XML into the engine's integer cascade blob", hpe::tools::RunCascade},
#endif
    {"detect", "faces (x,y,w,h) found by the engine's fixed-point Viola-Jones in a PGM/PPM image",
     hpe::tools::RunDetect},
    {"install", "a model, calibration or cascade into an A/B slot on the board, checked first; --rollback",
     hpe::tools::RunInstall},
#if HPE_HOST_TOOLS_ON
    {"synth", "synthetic stereo head sequences with exact pose, disparity and head masks",
     hpe::tools::RunSynth},
    {"bench", "benchmarks: stereo, detect (vs OpenCV: time, quality), face, pose, kalman, board (insns under qemu)",
     hpe::tools::RunBench},
    {"train", "head-pose networks from the engine's own patterns (Eigen) -> int8 model blob",
     hpe::tools::RunTrain},
    {"eval", "the thesis' experiments: render, train, run; report.md with its tables and charts",
     hpe::tools::RunEval},
#endif
};

void PrintUsage(FILE* out) {
  std::fprintf(out,
               "usage: hpe COMMAND [options]    (hpe COMMAND --help for each)\n\n"
               "Head orientation from a stereo camera: integer engine, board HAL, host tools.\n\n"
               "commands:\n");
  for (const Command& c : kCommands) std::fprintf(out, "  %-8s %s\n", c.name, c.summary);
  std::fprintf(out, "\nexit codes: 0 success, 1 failure, 2 bad usage\n");
}

}  // namespace

namespace {
int HpeMain(int argc, char** argv) {
  if (argc < 2) {
    PrintUsage(stderr);
    return 2;
  }
  const std::string cmd = argv[1];
  if (cmd == "--help" || cmd == "-h" || cmd == "help") {
    PrintUsage(stdout);
    return 0;
  }
  if (cmd == "--version") {
    std::printf("hpe %s\n", HPE_VERSION);
    return 0;
  }
  for (const Command& c : kCommands) {
    if (cmd == c.name) return c.run(argc - 1, argv + 1);
  }
  std::fprintf(stderr, "hpe: unknown command '%s'\n\n", cmd.c_str());
  PrintUsage(stderr);
  return 2;
}
}  // namespace

// No command ends by std::terminate: an exception that escaped one (a
// library's) becomes a message and exit status 1 (as cli::GuardedMain does
// for the bench programs; tools/hpe/ includes only tools/hpe/).
int main(int argc, char** argv) {
  try {
    return HpeMain(argc, argv);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "hpe: out of memory\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hpe: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "hpe: an unknown exception stopped the command\n");
  }
  return 1;
}
