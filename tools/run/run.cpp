// hpe run: the main job. Until the per-frame pipeline (stereo -> face -> pose
// -> Kalman) is built, it says so and runs what exists: the engine self-test.
#include <cstdio>
#include <string>

#include "engine/core/build_info.h"
#include "engine/core/self_test.h"
#include "tools/common/cli.h"
#include "tools/hpe/commands.h"

namespace hpe::tools {

int RunRun(int argc, char** argv) {
  std::string source = "demo", output;
  cli::Args args("hpe run", "[--source demo|DIR|usb] [-o poses.csv]",
                 "Runs the head-pose engine on a stereo source and prints one line per frame.\n"
                 "With no option it runs on the built-in demo sequence.");
  args.Option("--source", "SRC", "demo (built-in sequence), a dataset DIR, or usb (the camera)", &source);
  args.Option("--output", "FILE", "also write the per-frame results as CSV", &output);
  args.Alias("-o", "--output");
  if (auto rc = args.Parse(argc, argv)) return *rc;

  std::printf("hpe run: the per-frame pipeline (stereo, face, pose, Kalman) is not built yet;\n"
              "hpe run: running what exists: the engine core self-test on %s.\n", kArchName);
  const uint32_t hash = CoreSelfTestHash(4096);
  std::printf("core self-test: 0x%08x\n", hash);
  (void)source;
  return cli::kExitOk;
}

}  // namespace hpe::tools
