// The engine's cascade blob parser (engine/face/cascade.h): round trip and
// every refusal.
#include <gtest/gtest.h>

#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "engine/core/blob.h"
#include "engine/face/cascade.h"
#include "tests/face/synthetic_cascade.h"
#include "tools/common/blob_file.h"
#include "tools/lib/cascade/haar_cascade.h"

namespace hpe::face {
namespace {

Cascade g_cascade;

std::vector<uint8_t> SyntheticPayload() {
  const std::vector<uint8_t> blob = test::SyntheticCascadeBlob();
  EXPECT_FALSE(blob.empty());
  return blob.size() < kBlobHeaderBytes ? blob : std::vector<uint8_t>(blob.begin() + kBlobHeaderBytes, blob.end());
}

// Section offsets of the synthetic payload (2 stages, 2 trees, 3 nodes, 5 leaves, 3 features).
constexpr size_t kStages = kCascadeHeaderBytes;
constexpr size_t kTrees = kStages + 2 * kCascadeStageBytes;
constexpr size_t kNodes = kTrees + 2 * kCascadeTreeBytes;
constexpr size_t kLeaves = kNodes + 3 * kCascadeNodeBytes;
constexpr size_t kFeatures = kLeaves + 5 * kCascadeLeafBytes;

void Put16(std::vector<uint8_t>* p, size_t at, uint16_t v) {
  (*p)[at] = static_cast<uint8_t>(v);
  (*p)[at + 1] = static_cast<uint8_t>(v >> 8);
}
void Put32(std::vector<uint8_t>* p, size_t at, uint32_t v) {
  Put16(p, at, static_cast<uint16_t>(v));
  Put16(p, at + 2, static_cast<uint16_t>(v >> 16));
}

TEST(CascadeBlob, RoundTripSynthetic) {
  const std::vector<uint8_t> p = SyntheticPayload();
  ASSERT_EQ(p.size(), CascadePayloadBytes(2, 2, 3, 3));
  ASSERT_EQ(ParseCascadePayload(p, &g_cascade), Status::kOk);
  EXPECT_EQ(g_cascade.stages[1].first_tree, 1);
  EXPECT_EQ(g_cascade.trees[1].first_node, 1);
  EXPECT_EQ(g_cascade.trees[1].first_leaf, 2);
  EXPECT_EQ(g_cascade.trees[1].node_count, 2);
  EXPECT_EQ(g_cascade.nodes[1].left, 1);
  EXPECT_EQ(g_cascade.nodes[1].right, 0);
  EXPECT_EQ(g_cascade.nodes[2].feature, 2);
  // Through the container, with the C++ emitter too.
  const std::vector<uint8_t> blob = tools::MakeBlob(BlobKind::kCascade, kCascadePayloadVersion, p);
  ASSERT_EQ(LoadCascadeBlob(blob, &g_cascade), Status::kOk);
  const std::string cpp = tools::BlobToCpp(blob, "kTestCascade", "synthetic");
  EXPECT_NE(cpp.find("kTestCascade"), std::string::npos);
}

TEST(CascadeBlob, ContainerRefusals) {
  const std::vector<uint8_t> p = SyntheticPayload();
  std::vector<uint8_t> blob = tools::MakeBlob(BlobKind::kCascade, kCascadePayloadVersion, p);
  EXPECT_EQ(LoadCascadeBlob(tools::MakeBlob(BlobKind::kMlp, kCascadePayloadVersion, p), &g_cascade),
            Status::kBlobBadKind);
  EXPECT_EQ(LoadCascadeBlob(tools::MakeBlob(BlobKind::kCascade, 2, p), &g_cascade), Status::kBlobBadVersion);
  blob[kBlobHeaderBytes + 30] ^= 1;
  EXPECT_EQ(LoadCascadeBlob(blob, &g_cascade), Status::kBlobBadCrc);
  blob.resize(10);
  EXPECT_EQ(LoadCascadeBlob(blob, &g_cascade), Status::kBlobTruncated);
  EXPECT_EQ(LoadCascadeBlob(blob, nullptr), Status::kInvalidArgument);
  EXPECT_EQ(ParseCascadePayload(p, nullptr), Status::kInvalidArgument);
}

TEST(CascadeBlob, EveryRefusal) {
  const std::vector<uint8_t> good = SyntheticPayload();
  struct Case {
    const char* what;
    std::function<void(std::vector<uint8_t>*)> mutate;
    Status expect;
  };
  const Case cases[] = {
      {"window 2 wide", [](auto* p) { Put16(p, 0, 2); }, Status::kMalformed},
      {"window 65 high", [](auto* p) { Put16(p, 2, 65); }, Status::kCapacityExceeded},
      {"no stages", [](auto* p) { Put16(p, 4, 0); }, Status::kMalformed},
      {"65 stages", [](auto* p) { Put16(p, 4, 65); }, Status::kCapacityExceeded},
      {"no features", [](auto* p) { Put16(p, 6, 0); }, Status::kMalformed},
      {"too many features", [](auto* p) { Put16(p, 6, kMaxCascadeFeatures + 1); }, Status::kCapacityExceeded},
      {"too many trees", [](auto* p) { Put32(p, 8, kMaxCascadeTrees + 1); }, Status::kCapacityExceeded},
      {"too many nodes", [](auto* p) { Put32(p, 12, kMaxCascadeNodes + 1); }, Status::kCapacityExceeded},
      {"leaf count", [](auto* p) { Put32(p, 16, 6); }, Status::kMalformed},
      {"node bits 31", [](auto* p) { (*p)[20] = 31; }, Status::kMalformed},
      {"leaf bits 31", [](auto* p) { (*p)[21] = 31; }, Status::kMalformed},
      {"reserved", [](auto* p) { (*p)[22] = 1; }, Status::kMalformed},
      {"trailing byte", [](auto* p) { p->push_back(0); }, Status::kMalformed},
      {"missing byte", [](auto* p) { p->pop_back(); }, Status::kMalformed},
      {"truncated header", [](auto* p) { p->resize(10); }, Status::kMalformed},
      {"stage tree count 0", [](auto* p) { Put16(p, kStages, 0); }, Status::kMalformed},
      {"stage tree counts exceed trees", [](auto* p) { Put16(p, kStages, 2); }, Status::kMalformed},
      {"stage reserved", [](auto* p) { Put16(p, kStages + 2, 1); }, Status::kMalformed},
      {"stage threshold too large", [](auto* p) { Put32(p, kStages + 4, (1u << 30) + 1); }, Status::kMalformed},
      {"tree of 0 nodes", [](auto* p) { (*p)[kTrees] = 0; }, Status::kMalformed},
      {"tree of 65 nodes", [](auto* p) { (*p)[kTrees + 1] = 65; }, Status::kMalformed},
      {"tree node counts differ", [](auto* p) { (*p)[kTrees + 1] = 1; }, Status::kMalformed},
      {"feature index", [](auto* p) { Put16(p, kNodes, 3); }, Status::kMalformed},
      {"child points back", [](auto* p) { Put16(p, kNodes + 2 * kCascadeNodeBytes + 2, 1); }, Status::kMalformed},
      {"child past the tree", [](auto* p) { Put16(p, kNodes + kCascadeNodeBytes + 2, 2); }, Status::kMalformed},
      {"leaf past the tree", [](auto* p) { Put16(p, kNodes + 4, static_cast<uint16_t>(-2)); }, Status::kMalformed},
      {"leaf sum overflow", [](auto* p) { Put32(p, kLeaves, 0x7fffffffu); }, Status::kMalformed},
      {"rect count 0", [](auto* p) { (*p)[kFeatures] = 0; }, Status::kMalformed},
      {"rect count 4", [](auto* p) { (*p)[kFeatures] = 4; }, Status::kMalformed},
      {"rect outside window", [](auto* p) { (*p)[kFeatures + 1 + 5] = 4; }, Status::kMalformed},
      {"rect of zero width", [](auto* p) { (*p)[kFeatures + 1 + 2] = 0; }, Status::kMalformed},
      {"zero weight", [](auto* p) { (*p)[kFeatures + 1 + 4] = 0; }, Status::kMalformed},
      {"unused rect not zero", [](auto* p) { (*p)[kFeatures + 1 + 10] = 1; }, Status::kMalformed},
      {"feature overflow bound", [](auto* p) { (*p)[kFeatures + 1 + 4] = 0x80; (*p)[20] = 30; }, Status::kMalformed},
  };
  ASSERT_EQ(ParseCascadePayload(good, &g_cascade), Status::kOk);
  for (const Case& c : cases) {
    std::vector<uint8_t> p = good;
    c.mutate(&p);
    Refusal why;
    EXPECT_EQ(ParseCascadePayload(p, &g_cascade, &why), c.expect) << c.what;
    EXPECT_NE(why.field, nullptr) << c.what << ": the refusal names no field";
  }
  std::vector<uint8_t> p = good;
  Put16(&p, 4, 65);
  Refusal why;
  ASSERT_EQ(ParseCascadePayload(p, &g_cascade, &why), Status::kCapacityExceeded);
  EXPECT_STREQ(why.field, "stage_count");
  EXPECT_EQ(why.value, 65);
  EXPECT_EQ(why.max, kMaxCascadeStages);
}

TEST(CascadeBlob, RealCascadeRoundTrip) {
  std::vector<uint8_t> blob;
  std::string err;
  const std::string path = tools::DefaultFrontalFaceCascadePath();
  if (!tools::LoadCascadeFileAsBlob(path, &blob, &err)) GTEST_SKIP() << err << ": skipped";
  ASSERT_EQ(LoadCascadeBlob(blob, &g_cascade), Status::kOk);
  EXPECT_EQ(blob.size(), kBlobHeaderBytes + CascadePayloadBytes(25, 2913, 2913, 2913));
  // Blob files load as they are.
  const std::string tmp = ::testing::TempDir() + "/default_cascade.blob";
  ASSERT_TRUE(tools::WriteBlobFile(tmp, BlobKind::kCascade, kCascadePayloadVersion,
                                   std::vector<uint8_t>(blob.begin() + kBlobHeaderBytes, blob.end()), &err));
  std::vector<uint8_t> again;
  ASSERT_TRUE(tools::LoadCascadeFileAsBlob(tmp, &again, &err)) << err;
  EXPECT_EQ(again, blob);
}

}  // namespace
}  // namespace hpe::face
