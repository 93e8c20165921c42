// A calibration for the engine from a file: an SVS .ini (converted as
// `hpe calib` does, rectification tables up to the build's image capacity)
// or a calibration blob written by `hpe calib`.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hpe::calib {

// Fills *blob with calibration blob bytes (still to be checked by the
// engine's ParseCalibrationBlob). False with a message naming the file.
bool LoadCalibrationFileAsBlob(const std::string& path, std::vector<uint8_t>* blob, std::string* error);

// The same from the bytes of a file or of a device's stored calibration (a
// blob, or SVS .ini text); `name` says where they came from in messages.
bool CalibrationBytesAsBlob(const std::vector<uint8_t>& bytes, const std::string& name, std::vector<uint8_t>* blob,
                            std::string* error);

}  // namespace hpe::calib
