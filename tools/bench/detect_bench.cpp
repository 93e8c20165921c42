// hpe-bench-detect [IMAGE ...] [--repeat N] [--scale-factor F] [--min-neighbors N] [--min-size PX]
// Times the engine's fixed-point Viola-Jones against OpenCV's
// CascadeClassifier::detectMultiScale (same cascade XML, same parameters,
// cv::setNumThreads(1)) on 640x480 gray images, and reports the time ratio and
// the detection agreement (IoU >= 0.5). Without images: the photos of
// ../shared/data/heads resized to 640x480.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include "engine/core/arena.h"
#include "engine/face/cascade.h"
#include "engine/face/detect.h"
#include "tools/common/face_compare.h"
#include "tools/lib/cascade/haar_cascade.h"
#include "hal/clock/clock.h"
#include "tools/common/cli.h"

namespace {

hpe::hal::ClockPosix g_clock;  // the clock of hal/clock, as on the board

hpe::face::Cascade g_cascade;
hpe::WithScratch<hpe::face::FaceDetector> g_detector;
hpe::face::FaceDetections g_faces;

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

namespace {
int BenchMain(int argc, char** argv) {
  using namespace hpe;
  std::vector<std::string> images;
  std::string cascade_xml = tools::DefaultFrontalFaceCascadePath();
  int32_t repeat = 5, min_neighbors = 3, min_size = 0;
  double scale_factor = 1.1;
  cli::Args args("hpe-bench-detect", "[IMAGE ...] [options]",
                 "Engine Viola-Jones vs OpenCV detectMultiScale, single thread, 640x480.");
  args.Rest(&images);
  args.Option("--cascade", "FILE.xml", "OpenCV cascade XML (default frontalface_default)", &cascade_xml);
  args.Option("--repeat", "N", "timed runs per image and detector (median)", &repeat, 1, 1000);
  args.Option("--scale-factor", "F", "pyramid step (1.01..4)", &scale_factor, 1.01, 4.0);
  args.Option("--min-neighbors", "N", "grouping threshold", &min_neighbors, 0, 1000);
  args.Option("--min-size", "PX", "smallest face side", &min_size, 0, 640);
  if (auto rc = args.Parse(argc, argv)) return *rc;
  if (images.empty()) {
    const char* env = std::getenv("HPE_SHARED_DATA");
    const std::string root = env && *env ? env : HPE_DEFAULT_SHARED_DATA;
    for (const char* f : {"heads/face_photos/astronaut.png", "heads/face_photos/camera.png",
                          "heads/face_photos/messi5.jpg"}) {
      images.push_back(root + "/" + f);
    }
    const std::string aflw = root + "/heads/aflw2000_subset";
    if (std::filesystem::is_directory(aflw)) {
      std::vector<std::string> a;
      for (const auto& e : std::filesystem::directory_iterator(aflw)) {
        if (e.path().extension() == ".jpg") a.push_back(e.path().string());
      }
      std::sort(a.begin(), a.end());
      images.insert(images.end(), a.begin(), a.end());
    }
  }
  cv::setNumThreads(1);
  cv::CascadeClassifier cvc;
  if (!cvc.load(cascade_xml)) {
    std::fprintf(stderr, "hpe-bench-detect: OpenCV cannot load %s\n", cascade_xml.c_str());
    return 1;
  }
  std::vector<uint8_t> blob;
  std::string err;
  if (!tools::LoadCascadeFileAsBlob(cascade_xml, &blob, &err)) {
    std::fprintf(stderr, "hpe-bench-detect: %s\n", err.c_str());
    return 1;
  }
  if (face::LoadCascadeBlob(blob, &g_cascade) != Status::kOk) {
    std::fprintf(stderr, "hpe-bench-detect: engine refuses the cascade\n");
    return 1;
  }
  face::DetectParams p;
  p.scale_factor_q24 = static_cast<uint32_t>(std::llround(scale_factor * 16777216.0));
  p.min_neighbors = min_neighbors;
  p.min_width = p.min_height = min_size;
  if (g_detector.Init(&g_cascade, p) != Status::kOk) {
    std::fprintf(stderr, "hpe-bench-detect: bad parameters\n");
    return 2;
  }
  double total_e = 0, total_o = 0;
  int ref = 0, matched = 0, extra = 0, n_images = 0;
  std::printf("%-40s %9s %9s %6s %4s %4s %5s\n", "image (640x480 gray)", "engine_ms", "opencv_ms", "ratio", "cv",
              "eng", "match");
  for (const std::string& path : images) {
    cv::Mat src = cv::imread(path, cv::IMREAD_GRAYSCALE);
    if (src.empty()) {
      std::fprintf(stderr, "hpe-bench-detect: cannot read %s\n", path.c_str());
      return 1;
    }
    cv::Mat gray;
    cv::resize(src, gray, cv::Size(640, 480), 0, 0, cv::INTER_AREA);
    const ConstGrayView view(gray.ptr<uint8_t>(), gray.cols, gray.rows, static_cast<int32_t>(gray.step));
    std::vector<double> te, to;
    std::vector<cv::Rect> cv_faces;
    for (int32_t r = 0; r < repeat; ++r) {
      int64_t t0 = g_clock.NowMicros();
      if (g_detector.Detect(view, &g_faces) != Status::kOk) {
        std::fprintf(stderr, "hpe-bench-detect: engine detection failed\n");
        return 1;
      }
      te.push_back((g_clock.NowMicros() - t0) / 1000.0);
      t0 = g_clock.NowMicros();
      cvc.detectMultiScale(gray, cv_faces, scale_factor, min_neighbors, 0, cv::Size(min_size, min_size));
      to.push_back((g_clock.NowMicros() - t0) / 1000.0);
    }
    std::vector<tools::Box> a, b;
    for (const cv::Rect& r : cv_faces) a.push_back({r.x, r.y, r.width, r.height});
    for (int32_t i = 0; i < g_faces.count; ++i) {
      const auto& f = g_faces.faces[i];
      b.push_back({f.x, f.y, f.w, f.h});
    }
    const tools::MatchCount m = tools::MatchBoxes(a, b);
    const double me = Median(te), mo = Median(to);
    total_e += me;
    total_o += mo;
    ref += m.reference;
    matched += m.matched;
    extra += m.extra();
    ++n_images;
    std::printf("%-40s %9.2f %9.2f %6.3f %4d %4d %5d\n", std::filesystem::path(path).filename().c_str(), me, mo,
                me / mo, m.reference, m.test, m.matched);
  }
  std::printf("images=%d engine_ms=%.2f opencv_ms=%.2f ratio=%.3f\n", n_images, total_e, total_o, total_e / total_o);
  std::printf("opencv_faces=%d matched=%d (%.1f%%) engine_extra=%d (%.1f%%)\n", ref, matched,
              ref ? 100.0 * matched / ref : 100.0, extra, ref ? 100.0 * extra / ref : 0.0);
  return 0;
}
}  // namespace

int main(int argc, char** argv) { return hpe::cli::GuardedMain("hpe-bench-detect", BenchMain, argc, argv); }
