// hpe info: what this build is.
#include <cstdio>
#include <string>

#include "engine/core/blob.h"
#include "engine/core/build_info.h"
#include "engine/core/self_test.h"
#include "engine/pipeline/pipeline.h"
#include "hal/board/board_info.h"
#include "tools/common/cli.h"
#include "tools/hpe/commands.h"
#include "tools/lib/engine/engine_setup.h"

namespace hpe::tools {

int RunInfo(int argc, char** argv) {
  cli::Args args("hpe info", "[options]",
                 "Prints the build profile (architecture, SIMD path, board capacity profile), the\n"
                 "engine's memory plan (per stage: bytes kept between frames, and scratch bytes\n"
                 "borrowed from the one arena the stages share in turn), the blob format version, the device\n"
                 "libraries found at run time and the engine's arithmetic self-test hash (equal\n"
                 "on every architecture for the same source).");
  if (auto rc = args.Parse(argc, argv)) return *rc;

  std::printf("hpe %s\n", HPE_VERSION);
  std::printf("build type:         %s (%s)\n", HPE_BUILD_TYPE, HPE_COMPILER);
  std::printf("architecture:       %s\n", kArchName);
  std::printf("simd:               %s\n", kSimdPath);
  std::printf("board profile:      %s (max %dx%d)\n", HPE_BOARD_PROFILE_NAME, kProfileMaxWidth,
              kProfileMaxHeight);
  std::printf("blob container:     version %u, header %zu bytes, payload <= %u bytes\n",
              kBlobContainerVersion, kBlobHeaderBytes, kBlobMaxPayloadBytes);
  std::printf("memory plan (bytes, profile %s):\n", HPE_BOARD_PROFILE_NAME);
  std::printf("  %-12s %10s %10s  %s\n", "stage", "persistent", "scratch", "what (persistent | scratch)");
  size_t total = 0;
  for (const StageMemory& s : pipeline::Pipeline::MemoryPlan()) {
    std::printf("  %-12s %10zu %10zu  %s\n", s.stage, s.persistent_bytes, s.scratch_bytes, s.what);
    total += s.persistent_bytes;
  }
  std::printf("pipeline static memory: %zu bytes\n", total);
  const hal::DeviceLibraries libs = hal::QueryDeviceLibraries();
  std::printf("device libraries:   libusb %s, libgpiod %s\n", libs.libusb, libs.libgpiod);
  std::printf("host tools:         %s\n", HPE_HOST_TOOLS_ON ? "yes" : "no (board build)");
  // hpe run's built-in model (tools/train/models/default_pose.blob when the build had it).
  const std::string model = HPE_DEFAULT_MODEL_BYTES > 0
                                ? "pose model (" + std::to_string(HPE_DEFAULT_MODEL_BYTES) + " bytes)"
                                : std::string("no pose model (hpe run needs --model)");
  if (!EmbeddedCascade().empty()) {
    std::printf("compiled in:        %s, cascade (%zu bytes), calibration (%zu bytes: --calib builtin)\n", model.c_str(),
                EmbeddedCascade().size(), EmbeddedCalibration().size());
  } else {
    std::printf("compiled in:        %s (cascade and calibration from files)\n", model.c_str());
  }
  std::printf("self-test hash:     0x%08x (core arithmetic, 4096 rounds)\n", CoreSelfTestHash(4096));
  return cli::kExitOk;
}

}  // namespace hpe::tools
