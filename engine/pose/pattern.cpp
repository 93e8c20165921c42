// The 2x24x32 pattern (pattern.h has the rule, step by step).
#include "engine/pose/pattern.h"

#include "engine/core/rounding.h"

namespace hpe::pose {

namespace {

// Grid coordinates of a sample (mm or px); false for an invalid sample.
inline bool SampleXY(const HeadSample& s, PatternGrid grid, int32_t* x, int32_t* y) {
  if (s.z_mm < 1 || s.z_mm > kMaxSampleDepthMm) return false;
  if (grid == PatternGrid::kPixels) {
    if (s.u < 0 || s.v < 0) return false;
    *x = s.u;
    *y = s.v;
  } else {
    *x = s.x_mm;
    *y = s.y_mm;
  }
  return true;
}

// The k-th smallest (0-based) of the values get(i), i in [0, n), that lie in
// [lo, hi], where `rank` counts only those values and must be below their
// number. Exact, O(n) per pass, at most 4 passes of 256-bin histograms: each
// pass narrows [lo, hi] to the bin holding the wanted rank.
template <typename Get>
int32_t KthSmallest(int32_t n, int64_t rank, int32_t lo, int32_t hi, Get get) {
  while (lo < hi) {
    const uint32_t range = static_cast<uint32_t>(static_cast<int64_t>(hi) - lo);
    int shift = 0;
    while ((range >> shift) >= 256u) ++shift;
    int32_t counts[256] = {};
    for (int32_t i = 0; i < n; ++i) {
      int32_t v = 0;
      if (!get(i, &v) || v < lo || v > hi) continue;
      ++counts[static_cast<uint32_t>(static_cast<int64_t>(v) - lo) >> shift];
    }
    int64_t below = 0;
    int32_t b = 0;
    for (; b < 255; ++b) {
      if (below + counts[b] > rank) break;
      below += counts[b];
    }
    rank -= below;
    const int64_t new_lo = static_cast<int64_t>(lo) + (static_cast<int64_t>(b) << shift);
    const int64_t new_hi = new_lo + (int64_t{1} << shift) - 1;
    lo = static_cast<int32_t>(new_lo);
    hi = new_hi < hi ? static_cast<int32_t>(new_hi) : hi;
  }
  return lo;
}

struct Cell {
  int32_t count;
  int32_t sum_z;     // kMean: sum of z (<= 8192 * 65535 < 2^31); kNearestCentre: the sample's z
  int32_t sum_gray;  // kMean: sum of gray; kNearestCentre: the sample's gray
  int32_t best_d;    // kNearestCentre: squared distance to the centre (1/1024 cell units)
};

}  // namespace

const char* PatternVariantName(PatternVariant v) {
  switch (v) {
    case PatternVariant::kGrayDepth: return "gray+depth";
    case PatternVariant::kGray: return "gray";
    case PatternVariant::kDepth: return "depth";
  }
  return "?";
}

Status ValidatePatternParams(const PatternParams& p) {
  if (p.grid != PatternGrid::kMillimetres && p.grid != PatternGrid::kPixels) return Status::kInvalidArgument;
  if (p.cell_rule != CellRule::kMean && p.cell_rule != CellRule::kNearestCentre) return Status::kInvalidArgument;
  if (p.box_trim_per_mille < 0 || p.box_trim_per_mille > 100) return Status::kInvalidArgument;
  if (p.depth_trim_per_mille < 0 || p.depth_trim_per_mille > 200) return Status::kInvalidArgument;
  if (p.depth_span_mm < 0 || p.depth_span_mm > 2000) return Status::kInvalidArgument;
  if (p.min_samples < 1 || p.min_samples > kMaxPatternSamples) return Status::kInvalidArgument;
  if (p.centred_window && p.grid != PatternGrid::kMillimetres) return Status::kInvalidArgument;
  return Status::kOk;
}

Status PatternBuilder::Init(const PatternParams& p) {
  initialised_ = false;
  HPE_RETURN_IF_ERROR(ValidatePatternParams(p));
  params_ = p;
  initialised_ = true;
  return Status::kOk;
}

Status PatternBuilder::Build(std::span<const HeadSample> head, PatternVariant v, std::span<uint8_t> out,
                             PatternStats* stats, const PointMm* centre) const {
  if (!initialised_) return Status::kNotInitialised;
  if (!ValidPatternVariant(v)) return Status::kInvalidArgument;
  if (out.size() < static_cast<size_t>(PatternInputs(v))) return Status::kCapacityExceeded;
  if (head.size() > static_cast<size_t>(kMaxPatternSamples)) return Status::kCapacityExceeded;
  if (params_.centred_window && centre == nullptr) return Status::kInvalidArgument;
  if (head.empty()) return Status::kNoData;
  const PatternGrid grid = params_.grid;
  const int32_t n = static_cast<int32_t>(head.size());

  // 1-2. Valid samples and the bounding box.
  int32_t valid = 0;
  int32_t x_min = INT32_MAX, x_max = INT32_MIN, y_min = INT32_MAX, y_max = INT32_MIN;
  for (const HeadSample& s : head) {
    int32_t x = 0, y = 0;
    if (!SampleXY(s, grid, &x, &y)) continue;
    ++valid;
    x_min = x < x_min ? x : x_min;
    x_max = x > x_max ? x : x_max;
    y_min = y < y_min ? y : y_min;
    y_max = y > y_max ? y : y_max;
  }
  if (valid < params_.min_samples) return Status::kNoData;
  int32_t x_lo = x_min, x_hi = x_max, y_lo = y_min, y_hi = y_max;
  if (params_.centred_window) {
    x_lo = centre->x_mm - 120;
    x_hi = centre->x_mm + 119;
    y_lo = centre->y_mm - 160;
    y_hi = centre->y_mm + 159;
  } else if (params_.box_trim_per_mille > 0) {
    const int64_t k = static_cast<int64_t>(valid) * params_.box_trim_per_mille / 1000;
    auto get_x = [&](int32_t i, int32_t* out_v) {
      int32_t y = 0;
      return SampleXY(head[static_cast<size_t>(i)], grid, out_v, &y);
    };
    auto get_y = [&](int32_t i, int32_t* out_v) {
      int32_t x = 0;
      return SampleXY(head[static_cast<size_t>(i)], grid, &x, out_v);
    };
    x_lo = KthSmallest(n, k, x_min, x_max, get_x);
    x_hi = KthSmallest(n, valid - 1 - k, x_min, x_max, get_x);
    y_lo = KthSmallest(n, k, y_min, y_max, get_y);
    y_hi = KthSmallest(n, valid - 1 - k, y_min, y_max, get_y);
  }
  const int64_t w = static_cast<int64_t>(x_hi) - x_lo + 1;
  const int64_t h = static_cast<int64_t>(y_hi) - y_lo + 1;

  // 3. One representative per cell.
  Cell cells[kPatternCells] = {};
  const bool mean = params_.cell_rule == CellRule::kMean;
  int32_t used = 0;
  for (const HeadSample& s : head) {
    int32_t x = 0, y = 0;
    if (!SampleXY(s, grid, &x, &y) || x < x_lo || x > x_hi || y < y_lo || y > y_hi) continue;
    ++used;
    const int64_t gx = kPatternCols * (static_cast<int64_t>(x) - x_lo);  // column * w + remainder
    const int64_t gy = kPatternRows * (static_cast<int64_t>(y) - y_lo);
    const int32_t c = static_cast<int32_t>(gx / w);
    const int32_t r = static_cast<int32_t>(gy / h);
    Cell& cell = cells[r * kPatternCols + c];
    if (mean) {
      ++cell.count;
      cell.sum_z += s.z_mm;
      cell.sum_gray += s.gray;
      continue;
    }
    // Offset from the cell centre in 1/1024 cell: (2 g - (2 c + 1) w) / (2 w).
    const int64_t ex = RoundedDiv((2 * gx - (2 * c + 1) * w) * 512, w);
    const int64_t ey = RoundedDiv((2 * gy - (2 * r + 1) * h) * 512, h);
    const int32_t d = static_cast<int32_t>(ex * ex + ey * ey);  // <= 2 * 512^2
    if (cell.count == 0 || d < cell.best_d) {
      cell.best_d = d;
      cell.sum_z = s.z_mm;
      cell.sum_gray = s.gray;
    }
    cell.count = 1;
  }
  int32_t zs[kPatternCells];
  uint8_t grays[kPatternCells];
  int32_t filled = 0;
  int32_t z_min = INT32_MAX, z_max = INT32_MIN;
  for (int32_t i = 0; i < kPatternCells; ++i) {
    Cell& cell = cells[i];
    if (cell.count == 0) continue;
    ++filled;
    zs[i] = static_cast<int32_t>(RoundedDiv(cell.sum_z, cell.count));
    grays[i] = static_cast<uint8_t>(RoundedDiv(cell.sum_gray, cell.count));
    z_min = zs[i] < z_min ? zs[i] : z_min;
    z_max = zs[i] > z_max ? zs[i] : z_max;
  }
  // Without the window, used >= 1 (the box encloses at least the k-th
  // smallest sample), so filled >= 1; the window may miss the samples.
  if (params_.centred_window && used < params_.min_samples) return Status::kNoData;

  // 3b. Holes: one pass on the occupancy before the pass.
  int32_t holes = 0;
  if (params_.fill_holes) {
    bool was_full[kPatternCells];
    for (int32_t i = 0; i < kPatternCells; ++i) was_full[i] = cells[i].count != 0;
    for (int32_t r = 0; r < kPatternRows; ++r) {
      for (int32_t c = 0; c < kPatternCols; ++c) {
        const int32_t i = r * kPatternCols + c;
        if (was_full[i]) continue;
        const bool left = c > 0 && was_full[i - 1], right = c + 1 < kPatternCols && was_full[i + 1];
        const bool up = r > 0 && was_full[i - kPatternCols], down = r + 1 < kPatternRows && was_full[i + kPatternCols];
        if (!(left && right) && !(up && down)) continue;
        int32_t n_nb = 0, sz = 0, sg = 0;
        const int32_t nb[4] = {left ? i - 1 : -1, right ? i + 1 : -1, up ? i - kPatternCols : -1,
                               down ? i + kPatternCols : -1};
        for (const int32_t k : nb) {
          if (k < 0) continue;
          ++n_nb;
          sz += zs[k];
          sg += grays[k];
        }
        zs[i] = static_cast<int32_t>(RoundedDiv(sz, n_nb));
        grays[i] = static_cast<uint8_t>(RoundedDiv(sg, n_nb));
        cells[i].count = 1;  // filled from now on (was_full keeps the pass on the old occupancy)
        ++holes;
      }
    }
    filled += holes;
  }
  // 3c. Spans: in each row, then in each column, the empty cells between two
  // filled cells take the linear interpolation of those two.
  if (params_.fill_spans) {
    int32_t spans = 0;
    for (int32_t pass = 0; pass < 2; ++pass) {
      const int32_t lines = pass == 0 ? kPatternRows : kPatternCols;
      const int32_t len = pass == 0 ? kPatternCols : kPatternRows;
      const int32_t step = pass == 0 ? 1 : kPatternCols;
      for (int32_t line = 0; line < lines; ++line) {
        const int32_t first = pass == 0 ? line * kPatternCols : line;
        int32_t prev = -1;  // position along the line of the last filled cell
        for (int32_t k = 0; k < len; ++k) {
          const int32_t i = first + k * step;
          if (cells[i].count == 0) continue;
          if (prev >= 0 && k - prev > 1) {
            const int32_t a = first + prev * step, gap = k - prev;
            for (int32_t j = 1; j < gap; ++j) {
              const int32_t e = first + (prev + j) * step;
              zs[e] = zs[a] + static_cast<int32_t>(RoundedDiv(static_cast<int64_t>(zs[i] - zs[a]) * j, gap));
              grays[e] = static_cast<uint8_t>(grays[a] + RoundedDiv((grays[i] - grays[a]) * j, gap));
              cells[e].count = 1;
              ++spans;
            }
          }
          prev = k;
        }
      }
    }
    holes += spans;
    filled += spans;
  }

  // 4. Depth range over the filled cells.
  int32_t z_near = z_min, z_far = z_max;
  if (params_.depth_trim_per_mille > 0) {
    const int64_t k = static_cast<int64_t>(filled) * params_.depth_trim_per_mille / 1000;
    auto get_z = [&](int32_t i, int32_t* out_v) {
      if (cells[i].count == 0) return false;
      *out_v = zs[i];
      return true;
    };
    z_near = KthSmallest(kPatternCells, k, z_min, z_max, get_z);
    z_far = KthSmallest(kPatternCells, filled - 1 - k, z_min, z_max, get_z);
  }
  if (params_.depth_span_mm > 0) z_far = z_near + params_.depth_span_mm;
  if (z_far < z_near + 1) z_far = z_near + 1;

  // 5. Gray histogram over the filled cells.
  int32_t cdf[256] = {};
  for (int32_t i = 0; i < kPatternCells; ++i) {
    if (cells[i].count != 0) ++cdf[grays[i]];
  }
  int32_t cdf_min = 0;
  for (int32_t g = 0, acc = 0; g < 256; ++g) {
    if (cdf_min == 0 && cdf[g] != 0) cdf_min = cdf[g];
    acc += cdf[g];
    cdf[g] = acc;
  }
  const int32_t gray_den = filled - cdf_min;

  // Write the output (only now: on failure above out is untouched).
  const bool want_depth = v != PatternVariant::kGray;
  const bool want_gray = v != PatternVariant::kDepth;
  uint8_t* depth_out = out.data();
  uint8_t* gray_out = out.data() + (want_depth ? kPatternCells : 0);
  const int64_t z_den = static_cast<int64_t>(z_far) - z_near;
  for (int32_t i = 0; i < kPatternCells; ++i) {
    const bool full = cells[i].count != 0;
    if (want_depth) {
      int64_t d = full ? RoundedDiv(255 * (static_cast<int64_t>(z_far) - zs[i]), z_den) : params_.empty_depth;
      d = d < 0 ? 0 : (d > 255 ? 255 : d);
      depth_out[i] = static_cast<uint8_t>(d);
    }
    if (want_gray) {
      int64_t g = params_.empty_gray;
      if (full) g = gray_den == 0 ? 128 : RoundedDiv(255 * static_cast<int64_t>(cdf[grays[i]] - cdf_min), gray_den);
      gray_out[i] = static_cast<uint8_t>(g);
    }
  }
  if (stats != nullptr) {
    stats->samples = used;
    stats->filled_cells = filled;
    stats->filled_holes = holes;
    stats->z_min_mm = z_near;
    stats->z_max_mm = z_far;
    stats->box_x_lo = x_lo;
    stats->box_x_hi = x_hi;
    stats->box_y_lo = y_lo;
    stats->box_y_hi = y_hi;
  }
  return Status::kOk;
}

}  // namespace hpe::pose
