// The whole engine pipeline on the demo sequence (hpe synth --preset demo,
// rendered by the host build), as configured by default and with the depth
// silhouette alone (no detector, no skin model): the face stage's quality on
// it, the head's 3D points, and one hash per frame of everything the engine
// produced, equal on every architecture and build (DESIGN.md section 9). The host preset's run
// writes the reference hashes next to its demo; host-asan, aarch64 and armhf
// read that demo and compare with them (run-tests.sh builds host first). The
// demo is at HPE_DEMO_DIR (default: the host build's); without it the tests
// skip with the path they looked at.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <numeric>
#include <fstream>
#include <string>
#include <vector>

#include "engine/core/arena.h"
#include "engine/core/blob.h"
#include "engine/core/crc32.h"
#include "engine/face/cascade.h"
#include "engine/pipeline/pipeline.h"
#include "engine/pose/pose_model.h"
#include "engine/stereo/calibration.h"
#include "tests/support/golden.h"
#include "tests/support/heap_guard.h"
#include "tools/lib/cascade/haar_cascade.h"
#include "tools/lib/engine/engine_setup.h"
#include "tools/common/cli.h"
#include "tools/common/dataset.h"
#include "tools/common/image_io.h"

namespace hpe::pipeline {
namespace {

Pipeline g_pipeline;  // 7.4 MB: static storage, as on the board
tools::EngineAssets g_assets;  // the demo's calibration and OpenCV's cascade, as hpe run loads them

std::string DemoDir() {
  const char* env = std::getenv("HPE_DEMO_DIR");
  return env != nullptr && env[0] != '\0' ? env : HPE_DEFAULT_DEMO_DIR;
}

std::string DefaultModelPath() { return std::string(HPE_SOURCE_DIR) + "/tools/train/models/default_pose.blob"; }

// The default pose model (tools/train/models), parsed once; nullptr when the
// tree has none. *refused: the file is there but the engine refuses it.
const pose::PoseModel* DefaultModel(bool* refused) {
  static std::vector<uint8_t> blob;
  static pose::PoseModel model;
  static int state = 0;  // 0 not read, 1 parsed, 2 absent, 3 refused
  if (state == 0) {
    std::string err;
    state = !cli::ReadFile(DefaultModelPath(), &blob, &err) ? 2 : (model.Parse(blob) == Status::kOk ? 1 : 3);
  }
  *refused = state == 3;
  return state == 1 ? &model : nullptr;
}

// The demo's dataset and OpenCV's cascade; false with the reason (the test skips).
bool DemoAndCascade(dataset::Dataset* ds, std::string* why) {
  if (!dataset::ReadDataset(DemoDir(), ds, why) || !std::filesystem::exists(tools::DefaultFrontalFaceCascadePath())) {
    *why = "no demo sequence or cascade [looked at " + DemoDir() + "]";
    return false;
  }
  return true;
}

struct FrameOut {
  PoseResult r;
  uint32_t hash = 0;
  uint32_t input_crc = 0;  // the frame's left and right images as read
  bool person = false;
  bool on_head = false;  // head box centre inside the ground-truth mask's box
  int32_t median_point_z = 0;
};

// Runs the pipeline over the demo; false (with a skip message) without it.
bool RunDemo(bool depth_only, std::vector<FrameOut>* out, std::string* why) {
  dataset::Dataset ds;
  std::string err;
  if (!dataset::ReadDataset(DemoDir(), &ds, &err)) {
    *why = "no demo sequence (" + err + "); set HPE_DEMO_DIR or build the host preset first";
    return false;
  }
  if (!std::filesystem::exists(tools::DefaultFrontalFaceCascadePath())) {
    *why = tools::DefaultFrontalFaceCascadePath() + " is missing (Debian package opencv-data)";
    return false;
  }
  if (!tools::LoadEngineAssets(ds.calib_ini, "", &g_assets, &err)) {
    ADD_FAILURE() << err;
    return false;
  }
  PipelineConfig cfg = tools::RunPipelineConfig();  // as hpe run
  cfg.seed_detector = !depth_only;
  // The default pose model (tools/train/models), when the tree has one: its
  // angles and patterns join the hashes.
  bool refused = false;
  const pose::PoseModel* model_ptr = DefaultModel(&refused);
  if (refused) {
    ADD_FAILURE() << "the default model is refused: " << DefaultModelPath();
    return false;
  }
  if (g_pipeline.Init(cfg, &g_assets.calib, &g_assets.cascade, model_ptr) != Status::kOk) {
    ADD_FAILURE() << "pipeline refused the demo's configuration";
    return false;
  }
  for (const dataset::FrameRecord& f : ds.frames) {
    tools::FrameImages im;
    if (!tools::ReadFrameImages(f, &im, &err)) {
      ADD_FAILURE() << err;
      return false;
    }
    const io::Image& left = im.left;
    FrameOut fo;
    fo.input_crc = Crc32(std::span<const uint8_t>(im.left.pixels), Crc32(std::span<const uint8_t>(im.right.pixels)));
    int64_t allocations = 0;
    Status st;
    {
      test::HeapGuard guard;
      st = tools::ProcessFrame(&g_pipeline, im, f.time_us, &fo.r);
      allocations = guard.allocations();
    }
    if (st != Status::kOk || allocations != 0) {
      ADD_FAILURE() << "frame " << f.frame << ": " << StatusName(st) << ", " << allocations << " allocations";
      return false;
    }
    const PoseResult& r = fo.r;
    const int32_t fields[] = {static_cast<int32_t>(r.status), r.head_found, static_cast<int32_t>(r.head_source),
                              r.head_box.x, r.head_box.y,
                              r.head_box.w, r.head_box.h, r.mask_pixels, r.head_points, r.head_x_mm,
                              r.head_y_mm, r.head_z_mm, r.confidence, r.faces_detected, r.detector_ran,
                              r.model_built, r.stereo_roi, r.stereo_pixels, r.detector_roi,
                              r.pose_valid, r.filtered_valid, r.has_roll, r.pan_raw.raw(), r.tilt_raw.raw(),
                              r.roll_raw.raw(), r.pan.raw(), r.tilt.raw(), r.roll.raw(), r.off_axis_deg_q8,
                              r.looking_at_robot, r.scan_part, r.stereo_coarse,
                              r.coarse_head_checked, r.coarse_head_refused};
    uint32_t h = Crc32(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(fields), sizeof fields));
    const ImageView<const int16_t> d = g_pipeline.disparity();
    for (int32_t y = 0; y < d.height(); ++y) {
      h = Crc32(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(d.Row(y)), sizeof(int16_t) * d.width()), h);
    }
    if (r.pose_valid) h = Crc32(g_pipeline.pattern(), h);
    if (r.head_found) {
      const ConstGrayView m = g_pipeline.head_mask();
      for (int32_t y = 0; y < m.height(); ++y) h = Crc32(std::span<const uint8_t>(m.Row(y), m.width()), h);
      std::vector<int32_t> zs;
      for (const HeadSample& p : g_pipeline.head_points()) zs.push_back(p.z_mm);
      for (const HeadSample& p : g_pipeline.head_points()) {
        const int32_t xyz[] = {p.x_mm, p.y_mm, p.z_mm};
        h = Crc32(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(xyz), sizeof xyz), h);
      }
      if (!zs.empty()) {
        std::nth_element(zs.begin(), zs.begin() + zs.size() / 2, zs.end());
        fo.median_point_z = zs[zs.size() / 2];
      }
    }
    fo.hash = h;
    fo.person = f.person >= 0;
    if (fo.person && r.head_found &&
        !dataset::OnTrueHead(f, left.width, left.height, r.head_box.x + r.head_box.w / 2,
                             r.head_box.y + r.head_box.h / 2, &fo.on_head, &err)) {
      ADD_FAILURE() << err;
      return false;
    }
    out->push_back(fo);
  }
  return true;
}

const std::vector<FrameOut>* Demo(bool depth_only, std::string* why) {
  static std::vector<FrameOut> frames[2];
  static bool ran[2] = {false, false}, ok[2] = {false, false};
  static std::string reason[2];
  const int v = depth_only ? 1 : 0;
  if (!ran[v]) {
    ran[v] = true;
    ok[v] = RunDemo(depth_only, &frames[v], &reason[v]);
  }
  *why = reason[v];
  return ok[v] ? &frames[v] : nullptr;
}

struct Quality {
  int with_person = 0, on_head = 0, without = 0, false_heads = 0, by_depth = 0;
};

Quality Count(const std::vector<FrameOut>& frames) {
  Quality q;
  for (const FrameOut& f : frames) {
    q.by_depth += f.r.head_found && f.r.head_source == face::HeadSource::kDepth;
    if (f.person) {
      ++q.with_person;
      q.on_head += f.on_head;
    } else {
      ++q.without;
      q.false_heads += f.r.head_found;
    }
  }
  return q;
}

TEST(PipelineDemo, HeadOnTheTrueHeadInAtLeast95PercentAndNoneWithoutAPerson) {
  std::string why;
  const std::vector<FrameOut>* frames = Demo(false, &why);
  if (frames == nullptr) GTEST_SKIP() << why << " [looked at " << DemoDir() << "]";
  const Quality q = Count(*frames);
  EXPECT_EQ(q.with_person, 60);
  EXPECT_EQ(q.without, 16);
  EXPECT_GE(q.on_head * 100, 95 * q.with_person) << q.on_head << " of " << q.with_person;
  EXPECT_EQ(q.false_heads, 0);
}

TEST(PipelineDemo, DepthSilhouetteAloneFindsTheHeadToo) {
  std::string why;
  const std::vector<FrameOut>* frames = Demo(true, &why);
  if (frames == nullptr) GTEST_SKIP() << why << " [looked at " << DemoDir() << "]";
  const Quality q = Count(*frames);
  EXPECT_EQ(q.with_person, 60);
  EXPECT_GE(q.on_head * 100, 95 * q.with_person) << q.on_head << " of " << q.with_person;
  EXPECT_EQ(q.false_heads, 0);
  int heads = 0;
  for (const FrameOut& f : *frames) {
    heads += f.r.head_found;
    EXPECT_FALSE(f.r.detector_ran) << f.r.frame;
    EXPECT_FALSE(f.r.model_built) << f.r.frame;
  }
  EXPECT_EQ(q.by_depth, heads);  // every head from the silhouette
}

TEST(PipelineDemo, HeadPointsLieAtTheHeadsDistance) {
  std::string why;
  const std::vector<FrameOut>* frames = Demo(false, &why);
  if (frames == nullptr) GTEST_SKIP() << why << " [looked at " << DemoDir() << "]";
  const std::vector<FrameOut>* depth = Demo(true, &why);
  ASSERT_NE(depth, nullptr) << why;
  std::vector<FrameOut> both = *frames;
  both.insert(both.end(), depth->begin(), depth->end());
  int checked = 0;
  for (const FrameOut& f : both) {
    if (!f.r.head_found) {
      EXPECT_EQ(f.r.head_points, 0);
      continue;
    }
    ++checked;
    EXPECT_GT(f.r.head_points, 100) << f.r.frame;  // a head of 40x60 px and more
    EXPECT_LE(f.r.head_points, Pipeline::kMaxHeadPoints);
    // head_z_mm is the head's centre, behind the surface the points sample.
    const face::HeadParams hp;
    const int32_t behind =
        f.r.head_source == face::HeadSource::kSkin ? hp.centre_behind_skin_mm : hp.centre_behind_depth_mm;
    EXPECT_NEAR(f.median_point_z, f.r.head_z_mm - behind, 60) << f.r.frame;
  }
  EXPECT_GT(checked, 110);
}

// Without a model the pipeline samples the head as PipelineConfig::samples
// says. The head band: every mask pixel with a disparity as before, plus the
// pixels beside it (the head box widened by a quarter of its width each side,
// joined with the window on the head's centre) whose depth is in the band
// around the head's centre; on the demo's frames
// with a head, at least as many samples beyond the mask as the mask rule finds
// (which finds none), checked point by point against the rule.
Pipeline g_band_pipeline;

TEST(PipelineDemo, HeadBandSamplesAddThePixelsAtTheHeadsDepthBesideTheMask) {
  dataset::Dataset ds;
  std::string err;
  if (!dataset::ReadDataset(DemoDir(), &ds, &err) || !std::filesystem::exists(tools::DefaultFrontalFaceCascadePath())) {
    GTEST_SKIP() << "no demo sequence or cascade";
  }
  ASSERT_TRUE(tools::LoadEngineAssets(ds.calib_ini, "", &g_assets, &err)) << err;
  PipelineConfig cfg = tools::RunPipelineConfig();
  cfg.samples = pose::SampleRegion::kHeadBand;
  ASSERT_EQ(g_band_pipeline.Init(cfg, &g_assets.calib, &g_assets.cascade, nullptr), Status::kOk);
  int heads = 0, with_extra = 0;
  for (const dataset::FrameRecord& f : ds.frames) {
    tools::FrameImages im;
    ASSERT_TRUE(tools::ReadFrameImages(f, &im, &err)) << err;
    PoseResult r;
    ASSERT_EQ(tools::ProcessFrame(&g_band_pipeline, im, f.time_us, &r), Status::kOk);
    if (!r.head_found) continue;
    ++heads;
    const ConstGrayView mask = g_band_pipeline.head_mask();
    const Rect& b = r.head_box;
    // The head box widened by a quarter each side, joined with the 260 x 340
    // mm window on the head's centre.
    const CameraGeometry& g = g_band_pipeline.geometry();
    const int32_t z = r.head_z_mm;
    const int32_t uc = g.cx_q4 / 16 + PixelsOfMm(g, r.head_x_mm, z), vc = g.cy_q4 / 16 + PixelsOfMm(g, r.head_y_mm, z);
    const int32_t hw = PixelsOfMm(g, 130, z), hh = PixelsOfMm(g, 170, z);
    const int32_t x0 = std::max(0, std::min(b.x - b.w / 4, uc - hw));
    const int32_t x1 = std::min(mask.width(), std::max(b.x + b.w + b.w / 4, uc + hw));
    const int32_t y0 = std::max(0, std::min(b.y, vc - hh)), y1 = std::min(mask.height(), std::max(b.y + b.h, vc + hh));
    int extra = 0;
    for (const HeadSample& p : g_band_pipeline.head_points()) {
      ASSERT_GE(p.u, x0);
      ASSERT_LT(p.u, x1);
      ASSERT_GE(p.v, y0);
      ASSERT_LT(p.v, y1);
      if (mask.Row(p.v)[p.u] != 0) continue;
      ++extra;
      EXPECT_GE(p.z_mm, r.head_z_mm - pose::kBandNearMm) << f.frame;
      EXPECT_LE(p.z_mm, r.head_z_mm + pose::kBandFarMm) << f.frame;
    }
    with_extra += extra > 0;
  }
  EXPECT_GT(heads, 50);
  EXPECT_GT(with_extra * 10, heads * 9) << with_extra << " of " << heads << " heads sampled beside the mask";
}

// No heap in Init or Process, in every configuration the product offers
// (hpe run's options): the default, the depth silhouette alone, no pose
// model, census stereo, whole-frame stereo and detection (no regions), no
// wider near range, the head band samples, whole-pixel disparities. Frames
// 0..23 of the demo: the empty room, the first detection, tracking.
Pipeline g_config_pipeline;

// The ranges of the detector's scan around a silhouette-tracked head.
TEST(PipelineConfig, DetectRegionSettingsAreChecked) {
  PipelineConfig c;
  EXPECT_EQ(c.Validate(), Status::kOk);
  EXPECT_EQ(c.detect_roi_margin_pct, 50);
  EXPECT_EQ(c.detect_roi_every, 1);
  for (int32_t v : {-1, 801}) {
    PipelineConfig b;
    b.detect_roi_margin_pct = v;
    EXPECT_EQ(b.Validate(), Status::kInvalidArgument) << v;
  }
  for (int32_t v : {0, 17}) {
    PipelineConfig b;
    b.detect_roi_every = v;
    EXPECT_EQ(b.Validate(), Status::kInvalidArgument) << v;
  }
  for (int32_t v : {0, 800}) {
    PipelineConfig b;
    b.detect_roi_margin_pct = v;
    EXPECT_EQ(b.Validate(), Status::kOk) << v;
  }
  PipelineConfig b;
  b.detect_roi_every = 16;
  EXPECT_EQ(b.Validate(), Status::kOk);
  // The stereo region's reach above and beside the head, in percent of the margin.
  EXPECT_EQ(c.roi_above_pct, 50);
  EXPECT_EQ(c.roi_side_pct, 75);
  for (int32_t v : {-1, 101}) {
    PipelineConfig a;
    a.roi_above_pct = v;
    EXPECT_EQ(a.Validate(), Status::kInvalidArgument) << v;
    PipelineConfig s;
    s.roi_side_pct = v;
    EXPECT_EQ(s.Validate(), Status::kInvalidArgument) << v;
  }
  for (int32_t v : {0, 100}) {
    PipelineConfig s;
    s.roi_side_pct = v;
    EXPECT_EQ(s.Validate(), Status::kOk) << v;
  }
}

// The angle filters' turn gate (filter/kalman.h fade_gate): 0 (off) .. 64, default 4.
TEST(PipelineConfig, TurnGateIsChecked) {
  EXPECT_EQ(PipelineConfig{}.turn_gate, 4);
  for (int32_t v : {-1, 65}) {
    PipelineConfig b;
    b.turn_gate = v;
    EXPECT_EQ(b.Validate(), Status::kInvalidArgument) << v;
  }
  for (int32_t v : {0, 1, 64}) {
    PipelineConfig b;
    b.turn_gate = v;
    EXPECT_EQ(b.Validate(), Status::kOk) << v;
  }
}

TEST(PipelineDemo, EveryConfigurationInitsAndRunsWithoutTheHeap) {
  dataset::Dataset ds;
  std::string err;
  if (!DemoAndCascade(&ds, &err)) GTEST_SKIP() << err;
  ASSERT_TRUE(tools::LoadEngineAssets(ds.calib_ini, "", &g_assets, &err)) << err;
  bool refused = false;
  const pose::PoseModel* with_model = DefaultModel(&refused);
  ASSERT_FALSE(refused) << DefaultModelPath();
  std::vector<tools::FrameImages> frames;
  for (const dataset::FrameRecord& f : ds.frames) {
    if (f.frame >= 24) break;
    frames.emplace_back();
    ASSERT_TRUE(tools::ReadFrameImages(f, &frames.back(), &err)) << err;
  }
  struct Variant {
    const char* name;
    PipelineConfig cfg;
    const pose::PoseModel* model;
  };
  std::vector<Variant> variants;
  const PipelineConfig base = tools::RunPipelineConfig();
  variants.push_back({"default", base, with_model});
  PipelineConfig c = base;
  c.seed_detector = false;
  variants.push_back({"depth only", c, with_model});
  variants.push_back({"no pose model", base, nullptr});
  c = base;
  c.stereo.cost = stereo::CostKind::kCensus;
  c.stereo_cost_from_model = false;
  variants.push_back({"census", c, with_model});
  c = base;
  c.roi_margin_heads = 0;
  c.detect_roi_margin_pct = 0;
  variants.push_back({"whole frames", c, with_model});
  c = base;
  c.near_fallback_mm = 0;
  variants.push_back({"no near range", c, with_model});
  c = base;
  c.samples = pose::SampleRegion::kHeadBand;
  variants.push_back({"head band", c, nullptr});
  c = base;
  c.stereo.subpixel = false;
  c.stereo.reference_kernels = true;
  variants.push_back({"whole pixels, scalar kernels", c, with_model});
  c = base;
  c.scan_frames = 1;
  c.coarse_search = false;
  variants.push_back({"every scale every frame, full-size search stereo", c, with_model});
  c = base;
  c.scan_frames = face::kMaxScanParts;
  c.region_claimants_inside = false;
  c.confirm_coarse_heads = false;
  variants.push_back({"the scan spread over 16 frames, the region's left-right check as the full frame's, search heads "
                      "unchecked", c, with_model});
  for (const Variant& v : variants) {
    SCOPED_TRACE(v.name);
    Status st = Status::kOk;
    const int64_t at_init = test::CountAllocations(
        [&] { st = g_config_pipeline.Init(v.cfg, &g_assets.calib, &g_assets.cascade, v.model); });
    ASSERT_EQ(st, Status::kOk);
    EXPECT_EQ(at_init, 0) << "Init allocated";
    int heads = 0;
    for (size_t i = 0; i < frames.size(); ++i) {
      PoseResult r;
      const int64_t n = test::CountAllocations(
          [&] { st = tools::ProcessFrame(&g_config_pipeline, frames[i], static_cast<int64_t>(i) * 66666, &r); });
      ASSERT_EQ(st, Status::kOk) << "frame " << i;
      EXPECT_EQ(n, 0) << "frame " << i << " allocated";
      heads += r.head_found;
    }
    EXPECT_GT(heads, 8) << "the person (from frame 8) is found";
  }
}

// With census chosen, the half-size search still matches with SAD (census only
// in the full-size regions around heads and in the check of search heads).
TEST(PipelineDemo, HalfSizeSearchMatchesWithSadWhateverTheCost) {
  dataset::Dataset ds;
  std::string err;
  if (!DemoAndCascade(&ds, &err)) GTEST_SKIP() << err;
  ASSERT_TRUE(tools::LoadEngineAssets(ds.calib_ini, "", &g_assets, &err)) << err;
  PipelineConfig cfg = tools::RunPipelineConfig();
  cfg.stereo.cost = stereo::CostKind::kCensus;
  ASSERT_EQ(g_config_pipeline.Init(cfg, &g_assets.calib, &g_assets.cascade, nullptr), Status::kOk);
  EXPECT_EQ(g_config_pipeline.stereo_params().cost, stereo::CostKind::kCensus);
  EXPECT_EQ(g_config_pipeline.search_stereo_params().cost, stereo::CostKind::kSad);
}

// The pose model chooses the stereo cost (its flag bit 6: the cost its
// training patterns were matched with) unless the config says otherwise.
TEST(PipelineDemo, ThePoseModelChoosesTheStereoCost) {
  dataset::Dataset ds;
  std::string err;
  if (!DemoAndCascade(&ds, &err)) GTEST_SKIP() << err;
  bool refused = false;
  const pose::PoseModel* model = DefaultModel(&refused);
  ASSERT_FALSE(refused);
  if (model == nullptr) GTEST_SKIP() << "no default model";
  ASSERT_TRUE(tools::LoadEngineAssets(ds.calib_ini, "", &g_assets, &err)) << err;
  // The default model with the census flag set (offset 18 of the payload) and its CRC made again.
  std::vector<uint8_t> blob;
  ASSERT_TRUE(cli::ReadFile(DefaultModelPath(), &blob, &err)) << err;
  std::vector<uint8_t> flipped = blob;
  flipped[kBlobHeaderBytes + 18] ^= 64;
  const uint32_t crc = Crc32(std::span<const uint8_t>(flipped).subspan(kBlobHeaderBytes));
  for (int i = 0; i < 4; ++i) flipped[16 + i] = static_cast<uint8_t>(crc >> (8 * i));
  static pose::PoseModel other;
  ASSERT_EQ(other.Parse(flipped), Status::kOk);
  ASSERT_NE(other.census_stereo(), model->census_stereo());
  for (const pose::PoseModel* m : {model, static_cast<const pose::PoseModel*>(&other)}) {
    const stereo::CostKind own = m->census_stereo() ? stereo::CostKind::kCensus : stereo::CostKind::kSad;
    const stereo::CostKind not_own = m->census_stereo() ? stereo::CostKind::kSad : stereo::CostKind::kCensus;
    PipelineConfig cfg = tools::RunPipelineConfig();
    cfg.stereo.cost = not_own;
    ASSERT_EQ(g_config_pipeline.Init(cfg, &g_assets.calib, &g_assets.cascade, m), Status::kOk);
    EXPECT_EQ(g_config_pipeline.stereo_params().cost, own);
    cfg.stereo_cost_from_model = false;
    ASSERT_EQ(g_config_pipeline.Init(cfg, &g_assets.calib, &g_assets.cascade, m), Status::kOk);
    EXPECT_EQ(g_config_pipeline.stereo_params().cost, not_own);
  }
  // Without a model the cost is the config's.
  PipelineConfig cfg = tools::RunPipelineConfig();
  cfg.stereo.cost = stereo::CostKind::kCensus;
  ASSERT_EQ(g_config_pipeline.Init(cfg, &g_assets.calib, &g_assets.cascade, nullptr), Status::kOk);
  EXPECT_EQ(g_config_pipeline.stereo_params().cost, stereo::CostKind::kCensus);
}

// While nobody is tracked the pipeline matches the pair halved in size: its
// map must be, pixel for pixel, the halved pair's map (a matcher of its own
// on 2x2 means computed here) with every value doubled on 2x2 pixels. Frame
// 0 of the demo (the empty room): the wider near range, 0..95 px, halved to
// 0..47 with a 5-pixel block.
stereo::StereoMatcher g_half_matcher;
stereo::MatcherScratch g_half_scratch;

TEST(PipelineDemo, HalfSizeSearchStereoIsTheHalvedPairsMapDoubled) {
  dataset::Dataset ds;
  std::string err;
  if (!DemoAndCascade(&ds, &err)) GTEST_SKIP() << err;
  ASSERT_TRUE(tools::LoadEngineAssets(ds.calib_ini, "", &g_assets, &err)) << err;
  tools::FrameImages im;
  ASSERT_TRUE(tools::ReadFrameImages(ds.frames[0], &im, &err)) << err;
  PipelineConfig cfg = tools::RunPipelineConfig();
  cfg.coarse_search = true;
  ASSERT_EQ(g_config_pipeline.Init(cfg, &g_assets.calib, &g_assets.cascade, nullptr), Status::kOk);
  PoseResult r;
  ASSERT_EQ(tools::ProcessFrame(&g_config_pipeline, im, 0, &r), Status::kOk);
  ASSERT_FALSE(r.head_found);
  EXPECT_TRUE(r.stereo_coarse);
  EXPECT_FALSE(r.stereo_roi);
  const int32_t w = im.left.width, h = im.left.height, hw = w / 2, hh = h / 2;
  EXPECT_EQ(r.stereo_pixels, hw * hh);
  const stereo::MatcherParams& p = g_config_pipeline.search_stereo_params();
  EXPECT_EQ(p.min_disparity, 0);
  EXPECT_EQ(p.num_disparities, 48);
  EXPECT_EQ(p.block_size, 5);
  EXPECT_EQ(p.cost, stereo::CostKind::kSad);
  std::vector<uint8_t> l(static_cast<size_t>(hw) * hh), rr(l.size());
  const ConstGrayView L = g_config_pipeline.rectified_left(), R = g_config_pipeline.rectified_right();
  for (int32_t y = 0; y < hh; ++y)
    for (int32_t x = 0; x < hw; ++x) {
      auto mean = [&](const ConstGrayView& v) {
        const int s = v.Row(2 * y)[2 * x] + v.Row(2 * y)[2 * x + 1] + v.Row(2 * y + 1)[2 * x] + v.Row(2 * y + 1)[2 * x + 1];
        return static_cast<uint8_t>((s + 2) / 4);
      };
      l[static_cast<size_t>(y) * hw + x] = mean(L);
      rr[static_cast<size_t>(y) * hw + x] = mean(R);
    }
  std::vector<int16_t> half(l.size());
  ASSERT_EQ(g_half_matcher.Init(p, &g_half_scratch), Status::kOk);
  ASSERT_EQ(g_half_matcher.Compute(ConstGrayView(l.data(), hw, hh), ConstGrayView(rr.data(), hw, hh),
                                   ImageView<int16_t>(half.data(), hw, hh), GrayView()),
            Status::kOk);
  const ImageView<const int16_t> d = g_config_pipeline.disparity();
  int64_t valid = 0, differ = 0;
  for (int32_t y = 0; y < h; ++y)
    for (int32_t x = 0; x < w; ++x) {
      const int16_t v = half[static_cast<size_t>(y / 2) * hw + x / 2];
      const int16_t want = v == stereo::kInvalidDisparity ? v : static_cast<int16_t>(2 * v);
      valid += want != stereo::kInvalidDisparity;
      differ += d.Row(y)[x] != want;
    }
  EXPECT_EQ(differ, 0);
  EXPECT_GT(valid * 2, static_cast<int64_t>(w) * h) << "most of the room has a disparity";
}

// A head found on the half-size map is checked at full size in the same
// frame (PipelineConfig::confirm_coarse_heads). On the demo, the first head
// the search finds holds: the disparity in its box is then the full-size
// region matcher's, run here on the pipeline's rectified pair. The same
// frame again, with noise added to the right image over the head whose 2x2
// blocks each sum to zero (so the half-size pair and the head found on it do
// not change), has no full-size match there: the head is
// refused, not reported, and the next frame searches again.
TEST(PipelineDemo, AHeadFoundAtHalfSizeIsCheckedAtFullSize) {
  dataset::Dataset ds;
  std::string err;
  if (!DemoAndCascade(&ds, &err)) GTEST_SKIP() << err;
  ASSERT_TRUE(tools::LoadEngineAssets(ds.calib_ini, "", &g_assets, &err)) << err;
  ASSERT_TRUE(g_assets.calib.rectified_input) << "the demo is an ideal rectified pair";
  const PipelineConfig cfg = tools::RunPipelineConfig();
  ASSERT_TRUE(cfg.coarse_search && cfg.confirm_coarse_heads);
  std::vector<tools::FrameImages> frames(ds.frames.size());
  for (size_t i = 0; i < frames.size(); ++i) ASSERT_TRUE(tools::ReadFrameImages(ds.frames[i], &frames[i], &err)) << err;
  ASSERT_EQ(g_config_pipeline.Init(cfg, &g_assets.calib, &g_assets.cascade, nullptr), Status::kOk);
  size_t k = 0;
  PoseResult r;
  for (; k < frames.size(); ++k) {
    ASSERT_EQ(tools::ProcessFrame(&g_config_pipeline, frames[k], static_cast<int64_t>(k) * 66666, &r), Status::kOk);
    if (r.coarse_head_checked) break;
    EXPECT_FALSE(r.head_found && r.stereo_coarse) << "frame " << k << ": a half-size head reported unchecked";
  }
  ASSERT_LT(k, frames.size()) << "the search never found a head";
  ASSERT_TRUE(r.head_found);
  ASSERT_FALSE(r.coarse_head_refused);
  ASSERT_TRUE(r.stereo_coarse);
  const Rect box = r.head_box;
  stereo::MatcherParams p = r.wide_range ? g_config_pipeline.near_stereo_params() : g_config_pipeline.stereo_params();
  p.lr_claimants_inside_roi = cfg.region_claimants_inside;
  const int32_t w = frames[k].left.width, h = frames[k].left.height;
  std::vector<int16_t> full(static_cast<size_t>(w) * h, 0);
  ASSERT_EQ(g_half_matcher.Init(p, &g_half_scratch), Status::kOk);
  ASSERT_EQ(g_half_matcher.Compute(g_config_pipeline.rectified_left(), g_config_pipeline.rectified_right(),
                                   ImageView<int16_t>(full.data(), w, h), GrayView(), &box),
            Status::kOk);
  int32_t differ = 0, valid = 0;
  for (int32_t y = box.y; y < box.y + box.h; ++y)
    for (int32_t x = box.x; x < box.x + box.w; ++x) {
      const int16_t want = full[static_cast<size_t>(y) * w + x];
      differ += g_config_pipeline.disparity().At(x, y) != want;
      valid += want != stereo::kInvalidDisparity;
    }
  EXPECT_EQ(differ, 0);
  EXPECT_GT(4 * valid, box.w * box.h) << "the face has a full-size disparity";

  // The noise over the head (with a margin): each 2x2 block gets +a, -a in
  // its top row and -a, +a below, or the opposite, by a pseudo-random sign
  // per block (a pattern of period 2 alone would be invisible to both
  // prefilters, whose x-Sobel and [1 2 1] smoothing cancel it), a up to 60.
  tools::FrameImages bad = frames[k];
  io::Image& right = bad.right;
  const int32_t x0 = Max(0, box.x - box.w) & ~1, y0 = Max(0, box.y - box.h / 2) & ~1;
  const int32_t x1 = Min(w, box.x + 2 * box.w) & ~1, y1 = Min(h, box.y + box.h + box.h / 2) & ~1;
  uint32_t lcg = 12345;
  for (int32_t y = y0; y < y1; y += 2)
    for (int32_t x = x0; x < x1; x += 2) {
      int a = 60;
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
          const int v = right.row(y + dy)[x + dx];
          a = std::min({a, v, 255 - v});
        }
      lcg = lcg * 1664525u + 1013904223u;
      if ((lcg >> 31) != 0) a = -a;
      right.row(y)[x] = static_cast<uint8_t>(right.row(y)[x] + a);
      right.row(y)[x + 1] = static_cast<uint8_t>(right.row(y)[x + 1] - a);
      right.row(y + 1)[x] = static_cast<uint8_t>(right.row(y + 1)[x] - a);
      right.row(y + 1)[x + 1] = static_cast<uint8_t>(right.row(y + 1)[x + 1] + a);
    }
  ASSERT_EQ(g_config_pipeline.Init(cfg, &g_assets.calib, &g_assets.cascade, nullptr), Status::kOk);
  for (size_t i = 0; i < k; ++i) {
    ASSERT_EQ(tools::ProcessFrame(&g_config_pipeline, frames[i], static_cast<int64_t>(i) * 66666, &r), Status::kOk);
  }
  ASSERT_EQ(tools::ProcessFrame(&g_config_pipeline, bad, static_cast<int64_t>(k) * 66666, &r), Status::kOk);
  EXPECT_TRUE(r.stereo_coarse);
  EXPECT_TRUE(r.coarse_head_checked) << "the half-size search found the same head";
  EXPECT_TRUE(r.coarse_head_refused);
  EXPECT_FALSE(r.head_found);
  EXPECT_NE(r.status, TrackStatus::kTracking);
  ASSERT_EQ(tools::ProcessFrame(&g_config_pipeline, frames[k + 1], static_cast<int64_t>(k + 1) * 66666, &r),
            Status::kOk);
  EXPECT_TRUE(r.stereo_coarse) << "nothing tracked: the next frame searches at half size";
}

// The detector's lane kernels (engine/face/cascade_lanes.h) against its
// scalar path on the demo's faces: every 4th frame's left image, all scales,
// raw windows (no grouping): the same windows, the same count scanned, and
// windows accepted by every stage in the frames with a face.
face::FaceDetector g_lane_detector, g_scalar_detector;
face::FaceDetector::Scratch g_lane_scratch;
face::FaceDetections g_lane_faces, g_scalar_faces;

TEST(PipelineDemo, DetectorLaneKernelsFindTheSameWindowsOnTheDemo) {
  dataset::Dataset ds;
  std::string err;
  if (!DemoAndCascade(&ds, &err)) GTEST_SKIP() << err;
  ASSERT_TRUE(tools::LoadEngineAssets(ds.calib_ini, "", &g_assets, &err)) << err;
  face::DetectParams p;
  p.min_neighbors = 0;
  ASSERT_EQ(g_lane_detector.Init(&g_assets.cascade, p, &g_lane_scratch), Status::kOk);
  if (g_lane_detector.lane_kernel() == nullptr) GTEST_SKIP() << "no lane kernel on this target or CPU";
  p.reference_kernels = true;
  ASSERT_EQ(g_scalar_detector.Init(&g_assets.cascade, p, &g_lane_scratch), Status::kOk);
  ASSERT_EQ(g_scalar_detector.lane_kernel(), nullptr);
  int32_t accepted = 0;
  for (size_t i = 0; i < ds.frames.size(); i += 4) {
    tools::FrameImages im;
    ASSERT_TRUE(tools::ReadFrameImages(ds.frames[i], &im, &err)) << err;
    const ConstGrayView v(im.left.pixels.data(), im.left.width, im.left.height);
    ASSERT_EQ(g_lane_detector.Detect(v, &g_lane_faces), Status::kOk);
    ASSERT_EQ(g_scalar_detector.Detect(v, &g_scalar_faces), Status::kOk);
    ASSERT_EQ(g_lane_faces.count, g_scalar_faces.count) << "frame " << i;
    for (int32_t k = 0; k < g_lane_faces.count; ++k) ASSERT_EQ(g_lane_faces.faces[k], g_scalar_faces.faces[k]);
    EXPECT_EQ(g_lane_faces.windows_scanned, g_scalar_faces.windows_scanned) << "frame " << i;
    accepted += g_lane_faces.count;
  }
  RecordProperty("accepted_windows", accepted);
  EXPECT_GT(accepted, 20) << "the demo's faces leave windows accepted by every stage";
}

// The depth gate of the whole-frame scans (PipelineConfig::detect_depth_gate,
// face::DepthGate) on the demo: with it and without it every frame's result
// is the same (status, head box, distance, source), while the whole-frame
// scans run fewer windows.
TEST(PipelineDemo, DepthGateKeepsEveryHeadAndScansFewerWindows) {
  dataset::Dataset ds;
  std::string err;
  if (!DemoAndCascade(&ds, &err)) GTEST_SKIP() << err;
  ASSERT_TRUE(tools::LoadEngineAssets(ds.calib_ini, "", &g_assets, &err)) << err;
  std::vector<tools::FrameImages> frames(ds.frames.size());
  for (size_t i = 0; i < frames.size(); ++i) ASSERT_TRUE(tools::ReadFrameImages(ds.frames[i], &frames[i], &err)) << err;
  std::vector<PoseResult> out[2];
  int64_t windows[2] = {0, 0};
  int32_t whole_scans = 0;
  for (int32_t gated = 0; gated < 2; ++gated) {
    PipelineConfig cfg = tools::RunPipelineConfig();
    ASSERT_TRUE(cfg.detect_depth_gate) << "the gate is on by default";
    cfg.detect_depth_gate = gated == 1;
    ASSERT_EQ(g_config_pipeline.Init(cfg, &g_assets.calib, &g_assets.cascade, nullptr), Status::kOk);
    for (size_t k = 0; k < frames.size(); ++k) {
      PoseResult r;
      ASSERT_EQ(tools::ProcessFrame(&g_config_pipeline, frames[k], static_cast<int64_t>(k) * 66666, &r), Status::kOk);
      if (r.detector_ran && !r.detector_roi) {
        windows[gated] += g_config_pipeline.detections().windows_scanned;
        whole_scans += gated;
      }
      out[gated].push_back(r);
    }
  }
  ASSERT_GT(whole_scans, 5);
  int32_t heads = 0;
  for (size_t k = 0; k < frames.size(); ++k) {
    const PoseResult& a = out[0][k];
    const PoseResult& b = out[1][k];
    EXPECT_EQ(a.status, b.status) << "frame " << k;
    EXPECT_EQ(a.head_found, b.head_found) << "frame " << k;
    EXPECT_EQ(a.head_box, b.head_box) << "frame " << k;
    EXPECT_EQ(a.head_z_mm, b.head_z_mm) << "frame " << k;
    EXPECT_EQ(a.head_source, b.head_source) << "frame " << k;
    EXPECT_EQ(a.faces_detected, b.faces_detected) << "frame " << k;
    heads += b.head_found ? 1 : 0;
  }
  EXPECT_GE(heads, 55);
  EXPECT_LT(windows[1] * 10, windows[0] * 9) << windows[1] << " of " << windows[0] << " windows";
  RecordProperty("windows_ungated", std::to_string(windows[0]));
  RecordProperty("windows_gated", std::to_string(windows[1]));
}

// The soak: the demo looped (HPE_SOAK_FRAMES frames, default 10^4 in the
// host release build) through one pipeline that is never reset, timestamps
// running on: no allocation in any frame, and every loop after the first
// L + 1 gives the same outputs, frame for frame, as the loop L before it,
// L = lcm(2, the parts of the spread whole-frame scan) (the demo's 76 frames are
// not a multiple of the whole-frame detection period, 8, and a loop need not
// end where the spread scan began, so nearer loops differ in phase; the first
// loop starts from a fresh pipeline, whose disparity range is not the one a
// loop ends with). At least L + 2 loops are run.
Pipeline g_soak_pipeline;

TEST(PipelineSoak, TheDemoLoopedAllocatesNothingAndRepeatsItself) {
  dataset::Dataset ds;
  std::string err;
  if (!DemoAndCascade(&ds, &err)) GTEST_SKIP() << err;
  ASSERT_TRUE(tools::LoadEngineAssets(ds.calib_ini, "", &g_assets, &err)) << err;
  bool refused = false;
  const pose::PoseModel* model_ptr = DefaultModel(&refused);
  ASSERT_FALSE(refused) << DefaultModelPath();
  std::vector<tools::FrameImages> frames(ds.frames.size());
  for (size_t i = 0; i < ds.frames.size(); ++i) ASSERT_TRUE(tools::ReadFrameImages(ds.frames[i], &frames[i], &err)) << err;
  ASSERT_EQ(g_soak_pipeline.Init(tools::RunPipelineConfig(), &g_assets.calib, &g_assets.cascade, model_ptr), Status::kOk);
  const size_t n = frames.size();
  const int64_t lag = std::lcm(int64_t{2}, static_cast<int64_t>(g_soak_pipeline.scan_parts()));
  int64_t total = std::max<int64_t>(HPE_SOAK_DEFAULT_FRAMES, (lag + 2) * static_cast<int64_t>(n));
  if (const char* env = std::getenv("HPE_SOAK_FRAMES"); env != nullptr && env[0] != '\0') total = std::atoll(env);
  ASSERT_GE(total, (lag + 2) * static_cast<int64_t>(n)) << "HPE_SOAK_FRAMES: at least " << lag + 2 << " loops";
  std::vector<std::vector<uint32_t>> loops(static_cast<size_t>(lag), std::vector<uint32_t>(n));  // the last lag loops
  std::vector<uint32_t> now(n);
  int64_t allocations = 0, heads = 0, compared = 0, mismatches = 0;
  const int64_t period_us = ds.frames.size() > 1 ? ds.frames[1].time_us - ds.frames[0].time_us : 66666;
  for (int64_t k = 0; k < total; ++k) {
    const size_t i = static_cast<size_t>(k % static_cast<int64_t>(n));
    const int64_t loop = k / static_cast<int64_t>(n);
    PoseResult r;
    Status st = Status::kOk;
    allocations += test::CountAllocations(
        [&] { st = tools::ProcessFrame(&g_soak_pipeline, frames[i], k * period_us, &r); });
    ASSERT_EQ(st, Status::kOk) << "frame " << k;
    heads += r.head_found;
    const int32_t fields[] = {static_cast<int32_t>(r.status), r.head_found,    r.head_box.x,     r.head_box.y,
                              r.head_box.w,                   r.head_box.h,    r.head_x_mm,      r.head_y_mm,
                              r.head_z_mm,                    r.confidence,    r.faces_detected, r.pan.raw(),
                              r.tilt.raw(),                   r.roll.raw(),    r.pan_raw.raw(),  r.looking_at_robot};
    uint32_t h = Crc32(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(fields), sizeof fields));
    const ImageView<const int16_t> d = g_soak_pipeline.disparity();
    for (int32_t y = 0; y < d.height(); y += 7) {
      h = Crc32(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(d.Row(y)), sizeof(int16_t) * d.width()), h);
    }
    now[i] = h;
    std::vector<uint32_t>& lag_before = loops[static_cast<size_t>(loop % lag)];  // loop - lag, until overwritten below
    if (loop >= lag + 1) {
      ++compared;
      if (now[i] != lag_before[i] && ++mismatches <= 5) {
        ADD_FAILURE() << "frame " << k << " (loop " << loop << ", demo frame " << i << ") differs from " << lag
                      << " loops before";
      }
    }
    if (i + 1 == n) lag_before = now;
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(compared, 0);
  EXPECT_GE(heads * 76, total * 55) << "the person is found in (nearly) all of the 60 frames of each loop";
  std::printf("soak: %lld frames, %lld heads, %lld frames compared with %lld loops before, 0 allocations\n",
              static_cast<long long>(total), static_cast<long long>(heads), static_cast<long long>(compared),
              static_cast<long long>(lag));
}

Pipeline g_roi_pipeline;
WithScratch<face::FaceDetector> g_full_detector;
face::FaceDetections g_full;

bool Overlaps(const Rect& a, const Rect& b) {  // IoU >= 0.5
  const int32_t ix = std::max(0, std::min(a.x + a.w, b.x + b.w) - std::max(a.x, b.x));
  const int32_t iy = std::max(0, std::min(a.y + a.h, b.y + b.h) - std::max(a.y, b.y));
  const int64_t inter = static_cast<int64_t>(ix) * iy;
  return 2 * inter >= static_cast<int64_t>(a.w) * a.h + static_cast<int64_t>(b.w) * b.h - inter;
}

TEST(PipelineDemo, DetectorOnTheTrackedHeadsRegionFindsTheWholeFramesFaces) {
  std::string why;
  if (Demo(false, &why) == nullptr) GTEST_SKIP() << why << " [looked at " << DemoDir() << "]";
  dataset::Dataset ds;
  std::string err;
  ASSERT_TRUE(dataset::ReadDataset(DemoDir(), &ds, &err)) << err;
  // No face can pass this depth check, so the skin model never seeds: the
  // depth silhouette tracks the head and the detector scans around it.
  PipelineConfig cfg = tools::RunPipelineConfig();
  cfg.face.face_check.min_face_width_mm = 1900;
  cfg.face.face_check.max_face_width_mm = 2000;
  cfg.face.face_check.typical_face_width_mm = 1950;
  ASSERT_EQ(g_roi_pipeline.Init(cfg, &g_assets.calib, &g_assets.cascade, nullptr), Status::kOk);
  ASSERT_EQ(g_full_detector.Init(&g_assets.cascade, cfg.detect), Status::kOk);
  int roi_frames = 0, roi_faces = 0, matched = 0, true_faces = 0, true_found = 0;
  for (const dataset::FrameRecord& f : ds.frames) {
    if (f.frame >= 40) break;  // enough: the person faces the camera from frame 8
    tools::FrameImages im;
    ASSERT_TRUE(tools::ReadFrameImages(f, &im, &err)) << err;
    const io::Image& left = im.left;
    PoseResult r;
    ASSERT_EQ(tools::ProcessFrame(&g_roi_pipeline, im, f.time_us, &r), Status::kOk);
    EXPECT_FALSE(r.model_built);
    if (!r.detector_roi) continue;
    EXPECT_TRUE(r.stereo_roi) << f.frame;
    ++roi_frames;
    ASSERT_EQ(g_full_detector.Detect(g_roi_pipeline.rectified_left(), &g_full), Status::kOk);
    const face::FaceDetections& roi = g_roi_pipeline.detections();
    // The scan grid of a window is not the whole frame's at every scale
    // (the region's origin divided by the scale is not whole), so borderline
    // windows differ: most faces agree, in both directions (measured: 17 of
    // 20 and 17 of 20).
    for (int32_t i = 0; i < roi.count; ++i) {
      ++roi_faces;
      bool found = false;
      for (int32_t j = 0; j < g_full.count && !found; ++j) found = Overlaps(roi.faces[i], g_full.faces[j]);
      matched += found;
    }
    for (int32_t j = 0; j < g_full.count; ++j) {
      const Rect& w = g_full.faces[j];
      bool on_head = false;
      ASSERT_TRUE(dataset::OnTrueHead(f, left.width, left.height, w.x + w.w / 2, w.y + w.h / 2, &on_head, &err)) << err;
      if (!on_head) continue;
      ++true_faces;
      bool found = false;
      for (int32_t i = 0; i < roi.count && !found; ++i) found = Overlaps(roi.faces[i], w);
      true_found += found;
    }
  }
  std::fprintf(stderr, "region scans: %d frames, %d of %d region faces in the whole frame's, %d of %d true faces\n",
               roi_frames, matched, roi_faces, true_found, true_faces);
  EXPECT_GE(roi_frames, 20);  // 32 frames with the person, every 8th scans the whole frame
  EXPECT_GE(true_faces, 15);
  EXPECT_GE(true_found * 100, 80 * true_faces) << true_found << " of " << true_faces;
  EXPECT_GE(matched * 100, 80 * roi_faces) << matched << " of " << roi_faces;
}

// Against a committed golden (tests/data/golden/pipeline/demo_engine_hashes),
// in every build, host included, so that a change on every architecture at
// once fails too: the demo's input images (76 CRCs: a renderer change shows
// here first), then each frame's engine output hash (boxes, disparity, head
// mask and points, pattern, raw and filtered angles) of the default run and
// of the depth-only run. Regenerate after an intended change with
// HPE_GOLDEN_RECORD=1 ctest --preset host -R SameOutputHashes.
TEST(PipelineDemo, SameOutputHashesOnEveryArchitecture) {
  std::string why;
  const std::vector<FrameOut>* colour = Demo(false, &why);
  if (colour == nullptr) GTEST_SKIP() << why << " [looked at " << DemoDir() << "]";
  const std::vector<FrameOut>* depth = Demo(true, &why);
  ASSERT_NE(depth, nullptr) << why;
  ASSERT_EQ(colour->size(), 76u);
  ASSERT_EQ(depth->size(), 76u);
  std::vector<int64_t> values;
  for (const FrameOut& f : *colour) values.push_back(f.input_crc);
  for (const FrameOut& f : *colour) values.push_back(f.hash);
  for (const FrameOut& f : *depth) values.push_back(f.hash);
  EXPECT_TRUE(test::MatchesGolden("pipeline/demo_engine_hashes", values,
                                  std::string("tests/pipeline/pipeline_demo_test.cpp, ") + HPE_BUILD_NAME));
}

}  // namespace
}  // namespace hpe::pipeline
