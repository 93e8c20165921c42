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
  return CalibrationBytesAsBlob(bytes, path, blob, error);
}

bool CalibrationBytesAsBlob(const std::vector<uint8_t>& bytes, const std::string& name, std::vector<uint8_t>* blob,
                            std::string* error) {
  if (bytes.size() >= 4 && bytes[0] == 'H' && bytes[1] == 'P' && bytes[2] == 'E' && bytes[3] == 'B') {
    *blob = bytes;
    return true;
  }
  SvsIni ini;
  std::string why;
  if (!ParseSvsIni(std::string(bytes.begin(), bytes.end()), &ini, &why)) {
    *error = name + ": " + why;
    return false;
  }
  CalibrationPayload payload;
  if (!BuildCalibration(ini, false, kMaxImageWidth, kMaxImageHeight, &payload, error)) return false;
  const std::vector<uint8_t> encoded = EncodeCalibrationPayload(payload);
  if (encoded.empty()) {
    *error = name + ": calibration does not fit the blob format";
    return false;
  }
  *blob = tools::MakeBlob(BlobKind::kCalibration, stereo::kCalibrationPayloadVersion, encoded);
  return true;
}

}  // namespace hpe::calib
