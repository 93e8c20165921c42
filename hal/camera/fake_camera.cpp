#include "hal/camera/fake_camera.h"

namespace hpe::hal {

namespace {
void Pattern(uint64_t n, const StereoFrameBuffers& out) {
  for (int32_t y = 0; y < out.left.height(); ++y) {
    for (int32_t x = 0; x < out.left.width(); ++x) {
      out.left.At(x, y) = static_cast<uint8_t>(x + y + n);
      out.right.At(x, y) = static_cast<uint8_t>(x + 4 + y + n);
      if (!out.colour.empty()) out.colour.At(x, y) = Rgb888{out.left.At(x, y), 128, 64};
    }
  }
}
}  // namespace

CameraStatus FakeCamera::Open() {
  if (cfg_.format.width <= 0 || cfg_.format.height <= 0) return CameraStatus::kInvalidArgument;
  open_ = true;
  return CameraStatus::kOk;
}

CameraStatus FakeCamera::Start() {
  if (!open_) return CameraStatus::kNotOpen;
  started_ = true;
  return CameraStatus::kOk;
}

CameraStatus FakeCamera::Grab(const StereoFrameBuffers& out, int32_t /*timeout_ms*/, FrameInfo* info) {
  if (!open_) return CameraStatus::kNotOpen;
  if (!started_) return CameraStatus::kNotStarted;
  if (!BuffersFit(out, cfg_.format)) return CameraStatus::kInvalidArgument;
  if (cfg_.frame_count != 0 && generated_ >= cfg_.frame_count) return CameraStatus::kEndOfStream;
  if (fault_left_ > 0) {
    --fault_left_;
    if (fault_ == CameraStatus::kDisconnected) was_disconnected_ = true;
    if (fault_ != CameraStatus::kTimeout) {
      ++dropped_;
      ++generated_;
    }
    return fault_;
  }
  if (was_disconnected_) {
    was_disconnected_ = false;
    ++reconnects_;
  }
  if (cfg_.generate != nullptr) {
    cfg_.generate(generated_, out, cfg_.user);
  } else {
    Pattern(generated_, out);
  }
  if (info != nullptr) {
    info->frame_number = next_;
    info->timestamp_us = static_cast<int64_t>(generated_) * cfg_.frame_period_us;
    info->has_device_pts = false;
    info->dropped_frames = dropped_;
    info->reconnects = reconnects_;
  }
  ++next_;
  ++generated_;
  return CameraStatus::kOk;
}

CameraStatus FakeCamera::Stop() {
  if (!open_) return CameraStatus::kNotOpen;
  started_ = false;
  return CameraStatus::kOk;
}

void FakeCamera::Close() {
  open_ = false;
  started_ = false;
}

}  // namespace hpe::hal
