#include <gtest/gtest.h>

#include <vector>

#include "engine/core/arena.h"
#include "engine/core/prng.h"
#include "engine/face/blobs.h"
#include "engine/face/face_tracker.h"
#include "engine/face/head_model.h"
#include "engine/face/morphology.h"
#include "engine/face/skin_model.h"
#include "tests/face/scene.h"
#include "tests/support/heap_guard.h"

namespace hpe::face {
namespace {

TEST(SkinBin, IsTheExactFloorOfTheChromaticity) {
  // Every colour: the reciprocal-table arithmetic equals the division.
  int64_t wrong = 0;
  for (uint32_t r = 0; r < 256; ++r) {
    for (uint32_t g = 0; g < 256; ++g) {
      for (uint32_t b = 0; b < 256; ++b) {
        const uint32_t s = r + g + b;
        const uint32_t rb = s ? std::min<uint32_t>(kSkinBins * r / s, kSkinBins - 1) : 0;
        const uint32_t gb = s ? std::min<uint32_t>(kSkinBins * g / s, kSkinBins - 1) : 0;
        wrong += SkinBin(static_cast<uint8_t>(r), static_cast<uint8_t>(g), static_cast<uint8_t>(b)) !=
                 static_cast<int32_t>(gb * kSkinBins + rb);
      }
    }
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_EQ(SkinBin(0, 0, 0), 0);
  EXPECT_EQ(SkinBin(255, 0, 0), kSkinBins - 1);                    // r = 1
  EXPECT_EQ(SkinBin(0, 255, 0), (kSkinBins - 1) * kSkinBins);      // g = 1
  EXPECT_EQ(SkinBin(100, 100, 100), 21 * kSkinBins + 21);          // 64/3 = 21.33
  EXPECT_EQ(SkinBin(200, 100, 100), 16 * kSkinBins + 32);          // r = 1/2, g = 1/4
}

TEST(SkinModel, BayesRatioFromTheFaceRegion) {
  // Left half skin-coloured, right half blue; the "face" is the left half.
  std::vector<Rgb888> px(64 * 32);
  std::vector<uint8_t> mask(64 * 32, 0);
  for (int y = 0; y < 32; ++y) {
    for (int x = 0; x < 64; ++x) {
      px[static_cast<size_t>(y) * 64 + x] = x < 32 ? Rgb888{200, 140, 110} : Rgb888{60, 80, 160};
      mask[static_cast<size_t>(y) * 64 + x] = x < 32 ? 1 : 0;
    }
  }
  // A few skin-coloured pixels outside the face: H+ = 1024, H- = 16 there.
  for (int i = 0; i < 16; ++i) px[static_cast<size_t>(i) * 64 + 40] = Rgb888{200, 140, 110};
  SkinModel m;
  SkinModelParams p;
  p.smoothing = 0;
  ASSERT_EQ(m.Init(p), Status::kOk);
  ASSERT_EQ(m.Build(ConstRgbView(px.data(), 64, 32), ConstGrayView(mask.data(), 64, 32)), Status::kOk);
  EXPECT_EQ(m.Probability(200, 140, 110), 251);  // 255 * 1024 / 1040 = 251.08
  EXPECT_EQ(m.Probability(60, 80, 160), 0);      // never on skin: ratio test fails
  EXPECT_EQ(m.Probability(0, 255, 0), 0);
  std::vector<uint8_t> map(64 * 32);
  ASSERT_EQ(m.ProbabilityMap(ConstRgbView(px.data(), 64, 32), GrayView(map.data(), 64, 32)), Status::kOk);
  EXPECT_EQ(map[0], 251);
  EXPECT_EQ(map[63], 0);
}

TEST(SkinModel, PriorScaleAndRefusals) {
  std::vector<Rgb888> px(16 * 16, Rgb888{200, 140, 110});
  SkinModel m;
  SkinModelParams p;
  p.smoothing = 0;
  p.exclude_margin_q8 = 0;
  // Box of 64 skin pixels, 192 of the same colour outside: both likelihoods
  // are 1, the ratio test (> 1) fails at even odds...
  ASSERT_EQ(m.Init(p), Status::kOk);
  ASSERT_EQ(m.BuildFromBox(ConstRgbView(px.data(), 16, 16), 0, 0, 8, 8), Status::kOk);
  EXPECT_EQ(m.Probability(200, 140, 110), 0);
  // ...and passes at prior odds 4: p = 255 * 4 / 5 = 204.
  p.prior_scale_q8 = 1024;
  ASSERT_EQ(m.Init(p), Status::kOk);
  ASSERT_EQ(m.BuildFromBox(ConstRgbView(px.data(), 16, 16), 0, 0, 8, 8), Status::kOk);
  EXPECT_EQ(m.Probability(200, 140, 110), 204);
  p.min_skin_pixels = 100;
  ASSERT_EQ(m.Init(p), Status::kOk);
  EXPECT_EQ(m.BuildFromBox(ConstRgbView(px.data(), 16, 16), 0, 0, 8, 8), Status::kNoData);
  EXPECT_TRUE(m.valid());  // the previous model stays
  ASSERT_EQ(m.Init(p), Status::kOk);
  EXPECT_EQ(m.BuildFromBox(ConstRgbView(px.data(), 16, 16), 10, 10, 8, 8), Status::kOutOfRange);
  // With a margin of a quarter box (2 px) around it: 8x8 in H+, the frame
  // (12x12 - 8x8 = 80 pixels) in neither, 112 in H-: again equal likelihoods,
  // 0 at even odds and 204 at odds 4.
  p.min_skin_pixels = 16;
  p.exclude_margin_q8 = 64;
  p.prior_scale_q8 = 256;
  ASSERT_EQ(m.Init(p), Status::kOk);
  ASSERT_EQ(m.BuildFromBox(ConstRgbView(px.data(), 16, 16), 4, 4, 8, 8), Status::kOk);
  EXPECT_EQ(m.Probability(200, 140, 110), 0);
  p.prior_scale_q8 = 1024;
  ASSERT_EQ(m.Init(p), Status::kOk);
  ASSERT_EQ(m.BuildFromBox(ConstRgbView(px.data(), 16, 16), 4, 4, 8, 8), Status::kOk);
  EXPECT_EQ(m.Probability(200, 140, 110), 204);
  // Unequal likelihoods: 48 skin + 16 blue in the box, 192 blue outside.
  for (int y = 0; y < 16; ++y) {
    for (int x = 0; x < 16; ++x) {
      const bool in_box = x < 8 && y < 8;
      px[static_cast<size_t>(y) * 16 + x] = (in_box && y < 6) ? Rgb888{200, 140, 110} : Rgb888{60, 80, 160};
    }
  }
  p.prior_scale_q8 = 256;
  p.exclude_margin_q8 = 0;
  ASSERT_EQ(m.Init(p), Status::kOk);
  ASSERT_EQ(m.BuildFromBox(ConstRgbView(px.data(), 16, 16), 0, 0, 8, 8), Status::kOk);
  EXPECT_EQ(m.Probability(200, 140, 110), 255);  // never outside the box
  // blue: H+ n- = 16 * 192 = 3072 < H- n+ = 192 * 64: not skin
  EXPECT_EQ(m.Probability(60, 80, 160), 0);
  p.prior_scale_q8 = 1;
  EXPECT_EQ(m.Init(p), Status::kInvalidArgument);
  SkinModel empty;
  std::vector<uint8_t> map(16 * 16);
  EXPECT_EQ(empty.ProbabilityMap(ConstRgbView(px.data(), 16, 16), GrayView(map.data(), 16, 16)),
            Status::kNotInitialised);
}

std::vector<uint8_t> Mask(const char* rows[], int h) {
  std::vector<uint8_t> m;
  for (int y = 0; y < h; ++y) {
    for (const char* c = rows[y]; *c; ++c) m.push_back(*c == '#' ? 255 : 0);
  }
  return m;
}

std::string Render(const std::vector<uint8_t>& m, int w) {
  std::string s;
  for (size_t i = 0; i < m.size(); ++i) {
    s += m[i] ? '#' : '.';
    if ((i + 1) % static_cast<size_t>(w) == 0) s += '\n';
  }
  return s;
}

TEST(Morphology, ClosingFillsOnePixelHolesAndGaps) {
  const char* in[] = {"........",
                      ".###.##.",
                      ".#.#.##.",
                      ".###.##.",
                      "........"};
  const std::vector<uint8_t> m = Mask(in, 5);
  std::vector<uint8_t> tmp(40), scratch(40), out(40);
  ASSERT_EQ(Close3x3(ConstGrayView(m.data(), 8, 5), GrayView(tmp.data(), 8, 5), GrayView(scratch.data(), 8, 5),
                     GrayView(out.data(), 8, 5)),
            Status::kOk);
  EXPECT_EQ(Render(out, 8),
            "........\n"
            ".######.\n"
            ".######.\n"
            ".######.\n"
            "........\n");
}

TEST(Morphology, DilateErodeAndBorders) {
  const char* in[] = {"#...",
                      "....",
                      "...#"};
  const std::vector<uint8_t> m = Mask(in, 3);
  std::vector<uint8_t> scratch(12), out(12);
  ASSERT_EQ(Dilate3x3(ConstGrayView(m.data(), 4, 3), GrayView(scratch.data(), 4, 3), GrayView(out.data(), 4, 3)),
            Status::kOk);
  EXPECT_EQ(Render(out, 4), "##..\n####\n..##\n");
  const std::vector<uint8_t> full(12, 255);
  ASSERT_EQ(Erode3x3(ConstGrayView(full.data(), 4, 3), GrayView(scratch.data(), 4, 3), GrayView(out.data(), 4, 3)),
            Status::kOk);
  EXPECT_EQ(Render(out, 4), "####\n####\n####\n");  // outside counts as foreground for erosion
  std::vector<uint8_t> small(4);
  EXPECT_EQ(Erode3x3(ConstGrayView(full.data(), 4, 3), GrayView(scratch.data(), 4, 3), GrayView(small.data(), 2, 2)),
            Status::kInvalidArgument);
}

// The word-at-a-time passes against the 3x3 definition, pixel by pixel, on
// random masks (any non-zero value is foreground) of every width up to 37 and
// with row padding: borders, tails and strides.
TEST(Morphology, WordPassesEqualThePixelDefinition) {
  Pcg32 rng(7);
  for (int32_t w = 1; w <= 37; ++w) {
    for (int32_t h : {1, 2, 3, 9}) {
      const int32_t stride = w + static_cast<int32_t>(rng.NextBelow(5));
      std::vector<uint8_t> in(static_cast<size_t>(stride) * h), tmp(in.size()), scratch(in.size()), out(in.size());
      for (uint8_t& v : in) v = rng.NextBelow(3) == 0 ? static_cast<uint8_t>(1 + rng.NextBelow(255)) : 0;
      const auto at = [&](const std::vector<uint8_t>& m, int32_t x, int32_t y, bool outside) {
        if (x < 0 || y < 0 || x >= w || y >= h) return outside;
        return m[static_cast<size_t>(y) * stride + x] != 0;
      };
      const auto view = [&](std::vector<uint8_t>& m) { return GrayView(m.data(), w, h, stride); };
      for (int op = 0; op < 3; ++op) {
        Status st;
        if (op == 0) st = Dilate3x3(ConstGrayView(in.data(), w, h, stride), view(scratch), view(out));
        else if (op == 1) st = Erode3x3(ConstGrayView(in.data(), w, h, stride), view(scratch), view(out));
        else st = Close3x3(ConstGrayView(in.data(), w, h, stride), view(tmp), view(scratch), view(out));
        ASSERT_EQ(st, Status::kOk);
        for (int32_t y = 0; y < h; ++y) {
          for (int32_t x = 0; x < w; ++x) {
            bool want = false;
            if (op == 2) {
              // Closing with the outside as background, input pixels kept.
              bool all = true;
              for (int32_t dy = -1; dy <= 1; ++dy)
                for (int32_t dx = -1; dx <= 1; ++dx) {
                  bool any = false;
                  for (int32_t ey = -1; ey <= 1; ++ey)
                    for (int32_t ex = -1; ex <= 1; ++ex) any |= at(in, x + dx + ex, y + dy + ey, false);
                  const bool inside = x + dx >= 0 && y + dy >= 0 && x + dx < w && y + dy < h;
                  all &= inside && any;
                }
              want = all || at(in, x, y, false);
            } else {
              bool any = false, all = true;
              for (int32_t dy = -1; dy <= 1; ++dy)
                for (int32_t dx = -1; dx <= 1; ++dx) {
                  any |= at(in, x + dx, y + dy, false);
                  all &= at(in, x + dx, y + dy, true);
                }
              want = op == 0 ? any : all;
            }
            ASSERT_EQ(out[static_cast<size_t>(y) * stride + x], want ? 255 : 0)
                << "op " << op << " " << w << "x" << h << " stride " << stride << " at " << x << "," << y;
          }
        }
      }
    }
  }
}

WithScratch<BlobExtractor> g_blobs;  // 2.4 MB: static storage, as on the board

TEST(Blobs, EightConnectedComponentsWithStatistics) {
  const char* in[] = {"##......#.",
                      "##.......#",
                      "..........",
                      "....###...",
                      "....###...",
                      "....###...",
                      "#........."};
  const std::vector<uint8_t> m = Mask(in, 7);
  BlobParams p;
  p.min_area = 1;
  StaticVector<Blob, kMaxBlobs> blobs;
  ASSERT_EQ(g_blobs.Init(p), Status::kOk);
  ASSERT_EQ(g_blobs.Extract(ConstGrayView(m.data(), 10, 7), &blobs), Status::kOk);
  ASSERT_EQ(blobs.size(), 4u);
  // Largest first: the 3x3 square, the 2x2 square, the diagonal pair, the single pixel.
  EXPECT_EQ(blobs[0].area, 9);
  EXPECT_EQ(blobs[0].x, 4);
  EXPECT_EQ(blobs[0].y, 3);
  EXPECT_EQ(blobs[0].w, 3);
  EXPECT_EQ(blobs[0].h, 3);
  EXPECT_EQ(blobs[0].cx_q4, 5 * 16);
  EXPECT_EQ(blobs[0].cy_q4, 4 * 16);
  EXPECT_EQ(blobs[1].area, 4);
  EXPECT_EQ(blobs[1].cx_q4, 8);  // 0.5 px
  EXPECT_EQ(blobs[2].area, 2);   // (8,0)-(9,1) joined diagonally
  EXPECT_EQ(blobs[2].w, 2);
  EXPECT_EQ(blobs[3].area, 1);
  EXPECT_EQ(g_blobs.LabelAt(9, 1), 3u);
  EXPECT_EQ(g_blobs.LabelAt(3, 3), 0u);
  p.min_area = 3;
  ASSERT_EQ(g_blobs.Init(p), Status::kOk);
  ASSERT_EQ(g_blobs.Extract(ConstGrayView(m.data(), 10, 7), &blobs), Status::kOk);
  EXPECT_EQ(blobs.size(), 2u);
  EXPECT_EQ(g_blobs.LabelAt(9, 1), 0u);
}

TEST(Blobs, UShapesMergeAndTheTableIsBounded) {
  // A comb: teeth start as separate labels and merge through the bottom bar.
  std::vector<uint8_t> comb(20 * 6, 0);
  for (int x = 0; x < 20; x += 2) {
    for (int y = 0; y < 5; ++y) comb[static_cast<size_t>(y) * 20 + x] = 255;
  }
  for (int x = 0; x < 20; ++x) comb[5 * 20 + x] = 255;
  BlobParams p;
  p.min_area = 1;
  StaticVector<Blob, kMaxBlobs> blobs;
  ASSERT_EQ(g_blobs.Init(p), Status::kOk);
  ASSERT_EQ(g_blobs.Extract(ConstGrayView(comb.data(), 20, 6), &blobs), Status::kOk);
  ASSERT_EQ(blobs.size(), 1u);
  EXPECT_EQ(blobs[0].area, 70);
  // 100 isolated pixels: the 64 first kept, 36 dropped and reported.
  std::vector<uint8_t> dots(40 * 10, 0);
  for (int i = 0; i < 100; ++i) dots[static_cast<size_t>(i / 20) * 2 * 40 + (i % 20) * 2] = 255;
  ASSERT_EQ(g_blobs.Init(p), Status::kOk);
  ASSERT_EQ(g_blobs.Extract(ConstGrayView(dots.data(), 40, 10), &blobs), Status::kOk);
  EXPECT_EQ(blobs.size(), static_cast<size_t>(kMaxBlobs));
  EXPECT_EQ(g_blobs.dropped_blobs(), 36);
}

TEST(Blobs, MedianDisparityAndMask) {
  std::vector<uint8_t> m(8 * 4, 0);
  std::vector<int16_t> d(8 * 4, -1);
  const int16_t vals[] = {100, 300, 200, -1, 250, 120};
  for (int i = 0; i < 6; ++i) {
    m[8 + 1 + i] = 255;
    d[8 + 1 + i] = vals[i];
  }
  BlobParams p;
  p.min_area = 1;
  p.min_disparity_pixels = 3;
  StaticVector<Blob, kMaxBlobs> blobs;
  ASSERT_EQ(g_blobs.Init(p), Status::kOk);
  ASSERT_EQ(g_blobs.Extract(ConstGrayView(m.data(), 8, 4), &blobs), Status::kOk);
  ASSERT_EQ(blobs.size(), 1u);
  ASSERT_EQ(g_blobs.MedianDisparity(DisparityView{ImageView<const int16_t>(d.data(), 8, 4), -1}, 0, &blobs[0]), Status::kOk);
  EXPECT_EQ(blobs[0].valid_disparity_pixels, 5);
  EXPECT_EQ(blobs[0].median_disparity_q4, 200);  // of 100 120 200 250 300
  std::vector<uint8_t> mask(8 * 4);
  ASSERT_EQ(g_blobs.BlobMask(0, GrayView(mask.data(), 8, 4)), Status::kOk);
  EXPECT_EQ(mask, m);
  EXPECT_EQ(g_blobs.BlobMask(1, GrayView(mask.data(), 8, 4)), Status::kOutOfRange);
}

TEST(HeadModel, DepthAndSizeFromDisparity) {
  const CameraGeometry g = test::Scene::Geometry();
  EXPECT_EQ(DepthMm(g, 384), 1500);    // 400 px * 90 mm / 24 px
  EXPECT_EQ(DepthMm(g, 0), 0);
  EXPECT_EQ(DepthMm(g, 1), 576000);
  EXPECT_EQ(SizeMm(g, 53, 1500), 199);  // 198.75
  Blob b;
  b.w = 53;
  b.h = 73;
  b.area = 53 * 73 * 785 / 1000;  // ellipse
  b.cx_q4 = 160 * 16;
  b.cy_q4 = 80 * 16;
  b.median_disparity_q4 = 384;
  HeadCandidate c;
  ASSERT_EQ(ScoreBlob(b, 0, g, HeadParams{}, &c), Status::kOk);
  EXPECT_EQ(c.distance_mm, 1500);
  EXPECT_EQ(c.width_mm, 199);
  EXPECT_EQ(c.height_mm, 274);
  EXPECT_EQ(c.center_x_mm, 0);
  EXPECT_EQ(c.center_y_mm, -150);  // 40 px above the centre at 1.5 m
  EXPECT_LT(c.cost_q16, 1 << 15);  // all four measures within 1 sigma
  EXPECT_GT(c.confidence, 150);
  b.median_disparity_q4 = kNoDisparity;
  EXPECT_EQ(ScoreBlob(b, 0, g, HeadParams{}, &c), Status::kNoData);
}

TEST(HeadModel, SelectHeadGateAndItsLooserCost) {
  const CameraGeometry g = test::Scene::Geometry();
  // A blob at 1.5 m a little too big for a head (64 x 90 px = 240 x 338 mm,
  // area 0.064 m2: z = 1, 1.6 and 2.6): cost about 5, above max_cost (4.5)
  // and below the gated 9.
  Blob b;
  b.w = 64;
  b.h = 90;
  b.area = 64 * 90 * 785 / 1000;
  b.cx_q4 = 160 * 16;
  b.cy_q4 = 80 * 16;
  b.median_disparity_q4 = 384;
  const Blob blobs[] = {b};
  HeadCandidate c;
  ASSERT_EQ(ScoreBlob(b, 0, g, HeadParams{}, &c), Status::kOk);
  ASSERT_GT(c.cost_q16, HeadParams{}.max_cost_q16);
  ASSERT_LT(c.cost_q16, HeadParams{}.max_cost_gated_q16);
  EXPECT_EQ(SelectHead(blobs, g, HeadParams{}, &c), Status::kNoData);
  // With a tracking gate around where it is, the looser cost applies.
  HeadPrior near{0, -150, 1500, 200};
  EXPECT_EQ(SelectHead(blobs, g, HeadParams{}, &c, &near), Status::kOk);
  EXPECT_EQ(c.distance_mm, 1500);
  // A gate elsewhere: 150 mm to the side but 120 mm higher counts double
  // vertically (sqrt(150^2 + 240^2) > 250).
  HeadPrior off{150, -270, 1500, 250};
  EXPECT_EQ(SelectHead(blobs, g, HeadParams{}, &c, &off), Status::kNoData);
  HeadPrior off_x{240, -150, 1500, 250};  // only across: inside
  EXPECT_EQ(SelectHead(blobs, g, HeadParams{}, &c, &off_x), Status::kOk);
  HeadPrior bad{0, 0, 1500, 0};
  EXPECT_EQ(SelectHead(blobs, g, HeadParams{}, &c, &bad), Status::kInvalidArgument);
  HeadParams p;
  p.max_cost_gated_q16 = p.max_cost_q16 - 1;
  EXPECT_EQ(p.Validate(), Status::kInvalidArgument);
}

// The whole colour-and-depth head finder on synthetic scenes: skin model from
// the face box, probability map, closing, blobs, median disparity, body model.
struct HeadFinder {
  std::vector<uint8_t> map, bin, tmp, scratch, closed;
  StaticVector<Blob, kMaxBlobs> blobs;
  SkinModel model;
  HeadFinder() : map(320 * 240), bin(map.size()), tmp(map.size()), scratch(map.size()), closed(map.size()) {}
  GrayView V(std::vector<uint8_t>& v) { return GrayView(v.data(), 320, 240); }

  Status Find(test::Scene& s, HeadCandidate* head) {
    HPE_RETURN_IF_ERROR(model.ProbabilityMap(s.rgb_view(), V(map)));
    HPE_RETURN_IF_ERROR(Threshold(V(map), 128, V(bin)));
    HPE_RETURN_IF_ERROR(Close3x3(V(bin), V(tmp), V(scratch), V(closed)));
    BlobParams bp;
    HPE_RETURN_IF_ERROR(g_blobs.Init(bp));
    HPE_RETURN_IF_ERROR(g_blobs.Extract(V(closed), &blobs));
    for (size_t i = 0; i < blobs.size(); ++i) {
      HPE_RETURN_IF_ERROR(g_blobs.MedianDisparity(s.disparity(), static_cast<int32_t>(i), &blobs[i]));
    }
    return SelectHead(blobs.span(), test::Scene::Geometry(), HeadParams{}, head);
  }
};

TEST(HeadFinder, ChoosesTheHeadNotTheHandOrTheWoodenPanel) {
  test::SceneOptions o;
  o.hand = true;
  o.panel = true;
  for (int z : {1000, 1500, 2500}) {
    o.z_mm = z;
    test::Scene s = MakeScene(o);
    HeadFinder f;
    const Rect& t = s.head;
    ASSERT_EQ(f.model.Init(SkinModelParams{}), Status::kOk);
    ASSERT_EQ(f.model.BuildFromBox(s.rgb_view(), t.x + t.w / 4, t.y + t.h / 4, t.w / 2, t.h / 2),
              Status::kOk);
    HeadCandidate head;
    int64_t allocs = 0;
    Status st;
    {
      test::HeapGuard guard;
      st = f.Find(s, &head);
      allocs = guard.allocations();
    }
    ASSERT_EQ(st, Status::kOk) << "z=" << z;
    EXPECT_EQ(allocs, 0);
    const Blob& b = f.blobs[static_cast<size_t>(head.blob_index)];
    // The chosen blob is the head: its centroid inside the true head box, its depth right.
    EXPECT_GE(b.cx_q4 / 16, t.x);
    EXPECT_LE(b.cx_q4 / 16, t.x + t.w);
    EXPECT_GE(b.cy_q4 / 16, t.y);
    EXPECT_LE(b.cy_q4 / 16, t.y + t.h);
    EXPECT_NEAR(head.distance_mm, z, z / 50) << "z=" << z;
    EXPECT_NEAR(head.center_x_mm, 0, 30);
    EXPECT_NEAR(head.width_mm, 200, 20);
    EXPECT_LT(head.cost_q16, 3 << 16);
  }
}

TEST(HeadFinder, NoPersonNoHead) {
  // Model built on a person, then the person leaves: hand and panel remain.
  test::SceneOptions o;
  o.hand = true;
  o.panel = true;
  test::Scene with = MakeScene(o);
  HeadFinder f;
  const Rect& t = with.head;
  ASSERT_EQ(f.model.Init(SkinModelParams{}), Status::kOk);
  ASSERT_EQ(f.model.BuildFromBox(with.rgb_view(), t.x + t.w / 4, t.y + t.h / 4, t.w / 2, t.h / 2),
            Status::kOk);
  o.person = false;
  test::Scene without = MakeScene(o);
  HeadCandidate head;
  EXPECT_EQ(f.Find(without, &head), Status::kNoData);
}

TEST(VerifyFaceByDepth, KeepsAPersonRefusesAPosterAndAWrongSize) {
  test::Scene s = MakeScene(test::SceneOptions{});
  const CameraGeometry g = test::Scene::Geometry();
  int32_t z = 0;
  FaceCheck why = FaceCheck::kNoDepth;
  EXPECT_EQ(VerifyFaceByDepth(s.head, s.disparity(), g, FaceCheckParams{}, &z, &why), Status::kOk);
  EXPECT_EQ(why, FaceCheck::kPassed);
  EXPECT_NEAR(z, 1500, 40);
  // The same box on the bare wall (a face on a poster): at the wall's depth
  // it is too wide for a face; and with any size allowed, the wall goes on
  // above it, so it is not the top of a silhouette.
  test::SceneOptions none;
  none.person = false;
  test::Scene wall = MakeScene(none);
  EXPECT_EQ(VerifyFaceByDepth(s.head, wall.disparity(), g, FaceCheckParams{}, &z, &why), Status::kNoData);
  EXPECT_EQ(why, FaceCheck::kWrongSize);
  FaceCheckParams any_size;
  any_size.max_face_width_mm = 2000;
  EXPECT_EQ(VerifyFaceByDepth(s.head, wall.disparity(), g, any_size, &z, &why), Status::kNoData);
  EXPECT_EQ(why, FaceCheck::kNotTop);
  // A detection 3x too small for a face at that depth (a face in a picture frame).
  const Rect tiny{s.head.x + s.head.w / 3, s.head.y + s.head.h / 3, s.head.w / 3, s.head.h / 3};
  EXPECT_EQ(VerifyFaceByDepth(tiny, s.disparity(), g, FaceCheckParams{}, &z, &why), Status::kNoData);
  EXPECT_EQ(why, FaceCheck::kWrongSize);
  // No disparity on the face.
  test::Scene blind = s;
  for (int16_t& d : blind.disp) d = -1;
  EXPECT_EQ(VerifyFaceByDepth(s.head, blind.disparity(), g, FaceCheckParams{}, &z, &why), Status::kNoData);
  EXPECT_EQ(why, FaceCheck::kNoDepth);
}

// A face beyond the farthest person distance (with its 1/8 margin) fails,
// one inside it passes; 0 means no limit.
TEST(VerifyFaceByDepth, AFaceBeyondTheFarthestPersonDistanceFails) {
  for (int z_true : {1600, 2200}) {
    test::SceneOptions o;
    o.z_mm = z_true;
    test::Scene s = MakeScene(o);
    const CameraGeometry g = test::Scene::Geometry();
    int32_t z = 0;
    FaceCheck why = FaceCheck::kNoDepth;
    FaceCheckParams p;
    ASSERT_EQ(VerifyFaceByDepth(s.head, s.disparity(), g, p, &z, &why), Status::kOk) << z_true;
    p.farthest_mm = 1800;  // deepest accepted: 2025 mm
    const Status st = VerifyFaceByDepth(s.head, s.disparity(), g, p, &z, &why);
    if (z_true == 1600) {
      EXPECT_EQ(st, Status::kOk);
      EXPECT_EQ(why, FaceCheck::kPassed);
    } else {
      EXPECT_NEAR(z, z_true, 60);
      EXPECT_EQ(st, Status::kNoData);
      EXPECT_EQ(why, FaceCheck::kBeyondRange);
      EXPECT_STREQ(FaceCheckName(why), "beyond the farthest person distance");
    }
  }
  FaceCheckParams bad;
  bad.farthest_mm = -1;
  EXPECT_EQ(bad.Validate(), Status::kInvalidArgument);
}

TEST(VerifyFaceByDepth, PlainClothingWithFewMatchesIsStillABody) {
  const test::Scene s = MakeScene(test::SceneOptions{});
  const CameraGeometry g = test::Scene::Geometry();
  const FaceCheckParams p;
  // Below the face, keep only every 4th row of disparities (75 % invalid, as
  // on a plain shirt): the valid rest is at the face's depth, so it passes.
  test::Scene plain = s;
  const int32_t body_top = s.head.y + s.head.h;
  for (int32_t y = body_top; y < plain.kH; ++y) {
    if (y % 4 == 0) continue;
    for (int32_t x = 0; x < plain.kW; ++x) plain.disp[static_cast<size_t>(y) * plain.kW + x] = -1;
  }
  int32_t z = 0;
  FaceCheck why = FaceCheck::kNoDepth;
  EXPECT_EQ(VerifyFaceByDepth(s.head, plain.disparity(), g, p, &z, &why), Status::kOk);
  EXPECT_EQ(why, FaceCheck::kPassed);
  // Every row but one in ten invalid: under 15 % of the box valid, no body.
  for (int32_t y = body_top; y < plain.kH; ++y) {
    if (y % 10 == 0) continue;
    for (int32_t x = 0; x < plain.kW; ++x) plain.disp[static_cast<size_t>(y) * plain.kW + x] = -1;
  }
  EXPECT_EQ(VerifyFaceByDepth(s.head, plain.disparity(), g, p, &z, &why), Status::kNoData);
  EXPECT_EQ(why, FaceCheck::kNoBody);
}

}  // namespace
}  // namespace hpe::face

namespace hpe::face {
namespace {

WithScratch<FaceTracker> g_tracker;  // ~4 MB at 640x480: static storage

TEST(FaceTracker, SeedsTracksLosesAndRebuilds) {
  FaceTrackerParams p;
  p.rebuild_after_frames = 3;
  p.depth_fallback = false;  // colour alone here; depth_head_test.cpp has both
  ASSERT_EQ(g_tracker.Init(p, test::Scene::Geometry()), Status::kOk);
  test::SceneOptions o;
  o.hand = true;
  test::Scene s = MakeScene(o);
  FaceResult r;
  // No detection yet: searching.
  ASSERT_EQ(g_tracker.Process(s.rgb_view(), s.disparity(), {}, &r), Status::kOk);
  EXPECT_EQ(r.state, FaceState::kSearching);
  EXPECT_TRUE(g_tracker.NeedsDetections());
  // A detection on the hand (no body under it, wrong size) does not seed the model.
  const Rect hand{250, 130, 36, 40};
  ASSERT_EQ(g_tracker.Process(s.rgb_view(), s.disparity(), std::span<const Rect>(&hand, 1), &r), Status::kOk);
  EXPECT_FALSE(r.model_built);
  // The real face seeds it and the head is found in the same frame.
  const Rect dets[] = {hand, s.head};
  int64_t allocs = 0;
  {
    test::HeapGuard g;
    ASSERT_EQ(g_tracker.Process(s.rgb_view(), s.disparity(), dets, &r), Status::kOk);
    allocs = g.allocations();
  }
  EXPECT_EQ(allocs, 0);
  EXPECT_TRUE(r.model_built);
  EXPECT_EQ(r.state, FaceState::kTracking);
  ASSERT_TRUE(r.head_found);
  EXPECT_NEAR(r.head.distance_mm, 1500, 30);
  const ConstGrayView mask = g_tracker.head_mask();
  EXPECT_EQ(mask.At(s.head.x + s.head.w / 2, s.head.y + s.head.h / 2), 255);
  EXPECT_EQ(mask.At(260, 140), 0);  // the hand is not in the head mask
  // The person walks to 2 m, 100 mm a frame: tracked without detections.
  for (int32_t z = 1600; z <= 2000; z += 100) {
    o.z_mm = z;
    test::Scene s2 = MakeScene(o);
    ASSERT_EQ(g_tracker.Process(s2.rgb_view(), s2.disparity(), {}, &r), Status::kOk);
    ASSERT_TRUE(r.head_found) << z;
    EXPECT_NEAR(r.head.distance_mm, z, 40);
  }
  HeadPrior gate;
  ASSERT_TRUE(g_tracker.Gate(&gate));
  EXPECT_NEAR(gate.z_mm, 2000, 40);
  EXPECT_EQ(gate.radius_mm, 200);  // head_step_mm, one frame after a head
  // The person leaves: 3 frames without a head drop the model.
  o.person = false;
  test::Scene empty = MakeScene(o);
  for (int i = 1; i <= 3; ++i) {
    ASSERT_EQ(g_tracker.Process(empty.rgb_view(), empty.disparity(), {}, &r), Status::kOk);
    EXPECT_FALSE(r.head_found);
    EXPECT_EQ(r.frames_without_head, i);
  }
  EXPECT_EQ(r.state, FaceState::kSearching);
  EXPECT_TRUE(g_tracker.NeedsDetections());
  EXPECT_FALSE(g_tracker.Gate(&gate));
}

TEST(FaceTracker, GateKeepsAHeadThatJumpsFromBeingTaken) {
  FaceTrackerParams p;
  p.rebuild_after_frames = 10;
  p.depth_fallback = false;
  ASSERT_EQ(g_tracker.Init(p, test::Scene::Geometry()), Status::kOk);
  test::SceneOptions o;
  test::Scene s = MakeScene(o);
  FaceResult r;
  ASSERT_EQ(g_tracker.Process(s.rgb_view(), s.disparity(), std::span<const Rect>(&s.head, 1), &r),
            Status::kOk);
  ASSERT_TRUE(r.head_found);
  // The same head-sized skin blob 1 m further away is no head movement a
  // person makes in one frame: refused while the gate (200 mm a frame, at
  // most 600) lasts.
  o.z_mm = 2500;
  test::Scene far = MakeScene(o);
  for (int i = 1; i <= 3; ++i) {
    ASSERT_EQ(g_tracker.Process(far.rgb_view(), far.disparity(), {}, &r), Status::kOk);
    EXPECT_FALSE(r.head_found) << i;
    HeadPrior gate;
    ASSERT_TRUE(g_tracker.Gate(&gate));
    EXPECT_EQ(gate.radius_mm, i < 2 ? 200 * (i + 1) : 600);
  }
  // With the gate off, the far head is taken at once.
  p.head_step_mm = 0;
  ASSERT_EQ(g_tracker.Init(p, test::Scene::Geometry()), Status::kOk);
  ASSERT_EQ(g_tracker.Process(s.rgb_view(), s.disparity(), std::span<const Rect>(&s.head, 1), &r),
            Status::kOk);
  ASSERT_EQ(g_tracker.Process(far.rgb_view(), far.disparity(), {}, &r), Status::kOk);
  EXPECT_TRUE(r.head_found);
  EXPECT_NEAR(r.head.distance_mm, 2500, 60);
}

TEST(FaceTracker, RefusesBadParamsAndUninitialisedUse) {
  FaceTrackerParams p;
  p.rebuild_after_frames = 0;
  EXPECT_EQ(g_tracker.Init(p, test::Scene::Geometry()), Status::kInvalidArgument);
  EXPECT_EQ(g_tracker.Init(FaceTrackerParams{}, CameraGeometry{}), Status::kInvalidArgument);
  static WithScratch<FaceTracker> fresh;
  test::Scene s = MakeScene(test::SceneOptions{});
  FaceResult r;
  EXPECT_EQ(fresh.Process(s.rgb_view(), s.disparity(), {}, &r), Status::kNotInitialised);
}

}  // namespace
}  // namespace hpe::face

namespace hpe::face {
namespace {

TEST(Blobs, DepthAwareConnectivitySplitsAFaceFromThePosterBehindIt) {
  // One connected mask; the left half at disparity 176 (1/16 px), the right
  // half at 96: different depths, two blobs. An invalid seam between them
  // (occlusion) joins neither: three blobs.
  std::vector<uint8_t> m(12 * 4, 255);
  std::vector<int16_t> d(12 * 4);
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 12; ++x) d[static_cast<size_t>(y) * 12 + x] = x < 6 ? 176 : 96;
  }
  BlobParams p;
  p.min_area = 1;
  StaticVector<Blob, kMaxBlobs> blobs;
  ASSERT_EQ(g_blobs.Init(p), Status::kOk);
  ASSERT_EQ(g_blobs.Extract(ConstGrayView(m.data(), 12, 4), DisparityView{ImageView<const int16_t>(d.data(), 12, 4), -1}, &blobs),
            Status::kOk);
  ASSERT_EQ(blobs.size(), 2u);
  EXPECT_EQ(blobs[0].area, 24);
  EXPECT_EQ(blobs[1].area, 24);
  for (int y = 0; y < 4; ++y) d[static_cast<size_t>(y) * 12 + 6] = -1;
  ASSERT_EQ(g_blobs.Init(p), Status::kOk);
  ASSERT_EQ(g_blobs.Extract(ConstGrayView(m.data(), 12, 4), DisparityView{ImageView<const int16_t>(d.data(), 12, 4), -1}, &blobs),
            Status::kOk);
  ASSERT_EQ(blobs.size(), 3u);
  EXPECT_EQ(blobs[0].area, 24);  // 6 columns at 176
  EXPECT_EQ(blobs[1].area, 20);  // 5 columns at 96
  EXPECT_EQ(blobs[2].area, 4);   // the invalid seam
  // Close disparities (within the step) stay one blob.
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 12; ++x) d[static_cast<size_t>(y) * 12 + x] = static_cast<int16_t>(160 + x * 2);
  }
  ASSERT_EQ(g_blobs.Init(p), Status::kOk);
  ASSERT_EQ(g_blobs.Extract(ConstGrayView(m.data(), 12, 4), DisparityView{ImageView<const int16_t>(d.data(), 12, 4), -1}, &blobs),
            Status::kOk);
  EXPECT_EQ(blobs.size(), 1u);
  ASSERT_EQ(g_blobs.Init(p), Status::kOk);
  ASSERT_EQ(g_blobs.Extract(ConstGrayView(m.data(), 12, 4), &blobs), Status::kOk);  // colour only
  EXPECT_EQ(blobs.size(), 1u);
}

}  // namespace
}  // namespace hpe::face
