// hpe run: the main job. Feeds a stereo source frame by frame through the
// engine pipeline (engine/pipeline) and prints one line per frame.
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "engine/core/blob.h"
#include "engine/core/build_info.h"
#include "engine/face/cascade.h"
#include "engine/pipeline/pipeline.h"
#include "engine/pose/pose_model.h"
#include "engine/stereo/calibration.h"
#include "hal/camera/replay_camera.h"
#include "hal/camera/usb_camera.h"
#include "hal/clock/clock.h"
#include "hal/gpio/gpio.h"
#include "tools/common/blob_file.h"
#include "tools/lib/engine/engine_setup.h"
#include "tools/common/cli.h"
#include "tools/common/dataset.h"
#include "tools/common/image_io.h"
#include "tools/common/insn_mark.h"
#include "tools/hpe/commands.h"
#include "tools/lib/board/board_file.h"
#include "tools/lib/cascade/haar_cascade.h"
#include "tools/lib/slots/slots.h"

#if HPE_HAVE_DEFAULT_MODEL
// The default pose model (tools/train/models/default_pose.blob), linked in.
extern const uint8_t kDefaultPoseModel[];
extern const size_t kDefaultPoseModel_size;
#endif

namespace hpe::tools {
namespace {

pipeline::Pipeline g_pipeline;  // ~20 MB of engine state: static, as on the board

// The engine's time source: hal::Clock, as the board program uses it (ClockPosix here).
hal::ClockPosix g_clock;
int64_t ClockMicros(void* clock) { return static_cast<hal::Clock*>(clock)->NowMicros(); }
// The same clock with a mark for hpe bench board at each reading (HPE_INSN_MARKS).
int64_t ClockMicrosMarked(void* clock) {
  InsnMark(kMarkClock);
  return static_cast<hal::Clock*>(clock)->NowMicros();
}

bool FileExists(const std::string& p) { return access(p.c_str(), R_OK) == 0; }

// Mean absolute angle error and the thesis' direction recognition rates
// (within 10 and 20 degrees), per angle.
struct AngleErrors {
  struct One {
    int n = 0, within10 = 0, within20 = 0;
    double sum = 0;
    void Add(double e) {
      const double a = std::fabs(e);
      ++n;
      sum += a;
      within10 += a <= 10.0;
      within20 += a <= 20.0;
    }
  };
  int n = 0;
  One pan, tilt, roll;
  void Add(double pan_e, double tilt_e, std::optional<double> roll_e) {
    ++n;
    pan.Add(pan_e);
    tilt.Add(tilt_e);
    if (roll_e) roll.Add(*roll_e);
  }
  static std::string OneText(const char* name, const One& o) {
    if (o.n == 0) return std::string();
    char b[128];
    std::snprintf(b, sizeof b, "%s %.1f deg (%.1f %% within 10, %.1f %% within 20)", name, o.sum / o.n,
                  100.0 * o.within10 / o.n, 100.0 * o.within20 / o.n);
    return b;
  }
  std::string Text() const {
    std::string t = OneText("pan", pan) + ", " + OneText("tilt", tilt);
    if (roll.n > 0) t += ", " + OneText("roll", roll);
    return t;
  }
};

std::string Fmt(const char* f, double v) {
  char b[32];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// One picture per frame, four panels: the rectified left image with the
// Viola-Jones detections (yellow) and the head box (green from the skin
// model, cyan from the depth silhouette; mask tinted),
// the disparity, the skin probability map and the closed skin mask.
bool WriteFramePictures(const std::string& dir, int index, const pipeline::Pipeline& p,
                        const pipeline::PoseResult& r, std::string* error) {
  const ConstGrayView left = p.rectified_left();
  const int w = left.width(), h = left.height();
  io::Image img;
  img.width = 2 * w;
  img.height = 2 * h;
  img.channels = 3;
  img.pixels.assign(static_cast<size_t>(img.width) * img.height * 3, 0);
  auto put = [&](int x, int y, uint8_t cr, uint8_t cg, uint8_t cb) {
    if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
    uint8_t* q = img.row(y) + 3 * x;
    q[0] = cr;
    q[1] = cg;
    q[2] = cb;
  };
  io::FloatImage disp;
  disp.width = w;
  disp.height = h;
  disp.data.resize(static_cast<size_t>(w) * h);
  const ImageView<const int16_t> d = p.disparity();
  const ConstGrayView mask = p.head_mask(), prob = p.tracker().probability_map(), skin = p.tracker().skin_mask();
  const bool have_face = prob.width() == w && prob.height() == h && p.tracker().skin_model().valid();
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const uint8_t g = left.At(x, y);
      const bool in_head = r.head_found && mask.width() == w && mask.At(x, y) != 0;
      put(x, y, in_head ? static_cast<uint8_t>(g / 2) : g, in_head ? static_cast<uint8_t>(g / 2 + 100) : g,
          in_head ? static_cast<uint8_t>(g / 2) : g);
      const int16_t v = d.At(x, y);
      disp.at(x, y) = v == stereo::kInvalidDisparity ? INFINITY : v / 16.0f;
      if (have_face) {
        const uint8_t pv = prob.At(x, y);
        put(x, y + h, pv, pv, pv);
        const uint8_t sv = skin.At(x, y);
        put(x + w, y + h, sv, sv, sv);
      }
    }
  }
  const io::Image cd = io::ColorizeDisparity(disp, static_cast<float>(p.disparity().width() > 0 ? 0 : 1));
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const uint8_t* c = cd.row(y) + 3 * x;
      put(x + w, y, c[0], c[1], c[2]);
    }
  }
  if (r.detector_ran) {
    for (int i = 0; i < p.detections().count; ++i) {
      const Rect& f = p.detections().faces[i];
      io::DrawBox(&img, f.x, f.y, f.w, f.h, 255, 220, 0);
    }
  }
  if (r.head_found) {
    const bool depth = r.head_source == face::HeadSource::kDepth;
    io::DrawBox(&img, r.head_box.x, r.head_box.y, r.head_box.w, r.head_box.h, 0, 255, depth ? 255 : 0);
  }
  // The network's input pattern, 4x, beside the head (or at its left if the
  // head is near the right edge): each half 24 x 32 cells.
  const std::span<const uint8_t> pattern = p.pattern();
  if (r.pose_valid && !pattern.empty()) {
    constexpr int kScale = 4, kCols = 24, kRows = 32;
    const int halves = static_cast<int>(pattern.size()) / (kCols * kRows);
    const int pw = halves * kCols * kScale + (halves - 1) * 4;
    int x0 = r.head_box.x + r.head_box.w + 8;
    if (x0 + pw > w) x0 = std::max(0, r.head_box.x - 8 - pw);
    const int y0 = std::max(0, std::min(r.head_box.y, h - kRows * kScale));
    for (int half = 0; half < halves; ++half) {
      for (int y = 0; y < kRows * kScale; ++y) {
        for (int x = 0; x < kCols * kScale; ++x) {
          const uint8_t v = pattern[static_cast<size_t>(half * kCols * kRows + (y / kScale) * kCols + x / kScale)];
          const int px = x0 + half * (kCols * kScale + 4) + x;
          if (px < w) put(px, y0 + y, v, v, v);  // stays inside the left panel
        }
      }
    }
  }
  char name[64];
  std::snprintf(name, sizeof name, "/frame%04d.png", index);
  return io::WritePng(dir + name, img, error);
}

// One line per skin blob: box, area, depth, real size, body-model cost and
// whether the head selection took it or why not.
// `gate`: the gate the tracker applied in this frame (nullptr: none); Gate()
// after Process() is already the next frame's.
void ExplainBlobs(long long frame, const pipeline::Pipeline& p, const pipeline::PoseResult& r,
                  const face::HeadPrior* gate) {
  const face::FaceTrackerParams& fp = p.tracker().params();  // as the pipeline set them up
  const face::HeadParams& hp = fp.head;
  if (r.detector_ran) {
    const face::FaceDetections& d = p.detections();
    char part[48] = "";
    if (r.scan_part >= 0) {
      std::snprintf(part, sizeof part, " (scan part %d of %d)", r.scan_part + 1, p.scan_parts());
    }
    std::fprintf(stderr, "frame %lld detector%s%s: %d windows scanned, %d faces\n", frame,
                 r.detector_roi ? " (around the head)" : "", part, d.windows_scanned, d.count);
    for (int32_t i = 0; i < p.detections().count; ++i) {
      const Rect& f = p.detections().faces[i];
      int32_t z = 0;
      face::FaceCheck why = face::FaceCheck::kNoDepth;
      (void)face::VerifyFaceByDepth(Rect{f.x, f.y, f.w, f.h}, DisparityView{p.disparity(), stereo::kInvalidDisparity},
                                    p.geometry(), fp.face_check, &z, &why);
      std::fprintf(stderr, "frame %lld face %d box %d,%d,%dx%d: depth check %s", frame, i, f.x, f.y, f.w, f.h,
                   face::FaceCheckName(why));
      if (why == face::FaceCheck::kPassed) std::fprintf(stderr, " at %d mm", z);
      std::fprintf(stderr, "\n");
    }
    const face::SeedReport& seed = p.tracker().seed_report();
    if (seed.passed > 0) {
      std::fprintf(stderr,
                   "frame %lld seed: %d faces passed the depth check, %d refused around a smaller one, %d models "
                   "dropped as implausible; ",
                   frame, seed.passed, seed.contained, seed.implausible);
      if (seed.chosen >= 0) {
        std::fprintf(stderr, "face %d seeded the skin model (skin in its box %.0f %%, in the rest of the frame %.0f %%)\n",
                     seed.chosen, seed.inside_q8 * 100 / 256.0, seed.outside_q8 * 100 / 256.0);
      } else {
        std::fprintf(stderr, "no model (last checked: skin in its box %.0f %%, in the rest %.0f %%)\n",
                     seed.inside_q8 * 100 / 256.0, seed.outside_q8 * 100 / 256.0);
      }
    }
  }
  const face::DepthHeadFinder& depth = p.tracker().depth_head();
  if (r.coarse_head_refused && p.tracker().refused_blob() < 0) {
    std::fprintf(stderr, "frame %lld depth silhouette: a head on the half-size map, refused at full size\n", frame);
  }
  if (r.head_found && r.head_source == face::HeadSource::kDepth) {
    std::fprintf(stderr, "frame %lld depth silhouette box %d,%d,%dx%d at %d mm, template score %.2f: head (no skin head)\n",
                 frame, r.head_box.x, r.head_box.y, r.head_box.w, r.head_box.h, r.head_z_mm,
                 depth.last_score_q8() / 256.0);
  } else if (!r.head_found && fp.depth_fallback) {
    std::fprintf(stderr, "frame %lld depth silhouette: %s (best template score %.2f%s)\n", frame,
                 face::DepthHeadCheckName(depth.last_check()), depth.last_score_q8() / 256.0,
                 gate != nullptr ? ", inside the tracking gate" : "");
  }
  if (!p.tracker().skin_model().valid() && !r.model_built) return;  // no skin model: no blobs this frame
  const std::span<const face::Blob> blobs = p.tracker().blobs();
  for (size_t i = 0; i < blobs.size(); ++i) {
    const face::Blob& b = blobs[i];
    face::HeadCandidate c;
    if (face::ScoreBlob(b, static_cast<int32_t>(i), p.geometry(), hp, &c) != Status::kOk) {
      std::fprintf(stderr, "frame %lld blob %zu box %d,%d,%dx%d area %d: no depth (%d valid pixels)\n", frame, i, b.x,
                   b.y, b.w, b.h, b.area, b.valid_disparity_pixels);
      continue;
    }
    const bool outside = gate != nullptr && !face::InsideGate(c, *gate);
    const char* verdict = c.cost_q16 > (gate != nullptr ? hp.max_cost_gated_q16 : hp.max_cost_q16) ? "cost too high"
                          : c.center_y_mm > hp.max_center_y_mm ? "too low"
                          : outside                                ? "outside the tracking gate"
                          : static_cast<int32_t>(i) == p.tracker().head_blob() ? "the head"
                          : static_cast<int32_t>(i) == p.tracker().refused_blob()
                              ? "the head on the half-size map, refused at full size (its depth did not hold)"
                              : "a worse fit than the head";
    const face::NeckDecision& neck = p.tracker().neck(i);
    char cut[96] = "";
    if (neck.cut != face::NeckCut::kNone) {
      std::snprintf(cut, sizeof cut, ", cut at the neck (%s, %d rows kept, chin step %d mm)",
                    face::NeckCutName(neck.cut), neck.keep_rows, neck.step_mm);
    }
    std::fprintf(stderr,
                 "frame %lld blob %zu box %d,%d,%dx%d area %d%s: z %d mm, %dx%d mm, %d mm2, ratio %.2f, "
                 "centre y %d mm, cost %.2f: %s\n",
                 frame, i, b.x, b.y, b.w, b.h, b.area, cut, c.distance_mm, c.width_mm, c.height_mm, c.area_mm2,
                 c.ratio_q8 / 256.0, c.center_y_mm, c.cost_q16 / 65536.0, verdict);
  }
}

// SIGINT / SIGTERM end a run between frames (the summary and the CSV are
// still written); Grab's timeout bounds the wait. SIGHUP reloads the model,
// calibration and cascade between frames.
volatile std::sig_atomic_t g_stop = 0, g_reload = 0;
void OnStopSignal(int) { g_stop = 1; }
void OnReloadSignal(int) { g_reload = 1; }

// The files the engine runs on: an explicit path (option or configuration
// file), else hpe install's current slot under the state directory, else the
// default (the dataset's or the camera's calibration, the built-in model, the
// default cascade). Resolved again on every reload: `hpe install` may have
// switched a slot.
struct AssetPaths {
  std::string calib, model, cascade;
};
AssetPaths ResolveAssetPaths(const AssetPaths& given, const std::string& state_dir) {
  AssetPaths p = given;
  const auto slot = [&](std::string* path, const char* kind) {
    if (!path->empty() || state_dir.empty()) return;
    const std::string dir = state_dir + "/" + kind;
    if (!slots::CurrentSlot(dir).empty()) *path = dir + "/current";
  };
  slot(&p.calib, "calib");
  slot(&p.model, "model");
  slot(&p.cascade, "cascade");
  return p;
}

// One loaded set: the blobs and what the engine parsed from them (which view
// into the blobs). hpe run keeps two, the running one and the one a reload
// fills; a failed reload leaves the running one untouched.
struct LoadedAssets {
  EngineAssets engine;
  std::vector<uint8_t> model_blob;
  pose::PoseModel model;
  bool has_model = false;
  std::string calib_name, model_name, cascade_name;
};

// Loads `paths` into *out. calib empty: the camera's stored text (cam), else
// fallback_calib (the dataset's calib.ini). model empty: the built-in model
// (with_pose false: none).
bool LoadAssets(const AssetPaths& paths, hal::UsbCamera* cam, const std::string& fallback_calib, bool with_pose,
                LoadedAssets* out, std::string* error) {
  out->has_model = false;
  out->model_blob.clear();
  const std::span<const uint8_t> builtin = EmbeddedCalibration();
  if (paths.calib == "builtin") {
    if (builtin.empty()) {
      *error = "--calib builtin: this build has no calibration compiled in (cmake -DHPE_EMBED_ASSETS=ON)";
      return false;
    }
    out->calib_name = "the built-in calibration";
    if (!LoadEngineAssets(std::vector<uint8_t>(builtin.begin(), builtin.end()), out->calib_name, paths.cascade,
                          &out->engine, error)) {
      return false;
    }
  } else if (!paths.calib.empty() || cam == nullptr) {
    out->calib_name = paths.calib.empty() ? fallback_calib : paths.calib;
    if (!LoadEngineAssets(out->calib_name, paths.cascade, &out->engine, error)) return false;
  } else {
    std::vector<uint8_t> text;
    out->calib_name = "the camera's calibration";
    if (!ReadCameraCalibration(cam, &text, error)) {
      if (builtin.empty()) return false;
      text.assign(builtin.begin(), builtin.end());  // a firmware build's own, for a camera that stores none
      out->calib_name = "the built-in calibration (the camera stores none)";
    }
    if (!LoadEngineAssets(text, out->calib_name, paths.cascade, &out->engine, error)) return false;
  }
  out->cascade_name = paths.cascade.empty() ? (UsesEmbeddedCascade() ? "the built-in cascade" : DefaultFrontalFaceCascadePath())
                                            : paths.cascade;
  if (!with_pose) return true;
  if (!paths.model.empty()) {
    if (!cli::ReadFile(paths.model, &out->model_blob, error)) return false;
    out->model_name = paths.model;
  } else {
#if HPE_HAVE_DEFAULT_MODEL
    out->model_blob.assign(kDefaultPoseModel, kDefaultPoseModel + kDefaultPoseModel_size);
    out->model_name = "the built-in model";
#endif
  }
  if (out->model_blob.empty()) return true;
  Refusal why;
  const Status st = out->model.Parse(out->model_blob, &why);
  if (st != Status::kOk) {
    *error = "pose model " + out->model_name + " refused: " + tools::RefusalText(st, why);
    return false;
  }
  out->has_model = true;
  return true;
}

// Frame times for the summary's median, in 10 us bins up to 2 s (the last
// bin holds everything slower): a long live run keeps no per-frame list.
class FrameTimes {
 public:
  FrameTimes() : bins_(kBins, 0) {}
  void Add(double ms) {
    const double b = ms * 100.0;
    ++bins_[b <= 0 ? 0 : b >= kBins - 1 ? kBins - 1 : static_cast<size_t>(b + 0.5)];
    ++n_;
  }
  double Median() const {
    if (n_ == 0) return 0.0;
    uint64_t seen = 0;
    for (size_t i = 0; i < kBins; ++i) {
      seen += bins_[i];
      if (seen > n_ / 2) return static_cast<double>(i) / 100.0;
    }
    return static_cast<double>(kBins - 1) / 100.0;
  }

 private:
  static constexpr size_t kBins = 200001;
  std::vector<uint32_t> bins_;
  uint64_t n_ = 0;
};

hal::TrackStatus IndicatorTrack(pipeline::TrackStatus s) {
  switch (s) {
    case pipeline::TrackStatus::kNoPerson: return hal::TrackStatus::kNoPerson;
    case pipeline::TrackStatus::kSearching: return hal::TrackStatus::kSearching;
    case pipeline::TrackStatus::kTracking: return hal::TrackStatus::kTracking;
  }
  return hal::TrackStatus::kNoPerson;
}

}  // namespace

int RunRun(int argc, char** argv) {
  std::string source = "demo", output, cascade_path, calib_path;
  int32_t max_frames = 0;
  pipeline::PipelineConfig cfg = RunPipelineConfig();  // the options write into the engine's configuration
  bool quiet = false;
  cli::Args args("hpe run", "[--source demo|DIR|usb[:VID:PID]] [-o poses.csv] [options]",
                 "Runs the head-pose engine on a stereo source and prints one line per frame:\n"
                 "frame, time, tracking status, head box (pixels), head centre (mm, camera frame),\n"
                 "confidence, pan/tilt/roll (Kalman-filtered) and their raw network values (degrees:\n"
                 "pan > 0 face turned toward image right, tilt > 0 looking up, roll > 0 top of the\n"
                 "head toward image right), looking-at-robot, and the engine's time per frame. With\n"
                 "no option it runs on the built-in demo sequence with the default model. A summary\n"
                 "(against the dataset's ground truth where there is one) goes to stderr. From the USB\n"
                 "camera it runs until --frames or Ctrl-C, and rides out timeouts and unplugging.");
  args.Option("--source", "SRC",
              "demo (built-in sequence), a dataset DIR (hpe synth's format, rectified or raw), or the USB stereo "
              "camera: usb (the built-in list, then any UVC camera) or usb:VID:PID (hex)",
              &source);
  args.Option("--output", "FILE", "also write the per-frame results as CSV", &output);
  args.Alias("-o", "--output");
  args.Option("--cascade", "FILE", "face cascade blob (hpe cascade) or OpenCV XML [default: OpenCV's frontalface_default]",
              &cascade_path);
  args.Option("--calib", "FILE",
              "calibration blob (hpe calib) or SVS .ini, or builtin (a firmware build's) [default: the dataset's "
              "calib.ini; usb: the camera's own]",
              &calib_path);
  args.Option("--frames", "N", "stop after N frames (0 = all; usb: until Ctrl-C)", &max_frames, 0, 100000000);
  int32_t disparities = 0;
  args.Option("--disparities", "N",
              "disparity search range from 0 (multiple of 16) instead of the range --near-mm/--far-mm need",
              &disparities, 0, 128);
  args.Option("--near-mm", "MM", "nearest person distance to see (sets the disparity range with the calibration)",
              &cfg.near_mm, 100, 20000);
  args.Option("--far-mm", "MM", "farthest person distance to see", &cfg.far_mm, 200, 20000);
  args.Option("--near-fallback-mm", "MM",
              "a face nearer than --near-mm widens the search to people from MM until they step back (0 = never)",
              &cfg.near_fallback_mm, 0, 20000);
  args.Option("--block", "N", "stereo block size (odd)", &cfg.stereo.block_size, 5, 21);
  std::string cost = "model";
  args.Choice("--cost",
              "stereo matching cost: sad (prefiltered intensities), census (Hamming) or model (the cost the pose "
              "model's patterns were matched with, hpe blob info: stereo; sad with --no-pose)",
              &cost, {"model", "sad", "census"});
  args.Option("--min-neighbors", "N", "seed detector: detections a face needs (each must pass the depth check too)",
              &cfg.detect.min_neighbors, 1, 100);
  args.Option("--scan-frames", "N",
              "spread the seed detector's whole-frame scan over N frames (each scans 1/N of the windows, a span of "
              "scales); 1 = every scale in every frame",
              &cfg.scan_frames, 1, face::kMaxScanParts);
  args.Option("--detect-roi-margin", "PCT",
              "while a head is tracked by its depth silhouette, the seed detector scans its box grown by PCT % of "
              "its larger side on each side (and the whole frame every 8th frame); 0 = always the whole frame",
              &cfg.detect_roi_margin_pct, 0, 800);
  args.Option("--detect-roi-every", "N",
              "while a head is tracked by its depth silhouette (no skin model yet), the seed detector's scan around "
              "it runs every N-th frame",
              &cfg.detect_roi_every, 1, 16);
  args.Choice("--detect-gate",
              "the seed detector's windows: depth (only where this frame's disparity allows a face of the window's "
              "size) or all",
              &cfg.detect_depth_gate, {{"depth", true}, {"all", false}});
  args.Choice("--search-stereo",
              "stereo while no head is tracked: half (the pair halved in size, an eighth of the work) or full",
              &cfg.coarse_search, {{"half", true}, {"full", false}});
  args.Choice("--check-search-heads",
              "a head found on the half-size search map: full (checked at full size in the same frame, reported only "
              "if its depth holds) or none",
              &cfg.confirm_coarse_heads, {{"full", true}, {"none", false}});
  args.Option("--region-above", "PCT",
              "while tracking, the stereo region reaches PCT % of a head height above the head (a head height "
              "below)",
              &cfg.roi_above_pct, 0, 100);
  args.Option("--region-sides", "PCT", "while tracking, the stereo region reaches PCT % of a head width beside the head",
              &cfg.roi_side_pct, 0, 100);
  args.Choice("--region-claimants",
              "the left-right check of the stereo region around a tracked head: inside (only the region's pixels "
              "claim right pixels, cheaper) or all (as the full frame)",
              &cfg.region_claimants_inside, {{"inside", true}, {"all", false}});
  args.Option("--turn-gate", "N",
              "the angle filter follows a fast turn when a pose's squared distance from its prediction exceeds N "
              "times its expected variance (0 = a plain Kalman filter)",
              &cfg.turn_gate, 0, 64);
  args.Flag("--quiet", "no per-frame lines on stdout (the CSV and the summary only)", &quiet);
  std::string pictures;
  args.Option("--pictures", "DIR", "write per-frame pictures: left with detections and head, disparity, skin map",
              &pictures);
  std::string model_path;
  args.Option("--model", "FILE", "pose model blob (hpe train) [default: the model built into hpe]", &model_path);
  bool no_pose = false;
  args.Flag("--no-pose", "find heads only: no pose model, no angles", &no_pose);
  bool depth_only = false;
  args.Flag("--depth-only", "no face detector and no skin model: the head from the depth silhouette alone", &depth_only);
  bool explain = false;
  args.Flag("--explain", "print each frame's faces, skin blobs (body-model scores) and depth-silhouette verdict to stderr", &explain);
  // The USB camera (hal/camera/usb_camera.h).
  bool usb_swap = false, usb_bayer = false;
  std::string usb_device, usb_size = "640x480";
  int32_t grab_timeout_ms = 1000;
  args.Flag("--usb-swap", "usb: exchange the two cameras (after the byte order the stream's format implies)", &usb_swap);
  args.Flag("--usb-bayer", "usb: each camera's bytes are a GRBG mosaic (a colour head): demosaic to colour and gray",
            &usb_bayer);
  args.Option("--usb-device", "PATH",
              "usb: open this usbfs node (/dev/bus/usb/BBB/DDD) without device discovery (qemu-user, containers)",
              &usb_device);
  args.Option("--usb-size", "WxH", "usb: frame size to ask for when the calibration comes from the camera", &usb_size);
  args.Option("--grab-timeout-ms", "MS", "usb: longest wait for a frame before saying so (and waiting on)",
              &grab_timeout_ms, 10, 60000);
  // GPIO outputs (hal/gpio): requested once here, written only when they change.
  std::string gpio_chip;
  int32_t looking_line = -1, led_line = -1;
  bool gpio_active_low = false;
  args.Option("--gpio-chip", "CHIP", "GPIO chip of the output lines (/dev/gpiochipN or gpiochipN)", &gpio_chip);
  args.Option("--looking-line", "N",
              "line that is high while the person looks at the robot (with hysteresis; the tracking flag without "
              "a pose model)",
              &looking_line, -1, 4095);
  args.Option("--led-line", "N", "status LED line: off without a person, slow blink while searching, on while tracking",
              &led_line, -1, 4095);
  args.Flag("--gpio-active-low", "the lines are active low", &gpio_active_low);
  std::string state_dir;
  args.Option("--state-dir", "DIR",
              "hpe install's slots: DIR/{model,calib,cascade}/current where --model, --calib, --cascade are not given "
              "(the package's configuration: /var/lib/hpe)",
              &state_dir);
  int32_t status_every = 0;
  args.Option("--status-every", "S",
              "one status line to stderr every S seconds (frames, rate, tracking, head, angles, camera counters; "
              "for a service's journal with --quiet); 0 = none",
              &status_every, 0, 3600);
  std::string board_path;
  args.Option("--config", "FILE",
              "configuration file (/etc/hpe/hpe.conf): key = value lines naming the options above without their "
              "dashes (source, usb_swap, usb_bayer, usb_device, usb_size, grab_timeout_ms, gpio_chip, looking_line, "
              "led_line, active_low, calib, model, cascade, state_dir, near_mm, far_mm, min_neighbors, "
              "status_every); options given here win",
              &board_path);
  args.Alias("--board", "--config");
  if (auto rc = args.Parse(argc, argv)) return *rc;
  if (!board_path.empty()) {
    std::vector<uint8_t> bytes;
    std::string berr;
    BoardFile board;
    if (!cli::ReadFile(board_path, &bytes, &berr) ||
        !ParseBoardFile(std::string(bytes.begin(), bytes.end()), board_path, &board, &berr)) {
      std::fprintf(stderr, "hpe run: %s\n", berr.c_str());
      return cli::kExitFailure;
    }
    const auto take = [&](const char* option, auto& from, auto* to) {
      if (from && !args.Given(option)) *to = *from;
    };
    take("--source", board.source, &source);
    take("--usb-swap", board.usb_swap, &usb_swap);
    take("--usb-bayer", board.usb_bayer, &usb_bayer);
    take("--usb-device", board.usb_device, &usb_device);
    take("--gpio-chip", board.gpio_chip, &gpio_chip);
    take("--looking-line", board.looking_line, &looking_line);
    take("--led-line", board.led_line, &led_line);
    take("--gpio-active-low", board.active_low, &gpio_active_low);
    take("--usb-size", board.usb_size, &usb_size);
    take("--grab-timeout-ms", board.grab_timeout_ms, &grab_timeout_ms);
    take("--calib", board.calib, &calib_path);
    take("--model", board.model, &model_path);
    take("--cascade", board.cascade, &cascade_path);
    take("--state-dir", board.state_dir, &state_dir);
    take("--near-mm", board.near_mm, &cfg.near_mm);
    take("--far-mm", board.far_mm, &cfg.far_mm);
    take("--min-neighbors", board.min_neighbors, &cfg.detect.min_neighbors);
    take("--status-every", board.status_every, &status_every);
  }
  if (no_pose && !model_path.empty() && args.Given("--model")) {
    return args.UsageError("--no-pose and --model contradict each other");
  }
  cfg.stereo_cost_from_model = cost == "model";
  if (cost != "model") cfg.stereo.cost = cost == "census" ? stereo::CostKind::kCensus : stereo::CostKind::kSad;
  if (disparities % 16 != 0) return args.UsageError("--disparities must be a multiple of 16");
  if (disparities > 0) {
    cfg.range_from_calibration = false;
    cfg.stereo.num_disparities = disparities;
    cfg.stereo.min_disparity = 0;
  }
  if (cfg.far_mm <= cfg.near_mm) return args.UsageError("--far-mm must be larger than --near-mm");
  if (cfg.near_fallback_mm >= cfg.near_mm) {
    if (args.Given("--near-fallback-mm")) return args.UsageError("--near-fallback-mm must be below --near-mm");
    cfg.near_fallback_mm = 0;  // --near-mm itself reaches as near: nothing to fall back to
  }
  if (cfg.near_fallback_mm != 0 && cfg.near_fallback_mm < 100) {
    return args.UsageError("--near-fallback-mm must be 0 or at least 100");
  }
  if (cfg.stereo.block_size % 2 == 0) return args.UsageError("--block must be odd");
  if (gpio_chip.empty() && (looking_line >= 0 || led_line >= 0)) {
    return args.UsageError("--looking-line and --led-line need --gpio-chip");
  }
  if (!gpio_chip.empty() && looking_line < 0 && led_line < 0) {
    return args.UsageError("--gpio-chip needs --looking-line and/or --led-line");
  }
  if (!gpio_chip.empty() && looking_line == led_line) {
    return args.UsageError("--looking-line and --led-line must be different lines");
  }
  const bool usb = source.rfind("usb", 0) == 0 && !FileExists(source + "/frames.csv");
  uint16_t usb_vid = 0, usb_pid = 0;
  if (usb && !ParseUsbSource(source, &usb_vid, &usb_pid)) {
    return args.UsageError("--source " + source + ": the USB camera is usb or usb:VID:PID (four hex digits each)");
  }
  int usb_w = 0, usb_h = 0;
  {
    char tail = 0;
    if (std::sscanf(usb_size.c_str(), "%dx%d%c", &usb_w, &usb_h, &tail) != 2 || usb_w <= 0 || usb_h <= 0 ||
        usb_w > kMaxImageWidth || usb_h > kMaxImageHeight) {
      return args.UsageError("--usb-size must be WxH within " + std::to_string(kMaxImageWidth) + "x" +
                             std::to_string(kMaxImageHeight));
    }
  }
  if (!pictures.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(pictures, ec);
    if (ec) {
      std::fprintf(stderr, "hpe run: cannot make --pictures %s: %s\n", pictures.c_str(), ec.message().c_str());
      return cli::kExitFailure;
    }
  }

  std::string err;
  // Calibration, cascade and pose model: blobs, parsed by the engine as on
  // the board. Two sets (the running one and a reload's), large, and the
  // pipeline views into them: static.
  static LoadedAssets loaded[2];
  int active = 0;
  const AssetPaths given{calib_path, model_path, cascade_path};
  const AssetPaths paths = ResolveAssetPaths(given, state_dir);
  static dataset::Dataset ds;
  std::unique_ptr<hal::UsbCamera> usb_cam;
  std::unique_ptr<DatasetReader> reader;
  std::unique_ptr<hal::FrameSource> replay;
  hal::FrameSource* cam = nullptr;
  std::string dir = source, source_name;
  if (usb) {
    hal::UsbCameraConfig uc;
    uc.vendor_id = usb_vid;
    uc.product_id = usb_pid;
    uc.swap_left_right = usb_swap;
    uc.bayer_grbg = usb_bayer;
    uc.no_device_discovery = !usb_device.empty();
    uc.device_path = usb_device.empty() ? nullptr : usb_device.c_str();
    uc.clock = &g_clock;
    uc.format = {usb_w, usb_h};
    if (!paths.calib.empty()) {
      if (!LoadAssets(paths, nullptr, "", !no_pose, &loaded[active], &err)) {
        std::fprintf(stderr, "hpe run: %s\n", err.c_str());
        return cli::kExitFailure;
      }
      uc.format = {loaded[active].engine.calib.width, loaded[active].engine.calib.height};
    }
    usb_cam = std::make_unique<hal::UsbCamera>(uc);
    hal::CameraStatus cs = usb_cam->Open();
    if (cs != hal::CameraStatus::kOk) {
      std::fprintf(stderr, "hpe run: the USB camera%s cannot be opened: %s%s\n",
                   usb_vid != 0 ? (" " + source.substr(4)).c_str() : "", hal::CameraStatusName(cs),
                   cs == hal::CameraStatus::kAccessDenied ? " (permissions? a udev rule or the plugdev group)"
                   : cs == hal::CameraStatus::kNoDevice   ? " (plugged in? lsusb lists it?)"
                   : cs == hal::CameraStatus::kUnsupported ? " (no uncompressed YUY2/UYVY format of this size)"
                                                           : "");
      return cli::kExitFailure;
    }
    if (paths.calib.empty()) {
      if (!LoadAssets(paths, usb_cam.get(), "", !no_pose, &loaded[active], &err)) {
        std::fprintf(stderr, "hpe run: %s\n", err.c_str());
        return cli::kExitFailure;
      }
      const stereo::Calibration& cc = loaded[active].engine.calib;
      if (cc.width != usb_w || cc.height != usb_h) {
        std::fprintf(stderr, "hpe run: the camera's calibration is for %dx%d, the stream is %dx%d: pass --usb-size %dx%d\n",
                     cc.width, cc.height, usb_w, usb_h, cc.width, cc.height);
        return cli::kExitFailure;
      }
      std::fprintf(stderr, "hpe run: calibration read from the camera\n");
    }
    if (!usb_bayer && !depth_only) {
      std::fprintf(stderr,
                   "hpe run: the camera sends gray only: heads from the depth silhouette alone (--usb-bayer for a "
                   "colour head)\n");
      depth_only = true;
    }
    cam = usb_cam.get();
    source_name = "the USB camera";
  } else {
    if (source == "demo") {
      // The build tree's demo (built beside bin/), else the user's cache
      // ($XDG_CACHE_HOME/hpe/demo, ~/.cache/hpe/demo): never a system
      // directory beside an installed binary.
      const std::string beside = cli::ExecutableDir() + "/../demo";
      std::string cache;
      if (const char* x = std::getenv("XDG_CACHE_HOME"); x != nullptr && x[0] == '/') {
        cache = std::string(x) + "/hpe/demo";
      } else if (const char* h = std::getenv("HOME"); h != nullptr && h[0] == '/') {
        cache = std::string(h) + "/.cache/hpe/demo";
      }
      dir = FileExists(beside + "/frames.csv") || cache.empty() ? beside : cache;
      if (!FileExists(dir + "/frames.csv")) {
#if HPE_HOST_TOOLS_ON
        if (cache.empty()) {
          std::fprintf(stderr, "hpe run: no demo sequence at %s, and no cache directory (HOME, XDG_CACHE_HOME) to "
                               "render it into: hpe synth --preset demo -o DIR, then --source DIR\n", beside.c_str());
          return cli::kExitFailure;
        }
        std::fprintf(stderr, "hpe run: rendering the demo sequence into %s (hpe synth --preset demo)\n", dir.c_str());
        // --force: a half-written demo (no frames.csv) is replaced.
        std::string a0 = "synth", a1 = "--preset", a2 = "demo", a3 = "-o", a5 = "--quiet", a6 = "--force";
        char* sargv[] = {a0.data(), a1.data(), a2.data(), a3.data(), dir.data(), a5.data(), a6.data()};
        if (RunSynth(7, sargv) != 0) return cli::kExitFailure;
#else
        std::fprintf(stderr,
                     "hpe run: no demo sequence at %s; this board build cannot render it: run\n"
                     "  hpe synth --preset demo -o DIR   on the host, copy DIR over and pass --source DIR\n",
                     dir.c_str());
        return cli::kExitFailure;
#endif
      }
    } else if (source.empty()) {
      return args.UsageError("--source must name demo, a dataset directory or usb");
    }
    if (!dataset::ReadDataset(dir, &ds, &err)) {
      std::fprintf(stderr, "hpe run: %s\n", err.c_str());
      return cli::kExitFailure;
    }
    if (!LoadAssets(paths, nullptr, ds.calib_ini, !no_pose, &loaded[active], &err)) {
      std::fprintf(stderr, "hpe run: %s\n", err.c_str());
      return cli::kExitFailure;
    }
    if (ds.frames.empty()) {
      std::fprintf(stderr, "hpe run: %s has no frames\n", dir.c_str());
      return cli::kExitFailure;
    }
    reader = std::make_unique<DatasetReader>(
        &ds, hal::StreamFormat{loaded[active].engine.calib.width, loaded[active].engine.calib.height});
    hal::ReplayConfig rc;
    rc.reader = reader.get();
    replay = std::make_unique<hal::ReplayCamera>(rc);
    cam = replay.get();
    if (cam->Open() != hal::CameraStatus::kOk) {
      std::fprintf(stderr, "hpe run: %s cannot be replayed\n", dir.c_str());
      return cli::kExitFailure;
    }
    source_name = source == "demo" ? "the demo" : dir;
  }
  Status st = Status::kOk;
  const pose::PoseModel* model_ptr = loaded[active].has_model ? &loaded[active].model : nullptr;
  if (!no_pose && model_ptr == nullptr) {
    std::fprintf(stderr, "hpe run: this build has no built-in pose model: heads only (--model FILE for angles)\n");
  }
  if (model_ptr != nullptr && !cfg.stereo_cost_from_model &&
      (cfg.stereo.cost == stereo::CostKind::kCensus) != model_ptr->census_stereo()) {
    std::fprintf(stderr,
                 "hpe run: warning: the pose model was trained on %s disparities; --cost %s gives its networks "
                 "depths unlike those it learned\n",
                 model_ptr->census_stereo() ? "census" : "SAD",
                 cfg.stereo.cost == stereo::CostKind::kCensus ? "census" : "sad");
  }
  cfg.seed_detector = !depth_only;
  const bool marks = InsnMarksWanted();
  const pipeline::NowMicrosFn clock_fn = marks ? ClockMicrosMarked : ClockMicros;
  st = g_pipeline.Init(cfg, &loaded[active].engine.calib, &loaded[active].engine.cascade, model_ptr, clock_fn,
                       &g_clock);
  if (st != Status::kOk) {
    if (st == Status::kOutOfRange) {
      std::fprintf(stderr,
                   "hpe run: people from %d to %d mm need more than 128 disparities with this calibration: "
                   "raise --near-mm\n",
                   cfg.near_mm, cfg.far_mm);
      return cli::kExitFailure;
    }
    std::fprintf(stderr, "hpe run: pipeline refused its configuration: %s\n", StatusName(st));
    return cli::kExitFailure;
  }
  const stereo::MatcherParams& used = g_pipeline.stereo_params();
  const int32_t nearest_mm = stereo::NearestDepthMm(g_pipeline.geometry(), used);

  // GPIO: both lines requested now, never per frame.
  hal::GpiodOutputs gpio;
  std::optional<hal::IndicatorDriver> indicator;
  if (!gpio_chip.empty()) {
    hal::GpioConfig gc;
    gc.chip = gpio_chip.c_str();
    gc.looking_line = looking_line;
    gc.led_line = led_line;
    gc.active_low = gpio_active_low;
    const hal::GpioStatus gs = gpio.Open(gc);
    if (gs != hal::GpioStatus::kOk) {
      std::fprintf(stderr, "hpe run: GPIO %s lines %d/%d: %s\n", gpio_chip.c_str(), looking_line, led_line,
                   hal::GpioStatusName(gs));
      return cli::kExitFailure;
    }
    indicator.emplace(&gpio, hal::IndicatorParams{});
  }

  // The frame buffers Grab fills: allocated once.
  const int w = loaded[active].engine.calib.width, h = loaded[active].engine.calib.height;
  std::vector<uint8_t> left_px(static_cast<size_t>(w) * h), right_px(left_px.size());
  std::vector<Rgb888> colour_px(left_px.size());
  const bool source_has_colour = !usb || usb_bayer;
  const hal::StereoFrameBuffers buffers{GrayView(left_px.data(), w, h), GrayView(right_px.data(), w, h),
                                        source_has_colour ? RgbView(colour_px.data(), w, h) : RgbView()};
  hal::CameraStatus cs = cam->Start();
  if (cs != hal::CameraStatus::kOk) {
    std::fprintf(stderr, "hpe run: %s does not start streaming: %s\n", source_name.c_str(), hal::CameraStatusName(cs));
    return cli::kExitFailure;
  }
  g_stop = 0;
  g_reload = 0;
  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);
  std::signal(SIGHUP, OnReloadSignal);
  int reloads = 0, reloads_refused = 0;
  // SIGHUP: the files resolved again and loaded into the spare set; the
  // pipeline restarts on it (tracking starts over). Anything refused: the
  // running set stays, and so does the pipeline's state.
  const auto reload = [&]() {
    g_reload = 0;
    const int spare = 1 - active;
    const AssetPaths next = ResolveAssetPaths(given, state_dir);
    std::string why;
    bool ok = LoadAssets(next, usb ? usb_cam.get() : nullptr, ds.calib_ini, !no_pose, &loaded[spare], &why);
    if (ok && (loaded[spare].engine.calib.width != w || loaded[spare].engine.calib.height != h)) {
      why = loaded[spare].calib_name + " is for " + std::to_string(loaded[spare].engine.calib.width) + "x" +
            std::to_string(loaded[spare].engine.calib.height) + ", the stream is " + std::to_string(w) + "x" +
            std::to_string(h);
      ok = false;
    }
    const pose::PoseModel* next_model = loaded[spare].has_model ? &loaded[spare].model : nullptr;
    if (ok) {
      const Status s = g_pipeline.Init(cfg, &loaded[spare].engine.calib, &loaded[spare].engine.cascade, next_model,
                                       clock_fn, &g_clock);
      if (s != Status::kOk) {
        why = std::string("the pipeline refused the new files: ") + StatusName(s);
        ok = false;
        (void)g_pipeline.Init(cfg, &loaded[active].engine.calib, &loaded[active].engine.cascade, model_ptr,
                              clock_fn, &g_clock);  // accepted before: accepted again
      }
    }
    if (!ok) {
      ++reloads_refused;
      std::fprintf(stderr, "hpe run: reload refused, running on the previous files: %s\n", why.c_str());
      return;
    }
    active = spare;
    model_ptr = next_model;
    ++reloads;
    std::fprintf(stderr, "hpe run: reloaded: calibration %s, cascade %s, %s\n", loaded[active].calib_name.c_str(),
                 loaded[active].cascade_name.c_str(),
                 model_ptr != nullptr ? ("pose model " + loaded[active].model_name).c_str() : "no pose model");
  };

  const std::string header =
      "frame,time_us,status,source,head_x,head_y,head_w,head_h,x_mm,y_mm,z_mm,confidence,pan,tilt,roll,"
      "pan_raw,tilt_raw,roll_raw,looking,faces,model,stereo_ms,detect_ms,face_ms,pose_ms,total_ms,on_true_head";
  std::string csv = output.empty() ? std::string() : header + "\n";  // a live run without -o keeps nothing
  if (!quiet) std::printf("%s\n", header.c_str());
  const int64_t total = usb ? max_frames
                            : static_cast<int64_t>(max_frames > 0 ? std::min<size_t>(static_cast<size_t>(max_frames),
                                                                                     ds.frames.size())
                                                                  : ds.frames.size());
  cli::Progress progress("hpe run", total);
  int tracked = 0, with_person = 0, tracked_with_person = 0, false_heads = 0, checked = 0, on_head = 0;
  int by_depth = 0, cut_by_depth = 0, nearer_frames = 0, wide_frames = 0, coarse_frames = 0, scan_part_frames = 0;
  int coarse_checked = 0, coarse_refused = 0;
  double err_x = 0, err_y = 0, err_z = 0;
  // On the heads on the true head: the box's height/width inside the body
  // model's mean +- one sigma (issue 16's measure), the head centre's 3D error.
  const face::Gaussian& ratio_model = cfg.face.head.model.ratio_q8;
  const int32_t ratio_lo_q8 = ratio_model.mean - ratio_model.sigma, ratio_hi_q8 = ratio_model.mean + ratio_model.sigma;
  int ratio_in = 0;
  double centre_err_on_head = 0;
  FrameTimes frame_ms;
  const int64_t status_us = static_cast<int64_t>(status_every) * 1000000;
  int64_t status_at = g_clock.NowMicros() + status_us;
  int64_t status_frames = 0;
  pipeline::PoseResult last;
  AngleErrors raw_err, filtered_err;
  int with_pose = 0, looking_frames = 0;
  int64_t n = 0, timeouts = 0, unplugs = 0, io_errors = 0;
  hal::FrameInfo info;
  bool waiting = false, gone = false;
  while (g_stop == 0 && (total == 0 || n < total)) {
    if (marks) InsnMark(kMarkFrame);
    if (g_reload != 0) reload();
    if (status_us > 0 && g_clock.NowMicros() >= status_at) {
      const int64_t now = g_clock.NowMicros();
      std::string head = "no head";
      if (last.head_found) {
        head = "head at " + std::to_string(last.head_x_mm) + "," + std::to_string(last.head_y_mm) + "," +
               std::to_string(last.head_z_mm) + " mm";
        if (last.filtered_valid) {
          head += Fmt(", pan %.1f", last.pan.raw() / 256.0) + Fmt(" tilt %.1f", last.tilt.raw() / 256.0) +
                  (last.looking_at_robot ? ", looking" : ", not looking");
        }
      }
      std::fprintf(stderr, "hpe run: status: %lld frames, %.1f fps, %s, %s; %lld timeouts, %lld unplugged, %u reconnects\n",
                   static_cast<long long>(n),
                   status_frames * 1e6 / static_cast<double>(std::max<int64_t>(1, now - status_at + status_us)),
                   pipeline::TrackStatusName(last.status), head.c_str(), static_cast<long long>(timeouts),
                   static_cast<long long>(unplugs), info.reconnects);
      status_at = now + status_us;
      status_frames = 0;
    }
    cs = cam->Grab(buffers, grab_timeout_ms, &info);
    if (cs == hal::CameraStatus::kEndOfStream) break;
    if (cs == hal::CameraStatus::kTimeout) {
      ++timeouts;
      if (!waiting) std::fprintf(stderr, "hpe run: no frame for %d ms; waiting for the camera\n", grab_timeout_ms);
      waiting = true;
      continue;
    }
    if (cs == hal::CameraStatus::kDisconnected) {
      if (!gone) {
        ++unplugs;
        std::fprintf(stderr, "hpe run: the camera is gone (unplugged?); waiting for it to come back\n");
      }
      gone = true;
      continue;
    }
    if (cs == hal::CameraStatus::kIoError && usb) {
      if (++io_errors <= 10) std::fprintf(stderr, "hpe run: camera transfer error; going on\n");
      continue;
    }
    if (cs != hal::CameraStatus::kOk) {
      std::fprintf(stderr, "hpe run: %s: %s%s%s\n", source_name.c_str(), hal::CameraStatusName(cs),
                   reader && !reader->last_error().empty() ? ": " : "", reader ? reader->last_error().c_str() : "");
      return cli::kExitFailure;
    }
    if (gone) {
      std::fprintf(stderr, "hpe run: the camera is back (reconnect %u); streaming again\n", info.reconnects);
      gone = false;
    }
    if (waiting) {
      std::fprintf(stderr, "hpe run: frames again after %lld timeouts\n", static_cast<long long>(timeouts));
      waiting = false;
    }
    if (!source_has_colour) {  // the pipeline's colour input, unused without the skin model
      for (size_t i = 0; i < left_px.size(); ++i) colour_px[i] = Rgb888{left_px[i], left_px[i], left_px[i]};
    }
    const dataset::FrameRecord* f =
        info.record_index >= 0 ? &ds.frames[static_cast<size_t>(info.record_index)] : nullptr;
    const long long frame_no = f ? static_cast<long long>(f->frame) : static_cast<long long>(info.frame_number);
    pipeline::PoseResult r;
    st = g_pipeline.Process(ConstGrayView(left_px.data(), w, h), ConstGrayView(right_px.data(), w, h),
                            ConstRgbView(colour_px.data(), w, h), info.timestamp_us, &r);
    if (st != Status::kOk) {
      std::fprintf(stderr, "hpe run: frame %lld refused: %s\n", frame_no, StatusName(st));
      return cli::kExitFailure;
    }
    ++n;
    ++status_frames;
    last = r;
    nearer_frames += r.nearer_than_range;
    wide_frames += r.wide_range;
    coarse_frames += r.stereo_coarse;
    coarse_checked += r.coarse_head_checked;
    coarse_refused += r.coarse_head_refused;
    scan_part_frames += r.scan_part >= 0;
    const bool person = f != nullptr && f->person >= 0 && f->z_mm.has_value();
    const char* truth = "";  // on_true_head: 1/0 where a ground-truth mask says, else empty
    with_person += person;
    if (r.head_found) {
      ++tracked;
      by_depth += r.head_source == face::HeadSource::kDepth;
      cut_by_depth += r.silhouette_cut;
      if (person) {
        ++tracked_with_person;
        bool on = false;
        std::string mask_err;
        if (dataset::OnTrueHead(*f, w, h, r.head_box.x + r.head_box.w / 2, r.head_box.y + r.head_box.h / 2, &on,
                                &mask_err)) {
          ++checked;
          truth = on ? "1" : "0";
          on_head += on;
          if (on && r.head_box.w > 0) {
            const int64_t ratio_q8 = (static_cast<int64_t>(r.head_box.h) * 256) / r.head_box.w;
            ratio_in += ratio_q8 >= ratio_lo_q8 && ratio_q8 <= ratio_hi_q8;
            const double dx = r.head_x_mm - *f->x_mm, dy = r.head_y_mm - *f->y_mm, dz = r.head_z_mm - *f->z_mm;
            centre_err_on_head += std::sqrt(dx * dx + dy * dy + dz * dz);
          }
        }
        err_x += std::fabs(r.head_x_mm - *f->x_mm);
        err_y += std::fabs(r.head_y_mm - *f->y_mm);
        err_z += std::fabs(r.head_z_mm - *f->z_mm);
      } else if (f != nullptr) {
        ++false_heads;
        truth = "0";
      }
    }
    if (indicator) {
      hal::IndicatorInput in;
      in.looking = model_ptr != nullptr ? r.looking_at_robot : r.status == pipeline::TrackStatus::kTracking;
      in.track = IndicatorTrack(r.status);
      in.time_us = info.timestamp_us;
      const hal::GpioStatus gs = indicator->Update(in);
      if (gs != hal::GpioStatus::kOk) {
        std::fprintf(stderr, "hpe run: GPIO write failed: %s\n", hal::GpioStatusName(gs));
        return cli::kExitFailure;
      }
    }
    const double ms = r.total_us / 1000.0;
    frame_ms.Add(ms);
    std::string line = std::to_string(frame_no) + "," + std::to_string(info.timestamp_us) + "," +
                       pipeline::TrackStatusName(r.status) + "," +
                       (r.head_found ? face::HeadSourceName(r.head_source) : "") + ",";
    if (r.head_found) {
      line += std::to_string(r.head_box.x) + "," + std::to_string(r.head_box.y) + "," + std::to_string(r.head_box.w) +
              "," + std::to_string(r.head_box.h) + "," + std::to_string(r.head_x_mm) + "," +
              std::to_string(r.head_y_mm) + "," + std::to_string(r.head_z_mm) + "," + std::to_string(r.confidence);
    } else {
      line += ",,,,,,,";
    }
    const auto deg = [](AngleQ8 a) { return a.raw() / 256.0; };
    if (r.filtered_valid) {
      line += "," + Fmt("%.2f", deg(r.pan)) + "," + Fmt("%.2f", deg(r.tilt)) + "," +
              (r.has_roll ? Fmt("%.2f", deg(r.roll)) : std::string());
    } else {
      line += ",,,";
    }
    if (r.pose_valid) {
      line += "," + Fmt("%.2f", deg(r.pan_raw)) + "," + Fmt("%.2f", deg(r.tilt_raw)) + "," +
              (r.has_roll ? Fmt("%.2f", deg(r.roll_raw)) : std::string());
    } else {
      line += ",,,";
    }
    if (r.pose_valid) ++with_pose;
    looking_frames += r.looking_at_robot;
    // Angle errors on the frames whose head is the person's (on the true head
    // where a mask says so), raw and filtered on the same frames.
    if (r.pose_valid && person && f->pan && f->tilt && std::string(truth) != "0") {
      raw_err.Add(deg(r.pan_raw) - *f->pan, deg(r.tilt_raw) - *f->tilt,
                  r.has_roll && f->roll ? std::optional<double>(deg(r.roll_raw) - *f->roll) : std::nullopt);
      filtered_err.Add(deg(r.pan) - *f->pan, deg(r.tilt) - *f->tilt,
                       r.has_roll && f->roll ? std::optional<double>(deg(r.roll) - *f->roll) : std::nullopt);
    }
    line += std::string(",") + (r.looking_at_robot ? "1" : "0") + "," +
            (r.detector_ran ? std::to_string(r.faces_detected) : std::string()) + "," + (r.model_built ? "1" : "0") +
            "," + Fmt("%.3f", r.stereo_us / 1000.0) + "," + Fmt("%.3f", r.detect_us / 1000.0) + "," +
            Fmt("%.3f", r.face_us / 1000.0) + "," + Fmt("%.3f", r.pose_us / 1000.0) + "," + Fmt("%.3f", ms) + "," +
            truth;
    if (!output.empty()) csv += line + "\n";
    if (!pictures.empty() && !WriteFramePictures(pictures, static_cast<int>(n - 1), g_pipeline, r, &err)) {
      std::fprintf(stderr, "hpe run: %s\n", err.c_str());
      return cli::kExitFailure;
    }
    if (!quiet) {
      std::printf("%s\n", line.c_str());
      if (usb) std::fflush(stdout);
    }
    if (explain) {
      face::HeadPrior gate;  // the gate this frame's head selection applied
      const bool gated = g_pipeline.tracker().last_gate(&gate);
      ExplainBlobs(frame_no, g_pipeline, r, gated ? &gate : nullptr);
    }
    progress.Update(n);
  }
  progress.Finish();
  cam->Stop();
  cam->Close();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  std::signal(SIGHUP, SIG_DFL);
  if (!output.empty() && !cli::WriteFileAtomic(output, csv.data(), csv.size(), &err)) {
    std::fprintf(stderr, "hpe run: %s\n", err.c_str());
    return cli::kExitFailure;
  }
  std::fprintf(stderr, "hpe run: %lld frames from %s (%dx%d, %s): ", static_cast<long long>(n), source_name.c_str(),
               w, h, kArchName);
  if (usb) {
    std::fprintf(stderr, "head found in %d", tracked);
  } else {
    std::fprintf(stderr, "head found in %d of %d frames with a person", tracked_with_person, with_person);
    if (checked > 0) std::fprintf(stderr, " (%d of %d on the true head by the ground-truth masks)", on_head, checked);
    if (tracked_with_person > 0) {
      std::fprintf(stderr, "; mean |error| of the head centre x %.0f, y %.0f, z %.0f mm",
                   err_x / tracked_with_person, err_y / tracked_with_person, err_z / tracked_with_person);
    }
    std::fprintf(stderr, "; %d heads in frames without a person", false_heads);
  }
  std::fprintf(stderr, "; engine %.2f ms/frame median\n", frame_ms.Median());
  if (!usb && on_head > 0) {
    std::fprintf(stderr,
                 "hpe run: of the %d heads on the true head, %d (%.1f %%) have a box height/width within the body "
                 "model's %.2f..%.2f; their centres lie %.1f mm from the true ones on average\n",
                 on_head, ratio_in, 100.0 * ratio_in / on_head, ratio_lo_q8 / 256.0, ratio_hi_q8 / 256.0,
                 centre_err_on_head / on_head);
  }
  if (usb) {
    std::fprintf(stderr,
                 "hpe run: camera: %llu frames dropped (incomplete or corrupt), %lld timeouts, %lld unplugged, %u "
                 "reconnects, %lld transfer errors%s\n",
                 static_cast<unsigned long long>(info.dropped_frames), static_cast<long long>(timeouts),
                 static_cast<long long>(unplugs), info.reconnects, static_cast<long long>(io_errors),
                 g_stop != 0 ? "; stopped by a signal" : "");
  }
  std::fprintf(stderr, "hpe run: files: calibration %s, cascade %s\n", loaded[active].calib_name.c_str(),
               loaded[active].cascade_name.c_str());
  if (reloads + reloads_refused > 0) {
    std::fprintf(stderr, "hpe run: %d reloads (SIGHUP), %d refused\n", reloads, reloads_refused);
  }
  std::fprintf(stderr, "hpe run: of the %d heads, %d from the skin colour model%s, %d from the depth silhouette alone\n",
               tracked, tracked - by_depth,
               cut_by_depth > 0 ? (" (" + std::to_string(cut_by_depth) + " of them cut out by the depth silhouette)").c_str()
                                : "",
               by_depth);
  std::fprintf(stderr, "hpe run: disparities %d..%d px: people seen from %d mm%s\n", used.min_disparity,
               used.min_disparity + used.num_disparities - 1, nearest_mm,
               cfg.range_from_calibration ? "" : " (--disparities)");
  const int32_t nearest_wide_mm =
      g_pipeline.has_near_range() ? stereo::NearestDepthMm(g_pipeline.geometry(), g_pipeline.near_stereo_params()) : 0;
  if (wide_frames > 0) {
    const stereo::MatcherParams& wp = g_pipeline.near_stereo_params();
    std::fprintf(stderr,
                 "hpe run: %d frames searched the wider range %d..%d px (people from %d mm): nobody tracked yet, "
                 "or the head nearer than %d mm\n",
                 wide_frames, wp.min_disparity, wp.min_disparity + wp.num_disparities - 1, nearest_wide_mm,
                 cfg.near_mm + cfg.near_mm / 8);
  }
  if (coarse_frames > 0 || scan_part_frames > 0) {
    std::fprintf(stderr,
                 "hpe run: %d frames matched the half-size pair while nobody was tracked (--search-stereo); %d "
                 "whole-frame face scans covered 1/%d of the windows each (--scan-frames); %d heads found on the "
                 "half-size map, checked at full size: %d refused (--check-search-heads)\n",
                 coarse_frames, scan_part_frames, g_pipeline.scan_parts(), coarse_checked, coarse_refused);
  }
  if (nearer_frames > 0) {
    std::fprintf(stderr,
                 "hpe run: in %d frames a face or head was nearer than the disparity range sees (%d mm): "
                 "the person must step back%s\n",
                 nearer_frames, g_pipeline.has_near_range() ? nearest_wide_mm : nearest_mm,
                 g_pipeline.has_near_range() ? ", or pass a smaller --near-fallback-mm" : ", or pass a smaller --near-mm");
  }
  if (indicator) {
    std::fprintf(stderr, "hpe run: GPIO %s: looking line %d %s, LED line %d %s at the end\n", gpio_chip.c_str(),
                 looking_line, indicator->last().looking_line ? "on" : "off", led_line,
                 indicator->last().led ? "on" : "off");
  }
  if (model_ptr == nullptr) {
    std::fprintf(stderr, "hpe run: no pose model: no angles\n");
  } else {
    std::fprintf(stderr, "hpe run: pose (%s) in %d frames, looking at the robot in %d\n",
                 loaded[active].model_name.c_str(),
                 with_pose, looking_frames);
    if (raw_err.n > 0) {
      std::fprintf(stderr, "hpe run: angle error against the ground truth over %d frames, raw: %s\n", raw_err.n,
                   raw_err.Text().c_str());
      std::fprintf(stderr, "hpe run: angle error against the ground truth over %d frames, filtered: %s\n",
                   filtered_err.n, filtered_err.Text().c_str());
    }
  }
  return cli::kExitOk;
}

}  // namespace hpe::tools
