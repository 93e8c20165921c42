// Fuzz target for the calibration payload and blob parsers
// (engine/stereo/calibration.h): any bytes are refused with a status or
// parsed into views that lie inside the input; parsed tables are then applied
// (any remap entry must be a safe coordinate).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "engine/stereo/calibration.h"
#include "engine/stereo/rectify.h"
#include "tests/fuzz/fuzz_target.h"
#include "tools/common/blob_file.h"
#include "tools/lib/calib/remap.h"

namespace {

uint8_t g_src[hpe::kMaxImageWidth * hpe::kMaxImageHeight];
uint8_t g_dst[2][hpe::kMaxImageWidth * hpe::kMaxImageHeight];

bool Inside(std::span<const uint8_t> part, const uint8_t* data, size_t size) {
  return part.empty() || (part.data() >= data && part.data() + part.size() <= data + size);
}

void Exercise(const hpe::stereo::Calibration& c, const uint8_t* data, size_t size) {
  if (c.width <= 0 || c.height <= 0 || c.width > hpe::kMaxImageWidth || c.height > hpe::kMaxImageHeight) {
    std::abort();
  }
  if (!Inside(c.left.bytes, data, size) || !Inside(c.right.bytes, data, size)) std::abort();
  if (!c.rectified_input && (!c.left.IsValid() || !c.right.IsValid())) std::abort();
  for (int32_t i = 0; i < c.width * c.height; ++i) g_src[i] = static_cast<uint8_t>(i * 37);
  const hpe::ConstGrayView in(g_src, c.width, c.height);
  if (hpe::stereo::RectifyStereo(c, in, in, hpe::GrayView(g_dst[0], c.width, c.height),
                                 hpe::GrayView(g_dst[1], c.width, c.height)) != hpe::Status::kOk) {
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::span<const uint8_t> in(data, size);
  hpe::stereo::Calibration c;
  if (hpe::stereo::ParseCalibrationPayload(in, &c) == hpe::Status::kOk) Exercise(c, data, size);
  hpe::stereo::Calibration b;
  if (hpe::stereo::ParseCalibrationBlob(in, &b) == hpe::Status::kOk) Exercise(b, data, size);
  return 0;
}

std::vector<std::vector<uint8_t>> FuzzSeeds() {
  std::vector<std::vector<uint8_t>> seeds;
  for (bool rectified : {false, true}) {
    hpe::calib::CalibrationPayload p;
    p.width = 12;
    p.height = 9;
    p.rectified_input = rectified;
    p.swap_inputs = rectified;
    p.focal_px = 515.3;
    p.baseline_mm = 89.1;
    p.cx_left = 6.2;
    p.cy = 4.4;
    p.cx_right = 6.9;
    if (!rectified) {
      p.left_table = hpe::calib::IdentityTable(12, 9);
      p.right_table = hpe::calib::IdentityTable(12, 9);
      for (size_t i = 0; i < p.right_table.size(); i += 7) p.right_table[i] ^= 0x5a;  // odd coordinates
    }
    const std::vector<uint8_t> payload = hpe::calib::EncodeCalibrationPayload(p);
    seeds.push_back(payload);
    seeds.push_back(hpe::tools::MakeBlob(hpe::BlobKind::kCalibration, hpe::stereo::kCalibrationPayloadVersion,
                                         payload));
  }
  return seeds;
}
