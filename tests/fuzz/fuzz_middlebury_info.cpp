// Fuzz target for the Middlebury set's info.txt rule (tools/lib/stereo/stereo_eval.h ParseGtScale).
#include <cstdlib>
#include <string>

#include "tests/fuzz/fuzz_target.h"
#include "tools/lib/stereo/stereo_eval.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  int scale = 0;
  std::string err;
  if (hpe::tools::stereo::ParseGtScale(text, &scale, &err)) {
    if (scale < 1 || scale > 256) std::abort();
  } else if (err.empty()) {
    std::abort();
  }
  return 0;
}

std::vector<std::vector<uint8_t>> FuzzSeeds() {
  const std::string a = "set: tsukuba\nimage size: 384 x 288\nGT scale: disparity = value / 16\n";
  const std::string b = "GT scale: disparity = value / 4\r\nndisp 64\n";
  return {{a.begin(), a.end()}, {b.begin(), b.end()}};
}
