#include <gtest/gtest.h>

#include <vector>

#include "engine/core/image_view.h"
#include "engine/core/prng.h"
#include "engine/core/static_vector.h"

namespace hpe {
namespace {

TEST(StaticVector, BehavesLikeStdVectorUpToItsCapacity) {
  StaticVector<int, 16> v;
  std::vector<int> oracle;
  Pcg32 rng(3);
  for (int step = 0; step < 5000; ++step) {
    const uint32_t op = rng.NextBelow(4);
    if (op <= 1) {
      const int x = static_cast<int>(rng.NextU32() % 1000);
      const Status s = v.PushBack(x);
      if (oracle.size() < 16) {
        ASSERT_EQ(s, Status::kOk);
        oracle.push_back(x);
      } else {
        ASSERT_EQ(s, Status::kCapacityExceeded);
      }
    } else if (op == 2 && !oracle.empty()) {
      const size_t i = rng.NextBelow(static_cast<uint32_t>(oracle.size()));
      ASSERT_EQ(v.Erase(i), Status::kOk);
      oracle.erase(oracle.begin() + static_cast<ptrdiff_t>(i));
    } else if (op == 3 && !oracle.empty()) {
      v.PopBack();
      oracle.pop_back();
    }
    ASSERT_EQ(v.size(), oracle.size());
    ASSERT_TRUE(std::equal(v.begin(), v.end(), oracle.begin()));
  }
  EXPECT_EQ(v.Erase(v.size()), Status::kOutOfRange);
  EXPECT_EQ(v.Resize(17), Status::kCapacityExceeded);
  EXPECT_EQ(v.Resize(16), Status::kOk);
  EXPECT_TRUE(v.full());
}

TEST(RingBuffer, FifoOrderAndOverwrite) {
  RingBuffer<int, 3> r;
  int out = 0;
  EXPECT_EQ(r.Pop(&out), Status::kNoData);
  ASSERT_EQ(r.Push(1), Status::kOk);
  ASSERT_EQ(r.Push(2), Status::kOk);
  ASSERT_EQ(r.Push(3), Status::kOk);
  EXPECT_EQ(r.Push(4), Status::kCapacityExceeded);
  r.PushOverwrite(4);  // drops 1
  EXPECT_EQ(r[0], 2);
  EXPECT_EQ(r[2], 4);
  ASSERT_EQ(r.Pop(&out), Status::kOk);
  EXPECT_EQ(out, 2);
  ASSERT_EQ(r.Push(5), Status::kOk);
  ASSERT_EQ(r.Pop(&out), Status::kOk);
  EXPECT_EQ(out, 3);
  ASSERT_EQ(r.Pop(&out), Status::kOk);
  EXPECT_EQ(out, 4);
  ASSERT_EQ(r.Pop(&out), Status::kOk);
  EXPECT_EQ(out, 5);
  EXPECT_TRUE(r.empty());
}

TEST(ImageView, StrideAndSubViews) {
  uint8_t buf[4 * 10] = {};
  for (int i = 0; i < 40; ++i) buf[i] = static_cast<uint8_t>(i);
  GrayView v(buf, 8, 4, 10);  // 8 used columns, 2 bytes of padding per row
  ASSERT_TRUE(v.IsValid());
  EXPECT_EQ(v.At(0, 1), 10);
  EXPECT_EQ(v.At(7, 3), 37);
  GrayView s;
  ASSERT_EQ(v.Sub(2, 1, 3, 2, &s), Status::kOk);
  EXPECT_EQ(s.At(0, 0), 12);
  EXPECT_EQ(s.At(2, 1), 24);
  EXPECT_EQ(s.stride_bytes(), 10);
  EXPECT_EQ(v.Sub(6, 0, 3, 1, &s), Status::kOutOfRange);
  EXPECT_EQ(v.Sub(0, 3, 1, 2, &s), Status::kOutOfRange);
  EXPECT_EQ(v.Sub(-1, 0, 1, 1, &s), Status::kOutOfRange);
  EXPECT_EQ(v.Sub(0, 0, 0, 1, &s), Status::kOutOfRange);
  EXPECT_FALSE(GrayView(buf, 8, 4, 7).IsValid());  // stride shorter than a row
  ConstGrayView c = v;
  EXPECT_EQ(c.At(7, 3), 37);
}

TEST(ImageView, Int16StrideIsInBytes) {
  int16_t buf[3 * 5] = {};
  buf[5 + 2] = -77;
  ImageView<int16_t> v(buf, 4, 3, 10);
  EXPECT_EQ(v.At(2, 1), -77);
  EXPECT_TRUE(v.IsValid());
}

TEST(StaticImage, CapacityIsEnforced) {
  static StaticImage<uint8_t, 64, 48> img;
  EXPECT_EQ(img.Resize(65, 10), Status::kCapacityExceeded);
  EXPECT_EQ(img.Resize(0, 10), Status::kCapacityExceeded);
  ASSERT_EQ(img.Resize(32, 24), Status::kOk);
  img.Fill(9);
  EXPECT_EQ(img.view().At(31, 23), 9);
  EXPECT_EQ(img.view().stride_bytes(), 32);
  static_assert(StaticImage<Rgb888, 640, 480>::kBytes == 921600);
}

}  // namespace
}  // namespace hpe

namespace hpe {
namespace {

TEST(ImageView, StrideMustKeepRowsAligned) {
  int16_t buf[4 * 8] = {};
  EXPECT_TRUE(ImageView<int16_t>(buf, 4, 4, 16).IsValid());
  EXPECT_FALSE(ImageView<int16_t>(buf, 4, 4, 9).IsValid());  // odd byte stride for int16 rows
}

}  // namespace
}  // namespace hpe
