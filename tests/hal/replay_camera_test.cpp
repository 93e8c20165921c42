// hal/camera/replay_camera: a recording through the FrameSource life cycle:
// frame numbers and recorded times, a reader failure dropped and counted, the
// end of the recording, looping with times that keep increasing.
#include "hal/camera/replay_camera.h"

#include <gtest/gtest.h>

#include <vector>

#include "tests/support/heap_guard.h"

namespace hpe::hal {
namespace {

// Frame i: every left pixel i, right 100 + i, colour (i, 0, 0); recorded at
// 1000 + 40 000 i us. Frame `bad` cannot be read.
class TestReader final : public FrameReader {
 public:
  TestReader(uint64_t n, int64_t bad) : n_(n), bad_(bad) {}
  StreamFormat format() const override { return {4, 3}; }
  uint64_t count() const override { return n_; }
  CameraStatus Read(uint64_t index, const StereoFrameBuffers& out, int64_t* time_us) override {
    ++reads;
    if (static_cast<int64_t>(index) == bad_) return CameraStatus::kIoError;
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 4; ++x) {
        out.left.At(x, y) = static_cast<uint8_t>(index);
        out.right.At(x, y) = static_cast<uint8_t>(100 + index);
        if (!out.colour.empty()) out.colour.At(x, y) = Rgb888{static_cast<uint8_t>(index), 0, 0};
      }
    *time_us = 1000 + 40000 * static_cast<int64_t>(index);
    return CameraStatus::kOk;
  }
  int reads = 0;

 private:
  uint64_t n_;
  int64_t bad_;
};

struct Buffers {
  std::vector<uint8_t> l = std::vector<uint8_t>(12), r = std::vector<uint8_t>(12);
  std::vector<Rgb888> c = std::vector<Rgb888>(12);
  StereoFrameBuffers view() { return {GrayView(l.data(), 4, 3), GrayView(r.data(), 4, 3), RgbView(c.data(), 4, 3)}; }
};

TEST(ReplayCamera, DeliversTheRecordingThenEndsAndCountsUnreadableFrames) {
  TestReader reader(4, 2);
  ReplayConfig cfg;
  cfg.reader = &reader;
  ReplayCamera cam(cfg);
  Buffers b;
  FrameInfo info;
  EXPECT_EQ(cam.Grab(b.view(), 0, &info), CameraStatus::kNotOpen);
  ASSERT_EQ(cam.Open(), CameraStatus::kOk);
  EXPECT_EQ(cam.format().width, 4);
  EXPECT_EQ(cam.Grab(b.view(), 0, &info), CameraStatus::kNotStarted);
  ASSERT_EQ(cam.Start(), CameraStatus::kOk);
  const int64_t allocs = test::CountAllocations([&] { ASSERT_EQ(cam.Grab(b.view(), 0, &info), CameraStatus::kOk); });
  EXPECT_EQ(allocs, 0);
  EXPECT_EQ(info.frame_number, 0u);
  EXPECT_EQ(info.record_index, 0);
  EXPECT_EQ(info.timestamp_us, 1000);
  ASSERT_EQ(cam.Grab(b.view(), 0, &info), CameraStatus::kOk);
  EXPECT_EQ(b.l[5], 1);
  EXPECT_EQ(b.r[11], 101);
  EXPECT_EQ(b.c[0], (Rgb888{1, 0, 0}));
  EXPECT_EQ(cam.Grab(b.view(), 0, &info), CameraStatus::kIoError);  // frame 2: skipped
  ASSERT_EQ(cam.Grab(b.view(), 0, &info), CameraStatus::kOk);
  EXPECT_EQ(info.frame_number, 2u);  // delivered frames
  EXPECT_EQ(info.record_index, 3);
  EXPECT_EQ(info.timestamp_us, 121000);
  EXPECT_EQ(info.dropped_frames, 1u);
  EXPECT_EQ(cam.Grab(b.view(), 0, &info), CameraStatus::kEndOfStream);
  EXPECT_EQ(cam.Grab(b.view(), 0, &info), CameraStatus::kEndOfStream);
  EXPECT_EQ(reader.reads, 4);
  // Buffers of another size are refused before any read.
  std::vector<uint8_t> small(6);
  EXPECT_EQ(cam.Grab({GrayView(small.data(), 3, 2), GrayView(small.data(), 3, 2), RgbView()}, 0, &info),
            CameraStatus::kInvalidArgument);
  cam.Close();
  EXPECT_EQ(cam.Grab(b.view(), 0, &info), CameraStatus::kNotOpen);
}

TEST(ReplayCamera, LoopsWithIncreasingTimesAndRefusesAnEmptyRecording) {
  TestReader reader(3, -1);
  ReplayConfig cfg;
  cfg.reader = &reader;
  cfg.loop = true;
  ReplayCamera cam(cfg);
  ASSERT_EQ(cam.Open(), CameraStatus::kOk);
  ASSERT_EQ(cam.Start(), CameraStatus::kOk);
  Buffers b;
  FrameInfo info;
  int64_t last = -1;
  for (int i = 0; i < 7; ++i) {
    ASSERT_EQ(cam.Grab(b.view(), 0, &info), CameraStatus::kOk) << i;
    EXPECT_EQ(info.record_index, i % 3);
    EXPECT_EQ(info.frame_number, static_cast<uint64_t>(i));
    EXPECT_GT(info.timestamp_us, last);
    last = info.timestamp_us;
  }
  // Pass 2 starts one mean frame period (40 ms) after the last frame of pass 1.
  EXPECT_EQ(last, 1000 + 2 * (80000 + 40000));
  TestReader empty(0, -1);
  ReplayConfig e;
  e.reader = &empty;
  EXPECT_EQ(ReplayCamera(e).Open(), CameraStatus::kInvalidArgument);
  EXPECT_EQ(ReplayCamera(ReplayConfig{}).Open(), CameraStatus::kInvalidArgument);
}

}  // namespace
}  // namespace hpe::hal
