// Status: the one error type of the engine. Every fallible engine call returns
// it; the enum itself is [[nodiscard]] so an ignored result is a compile error
// (engine/ builds with -Werror).
#pragma once

#include <cstdint>

namespace hpe {

enum class [[nodiscard]] Status : uint8_t {
  kOk = 0,
  kInvalidArgument,    // a parameter outside its documented range
  kOutOfRange,         // an index or coordinate outside the buffer
  kCapacityExceeded,   // more than the compile-time capacity was asked for
  kNotInitialised,     // call before a successful Init()
  // Blob container (core/blob.h).
  kBlobTruncated,      // fewer bytes than the header or than header + payload_size
  kBlobBadMagic,       // the first four bytes are not "HPEB"
  kBlobBadVersion,     // a container or payload format version this build does not read
  kBlobBadKind,        // a blob of another kind than the caller asked for
  kBlobBadCrc,         // CRC-32 of the payload differs from the header
  kBlobSizeTooLarge,   // payload_size field larger than any blob this engine accepts
  kBlobBadReserved,    // reserved header bytes are not zero
  kMalformed,          // a payload whose content does not parse (bad counts, offsets, values)
  kUnsupported,        // valid input this build cannot handle (e.g. a format not compiled in)
  kNoData,             // nothing to process (empty input, no detection)
  kBlobTrailingBytes,  // bytes after the blob where one whole blob was expected (ParseWholeBlob)
};

// Stable lower_snake name of a status, for logs and CLI messages. Never null.
const char* StatusName(Status s);

constexpr bool Ok(Status s) { return s == Status::kOk; }

}  // namespace hpe

// Propagate a non-OK status to the caller.
#define HPE_RETURN_IF_ERROR(expr)                  \
  do {                                             \
    const ::hpe::Status hpe_status_ = (expr);      \
    if (hpe_status_ != ::hpe::Status::kOk) {       \
      return hpe_status_;                          \
    }                                              \
  } while (0)
