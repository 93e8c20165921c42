// The per-frame engine: owns every stage's static storage and the tracking
// state, and turns one stereo frame into a PoseResult (DESIGN.md section 5).
//
//   left, right (camera order) --rectify (calibration blob)--> rectified pair
//   --StereoMatcher--> disparity (1/16 px): the whole frame at half size
//   while searching (coarse_search), the region around the last head while
//   tracking (thesis chapter 5)
//   --FaceDetector (Viola-Jones, only while the skin model is missing; a
//     whole-frame scan spread over scan_frames frames)-->
//   --FaceTracker (depth check, skin LUT, closing, blobs, body model; the
//     head-and-shoulders depth silhouette when colour finds no head)--> head
//   (a head found on the half-size map: stereo at full size over its box,
//     kept only if its depth holds there; confirm_coarse_heads)
//   --PoseEstimator (2x24x32 pattern of the head's samples, int8 MLP per
//     angle)--> raw pan, tilt, roll --PoseFilter (Kalman, constant velocity;
//     predicts through frames without a pose)--> filtered angles
//   --LookingDetector (cone, hysteresis)--> looking at the robot
//
// Memory: one plan (Pipeline::MemoryPlan(), printed by `hpe info`). Each
// stage keeps its persistent state in the Pipeline; the stages' per-frame
// scratch (the matcher's workspace, the detector's pyramid and integral
// images, the tracker's colour images and blob labels) is one arena that
// they use one after the other in a frame. sizeof(Pipeline) is the plan's
// total (static_assert in pipeline.cpp): 8 633 552 bytes at 640x480, 3 516 592 at 320x240.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "engine/core/arena.h"
#include "engine/core/fixed_point.h"
#include "engine/core/geometry.h"
#include "engine/core/image_view.h"
#include "engine/core/status.h"
#include "engine/face/cascade.h"
#include "engine/face/detect.h"
#include "engine/face/face_tracker.h"
#include "engine/filter/kalman.h"
#include "engine/filter/looking.h"
#include "engine/pose/pose_model.h"
#include "engine/stereo/calibration.h"
#include "engine/stereo/reproject.h"
#include "engine/stereo/stereo_matcher.h"

namespace hpe::pipeline {

struct PipelineConfig {
  stereo::MatcherParams stereo;
  // With a pose model, stereo.cost is the model's (pose::PoseModel::
  // census_stereo(): the cost its training patterns were matched with);
  // false: stereo.cost as given.
  bool stereo_cost_from_model = true;
  // The working distance: with range_from_calibration, Init replaces the
  // matcher's min_disparity and num_disparities by the range that sees
  // near_mm .. far_mm with the calibration's camera (stereo::RangeForDepths:
  // 0..47 px, people from 0.99 m, for f = 515 px, B = 90 mm; searched all
  // the time, 0.6 m (0..79 px) costs head finding at the image's left edge
  // and with noisy ceilings, hence the switch below). false: stereo's range
  // as given (no switch). 100..20000 mm.
  bool range_from_calibration = true;
  int32_t near_mm = 1000, far_mm = 4000;
  // Near people: while no head is tracked (and when a face or head is
  // nearer than the range sees, PoseResult::nearer_than_range) the search
  // uses the wider range near_fallback_mm .. far_mm (0..95 px at 0.5 m for
  // the camera above); once the head has been beyond near_mm + 1/8 for
  // narrow_after_frames frames, the normal range, whose depth silhouette is
  // more robust, until the head is nearer again or lost for
  // widen_after_frames frames. 0 = off (also when the wider range would need
  // more than 128 disparities, or with range_from_calibration false).
  // 0 or 100..near_mm - 1; 1..10000 frames.
  int32_t near_fallback_mm = 500;
  int32_t narrow_after_frames = 3;
  int32_t widen_after_frames = 2;
  // The seed detector: faces from 24 px, and 2 neighbours instead of
  // OpenCV's 3, since every detection must also pass the depth check before
  // it seeds the skin model (measured on 4 rendered sets, 1920 frames with a
  // person: 62 % of them with a head instead of 54 %, 99.5 % of the heads on
  // the true head, none in empty frames).
  face::DetectParams detect = [] {
    face::DetectParams d;
    d.min_width = d.min_height = 24;
    d.min_neighbors = 2;
    return d;
  }();
  // face.silhouette_cut is set from the pose model when there is one
  // (pose::PoseModel::silhouette_cut()).
  face::FaceTrackerParams face;
  // false: no Viola-Jones seed, hence no skin model: the head comes from the
  // depth silhouette alone (face.depth_fallback must be on). For a gray-only
  // camera, or a board too slow for the detector's full-frame scans.
  bool seed_detector = true;
  // While a head is tracked without a skin model (from the depth
  // silhouette), the detector scans only the head's box grown on each side
  // by this percentage of its larger side, and the whole frame every
  // full_detect_every-th frame (a face elsewhere). 0 = always the whole
  // frame. 0..800; 1..1000. 50: measured against 100 on the demo and ten
  // rendered sets, and on four held-out ones (README, "Speed on the board").
  int32_t detect_roi_margin_pct = 50;
  int32_t full_detect_every = 8;
  // The scan around the tracked head runs every detect_roi_every-th frame
  // (frame number a multiple of it); the frames between rely on the
  // silhouette alone, and a face seen frontally seeds the skin model at most
  // detect_roi_every - 1 frames later. 1 = every frame. 1..16.
  int32_t detect_roi_every = 1;
  // Around the tracked head the detector scans only the scales of a face
  // this wide (mm) at the head's depth: the depth check's 100-250 mm, a
  // quarter wider each way (the raw windows that grouping averages scatter
  // around the face's box). 10..2000, min < max.
  int32_t detect_roi_min_face_mm = 75, detect_roi_max_face_mm = 312;
  // A whole-frame scan of the detector skips the windows over which this
  // frame's disparity allows no face of the window's size (of those same
  // 75..312 mm; face::DepthGate): the depth check would refuse them.
  bool detect_depth_gate = true;
  // A whole-frame scan is spread over this many whole-frame detections (the
  // consecutive frames of a search, or every full_detect_every-th frame while
  // tracking), each scanning a span of consecutive scales with about 1 /
  // scan_frames of the windows (FaceDetector::SplitScales); a still face is
  // met within scan_frames such frames. 1 = every scale every time. 1..16.
  int32_t scan_frames = 6;
  // While no head is tracked (no stereo region), stereo runs on the pair
  // halved in size (2x2 means, half the disparities: an eighth of the work)
  // and the map is doubled back to full size (each value twice, on 2x2
  // pixels): the depth silhouette, the face depth check and the skin blobs
  // of a search see it. Once a head is found, the region around it is
  // matched at full size. The half-size search matches with SAD whatever
  // stereo.cost is (the census window would not shrink with the image).
  // false: full-size stereo over the whole frame.
  bool coarse_search = true;
  // A head found on the half-size map is checked in the same frame: stereo
  // at full size over its box, and the head is kept only when at least a
  // quarter of its mask has a full-size disparity whose median is within an
  // eighth (and at least 1 px) of the half-size median; otherwise it is not
  // reported and the tracker forgets it (FaceTracker::RefuseLastHead). The
  // half-size matcher can give a textureless wall a depth the full-size one
  // refuses (a wall 5.1 m away taken for a head at 2.3 m).
  bool confirm_coarse_heads = true;
  // In the stereo region around a tracked head only the region's own pixels
  // take part in the left-right check (stereo::MatcherParams::
  // lr_claimants_inside_roi): num_disparities - 1 fewer columns on each side.
  bool region_claimants_inside = true;
  // While tracking, stereo runs only on the last head box grown by this many
  // head widths on each side (roi_side_pct of them) and head heights below
  // (for the body). 0 = always the full frame. 0..8.
  int32_t roi_margin_heads = 1;
  // Above the head the region reaches only this percentage of that margin:
  // what the stages look at above a head (the silhouette's and the face
  // check's background above it) lies within half a head height of its top.
  // 100 = a whole margin. 0..100.
  int32_t roi_above_pct = 50;
  // Beside the head the region reaches this percentage of that margin: 75
  // ends it 1.25 head widths from the head's centre, about 190-250 mm, where
  // the silhouette's side windows (150-260 mm beside the centre) end. Demo
  // tracking 16.6 -> 14.5 M aarch64 instructions a frame at 640x480, 5.3 ->
  // 4.9 at 320x240 (README, Board cost). 100 = a whole margin. 0..100.
  int32_t roi_side_pct = 75;
  // The angle filters' fading step for fast turns (filter/kalman.h
  // fade_gate): a pose whose normalised innovation exceeds this gate widens
  // the filter's covariance so that it follows the turn. 0 = off, 1..64.
  // Default 4 (two standard deviations): on the demo's quick turns the
  // filtered pan error falls from 11.2 to 8.4 degrees, on the rendered test
  // persons it moves by at most 0.1 (filter/README.md).
  int32_t turn_gate = 4;
  // Looking at the robot: the filtered face direction within this cone of
  // the line from the head to the camera (filter/looking.h).
  filter::LookingParams looking;
  // The head's samples (head_points(), the pose pattern's input) without a
  // pose model, e.g. when `hpe train` extracts patterns; with a model, the
  // model's own rule (pose::PoseModel::sample_region()) is used instead.
  pose::SampleRegion samples = pose::SampleRegion::kHeadMask;
  Status Validate() const;
};

enum class TrackStatus : uint8_t {
  kNoPerson = 0,   // no verified face, no skin model
  kSearching = 1,  // a skin model exists but no head this frame
  kTracking = 2,   // head found this frame
};

const char* TrackStatusName(TrackStatus s);

struct PoseResult {
  uint32_t frame = 0;        // counts Process() calls from 0
  int64_t timestamp_us = 0;  // as given
  TrackStatus status = TrackStatus::kNoPerson;
  bool head_found = false;
  face::HeadSource head_source = face::HeadSource::kNone;  // skin blob or depth silhouette
  bool silhouette_cut = false;  // found by colour, cut by the silhouette (face::FaceResult)
  Rect head_box;     // pixels, rectified left image
  int32_t mask_pixels = 0;    // area of the head mask
  int32_t head_points = 0;    // 3D points of the head this frame (Pipeline::head_points())
  // The head's centre, camera frame (x right, y down, z forward), mm: the middle
  // of the head box, behind the visible surface (face::HeadCandidate::centre_*).
  int32_t head_x_mm = 0, head_y_mm = 0, head_z_mm = 0;
  uint8_t confidence = 0;     // body-model fit, Q0.8
  // Pose stage. Angles in Q8.8 degrees, the README's convention (pan > 0:
  // face turned toward image right; tilt > 0: looking up; roll > 0: top of
  // the head toward image right), the same as `hpe synth`'s ground truth.
  // pose_valid: the networks ran on this frame's head (the *_raw angles).
  // filtered_valid: the Kalman filter has a state (pan, tilt, roll), also
  // while it predicts through frames without a pose. has_roll: the model has
  // a roll network (else roll_raw and roll stay 0).
  bool pose_valid = false;
  bool filtered_valid = false;
  bool has_roll = false;
  AngleQ8 pan_raw, tilt_raw, roll_raw, pan, tilt, roll;
  int32_t off_axis_deg_q8 = 0;    // filtered face direction vs the line to the camera, degrees Q24.8
  bool looking_at_robot = false;  // inside the cone, with hysteresis and a minimum of frames
  // Stage work of this frame.
  int32_t faces_detected = 0;     // Viola-Jones detections (0 when not run)
  bool detector_ran = false;
  bool detector_roi = false;      // on the tracked head's region only
  // The span of the spread whole-frame scan this frame ran (0 ..
  // scan_frames - 1; -1: every scale, or no whole-frame detection).
  int32_t scan_part = -1;
  bool model_built = false;       // a fresh skin model this frame
  bool stereo_roi = false;        // stereo ran on a region only
  bool stereo_coarse = false;     // stereo ran on the half-size pair (PipelineConfig::coarse_search)
  // A head found on the half-size map was checked at full size
  // (confirm_coarse_heads), and refused: it is not reported.
  bool coarse_head_checked = false;
  bool coarse_head_refused = false;
  // A face was detected nearer than the disparity range sees (its size says
  // so; the depth check cannot measure it), or the head's disparity is at
  // the range's end: step back, or a wider range (near_mm).
  bool nearer_than_range = false;
  // This frame searched the wider near range (near_fallback_mm).
  bool wide_range = false;
  int32_t stereo_pixels = 0;      // pixels whose disparity was computed
  // Per-stage time in microseconds from the clock given to Init (0 without).
  int32_t rectify_us = 0, stereo_us = 0, detect_us = 0, face_us = 0, pose_us = 0, total_us = 0;
};

// A monotonic microsecond clock supplied by the board program (hal/clock);
// the engine itself makes no OS call.
using NowMicrosFn = int64_t (*)(void* context);

// The stages' per-frame scratch: one set of bytes, used in turn by the
// matcher (stereo), the detector (while searching) and the tracker (colour,
// closing, blobs). Views into it (the tracker's probability map and skin
// mask) stay valid until the next Process().
//
// The full-size check of a head found on the half-size map runs after the
// tracker: its matcher's scratch and disparity histogram lie after the
// tracker's probability map and skin mask (FaceTrackerScratch's first four
// images), which it must not overwrite.
struct ConfirmScratch {
  static constexpr size_t kTrackerViewsBytes =
      offsetof(face::FaceTrackerScratch, closed) + sizeof(face::FaceTrackerScratch::closed);
  uint8_t tracker_views[kTrackerViewsBytes];
  stereo::StereoMatcher::Scratch stereo;
  uint32_t histogram[stereo::DepthTable::kMaxD16 + 1];
};

union ScratchArena {
  ScratchArena() : stereo{} {}
  stereo::StereoMatcher::Scratch stereo;
  face::FaceDetector::Scratch detect;
  face::FaceTracker::Scratch track;
  ConfirmScratch confirm;
};

class Pipeline {
 public:
  // The memory plan of this build's profile: one row per stage (persistent
  // bytes, scratch bytes borrowed from the arena), then the arena and the
  // pipeline's own frame buffers. Total = sizeof(Pipeline).
  static constexpr int32_t kPlanRows = 8;
  static std::span<const StageMemory> MemoryPlan();
  static constexpr size_t kArenaBytes = sizeof(ScratchArena);

  // calibration, cascade and model must outlive the pipeline (they view
  // into their blobs). model: a parsed pose model, or null for a pipeline
  // that finds heads only (pose_valid stays false). A calibration with remap
  // tables takes the camera's raw frames (gray and colour rectified here); a
  // rectified-input one takes frames rectified already.
  Status Init(const PipelineConfig& config, const stereo::Calibration* calibration, const face::Cascade* cascade,
              const pose::PoseModel* model, NowMicrosFn clock = nullptr, void* clock_context = nullptr);

  // One frame. first/second: the camera's two gray streams in driver order
  // (the calibration's swap flag decides which is left); colour: the left
  // camera's colour image (unrectified when the calibration has tables, like
  // the gray ones). All of the calibration's size.
  Status Process(ConstGrayView first, ConstGrayView second, ConstRgbView colour, int64_t timestamp_us,
                 PoseResult* out);

  // The last frame's disparity (1/16 px; kInvalidDisparity where none was
  // computed): the half-size map doubled while searching, with full-size
  // values in the box of a head found on it and checked
  // (PoseResult::coarse_head_checked).
  ImageView<const int16_t> disparity() const {
    return ImageView<const int16_t>(disparity_, width_, height_);
  }
  ConstGrayView rectified_left() const { return ConstGrayView(left_, width_, height_); }
  ConstGrayView rectified_right() const { return ConstGrayView(right_, width_, height_); }
  // The half-size search's matcher settings (PipelineConfig::coarse_search),
  // for the range in use.
  const stereo::MatcherParams& search_stereo_params() const { return coarse_.params(); }
  ConstGrayView head_mask() const { return tracker_.head_mask(); }
  // The head's samples of the last frame with a head (3D point in mm, camera
  // frame, pixel and gray value of the rectified left image): the pixels of
  // the sample region (pose::SampleRegion: the model's, or config.samples
  // without a model) with a valid disparity, on a grid of head_point_step()
  // pixels chosen so that at most kMaxHeadPoints fit. Empty without a head.
  std::span<const HeadSample> head_points() const {
    return std::span<const HeadSample>(points_, static_cast<size_t>(num_points_));
  }
  int32_t head_point_step() const { return point_step_; }
  static constexpr int32_t kMaxHeadPoints = 2048;
  const face::FaceTracker& tracker() const { return tracker_; }
  // The pattern of the last frame with a pose (the model's variant; empty
  // before the first, and without a model).
  std::span<const uint8_t> pattern() const { return estimator_.pattern(); }
  const pose::PoseModel* model() const { return model_; }
  const face::FaceDetections& detections() const { return detections_; }
  // The spans the whole-frame scan is spread over (PipelineConfig::scan_frames;
  // fewer when the image has fewer scales).
  int32_t scan_parts() const { return scan_parts_; }
  // The matcher's parameters of the normal range (derived at Init), and of
  // the wider near range (valid when has_near_range()).
  const stereo::MatcherParams& stereo_params() const { return config_.stereo; }
  bool has_near_range() const { return has_near_range_; }
  const stereo::MatcherParams& near_stereo_params() const { return near_stereo_; }
  const CameraGeometry& geometry() const { return geometry_; }

 private:
  int64_t Now() const { return clock_ ? clock_(clock_context_) : 0; }
  Rect StereoRegion() const;
  Rect DetectRegion() const;
  void CollectHeadPoints(const Rect& box, int32_t area, const pose::PointMm& centre);
  // The half-size search (PipelineConfig::coarse_search): the pair halved,
  // matched with coarse_, the map doubled back into `disp`.
  Status CoarseStereo(ConstGrayView left, ConstGrayView right);
  // PipelineConfig::confirm_coarse_heads for the head the tracker found in
  // `box`: full-size stereo over the box (into disparity_), *held false when
  // the head's depth does not hold there.
  Status ConfirmAtFullSize(ConstGrayView left, ConstGrayView right, const Rect& box, bool* held);
  // Lower median of the valid disparities of disparity_ on the head mask's
  // pixels inside `box` (-1 when none); *valid the number of those
  // pixels, *mask_pixels the mask's pixels in the box.
  int32_t MaskMedian(const Rect& box, int32_t* valid, int32_t* mask_pixels);
  // The pose stage of one frame: networks on the head, the filter, the
  // looking decision (no-op without a model).
  Status EstimatePose(PoseResult* r);

  PipelineConfig config_;
  const stereo::Calibration* calib_ = nullptr;
  CameraGeometry geometry_;
  stereo::DepthTable depth_;
  NowMicrosFn clock_ = nullptr;
  void* clock_context_ = nullptr;
  bool initialised_ = false;
  int32_t width_ = 0, height_ = 0;
  uint32_t frame_ = 0;
  bool have_last_head_ = false;
  Rect last_head_;
  // The near-range fallback (PipelineConfig::near_fallback_mm).
  Status UseRange(bool wide);
  void UpdateRange(const PoseResult& r);
  bool has_near_range_ = false;
  bool wide_ = false;
  int32_t beyond_frames_ = 0, lost_frames_ = 0;
  stereo::MatcherParams near_stereo_;
  int32_t normal_nearest_mm_ = 0, near_nearest_mm_ = 0;

  face::ScaleSpan scan_spans_[face::kMaxScanParts];
  int32_t scan_parts_ = 1, scan_next_ = 0;
  int32_t last_head_z_mm_ = 0;  // the tracked head's centre depth (last_head_'s)

  ScratchArena arena_;
  stereo::StereoMatcher matcher_;
  stereo::StereoMatcher region_matcher_;  // matcher_'s settings for the region around a tracked head
  stereo::StereoMatcher coarse_;  // the half-size search, at half of matcher_'s range
  bool use_coarse_ = false;
  stereo::StereoMatcher confirm_matcher_;  // region_matcher_'s settings, scratch in arena_.confirm
  bool use_confirm_ = false;
  face::FaceDetector detector_;
  face::FaceDetections detections_;
  face::FaceTracker tracker_;
  const pose::PoseModel* model_ = nullptr;
  pose::PoseEstimator estimator_;
  filter::PoseFilter filter_;
  filter::LookingDetector looking_;
  HeadSample points_[kMaxHeadPoints];
  int32_t num_points_ = 0, point_step_ = 1;
  uint8_t left_[static_cast<size_t>(kMaxImageWidth) * kMaxImageHeight] = {};
  uint8_t right_[static_cast<size_t>(kMaxImageWidth) * kMaxImageHeight] = {};
  int16_t disparity_[static_cast<size_t>(kMaxImageWidth) * kMaxImageHeight] = {};
  static constexpr size_t kHalfPixels = static_cast<size_t>(kMaxImageWidth / 2) * (kMaxImageHeight / 2);
  uint8_t half_left_[kHalfPixels] = {};
  uint8_t half_right_[kHalfPixels] = {};
  int16_t half_disparity_[kHalfPixels] = {};
  // The rectified colour image, for calibrations with remap tables (raw
  // camera frames); rectified input is used where it is.
  Rgb888 colour_[static_cast<size_t>(kMaxImageWidth) * kMaxImageHeight] = {};
};

}  // namespace hpe::pipeline
