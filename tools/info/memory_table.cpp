#include "tools/info/memory_table.h"

namespace hpe::tools {

std::span<const StageMemory> EngineMemoryTable() {
  static const StageMemory kTable[] = {
      {"core", 0, "no static storage: views, containers and helpers live in their owners"},
  };
  return kTable;
}

}  // namespace hpe::tools
