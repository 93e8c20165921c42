#include "tools/lib/stereo/stereo_eval.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace hpe::tools::stereo {

namespace {
int ScaleFromInfo(const std::string& dir) {
  std::ifstream f(dir + "/info.txt");
  std::string line;
  while (std::getline(f, line)) {
    const auto p = line.find("GT scale: disparity = value / ");
    if (p != std::string::npos) return std::atoi(line.c_str() + p + 30);
  }
  return 0;
}
}  // namespace

bool LoadStereoSet(const std::string& dir, const std::string& name, StereoSet* out, std::string* error) {
  out->name = name;
  if (!io::ReadPnm(dir + "/left.pgm", &out->left, error, 1)) return false;
  if (!io::ReadPnm(dir + "/right.pgm", &out->right, error, 1)) return false;
  if (!io::ReadPnm(dir + "/gt_left.pgm", &out->gt, error, 1)) return false;
  if (!io::ReadPnm(dir + "/mask_nonocc.pgm", &out->mask_nonocc, error, 1)) return false;
  if (!io::ReadPnm(dir + "/mask_all.pgm", &out->mask_all, error, 1)) return false;
  out->gt_scale = ScaleFromInfo(dir);
  if (out->gt_scale <= 0) {
    *error = dir + "/info.txt: no 'GT scale' line";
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
