// The pose model blob (BlobKind::kMlp, payload version 1) and the estimator
// that runs its networks on a head.
//
// Payload v1, little-endian, no padding, every field read through ByteReader
// (no alignment assumed):
//   off size field
//     0    1 variant             PatternVariant (0 gray+depth, 1 gray, 2 depth)
//     1    1 networks            bit 0 pan, bit 1 tilt, bit 2 roll; >= 1 bit, bits 3..7 zero
//     2    2 inputs              = PatternInputs(variant)
//     4    1 pattern grid        PatternGrid        } the PatternParams the
//     5    1 pattern cell rule   CellRule           } networks were trained
//     6    2 box_trim_per_mille                     } with (pattern.h; the
//     8    2 depth_trim_per_mille                   } ranges there are
//    10    2 depth_span_mm                          } checked)
//    12    2 min_samples                            }
//    14    1 empty_depth                            }
//    15    1 empty_gray                             }
//    16    2 provenance_bytes    <= kMaxProvenanceBytes
//    18    2 flags               bit 0 fill_holes; bit 1 line of sight; bit 2 the
//                                head band (SampleRegion, below); bit 3
//                                fill_spans; bit 4 centred_window; bit 5
//                                silhouette cut (below); bit 6 census
//                                stereo (below); bits 7..15 zero
//    20      then per network present, in the order pan, tilt, roll:
//          2 hidden              [1, kMaxHidden]
//          2 reserved            0
//          2 angle_at_0_q8       int16 AngleQ8: the angle of output 0  } must differ
//          2 angle_at_1_q8       int16 AngleQ8: the angle of output 1  }
//          4 q_q8                Kalman process noise: spectral density of white angular
//                                acceleration, deg^2/s^3, Q24.8 (unsigned)
//          4 r_q8                Kalman measurement variance, deg^2, Q24.8 (unsigned)
//          4 reset_after_frames  the filter resets after this many frames without a measurement
//          4 b2                  int32   } output layer (mlp.h)
//          4 m2                  int32, [0, 2^31)
//          1 s2                  int8, [-31, 30]
//          3 reserved            0
//          4*hidden b1           int32
//          4*hidden m1           int32, each [0, 2^31)
//          2*hidden w2           int16
//          1*hidden s1           int8, each [-31, 30]
//          hidden*inputs w1      int8, row-major (row j = hidden unit j): viewed, not copied
//      then provenance_bytes of text (training command, dataset, date; UTF-8, no NUL byte)
//   and nothing after it.
// The filter fields are carried, not interpreted, here: engine/filter checks them.
//
// Line of sight (flag bit 1): the pan and tilt networks were trained on the
// angles relative to the line from the camera to the head's centre (what the
// head's pattern shows: a head at image right looking parallel to the optical
// axis shows the camera its right cheek, like a head turned by the line's
// angle). Estimate then subtracts LineOfSightOf(centre) to give the camera-frame
// angles of the README's convention. Without the bit the networks' outputs are
// camera-frame angles already. Roll is never corrected.
//
// Samples (flag bit 2, SampleRegion): which of the head's pixels the pipeline
// gives the pattern builder (engine/pipeline's head_points()).
//
// Silhouette cut (flag bit 5): the networks were trained on heads cut out by
// the depth silhouette (face/depth_head.h) wherever it has one, also where
// colour found the head (face::FaceTrackerParams::silhouette_cut): a pipeline
// running the model cuts its heads so too.
//
// Census stereo (flag bit 6): the patterns' depths (and the heads cut from
// them) came from census disparities (stereo::CostKind::kCensus), without
// the bit from SAD: a pipeline running the model matches with the same cost
// (PipelineConfig::stereo_cost_from_model).
//
// Parse refuses, leaving the model as it was: container errors as ParseBlob
// reports them (kind must be kMlp, payload version 1); kCapacityExceeded for
// hidden > kMaxHidden or provenance longer than kMaxProvenanceBytes (this
// build's capacities); kMalformed for anything else that does not fit (unknown
// variant, network or pattern flag bits, inputs != PatternInputs(variant), bad
// pattern parameters, non-zero reserved bytes, multipliers or shifts out of range,
// equal angle ends, a NUL in the provenance, a payload shorter or longer than
// its fields).
//
// Ownership: a parsed model points into the blob's bytes (w1 and provenance);
// the caller keeps them alive and unchanged while the model is used.
#pragma once

#include <cstdint>
#include <span>

#include "engine/core/fixed_point.h"
#include "engine/core/geometry.h"
#include "engine/core/refusal.h"
#include "engine/core/status.h"
#include "engine/pose/mlp.h"
#include "engine/pose/pattern.h"

namespace hpe::pose {

enum class PoseAngle : uint8_t { kPan = 0, kTilt = 1, kRoll = 2 };
inline constexpr int32_t kPoseAngles = 3;
inline constexpr uint16_t kPoseModelPayloadVersion = 1;
inline constexpr int32_t kMaxProvenanceBytes = 2048;
inline constexpr size_t kPoseModelFixedBytes = 20;  // payload bytes before the first network
inline constexpr size_t kPoseNetworkFixedBytes = 32;  // bytes of a network before its arrays

// "pan", "tilt", "roll" ("?" otherwise). Never null.
const char* PoseAngleName(PoseAngle a);

// The head's pixels a pattern is built from.
enum class SampleRegion : uint8_t {
  // The tracker's head mask: the skin blob (grown to the crown), or the
  // depth silhouette's head, whichever found the head.
  kHeadMask = 0,
  // The mask's pixels and, in the head's box widened by a quarter of its
  // width on each side joined with the 260 x 340 mm window on the head's
  // centre, every pixel whose depth lies from kBandNearMm in front of the
  // head's centre depth to kBandFarMm behind it: the hair and the back of
  // the head as well, whichever cue found the head.
  kHeadBand = 1,
};
inline constexpr int32_t kBandNearMm = 160, kBandFarMm = 100;

// The direction of the line from the camera to `p` in the angle convention:
// pan = atan2(x, z), tilt = atan2(-y, sqrt(x^2 + z^2)) (AngleQ8, rounded to
// nearest; both 0 for z <= 0). A face at p turned by (pan, tilt) relative to
// the camera frame looks like one turned by (pan + los.pan, tilt + los.tilt)
// at the image centre; a face looking into the camera has (-los.pan, -los.tilt).
// |x|, |y|, |z| < 2^26.
struct LineOfSight {
  AngleQ8 pan, tilt;
};
LineOfSight LineOfSightOf(const PointMm& p);

struct FilterNoise {
  uint32_t q_q8 = 0;               // deg^2/s^3, Q24.8
  uint32_t r_q8 = 0;               // deg^2, Q24.8
  uint32_t reset_after_frames = 0;  // frames without a measurement
};

class PoseModel {
 public:
  // Parses a whole blob (container header + payload). See above.
  // why (optional): the field refused, with its value and range (core/refusal.h).
  Status Parse(std::span<const uint8_t> blob, Refusal* why = nullptr);

  bool parsed() const { return parsed_; }
  PatternVariant variant() const { return variant_; }
  int32_t inputs() const { return PatternInputs(variant_); }
  const PatternParams& pattern_params() const { return pattern_; }
  bool has(PoseAngle a) const { return has_[static_cast<int32_t>(a) % kPoseAngles]; }
  const QuantisedMlp& network(PoseAngle a) const { return nets_[static_cast<int32_t>(a) % kPoseAngles]; }
  const FilterNoise& noise(PoseAngle a) const { return noise_[static_cast<int32_t>(a) % kPoseAngles]; }
  // Pan and tilt networks trained relative to the line of sight (flag bit 1).
  bool line_of_sight() const { return line_of_sight_; }
  // The pixels the networks' patterns were built from (flag bit 2).
  SampleRegion sample_region() const { return region_; }
  // Trained on heads cut by the depth silhouette (flag bit 5).
  bool silhouette_cut() const { return silhouette_cut_; }
  // Trained on patterns from census disparities, not SAD's (flag bit 6).
  bool census_stereo() const { return census_stereo_; }
  std::span<const uint8_t> provenance() const { return provenance_; }

 private:
  bool parsed_ = false;
  PatternVariant variant_ = PatternVariant::kGrayDepth;
  PatternParams pattern_;
  bool line_of_sight_ = false;
  SampleRegion region_ = SampleRegion::kHeadMask;
  bool silhouette_cut_ = false;
  bool census_stereo_ = false;
  bool has_[kPoseAngles] = {};
  QuantisedMlp nets_[kPoseAngles];
  FilterNoise noise_[kPoseAngles];
  std::span<const uint8_t> provenance_;
};

// One frame's raw network outputs.
struct PoseEstimate {
  bool has[kPoseAngles] = {};         // the model has this angle's network
  // pan, tilt, roll (Q8.8 degrees, README's convention): the camera frame's,
  // or with `relative` the pan and tilt relative to the line of sight.
  AngleQ8 angle[kPoseAngles] = {};
  bool relative = false;              // a line-of-sight model run without a head centre
  int32_t output_q15[kPoseAngles] = {};  // the networks' outputs, 0..32768
};

class PoseEstimator {
 public:
  // Keeps a pointer to a parsed model (kNotInitialised if it is not parsed);
  // the model and its blob must outlive the estimator. The kernel set defaults
  // to the fastest this CPU runs (kernels::SimdMlpKernels()).
  Status Init(const PoseModel* model);
  Status Init(const PoseModel* model, const kernels::MlpKernelSet& k);

  // Runs every network of the model on a pattern of the model's variant
  // (pattern.size() >= model inputs, else kCapacityExceeded). For a
  // line-of-sight model, `centre` (the head's centre) turns pan and tilt into
  // camera-frame angles: angle - LineOfSightOf(*centre), saturated to AngleQ8;
  // without it they stay relative (out->relative).
  Status EstimateFromPattern(std::span<const uint8_t> pattern, PoseEstimate* out,
                             const PointMm* centre = nullptr) const;

  // Builds the model's pattern from the head's samples (PatternBuilder with
  // the model's PatternParams and `centre`; its statuses, e.g. kNoData, and
  // kInvalidArgument for a centred-window model without a centre) into the
  // estimator's own buffer (pattern()), then runs the networks as above.
  Status Estimate(std::span<const HeadSample> head, PoseEstimate* out, PatternStats* stats = nullptr,
                  const PointMm* centre = nullptr);

  // The pattern of the last successful Estimate (empty before).
  std::span<const uint8_t> pattern() const { return {pattern_, static_cast<size_t>(pattern_size_)}; }
  const kernels::MlpKernelSet& kernels() const { return *kernels_; }

 private:
  const PoseModel* model_ = nullptr;
  const kernels::MlpKernelSet* kernels_ = nullptr;
  PatternBuilder builder_;
  uint8_t pattern_[kMaxPatternInputs] = {};
  int32_t pattern_size_ = 0;
};

}  // namespace hpe::pose
