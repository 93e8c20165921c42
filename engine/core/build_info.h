// What this build of the engine is: capacity profile and SIMD path, fixed at
// compile time (HPE_MAX_WIDTH/HEIGHT come from the CMake board profile).
#pragma once

#include <cstdint>

#ifndef HPE_MAX_WIDTH
#define HPE_MAX_WIDTH 640
#endif
#ifndef HPE_MAX_HEIGHT
#define HPE_MAX_HEIGHT 480
#endif

namespace hpe {

inline constexpr int32_t kProfileMaxWidth = HPE_MAX_WIDTH;
inline constexpr int32_t kProfileMaxHeight = HPE_MAX_HEIGHT;

#if defined(__AVX2__)
inline constexpr const char* kSimdPath = "avx2";
#elif defined(__SSE2__)
inline constexpr const char* kSimdPath = "sse2";
#elif defined(__ARM_NEON)
inline constexpr const char* kSimdPath = "neon";
#else
inline constexpr const char* kSimdPath = "scalar";
#endif

#if defined(__x86_64__)
inline constexpr const char* kArchName = "x86_64";
#elif defined(__aarch64__)
inline constexpr const char* kArchName = "aarch64";
#elif defined(__arm__)
inline constexpr const char* kArchName = "armhf";
#else
inline constexpr const char* kArchName = "unknown";
#endif

}  // namespace hpe
