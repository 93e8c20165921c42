#include "tools/info/memory_table.h"

#include "engine/face/blobs.h"
#include "engine/face/skin_model.h"

namespace hpe::tools {

std::span<const StageMemory> EngineMemoryTable() {
  static const StageMemory kTable[] = {
      {"core", 0, "no static storage: views, containers and helpers live in their owners"},
      {"face.skin", sizeof(face::SkinModel), "rg histograms H+/H- and the p(skin|x) lookup table"},
      {"face.blobs", sizeof(face::BlobExtractor), "label image, union-find and area tables, disparity histogram"},
  };
  return kTable;
}

}  // namespace hpe::tools
