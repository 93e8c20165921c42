// synth_haar_check DIR [--cascade FILE] [--max-angle DEG] [--limit N]
// Runs OpenCV's Haar frontal-face cascade on the near-frontal frames of an
// `hpe synth` dataset (|pan|, |tilt| < max-angle) and reports the detection
// rate: a frame counts as found when a detection's centre lies on the head mask
// (frames without a mask count as missed).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

namespace {

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(f);
  if (!s.empty() && s.back() == ',') out.push_back("");  // a trailing empty field
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir, cascade_path = "/usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml";
  double max_angle = 20;
  long limit = 1000000;
  bool verbose = false;
  int upscale = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--cascade" && i + 1 < argc) cascade_path = argv[++i];
    else if (a == "--max-angle" && i + 1 < argc) max_angle = std::atof(argv[++i]);
    else if (a == "--limit" && i + 1 < argc) limit = std::atol(argv[++i]);
    else if (a == "--verbose") verbose = true;
    else if (a == "--upscale" && i + 1 < argc) upscale = std::max(1, std::atoi(argv[++i]));
    else if (a == "--help" || a == "-h") {
      std::printf("usage: synth_haar_check DIR [--cascade FILE] [--max-angle DEG] [--limit N] [--upscale K] [--verbose]\n");
      return 0;
    } else dir = a;
  }
  if (dir.empty()) {
    std::fprintf(stderr, "synth_haar_check: missing DIR\n");
    return 2;
  }
  cv::CascadeClassifier cascade;
  if (!cascade.load(cascade_path)) {
    std::fprintf(stderr, "synth_haar_check: cannot load %s\n", cascade_path.c_str());
    return 1;
  }
  std::ifstream csv(dir + "/frames.csv");
  std::string line;
  if (!std::getline(csv, line)) {
    std::fprintf(stderr, "synth_haar_check: cannot read %s/frames.csv\n", dir.c_str());
    return 1;
  }
  std::map<std::string, size_t> col;
  const std::vector<std::string> header = Split(line);
  for (size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  for (const char* need : {"left", "pan", "tilt"})
    if (!col.count(need)) {
      std::fprintf(stderr, "synth_haar_check: frames.csv has no column %s\n", need);
      return 1;
    }
  long tested = 0, found = 0, false_pos = 0;
  while (std::getline(csv, line) && tested < limit) {
    const std::vector<std::string> f = Split(line);
    if (f.size() < header.size()) continue;
    const double pan = std::atof(f[col["pan"]].c_str()), tilt = std::atof(f[col["tilt"]].c_str());
    if (std::fabs(pan) >= max_angle || std::fabs(tilt) >= max_angle) continue;
    cv::Mat img = cv::imread(dir + "/" + f[col["left"]], cv::IMREAD_GRAYSCALE);
    if (img.empty()) continue;
    if (upscale > 1) cv::resize(img, img, cv::Size(), upscale, upscale, cv::INTER_LINEAR);
    cv::Mat mask;
    if (col.count("mask") && !f[col["mask"]].empty()) mask = cv::imread(dir + "/" + f[col["mask"]], cv::IMREAD_GRAYSCALE);
    std::vector<cv::Rect> faces;
    cascade.detectMultiScale(img, faces, 1.1, 3, 0, cv::Size(20, 20));
    bool hit = false;
    for (const cv::Rect& r : faces) {
      const cv::Point c((r.x + r.width / 2) / upscale, (r.y + r.height / 2) / upscale);
      const bool on = !mask.empty() && mask.at<uint8_t>(c) > 0;
      if (on) hit = true;
      else ++false_pos;
    }
    ++tested;
    found += hit;
    if (verbose) std::printf("%s pan %.1f tilt %.1f: %zu detections, %s\n", f[col["left"]].c_str(), pan, tilt,
                             faces.size(), hit ? "found" : "missed");
  }
  std::printf("near-frontal frames (|pan|, |tilt| < %.0f): %ld, found %ld (%.1f%%), detections off the head %ld\n",
              max_angle, tested, found, tested ? 100.0 * found / tested : 0.0, false_pos);
  return 0;
}
