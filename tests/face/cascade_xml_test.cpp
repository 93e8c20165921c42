// hpe cascade's XML reader and converter (tools/cascade): both layouts, and
// clear refusals of malformed input.
#include <gtest/gtest.h>

#include <fstream>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "engine/core/crc32.h"
#include "engine/face/cascade.h"
#include "tests/face/synthetic_cascade.h"
#include "tools/lib/cascade/haar_cascade.h"
#include "tools/lib/cascade/xml_reader.h"

namespace hpe::tools {
namespace {

face::Cascade g_cascade;

std::string Error(const std::string& xml_text) {
  std::vector<uint8_t> blob;
  std::string err;
  EXPECT_FALSE(CascadeXmlToBlob(xml_text, &blob, &err)) << "accepted: " << xml_text.substr(0, 80);
  EXPECT_FALSE(err.empty());
  return err;
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

bool ReadText(const std::string& path, std::string* out) {
  std::ifstream f(path);
  if (!f) return false;
  std::stringstream ss;
  ss << f.rdbuf();
  *out = ss.str();
  return true;
}

TEST(CascadeXml, ReaderBasics) {
  if (!xml::Available()) GTEST_SKIP() << "this build reads no XML (no pugixml)";
  std::string err;
  auto root = xml::Parse("<?xml version='1.0'?><!-- c --><a x=\"1\"> t&amp;<b/><c>2</c><![CDATA[<z>]]></a>", &err);
  ASSERT_TRUE(root) << err;
  EXPECT_EQ(root->name, "a");
  ASSERT_EQ(root->attributes.size(), 1u);
  EXPECT_EQ(root->attributes[0].second, "1");
  EXPECT_EQ(root->TrimmedText(), "t&<z>");
  ASSERT_EQ(root->children.size(), 2u);
  EXPECT_EQ(root->Child("c")->TrimmedText(), "2");
}

TEST(CascadeXml, ReaderRefusesMalformedWithLine) {
  if (!xml::Available()) GTEST_SKIP() << "this build reads no XML (no pugixml)";
  const struct {
    std::string text;
    const char* message;
  } cases[] = {
      {"<a>\n<b>\n</a>", "line 3: Start-end tags mismatch"},
      {"<a>\n<b>", "line 2: Start-end tags mismatch"},
      {"<a x=1></a>", "line 1: Error parsing element attribute"},
      {"<a></a>\n<b></b>", "line 2: more than one root element"},
      {"", "No document element found"},
      {"\n\n<a><!-- never closed </a>", "line 3: Error parsing comment"},
      {"<a x='1'\n x='2'/>", "line 1: duplicate attribute 'x' in <a>"},
      {"text<a/>", "line 1: text outside the root element"},
      {"<a/>\ntext", "line 2: text outside the root element"},
      {"<a", "line 1: Error parsing start element tag"},
      {std::string("<a>x\0y</a>", 10), "NUL byte"},
  };
  for (const auto& c : cases) {
    std::string err;
    EXPECT_FALSE(xml::Parse(c.text, &err)) << c.text;
    EXPECT_NE(err.find(c.message), std::string::npos) << c.text << " -> " << err;
  }
  std::string deep;
  for (int i = 0; i < 100; ++i) deep += "<a>\n";
  for (int i = 0; i < 100; ++i) deep += "</a>";
  std::string err;
  EXPECT_FALSE(xml::Parse(deep, &err));
  EXPECT_NE(err.find("line 65: elements nested deeper than 64"), std::string::npos) << err;
  // Unknown entities stay text (pugixml expands only the predefined and numeric ones, never a
  // DTD's), so the cascade reader refuses them as numbers.
  auto root = xml::Parse("<!DOCTYPE a [<!ENTITY e 'x'>]><a>&bogus;&e;&#65;</a>", &err);
  ASSERT_TRUE(root) << err;
  EXPECT_EQ(root->TrimmedText(), "&bogus;&e;A");
}

TEST(CascadeXml, OldAndNewLayoutGiveTheSameBlob) {
  if (!xml::Available()) GTEST_SKIP() << "this build reads no XML (no pugixml)";
  std::vector<uint8_t> a, b;
  std::string err;
  ASSERT_TRUE(CascadeXmlToBlob(test::SyntheticCascadeNewXml(), &a, &err)) << err;
  ASSERT_TRUE(CascadeXmlToBlob(test::SyntheticCascadeOldXml(), &b, &err)) << err;
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, test::SyntheticCascadeBlob());  // the model the tests without XML use
  for (const char* t : {"2.2500003", "2.2499997", "1.0"}) {
    ASSERT_TRUE(CascadeXmlToBlob(test::SyntheticCascadeNewXml(t), &b, &err)) << err;
    EXPECT_EQ(b, test::SyntheticCascadeBlob(t)) << t;
  }
  ASSERT_EQ(face::LoadCascadeBlob(a, &g_cascade), Status::kOk);
  EXPECT_EQ(g_cascade.window_width, 6);
  EXPECT_EQ(g_cascade.stage_count, 2);
  EXPECT_EQ(g_cascade.tree_count, 2);
  EXPECT_EQ(g_cascade.node_count, 3);
  EXPECT_EQ(g_cascade.leaf_count, 5);
  EXPECT_FALSE(g_cascade.stumps_only);
}

TEST(CascadeXml, FixedPointValues) {
  if (!xml::Available()) GTEST_SKIP() << "this build reads no XML (no pugixml)";
  HaarModel m;
  std::string err;
  ASSERT_TRUE(ParseHaarCascadeXml(test::SyntheticCascadeNewXml(), &m, &err)) << err;
  EXPECT_EQ(m.layout, "new");
  std::vector<uint8_t> payload;
  CascadeConversion info;
  ASSERT_TRUE(ConvertHaarCascade(m, &payload, &info, &err)) << err;
  // Largest node threshold 3.0 -> Q29 (3 * 2^30 does not fit int32);
  // stage sums 1.0 -> leaves in Q30 minus the margin.
  EXPECT_EQ(info.node_frac_bits, 29);
  ASSERT_EQ(face::ParseCascadePayload(payload, &g_cascade), Status::kOk);
  EXPECT_EQ(g_cascade.nodes[0].threshold, 9 << 27);  // 2.25 * 2^29
  EXPECT_EQ(g_cascade.nodes[2].threshold, 3 << 29);
  const int ql = g_cascade.leaf_frac_bits;
  EXPECT_EQ(g_cascade.leaves[0], -(1 << ql));
  EXPECT_EQ(g_cascade.leaves[1], 1 << ql);
  // Stage threshold 0 - 1e-5 (OpenCV's THRESHOLD_EPS), rounded in Q ql.
  EXPECT_LT(g_cascade.stages[0].threshold, 0);
  EXPECT_NEAR(g_cascade.stages[0].threshold, -1e-5 * (1 << ql), 1.0);
  EXPECT_EQ(g_cascade.features[0].rect_count, 2);
  EXPECT_EQ(g_cascade.features[0].rects[0].weight, -1);
  EXPECT_EQ(g_cascade.features[0].rects[1].weight, 2);
  EXPECT_EQ(g_cascade.features[0].rects[1].x, 3);
}

TEST(CascadeXml, RefusesUnsupportedAndMalformedCascades) {
  if (!xml::Available()) GTEST_SKIP() << "this build reads no XML (no pugixml)";
  const std::string good = test::SyntheticCascadeNewXml();
  EXPECT_NE(Error(Replace(good, "<featureType>HAAR", "<featureType>LBP")).find("featureType LBP is not supported"),
            std::string::npos);
  EXPECT_NE(Error(Replace(good, "<stageType>BOOST", "<stageType>OTHER")).find("stageType must be BOOST"),
            std::string::npos);
  EXPECT_NE(Error(Replace(good, "<tilted>0", "<tilted>1")).find("tilted (45 degree)"), std::string::npos);
  EXPECT_NE(Error(Replace(good, "<leafValues>-1. 1.", "<leafValues>-1.")).find("need 2 leaf values"),
            std::string::npos);
  EXPECT_NE(Error(Replace(good, "0 -1 0 2.25", "0 -1 0 two")).find("'two' is not a number"), std::string::npos);
  EXPECT_NE(Error(Replace(good, "0 -1 0 2.25", "0 -1 7 2.25")).find("feature 7 of 3"), std::string::npos);
  EXPECT_NE(Error(Replace(good, "1 0 1 0.1", "2 0 1 0.1")).find("out of range"), std::string::npos);
  EXPECT_NE(Error(Replace(good, "<_>3 0 3 6 2.</_></rects></_>", "<_>3 0 4 6 2.</_></rects></_>"))
                .find("outside the 6x6 window"),
            std::string::npos);
  EXPECT_NE(Error(Replace(good, "3 0 3 6 2.", "3 0 3 6 0.37")).find("not small integer multiples"),
            std::string::npos);
  EXPECT_NE(Error(Replace(good, "<width>6", "<width>70")).find("outside 3x3..64x64"), std::string::npos);
  EXPECT_NE(Error(Replace(good, "<maxWeakCount>1</maxWeakCount>\n      <stageThreshold>0.",
                          "<maxWeakCount>2</maxWeakCount>\n      <stageThreshold>0."))
                .find("maxWeakCount 2 but 1"),
            std::string::npos);
  // Counts beyond any integer (the fuzzer's find: converting them for the message was undefined).
  EXPECT_NE(Error(Replace(good, "<maxWeakCount>1</maxWeakCount>\n      <stageThreshold>0.",
                          "<maxWeakCount>6e111</maxWeakCount>\n      <stageThreshold>0."))
                .find("maxWeakCount 6e+111 but 1"),
            std::string::npos);
  EXPECT_NE(Error(Replace(good, "<stageNum>2</stageNum>", "<stageNum>-1e300</stageNum>"))
                .find("stageNum -1e+300 but 2"),
            std::string::npos);
  EXPECT_NE(Error(Replace(good, "<stageNum>2</stageNum>", "<stageNum>2.5</stageNum>")).find("stageNum 2.5 but 2"),
            std::string::npos);
  EXPECT_NE(Error(Replace(good, "</stages>", "")).find("Start-end tags mismatch"), std::string::npos);
  EXPECT_NE(Error(Replace(good, "<stageNum>2</stageNum>", "<stageNum>3</stageNum>")).find("stageNum 3 but 2 stages"),
            std::string::npos);
  EXPECT_NE(Error(Replace(good, "0 -1 0 2.25", "0 -1 0 &bogus;")).find("'&bogus;' is not a number"),
            std::string::npos);
  EXPECT_NE(Error("<root/>").find("not <opencv_storage>"), std::string::npos);
  EXPECT_NE(Error("<opencv_storage><x/></opencv_storage>").find("neither a new-layout"), std::string::npos);
  const std::string old = test::SyntheticCascadeOldXml();
  EXPECT_NE(Error(Replace(old, "<left_node>1</left_node>", "<left_node>0</left_node>")).find("later node"),
            std::string::npos);
  EXPECT_NE(Error(Replace(old, "<left_val>-1.</left_val>", "")).find("needs <left_val> or <left_node>"),
            std::string::npos);
  EXPECT_NE(Error(Replace(old, "<size>6 6</size>", "<size>6</size>")).find("size must be"), std::string::npos);
}

TEST(CascadeXml, ScalesFractionalWeights) {
  if (!xml::Available()) GTEST_SKIP() << "this build reads no XML (no pugixml)";
  // Weights -0.5 / 1: feature scaled by 2, node threshold scaled by 2.
  const std::string xml_text = Replace(Replace(test::SyntheticCascadeNewXml(), "<_>0 0 6 6 -1.</_><_>3 0 3 6 2.</_>",
                                               "<_>0 0 6 6 -0.5</_><_>3 0 3 6 1.</_>"),
                                       "0 -1 0 2.25", "0 -1 0 1.125");
  std::vector<uint8_t> blob;
  std::string err;
  CascadeConversion info;
  ASSERT_TRUE(CascadeXmlToBlob(xml_text, &blob, &err, &info)) << err;
  EXPECT_EQ(info.max_weight_multiplier, 2);
  ASSERT_EQ(face::LoadCascadeBlob(blob, &g_cascade), Status::kOk);
  EXPECT_EQ(g_cascade.features[0].rects[0].weight, -1);
  EXPECT_EQ(g_cascade.features[0].rects[1].weight, 2);
  EXPECT_EQ(g_cascade.nodes[0].threshold, 9 << 27);  // 1.125 * 2 in Q29
}

TEST(CascadeXml, OpenCvFrontalFaceCascadesConvert) {
  if (!xml::Available()) GTEST_SKIP() << "this build reads no XML (no pugixml)";
  for (const char* name : {"haarcascade_frontalface_default.xml", "haarcascade_frontalface_alt2.xml",
                           "haarcascade_licence_plate_rus_16stages.xml"}) {
    std::string text;
    if (!ReadText(OpenCvCascadePath(name), &text)) {
      GTEST_SKIP() << OpenCvCascadePath(name) << " absent (Debian package opencv-data): skipped";
    }
    HaarModel m;
    std::string err;
    ASSERT_TRUE(ParseHaarCascadeXml(text, &m, &err)) << name << ": " << err;
    std::vector<uint8_t> blob;
    ASSERT_TRUE(CascadeXmlToBlob(text, &blob, &err)) << name << ": " << err;
    ASSERT_EQ(face::LoadCascadeBlob(blob, &g_cascade), Status::kOk) << name;
    if (std::string(name) == "haarcascade_frontalface_default.xml") {
      EXPECT_EQ(m.layout, "new");
      EXPECT_EQ(g_cascade.window_width, 24);
      EXPECT_EQ(g_cascade.stage_count, 25);
      EXPECT_EQ(g_cascade.tree_count, 2913);
      EXPECT_TRUE(g_cascade.stumps_only);
    } else if (std::string(name) == "haarcascade_frontalface_alt2.xml") {
      EXPECT_EQ(m.layout, "new");  // Debian ships it in the new layout
      EXPECT_EQ(g_cascade.window_width, 20);
      EXPECT_EQ(g_cascade.stage_count, 20);
      EXPECT_EQ(g_cascade.node_count, 2094);
      EXPECT_FALSE(g_cascade.stumps_only);
    } else {
      EXPECT_EQ(m.layout, "old");
      EXPECT_EQ(g_cascade.window_width, 64);
      EXPECT_EQ(g_cascade.window_height, 16);
    }
  }
}

// The blobs of Debian's OpenCV cascades (opencv-data 4.6), as the project's own XML reader made
// them before pugixml replaced it (hpe cascade at 7d4d50c; size and CRC-32 of the whole blob): the
// reader changed, the bytes must not. The cascades the engine cannot run stay refused, for the
// same reason.
TEST(CascadeXml, OpenCvCascadeBlobsKeepTheirBytes) {
  if (!xml::Available()) GTEST_SKIP() << "this build reads no XML (no pugixml)";
  const struct {
    const char* name;
    size_t size;
    uint32_t crc;
  } blobs[] = {
      {"haarcascade_eye.xml", 37550, 0x6e2ce96eu},
      {"haarcascade_frontalcatface.xml", 41329, 0xd3071787u},
      {"haarcascade_frontalface_alt.xml", 74949, 0xd8678ea0u},
      {"haarcascade_frontalface_alt2.xml", 68263, 0x5e9e5861u},
      {"haarcascade_frontalface_default.xml", 102203, 0x031fc92au},
      {"haarcascade_licence_plate_rus_16stages.xml", 3361, 0x37e8dbb8u},
      {"haarcascade_profileface.xml", 91571, 0xf4f980c6u},
  };
  int converted = 0;
  for (const auto& b : blobs) {
    std::string text;
    if (!ReadText(OpenCvCascadePath(b.name), &text)) continue;
    std::vector<uint8_t> blob;
    std::string err;
    ASSERT_TRUE(CascadeXmlToBlob(text, &blob, &err)) << b.name << ": " << err;
    EXPECT_EQ(blob.size(), b.size) << b.name;
    EXPECT_EQ(Crc32(std::span<const uint8_t>(blob)), b.crc) << b.name;
    ++converted;
  }
  const struct {
    const char* name;
    const char* why;
  } refused[] = {
      {"haarcascade_eye_tree_eyeglasses.xml", "feature 0 uses tilted (45 degree) rectangles"},
      {"haarcascade_frontalcatface_extended.xml", "feature 94 uses tilted (45 degree) rectangles"},
      {"haarcascade_frontalface_alt_tree.xml", "more than 8192 features"},
      {"haarcascade_fullbody.xml", "feature 27 uses tilted (45 degree) rectangles"},
      {"haarcascade_smile.xml", "feature 4 uses tilted (45 degree) rectangles"},
  };
  for (const auto& r : refused) {
    std::string text;
    if (!ReadText(OpenCvCascadePath(r.name), &text)) continue;
    EXPECT_NE(Error(text).find(r.why), std::string::npos) << r.name;
  }
  if (converted == 0) GTEST_SKIP() << "no OpenCV cascades at " << OpenCvCascadePath("") << " (Debian package opencv-data)";
}

}  // namespace
}  // namespace hpe::tools
