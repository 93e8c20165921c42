// The pose model blob's parser and the estimator (pose_model.h).
#include "engine/pose/pose_model.h"

#include "engine/core/blob.h"
#include "engine/core/angle_math.h"
#include "engine/core/byte_io.h"
#include "engine/core/int_math.h"
#include "engine/core/rounding.h"

namespace hpe::pose {

const char* PoseAngleName(PoseAngle a) {
  switch (a) {
    case PoseAngle::kPan: return "pan";
    case PoseAngle::kTilt: return "tilt";
    case PoseAngle::kRoll: return "roll";
  }
  return "?";
}

namespace {

bool ShiftOk(int32_t s) { return s >= -31 && s <= 30; }

Status ParseNetwork(ByteReader& r, int32_t inputs, QuantisedMlp* net, FilterNoise* noise, Refusal* why) {
  const int32_t hidden = r.U16();
  const uint16_t reserved = r.U16();
  const int16_t at0 = r.I16(), at1 = r.I16();
  noise->q_q8 = r.U32();
  noise->r_q8 = r.U32();
  noise->reset_after_frames = r.U32();
  net->b2 = r.I32();
  net->m2 = r.I32();
  net->s2 = r.I8();
  const uint8_t r0 = r.U8(), r1 = r.U8(), r2 = r.U8();
  if (!r.ok()) return Refuse(why, Status::kMalformed, "network header (truncated)");
  if (hidden < 1 || hidden > kMaxHidden) {
    return Refuse(why, hidden < 1 ? Status::kMalformed : Status::kCapacityExceeded, "hidden units", hidden, 1, kMaxHidden);
  }
  if (reserved != 0 || r0 != 0 || r1 != 0 || r2 != 0) return Refuse(why, Status::kMalformed, "network reserved bytes");
  if (at0 == at1) return Refuse(why, Status::kMalformed, "angle mapping (the same angle at 0 and 1)");
  if (net->m2 < 0) return Refuse(why, Status::kMalformed, "output multiplier", net->m2, 0, INT32_MAX);
  if (!ShiftOk(net->s2)) return Refuse(why, Status::kMalformed, "output shift", net->s2, -31, 30);
  net->inputs = inputs;
  net->hidden = hidden;
  net->angle_at_0_q8 = at0;
  net->angle_at_1_q8 = at1;
  for (int32_t j = 0; j < hidden; ++j) net->b1[j] = r.I32();
  for (int32_t j = 0; j < hidden; ++j) net->m1[j] = r.I32();
  for (int32_t j = 0; j < hidden; ++j) net->w2[j] = r.I16();
  for (int32_t j = 0; j < hidden; ++j) net->s1[j] = r.I8();
  const std::span<const uint8_t> w1 = r.Bytes(static_cast<size_t>(hidden) * static_cast<size_t>(inputs));
  if (!r.ok()) return Refuse(why, Status::kMalformed, "network weights (truncated)");
  for (int32_t j = 0; j < hidden; ++j) {
    if (net->m1[j] < 0) return Refuse(why, Status::kMalformed, "hidden multiplier", net->m1[j], 0, INT32_MAX);
    if (!ShiftOk(net->s1[j])) return Refuse(why, Status::kMalformed, "hidden shift", net->s1[j], -31, 30);
  }
  // int8 and uint8 are both byte types: viewing the bytes as int8 is defined.
  net->w1 = reinterpret_cast<const int8_t*>(w1.data());
  return ValidateQuantisedMlp(*net) == Status::kOk ? Status::kOk
                                                     : Refuse(why, Status::kMalformed, "network (fails validation)");
}

}  // namespace

Status PoseModel::Parse(std::span<const uint8_t> blob, Refusal* why) {
  BlobView view;
  HPE_RETURN_IF_ERROR(ParseWholeBlob(blob, BlobKind::kMlp, kPoseModelPayloadVersion, &view));
  ByteReader r(view.payload);
  PoseModel m;
  const uint8_t variant = r.U8();
  const uint8_t networks = r.U8();
  const uint16_t inputs = r.U16();
  PatternParams pp;
  const uint8_t grid = r.U8(), rule = r.U8();
  pp.box_trim_per_mille = r.U16();
  pp.depth_trim_per_mille = r.U16();
  pp.depth_span_mm = r.U16();
  pp.min_samples = r.U16();
  pp.empty_depth = r.U8();
  pp.empty_gray = r.U8();
  const uint16_t provenance_bytes = r.U16();
  const uint16_t flags = r.U16();
  if (!r.ok()) return Refuse(why, Status::kMalformed, "model header (truncated)");
  if ((flags & ~127u) != 0) return Refuse(why, Status::kMalformed, "flags (unknown bits)", flags, 0, 127);
  pp.fill_holes = (flags & 1u) != 0;
  pp.fill_spans = (flags & 8u) != 0;
  pp.centred_window = (flags & 16u) != 0;
  m.line_of_sight_ = (flags & 2u) != 0;
  m.region_ = (flags & 4u) != 0 ? SampleRegion::kHeadBand : SampleRegion::kHeadMask;
  m.silhouette_cut_ = (flags & 32u) != 0;
  m.census_stereo_ = (flags & 64u) != 0;
  if (variant > static_cast<uint8_t>(PatternVariant::kDepth)) {
    return Refuse(why, Status::kMalformed, "pattern variant", variant, 0, static_cast<int64_t>(PatternVariant::kDepth));
  }
  m.variant_ = static_cast<PatternVariant>(variant);
  if (networks == 0 || (networks & ~7u) != 0) return Refuse(why, Status::kMalformed, "network mask", networks, 1, 7);
  if (static_cast<int32_t>(inputs) != PatternInputs(m.variant_)) {
    return Refuse(why, Status::kMalformed, "inputs (the variant's pattern size)", inputs, PatternInputs(m.variant_),
                  PatternInputs(m.variant_));
  }
  if (grid > static_cast<uint8_t>(PatternGrid::kPixels)) {
    return Refuse(why, Status::kMalformed, "pattern grid", grid, 0, static_cast<int64_t>(PatternGrid::kPixels));
  }
  if (rule > static_cast<uint8_t>(CellRule::kNearestCentre)) {
    return Refuse(why, Status::kMalformed, "cell rule", rule, 0, static_cast<int64_t>(CellRule::kNearestCentre));
  }
  pp.grid = static_cast<PatternGrid>(grid);
  pp.cell_rule = static_cast<CellRule>(rule);
  if (ValidatePatternParams(pp) != Status::kOk) return Refuse(why, Status::kMalformed, "pattern parameters");
  if (provenance_bytes > kMaxProvenanceBytes) {
    return Refuse(why, Status::kCapacityExceeded, "provenance bytes", provenance_bytes, 0, kMaxProvenanceBytes);
  }
  m.pattern_ = pp;
  for (int32_t a = 0; a < kPoseAngles; ++a) {
    if ((networks & (1u << a)) == 0) continue;
    HPE_RETURN_IF_ERROR(ParseNetwork(r, inputs, &m.nets_[a], &m.noise_[a], why));
    m.has_[a] = true;
  }
  const std::span<const uint8_t> text = r.Bytes(provenance_bytes);
  if (!r.ok()) return Refuse(why, Status::kMalformed, "provenance (truncated)");
  if (r.remaining() != 0) {
    return Refuse(why, Status::kMalformed, "payload (bytes left over)", static_cast<int64_t>(r.remaining()), 0, 0);
  }
  for (const uint8_t c : text) {
    if (c == 0) return Refuse(why, Status::kMalformed, "provenance (a NUL byte)");
  }
  m.provenance_ = text;
  m.parsed_ = true;
  *this = m;
  return Status::kOk;
}

Status PoseEstimator::Init(const PoseModel* model) { return Init(model, kernels::SimdMlpKernels()); }

Status PoseEstimator::Init(const PoseModel* model, const kernels::MlpKernelSet& k) {
  model_ = nullptr;
  if (model == nullptr) return Status::kInvalidArgument;
  if (!model->parsed()) return Status::kNotInitialised;
  HPE_RETURN_IF_ERROR(builder_.Init(model->pattern_params()));
  model_ = model;
  kernels_ = &k;
  pattern_size_ = 0;
  return Status::kOk;
}

LineOfSight LineOfSightOf(const PointMm& p) {
  LineOfSight l{AngleQ8::FromRaw(0), AngleQ8::FromRaw(0)};
  if (p.z_mm <= 0) return l;
  const int64_t x = p.x_mm, z = p.z_mm;
  // sqrt(x^2 + z^2) in 1/16 mm (x^2 + z^2 < 2^53, times 2^8 < 2^61).
  const int64_t ground_q4 = static_cast<int64_t>(IsqrtRound64(static_cast<uint64_t>(x * x + z * z) << 8));
  // |atan2| <= 90 deg here (z > 0, ground > 0): the Q8 values fit int16.
  l.pan = AngleQ8::FromRaw(static_cast<int16_t>(RoundingShiftRight(int64_t{Atan2DegQ16(x, z)}, 8)));
  l.tilt = AngleQ8::FromRaw(
      static_cast<int16_t>(RoundingShiftRight(int64_t{Atan2DegQ16(-16 * int64_t{p.y_mm}, ground_q4)}, 8)));
  return l;
}

Status PoseEstimator::EstimateFromPattern(std::span<const uint8_t> pattern, PoseEstimate* out,
                                          const PointMm* centre) const {
  if (model_ == nullptr) return Status::kNotInitialised;
  if (out == nullptr) return Status::kInvalidArgument;
  if (pattern.size() < static_cast<size_t>(model_->inputs())) return Status::kCapacityExceeded;
  PoseEstimate e;
  for (int32_t a = 0; a < kPoseAngles; ++a) {
    const PoseAngle angle = static_cast<PoseAngle>(a);
    if (!model_->has(angle)) continue;
    HPE_RETURN_IF_ERROR(RunMlp(model_->network(angle), pattern, *kernels_, &e.output_q15[a], &e.angle[a]));
    e.has[a] = true;
  }
  if (model_->line_of_sight()) {
    if (centre != nullptr) {
      const LineOfSight l = LineOfSightOf(*centre);
      const int32_t pan = static_cast<int32_t>(PoseAngle::kPan), tilt = static_cast<int32_t>(PoseAngle::kTilt);
      e.angle[pan] = AngleQ8::FromRaw(SaturateCast<int16_t>(int32_t{e.angle[pan].raw()} - l.pan.raw()));
      e.angle[tilt] = AngleQ8::FromRaw(SaturateCast<int16_t>(int32_t{e.angle[tilt].raw()} - l.tilt.raw()));
    } else {
      e.relative = true;
    }
  }
  *out = e;
  return Status::kOk;
}

Status PoseEstimator::Estimate(std::span<const HeadSample> head, PoseEstimate* out, PatternStats* stats,
                               const PointMm* centre) {
  if (model_ == nullptr) return Status::kNotInitialised;
  if (out == nullptr) return Status::kInvalidArgument;
  const std::span<uint8_t> buf(pattern_, static_cast<size_t>(model_->inputs()));
  pattern_size_ = 0;
  HPE_RETURN_IF_ERROR(builder_.Build(head, model_->variant(), buf, stats, centre));
  pattern_size_ = model_->inputs();
  return EstimateFromPattern(buf, out, centre);
}

}  // namespace hpe::pose
