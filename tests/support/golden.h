// Golden vectors: exact integer results stored under tests/data/golden/ and
// compared bit for bit. A file says which tool and version made it:
//
//   # hpe golden vector v1
//   # name: core/self_test
//   # made-by: <producer>; hpe <version>; <compiler>; <arch>
//   # count: 3
//   12
//   -7
//   ...
//
// Compare mode (default): ExpectGolden fails listing the first mismatching
// indices. Record mode (environment HPE_GOLDEN_RECORD=1): the file is
// (re)written from the values and the check passes with a notice.
// Regenerate with: HPE_GOLDEN_RECORD=1 ctest --preset host -R <test>.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace hpe::test {

std::string GoldenPath(const std::string& name);
bool GoldenRecordMode();

// producer: the test or tool that computes the values ("tests/core/self_test_test.cpp").
::testing::AssertionResult MatchesGolden(const std::string& name, std::span<const int64_t> values,
                                         const std::string& producer);

// Reads a golden file; false if absent or malformed.
bool ReadGolden(const std::string& name, std::vector<int64_t>* values, std::string* made_by);

}  // namespace hpe::test
