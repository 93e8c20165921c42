// What the CPU running the engine offers beyond the build's baseline, for the
// kernels chosen at run time (x86-64: AVX2 twins next to the SSE2 ones).
// Asked through CPUID and XGETBV: instructions, not OS calls.
#pragma once

namespace hpe {

#if defined(__x86_64__) && defined(__GNUC__)
#define HPE_HAVE_AVX2_DISPATCH 1
// The CPU has AVX2 and the OS saves YMM state. Asks the CPU each call:
// callers keep the kernel set they chose (the matcher and the pose
// estimator do at Init).
bool Avx2Usable();
#endif

}  // namespace hpe
