#include "hal/camera/replay_camera.h"

namespace hpe::hal {

CameraStatus ReplayCamera::Open() {
  if (cfg_.reader == nullptr || cfg_.reader->count() == 0) return CameraStatus::kInvalidArgument;
  const StreamFormat f = cfg_.reader->format();
  if (f.width <= 0 || f.height <= 0) return CameraStatus::kInvalidArgument;
  open_ = true;
  next_index_ = 0;
  return CameraStatus::kOk;
}

CameraStatus ReplayCamera::Start() {
  if (!open_) return CameraStatus::kNotOpen;
  started_ = true;
  return CameraStatus::kOk;
}

StreamFormat ReplayCamera::format() const {
  return cfg_.reader != nullptr ? cfg_.reader->format() : StreamFormat{};
}

CameraStatus ReplayCamera::Grab(const StereoFrameBuffers& out, int32_t /*timeout_ms*/, FrameInfo* info) {
  if (!open_) return CameraStatus::kNotOpen;
  if (!started_) return CameraStatus::kNotStarted;
  if (!BuffersFit(out, format())) return CameraStatus::kInvalidArgument;
  const uint64_t n = cfg_.reader->count();
  if (next_index_ >= n) {
    if (!cfg_.loop) return CameraStatus::kEndOfStream;
    // The next pass starts one mean frame period after the last frame, so
    // timestamps keep increasing.
    const int64_t span = last_time_us_ - first_time_us_;
    const int64_t period = n > 1 && span > 0 ? span / static_cast<int64_t>(n - 1) : 33333;
    ++passes_;
    pass_offset_us_ += span + period;
    next_index_ = 0;
  }
  const uint64_t index = next_index_++;
  int64_t t = 0;
  const CameraStatus s = cfg_.reader->Read(index, out, &t);
  if (s != CameraStatus::kOk) {
    ++dropped_;
    return s;
  }
  if (!have_first_) {
    first_time_us_ = t;
    have_first_ = true;
  }
  last_time_us_ = t;
  if (info != nullptr) {
    info->frame_number = delivered_;
    info->record_index = static_cast<int64_t>(index);
    info->timestamp_us = t + pass_offset_us_;
    info->has_device_pts = false;
    info->device_pts = 0;
    info->dropped_frames = dropped_;
    info->reconnects = 0;
  }
  ++delivered_;
  return CameraStatus::kOk;
}

CameraStatus ReplayCamera::Stop() {
  if (!open_) return CameraStatus::kNotOpen;
  started_ = false;
  return CameraStatus::kOk;
}

void ReplayCamera::Close() {
  open_ = false;
  started_ = false;
}

}  // namespace hpe::hal
