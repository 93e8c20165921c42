#include "engine/pipeline/pipeline.h"

#include "engine/core/rounding.h"

namespace hpe::pipeline {

const char* TrackStatusName(TrackStatus s) {
  switch (s) {
    case TrackStatus::kNoPerson: return "no_person";
    case TrackStatus::kSearching: return "searching";
    case TrackStatus::kTracking: return "tracking";
  }
  return "unknown";
}

namespace {

constexpr size_t kImageBytes = static_cast<size_t>(kMaxImageWidth) * kMaxImageHeight;
constexpr size_t kHalfBytes = static_cast<size_t>(kMaxImageWidth / 2) * (kMaxImageHeight / 2);
// Rectified pair, disparity, rectified colour; the half-size pair and disparity.
constexpr size_t kFrameBytes = 2 * kImageBytes + sizeof(int16_t) * kImageBytes + sizeof(Rgb888) * kImageBytes +
                               2 * kHalfBytes + sizeof(int16_t) * kHalfBytes;
constexpr size_t kHeadPointBytes = sizeof(HeadSample) * Pipeline::kMaxHeadPoints;

constexpr StageMemory kStages[Pipeline::kPlanRows - 1] = {
    {"stereo", stereo::StereoMatcher::PersistentBytes(), stereo::StereoMatcher::ScratchBytes(),
     "matcher state | prefiltered pair, census rings, column sums, census cost ring, speckle queue"},
    {"face.detect", face::FaceDetector::PersistentBytes(), face::FaceDetector::ScratchBytes(),
     "compiled cascade | pyramid level, integral + squared integral, candidates, grouping, depth gate cells"},
    {"face.track", face::FaceTracker::PersistentBytes(), face::FaceTracker::ScratchBytes(),
     "skin model, head mask, silhouette cells, blob table, neck cuts | probability map, closing, blob labels, row profile"},
    {"pose", sizeof(pose::PoseEstimator) + sizeof(filter::PoseFilter) + sizeof(filter::LookingDetector), 0,
     "pattern, network view, Kalman states, looking flag (the weights stay in the model blob)"},
    {"frame", kFrameBytes, 0, "rectified left and right, disparity (int16, 1/16 px), rectified colour; the half-size search pair and disparity"},
    {"head points", kHeadPointBytes + stereo::DepthTable::kBytes, 0, "the head's samples (mm, pixel, gray), depth per disparity"},
    {"arena", Pipeline::kArenaBytes, 0, "the scratch column above, one stage after the other: the largest"},
};

constexpr size_t StagesBytes() {
  size_t n = 0;
  for (const StageMemory& m : kStages) n += m.persistent_bytes;
  return n;
}

// The plan accounts for every large member; what it does not name (the
// configuration, tracking state, detections, padding) is small.
static_assert(sizeof(Pipeline) >= StagesBytes() && sizeof(Pipeline) - StagesBytes() < 64 * 1024);
static_assert(Pipeline::kArenaBytes >= stereo::StereoMatcher::ScratchBytes() &&
              Pipeline::kArenaBytes >= face::FaceDetector::ScratchBytes() &&
              Pipeline::kArenaBytes >= face::FaceTracker::ScratchBytes());

// The budget of issue 10: 12 MiB at 640x480, 3.5 MiB at 320x240, with room
// left for the pose stage.
static_assert(kMaxImageWidth * kMaxImageHeight > 320 * 240 ? sizeof(Pipeline) <= 12u * 1024 * 1024
                                                           : sizeof(Pipeline) <= 3584u * 1024);

constexpr StageMemory kPlan[Pipeline::kPlanRows] = {
    kStages[0], kStages[1], kStages[2], kStages[3], kStages[4], kStages[5], kStages[6],
    {"pipeline", sizeof(Pipeline) - StagesBytes(), 0, "configuration, tracking state, detections, clock"},
};

}  // namespace

std::span<const StageMemory> Pipeline::MemoryPlan() { return std::span<const StageMemory>(kPlan, kPlanRows); }

Status PipelineConfig::Validate() const {
  HPE_RETURN_IF_ERROR(stereo::ValidateParams(stereo));
  HPE_RETURN_IF_ERROR(face::ValidateDetectParams(detect));
  HPE_RETURN_IF_ERROR(face.Validate());
  if (roi_margin_heads < 0 || roi_margin_heads > 8 || roi_above_pct < 0 || roi_above_pct > 100 || roi_side_pct < 0 ||
      roi_side_pct > 100) {
    return Status::kInvalidArgument;
  }
  if (!seed_detector && !face.depth_fallback) return Status::kInvalidArgument;  // nothing would find a head
  if (near_mm < 100 || near_mm > 20000 || far_mm <= near_mm || far_mm > 20000) return Status::kInvalidArgument;
  if (near_fallback_mm != 0 && (near_fallback_mm < 100 || near_fallback_mm >= near_mm)) return Status::kInvalidArgument;
  if (narrow_after_frames < 1 || narrow_after_frames > 10000 || widen_after_frames < 1 || widen_after_frames > 10000) {
    return Status::kInvalidArgument;
  }
  HPE_RETURN_IF_ERROR(looking.Validate());
  if (turn_gate < 0 || turn_gate > 64) return Status::kInvalidArgument;
  if (detect_roi_margin_pct < 0 || detect_roi_margin_pct > 800 || full_detect_every < 1 || full_detect_every > 1000 ||
      detect_roi_every < 1 || detect_roi_every > 16 ||
      scan_frames < 1 || scan_frames > face::kMaxScanParts || detect_roi_min_face_mm < 10 ||
      detect_roi_max_face_mm > 2000 || detect_roi_min_face_mm >= detect_roi_max_face_mm) {
    return Status::kInvalidArgument;
  }
  return Status::kOk;
}

namespace {

// The model's noise per angle (hpe train measured it); the filter's defaults
// for an angle the model has no network for.
filter::KalmanParams NoiseOf(const pose::PoseModel& m, pose::PoseAngle a, int32_t turn_gate) {
  filter::KalmanParams k;
  k.fade_gate_q8 = static_cast<uint32_t>(turn_gate) * 256u;
  if (m.has(a)) {
    k.q_q8 = m.noise(a).q_q8;
    k.r_q8 = m.noise(a).r_q8;
    k.reset_after_frames = m.noise(a).reset_after_frames;
  }
  return k;
}

// The matcher for the stereo region around a tracked head.
stereo::MatcherParams RegionParams(const stereo::MatcherParams& p, const PipelineConfig& c) {
  stereo::MatcherParams r = p;
  r.lr_claimants_inside_roi = c.region_claimants_inside;
  return r;
}

// The matcher for the half-size pair: half the range (the nearest disparity
// rounded down to whole half-size pixels, so 0..95 px becomes 0..47), the
// block's footprint halved (odd, at least 5: 9 -> 5; a 9-pixel block on the
// half-size pair fattens the silhouette of a far person until it fails the
// body model: measured on three rendered tuning sets, 5 found 1070 of 1080
// heads, 7 1062, 9 1058, full-size stereo 1065), a quarter of the speckle
// area.
stereo::MatcherParams HalfSizeParams(const stereo::MatcherParams& p) {
  stereo::MatcherParams h = p;
  // >> 1 rounds toward minus infinity (C++20), also for a negative min_disparity.
  const int32_t lo = p.min_disparity >> 1, hi = (p.min_disparity + p.num_disparities - 1) >> 1;
  h.min_disparity = lo;
  h.num_disparities = Max(16, (hi - lo + 1 + 15) / 16 * 16);
  h.speckle_window = p.speckle_window / 4;
  h.block_size = Max(5, (p.block_size / 2) | 1);
  // SAD whatever the region's cost: the census window does not shrink with
  // the image (9x7 half-size pixels cover 18x14 of the frame), and with it the
  // silhouette of a far person blurs away (robot set at 320x240, census: 120 of
  // 160 heads and 3 in empty frames; with a SAD search 157 and none).
  h.cost = stereo::CostKind::kSad;
  return h;
}

}  // namespace

Status Pipeline::Init(const PipelineConfig& config, const stereo::Calibration* calibration,
                      const face::Cascade* cascade, const pose::PoseModel* model, NowMicrosFn clock,
                      void* clock_context) {
  if (calibration == nullptr || cascade == nullptr) return Status::kInvalidArgument;
  HPE_RETURN_IF_ERROR(config.Validate());
  PipelineConfig cfg = config;
  if (model != nullptr && cfg.stereo_cost_from_model) {
    cfg.stereo.cost = model->census_stereo() ? stereo::CostKind::kCensus : stereo::CostKind::kSad;
  }
  if (calibration->width > kMaxImageWidth || calibration->height > kMaxImageHeight) {
    return Status::kCapacityExceeded;
  }
  geometry_ = stereo::GeometryOf(*calibration);
  if (cfg.range_from_calibration) {
    HPE_RETURN_IF_ERROR(stereo::RangeForDepths(geometry_, cfg.near_mm, cfg.far_mm, &cfg.stereo));
  }
  has_near_range_ = false;
  if (cfg.range_from_calibration && cfg.near_fallback_mm > 0) {
    near_stereo_ = cfg.stereo;
    has_near_range_ = stereo::RangeForDepths(geometry_, cfg.near_fallback_mm, cfg.far_mm, &near_stereo_) == Status::kOk;
  }
  normal_nearest_mm_ = stereo::NearestDepthMm(geometry_, cfg.stereo);
  near_nearest_mm_ = has_near_range_ ? stereo::NearestDepthMm(geometry_, near_stereo_) : normal_nearest_mm_;
  wide_ = false;
  beyond_frames_ = lost_frames_ = 0;
  cfg.face.face_check.nearest_mm = stereo::NearestDepthMm(geometry_, cfg.stereo);
  // A face beyond the working distance is no person to track (a face-like
  // pattern on a far shelf passed the other checks and seeded the skin model).
  if (cfg.range_from_calibration) cfg.face.face_check.farthest_mm = cfg.far_mm;
  cfg.face.depth_head.unseen_left_px =
      Max(0, cfg.stereo.block_size / 2 + cfg.stereo.min_disparity + cfg.stereo.num_disparities - 1);
  HPE_RETURN_IF_ERROR(depth_.Init(geometry_));
  HPE_RETURN_IF_ERROR(matcher_.Init(cfg.stereo, &arena_.stereo));
  HPE_RETURN_IF_ERROR(region_matcher_.Init(RegionParams(cfg.stereo, cfg), &arena_.stereo));
  // Too small an image to halve: full size.
  use_coarse_ = cfg.coarse_search && calibration->width >= 128 && calibration->height >= 96;
  if (use_coarse_) HPE_RETURN_IF_ERROR(coarse_.Init(HalfSizeParams(cfg.stereo), &arena_.stereo));
  use_confirm_ = use_coarse_ && cfg.confirm_coarse_heads;
  if (use_confirm_) HPE_RETURN_IF_ERROR(confirm_matcher_.Init(RegionParams(cfg.stereo, cfg), &arena_.confirm.stereo));
  HPE_RETURN_IF_ERROR(detector_.Init(cascade, cfg.detect, &arena_.detect));
  // A model cuts its heads as its training heads were cut.
  if (model != nullptr) cfg.face.silhouette_cut = model->silhouette_cut();
  HPE_RETURN_IF_ERROR(tracker_.Init(cfg.face, geometry_, &arena_.track));
  HPE_RETURN_IF_ERROR(detector_.SplitScales(calibration->width, calibration->height, cfg.scan_frames, scan_spans_,
                                            &scan_parts_));
  scan_next_ = 0;
  if (model != nullptr) {
    HPE_RETURN_IF_ERROR(estimator_.Init(model));
    filter::PoseFilterParams fp;
    fp.pan = NoiseOf(*model, pose::PoseAngle::kPan, cfg.turn_gate);
    fp.tilt = NoiseOf(*model, pose::PoseAngle::kTilt, cfg.turn_gate);
    fp.roll = NoiseOf(*model, pose::PoseAngle::kRoll, cfg.turn_gate);
    HPE_RETURN_IF_ERROR(filter_.Init(fp));  // a model whose noise is out of range is refused
    if (!model->has(pose::PoseAngle::kPan) || !model->has(pose::PoseAngle::kTilt)) return Status::kUnsupported;
  }
  HPE_RETURN_IF_ERROR(looking_.Init(config.looking));
  model_ = model;
  config_ = cfg;
  calib_ = calibration;
  clock_ = clock;
  clock_context_ = clock_context;
  width_ = calibration->width;
  height_ = calibration->height;
  frame_ = 0;
  have_last_head_ = false;
  last_head_z_mm_ = 0;
  if (has_near_range_) HPE_RETURN_IF_ERROR(UseRange(true));  // searching: nobody tracked yet
  initialised_ = true;
  return Status::kOk;
}

namespace {

// `box` grown by mx on the left and right, `above` above and `below` below,
// clipped to the w x h image.
Rect GrownInside(const Rect& box, int32_t mx, int32_t above, int32_t below, int32_t w, int32_t h) {
  const int32_t x0 = Max(box.x - mx, 0), y0 = Max(box.y - above, 0);
  const int32_t x1 = Min(box.x + box.w + mx, w), y1 = Min(box.y + box.h + below, h);
  return Rect{x0, y0, x1 - x0, y1 - y0};
}

}  // namespace

Rect Pipeline::StereoRegion() const {
  const int32_t m = config_.roi_margin_heads;
  const Rect& h = last_head_;
  return GrownInside(h, m * h.w * config_.roi_side_pct / 100, m * h.h * config_.roi_above_pct / 100, m * h.h, width_,
                     height_);
}

Rect Pipeline::DetectRegion() const {
  const Rect& h = last_head_;
  const int32_t m = config_.detect_roi_margin_pct * Max(h.w, h.h) / 100;
  return GrownInside(h, m, m, m, width_, height_);
}

void Pipeline::CollectHeadPoints(const Rect& head, int32_t area, const pose::PointMm& centre) {
  const pose::SampleRegion region = model_ != nullptr ? model_->sample_region() : config_.samples;
  const bool band = region == pose::SampleRegion::kHeadBand;
  Rect box = head;
  int32_t z_lo = 0, z_hi = -1;  // empty band: the mask alone
  if (band) {
    // The head box widened by a quarter each side, joined with the 260 x 340
    // mm window on the head's centre (a centred-window pattern's 240 x 320
    // with a margin), both inside the image.
    const int32_t z = centre.z_mm;
    const int32_t uc = geometry_.cx_q4 / 16 + PixelsOfMm(geometry_, centre.x_mm, z);
    const int32_t vc = geometry_.cy_q4 / 16 + PixelsOfMm(geometry_, centre.y_mm, z);
    const int32_t hw = PixelsOfMm(geometry_, 130, z), hh = PixelsOfMm(geometry_, 170, z);
    const int32_t x0 = Max(0, Min(head.x - head.w / 4, uc - hw));
    const int32_t x1 = Min(width_, Max(head.x + head.w + head.w / 4, uc + hw));
    const int32_t y0 = Max(0, Min(head.y, vc - hh)), y1 = Min(height_, Max(head.y + head.h, vc + hh));
    box = Rect{x0, y0, Max(0, x1 - x0), Max(0, y1 - y0)};
    area = box.w * box.h;
    z_lo = z - pose::kBandNearMm;
    z_hi = z + pose::kBandFarMm;
  }
  point_step_ = 1;
  while (area / (point_step_ * point_step_) > kMaxHeadPoints) ++point_step_;
  num_points_ = 0;
  const ConstGrayView mask = tracker_.head_mask();
  const ImageView<const int16_t> d = disparity();
  const ConstGrayView gray = rectified_left();
  for (int32_t y = box.y; y < box.y + box.h && num_points_ < kMaxHeadPoints; y += point_step_) {
    const uint8_t* m = mask.Row(y);
    const int16_t* dr = d.Row(y);
    const uint8_t* g = gray.Row(y);
    for (int32_t x = box.x; x < box.x + box.w && num_points_ < kMaxHeadPoints; x += point_step_) {
      if (dr[x] <= 0) continue;  // kInvalidDisparity is negative
      const int32_t z = depth_.DepthMm(dr[x]);
      if (m[x] == 0 && (z < z_lo || z > z_hi)) continue;
      HeadSample& p = points_[num_points_++];
      p.z_mm = z;
      p.x_mm = CameraMm(geometry_, 16 * x, geometry_.cx_q4, z);
      p.y_mm = CameraMm(geometry_, 16 * y, geometry_.cy_q4, z);
      p.u = static_cast<int16_t>(x);
      p.v = static_cast<int16_t>(y);
      p.gray = g[x];
    }
  }
}

Status Pipeline::Process(ConstGrayView first, ConstGrayView second, ConstRgbView colour, int64_t timestamp_us,
                         PoseResult* out) {
  if (!initialised_) return Status::kNotInitialised;
  if (out == nullptr) return Status::kInvalidArgument;
  if (!colour.IsValid() || colour.width() != width_ || colour.height() != height_) return Status::kInvalidArgument;
  PoseResult r;
  r.wide_range = wide_;
  r.frame = frame_++;
  r.timestamp_us = timestamp_us;
  const int64_t t0 = Now();

  const GrayView left(left_, width_, height_), right(right_, width_, height_);
  HPE_RETURN_IF_ERROR(stereo::RectifyStereo(*calib_, first, second, left, right));
  if (!calib_->rectified_input) {
    const RgbView rectified(colour_, width_, height_);
    HPE_RETURN_IF_ERROR(stereo::RectifyColour(*calib_, colour, rectified));
    colour = ConstRgbView(rectified);
  }
  const int64_t t1 = Now();

  const ImageView<int16_t> disp(disparity_, width_, height_);
  // A whole-frame detection needs the whole disparity map for its depth
  // checks; a detection around the tracked head only needs the head's region.
  const bool seek = config_.seed_detector && tracker_.NeedsDetections();
  const bool detect_roi = seek && have_last_head_ && config_.detect_roi_margin_pct > 0 &&
                          r.frame % static_cast<uint32_t>(config_.full_detect_every) != 0;
  const bool detect = seek && (!detect_roi || r.frame % static_cast<uint32_t>(config_.detect_roi_every) == 0);
  const bool use_roi = have_last_head_ && config_.roi_margin_heads > 0 && (!detect || detect_roi);
  Rect face_region;
  if (use_roi) {
    // Outside the region nothing is known this frame.
    for (size_t i = 0; i < static_cast<size_t>(width_) * height_; ++i) disparity_[i] = stereo::kInvalidDisparity;
    const Rect roi = StereoRegion();
    face_region = roi;
    HPE_RETURN_IF_ERROR(region_matcher_.Compute(left, right, disp, GrayView(), &roi));
    r.stereo_roi = true;
    r.stereo_pixels = roi.w * roi.h;
  } else if (use_coarse_) {
    HPE_RETURN_IF_ERROR(CoarseStereo(left, right));
    r.stereo_coarse = true;
    r.stereo_pixels = (width_ / 2) * (height_ / 2);
  } else {
    HPE_RETURN_IF_ERROR(matcher_.Compute(left, right, disp, GrayView(), nullptr));
    r.stereo_pixels = width_ * height_;
  }
  const int64_t t2 = Now();

  int32_t nboxes = 0;  // detections handed to the tracker
  if (detect) {
    const Rect region = detect_roi ? DetectRegion() : Rect{0, 0, width_, height_};
    ConstGrayView view;
    HPE_RETURN_IF_ERROR(ConstGrayView(left).Sub(region.x, region.y, region.w, region.h, &view));
    face::ScaleSpan scales;
    if (!detect_roi && scan_parts_ > 1) {
      r.scan_part = scan_next_;
      scales = scan_spans_[scan_next_];
      scan_next_ = (scan_next_ + 1) % scan_parts_;
    } else if (detect_roi && last_head_z_mm_ > 0) {
      // Around the tracked head only the scales of a face at its depth.
      scales = detector_.SpanForWidths(PixelsOfMm(geometry_, config_.detect_roi_min_face_mm, last_head_z_mm_),
                                       PixelsOfMm(geometry_, config_.detect_roi_max_face_mm, last_head_z_mm_));
    }
    // The whole frame's scan skips the windows where the depth allows no face
    // of their size (the scan around a tracked head has only such scales).
    face::DepthGate gate;
    const bool gated = config_.detect_depth_gate && !detect_roi;
    if (gated) {
      gate.disparity = ImageView<const int16_t>(disparity_, width_, height_);
      gate.x0 = region.x;
      gate.y0 = region.y;
      gate.baseline_um = geometry_.baseline_um;
      gate.min_face_mm = config_.detect_roi_min_face_mm;
      gate.max_face_mm = config_.detect_roi_max_face_mm;
      // A pixel short of the nearest disparity the matcher can give, and the
      // window widths that could be a face nearer than it (FaceCheckParams:
      // such a face has no measured disparity).
      const int32_t nearest_mm = wide_ ? near_nearest_mm_ : normal_nearest_mm_;
      gate.saturated_q4 = Max(1, DisparityQ4(geometry_, nearest_mm) - stereo::kDisparityOne);
      gate.unknown_width_px = Min(kMaxImageWidth, PixelsOfMm(geometry_, config_.face.face_check.typical_face_width_mm,
                                                             nearest_mm));
    }
    HPE_RETURN_IF_ERROR(detector_.Detect(view, &detections_, scales, gated ? &gate : nullptr));
    for (int32_t i = 0; i < detections_.count; ++i) {  // back to whole-image coordinates
      detections_.faces[i].x += region.x;
      detections_.faces[i].y += region.y;
    }
    r.detector_ran = true;
    r.detector_roi = detect_roi;
    r.faces_detected = detections_.count;
    nboxes = detections_.count;
  }
  const int64_t t3 = Now();

  face::FaceResult fr;
  HPE_RETURN_IF_ERROR(tracker_.Process(colour, DisparityView{disparity(), stereo::kInvalidDisparity},
                                       std::span<const Rect>(detections_.faces, static_cast<size_t>(nboxes)), &fr,
                                       use_roi ? &face_region : nullptr));
  if (fr.head_found && r.stereo_coarse && use_confirm_) {
    bool held = false;
    HPE_RETURN_IF_ERROR(ConfirmAtFullSize(left, right, Rect{fr.blob.x, fr.blob.y, fr.blob.w, fr.blob.h}, &held));
    r.coarse_head_checked = true;
    if (!held) {
      tracker_.RefuseLastHead();
      fr.head_found = false;
      fr.state = tracker_.skin_model().valid() ? face::FaceState::kTracking : face::FaceState::kSearching;
      r.coarse_head_refused = true;
    }
  }
  const int64_t t4 = Now();

  r.model_built = fr.model_built;
  r.nearer_than_range = fr.nearer_than_range;
  if (fr.head_found) {
    r.status = TrackStatus::kTracking;
    r.head_found = true;
    r.head_source = fr.source;
    r.silhouette_cut = fr.silhouette_cut;
    r.head_box = Rect{fr.blob.x, fr.blob.y, fr.blob.w, fr.blob.h};  // the blob's box
    r.mask_pixels = fr.blob.area;
    r.head_x_mm = fr.head.centre_x_mm;
    r.head_y_mm = fr.head.centre_y_mm;
    r.head_z_mm = fr.head.centre_z_mm;
    r.confidence = fr.head.confidence;
    CollectHeadPoints(r.head_box, r.mask_pixels, pose::PointMm{r.head_x_mm, r.head_y_mm, r.head_z_mm});
    r.head_points = num_points_;
    last_head_ = r.head_box;
    last_head_z_mm_ = r.head_z_mm;
    have_last_head_ = true;
  } else {
    num_points_ = 0;
    r.status = fr.state == face::FaceState::kTracking ? TrackStatus::kSearching : TrackStatus::kNoPerson;
    have_last_head_ = false;
  }
  HPE_RETURN_IF_ERROR(EstimatePose(&r));
  UpdateRange(r);
  const int64_t t5 = Now();

  r.rectify_us = static_cast<int32_t>(t1 - t0);
  r.stereo_us = static_cast<int32_t>(t2 - t1);
  r.detect_us = static_cast<int32_t>(t3 - t2);
  r.face_us = static_cast<int32_t>(t4 - t3);
  r.pose_us = static_cast<int32_t>(t5 - t4);
  r.total_us = static_cast<int32_t>(t5 - t0);
  *out = r;
  return Status::kOk;
}

void Pipeline::UpdateRange(const PoseResult& r) {
  if (!has_near_range_) return;
  const bool near = r.nearer_than_range || (r.head_found && r.head_z_mm <= config_.near_mm + config_.near_mm / 8);
  lost_frames_ = r.head_found ? 0 : lost_frames_ + 1;
  beyond_frames_ = r.head_found && !near ? beyond_frames_ + 1 : 0;
  // The ranges were checked at Init: switching cannot fail.
  if (wide_ && beyond_frames_ >= config_.narrow_after_frames) {
    (void)UseRange(false);
  } else if (!wide_ && (near || lost_frames_ >= config_.widen_after_frames)) {
    (void)UseRange(true);
  }
}

Status Pipeline::CoarseStereo(ConstGrayView left, ConstGrayView right) {
  const int32_t hw = width_ / 2, hh = height_ / 2;
  auto halve = [&](ConstGrayView src, uint8_t* dst) {
    for (int32_t y = 0; y < hh; ++y) {
      const uint8_t* a = src.Row(2 * y);
      const uint8_t* b = src.Row(2 * y + 1);
      uint8_t* o = dst + static_cast<ptrdiff_t>(y) * hw;
      for (int32_t x = 0; x < hw; ++x) {
        o[x] = static_cast<uint8_t>((a[2 * x] + a[2 * x + 1] + b[2 * x] + b[2 * x + 1] + 2) >> 2);
      }
    }
  };
  halve(left, half_left_);
  halve(right, half_right_);
  const ImageView<int16_t> half(half_disparity_, hw, hh);
  HPE_RETURN_IF_ERROR(coarse_.Compute(ConstGrayView(half_left_, hw, hh), ConstGrayView(half_right_, hw, hh), half,
                                      GrayView(), nullptr));
  for (int32_t y = 0; y < height_; ++y) {
    const int16_t* src = half_disparity_ + static_cast<ptrdiff_t>(Min(y / 2, hh - 1)) * hw;
    int16_t* dst = disparity_ + static_cast<ptrdiff_t>(y) * width_;
    for (int32_t x = 0; x < width_; ++x) {
      const int16_t v = src[Min(x / 2, hw - 1)];
      dst[x] = v == stereo::kInvalidDisparity ? v : static_cast<int16_t>(2 * v);
    }
  }
  return Status::kOk;
}

int32_t Pipeline::MaskMedian(const Rect& box, int32_t* valid, int32_t* mask_pixels) {
  uint32_t* hist = arena_.confirm.histogram;
  constexpr int32_t kTop = stereo::DepthTable::kMaxD16;
  for (int32_t v = 0; v <= kTop; ++v) hist[v] = 0;
  const ConstGrayView mask = tracker_.head_mask();
  int32_t n = 0, m = 0;
  for (int32_t y = box.y; y < box.y + box.h; ++y) {
    const uint8_t* mr = mask.Row(y);
    const int16_t* d = disparity_ + static_cast<ptrdiff_t>(y) * width_;
    for (int32_t x = box.x; x < box.x + box.w; ++x) {
      if (mr[x] == 0) continue;
      ++m;
      if (d[x] <= 0) continue;  // kInvalidDisparity is negative
      ++hist[Min<int32_t>(d[x], kTop)];
      ++n;
    }
  }
  *valid = n;
  *mask_pixels = m;
  if (n == 0) return -1;
  int32_t acc = 0;
  for (int32_t v = 0; v <= kTop; ++v) {
    acc += static_cast<int32_t>(hist[v]);
    if (acc >= (n + 1) / 2) return v;
  }
  return kTop;
}

Status Pipeline::ConfirmAtFullSize(ConstGrayView left, ConstGrayView right, const Rect& box, bool* held) {
  *held = false;
  const Rect b = GrownInside(box, 0, 0, 0, width_, height_);
  if (b.w <= 0 || b.h <= 0) return Status::kOk;
  int32_t coarse_valid = 0, full_valid = 0, mask_pixels = 0;
  const int32_t coarse = MaskMedian(b, &coarse_valid, &mask_pixels);
  const ImageView<int16_t> disp(disparity_, width_, height_);
  HPE_RETURN_IF_ERROR(confirm_matcher_.Compute(left, right, disp, GrayView(), &b));
  const int32_t full = MaskMedian(b, &full_valid, &mask_pixels);
  if (coarse < 0 || full < 0 || 4 * full_valid < mask_pixels) return Status::kOk;
  const int32_t tolerance = Max<int32_t>(stereo::kDisparityOne, coarse / 8);
  *held = full >= coarse - tolerance && full <= coarse + tolerance;
  return Status::kOk;
}

Status Pipeline::UseRange(bool wide) {
  const stereo::MatcherParams& p = wide ? near_stereo_ : config_.stereo;
  HPE_RETURN_IF_ERROR(matcher_.Init(p, &arena_.stereo));
  HPE_RETURN_IF_ERROR(region_matcher_.Init(RegionParams(p, config_), &arena_.stereo));
  if (use_coarse_) HPE_RETURN_IF_ERROR(coarse_.Init(HalfSizeParams(p), &arena_.stereo));
  if (use_confirm_) HPE_RETURN_IF_ERROR(confirm_matcher_.Init(RegionParams(p, config_), &arena_.confirm.stereo));
  const int32_t nearest = wide ? near_nearest_mm_ : normal_nearest_mm_;
  tracker_.SetRange(nearest, Max(0, p.block_size / 2 + p.min_disparity + p.num_disparities - 1));
  wide_ = wide;
  beyond_frames_ = lost_frames_ = 0;
  return Status::kOk;
}

Status Pipeline::EstimatePose(PoseResult* r) {
  if (model_ == nullptr) return Status::kOk;
  bool measured = false;
  if (r->head_found) {
    pose::PoseEstimate e;
    const pose::PointMm centre{r->head_x_mm, r->head_y_mm, r->head_z_mm};
    const Status s = estimator_.Estimate(head_points(), &e, nullptr, &centre);
    if (s == Status::kOk) {
      measured = true;
      r->pose_valid = true;
      r->has_roll = e.has[static_cast<int32_t>(pose::PoseAngle::kRoll)];
      r->pan_raw = e.angle[static_cast<int32_t>(pose::PoseAngle::kPan)];
      r->tilt_raw = e.angle[static_cast<int32_t>(pose::PoseAngle::kTilt)];
      r->roll_raw = e.angle[static_cast<int32_t>(pose::PoseAngle::kRoll)];
      HPE_RETURN_IF_ERROR(r->has_roll ? filter_.Update(r->timestamp_us, r->pan_raw, r->tilt_raw, r->roll_raw)
                                      : filter_.UpdatePanTilt(r->timestamp_us, r->pan_raw, r->tilt_raw));
    } else if (s != Status::kNoData) {  // too few samples for a pattern: a frame without a pose
      return s;
    }
  }
  if (!measured) HPE_RETURN_IF_ERROR(filter_.Predict(r->timestamp_us));
  r->filtered_valid = filter_.valid();
  if (r->filtered_valid) {
    r->pan = filter_.pan().angle();
    r->tilt = filter_.tilt().angle();
    if (filter_.roll().valid()) r->roll = filter_.roll().angle();
  }
  // Looking needs this frame's head (its position) and a filtered direction.
  if (measured && r->filtered_valid) {
    filter::GazeInput g;
    g.pan = r->pan;
    g.tilt = r->tilt;
    g.x_mm = r->head_x_mm;
    g.y_mm = r->head_y_mm;
    g.z_mm = r->head_z_mm;
    r->looking_at_robot = looking_.Update(g);
  } else {
    r->looking_at_robot = looking_.UpdateNoPose();
  }
  r->off_axis_deg_q8 = looking_.last_off_axis_deg_q8();
  return Status::kOk;
}

}  // namespace hpe::pipeline
