// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320, init and final xor
// 0xFFFFFFFF), the checksum of zlib, PNG and the blob container.
// Crc32("123456789") == 0xCBF43926.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace hpe {

// Incremental: pass the previous result as `crc` to continue (start with 0).
uint32_t Crc32(std::span<const uint8_t> data, uint32_t crc = 0);

}  // namespace hpe
