// The head-and-shoulders depth silhouette (engine/face/depth_head.h) on the
// synthetic scenes of scene.h, and the tracker that falls back on it.
#include <gtest/gtest.h>

#include <vector>

#include "engine/core/arena.h"
#include "engine/core/prng.h"
#include "engine/face/depth_head.h"
#include "engine/face/face_tracker.h"
#include "tests/face/scene.h"
#include "tests/support/heap_guard.h"

namespace hpe::face {
namespace {

DepthHeadFinder g_finder;
std::vector<uint8_t> g_mask;

struct Found {
  Status status = Status::kNoData;
  Blob blob;
  HeadCandidate head;
  DepthHeadCheck check = DepthHeadCheck::kNoSilhouette;
};

// Init with these parameters, then Find (the finder validates at Init).
Status FindWith(DepthHeadFinder& finder, DisparityView d, const CameraGeometry& g, const DepthHeadParams& p,
                const HeadParams& h, const HeadPrior* prior, GrayView mask, Blob* blob, HeadCandidate* out) {
  HPE_RETURN_IF_ERROR(finder.Init(p, h, g));
  return finder.Find(d, prior, mask, blob, out);
}

Found FindIn(const test::Scene& s, const HeadPrior* prior = nullptr, const DepthHeadParams& p = DepthHeadParams{}) {
  g_mask.assign(static_cast<size_t>(s.kW) * s.kH, 7);
  Found f;
  f.status = FindWith(g_finder, s.disparity(), s.geometry(), p, HeadParams{}, prior, GrayView(g_mask.data(), s.kW, s.kH),
                           &f.blob, &f.head);
  f.check = g_finder.last_check();
  return f;
}

uint8_t MaskAt(const test::Scene& s, int x, int y) { return g_mask[static_cast<size_t>(y) * s.kW + x]; }

// The wall behind the person without texture: no matches on it.
void BlankWall(test::Scene* s) {
  const int16_t wall = test::DispQ4(4000);
  for (int16_t& d : s->disp) d = d == wall ? -1 : d;
}

// The same blob box (every field that places it).
void ExpectSameBox(const Blob& got, const Blob& want) {
  EXPECT_EQ(got.x, want.x);
  EXPECT_EQ(got.y, want.y);
  EXPECT_EQ(got.w, want.w);
  EXPECT_EQ(got.h, want.h);
}

TEST(DepthHead, FindsTheHeadOfAPersonInFrontOfAWall) {
  const test::Scene s = MakeScene(test::SceneOptions{});  // head centre (160, 80) at 1.5 m, 53x69 px
  Found f = FindIn(s);  // sizes the test's mask
  int64_t allocations = 0;
  {
    test::HeapGuard guard;
    f = FindIn(s);
    allocations = guard.allocations();
  }
  EXPECT_EQ(allocations, 0);
  ASSERT_EQ(f.status, Status::kOk);
  EXPECT_EQ(f.check, DepthHeadCheck::kFound);
  EXPECT_EQ(f.head.blob_index, -1);
  EXPECT_NEAR(f.head.distance_mm, 1500, 30);
  // The box starts at the top of the head and spans the body model's 275 mm
  // (head and neck): 73 px at 1.5 m and f = 400 px.
  const int head_top = 80 - 69 / 2;
  EXPECT_NEAR(f.blob.y, head_top, 2);
  EXPECT_NEAR(f.blob.h, 73, 3);
  EXPECT_NEAR(f.blob.x + f.blob.w / 2, 160, 2);
  EXPECT_NEAR(f.head.width_mm, 200, 20);
  EXPECT_NEAR(f.head.center_x_mm, 0, 10);
  EXPECT_LT(f.head.cost_q16, HeadParams{}.max_cost_q16);
  // The mask: 255 on the head, 0 on the wall and the torso (every pixel written).
  EXPECT_EQ(MaskAt(s, 160, 80), 255);
  EXPECT_EQ(MaskAt(s, 160, 20), 0);
  EXPECT_EQ(MaskAt(s, 100, 80), 0);
  EXPECT_EQ(MaskAt(s, 160, 200), 0);
  int area = 0;
  for (uint8_t m : g_mask) {
    EXPECT_TRUE(m == 0 || m == 255);
    area += m == 255;
  }
  EXPECT_EQ(area, f.blob.area);
  EXPECT_GT(f.blob.valid_disparity_pixels, 0);
  EXPECT_GT(g_finder.last_score_q8(), 256);  // head all in band, background all behind, body below
}

TEST(DepthHead, DistancesAndImageSizes) {
  for (int scale : {1, 2}) {
    for (int z : {1100, 2000, 3000}) {
      test::SceneOptions o;
      o.scale = scale;
      o.z_mm = z;
      const test::Scene s = MakeScene(o);
      const Found f = FindIn(s);
      ASSERT_EQ(f.status, Status::kOk) << "scale " << scale << " z " << z << ": " << DepthHeadCheckName(f.check);
      EXPECT_NEAR(f.head.distance_mm, z, z / 40) << scale << " " << z;
      EXPECT_NEAR(f.blob.x + f.blob.w / 2, 160 * scale, 3 * scale) << scale << " " << z;
      EXPECT_EQ(MaskAt(s, 160 * scale, 80 * scale), 255) << scale << " " << z;
    }
  }
}

TEST(DepthHead, NoPersonNoHead) {
  test::SceneOptions o;
  o.person = false;
  o.hand = true;  // a hand at 1 m has nothing below it
  o.panel = true;
  EXPECT_EQ(FindIn(MakeScene(o)).status, Status::kNoData);
  // A cabinet 0.6 m wide at 2 m standing on the floor: its top is no head
  // (at head height there is cabinet on both sides).
  test::Scene cabinet = MakeScene(o);
  for (int y = 110; y < cabinet.kH; ++y) {
    for (int x = 100; x < 220; ++x) cabinet.disp[static_cast<size_t>(y) * cabinet.kW + x] = test::DispQ4(2000);
  }
  EXPECT_EQ(FindIn(cabinet).status, Status::kNoData);
  // A floor lamp at 2 m: a head-sized shade on a 3 cm pole: nothing
  // shoulder-wide below it.
  test::Scene lamp = MakeScene(o);
  for (int y = 60; y < lamp.kH; ++y) {
    const bool shade = y < 100;
    for (int x = shade ? 140 : 157; x < (shade ? 180 : 163); ++x) {
      lamp.disp[static_cast<size_t>(y) * lamp.kW + x] = test::DispQ4(2000);
    }
  }
  EXPECT_EQ(FindIn(lamp).status, Status::kNoData);
  // All of it without any match.
  test::Scene blind = MakeScene(o);
  for (int16_t& d : blind.disp) d = -1;
  EXPECT_EQ(FindIn(blind).status, Status::kNoData);
}

TEST(DepthHead, ASilhouetteNeedsSeenBackground) {
  // The person in front of a wall without texture (no matches): nothing
  // shows that the head stands out, so no head.
  test::Scene s = MakeScene(test::SceneOptions{});
  BlankWall(&s);
  EXPECT_EQ(FindIn(s).status, Status::kNoData);
}

// Keeps the wall's matches only in every sixth 8x8 cell (diagonally).
void SparseWall(test::Scene* s) {
  const int16_t wall = test::DispQ4(4000);
  for (int y = 0; y < s->kH; ++y) {
    for (int x = 0; x < s->kW; ++x) {
      int16_t& d = s->disp[static_cast<size_t>(y) * s->kW + x];
      if (d == wall && (x / 8 + y / 8) % 6 != 0) d = -1;
    }
  }
}

TEST(DepthHead, DimLightOutlineOnlyAndFewBackgroundMatches) {
  // Under a dim lamp an untextured face matches only at its outline, and the
  // wall beside it in a sixth of the cells: still a head.
  test::Scene s = MakeScene(test::SceneOptions{});
  const int16_t head = test::DispQ4(1500);
  for (int y = 0; y < s.kH; ++y) {
    for (int x = 0; x < s.kW; ++x) {
      int16_t& d = s.disp[static_cast<size_t>(y) * s.kW + x];
      const int dx = x - 160, dy = y - 80;
      if (d == head && dx * dx + dy * dy < 14 * 14) d = -1;  // the middle 28 px of the 53 px face
    }
  }
  SparseWall(&s);
  const Found f = FindIn(s);
  ASSERT_EQ(f.status, Status::kOk) << DepthHeadCheckName(f.check);
  EXPECT_NEAR(f.head.distance_mm, 1500, 30);
  EXPECT_NEAR(f.blob.x + f.blob.w / 2, 160, 3);
  // The sparse wall alone: each of its matched cells has its own depth on
  // both sides where anything matched, and too few matches to be a head.
  test::SceneOptions none;
  none.person = false;
  test::Scene wall = MakeScene(none);
  SparseWall(&wall);
  EXPECT_EQ(FindIn(wall).status, Status::kNoData);
}

TEST(DepthHead, PlainShirtWithFewMatchesIsStillABody) {
  // Below the chin, matches in the even columns of every fourth row only (a
  // plain shirt): cells are sampled on the even rows and columns, so each
  // cell below keeps 8 of its 16 samples and passes the default cell share
  // (37.5 %); with one row in eight (4 of 16, 25 %) it takes
  // min_cell_share 64.
  const test::Scene s = MakeScene(test::SceneOptions{});
  for (int every : {4, 8}) {
    test::Scene plain = s;
    for (int y = 120; y < plain.kH; ++y) {
      for (int x = 100; x < 220; ++x) {
        if (y % every != 0 || x % 2 != 0) plain.disp[static_cast<size_t>(y) * plain.kW + x] = -1;
      }
    }
    DepthHeadParams p;
    EXPECT_EQ(FindIn(plain, nullptr, p).status, every == 4 ? Status::kOk : Status::kNoData) << every;
    p.min_cell_share_q8 = 64;
    EXPECT_EQ(FindIn(plain, nullptr, p).status, Status::kOk) << every;
  }
}

TEST(DepthHead, TheGateRestrictsTheSearch) {
  const test::Scene s = MakeScene(test::SceneOptions{});
  const Found free = FindIn(s);
  ASSERT_EQ(free.status, Status::kOk);
  HeadPrior near{free.head.center_x_mm + 50, free.head.center_y_mm, free.head.distance_mm - 50, 200};
  EXPECT_EQ(FindIn(s, &near).status, Status::kOk);
  HeadPrior away{free.head.center_x_mm + 1000, free.head.center_y_mm, free.head.distance_mm, 400};
  EXPECT_EQ(FindIn(s, &away).status, Status::kNoData);
}

// With a prior only the cells near its gate are reduced
// (cells_near_prior_only): the same result as the whole map's cells, on
// scenes with the person anywhere, at 0.8-3.8 m, at both sizes, with holes
// and wild values, a second person beside, and priors near and far.
TEST(DepthHead, CellsNearThePriorFindWhatTheWholeMapFinds) {
  Pcg32 rng(1225);
  DepthHeadFinder whole_finder;
  std::vector<uint8_t> whole_mask;
  int found = 0, compared = 0;
  for (int iter = 0; iter < 160; ++iter) {
    test::SceneOptions o;
    o.scale = rng.NextBelow(3) == 0 ? 2 : 1;
    o.head_cx = rng.NextInRange(30, 290);
    o.head_cy = rng.NextInRange(40, 120);
    o.z_mm = rng.NextInRange(800, 3800);
    test::Scene s = MakeScene(o);
    if (rng.NextBelow(3) == 0) {
      test::SceneOptions b = o;
      b.head_cx = o.head_cx > 160 ? o.head_cx - 110 : o.head_cx + 110;
      b.z_mm = rng.NextInRange(900, 3500);
      const test::Scene other = MakeScene(b);
      const int16_t wall = test::DispQ4(4000, o.scale);
      for (size_t i = 0; i < s.disp.size(); ++i) {
        if (s.disp[i] == wall && other.disp[i] != wall) s.disp[i] = other.disp[i];
      }
    }
    const uint32_t holes = rng.NextBelow(4);
    for (int16_t& d : s.disp) {
      const uint32_t k = rng.NextBelow(64);
      if (k < holes * 6) d = -1;
      if (k == 63) d = static_cast<int16_t>(rng.NextInRange(-100, 3000));
    }
    const Found free = FindIn(s);
    for (int k = 0; k < 4; ++k) {
      HeadPrior prior{rng.NextInRange(-900, 900), rng.NextInRange(-600, 300), rng.NextInRange(500, 4200),
                      rng.NextInRange(30, 700)};
      if (free.status == Status::kOk && k < 3) {
        prior.x_mm = free.head.center_x_mm + rng.NextInRange(-200, 200);
        prior.y_mm = free.head.center_y_mm + rng.NextInRange(-100, 100);
        prior.z_mm = free.head.distance_mm + rng.NextInRange(-300, 300);
      }
      const Found near = FindIn(s, &prior);
      DepthHeadParams p;
      p.cells_near_prior_only = false;
      whole_mask.assign(static_cast<size_t>(s.kW) * s.kH, 7);
      Blob wb;
      HeadCandidate wh;
      const Status ws = FindWith(whole_finder, s.disparity(), s.geometry(), p, HeadParams{}, &prior,
                                 GrayView(whole_mask.data(), s.kW, s.kH), &wb, &wh);
      SCOPED_TRACE(testing::Message() << "scene " << iter << " prior " << k);
      ++compared;
      ASSERT_EQ(near.status, ws);
      EXPECT_EQ(near.check, whole_finder.last_check());
      EXPECT_EQ(g_finder.last_score_q8(), whole_finder.last_score_q8());
      EXPECT_EQ(g_mask, whole_mask);
      if (ws != Status::kOk) continue;
      ++found;
      ExpectSameBox(near.blob, wb);
      EXPECT_EQ(near.blob.area, wb.area);
      EXPECT_EQ(near.blob.cx_q4, wb.cx_q4);
      EXPECT_EQ(near.blob.cy_q4, wb.cy_q4);
      EXPECT_EQ(near.blob.median_disparity_q4, wb.median_disparity_q4);
      EXPECT_EQ(near.head.distance_mm, wh.distance_mm);
      EXPECT_EQ(near.head.cost_q16, wh.cost_q16);
    }
  }
  EXPECT_GT(found, compared / 4) << "too few heads found to compare";
  RecordProperty("heads_compared", found);
}

TEST(DepthHead, TheNearerOfTwoPeople) {
  // Two people, at 1.5 m and at 2.5 m beside: the better silhouette wins,
  // and each alone is found where it stands.
  test::SceneOptions a;
  a.head_cx = 90;
  test::Scene s = MakeScene(a);
  test::SceneOptions b;
  b.head_cx = 240;
  b.z_mm = 2500;
  const test::Scene other = MakeScene(b);
  const int16_t wall = test::DispQ4(4000);
  for (size_t i = 0; i < s.disp.size(); ++i) {
    if (s.disp[i] == wall && other.disp[i] != wall) s.disp[i] = other.disp[i];
  }
  const Found f = FindIn(s);
  ASSERT_EQ(f.status, Status::kOk);
  const int cx = f.blob.x + f.blob.w / 2;
  EXPECT_TRUE((cx > 80 && cx < 100) || (cx > 230 && cx < 250)) << cx;
  // Gated on the far one, the far one.
  const HeadPrior gate{CameraMm(s.geometry(), 16 * 240, s.geometry().cx_q4, 2500),
                       CameraMm(s.geometry(), 16 * 80, s.geometry().cy_q4, 2500), 2500, 400};
  const Found g = FindIn(s, &gate);
  ASSERT_EQ(g.status, Status::kOk);
  EXPECT_NEAR(g.blob.x + g.blob.w / 2, 240, 3);
  EXPECT_NEAR(g.head.distance_mm, 2500, 60);
}

TEST(DepthHead, RefusesBadInput) {
  const test::Scene s = MakeScene(test::SceneOptions{});
  std::vector<uint8_t> small(10 * 10);
  Blob b;
  HeadCandidate c;
  EXPECT_EQ(FindWith(g_finder, s.disparity(), s.geometry(), DepthHeadParams{}, HeadParams{}, nullptr,
                          GrayView(small.data(), 10, 10), &b, &c),
            Status::kInvalidArgument);
  g_mask.assign(static_cast<size_t>(s.kW) * s.kH, 0);
  const GrayView m(g_mask.data(), s.kW, s.kH);
  EXPECT_EQ(FindWith(g_finder, s.disparity(), s.geometry(), DepthHeadParams{}, HeadParams{}, nullptr, m, nullptr, &c),
            Status::kInvalidArgument);
  EXPECT_EQ(FindWith(g_finder, s.disparity(), CameraGeometry{}, DepthHeadParams{}, HeadParams{}, nullptr, m, &b, &c),
            Status::kInvalidArgument);
  const HeadPrior no_radius{0, 0, 1500, 0};
  EXPECT_EQ(FindWith(g_finder, s.disparity(), s.geometry(), DepthHeadParams{}, HeadParams{}, &no_radius, m, &b, &c),
            Status::kInvalidArgument);
  DepthHeadParams bad;
  bad.band_mm = 10;
  EXPECT_EQ(bad.Validate(), Status::kInvalidArgument);
  bad = DepthHeadParams{};
  bad.min_z_mm = bad.max_z_mm;
  EXPECT_EQ(bad.Validate(), Status::kInvalidArgument);
  bad = DepthHeadParams{};
  bad.max_side_share_q8 = 257;
  EXPECT_EQ(bad.Validate(), Status::kInvalidArgument);
  bad = DepthHeadParams{};
  bad.min_cell_share_q8 = 0;
  EXPECT_EQ(bad.Validate(), Status::kInvalidArgument);
  EXPECT_EQ(DepthHeadParams{}.Validate(), Status::kOk);
}

TEST(DepthHead, AnyMapOfAnySizeIsSafe) {
  // Random disparity maps (blocky, with holes and wild values) of sizes that
  // are not multiples of a cell, and the scene cut at odd sizes: never out of
  // bounds (ASan watches), and a head found lies inside the image with its
  // mask.
  Pcg32 rng(2026);
  const CameraGeometry g{400 * 16, 90'000, 160 * 16, 120 * 16};
  std::vector<int16_t> d;
  int found = 0;
  for (int iter = 0; iter < 300; ++iter) {
    const int w = rng.NextInRange(1, 333), h = rng.NextInRange(1, 250);
    d.assign(static_cast<size_t>(w) * h, -1);
    const int block = rng.NextInRange(1, 40);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        Pcg32 cell(static_cast<uint64_t>((x / block) * 7919 + (y / block)) * 31 + static_cast<uint64_t>(iter));
        const uint32_t kind = cell.NextBelow(4);
        int16_t v = kind == 0 ? -1 : static_cast<int16_t>(kind == 1 ? cell.NextInRange(-20, 4000) : 16 * (10 + kind * 6));
        if (rng.NextBelow(16) == 0) v = static_cast<int16_t>(rng.NextInRange(-32768, 32767));
        d[static_cast<size_t>(y) * w + x] = v;
      }
    }
    g_mask.assign(static_cast<size_t>(w) * h, 0);
    Blob b;
    HeadCandidate c;
    const Status st = FindWith(g_finder, DisparityView{ImageView<const int16_t>(d.data(), w, h), -1}, g, DepthHeadParams{}, HeadParams{},
                                    nullptr, GrayView(g_mask.data(), w, h), &b, &c);
    ASSERT_TRUE(st == Status::kOk || st == Status::kNoData) << StatusName(st);
    if (st != Status::kOk) continue;
    ++found;
    EXPECT_TRUE(b.x >= 0 && b.y >= 0 && b.w > 0 && b.h > 0 && b.x + b.w <= w && b.y + b.h <= h);
    int area = 0;
    for (uint8_t m : g_mask) area += m == 255;
    EXPECT_EQ(area, b.area);
  }
  // The person scene cut to odd sizes: the head stays found while it is whole.
  const test::Scene s = MakeScene(test::SceneOptions{});
  for (int w : {201, 203, 317}) {
    for (int h : {237, 239}) {
      std::vector<int16_t> cut(static_cast<size_t>(w) * h);
      for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) cut[static_cast<size_t>(y) * w + x] = s.disp[static_cast<size_t>(y) * s.kW + x];
      }
      g_mask.assign(static_cast<size_t>(w) * h, 0);
      Blob b;
      HeadCandidate c;
      EXPECT_EQ(FindWith(g_finder, DisparityView{ImageView<const int16_t>(cut.data(), w, h), -1}, s.geometry(), DepthHeadParams{},
                              HeadParams{}, nullptr, GrayView(g_mask.data(), w, h), &b, &c),
                Status::kOk)
          << w << "x" << h;
      EXPECT_NEAR(b.x + b.w / 2, 160, 3) << w << "x" << h;
    }
  }
  RecordProperty("random_maps_with_a_head", found);
}

WithScratch<FaceTracker> g_tracker;

TEST(FaceTracker, DepthSilhouetteStandsInUntilAFaceSeedsTheSkinModel) {
  ASSERT_EQ(g_tracker.Init(FaceTrackerParams{}, test::Scene::Geometry()), Status::kOk);
  test::SceneOptions o;
  o.hand = true;
  test::Scene s = MakeScene(o);
  FaceResult r;
  // No face detected (a head turned away): the silhouette gives the head.
  ASSERT_EQ(g_tracker.Process(s.rgb_view(), s.disparity(), {}, &r), Status::kOk);
  ASSERT_TRUE(r.head_found);
  EXPECT_EQ(r.source, HeadSource::kDepth);
  EXPECT_EQ(r.state, FaceState::kTracking);
  EXPECT_FALSE(r.model_built);
  EXPECT_TRUE(g_tracker.NeedsDetections());  // still no skin model: keep detecting
  EXPECT_NEAR(r.head.distance_mm, 1500, 30);
  EXPECT_EQ(g_tracker.head_mask().At(160, 80), 255);
  HeadPrior gate;
  ASSERT_TRUE(g_tracker.Gate(&gate));  // the depth head is tracked too
  EXPECT_EQ(gate.radius_mm, 200);
  // The face is detected: the skin model takes over.
  ASSERT_EQ(g_tracker.Process(s.rgb_view(), s.disparity(), std::span<const Rect>(&s.head, 1), &r),
            Status::kOk);
  EXPECT_TRUE(r.model_built);
  ASSERT_TRUE(r.head_found);
  EXPECT_EQ(r.source, HeadSource::kSkin);
  // The person leaves: no head from either.
  o.person = false;
  test::Scene empty = MakeScene(o);
  ASSERT_EQ(g_tracker.Process(empty.rgb_view(), empty.disparity(), {}, &r), Status::kOk);
  EXPECT_FALSE(r.head_found);
  EXPECT_EQ(r.source, HeadSource::kNone);
  // Off: without a face there is no head.
  FaceTrackerParams off;
  off.depth_fallback = false;
  ASSERT_EQ(g_tracker.Init(off, test::Scene::Geometry()), Status::kOk);
  ASSERT_EQ(g_tracker.Process(s.rgb_view(), s.disparity(), {}, &r), Status::kOk);
  EXPECT_FALSE(r.head_found);
  EXPECT_EQ(r.state, FaceState::kSearching);
}

// A false face (a skin-coloured poster 4 m away) seeds the skin model and
// the tracking gate; the person who then walks in at 1.5 m is outside that
// gate and the poster's colour model. The depth silhouette is not held to a
// gate that only the seed set, so it finds the person; once their head is
// found, the gate is theirs and does hold the silhouette.
TEST(FaceTracker, AFalseSeedFaceDoesNotGateTheDepthSilhouette) {
  ASSERT_EQ(g_tracker.Init(FaceTrackerParams{}, test::Scene::Geometry()), Status::kOk);
  test::SceneOptions o;
  o.panel = true;  // 180,120,80 at 10..110 x 20..80, 4 m away
  o.person = false;
  test::Scene room = MakeScene(o);
  const Rect poster_face{50, 40, 20, 20};  // 200 mm wide at 4 m: a plausible face size
  // No match above it (a plain wall): the "face" is the top of a silhouette,
  // so it passes the depth check, as the bookshelf face of seed 6061 did.
  const auto blank_above = [](test::Scene* sc) {
    for (int y = 0; y < 36; ++y)
      for (int x = 40; x < 80; ++x) sc->disp[static_cast<size_t>(y) * sc->kW + x] = -1;
  };
  blank_above(&room);
  FaceResult r;
  ASSERT_EQ(g_tracker.Process(room.rgb_view(), room.disparity(), std::span<const Rect>(&poster_face, 1), &r),
            Status::kOk);
  const SeedReport& seed = g_tracker.seed_report();
  ASSERT_TRUE(r.model_built) << "passed " << seed.passed << " implausible " << seed.implausible << " inside "
                             << seed.inside_q8 << " outside " << seed.outside_q8;
  EXPECT_FALSE(r.head_found);
  HeadPrior gate;
  ASSERT_TRUE(g_tracker.Gate(&gate));
  EXPECT_GT(gate.z_mm, 3500);  // at the wall
  o.person = true;
  o.head_cx = 220;
  test::Scene person = MakeScene(o);
  blank_above(&person);
  ASSERT_EQ(g_tracker.Process(person.rgb_view(), person.disparity(), {}, &r), Status::kOk);
  ASSERT_TRUE(r.head_found);
  EXPECT_EQ(r.source, HeadSource::kDepth);
  EXPECT_NEAR(r.head.distance_mm, 1500, 30);
  EXPECT_NEAR(r.blob.x + r.blob.w / 2, 220, 4);
  ASSERT_TRUE(g_tracker.Gate(&gate));
  EXPECT_NEAR(gate.z_mm, 1500, 30);  // the person's head gates now
  // A second person 1 m to the side is outside the person's gate: the
  // silhouette stays with the tracked head.
  o.head_cx = 80;
  o.panel = false;
  test::Scene moved = MakeScene(o);
  ASSERT_EQ(g_tracker.Process(moved.rgb_view(), moved.disparity(), {}, &r), Status::kOk);
  EXPECT_FALSE(r.head_found && r.source == HeadSource::kDepth && r.blob.x + r.blob.w / 2 < 120);
}

// The pipeline's full-size check refuses a head: the tracker is left as
// after a frame without one. Here the person is tracked at 1.5 m, then a
// (refused) head is found 1 m to the side; the gate stays on the person's
// last head, widened by one frame as after a frame without a head, and the
// head mask is empty.
TEST(FaceTracker, ARefusedHeadLeavesTheStateOfAFrameWithoutOne) {
  ASSERT_EQ(g_tracker.Init(FaceTrackerParams{}, test::Scene::Geometry()), Status::kOk);
  test::SceneOptions o;
  test::Scene s = MakeScene(o);
  FaceResult r;
  ASSERT_EQ(g_tracker.Process(s.rgb_view(), s.disparity(), std::span<const Rect>(&s.head, 1), &r), Status::kOk);
  ASSERT_TRUE(r.head_found);
  HeadPrior tracked;
  ASSERT_TRUE(g_tracker.Gate(&tracked));
  // The same person without a head in one frame: the gate one would get.
  o.person = false;
  test::Scene empty = MakeScene(o);
  ASSERT_EQ(g_tracker.Process(empty.rgb_view(), empty.disparity(), {}, &r), Status::kOk);
  ASSERT_FALSE(r.head_found);
  HeadPrior after_empty;
  ASSERT_TRUE(g_tracker.Gate(&after_empty));
  EXPECT_GT(after_empty.radius_mm, tracked.radius_mm);
  // Again from the tracked head: this time a head is found and refused.
  ASSERT_EQ(g_tracker.Init(FaceTrackerParams{}, test::Scene::Geometry()), Status::kOk);
  ASSERT_EQ(g_tracker.Process(s.rgb_view(), s.disparity(), std::span<const Rect>(&s.head, 1), &r), Status::kOk);
  ASSERT_TRUE(r.head_found);
  ASSERT_EQ(g_tracker.Process(s.rgb_view(), s.disparity(), {}, &r), Status::kOk);
  ASSERT_TRUE(r.head_found);
  EXPECT_EQ(g_tracker.head_mask().At(160, 80), 255);
  g_tracker.RefuseLastHead();
  HeadPrior refused;
  ASSERT_TRUE(g_tracker.Gate(&refused));
  EXPECT_EQ(refused.x_mm, after_empty.x_mm);
  EXPECT_EQ(refused.y_mm, after_empty.y_mm);
  EXPECT_EQ(refused.z_mm, after_empty.z_mm);
  EXPECT_EQ(refused.radius_mm, after_empty.radius_mm);
  EXPECT_EQ(g_tracker.head_mask().At(160, 80), 0);
  EXPECT_EQ(g_tracker.head_blob(), -1);
  EXPECT_FALSE(g_tracker.NeedsDetections());  // the skin model stays
  // A second refusal of the same frame changes nothing.
  g_tracker.RefuseLastHead();
  ASSERT_TRUE(g_tracker.Gate(&refused));
  EXPECT_EQ(refused.radius_mm, after_empty.radius_mm);
  // Refused for rebuild_after_frames frames in a row: the model is rebuilt,
  // as after as many frames without a head.
  for (int i = 1; i < FaceTrackerParams{}.rebuild_after_frames; ++i) {
    ASSERT_EQ(g_tracker.Process(s.rgb_view(), s.disparity(), {}, &r), Status::kOk);
    ASSERT_TRUE(r.head_found);
    g_tracker.RefuseLastHead();
  }
  EXPECT_TRUE(g_tracker.NeedsDetections());
  EXPECT_FALSE(g_tracker.Gate(&refused));
}

TEST(FaceTracker, ColourOnTheStereoRegionAloneFindsTheSameHead) {
  FaceTrackerParams p;
  p.depth_fallback = false;
  ASSERT_EQ(g_tracker.Init(p, test::Scene::Geometry()), Status::kOk);
  test::SceneOptions o;
  o.hand = true;
  test::Scene s = MakeScene(o);
  FaceResult whole, part;
  ASSERT_EQ(g_tracker.Process(s.rgb_view(), s.disparity(), std::span<const Rect>(&s.head, 1), &whole),
            Status::kOk);
  ASSERT_TRUE(whole.head_found);
  // The stereo region around the head (the hand at 250..286 x 130..170 is outside it).
  const Rect region{100, 10, 120, 200};
  ASSERT_EQ(g_tracker.Process(s.rgb_view(), s.disparity(), {}, &part, &region), Status::kOk);
  ASSERT_TRUE(part.head_found);
  EXPECT_EQ(part.source, HeadSource::kSkin);
  ExpectSameBox(part.blob, whole.blob);
  EXPECT_EQ(part.blob.area, whole.blob.area);
  EXPECT_EQ(part.blob.cx_q4, whole.blob.cx_q4);
  EXPECT_EQ(part.blob.cy_q4, whole.blob.cy_q4);
  EXPECT_EQ(part.head.distance_mm, whole.head.distance_mm);
  EXPECT_EQ(g_tracker.head_mask().At(160, 80), 255);
  EXPECT_EQ(g_tracker.probability_map().At(260, 140), 0);  // the hand: not looked at
  EXPECT_EQ(g_tracker.skin_mask().At(260, 140), 0);
  for (int y = 0; y < s.kH; ++y) {
    for (int x = 0; x < s.kW; ++x) {
      const bool inside = x >= region.x && x < region.x + region.w && y >= region.y && y < region.y + region.h;
      if (!inside) {
        ASSERT_EQ(g_tracker.head_mask().At(x, y), 0) << x << "," << y;
      }
    }
  }
  // A region outside the image, or empty, is refused.
  const Rect bad[] = {{0, 0, 0, 10}, {-1, 0, 10, 10}, {300, 0, 21, 10}, {0, 230, 10, 11}};
  for (const Rect& b : bad) {
    EXPECT_EQ(g_tracker.Process(s.rgb_view(), s.disparity(), {}, &part, &b), Status::kInvalidArgument);
  }
}

// silhouette_cut: colour finds and tracks the head; its mask, box and distance
// are those the silhouette finder alone gives next to the skin head (the
// oracle: the finder run by itself with that prior); where the silhouette
// has no head (the wall without matches) the skin head stays.
TEST(FaceTracker, TheSilhouetteCutsTheHeadColourFound) {
  test::Scene s = MakeScene(test::SceneOptions{});
  FaceResult skin;
  ASSERT_EQ(g_tracker.Init(FaceTrackerParams{}, test::Scene::Geometry()), Status::kOk);
  ASSERT_EQ(g_tracker.Process(s.rgb_view(), s.disparity(), std::span<const Rect>(&s.head, 1), &skin), Status::kOk);
  ASSERT_TRUE(skin.head_found);
  ASSERT_EQ(skin.source, HeadSource::kSkin);
  EXPECT_FALSE(skin.silhouette_cut);
  const std::vector<uint8_t> skin_mask(g_tracker.head_mask().Row(0), g_tracker.head_mask().Row(0) + s.kW * s.kH);

  FaceTrackerParams p;
  p.silhouette_cut = true;
  ASSERT_EQ(g_tracker.Init(p, test::Scene::Geometry()), Status::kOk);
  FaceResult r;
  ASSERT_EQ(g_tracker.Process(s.rgb_view(), s.disparity(), std::span<const Rect>(&s.head, 1), &r), Status::kOk);
  ASSERT_TRUE(r.head_found);
  EXPECT_EQ(r.source, HeadSource::kSkin);
  EXPECT_TRUE(r.silhouette_cut);
  EXPECT_EQ(g_tracker.head_blob(), skin.head.blob_index);
  const HeadPrior near{skin.head.center_x_mm, skin.head.center_y_mm, skin.head.distance_mm, 150};
  const Found f = FindIn(s, &near);
  ASSERT_EQ(f.status, Status::kOk);
  ExpectSameBox(r.blob, f.blob);
  EXPECT_EQ(r.head.distance_mm, f.head.distance_mm);
  EXPECT_EQ(r.head.centre_z_mm, f.head.distance_mm + HeadParams{}.centre_behind_depth_mm);
  const std::vector<uint8_t> cut(g_tracker.head_mask().Row(0), g_tracker.head_mask().Row(0) + s.kW * s.kH);
  EXPECT_EQ(cut, g_mask);
  EXPECT_NE(cut, skin_mask);  // the two rules cut the head differently

  // No silhouette (the wall without matches): the skin head.
  test::Scene bare = MakeScene(test::SceneOptions{});
  BlankWall(&bare);
  ASSERT_EQ(g_tracker.Init(p, test::Scene::Geometry()), Status::kOk);
  ASSERT_EQ(g_tracker.Process(bare.rgb_view(), bare.disparity(), std::span<const Rect>(&bare.head, 1), &r),
            Status::kOk);
  ASSERT_TRUE(r.head_found);
  EXPECT_EQ(r.source, HeadSource::kSkin);
  EXPECT_FALSE(r.silhouette_cut);
  EXPECT_EQ(g_tracker.head_mask().At(160, 80), 255);

  FaceTrackerParams bad = p;
  bad.silhouette_cut_radius_mm = 0;
  EXPECT_EQ(g_tracker.Init(bad, test::Scene::Geometry()), Status::kInvalidArgument);
}

}  // namespace
}  // namespace hpe::face
