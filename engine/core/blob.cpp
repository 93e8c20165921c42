#include "engine/core/blob.h"

#include "engine/core/byte_io.h"
#include "engine/core/crc32.h"

namespace hpe {
namespace {
constexpr uint32_t kMagic = 0x42455048u;  // "HPEB" read little-endian
}  // namespace

Status ParseBlob(std::span<const uint8_t> bytes, BlobKind expected_kind, uint16_t expected_version,
                 BlobView* out) {
  if (out == nullptr) return Status::kInvalidArgument;
  if (bytes.size() < kBlobHeaderBytes) return Status::kBlobTruncated;
  ByteReader r(bytes.first(kBlobHeaderBytes));
  const uint32_t magic = r.U32();
  const uint16_t container_version = r.U16();
  const uint16_t kind = r.U16();
  const uint16_t payload_version = r.U16();
  const uint16_t reserved0 = r.U16();
  const uint32_t payload_size = r.U32();
  const uint32_t crc = r.U32();
  const uint32_t reserved1 = r.U32();
  if (!r.ok()) return Status::kBlobTruncated;
  if (magic != kMagic) return Status::kBlobBadMagic;
  if (container_version != kBlobContainerVersion) return Status::kBlobBadVersion;
  if (reserved0 != 0 || reserved1 != 0) return Status::kBlobBadReserved;
  if (expected_kind != BlobKind::kAny && kind != static_cast<uint16_t>(expected_kind)) {
    return Status::kBlobBadKind;
  }
  if (expected_version != kAnyPayloadVersion && payload_version != expected_version) {
    return Status::kBlobBadVersion;
  }
  if (payload_size > kBlobMaxPayloadBytes) return Status::kBlobSizeTooLarge;
  if (payload_size > bytes.size() - kBlobHeaderBytes) return Status::kBlobTruncated;
  const std::span<const uint8_t> payload = bytes.subspan(kBlobHeaderBytes, payload_size);
  if (Crc32(payload) != crc) return Status::kBlobBadCrc;
  out->kind = static_cast<BlobKind>(kind);
  out->payload_version = payload_version;
  out->payload = payload;
  out->total_bytes = kBlobHeaderBytes + payload_size;
  return Status::kOk;
}

Status ParseWholeBlob(std::span<const uint8_t> bytes, BlobKind expected_kind, uint16_t expected_version,
                      BlobView* out) {
  HPE_RETURN_IF_ERROR(ParseBlob(bytes, expected_kind, expected_version, out));
  return out->total_bytes == bytes.size() ? Status::kOk : Status::kBlobTrailingBytes;
}

Status WriteBlobHeader(BlobKind kind, uint16_t payload_version, std::span<const uint8_t> payload,
                       std::span<uint8_t> header_out) {
  if (header_out.size() < kBlobHeaderBytes || kind == BlobKind::kAny ||
      payload_version == kAnyPayloadVersion) {
    return Status::kInvalidArgument;
  }
  if (payload.size() > kBlobMaxPayloadBytes) return Status::kBlobSizeTooLarge;
  ByteWriter w(header_out.first(kBlobHeaderBytes));
  w.U32(kMagic);
  w.U16(kBlobContainerVersion);
  w.U16(static_cast<uint16_t>(kind));
  w.U16(payload_version);
  w.U16(0);
  w.U32(static_cast<uint32_t>(payload.size()));
  w.U32(Crc32(payload));
  w.U32(0);
  return w.ok() ? Status::kOk : Status::kInvalidArgument;
}

const char* BlobKindName(BlobKind kind) {
  switch (kind) {
    case BlobKind::kAny: return "any";
    case BlobKind::kCalibration: return "calibration";
    case BlobKind::kCascade: return "cascade";
    case BlobKind::kMlp: return "mlp";
    case BlobKind::kKalman: return "kalman";
    case BlobKind::kSkinModel: return "skin_model";
    case BlobKind::kTestVector: return "test_vector";
  }
  return "unknown";
}

}  // namespace hpe
