#include "engine/face/face_tracker.h"

#include <cstring>

#include "engine/core/rounding.h"

namespace hpe::face {

Status FaceTrackerParams::Validate() const {
  HPE_RETURN_IF_ERROR(skin.Validate());
  HPE_RETURN_IF_ERROR(blobs.Validate());
  HPE_RETURN_IF_ERROR(head.Validate());
  HPE_RETURN_IF_ERROR(face_check.Validate());
  HPE_RETURN_IF_ERROR(depth_head.Validate());
  HPE_RETURN_IF_ERROR(neck.Validate());
  if (skin_threshold == 0 || rebuild_after_frames < 1 || rebuild_after_frames > 10000 ||
      seed_box_share_q8 < 64 || seed_box_share_q8 > 256 || head_step_mm < 0 || head_step_mm > 2000 ||
      max_gate_mm < 1 || max_gate_mm > 20000 || seed_face_width_mm < 50 || seed_face_width_mm > 500 ||
      seed_same_face_mm < 0 || seed_same_face_mm > 2000 || seed_min_inside_q8 < 0 || seed_min_inside_q8 > 256 ||
      seed_max_outside_q8 < 0 || seed_max_outside_q8 > 256 || silhouette_cut_radius_mm < 1 ||
      silhouette_cut_radius_mm > 1000) {
    return Status::kInvalidArgument;
  }
  return Status::kOk;
}

const char* HeadSourceName(HeadSource s) {
  switch (s) {
    case HeadSource::kNone: return "none";
    case HeadSource::kSkin: return "skin";
    case HeadSource::kDepth: return "depth";
  }
  return "unknown";
}

Status FaceTracker::Init(const FaceTrackerParams& params, const CameraGeometry& geometry, Scratch* scratch) {
  initialised_ = false;
  if (scratch == nullptr) return Status::kInvalidArgument;
  HPE_RETURN_IF_ERROR(params.Validate());
  HPE_RETURN_IF_ERROR(geometry.Validate());
  HPE_RETURN_IF_ERROR(blobs_.Init(params.blobs, &scratch->blobs));
  HPE_RETURN_IF_ERROR(model_.Init(params.skin));
  HPE_RETURN_IF_ERROR(depth_.Init(params.depth_head, params.head, geometry));
  ws_ = scratch;
  params_ = params;
  geometry_ = geometry;
  initialised_ = true;
  Reset();
  return Status::kOk;
}

void FaceTracker::SetRange(int32_t nearest_mm, int32_t unseen_left_px) {
  params_.face_check.nearest_mm = nearest_mm;
  params_.depth_head.unseen_left_px = unseen_left_px;
  depth_.set_unseen_left_px(unseen_left_px);
}

void FaceTracker::Reset() {
  model_.Reset();
  frames_without_head_ = 0;
  frames_since_head_ = 0;
  have_last_head_ = false;
  gate_from_seed_ = false;
  refusable_ = false;
  width_ = height_ = 0;
}

void FaceTracker::RefuseLastHead() {
  if (!refusable_) return;
  refusable_ = false;
  frames_without_head_ = before_head_.frames_without_head;
  frames_since_head_ = before_head_.frames_since_head;
  have_last_head_ = before_head_.have_last_head;
  gate_from_seed_ = before_head_.gate_from_seed;
  last_head_ = before_head_.last_head;
  // What Process() does in a frame without a head.
  if (model_.valid()) CountNoSkinHead();
  CountNoHead();
  refused_blob_ = head_blob_;
  head_blob_ = -1;
  std::memset(mask_, 0, sizeof(mask_));
}

void FaceTracker::CountNoSkinHead() {
  if (++frames_without_head_ >= params_.rebuild_after_frames) model_.Reset();
}

void FaceTracker::CountNoHead() {
  if (++frames_since_head_ >= params_.rebuild_after_frames) have_last_head_ = false;  // lost: the next head may be anywhere
}

void FaceTracker::GrowHead(DisparityView disparity, NeckCut cut, GrayView mask, Blob* blob) const {
  // The head beyond the face's skin: up to the crown; down to the chin when
  // the skin ends above it (a beard) where the depth step shows the throat
  // (after a cut by width or proportion it would take the neck again).
  const int32_t z = DepthMm(geometry_, blob->median_disparity_q4);
  (void)ExtendToCrown(disparity, z, geometry_, params_.neck, mask, blob);
  if (cut == NeckCut::kNone || cut == NeckCut::kChin) {
    (void)ExtendToChin(disparity, z, geometry_, params_.neck, mask, blob);
  }
}

int64_t FaceTracker::SkinPixels(const Rect& box) const {
  int64_t skin = 0;
  for (int32_t y = box.y; y < box.y + box.h; ++y) {
    const uint8_t* m = ws_->map + static_cast<size_t>(y) * static_cast<size_t>(width_);
    for (int32_t x = box.x; x < box.x + box.w; ++x) skin += m[x] >= params_.skin_threshold;
  }
  return skin;
}

Status FaceTracker::SeedModel(ConstRgbView rgb, DisparityView disparity_view,
                              std::span<const Rect> detections, bool* built) {
  *built = false;
  seed_ = SeedReport{};
  struct Candidate {
    int32_t index = -1, z = 0, misfit = 0;
    bool contained = false;
  };
  StaticVector<Candidate, kMaxSeedCandidates> c;
  for (size_t i = 0; i < detections.size() && !c.full(); ++i) {
    const Rect& b = detections[i];
    if (b.w <= 0 || b.h <= 0 || b.x < 0 || b.y < 0 || b.x > width_ - b.w || b.y > height_ - b.h) continue;
    int32_t z = 0;
    FaceCheck why = FaceCheck::kNoDepth;
    if (VerifyFaceByDepth(b, disparity_view, geometry_, params_.face_check, &z, &why) != Status::kOk) {
      seed_.nearer += why == FaceCheck::kNearerThanRange;
      continue;
    }
    const int32_t misfit = SizeMm(geometry_, b.w, z) - params_.seed_face_width_mm;
    (void)c.PushBack(Candidate{static_cast<int32_t>(i), z, misfit < 0 ? -misfit : misfit, false});
  }
  seed_.passed = static_cast<int32_t>(c.size());
  for (Candidate& a : c) {  // a box around a smaller passing box of the same face
    const Rect& ba = detections[static_cast<size_t>(a.index)];
    for (const Candidate& o : c) {
      const Rect& bo = detections[static_cast<size_t>(o.index)];
      const int32_t cx2 = 2 * bo.x + bo.w, cy2 = 2 * bo.y + bo.h;
      const int32_t dz = a.z > o.z ? a.z - o.z : o.z - a.z;
      if (bo.w < ba.w && cx2 >= 2 * ba.x && cx2 < 2 * (ba.x + ba.w) && cy2 >= 2 * ba.y && cy2 < 2 * (ba.y + ba.h) &&
          dz <= params_.seed_same_face_mm) {
        a.contained = true;
      }
    }
    seed_.contained += a.contained;
  }
  for (size_t i = 1; i < c.size(); ++i) {  // best fit first; ties keep the detector's order
    const Candidate v = c[i];
    size_t j = i;
    for (; j > 0 && c[j - 1].misfit > v.misfit; --j) c[j] = c[j - 1];
    c[j] = v;
  }
  const Rect all{0, 0, width_, height_};
  for (const Candidate& cand : c) {
    if (cand.contained) continue;
    const Rect& b = detections[static_cast<size_t>(cand.index)];
    const int32_t sw = (b.w * params_.seed_box_share_q8) >> 8, sh = (b.h * params_.seed_box_share_q8) >> 8;
    const Rect inner{b.x + (b.w - sw) / 2, b.y + (b.h - sh) / 2, Max(sw, 1), Max(sh, 1)};
    const Status s = model_.BuildFromBox(rgb, inner.x, inner.y, inner.w, inner.h);
    if (s == Status::kNoData) continue;  // too small a face to learn from
    HPE_RETURN_IF_ERROR(s);
    // The model on its own frame: the face's skin, little of the rest.
    HPE_RETURN_IF_ERROR(model_.ProbabilityMap(rgb, View(ws_->map)));
    const int64_t outside_px = static_cast<int64_t>(width_) * height_ - static_cast<int64_t>(b.w) * b.h;
    seed_.inside_q8 = static_cast<int32_t>(SkinPixels(inner) * 256 / (static_cast<int64_t>(inner.w) * inner.h));
    seed_.outside_q8 = outside_px > 0 ? static_cast<int32_t>((SkinPixels(all) - SkinPixels(b)) * 256 / outside_px) : 0;
    if (seed_.inside_q8 < params_.seed_min_inside_q8 || seed_.outside_q8 > params_.seed_max_outside_q8) {
      model_.Reset();
      ++seed_.implausible;
      continue;
    }
    *built = true;
    seed_.chosen = cand.index;
    // The face's centre seeds the tracking gate (pixel centre 2*x + w over 2, in 1/16 px).
    last_head_.x_mm = CameraMm(geometry_, 8 * (2 * b.x + b.w - 1), geometry_.cx_q4, cand.z);
    last_head_.y_mm = CameraMm(geometry_, 8 * (2 * b.y + b.h - 1), geometry_.cy_q4, cand.z);
    last_head_.z_mm = cand.z;
    have_last_head_ = true;
    gate_from_seed_ = true;
    frames_since_head_ = 0;
    return Status::kOk;
  }
  return Status::kOk;
}

bool FaceTracker::Gate(HeadPrior* gate) const {
  if (!have_last_head_ || params_.head_step_mm == 0 || gate == nullptr) return false;
  *gate = last_head_;
  const int64_t r = static_cast<int64_t>(params_.head_step_mm) * (frames_since_head_ + 1);
  gate->radius_mm = r > params_.max_gate_mm ? params_.max_gate_mm : static_cast<int32_t>(r);
  return true;
}

Status FaceTracker::Process(ConstRgbView rgb, DisparityView disparity_view,
                            std::span<const Rect> detections, FaceResult* out, const Rect* region) {
  const ImageView<const int16_t> disparity = disparity_view.map;
  const int16_t invalid = disparity_view.invalid;
  if (!initialised_) return Status::kNotInitialised;
  if (out == nullptr || !rgb.IsValid() || !disparity.IsValid() || !SameSize(rgb, disparity)) {
    return Status::kInvalidArgument;
  }
  if (rgb.width() > kMaxImageWidth || rgb.height() > kMaxImageHeight) return Status::kCapacityExceeded;
  if (rgb.width() != width_ || rgb.height() != height_) {
    width_ = rgb.width();
    height_ = rgb.height();
    model_.Reset();  // a changed image size is a different scene
  }
  if (region != nullptr && (region->w <= 0 || region->h <= 0 || region->x < 0 || region->y < 0 ||
                            region->x > width_ - region->w || region->y > height_ - region->h)) {
    return Status::kInvalidArgument;
  }
  FaceResult r;
  if (!model_.valid()) {
    HPE_RETURN_IF_ERROR(SeedModel(rgb, disparity_view, detections, &r.model_built));
    if (model_.valid()) frames_without_head_ = 0;
    r.nearer_than_range = seed_.nearer > 0;
  }
  before_head_ = HeadState{frames_without_head_, frames_since_head_, have_last_head_, gate_from_seed_, last_head_};
  refusable_ = false;
  HeadPrior gate;
  const bool gated = Gate(&gate);
  gated_ = gated;
  gate_ = gate;
  head_blob_ = -1;
  refused_blob_ = -1;

  if (model_.valid()) {
    // The colour work on `region` (or the whole image): sub-views of every
    // buffer, blobs moved back to image coordinates.
    const Rect all{0, 0, width_, height_};
    const Rect& a = region != nullptr ? *region : all;
    ConstRgbView rgb_a;
    ImageView<const int16_t> disp_a;
    GrayView map_a, mask_a, tmp_a, scratch_a, closed_a;
    HPE_RETURN_IF_ERROR(rgb.Sub(a.x, a.y, a.w, a.h, &rgb_a));
    HPE_RETURN_IF_ERROR(disparity.Sub(a.x, a.y, a.w, a.h, &disp_a));
    HPE_RETURN_IF_ERROR(View(ws_->map).Sub(a.x, a.y, a.w, a.h, &map_a));
    HPE_RETURN_IF_ERROR(View(mask_).Sub(a.x, a.y, a.w, a.h, &mask_a));
    HPE_RETURN_IF_ERROR(View(ws_->tmp).Sub(a.x, a.y, a.w, a.h, &tmp_a));
    HPE_RETURN_IF_ERROR(View(ws_->scratch).Sub(a.x, a.y, a.w, a.h, &scratch_a));
    HPE_RETURN_IF_ERROR(View(ws_->closed).Sub(a.x, a.y, a.w, a.h, &closed_a));
    if (region != nullptr) {
      const size_t n = static_cast<size_t>(width_) * static_cast<size_t>(height_);
      std::memset(ws_->map, 0, n);  // memset: a byte loop through ws_ reloads ws_ after every store
      std::memset(ws_->closed, 0, n);
    }
    HPE_RETURN_IF_ERROR(model_.ProbabilityMap(rgb_a, map_a));
    HPE_RETURN_IF_ERROR(Threshold(map_a, params_.skin_threshold, mask_a));
    HPE_RETURN_IF_ERROR(Close3x3(mask_a, tmp_a, scratch_a, closed_a));
    HPE_RETURN_IF_ERROR(blobs_.Extract(closed_a, DisparityView{disp_a, invalid}, &table_));
    for (size_t i = 0; i < table_.size(); ++i) {
      Blob& b = table_[i];
      const DisparityView dv{disp_a, invalid};
      HPE_RETURN_IF_ERROR(blobs_.MedianDisparity(dv, static_cast<int32_t>(i), &b));
      neck_[i] = NeckDecision{};
      neck_[i].keep_rows = b.h;
      if (params_.neck.enabled && b.median_disparity_q4 > 0) {
        const std::span<BlobRow> rows(ws_->rows, static_cast<size_t>(b.h));
        HPE_RETURN_IF_ERROR(blobs_.RowProfile(static_cast<int32_t>(i), dv, rows));
        neck_[i] = FindNeckCut(rows, DepthMm(geometry_, b.median_disparity_q4), geometry_, params_.neck);
        if (neck_[i].cut != NeckCut::kNone) {
          HPE_RETURN_IF_ERROR(blobs_.TrimRows(static_cast<int32_t>(i), neck_[i].keep_rows, &b));
          HPE_RETURN_IF_ERROR(blobs_.MedianDisparity(dv, static_cast<int32_t>(i), &b));
        }
      }
      b.x += a.x;
      b.y += a.y;
      b.cx_q4 += 16 * a.x;
      b.cy_q4 += 16 * a.y;
      skin_[i] = b;
      if (b.median_disparity_q4 > 0) GrowHead(disparity_view, neck_[i].cut, GrayView(), &b);
    }
    HeadCandidate head;
    const Status sel = SelectHead(table_.span(), geometry_, params_.head, &head, gated ? &gate : nullptr);
    if (sel == Status::kOk) {
      r.head_found = true;
      r.source = HeadSource::kSkin;
      r.head = head;
      r.blob = table_[static_cast<size_t>(head.blob_index)];
      head_blob_ = head.blob_index;
      frames_without_head_ = 0;
      if (region != nullptr) {
        const size_t n = static_cast<size_t>(width_) * static_cast<size_t>(height_);
        std::memset(mask_, 0, n);
      }
      HPE_RETURN_IF_ERROR(blobs_.BlobMask(head.blob_index, mask_a));
      Blob grown = skin_[static_cast<size_t>(head.blob_index)];
      GrowHead(disparity_view, neck_[static_cast<size_t>(head.blob_index)].cut, View(mask_), &grown);
      if (params_.silhouette_cut) {
        // The silhouette's head into tmp (free once the closing is done),
        // copied over the skin head's mask only if there is one.
        const HeadPrior near{head.center_x_mm, head.center_y_mm, head.distance_mm, params_.silhouette_cut_radius_mm};
        HeadCandidate cut;
        Blob cut_blob;
        const Status s = depth_.Find(disparity_view, &near, View(ws_->tmp), &cut_blob, &cut);
        if (s == Status::kOk) {
          std::memcpy(mask_, ws_->tmp, static_cast<size_t>(width_) * static_cast<size_t>(height_));
          r.head = cut;
          r.blob = cut_blob;
          r.silhouette_cut = true;
        } else if (s != Status::kNoData) {
          return s;
        }
      }
    } else if (sel == Status::kNoData) {
      CountNoSkinHead();
    } else {
      return sel;
    }
  } else {
    table_.Clear();
    // No colour this frame: the map and mask say so (their bytes are the
    // arena's, which other stages wrote).
    const size_t n = static_cast<size_t>(width_) * static_cast<size_t>(height_);
    std::memset(ws_->map, 0, n);
    std::memset(ws_->closed, 0, n);
  }

  if (!r.head_found && params_.depth_fallback) {
    HeadCandidate head;
    Blob blob;
    // A gate that only a seed face set (no head confirmed it) does not
    // restrict the silhouette: a false face must not hide the person.
    const bool depth_gated = gated && !gate_from_seed_;
    const Status s = depth_.Find(disparity_view, depth_gated ? &gate : nullptr, View(mask_), &blob, &head);
    if (s == Status::kOk) {
      r.head_found = true;
      r.source = HeadSource::kDepth;
      r.head = head;
      r.blob = blob;
    } else if (s != Status::kNoData) {
      return s;
    }
  }

  const int32_t nearest = params_.face_check.nearest_mm;
  if (r.head_found && nearest > 0 && r.head.distance_mm <= nearest + nearest / 32) r.nearer_than_range = true;
  if (r.head_found) {
    // The head's centre: middle of its box and columns, behind its surface.
    const Blob& b = r.blob;
    r.head.centre_z_mm = r.head.distance_mm + (r.source == HeadSource::kSkin && !r.silhouette_cut
                                                   ? params_.head.centre_behind_skin_mm
                                                   : params_.head.centre_behind_depth_mm);
    r.head.centre_x_mm = CameraMm(geometry_, 8 * (2 * b.x + b.w - 1), geometry_.cx_q4, r.head.centre_z_mm);
    r.head.centre_y_mm = CameraMm(geometry_, 8 * (2 * b.y + b.h - 1), geometry_.cy_q4, r.head.centre_z_mm);
    frames_since_head_ = 0;
    last_head_.x_mm = r.head.center_x_mm;
    last_head_.y_mm = r.head.center_y_mm;
    last_head_.z_mm = r.head.distance_mm;
    have_last_head_ = true;
    gate_from_seed_ = false;
    refusable_ = true;
  } else {
    CountNoHead();
  }
  r.frames_without_head = frames_without_head_;
  r.state = model_.valid() || r.head_found ? FaceState::kTracking : FaceState::kSearching;
  *out = r;
  return Status::kOk;
}

}  // namespace hpe::face
