// The blob container: every artefact the host makes for the board
// (calibration + rectification tables, cascade, MLP, Kalman parameters) is one
// blob. Layout, all fields little-endian, 24-byte header then the payload:
//
//   offset size field
//        0    4 magic            "HPEB" (0x48 0x50 0x45 0x42)
//        4    2 container_version kBlobContainerVersion (1)
//        6    2 kind             BlobKind
//        8    2 payload_version  the kind's own format version
//       10    2 reserved         0
//       12    4 payload_size     bytes after the header, <= kBlobMaxPayloadBytes
//       16    4 payload_crc32    Crc32(payload) (core/crc32.h)
//       20    4 reserved         0
//       24    payload_size bytes of payload
//
// ParseBlob checks, in this order, and returns the first failure:
//   size < 24                                  -> kBlobTruncated
//   magic                                      -> kBlobBadMagic
//   container_version                          -> kBlobBadVersion
//   reserved fields                            -> kBlobBadReserved
//   kind (when the caller asks for one)        -> kBlobBadKind
//   payload_version (when the caller asks)     -> kBlobBadVersion
//   payload_size > kBlobMaxPayloadBytes        -> kBlobSizeTooLarge
//   payload_size > bytes after the header      -> kBlobTruncated
//   CRC-32 of the payload                      -> kBlobBadCrc
// It reads only inside the given span. Bytes after the payload are left to the
// caller (BlobView::total_bytes says where the blob ends), so blobs can be
// concatenated into one bundle; ParseWholeBlob, which every kind's parser
// uses on its file, refuses them (kBlobTrailingBytes, after the checks above).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "engine/core/status.h"

namespace hpe {

enum class BlobKind : uint16_t {
  kAny = 0,          // ParseBlob: accept every kind
  kCalibration = 1,  // stereo geometry + rectification remap tables
  kCascade = 2,      // Viola-Jones cascade, integer thresholds and weights
  kMlp = 3,          // quantised int8 multilayer perceptron
  kKalman = 4,       // Kalman filter parameters (Q, R, dt)
  kSkinModel = 5,    // skin colour histogram / lookup table
  kTestVector = 0x7f00,  // used by tests only
};

inline constexpr uint16_t kBlobContainerVersion = 1;
inline constexpr size_t kBlobHeaderBytes = 24;
// Largest payload any kind uses: two 640x480 remap tables of 8 bytes a pixel
// plus geometry is under 5 MiB; 16 MiB leaves room and refuses nonsense.
inline constexpr uint32_t kBlobMaxPayloadBytes = 16u << 20;
inline constexpr uint16_t kAnyPayloadVersion = 0;

struct BlobView {
  BlobKind kind = BlobKind::kAny;
  uint16_t payload_version = 0;
  std::span<const uint8_t> payload;  // points into the parsed span (caller owns it)
  size_t total_bytes = 0;            // header + payload
};

// Parses the blob at the start of `bytes`. expected_kind kAny and
// expected_version kAnyPayloadVersion accept any. On success *out views into
// `bytes`; on failure *out is left unchanged.
Status ParseBlob(std::span<const uint8_t> bytes, BlobKind expected_kind, uint16_t expected_version,
                 BlobView* out);
// ParseBlob, then kBlobTrailingBytes if the span holds more than the blob.
Status ParseWholeBlob(std::span<const uint8_t> bytes, BlobKind expected_kind, uint16_t expected_version,
                      BlobView* out);

// Writes the 24-byte header for `payload` into header_out (size >= 24).
Status WriteBlobHeader(BlobKind kind, uint16_t payload_version, std::span<const uint8_t> payload,
                       std::span<uint8_t> header_out);

const char* BlobKindName(BlobKind kind);

}  // namespace hpe
