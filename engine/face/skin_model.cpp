#include "engine/face/skin_model.h"

#include "engine/core/rounding.h"
#include "engine/face/pixel_kernels.h"

namespace hpe::face {
namespace {

// kRecip[s] = ceil(2^24 / s) for s = R + G + B in 1..765. Then
// (B c kRecip[s]) >> 24 == floor(B c / s) exactly for every c <= 255 (B =
// kSkinBins): the excess B c e / 2^24 (0 <= e < 1) stays below 1/s, the
// smallest distance of B c / s to the next integer, because B * 255 * 765 < 2^24.
struct RecipTable {
  uint32_t v[766];
  constexpr RecipTable() : v{} {
    v[0] = 0;
    for (uint32_t s = 1; s < 766; ++s) v[s] = ((1u << 24) + s - 1) / s;
  }
};
static_assert(static_cast<uint32_t>(kSkinBins) * 255u * 765u < (1u << 24));
constexpr RecipTable kRecip{};

}  // namespace

Status SkinModelParams::Validate() const {
  if (prior_scale_q8 < 16 || prior_scale_q8 > 4096) return Status::kInvalidArgument;
  if (smoothing < 0 || smoothing > 1000) return Status::kInvalidArgument;
  if (min_skin_pixels < 16 || min_skin_pixels > kMaxImageWidth * kMaxImageHeight) return Status::kInvalidArgument;
  if (exclude_margin_q8 < 0 || exclude_margin_q8 > 1024) return Status::kInvalidArgument;
  return Status::kOk;
}

int32_t SkinBin(uint8_t r, uint8_t g, uint8_t b) {
  const uint32_t s = static_cast<uint32_t>(r) + g + b;
  // bin = floor(kSkinBins * c / s), c <= s, clamped to kSkinBins - 1 (c == s).
  // 32 bits suffice: rs * c < 2^30 c / s + 64 c <= 2^30 + 16320 for c <= s.
  const uint32_t rs = kRecip.v[s] * static_cast<uint32_t>(kSkinBins);
  const uint32_t rb = (rs * r) >> 24;
  const uint32_t gb = (rs * g) >> 24;
  const uint32_t rc = rb < kSkinBins ? rb : kSkinBins - 1;
  const uint32_t gc = gb < kSkinBins ? gb : kSkinBins - 1;
  return static_cast<int32_t>(gc * kSkinBins + rc);
}

Status SkinModel::Init(const SkinModelParams& params) {
  HPE_RETURN_IF_ERROR(params.Validate());
  params_ = params;
  initialised_ = true;
  return Status::kOk;
}

Status SkinModel::Build(ConstRgbView image, ConstGrayView skin_mask) {
  if (!initialised_) return Status::kNotInitialised;
  if (!image.IsValid() || !skin_mask.IsValid() || !SameSize(image, skin_mask)) return Status::kInvalidArgument;
  h_plus_.fill(0);
  h_minus_.fill(0);
  for (int32_t y = 0; y < image.height(); ++y) {
    const Rgb888* px = image.Row(y);
    const uint8_t* m = skin_mask.Row(y);
    for (int32_t x = 0; x < image.width(); ++x) {
      const size_t bin = static_cast<size_t>(SkinBin(px[x].r, px[x].g, px[x].b));
      if (m[x] != 0) {
        ++h_plus_[bin];
      } else {
        ++h_minus_[bin];
      }
    }
  }
  return BuildFromHistograms();
}

Status SkinModel::BuildFromBox(ConstRgbView image, int32_t x0, int32_t y0, int32_t w, int32_t h) {
  if (!initialised_) return Status::kNotInitialised;
  const SkinModelParams& params = params_;
  if (!image.IsValid()) return Status::kInvalidArgument;
  if (x0 < 0 || y0 < 0 || w <= 0 || h <= 0 || x0 > image.width() - w || y0 > image.height() - h) {
    return Status::kOutOfRange;
  }
  h_plus_.fill(0);
  h_minus_.fill(0);
  const int32_t mx = (w * params.exclude_margin_q8) >> 8, my = (h * params.exclude_margin_q8) >> 8;
  for (int32_t y = 0; y < image.height(); ++y) {
    const Rgb888* px = image.Row(y);
    const bool row_in = y >= y0 && y < y0 + h;
    const bool row_near = y >= y0 - my && y < y0 + h + my;
    for (int32_t x = 0; x < image.width(); ++x) {
      const size_t bin = static_cast<size_t>(SkinBin(px[x].r, px[x].g, px[x].b));
      if (row_in && x >= x0 && x < x0 + w) {
        ++h_plus_[bin];
      } else if (!(row_near && x >= x0 - mx && x < x0 + w + mx)) {
        ++h_minus_[bin];
      }
    }
  }
  return BuildFromHistograms();
}

Status SkinModel::BuildFromHistograms() {
  const SkinModelParams& params = params_;
  uint64_t n_plus = 0, n_minus = 0;
  for (uint32_t c : h_plus_) n_plus += c;
  for (uint32_t c : h_minus_) n_minus += c;
  if (n_plus < static_cast<uint64_t>(params.min_skin_pixels)) return Status::kNoData;
  if (n_minus == 0) n_minus = 1;
  for (size_t i = 0; i < lut_.size(); ++i) {
    // Likelihoods H+/n+ and H-/n- compared on a common denominator:
    // hp = H+ n- prior, hm = H- n+ (prior in Q8). Both < 2^19 * 2^19 * 2^12.
    const uint64_t hp = (static_cast<uint64_t>(h_plus_[i]) + static_cast<uint64_t>(params.smoothing)) * n_minus *
                        static_cast<uint64_t>(params.prior_scale_q8);
    const uint64_t hm = (static_cast<uint64_t>(h_minus_[i]) + static_cast<uint64_t>(params.smoothing)) * n_plus * 256u;
    if (hp <= hm || h_plus_[i] == 0) {
      lut_[i] = 0;  // ratio test fails (eq. 2.9), or never seen on the skin region
      continue;
    }
    // p = hp / (hp + hm) in Q0.8, rounded; > 127 here since hp > hm. Scaled
    // down first so that 255 * hp cannot overflow.
    uint64_t a = hp, b = hm;
    while (a > (uint64_t{1} << 54)) {
      a >>= 1;
      b >>= 1;
    }
    lut_[i] = static_cast<uint8_t>(RoundedDiv(static_cast<int64_t>(a) * 255, static_cast<int64_t>(a + b)));
  }
  valid_ = true;
  return Status::kOk;
}

Status SkinModel::ProbabilityMap(ConstRgbView image, GrayView out) const {
  if (!valid_) return Status::kNotInitialised;
  if (!image.IsValid() || !out.IsValid() || !SameSize(image, out)) return Status::kInvalidArgument;
  const kernels::PixelKernels& k = kernels::SimdPixelKernels();
  for (int32_t y = 0; y < image.height(); ++y) k.skin_lookup_row(image.Row(y), image.width(), lut_.data(), out.Row(y));
  return Status::kOk;
}

}  // namespace hpe::face
