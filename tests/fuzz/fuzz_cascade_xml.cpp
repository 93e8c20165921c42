// Fuzz target for hpe cascade's XML reader and converter
// (tools/lib/cascade/haar_cascade.h): malformed text is refused with a message,
// never a crash, and every cascade it converts is accepted by the engine.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "engine/face/cascade.h"
#include "tests/face/synthetic_cascade.h"
#include "tests/fuzz/fuzz_target.h"
#include "tools/lib/cascade/haar_cascade.h"

namespace {
hpe::face::Cascade g_cascade;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<uint8_t> blob;
  std::string err;
  if (hpe::tools::CascadeXmlToBlob(text, &blob, &err)) {
    if (hpe::face::LoadCascadeBlob(blob, &g_cascade) != hpe::Status::kOk) std::abort();
  } else if (err.empty()) {
    std::abort();  // a refusal always says why
  }
  return 0;
}

std::vector<std::vector<uint8_t>> FuzzSeeds() {
  std::vector<std::vector<uint8_t>> seeds;
  for (const std::string& s : {hpe::test::SyntheticCascadeNewXml(), hpe::test::SyntheticCascadeOldXml()}) {
    seeds.emplace_back(s.begin(), s.end());
  }
  return seeds;
}
