// Marks for `hpe bench board`: when the environment variable HPE_INSN_MARKS is
// set, hpe run makes the system call write(-1, NULL, 0x48504d00 | code) at
// each frame's start (kMarkFrame) and at each of the pipeline's clock
// readings (kMarkClock: six per Process(), before and after each stage). The
// call fails with EBADF and changes nothing; under qemu-user the plugin
// tools/bench/board/insn_marks.c writes the guest instruction count at each
// one, which attributes the board's cost to frames and stages.
#pragma once

#include <sys/syscall.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>

namespace hpe::tools {

constexpr uint32_t kMarkFrame = 1;
constexpr uint32_t kMarkClock = 2;

inline bool InsnMarksWanted() { return std::getenv("HPE_INSN_MARKS") != nullptr; }

inline void InsnMark(uint32_t code) {
  (void)syscall(SYS_write, -1, nullptr, static_cast<unsigned long>(0x48504d00u | (code & 0xffu)));
}

}  // namespace hpe::tools
