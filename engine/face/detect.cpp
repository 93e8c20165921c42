#include "engine/face/detect.h"

#include <bit>

#include "engine/core/int_math.h"
#include "engine/core/rounding.h"
#include "engine/face/detect_resize.h"

namespace hpe::face {
namespace {

constexpr uint64_t kOneQ32 = uint64_t{1} << 32;

int32_t RoundQ32(uint64_t v_q32) {
  return static_cast<int32_t>(RoundingShiftRight(static_cast<int64_t>(v_q32), 32));
}

// round(num / den), ties to even (OpenCV's cvRound of the float average).
int32_t DivRoundEven(int32_t num, int32_t den) {
  int32_t q = num / den;
  int32_t r = num % den;
  if (r < 0) {
    r += den;
    --q;
  }
  if (2 * r > den || (2 * r == den && (q & 1) != 0)) ++q;
  return q;
}

int32_t AbsDiff(int32_t a, int32_t b) { return a > b ? a - b : b - a; }

bool Similar(const Rect& a, const Rect& b) {
  // OpenCV SimilarRects: |edge difference| <= eps * (min w + min h) / 2, eps 0.2.
  const int32_t s = (a.w < b.w ? a.w : b.w) + (a.h < b.h ? a.h : b.h);
  return 10 * AbsDiff(a.x, b.x) <= s && 10 * AbsDiff(a.y, b.y) <= s &&
         10 * AbsDiff(a.x + a.w, b.x + b.w) <= s && 10 * AbsDiff(a.y + a.h, b.y + b.h) <= s;
}

int32_t Find(int32_t* parent, int32_t i) {
  int32_t r = i;
  while (parent[r] != r) r = parent[r];
  while (parent[i] != r) {
    const int32_t next = parent[i];
    parent[i] = r;
    i = next;
  }
  return r;
}

// kSqrtTable.v[j - 1024] = round(sqrt(j) * 2^8) for j in [1024, 4096).
struct SqrtTable {
  uint16_t v[3072];
  constexpr SqrtTable() : v{} {
    for (uint32_t j = 0; j < 3072; ++j) v[j] = static_cast<uint16_t>(IsqrtRound64(static_cast<uint64_t>(j + 1024) << 16));
  }
};
constexpr SqrtTable kSqrtTable{};

}  // namespace

namespace {
// sqrt(x) ~ sqrt(j) * 2^(e - 5) for 2^12 <= x < 2^62, relative error < 2^-10.
inline uint64_t SqrtEstimate(uint64_t x) {
  const int e = (63 - std::countl_zero(x)) >> 1;  // 2^e <= sqrt(x) < 2^(e+1), 6 <= e <= 30
  const uint32_t j = static_cast<uint32_t>(x >> (2 * e - 10));  // [1024, 4096)
  return (static_cast<uint64_t>(kSqrtTable.v[j - 1024]) << e) >> 13;
}
}  // namespace

uint32_t IsqrtFast64(uint64_t x) {
#if defined(__arm__) && !defined(__ARM_FEATURE_IDIV)
  return IsqrtFast64Search(x);
#else
  return IsqrtFast64Newton(x);
#endif
}

uint32_t IsqrtFast64Search(uint64_t x) {
  if (x < (uint64_t{1} << 12) || x >= (uint64_t{1} << 62)) return Isqrt64(x);
  const uint64_t r0 = SqrtEstimate(x);
  // floor(sqrt(x)) lies in [lo, lo + span] (the estimate's error, with room).
  const uint64_t margin = (r0 >> 9) + 2;
  uint64_t r = r0 > margin ? r0 - margin : 0;
  while (r * r > x) --r;  // a safety net: by the estimate's error bound the bracket holds
  for (uint64_t b = std::bit_floor(2 * margin); b != 0; b >>= 1) {
    if ((r + b) * (r + b) <= x) r += b;  // r + b < 2^31 + 2^23: no overflow
  }
  while ((r + 1) * (r + 1) <= x) ++r;  // the same on the other side
  return static_cast<uint32_t>(r);
}

uint32_t IsqrtFast64Newton(uint64_t x) {
  if (x < (uint64_t{1} << 12) || x >= (uint64_t{1} << 62)) return Isqrt64(x);
  uint64_t r = SqrtEstimate(x);
  r = (r + x / r) >> 1;  // error < 2^-20
  r = (r + x / r) >> 1;  // error < 2^-40: r is floor(sqrt(x)) or one above
  while (r * r > x) --r;
  while ((r + 1) * (r + 1) <= x) ++r;
  return static_cast<uint32_t>(r);
}

Status ValidateDetectParams(const DetectParams& p) {
  if (p.scale_factor_q24 < kMinScaleFactorQ24 || p.scale_factor_q24 > kMaxScaleFactorQ24) {
    return Status::kInvalidArgument;
  }
  if (p.min_neighbors < 0 || p.min_neighbors > 1000) return Status::kInvalidArgument;
  if (p.min_width < 0 || p.min_height < 0 || p.min_width > kMaxImageWidth || p.min_height > kMaxImageHeight) {
    return Status::kInvalidArgument;
  }
  if (p.max_width < 0 || p.max_height < 0 || p.max_width > kMaxImageWidth || p.max_height > kMaxImageHeight) {
    return Status::kInvalidArgument;
  }
  return Status::kOk;
}

Status GroupFaceRects(const Rect* rects, int32_t n, int32_t min_neighbors, GroupScratch* g,
                      FaceDetections* out) {
  if (out == nullptr || g == nullptr || n < 0 || n > kMaxFaceCandidates || (n > 0 && rects == nullptr) ||
      min_neighbors < 0) {
    return Status::kInvalidArgument;
  }
  out->count = 0;
  out->candidates = n;
  out->truncated = false;
  if (min_neighbors == 0) {
    for (int32_t i = 0; i < n; ++i) {
      if (out->count == kMaxFaces) {
        out->truncated = true;
        break;
      }
      out->faces[out->count] = rects[i];
      out->neighbors[out->count] = 1;
      ++out->count;
    }
    return Status::kOk;
  }
  for (int32_t i = 0; i < n; ++i) g->parent[i] = i;
  for (int32_t i = 0; i < n; ++i) {
    for (int32_t j = i + 1; j < n; ++j) {
      if (!Similar(rects[i], rects[j])) continue;
      const int32_t ri = Find(g->parent, i);
      const int32_t rj = Find(g->parent, j);
      if (ri != rj) g->parent[rj > ri ? rj : ri] = rj > ri ? ri : rj;
    }
  }
  // Classes numbered by first appearance.
  int32_t classes = 0;
  for (int32_t i = 0; i < n; ++i) g->label[i] = -1;
  for (int32_t i = 0; i < n; ++i) {
    const int32_t r = Find(g->parent, i);
    if (g->label[r] < 0) {
      g->label[r] = classes;
      g->sum[classes][0] = g->sum[classes][1] = g->sum[classes][2] = g->sum[classes][3] = 0;
      g->count[classes] = 0;
      ++classes;
    }
    const int32_t c = g->label[r];
    g->sum[c][0] += rects[i].x;
    g->sum[c][1] += rects[i].y;
    g->sum[c][2] += rects[i].w;
    g->sum[c][3] += rects[i].h;
    ++g->count[c];
  }
  // Averages in place of the sums.
  for (int32_t c = 0; c < classes; ++c) {
    for (int32_t k = 0; k < 4; ++k) g->sum[c][k] = DivRoundEven(g->sum[c][k], g->count[c]);
  }
  for (int32_t i = 0; i < classes; ++i) {
    const int32_t n1 = g->count[i];
    if (n1 <= min_neighbors) continue;
    const Rect r1{g->sum[i][0], g->sum[i][1], g->sum[i][2], g->sum[i][3]};
    bool inside = false;
    for (int32_t j = 0; j < classes && !inside; ++j) {
      const int32_t n2 = g->count[j];
      if (j == i || n2 <= min_neighbors) continue;
      const Rect r2{g->sum[j][0], g->sum[j][1], g->sum[j][2], g->sum[j][3]};
      const int32_t dx = (2 * r2.w + 5) / 10;  // round(0.2 * w)
      const int32_t dy = (2 * r2.h + 5) / 10;
      const int32_t big = n1 > 3 ? n1 : 3;
      inside = r1.x >= r2.x - dx && r1.y >= r2.y - dy && r1.x + r1.w <= r2.x + r2.w + dx &&
               r1.y + r1.h <= r2.y + r2.h + dy && (n2 > big || n1 < 3);
    }
    if (inside) continue;
    if (out->count == kMaxFaces) {
      out->truncated = true;
      break;
    }
    out->faces[out->count] = r1;
    out->neighbors[out->count] = n1;
    ++out->count;
  }
  return Status::kOk;
}

Status FaceDetector::Init(const Cascade* cascade, const DetectParams& params, Scratch* scratch) {
  ready_ = false;
  integral_built_ = false;
  if (cascade == nullptr || scratch == nullptr) return Status::kInvalidArgument;
  ws_ = scratch;
  HPE_RETURN_IF_ERROR(ValidateDetectParams(params));
  const Cascade& c = *cascade;
  if (c.window_width < 3 || c.window_height < 3 || c.window_width > kMaxCascadeWindow ||
      c.window_height > kMaxCascadeWindow || c.node_count < 1 || c.node_count > kMaxCascadeNodes) {
    return Status::kInvalidArgument;
  }
  const int32_t st = kIntegralStride;
  for (int32_t i = 0; i < c.node_count; ++i) {
    const CascadeNode& n = c.nodes[i];
    const HaarFeature& f = c.features[n.feature];
    CompiledNode& o = nodes_[i];
    o.rect_count = f.rect_count;
    for (int32_t k = 0; k < kMaxCascadeRects; ++k) {
      const HaarRect& r = f.rects[k];
      const int32_t o0 = r.y * st + r.x;
      o.ofs[k][0] = o0;
      o.ofs[k][1] = o0 + r.w;
      o.ofs[k][2] = o0 + r.h * st;
      o.ofs[k][3] = o0 + r.h * st + r.w;
      o.weight[k] = k < f.rect_count ? r.weight : 0;
    }
    o.threshold = n.threshold;
    o.left = n.left;
    o.right = n.right;
    o.leaf_left = 0;
    o.leaf_right = 0;
  }
  if (c.stumps_only) {
    for (int32_t t = 0; t < c.tree_count; ++t) {
      const CascadeTree& tr = c.trees[t];
      CompiledNode& o = nodes_[tr.first_node];
      o.leaf_left = c.leaves[tr.first_leaf - o.left];
      o.leaf_right = c.leaves[tr.first_leaf - o.right];
    }
  }
  const int32_t w = c.window_width, h = c.window_height;
  norm_ofs_[0] = st + 1;
  norm_ofs_[1] = st + 1 + (w - 2);
  norm_ofs_[2] = (h - 1) * st + 1;
  norm_ofs_[3] = (h - 1) * st + 1 + (w - 2);
  norm_area_ = static_cast<uint64_t>(w - 2) * static_cast<uint64_t>(h - 2);
  shift_ = c.node_frac_bits + kNfFracBits;
  view_ = lanes::View{};
  view_.nodes = nodes_;
  view_.stages = c.stages;
  view_.stage_count = c.stage_count;
  for (int32_t k = 0; k < 4; ++k) view_.norm_ofs[k] = norm_ofs_[k];
  view_.norm_area = norm_area_;
  view_.shift = shift_;
  lanes_ = params.reference_kernels ? nullptr : lanes::SimdKernelFor(c, norm_area_);
  cascade_ = cascade;
  params_ = params;
  ready_ = true;
  return Status::kOk;
}

inline int32_t FaceDetector::NodeGoesLeft(const CompiledNode& n, const uint32_t* ps, int64_t nfq) const {
  int32_t f = n.weight[0] * static_cast<int32_t>(ps[n.ofs[0][0]] - ps[n.ofs[0][1]] - ps[n.ofs[0][2]] +
                                                  ps[n.ofs[0][3]]);
  f += n.weight[1] * static_cast<int32_t>(ps[n.ofs[1][0]] - ps[n.ofs[1][1]] - ps[n.ofs[1][2]] + ps[n.ofs[1][3]]);
  if (n.rect_count > 2) {
    f += n.weight[2] *
         static_cast<int32_t>(ps[n.ofs[2][0]] - ps[n.ofs[2][1]] - ps[n.ofs[2][2]] + ps[n.ofs[2][3]]);
  }
  return static_cast<int64_t>(f) * (int64_t{1} << shift_) < static_cast<int64_t>(n.threshold) * nfq;
}

namespace lanes {

int64_t NormFactor(const View& v, const uint32_t* ps, const uint64_t* pq) {
  const int32_t* o = v.norm_ofs;
  const uint32_t s = ps[o[0]] - ps[o[1]] - ps[o[2]] + ps[o[3]];
  const uint64_t q = pq[o[0]] - pq[o[1]] - pq[o[2]] + pq[o[3]];
  const uint64_t a = v.norm_area;
  const uint64_t nf2 = a * q - static_cast<uint64_t>(s) * s;  // >= 0 (Cauchy-Schwarz)
  if (nf2 <= 100 * a * a) return -1;                           // nf <= 10 A: flat window
  return IsqrtFast64(nf2 << (2 * kNfFracBits));
}

const Kernel* SimdKernelFor(const Cascade& c, uint64_t norm_area) {
  // floor(nf * 2^12) <= area * 255 * 2^12 must stay below 2^31.
  if (!c.stumps_only || norm_area * 255u * (uint64_t{1} << kNfFracBits) >= (uint64_t{1} << 31)) return nullptr;
#if defined(HPE_FACE_HAVE_AVX2_LANES)
  if (Avx2Usable()) return &Avx2Kernel();
#endif
#if defined(HPE_FACE_HAVE_NEON_LANES)
  return &NeonKernel();
#else
  return nullptr;
#endif
}

}  // namespace lanes

int32_t FaceDetector::EvalAt(const uint32_t* ps, const uint64_t* pq) const {
  const int64_t nfq = lanes::NormFactor(view_, ps, pq);
  if (nfq < 0) return -1;
  const Cascade& c = *cascade_;
  if (c.stumps_only) {
    const CompiledNode* node = nodes_;
    for (int32_t si = 0; si < c.stage_count; ++si) {
      const CascadeStage& stage = c.stages[si];
      int32_t sum = 0;
      for (int32_t t = 0; t < stage.tree_count; ++t, ++node) {
        sum += NodeGoesLeft(*node, ps, nfq) ? node->leaf_left : node->leaf_right;
      }
      if (sum < stage.threshold) return -si;
    }
    return 1;
  }
  for (int32_t si = 0; si < c.stage_count; ++si) {
    const CascadeStage& stage = c.stages[si];
    int32_t sum = 0;
    for (int32_t t = stage.first_tree; t < stage.first_tree + stage.tree_count; ++t) {
      const CascadeTree& tree = c.trees[t];
      int32_t idx = 0;
      do {
        const CompiledNode& node = nodes_[tree.first_node + idx];
        idx = NodeGoesLeft(node, ps, nfq) ? node.left : node.right;
      } while (idx > 0);
      sum += c.leaves[tree.first_leaf - idx];
    }
    if (sum < stage.threshold) return -si;
  }
  return 1;
}

Status FaceDetector::BuildIntegral(ConstGrayView image) {
  if (!ready_) return Status::kNotInitialised;
  integral_built_ = false;
  HPE_RETURN_IF_ERROR(ComputeIntegral(image, &ws_->integral));
  integral_built_ = true;
  return Status::kOk;
}

Status FaceDetector::EvaluateLanes(int32_t x, int32_t y, int32_t step, int32_t* r) const {
  if (!ready_ || !integral_built_) return Status::kNotInitialised;
  if (lanes_ == nullptr || r == nullptr || (step != 1 && step != 2)) return Status::kInvalidArgument;
  const Cascade& c = *cascade_;
  const int32_t last = x + lanes_->lanes * step - 1;  // step 2 also loads the cell after the last window
  if (x < 0 || y < 0 || last > ws_->integral.width - c.window_width || y > ws_->integral.height - c.window_height) {
    return Status::kOutOfRange;
  }
  const size_t o = static_cast<size_t>(y) * kIntegralStride + static_cast<size_t>(x);
  lanes_->eval(view_, ws_->integral.sum + o, ws_->integral.sqsum + o, step, r);
  return Status::kOk;
}

int32_t FaceDetector::EvaluateWindow(int32_t x, int32_t y) const {
  if (!ready_ || !integral_built_) return -1;
  const Cascade& c = *cascade_;
  if (x < 0 || y < 0 || x > ws_->integral.width - c.window_width || y > ws_->integral.height - c.window_height) return -1;
  const size_t o = static_cast<size_t>(y) * kIntegralStride + static_cast<size_t>(x);
  return EvalAt(ws_->integral.sum + o, ws_->integral.sqsum + o);
}

bool FaceDetector::ScaleWindows(int32_t img_w, int32_t img_h, uint64_t f, int64_t* windows) const {
  const Cascade& c = *cascade_;
  const int32_t max_w = params_.max_width > 0 ? params_.max_width : img_w;
  const int32_t max_h = params_.max_height > 0 ? params_.max_height : img_h;
  const int32_t win_w = RoundQ32(static_cast<uint64_t>(c.window_width) * f);
  const int32_t win_h = RoundQ32(static_cast<uint64_t>(c.window_height) * f);
  if (win_w > max_w || win_h > max_h || win_w > img_w || win_h > img_h) return false;
  *windows = 0;
  if (win_w < params_.min_width || win_h < params_.min_height) return true;
  const int32_t sw = static_cast<int32_t>(RoundedDiv(static_cast<int64_t>(img_w) << 32, static_cast<int64_t>(f)));
  const int32_t sh = static_cast<int32_t>(RoundedDiv(static_cast<int64_t>(img_h) << 32, static_cast<int64_t>(f)));
  if (sw < c.window_width || sh < c.window_height) return true;
  const int32_t step = f >= 2 * kOneQ32 ? 1 : 2;
  const int64_t nx = sw + 1 - c.window_width, ny = sh + 1 - c.window_height;
  *windows = ((nx + step - 1) / step) * ((ny + step - 1) / step);
  return true;
}

Status FaceDetector::SplitScales(int32_t width, int32_t height, int32_t parts, ScaleSpan* spans,
                                 int32_t* count) const {
  if (!ready_) return Status::kNotInitialised;
  if (spans == nullptr || count == nullptr || parts < 1 || parts > kMaxScanParts || width < 1 || height < 1 ||
      width > kMaxImageWidth || height > kMaxImageHeight) {
    return Status::kInvalidArgument;
  }
  // Windows per scale; a 1.01 factor on the largest image has about 700
  // scales, so the walk is done twice instead of storing them.
  int64_t total = 0, w = 0;
  int32_t scales = 0;
  for (uint64_t f = kOneQ32; ScaleWindows(width, height, f, &w);
       f = static_cast<uint64_t>(MulShiftRound64(static_cast<int64_t>(f), params_.scale_factor_q24, 24))) {
    total += w;
    ++scales;
  }
  if (scales == 0 || parts == 1) {
    spans[0] = ScaleSpan{0, kAllScales};
    *count = 1;
    return Status::kOk;
  }
  // Cut after the scale where the running sum first reaches i / parts of the
  // total (so no span has more than 1 / parts of it plus one scale's share).
  int32_t n = 0, k = 0, first = 0;
  int64_t acc = 0;
  for (uint64_t f = kOneQ32; ScaleWindows(width, height, f, &w) && n < parts - 1;
       f = static_cast<uint64_t>(MulShiftRound64(static_cast<int64_t>(f), params_.scale_factor_q24, 24)), ++k) {
    acc += w;
    if (acc * parts >= total * (n + 1) && k + 1 < scales) {
      spans[n++] = ScaleSpan{first, k + 1};
      first = k + 1;
    }
  }
  spans[n++] = ScaleSpan{first, kAllScales};
  *count = n;
  return Status::kOk;
}

ScaleSpan FaceDetector::SpanForWidths(int32_t min_width, int32_t max_width) const {
  ScaleSpan s{kAllScales, kAllScales + 1};
  if (!ready_ || max_width < min_width) return s;
  uint64_t f = kOneQ32;
  bool open = false;
  // Window widths grow with k (factor >= 1.01); every width is at most
  // kMaxImageWidth, so the walk ends within a few hundred scales.
  for (int32_t k = 0; k < kAllScales; ++k) {
    const int32_t win_w = RoundQ32(static_cast<uint64_t>(cascade_->window_width) * f);
    if (win_w > max_width || win_w > kMaxImageWidth) break;
    if (!open && win_w >= min_width) {
      s.first = k;
      open = true;
    }
    if (open) s.end = k + 1;
    f = static_cast<uint64_t>(MulShiftRound64(static_cast<int64_t>(f), params_.scale_factor_q24, 24));
  }
  return s;
}

void FaceDetector::BuildGateCells(const DepthGate& gate, int32_t w, int32_t h) {
  int32_t gw = (w + kGateCellPx - 1) / kGateCellPx, gh = (h + kGateCellPx - 1) / kGateCellPx;
  int16_t v[(kGateCellPx / 2) * (kGateCellPx / 2)];
  for (int32_t cy = 0; cy < gh; ++cy) {
    const int32_t y0 = cy * kGateCellPx, y1 = Min(y0 + kGateCellPx, h);
    for (int32_t cx = 0; cx < gw; ++cx) {
      const int32_t x0 = cx * kGateCellPx, x1 = Min(x0 + kGateCellPx, w);
      int32_t n = 0, samples = 0;
      for (int32_t y = y0; y < y1; y += 2) {
        const int16_t* row = gate.disparity.Row(gate.y0 + y) + gate.x0;
        for (int32_t x = x0; x < x1; x += 2) {
          ++samples;
          const int16_t d = row[x];
          if (d <= 0) continue;
          int32_t i = n++;  // insertion sort: at most 16 values
          for (; i > 0 && v[i - 1] > d; --i) v[i] = v[i - 1];
          v[i] = d;
        }
      }
      // A quarter of the samples valid, as the depth check wants of a face.
      const bool known = 4 * n >= samples && n > 0;
      ws_->gate_lo[cy * GateCols(0) + cx] = known ? v[(n - 1) / 2] : int16_t{INT16_MAX};
      ws_->gate_hi[cy * GateCols(0) + cx] = known ? v[(n - 1) / 2] : int16_t{0};
    }
  }
  // Level l + 1: the lowest and highest of 2 x 2 cells of level l.
  for (int32_t l = 1; l < kGateLevels; ++l) {
    const int32_t pw = gw, ph = gh;
    gw = (gw + 1) / 2;
    gh = (gh + 1) / 2;
    const int16_t* plo = ws_->gate_lo + GateCellsBefore(l - 1);
    const int16_t* phi = ws_->gate_hi + GateCellsBefore(l - 1);
    int16_t* lo_l = ws_->gate_lo + GateCellsBefore(l);
    int16_t* hi_l = ws_->gate_hi + GateCellsBefore(l);
    for (int32_t cy = 0; cy < gh; ++cy) {
      for (int32_t cx = 0; cx < gw; ++cx) {
        int16_t lo = INT16_MAX, hi = 0;
        for (int32_t yy = 2 * cy; yy < Min(2 * cy + 2, ph); ++yy) {
          for (int32_t xx = 2 * cx; xx < Min(2 * cx + 2, pw); ++xx) {
            lo = Min(lo, plo[yy * GateCols(l - 1) + xx]);
            hi = Max(hi, phi[yy * GateCols(l - 1) + xx]);
          }
        }
        lo_l[cy * GateCols(l) + cx] = lo;
        hi_l[cy * GateCols(l) + cx] = hi;
      }
    }
  }
}

bool FaceDetector::GateScale(const DepthGate& gate, int32_t img_w, int32_t img_h, uint64_t f, int32_t win_w,
                             int32_t win_h, int32_t nx, int32_t ny, int32_t step) {
  const int32_t cols = (nx + step - 1) / step, rows = (ny + step - 1) / step;
  // The level whose cells are at most a quarter of the window wide.
  int32_t l = 0;
  while (l + 1 < kGateLevels && (kGateCellPx << (l + 1)) <= win_w / 4) ++l;
  const int32_t cell = kGateCellPx << l;
  const int32_t gw = (img_w + cell - 1) / cell, gh = (img_h + cell - 1) / cell;
  const bool scan_unknown = win_w > gate.unknown_width_px;
  const int64_t wb = int64_t{16} * win_w * gate.baseline_um;  // 16 W B, B in um
  const int32_t d_lo = static_cast<int32_t>(wb / (int64_t{1000} * gate.max_face_mm));
  const int64_t den_hi = int64_t{1000} * gate.min_face_mm;
  const int32_t d_hi = static_cast<int32_t>((wb + den_hi - 1) / den_hi);
  // An inner half W / 2 wide touches s + 1 or s + 2 cells from its first one
  // cx0: window i's code is 2 cx0 + extra, the same in every row.
  const int32_t s = (win_w / 2 - 1) / cell;
  bool used[2 * kMaxGateCols] = {};
  {
    const uint64_t fstep = f * static_cast<uint64_t>(step);
    uint64_t xf = 0;  // i * step * f in Q32
    for (int32_t i = 0; i < cols; ++i, xf += fstep) {
      const int32_t ix = RoundQ32(xf) + win_w / 4;
      const int32_t cx0 = Min(ix / cell, gw - 1);
      const int32_t extra = (ix + win_w / 2 - 1) / cell - cx0 - s > 0 ? 1 : 0;
      ws_->gate_code[i] = static_cast<int16_t>(2 * cx0 + extra);
      used[2 * cx0 + extra] = true;
    }
  }
  int16_t* cmin = ws_->gate_col_min;
  int16_t* cmax = ws_->gate_col_max;
  bool any = false;
  int32_t bands = 0, last_cy0 = -1, last_cy1 = -1;
  for (int32_t j = 0; j < rows; ++j) {
    const int32_t iy = RoundQ32(static_cast<uint64_t>(j * step) * f) + win_h / 4;
    const int32_t cy0 = Min(iy / cell, gh - 1), cy1 = Min((iy + win_h / 2 - 1) / cell, gh - 1);
    if (cy0 != last_cy0 || cy1 != last_cy1) {  // other cell rows: per column the range, per code the verdict
      const int16_t* lo_l = ws_->gate_lo + GateCellsBefore(l);
      const int16_t* hi_l = ws_->gate_hi + GateCellsBefore(l);
      for (int32_t cx = 0; cx < gw; ++cx) {
        int16_t lo = INT16_MAX, hi = 0;
        for (int32_t cy = cy0; cy <= cy1; ++cy) {
          lo = Min(lo, lo_l[cy * GateCols(l) + cx]);
          hi = Max(hi, hi_l[cy * GateCols(l) + cx]);
        }
        cmin[cx] = lo;
        cmax[cx] = hi;
      }
      uint8_t* ok_from = ws_->gate_band_ok[bands];
      for (int32_t cx0 = 0; cx0 < gw; ++cx0) {
        int32_t lo = INT16_MAX, hi = 0;
        for (int32_t extra = 0; extra < 2; ++extra) {
          const int32_t from = extra == 0 ? cx0 : Min(cx0 + s + 1, gw - 1);
          const int32_t to = Min(cx0 + s + extra, gw - 1);
          for (int32_t cx = from; cx <= to; ++cx) {
            lo = cmin[cx] < lo ? cmin[cx] : lo;
            hi = cmax[cx] > hi ? cmax[cx] : hi;
          }
          // The inner half's median lies between its cells' lowest and highest medians.
          const bool ok = lo > hi ? scan_unknown : (lo <= d_hi && (hi >= d_lo || hi >= gate.saturated_q4));
          ok_from[2 * cx0 + extra] = ok ? 1 : 0;
          any = any || (ok && used[2 * cx0 + extra]);
        }
      }
      ++bands;
      last_cy0 = cy0;
      last_cy1 = cy1;
    }
    ws_->gate_row_band[j] = static_cast<int16_t>(bands - 1);
  }
  return any;
}

Status FaceDetector::Detect(ConstGrayView image, FaceDetections* out, ScaleSpan scales, const DepthGate* gate) {
  if (!ready_) return Status::kNotInitialised;
  if (out == nullptr || !image.IsValid() || scales.first < 0 || scales.end <= scales.first) {
    return Status::kInvalidArgument;
  }
  if (image.width() > kMaxImageWidth || image.height() > kMaxImageHeight) return Status::kCapacityExceeded;
  if (gate != nullptr &&
      (!gate->disparity.IsValid() || gate->x0 < 0 || gate->y0 < 0 ||
       gate->x0 > gate->disparity.width() - image.width() || gate->y0 > gate->disparity.height() - image.height() ||
       gate->baseline_um < 10'000 || gate->baseline_um > 1'000'000 || gate->min_face_mm < 10 ||
       gate->max_face_mm > 2000 || gate->min_face_mm >= gate->max_face_mm || gate->saturated_q4 < 1 ||
       gate->saturated_q4 > 32767 || gate->unknown_width_px < 0 || gate->unknown_width_px > kMaxImageWidth)) {
    return Status::kInvalidArgument;
  }
  const Cascade& c = *cascade_;
  const int32_t img_w = image.width(), img_h = image.height();
  if (gate != nullptr) BuildGateCells(*gate, img_w, img_h);
  const int32_t max_w = params_.max_width > 0 ? params_.max_width : img_w;
  const int32_t max_h = params_.max_height > 0 ? params_.max_height : img_h;
  int32_t n = 0, scanned = 0;
  bool truncated = false;
  uint64_t f = kOneQ32;
  for (int32_t k = 0; k < scales.end; ++k) {
    const int32_t win_w = RoundQ32(static_cast<uint64_t>(c.window_width) * f);
    const int32_t win_h = RoundQ32(static_cast<uint64_t>(c.window_height) * f);
    if (win_w > max_w || win_h > max_h || win_w > img_w || win_h > img_h) break;
    const uint64_t f_now = f;
    f = static_cast<uint64_t>(MulShiftRound64(static_cast<int64_t>(f), params_.scale_factor_q24, 24));
    if (k < scales.first || win_w < params_.min_width || win_h < params_.min_height) continue;
    const int32_t sw = static_cast<int32_t>(RoundedDiv(static_cast<int64_t>(img_w) << 32, static_cast<int64_t>(f_now)));
    const int32_t sh = static_cast<int32_t>(RoundedDiv(static_cast<int64_t>(img_h) << 32, static_cast<int64_t>(f_now)));
    if (sw < c.window_width || sh < c.window_height) continue;
    const int32_t step = f_now >= 2 * kOneQ32 ? 1 : 2;
    const int32_t nx = sw + 1 - c.window_width;
    const int32_t ny = sh + 1 - c.window_height;
    if (gate != nullptr && !GateScale(*gate, img_w, img_h, f_now, win_w, win_h, nx, ny, step)) continue;
    GrayView scaled(ws_->pyramid, sw, sh);
    HPE_RETURN_IF_ERROR(ResizeBilinearU8(image, scaled));
    integral_built_ = false;
    HPE_RETURN_IF_ERROR(ComputeIntegral(ConstGrayView(scaled), &ws_->integral));
    integral_built_ = true;
    const int32_t lanes = lanes_ != nullptr ? lanes_->lanes : 0;
    int32_t lane_r[16];
    for (int32_t y = 0; y < ny; y += step) {
      const size_t row = static_cast<size_t>(y) * kIntegralStride;
      // The gate's verdicts of this row's windows x = i * step: ok[code[i]].
      const uint8_t* ok = gate != nullptr ? ws_->gate_band_ok[ws_->gate_row_band[y / step]] : nullptr;
      const int16_t* code = ws_->gate_code;
      int32_t x = 0;
      while (x < nx) {
        if (ok != nullptr && ok[code[x / step]] == 0) {
          x += step;
          continue;
        }
        // Each window's verdict is its own: the lanes evaluate the windows
        // x, x + step, ... together, and the scan then walks them in order,
        // skipping as the scalar scan does (a skipped window's verdict is
        // not used, nor counted).
        int32_t got = 1;
        if (lanes > 0 && x + lanes * step - 1 < nx) {  // step 2 loads the odd cell after the last window too
          lanes_->eval(view_, ws_->integral.sum + row + x, ws_->integral.sqsum + row + x, step, lane_r);
          got = lanes;
        } else {
          const int32_t v = EvalAt(ws_->integral.sum + row + x, ws_->integral.sqsum + row + x);
          lane_r[0] = v > 0 ? 1 : v;
        }
        int32_t i = 0;
        while (i < got) {
          const int32_t xi = x + i * step;
          if (ok != nullptr && ok[code[xi / step]] == 0) {  // not a window of this scan
            ++i;
            continue;
          }
          ++scanned;
          const int32_t r = lane_r[i];
          if (r > 0) {
            if (n < kMaxFaceCandidates) {
              ws_->candidates[n] = Rect{RoundQ32(static_cast<uint64_t>(xi) * f_now),
                                        RoundQ32(static_cast<uint64_t>(y) * f_now), win_w, win_h};
              ++n;
            } else {
              truncated = true;
            }
          }
          i += r == 0 ? 2 : 1;
        }
        x += i * step;
      }
    }
  }
  HPE_RETURN_IF_ERROR(GroupFaceRects(ws_->candidates, n, params_.min_neighbors, &ws_->group, out));
  out->truncated = out->truncated || truncated;
  out->windows_scanned = scanned;
  return Status::kOk;
}

}  // namespace hpe::face
