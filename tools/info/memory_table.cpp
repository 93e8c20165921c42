#include "tools/info/memory_table.h"

#include "engine/face/face_tracker.h"

namespace hpe::tools {

std::span<const StageMemory> EngineMemoryTable() {
  static const StageMemory kTable[] = {
      {"core", 0, "no static storage: views, containers and helpers live in their owners"},
      {"face.track", sizeof(face::FaceTracker),
       "skin model (H+/H-, LUT), probability map, masks, blob labels and tables"},
  };
  return kTable;
}

}  // namespace hpe::tools
