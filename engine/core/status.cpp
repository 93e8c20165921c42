#include "engine/core/status.h"

namespace hpe {

const char* StatusName(Status s) {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kInvalidArgument: return "invalid_argument";
    case Status::kOutOfRange: return "out_of_range";
    case Status::kCapacityExceeded: return "capacity_exceeded";
    case Status::kNotInitialised: return "not_initialised";
    case Status::kBlobTruncated: return "blob_truncated";
    case Status::kBlobBadMagic: return "blob_bad_magic";
    case Status::kBlobBadVersion: return "blob_bad_version";
    case Status::kBlobBadKind: return "blob_bad_kind";
    case Status::kBlobBadCrc: return "blob_bad_crc";
    case Status::kBlobSizeTooLarge: return "blob_size_too_large";
    case Status::kBlobBadReserved: return "blob_bad_reserved";
    case Status::kMalformed: return "malformed";
    case Status::kUnsupported: return "unsupported";
    case Status::kNoData: return "no_data";
    case Status::kBlobTrailingBytes: return "blob_trailing_bytes";
  }
  return "unknown_status";
}

}  // namespace hpe
