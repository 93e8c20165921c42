// Counts heap allocations made through the global allocation functions while a
// HeapGuard is alive on this thread. Tests wrap engine calls in one and expect
// zero: the run-time counterpart of the build's symbol check.
//
//   hpe::test::HeapGuard guard;
//   ASSERT_EQ(stage.Process(...), Status::kOk);
//   EXPECT_EQ(guard.allocations(), 0) << "engine allocated on the heap";
//
// operator new/delete (every form) are replaced in every build; malloc,
// calloc, realloc, aligned_alloc, posix_memalign, memalign, valloc and pvalloc
// are interposed too except under the sanitizers (which own them; the symbol
// check still catches them in engine/, and the release and cross builds run
// the same tests with them counted).
#pragma once

#include <cstdint>

namespace hpe::test {

class HeapGuard {
 public:
  HeapGuard();
  ~HeapGuard();
  HeapGuard(const HeapGuard&) = delete;
  HeapGuard& operator=(const HeapGuard&) = delete;

  int64_t allocations() const;

  static bool MallocIsCounted();
};

// Runs `fn` under a guard and returns how many allocations it made.
template <typename Fn>
int64_t CountAllocations(Fn&& fn) {
  HeapGuard g;
  fn();
  return g.allocations();
}

}  // namespace hpe::test
