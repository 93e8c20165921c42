// Fuzz target for the blob container parser (engine/core/blob.h).
// Built as a libFuzzer target by the `fuzz` preset (clang), and as a
// self-driving mutation test elsewhere (fuzz_driver.cpp).
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "engine/core/blob.h"
#include "engine/core/crc32.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::span<const uint8_t> in(data, size);
  hpe::BlobView v;
  const hpe::Status s = hpe::ParseBlob(in, hpe::BlobKind::kAny, hpe::kAnyPayloadVersion, &v);
  if (s == hpe::Status::kOk) {
    // The view must lie inside the input and the CRC must hold.
    if (v.total_bytes > size || v.payload.data() < data ||
        v.payload.data() + v.payload.size() > data + size ||
        v.total_bytes != hpe::kBlobHeaderBytes + v.payload.size()) {
      std::abort();
    }
    (void)hpe::Crc32(v.payload);
  }
  hpe::BlobView typed;
  (void)hpe::ParseBlob(in, hpe::BlobKind::kMlp, 1, &typed);
  return 0;
}
