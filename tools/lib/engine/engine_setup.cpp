#include "tools/lib/engine/engine_setup.h"

#include "tools/lib/calib/calib_file.h"
#include "tools/lib/cascade/haar_cascade.h"

namespace hpe::tools {

pipeline::PipelineConfig RunPipelineConfig() {
  pipeline::PipelineConfig cfg;
  cfg.stereo.block_size = 9;  // the range: from the calibration, 0.6 to 4 m (PipelineConfig)
  return cfg;
}

bool LoadEngineAssets(const std::string& calib_path, const std::string& cascade_path, EngineAssets* out,
                      std::string* error) {
  if (!calib::LoadCalibrationFileAsBlob(calib_path, &out->calib_blob, error)) return false;
  Status st = stereo::ParseCalibrationBlob(out->calib_blob, &out->calib);
  if (st != Status::kOk) {
    *error = calib_path + ": calibration refused: " + StatusName(st);
    return false;
  }
  const std::string cascade = cascade_path.empty() ? DefaultFrontalFaceCascadePath() : cascade_path;
  if (!LoadCascadeFileAsBlob(cascade, &out->cascade_blob, error)) return false;
  st = face::LoadCascadeBlob(out->cascade_blob, &out->cascade);
  if (st != Status::kOk) {
    *error = cascade + ": cascade refused: " + StatusName(st);
    return false;
  }
  return true;
}

bool ReadFrameImages(const dataset::FrameRecord& f, FrameImages* out, std::string* error) {
  return io::ReadPnm(f.left, &out->left, error, 1) && io::ReadPnm(f.right, &out->right, error, 1) &&
         io::ReadPnm(f.colour, &out->colour, error, 3);
}

Status ProcessFrame(pipeline::Pipeline* p, const FrameImages& im, int64_t time_us, pipeline::PoseResult* out) {
  return p->Process(ConstGrayView(im.left.pixels.data(), im.left.width, im.left.height),
                    ConstGrayView(im.right.pixels.data(), im.right.width, im.right.height),
                    ConstRgbView(reinterpret_cast<const Rgb888*>(im.colour.pixels.data()), im.colour.width,
                                 im.colour.height),
                    time_us, out);
}

}  // namespace hpe::tools
