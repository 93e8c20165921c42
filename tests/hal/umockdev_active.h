// Whether umockdev's preload library is active in this process (linked in,
// as tests/hal/CMakeLists.txt does, or through LD_PRELOAD /
// umockdev-wrapper): the emulated devices need it; tests skip without it.
#pragma once

#include <dlfcn.h>
#include <umockdev.h>

namespace hpe::test {

inline bool UmockdevActive() {
  if (umockdev_in_mock_environment()) return true;
  void* h = dlopen("libumockdev-preload.so.0", RTLD_NOW | RTLD_NOLOAD);
  if (h == nullptr) return false;
  dlclose(h);
  return true;
}

}  // namespace hpe::test
