// The frame memory plan's building block (TFLite Micro's arena, CMSIS-NN's
// *_get_buffer_size): a stage keeps its persistent state in its own object
// and borrows a `Scratch` struct for the work of one call. The pipeline lends
// every stage the same bytes, one stage after the other in a frame
// (engine/pipeline/pipeline.h); a program that runs one stage alone gives it
// its own scratch with WithScratch<Stage>.
#pragma once

#include <cstddef>

#include "engine/core/status.h"

namespace hpe {

// Stage plus its own scratch: Init(args...) calls Stage::Init(args..., &scratch).
// Stage must have a nested Scratch type and take a Scratch* as Init's last
// argument.
template <typename Stage>
class WithScratch : public Stage {
 public:
  using Scratch = typename Stage::Scratch;
  template <typename... Args>
  Status Init(Args&&... args) {
    return Stage::Init(static_cast<Args&&>(args)..., &scratch_);
  }

 private:
  Scratch scratch_;
};

// One row of a memory plan: what a stage keeps between frames and what it
// borrows from the arena during its part of a frame.
struct StageMemory {
  const char* stage;
  size_t persistent_bytes;
  size_t scratch_bytes;
  const char* what;
};

}  // namespace hpe
