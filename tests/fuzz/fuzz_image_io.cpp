// Fuzz target for the PGM/PPM and PFM decoders (tools/common/image_io.h).
#include <cstdlib>
#include <string>

#include "tests/fuzz/fuzz_target.h"
#include "tools/common/image_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<uint8_t> bytes(data, data + size);
  std::string err;
  hpe::io::Image img;
  if (hpe::io::DecodePnm(bytes, &img, &err, 0)) {
    if (img.pixels.size() != static_cast<size_t>(img.width) * img.height * img.channels) std::abort();
  }
  (void)hpe::io::DecodePnm(bytes, &img, &err, 1);
  hpe::io::FloatImage f;
  if (hpe::io::DecodePfm(bytes, &f, &err)) {
    if (f.data.size() != static_cast<size_t>(f.width) * f.height) std::abort();
  }
  return 0;
}

std::vector<std::vector<uint8_t>> FuzzSeeds() {
  const std::string pgm = std::string("P5\n# c\n3 2\n255\n") + std::string(6, '\x10');
  const std::string ppm = std::string("P6\n2 2\n255\n") + std::string(12, '\x20');
  const std::string pfm = std::string("Pf\n2 1\n-1\n") + std::string(8, '\0');
  return {{pgm.begin(), pgm.end()}, {ppm.begin(), ppm.end()}, {pfm.begin(), pfm.end()}};
}
