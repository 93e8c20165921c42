#include "tools/synth/dataset.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <thread>

#include "tools/common/cli.h"
#include "tools/common/image_io.h"
#include "tools/synth/person.h"
#include "tools/synth/render.h"
#include "tools/synth/scan.h"
#include "tools/lib/sensor/sensor.h"

namespace hpe::synth {
namespace {

struct Sequence {
  int person = 0;
  LightingKind lighting = LightingKind::kDaylight;
  std::vector<MotionSample> motion;
  Lighting light;
  float base_exposure = 1;
  int64_t first_frame = 0;
  int64_t time0_us = 0;
};

const char* LightingName(LightingKind k) { return k == LightingKind::kLamp ? "lamp" : "daylight"; }
const char* ScenarioName(Scenario s) {
  return s == Scenario::kRobot ? "robot" : (s == Scenario::kDemo ? "demo" : "portrait");
}

}  // namespace

CalibInfo MakeCalib(const SynthOptions& o) {
  CalibInfo c;
  c.width = o.width;
  c.height = o.height;
  c.f = o.focal > 0 ? o.focal : 515.0f * o.width / 640.0f;
  c.cx = o.width * 0.5f;
  c.cy = o.height * 0.5f;
  c.baseline = o.baseline;
  c.distorted = o.distort;
  const float s = o.width / 320.0f;
  for (int k = 0; k < 2; ++k) {
    RawCamera& r = c.raw[k];
    r.f = c.f * (k == 0 ? 1.004f : 0.997f);
    r.cx = c.cx + (k == 0 ? 2.5f : -1.8f) * s;
    r.cy = c.cy + (k == 0 ? -1.5f : 2.0f) * s;
    r.k1 = k == 0 ? -0.16f : -0.15f;
    r.k2 = k == 0 ? 0.15f : 0.14f;
    r.rect = k == 0 ? Mat3(RotX(Rad(0.15f)) * RotZ(Rad(0.1f)))
                    : Mat3(RotX(Rad(-0.3f)) * RotY(Rad(0.1f)) * RotZ(Rad(-0.15f)));
    if (!o.distort) r = RawCamera{c.f, c.cx, c.cy, 0, 0, Mat3::Identity()};
  }
  return c;
}

void RawToRectified(const CalibInfo& c, int cam, float u, float v, float* ur, float* vr) {
  const RawCamera& r = c.raw[cam];
  const float xd = (u - r.cx) / r.f, yd = (v - r.cy) / r.f;
  float x = xd, y = yd;
  for (int it = 0; it < 10; ++it) {
    const float r2 = x * x + y * y, k = 1 + r.k1 * r2 + r.k2 * r2 * r2;
    x = xd / k;
    y = yd / k;
  }
  const Vec3 q = r.rect * Vec3(x, y, 1);
  *ur = c.f * q.x() / q.z() + c.cx;
  *vr = c.f * q.y() / q.z() + c.cy;
}

void RectifiedToRaw(const CalibInfo& c, int cam, float ur, float vr, float* u, float* v) {
  const RawCamera& r = c.raw[cam];
  Vec3 p = r.rect.transpose() * Vec3((ur - c.cx) / c.f, (vr - c.cy) / c.f, 1);
  p = p * (1.0f / p.z());
  const float r2 = p.x() * p.x() + p.y() * p.y(), k = 1 + r.k1 * r2 + r.k2 * r2 * r2;
  *u = r.f * p.x() * k + r.cx;
  *v = r.f * p.y() * k + r.cy;
}

std::string CalibIni(const CalibInfo& c) {
  std::string s;
  char buf[2048];
  s += "# SVS Engine v 4.0 Stereo Camera Calibration File\n";
  s += c.distorted ? "# written by hpe synth: the physical rig (distortion, misalignment); rect + proj rectify it\n\n"
                   : "# written by hpe synth: an ideal rectified pair (no distortion, no misalignment)\n\n";
  std::snprintf(buf, sizeof(buf),
                "[image]\nmax_linelen %d\nmax_lines %d\nmax_decimation 1\nmax_binning 1\nmax_framediv 1\n"
                "gamma 0.450000\ncolor_right 1\ncolor 1\nix 0\niy 0\nvergence 0.000000\nrectified %d\n"
                "width %d\nheight %d\nlinelen %d\nlines %d\ndecimation 1\nbinning 1\nframediv 0\nsubwindow 0\n"
                "have_rect 1\nautogain 1\nautoexposure 1\nautowhite 0\nautobrightness 0\ngain 0\nexposure 0\n"
                "contrast 0\nbrightness 0\nsaturation 0\nred 0\nblue 0\n\n",
                c.width, c.height, c.distorted ? 0 : 1, c.width, c.height, c.width, c.height);
  s += buf;
  s += "[stereo]\nconvx 7\nconvy 7\ncorrxsize 11\ncorrysize 11\nthresh 10\nunique 10\nlr 1\nspecklediff 4\n"
       "specklesize 100\nndisp 64\ndpp 16\noffx 0\noffy 0\nframe 1.000000\n\n";
  {
    // Right camera relative to the left (raw frames): rotation Rr^T Rl, small angles.
    const Mat3 rel = c.distorted ? Mat3(c.raw[1].rect.transpose() * c.raw[0].rect) : Mat3::Identity();
    const Vec3 t = c.distorted ? Vec3(c.raw[0].rect.transpose() * Vec3(-c.baseline, 0, 0)) : Vec3(-c.baseline, 0, 0);
    std::snprintf(buf, sizeof(buf), "[external]\nTx %.6f\nTy %.6f\nTz %.6f\nRx %.6f\nRy %.6f\nRz %.6f\n\n", t.x(),
                  t.y(), t.z(), 0.5 * (rel(2, 1) - rel(1, 2)), 0.5 * (rel(0, 2) - rel(2, 0)),
                  0.5 * (rel(1, 0) - rel(0, 1)));
  }
  s += buf;
  for (int cam = 0; cam < 2; ++cam) {
    const double p03 = cam == 0 ? 0.0 : -c.f * c.baseline;
    const double dpx = 0.006 * 640.0 / c.width;
    const RawCamera r = c.distorted ? c.raw[cam] : RawCamera{c.f, c.cx, c.cy, 0, 0, Mat3::Identity()};
    const Mat3& R = r.rect;
    std::snprintf(buf, sizeof(buf),
                  "[%s camera]\npwidth %d\npheight %d\ndpx %.6f\ndpy %.6f\nsx 1.000000\nCx %.6f\nCy %.6f\n"
                  "f %.6f\nfy %.6f\nalpha 0.000000\nkappa1 %.6f\nkappa2 %.6f\nkappa3 0.000000\n"
                  "tau1 0.000000\ntau2 0.000000\n"
                  "proj\n  %.6e %.6e %.6e %.6e\n  %.6e %.6e %.6e %.6e\n  %.6e %.6e %.6e %.6e\n"
                  "rect\n  %.6e %.6e %.6e\n  %.6e %.6e %.6e\n  %.6e %.6e %.6e\n\n",
                  cam == 0 ? "left" : "right", c.width, c.height, dpx, dpx, r.cx, r.cy, r.f, r.f, r.k1, r.k2, c.f, 0.0,
                  c.cx, p03, 0.0, c.f, c.cy, 0.0, 0.0, 0.0, 1.0, 0.0, R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1),
                  R(1, 2), R(2, 0), R(2, 1), R(2, 2));
    s += buf;
  }
  s += "[global]\nGTx 0.000000\nGTy 0.000000\nGTz 0.000000\nGRx 0.000000\nGRy 0.000000\nGRz 0.000000\n";
  return s;
}

namespace {

// What a dataset directory holds (WriteDataset, WritePreview, hpe train's cache).
constexpr const char* kFrameDirs[] = {"left", "right", "colour", "disparity", "mask", "raw"};
constexpr const char* kDatasetFiles[] = {"frames.csv", "persons.csv", "calib.ini", "calib_rectified.ini",
                                         "ATTRIBUTION.txt", "preview.png", ".hpe-train-cache"};

}  // namespace

bool ClearDataset(const std::string& dir, std::string* error) {
  namespace fs = std::filesystem;
  std::error_code ec;
  auto remove = [&](const char* e) {
    fs::remove_all(fs::path(dir) / e, ec);
    if (ec) *error = "cannot delete " + (fs::path(dir) / e).string() + ": " + ec.message();
    return !ec;
  };
  for (const char* e : kFrameDirs) {
    if (!remove(e)) return false;
  }
  for (const char* e : kDatasetFiles) {
    if (!remove(e)) return false;
  }
  return true;
}

bool WriteDataset(const SynthOptions& o, std::string* error, int64_t* frames_done) {
  namespace fs = std::filesystem;
  // The head scan first: a refused file leaves nothing behind.
  ScanMesh scan;
  ScanTexture scan_tex;
  const bool use_scan = !o.mesh_path.empty();
  if (use_scan && (!LoadGlb(o.mesh_path, &scan, error) || !LoadTexture(o.texture_path, &scan_tex, error))) return false;
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec) {
    *error = "cannot create " + o.out_dir + ": " + ec.message();
    return false;
  }
  for (const char* sub : kFrameDirs) {
    if (!o.mask && std::string(sub) == "mask") continue;
    if (!o.raw && std::string(sub) == "raw") continue;
    if (!o.disparity && std::string(sub) == "disparity") continue;
    fs::create_directories(fs::path(o.out_dir) / sub, ec);
    if (ec) {
      *error = "cannot create " + (fs::path(o.out_dir) / sub).string() + ": " + ec.message();
      return false;
    }
  }
  const CalibInfo calib = MakeCalib(o);
  const Scenario scen = o.scenario;
  const float cam_h = CameraHeight(scen == Scenario::kDemo ? Scenario::kRobot : scen);
  const Room room = BuildRoom(o.seed, cam_h);

  // People (built once each), then the sequences: person x lighting.
  std::vector<std::unique_ptr<Person>> people;
  if (use_scan) {
    const std::string note =
        "Head renders in this dataset use \"Infinite, 3D Head Scan by Lee Perry-Smith\" (Infinite Realities,\n"
        "ir-ltd.net), licensed under CC BY 3.0, based on a work at www.triplegangers.com.\n"
        "Mesh: " + o.mesh_path + "\nTexture: " + o.texture_path + "\n";
    std::string err;
    cli::WriteFileAtomic((fs::path(o.out_dir) / "ATTRIBUTION.txt").string(), note.data(), note.size(), &err);
  }
  for (int p = 0; p < o.persons; ++p) {
    PersonParams pp = RandomPerson(o.seed, o.first_person + p, o.people);
    if (scen == Scenario::kDemo) {
      pp.hair_style = HairStyle::kShort;
      pp.hair_thickness = 8;
      pp.fringe = pp.covers_ears = pp.glasses = pp.beard = pp.moustache = false;
    }
    if (use_scan) {
      pp.scan = &scan_tex;
      pp.hair_style = HairStyle::kBald;
      pp.glasses = pp.beard = pp.moustache = pp.fringe = pp.covers_ears = pp.hair_front = false;
      pp.hat = Hat::kNone;
    }
    auto person = std::make_unique<Person>(BuildPerson(pp));
    if (use_scan) {
      const Vec3 scale(pp.half_width / 75.0f, pp.half_height / 112.0f, pp.half_depth_front / 95.0f);
      ScanHead sh = MakeScanHead(scan, 48.0f, scale);
      person->head.clear();
      person->head.push_back(std::move(sh.mesh));
      person->nose_tip = sh.nose_tip;
      person->ear_left = sh.ear_left;
      person->ear_right = sh.ear_right;
    }
    people.push_back(std::move(person));
  }
  std::vector<Sequence> seqs;
  int64_t frame = 0, time_us = 0;
  const int64_t period_us = static_cast<int64_t>(std::llround(1e6 / o.fps));
  for (int p = 0; p < o.persons; ++p) {
    for (LightingKind lk : o.lightings) {
      Sequence s;
      s.person = p;
      s.lighting = lk;
      MotionConfig mc;
      mc.scenario = scen;
      mc.frames = o.frames;
      mc.fps = o.fps;
      mc.camera_height = cam_h;
      mc.half_fov_tan = calib.width * 0.5f / calib.f;
      mc.tilt_range = o.tilt_range;
      mc.gaze_targets = o.gaze_targets;
      mc.restless = o.restless;
      mc.distance_min = o.distance_min;
      mc.distance_max = o.distance_max;
      if (o.distance_max <= 0 && o.people == PeopleKind::kReal && scen == Scenario::kPortrait) {
        mc.distance_min = 600;
        mc.distance_max = 1300;
      }
      const uint64_t sseed =
          HashMix(HashMix(o.seed, static_cast<uint64_t>(o.first_person + p)), static_cast<uint64_t>(lk) + 1);
      s.motion = MakeMotion(mc, people[p]->params, sseed);
      s.light = MakeLighting(lk, s.motion.empty() ? Vec3(0, 0, 2000) : s.motion[0].pivot, sseed, &s.base_exposure);
      s.first_frame = frame;
      s.time0_us = time_us;
      frame += o.frames + 2 * o.empty_frames;
      time_us += (o.frames + 2 * o.empty_frames) * period_us + 1000000;  // a one-second gap between sequences
      seqs.push_back(std::move(s));
    }
  }
  const int64_t total = frame;
  std::vector<std::string> rows(static_cast<size_t>(total));

  std::atomic<int64_t> next{0}, done{0};
  std::atomic<bool> failed{false};
  std::mutex mu;
  std::string first_error;
  cli::Progress progress("hpe synth", total);

  // With --distort the rectified views are rendered with a margin and resampled
  // into the raw (distorted, misaligned) images.
  const int margin = o.distort ? std::max(8, calib.width / 20) : 0;
  const int rw = calib.width + 2 * margin, rh_ = calib.height + 2 * margin;
  std::vector<float> raw_map[2];
  if (o.distort) {
    for (int c = 0; c < 2; ++c) {
      raw_map[c].resize(static_cast<size_t>(calib.width) * calib.height * 2);
      for (int y = 0; y < calib.height; ++y)
        for (int x = 0; x < calib.width; ++x) {
          float ur, vr;
          RawToRectified(calib, c, static_cast<float>(x), static_cast<float>(y), &ur, &vr);
          const size_t i = static_cast<size_t>(y) * calib.width + x;
          raw_map[c][2 * i] = Clamp(ur + margin, 0.0f, rw - 1.001f);
          raw_map[c][2 * i + 1] = Clamp(vr + margin, 0.0f, rh_ - 1.001f);
        }
    }
  }

  auto worker = [&]() {
    Renderer renderer;
    std::vector<View> views;
    std::vector<Instance> scene;
    std::vector<uint8_t> mosaic, rgb, gray, interlaced;
    std::vector<float> linear;
    SensorModel sensor;
    sensor.noise = o.noise;
    std::vector<Camera> cams(2);
    for (int c = 0; c < 2; ++c) {
      cams[c].width = rw;
      cams[c].height = rh_;
      cams[c].f = calib.f;
      cams[c].cx = calib.cx + margin;
      cams[c].cy = calib.cy + margin;
      cams[c].position = Vec3(c == 0 ? 0.0f : calib.baseline, 0, 0);
    }
    for (;;) {
      const int64_t g = next.fetch_add(1);
      if (g >= total || failed.load()) break;
      size_t si = 0;
      while (si + 1 < seqs.size() && seqs[si + 1].first_frame <= g) ++si;
      const Sequence& sq = seqs[si];
      const int fi = static_cast<int>(g - sq.first_frame);
      const int mi = fi - o.empty_frames;
      const bool present = mi >= 0 && mi < o.frames;
      const MotionSample& m = sq.motion[present ? mi : (mi < 0 ? 0 : o.frames - 1)];
      const Person& person = *people[sq.person];

      const Mat3 rh = HeadRotation(m.pan, m.tilt, m.roll);
      const Vec3 head_t = m.pivot - rh * person.pivot;  // head centre, camera frame
      const Mat3 rb = RotY(-Rad(m.body_yaw));
      scene.clear();
      for (size_t i = 0; i < room.meshes.size(); ++i) {
        Instance in;
        in.mesh = &room.meshes[i];
        in.seed = room.seeds[i];
        scene.push_back(in);
      }
      for (const Mesh& mesh : m.seated ? person.body_seated : person.body) {
        if (!present) break;
        Instance in;
        in.mesh = &mesh;
        in.rotation = rb;
        in.translation = m.pivot;
        in.person = &person.params;
        scene.push_back(in);
      }
      for (const Mesh& mesh : person.head) {
        if (!present) break;
        Instance in;
        in.mesh = &mesh;
        in.rotation = rh;
        in.translation = head_t;
        in.person = &person.params;
        scene.push_back(in);
      }
      renderer.Render(scene, sq.light, cams, &views);

      char name[64];
      std::string err;
      bool ok = true;
      const float exposure = sq.base_exposure * m.exposure;
      std::string files[6];
      if (o.raw) interlaced.resize(static_cast<size_t>(calib.width) * calib.height * 2);
      for (int c = 0; c < 2 && ok; ++c) {
        linear.resize(static_cast<size_t>(calib.width) * calib.height * 3);
        const std::vector<float>& src = views[c].rgb;
        for (int y = 0; y < calib.height; ++y)
          for (int x = 0; x < calib.width; ++x) {
            const size_t i = static_cast<size_t>(y) * calib.width + x;
            if (!o.distort) {
              const size_t j = (static_cast<size_t>(y + margin) * rw + x + margin) * 3;
              linear[3 * i] = src[j];
              linear[3 * i + 1] = src[j + 1];
              linear[3 * i + 2] = src[j + 2];
              continue;
            }
            const float fx = raw_map[c][2 * i], fy = raw_map[c][2 * i + 1];
            const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
            const float tx = fx - x0, ty = fy - y0;
            const size_t j = (static_cast<size_t>(y0) * rw + x0) * 3, jd = static_cast<size_t>(rw) * 3;
            for (int k = 0; k < 3; ++k)
              linear[3 * i + k] = (1 - ty) * ((1 - tx) * src[j + k] + tx * src[j + 3 + k]) +
                                  ty * ((1 - tx) * src[j + jd + k] + tx * src[j + jd + 3 + k]);
          }
        CaptureBayer(sensor, linear.data(), calib.width, calib.height, exposure,
                     HashMix(HashMix(o.seed, static_cast<uint64_t>(g)), static_cast<uint64_t>(c) + 77), &mosaic);
        if (o.raw)
          for (size_t i = 0; i < mosaic.size(); ++i) interlaced[2 * i + (c == 0 ? 1 : 0)] = mosaic[i];
        DemosaicBilinear(mosaic.data(), calib.width, calib.height, &rgb);
        RgbToGray(rgb, &gray);
        io::Image img;
        img.width = calib.width;
        img.height = calib.height;
        img.channels = 1;
        img.pixels = gray;
        std::snprintf(name, sizeof(name), "%s/%06lld.pgm", c == 0 ? "left" : "right", static_cast<long long>(g));
        files[c] = name;
        ok = io::WritePnm((fs::path(o.out_dir) / name).string(), img, &err);
        if (ok && c == 0) {
          img.channels = 3;
          img.pixels = rgb;
          std::snprintf(name, sizeof(name), "colour/%06lld.ppm", static_cast<long long>(g));
          files[2] = name;
          ok = io::WritePnm((fs::path(o.out_dir) / name).string(), img, &err);
        }
      }
      if (ok && o.disparity) {
        io::FloatImage d;
        d.width = calib.width;
        d.height = calib.height;
        d.data.resize(static_cast<size_t>(calib.width) * calib.height);
        const float fb = calib.f * calib.baseline;
        for (size_t i = 0; i < d.data.size(); ++i) {
          const float z = views[0].depth[(i / calib.width + margin) * rw + i % calib.width + margin];
          d.data[i] = std::isfinite(z) && z > 0 ? fb / z : std::numeric_limits<float>::infinity();
        }
        std::snprintf(name, sizeof(name), "disparity/%06lld.pfm", static_cast<long long>(g));
        files[3] = name;
        ok = io::WritePfm((fs::path(o.out_dir) / name).string(), d, &err);
      }
      if (ok && o.mask) {
        io::Image mk;
        mk.width = calib.width;
        mk.height = calib.height;
        mk.pixels.resize(static_cast<size_t>(calib.width) * calib.height);
        for (size_t i = 0; i < mk.pixels.size(); ++i)
          mk.pixels[i] = views[0].object[(i / calib.width + margin) * rw + i % calib.width + margin] == 1 ? 255 : 0;
        std::snprintf(name, sizeof(name), "mask/%06lld.pgm", static_cast<long long>(g));
        files[4] = name;
        ok = io::WritePnm((fs::path(o.out_dir) / name).string(), mk, &err);
      }
      if (ok && o.raw) {
        std::snprintf(name, sizeof(name), "raw/%06lld.raw", static_cast<long long>(g));
        files[5] = name;
        ok = cli::WriteFileAtomic((fs::path(o.out_dir) / name).string(), interlaced.data(), interlaced.size(), &err,
                                  /*sync=*/false);
      }
      if (!ok) {
        std::lock_guard<std::mutex> lock(mu);
        if (!failed.exchange(true)) first_error = err;
        break;
      }
      char row[512];
      char pose[160] = ",,,,,,-1";
      if (present) {
        std::snprintf(pose, sizeof(pose), "%.3f,%.3f,%.3f,%.2f,%.2f,%.2f,%d", m.pan, m.tilt, m.roll, head_t.x(),
                      head_t.y(), head_t.z(), people[sq.person]->params.id);
      }
      char yaw[32] = "";
      if (present) std::snprintf(yaw, sizeof(yaw), "%.3f", m.body_yaw);
      std::snprintf(row, sizeof(row), "%lld,%lld,%s,%s,%s,%s,%s,%s,%s,%s,%zu,%s,%.4f,%s\n",
                    static_cast<long long>(g), static_cast<long long>(sq.time0_us + fi * period_us), files[0].c_str(),
                    files[1].c_str(), files[2].c_str(), files[3].c_str(), files[4].c_str(), files[5].c_str(), pose,
                    LightingName(sq.lighting), si, ScenarioName(scen), exposure, yaw);
      rows[static_cast<size_t>(g)] = row;
      const int64_t d = done.fetch_add(1) + 1;
      std::lock_guard<std::mutex> lock(mu);
      if (o.progress) progress.Update(d);
    }
  };
  const int jobs = std::max(1, o.jobs);
  std::vector<std::thread> threads;
  for (int j = 1; j < jobs; ++j) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  progress.Finish();
  if (failed) {
    *error = first_error;
    return false;
  }

  std::string csv =
      "frame,time_us,left,right,colour,disparity,mask,raw,pan,tilt,roll,x_mm,y_mm,z_mm,person,lighting,sequence,"
      "scenario,exposure,body_yaw\n";
  for (const std::string& r : rows) csv += r;
  std::string persons =
      "person,description,half_width,half_height,half_depth_front,nose_length,eye_x,eye_y,skin_r,skin_g,skin_b,"
      "nose_x,nose_y,nose_z,ear_left_x,ear_left_y,ear_left_z,ear_right_x,ear_right_y,ear_right_z,pivot_x,pivot_y,"
      "pivot_z";
  // The new attributes' columns only for real people: classic persons.csv keeps its bytes.
  const bool real = o.people == PeopleKind::kReal;
  persons += real ? ",collar,sleeves,hat,hair_front,shirt_skin\n" : "\n";
  for (const auto& pp : people) {
    const Person& p = *pp;
    char row[768];
    std::snprintf(row, sizeof(row),
                  "%d,%s,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.3f,%.3f,%.3f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,"
                  "%.2f,%.2f,%.2f",
                  p.params.id, p.params.Describe().c_str(), p.params.half_width, p.params.half_height,
                  p.params.half_depth_front, p.params.nose_length, p.params.eye_x, p.params.eye_y, p.params.skin.x(),
                  p.params.skin.y(), p.params.skin.z(), p.nose_tip.x(), p.nose_tip.y(), p.nose_tip.z(),
                  p.ear_left.x(), p.ear_left.y(), p.ear_left.z(), p.ear_right.x(), p.ear_right.y(), p.ear_right.z(),
                  p.pivot.x(), p.pivot.y(), p.pivot.z());
    persons += row;
    if (real) {
      static const char* kCollars[] = {"round", "v", "turtleneck"};
      static const char* kHats[] = {"none", "cap", "beanie"};
      std::snprintf(row, sizeof(row), ",%s,%s,%s,%d,%d", kCollars[static_cast<int>(p.params.collar)],
                    p.params.short_sleeves ? "short" : "long", kHats[static_cast<int>(p.params.hat)],
                    p.params.hair_front ? 1 : 0, p.params.skin_shirt ? 1 : 0);
      persons += row;
    }
    persons += "\n";
  }
  const std::string ini = CalibIni(calib);
  std::string err;
  if (o.distort) {
    CalibInfo ideal = calib;
    ideal.distorted = false;
    const std::string rect_ini = CalibIni(ideal);
    if (!cli::WriteFileAtomic((fs::path(o.out_dir) / "calib_rectified.ini").string(), rect_ini.data(), rect_ini.size(),
                              &err)) {
      *error = err;
      return false;
    }
  }
  if (!cli::WriteFileAtomic((fs::path(o.out_dir) / "frames.csv").string(), csv.data(), csv.size(), &err) ||
      !cli::WriteFileAtomic((fs::path(o.out_dir) / "persons.csv").string(), persons.data(), persons.size(), &err) ||
      !cli::WriteFileAtomic((fs::path(o.out_dir) / "calib.ini").string(), ini.data(), ini.size(), &err)) {
    *error = err;
    return false;
  }
  if (frames_done) *frames_done = total;
  return true;
}

bool WritePreview(const std::string& dir, int64_t frame, std::string* error) {
  char name[64];
  io::Image left, right, colour;
  io::FloatImage disp;
  std::snprintf(name, sizeof(name), "%06lld", static_cast<long long>(frame));
  const std::string n = name;
  if (!io::ReadPnm(dir + "/left/" + n + ".pgm", &left, error, 1) ||
      !io::ReadPnm(dir + "/right/" + n + ".pgm", &right, error, 1) ||
      !io::ReadPnm(dir + "/colour/" + n + ".ppm", &colour, error, 3) ||
      !io::ReadPfm(dir + "/disparity/" + n + ".pfm", &disp, error))
    return false;
  for (io::Image* g : {&left, &right}) {
    std::vector<uint8_t> rgb(g->pixels.size() * 3);
    for (size_t i = 0; i < g->pixels.size(); ++i) rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = g->pixels[i];
    g->pixels = std::move(rgb);
    g->channels = 3;
  }
  const io::Image dc = io::ColorizeDisparity(disp);
  const int w = left.width, h = left.height;
  io::Image out;
  out.width = 2 * w;
  out.height = 2 * h;
  out.channels = 3;
  out.pixels.assign(static_cast<size_t>(out.width) * out.height * 3, 0);
  const io::Image* tiles[4] = {&left, &right, &dc, &colour};
  for (int t = 0; t < 4; ++t)
    for (int y = 0; y < h; ++y)
      std::copy(tiles[t]->row(y), tiles[t]->row(y) + static_cast<size_t>(w) * 3,
                out.row((t / 2) * h + y) + static_cast<size_t>(t % 2) * w * 3);
  return io::WritePng(dir + "/preview.png", out, error);
}

bool WritePortraitSheet(const std::string& path, uint64_t seed, int persons, LightingKind lighting, int tile,
                        std::string* error, const std::string& mesh_path, const std::string& texture_path,
                        PeopleKind people) {
  ScanMesh scan;
  ScanTexture scan_tex;
  if (!mesh_path.empty() && (!LoadGlb(mesh_path, &scan, error) || !LoadTexture(texture_path, &scan_tex, error)))
    return false;
  const float poses[][3] = {{0, 0, 0}, {45, 0, 0}, {-45, 0, 0}, {90, 0, 0}, {0, 30, 0}, {0, -30, 0}, {0, 0, 20}};
  const bool real = people == PeopleKind::kReal;
  const int np = real ? 8 : 7;  // real: + the frontal upper body
  const Room room = BuildRoom(seed, CameraHeight(Scenario::kPortrait));
  io::Image sheet;
  sheet.width = tile * np;
  sheet.height = tile * persons;
  sheet.channels = 3;
  sheet.pixels.assign(static_cast<size_t>(sheet.width) * sheet.height * 3, 0);
  Renderer renderer;
  std::vector<View> views;
  std::vector<uint8_t> mosaic, rgb;
  SensorModel sensor;
  sensor.noise = false;  // pictures for people: no sensor noise
  for (int p = 0; p < persons; ++p) {
    PersonParams pp = RandomPerson(seed, p, people);
    if (!mesh_path.empty()) {
      pp.scan = &scan_tex;
      pp.hair_style = HairStyle::kBald;
      pp.hair_front = false;
      pp.hat = Hat::kNone;
    }
    Person person = BuildPerson(pp);
    if (!mesh_path.empty()) {
      ScanHead sh = MakeScanHead(scan, 48.0f, Vec3(pp.half_width / 75.0f, pp.half_height / 112.0f,
                                                   pp.half_depth_front / 95.0f));
      person.head.clear();
      person.head.push_back(std::move(sh.mesh));
    }
    // The frontal head centre: classic tiles show the head (300 mm wide at 800 mm), real
    // tiles the head, neck and collar (520 mm) and the last one the upper body (1000 mm).
    const Vec3 head_centre(0, real ? -95.0f : 0.0f, 800);
    float base_exposure = 1;
    const Lighting light = MakeLighting(lighting, head_centre + Vec3(0, 80, 0), HashMix(seed, p), &base_exposure);
    for (int k = 0; k < np; ++k) {
      const bool body = k == 7;
      const Vec3 centre = body ? Vec3(0, -300, 800) : head_centre;
      const Mat3 rh = body ? HeadRotation(0, 0, 0) : HeadRotation(poses[k][0], poses[k][1], poses[k][2]);
      const Vec3 pivot = centre + person.pivot;  // the frontal head centre stays at `centre`
      std::vector<Instance> scene;
      for (size_t i = 0; i < room.meshes.size(); ++i) {
        Instance in;
        in.mesh = &room.meshes[i];
        in.seed = room.seeds[i];
        scene.push_back(in);
      }
      for (const Mesh& m : person.body_seated) {
        Instance in;
        in.mesh = &m;
        in.translation = pivot;
        in.person = &person.params;
        scene.push_back(in);
      }
      for (const Mesh& m : person.head) {
        Instance in;
        in.mesh = &m;
        in.rotation = rh;
        in.translation = pivot - rh * person.pivot;
        in.person = &person.params;
        scene.push_back(in);
      }
      std::vector<Camera> cams(1);
      cams[0].width = cams[0].height = tile;
      cams[0].f = !real ? tile * 800.0f / 300.0f : tile * 800.0f / (body ? 1000.0f : 520.0f);
      cams[0].cx = cams[0].cy = tile * 0.5f;
      renderer.Render(scene, light, cams, &views);
      CaptureBayer(sensor, views[0].rgb.data(), tile, tile, base_exposure, HashMix(seed, p * 16 + k), &mosaic);
      DemosaicBilinear(mosaic.data(), tile, tile, &rgb);
      for (int y = 0; y < tile; ++y)
        std::copy(rgb.begin() + static_cast<size_t>(y) * tile * 3, rgb.begin() + static_cast<size_t>(y + 1) * tile * 3,
                  sheet.row(p * tile + y) + static_cast<size_t>(k) * tile * 3);
    }
  }
  return io::WritePng(path, sheet, error);
}

}  // namespace hpe::synth
