#include "engine/face/blobs.h"

#include <cstring>

#include "engine/core/rounding.h"

namespace hpe::face {

Status BlobParams::Validate() const {
  constexpr int32_t kMax = kMaxImageWidth * kMaxImageHeight;
  if (min_area < 1 || min_area > kMax || min_disparity_pixels < 1 || min_disparity_pixels > kMax ||
      max_disparity_step_q4 < 0 || max_disparity_step_q4 > 4096) {
    return Status::kInvalidArgument;
  }
  return Status::kOk;
}

Status BlobExtractor::Init(const BlobParams& params, Scratch* scratch) {
  ws_ = nullptr;
  if (scratch == nullptr) return Status::kInvalidArgument;
  HPE_RETURN_IF_ERROR(params.Validate());
  params_ = params;
  ws_ = scratch;
  return Status::kOk;
}

uint32_t BlobExtractor::Find(uint32_t a) {
  while (ws_->parent[a] != a) {
    ws_->parent[a] = ws_->parent[ws_->parent[a]];  // path halving
    a = ws_->parent[a];
  }
  return a;
}

Status BlobExtractor::Extract(ConstGrayView mask, StaticVector<Blob, kMaxBlobs>* out) {
  return Label(mask, nullptr, 0, out);
}

Status BlobExtractor::Extract(ConstGrayView mask, DisparityView disparity_view,
                              StaticVector<Blob, kMaxBlobs>* out) {
  const ImageView<const int16_t> disparity = disparity_view.map;
  const int16_t invalid = disparity_view.invalid;
  if (!disparity.IsValid() || !SameSize(mask, disparity)) return Status::kInvalidArgument;
  return Label(mask, &disparity, invalid, out);
}

Status BlobExtractor::Label(ConstGrayView mask, const ImageView<const int16_t>* disparity, int16_t invalid,
                            StaticVector<Blob, kMaxBlobs>* out) {
  if (ws_ == nullptr) return Status::kNotInitialised;
  const BlobParams& params = params_;
  if (out == nullptr || !mask.IsValid()) return Status::kInvalidArgument;
  if (mask.width() > kMaxImageWidth || mask.height() > kMaxImageHeight) return Status::kCapacityExceeded;
  width_ = mask.width();
  height_ = mask.height();
  const size_t w = static_cast<size_t>(width_);
  out->Clear();
  last_.Clear();
  dropped_ = 0;

  // Pass 1: provisional labels, unions through the 4 already-visited
  // neighbours (W, NW, N, NE). Label 0 = background.
  uint32_t next = 1;
  ws_->parent[0] = 0;
  const int32_t step = params.max_disparity_step_q4;
  // The foreground's bounding rows and columns: outside them every label is 0.
  int32_t fx0 = width_, fx1 = -1, fy0 = height_, fy1 = -1;
  for (int32_t y = 0; y < height_; ++y) {
    const uint8_t* m = mask.Row(y);
    uint32_t* row = ws_->labels + static_cast<size_t>(y) * w;
    const uint32_t* up = y > 0 ? row - w : nullptr;
    const int16_t* drow = disparity ? disparity->Row(y) : nullptr;
    const int16_t* dup = disparity && y > 0 ? disparity->Row(y - 1) : nullptr;
    std::memset(row, 0, w * sizeof(uint32_t));
    for (int32_t x = 0; x < width_; ++x) {
      if (m[x] == 0) {
        // Background runs eight mask bytes at a time (their labels are the 0s above).
        uint64_t eight;
        while (x + 9 <= width_ && (std::memcpy(&eight, m + x + 1, 8), eight == 0)) x += 8;
        continue;
      }
      fx0 = x < fx0 ? x : fx0;
      fx1 = x > fx1 ? x : fx1;
      fy0 = y < fy0 ? y : fy0;
      fy1 = y;
      // Depth-aware: neighbours join when both disparities are valid and
      // close, or both invalid. (Invalid pixels gather at depth edges, where
      // the left-right check removes occlusions: letting them join anything
      // would glue a face to the poster behind it.)
      const int32_t dc = drow ? drow[x] : -1;
      const bool c_valid = dc >= 0 && dc != invalid;
      const auto near = [&](int32_t dn) {
        const bool n_valid = dn >= 0 && dn != invalid;
        if (!c_valid || !n_valid) return c_valid == n_valid;
        const int32_t diff = dc > dn ? dc - dn : dn - dc;
        return diff <= step;
      };
      uint32_t nb[4];
      int n = 0;
      if (x > 0 && row[x - 1] && (!drow || near(drow[x - 1]))) nb[n++] = row[x - 1];
      if (up) {
        if (x > 0 && up[x - 1] && (!dup || near(dup[x - 1]))) nb[n++] = up[x - 1];
        if (up[x] && (!dup || near(dup[x]))) nb[n++] = up[x];
        if (x + 1 < width_ && up[x + 1] && (!dup || near(dup[x + 1]))) nb[n++] = up[x + 1];
      }
      if (n == 0) {
        if (next >= kMaxProvisional) return Status::kCapacityExceeded;  // cannot happen within capacity
        ws_->parent[next] = next;
        row[x] = next++;
        continue;
      }
      uint32_t root = Find(nb[0]);
      for (int k = 1; k < n; ++k) {
        const uint32_t r = Find(nb[k]);
        if (r != root) {
          // Union by smaller index keeps roots stable and the result deterministic.
          if (r < root) {
            ws_->parent[root] = r;
            root = r;
          } else {
            ws_->parent[r] = root;
          }
        }
      }
      row[x] = root;
    }
  }

  // Area per root.
  for (uint32_t i = 0; i < next; ++i) ws_->area[i] = 0;
  for (int32_t y = fy0; y <= fy1; ++y) {
    uint32_t* row = ws_->labels + static_cast<size_t>(y) * w;
    for (int32_t x = fx0; x <= fx1; ++x) {
      if (row[x]) {
        row[x] = Find(row[x]);
        ++ws_->area[row[x]];
      }
    }
  }

  // Keep the kMaxBlobs largest roots of at least min_area (ties: smaller root
  // first, i.e. earlier in raster order).
  StaticVector<uint32_t, kMaxBlobs> roots;
  for (uint32_t r = 1; r < next; ++r) {
    if (ws_->parent[r] != r || ws_->area[r] < static_cast<uint32_t>(params.min_area)) continue;
    if (roots.full()) {
      // Replace the smallest kept root if this one is larger.
      size_t smallest = 0;
      for (size_t k = 1; k < roots.size(); ++k) {
        if (ws_->area[roots[k]] < ws_->area[roots[smallest]] ||
            (ws_->area[roots[k]] == ws_->area[roots[smallest]] && roots[k] > roots[smallest])) {
          smallest = k;
        }
      }
      ++dropped_;
      if (ws_->area[r] > ws_->area[roots[smallest]]) roots[smallest] = r;
      continue;
    }
    (void)roots.PushBack(r);
  }
  // Sort by area descending, root ascending (insertion sort: <= 64 items).
  for (size_t i = 1; i < roots.size(); ++i) {
    const uint32_t v = roots[i];
    size_t j = i;
    while (j > 0 && (ws_->area[roots[j - 1]] < ws_->area[v] || (ws_->area[roots[j - 1]] == ws_->area[v] && roots[j - 1] > v))) {
      roots[j] = roots[j - 1];
      --j;
    }
    roots[j] = v;
  }

  // Per-blob statistics; ws_->area now maps root -> blob index + 1.
  int64_t sx[kMaxBlobs] = {}, sy[kMaxBlobs] = {};
  int32_t x0[kMaxBlobs], y0[kMaxBlobs], x1[kMaxBlobs], y1[kMaxBlobs];
  for (size_t k = 0; k < roots.size(); ++k) {
    Blob b;
    b.area = static_cast<int32_t>(ws_->area[roots[k]]);
    b.median_disparity_q4 = kNoDisparity;
    (void)last_.PushBack(b);
    x0[k] = width_;
    y0[k] = height_;
    x1[k] = -1;
    y1[k] = -1;
  }
  for (uint32_t i = 0; i < next; ++i) ws_->area[i] = 0;
  for (size_t k = 0; k < roots.size(); ++k) ws_->area[roots[k]] = static_cast<uint32_t>(k + 1);
  for (int32_t y = 0; y < height_; ++y) {
    uint32_t* row = ws_->labels + static_cast<size_t>(y) * w;
    for (int32_t x = 0; x < width_; ++x) {
      if (row[x] == 0) continue;
      const uint32_t id = ws_->area[row[x]];
      row[x] = id;
      if (id == 0) continue;
      const size_t k = id - 1;
      sx[k] += x;
      sy[k] += y;
      if (x < x0[k]) x0[k] = x;
      if (x > x1[k]) x1[k] = x;
      if (y < y0[k]) y0[k] = y;
      if (y > y1[k]) y1[k] = y;
    }
  }
  for (size_t k = 0; k < last_.size(); ++k) {
    Blob& b = last_[k];
    b.x = x0[k];
    b.y = y0[k];
    b.w = x1[k] - x0[k] + 1;
    b.h = y1[k] - y0[k] + 1;
    b.cx_q4 = static_cast<int32_t>(RoundedDiv(sx[k] * 16, b.area));
    b.cy_q4 = static_cast<int32_t>(RoundedDiv(sy[k] * 16, b.area));
    (void)out->PushBack(b);
  }
  return Status::kOk;
}

Status BlobExtractor::MedianDisparity(DisparityView disparity_view, int32_t index, Blob* blob) {
  const ImageView<const int16_t> disparity = disparity_view.map;
  const int16_t invalid = disparity_view.invalid;
  if (ws_ == nullptr) return Status::kNotInitialised;
  const BlobParams& params = params_;
  if (blob == nullptr || index < 0 || static_cast<size_t>(index) >= last_.size()) return Status::kOutOfRange;
  if (!disparity.IsValid() || disparity.width() != width_ || disparity.height() != height_) {
    return Status::kInvalidArgument;
  }
  const Blob& b = last_[static_cast<size_t>(index)];
  for (uint32_t& h : ws_->hist) h = 0;
  const uint32_t id = static_cast<uint32_t>(index) + 1;
  int32_t count = 0;
  for (int32_t y = b.y; y < b.y + b.h; ++y) {
    const int16_t* d = disparity.Row(y);
    for (int32_t x = b.x; x < b.x + b.w; ++x) {
      if (LabelAt(x, y) != id) continue;
      const int16_t v = d[x];
      if (v == invalid || v < 0) continue;
      ++ws_->hist[v > kMaxDisparityQ4 ? kMaxDisparityQ4 : v];
      ++count;
    }
  }
  blob->valid_disparity_pixels = count;
  if (count < params.min_disparity_pixels) {
    blob->median_disparity_q4 = kNoDisparity;
    return Status::kOk;
  }
  // Lower median: the smallest value with more than half... at least (count+1)/2 at or below it.
  const int32_t half = (count + 1) / 2;
  int32_t acc = 0;
  for (int32_t v = 0; v <= kMaxDisparityQ4; ++v) {
    acc += static_cast<int32_t>(ws_->hist[v]);
    if (acc >= half) {
      blob->median_disparity_q4 = static_cast<int16_t>(v);
      break;
    }
  }
  return Status::kOk;
}

Status BlobExtractor::RowProfile(int32_t index, DisparityView disparity_view, std::span<BlobRow> rows) const {
  const ImageView<const int16_t> disparity = disparity_view.map;
  if (ws_ == nullptr) return Status::kNotInitialised;
  if (index < 0 || static_cast<size_t>(index) >= last_.size()) return Status::kOutOfRange;
  if (!disparity.IsValid() || disparity.width() != width_ || disparity.height() != height_) {
    return Status::kInvalidArgument;
  }
  const Blob& b = last_[static_cast<size_t>(index)];
  if (rows.size() < static_cast<size_t>(b.h)) return Status::kCapacityExceeded;
  const uint32_t id = static_cast<uint32_t>(index) + 1;
  for (int32_t i = 0; i < b.h; ++i) {
    const int32_t y = b.y + i;
    BlobRow r;
    for (int32_t x = b.x; x < b.x + b.w; ++x) {
      if (LabelAt(x, y) != id) continue;
      if (r.x1 < r.x0) r.x0 = static_cast<int16_t>(x);
      r.x1 = static_cast<int16_t>(x);
    }
    if (r.x1 >= r.x0) {
      const int32_t third = (r.x1 - r.x0 + 1) / 3;
      const int16_t* d = disparity.Row(y);
      for (int32_t x = r.x0 + third; x <= r.x1 - third; ++x) {
        const int16_t v = d[x];
        if (LabelAt(x, y) != id || v == disparity_view.invalid || v < 0) continue;
        r.disparity_sum_q4 += v;
        ++r.valid;
      }
    }
    rows[static_cast<size_t>(i)] = r;
  }
  return Status::kOk;
}

Status BlobExtractor::TrimRows(int32_t index, int32_t keep_rows, Blob* blob) {
  if (ws_ == nullptr) return Status::kNotInitialised;
  if (blob == nullptr || index < 0 || static_cast<size_t>(index) >= last_.size()) return Status::kOutOfRange;
  Blob& b = last_[static_cast<size_t>(index)];
  if (keep_rows < 1 || keep_rows > b.h) return Status::kInvalidArgument;
  const uint32_t id = static_cast<uint32_t>(index) + 1;
  int64_t sx = 0, sy = 0;
  int32_t area = 0, x0 = width_, x1 = -1, y1 = b.y;
  for (int32_t y = b.y; y < b.y + b.h; ++y) {
    uint32_t* l = ws_->labels + static_cast<size_t>(y) * static_cast<size_t>(width_);
    for (int32_t x = b.x; x < b.x + b.w; ++x) {
      if (l[x] != id) continue;
      if (y >= b.y + keep_rows) {
        l[x] = 0;
        continue;
      }
      ++area;
      sx += x;
      sy += y;
      x0 = Min(x0, x);
      x1 = Max(x1, x);
      y1 = y;
    }
  }
  if (area == 0) return Status::kInvalidArgument;  // cannot happen: the top row has a pixel
  b.x = x0;
  b.w = x1 - x0 + 1;
  b.h = y1 - b.y + 1;
  b.area = area;
  b.cx_q4 = static_cast<int32_t>(RoundedDiv(sx * 16, area));
  b.cy_q4 = static_cast<int32_t>(RoundedDiv(sy * 16, area));
  *blob = b;
  return Status::kOk;
}

Status BlobExtractor::BlobMask(int32_t index, GrayView out) const {
  if (index < 0 || static_cast<size_t>(index) >= last_.size()) return Status::kOutOfRange;
  if (!out.IsValid() || out.width() != width_ || out.height() != height_) return Status::kInvalidArgument;
  const Blob& b = last_[static_cast<size_t>(index)];
  const uint32_t id = static_cast<uint32_t>(index) + 1;
  for (int32_t y = 0; y < height_; ++y) {
    uint8_t* o = out.Row(y);
    for (int32_t x = 0; x < width_; ++x) o[x] = 0;
    if (y < b.y || y >= b.y + b.h) continue;
    const uint32_t* l = ws_->labels + static_cast<size_t>(y) * static_cast<size_t>(width_);
    for (int32_t x = b.x; x < b.x + b.w; ++x) o[x] = l[x] == id ? 255 : 0;
  }
  return Status::kOk;
}

}  // namespace hpe::face
