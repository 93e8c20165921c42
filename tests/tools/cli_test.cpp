#include "tools/common/cli.h"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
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

TEST(Args, TypedIntegersAreRangeCheckedInTheirOwnTypes) {
  int32_t i = 5;
  uint32_t u = 7;
  uint64_t seed = 1;
  Args a("hpe t", "", "");
  a.Option("--i", "N", "", &i, -10, 10);
  a.Option("--u", "N", "", &u, 1, 4000000000u);
  a.Option("--seed", "N", "", &seed, 0, UINT64_MAX);
  Argv ok({"t", "--i", "-10", "--u=4000000000", "--seed", "18446744073709551615"});
  EXPECT_EQ(a.Parse(ok.argc(), ok.argv()), std::nullopt);
  EXPECT_EQ(i, -10);
  EXPECT_EQ(u, 4000000000u);
  EXPECT_EQ(seed, UINT64_MAX);
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"t", "--i", "11"}, {"t", "--i", "-11"}, {"t", "--i", "3000000000"},
        {"t", "--u", "0"}, {"t", "--u", "-1"}, {"t", "--u", "4000000001"}, {"t", "--i", "1.5"},
        {"t", "--seed", "18446744073709551616"}, {"t", "--i"}}) {
    Argv v(bad);
    EXPECT_EQ(a.Parse(v.argc(), v.argv()), kExitUsage) << bad[1] << " " << (bad.size() > 2 ? bad[2] : "");
  }
  EXPECT_EQ(i, -10);  // a refused value leaves the variable alone
}

TEST(Args, RealsAreRangeChecked) {
  double f = 1.1;
  Args a("hpe t", "", "");
  a.Option("--f", "F", "", &f, 1.0001, 4.0);
  for (const char* bad : {"1.0", "4.5", "nan", "inf", "x", "1e999"}) {
    Argv v({"t", "--f", bad});
    EXPECT_EQ(a.Parse(v.argc(), v.argv()), kExitUsage) << bad;
  }
  Argv ok({"t", "--f", "2.5e0"});
  EXPECT_EQ(a.Parse(ok.argc(), ok.argv()), std::nullopt);
  EXPECT_DOUBLE_EQ(f, 2.5);
}

enum class Cost { kSad, kCensus };

TEST(Args, ChoicesMapWordsToValues) {
  Cost cost = Cost::kCensus;
  std::string light = "daylight";
  Args a("hpe t", "", "");
  a.Choice("--cost", "matching cost", &cost, {{"sad", Cost::kSad}, {"census", Cost::kCensus}});
  a.Choice("--lighting", "light", &light, {"daylight", "lamp", "both"});
  const std::string help = a.Help();
  EXPECT_NE(help.find("--cost sad|census"), std::string::npos) << help;
  EXPECT_NE(help.find("[default census]"), std::string::npos) << help;
  EXPECT_NE(help.find("--lighting daylight|lamp|both"), std::string::npos) << help;
  Argv ok({"t", "--cost", "sad", "--lighting=both"});
  EXPECT_EQ(a.Parse(ok.argc(), ok.argv()), std::nullopt);
  EXPECT_EQ(cost, Cost::kSad);
  EXPECT_EQ(light, "both");
  Argv bad({"t", "--cost", "ssd"});
  EXPECT_EQ(a.Parse(bad.argc(), bad.argv()), kExitUsage);
  EXPECT_EQ(cost, Cost::kSad);
}

TEST(Args, RepeatedListsAndSizes) {
  std::vector<std::string> meshes;
  std::vector<int32_t> roi;
  int32_t w = 320, h = 240;
  std::string last;
  Args a("hpe t", "", "");
  a.Repeated("--mesh", "FILE", "", &meshes);
  a.List("--roi", "x,y,w,h", "", &roi, 4, -100, 1000);
  a.Size("--size", "image size", &w, &h, 16, 4096);
  a.Option("--last", "S", "", &last);
  EXPECT_NE(a.Help().find("--size WxH"), std::string::npos);
  EXPECT_NE(a.Help().find("[default 320x240]"), std::string::npos);
  Argv ok({"t", "--mesh", "a.glb", "--roi", "1,-2,30,40", "--mesh=b.glb", "--size", "640x480", "--last", "x",
           "--last", "y"});
  EXPECT_EQ(a.Parse(ok.argc(), ok.argv()), std::nullopt);
  EXPECT_EQ(meshes, (std::vector<std::string>{"a.glb", "b.glb"}));
  EXPECT_EQ(roi, (std::vector<int32_t>{1, -2, 30, 40}));
  EXPECT_EQ(w, 640);
  EXPECT_EQ(h, 480);
  EXPECT_EQ(last, "y");  // given twice: the last one
  EXPECT_TRUE(a.Given("--roi"));
  EXPECT_FALSE(a.Given("--bogus"));
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"t", "--roi", "1,2,3"}, {"t", "--roi", "1,2,3,4,5"}, {"t", "--roi", "1,,3,4"},
        {"t", "--roi", "1,2,3,1001"}, {"t", "--size", "640"}, {"t", "--size", "8x8"}, {"t", "--size", "640x"},
        {"t", "--size", "axb"}}) {
    Argv v(bad);
    EXPECT_EQ(a.Parse(v.argc(), v.argv()), kExitUsage) << bad[2];
  }
  Argv none({"t"});
  EXPECT_EQ(a.Parse(none.argc(), none.argv()), std::nullopt);
  EXPECT_FALSE(a.Given("--roi"));
}

TEST(Args, ShortHelpWinsOverMissingArguments) {
  std::string x;
  int64_t n = 1;
  Args a("hpe t", "X [options]", "does t");
  a.Positional("X", "the thing", &x);
  a.Option("--n", "N", "count", &n, 0, 9);
  for (const char* h : {"-h", "--help"}) {
    Argv v({"t", h});
    EXPECT_EQ(a.Parse(v.argc(), v.argv()), kExitOk) << h;
    Argv after({"t", "x", "--n", "3", h});
    EXPECT_EQ(a.Parse(after.argc(), after.argv()), kExitOk) << h;
  }
  const std::string help = a.Help();
  EXPECT_EQ(help.rfind("usage: hpe t X [options]\n", 0), 0u) << help;
  EXPECT_NE(help.find("-h, --help"), std::string::npos);
  EXPECT_NE(help.find("--n N"), std::string::npos);
}

TEST(Args, RestAndDoubleDash) {
  std::string action;
  std::vector<std::string> rest;
  Args a("hpe t", "", "");
  a.Positional("ACTION", "", &action);
  a.Rest(&rest);
  Argv v({"t", "info", "a", "--", "-b", "c"});
  EXPECT_EQ(a.Parse(v.argc(), v.argv()), std::nullopt);
  EXPECT_EQ(action, "info");
  EXPECT_EQ(rest, (std::vector<std::string>{"a", "-b", "c"}));
  Args b("hpe t", "", "");
  b.Positional("ACTION", "", &action);
  Argv extra({"t", "info", "extra"});
  EXPECT_EQ(b.Parse(extra.argc(), extra.argv()), kExitUsage);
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

// Entries in a directory (no temporary may be left behind).
int Entries(const std::string& dir) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    (void)e;
    ++n;
  }
  return n;
}

// Inputs that are not regular files, or too large, are refused before any
// allocation, with the path in the message (issue 13: a directory used to
// abort with std::bad_alloc).
TEST(Files, ReadRefusesDirectoriesDevicesFifosAndHugeFiles) {
  const std::string dir = ::testing::TempDir() + "/hpe_cli_read";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::vector<uint8_t> back{7};
  std::string err;
  EXPECT_FALSE(ReadFile(dir, &back, &err));
  EXPECT_NE(err.find("is a directory"), std::string::npos) << err;
  EXPECT_NE(err.find(dir), std::string::npos) << err;
  EXPECT_FALSE(ReadFile("/dev/zero", &back, &err));
  EXPECT_NE(err.find("not a regular file"), std::string::npos) << err;
  const std::string fifo = dir + "/fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // O_RDONLY on a FIFO without a writer would block: a writer end is open.
  const int w = ::open(fifo.c_str(), O_RDWR | O_NONBLOCK);
  ASSERT_GE(w, 0);
  EXPECT_FALSE(ReadFile(fifo, &back, &err));
  EXPECT_NE(err.find("not a regular file"), std::string::npos) << err;
  ::close(w);
  const std::string huge = dir + "/sparse";
  { std::ofstream(huge) << ""; }
  std::filesystem::resize_file(huge, (kMaxInputFileBytes + 1));  // sparse: no disk used
  EXPECT_FALSE(ReadFile(huge, &back, &err));
  EXPECT_NE(err.find("more than an input may be"), std::string::npos) << err;
  EXPECT_EQ(back, std::vector<uint8_t>{7});  // untouched
  std::filesystem::remove_all(dir);
}

// Outputs: a symbolic link is followed (its target replaced), a device is
// written in place and stays a device, a regular file keeps its permissions,
// and a failed write leaves the old file and no temporary behind.
TEST(Files, AtomicWriteFollowsLinksKeepsDevicesAndPermissions) {
  namespace fs = std::filesystem;
  const std::string dir = ::testing::TempDir() + "/hpe_cli_write";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string err;
  const std::vector<uint8_t> a{1, 2, 3}, b{4, 5, 6, 7};
  const std::string target = dir + "/target.bin", link = dir + "/link.bin";
  ASSERT_TRUE(WriteFileAtomic(target, a.data(), a.size(), &err)) << err;
  fs::create_symlink("target.bin", link);
  ASSERT_TRUE(WriteFileAtomic(link, b.data(), b.size(), &err)) << err;
  EXPECT_TRUE(fs::is_symlink(link));
  std::vector<uint8_t> back;
  ASSERT_TRUE(ReadFile(target, &back, &err)) << err;
  EXPECT_EQ(back, b);
  // A read-only file is replaced by a read-only file.
  fs::permissions(target, fs::perms::owner_read | fs::perms::group_read);
  ASSERT_TRUE(WriteFileAtomic(target, a.data(), a.size(), &err)) << err;
  EXPECT_EQ(fs::status(target).permissions() & fs::perms::all, fs::perms::owner_read | fs::perms::group_read);
  // Devices: /dev/null swallows the bytes, /dev/full fails; both stay devices.
  EXPECT_TRUE(WriteFileAtomic("/dev/null", a.data(), a.size(), &err)) << err;
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  if (fs::exists("/dev/full")) {
    EXPECT_FALSE(WriteFileAtomic("/dev/full", a.data(), a.size(), &err));
    EXPECT_NE(err.find("space"), std::string::npos) << err;
    EXPECT_TRUE(fs::is_character_file("/dev/full"));
  }
  // A directory is refused; a link loop too.
  EXPECT_FALSE(WriteFileAtomic(dir, a.data(), a.size(), &err));
  EXPECT_NE(err.find("directory"), std::string::npos) << err;
  fs::create_symlink("loop2", dir + "/loop1");
  fs::create_symlink("loop1", dir + "/loop2");
  EXPECT_FALSE(WriteFileAtomic(dir + "/loop1", a.data(), a.size(), &err));
  // Nothing but the files made here is left (no temporaries).
  EXPECT_EQ(Entries(dir), 4);  // target, link, loop1, loop2
  fs::remove_all(dir);
}

// All or none: a second output that cannot be written leaves the first
// target as it was and no temporary behind; a committed set replaces both.
TEST(Files, OutputSetWritesEveryOutputOrNone) {
  namespace fs = std::filesystem;
  const std::string dir = ::testing::TempDir() + "/hpe_cli_set";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string err;
  const std::vector<uint8_t> old{9, 9}, a{1, 2, 3}, b{4};
  ASSERT_TRUE(WriteFileAtomic(dir + "/a.bin", old.data(), old.size(), &err)) << err;
  {
    OutputSet set;
    ASSERT_TRUE(set.Add(dir + "/a.bin", a, &err)) << err;
    EXPECT_FALSE(set.Add(dir + "/missing/b.bin", b, &err));
    EXPECT_NE(err.find("missing/b.bin"), std::string::npos) << err;
    EXPECT_FALSE(CheckOutputPath(dir + "/missing/b.bin", &err));
    EXPECT_NE(err.find("does not exist"), std::string::npos) << err;
    EXPECT_FALSE(CheckOutputPath(dir, &err));
    EXPECT_TRUE(CheckOutputPath(dir + "/new.bin", &err)) << err;
  }  // destroyed without Commit
  std::vector<uint8_t> back;
  ASSERT_TRUE(ReadFile(dir + "/a.bin", &back, &err)) << err;
  EXPECT_EQ(back, old);
  EXPECT_EQ(Entries(dir), 1);
  OutputSet set;
  ASSERT_TRUE(set.Add(dir + "/a.bin", a, &err)) << err;
  ASSERT_TRUE(set.Add(dir + "/b.bin", b, &err)) << err;
  EXPECT_FALSE(fs::exists(dir + "/b.bin"));  // nothing before Commit
  ASSERT_TRUE(set.Commit(&err)) << err;
  ASSERT_TRUE(ReadFile(dir + "/a.bin", &back, &err)) << err;
  EXPECT_EQ(back, a);
  ASSERT_TRUE(ReadFile(dir + "/b.bin", &back, &err)) << err;
  EXPECT_EQ(back, b);
  fs::remove_all(dir);
}

// Two outputs naming one file (as given, through "./" or a link) are refused
// when the second is added; the first stays staged and is written by Commit.
TEST(Files, OutputSetRefusesOneFileTwice) {
  namespace fs = std::filesystem;
  const std::string dir = ::testing::TempDir() + "/hpe_cli_twice";
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::create_symlink("r.csv", dir + "/link.csv");
  EXPECT_TRUE(SameOutputFile(dir + "/r.csv", dir + "/./r.csv"));
  EXPECT_TRUE(SameOutputFile(dir + "/link.csv", dir + "/r.csv"));
  EXPECT_FALSE(SameOutputFile(dir + "/r.csv", dir + "/s.csv"));
  std::string err;
  const std::vector<uint8_t> a{1, 2}, b{3};
  OutputSet set;
  ASSERT_TRUE(set.Add(dir + "/r.csv", a, &err)) << err;
  for (const std::string& again : {dir + "/r.csv", dir + "/./r.csv", dir + "/link.csv"}) {
    EXPECT_FALSE(set.Add(again, b, &err)) << again;
    EXPECT_NE(err.find("named by two outputs"), std::string::npos) << err;
  }
  ASSERT_TRUE(set.Commit(&err)) << err;
  std::vector<uint8_t> back;
  ASSERT_TRUE(ReadFile(dir + "/r.csv", &back, &err)) << err;
  EXPECT_EQ(back, a);
  EXPECT_EQ(Entries(dir), 2);  // r.csv and the link: no temporary left
  fs::remove_all(dir);
}

TEST(BlobToCpp, EmitsALinkableArray) {
  const std::string src = tools::BlobToCpp({0x48, 0x50, 0xff}, "my_blob", "x.blob");
  EXPECT_NE(src.find("alignas(8) extern const uint8_t my_blob[3] = {"), std::string::npos);
  EXPECT_NE(src.find("0x48, 0x50, 0xff,"), std::string::npos);
  EXPECT_NE(src.find("extern const size_t my_blob_size = 3;"), std::string::npos);
}

// Bytes from a bad file reach a message escaped and cut, never raw.
TEST(Printable, EscapesControlAndHighBytesAndCuts) {
  EXPECT_EQ(Printable("P5"), "P5");
  EXPECT_EQ(Printable(std::string("a\x01\n\xff", 4)), "a\\x01\\x0a\\xff");
  EXPECT_EQ(Printable(std::string(50, 'z'), 8), "zzzzzzzz...");
  EXPECT_EQ(Printable(std::string("\0b", 2)), "\\x00b");
}

}  // namespace
}  // namespace hpe::cli
