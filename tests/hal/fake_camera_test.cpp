// hal/camera/fake_camera: the life cycle, the pattern, scripted faults.
#include "hal/camera/fake_camera.h"

#include <gtest/gtest.h>

#include <vector>

#include "tests/support/heap_guard.h"

namespace hpe::hal {
namespace {

TEST(FakeCamera, LifeCycleFramesAndFaults) {
  FakeCameraConfig c;
  c.format = {8, 4};
  c.frame_count = 6;
  FakeCamera cam(c);
  std::vector<uint8_t> l(32), r(32);
  StereoFrameBuffers out{GrayView(l.data(), 8, 4), GrayView(r.data(), 8, 4), RgbView()};
  FrameInfo info;
  EXPECT_EQ(cam.Grab(out, 0, &info), CameraStatus::kNotOpen);
  ASSERT_EQ(cam.Open(), CameraStatus::kOk);
  EXPECT_EQ(cam.Grab(out, 0, &info), CameraStatus::kNotStarted);
  ASSERT_EQ(cam.Start(), CameraStatus::kOk);
  const int64_t allocs = test::CountAllocations([&] { ASSERT_EQ(cam.Grab(out, 0, &info), CameraStatus::kOk); });
  EXPECT_EQ(allocs, 0);
  EXPECT_EQ(info.frame_number, 0u);
  EXPECT_EQ(l[8 * 2 + 3], 5);  // x 3 + y 2 + n 0
  EXPECT_EQ(r[0], 4);
  cam.InjectFault(CameraStatus::kDisconnected, 2);
  EXPECT_EQ(cam.Grab(out, 0, &info), CameraStatus::kDisconnected);
  EXPECT_EQ(cam.Grab(out, 0, &info), CameraStatus::kDisconnected);
  ASSERT_EQ(cam.Grab(out, 0, &info), CameraStatus::kOk);
  EXPECT_EQ(info.frame_number, 1u);
  EXPECT_EQ(info.dropped_frames, 2u);
  EXPECT_EQ(info.reconnects, 1u);
  EXPECT_EQ(info.timestamp_us, 3 * 33333);
  cam.InjectFault(CameraStatus::kTimeout, 1);
  EXPECT_EQ(cam.Grab(out, 0, &info), CameraStatus::kTimeout);
  ASSERT_EQ(cam.Grab(out, 0, &info), CameraStatus::kOk);
  ASSERT_EQ(cam.Grab(out, 0, &info), CameraStatus::kOk);
  EXPECT_EQ(cam.Grab(out, 0, &info), CameraStatus::kEndOfStream);
  std::vector<uint8_t> small(16);
  EXPECT_EQ(cam.Grab({GrayView(small.data(), 4, 4), GrayView(r.data(), 8, 4), RgbView()}, 0, &info),
            CameraStatus::kInvalidArgument);
  EXPECT_EQ(cam.Stop(), CameraStatus::kOk);
  cam.Close();
  EXPECT_STREQ(CameraStatusName(CameraStatus::kDisconnected), "disconnected");
}

}  // namespace
}  // namespace hpe::hal
