// One interface for every stereo frame source: the USB camera (usb_camera.h),
// recordings (replay_camera.h: a dataset directory, the built-in demo) and a
// fake for tests (fake_camera.h).
//
// Life cycle: Open -> Start -> Grab ... -> Stop -> Close. Open and Start may
// allocate (device lists, transfers, frame buffers); Grab never does: it
// writes into the caller's StereoFrameBuffers and returns.
//
// Grab blocks at most `timeout_ms` milliseconds (0: poll once). Every failure
// has its own CameraStatus; a source that lost its device (kDisconnected)
// tries to come back by itself on later Grab calls when its config says so,
// returning kDisconnected (still gone) or kOk (streaming again).
#pragma once

#include <cstdint>

#include "engine/core/image_view.h"

namespace hpe::hal {

enum class CameraStatus : uint8_t {
  kOk = 0,
  kInvalidArgument,   // bad config or buffers (sizes disagree with the stream)
  kNotOpen,           // Start/Grab/Stop before Open, or after Close
  kNotStarted,        // Grab before Start
  kNoDevice,          // no matching device found (VID:PID or the built-in list)
  kAccessDenied,      // found, but open or claim refused (permissions, busy)
  kUnsupported,       // the device offers no format this source can decode
  kNegotiationFailed, // probe/commit refused or answered nonsense
  kTimeout,           // no complete frame within the timeout
  kDisconnected,      // the device went away (unplugged); see above
  kIoError,           // any other transfer failure
  kEndOfStream,       // a finite source (fake, replay) has no more frames
};

// Stable lower_snake name, for logs. Never null.
const char* CameraStatusName(CameraStatus s);

// Caller-owned images a Grab fills. left and right: gray, the stream's size.
// colour (optional, may be empty): the left camera in colour where the source
// has it (Bayer sources); left of the same size when not empty.
struct StereoFrameBuffers {
  GrayView left;
  GrayView right;
  RgbView colour;
};

struct FrameInfo {
  uint64_t frame_number = 0;     // counts delivered frames from 0, across reconnects
  int64_t record_index = -1;     // replay: the frame's index in the recording; -1 live
  int64_t timestamp_us = 0;      // live: host monotonic time (hal/clock) when the frame completed;
                                 // replay: the recorded time
  bool has_device_pts = false;
  uint32_t device_pts = 0;       // the payload header's PTS (device clock), when present
  uint64_t dropped_frames = 0;   // total frames lost so far (incomplete, corrupt, overrun)
  uint32_t reconnects = 0;       // how often the source came back after a disconnect
};

struct StreamFormat {
  int32_t width = 0;   // pixels per camera
  int32_t height = 0;
};

// Grab's check of the caller's buffers, the same for every backend: valid
// left and right views of the format's size, colour empty or of that size.
bool BuffersFit(const StereoFrameBuffers& out, StreamFormat f);

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual CameraStatus Open() = 0;
  virtual CameraStatus Start() = 0;
  virtual CameraStatus Grab(const StereoFrameBuffers& out, int32_t timeout_ms, FrameInfo* info) = 0;
  virtual CameraStatus Stop() = 0;
  virtual void Close() = 0;
  // Valid after Open.
  virtual StreamFormat format() const = 0;
};

}  // namespace hpe::hal
