#include "engine/core/blob.h"

#include <gtest/gtest.h>

#include <vector>

#include "engine/core/crc32.h"
#include "tests/support/heap_guard.h"
#include "tools/common/blob_file.h"

namespace hpe {
namespace {

std::vector<uint8_t> Payload(size_t n) {
  std::vector<uint8_t> p(n);
  for (size_t i = 0; i < n; ++i) p[i] = static_cast<uint8_t>(i * 7 + 3);
  return p;
}

std::vector<uint8_t> Good() { return tools::MakeBlob(BlobKind::kMlp, 3, Payload(100)); }

void PutU32(std::vector<uint8_t>* b, size_t off, uint32_t v) {
  for (int i = 0; i < 4; ++i) (*b)[off + i] = static_cast<uint8_t>(v >> (8 * i));
}

TEST(Blob, HeaderLayoutIsLittleEndianAsDocumented) {
  const std::vector<uint8_t> b = Good();
  ASSERT_EQ(b.size(), 124u);
  const uint8_t want[] = {'H', 'P', 'E', 'B', 1, 0, 3, 0, 3, 0, 0, 0, 100, 0, 0, 0};
  for (size_t i = 0; i < sizeof want; ++i) EXPECT_EQ(b[i], want[i]) << i;
  const uint32_t crc = Crc32(std::span<const uint8_t>(b.data() + 24, 100));
  EXPECT_EQ(b[16] | (b[17] << 8) | (b[18] << 16) | (static_cast<uint32_t>(b[19]) << 24), crc);
  for (size_t i = 20; i < 24; ++i) EXPECT_EQ(b[i], 0);
}

TEST(Blob, RoundTrip) {
  const std::vector<uint8_t> b = Good();
  BlobView v;
  ASSERT_EQ(ParseBlob(b, BlobKind::kMlp, 3, &v), Status::kOk);
  EXPECT_EQ(v.kind, BlobKind::kMlp);
  EXPECT_EQ(v.payload_version, 3);
  EXPECT_EQ(v.total_bytes, 124u);
  ASSERT_EQ(v.payload.size(), 100u);
  EXPECT_EQ(v.payload.data(), b.data() + 24);
  EXPECT_EQ(std::vector<uint8_t>(v.payload.begin(), v.payload.end()), Payload(100));
  ASSERT_EQ(ParseBlob(b, BlobKind::kAny, kAnyPayloadVersion, &v), Status::kOk);
}

TEST(Blob, EmptyPayloadIsValid) {
  const std::vector<uint8_t> b = tools::MakeBlob(BlobKind::kKalman, 1, {});
  BlobView v;
  ASSERT_EQ(ParseBlob(b, BlobKind::kKalman, 1, &v), Status::kOk);
  EXPECT_TRUE(v.payload.empty());
}

TEST(Blob, RefusesATruncatedBlobAtEveryLength) {
  const std::vector<uint8_t> b = Good();
  for (size_t n = 0; n < b.size(); ++n) {
    BlobView v;
    // A copy of exactly n bytes, so ASan sees any read past the end.
    const std::vector<uint8_t> cut(b.begin(), b.begin() + static_cast<ptrdiff_t>(n));
    EXPECT_EQ(ParseBlob(cut, BlobKind::kMlp, 3, &v), Status::kBlobTruncated) << n;
  }
}

TEST(Blob, RefusesAWrongMagic) {
  std::vector<uint8_t> b = Good();
  b[3] = 'X';
  BlobView v;
  EXPECT_EQ(ParseBlob(b, BlobKind::kMlp, 3, &v), Status::kBlobBadMagic);
}

TEST(Blob, RefusesAWrongContainerOrPayloadVersion) {
  BlobView v;
  std::vector<uint8_t> b = Good();
  b[4] = 2;  // container version 2
  EXPECT_EQ(ParseBlob(b, BlobKind::kMlp, 3, &v), Status::kBlobBadVersion);
  const std::vector<uint8_t> other = tools::MakeBlob(BlobKind::kMlp, 4, Payload(100));
  EXPECT_EQ(ParseBlob(other, BlobKind::kMlp, 3, &v), Status::kBlobBadVersion);
}

TEST(Blob, RefusesAWrongKind) {
  BlobView v;
  EXPECT_EQ(ParseBlob(Good(), BlobKind::kCascade, 3, &v), Status::kBlobBadKind);
}

TEST(Blob, RefusesAWrongCrcForEveryPayloadBitFlip) {
  const std::vector<uint8_t> good = Good();
  for (size_t byte = 24; byte < good.size(); ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      std::vector<uint8_t> b = good;
      b[byte] ^= static_cast<uint8_t>(1u << bit);
      BlobView v;
      ASSERT_EQ(ParseBlob(b, BlobKind::kMlp, 3, &v), Status::kBlobBadCrc) << byte << ":" << bit;
    }
  }
  std::vector<uint8_t> b = good;
  b[16] ^= 1;  // the stored CRC itself
  BlobView v;
  EXPECT_EQ(ParseBlob(b, BlobKind::kMlp, 3, &v), Status::kBlobBadCrc);
}

TEST(Blob, RefusesASizeFieldLargerThanTheBuffer) {
  BlobView v;
  std::vector<uint8_t> b = Good();
  PutU32(&b, 12, 0xFFFFFFF0u);  // far beyond any blob
  EXPECT_EQ(ParseBlob(b, BlobKind::kMlp, 3, &v), Status::kBlobSizeTooLarge);
  PutU32(&b, 12, kBlobMaxPayloadBytes + 1);
  EXPECT_EQ(ParseBlob(b, BlobKind::kMlp, 3, &v), Status::kBlobSizeTooLarge);
  PutU32(&b, 12, 101);  // one byte more than the buffer holds
  EXPECT_EQ(ParseBlob(b, BlobKind::kMlp, 3, &v), Status::kBlobTruncated);
}

TEST(Blob, RefusesNonZeroReservedBytes) {
  BlobView v;
  std::vector<uint8_t> b = Good();
  b[10] = 1;
  EXPECT_EQ(ParseBlob(b, BlobKind::kMlp, 3, &v), Status::kBlobBadReserved);
  b = Good();
  b[23] = 0x80;
  EXPECT_EQ(ParseBlob(b, BlobKind::kMlp, 3, &v), Status::kBlobBadReserved);
}

TEST(Blob, FailureLeavesTheOutputUntouched) {
  BlobView v;
  v.total_bytes = 777;
  std::vector<uint8_t> b = Good();
  b[0] = 0;
  EXPECT_EQ(ParseBlob(b, BlobKind::kMlp, 3, &v), Status::kBlobBadMagic);
  EXPECT_EQ(v.total_bytes, 777u);
  EXPECT_EQ(ParseBlob(b, BlobKind::kMlp, 3, nullptr), Status::kInvalidArgument);
}

TEST(Blob, TrailingBytesAreLeftToTheCaller) {
  std::vector<uint8_t> b = Good();
  const std::vector<uint8_t> second = tools::MakeBlob(BlobKind::kKalman, 1, Payload(8));
  b.insert(b.end(), second.begin(), second.end());
  BlobView v1, v2;
  ASSERT_EQ(ParseBlob(b, BlobKind::kMlp, 3, &v1), Status::kOk);
  ASSERT_EQ(ParseBlob(std::span<const uint8_t>(b).subspan(v1.total_bytes), BlobKind::kKalman, 1, &v2), Status::kOk);
  EXPECT_EQ(v2.payload.size(), 8u);
}

// A file that should hold one blob refuses bytes after it (the kinds'
// parsers use ParseWholeBlob); ParseBlob leaves them to the caller (bundles).
TEST(Blob, AWholeBlobHasNoTrailingBytes) {
  std::vector<uint8_t> b = Good();
  BlobView v;
  ASSERT_EQ(ParseWholeBlob(b, BlobKind::kMlp, 3, &v), Status::kOk);
  b.push_back(0);
  EXPECT_EQ(ParseBlob(b, BlobKind::kMlp, 3, &v), Status::kOk);
  EXPECT_EQ(v.total_bytes, b.size() - 1);
  EXPECT_EQ(ParseWholeBlob(b, BlobKind::kMlp, 3, &v), Status::kBlobTrailingBytes);
  b[30] ^= 1;  // the container's own checks come first
  EXPECT_EQ(ParseWholeBlob(b, BlobKind::kMlp, 3, &v), Status::kBlobBadCrc);
  EXPECT_STREQ(StatusName(Status::kBlobTrailingBytes), "blob_trailing_bytes");
}

TEST(Blob, WriterRefusesBadArguments) {
  uint8_t header[24];
  const uint8_t p[1] = {0};
  EXPECT_EQ(WriteBlobHeader(BlobKind::kAny, 1, p, header), Status::kInvalidArgument);
  EXPECT_EQ(WriteBlobHeader(BlobKind::kMlp, 0, p, header), Status::kInvalidArgument);
  EXPECT_EQ(WriteBlobHeader(BlobKind::kMlp, 1, p, std::span<uint8_t>(header, 23)), Status::kInvalidArgument);
}

TEST(Blob, ParsingDoesNotTouchTheHeap) {
  const std::vector<uint8_t> b = Good();
  BlobView v;
  const int64_t n = test::CountAllocations([&] { ASSERT_EQ(ParseBlob(b, BlobKind::kMlp, 3, &v), Status::kOk); });
  EXPECT_EQ(n, 0);
}

TEST(Blob, StatusNamesAreDistinct) {
  EXPECT_STREQ(StatusName(Status::kBlobTruncated), "blob_truncated");
  EXPECT_STREQ(StatusName(Status::kBlobBadMagic), "blob_bad_magic");
  EXPECT_STREQ(StatusName(Status::kBlobBadVersion), "blob_bad_version");
  EXPECT_STREQ(StatusName(Status::kBlobBadCrc), "blob_bad_crc");
  EXPECT_STREQ(StatusName(Status::kBlobSizeTooLarge), "blob_size_too_large");
}

}  // namespace
}  // namespace hpe
