#include "tools/common/image_io.h"

#if HPE_TEST_PNG
#include <png.h>
#endif

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <limits>
#include <string>
#include <tuple>

#include "tools/common/cli.h"

namespace hpe::io {
namespace {

std::vector<uint8_t> Bytes(const std::string& s) { return {s.begin(), s.end()}; }

TEST(Pnm, GrayAndColourRoundTrip) {
  Image g{3, 2, 1, {1, 2, 3, 4, 5, 255}};
  const std::string p = ::testing::TempDir() + "/io_test.pgm";
  std::string err;
  ASSERT_TRUE(WritePnm(p, g, &err)) << err;
  Image back;
  ASSERT_TRUE(ReadPnm(p, &back, &err)) << err;
  EXPECT_EQ(back.width, 3);
  EXPECT_EQ(back.height, 2);
  EXPECT_EQ(back.pixels, g.pixels);
  Image c{2, 1, 3, {255, 0, 0, 0, 0, 255}};
  ASSERT_TRUE(WritePnm(p, c, &err)) << err;
  ASSERT_TRUE(ReadPnm(p, &back, &err, 1)) << err;  // as gray: (77*255+128)>>8 = 77, (29*255+128)>>8 = 29
  EXPECT_EQ(back.pixels, (std::vector<uint8_t>{77, 29}));
  std::remove(p.c_str());
}

TEST(Pnm, CommentsAndMaxvalInHeader) {
  Image img;
  std::string err;
  ASSERT_TRUE(DecodePnm(Bytes("P5\n# made by a test\n2 1\n255\n\x07\x08"), &img, &err)) << err;
  EXPECT_EQ(img.pixels, (std::vector<uint8_t>{7, 8}));
}

// maxval below 255: scaled to 0..255 (a 1-bit PGM is black and white, not 0
// and 1); samples above maxval refused, naming the pixel.
TEST(Pnm, SmallMaxvalIsScaledAndSamplesAboveItRefused) {
  Image img;
  std::string err;
  ASSERT_TRUE(DecodePnm(Bytes(std::string("P5\n3 1\n1\n\x00\x01\x01", 12)), &img, &err)) << err;
  EXPECT_EQ(img.pixels, (std::vector<uint8_t>{0, 255, 255}));
  ASSERT_TRUE(DecodePnm(Bytes(std::string("P5\n4 1\n100\n\x00\x19\x32\x64", 15)), &img, &err)) << err;
  EXPECT_EQ(img.pixels, (std::vector<uint8_t>{0, 64, 128, 255}));  // round(25 * 2.55) = 64, round(50 * 2.55) = 128
  EXPECT_FALSE(DecodePnm(Bytes(std::string("P5\n2 1\n1\n\x00\x02", 11)), &img, &err));
  EXPECT_NE(err.find("sample 2 above the maxval 1 at pixel 1,0"), std::string::npos) << err;
  const std::string p = ::testing::TempDir() + "/io_test16.pgm";
  const std::string above("P5\n2 1\n1000\n\x03\xe8\x03\xe9", 16);  // 1000, 1001
  ASSERT_TRUE(cli::WriteFileAtomic(p, above.data(), above.size(), &err)) << err;
  Image16 d;
  EXPECT_FALSE(ReadPgm16(p, &d, &err));
  EXPECT_NE(err.find("sample 1001 above the maxval 1000 at pixel 1,0"), std::string::npos) << err;
  const std::string ok("P5\n2 1\n1000\n\x03\xe8\x00\x07", 16);
  ASSERT_TRUE(cli::WriteFileAtomic(p, ok.data(), ok.size(), &err)) << err;
  ASSERT_TRUE(ReadPgm16(p, &d, &err)) << err;
  EXPECT_EQ(d.pixels, (std::vector<uint16_t>{1000, 7}));  // data: not scaled
  std::remove(p.c_str());
}

TEST(Pnm, RefusesMalformedFiles) {
  Image img;
  std::string err;
  EXPECT_FALSE(DecodePnm(Bytes(""), &img, &err));
  EXPECT_FALSE(DecodePnm(Bytes("P2\n2 1\n255\n1 2"), &img, &err));  // ASCII PGM
  EXPECT_NE(err.find("P5 or P6"), std::string::npos);
  EXPECT_FALSE(DecodePnm(Bytes("P5\n2 1\n255\n\x07"), &img, &err));  // one pixel short
  EXPECT_NE(err.find("truncated"), std::string::npos);
  EXPECT_FALSE(DecodePnm(Bytes("P5\n0 1\n255\n"), &img, &err));
  EXPECT_FALSE(DecodePnm(Bytes("P5\n99999999 99999999\n255\n"), &img, &err));
  EXPECT_NE(err.find("size"), std::string::npos);
  EXPECT_FALSE(DecodePnm(Bytes("P5\n2 1\n65536\n"), &img, &err));
  EXPECT_FALSE(DecodePnm(Bytes("P5\n2 1\n255"), &img, &err));  // no byte after maxval
  EXPECT_FALSE(DecodePnm(Bytes("P5\n2 -1\n255\n"), &img, &err));
  EXPECT_FALSE(DecodePnm(Bytes("P5\n2 1\n1000\n\0\0\0\0"), &img, &err));  // 16-bit where 8 expected
  EXPECT_FALSE(DecodePnm(Bytes("P5\n2 1\n255\n\x07\x08"), &img, &err, 3));  // gray where colour wanted
}

TEST(Pfm, RoundTripWithInfAndRowOrder) {
  FloatImage f;
  f.width = 2;
  f.height = 2;
  f.data = {1.5f, -2.0f, std::numeric_limits<float>::infinity(), 64.0625f};
  const std::string p = ::testing::TempDir() + "/io_test.pfm";
  std::string err;
  ASSERT_TRUE(WritePfm(p, f, &err)) << err;
  std::vector<uint8_t> raw;
  ASSERT_TRUE(cli::ReadFile(p, &raw, &err));
  ASSERT_EQ(raw.size(), 10u + 16u);  // "Pf\n2 2\n-1\n" + 4 floats
  // First stored row is the bottom row: inf then 64.0625 (0x42802000 little-endian).
  EXPECT_EQ(raw[10 + 4], 0x00);
  EXPECT_EQ(raw[10 + 7], 0x42);
  FloatImage back;
  ASSERT_TRUE(ReadPfm(p, &back, &err)) << err;
  EXPECT_EQ(back.at(0, 0), 1.5f);
  EXPECT_EQ(back.at(1, 0), -2.0f);
  EXPECT_TRUE(std::isinf(back.at(0, 1)));
  EXPECT_EQ(back.at(1, 1), 64.0625f);
  std::remove(p.c_str());
}

TEST(Pfm, RefusesMalformedFiles) {
  FloatImage f;
  std::string err;
  EXPECT_FALSE(DecodePfm(Bytes("PF\n1 1\n-1\n123456789012"), &f, &err));
  EXPECT_FALSE(DecodePfm(Bytes("Pf\n1 1\n0\n1234"), &f, &err));
  EXPECT_FALSE(DecodePfm(Bytes("Pf\n1 1\nabc\n1234"), &f, &err));
  EXPECT_FALSE(DecodePfm(Bytes("Pf\n2 1\n-1\n1234"), &f, &err));
  EXPECT_NE(err.find("truncated"), std::string::npos);
}

#if HPE_TEST_PNG
// Decodes with libpng's reader, an independent path from the writer's options.
bool ReadBack(const std::string& path, int channels, Image* out) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) return false;
  png.format = channels == 1 ? PNG_FORMAT_GRAY : PNG_FORMAT_RGB;
  out->width = static_cast<int>(png.width);
  out->height = static_cast<int>(png.height);
  out->channels = channels;
  out->pixels.assign(PNG_IMAGE_SIZE(png), 0);
  const bool ok = png_image_finish_read(&png, nullptr, out->pixels.data(), 0, nullptr) != 0;
  png_image_free(&png);
  return ok;
}

TEST(Png, DecodesToTheSamePixels) {
  uint32_t state = 12345;  // a pattern no filter predicts: every byte value, noise
  for (const auto& [w, h, c] : {std::tuple{300, 300, 3}, std::tuple{257, 3, 1}, std::tuple{1, 1, 1},
                                std::tuple{640, 480, 1}}) {
    Image img{w, h, c, std::vector<uint8_t>(static_cast<size_t>(w) * h * c)};
    for (size_t i = 0; i < img.pixels.size(); ++i) {
      state = state * 1664525u + 1013904223u;
      img.pixels[i] = (i % 3 == 0) ? static_cast<uint8_t>(i) : static_cast<uint8_t>(state >> 24);
    }
    const std::string p = ::testing::TempDir() + "/io_test.png";
    std::string err;
    ASSERT_TRUE(WritePng(p, img, &err)) << err;
    std::vector<uint8_t> raw;
    ASSERT_TRUE(cli::ReadFile(p, &raw, &err));
    const uint8_t sig[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    ASSERT_GT(raw.size(), 8u);
    EXPECT_TRUE(std::equal(sig, sig + 8, raw.begin()));
    Image back;
    ASSERT_TRUE(ReadBack(p, c, &back)) << w << "x" << h;
    EXPECT_EQ(back.width, w);
    EXPECT_EQ(back.height, h);
    EXPECT_EQ(back.pixels, img.pixels) << w << "x" << h << "x" << c;
    std::remove(p.c_str());
  }
}
#endif

TEST(Png, RefusesBadImagesAndWritesNothing) {
  const std::string p = ::testing::TempDir() + "/io_test_bad.png";
  std::remove(p.c_str());
  std::string err;
  EXPECT_FALSE(WritePng(p, Image{2, 2, 3, std::vector<uint8_t>(11)}, &err));
  EXPECT_NE(err.find("bad image"), std::string::npos) << err;
  EXPECT_FALSE(WritePng(p, Image{2, 2, 2, std::vector<uint8_t>(8)}, &err));
  EXPECT_FALSE(WritePng(p, Image{0, 2, 1, {}}, &err));
  std::vector<uint8_t> raw;
  EXPECT_FALSE(cli::ReadFile(p, &raw, &err));
  if (!PngAvailable()) {
    EXPECT_FALSE(WritePng(p, Image{1, 1, 1, {7}}, &err));
    EXPECT_NE(err.find("built without libpng"), std::string::npos) << err;
  }
}

TEST(ColorizeDisparity, InvalidIsBlackNearIsRed) {
  FloatImage d;
  d.width = 3;
  d.height = 1;
  d.data = {std::numeric_limits<float>::infinity(), 0.0f, 10.0f};
  const Image c = ColorizeDisparity(d, 10.0f);
  EXPECT_EQ(c.pixels[0] + c.pixels[1] + c.pixels[2], 0);
  EXPECT_GT(c.pixels[5], 100);  // far: blue
  EXPECT_GT(c.pixels[6], 100);  // near: red
  EXPECT_LT(c.pixels[8], 10);
}

}  // namespace
}  // namespace hpe::io

#include "tests/support/shared_data.h"

namespace hpe::io {
namespace {

// A real Middlebury pair through the readers (skips without ../shared/data).
TEST(Pnm, ReadsTheRealTsukubaPair) {
  HPE_REQUIRE_SHARED_DATA("stereo/tsukuba/left.pgm");
  Image left, colour;
  std::string err;
  ASSERT_TRUE(ReadPnm(test::SharedData("stereo/tsukuba/left.pgm"), &left, &err)) << err;
  EXPECT_EQ(left.width, 384);
  EXPECT_EQ(left.height, 288);
  EXPECT_EQ(left.channels, 1);
  ASSERT_TRUE(ReadPnm(test::SharedData("stereo/tsukuba/left.ppm"), &colour, &err, 1)) << err;
  EXPECT_EQ(colour.width, 384);
  long diff = 0;
  for (size_t i = 0; i < left.pixels.size(); ++i) diff += std::abs(left.pixels[i] - colour.pixels[i]);
  EXPECT_LT(static_cast<double>(diff) / static_cast<double>(left.pixels.size()), 3.0)
      << "the gray file and our luma of the colour file should agree";
}

}  // namespace
TEST(DrawBox, OutlineClippedToTheImage) {
  Image img;
  img.width = 5;
  img.height = 4;
  img.channels = 3;
  img.pixels.assign(60, 0);
  DrawBox(&img, 1, 1, 3, 2, 9, 8, 7);
  std::string marks;
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 5; ++x) marks += img.row(y)[3 * x] == 9 ? '#' : '.';
    marks += '\n';
  }
  EXPECT_EQ(marks, ".....\n.###.\n.###.\n.....\n");
  EXPECT_EQ(img.row(1)[3 * 1 + 1], 8);
  EXPECT_EQ(img.row(1)[3 * 1 + 2], 7);
  DrawBox(&img, 3, -1, 10, 3, 1, 1, 1);  // partly outside: drawn where inside, no write outside
  EXPECT_EQ(img.row(1)[3 * 4], 1);
  EXPECT_EQ(img.row(1)[3 * 3], 1);
  EXPECT_EQ(img.pixels.size(), 60u);
}

}  // namespace hpe::io
