// The cross-architecture check: the same engine computation gives the same
// hash on x86-64, aarch64 and armhf (this test runs in all three builds and
// compares against one committed golden file).
#include "engine/core/self_test.h"

#include <gtest/gtest.h>

#include <vector>

#include "tests/support/golden.h"

namespace hpe {
namespace {

TEST(CrossArch, CoreSelfTestHashMatchesTheGolden) {
  std::vector<int64_t> v;
  for (uint32_t rounds : {1u, 2u, 16u, 256u, 4096u, 65536u}) v.push_back(CoreSelfTestHash(rounds));
  EXPECT_TRUE(test::MatchesGolden("core/self_test", v, "tests/core/self_test_test.cpp"));
}

}  // namespace
}  // namespace hpe
