// Include first in every engine/face source file. On 32- and 64-bit ARM, GCC
// may use floating-point registers as spill space for integers under register
// pressure; the engine-rules check (toolchains/check-engine-binaries.sh)
// refuses any FP register in engine/ binaries. The pragma keeps the code of
// this translation unit in general-purpose registers. The standard headers
// that declare float functions are included before it.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <type_traits>

#if defined(__GNUC__) && !defined(__clang__) && (defined(__arm__) || defined(__aarch64__))
#pragma GCC target("general-regs-only")
#endif
