// Fuzz target for the engine's cascade blob parser (engine/face/cascade.h):
// whatever the bytes, the parser refuses or accepts without reading outside
// the input, and an accepted cascade runs on an image without overflow
// (UBSan) or out-of-bounds access (ASan).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "engine/core/arena.h"
#include "engine/core/blob.h"
#include "engine/face/cascade.h"
#include "engine/face/detect.h"
#include "tests/face/synthetic_cascade.h"
#include "tests/fuzz/fuzz_target.h"
#include "tools/lib/cascade/haar_cascade.h"

namespace {

hpe::face::Cascade g_cascade;
hpe::WithScratch<hpe::face::FaceDetector> g_detector;
hpe::face::FaceDetections g_faces;

void Run() {
  static uint8_t img[40 * 36];
  for (int i = 0; i < 40 * 36; ++i) img[i] = static_cast<uint8_t>((i * 37) ^ (i >> 3));
  hpe::face::DetectParams p;
  p.min_neighbors = 1;
  p.scale_factor_q24 = 3u << 23;  // 1.5
  if (g_detector.Init(&g_cascade, p) != hpe::Status::kOk) std::abort();
  if (g_detector.Detect(hpe::ConstGrayView(img, 40, 36), &g_faces) != hpe::Status::kOk) std::abort();
  if (g_faces.count < 0 || g_faces.count > hpe::face::kMaxFaces) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::span<const uint8_t> in(data, size);
  if (hpe::face::ParseCascadePayload(in, &g_cascade) == hpe::Status::kOk) Run();
  if (hpe::face::LoadCascadeBlob(in, &g_cascade) == hpe::Status::kOk) Run();
  return 0;
}

std::vector<std::vector<uint8_t>> FuzzSeeds() {
  const std::vector<uint8_t> blob = hpe::test::SyntheticCascadeBlob();
  if (blob.empty()) std::abort();
  const std::vector<uint8_t> payload(blob.begin() + hpe::kBlobHeaderBytes, blob.end());
  return {blob, payload, std::vector<uint8_t>(hpe::face::kCascadeHeaderBytes, 0)};
}
