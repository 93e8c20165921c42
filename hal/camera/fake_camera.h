// A frame source for tests and for the pipeline without a camera: frames from
// a generator function (or a built-in moving pattern), with scripted faults.
#pragma once

#include <cstdint>

#include "hal/camera/frame_source.h"
#include "hal/clock/clock.h"

namespace hpe::hal {

struct FakeCameraConfig {
  StreamFormat format{64, 48};
  int64_t frame_period_us = 33333;  // timestamps advance by this per frame
  uint64_t frame_count = 0;         // 0: endless; else kEndOfStream after that many
  // Fills left/right (and colour when not empty) for frame `n`; null: the
  // built-in pattern (left(x, y) = x + y + n, right = left shifted 4 px).
  void (*generate)(uint64_t n, const StereoFrameBuffers& out, void* user) = nullptr;
  void* user = nullptr;
};

class FakeCamera final : public FrameSource {
 public:
  explicit FakeCamera(const FakeCameraConfig& cfg) : cfg_(cfg) {}
  CameraStatus Open() override;
  CameraStatus Start() override;
  CameraStatus Grab(const StereoFrameBuffers& out, int32_t timeout_ms, FrameInfo* info) override;
  CameraStatus Stop() override;
  void Close() override;
  StreamFormat format() const override { return cfg_.format; }

  // Scripted faults: the next `n` Grab calls return `status` (kTimeout,
  // kDisconnected, kIoError ...); a kDisconnected run counts a reconnect
  // when it ends; each faulted call counts one dropped frame except kTimeout.
  void InjectFault(CameraStatus status, int32_t n) {
    fault_ = status;
    fault_left_ = n;
  }

 private:
  FakeCameraConfig cfg_;
  bool open_ = false;
  bool started_ = false;
  uint64_t next_ = 0;
  uint64_t generated_ = 0;
  uint64_t dropped_ = 0;
  uint32_t reconnects_ = 0;
  bool was_disconnected_ = false;
  CameraStatus fault_ = CameraStatus::kOk;
  int32_t fault_left_ = 0;
};

}  // namespace hpe::hal
