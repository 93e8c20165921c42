#include "tools/common/blob_file.h"
#include "tools/lib/engine/engine_setup.h"

#include <unistd.h>

#include <cstdlib>

#include "tools/common/cli.h"
#include "tools/lib/calib/calib_file.h"
#include "tools/lib/cascade/haar_cascade.h"

#if HPE_HAVE_EMBEDDED_ASSETS
extern const uint8_t kEmbeddedCascade[];
extern const size_t kEmbeddedCascade_size;
extern const uint8_t kEmbeddedCalibration[];
extern const size_t kEmbeddedCalibration_size;
#endif

namespace hpe::tools {

std::span<const uint8_t> EmbeddedCascade() {
#if HPE_HAVE_EMBEDDED_ASSETS
  return {kEmbeddedCascade, kEmbeddedCascade_size};
#else
  return {};
#endif
}

std::span<const uint8_t> EmbeddedCalibration() {
#if HPE_HAVE_EMBEDDED_ASSETS
  return {kEmbeddedCalibration, kEmbeddedCalibration_size};
#else
  return {};
#endif
}

// The embedded cascade stands in for the default one unless the environment
// or an installed file names another.
bool UsesEmbeddedCascade() {
  if (EmbeddedCascade().empty()) return false;
  const char* env = std::getenv("HPE_CASCADE_BLOB");
  const std::string installed = cli::ExecutableDir() + "/../share/hpe/frontalface_default.blob";
  return !(env != nullptr && *env != 0) && access(installed.c_str(), R_OK) != 0;
}

pipeline::PipelineConfig RunPipelineConfig() {
  pipeline::PipelineConfig cfg;
  cfg.stereo.block_size = 9;  // the range: from the calibration, 0.6 to 4 m (PipelineConfig)
  return cfg;
}

namespace {

bool ParseCalibrationAsset(const std::string& name, EngineAssets* out, std::string* error) {
  Refusal why;
  const Status st = stereo::ParseCalibrationBlob(out->calib_blob, &out->calib, &why);
  if (st != Status::kOk) {
    *error = name + ": calibration refused: " + RefusalText(st, why);
    return false;
  }
  return true;
}

bool LoadCascadeAsset(const std::string& cascade_path, EngineAssets* out, std::string* error) {
  if (cascade_path.empty() && UsesEmbeddedCascade()) {
    const std::span<const uint8_t> e = EmbeddedCascade();
    out->cascade_blob.assign(e.begin(), e.end());
    Refusal why;
    const Status st = face::LoadCascadeBlob(out->cascade_blob, &out->cascade, &why);
    if (st != Status::kOk) {
      *error = std::string("the built-in cascade refused: ") + RefusalText(st, why);
      return false;
    }
    return true;
  }
  const std::string cascade = cascade_path.empty() ? DefaultFrontalFaceCascadePath() : cascade_path;
  if (!LoadCascadeFileAsBlob(cascade, &out->cascade_blob, error)) return false;
  Refusal why;
  const Status st = face::LoadCascadeBlob(out->cascade_blob, &out->cascade, &why);
  if (st != Status::kOk) {
    *error = cascade + ": cascade refused: " + RefusalText(st, why);
    return false;
  }
  return true;
}

}  // namespace

bool LoadEngineAssets(const std::string& calib_path, const std::string& cascade_path, EngineAssets* out,
                      std::string* error) {
  return calib::LoadCalibrationFileAsBlob(calib_path, &out->calib_blob, error) &&
         ParseCalibrationAsset(calib_path, out, error) && LoadCascadeAsset(cascade_path, out, error);
}

bool LoadEngineAssets(const std::vector<uint8_t>& calib_bytes, const std::string& calib_name,
                      const std::string& cascade_path, EngineAssets* out, std::string* error) {
  return calib::CalibrationBytesAsBlob(calib_bytes, calib_name, &out->calib_blob, error) &&
         ParseCalibrationAsset(calib_name, out, error) && LoadCascadeAsset(cascade_path, out, error);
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

hal::CameraStatus DatasetReader::Read(uint64_t index, const hal::StereoFrameBuffers& out, int64_t* time_us) {
  if (index >= ds_->frames.size()) return hal::CameraStatus::kInvalidArgument;
  const dataset::FrameRecord& f = ds_->frames[index];
  error_.clear();
  if (!ReadFrameImages(f, &images_, &error_)) {
    error_ = "frame " + std::to_string(f.frame) + ": " + error_;
    return hal::CameraStatus::kIoError;
  }
  const FrameImages& im = images_;
  const auto fits = [&](const io::Image& i) { return i.width == format_.width && i.height == format_.height; };
  if (!fits(im.left) || !fits(im.right) || !fits(im.colour)) {
    error_ = "frame " + std::to_string(f.frame) + ": images of " + std::to_string(im.left.width) + "x" +
             std::to_string(im.left.height) + ", the calibration is for " + std::to_string(format_.width) + "x" +
             std::to_string(format_.height);
    return hal::CameraStatus::kInvalidArgument;
  }
  for (int32_t y = 0; y < format_.height; ++y) {
    const size_t row = static_cast<size_t>(y) * format_.width;
    for (int32_t x = 0; x < format_.width; ++x) {
      out.left.At(x, y) = im.left.pixels[row + x];
      out.right.At(x, y) = im.right.pixels[row + x];
      if (!out.colour.empty()) {
        const uint8_t* c = &im.colour.pixels[3 * (row + x)];
        out.colour.At(x, y) = Rgb888{c[0], c[1], c[2]};
      }
    }
  }
  *time_us = f.time_us;
  return hal::CameraStatus::kOk;
}

bool ParseUsbSource(const std::string& s, uint16_t* vid, uint16_t* pid) {
  if (s == "usb") {
    *vid = *pid = 0;
    return true;
  }
  if (s.size() != 13 || s.rfind("usb:", 0) != 0 || s[8] != ':') return false;
  const auto hex4 = [&](size_t at, uint16_t* out) {
    unsigned v = 0;
    for (size_t i = at; i < at + 4; ++i) {
      const char c = s[i];
      const int d = c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : c >= 'A' && c <= 'F' ? c - 'A' + 10 : -1;
      if (d < 0) return false;
      v = v * 16 + static_cast<unsigned>(d);
    }
    *out = static_cast<uint16_t>(v);
    return true;
  };
  return hex4(4, vid) && hex4(9, pid);
}

bool ReadCameraCalibration(hal::UsbCamera* cam, std::vector<uint8_t>* text, std::string* error) {
  std::vector<char> buf(hal::UsbCamera::kMaxCalibrationBytes);
  size_t len = 0;
  const hal::CameraStatus s = cam->ReadCalibrationText(buf.data(), buf.size(), &len);
  if (s != hal::CameraStatus::kOk || len == 0) {
    *error = std::string("the camera offers no stored calibration (") +
             (s == hal::CameraStatus::kOk ? "empty" : hal::CameraStatusName(s)) +
             "): pass --calib FILE (an SVS .ini or a blob from hpe calib)";
    return false;
  }
  text->assign(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(len));
  return true;
}

}  // namespace hpe::tools
