#include "tests/support/shared_data.h"

#include <sys/stat.h>

#include <cstdlib>

namespace hpe::test {

std::string SharedDataRoot() {
  const char* env = std::getenv("HPE_SHARED_DATA");
  if (env != nullptr && *env != '\0') return env;
  return std::string(HPE_SOURCE_DIR) + "/../shared/data";
}

std::string SharedData(const std::string& relative) { return SharedDataRoot() + "/" + relative; }

bool SharedDataExists(const std::string& relative) {
  struct stat st {};
  return ::stat(SharedData(relative).c_str(), &st) == 0;
}

bool SharedDataPresent() {
  struct stat st {};
  return ::stat(SharedDataRoot().c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

}  // namespace hpe::test
