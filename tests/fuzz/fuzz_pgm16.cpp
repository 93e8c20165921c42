// Fuzz target for the 16-bit PGM reader (tools/common/image_io.h DecodePgm16).
#include <cstdlib>
#include <string>

#include "tests/fuzz/fuzz_target.h"
#include "tools/common/image_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<uint8_t> bytes(data, data + size);
  hpe::io::Image16 img;
  std::string err;
  if (hpe::io::DecodePgm16(bytes, "fuzz.pgm", &img, &err)) {
    if (img.width <= 0 || img.height <= 0 || img.pixels.size() != static_cast<size_t>(img.width) * img.height) {
      std::abort();
    }
  } else if (err.empty()) {
    std::abort();
  }
  return 0;
}

std::vector<std::vector<uint8_t>> FuzzSeeds() {
  std::string wide = "P5\n3 2\n65535\n";
  for (int i = 0; i < 6; ++i) wide += std::string{static_cast<char>(i), static_cast<char>(0x40 + i)};
  const std::string narrow = std::string("P5\n# c\n3 2\n1\n") + std::string("\x00\x01\x01\x00\x01\x00", 6);
  return {{wide.begin(), wide.end()}, {narrow.begin(), narrow.end()}};
}
