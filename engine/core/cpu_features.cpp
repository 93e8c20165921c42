#include "engine/core/cpu_features.h"

#if defined(HPE_HAVE_AVX2_DISPATCH)
#include <cpuid.h>
#include <immintrin.h>

#include <cstdint>

namespace hpe {

__attribute__((target("xsave"))) bool Avx2Usable() {
  unsigned a = 0, b = 0, c = 0, d = 0;
  if (__get_cpuid(1, &a, &b, &c, &d) == 0) return false;
  const bool osxsave = (c & (1u << 27)) != 0, avx = (c & (1u << 28)) != 0;
  if (!osxsave || !avx) return false;
  const uint64_t xcr0 = _xgetbv(0);
  if ((xcr0 & 6u) != 6u) return false;  // XMM and YMM state saved by the OS
  if (__get_cpuid_count(7, 0, &a, &b, &c, &d) == 0) return false;
  return (b & (1u << 5)) != 0;
}

}  // namespace hpe
#endif
