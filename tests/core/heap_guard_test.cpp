#include "tests/support/heap_guard.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <memory>
#include <vector>

#include "engine/core/self_test.h"

namespace hpe {
namespace {

// The guard must see allocations, or every "no heap" assertion is empty.
TEST(HeapGuard, CountsOperatorNew) {
  const int64_t n = test::CountAllocations([] {
    auto p = std::make_unique<int>(5);
    std::vector<int> v(100);
    (void)p;
  });
  EXPECT_EQ(n, 2);
}

TEST(HeapGuard, CountsMallocWhereInterposed) {
  if (!test::HeapGuard::MallocIsCounted()) GTEST_SKIP() << "sanitizer build: malloc belongs to ASan";
  const int64_t n = test::CountAllocations([] {
    void* volatile p = std::malloc(64);
    std::free(p);
  });
  EXPECT_EQ(n, 1);
}

TEST(HeapGuard, CountsTheAlignedFormsWhereInterposed) {
  if (!test::HeapGuard::MallocIsCounted()) GTEST_SKIP() << "sanitizer build: malloc belongs to ASan";
  void* volatile a = nullptr;
  void* b = nullptr;
  const int64_t n = test::CountAllocations([&] {
    a = std::aligned_alloc(64, 256);
    ASSERT_EQ(posix_memalign(&b, 64, 256), 0);
  });
  EXPECT_EQ(n, 2);
  EXPECT_EQ(reinterpret_cast<uintptr_t>(a) % 64, 0u);
  EXPECT_EQ(reinterpret_cast<uintptr_t>(b) % 64, 0u);
  std::free(a);
  std::free(b);
  // operator new's aligned form: once, not twice.
  struct alignas(128) Wide {
    char c[128];
  };
  EXPECT_EQ(test::CountAllocations([] {
              Wide* volatile w = new Wide;
              delete w;
            }),
            1);
}

TEST(HeapGuard, TheEngineSelfTestAllocatesNothing) {
  uint32_t h = 0;
  const int64_t n = test::CountAllocations([&] { h = CoreSelfTestHash(256); });
  EXPECT_EQ(n, 0);
  EXPECT_NE(h, 0u);
}

}  // namespace
}  // namespace hpe
