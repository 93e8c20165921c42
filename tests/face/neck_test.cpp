// The head without the neck (issue 16): the cut on row profiles, and the
// tracker's head box on scenes with what real people have (a bare neck, an
// open collar, a beard, a turtleneck, a bald head), checked against the
// scene's own head (crown to chin); the seed choice between a good and an
// oversized detection.
#include <gtest/gtest.h>

#include <vector>

#include "engine/core/arena.h"
#include "engine/face/face_tracker.h"
#include "engine/face/neck.h"
#include "tests/face/scene.h"

namespace hpe::face {
namespace {

const CameraGeometry kCam{515 * 16, 90'000, 320 * 16, 240 * 16};

// A profile of `rows` rows at depth z: width(i) pixels centred at x = 100,
// every middle-third pixel at disparity(i) (1/16 px).
template <typename W, typename D>
std::vector<BlobRow> Profile(int32_t rows, W width, D disparity) {
  std::vector<BlobRow> out(static_cast<size_t>(rows));
  for (int32_t i = 0; i < rows; ++i) {
    const int32_t w = width(i);
    BlobRow& r = out[static_cast<size_t>(i)];
    r.x0 = static_cast<int16_t>(100 - w / 2);
    r.x1 = static_cast<int16_t>(r.x0 + w - 1);
    r.valid = static_cast<int16_t>(w - 2 * (w / 3));
    r.disparity_sum_q4 = r.valid * disparity(i);
  }
  return out;
}

int32_t Px(int32_t mm, int32_t z) { return PixelsOfMm(kCam, mm, z); }

TEST(NeckCut, ChinLineByTheDepthStepNear) {
  // At 0.85 m: a face 165 mm wide and 230 mm from the top to the chin, then
  // a neck 110 mm wide and 60 mm behind the chin, then an open collar.
  const int32_t z = 850, chin = Px(230, z), d_face = DisparityQ4(kCam, z), d_neck = DisparityQ4(kCam, z + 60);
  const auto rows = Profile(
      Px(360, z), [&](int32_t i) { return i < chin ? Px(165, z) : i < chin + Px(60, z) ? Px(110, z) : Px(150, z); },
      [&](int32_t i) { return i < chin ? d_face : d_neck; });
  const NeckDecision d = FindNeckCut(rows, z, kCam, NeckParams{});
  EXPECT_EQ(d.cut, NeckCut::kChin);
  EXPECT_NEAR(d.keep_rows, chin, 1);
  EXPECT_NEAR(d.step_mm, 60, 8);
  EXPECT_EQ(d.face_width_px, Px(165, z));
}

TEST(NeckCut, ChinLineByTheNarrowingFar) {
  // At 2.5 m the neck is at the face's depth within the noise: the width says
  // where the neck starts (the jaw meets it chin_below_narrowing_mm above the chin).
  const int32_t z = 2500, neck_top = Px(190, z), d = DisparityQ4(kCam, z);
  const auto rows = Profile(
      Px(330, z), [&](int32_t i) { return i < neck_top ? Px(165, z) : Px(100, z); }, [&](int32_t) { return d; });
  const NeckDecision n = FindNeckCut(rows, z, kCam, NeckParams{});
  EXPECT_EQ(n.cut, NeckCut::kNarrowing);
  EXPECT_EQ(n.keep_rows, neck_top + Px(NeckParams{}.chin_below_narrowing_mm, z));
}

TEST(NeckCut, AHeadAloneAndTheProportionFallback) {
  const int32_t z = 1500, d = DisparityQ4(kCam, z);
  // A head with no neck below (a turtleneck, a beard): nothing to cut.
  const auto head = Profile(Px(230, z), [&](int32_t) { return Px(165, z); }, [&](int32_t) { return d; });
  NeckDecision n = FindNeckCut(head, z, kCam, NeckParams{});
  EXPECT_EQ(n.cut, NeckCut::kNone);
  EXPECT_EQ(n.keep_rows, static_cast<int32_t>(head.size()));
  // Skin as wide as the face all the way down (hair over the shoulders taken
  // for skin), no depth step: cut at the body model's proportion.
  const auto tall = Profile(Px(400, z), [&](int32_t) { return Px(165, z); }, [&](int32_t) { return d; });
  n = FindNeckCut(tall, z, kCam, NeckParams{});
  EXPECT_EQ(n.cut, NeckCut::kRatio);
  EXPECT_EQ(n.keep_rows, (Px(165, z) * NeckParams{}.cut_ratio_q8 + 128) >> 8);
  // Off.
  NeckParams off;
  off.enabled = false;
  EXPECT_EQ(FindNeckCut(tall, z, kCam, off).cut, NeckCut::kNone);
  // A step larger than a throat's (the background behind) is not a chin.
  const int32_t d_far = DisparityQ4(kCam, z + 600);
  const auto behind = Profile(
      Px(260, z), [&](int32_t i) { return i < Px(200, z) ? Px(165, z) : Px(120, z); },
      [&](int32_t i) { return i < Px(200, z) ? d : d_far; });
  EXPECT_NE(FindNeckCut(behind, z, kCam, NeckParams{}).cut, NeckCut::kChin);
}

TEST(NeckParams, RefusesOutOfRange) {
  EXPECT_EQ(NeckParams{}.Validate(), Status::kOk);
  NeckParams p;
  p.max_head_mm = p.min_head_mm - 1;
  EXPECT_EQ(p.Validate(), Status::kInvalidArgument);
  p = NeckParams{};
  p.cut_ratio_q8 = p.max_ratio_q8 + 1;
  EXPECT_EQ(p.Validate(), Status::kInvalidArgument);
  p = NeckParams{};
  p.neck_width_q8 = p.max_neck_width_q8 + 1;
  EXPECT_EQ(p.Validate(), Status::kInvalidArgument);
}

WithScratch<FaceTracker> g_tracker;

// Seeds the tracker with the scene's face box and returns the head of the
// next frame.
FaceResult TrackedHead(const test::Scene& s, std::span<const Rect> seed) {
  FaceTrackerParams p;
  p.depth_fallback = false;
  EXPECT_EQ(g_tracker.Init(p, s.geometry()), Status::kOk);
  test::Scene c = s;
  FaceResult r;
  EXPECT_EQ(g_tracker.Process(c.rgb_view(), c.disparity(), seed, &r), Status::kOk);
  EXPECT_TRUE(r.model_built);
  EXPECT_EQ(g_tracker.Process(c.rgb_view(), c.disparity(), {}, &r), Status::kOk);
  return r;
}

struct Case {
  const char* name;
  test::SceneOptions o;
};

TEST(HeadBox, CrownToChinWhateverIsBelowTheFace) {
  std::vector<Case> cases;
  for (int z : {900, 1500}) {
    test::SceneOptions base;
    base.z_mm = z;
    base.scale = 2;
    base.head_cy = 90;
    base.neck_mm = 90;
    Case c{"bare neck", base};
    cases.push_back(c);
    c.name = "open collar";
    c.o.open_collar = true;
    cases.push_back(c);
    c = Case{"turtleneck", base};
    c.o.turtleneck = true;
    cases.push_back(c);
    c = Case{"beard and open collar", base};
    c.o.beard = true;
    c.o.open_collar = true;
    cases.push_back(c);
    c = Case{"bald, open collar", base};
    c.o.bald = true;
    c.o.open_collar = true;
    cases.push_back(c);
  }
  for (const Case& c : cases) {
    const test::Scene s = MakeScene(c.o);
    const FaceResult r = TrackedHead(s, std::span<const Rect>(&s.head, 1));
    ASSERT_TRUE(r.head_found) << c.name << " at " << c.o.z_mm;
    const Rect& t = s.head_full;
    const int32_t tol = 2 + t.h / 12;  // the cut's row within ~20 mm
    EXPECT_NEAR(r.blob.y, t.y, tol) << c.name << " at " << c.o.z_mm << ": the crown";
    EXPECT_NEAR(r.blob.y + r.blob.h, t.y + t.h, tol) << c.name << " at " << c.o.z_mm << ": the chin";
    EXPECT_NEAR(r.blob.w, t.w, 3) << c.name;
    // The head's centre: the middle of the true box, behind the face.
    const int32_t true_cy = CameraMm(s.geometry(), 8 * (2 * t.y + t.h - 1), s.geometry().cy_q4, c.o.z_mm);
    EXPECT_NEAR(r.head.centre_y_mm, true_cy, 25) << c.name << " at " << c.o.z_mm;
    // The mask holds no neck or collar pixel.
    const ConstGrayView m = g_tracker.head_mask();
    const int32_t below = t.y + t.h + tol + 2;
    for (int32_t y = below; y < s.kH; ++y) {
      for (int32_t x = 0; x < s.kW; ++x) ASSERT_EQ(m.At(x, y), 0) << c.name << " at " << x << "," << y;
    }
  }
}

TEST(SeedChoice, AnOversizedBoxAroundTheFaceDoesNotSeedTheModel) {
  test::SceneOptions o;
  o.scale = 2;
  o.head_cy = 90;
  o.neck_mm = 90;
  o.open_collar = true;
  const test::Scene s = MakeScene(o);
  // The oversized box comes first and is the largest: it reaches over the
  // hair, the wall and the collar, and passes the depth check.
  const Rect& f = s.head;
  const Rect big{f.x - f.w / 10, f.y - f.h / 8, f.w + 2 * (f.w / 10), f.h + f.h / 4};
  int32_t z = 0;
  ASSERT_EQ(VerifyFaceByDepth(big, s.disparity(), s.geometry(), FaceCheckParams{}, &z), Status::kOk);
  const Rect dets[] = {big, f};
  const FaceResult r = TrackedHead(s, dets);
  const SeedReport& seed = g_tracker.seed_report();
  EXPECT_EQ(seed.passed, 2);
  EXPECT_EQ(seed.contained, 1);
  EXPECT_EQ(seed.chosen, 1);  // the face's own box
  ASSERT_TRUE(r.head_found);
  EXPECT_NEAR(r.blob.y + r.blob.h, s.head_full.y + s.head_full.h, 2 + s.head_full.h / 12);
}

TEST(SeedChoice, AModelThatDoesNotFindItsOwnFaceIsDropped) {
  test::SceneOptions o;
  o.scale = 2;
  o.head_cy = 90;
  const test::Scene s = MakeScene(o);
  // A detection 40 % off the face, over the wall beside it: it passes the
  // depth check, but the model learnt from it finds skin in only about two
  // thirds of its own skin box (the wall's colours fill the rest of the
  // frame, so the Bayes ratio makes them background): with a required 78 %
  // it is dropped, while the face's own box (about 90 %) seeds.
  const Rect& f = s.head;
  const Rect off{f.x + f.w * 2 / 5, f.y, f.w, f.h};
  int32_t z = 0;
  ASSERT_EQ(VerifyFaceByDepth(off, s.disparity(), s.geometry(), FaceCheckParams{}, &z), Status::kOk);
  FaceTrackerParams p;
  p.depth_fallback = false;
  p.seed_min_inside_q8 = 200;
  ASSERT_EQ(g_tracker.Init(p, s.geometry()), Status::kOk);
  test::Scene c = s;
  FaceResult r;
  ASSERT_EQ(g_tracker.Process(c.rgb_view(), c.disparity(), std::span<const Rect>(&off, 1), &r), Status::kOk);
  EXPECT_FALSE(r.model_built);
  EXPECT_EQ(g_tracker.seed_report().implausible, 1);
  EXPECT_LT(g_tracker.seed_report().inside_q8, p.seed_min_inside_q8);
  EXPECT_TRUE(g_tracker.NeedsDetections());
  // With the face's own box as well, the face seeds.
  const Rect dets[] = {off, f};
  ASSERT_EQ(g_tracker.Process(c.rgb_view(), c.disparity(), dets, &r), Status::kOk);
  EXPECT_TRUE(r.model_built);
  EXPECT_EQ(g_tracker.seed_report().chosen, 1);
}

}  // namespace
}  // namespace hpe::face
