// What hpe run, hpe train and the pipeline tests share to drive the engine
// the way the board does: one pipeline configuration, the calibration and
// cascade as parsed blobs, and one dataset frame through the pipeline.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/face/cascade.h"
#include "engine/pipeline/pipeline.h"
#include "engine/stereo/calibration.h"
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

// One frame of a dataset: the two gray images and the left colour image.
struct FrameImages {
  io::Image left, right, colour;
};
bool ReadFrameImages(const dataset::FrameRecord& f, FrameImages* out, std::string* error);
Status ProcessFrame(pipeline::Pipeline* p, const FrameImages& im, int64_t time_us, pipeline::PoseResult* out);

}  // namespace hpe::tools
