// hpe synth: the ground truth agrees with the rendered images.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "tools/common/cli.h"
#include "tools/common/image_io.h"
#include "tools/common/dataset.h"
#include "tools/hpe/commands.h"
#include "tests/support/shared_data.h"
#include "tools/synth/dataset.h"
#include "tools/synth/scan.h"

namespace hpe::synth {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(f);
  if (!s.empty() && s.back() == ',') out.push_back("");
  return out;
}

struct Csv {
  std::vector<std::string> header;
  std::map<std::string, size_t> col;
  std::vector<std::vector<std::string>> rows;
  const std::string& at(size_t r, const std::string& name) const { return rows[r][col.at(name)]; }
  double num(size_t r, const std::string& name) const { return std::atof(at(r, name).c_str()); }
};

Csv ReadCsv(const std::string& path) {
  Csv c;
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return c;
  c.header = Split(line);
  for (size_t i = 0; i < c.header.size(); ++i) c.col[c.header[i]] = i;
  while (std::getline(in, line)) c.rows.push_back(Split(line));
  return c;
}

// Per process: ctest runs every test case as its own process, several at once.
// Removed again when the process ends.
std::vector<fs::path>& TempDirs() {
  static std::vector<fs::path> dirs;
  return dirs;
}
std::string TempDir(const std::string& name) {
  const fs::path p = fs::path(testing::TempDir()) / ("hpe_synth_" + name + "_" + std::to_string(::getpid()));
  std::error_code ec;
  fs::remove_all(p, ec);
  if (TempDirs().empty()) {
    std::atexit([] {
      std::error_code e;
      for (const fs::path& d : TempDirs()) fs::remove_all(d, e);
    });
  }
  TempDirs().push_back(p);
  return p.string();
}

// A small dataset: 2 persons x 2 lightings x 6 frames, robot scenario (wide poses).
const std::string& Dataset() {
  static const std::string dir = [] {
    SynthOptions o;
    o.out_dir = TempDir("main");
    o.seed = 7;
    o.persons = 2;
    o.frames = 6;
    o.fps = 2;  // far apart in time: varied poses
    o.scenario = Scenario::kRobot;
    o.lightings = {LightingKind::kDaylight, LightingKind::kLamp};
    o.progress = false;
    std::string err;
    int64_t n = 0;
    EXPECT_TRUE(WriteDataset(o, &err, &n)) << err;
    EXPECT_EQ(n, 24);
    return o.out_dir;
  }();
  return dir;
}

TEST(Synth, FramesCsvHasTheRequiredColumns) {
  const Csv c = ReadCsv(Dataset() + "/frames.csv");
  for (const char* name : {"frame", "time_us", "left", "right", "colour", "disparity", "pan", "tilt", "roll", "x_mm",
                           "y_mm", "z_mm", "person", "lighting"})
    EXPECT_TRUE(c.col.count(name)) << "missing column " << name;
  ASSERT_EQ(c.rows.size(), 24u);
  int64_t last_time = -1;
  for (size_t r = 0; r < c.rows.size(); ++r) {
    ASSERT_EQ(c.rows[r].size(), c.header.size());
    EXPECT_EQ(c.num(r, "frame"), static_cast<double>(r));
    const int64_t t = std::atoll(c.at(r, "time_us").c_str());
    EXPECT_GT(t, last_time);
    last_time = t;
    for (const char* f : {"left", "right", "colour", "disparity"})
      EXPECT_TRUE(fs::exists(Dataset() + "/" + c.at(r, f))) << c.at(r, f);
    EXPECT_TRUE(c.at(r, "lighting") == "daylight" || c.at(r, "lighting") == "lamp");
    EXPECT_LE(std::fabs(c.num(r, "pan")), 90.0);
    EXPECT_GT(c.num(r, "z_mm"), 500.0);
  }
  std::ifstream ini(Dataset() + "/calib.ini");
  std::string first;
  std::getline(ini, first);
  EXPECT_EQ(first.rfind("# SVS Engine v 4.0 Stereo Camera Calibration File", 0), 0u);
  std::stringstream rest;
  rest << ini.rdbuf();
  for (const char* sec : {"[image]", "[stereo]", "[external]", "[left camera]", "[right camera]", "rectified 1", "proj",
                          "rect", "kappa1 0.000000"})
    EXPECT_NE(rest.str().find(sec), std::string::npos) << sec;
}

// --empty N: the room alone before and after the person: no pose, person -1,
// an empty head mask, the same room as the person's frames.
TEST(Synth, EmptyFramesBeforeAndAfterThePerson) {
  SynthOptions o;
  o.out_dir = TempDir("empty");
  o.seed = 9;
  o.frames = 2;
  o.empty_frames = 2;
  o.width = 320;
  o.height = 240;
  o.scenario = Scenario::kDemo;
  o.progress = false;
  std::string err;
  int64_t n = 0;
  ASSERT_TRUE(WriteDataset(o, &err, &n)) << err;
  EXPECT_EQ(n, 6);
  const Csv c = ReadCsv(o.out_dir + "/frames.csv");
  ASSERT_EQ(c.rows.size(), 6u);
  for (size_t r = 0; r < 6; ++r) {
    const bool person = r == 2 || r == 3;
    EXPECT_EQ(c.at(r, "person"), person ? "0" : "-1") << r;
    for (const char* f : {"pan", "tilt", "roll", "x_mm", "y_mm", "z_mm", "body_yaw"})
      EXPECT_EQ(c.at(r, f).empty(), !person) << r << " " << f;
    io::Image mask;
    ASSERT_TRUE(io::ReadPnm(o.out_dir + "/" + c.at(r, "mask"), &mask, &err, 1)) << err;
    size_t head = 0;
    for (uint8_t v : mask.pixels) head += v != 0;
    if (person) EXPECT_GT(head, 100u) << r;
    else EXPECT_EQ(head, 0u) << r;
  }
  // Frame times run on at the frame rate through the empty frames.
  EXPECT_EQ(std::atoll(c.at(5, "time_us").c_str()) - std::atoll(c.at(0, "time_us").c_str()),
            5 * static_cast<long long>(std::llround(1e6 / o.fps)));
}

// Warping the right image by the left-view ground truth gives the left image
// back on textured, non-occluded pixels away from depth edges.
void CheckWarp(const std::string& dir, size_t expect_lightings, double max_mad = 3.0) {
  const Csv c = ReadCsv(dir + "/frames.csv");
  ASSERT_FALSE(c.rows.empty());
  std::map<std::string, std::pair<double, int64_t>> per_lighting;
  for (size_t r = 0; r < c.rows.size(); r += 2) {
    io::Image left, right;
    io::FloatImage disp;
    std::string err;
    ASSERT_TRUE(io::ReadPnm(dir + "/" + c.at(r, "left"), &left, &err, 1)) << err;
    ASSERT_TRUE(io::ReadPnm(dir + "/" + c.at(r, "right"), &right, &err, 1)) << err;
    ASSERT_TRUE(io::ReadPfm(dir + "/" + c.at(r, "disparity"), &disp, &err)) << err;
    const int w = left.width, h = left.height;
    ASSERT_EQ(disp.width, w);
    double sum = 0;
    int64_t n = 0;
    for (int y = 3; y < h - 3; ++y) {
      // Occlusion: a pixel is hidden in the right view when a pixel to its right
      // lands at or left of its own right-image position.
      std::vector<float> min_right(w + 1, 1e9f);
      for (int x = w - 1; x >= 0; --x) {
        const float d = disp.at(x, y);
        min_right[x] = std::min(min_right[x + 1], std::isfinite(d) ? x - d : 1e9f);
      }
      for (int x = 3; x < w - 3; ++x) {
        const float d = disp.at(x, y);
        if (!std::isfinite(d)) continue;
        const float xr = x - d;
        if (xr < 2 || xr > w - 3) continue;
        if (min_right[x + 1] < xr + 1.0f) continue;
        bool edge = false;
        double s1 = 0, s2 = 0;
        for (int dy = -2; dy <= 2 && !edge; ++dy)
          for (int dx = -2; dx <= 2; ++dx) {
            const float dn = disp.at(x + dx, y + dy);
            if (!std::isfinite(dn) || std::fabs(dn - d) > 0.5f) {
              edge = true;
              break;
            }
            const double v = left.row(y + dy)[x + dx];
            s1 += v;
            s2 += v * v;
          }
        if (edge) continue;
        const double var = s2 / 25 - (s1 / 25) * (s1 / 25);
        if (var < 9.0) continue;  // textured: local standard deviation >= 3 levels
        const int x0 = static_cast<int>(std::floor(xr));
        const float t = xr - x0;
        const float warped = (1 - t) * right.row(y)[x0] + t * right.row(y)[x0 + 1];
        sum += std::fabs(warped - left.row(y)[x]);
        ++n;
      }
    }
    ASSERT_GT(n, w * h / 25) << "too few textured non-occluded pixels in frame " << r;
    const double mad = sum / n;
    std::printf("  frame %zu %s: %.3f over %lld\n", r, c.at(r, "lighting").c_str(), mad, static_cast<long long>(n));
    EXPECT_LT(mad, max_mad) << "frame " << r << " (" << c.at(r, "lighting") << ", pan " << c.at(r, "pan") << ")";
    per_lighting[c.at(r, "lighting")].first += sum;
    per_lighting[c.at(r, "lighting")].second += n;
  }
  EXPECT_EQ(per_lighting.size(), expect_lightings);
  for (const auto& [name, acc] : per_lighting)
    std::printf("  %s: mean |left - warped right| = %.3f levels over %lld pixels\n", name.c_str(),
                acc.first / acc.second, static_cast<long long>(acc.second));
}

// The pose in frames.csv agrees with the rendered head: the nose tip and ear
// landmarks (persons.csv, head frame) projected with pan/tilt/roll and the head
// centre land on the head mask, and a visible nose tip has the ground-truth depth.
void CheckLandmarks(const std::string& dir, size_t expect_persons) {
  const Csv c = ReadCsv(dir + "/frames.csv");
  const Csv persons = ReadCsv(dir + "/persons.csv");
  ASSERT_EQ(persons.rows.size(), expect_persons);
  const SynthOptions defaults;
  SynthOptions o;
  o.width = 320;
  o.height = 240;
  const CalibInfo cal = MakeCalib(o);
  int checked = 0, on_mask = 0, depth_checked = 0, wrong_sign_off = 0, wrong_sign_checked = 0;
  for (size_t r = 0; r < c.rows.size(); ++r) {
    io::Image mask;
    io::FloatImage disp;
    std::string err;
    ASSERT_TRUE(io::ReadPnm(dir + "/" + c.at(r, "mask"), &mask, &err, 1)) << err;
    ASSERT_TRUE(io::ReadPfm(dir + "/" + c.at(r, "disparity"), &disp, &err)) << err;
    size_t pid = 0;  // persons.csv row of this frame's person
    while (pid + 1 < persons.rows.size() && persons.num(pid, "person") != c.num(r, "person")) ++pid;
    ASSERT_EQ(persons.num(pid, "person"), c.num(r, "person"));
    const double pan = c.num(r, "pan") * M_PI / 180, tilt = c.num(r, "tilt") * M_PI / 180,
                 roll = c.num(r, "roll") * M_PI / 180;
    // The convention written out independently: head frame x = person's left,
    // y down, face toward -z; R = Ry(-pan) Rx(-tilt) Rz(roll).
    auto rotate = [](double pn, double tl, double rl, double v[3]) {
      double x = v[0] * std::cos(rl) - v[1] * std::sin(rl), y = v[0] * std::sin(rl) + v[1] * std::cos(rl), z = v[2];
      double y2 = y * std::cos(-tl) - z * std::sin(-tl), z2 = y * std::sin(-tl) + z * std::cos(-tl);
      v[0] = x * std::cos(-pn) + z2 * std::sin(-pn);
      v[1] = y2;
      v[2] = -x * std::sin(-pn) + z2 * std::cos(-pn);
    };
    for (const char* lm : {"nose", "ear_left", "ear_right"}) {
      for (int sign = 1; sign >= -1; sign -= 2) {
        double v[3] = {persons.num(pid, std::string(lm) + "_x"), persons.num(pid, std::string(lm) + "_y"),
                       persons.num(pid, std::string(lm) + "_z")};
        rotate(sign * pan, tilt, roll, v);
        v[0] += c.num(r, "x_mm");
        v[1] += c.num(r, "y_mm");
        v[2] += c.num(r, "z_mm");
        const int px = static_cast<int>(std::lround(cal.f * v[0] / v[2] + cal.cx));
        const int py = static_cast<int>(std::lround(cal.f * v[1] / v[2] + cal.cy));
        if (px < 1 || py < 1 || px >= mask.width - 1 || py >= mask.height - 1) continue;
        // On the mask within one pixel (the landmark sits on the silhouette when seen edge-on).
        bool hit = false;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) hit = hit || mask.row(py + dy)[px + dx] > 0;
        if (sign > 0) {
          ++checked;
          on_mask += hit;
          EXPECT_TRUE(hit) << lm << " of frame " << r << " at (" << px << "," << py << ") is off the head";
          if (std::string(lm) == "nose" && std::fabs(pan) < 0.7 && std::fabs(tilt) < 0.7 && mask.row(py)[px] > 0) {
            const double d = disp.at(px, py), d_expect = cal.f * cal.baseline / v[2];
            EXPECT_NEAR(d, d_expect, 0.04 * d_expect) << "nose tip depth, frame " << r << " pan " << c.num(r, "pan") << " tilt " << c.num(r, "tilt") << " px " << px << "," << py;
            ++depth_checked;
          }
        } else if (std::string(lm) == "nose" && std::fabs(pan) > 0.8) {
          ++wrong_sign_checked;
          wrong_sign_off += !hit;
        }
      }
    }
  }
  (void)defaults;
  EXPECT_GT(checked, 10);
  EXPECT_EQ(on_mask, checked);
  EXPECT_GT(depth_checked, 0);
  // The check can tell the pan sign: with the sign flipped, a strongly turned
  // nose falls off the head.
  if (wrong_sign_checked >= 4) {
    EXPECT_GT(wrong_sign_off, 0);
  }
  std::printf("  %d landmarks on the head mask, %d nose depths checked, %d/%d flipped-pan noses off the head\n",
              on_mask, depth_checked, wrong_sign_off, wrong_sign_checked);
}

TEST(Synth, RightWarpedByGroundTruthReproducesLeft) { CheckWarp(Dataset(), 2); }
TEST(Synth, PoseLandmarksLandOnTheRenderedHead) { CheckLandmarks(Dataset(), 2); }

// Without sensor noise the warp residual is the renderer's own inconsistency
// between the views (texture filtering, demosaicing at different phases).
TEST(Synth, RightWarpedByGroundTruthReproducesLeftWithoutNoise) {
  SynthOptions o;
  o.out_dir = TempDir("clean");
  o.seed = 8;
  o.persons = 1;
  o.frames = 4;
  o.fps = 2;
  o.scenario = Scenario::kRobot;
  o.lightings = {LightingKind::kDaylight, LightingKind::kLamp};
  o.noise = false;
  o.progress = false;
  std::string err;
  ASSERT_TRUE(WriteDataset(o, &err, nullptr)) << err;
  CheckWarp(o.out_dir, 2, 2.5);
}

// The same checks with the real head scan (../shared/data; renders go to the
// test's temporary directory only).
TEST(Synth, RealHeadScan) {
  HPE_REQUIRE_SHARED_DATA("heads/leeperrysmith_head/LeePerrySmith.glb");
  if (!JpegSupported()) GTEST_SKIP() << "built without libjpeg: the scan's JPEG texture cannot be read";
  SynthOptions o;
  o.out_dir = TempDir("scan");
  o.seed = 5;
  o.first_person = 3;
  o.persons = 2;
  o.frames = 4;
  o.fps = 2;
  o.scenario = Scenario::kPortrait;
  o.lightings = {LightingKind::kDaylight, LightingKind::kLamp};
  o.progress = false;
  o.mesh_path = hpe::test::SharedData("heads/leeperrysmith_head/LeePerrySmith.glb");
  o.texture_path = hpe::test::SharedData("heads/leeperrysmith_head/Map-COL.jpg");
  std::string err;
  ASSERT_TRUE(WriteDataset(o, &err, nullptr)) << err;
  EXPECT_TRUE(fs::exists(o.out_dir + "/ATTRIBUTION.txt"));
  CheckWarp(o.out_dir, 2);
  CheckLandmarks(o.out_dir, 2);
}

TEST(Synth, GlbReaderRefusesGarbage) {
  const std::string p = TempDir("garbage.glb");
  const std::string junk = "glTF\x02\x00\x00\x00 not really";
  std::string err;
  ASSERT_TRUE(cli::WriteFileAtomic(p, junk.data(), junk.size(), &err)) << err;
  ScanMesh m;
  EXPECT_FALSE(LoadGlb(p, &m, &err));
  EXPECT_FALSE(err.empty());
}

// A glTF binary with its JSON replaced (lengths in the headers made right).
std::vector<uint8_t> WithJson(const std::vector<uint8_t>& glb, std::string json) {
  const auto le32 = [&](size_t at) {
    return static_cast<uint32_t>(glb[at] | (glb[at + 1] << 8) | (glb[at + 2] << 16) | (glb[at + 3] << 24));
  };
  const uint32_t jlen = le32(12);
  const std::vector<uint8_t> rest(glb.begin() + 20 + jlen, glb.end());
  while (json.size() % 4 != 0) json.push_back(' ');
  std::vector<uint8_t> out(glb.begin(), glb.begin() + 20);
  const uint32_t total = static_cast<uint32_t>(20 + json.size() + rest.size());
  for (int i = 0; i < 4; ++i) out[8 + i] = static_cast<uint8_t>(total >> (8 * i));
  for (int i = 0; i < 4; ++i) out[12 + i] = static_cast<uint8_t>(json.size() >> (8 * i));
  out.insert(out.end(), json.begin(), json.end());
  out.insert(out.end(), rest.begin(), rest.end());
  return out;
}

std::string Replaced(std::string s, const std::string& from, const std::string& to) {
  const size_t p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) s.replace(p, from.size(), to);
  return s;
}

// The glTF reader's numbers (issue 13): a head with no triangle, lengths and
// counts past the binary chunk, numbers that are not whole, a header length
// that is not the file's: each refused, naming the file and the accessor.
TEST(Synth, GlbReaderRefusesCountsAndLengthsThatDoNotFit) {
  std::vector<uint8_t> glb;
  std::string err;
  ASSERT_TRUE(cli::ReadFile(std::string(HPE_SOURCE_DIR) + "/tests/fuzz/corpus/fuzz_glb/seed_0", &glb, &err)) << err;
  ScanMesh m;
  ASSERT_TRUE(ParseGlb(glb, "t.glb", &m, &err)) << err;
  EXPECT_EQ(m.positions.size(), 3u);
  EXPECT_EQ(m.indices.size(), 3u);
  const uint32_t jlen = static_cast<uint32_t>(glb[12] | (glb[13] << 8) | (glb[14] << 16) | (glb[15] << 24));
  const std::string json(glb.begin() + 20, glb.begin() + 20 + jlen);
  const std::string idx = "\"componentType\":5123,\"count\":3";
  const struct {
    std::string json;
    const char* says;
  } cases[] = {
      {Replaced(json, idx, "\"componentType\":5123,\"count\":0"), "at least one triangle"},
      {Replaced(json, idx, "\"componentType\":5123,\"count\":2"), "at least one triangle"},
      {Replaced(json, "\"byteLength\":36", "\"byteLength\":4294967295"), "outside the binary chunk"},
      {Replaced(json, "\"byteLength\":36", "\"byteLength\":4294967296"), "not a whole number in range"},
      {Replaced(json, "\"byteLength\":36", "\"byteLength\":36.5"), "not a whole number in range"},
      {Replaced(json, "\"byteOffset\":36", "\"byteOffset\":-36"), "not a whole number in range"},
      {Replaced(json, "\"count\":3,\"type\":\"VEC3\"", "\"count\":1e300,\"type\":\"VEC3\""), "count"},
      {Replaced(json, "\"count\":3,\"type\":\"VEC3\"", "\"count\":4,\"type\":\"VEC3\""), "do not fit"},
      {Replaced(json, "\"POSITION\":0", "\"POSITION\":1e300"), "accessor numbers"},
      {Replaced(json, "\"POSITION\":0", "\"POSITION\":7"), "accessor 7 does not exist"},
  };
  for (const auto& c : cases) {
    const std::vector<uint8_t> bad = WithJson(glb, c.json);
    err.clear();
    EXPECT_FALSE(ParseGlb(bad, "t.glb", &m, &err)) << c.says;
    EXPECT_NE(err.find("t.glb"), std::string::npos) << err;
    EXPECT_NE(err.find(c.says), std::string::npos) << err;
  }
  // Not-a-number where a texture coordinate belongs, a fraction where (a
  // float accessor) an index belongs: refused, not cast to an integer (a NaN
  // index was the fuzzer's finding; it fails the same test as the fraction).
  auto with_first_uv = [](std::vector<uint8_t> f, uint32_t bits) {
    const uint32_t n = static_cast<uint32_t>(f[12] | (f[13] << 8) | (f[14] << 16) | (f[15] << 24));
    const size_t uv0 = 20 + ((n + 3) & ~3u) + 8 + 36;  // BIN chunk: 36 bytes of positions, then the uvs
    for (int k = 0; k < 4; ++k) f[uv0 + static_cast<size_t>(k)] = static_cast<uint8_t>(bits >> (8 * k));
    return f;
  };
  EXPECT_FALSE(ParseGlb(with_first_uv(glb, 0x7FC00000u), "t.glb", &m, &err));
  EXPECT_NE(err.find("texture coordinate is not a finite number"), std::string::npos) << err;
  const std::string float_indices =
      Replaced(json, "{\"bufferView\":2,\"componentType\":5123,\"count\":3,\"type\":\"SCALAR\"}",
               "{\"bufferView\":1,\"componentType\":5126,\"count\":3,\"type\":\"SCALAR\"}");
  ASSERT_TRUE(ParseGlb(WithJson(glb, float_indices), "t.glb", &m, &err)) << err;  // uvs 0, 0, 1: whole indices
  EXPECT_FALSE(ParseGlb(with_first_uv(WithJson(glb, float_indices), 0x3F000000u), "t.glb", &m, &err));  // 0.5
  EXPECT_NE(err.find("index 0.5"), std::string::npos) << err;
  std::vector<uint8_t> longer = glb;
  longer.push_back(0);
  EXPECT_FALSE(ParseGlb(longer, "t.glb", &m, &err));
  EXPECT_NE(err.find("the header says"), std::string::npos) << err;
}

// A truncated JPEG is refused (libjpeg would warn and fill the rest with
// grey), naming the file; so is a texture of one texel.
TEST(Synth, TextureReaderRefusesTruncatedJpegAndNamesTheFile) {
  std::vector<uint8_t> jpg;
  std::string err;
  ASSERT_TRUE(cli::ReadFile(std::string(HPE_SOURCE_DIR) + "/tests/fuzz/corpus/fuzz_texture/seed_0", &jpg, &err));
  ScanTexture t;
  ASSERT_TRUE(DecodeTexture(jpg, "t.ppm", &t, &err)) << err;
  const std::string one = std::string("P6\n1 1\n255\n") + std::string(3, '\x40');
  EXPECT_FALSE(DecodeTexture(std::vector<uint8_t>(one.begin(), one.end()), "one.ppm", &t, &err));
  EXPECT_NE(err.find("one.ppm"), std::string::npos) << err;
  if (!JpegSupported()) GTEST_SKIP() << "built without libjpeg";
  ASSERT_TRUE(cli::ReadFile(std::string(HPE_SOURCE_DIR) + "/tests/fuzz/corpus/fuzz_texture/seed_1", &jpg, &err));
  ASSERT_TRUE(DecodeTexture(jpg, "t.jpg", &t, &err)) << err;
  EXPECT_EQ(t.width, 16);
  for (const size_t keep : {jpg.size() / 2, jpg.size() - 2}) {
    const std::vector<uint8_t> cut(jpg.begin(), jpg.begin() + static_cast<std::ptrdiff_t>(keep));
    err.clear();
    EXPECT_FALSE(DecodeTexture(cut, "cut.jpg", &t, &err)) << keep << " of " << jpg.size() << " bytes";
    EXPECT_NE(err.find("cut.jpg"), std::string::npos) << err;
  }
}

// The SVS calibration written with --distort undoes the rig's distortion and
// misalignment: rectifying the raw left and right images with calib.ini (kappa,
// Cx/Cy/f, rect, proj) gives the ideal rectified pair of the same scene.
struct SvsCamera {
  double f = 0, cx = 0, cy = 0, k1 = 0, k2 = 0, rect[3][3] = {}, proj[3][4] = {};
};

bool ReadSvs(const std::string& path, SvsCamera cams[2], int* rectified) {
  std::ifstream in(path);
  std::string line;
  int cam = -1;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == ' ') continue;
    if (line == "[left camera]") { cam = 0; continue; }
    if (line == "[right camera]") { cam = 1; continue; }
    if (line[0] == '[') { cam = -1; continue; }
    std::stringstream ss(line);
    std::string key;
    double v = 0;
    ss >> key;
    if (key == "rectified" && cam < 0) ss >> *rectified;
    if (cam < 0) continue;
    SvsCamera& c = cams[cam];
    if (key == "rect" || key == "proj") {
      const int cols = key == "rect" ? 3 : 4;
      for (int r = 0; r < 3; ++r) {
        if (!std::getline(in, line)) return false;
        std::stringstream rs(line);
        for (int k = 0; k < cols; ++k) rs >> (key == "rect" ? c.rect[r][k] : c.proj[r][k]);
      }
      continue;
    }
    ss >> v;
    if (key == "f") c.f = v;
    if (key == "Cx") c.cx = v;
    if (key == "Cy") c.cy = v;
    if (key == "kappa1") c.k1 = v;
    if (key == "kappa2") c.k2 = v;
  }
  return cams[0].f > 0 && cams[1].f > 0;
}

TEST(Synth, DistortedRigIsUndoneByItsCalibration) {
  std::string dirs[2];
  for (int k = 0; k < 2; ++k) {
    SynthOptions o;
    o.out_dir = TempDir(k == 0 ? "ideal" : "distorted");
    o.seed = 21;
    o.frames = 2;
    o.noise = false;
    o.distort = k == 1;
    o.progress = false;
    std::string err;
    ASSERT_TRUE(WriteDataset(o, &err, nullptr)) << err;
    dirs[k] = o.out_dir;
  }
  SvsCamera cams[2];
  int rectified = -1;
  ASSERT_TRUE(ReadSvs(dirs[1] + "/calib.ini", cams, &rectified));
  EXPECT_EQ(rectified, 0);
  EXPECT_LT(cams[0].k1, -0.05);
  EXPECT_TRUE(fs::exists(dirs[1] + "/calib_rectified.ini"));
  for (int cam = 0; cam < 2; ++cam) {
    const std::string name = cam == 0 ? "left/000001.pgm" : "right/000001.pgm";
    io::Image ideal, raw;
    std::string err;
    ASSERT_TRUE(io::ReadPnm(dirs[0] + "/" + name, &ideal, &err, 1)) << err;
    ASSERT_TRUE(io::ReadPnm(dirs[1] + "/" + name, &raw, &err, 1)) << err;
    const SvsCamera& c = cams[cam];
    double sum = 0, sum_unrectified = 0;
    int64_t n = 0;
    for (int y = 12; y < ideal.height - 12; ++y)
      for (int x = 12; x < ideal.width - 12; ++x) {
        // Rectified pixel -> ray -> raw camera (rect^T) -> distortion -> raw pixel.
        const double qx = (x - c.proj[0][2]) / c.proj[0][0], qy = (y - c.proj[1][2]) / c.proj[1][1];
        double p[3];
        for (int r = 0; r < 3; ++r) p[r] = c.rect[0][r] * qx + c.rect[1][r] * qy + c.rect[2][r];
        const double px = p[0] / p[2], py = p[1] / p[2], r2 = px * px + py * py;
        const double kd = 1 + c.k1 * r2 + c.k2 * r2 * r2;
        const double u = c.f * px * kd + c.cx, v = c.f * py * kd + c.cy;
        const int u0 = static_cast<int>(std::floor(u)), v0 = static_cast<int>(std::floor(v));
        if (u0 < 0 || v0 < 0 || u0 + 1 >= raw.width || v0 + 1 >= raw.height) continue;
        const double tu = u - u0, tv = v - v0;
        const double s = (1 - tv) * ((1 - tu) * raw.row(v0)[u0] + tu * raw.row(v0)[u0 + 1]) +
                         tv * ((1 - tu) * raw.row(v0 + 1)[u0] + tu * raw.row(v0 + 1)[u0 + 1]);
        sum += std::fabs(s - ideal.row(y)[x]);
        sum_unrectified += std::fabs(static_cast<double>(raw.row(y)[x]) - ideal.row(y)[x]);
        ++n;
      }
    ASSERT_GT(n, 50000);
    std::printf("  %s: mean |rectified raw - ideal| = %.3f levels (unrectified %.3f)\n", cam == 0 ? "left" : "right",
                sum / n, sum_unrectified / n);
    EXPECT_LT(sum / n, 3.0);
    EXPECT_GT(sum_unrectified / n, 2.0 * sum / n) << "the distortion should be visible";
  }
}

std::vector<uint8_t> Slurp(const std::string& p) {
  std::vector<uint8_t> v;
  std::string err;
  cli::ReadFile(p, &v, &err);
  return v;
}

// Compares every file of dataset `a` with the same file of `b`; returns how
// many there were.
int ExpectSameFiles(const std::string& a, const std::string& b) {
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), a);
    const std::vector<uint8_t> x = Slurp(e.path().string()), y = Slurp((fs::path(b) / rel).string());
    EXPECT_FALSE(x.empty()) << rel;
    EXPECT_TRUE(x == y) << rel << " differs between two runs with the same seed";
    ++files;
  }
  return files;
}

TEST(Synth, SameSeedGivesTheSameBytes) {
  std::string dirs[2];
  for (int k = 0; k < 2; ++k) {
    SynthOptions o;
    o.out_dir = TempDir("det" + std::to_string(k));
    o.seed = 11;
    o.persons = 2;
    o.frames = 3;
    o.lightings = {LightingKind::kDaylight, LightingKind::kLamp};
    o.jobs = k == 0 ? 1 : 2;  // threads must not change the bytes
    o.raw = true;
    o.progress = false;
    std::string err;
    ASSERT_TRUE(WriteDataset(o, &err, nullptr)) << err;
    dirs[k] = o.out_dir;
  }
  EXPECT_EQ(ExpectSameFiles(dirs[0], dirs[1]), 3 + 12 * 6);
  EXPECT_EQ(Slurp(dirs[0] + "/raw/000000.raw").size(), 320u * 240u * 2u);
  // A different seed gives different pictures.
  SynthOptions o;
  o.out_dir = TempDir("det_other");
  o.seed = 12;
  o.frames = 1;
  o.progress = false;
  std::string err;
  ASSERT_TRUE(WriteDataset(o, &err, nullptr)) << err;
  EXPECT_FALSE(Slurp(o.out_dir + "/left/000000.pgm") == Slurp(dirs[0] + "/left/000000.pgm"));
}

// Motion: robot angles cover -90..90 about uniformly, portrait angles peak at 0,
// both move smoothly (bounded angular speed per frame at 15 Hz).
TEST(Synth, MotionHistogramsAndSmoothness) {
  const PersonParams person = RandomPerson(1, 0);
  for (Scenario sc : {Scenario::kRobot, Scenario::kPortrait}) {
    MotionConfig mc;
    mc.scenario = sc;
    mc.frames = 6000;
    mc.fps = 15;
    mc.camera_height = CameraHeight(sc);
    int bins[6] = {0}, central = 0;
    double max_step = 0;
    for (int run = 0; run < 3; ++run) {
      const std::vector<MotionSample> m = MakeMotion(mc, person, 100 + run);
      ASSERT_EQ(m.size(), 6000u);
      for (size_t i = 0; i < m.size(); ++i) {
        ASSERT_GE(m[i].pan, -90.0f);
        ASSERT_LE(m[i].pan, 90.0f);
        ++bins[std::min(5, static_cast<int>((m[i].pan + 90.0f) / 30.0f))];
        central += std::fabs(m[i].pan) < 30.0f;
        if (i > 0) max_step = std::max<double>(max_step, std::fabs(m[i].pan - m[i - 1].pan));
        EXPECT_GT(m[i].pivot.z(), 900.0f);
        EXPECT_LT(m[i].pivot.z(), 3100.0f);
      }
    }
    const double n = 18000;
    if (sc == Scenario::kRobot) {
      for (int b = 0; b < 6; ++b) {
        EXPECT_GT(bins[b] / n, 0.09) << "robot pan bin " << b;
        EXPECT_LT(bins[b] / n, 0.25) << "robot pan bin " << b;
      }
    } else {
      EXPECT_GT(central / n, 0.5) << "portrait pan should peak at 0";
    }
    EXPECT_LT(max_step, 20.0) << "degrees per frame at 15 Hz";
    std::printf("  %s: pan bins (30 deg) %d %d %d %d %d %d, |pan| < 30: %.0f%%, max step %.1f deg/frame\n",
                sc == Scenario::kRobot ? "robot" : "portrait", bins[0], bins[1], bins[2], bins[3], bins[4], bins[5],
                100 * central / n, max_step);
  }
}

// --motion restless: a short sequence shows at least 1.5 times the distinct poses (a
// frame counts when its pan, tilt or roll is 5 deg or more from the last
// counted frame's) than the natural motion, which rests most of the time;
// the angles keep their ranges and the head turns at most 40 deg between
// frames at 15 Hz.
TEST(Synth, RestlessMotionShowsManyMorePoses) {
  const PersonParams person = RandomPerson(1, 0);
  for (Scenario sc : {Scenario::kRobot, Scenario::kPortrait}) {
    int poses[2] = {0, 0};
    double max_step = 0;
    for (int restless = 0; restless < 2; ++restless) {
      MotionConfig mc;
      mc.scenario = sc;
      mc.frames = 40;
      mc.fps = 15;
      mc.camera_height = CameraHeight(sc);
      mc.restless = restless == 1;
      for (int run = 0; run < 50; ++run) {
        const std::vector<MotionSample> m = MakeMotion(mc, person, 500 + run);
        ASSERT_EQ(m.size(), 40u);
        size_t last = 0;
        ++poses[restless];
        for (size_t i = 1; i < m.size(); ++i) {
          ASSERT_GE(m[i].pan, -90.0f);
          ASSERT_LE(m[i].pan, 90.0f);
          auto diff = [&](size_t j) {
            return std::max(std::fabs(m[i].pan - m[j].pan),
                            std::max(std::fabs(m[i].tilt - m[j].tilt), std::fabs(m[i].roll - m[j].roll)));
          };
          if (diff(last) >= 5.0f) {
            ++poses[restless];
            last = i;
          }
          if (restless) max_step = std::max<double>(max_step, diff(i - 1));
        }
      }
    }
    EXPECT_GT(2 * poses[1], 3 * poses[0]);  // measured: robot 995 against 613, portrait 881 against 422
    EXPECT_LT(max_step, 40.0);
    std::printf("  %s: distinct poses in 50 sequences of 40 frames: natural %d, restless %d; restless max step %.1f "
                "deg/frame\n",
                sc == Scenario::kRobot ? "robot" : "portrait", poses[0], poses[1], max_step);
  }
}

TEST(Synth, DistinctPersonsFromOneSeed) {
  std::map<std::string, int> seen;
  for (int i = 0; i < 20; ++i) {
    const PersonParams p = RandomPerson(3, i);
    char key[128];
    std::snprintf(key, sizeof(key), "%.1f %.1f %.2f %s", p.half_width, p.nose_length, p.skin.x(), p.Describe().c_str());
    ++seen[key];
  }
  EXPECT_EQ(seen.size(), 20u);
}

// --people real: the new attributes, their geometry against the ground truth,
// and --distance.
SynthOptions RealOptions(const std::string& name, PeopleKind people) {
  SynthOptions o;
  o.out_dir = TempDir(name);
  o.seed = 4;
  o.persons = 8;
  o.frames = 8;
  o.fps = 2;
  o.people = people;
  o.distance_min = 650;
  o.distance_max = 800;
  o.noise = false;  // daylight, no noise: classic and real differ only where the person does
  o.progress = false;
  return o;
}

// The same persons as classic and as real people, frame by frame.
const std::pair<std::string, std::string>& ClassicAndReal() {
  static const std::pair<std::string, std::string> dirs = [] {
    std::string d[2];
    for (int k = 0; k < 2; ++k) {
      const SynthOptions o = RealOptions(k == 0 ? "classic_pair" : "real_pair", k == 0 ? PeopleKind::kClassic
                                                                                        : PeopleKind::kReal);
      std::string err;
      EXPECT_TRUE(WriteDataset(o, &err, nullptr)) << err;
      d[k] = o.out_dir;
    }
    return std::make_pair(d[0], d[1]);
  }();
  return dirs;
}

TEST(SynthRealPeople, SameCommandGivesTheSameBytes) {
  std::string dirs[2];
  for (int k = 0; k < 2; ++k) {
    SynthOptions o = RealOptions("real_det" + std::to_string(k), PeopleKind::kReal);
    o.persons = 3;
    o.frames = 2;
    o.noise = true;
    o.jobs = k + 1;
    std::string err;
    ASSERT_TRUE(WriteDataset(o, &err, nullptr)) << err;
    dirs[k] = o.out_dir;
  }
  EXPECT_EQ(ExpectSameFiles(dirs[0], dirs[1]), 3 + 6 * 5);
}

TEST(SynthRealPeople, PersonsCsvListsEveryNewAttribute) {
  SynthOptions o = RealOptions("real_persons", PeopleKind::kReal);
  o.persons = 30;
  o.frames = 1;
  std::string err;
  ASSERT_TRUE(WriteDataset(o, &err, nullptr)) << err;
  const Csv c = ReadCsv(o.out_dir + "/persons.csv");
  ASSERT_EQ(c.rows.size(), 30u);
  std::map<std::string, int> seen;
  int beards = 0;
  for (size_t r = 0; r < c.rows.size(); ++r) {
    ASSERT_EQ(c.rows[r].size(), c.header.size());
    for (const char* col : {"collar", "sleeves", "hat", "hair_front", "shirt_skin"})
      ++seen[std::string(col) + "=" + c.at(r, col)];
    beards += c.at(r, "description").find("beard") != std::string::npos;
  }
  for (const char* v : {"collar=round", "collar=v", "collar=turtleneck", "sleeves=long", "sleeves=short", "hat=none",
                        "hat=cap", "hat=beanie", "hair_front=1", "shirt_skin=1"})
    EXPECT_GT(seen[v], 0) << v;
  EXPECT_GT(beards, 0);
  std::printf("  30 real persons:");
  for (const auto& [k, n] : seen) std::printf(" %s:%d", k.c_str(), n);
  std::printf(" beard:%d\n", beards);
  // Classic persons.csv keeps its columns (and bytes).
  o.out_dir = TempDir("classic_persons");
  o.people = PeopleKind::kClassic;
  ASSERT_TRUE(WriteDataset(o, &err, nullptr)) << err;
  EXPECT_EQ(ReadCsv(o.out_dir + "/persons.csv").col.count("collar"), 0u);
}

// A near-frontal frame of the first person matching `want` (persons.csv of the real set).
struct Frontal {
  size_t row = 0, person_row = 0;
  bool found = false;
};
Frontal FindFrontal(const Csv& frames, const Csv& persons, const std::function<bool(size_t)>& want) {
  Frontal f;
  for (size_t r = 0; r < frames.rows.size() && !f.found; ++r) {
    if (std::fabs(frames.num(r, "pan")) > 15 || std::fabs(frames.num(r, "tilt")) > 15 ||
        std::fabs(frames.num(r, "roll")) > 12)
      continue;
    for (size_t p = 0; p < persons.rows.size(); ++p)
      if (persons.num(p, "person") == frames.num(r, "person") && want(p)) {
        f = {r, p, true};
        break;
      }
  }
  return f;
}

// Projection of a point beside the head centre (camera axes, mm) of frame r.
void Project(const Csv& c, size_t r, double dx, double dy, int* px, int* py) {
  SynthOptions o;
  const CalibInfo cal = MakeCalib(o);
  const double x = c.num(r, "x_mm") + dx, y = c.num(r, "y_mm") + dy, z = c.num(r, "z_mm");
  *px = static_cast<int>(std::lround(cal.f * x / z + cal.cx));
  *py = static_cast<int>(std::lround(cal.f * y / z + cal.cy));
}

TEST(SynthRealPeople, OpenCollarShowsSkinOutsideTheHeadMask) {
  const auto& [classic, real] = ClassicAndReal();
  const Csv frames = ReadCsv(real + "/frames.csv"), persons = ReadCsv(real + "/persons.csv");
  const Frontal f = FindFrontal(frames, persons, [&](size_t p) {
    return persons.at(p, "collar") == "v" && persons.at(p, "hat") == "none" && persons.at(p, "hair_front") == "0" &&
           persons.at(p, "shirt_skin") == "0";
  });
  ASSERT_TRUE(f.found) << "no near-frontal frame of an open-collar person";
  io::Image colour[2], mask[2];
  std::string err;
  for (int k = 0; k < 2; ++k) {
    const std::string& dir = k == 0 ? classic : real;
    ASSERT_TRUE(io::ReadPnm(dir + "/" + frames.at(f.row, "colour"), &colour[k], &err, 3)) << err;
    ASSERT_TRUE(io::ReadPnm(dir + "/" + frames.at(f.row, "mask"), &mask[k], &err, 1)) << err;
  }
  // Skin reference: the real frame's cheeks (head mask, between the eyes and the mouth).
  const double h = persons.num(f.person_row, "half_height");
  auto chroma = [](const uint8_t* p, double* cr, double* cg) {
    const double s = p[0] + p[1] + p[2] + 1e-9;
    *cr = p[0] / s;
    *cg = p[1] / s;
  };
  std::vector<double> rs, gs;
  for (int side = -1; side <= 1; side += 2) {
    int x0, y0, x1, y1;
    Project(frames, f.row, side * 25, 15, &x0, &y0);
    Project(frames, f.row, side * 45, 45, &x1, &y1);
    for (int y = std::min(y0, y1); y <= std::max(y0, y1); ++y)
      for (int x = std::min(x0, x1); x <= std::max(x0, x1); ++x)
        if (mask[1].row(y)[x]) {
          double cr, cg;
          chroma(colour[1].row(y) + 3 * x, &cr, &cg);
          rs.push_back(cr);
          gs.push_back(cg);
        }
  }
  ASSERT_GT(rs.size(), 10u);
  std::nth_element(rs.begin(), rs.begin() + rs.size() / 2, rs.end());
  std::nth_element(gs.begin(), gs.begin() + gs.size() / 2, gs.end());
  const double skin_r = rs[rs.size() / 2], skin_g = gs[gs.size() / 2];
  auto skin_like = [&](const uint8_t* p) {
    double cr, cg;
    chroma(p, &cr, &cg);
    return std::fabs(cr - skin_r) < 0.03 && std::fabs(cg - skin_g) < 0.03 && p[0] + p[1] + p[2] > 60;
  };
  // Below the chin, within 60 mm of the head's axis, down to 260 mm.
  int x0, y0, x1, y1;
  Project(frames, f.row, -60, h + 10, &x0, &y0);
  Project(frames, f.row, 60, h + 260, &x1, &y1);
  int skin[2] = {0, 0}, new_skin_in_mask = 0, region = 0;
  for (int y = std::max(0, y0); y <= std::min(y1, colour[1].height - 1); ++y)
    for (int x = std::max(0, x0); x <= std::min(x1, colour[1].width - 1); ++x) {
      ++region;
      const bool s0 = skin_like(colour[0].row(y) + 3 * x), s1 = skin_like(colour[1].row(y) + 3 * x);
      skin[0] += s0 && !mask[0].row(y)[x];
      skin[1] += s1 && !mask[1].row(y)[x];
      new_skin_in_mask += s1 && !s0 && mask[1].row(y)[x];
    }
  std::printf("  person %s frame %s: below the chin (%d px) skin outside the head mask: round collar %d, open collar %d; "
              "new skin inside the mask %d\n", frames.at(f.row, "person").c_str(), frames.at(f.row, "frame").c_str(),
              region, skin[0], skin[1], new_skin_in_mask);
  EXPECT_GT(skin[1], skin[0] + region / 10) << "the open collar should add skin below the chin";
  EXPECT_EQ(new_skin_in_mask, 0) << "the collar's skin is body, not head";
}

TEST(SynthRealPeople, HatIsInsideTheHeadMask) {
  const auto& [classic, real] = ClassicAndReal();
  const Csv frames = ReadCsv(real + "/frames.csv"), persons = ReadCsv(real + "/persons.csv");
  const Frontal f = FindFrontal(frames, persons, [&](size_t p) { return persons.at(p, "hat") != "none"; });
  ASSERT_TRUE(f.found) << "no near-frontal frame of a person with a hat";
  io::Image colour[2], mask;
  std::string err;
  for (int k = 0; k < 2; ++k)
    ASSERT_TRUE(io::ReadPnm((k == 0 ? classic : real) + "/" + frames.at(f.row, "colour"), &colour[k], &err, 3)) << err;
  ASSERT_TRUE(io::ReadPnm(real + "/" + frames.at(f.row, "mask"), &mask, &err, 1)) << err;
  // Above the eyes only the hat differs (daylight has no cast shadows, no noise).
  const double w = persons.num(f.person_row, "half_width"), h = persons.num(f.person_row, "half_height");
  int x0, y0, x1, y1;
  Project(frames, f.row, -(w + 80), -(h + 90), &x0, &y0);
  Project(frames, f.row, w + 80, persons.num(f.person_row, "eye_y") - 25, &x1, &y1);
  int changed = 0, inside = 0;
  for (int y = std::max(0, y0); y <= y1; ++y)
    for (int x = std::max(0, x0); x <= std::min(x1, mask.width - 1); ++x) {
      const uint8_t* a = colour[0].row(y) + 3 * x;
      const uint8_t* b = colour[1].row(y) + 3 * x;
      if (std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]) < 12) continue;
      ++changed;
      // Demosaicing spreads colour by a pixel: within one pixel of the mask counts as inside.
      bool near = false;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int yy = std::clamp(y + dy, 0, mask.height - 1), xx = std::clamp(x + dx, 0, mask.width - 1);
          near = near || mask.row(yy)[xx] != 0;
        }
      inside += near;
    }
  std::printf("  person %s (%s) frame %s: %d hat pixels, %d inside the head mask (+1 px)\n",
              frames.at(f.row, "person").c_str(), persons.at(f.person_row, "hat").c_str(),
              frames.at(f.row, "frame").c_str(), changed, inside);
  EXPECT_GT(changed, 150);
  EXPECT_GE(inside, changed * 0.995) << "hat pixels outside the head mask";
}

TEST(SynthRealPeople, DistanceRangeHoldsInEveryFrame) {
  for (Scenario sc : {Scenario::kPortrait, Scenario::kRobot}) {
    SynthOptions o = RealOptions(sc == Scenario::kRobot ? "dist_robot" : "dist_portrait", PeopleKind::kReal);
    o.scenario = sc;
    o.persons = 3;
    o.frames = 10;
    o.fps = 4;
    o.distance_min = 600;
    o.distance_max = 700;
    o.mask = false;
    std::string err;
    ASSERT_TRUE(WriteDataset(o, &err, nullptr)) << err;
    const Csv c = ReadCsv(o.out_dir + "/frames.csv");
    ASSERT_EQ(c.rows.size(), 30u);
    double lo = 1e9, hi = 0;
    for (size_t r = 0; r < c.rows.size(); ++r) {
      lo = std::min(lo, c.num(r, "z_mm"));
      hi = std::max(hi, c.num(r, "z_mm"));
      EXPECT_GE(c.num(r, "z_mm"), 600 - 130) << r;
      EXPECT_LE(c.num(r, "z_mm"), 700 + 130) << r;
    }
    std::printf("  %s --distance 600:700: head z %.0f..%.0f mm\n", sc == Scenario::kRobot ? "robot" : "portrait", lo,
                hi);
  }
}


// hpe synth -o into a directory that holds a dataset refuses (old frames
// would mix with the new ones) unless --force, which deletes the dataset's
// files first; a --preview frame past the end is refused before rendering.
int Synth(std::vector<std::string> a) {
  a.insert(a.begin(), "synth");
  std::vector<char*> argv;
  for (std::string& s : a) argv.push_back(s.data());
  return tools::RunSynth(static_cast<int>(argv.size()), argv.data());
}

TEST(SynthCommand, RefusesAnOldDatasetWithoutForceAndAPreviewPastTheEnd) {
  const std::string dir = TempDir("cmd");
  const std::vector<std::string> base = {"-o", dir, "--persons", "1", "--frames", "3", "--quiet"};
  std::vector<std::string> a = base;
  a.insert(a.end(), {"--preview", "3"});  // frames 0..2
  EXPECT_EQ(Synth(a), 1);
  EXPECT_FALSE(fs::exists(dir));
  ASSERT_EQ(Synth(base), 0);
  const auto stamp = fs::last_write_time(fs::path(dir) / "frames.csv");
  { std::ofstream(fs::path(dir) / "left" / "999999.pgm") << "old"; }  // a frame of an older, longer dataset
  a = base;
  a[3] = "2";  // a second person: another dataset
  EXPECT_EQ(Synth(a), 1);
  EXPECT_EQ(fs::last_write_time(fs::path(dir) / "frames.csv"), stamp);
  a.push_back("--force");
  ASSERT_EQ(Synth(a), 0);
  EXPECT_FALSE(fs::exists(fs::path(dir) / "left" / "999999.pgm"));
  dataset::Dataset ds;
  std::string err;
  ASSERT_TRUE(dataset::ReadDataset(dir, &ds, &err)) << err;
  EXPECT_EQ(ds.frames.size(), 6u);
}

}  // namespace
}  // namespace hpe::synth
