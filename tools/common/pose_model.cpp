// Quantisation and the model blob writer (pose_model.h).
#include "tools/common/pose_model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "engine/core/blob.h"
#include "engine/core/byte_io.h"
#include "engine/core/status.h"
#include "tools/common/blob_file.h"

namespace hpe::tools {

namespace {

constexpr double kTwo30 = 1073741824.0;

bool AllFinite(const std::vector<float>& v) {
  return std::all_of(v.begin(), v.end(), [](float x) { return std::isfinite(x); });
}

int32_t RoundClamp(double v, double lo, double hi) { return static_cast<int32_t>(std::round(std::clamp(v, lo, hi))); }

uint32_t ToQ8(double v) {
  const double q = std::round(v * 256.0);
  if (!(q >= 0.0)) return 0;
  if (q >= 4294967295.0) return 0xffffffffu;
  return static_cast<uint32_t>(q);
}

}  // namespace

void QuantizeMultiplier(double r, int32_t* m, int32_t* shift) {
  if (!(r > 0.0) || !std::isfinite(r)) {
    *m = 0;
    *shift = 0;
    return;
  }
  int e = 0;
  const double f = std::frexp(r, &e);  // r = f * 2^e, f in [0.5, 1)
  int64_t q = static_cast<int64_t>(std::round(f * 2147483648.0));
  if (q == (int64_t{1} << 31)) {
    q /= 2;
    ++e;
  }
  if (e > 30) {  // not produced by sane scales: saturate
    *m = INT32_MAX;
    *shift = 30;
    return;
  }
  if (e < -31) {  // denormalise at the smallest shift
    const int down = -31 - e;
    q = down >= 63 ? 0 : static_cast<int64_t>(std::round(std::ldexp(static_cast<double>(q), -down)));
    e = -31;
  }
  *m = static_cast<int32_t>(q);
  *shift = e;
}

bool QuantiseMlp(const FloatMlp& f, const std::vector<double>& mean_pattern, OwnedQuantisedMlp* out,
                 std::string* error) {
  if (!f.Valid()) return *error = "network sizes do not match inputs x hidden", false;
  if (f.inputs > pose::kMaxMlpInputs) return *error = "more inputs than the engine's 1536", false;
  if (f.hidden > pose::kMaxHidden) return *error = "more hidden units than the engine's 128", false;
  if (!AllFinite(f.w1) || !AllFinite(f.b1) || !AllFinite(f.w2) || !std::isfinite(f.b2)) {
    return *error = "network has a non-finite weight", false;
  }
  if (!mean_pattern.empty() && mean_pattern.size() != static_cast<size_t>(f.inputs)) {
    return *error = "mean pattern size differs from the inputs", false;
  }
  OwnedQuantisedMlp q;
  q.net.inputs = f.inputs;
  q.net.hidden = f.hidden;
  q.w1.resize(static_cast<size_t>(f.inputs) * static_cast<size_t>(f.hidden));
  for (int j = 0; j < f.hidden; ++j) {
    const float* w = f.w1.data() + static_cast<size_t>(j) * static_cast<size_t>(f.inputs);
    double maxw = 0.0;
    for (int i = 0; i < f.inputs; ++i) maxw = std::max(maxw, std::fabs(static_cast<double>(w[i])));
    const double b = f.b1[static_cast<size_t>(j)];
    double scale = std::max(maxw / 127.0, std::fabs(b) * 255.0 / kTwo30);
    if (scale == 0.0) scale = 1.0;
    double correction = 0.0;
    int8_t* row = q.w1.data() + static_cast<size_t>(j) * static_cast<size_t>(f.inputs);
    for (int i = 0; i < f.inputs; ++i) {
      const double r = w[i] / scale;
      const int32_t wq = RoundClamp(r, -127.0, 127.0);
      row[i] = static_cast<int8_t>(wq);
      const double mean = mean_pattern.empty() ? 127.5 : mean_pattern[static_cast<size_t>(i)];
      correction += (r - wq) * mean;
    }
    q.net.b1[j] = RoundClamp(b * 255.0 / scale + correction, -kTwo30, kTwo30);
    int32_t m = 0, s = 0;
    QuantizeMultiplier(4096.0 * scale / 255.0, &m, &s);
    q.net.m1[j] = m;
    q.net.s1[j] = static_cast<int8_t>(s);
  }
  double maxw2 = 0.0;
  for (float w : f.w2) maxw2 = std::max(maxw2, std::fabs(static_cast<double>(w)));
  double scale2 = std::max(maxw2 / 32767.0, std::fabs(static_cast<double>(f.b2)) * 32768.0 / kTwo30);
  if (scale2 == 0.0) scale2 = 1.0;
  for (int j = 0; j < f.hidden; ++j) {
    q.net.w2[j] = static_cast<int16_t>(RoundClamp(f.w2[static_cast<size_t>(j)] / scale2, -32767.0, 32767.0));
  }
  q.net.b2 = RoundClamp(f.b2 * 32768.0 / scale2, -kTwo30, kTwo30);
  int32_t m2 = 0, s2 = 0;
  QuantizeMultiplier(4096.0 * scale2 / 32768.0, &m2, &s2);
  q.net.m2 = m2;
  q.net.s2 = static_cast<int8_t>(s2);
  q.net.angle_at_0_q8 = static_cast<int16_t>(std::round(kAngleMinDeg * 256.0));
  q.net.angle_at_1_q8 = static_cast<int16_t>(std::round((kAngleMinDeg + kAngleSpanDeg) * 256.0));
  q.net.w1 = nullptr;
  *out = std::move(q);
  return true;
}

std::vector<double> MeanPattern(const std::vector<std::vector<uint8_t>>& patterns) {
  if (patterns.empty()) return {};
  std::vector<double> mean(patterns[0].size(), 0.0);
  for (const auto& p : patterns) {
    for (size_t i = 0; i < mean.size() && i < p.size(); ++i) mean[i] += p[i];
  }
  for (double& m : mean) m /= static_cast<double>(patterns.size());
  return mean;
}

bool MakePoseModelBlob(const PoseModelSpec& spec, std::vector<uint8_t>* blob, std::string* error) {
  const int32_t inputs = pose::PatternInputs(spec.variant);
  if (inputs == 0) return *error = "unknown pattern variant", false;
  if (pose::ValidatePatternParams(spec.pattern) != Status::kOk) return *error = "pattern parameters out of range", false;
  if (spec.provenance.size() > static_cast<size_t>(pose::kMaxProvenanceBytes)) {
    return *error = "provenance longer than 2048 bytes", false;
  }
  if (spec.provenance.find('\0') != std::string::npos) return *error = "provenance contains a NUL byte", false;
  uint8_t mask = 0;
  OwnedQuantisedMlp q[pose::kPoseAngles];
  for (int a = 0; a < pose::kPoseAngles; ++a) {
    if (!spec.networks[a]) continue;
    const FloatMlp& f = *spec.networks[a];
    const char* name = pose::PoseAngleName(static_cast<pose::PoseAngle>(a));
    if (f.inputs != inputs) return *error = std::string(name) + " network inputs differ from the variant's", false;
    const PoseFilterNoise& n = spec.noise[a];
    if (!(n.q_deg2_s3 >= 0.0) || !(n.r_deg2 >= 0.0) || !std::isfinite(n.q_deg2_s3) || !std::isfinite(n.r_deg2)) {
      return *error = std::string(name) + " filter noise must be finite and >= 0", false;
    }
    std::string e;
    if (!QuantiseMlp(f, spec.mean_pattern, &q[a], &e)) return *error = std::string(name) + " network: " + e, false;
    mask = static_cast<uint8_t>(mask | (1u << a));
  }
  if (mask == 0) return *error = "a model needs at least one network", false;

  size_t size = pose::kPoseModelFixedBytes + spec.provenance.size();
  for (int a = 0; a < pose::kPoseAngles; ++a) {
    if (!spec.networks[a]) continue;
    const size_t h = static_cast<size_t>(q[a].net.hidden);
    size += pose::kPoseNetworkFixedBytes + 11 * h + h * static_cast<size_t>(inputs);
  }
  std::vector<uint8_t> payload(size);
  ByteWriter w(payload);
  const pose::PatternParams& pp = spec.pattern;
  w.U8(static_cast<uint8_t>(spec.variant));
  w.U8(mask);
  w.U16(static_cast<uint16_t>(inputs));
  w.U8(static_cast<uint8_t>(pp.grid));
  w.U8(static_cast<uint8_t>(pp.cell_rule));
  w.U16(static_cast<uint16_t>(pp.box_trim_per_mille));
  w.U16(static_cast<uint16_t>(pp.depth_trim_per_mille));
  w.U16(static_cast<uint16_t>(pp.depth_span_mm));
  w.U16(static_cast<uint16_t>(pp.min_samples));
  w.U8(pp.empty_depth);
  w.U8(pp.empty_gray);
  w.U16(static_cast<uint16_t>(spec.provenance.size()));
  w.U16(static_cast<uint16_t>((pp.fill_holes ? 1u : 0u) | (spec.line_of_sight ? 2u : 0u) |
                              (spec.samples == pose::SampleRegion::kHeadBand ? 4u : 0u) |
                              (pp.fill_spans ? 8u : 0u) | (pp.centred_window ? 16u : 0u) |
                              (spec.silhouette_cut ? 32u : 0u) | (spec.census_stereo ? 64u : 0u)));
  for (int a = 0; a < pose::kPoseAngles; ++a) {
    if (!spec.networks[a]) continue;
    const pose::QuantisedMlp& n = q[a].net;
    const PoseFilterNoise& noise = spec.noise[a];
    w.U16(static_cast<uint16_t>(n.hidden));
    w.U16(0);
    w.I16(n.angle_at_0_q8);
    w.I16(n.angle_at_1_q8);
    w.U32(ToQ8(noise.q_deg2_s3));
    w.U32(ToQ8(noise.r_deg2));
    w.U32(noise.reset_after_frames);
    w.I32(n.b2);
    w.I32(n.m2);
    w.U8(static_cast<uint8_t>(n.s2));
    w.U8(0);
    w.U8(0);
    w.U8(0);
    for (int j = 0; j < n.hidden; ++j) w.I32(n.b1[j]);
    for (int j = 0; j < n.hidden; ++j) w.I32(n.m1[j]);
    for (int j = 0; j < n.hidden; ++j) w.I16(n.w2[j]);
    for (int j = 0; j < n.hidden; ++j) w.U8(static_cast<uint8_t>(n.s1[j]));
    w.Bytes(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(q[a].w1.data()), q[a].w1.size()));
  }
  w.Bytes(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(spec.provenance.data()), spec.provenance.size()));
  if (!w.ok() || w.position() != payload.size()) return *error = "internal: payload size mismatch", false;
  *blob = MakeBlob(BlobKind::kMlp, pose::kPoseModelPayloadVersion, payload);
  return true;
}

std::string DescribePoseModel(std::span<const uint8_t> blob) {
  pose::PoseModel m;
  Refusal why;
  const Status st = m.Parse(blob, &why);
  if (st != Status::kOk) return std::string("pose model:       refused by the engine: ") + RefusalText(st, why) + "\n";
  char buf[512];
  std::string s;
  std::snprintf(buf, sizeof buf, "pose model:       pattern %s (%d inputs), networks:",
                pose::PatternVariantName(m.variant()), m.inputs());
  s += buf;
  for (int a = 0; a < pose::kPoseAngles; ++a) {
    if (m.has(static_cast<pose::PoseAngle>(a))) s += std::string(" ") + pose::PoseAngleName(static_cast<pose::PoseAngle>(a));
  }
  s += "\n";
  const pose::PatternParams& p = m.pattern_params();
  std::snprintf(buf, sizeof buf,
                "pattern:          cells in %s, %s per cell, box trim %d per mille, depth trim %d per mille, "
                "depth span %s, at least %d samples, one-cell holes %s, spans %s, empty cells depth %d gray %d%s\n",
                p.grid == pose::PatternGrid::kPixels ? "pixels" : "millimetres",
                p.cell_rule == pose::CellRule::kMean ? "mean" : "sample nearest the centre", p.box_trim_per_mille,
                p.depth_trim_per_mille, p.depth_span_mm == 0 ? "the head's own" : (std::to_string(p.depth_span_mm) + " mm").c_str(),
                p.min_samples, p.fill_holes ? "filled" : "kept", p.fill_spans ? "filled" : "kept", p.empty_depth, p.empty_gray,
                p.centred_window ? ", box: the 240 x 320 mm window on the head's centre" : "");
  s += buf;
  s += m.line_of_sight() ? "angles:           pan and tilt relative to the line of sight from the camera to the head "
                           "(the head's direction is subtracted)\n"
                         : "angles:           camera frame\n";
  s += m.sample_region() == pose::SampleRegion::kHeadBand
           ? "samples:          the head mask and the pixels at the head's depth beside it (hair, back of the head)\n"
           : "samples:          the head mask\n";
  s += m.silhouette_cut() ? "heads:            cut by the depth silhouette, whichever cue found them\n"
                          : "heads:            cut by the cue that found them (skin blob or depth silhouette)\n";
  s += m.census_stereo() ? "stereo:           census (the patterns' depths from census disparities)\n"
                         : "stereo:           SAD (the patterns' depths from SAD disparities)\n";
  for (int a = 0; a < pose::kPoseAngles; ++a) {
    const pose::PoseAngle angle = static_cast<pose::PoseAngle>(a);
    if (!m.has(angle)) continue;
    const pose::QuantisedMlp& n = m.network(angle);
    const pose::FilterNoise& f = m.noise(angle);
    std::snprintf(buf, sizeof buf,
                  "%-5s network:    %d -> %d -> 1, sigmoid; int8 weights (%d bytes), int16 output weights; "
                  "output 0..1 -> %+.2f..%+.2f deg\n"
                  "%-5s filter:     q %.3f deg^2/s^3, r %.3f deg^2, reset after %u frames without a head\n",
                  pose::PoseAngleName(angle), n.inputs, n.hidden, n.inputs * n.hidden, n.angle_at_0_q8 / 256.0,
                  n.angle_at_1_q8 / 256.0, pose::PoseAngleName(angle), f.q_q8 / 256.0, f.r_q8 / 256.0,
                  f.reset_after_frames);
    s += buf;
  }
  const std::span<const uint8_t> prov = m.provenance();
  s += "provenance:       ";
  s += prov.empty() ? std::string("(none)") : std::string(prov.begin(), prov.end());
  s += "\n";
  return s;
}

}  // namespace hpe::tools
