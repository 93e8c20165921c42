#include "tools/info/memory_table.h"

#include "engine/face/cascade.h"
#include "engine/face/detect.h"

namespace hpe::tools {

std::span<const StageMemory> EngineMemoryTable() {
  static const StageMemory kTable[] = {
      {"core", 0, "no static storage: views, containers and helpers live in their owners"},
      {"face/cascade", sizeof(hpe::face::Cascade), "parsed Haar cascade (stages, trees, nodes, leaves, features)"},
      {"face/detect", hpe::face::FaceDetector::kStaticBytes(),
       "pyramid image, integral + squared integral, compiled nodes, candidates, grouping table"},
  };
  return kTable;
}

}  // namespace hpe::tools
