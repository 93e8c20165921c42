// Access to ../shared/data (real stereo pairs, head scans, photos). A user's
// fresh clone has none: tests that need it skip with a clear message. Where
// the folder is present (as in CI), a missing file fails the test instead.
//
//   TEST(Stereo, Tsukuba) {
//     HPE_REQUIRE_SHARED_DATA("stereo/tsukuba/left.pgm");
//     const std::string dir = hpe::test::SharedData("stereo/tsukuba");
//   }
#pragma once

#include <gtest/gtest.h>

#include <string>

namespace hpe::test {

// The data folder: $HPE_SHARED_DATA if set, else <source>/../shared/data.
std::string SharedDataRoot();
// Root + "/" + relative path.
std::string SharedData(const std::string& relative);
bool SharedDataExists(const std::string& relative);
// The data folder is there (a directory), whatever it holds.
bool SharedDataPresent();

}  // namespace hpe::test

// Skips when the data folder is absent; fails when it is there without the
// file (a test that needs the data must not skip where the data is: CI has it).
#define HPE_REQUIRE_SHARED_DATA(relative)                                                      \
  do {                                                                                        \
    if (!::hpe::test::SharedDataExists(relative)) {                                           \
      if (::hpe::test::SharedDataPresent()) {                                                 \
        GTEST_FAIL() << ::hpe::test::SharedDataRoot() << " is present but has no " << (relative); \
      }                                                                                       \
      GTEST_SKIP() << "needs " << ::hpe::test::SharedData(relative)                           \
                   << " (../shared/data is absent in this checkout): skipped";                \
    }                                                                                         \
  } while (0)
