#include "engine/face/head_model.h"

#include "engine/core/int_math.h"
#include "engine/core/rounding.h"

namespace hpe::face {

Status HeadParams::Validate() const {
  const Gaussian* gs[] = {&model.width_mm, &model.height_mm, &model.area_mm2, &model.ratio_q8};
  for (const Gaussian* g : gs) {
    if (g->sigma <= 0 || g->mean <= 0 || g->mean > 10'000'000) return Status::kInvalidArgument;
  }
  if (max_center_y_mm < -5000 || max_center_y_mm > 5000 || max_cost_q16 <= 0 || max_cost_gated_q16 < max_cost_q16 ||
      centre_behind_skin_mm < 0 || centre_behind_skin_mm > 300 || centre_behind_depth_mm < 0 ||
      centre_behind_depth_mm > 300) {
    return Status::kInvalidArgument;
  }
  return Status::kOk;
}

Status FaceCheckParams::Validate() const {
  if (min_face_width_mm <= 0 || max_face_width_mm <= min_face_width_mm || max_face_width_mm > 2000) {
    return Status::kInvalidArgument;
  }
  if (nearest_mm < 0 || nearest_mm > 20000 || farthest_mm < 0 || farthest_mm > 20000 ||
      typical_face_width_mm < min_face_width_mm ||
      typical_face_width_mm > max_face_width_mm) {
    return Status::kInvalidArgument;
  }
  if (max_body_depth_mm <= 0 || min_body_share_q8 < 0 || min_body_share_q8 > 256 || min_body_valid_share_q8 < 0 ||
      min_body_valid_share_q8 > 256 || min_valid_share_q8 < 0 ||
      min_valid_share_q8 > 256) {
    return Status::kInvalidArgument;
  }
  return Status::kOk;
}

bool InsideGate(const HeadCandidate& c, const HeadPrior& prior) {
  const int64_t dx = c.center_x_mm - prior.x_mm, dy = 2 * (c.center_y_mm - prior.y_mm), dz = c.distance_mm - prior.z_mm;
  const int64_t r = prior.radius_mm;
  return dx * dx + dy * dy + dz * dz <= r * r;
}

namespace {

// ((m - mu) / sigma)^2 / 2 in Q16, saturated.
int64_t HalfZ2Q16(int64_t m, const Gaussian& gs) {
  const int64_t z_q8 = RoundedDiv((m - gs.mean) * 256, gs.sigma);
  const int64_t zc = z_q8 > (int64_t{1} << 20) ? (int64_t{1} << 20) : (z_q8 < -(int64_t{1} << 20) ? -(int64_t{1} << 20) : z_q8);
  return (zc * zc) >> 1;  // Q16
}

}  // namespace

Status ScoreBlob(const Blob& blob, int32_t blob_index, const CameraGeometry& g, const HeadParams& p,
                 HeadCandidate* out) {
  if (out == nullptr) return Status::kInvalidArgument;
  if (blob.median_disparity_q4 <= 0) return Status::kNoData;
  HeadCandidate c;
  c.blob_index = blob_index;
  c.distance_mm = DepthMm(g, blob.median_disparity_q4);
  c.width_mm = SizeMm(g, blob.w, c.distance_mm);
  c.height_mm = SizeMm(g, blob.h, c.distance_mm);
  // area_mm2 = area_px * (Z * 16 / f_q4)^2
  c.area_mm2 = SaturateCast<int32_t>(RoundedDiv(
      static_cast<int64_t>(blob.area) * c.distance_mm * c.distance_mm * 256,
      static_cast<int64_t>(g.focal_q4) * g.focal_q4));
  c.ratio_q8 = c.width_mm > 0 ? SaturateCast<int32_t>(RoundedDiv(static_cast<int64_t>(c.height_mm) * 256, c.width_mm))
                              : INT32_MAX;
  c.center_x_mm = CameraMm(g, blob.cx_q4, g.cx_q4, c.distance_mm);
  c.center_y_mm = CameraMm(g, blob.cy_q4, g.cy_q4, c.distance_mm);
  const int64_t cost = HalfZ2Q16(c.width_mm, p.model.width_mm) + HalfZ2Q16(c.height_mm, p.model.height_mm) +
                       HalfZ2Q16(c.area_mm2, p.model.area_mm2) + HalfZ2Q16(c.ratio_q8, p.model.ratio_q8);
  c.cost_q16 = SaturateCast<int32_t>(cost);
  // exp(-cost) = 2^(-cost * log2(e)); log2(e) = 94548 / 65536 (Q16).
  const int64_t e2 = -((static_cast<int64_t>(c.cost_q16) * 94548) >> 16);
  const uint32_t ex = Exp2Q16(SaturateCast<int32_t>(e2));  // Q16, <= 65536
  c.confidence = SaturateCast<uint8_t>(RoundingShiftRight(static_cast<int64_t>(ex) * 255, 16));
  *out = c;
  return Status::kOk;
}

Status SelectHead(std::span<const Blob> blobs, const CameraGeometry& g, const HeadParams& p, HeadCandidate* best,
                  const HeadPrior* prior) {
  if (best == nullptr || (prior != nullptr && prior->radius_mm <= 0)) return Status::kInvalidArgument;
  bool found = false;
  HeadCandidate top;
  for (size_t i = 0; i < blobs.size(); ++i) {
    HeadCandidate c;
    if (ScoreBlob(blobs[i], static_cast<int32_t>(i), g, p, &c) != Status::kOk) continue;
    const int32_t max_cost = prior != nullptr ? p.max_cost_gated_q16 : p.max_cost_q16;
    if (c.cost_q16 > max_cost || c.center_y_mm > p.max_center_y_mm) continue;
    if (prior != nullptr && !InsideGate(c, *prior)) continue;
    if (!found || c.cost_q16 < top.cost_q16) {
      top = c;
      found = true;
    }
  }
  if (!found) return Status::kNoData;
  *best = top;
  return Status::kOk;
}

namespace {

struct DepthStats {
  int32_t valid = 0, total = 0;
  int32_t median_q4 = 0;
  int32_t agree = 0;  // valid samples within one whole pixel of the median's
};

// Median valid disparity of a window (clipped to the image), 129-bin
// histogram of whole pixels, then the exact value inside the median bin is
// not needed for a plausibility test.
DepthStats WindowMedian(ImageView<const int16_t> d, int16_t invalid, int32_t x0, int32_t y0, int32_t w, int32_t h) {
  DepthStats s;
  uint32_t hist[129] = {};
  const int32_t xa = x0 < 0 ? 0 : x0, ya = y0 < 0 ? 0 : y0;
  const int32_t xb = x0 + w > d.width() ? d.width() : x0 + w, yb = y0 + h > d.height() ? d.height() : y0 + h;
  for (int32_t y = ya; y < yb; ++y) {
    const int16_t* row = d.Row(y);
    for (int32_t x = xa; x < xb; ++x) {
      ++s.total;
      const int16_t v = row[x];
      if (v == invalid || v <= 0) continue;
      ++hist[v >= 128 * 16 ? 128 : v >> 4];
      ++s.valid;
    }
  }
  if (s.valid == 0) return s;
  int32_t acc = 0;
  for (int32_t b = 0; b <= 128; ++b) {
    acc += static_cast<int32_t>(hist[b]);
    if (acc * 2 >= s.valid) {
      s.median_q4 = b * 16 + 8;
      s.agree = static_cast<int32_t>(hist[b] + (b > 0 ? hist[b - 1] : 0) + (b < 128 ? hist[b + 1] : 0));
      break;
    }
  }
  return s;
}

}  // namespace

const char* FaceCheckName(FaceCheck c) {
  switch (c) {
    case FaceCheck::kPassed: return "passed";
    case FaceCheck::kNoDepth: return "no depth";
    case FaceCheck::kWrongSize: return "not a face's size";
    case FaceCheck::kNoBody: return "no body below";
    case FaceCheck::kNotTop: return "not the top of a silhouette";
    case FaceCheck::kNearerThanRange: return "nearer than the disparity range";
    case FaceCheck::kBeyondRange: return "beyond the farthest person distance";
  }
  return "unknown";
}

Status VerifyFaceByDepth(const Rect& box, DisparityView disparity_view,
                         const CameraGeometry& g, const FaceCheckParams& p, int32_t* distance_mm, FaceCheck* why) {
  const ImageView<const int16_t> disparity = disparity_view.map;
  const int16_t invalid = disparity_view.invalid;
  FaceCheck unused;
  FaceCheck& verdict = why != nullptr ? *why : unused;
  verdict = FaceCheck::kNoDepth;
  if (!disparity.IsValid() || box.w <= 0 || box.h <= 0 || distance_mm == nullptr) return Status::kInvalidArgument;
  // Inner half of the face box: the face itself, not the background at its corners.
  const DepthStats face = WindowMedian(disparity, invalid, box.x + box.w / 4, box.y + box.h / 4, box.w / 2, box.h / 2);
  // A face whose size puts it nearer than the range sees has no measured
  // depth: say so rather than "no depth" or "not a face's size".
  // (Its disparities are then missing or scattered: a wall or a poster far
  // away matches consistently.)
  const bool nearer = p.nearest_mm > 0 && SizeMm(g, box.w, p.nearest_mm) > p.typical_face_width_mm &&
                      (face.valid * 256 < p.min_valid_share_q8 * face.total || face.agree * 2 < face.valid ||
                       DepthMm(g, face.median_q4) <= p.nearest_mm + p.nearest_mm / 8);
  if (face.total == 0 || face.valid * 256 < p.min_valid_share_q8 * face.total) {
    if (nearer) verdict = FaceCheck::kNearerThanRange;
    return Status::kNoData;
  }
  verdict = FaceCheck::kWrongSize;
  const int32_t z = DepthMm(g, face.median_q4);
  const int32_t width_mm = SizeMm(g, box.w, z);
  if (width_mm < p.min_face_width_mm || width_mm > p.max_face_width_mm) {
    if (nearer) verdict = FaceCheck::kNearerThanRange;
    return Status::kNoData;
  }
  if (p.farthest_mm > 0 && z > p.farthest_mm + p.farthest_mm / 8) {
    verdict = FaceCheck::kBeyondRange;
    return Status::kNoData;
  }
  verdict = FaceCheck::kNoBody;
  // Body: below the face, disparities whose depth is within max_body_depth_mm.
  const int32_t bx = box.x - box.w / 2, by = box.y + box.h + box.h / 4, bw = 2 * box.w, bh = 2 * box.h;
  const int32_t z_near = z - p.max_body_depth_mm > 100 ? z - p.max_body_depth_mm : 100;
  const int32_t z_far = z + p.max_body_depth_mm;
  const int32_t d_lo = DisparityQ4(g, z_far), d_hi = DisparityQ4(g, z_near);
  int32_t total = 0, valid = 0, body = 0;
  const int32_t xa = bx < 0 ? 0 : bx, ya = by < 0 ? 0 : by;
  const int32_t xb = bx + bw > disparity.width() ? disparity.width() : bx + bw;
  const int32_t yb = by + bh > disparity.height() ? disparity.height() : by + bh;
  for (int32_t y = ya; y < yb; ++y) {
    const int16_t* row = disparity.Row(y);
    for (int32_t x = xa; x < xb; ++x) {
      ++total;
      const int16_t v = row[x];
      if (v == invalid) continue;
      ++valid;
      if (v >= d_lo && v <= d_hi) ++body;
    }
  }
  // A face at the bottom edge has no visible body: that is not a person in view.
  if (total == 0 || valid * 256 < p.min_body_valid_share_q8 * total || body * 256 < p.min_body_share_q8 * valid) {
    return Status::kNoData;
  }
  verdict = FaceCheck::kNotTop;
  // Top of a silhouette: above the head the scene is not at the face's depth
  // (a face printed on a wall or a poster has the wall above it). A face box
  // ends at the eyebrows; forehead and hair reach about 0.7 box heights above
  // it, so the window is 0.75..1.25 box heights above the box.
  const int32_t ay0 = box.y - (5 * box.h) / 4 < 0 ? 0 : box.y - (5 * box.h) / 4;
  const int32_t ay1 = box.y - (3 * box.h) / 4;
  int32_t above = 0, above_same = 0;
  for (int32_t y = ay0; y < ay1; ++y) {
    const int16_t* row = disparity.Row(y);
    for (int32_t x = box.x + box.w / 4 < 0 ? 0 : box.x + box.w / 4; x < box.x + (3 * box.w) / 4 && x < disparity.width();
         ++x) {
      ++above;
      const int16_t v = row[x];
      if (v != invalid && v >= d_lo && v <= d_hi) ++above_same;
    }
  }
  if (above > 0 && above_same * 256 > p.max_above_share_q8 * above) return Status::kNoData;
  verdict = FaceCheck::kPassed;
  *distance_mm = z;
  return Status::kOk;
}

}  // namespace hpe::face
