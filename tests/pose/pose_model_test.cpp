// The pose model blob: exporter -> parser round trip, determinism, every
// refusal, the estimator, the description, the fuzz corpus, and golden
// patterns / outputs shared by every architecture (checked against the float
// network as the independent oracle).
#include "engine/pose/pose_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "engine/core/blob.h"
#include "engine/core/crc32.h"
#include "engine/core/prng.h"
#include "tests/pose/pose_model_seeds.h"
#include "tests/support/golden.h"
#include "tests/support/heap_guard.h"
#include "tools/common/blob_file.h"
#include "tools/common/float_mlp.h"
#include "tools/common/pose_model.h"

namespace hpe::pose {
namespace {

tools::PoseModelSpec Spec(PatternVariant v, int hidden, uint8_t mask) {
  tools::PoseModelSpec spec;
  spec.variant = v;
  spec.pattern.box_trim_per_mille = 10;
  spec.pattern.depth_span_mm = 180;
  spec.pattern.fill_holes = v != PatternVariant::kDepth;
  for (int a = 0; a < kPoseAngles; ++a) {
    if ((mask & (1u << a)) == 0) continue;
    spec.networks[a] = test::TinyFloatMlp(PatternInputs(v), hidden, 40 + static_cast<uint64_t>(a));
  }
  spec.noise[0] = {12.5, 20.25, 30};
  spec.noise[1] = {3.0, 7.5, 31};
  spec.noise[2] = {1.0, 2.0, 32};
  spec.provenance = "hpe train sets/robot -o m.blob --hidden 8 --seed 1; rendered robot set seed 1; 2026-12-16";
  return spec;
}

std::vector<uint8_t> Blob(const tools::PoseModelSpec& spec) {
  std::vector<uint8_t> blob;
  std::string err;
  EXPECT_TRUE(tools::MakePoseModelBlob(spec, &blob, &err)) << err;
  return blob;
}

std::vector<uint8_t> Payload(const std::vector<uint8_t>& blob) {
  return std::vector<uint8_t>(blob.begin() + kBlobHeaderBytes, blob.end());
}

std::vector<uint8_t> Wrap(const std::vector<uint8_t>& payload) {
  return tools::MakeBlob(BlobKind::kMlp, kPoseModelPayloadVersion, payload);
}

// Parses; a refusal of the payload (not of the container) must name its field.
Status ParseOf(const std::vector<uint8_t>& blob, Refusal* out = nullptr) {
  PoseModel m;
  Refusal why;
  const Status st = m.Parse(blob, &why);
  const bool container = st == Status::kBlobBadKind || st == Status::kBlobBadVersion || st == Status::kBlobBadCrc ||
                         st == Status::kBlobTruncated || st == Status::kBlobBadMagic || st == Status::kBlobTrailingBytes ||
                         st == Status::kBlobSizeTooLarge || st == Status::kBlobBadReserved;
  if (st != Status::kOk && !container) EXPECT_NE(why.field, nullptr) << StatusName(st) << ": no field named";
  if (out != nullptr) *out = why;
  return st;
}

TEST(PoseModelBlob, RoundTrip) {
  const tools::PoseModelSpec spec = Spec(PatternVariant::kGrayDepth, 8, 3);
  const std::vector<uint8_t> blob = Blob(spec);
  EXPECT_EQ(blob.size(), kBlobHeaderBytes + 20 + 2 * (32 + 11 * 8 + 8 * 1536) + spec.provenance.size());
  PoseModel m;
  int64_t allocs = 0;
  {
    hpe::test::HeapGuard g;
    ASSERT_EQ(m.Parse(blob), Status::kOk);
    allocs = g.allocations();
  }
  EXPECT_EQ(allocs, 0);
  EXPECT_TRUE(m.parsed());
  EXPECT_EQ(m.variant(), PatternVariant::kGrayDepth);
  EXPECT_EQ(m.inputs(), 1536);
  EXPECT_EQ(m.pattern_params().box_trim_per_mille, 10);
  EXPECT_EQ(m.pattern_params().depth_span_mm, 180);
  EXPECT_EQ(m.pattern_params().depth_trim_per_mille, 20);
  EXPECT_TRUE(m.pattern_params().fill_holes);
  EXPECT_TRUE(m.has(PoseAngle::kPan));
  EXPECT_TRUE(m.has(PoseAngle::kTilt));
  EXPECT_FALSE(m.has(PoseAngle::kRoll));
  EXPECT_EQ(m.noise(PoseAngle::kPan).q_q8, 3200u);  // 12.5 * 256
  EXPECT_EQ(m.noise(PoseAngle::kPan).r_q8, 5184u);  // 20.25 * 256
  EXPECT_EQ(m.noise(PoseAngle::kPan).reset_after_frames, 30u);
  EXPECT_EQ(m.noise(PoseAngle::kTilt).q_q8, 768u);
  EXPECT_EQ(m.noise(PoseAngle::kTilt).r_q8, 1920u);
  EXPECT_EQ(std::string(m.provenance().begin(), m.provenance().end()), spec.provenance);
  for (int a = 0; a < 2; ++a) {
    tools::OwnedQuantisedMlp q;
    std::string err;
    ASSERT_TRUE(tools::QuantiseMlp(*spec.networks[a], {}, &q, &err));
    const QuantisedMlp& n = m.network(static_cast<PoseAngle>(a));
    EXPECT_EQ(n.inputs, 1536);
    EXPECT_EQ(n.hidden, 8);
    EXPECT_EQ(n.angle_at_0_q8, -23040);
    EXPECT_EQ(n.angle_at_1_q8, 23040);
    EXPECT_EQ(n.b2, q.net.b2);
    EXPECT_EQ(n.m2, q.net.m2);
    EXPECT_EQ(n.s2, q.net.s2);
    for (int j = 0; j < 8; ++j) {
      EXPECT_EQ(n.b1[j], q.net.b1[j]);
      EXPECT_EQ(n.m1[j], q.net.m1[j]);
      EXPECT_EQ(n.s1[j], q.net.s1[j]);
      EXPECT_EQ(n.w2[j], q.net.w2[j]);
    }
    // w1 is a view into the blob, not a copy.
    const uint8_t* p = reinterpret_cast<const uint8_t*>(n.w1);
    EXPECT_GE(p, blob.data());
    EXPECT_LE(p + 8 * 1536, blob.data() + blob.size());
    EXPECT_EQ(std::memcmp(n.w1, q.w1.data(), q.w1.size()), 0);
  }
}

TEST(PoseModelBlob, SameInputSameBytes) {
  const tools::PoseModelSpec spec = Spec(PatternVariant::kGray, 5, 7);
  EXPECT_EQ(Blob(spec), Blob(spec));
  tools::PoseModelSpec other = spec;
  other.provenance += ".";
  EXPECT_NE(Blob(spec), Blob(other));
}

TEST(PoseModelBlob, ExporterRefusesBadSpecs) {
  std::vector<uint8_t> blob;
  std::string err;
  tools::PoseModelSpec spec = Spec(PatternVariant::kGray, 3, 0);
  EXPECT_FALSE(tools::MakePoseModelBlob(spec, &blob, &err));  // no network
  spec = Spec(PatternVariant::kGray, 3, 1);
  spec.variant = PatternVariant::kGrayDepth;  // 768-input net for a 1536 pattern
  EXPECT_FALSE(tools::MakePoseModelBlob(spec, &blob, &err));
  spec = Spec(PatternVariant::kGray, 3, 1);
  spec.provenance = std::string(2049, 'x');
  EXPECT_FALSE(tools::MakePoseModelBlob(spec, &blob, &err));
  spec.provenance = std::string("a\0b", 3);
  EXPECT_FALSE(tools::MakePoseModelBlob(spec, &blob, &err));
  spec = Spec(PatternVariant::kGray, 3, 1);
  spec.noise[0].r_deg2 = -1;
  EXPECT_FALSE(tools::MakePoseModelBlob(spec, &blob, &err));
  spec = Spec(PatternVariant::kGray, 3, 1);
  spec.networks[0]->w1[5] = NAN;
  EXPECT_FALSE(tools::MakePoseModelBlob(spec, &blob, &err));
  spec = Spec(PatternVariant::kGray, 129, 1);
  EXPECT_FALSE(tools::MakePoseModelBlob(spec, &blob, &err));
  spec = Spec(PatternVariant::kGray, 3, 1);
  spec.pattern.min_samples = 0;
  EXPECT_FALSE(tools::MakePoseModelBlob(spec, &blob, &err));
}

TEST(PoseModelBlob, ParserRefusesEveryBadField) {
  const int h = 3;
  const std::vector<uint8_t> good = Payload(Blob(Spec(PatternVariant::kGray, h, 1)));
  ASSERT_EQ(ParseOf(Wrap(good)), Status::kOk);
  auto with = [&](size_t off, std::initializer_list<uint8_t> bytes) {
    std::vector<uint8_t> p = good;
    size_t i = off;
    for (uint8_t b : bytes) p[i++] = b;
    return ParseOf(Wrap(p));
  };
  const size_t net = 20, b1 = net + 32, m1 = b1 + 4 * h, s1 = m1 + 4 * h + 2 * h;
  EXPECT_EQ(with(0, {3}), Status::kMalformed);          // variant
  EXPECT_EQ(with(0, {0}), Status::kMalformed);          // gray+depth needs 1536 inputs
  EXPECT_EQ(with(1, {0}), Status::kMalformed);          // no network
  EXPECT_EQ(with(1, {9}), Status::kMalformed);          // bit 3
  EXPECT_NE(with(1, {3}), Status::kOk);                 // a tilt network that is not there
  EXPECT_EQ(with(2, {0x00, 0x06}), Status::kMalformed);  // inputs 1536 for gray
  EXPECT_EQ(with(4, {2}), Status::kMalformed);          // grid
  EXPECT_EQ(with(5, {2}), Status::kMalformed);          // cell rule
  EXPECT_EQ(with(6, {101, 0}), Status::kMalformed);     // box trim
  EXPECT_EQ(with(8, {201, 0}), Status::kMalformed);     // depth trim
  EXPECT_EQ(with(10, {0xd1, 0x07}), Status::kMalformed);  // depth span 2001
  EXPECT_EQ(with(12, {0, 0}), Status::kMalformed);      // min samples 0
  EXPECT_EQ(with(16, {0x01, 0x08}), Status::kCapacityExceeded);  // provenance 2049 bytes
  EXPECT_EQ(with(18, {128}), Status::kMalformed);       // an unknown flag (bit 7)
  EXPECT_EQ(with(18, {0, 1}), Status::kMalformed);      // bit 8
  EXPECT_EQ(with(18, {32}), Status::kOk);               // the silhouette cut
  EXPECT_EQ(with(18, {64}), Status::kOk);               // census stereo
  EXPECT_EQ(with(18, {15}), Status::kOk);               // every flag but the centred window
  EXPECT_EQ(with(4, {1}), Status::kOk);                 // the pixel grid
  {
    std::vector<uint8_t> p = good;
    p[4] = 1;                                           // the pixel grid
    p[18] = 16;                                         // with a centred window: refused
    EXPECT_EQ(ParseOf(Wrap(p)), Status::kMalformed);
    p[4] = 0;
    EXPECT_EQ(ParseOf(Wrap(p)), Status::kOk);
  }
  EXPECT_EQ(with(18, {7}), Status::kOk);                // the head band
  EXPECT_EQ(with(18, {3}), Status::kOk);                // line of sight
  EXPECT_EQ(with(19, {0x80}), Status::kMalformed);
  EXPECT_EQ(with(18, {0}), Status::kOk);                // fill_holes off
  EXPECT_EQ(with(net, {0, 0}), Status::kMalformed);     // hidden 0
  EXPECT_EQ(with(net, {129, 0}), Status::kCapacityExceeded);  // hidden 129
  {
    std::vector<uint8_t> p = good;
    p[net] = 129;
    Refusal why;
    ASSERT_EQ(ParseOf(Wrap(p), &why), Status::kCapacityExceeded);
    EXPECT_STREQ(why.field, "hidden units");
    EXPECT_EQ(why.value, 129);
    EXPECT_EQ(why.min, 1);
    EXPECT_EQ(why.max, kMaxHidden);
    EXPECT_EQ(tools::RefusalText(Status::kCapacityExceeded, why),
              "capacity_exceeded: hidden units is 129, allowed 1.." + std::to_string(kMaxHidden));
  }
  EXPECT_EQ(with(net, {4, 0}), Status::kMalformed);     // hidden 4: the sizes no longer add up
  EXPECT_EQ(with(net + 2, {0, 1}), Status::kMalformed);  // network reserved
  EXPECT_EQ(with(net + 4, {0x00, 0x5a}), Status::kMalformed);  // angle at 0 == angle at 1 (23040)
  EXPECT_EQ(with(net + 27, {0x80}), Status::kMalformed);  // m2 < 0
  EXPECT_EQ(with(net + 28, {31}), Status::kMalformed);    // s2 = 31
  EXPECT_EQ(with(net + 28, {0xe0}), Status::kMalformed);  // s2 = -32
  EXPECT_EQ(with(net + 29, {1}), Status::kMalformed);     // network reserved
  EXPECT_EQ(with(m1 + 3, {0x80}), Status::kMalformed);    // m1[0] < 0
  EXPECT_EQ(with(s1 + 2, {31}), Status::kMalformed);      // s1[2] = 31
  EXPECT_EQ(with(good.size() - 3, {0}), Status::kMalformed);  // NUL in the provenance
  // The filter fields and biases are any value.
  EXPECT_EQ(with(net + 8, {0xff, 0xff, 0xff, 0xff}), Status::kOk);
  EXPECT_EQ(with(b1, {0xff, 0xff, 0xff, 0x7f}), Status::kOk);
  // Sizes: one byte more or less.
  std::vector<uint8_t> p = good;
  p.push_back(0x41);
  EXPECT_EQ(ParseOf(Wrap(p)), Status::kMalformed);
  p.resize(good.size() - 1);
  EXPECT_EQ(ParseOf(Wrap(p)), Status::kMalformed);
  for (size_t n = 0; n < good.size(); ++n) {
    const std::vector<uint8_t> cut(good.begin(), good.begin() + static_cast<ptrdiff_t>(n));
    ASSERT_NE(ParseOf(Wrap(cut)), Status::kOk) << n;
  }
  // Container: kind, payload version, CRC, truncation.
  EXPECT_EQ(ParseOf(tools::MakeBlob(BlobKind::kCascade, 1, good)), Status::kBlobBadKind);
  EXPECT_EQ(ParseOf(tools::MakeBlob(BlobKind::kMlp, 2, good)), Status::kBlobBadVersion);
  std::vector<uint8_t> blob = Wrap(good);
  blob[kBlobHeaderBytes + 40] ^= 1;
  EXPECT_EQ(ParseOf(blob), Status::kBlobBadCrc);
  blob = Wrap(good);
  blob.pop_back();
  EXPECT_EQ(ParseOf(blob), Status::kBlobTruncated);
}

TEST(PoseModelBlob, FailedParseKeepsTheModel) {
  const std::vector<uint8_t> blob = Blob(Spec(PatternVariant::kDepth, 2, 4));
  PoseModel m;
  ASSERT_EQ(m.Parse(blob), Status::kOk);
  std::vector<uint8_t> bad = blob;
  bad[30] ^= 0x55;
  EXPECT_EQ(m.Parse(bad), Status::kBlobBadCrc);
  EXPECT_TRUE(m.parsed());
  EXPECT_TRUE(m.has(PoseAngle::kRoll));
  EXPECT_EQ(m.variant(), PatternVariant::kDepth);
  EXPECT_FALSE(m.pattern_params().fill_holes);
}

TEST(PoseEstimator, RunsEveryNetworkOfTheModel) {
  const tools::PoseModelSpec spec = Spec(PatternVariant::kGrayDepth, 6, 5);  // pan and roll
  const std::vector<uint8_t> blob = Blob(spec);
  PoseModel m;
  ASSERT_EQ(m.Parse(blob), Status::kOk);
  PoseEstimator e;
  EXPECT_EQ(e.EstimateFromPattern({}, nullptr), Status::kNotInitialised);
  PoseModel unparsed;
  EXPECT_EQ(e.Init(&unparsed), Status::kNotInitialised);
  ASSERT_EQ(e.Init(&m), Status::kOk);
  // A head of integer samples (a tilted plane with a gray ramp).
  std::vector<HeadSample> head;
  for (int v = 0; v < 60; ++v) {
    for (int u = 0; u < 45; ++u) {
      HeadSample s;
      s.x_mm = (u - 22) * 4;
      s.y_mm = (v - 30) * 4;
      s.z_mm = 1500 + u * 2 + (v * v) / 20;
      s.u = static_cast<int16_t>(300 + u);
      s.v = static_cast<int16_t>(200 + v);
      s.gray = static_cast<uint8_t>(40 + 3 * u + (v % 7));
      head.push_back(s);
    }
  }
  PoseEstimate out;
  PatternStats st;
  int64_t allocs = 0;
  {
    hpe::test::HeapGuard g;
    ASSERT_EQ(e.Estimate(head, &out, &st), Status::kOk);
    allocs = g.allocations();
  }
  EXPECT_EQ(allocs, 0);
  EXPECT_EQ(st.filled_cells, 768);
  ASSERT_EQ(e.pattern().size(), 1536u);
  EXPECT_TRUE(out.has[0]);
  EXPECT_FALSE(out.has[1]);
  EXPECT_TRUE(out.has[2]);
  for (int a : {0, 2}) {
    int32_t y = 0;
    AngleQ8 angle;
    ASSERT_EQ(RunMlp(m.network(static_cast<PoseAngle>(a)), e.pattern(), kernels::ScalarMlpKernels(), &y, &angle),
              Status::kOk);
    EXPECT_EQ(out.output_q15[a], y);
    EXPECT_EQ(out.angle[a], angle);
    // The float network of the spec on the same pattern (the oracle).
    const double want = tools::OutputToDegrees(tools::FloatMlpOutput(*spec.networks[a], e.pattern().data()));
    EXPECT_NEAR(angle.raw() / 256.0, want, 0.3);
  }
  // The same with the pattern given directly.
  PoseEstimate out2;
  ASSERT_EQ(e.EstimateFromPattern(e.pattern(), &out2), Status::kOk);
  EXPECT_EQ(out2.angle[0], out.angle[0]);
  EXPECT_EQ(e.EstimateFromPattern(std::span<const uint8_t>(e.pattern().data(), 100), &out2),
            Status::kCapacityExceeded);
  EXPECT_EQ(e.Estimate(std::span<const HeadSample>(head.data(), 5), &out2), Status::kNoData);
  EXPECT_EQ(e.pattern().size(), 0u);
}

TEST(LineOfSight, AgreesWithTheFloatGeometry) {
  // The oracle: atan2 in double on the same integers.
  double worst = 0;
  for (int32_t z : {300, 1000, 2345, 4000, 65535}) {
    for (int32_t x = -3000; x <= 3000; x += 125) {
      for (int32_t y : {-2000, -333, 0, 17, 900, 2500}) {
        const LineOfSight l = LineOfSightOf(PointMm{x, y, z});
        const double pan = std::atan2(x, z) * 180 / 3.14159265358979323846;
        const double tilt = std::atan2(-y, std::hypot(x, z)) * 180 / 3.14159265358979323846;
        worst = std::max({worst, std::abs(l.pan.raw() / 256.0 - pan), std::abs(l.tilt.raw() / 256.0 - tilt)});
        // Mirror symmetry, exactly: the trainer's mirrored patterns rely on it.
        EXPECT_EQ(LineOfSightOf(PointMm{-x, y, z}).pan.raw(), -l.pan.raw());
      }
    }
  }
  EXPECT_LE(worst, 0.5 / 256 + 0.001);  // rounding to 1/256 deg plus the table's error
  // On the axis, behind the camera, at the camera: nothing to correct.
  EXPECT_EQ(LineOfSightOf(PointMm{0, 0, 1500}).pan.raw(), 0);
  EXPECT_EQ(LineOfSightOf(PointMm{500, -500, 0}).pan.raw(), 0);
  EXPECT_EQ(LineOfSightOf(PointMm{500, -500, -10}).tilt.raw(), 0);
  // A head to the image right and above: the line turns right and up.
  const LineOfSight l = LineOfSightOf(PointMm{1000, -1000, 1000});
  EXPECT_EQ(l.pan.raw(), 45 * 256);
  EXPECT_NEAR(l.tilt.raw() / 256.0, std::atan(1 / std::sqrt(2.0)) * 180 / 3.14159265358979323846, 0.003);
}

TEST(PoseEstimator, ALineOfSightModelSubtractsTheHeadsDirection) {
  tools::PoseModelSpec spec = Spec(PatternVariant::kGray, 5, 7);
  spec.line_of_sight = true;
  const std::vector<uint8_t> blob = Blob(spec);
  const std::vector<uint8_t> plain_blob = Blob(Spec(PatternVariant::kGray, 5, 7));  // a model points into its blob
  PoseModel m, plain;
  ASSERT_EQ(m.Parse(blob), Status::kOk);
  ASSERT_EQ(plain.Parse(plain_blob), Status::kOk);
  EXPECT_TRUE(m.line_of_sight());
  EXPECT_FALSE(plain.line_of_sight());
  EXPECT_NE(tools::DescribePoseModel(blob).find("relative to the line of sight"), std::string::npos);
  PoseEstimator e, p;
  ASSERT_EQ(e.Init(&m), Status::kOk);
  ASSERT_EQ(p.Init(&plain), Status::kOk);
  Pcg32 rng(91);
  std::vector<uint8_t> pattern(768);
  for (uint8_t& b : pattern) b = static_cast<uint8_t>(rng.NextBelow(256));
  PoseEstimate rel, cam, base, base_centre;
  ASSERT_EQ(e.EstimateFromPattern(pattern, &rel), Status::kOk);
  const PointMm centre{-640, 210, 1800};
  ASSERT_EQ(e.EstimateFromPattern(pattern, &cam, &centre), Status::kOk);
  ASSERT_EQ(p.EstimateFromPattern(pattern, &base), Status::kOk);
  ASSERT_EQ(p.EstimateFromPattern(pattern, &base_centre, &centre), Status::kOk);
  EXPECT_TRUE(rel.relative);
  EXPECT_FALSE(cam.relative);
  const LineOfSight l = LineOfSightOf(centre);
  EXPECT_LT(l.pan.raw(), -19 * 256);  // about -19.6 deg: a head well to the left
  EXPECT_EQ(cam.angle[0].raw(), rel.angle[0].raw() - l.pan.raw());
  EXPECT_EQ(cam.angle[1].raw(), rel.angle[1].raw() - l.tilt.raw());
  EXPECT_EQ(cam.angle[2].raw(), rel.angle[2].raw());  // roll is never corrected
  EXPECT_EQ(cam.output_q15[0], rel.output_q15[0]);
  // Same networks (same seeds), no flag: the centre changes nothing.
  EXPECT_FALSE(base.relative);
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(base.angle[a].raw(), rel.angle[a].raw());
    EXPECT_EQ(base_centre.angle[a].raw(), base.angle[a].raw());
  }
}

TEST(PoseModelBlob, DescribesAModelInWords) {
  const std::string d = tools::DescribePoseModel(Blob(Spec(PatternVariant::kGrayDepth, 8, 3)));
  std::printf("%s", d.c_str());
  EXPECT_NE(d.find("gray+depth (1536 inputs)"), std::string::npos);
  EXPECT_NE(d.find("networks: pan tilt\n"), std::string::npos);
  EXPECT_NE(d.find("1536 -> 8 -> 1"), std::string::npos);
  EXPECT_NE(d.find("-90.00..+90.00 deg"), std::string::npos);
  EXPECT_NE(d.find("q 12.500 deg^2/s^3, r 20.250 deg^2, reset after 30 frames"), std::string::npos);
  EXPECT_NE(d.find("depth span 180 mm"), std::string::npos);
  EXPECT_NE(d.find("one-cell holes filled"), std::string::npos);
  EXPECT_NE(d.find("hpe train sets/robot"), std::string::npos);
  EXPECT_NE(d.find("heads:            cut by the cue that found them"), std::string::npos);
  tools::PoseModelSpec cut = Spec(PatternVariant::kGrayDepth, 8, 3);
  cut.silhouette_cut = true;
  PoseModel m;
  ASSERT_EQ(m.Parse(Blob(cut)), Status::kOk);
  EXPECT_TRUE(m.silhouette_cut());
  ASSERT_EQ(m.Parse(Blob(Spec(PatternVariant::kGrayDepth, 8, 3))), Status::kOk);
  EXPECT_FALSE(m.silhouette_cut());
  EXPECT_NE(tools::DescribePoseModel(Blob(cut)).find("heads:            cut by the depth silhouette"), std::string::npos);
  EXPECT_FALSE(m.census_stereo());
  EXPECT_NE(d.find("stereo:           SAD"), std::string::npos);
  tools::PoseModelSpec census = Spec(PatternVariant::kGrayDepth, 8, 3);
  census.census_stereo = true;
  ASSERT_EQ(m.Parse(Blob(census)), Status::kOk);
  EXPECT_TRUE(m.census_stereo());
  EXPECT_FALSE(m.silhouette_cut());
  EXPECT_NE(tools::DescribePoseModel(Blob(census)).find("stereo:           census"), std::string::npos);
  std::vector<uint8_t> bad = Blob(Spec(PatternVariant::kGray, 2, 1));
  bad[kBlobHeaderBytes + 1] = 0;  // no network (and a wrong CRC)
  EXPECT_NE(tools::DescribePoseModel(bad).find("refused by the engine: blob_bad_crc"), std::string::npos);
}

// The committed corpus of fuzz_pose_model is the seed generator's output
// (HPE_GOLDEN_RECORD=1 rewrites it).
TEST(PoseModelBlob, FuzzCorpusIsCurrent) {
  const std::filesystem::path dir = std::filesystem::path(HPE_SOURCE_DIR) / "tests/fuzz/corpus/fuzz_pose_model";
  for (const auto& [name, blob] : test::PoseModelSeedBlobs()) {
    ASSERT_EQ(ParseOf(blob), Status::kOk) << name;
    const std::filesystem::path file = dir / (name + ".blob");
    if (hpe::test::GoldenRecordMode()) {
      std::filesystem::create_directories(dir);
      std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(blob.data()),
                                                  static_cast<std::streamsize>(blob.size()));
      continue;
    }
    std::ifstream in(file, std::ios::binary);
    ASSERT_TRUE(in.good()) << file << " is missing: record it with HPE_GOLDEN_RECORD=1";
    const std::vector<uint8_t> have((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(have, blob) << file << " differs from the generator: record it with HPE_GOLDEN_RECORD=1";
  }
}

// Golden, the same on every architecture: the seed models' bytes, patterns of
// integer head clouds and the networks' outputs on them (the next test checks
// the seed networks against their float twins, the trainer's forward pass).
TEST(PoseGolden, PatternsAndOutputsAreTheSameEverywhere) {
  std::vector<int64_t> values;
  const auto seeds = test::PoseModelSeedBlobs();
  Pcg32 rng(555);
  for (const auto& [name, blob] : seeds) {
    values.push_back(Crc32(blob));
    PoseModel m;
    ASSERT_EQ(m.Parse(blob), Status::kOk);
    PoseEstimator e;
    ASSERT_EQ(e.Init(&m), Status::kOk);
    for (int k = 0; k < 6; ++k) {
      std::vector<HeadSample> head;
      const int32_t z0 = rng.NextInRange(900, 3000);
      for (int i = 0; i < 1500; ++i) {
        HeadSample s;
        s.x_mm = rng.NextInRange(-80, 80);
        s.y_mm = rng.NextInRange(-110, 110);
        s.z_mm = z0 + (s.x_mm * s.x_mm + s.y_mm * s.y_mm) / 150 + rng.NextInRange(-5, 5);
        s.u = static_cast<int16_t>(320 + s.x_mm / 3);
        s.v = static_cast<int16_t>(240 + s.y_mm / 3);
        s.gray = static_cast<uint8_t>(100 + s.x_mm / 2 + rng.NextInRange(0, 20));
        head.push_back(s);
      }
      PoseEstimate out;
      ASSERT_EQ(e.Estimate(head, &out), Status::kOk);
      values.push_back(Crc32(e.pattern()));
      for (int a = 0; a < kPoseAngles; ++a) {
        if (!out.has[a]) continue;
        values.push_back(out.output_q15[a]);
        values.push_back(out.angle[a].raw());
      }
    }
  }
  EXPECT_TRUE(hpe::test::MatchesGolden("pose/patterns_and_outputs", values, "tests/pose/pose_model_test.cpp"));
}

TEST(PoseGolden, SeedOutputsAgreeWithTheFloatNetworks) {
  // The seed networks are rebuilt here in float and run on the same patterns.
  const auto seeds = test::PoseModelSeedBlobs();
  Pcg32 rng(556);
  for (const auto& [name, blob] : seeds) {
    PoseModel m;
    ASSERT_EQ(m.Parse(blob), Status::kOk);
    for (int k = 0; k < 20; ++k) {
      std::vector<uint8_t> p(static_cast<size_t>(m.inputs()));
      for (auto& x : p) x = static_cast<uint8_t>(rng.NextBelow(256));
      uint64_t s = 1;
      for (const auto& [n2, b2] : seeds) {
        if (n2 == name) break;
        PoseModel m2;
        ASSERT_EQ(m2.Parse(b2), Status::kOk);
        for (int a = 0; a < kPoseAngles; ++a) s += m2.has(static_cast<PoseAngle>(a)) ? 1 : 0;
      }
      for (int a = 0; a < kPoseAngles; ++a) {
        const PoseAngle angle = static_cast<PoseAngle>(a);
        if (!m.has(angle)) continue;
        const tools::FloatMlp f = test::TinyFloatMlp(m.inputs(), m.network(angle).hidden, s++);
        AngleQ8 got;
        ASSERT_EQ(RunMlp(m.network(angle), p, kernels::SimdMlpKernels(), nullptr, &got), Status::kOk);
        EXPECT_NEAR(got.raw() / 256.0, tools::OutputToDegrees(tools::FloatMlpOutput(f, p.data())), 0.3) << name;
      }
    }
  }
}

}  // namespace
}  // namespace hpe::pose
