// hpe detect IMAGE [-o faces.csv]: faces found by the engine's fixed-point
// Viola-Jones cascade (engine/face/detect.h) on a PGM/PPM image; with --skin,
// the whole face stage (depth check, skin model, blobs, head) on a stereo
// frame, drawn as pictures.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "engine/core/arena.h"
#include "engine/face/cascade.h"
#include "engine/face/detect.h"
#include "engine/face/face_tracker.h"
#include "engine/pipeline/pipeline.h"
#include "engine/stereo/calibration.h"
#include "engine/stereo/stereo_matcher.h"
#include "tools/common/blob_file.h"
#include "tools/lib/calib/calib_file.h"
#include "tools/lib/cascade/haar_cascade.h"
#include "hal/clock/clock.h"
#include "tools/common/cli.h"
#include "tools/common/image_io.h"
#include "tools/hpe/commands.h"

namespace hpe::tools {
namespace {

hpe::hal::ClockPosix g_clock;  // the clock of hal/clock, as on the board

face::Cascade g_cascade;
WithScratch<face::FaceDetector> g_detector;
WithScratch<stereo::StereoMatcher> g_matcher;
WithScratch<face::FaceTracker> g_tracker;
stereo::Calibration g_calib;

struct SkinOptions {
  std::string prefix, right, colour, calib;
  int32_t disparities = 64, block = 9;
};

// The face stage on one rectified stereo frame: engine disparity, the depth
// check of each detection, the skin model seeded by the best one, the head.
// Writes PREFIX_skin.png (p(skin) map, Q0.8 as gray), PREFIX_head.png (left
// colour; skin mask dimmed in, head mask green, detections yellow, head box
// green) and PREFIX_disparity.png.
int RunSkin(const SkinOptions& o, const std::string& image_path, const io::Image& gray,
            const face::FaceDetections& faces) {
  std::string err;
  io::Image right, colour;
  if (!io::ReadPnm(o.right, &right, &err, 1) || !io::ReadPnm(o.colour.empty() ? image_path : o.colour, &colour, &err, 3)) {
    std::fprintf(stderr, "hpe detect: %s\n", err.c_str());
    return cli::kExitFailure;
  }
  if (right.width != gray.width || right.height != gray.height || colour.width != gray.width ||
      colour.height != gray.height) {
    std::fprintf(stderr, "hpe detect: the left, right and colour images must have one size (%dx%d)\n", gray.width,
                 gray.height);
    return cli::kExitFailure;
  }
  std::vector<uint8_t> blob;
  if (!calib::LoadCalibrationFileAsBlob(o.calib, &blob, &err)) {
    std::fprintf(stderr, "hpe detect: %s\n", err.c_str());
    return cli::kExitFailure;
  }
  Refusal why;
  Status st = stereo::ParseCalibrationBlob(blob, &g_calib, &why);
  if (st != Status::kOk) {
    std::fprintf(stderr, "hpe detect: %s: calibration refused (%s)\n", o.calib.c_str(), tools::RefusalText(st, why).c_str());
    return cli::kExitFailure;
  }
  if (!g_calib.rectified_input) {
    std::fprintf(stderr, "hpe detect: --skin needs a rectified pair (calibration with rectified 1)\n");
    return cli::kExitFailure;
  }
  if (g_calib.width != gray.width || g_calib.height != gray.height) {
    std::fprintf(stderr, "hpe detect: the calibration is for %dx%d, the images are %dx%d\n", g_calib.width,
                 g_calib.height, gray.width, gray.height);
    return cli::kExitFailure;
  }
  stereo::MatcherParams mp;
  mp.num_disparities = o.disparities;
  mp.block_size = o.block;
  st = g_matcher.Init(mp);
  if (st != Status::kOk) {
    std::fprintf(stderr, "hpe detect: stereo parameters refused (%s)\n", StatusName(st));
    return cli::kExitUsage;
  }
  const int w = gray.width, h = gray.height;
  std::vector<int16_t> disp(static_cast<size_t>(w) * h);
  st = g_matcher.Compute(ConstGrayView(gray.pixels.data(), w, h), ConstGrayView(right.pixels.data(), w, h),
                         ImageView<int16_t>(disp.data(), w, h), GrayView(), nullptr);
  const CameraGeometry geo = stereo::GeometryOf(g_calib);
  face::FaceTrackerParams tp;
  if (st == Status::kOk) st = g_tracker.Init(tp, geo);
  std::vector<Rect> boxes;
  for (int32_t i = 0; i < faces.count; ++i) {
    const Rect& f = faces.faces[i];
    boxes.push_back(Rect{f.x, f.y, f.w, f.h});
    int32_t z = 0;
    face::FaceCheck check = face::FaceCheck::kNoDepth;
    (void)face::VerifyFaceByDepth(boxes.back(), DisparityView{ImageView<const int16_t>(disp.data(), w, h), stereo::kInvalidDisparity},
                                  geo, tp.face_check, &z, &check);
    std::fprintf(stderr, "hpe detect: face %d,%d,%d,%d: depth check %s%s\n", f.x, f.y, f.w, f.h,
                 face::FaceCheckName(check), check == face::FaceCheck::kPassed ? (" at " + std::to_string(z) + " mm").c_str() : "");
  }
  face::FaceResult fr;
  if (st == Status::kOk) {
    st = g_tracker.Process(ConstRgbView(reinterpret_cast<const Rgb888*>(colour.pixels.data()), w, h),
                           DisparityView{ImageView<const int16_t>(disp.data(), w, h), stereo::kInvalidDisparity}, boxes, &fr);
  }
  if (st != Status::kOk) {
    std::fprintf(stderr, "hpe detect: face stage failed (%s)\n", StatusName(st));
    return cli::kExitFailure;
  }
  if (!fr.model_built) {
    std::fprintf(stderr, "hpe detect: no detection passed the depth check: no skin model\n");
  } else if (fr.source != face::HeadSource::kSkin) {
    std::fprintf(stderr, "hpe detect: skin model built; no blob fits the head model\n");
  }
  if (!fr.head_found) {
    std::fprintf(stderr, "hpe detect: no head (depth silhouette: %s)\n",
                 face::DepthHeadCheckName(g_tracker.depth_head().last_check()));
  } else {
    std::fprintf(stderr,
                 "hpe detect: head %d,%d,%d,%d at %d mm (x %d, y %d mm): %dx%d mm, %d cm2, confidence %d/255, "
                 "from the %s\n",
                 fr.blob.x, fr.blob.y, fr.blob.w, fr.blob.h, fr.head.distance_mm, fr.head.center_x_mm,
                 fr.head.center_y_mm, fr.head.width_mm, fr.head.height_mm, fr.head.area_mm2 / 100, fr.head.confidence,
                 fr.source == face::HeadSource::kSkin ? "skin colour model" : "depth silhouette");
  }

  // Pictures.
  const ConstGrayView prob = g_tracker.probability_map(), closed = g_tracker.skin_mask(), head = g_tracker.head_mask();
  const bool have_maps = fr.model_built && prob.width() == w && prob.height() == h;
  io::Image pm;
  pm.width = w;
  pm.height = h;
  pm.channels = 1;
  pm.pixels.assign(static_cast<size_t>(w) * h, 0);
  io::Image hi = colour;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      uint8_t* q = hi.row(y) + 3 * x;
      if (have_maps) {
        pm.row(y)[x] = prob.At(x, y);
        if (closed.At(x, y) == 0) {
          for (int c = 0; c < 3; ++c) q[c] = static_cast<uint8_t>(q[c] / 3);
        }
        if (fr.head_found && head.At(x, y) != 0) {
          q[0] = static_cast<uint8_t>(q[0] / 2);
          q[1] = static_cast<uint8_t>(q[1] / 2 + 120);
          q[2] = static_cast<uint8_t>(q[2] / 2);
        }
      }
    }
  }
  for (const Rect& b : boxes) io::DrawBox(&hi, b.x, b.y, b.w, b.h, 255, 220, 0);
  if (fr.head_found) io::DrawBox(&hi, fr.blob.x, fr.blob.y, fr.blob.w, fr.blob.h, 0, 255, 0);
  io::FloatImage fd;
  fd.width = w;
  fd.height = h;
  fd.data.resize(disp.size());
  for (size_t i = 0; i < disp.size(); ++i) {
    fd.data[i] = disp[i] == stereo::kInvalidDisparity ? INFINITY : static_cast<float>(disp[i]) / 16.0f;
  }
  if (!io::WritePng(o.prefix + "_skin.png", pm, &err) || !io::WritePng(o.prefix + "_head.png", hi, &err) ||
      !io::WritePng(o.prefix + "_disparity.png", io::ColorizeDisparity(fd), &err)) {
    std::fprintf(stderr, "hpe detect: %s\n", err.c_str());
    return cli::kExitFailure;
  }
  std::fprintf(stderr, "hpe detect: wrote %s_skin.png, %s_head.png, %s_disparity.png\n", o.prefix.c_str(),
               o.prefix.c_str(), o.prefix.c_str());
  return cli::kExitOk;
}

}  // namespace

int RunDetect(int argc, char** argv) {
  std::string image_path, out, cascade_path;
  double scale_factor = 1.1;
  int32_t min_size = 0, max_size = 0, repeat = 0;
  face::DetectParams p;  // the options write into the detector's parameters
  p.min_neighbors = 3;
  cli::Args args("hpe detect", "IMAGE [-o faces.csv] [options]",
                 "Prints x,y,w,h of every face the engine's integer Viola-Jones cascade finds in a PGM/PPM "
                 "image (colour is converted to gray). Defaults are OpenCV detectMultiScale's.");
  args.Positional("IMAGE", "PGM (P5) or PPM (P6) image, at most 640x480", &image_path);
  args.Option("--output", "FILE", "also write the faces as CSV (header x,y,w,h,neighbors)", &out);
  args.Alias("-o", "--output");
  args.Option("--cascade", "FILE", "cascade blob (hpe cascade) or OpenCV XML; default " +
                                       DefaultFrontalFaceCascadePath(),
              &cascade_path);
  args.Option("--scale-factor", "F", "pyramid step (default 1.1; from 1.01: the work grows as 1 / (1 - F^-2))", &scale_factor, 1.01, 4.0);
  args.Option("--min-neighbors", "N", "detections a face needs, 0 = raw windows (default 3)", &p.min_neighbors, 0,
              1000);
  args.Option("--min-size", "PX", "smallest face side (default 0 = the cascade window)", &min_size, 0, 640);
  args.Option("--max-size", "PX", "largest face side (default 0 = the image)", &max_size, 0, 640);
  args.Option("--repeat", "N", "run N times and print the median time as detect_ms=VALUE on stderr", &repeat, 0,
              100000);
  SkinOptions skin;
  args.Option("--skin", "PREFIX",
              "also run the face stage on a stereo frame (IMAGE = left; needs --right and --calib): "
              "PREFIX_skin.png (p(skin)), PREFIX_head.png (skin and head masks), PREFIX_disparity.png",
              &skin.prefix);
  args.Option("--right", "FILE", "--skin: the right image of the rectified pair (PGM/PPM)", &skin.right);
  args.Option("--colour", "FILE", "--skin: the left colour image (PPM) [default: IMAGE]", &skin.colour);
  args.Option("--calib", "FILE", "--skin: calibration, SVS .ini or blob (hpe calib), rectified 1", &skin.calib);
  args.Option("--disparities", "N", "--skin: disparity search range (multiple of 16)", &skin.disparities, 16, 128);
  if (auto rc = args.Parse(argc, argv)) return *rc;
  if (!skin.prefix.empty() && (skin.right.empty() || skin.calib.empty())) {
    return args.UsageError("--skin needs --right FILE and --calib FILE");
  }
  if (skin.prefix.empty() && (!skin.right.empty() || !skin.calib.empty() || !skin.colour.empty())) {
    return args.UsageError("--right, --colour and --calib go with --skin");
  }
  if (skin.disparities % 16 != 0) return args.UsageError("--disparities must be a multiple of 16");
  if (min_size > 0 && max_size > 0 && min_size > max_size) {
    return args.UsageError("--min-size " + std::to_string(min_size) + " is larger than --max-size " +
                           std::to_string(max_size));
  }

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
  Refusal why;
  Status s = face::LoadCascadeBlob(blob, &g_cascade, &why);
  if (s != Status::kOk) {
    std::fprintf(stderr, "hpe detect: %s: cascade refused (%s)\n", cascade_path.c_str(), tools::RefusalText(s, why).c_str());
    return cli::kExitFailure;
  }
  p.scale_factor_q24 = static_cast<uint32_t>(std::llround(scale_factor * 16777216.0));
  p.min_width = p.min_height = min_size;
  p.max_width = p.max_height = max_size;
  s = g_detector.Init(&g_cascade, p);
  if (s != Status::kOk) {
    std::fprintf(stderr, "hpe detect: bad parameters (%s)\n", StatusName(s));
    return cli::kExitUsage;
  }
  const ConstGrayView view(img.pixels.data(), img.width, img.height);
  static face::FaceDetections faces;
  std::vector<double> ms;
  const int32_t runs = repeat > 0 ? repeat : 1;
  for (int32_t i = 0; i < runs; ++i) {
    const int64_t t0 = g_clock.NowMicros();
    s = g_detector.Detect(view, &faces);
    ms.push_back(static_cast<double>(g_clock.NowMicros() - t0) / 1000.0);
    if (s != Status::kOk) {
      std::fprintf(stderr, "hpe detect: detection failed (%s)\n", StatusName(s));
      return cli::kExitFailure;
    }
  }
  std::string csv = "x,y,w,h,neighbors\n";
  for (int32_t i = 0; i < faces.count; ++i) {
    const Rect& r = faces.faces[i];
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
  if (!skin.prefix.empty()) return RunSkin(skin, image_path, img, faces);
  return cli::kExitOk;
}

}  // namespace hpe::tools
