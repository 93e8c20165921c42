#include "tools/lib/calib/calib_file.h"

#include "engine/core/blob.h"
#include "engine/core/image_view.h"
#include "engine/stereo/calibration.h"
#include "tools/common/blob_file.h"
#include "tools/lib/calib/remap.h"
#include "tools/lib/calib/svs_ini.h"
#include "tools/common/cli.h"

namespace hpe::calib {

bool LoadCalibrationFileAsBlob(const std::string& path, std::vector<uint8_t>* blob, std::string* error) {
  std::vector<uint8_t> bytes;
  if (!cli::ReadFile(path, &bytes, error)) return false;
  if (bytes.size() >= 4 && bytes[0] == 'H' && bytes[1] == 'P' && bytes[2] == 'E' && bytes[3] == 'B') {
    *blob = std::move(bytes);
    return true;
  }
  SvsIni ini;
  if (!ReadSvsIni(path, &ini, error)) return false;
  CalibrationPayload payload;
  if (!BuildCalibration(ini, false, kMaxImageWidth, kMaxImageHeight, &payload, error)) return false;
  const std::vector<uint8_t> encoded = EncodeCalibrationPayload(payload);
  if (encoded.empty()) {
    *error = path + ": calibration does not fit the blob format";
    return false;
  }
  *blob = tools::MakeBlob(BlobKind::kCalibration, stereo::kCalibrationPayloadVersion, encoded);
  return true;
}

}  // namespace hpe::calib
