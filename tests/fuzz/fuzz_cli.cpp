// Fuzz target for the command-line parser (tools/common/cli.h, CLI11): the
// input, split at NUL bytes, is the argument vector of a command with one
// option of every kind. Parse must give a result (go on, help, usage error)
// and never crash; values it accepts are within their declared ranges.
#include <fcntl.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "tests/fuzz/fuzz_target.h"
#include "tools/common/cli.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<std::string> words(1, "hpe-fuzz");
  std::string cur;
  for (size_t i = 0; i < size && words.size() < 64; ++i) {
    if (data[i] == 0) {
      words.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(static_cast<char>(data[i]));
    }
  }
  if (!cur.empty()) words.push_back(cur);
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);

  hpe::cli::Args args("hpe fuzz", "IN [options]", "fuzzing the parser");
  std::string in, out, mode = "a";
  bool flag = false;
  int32_t i32 = 5;
  int64_t i64 = 0;
  uint32_t u32 = 1;
  double real = 0.5;
  int32_t w = 640, h = 480;
  std::vector<int32_t> roi;
  std::vector<std::string> many, rest;
  args.Positional("IN", "input", &in, false);
  args.Option("--output", "FILE", "output", &out);
  args.Alias("-o", "--output");
  args.Flag("--flag", "a flag", &flag);
  args.Option("--i32", "N", "int32", &i32, -10, 10);
  args.Option("--i64", "N", "int64", &i64, 0, 1000000000000);
  args.Option("--u32", "N", "uint32", &u32, 1, 100);
  args.Option("--real", "X", "real", &real, 0.0, 1.0);
  args.Choice("--mode", "mode", &mode, {"a", "b", "c"});
  args.Size("--size", "size", &w, &h, 16, 640);
  args.List("--roi", "X,Y,W,H", "roi", &roi, 4, 0, 640);
  args.Repeated("--many", "V", "many", &many);
  // Usage errors go to stderr: not to the fuzzer's log (its own reports still do when it crashes).
  const int saved = dup(2);
  const int null = open("/dev/null", O_WRONLY);
  if (null >= 0) dup2(null, 2);
  const int saved_out = dup(1);
  if (null >= 0) dup2(null, 1);
  const std::optional<int> r = args.Parse(static_cast<int>(words.size()), argv.data());
  dup2(saved, 2);
  dup2(saved_out, 1);
  close(saved);
  close(saved_out);
  if (null >= 0) close(null);
  if (!r) {
    if (i32 < -10 || i32 > 10 || i64 < 0 || i64 > 1000000000000 || u32 < 1 || u32 > 100 || !(real >= 0.0 && real <= 1.0) ||
        w < 16 || w > 640 || h < 16 || h > 640 || (mode != "a" && mode != "b" && mode != "c") ||
        (!roi.empty() && roi.size() != 4)) {
      std::abort();
    }
    for (int32_t v : roi)
      if (v < 0 || v > 640) std::abort();
  } else if (*r != 0 && *r != 2) {
    std::abort();
  }
  return 0;
}

std::vector<std::vector<uint8_t>> FuzzSeeds() {
  auto argv = [](std::initializer_list<const char*> ws) {
    std::vector<uint8_t> b;
    bool first = true;
    for (const char* w : ws) {
      if (!first) b.push_back(0);
      first = false;
      for (const char* p = w; *p; ++p) b.push_back(static_cast<uint8_t>(*p));
    }
    return b;
  };
  return {argv({"in.pgm", "-o", "x.pfm", "--i32", "-3", "--real", "0.25", "--mode", "b"}),
          argv({"--size", "320x240", "--roi", "1,2,3,4", "--many", "a", "--many", "b", "--flag"}),
          argv({"--i64", "99999", "--u32", "7", "in"}), argv({"--help"})};
}
