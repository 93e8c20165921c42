// hpe detect IMAGE [-o faces.csv]: faces found by the engine's fixed-point
// Viola-Jones cascade (engine/face/detect.h) on a PGM/PPM image.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "engine/face/cascade.h"
#include "engine/face/detect.h"
#include "tools/cascade/haar_cascade.h"
#include "tools/common/cli.h"
#include "tools/common/image_io.h"
#include "tools/hpe/commands.h"

namespace hpe::tools {
namespace {

face::Cascade g_cascade;
face::FaceDetector g_detector;

}  // namespace

int RunDetect(int argc, char** argv) {
  std::string image_path, out, cascade_path;
  double scale_factor = 1.1;
  int64_t min_neighbors = 3, min_size = 0, max_size = 0, repeat = 0;
  cli::Args args("hpe detect", "IMAGE [-o faces.csv] [options]",
                 "Prints x,y,w,h of every face the engine's integer Viola-Jones cascade finds in a PGM/PPM "
                 "image (colour is converted to gray). Defaults are OpenCV detectMultiScale's.");
  args.Positional("IMAGE", "PGM (P5) or PPM (P6) image, at most 640x480", &image_path);
  args.Option("--output", "FILE", "also write the faces as CSV (header x,y,w,h,neighbors)", &out);
  args.Alias("-o", "--output");
  args.Option("--cascade", "FILE", "cascade blob (hpe cascade) or OpenCV XML; default " +
                                       DefaultFrontalFaceCascadePath(),
              &cascade_path);
  args.Option("--scale-factor", "F", "pyramid step (default 1.1)", &scale_factor, 1.0001, 4.0);
  args.Option("--min-neighbors", "N", "detections a face needs, 0 = raw windows (default 3)", &min_neighbors, 0,
              1000);
  args.Option("--min-size", "PX", "smallest face side (default 0 = the cascade window)", &min_size, 0, 640);
  args.Option("--max-size", "PX", "largest face side (default 0 = the image)", &max_size, 0, 640);
  args.Option("--repeat", "N", "run N times and print the median time as detect_ms=VALUE on stderr", &repeat, 0,
              100000);
  if (auto rc = args.Parse(argc, argv)) return *rc;

  io::Image img;
  std::string err;
  if (!io::ReadPnm(image_path, &img, &err, 1)) {
    std::fprintf(stderr, "hpe detect: %s\n", err.c_str());
    return cli::kExitFailure;
  }
  if (img.width > kMaxImageWidth || img.height > kMaxImageHeight) {
    std::fprintf(stderr, "hpe detect: %s is %dx%d, larger than the engine's %dx%d\n", image_path.c_str(), img.width,
                 img.height, kMaxImageWidth, kMaxImageHeight);
    return cli::kExitFailure;
  }
  if (cascade_path.empty()) cascade_path = DefaultFrontalFaceCascadePath();
  std::vector<uint8_t> blob;
  if (!LoadCascadeFileAsBlob(cascade_path, &blob, &err)) {
    std::fprintf(stderr, "hpe detect: %s\n", err.c_str());
    return cli::kExitFailure;
  }
  Status s = face::LoadCascadeBlob(blob, &g_cascade);
  if (s != Status::kOk) {
    std::fprintf(stderr, "hpe detect: %s: cascade refused (%s)\n", cascade_path.c_str(), StatusName(s));
    return cli::kExitFailure;
  }
  face::DetectParams p;
  p.scale_factor_q24 = static_cast<uint32_t>(std::llround(scale_factor * 16777216.0));
  p.min_neighbors = static_cast<int32_t>(min_neighbors);
  p.min_width = p.min_height = static_cast<int32_t>(min_size);
  p.max_width = p.max_height = static_cast<int32_t>(max_size);
  s = g_detector.Init(&g_cascade, p);
  if (s != Status::kOk) {
    std::fprintf(stderr, "hpe detect: bad parameters (%s)\n", StatusName(s));
    return cli::kExitUsage;
  }
  const ConstGrayView view(img.pixels.data(), img.width, img.height);
  static face::FaceDetections faces;
  std::vector<double> ms;
  const int64_t runs = repeat > 0 ? repeat : 1;
  for (int64_t i = 0; i < runs; ++i) {
    const int64_t t0 = cli::MonotonicMicros();
    s = g_detector.Detect(view, &faces);
    ms.push_back(static_cast<double>(cli::MonotonicMicros() - t0) / 1000.0);
    if (s != Status::kOk) {
      std::fprintf(stderr, "hpe detect: detection failed (%s)\n", StatusName(s));
      return cli::kExitFailure;
    }
  }
  std::string csv = "x,y,w,h,neighbors\n";
  for (int32_t i = 0; i < faces.count; ++i) {
    const face::FaceRect& r = faces.faces[i];
    std::printf("%d,%d,%d,%d\n", r.x, r.y, r.w, r.h);
    csv += std::to_string(r.x) + "," + std::to_string(r.y) + "," + std::to_string(r.w) + "," + std::to_string(r.h) +
           "," + std::to_string(faces.neighbors[i]) + "\n";
  }
  if (faces.truncated) std::fprintf(stderr, "hpe detect: warning: candidate or face table full, some dropped\n");
  if (repeat > 0) {
    std::sort(ms.begin(), ms.end());
    std::fprintf(stderr, "detect_ms=%.3f\n", ms[ms.size() / 2]);
  }
  if (!out.empty() && !cli::WriteFileAtomic(out, csv.data(), csv.size(), &err)) {
    std::fprintf(stderr, "hpe detect: %s\n", err.c_str());
    return cli::kExitFailure;
  }
  return cli::kExitOk;
}

}  // namespace hpe::tools
