#include "tools/lib/stereo/stereo_eval.h"

#include "tools/common/cli.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace hpe::tools::stereo {

bool ParseGtScale(const std::string& text, int* scale, std::string* error) {
  static const std::string kKey = "GT scale: disparity = value / ";
  size_t start = 0;
  while (start <= text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(start, end - start);
    const size_t p = line.find(kKey);
    if (p != std::string::npos) {
      const std::string v = line.substr(p + kKey.size());
      size_t digits = 0;
      while (digits < v.size() && digits < 4 && v[digits] >= '0' && v[digits] <= '9') ++digits;
      const bool rest_blank = v.find_first_not_of(" \t\r", digits) == std::string::npos;
      const int n = digits > 0 && digits < 4 && rest_blank ? std::stoi(v.substr(0, digits)) : 0;
      if (n < 1 || n > 256) {
        *error = "'GT scale' is '" + v + "', not a whole number 1..256";
        return false;
      }
      *scale = n;
      return true;
    }
    start = end + 1;
  }
  *error = "no 'GT scale: disparity = value / N' line";
  return false;
}

bool LoadStereoSet(const std::string& dir, const std::string& name, StereoSet* out, std::string* error) {
  out->name = name;
  if (!io::ReadPnm(dir + "/left.pgm", &out->left, error, 1)) return false;
  if (!io::ReadPnm(dir + "/right.pgm", &out->right, error, 1)) return false;
  if (!io::ReadPnm(dir + "/gt_left.pgm", &out->gt, error, 1)) return false;
  // Sets without masks (most of the 2001 ones): every pixel is evaluated where the GT is known.
  out->has_masks = std::filesystem::exists(dir + "/mask_nonocc.pgm") || std::filesystem::exists(dir + "/mask_all.pgm");
  if (out->has_masks) {
    if (!io::ReadPnm(dir + "/mask_nonocc.pgm", &out->mask_nonocc, error, 1)) return false;
    if (!io::ReadPnm(dir + "/mask_all.pgm", &out->mask_all, error, 1)) return false;
  } else {
    out->mask_all = out->left;
    std::fill(out->mask_all.pixels.begin(), out->mask_all.pixels.end(), uint8_t{255});
    out->mask_nonocc = out->mask_all;
  }
  for (const io::Image* im : {&out->right, &out->gt, &out->mask_nonocc, &out->mask_all}) {
    if (im->width != out->left.width || im->height != out->left.height) {
      *error = dir + ": the images are not all of left.pgm's size " + std::to_string(out->left.width) + "x" +
               std::to_string(out->left.height);
      return false;
    }
  }
  std::vector<uint8_t> info;
  if (!cli::ReadFile(dir + "/info.txt", &info, error)) return false;
  std::string why;
  if (!ParseGtScale(std::string(info.begin(), info.end()), &out->gt_scale, &why)) {
    *error = dir + "/info.txt: " + why;
    return false;
  }
  return true;
}

BadRate EvaluateBad(const std::vector<int16_t>& disp16, int16_t invalid_value, const StereoSet& set,
                    const io::Image& mask, double threshold_px) {
  BadRate r;
  const int w = set.gt.width, h = set.gt.height;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      if (mask.pixels[i] != 255 || set.gt.pixels[i] == 0) continue;
      ++r.evaluated;
      const int16_t d = disp16[i];
      if (d == invalid_value) {
        ++r.invalid;
        ++r.bad;
        continue;
      }
      const double err = std::fabs(d / 16.0 - static_cast<double>(set.gt.pixels[i]) / set.gt_scale);
      if (err > threshold_px) ++r.bad;
    }
  }
  return r;
}

io::FloatImage DisparityToFloat(const std::vector<int16_t>& disp16, int width, int height,
                                int16_t invalid_value) {
  io::FloatImage f;
  f.width = width;
  f.height = height;
  f.data.resize(static_cast<size_t>(width) * height);
  for (size_t i = 0; i < f.data.size(); ++i) {
    f.data[i] = disp16[i] == invalid_value ? std::numeric_limits<float>::infinity()
                                           : static_cast<float>(disp16[i]) / 16.0f;
  }
  return f;
}

}  // namespace hpe::tools::stereo
