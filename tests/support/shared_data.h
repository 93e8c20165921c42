// Access to ../shared/data (real stereo pairs, head scans, photos). A user's
// fresh clone has none: tests that need it skip with a clear message.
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

}  // namespace hpe::test

#define HPE_REQUIRE_SHARED_DATA(relative)                                                      \
  do {                                                                                        \
    if (!::hpe::test::SharedDataExists(relative)) {                                           \
      GTEST_SKIP() << "needs " << ::hpe::test::SharedData(relative)                           \
                   << " (../shared/data is absent in this checkout): skipped";                \
    }                                                                                         \
  } while (0)
