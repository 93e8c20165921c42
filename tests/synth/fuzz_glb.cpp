// Fuzz target for the glTF binary reader of the head scans (tools/synth/scan.h).
#include <cstdlib>
#include <cstring>
#include <string>

#include "tests/fuzz/fuzz_target.h"
#include "tools/synth/scan.h"

namespace {

void Put32(std::vector<uint8_t>* b, uint32_t v) {
  for (int i = 0; i < 4; ++i) b->push_back(static_cast<uint8_t>(v >> (8 * i)));
}

// One triangle: POSITION (3 x VEC3 float), TEXCOORD_0 (3 x VEC2 float), indices (3 x uint16).
std::vector<uint8_t> Triangle(uint32_t index_component, uint32_t stride) {
  std::vector<uint8_t> bin;
  const float pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const float uv[6] = {0, 0, 1, 0, 0, 1};
  for (float f : pos) {
    uint32_t u;
    std::memcpy(&u, &f, 4);
    Put32(&bin, u);
  }
  for (float f : uv) {
    uint32_t u;
    std::memcpy(&u, &f, 4);
    Put32(&bin, u);
  }
  const size_t idx_at = bin.size();
  for (uint32_t i = 0; i < 3; ++i) {
    if (index_component == 5125) {
      Put32(&bin, i);
    } else {
      bin.push_back(static_cast<uint8_t>(i));
      bin.push_back(0);
    }
  }
  while (bin.size() % 4 != 0) bin.push_back(0);
  const std::string json =
      "{\"asset\":{\"version\":\"2.0\"},\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0,"
      "\"TEXCOORD_0\":1},\"indices\":2}]}],\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":3,"
      "\"type\":\"VEC3\"},{\"bufferView\":1,\"componentType\":5126,\"count\":3,\"type\":\"VEC2\"},"
      "{\"bufferView\":2,\"componentType\":" + std::to_string(index_component) +
      ",\"count\":3,\"type\":\"SCALAR\"}],\"bufferViews\":[{\"buffer\":0,\"byteOffset\":0,\"byteLength\":36" +
      (stride ? ",\"byteStride\":" + std::to_string(stride) : std::string()) +
      "},{\"buffer\":0,\"byteOffset\":36,\"byteLength\":24},{\"buffer\":0,\"byteOffset\":" + std::to_string(idx_at) +
      ",\"byteLength\":" + std::to_string(bin.size() - idx_at) + "}],\"buffers\":[{\"byteLength\":" +
      std::to_string(bin.size()) + "}]}";
  std::string j = json;
  while (j.size() % 4 != 0) j.push_back(' ');
  std::vector<uint8_t> f;
  Put32(&f, 0x46546C67u);
  Put32(&f, 2);
  Put32(&f, static_cast<uint32_t>(12 + 8 + j.size() + 8 + bin.size()));
  Put32(&f, static_cast<uint32_t>(j.size()));
  Put32(&f, 0x4E4F534Au);
  f.insert(f.end(), j.begin(), j.end());
  Put32(&f, static_cast<uint32_t>(bin.size()));
  Put32(&f, 0x004E4942u);
  f.insert(f.end(), bin.begin(), bin.end());
  return f;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<uint8_t> bytes(data, data + size);
  hpe::synth::ScanMesh m;
  std::string err;
  if (hpe::synth::ParseGlb(bytes, "fuzz.glb", &m, &err)) {
    if (m.indices.empty() || m.indices.size() % 3 != 0 || m.uv.size() != 2 * m.positions.size()) std::abort();
    for (uint32_t i : m.indices)
      if (i >= m.positions.size()) std::abort();
  } else if (err.empty()) {
    std::abort();  // a refusal always says why
  }
  return 0;
}

std::vector<std::vector<uint8_t>> FuzzSeeds() {
  std::vector<std::vector<uint8_t>> s = {Triangle(5123, 0), Triangle(5125, 0), Triangle(5123, 12)};
  hpe::synth::ScanMesh m;
  std::string err;
  for (const auto& b : s)
    if (!hpe::synth::ParseGlb(b, "seed.glb", &m, &err)) std::abort();  // the seeds themselves are valid
  return s;
}
