// Host helpers around engine/stereo: load a pair, convert disparity to
// pixels, bad-pixel rates against Middlebury ground truth.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tools/common/image_io.h"

namespace hpe::tools::stereo {

// A Middlebury-style set in ../shared/data/stereo/<name>: left.pgm, right.pgm,
// gt_left.pgm (value / scale pixels, 0 unknown), mask_nonocc.pgm, mask_all.pgm.
struct StereoSet {
  std::string name;
  io::Image left, right, gt, mask_nonocc, mask_all;
  int gt_scale = 1;
  bool has_masks = true;  // false: no mask files; both masks are all 255 (every known-GT pixel)
};

// Reads the set (every image of left.pgm's size; without mask files both
// masks are all 255); gt_scale from
// <dir>/info.txt ("GT scale: disparity = value / N").
bool LoadStereoSet(const std::string& dir, const std::string& name, StereoSet* out, std::string* error);
// The info.txt rule: the first line holding "GT scale: disparity = value / "
// followed by a whole number 1..256 (and nothing else but blanks).
bool ParseGtScale(const std::string& text, int* scale, std::string* error);

struct BadRate {
  int64_t evaluated = 0;  // pixels with mask 255 and known GT
  int64_t bad = 0;        // of those: invalid, or |d - gt| > threshold
  int64_t invalid = 0;    // of those: no disparity
  double rate() const { return evaluated > 0 ? static_cast<double>(bad) / evaluated : 0.0; }
  double density() const { return evaluated > 0 ? 1.0 - static_cast<double>(invalid) / evaluated : 0.0; }
};

// disp16: width*height values in 1/16 px, invalid_value marks no disparity.
// threshold_px: 1.0, 2.0... Invalid pixels count as bad (Middlebury rule).
BadRate EvaluateBad(const std::vector<int16_t>& disp16, int16_t invalid_value, const StereoSet& set,
                    const io::Image& mask, double threshold_px);

// 1/16 px -> pixels, invalid -> +inf.
io::FloatImage DisparityToFloat(const std::vector<int16_t>& disp16, int width, int height,
                                int16_t invalid_value);

}  // namespace hpe::tools::stereo
