#include "engine/stereo/reproject.h"

#include <gtest/gtest.h>

namespace hpe::stereo {
namespace {

DepthTable g_table;

TEST(StereoReproject, DepthFromDisparity) {
  ASSERT_EQ(g_table.Init({16 * 500, 120000, 16 * 320, 16 * 240}), Status::kOk);
  EXPECT_EQ(g_table.DepthMm(10 * 16), 6000);          // 500 * 120 / 10
  EXPECT_EQ(g_table.DepthMm(7 * 16), 8571);           // 8571.43 -> 8571
  EXPECT_EQ(g_table.DepthMm(16 * 16 + 8), 3636);      // 60000 / 16.5 = 3636.36
  EXPECT_EQ(g_table.DepthMm(kInvalidDisparity), 0);
  EXPECT_EQ(g_table.DepthMm(0), 0);
  Point3Mm p;
  ASSERT_TRUE(g_table.Reproject(320 + 50, 240 - 25, 10 * 16, &p));
  EXPECT_EQ(p.z, 6000);
  EXPECT_EQ(p.x, 600);   // 50 px * 6000 / 500
  EXPECT_EQ(p.y, -300);
  EXPECT_FALSE(g_table.Reproject(1, 1, kInvalidDisparity, &p));
  // The table is the division: every disparity of several geometries.
  for (const CameraGeometry g : {CameraGeometry{16 * 500, 120000, 16 * 320, 16 * 240},
                                 CameraGeometry{16 * 377 + 5, 89'731, 16 * 160 + 3, 16 * 120 - 7},
                                 CameraGeometry{16 * 4000, 1'000'000, 0, 0}}) {
    ASSERT_EQ(g_table.Init(g), Status::kOk);
    for (int32_t d = -16; d <= DepthTable::kMaxD16 + 16; ++d) {
      const int16_t d16 = static_cast<int16_t>(d);
      ASSERT_EQ(g_table.DepthMm(d16), d > DepthTable::kMaxD16 ? 0 : hpe::DepthMm(g, d16)) << d;
    }
  }
}

TEST(StereoReproject, BadParamsRefused) {
  EXPECT_EQ(g_table.Init({0, 120000, 0, 0}), Status::kInvalidArgument);
  EXPECT_EQ(g_table.Init({16 * 500, 0, 0, 0}), Status::kInvalidArgument);
  EXPECT_EQ(g_table.Init({16 * 500, 120000, -1, 0}), Status::kInvalidArgument);
  Point3Mm p;
  EXPECT_FALSE(g_table.Reproject(1, 1, 160, &p));  // failed Init leaves it unusable
}

}  // namespace
}  // namespace hpe::stereo

#include "engine/core/rounding.h"
#include "engine/stereo/subpixel.h"

namespace hpe::stereo {
namespace {

TEST(StereoSubpixel, EqualsRoundedDivisionExhaustively) {
  for (int c0 = 0; c0 < 40; c0 += 3) {
    for (int cm = c0; cm < c0 + 300; ++cm) {
      for (int cp = c0; cp < c0 + 300; ++cp) {
        const int den = cm + cp - 2 * c0;
        const int want = den > 0 ? static_cast<int>(RoundedDiv(8 * (cm - cp), den)) : 0;
        ASSERT_EQ(SubpixelOffset16(cm, c0, cp), want) << cm << " " << c0 << " " << cp;
      }
    }
  }
  EXPECT_EQ(SubpixelOffset16(27342, 0, 0), 8);
  EXPECT_EQ(SubpixelOffset16(0, 0, 27342), -8);
  EXPECT_EQ(SubpixelOffset16(5, 5, 5), 0);
}

}  // namespace
}  // namespace hpe::stereo

namespace hpe::stereo {
namespace {

TEST(StereoSubpixel, EquiangularEqualsRoundedDivision) {
  for (int c0 = 0; c0 < 40; c0 += 7) {
    for (int cm = c0; cm < c0 + 300; ++cm) {
      for (int cp = c0; cp < c0 + 300; ++cp) {
        const int den = (cm > cp ? cm : cp) - c0;
        const int want = den > 0 ? static_cast<int>(RoundedDiv(8 * (cm - cp), den)) : 0;
        ASSERT_EQ(SubpixelOffset16(cm, c0, cp, true), want) << cm << " " << c0 << " " << cp;
      }
    }
  }
}

}  // namespace
}  // namespace hpe::stereo
