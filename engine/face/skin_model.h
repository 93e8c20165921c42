// Adaptive skin-colour model (thesis 2.3.3): rg-chromaticity histograms of a
// known skin region (H+, the verified face) and of the rest of the image (H-),
// turned into a lookup table of p(skin | colour) by Bayes' rule.
//
// Chromaticity: r = R / (R + G + B), g = G / (R + G + B), quantised to
// kSkinBins bins per axis (bin = floor(r * kSkinBins), computed with an integer
// reciprocal table; R + G + B == 0 maps to the black bin (0, 0)).
//
// With n+ skin pixels and n- others, Bayes' rule (eq. 2.8) gives
//   p(skin | x) / p(not skin | x) = [H+(x) / n+] / [H-(x) / n-] * P(skin) / P(not skin).
// Taken with the empirical priors n+/n and n-/n the priors cancel and the
// test is H+(x) > H-(x): a face of a few hundred pixels then loses every
// colour that a wooden floor or a table shares with it. The engine therefore
// takes the prior odds as a parameter, `prior_scale_q8` (Q8, 256 = even
// odds): the table holds
//   p(skin | x) = H+ n- s / (H+ n- s + H- n+)      (s = prior odds)
// in Q0.8 (0..255) for bins where the ratio exceeds 1 (eq. 2.9) and 0
// elsewhere.
#pragma once

#include <array>
#include <cstdint>

#include "engine/core/image_view.h"
#include "engine/core/status.h"

namespace hpe::face {

inline constexpr int kSkinBins = 64;  // per rg axis: 4096 colour bins
inline constexpr int kSkinLutSize = kSkinBins * kSkinBins;

struct SkinModelParams {
  // Prior odds P(skin) / P(not skin), Q8 (256 = even odds): > 256 favours
  // skin. Range 16..4096.
  int32_t prior_scale_q8 = 256;
  // Laplace smoothing added to both histograms per bin (counts). 0..1000.
  int32_t smoothing = 1;
  // Minimum skin pixels for a model to be built. 16..(640*480).
  int32_t min_skin_pixels = 64;
  // BuildFromBox: pixels around the skin box, up to this fraction (Q8) of the
  // box's width/height on each side, count in neither histogram. A face
  // detection covers only the inner face; the cheeks, forehead and neck just
  // outside it are skin too and would otherwise teach H- that skin is not
  // skin. 0..1024 (0 = the thesis' plain "rest of the image").
  int32_t exclude_margin_q8 = 192;

  Status Validate() const;
};

// Bin index of an RGB colour: g_bin * kSkinBins + r_bin.
int32_t SkinBin(uint8_t r, uint8_t g, uint8_t b);

class SkinModel {
 public:
  // Validates and keeps the parameters of every later Build (a model built
  // before stays in place).
  Status Init(const SkinModelParams& params);

  // Builds H+ from the pixels of `image` where `skin_mask` != 0 and H- from
  // the others (skin_mask must have the image's size). Refuses too few skin
  // pixels (kNoData), and kNotInitialised before Init; on failure the previous
  // model stays in place.
  Status Build(ConstRgbView image, ConstGrayView skin_mask);

  // The same with the skin region given as a rectangle (x, y, w, h) inside
  // the image, e.g. the inner part of a verified Viola-Jones detection.
  Status BuildFromBox(ConstRgbView image, int32_t x, int32_t y, int32_t w, int32_t h);

  bool valid() const { return valid_; }
  void Reset() { valid_ = false; }

  // p(skin | colour) in Q0.8 for one colour; 0 when the model is not valid.
  uint8_t Probability(uint8_t r, uint8_t g, uint8_t b) const {
    return valid_ ? lut_[static_cast<size_t>(SkinBin(r, g, b))] : 0;
  }

  // Probability map (thesis figure 2.12): out(x, y) = Probability(image(x, y)).
  // Sizes must match; kNotInitialised without a model.
  Status ProbabilityMap(ConstRgbView image, GrayView out) const;

  const std::array<uint8_t, kSkinLutSize>& lut() const { return lut_; }

 private:
  Status BuildFromHistograms();

  SkinModelParams params_;
  bool initialised_ = false;

  std::array<uint32_t, kSkinLutSize> h_plus_{};
  std::array<uint32_t, kSkinLutSize> h_minus_{};
  std::array<uint8_t, kSkinLutSize> lut_{};
  bool valid_ = false;
};

}  // namespace hpe::face
