#include "tests/support/golden.h"

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>

#include "engine/core/build_info.h"

namespace hpe::test {

std::string GoldenPath(const std::string& name) { return std::string(HPE_GOLDEN_DIR) + "/" + name + ".golden"; }

bool GoldenRecordMode() {
  const char* v = std::getenv("HPE_GOLDEN_RECORD");
  return v != nullptr && std::string(v) == "1";
}

bool ReadGolden(const std::string& name, std::vector<int64_t>* values, std::string* made_by) {
  std::ifstream f(GoldenPath(name));
  if (!f) return false;
  std::string line;
  if (!std::getline(f, line) || line != "# hpe golden vector v1") return false;
  long long count = -1;
  values->clear();
  while (std::getline(f, line)) {
    if (line.empty()) continue;
    if (line[0] == '#') {
      if (line.rfind("# made-by: ", 0) == 0 && made_by) *made_by = line.substr(11);
      if (line.rfind("# count: ", 0) == 0) count = std::atoll(line.c_str() + 9);
      continue;
    }
    std::istringstream s(line);
    long long v;
    while (s >> v) values->push_back(v);
  }
  return count == static_cast<long long>(values->size());
}

::testing::AssertionResult MatchesGolden(const std::string& name, std::span<const int64_t> values,
                                         const std::string& producer) {
  if (GoldenRecordMode()) {
    std::ofstream f(GoldenPath(name));
    if (!f) return ::testing::AssertionFailure() << "cannot write " << GoldenPath(name);
    f << "# hpe golden vector v1\n# name: " << name << "\n# made-by: " << producer << "; hpe " << HPE_VERSION
      << "; " << HPE_TEST_COMPILER << "; " << kArchName << "\n# count: " << values.size() << "\n";
    for (size_t i = 0; i < values.size(); ++i) f << values[i] << ((i % 8 == 7 || i + 1 == values.size()) ? "\n" : " ");
    std::cerr << "[golden] recorded " << values.size() << " values to " << GoldenPath(name) << "\n";
    return ::testing::AssertionSuccess();
  }
  std::vector<int64_t> want;
  std::string made_by;
  if (!ReadGolden(name, &want, &made_by)) {
    return ::testing::AssertionFailure() << "golden file " << GoldenPath(name)
                                         << " is missing or malformed; record it with HPE_GOLDEN_RECORD=1";
  }
  if (want.size() != values.size()) {
    return ::testing::AssertionFailure() << name << ": " << values.size() << " values, golden has " << want.size()
                                         << " (made by " << made_by << ")";
  }
  size_t mismatches = 0;
  std::ostringstream detail;
  for (size_t i = 0; i < want.size(); ++i) {
    if (want[i] != values[i]) {
      if (mismatches < 10) detail << "\n  [" << i << "] got " << values[i] << ", golden " << want[i];
      ++mismatches;
    }
  }
  if (mismatches == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << name << ": " << mismatches << " of " << want.size()
                                       << " values differ from the golden (made by " << made_by << ")"
                                       << detail.str();
}

}  // namespace hpe::test
