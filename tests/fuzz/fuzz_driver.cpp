// main() for fuzz targets when libFuzzer is not linked (gcc builds, qemu):
// runs the given files, then --runs inputs mutated from seeds that the target
// provides (a valid input plus random bytes): byte flips, bit flips,
// truncation, extension, and "interesting" 32-bit values at random offsets.
//   fuzz_blob [--runs N] [--seed S] [FILE...]
//   fuzz_blob --write-seeds DIR      (the target's seeds as files, for a libFuzzer corpus)
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "engine/core/prng.h"
#include "tests/fuzz/fuzz_target.h"


int main(int argc, char** argv) {
  long long runs = 100000;
  uint64_t seed = 1;
  std::vector<std::vector<uint8_t>> pool = FuzzSeeds();
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--runs" && i + 1 < argc) {
      runs = std::atoll(argv[++i]);
    } else if (a == "--seed" && i + 1 < argc) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "--write-seeds" && i + 1 < argc) {  // the seeds as files: a libFuzzer corpus
      const std::string dir = argv[++i];
      for (size_t k = 0; k < pool.size(); ++k) {
        const std::string path = dir + "/seed_" + std::to_string(k);
        std::ofstream f(path, std::ios::binary);
        f.write(reinterpret_cast<const char*>(pool[k].data()), static_cast<std::streamsize>(pool[k].size()));
        if (!f) {
          std::fprintf(stderr, "cannot write %s\n", path.c_str());
          return 2;
        }
      }
      std::printf("%zu seeds written to %s\n", pool.size(), dir.c_str());
      return 0;
    } else {
      std::ifstream f(a, std::ios::binary);
      if (!f) {
        std::fprintf(stderr, "cannot read %s\n", a.c_str());
        return 2;
      }
      pool.emplace_back(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
      LLVMFuzzerTestOneInput(pool.back().data(), pool.back().size());
    }
  }
  hpe::Pcg32 rng(seed);
  const uint32_t interesting[] = {0u, 1u, 0x7fu, 0x80u, 0xffu, 0x7fffu, 0x8000u, 0xffffu,
                                  0x7fffffffu, 0x80000000u, 0xffffffffu, 16u << 20, (16u << 20) + 1};
  for (long long r = 0; r < runs; ++r) {
    std::vector<uint8_t> in = pool[rng.NextBelow(static_cast<uint32_t>(pool.size()))];
    const uint32_t nmut = 1 + rng.NextBelow(4);
    for (uint32_t m = 0; m < nmut; ++m) {
      switch (rng.NextBelow(6)) {
        case 0:
          if (!in.empty()) in[rng.NextBelow(static_cast<uint32_t>(in.size()))] = static_cast<uint8_t>(rng.NextU32());
          break;
        case 1:
          if (!in.empty()) in[rng.NextBelow(static_cast<uint32_t>(in.size()))] ^= static_cast<uint8_t>(1u << rng.NextBelow(8));
          break;
        case 2:
          in.resize(rng.NextBelow(static_cast<uint32_t>(in.size() + 1)));
          break;
        case 3:
          for (uint32_t k = rng.NextBelow(64); k > 0; --k) in.push_back(static_cast<uint8_t>(rng.NextU32()));
          break;
        default:
          if (in.size() >= 4) {
            const uint32_t v = interesting[rng.NextBelow(sizeof interesting / sizeof interesting[0])];
            const size_t off = rng.NextBelow(static_cast<uint32_t>(in.size() - 3));
            for (int b = 0; b < 4; ++b) in[off + b] = static_cast<uint8_t>(v >> (8 * b));
          }
          break;
      }
    }
    // Exact-size heap copy so ASan catches any read past the end.
    uint8_t* exact = static_cast<uint8_t*>(std::malloc(in.size() ? in.size() : 1));
    if (!in.empty()) std::memcpy(exact, in.data(), in.size());
    LLVMFuzzerTestOneInput(exact, in.size());
    std::free(exact);
  }
  std::printf("fuzz driver: %lld mutated inputs from %zu seeds, no failure\n", runs, pool.size());
  return 0;
}
