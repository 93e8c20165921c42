// What hpe run, hpe train and the pipeline tests share to drive the engine
// the way the board does: one pipeline configuration, the calibration and
// cascade as parsed blobs, and one dataset frame through the pipeline.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/face/cascade.h"
#include "engine/pipeline/pipeline.h"
#include "engine/stereo/calibration.h"
#include "hal/camera/replay_camera.h"
#include "hal/camera/usb_camera.h"
#include "tools/common/dataset.h"
#include "tools/common/image_io.h"

namespace hpe::tools {

// hpe run's engine configuration: 9x9 blocks, the pipeline's defaults
// otherwise (the disparity range for people from 0.6 to 4 m, from the
// calibration). hpe train extracts its patterns with the same, so the
// networks learn what the board sees.
pipeline::PipelineConfig RunPipelineConfig();

// The calibration and the face cascade as the board gets them: the files
// (blob, SVS .ini, OpenCV XML) made into blobs, parsed by the engine. calib
// and cascade view into the blobs: keep the struct alive and unmoved while
// the pipeline uses it (it is large: allocate it).
struct EngineAssets {
  std::vector<uint8_t> calib_blob, cascade_blob;
  stereo::Calibration calib;
  face::Cascade cascade;
};

// cascade_path empty: OpenCV's frontalface_default. False with a message
// naming what failed.
bool LoadEngineAssets(const std::string& calib_path, const std::string& cascade_path, EngineAssets* out,
                      std::string* error);
// The same with the calibration's bytes (a blob or SVS text, such as a
// camera's stored calibration); calib_name names them in messages.
bool LoadEngineAssets(const std::vector<uint8_t>& calib_bytes, const std::string& calib_name,
                      const std::string& cascade_path, EngineAssets* out, std::string* error);

// What a firmware build (HPE_EMBED_ASSETS) has compiled in: the face cascade
// blob and the calibration (blob or SVS text); empty spans otherwise. The
// embedded cascade is the default cascade where neither $HPE_CASCADE_BLOB nor
// an installed BINDIR/../share/hpe/frontalface_default.blob names one; the
// calibration is hpe run's `--calib builtin`, and its fallback for a camera
// that stores none.
std::span<const uint8_t> EmbeddedCascade();
std::span<const uint8_t> EmbeddedCalibration();
// Whether the default cascade is the embedded one (see above).
bool UsesEmbeddedCascade();

// One frame of a dataset: the two gray images and the left colour image.
struct FrameImages {
  io::Image left, right, colour;
};
bool ReadFrameImages(const dataset::FrameRecord& f, FrameImages* out, std::string* error);
Status ProcessFrame(pipeline::Pipeline* p, const FrameImages& im, int64_t time_us, pipeline::PoseResult* out);

// A dataset as a recording for hal::ReplayCamera: frame i is the dataset's
// i-th row (its images decoded, checked against the format). The dataset
// must outlive the reader. last_error() says why the last Read failed.
class DatasetReader final : public hal::FrameReader {
 public:
  DatasetReader(const dataset::Dataset* ds, hal::StreamFormat format) : ds_(ds), format_(format) {}
  hal::StreamFormat format() const override { return format_; }
  uint64_t count() const override { return ds_->frames.size(); }
  hal::CameraStatus Read(uint64_t index, const hal::StereoFrameBuffers& out, int64_t* time_us) override;
  const std::string& last_error() const { return error_; }

 private:
  const dataset::Dataset* ds_;
  hal::StreamFormat format_;
  FrameImages images_;  // decoded files, reused from frame to frame
  std::string error_;
};

// "usb" (the built-in list, then any UVC camera: vid = pid = 0) or
// "usb:VID:PID" (four hex digits each). False when it is neither.
bool ParseUsbSource(const std::string& s, uint16_t* vid, uint16_t* pid);

// The SVS text an opened camera stores (UsbCamera::ReadCalibrationText).
// False with a message naming --calib when it has none.
bool ReadCameraCalibration(hal::UsbCamera* cam, std::vector<uint8_t>* text, std::string* error);

}  // namespace hpe::tools
