// The face stage of the thesis (2.3): a verified face detection seeds a skin
// colour model adapted to the current light; from then on colour and depth
// find the head in every frame; after `rebuild_after_frames` frames without a
// head the model is dropped and the stage asks for detections again.
//
//   searching --(detection verified by depth: model built)--> tracking
//   tracking  --(no head for N frames: model dropped)------> searching
//
// With silhouette_cut colour finds the head and the silhouette cuts it.
// Whenever colour finds no head (no model yet, a head turned to profile, a
// model learnt under other light) the head-and-shoulders silhouette in the
// disparity map stands in (depth_head.h), inside the tracking gate while
// there is one; it does not reset the model's rebuild count.
//
// Memory: the skin model, the head mask and the tracking state live in the
// object; the probability map, the closing's images and the blob labels are
// a FaceTrackerScratch the caller lends at Init (the pipeline lends its
// arena): they are valid from the end of Process() until someone else
// writes the scratch.
#pragma once

#include <cstdint>
#include <span>

#include "engine/core/geometry.h"
#include "engine/core/image_view.h"
#include "engine/core/status.h"
#include "engine/face/blobs.h"
#include "engine/face/depth_head.h"
#include "engine/face/head_model.h"
#include "engine/face/morphology.h"
#include "engine/face/neck.h"
#include "engine/face/skin_model.h"

namespace hpe::face {

struct FaceTrackerParams {
  SkinModelParams skin;
  BlobParams blobs;
  HeadParams head;
  FaceCheckParams face_check;
  DepthHeadParams depth_head;
  NeckParams neck;                    // skin blobs cut at the neck (neck.h)
  bool depth_fallback = true;         // the silhouette when colour finds no head
  // When colour finds the head, take the depth silhouette's head whose centre
  // lies within silhouette_cut_radius_mm of the skin head's as the head's
  // mask, box and distance (colour still finds and tracks it); the skin head
  // stays where the silhouette has none there. A pose model trained so
  // (pose_model.h flag bit 5) needs it. radius 1..1000.
  bool silhouette_cut = false;
  int32_t silhouette_cut_radius_mm = 150;
  uint8_t skin_threshold = 128;       // p(skin|x) in Q0.8; 128 = the thesis' ratio > 1. 1..255
  int32_t rebuild_after_frames = 15;  // 1..10000
  // The skin box is the centre of the detection: this share (Q8) of its width
  // and height (the box's corners are background and hair). 64..256.
  int32_t seed_box_share_q8 = 160;
  // Seed choice: among the detections that pass the depth check (the first
  // kMaxSeedCandidates), a box that contains the centre of a smaller passing
  // box within seed_same_face_mm of its depth is the same face too large and
  // is refused; the others are tried in the order of how well their width
  // fits seed_face_width_mm (measured Viola-Jones boxes on faces: 130-200 mm
  // wide). A model is kept only if, on its own image, at least
  // seed_min_inside_q8 of the skin box and at most seed_max_outside_q8 of
  // the pixels outside the detection are skin (else the next candidate).
  int32_t seed_face_width_mm = 165;     // 50..500
  int32_t seed_same_face_mm = 150;      // 0..2000
  int32_t seed_min_inside_q8 = 128;     // 50 %. 0..256
  int32_t seed_max_outside_q8 = 90;     // 35 %. 0..256
  // Tracking gate: a head must lie within head_step_mm x (frames since the
  // last head + 1) of the last head's centre (or of the seeding face), at most
  // max_gate_mm; a skin-coloured poster behind the head cannot take over.
  // head_step_mm = 0 turns the gate off. 0..2000, max_gate_mm 1..20000.
  // The gate is dropped after rebuild_after_frames frames without a head.
  // The depth silhouette is gated only by a head found, not by the seeding
  // face alone (a false face far away must not hide the person).
  int32_t head_step_mm = 200;
  int32_t max_gate_mm = 600;
  Status Validate() const;
};

enum class FaceState : uint8_t { kSearching = 0, kTracking = 1 };

// What found the head: the skin blob (thesis 2.3.4) or the depth silhouette.
enum class HeadSource : uint8_t { kNone = 0, kSkin = 1, kDepth = 2 };
const char* HeadSourceName(HeadSource s);

inline constexpr int32_t kMaxSeedCandidates = 16;

// How the last seeding went (for --explain and tests).
struct SeedReport {
  int32_t passed = 0;        // detections through the depth check (up to kMaxSeedCandidates)
  int32_t nearer = 0;        // detections nearer than the disparity range (FaceCheck::kNearerThanRange)
  int32_t contained = 0;     // refused: a smaller passing box of the same face inside
  int32_t implausible = 0;   // models built and dropped by the skin-share check
  int32_t chosen = -1;       // index into the detections of the seed, -1: none
  int32_t inside_q8 = 0, outside_q8 = 0;  // skin shares of the last model checked
};

struct FaceResult {
  FaceState state = FaceState::kSearching;
  bool head_found = false;
  HeadSource source = HeadSource::kNone;
  bool model_built = false;   // this frame built a fresh skin model
  HeadCandidate head;         // valid when head_found (blob_index -1 from depth)
  // source kSkin, and the head (mask, box, distance) is the depth
  // silhouette's next to the skin head (FaceTrackerParams::silhouette_cut).
  bool silhouette_cut = false;
  Blob blob;                  // the head's blob (box, area, centroid, median disparity)
  int32_t frames_without_head = 0;  // frames since colour last found the head
  // A detection of this frame is nearer than the disparity range sees, or
  // the head is at the range's nearest depth.
  bool nearer_than_range = false;
};

struct FaceTrackerScratch {
  static constexpr size_t kImageBytes = static_cast<size_t>(kMaxImageWidth) * kMaxImageHeight;
  uint8_t map[kImageBytes];
  uint8_t tmp[kImageBytes];
  uint8_t scratch[kImageBytes];
  uint8_t closed[kImageBytes];
  BlobScratch blobs;
  BlobRow rows[kMaxImageHeight];  // one blob's row profile at a time
};

class FaceTracker {
 public:
  using Scratch = FaceTrackerScratch;
  // Validates params once. scratch: caller-owned, must outlive the tracker.
  Status Init(const FaceTrackerParams& params, const CameraGeometry& geometry, Scratch* scratch);

  // One frame: `rgb` the left colour image, `disparity` its left-view
  // disparity (int16, 1/16 px, `invalid` marks no match), `detections` the
  // face detector's boxes for this frame (may be empty; only used while
  // searching: see NeedsDetections()).
  //
  // `region` (optional, inside the image): the only pixels with a disparity
  // this frame (the pipeline's stereo region while tracking). Colour is then
  // processed there alone, since a skin blob without depth cannot be scored;
  // the probability map and skin mask are 0 outside it.
  Status Process(ConstRgbView rgb, DisparityView disparity,
                 std::span<const Rect> detections, FaceResult* out, const Rect* region = nullptr);

  // The parameters in use (as validated at Init).
  const FaceTrackerParams& params() const { return params_; }
  // True while there is no skin model: run the face detector on this frame.
  bool NeedsDetections() const { return !model_.valid(); }
  // 255 on the head's pixels of the last frame with a head (its size).
  ConstGrayView head_mask() const { return ConstGrayView(mask_, width_, height_); }
  // The skin probability map of the last frame (Q0.8 per pixel) and its
  // closed binary mask.
  ConstGrayView probability_map() const { return ConstGrayView(ws_->map, width_, height_); }
  ConstGrayView skin_mask() const { return ConstGrayView(ws_->closed, width_, height_); }
  // The blobs of the last frame (largest first before the neck cut; median
  // disparity set, cut at the neck, box and area grown to the head's crown
  // and chin: the box the body model scores) and what the cut decided.
  std::span<const Blob> blobs() const { return table_.span(); }
  const NeckDecision& neck(size_t blob) const { return neck_[blob]; }
  const SkinModel& skin_model() const { return model_; }
  const DepthHeadFinder& depth_head() const { return depth_; }
  // The last frame that tried to seed a model (detections given, no model).
  const SeedReport& seed_report() const { return seed_; }
  // The blob the last Process() took as the head (-1: none, or from depth).
  int32_t head_blob() const { return head_blob_; }
  // The blob RefuseLastHead() refused in the last frame (-1: none, or the
  // head was the depth silhouette's).
  int32_t refused_blob() const { return refused_blob_; }
  // The gate the last Process() applied (false: none).
  bool last_gate(HeadPrior* gate) const {
    if (!gated_) return false;
    *gate = gate_;
    return true;
  }
  // The gate the next head must lie in; false while there is none (no head
  // for rebuild_after_frames frames, or the gate is off).
  bool Gate(HeadPrior* gate) const;
  // The caller refused the head the last Process() found (the pipeline's
  // full-size check of a head found on the half-size map): the tracking
  // state becomes that of a frame without a head (the gate, the frames since
  // the last head, the model's rebuild count); a model seeded in that frame
  // stays. head_mask() is then all 0 and head_blob() -1.
  void RefuseLastHead();
  void Reset();
  // The disparity range changed (the pipeline's near-range fallback): the
  // nearest depth it sees (face_check.nearest_mm) and the image columns on
  // the left it never matches (depth_head.unseen_left_px). Keeps the state.
  void SetRange(int32_t nearest_mm, int32_t unseen_left_px);

  static constexpr size_t kImageBytes = Scratch::kImageBytes;
  // Memory plan (pipeline.h).
  static constexpr size_t PersistentBytes();
  static constexpr size_t ScratchBytes() { return sizeof(Scratch); }

 private:
  GrayView View(uint8_t* p) const { return GrayView(p, width_, height_); }
  Status SeedModel(ConstRgbView rgb, DisparityView disparity,
                   std::span<const Rect> detections, bool* built);

  FaceTrackerParams params_;
  CameraGeometry geometry_;
  bool initialised_ = false;
  int32_t width_ = 0, height_ = 0;
  int32_t frames_without_head_ = 0;  // by colour: counts to the model's rebuild
  int32_t frames_since_head_ = 0;    // by either: widens the gate
  bool have_last_head_ = false;
  bool gate_from_seed_ = false;      // the gate is the seed face's, no head found since
  HeadPrior last_head_;  // centre of the last head (radius unused)
  // The four fields above as they were before the last Process() looked for
  // a head (RefuseLastHead()).
  struct HeadState {
    int32_t frames_without_head = 0, frames_since_head = 0;
    bool have_last_head = false, gate_from_seed = false;
    HeadPrior last_head;
  };
  HeadState before_head_;
  bool refusable_ = false;  // the last Process() found a head
  SkinModel model_;
  BlobExtractor blobs_;
  DepthHeadFinder depth_;
  void GrowHead(DisparityView disparity, NeckCut cut, GrayView mask, Blob* blob) const;
  // A frame whose skin blobs gave no head (the model is dropped after
  // rebuild_after_frames of them), and a frame with no head at all (the last
  // head forgotten after as many): Process() and RefuseLastHead() count both.
  void CountNoSkinHead();
  void CountNoHead();
  // Pixels of `box` whose probability map value is skin.
  int64_t SkinPixels(const Rect& box) const;

  StaticVector<Blob, kMaxBlobs> table_;
  NeckDecision neck_[kMaxBlobs];
  Blob skin_[kMaxBlobs];  // the blobs before GrowHead (image coordinates)
  SeedReport seed_;
  bool gated_ = false;
  HeadPrior gate_;
  int32_t head_blob_ = -1;
  int32_t refused_blob_ = -1;
  Scratch* ws_ = nullptr;  // borrowed from Init's caller
  uint8_t mask_[kImageBytes] = {};
};

constexpr size_t FaceTracker::PersistentBytes() { return sizeof(FaceTracker); }

}  // namespace hpe::face
