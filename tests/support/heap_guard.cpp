#include "tests/support/heap_guard.h"

#include <cerrno>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__)
#define HPE_COUNT_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define HPE_COUNT_MALLOC 0
#endif
#endif
#ifndef HPE_COUNT_MALLOC
#define HPE_COUNT_MALLOC 1
#endif

namespace {
thread_local int g_depth = 0;
thread_local int64_t g_count = 0;

inline void Note() {
  if (g_depth > 0) ++g_count;
}

}  // namespace

#if HPE_COUNT_MALLOC
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void* __libc_valloc(std::size_t);
void* __libc_pvalloc(std::size_t);
// The aligned forms too: an engine that took memory through any of them
// would otherwise pass a "no heap" test.
void* aligned_alloc(std::size_t a, std::size_t n) {
  Note();
  return __libc_memalign(a, n);
}
void* memalign(std::size_t a, std::size_t n) {
  Note();
  return __libc_memalign(a, n);
}
void* valloc(std::size_t n) {
  Note();
  return __libc_valloc(n);
}
void* pvalloc(std::size_t n) {
  Note();
  return __libc_pvalloc(n);
}
int posix_memalign(void** out, std::size_t a, std::size_t n) {
  Note();
  if (a == 0 || (a & (a - 1)) != 0 || a % sizeof(void*) != 0) return EINVAL;
  void* p = __libc_memalign(a, n);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
void* malloc(std::size_t n) {
  Note();
  return __libc_malloc(n);
}
void* calloc(std::size_t a, std::size_t b) {
  Note();
  return __libc_calloc(a, b);
}
void* realloc(void* p, std::size_t n) {
  Note();
  return __libc_realloc(p, n);
}
}
#endif

namespace {
// operator new's aligned forms: counted once (by aligned_alloc where it is
// interposed, here otherwise).
void* AllocAligned(std::size_t n, std::align_val_t al) {
#if !HPE_COUNT_MALLOC
  Note();
#endif
  const std::size_t a = static_cast<std::size_t>(al);
  void* p = std::aligned_alloc(a, (n + a - 1) / a * a);
  if (p == nullptr) std::abort();
  return p;
}
}  // namespace

// With malloc counted, operator new must not count twice.
#if HPE_COUNT_MALLOC
#define HPE_NEW_NOTE()
#else
#define HPE_NEW_NOTE() Note()
#endif

void* operator new(std::size_t n) {
  HPE_NEW_NOTE();
  void* p = std::malloc(n == 0 ? 1 : n);
  if (p == nullptr) std::abort();  // no test expects bad_alloc
  return p;
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return operator new(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return operator new(n); }
void* operator new(std::size_t n, std::align_val_t al) { return AllocAligned(n, al); }
void* operator new[](std::size_t n, std::align_val_t al) { return AllocAligned(n, al); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace hpe::test {

HeapGuard::HeapGuard() {
  if (g_depth++ == 0) g_count = 0;
}
HeapGuard::~HeapGuard() { --g_depth; }
int64_t HeapGuard::allocations() const { return g_count; }
bool HeapGuard::MallocIsCounted() { return HPE_COUNT_MALLOC != 0; }

}  // namespace hpe::test
