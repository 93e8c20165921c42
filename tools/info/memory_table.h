// The static memory every engine stage reserves at the build's capacity
// profile, from the stages' own constexpr sizes.
#pragma once

#include <cstddef>
#include <span>

namespace hpe::tools {

struct StageMemory {
  const char* stage;
  size_t bytes;
  const char* what;
};

std::span<const StageMemory> EngineMemoryTable();

}  // namespace hpe::tools
