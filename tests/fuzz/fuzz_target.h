// The two functions every fuzz target defines.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);
// Valid inputs the mutation driver starts from (unused under libFuzzer).
std::vector<std::vector<uint8_t>> FuzzSeeds();
