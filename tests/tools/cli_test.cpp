#include "tools/common/cli.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "engine/core/blob.h"
#include "tools/common/blob_file.h"

namespace hpe::cli {
namespace {

struct Argv {
  explicit Argv(std::vector<std::string> a) : s(std::move(a)) {
    for (auto& x : s) p.push_back(x.data());
  }
  int argc() { return static_cast<int>(p.size()); }
  char** argv() { return p.data(); }
  std::vector<std::string> s;
  std::vector<char*> p;
};

TEST(Args, ParsesOptionsPositionalsAndAliases) {
  std::string left, right, out;
  int64_t n = 64;
  double f = 1.1;
  bool png = false;
  Args a("hpe stereo", "LEFT RIGHT", "test");
  a.Positional("LEFT", "", &left);
  a.Positional("RIGHT", "", &right);
  a.Option("--output", "FILE", "", &out);
  a.Alias("-o", "--output");
  a.Option("--disparities", "N", "", &n, 16, 128);
  a.Option("--scale-factor", "F", "", &f, 1.01, 4.0);
  a.Flag("--png", "", &png);
  Argv v({"stereo", "l.pgm", "-o", "d.pfm", "--disparities=96", "r.pgm", "--png", "--scale-factor", "1.2"});
  EXPECT_EQ(a.Parse(v.argc(), v.argv()), std::nullopt);
  EXPECT_EQ(left, "l.pgm");
  EXPECT_EQ(right, "r.pgm");
  EXPECT_EQ(out, "d.pfm");
  EXPECT_EQ(n, 96);
  EXPECT_DOUBLE_EQ(f, 1.2);
  EXPECT_TRUE(png);
}

TEST(Args, UsageErrorsExitWithTwoHelpWithZero) {
  int64_t n = 64;
  std::string x;
  Args a("hpe t", "", "");
  a.Option("--n", "N", "", &n, 16, 128);
  a.Positional("X", "", &x);
  Argv range({"t", "--n", "200", "x"});
  EXPECT_EQ(a.Parse(range.argc(), range.argv()), kExitUsage);
  Argv notint({"t", "--n", "abc", "x"});
  EXPECT_EQ(a.Parse(notint.argc(), notint.argv()), kExitUsage);
  Argv unknown({"t", "--bogus", "x"});
  EXPECT_EQ(a.Parse(unknown.argc(), unknown.argv()), kExitUsage);
  Argv missing({"t"});
  EXPECT_EQ(a.Parse(missing.argc(), missing.argv()), kExitUsage);
  Argv novalue({"t", "x", "--n"});
  EXPECT_EQ(a.Parse(novalue.argc(), novalue.argv()), kExitUsage);
  Argv help({"t", "--help"});
  EXPECT_EQ(a.Parse(help.argc(), help.argv()), kExitOk);
}

TEST(Args, NegativeNumbersArePositionals) {
  std::string x;
  Args a("hpe t", "", "");
  a.Positional("X", "", &x);
  Argv v({"t", "-5"});
  EXPECT_EQ(a.Parse(v.argc(), v.argv()), std::nullopt);
  EXPECT_EQ(x, "-5");
}

TEST(ParseHelpers, SizesAndLists) {
  int w = 0, h = 0;
  EXPECT_TRUE(ParseSize("640x480", &w, &h));
  EXPECT_EQ(w, 640);
  EXPECT_EQ(h, 480);
  EXPECT_FALSE(ParseSize("640x", &w, &h));
  EXPECT_FALSE(ParseSize("x480", &w, &h));
  EXPECT_FALSE(ParseSize("-1x480", &w, &h));
  std::vector<int64_t> l;
  EXPECT_TRUE(ParseIntList("10,20,-3,4", &l));
  EXPECT_EQ(l, (std::vector<int64_t>{10, 20, -3, 4}));
  EXPECT_FALSE(ParseIntList("1,,2", &l));
  EXPECT_FALSE(ParseIntList("1,a", &l));
}

TEST(Files, AtomicWriteThenRead) {
  const std::string path = ::testing::TempDir() + "/hpe_cli_test.bin";
  const std::vector<uint8_t> blob = tools::MakeBlob(BlobKind::kKalman, 1, {1, 2, 3});
  std::string err;
  ASSERT_TRUE(WriteFileAtomic(path, blob.data(), blob.size(), &err)) << err;
  std::vector<uint8_t> back;
  ASSERT_TRUE(ReadFile(path, &back, &err)) << err;
  EXPECT_EQ(back, blob);
  EXPECT_FALSE(ReadFile(path + ".absent", &back, &err));
  EXPECT_NE(err.find("cannot open"), std::string::npos);
  EXPECT_FALSE(WriteFileAtomic("/nonexistent-dir/x", blob.data(), blob.size(), &err));
  std::remove(path.c_str());
}

TEST(BlobToCpp, EmitsALinkableArray) {
  const std::string src = tools::BlobToCpp({0x48, 0x50, 0xff}, "my_blob", "x.blob");
  EXPECT_NE(src.find("alignas(8) extern const uint8_t my_blob[3] = {"), std::string::npos);
  EXPECT_NE(src.find("0x48, 0x50, 0xff,"), std::string::npos);
  EXPECT_NE(src.find("extern const size_t my_blob_size = 3;"), std::string::npos);
}

}  // namespace
}  // namespace hpe::cli
