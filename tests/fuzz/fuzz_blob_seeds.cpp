#include <cstdint>
#include <vector>

#include "tests/fuzz/fuzz_target.h"
#include "tools/common/blob_file.h"

std::vector<std::vector<uint8_t>> FuzzSeeds() {
  std::vector<uint8_t> payload(64);
  for (size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<uint8_t>(i);
  return {hpe::tools::MakeBlob(hpe::BlobKind::kMlp, 1, payload),
          hpe::tools::MakeBlob(hpe::BlobKind::kCascade, 2, {}),
          std::vector<uint8_t>(24, 0)};
}
