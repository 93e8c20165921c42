#include "engine/stereo/reproject.h"

#include <gtest/gtest.h>

namespace hpe::stereo {
namespace {

DepthTable g_table;

TEST(StereoReproject, DepthFromDisparity) {
  ASSERT_EQ(g_table.Init({500, 120, 16 * 320, 16 * 240}), Status::kOk);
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
}

TEST(StereoReproject, BadParamsRefused) {
  EXPECT_EQ(g_table.Init({0, 120, 0, 0}), Status::kInvalidArgument);
  EXPECT_EQ(g_table.Init({500, 0, 0, 0}), Status::kInvalidArgument);
  EXPECT_EQ(g_table.Init({500, 120, -1, 0}), Status::kInvalidArgument);
  Point3Mm p;
  EXPECT_FALSE(g_table.Reproject(1, 1, 160, &p));  // failed Init leaves it unusable
}

}  // namespace
}  // namespace hpe::stereo
