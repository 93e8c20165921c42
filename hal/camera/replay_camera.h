// The `replay` frame source: recorded stereo frames (a dataset directory, the
// built-in demo sequence) delivered through the FrameSource interface, so that
// `hpe run` treats a recording and a live camera alike.
//
// The files are read by a FrameReader (the tools implement one for hpe
// synth's dataset format, tools/common/dataset_reader.h); this class owns the
// source's behaviour: the life cycle and its statuses, frame numbers, the
// recorded timestamps, a reader failure as a dropped frame, the end of the
// recording (kEndOfStream, or from the start again with `loop`).
//
// FrameInfo for replay: frame_number counts delivered frames from 0;
// record_index is the frame's index in the recording; timestamp_us is the
// recorded time (plus, when looping, the recording's length per pass, so time
// never goes back); no device PTS. Grab never waits (timeout_ms is unused):
// frames come as fast as they are asked for.
//
// Memory: none of its own; what a reader allocates (decoding files) is the
// reader's.
#pragma once

#include <cstdint>

#include "hal/camera/frame_source.h"

namespace hpe::hal {

class FrameReader {
 public:
  virtual ~FrameReader() = default;
  virtual StreamFormat format() const = 0;
  // Frames in the recording.
  virtual uint64_t count() const = 0;
  // Frame `index` (< count) into out (left and right, and colour when not
  // empty), its recorded time in microseconds into *time_us. kOk, or
  // kIoError (unreadable or malformed file: the frame is skipped, counted as
  // dropped) or kInvalidArgument (the file has another size than format()).
  virtual CameraStatus Read(uint64_t index, const StereoFrameBuffers& out, int64_t* time_us) = 0;
};

struct ReplayConfig {
  FrameReader* reader = nullptr;  // not owned; must outlive the source
  bool loop = false;              // after the last frame, the first again
};

class ReplayCamera final : public FrameSource {
 public:
  explicit ReplayCamera(const ReplayConfig& cfg) : cfg_(cfg) {}
  // kInvalidArgument without a reader or with an empty or sizeless recording.
  CameraStatus Open() override;
  CameraStatus Start() override;
  CameraStatus Grab(const StereoFrameBuffers& out, int32_t timeout_ms, FrameInfo* info) override;
  CameraStatus Stop() override;
  void Close() override;
  StreamFormat format() const override;

 private:
  ReplayConfig cfg_;
  bool open_ = false;
  bool started_ = false;
  uint64_t next_index_ = 0;   // next recorded frame to read
  uint64_t delivered_ = 0;
  uint64_t dropped_ = 0;
  uint64_t passes_ = 0;       // completed loops
  int64_t pass_offset_us_ = 0;
  int64_t last_time_us_ = 0;  // recorded time of the last frame read
  int64_t first_time_us_ = 0;
  bool have_first_ = false;
};

}  // namespace hpe::hal
