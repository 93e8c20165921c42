// Fuzz target for the dataset frames.csv parser (tools/common/dataset.h):
// any bytes are parsed or refused with a message; accepted rows name files
// inside the dataset directory only.
#include <cstdlib>
#include <string>

#include "tests/fuzz/fuzz_target.h"
#include "tools/common/dataset.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<hpe::dataset::FrameRecord> frames;
  std::string err;
  if (hpe::dataset::ParseFramesCsv(text, "/d", &frames, &err)) {
    if (frames.empty()) std::abort();
    for (const hpe::dataset::FrameRecord& f : frames) {
      for (const std::string* p : {&f.left, &f.right, &f.colour}) {
        if (p->rfind("/d/", 0) != 0 || p->find("..") != std::string::npos) std::abort();
      }
    }
  } else if (err.empty()) {
    std::abort();
  }
  return 0;
}

std::vector<std::vector<uint8_t>> FuzzSeeds() {
  const std::string a =
      "frame,time_us,left,right,colour,disparity,mask,pan,tilt,roll,x_mm,y_mm,z_mm,person,lighting\n"
      "0,0,left/0.pgm,right/0.pgm,colour/0.ppm,disparity/0.pfm,mask/0.pgm,1.5,-2,0,10,20,2000,3,lamp\n"
      "1,66667,left/1.pgm,right/1.pgm,colour/1.ppm,,,,,,,,,-1,daylight\n";
  const std::string b = "frame,time_us,left,right,colour\n0,0,l.pgm,r.pgm,c.ppm\r\n";
  return {{a.begin(), a.end()}, {b.begin(), b.end()}};
}
