// Agreement of the engine's fixed-point Viola-Jones with OpenCV's
// CascadeClassifier on the same cascade (host only): real photos of
// ../shared/data/heads and the LFW crops of lfw_subset.npy.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include "engine/core/arena.h"
#include "engine/face/cascade.h"
#include "engine/face/detect.h"
#include "engine/face/detect_resize.h"
#include "tests/support/shared_data.h"
#include "tools/common/face_compare.h"
#include "tools/lib/cascade/haar_cascade.h"

namespace hpe::face {
namespace {

Cascade g_cascade;
WithScratch<FaceDetector> g_detector;
FaceDetections g_faces;

bool LoadBoth(const std::string& xml_name, cv::CascadeClassifier* cvc) {
  const std::string path = tools::OpenCvCascadePath(xml_name);
  std::vector<uint8_t> blob;
  std::string err;
  if (!tools::LoadCascadeFileAsBlob(path, &blob, &err)) return false;
  if (LoadCascadeBlob(blob, &g_cascade) != Status::kOk) return false;
  return cvc->load(path);
}

std::vector<tools::Box> Engine(const cv::Mat& gray, double scale, int min_neighbors, int min_size, int max_size) {
  DetectParams p;
  p.scale_factor_q24 = static_cast<uint32_t>(std::llround(scale * 16777216.0));
  p.min_neighbors = min_neighbors;
  p.min_width = p.min_height = min_size;
  p.max_width = p.max_height = max_size;
  EXPECT_EQ(g_detector.Init(&g_cascade, p), Status::kOk);
  const ConstGrayView v(gray.ptr<uint8_t>(), gray.cols, gray.rows, static_cast<int32_t>(gray.step));
  EXPECT_EQ(g_detector.Detect(v, &g_faces), Status::kOk);
  EXPECT_FALSE(g_faces.truncated);
  std::vector<tools::Box> out;
  for (int32_t i = 0; i < g_faces.count; ++i) {
    const Rect& r = g_faces.faces[i];
    out.push_back({r.x, r.y, r.w, r.h});
  }
  return out;
}

std::vector<tools::Box> OpenCv(cv::CascadeClassifier* cvc, const cv::Mat& gray, double scale, int min_neighbors,
                               int min_size, int max_size) {
  std::vector<cv::Rect> r;
  cvc->detectMultiScale(gray, r, scale, min_neighbors, 0, cv::Size(min_size, min_size), cv::Size(max_size, max_size));
  std::vector<tools::Box> out;
  for (const cv::Rect& x : r) out.push_back({x.x, x.y, x.width, x.height});
  return out;
}

std::vector<std::string> Photos() {
  std::vector<std::string> p;
  for (const char* f : {"heads/face_photos/astronaut.png", "heads/face_photos/camera.png",
                        "heads/face_photos/messi5.jpg"}) {
    if (test::SharedDataExists(f)) p.push_back(test::SharedData(f));
  }
  const std::string dir = test::SharedData("heads/aflw2000_subset");
  if (std::filesystem::is_directory(dir)) {
    std::vector<std::string> a;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      if (e.path().extension() == ".jpg") a.push_back(e.path().string());
    }
    std::sort(a.begin(), a.end());
    p.insert(p.end(), a.begin(), a.end());
  }
  return p;
}

// Gray, shrunk (INTER_AREA, aspect kept) to fit 640x480 when larger.
cv::Mat LoadGray(const std::string& path, bool stretch_to_vga) {
  cv::Mat g = cv::imread(path, cv::IMREAD_GRAYSCALE);
  if (g.empty()) return g;
  if (stretch_to_vga) {
    cv::Mat o;
    cv::resize(g, o, cv::Size(640, 480), 0, 0, cv::INTER_AREA);
    return o;
  }
  if (g.cols > kMaxImageWidth || g.rows > kMaxImageHeight) {
    const double s = std::min(static_cast<double>(kMaxImageWidth) / g.cols, static_cast<double>(kMaxImageHeight) / g.rows);
    cv::Mat o;
    cv::resize(g, o, cv::Size(static_cast<int>(g.cols * s), static_cast<int>(g.rows * s)), 0, 0, cv::INTER_AREA);
    return o;
  }
  return g;
}

TEST(CascadeOpenCv, PyramidResizeMatchesInterLinearExact) {
  HPE_REQUIRE_SHARED_DATA("heads/face_photos/messi5.jpg");
  const cv::Mat g = LoadGray(test::SharedData("heads/face_photos/messi5.jpg"), true);
  ASSERT_FALSE(g.empty());
  static uint8_t out[kMaxImageWidth * kMaxImageHeight];
  int64_t equal = 0, total = 0, off_by_more = 0;
  for (double f = 1.1; f < 20; f *= 1.1) {
    const int w = static_cast<int>(std::lround(640 / f)), h = static_cast<int>(std::lround(480 / f));
    cv::Mat ref;
    cv::resize(g, ref, cv::Size(w, h), 0, 0, cv::INTER_LINEAR_EXACT);
    ASSERT_EQ(ResizeBilinearU8(ConstGrayView(g.ptr<uint8_t>(), 640, 480, static_cast<int32_t>(g.step)),
                               GrayView(out, w, h)),
              Status::kOk);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const int d = std::abs(static_cast<int>(out[y * w + x]) - ref.at<uint8_t>(y, x));
        equal += d == 0;
        off_by_more += d > 1;
        ++total;
      }
  }
  const double pct = 100.0 * static_cast<double>(equal) / static_cast<double>(total);
  std::printf("[ figures  ] pyramid resize = INTER_LINEAR_EXACT on %.3f%% of %lld pixels, %lld differ by > 1\n", pct,
              static_cast<long long>(total), static_cast<long long>(off_by_more));
  RecordProperty("resize_equal_percent", std::to_string(pct));
  EXPECT_GE(pct, 99.0);
  EXPECT_EQ(off_by_more, 0);
}

struct Config {
  const char* cascade;
  double scale;
  int min_neighbors;
  bool vga;
};

TEST(CascadeOpenCv, PhotosAgreeWithDetectMultiScale) {
  HPE_REQUIRE_SHARED_DATA("heads/face_photos/astronaut.png");
  const Config configs[] = {
      {"haarcascade_frontalface_default.xml", 1.1, 3, false}, {"haarcascade_frontalface_default.xml", 1.1, 3, true},
      {"haarcascade_frontalface_default.xml", 1.2, 3, false}, {"haarcascade_frontalface_default.xml", 1.05, 5, false},
      {"haarcascade_frontalface_alt2.xml", 1.1, 3, false},    {"haarcascade_frontalface_alt2.xml", 1.1, 3, true},
  };
  int ref = 0, matched = 0, extra = 0;
  int64_t raw_ref = 0, raw_same = 0, raw_engine = 0;
  cv::setNumThreads(1);
  for (const Config& c : configs) {
    cv::CascadeClassifier cvc;
    if (!LoadBoth(c.cascade, &cvc)) GTEST_SKIP() << c.cascade << " not available: skipped";
    for (const std::string& path : Photos()) {
      const cv::Mat g = LoadGray(path, c.vga);
      ASSERT_FALSE(g.empty()) << path;
      const auto a = OpenCv(&cvc, g, c.scale, c.min_neighbors, 0, 0);
      const auto b = Engine(g, c.scale, c.min_neighbors, 0, 0);
      const tools::MatchCount m = tools::MatchBoxes(a, b);
      ref += m.reference;
      matched += m.matched;
      extra += m.extra();
      if (m.matched != m.reference || m.extra() != 0) {
        std::printf("[ differs  ] %s %s scale %.2f: opencv %d engine %d matched %d\n", c.cascade,
                    std::filesystem::path(path).filename().c_str(), c.scale, m.reference, m.test, m.matched);
      }
      // Raw windows (no grouping): exact rectangles in common (two configs, to keep the test short).
      if (c.scale != 1.1 || c.vga) continue;
      const auto ra = OpenCv(&cvc, g, c.scale, 0, 0, 0);
      const auto rb = Engine(g, c.scale, 0, 0, 0);
      auto key = [](const tools::Box& r) {
        return (static_cast<int64_t>(r.x) << 40) | (static_cast<int64_t>(r.y) << 20) | r.w;
      };
      std::vector<int64_t> ka, kb;
      for (const auto& r : ra) ka.push_back(key(r));
      for (const auto& r : rb) kb.push_back(key(r));
      std::sort(ka.begin(), ka.end());
      std::sort(kb.begin(), kb.end());
      std::vector<int64_t> common;
      std::set_intersection(ka.begin(), ka.end(), kb.begin(), kb.end(), std::back_inserter(common));
      raw_ref += static_cast<int64_t>(ka.size());
      raw_engine += static_cast<int64_t>(kb.size());
      raw_same += static_cast<int64_t>(common.size());
    }
  }
  ASSERT_GT(ref, 0);
  const double match_pct = 100.0 * matched / ref, extra_pct = 100.0 * extra / ref;
  std::printf("[ figures  ] photos: OpenCV faces %d, matched by the engine %d (%.1f%%), engine extra %d (%.1f%%)\n", ref,
              matched, match_pct, extra, extra_pct);
  std::printf("[ figures  ] raw windows: OpenCV %lld, engine %lld, identical %lld (%.2f%% of OpenCV's)\n",
              static_cast<long long>(raw_ref), static_cast<long long>(raw_engine), static_cast<long long>(raw_same),
              100.0 * static_cast<double>(raw_same) / static_cast<double>(std::max<int64_t>(raw_ref, 1)));
  RecordProperty("match_percent", std::to_string(match_pct));
  RecordProperty("extra_percent", std::to_string(extra_pct));
  EXPECT_GE(match_pct, 95.0);
  EXPECT_LE(extra_pct, 5.0);
  EXPECT_GE(100.0 * static_cast<double>(raw_same), 99.0 * static_cast<double>(raw_ref));
  EXPECT_GE(100.0 * static_cast<double>(raw_same), 99.0 * static_cast<double>(raw_engine));
}

// numpy .npy (version 1 or 2), '<f8', C order, shape (N, H, W).
bool ReadNpy3(const std::string& path, std::vector<double>* data, int* n, int* h, int* w, std::string* err) {
  std::ifstream f(path, std::ios::binary);
  std::vector<uint8_t> b((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (b.size() < 12 || std::memcmp(b.data(), "\x93NUMPY", 6) != 0) {
    *err = "not an .npy file";
    return false;
  }
  const int major = b[6];
  size_t hlen = 0, hoff = 0;
  if (major == 1) {
    hlen = b[8] | (b[9] << 8);
    hoff = 10;
  } else {
    hlen = b[8] | (b[9] << 8) | (b[10] << 16) | (static_cast<size_t>(b[11]) << 24);
    hoff = 12;
  }
  if (hoff + hlen > b.size()) {
    *err = "truncated header";
    return false;
  }
  const std::string hdr(b.begin() + static_cast<long>(hoff), b.begin() + static_cast<long>(hoff + hlen));
  if (hdr.find("'descr': '<f8'") == std::string::npos || hdr.find("'fortran_order': False") == std::string::npos) {
    *err = "expected little-endian float64 in C order: " + hdr;
    return false;
  }
  const size_t sp = hdr.find("'shape': (");
  if (sp == std::string::npos || std::sscanf(hdr.c_str() + sp + 10, "%d, %d, %d", n, h, w) != 3) {
    *err = "expected a 3-D shape: " + hdr;
    return false;
  }
  const size_t count = static_cast<size_t>(*n) * static_cast<size_t>(*h) * static_cast<size_t>(*w);
  if (hoff + hlen + count * 8 != b.size()) {
    *err = "data size does not match the shape";
    return false;
  }
  data->resize(count);
  std::memcpy(data->data(), b.data() + hoff + hlen, count * 8);  // host is little-endian (x86-64)
  return true;
}

TEST(CascadeOpenCv, LfwSingleWindowDecisions) {
  HPE_REQUIRE_SHARED_DATA("heads/face_photos/lfw_subset.npy");
  std::vector<double> d;
  int n = 0, h = 0, w = 0;
  std::string err;
  ASSERT_TRUE(ReadNpy3(test::SharedData("heads/face_photos/lfw_subset.npy"), &d, &n, &h, &w, &err)) << err;
  ASSERT_EQ(n, 200);
  for (const char* name : {"haarcascade_frontalface_default.xml", "haarcascade_frontalface_alt2.xml"}) {
    cv::CascadeClassifier cvc;
    if (!LoadBoth(name, &cvc)) GTEST_SKIP() << name << " not available: skipped";
    const int win = g_cascade.window_width;
    int same = 0, cv_faces = 0, cv_nonfaces = 0, engine_accepts = 0;
    for (int i = 0; i < n; ++i) {
      cv::Mat crop(h, w, CV_8U);
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const double v = d[(static_cast<size_t>(i) * h + y) * w + x] * 255.0;
          crop.at<uint8_t>(y, x) = static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L));
        }
      const bool a = !OpenCv(&cvc, crop, 1.1, 0, win, win).empty();
      const bool b = !Engine(crop, 1.1, 0, win, win).empty();
      same += a == b;
      if (a) (i < 100 ? cv_faces : cv_nonfaces) += 1;
      engine_accepts += b;
    }
    const double pct = 100.0 * same / n;
    std::printf("[ figures  ] LFW %s: single-window decision equal on %d/%d (%.1f%%); OpenCV accepts %d faces, %d "
                "non-faces; engine accepts %d\n",
                name, same, n, pct, cv_faces, cv_nonfaces, engine_accepts);
    RecordProperty(std::string("lfw_equal_percent_") + name, std::to_string(pct));
    EXPECT_GE(pct, 99.0) << name;
  }
}

TEST(CascadeOpenCv, DetectCommandPrintsTheEngineFaces) {
  HPE_REQUIRE_SHARED_DATA("heads/face_photos/messi5.jpg");
  cv::CascadeClassifier cvc;
  if (!LoadBoth("haarcascade_frontalface_default.xml", &cvc)) GTEST_SKIP() << "no cascade: skipped";
  const cv::Mat g = LoadGray(test::SharedData("heads/face_photos/messi5.jpg"), false);
  const std::string dir = ::testing::TempDir();
  const std::string pgm = dir + "/hpe_detect_messi5.pgm", csv = dir + "/hpe_detect_messi5.csv";
  const std::string out = dir + "/hpe_detect_messi5.out", err = dir + "/hpe_detect_messi5.err";
  ASSERT_TRUE(cv::imwrite(pgm, g));
  const std::string cmd = std::string(HPE_BIN) + " detect " + pgm + " -o " + csv + " --repeat 3 > " + out + " 2> " + err;
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream fo(out), fe(err);
  std::string printed((std::istreambuf_iterator<char>(fo)), std::istreambuf_iterator<char>());
  std::string timing((std::istreambuf_iterator<char>(fe)), std::istreambuf_iterator<char>());
  std::string expect;
  for (const tools::Box& b : Engine(g, 1.1, 3, 0, 0)) {
    expect += std::to_string(b.x) + "," + std::to_string(b.y) + "," + std::to_string(b.w) + "," + std::to_string(b.h) + "\n";
  }
  EXPECT_FALSE(expect.empty());
  EXPECT_EQ(printed, expect);
  EXPECT_NE(timing.find("detect_ms="), std::string::npos) << timing;
  std::ifstream fc(csv);
  std::string header;
  std::getline(fc, header);
  EXPECT_EQ(header, "x,y,w,h,neighbors");
  // The same faces from a converted blob file (hpe cascade -o) as from the XML.
  const std::string blob = dir + "/hpe_detect_default.blob", out2 = dir + "/hpe_detect_messi5_blob.out";
  const std::string conv = std::string(HPE_BIN) + " cascade " + tools::DefaultFrontalFaceCascadePath() + " -o " + blob +
                           " > /dev/null";
  ASSERT_EQ(std::system(conv.c_str()), 0) << conv;
  const std::string cmd2 = std::string(HPE_BIN) + " detect " + pgm + " --cascade " + blob + " > " + out2;
  ASSERT_EQ(std::system(cmd2.c_str()), 0) << cmd2;
  std::ifstream fo2(out2);
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(fo2)), std::istreambuf_iterator<char>()), expect);
}

}  // namespace
}  // namespace hpe::face
