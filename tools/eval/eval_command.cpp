// hpe eval: the thesis' chapter-3 experiments as one command. Renders the two
// data collections (hpe synth), trains and tests every experiment (hpe train,
// the engine's int8 networks on patterns the engine's pipeline extracted),
// runs the full pipeline with the unknown-user models on their test persons
// (hpe run: head finding, pose and the Kalman filter), and writes
// DIR/report.md, DIR/figures.csv and the charts in DIR/figures/.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>

#include "tools/common/angle_errors.h"
#include "tools/common/cli.h"
#include "tools/common/dataset.h"
#include "tools/eval/plot.h"
#include "tools/eval/tasks.h"
#include "tools/hpe/commands.h"

namespace hpe::tools {
namespace {

namespace fs = std::filesystem;
using eval::Chart;
using eval::PlotSeries;
using eval::Task;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const char* const kVariants[] = {"gray", "depth", "gray+depth"};
const char* const kAngles[] = {"pan", "tilt", "roll"};

// ---------------------------------------------------------------- the plan

struct Collection {
  std::string name;      // "portrait", "robot", "robot320" (the robot persons at 320x240)
  std::string scenario;  // hpe synth --scenario
  std::string size;      // hpe synth --size
  int first_person = 0, persons = 0;
  std::vector<std::string> synth_extra;
  std::vector<std::string> dirs;  // one dataset per person, person i in dirs[i]
};

struct Params {
  bool quick = false;
  int64_t seed = 1;
  int64_t jobs = 1;
  int64_t frames = 150, hidden = 70, epochs = 200, patience = 25, folds = 0;
  int64_t portrait_persons = 10, robot_persons = 6;
  std::string out;
};

// One hpe train run.
struct Experiment {
  // kind: known, unknown, lighting, census (unknown users, census stereo)
  std::string collection, kind, variant;
  int fold = -1;                          // the test person's index in the collection (unknown, lighting)
  std::string dir;                        // DIR/runs/NAME
  std::string Name() const {
    return collection + "_" + kind + "_" + (variant == "gray+depth" ? std::string("gd") : variant) +
           (fold >= 0 ? "_p" + std::to_string(fold) : "");
  }
  std::string Predictions() const { return dir + "/predictions.csv"; }
  std::string Model() const { return dir + "/model.blob"; }
  std::string Curve() const { return dir + "/curve.png"; }
};

// One hpe run of a model on a dataset.
struct PipelineRun {
  std::string name, collection, dataset, model, csv;
};

// ---------------------------------------------------------------- reading

// A CSV with a header: rows as maps from the column name.
bool ReadCsv(const std::string& path, std::vector<std::map<std::string, std::string>>* rows, std::string* err) {
  std::vector<uint8_t> bytes;
  if (!cli::ReadFile(path, &bytes, err)) return false;
  std::istringstream in(std::string(bytes.begin(), bytes.end()));
  std::string line;
  if (!std::getline(in, line)) {
    *err = path + ": empty";
    return false;
  }
  const std::vector<std::string> head = dataset::SplitCsvLine(line);
  int64_t n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    const std::vector<std::string> f = dataset::SplitCsvLine(line);
    if (f.size() != head.size()) {
      *err = path + ":" + std::to_string(n) + ": " + std::to_string(f.size()) + " fields, the header has " +
             std::to_string(head.size());
      return false;
    }
    std::map<std::string, std::string> r;
    for (size_t i = 0; i < f.size(); ++i) r[head[i]] = f[i];
    rows->push_back(std::move(r));
  }
  return true;
}

double Num(const std::map<std::string, std::string>& r, const std::string& k) {
  auto it = r.find(k);
  if (it == r.end() || it->second.empty()) return kNaN;
  char* end = nullptr;
  const double v = std::strtod(it->second.c_str(), &end);
  return *end == '\0' ? v : kNaN;
}

std::string Str(const std::map<std::string, std::string>& r, const std::string& k) {
  auto it = r.find(k);
  return it == r.end() ? std::string() : it->second;
}

struct Prediction {
  double truth[3] = {kNaN, kNaN, kNaN}, fl[3] = {kNaN, kNaN, kNaN}, q[3] = {kNaN, kNaN, kNaN};
};

bool ReadPredictions(const std::string& path, std::vector<Prediction>* out, std::string* err) {
  std::vector<std::map<std::string, std::string>> rows;
  if (!ReadCsv(path, &rows, err)) return false;
  for (const auto& r : rows) {
    Prediction p;
    for (int a = 0; a < 3; ++a) {
      p.truth[a] = Num(r, kAngles[a]);
      p.fl[a] = Num(r, std::string(kAngles[a]) + "_float");
      p.q[a] = Num(r, std::string(kAngles[a]) + "_int8");
    }
    out->push_back(p);
  }
  return true;
}

// One frame of hpe run -o joined with the dataset's truth.
struct RunFrame {
  double t_s = 0;
  bool person = false, pose = false, filtered = false, on_head = true, looking = false;
  double truth[3] = {kNaN, kNaN, kNaN}, raw[3] = {kNaN, kNaN, kNaN}, filt[3] = {kNaN, kNaN, kNaN};
  double x_mm = kNaN, y_mm = kNaN, z_mm = kNaN;
  double head_w_px = kNaN;
  double ms[5] = {kNaN, kNaN, kNaN, kNaN, kNaN};  // stereo, detect, face, pose, total
};
const char* const kStages[] = {"stereo_ms", "detect_ms", "face_ms", "pose_ms", "total_ms"};

bool ReadRun(const PipelineRun& run, std::vector<RunFrame>* out, std::string* err) {
  std::vector<std::map<std::string, std::string>> rows;
  if (!ReadCsv(run.csv, &rows, err)) return false;
  dataset::Dataset ds;
  if (!dataset::ReadDataset(run.dataset, &ds, err)) return false;
  std::map<int64_t, const dataset::FrameRecord*> by_frame;
  for (const dataset::FrameRecord& f : ds.frames) by_frame[f.frame] = &f;
  for (const auto& r : rows) {
    RunFrame k;
    const double frame = Num(r, "frame");
    const auto it = std::isfinite(frame) && std::fabs(frame) < 1e12 ? by_frame.find(static_cast<int64_t>(frame))
                                                                     : by_frame.end();
    if (it == by_frame.end()) {
      *err = run.csv + ": frame '" + Str(r, "frame") + "' is not in " + run.dataset;
      return false;
    }
    const dataset::FrameRecord& f = *it->second;
    k.t_s = static_cast<double>(f.time_us) * 1e-6;
    k.person = f.person >= 0 && f.pan && f.tilt && f.z_mm;
    if (k.person) {
      k.truth[0] = *f.pan;
      k.truth[1] = *f.tilt;
      k.truth[2] = f.roll ? *f.roll : kNaN;
      k.x_mm = *f.x_mm;
      k.y_mm = *f.y_mm;
      k.z_mm = *f.z_mm;
    }
    for (int a = 0; a < 3; ++a) {
      k.raw[a] = Num(r, std::string(kAngles[a]) + "_raw");
      k.filt[a] = Num(r, kAngles[a]);
    }
    k.pose = std::isfinite(k.raw[0]);
    k.filtered = std::isfinite(k.filt[0]);
    k.on_head = Str(r, "on_true_head") != "0";
    k.looking = Str(r, "looking") == "1";
    k.head_w_px = Num(r, "head_w");
    for (int s = 0; s < 5; ++s) k.ms[s] = Num(r, kStages[s]);
    out->push_back(k);
  }
  return true;
}

// ---------------------------------------------------------------- figures

struct Score {
  double mae = kNaN, w10 = kNaN, w20 = kNaN;
  size_t n = 0;
};
Score ScoreOf(const std::vector<double>& err) {
  Score s;
  if (err.empty()) return s;
  const tools::AngleErrorSums a = tools::SumAngleErrors(err);
  s.n = a.n;
  s.mae = a.abs_sum / static_cast<double>(s.n);
  s.w10 = static_cast<double>(a.within10) * (100.0 / static_cast<double>(s.n));
  s.w20 = static_cast<double>(a.within20) * (100.0 / static_cast<double>(s.n));
  return s;
}

// An experiment's figures: per angle int8 (and float for pan), averaged over
// its folds as the thesis did (each fold's mean, then their mean).
struct ExpFigures {
  Score angle[3];
  Score pan_float;
  double int8_vs_float = kNaN;    // mean |int8 - float|, pan, degrees
  double pan_min = kNaN, pan_max = kNaN;  // the folds' spread of the pan mean
  size_t patterns = 0;
  int folds = 0, empty_folds = 0;  // folds without a test pattern (the head never found)
};

Score MeanOf(const std::vector<Score>& v) {
  Score m;
  if (v.empty()) return m;
  m.mae = m.w10 = m.w20 = 0;
  int k = 0;
  for (const Score& s : v) {
    if (!std::isfinite(s.mae)) continue;
    m.mae += s.mae;
    m.w10 += s.w10;
    m.w20 += s.w20;
    m.n += s.n;
    ++k;
  }
  if (k == 0) return Score();
  m.mae /= k;
  m.w10 /= k;
  m.w20 /= k;
  return m;
}

ExpFigures FiguresOf(const std::vector<std::vector<Prediction>>& folds) {
  ExpFigures f;
  std::vector<Score> per_angle[3], pan_float;
  double diff = 0;
  size_t ndiff = 0;
  for (const std::vector<Prediction>& preds : folds) {
    for (int a = 0; a < 3; ++a) {
      std::vector<double> e;
      for (const Prediction& p : preds) {
        if (std::isfinite(p.q[a]) && std::isfinite(p.truth[a])) e.push_back(p.q[a] - p.truth[a]);
      }
      per_angle[a].push_back(ScoreOf(e));
    }
    std::vector<double> ef;
    for (const Prediction& p : preds) {
      if (!std::isfinite(p.fl[0])) continue;
      ef.push_back(p.fl[0] - p.truth[0]);
      diff += std::fabs(p.q[0] - p.fl[0]);
      ++ndiff;
    }
    pan_float.push_back(ScoreOf(ef));
    f.patterns += preds.size();
    f.empty_folds += preds.empty();
    const double m = per_angle[0].back().mae;
    if (std::isfinite(m)) {
      f.pan_min = std::isfinite(f.pan_min) ? std::min(f.pan_min, m) : m;
      f.pan_max = std::isfinite(f.pan_max) ? std::max(f.pan_max, m) : m;
    }
  }
  for (int a = 0; a < 3; ++a) f.angle[a] = MeanOf(per_angle[a]);
  f.pan_float = MeanOf(pan_float);
  f.int8_vs_float = ndiff ? diff / static_cast<double>(ndiff) : kNaN;
  f.folds = static_cast<int>(folds.size());
  return f;
}

// The thesis' figures (chapter 3): pan mean deviation, direction recognition
// within 10 and 20 degrees, tilt mean deviation; NaN where it gives none.
struct ThesisRow {
  double pan, w10, w20, tilt;
};
std::optional<ThesisRow> Thesis(const std::string& collection, const std::string& kind, const std::string& variant) {
  const int v = variant == "gray" ? 0 : variant == "depth" ? 1 : 2;
  static const ThesisRow kPortraitKnown[] = {{4.2, 91.8, 98.1, 2.9}, {5.1, 87.0, 95.9, 3.8}, {3.2, 94.3, 99.7, 2.6}};
  static const ThesisRow kPortraitUnknown[] = {{9.6, 62.3, 88.9, 8.8}, {11.0, 51.8, 84.3, 7.6}, {7.2, 75.2, 95.1, 6.7}};
  static const ThesisRow kPortraitLight[] = {{13.9, 40.7, 75.1, kNaN}, {9.6, 60.0, 87.6, kNaN}, {10.6, 56.9, 86.2, kNaN}};
  static const ThesisRow kRobotKnown[] = {{4.6, 89.53, 98.26, 2.4}, {8.0, 73.98, 94.37, 3.3}, {4.3, 91.47, 98.64, 2.1}};
  static const ThesisRow kRobotUnknown[] = {{9.9, 62.75, 88.29, 6.3}, {15.5, 47.39, 74.66, 5.7}, {9.7, 63.12, 90.44, 5.6}};
  if (collection == "portrait" && kind == "known") return kPortraitKnown[v];
  if (collection == "portrait" && kind == "unknown") return kPortraitUnknown[v];
  if (collection == "portrait" && kind == "lighting") return kPortraitLight[v];
  if (collection == "robot" && kind == "known") return kRobotKnown[v];
  if (collection == "robot" && kind == "unknown") return kRobotUnknown[v];
  return std::nullopt;
}

std::string F1(double v) {
  if (!std::isfinite(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}
std::string F2(double v) {
  if (!std::isfinite(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

// Every number the report derives from the data (no times), one per line.
struct FigureSink {
  std::string csv = "figure,value\n";
  void Add(const std::string& key, double v) { csv += key + "," + (std::isfinite(v) ? F2(v) : std::string("")) + "\n"; }
};

// The looking-at-robot truth: the face direction of (pan, tilt) within
// `cone` degrees of the line from the head to the camera (engine/filter/looking.h).
double OffAxisDeg(double pan_deg, double tilt_deg, double x, double y, double z) {
  const double p = pan_deg * M_PI / 180, t = tilt_deg * M_PI / 180;
  const double d[3] = {std::sin(p) * std::cos(t), -std::sin(t), -std::cos(p) * std::cos(t)};
  const double n = std::sqrt(x * x + y * y + z * z);
  if (!(n > 0)) return 180;
  const double h[3] = {-x / n, -y / n, -z / n};
  const double c[3] = {d[1] * h[2] - d[2] * h[1], d[2] * h[0] - d[0] * h[2], d[0] * h[1] - d[1] * h[0]};
  return std::atan2(std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]), d[0] * h[0] + d[1] * h[1] + d[2] * h[2]) *
         180 / M_PI;
}

double Median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Mean |error| per bin of `key` ([lo + k*step, lo + (k+1)*step)), NaN for
// bins with fewer than 3 frames.
std::vector<double> BinnedMae(const std::vector<std::pair<double, double>>& key_err, double lo, double step, int bins) {
  std::vector<double> sum(static_cast<size_t>(bins), 0), n(static_cast<size_t>(bins), 0), out;
  for (const auto& [k, e] : key_err) {
    const int b = static_cast<int>(std::floor((k - lo) / step));
    if (b < 0 || b >= bins || !std::isfinite(e)) continue;
    sum[static_cast<size_t>(b)] += std::fabs(e);
    n[static_cast<size_t>(b)] += 1;
  }
  for (int b = 0; b < bins; ++b) out.push_back(n[static_cast<size_t>(b)] >= 3 ? sum[static_cast<size_t>(b)] / n[static_cast<size_t>(b)] : kNaN);
  return out;
}

std::vector<std::string> BinNames(double lo, double step, int bins, double scale = 1) {
  std::vector<std::string> v;
  for (int b = 0; b < bins; ++b) {
    char s[48];
    if (scale == 1) std::snprintf(s, sizeof s, "%.0f..%.0f", lo + b * step, lo + (b + 1) * step);
    else std::snprintf(s, sizeof s, "%.1f..%.1f", (lo + b * step) * scale, (lo + (b + 1) * step) * scale);
    v.push_back(s);
  }
  return v;
}

bool WriteChart(const Chart& c, const std::string& dir, const std::string& name, std::string* err) {
  const std::vector<uint8_t> png = eval::ChartPng(c), svg = eval::ChartSvg(c);
  if (png.empty() || svg.empty()) {
    *err = "cairo could not draw " + name;
    return false;
  }
  return cli::WriteFileAtomic(dir + "/" + name + ".png", png.data(), png.size(), err, false) &&
         cli::WriteFileAtomic(dir + "/" + name + ".svg", svg.data(), svg.size(), err, false);
}


}  // namespace

int RunEval(int argc, char** argv) {
  Params p;
  bool quiet = false, fresh = false;
  std::string scan_mesh, scan_texture;
  cli::Args args("hpe eval", "-o DIR [--quick] [--jobs N] [--seed N] [options]",
                 "The thesis' chapter-3 experiments, reproduced with this engine: renders the \"Portrait View\"\n"
                 "and \"Robot Scenario\" data collections with fresh persons (hpe synth, one dataset per person,\n"
                 "daylight and the lamp), trains and tests known users (random 80/10/10), unknown users (leave one\n"
                 "person out) and changed lighting (trained under daylight, tested under the lamp) for the gray,\n"
                 "depth and gray+depth patterns (hpe train: patterns from the engine's pipeline, the engine's int8\n"
                 "networks), runs the whole pipeline with each unknown-user model on its test person (hpe run: head\n"
                 "finding, pose, Kalman filter, looking-at-robot), and writes DIR/report.md with the thesis' tables\n"
                 "side by side, DIR/figures.csv (every figure of the report except times) and the charts in\n"
                 "DIR/figures/ (PNG and SVG). Every step is kept in DIR and not redone by a second run with the\n"
                 "same parameters; the same seed gives the same figures.");
  args.Option("--output", "DIR", "evaluation directory (created; reused by a second run)", &p.out);
  args.Alias("-o", "--output");
  args.Flag("--quick", "a reduced run (4 + 4 persons, 12 frames per person and lighting, small networks, 2 folds)",
            &p.quick);
  args.Option("--jobs", "N",
              "steps run at once (each single-threaded; the first training of a collection extracts its datasets' "
              "patterns on N threads)",
              &p.jobs, 1, 64);
  args.Option("--seed", "N", "seed of the renders, the splits and the training", &p.seed, 0, INT64_MAX);
  int64_t frames = 0, hidden = 0, folds = -1, portrait_persons = 0, robot_persons = 0;
  args.Option("--frames", "N", "frames per person and lighting [150; quick 12]", &frames, 0, 100000);
  args.Option("--hidden", "N", "hidden units of every network [70; quick 12]", &hidden, 0, 128);
  args.Option("--portrait-persons", "N", "persons of the Portrait View collection [10; quick 4]", &portrait_persons, 0, 100);
  args.Option("--robot-persons", "N", "persons of the Robot Scenario collection [6; quick 4]", &robot_persons, 0, 100);
  args.Option("--folds", "N", "leave-one-out folds per experiment, from the first person [all; quick 2]", &folds, -1, 100);
  args.Option("--scan-mesh", "FILE.glb",
              "also render this real head scan as an unknown person [../shared/data's Lee Perry-Smith when present]",
              &scan_mesh);
  args.Option("--scan-texture", "FILE", "the scan's colour texture", &scan_texture);
  args.Flag("--fresh", "redo every step, even those DIR already holds", &fresh);
  args.Flag("--quiet", "no progress bar", &quiet);
  if (auto rc = args.Parse(argc, argv)) return *rc;
  if (p.out.empty()) return args.UsageError("-o DIR is required");
  if (p.quick) {
    p.frames = 12, p.hidden = 12, p.epochs = 40, p.patience = 8, p.folds = 2, p.portrait_persons = 4, p.robot_persons = 4;
  }
  if (frames > 0 && frames < 8) return args.UsageError("--frames: at least 8 per person and lighting (the splits need them)");
  if (frames > 0) p.frames = frames;
  if (hidden > 0) p.hidden = hidden;
  if (portrait_persons > 0) p.portrait_persons = portrait_persons;
  if (robot_persons > 0) p.robot_persons = robot_persons;
  if (folds >= 0) p.folds = folds;
  if (p.portrait_persons < 3 || p.robot_persons < 3) {
    return args.UsageError("each collection needs at least 3 persons (train, cross-evaluation, test)");
  }
  std::error_code fec;
  if (!scan_mesh.empty() && (!fs::is_regular_file(scan_mesh, fec) || !fs::is_regular_file(scan_texture, fec))) {
    return args.UsageError("--scan-mesh and --scan-texture must both name files");
  }
  if (scan_mesh.empty()) {
    const std::string d = std::string(HPE_DEFAULT_SHARED_DATA) + "/heads/leeperrysmith_head";
    std::error_code ec;
    if (fs::is_regular_file(d + "/LeePerrySmith.glb", ec) && fs::is_regular_file(d + "/Map-COL.jpg", ec)) {
      scan_mesh = d + "/LeePerrySmith.glb";
      scan_texture = d + "/Map-COL.jpg";
    }
  }
  std::error_code ec;
  fs::create_directories(p.out + "/figures", ec);
  if (ec) {
    std::fprintf(stderr, "hpe eval: cannot create %s: %s\n", p.out.c_str(), ec.message().c_str());
    return cli::kExitFailure;
  }
  // Children: the same program, blobs with a fixed date (the same bytes).
  const std::string hpe_exe = cli::ExecutableDir() + "/hpe";
  setenv("SOURCE_DATE_EPOCH", "1797465600", 0);
  const auto t_start = std::chrono::steady_clock::now();
  const std::string seed = std::to_string(p.seed);

  // 1. Renders: one dataset per person.
  std::vector<Collection> cols = {
      {"portrait", "portrait", "640x480", 0, static_cast<int>(p.portrait_persons), {}, {}},
      {"robot", "robot", "640x480", 100, static_cast<int>(p.robot_persons), {"--gaze", "targets"}, {}},
      {"robot320", "robot", "320x240", 100, static_cast<int>(p.robot_persons), {"--gaze", "targets"}, {}}};
  std::vector<Task> renders;
  auto synth_task = [&](const std::string& name, const std::string& scenario, const std::string& size, int person,
                        const std::vector<std::string>& extra) {
    Task t;
    t.name = "render " + name;
    const std::string dir = p.out + "/data/" + name;
    t.args = {"synth", "-o", dir, "--scenario", scenario, "--persons", "1", "--first-person", std::to_string(person),
              "--frames", std::to_string(p.frames), "--empty", "0", "--size", size, "--lighting", "both",
              "--seed", seed, "--jobs", "1", "--quiet", "--force", "--no-disparity"};
    t.args.insert(t.args.end(), extra.begin(), extra.end());
    t.outputs = {dir + "/frames.csv"};
    t.key_path = p.out + "/data/" + name + ".key";
    t.log_path = p.out + "/logs/" + name + ".log";
    renders.push_back(t);
    return dir;
  };
  for (Collection& c : cols) {
    for (int i = 0; i < c.persons; ++i) {
      c.dirs.push_back(synth_task(c.name + "_p" + std::to_string(c.first_person + i), c.scenario, c.size,
                                  c.first_person + i, c.synth_extra));
    }
  }
  std::string scan_dir;
  if (!scan_mesh.empty()) {
    scan_dir = synth_task("scan_robot", "robot", "640x480", 200,
                          {"--gaze", "targets", "--mesh", scan_mesh, "--texture", scan_texture});
  }

  // 2. Training runs. The first of each collection extracts the patterns of
  // all its datasets (--jobs N) into their caches; the others read them.
  std::vector<Experiment> exps;
  for (const Collection& c : cols) {
    const int nfold = p.folds > 0 ? std::min<int>(static_cast<int>(p.folds), c.persons) : c.persons;
    // Beyond the thesis: unknown users with census stereo and at 320x240,
    // gray+depth only.
    std::vector<std::string> kinds = {"known", "unknown"};
    if (c.name == "portrait") kinds.push_back("lighting");
    if (c.name == "robot") kinds.push_back("census");
    if (c.name == "robot320") kinds = {"unknown"};
    for (const std::string& kind : kinds) {
      for (const char* v : {"gray+depth", "gray", "depth"}) {
        if ((kind == "census" || c.name == "robot320") && v != std::string("gray+depth")) continue;
        for (int f = 0; f < (kind == "known" ? 1 : nfold); ++f) {
          Experiment e{c.name, kind, v, kind == "known" ? -1 : f, ""};
          e.dir = p.out + "/runs/" + e.Name();
          exps.push_back(e);
        }
      }
    }
  }
  auto col_of = [&](const std::string& name) -> const Collection& {
    return cols[name == "portrait" ? 0 : name == "robot" ? 1 : 2];
  };
  std::vector<Task> extract, trains;
  for (const Experiment& e : exps) {
    const Collection& c = col_of(e.collection);
    Task t;
    t.name = "train " + e.Name();
    t.args = {"train"};
    t.args.insert(t.args.end(), c.dirs.begin(), c.dirs.end());
    const std::string split = e.fold < 0 ? "known" : std::to_string(e.fold) + ":" + std::to_string(c.first_person + e.fold);
    // robot320 has no known-user run: its first unknown one extracts.
    const bool first = e.variant == std::string("gray+depth") &&
                       (e.kind == "known" || ((e.collection == "robot320" || e.kind == "census") && e.fold == 0));
    t.args.insert(t.args.end(),
                  {"-o", e.Model(), "--variant", e.variant, "--split", split, "--seed", seed, "--angles",
                   e.variant == std::string("gray+depth") ? "pan,tilt,roll" : "pan,tilt", "--hidden",
                   std::to_string(p.hidden), "--epochs", std::to_string(p.epochs), "--patience",
                   std::to_string(p.patience), "--jobs", first ? std::to_string(p.jobs) : "1", "--quiet", "--curve",
                   e.Curve(), "--report", e.dir + "/report.csv", "--predictions", e.Predictions()});
    if (e.kind == "census") t.args.insert(t.args.end(), {"--cost", "census"});
    if (e.kind == "lighting") t.args.insert(t.args.end(), {"--train-lighting", "daylight", "--test-lighting", "lamp", "--allow-empty-test"});
    t.outputs = {e.Model(), e.Predictions(), e.dir + "/report.csv", e.Curve()};
    t.key_path = e.dir + "/train.key";
    t.log_path = e.dir + "/train.log";
    (first ? extract : trains).push_back(t);
  }

  // 3. The whole pipeline with the gray+depth unknown-user models on their
  // test persons, and the robot known-user model on the head scan.
  std::vector<PipelineRun> runs;
  for (const Experiment& e : exps) {
    if ((e.kind != "unknown" && e.kind != "census") || e.variant != std::string("gray+depth")) continue;
    runs.push_back({"run " + e.Name(), e.kind == "census" ? "robot-census" : e.collection,
                    col_of(e.collection).dirs[static_cast<size_t>(e.fold)], e.Model(), e.dir + "/run.csv"});
  }
  if (!scan_dir.empty()) {
    for (const Experiment& e : exps) {
      if (e.collection == "robot" && e.kind == "known" && e.variant == std::string("gray+depth")) {
        runs.push_back({"run scan", "scan", scan_dir, e.Model(), p.out + "/runs/scan_robot.csv"});
      }
    }
  }
  std::vector<Task> run_tasks;
  for (const PipelineRun& r : runs) {
    Task t;
    t.name = r.name;
    t.args = {"run", "--source", r.dataset, "--model", r.model, "--quiet", "-o", r.csv};
    if (r.collection == "robot-census") t.args.insert(t.args.end(), {"--cost", "census"});
    t.outputs = {r.csv};
    t.key_path = r.csv + ".key";
    t.log_path = r.csv.substr(0, r.csv.size() - 4) + ".log";
    run_tasks.push_back(t);
  }
  if (fresh) {
    for (auto* list : {&renders, &extract, &trains, &run_tasks}) {
      for (const Task& t : *list) fs::remove(t.key_path, ec);
    }
  }

  const int64_t total_steps = static_cast<int64_t>(renders.size() + extract.size() + trains.size() + run_tasks.size());
  std::optional<cli::Progress> progress;
  if (!quiet) progress.emplace("hpe eval", total_steps);
  int64_t base = 0;
  std::string err;
  std::map<std::string, double> stage_s;
  auto phase = [&](const char* what, const std::vector<Task>& tasks, int jobs) {
    const auto t0 = std::chrono::steady_clock::now();
    const bool ok = eval::RunTasks(tasks, jobs, hpe_exe,
                                   [&](int done, const std::string& name) {
                                     if (progress) progress->Update(base + done, name);
                                   },
                                   &err);
    base += static_cast<int64_t>(tasks.size());
    stage_s[what] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return ok;
  };
  const int jobs = static_cast<int>(p.jobs);
  if (!phase("render", renders, jobs) || !phase("extract", extract, 1) || !phase("train", trains, jobs) ||
      !phase("run", run_tasks, jobs)) {
    if (progress) progress->Finish();
    std::fprintf(stderr, "hpe eval: %s\n(what is done is kept in %s; the same command goes on from there)\n",
                 err.c_str(), p.out.c_str());
    return cli::kExitFailure;
  }
  if (progress) progress->Finish();

  // 4. Figures.
  FigureSink figs;
  std::map<std::string, std::vector<std::vector<Prediction>>> by_exp;  // collection/kind/variant -> folds
  std::map<std::string, std::vector<Prediction>> fold_preds;           // Name() -> predictions
  for (const Experiment& e : exps) {
    std::vector<Prediction> preds;
    if (!ReadPredictions(e.Predictions(), &preds, &err)) {
      std::fprintf(stderr, "hpe eval: %s\n", err.c_str());
      return cli::kExitFailure;
    }
    fold_preds[e.Name()] = preds;
    by_exp[e.collection + "/" + e.kind + "/" + e.variant].push_back(std::move(preds));
  }
  std::map<std::string, std::vector<RunFrame>> run_frames;
  for (const PipelineRun& r : runs) {
    std::vector<RunFrame> v;
    if (!ReadRun(r, &v, &err)) {
      std::fprintf(stderr, "hpe eval: %s\n", err.c_str());
      return cli::kExitFailure;
    }
    run_frames[r.name] = std::move(v);
  }

  std::string md;
  auto line = [&md](const std::string& s) { md += s + "\n"; };
  line("# hpe eval: the thesis' experiments with this engine");
  line("");
  std::string cmd = "hpe";
  for (int i = 0; i < argc; ++i) cmd += std::string(" ") + argv[i];
  line("Command: `" + cmd + "` (" + std::string(HPE_VERSION) + ").");
  line("");
  line("Data, rendered by `hpe synth` with seed " + seed + ", 640x480, one dataset per person, " +
       std::to_string(p.frames) + " frames per person under daylight and " + std::to_string(p.frames) +
       " under the warm side lamp:");
  line("");
  line("- **Portrait View**: " + std::to_string(cols[0].persons) + " persons (ids " + std::to_string(cols[0].first_person) +
       "-" + std::to_string(cols[0].first_person + cols[0].persons - 1) +
       "), seated 1.3-2.2 m from the camera, looking around (the thesis: 10 persons, 250-500 frames each).");
  line("- **Robot Scenario**: " + std::to_string(cols[1].persons) + " persons (ids " + std::to_string(cols[1].first_person) +
       "-" + std::to_string(cols[1].first_person + cols[1].persons - 1) +
       "), walking 1.1-3 m from the camera and looking at targets around the room (`--gaze targets`; the thesis: 6 "
       "persons, about 1000 frames each).");
  line("- The Robot Scenario persons again at 320x240 (`data/robot320_p*`), for the image-size comparison.");
  line("");
  line("Networks: " + std::to_string(p.hidden) + " hidden units, adam, at most " + std::to_string(p.epochs) +
       " epochs, early stopping after " + std::to_string(p.patience) +
       " without a better cross-evaluation error, the training patterns' mirror images added (`hpe train`'s "
       "defaults otherwise). Angles are the engine's int8 networks on the patterns the engine's pipeline built "
       "where its head was on the true head; known users = one random 80/10/10 split of all frames; unknown users = "
       "leave one person out (the cross-evaluation person drawn from the others), " +
       std::to_string(by_exp["portrait/unknown/gray+depth"].size()) + " portrait and " +
       std::to_string(by_exp["robot/unknown/gray+depth"].size()) +
       " robot folds, figures averaged over the folds as the thesis did; changed lighting = trained and "
       "cross-evaluated on daylight frames, tested on the test person's lamp frames.");
  line("");
  line("Mean |error| in degrees and the direction recognition rates (within 10 and 20 degrees of the truth), ours "
       "beside the thesis'. The thesis' table 3.4 has gray 15.5 and depth 11.0 degrees where its text says 9.9 and "
       "15.5; the text's values are shown.");
  line("");
  struct TableSpec {
    const char* collection;
    const char* kind;
    const char* title;
  };
  const TableSpec tables[] = {
      {"portrait", "known", "Portrait View, known users (thesis 3.2.1, figure 3.4, table 3.1)"},
      {"portrait", "unknown", "Portrait View, unknown users (thesis 3.2.2, figure 3.5, table 3.2)"},
      {"portrait", "lighting", "Portrait View, changed lighting, unknown users (thesis 3.2.3, figure 3.6)"},
      {"robot", "known", "Robot Scenario, known users (thesis 3.4.1, figure 3.12, table 3.3)"},
      {"robot", "unknown", "Robot Scenario, unknown users (thesis 3.4.2, figure 3.13, table 3.4)"}};
  for (const TableSpec& ts : tables) {
    line("## " + std::string(ts.title));
    line("");
    line("| pattern | pan | <= 10 | <= 20 | tilt | roll | test patterns | thesis pan | <= 10 | <= 20 | thesis tilt |");
    line("|---|---|---|---|---|---|---|---|---|---|---|");
    for (const char* v : kVariants) {
      const std::string key = std::string(ts.collection) + "/" + ts.kind + "/" + v;
      const ExpFigures f = FiguresOf(by_exp[key]);
      const std::optional<ThesisRow> t = Thesis(ts.collection, ts.kind, v);
      line("| " + std::string(v) + " | **" + F1(f.angle[0].mae) + "** | " + F1(f.angle[0].w10) + " % | " +
           F1(f.angle[0].w20) + " % | " + F1(f.angle[1].mae) + " | " + F1(f.angle[2].mae) + " | " +
           std::to_string(f.patterns) + " | " + F1(t->pan) + " | " + F1(t->w10) + " % | " + F1(t->w20) + " % | " +
           F1(t->tilt) + " |");
      const std::string k = std::string(ts.collection) + "." + ts.kind + "." + v;
      figs.Add(k + ".pan.mae", f.angle[0].mae);
      figs.Add(k + ".pan.within10", f.angle[0].w10);
      figs.Add(k + ".pan.within20", f.angle[0].w20);
      figs.Add(k + ".tilt.mae", f.angle[1].mae);
      figs.Add(k + ".tilt.within10", f.angle[1].w10);
      figs.Add(k + ".roll.mae", f.angle[2].mae);
      figs.Add(k + ".patterns", static_cast<double>(f.patterns));
      figs.Add(k + ".pan_float.mae", f.pan_float.mae);
      figs.Add(k + ".int8_vs_float", f.int8_vs_float);
      if (f.folds > 1) {
        figs.Add(k + ".pan.fold_min", f.pan_min);
        figs.Add(k + ".pan.fold_max", f.pan_max);
      }
    }
    const ExpFigures gd = FiguresOf(by_exp[std::string(ts.collection) + "/" + ts.kind + "/gray+depth"]);
    if (gd.empty_folds > 0) {
      line("");
      line(std::to_string(gd.empty_folds) + " of the " + std::to_string(gd.folds) +
           " folds had no test pattern (the engine never found the test person's head on the true head in those "
           "frames); the figures average the others.");
      figs.Add(std::string(ts.collection) + "." + ts.kind + ".empty_folds", gd.empty_folds);
    }
    if (gd.folds > 1) {
      line("");
      line("Per person (gray+depth): pan " + F1(gd.pan_min) + " to " + F1(gd.pan_max) + " degrees over the " +
           std::to_string(gd.folds) + " folds" +
           (std::string(ts.kind) == "unknown" && std::string(ts.collection) == "portrait"
                ? " (the thesis saw 5 to 10.5)."
                : "."));
    }
    line("");
  }

  // Int8 against float.
  line("## The int8 networks against their float twins");
  line("");
  line("| experiment (gray+depth) | pan, float | pan, int8 | mean \\|int8 - float\\| |");
  line("|---|---|---|---|");
  for (const TableSpec& ts : tables) {
    const ExpFigures f = FiguresOf(by_exp[std::string(ts.collection) + "/" + ts.kind + "/gray+depth"]);
    line("| " + std::string(ts.collection) + ", " + ts.kind + " | " + F2(f.pan_float.mae) + " | " + F2(f.angle[0].mae) +
         " | " + F2(f.int8_vs_float) + " |");
  }
  line("");

  line("## Stereo cost and image size (robot, unknown users, gray+depth)");
  line("");
  line("The same persons and folds as the robot unknown-user experiment, extracted and run with census stereo "
       "(`--cost census`) instead of SAD, and rendered at 320x240 instead of 640x480 (the thesis' real-time system ran "
       "at 320x240). Test patterns as above; the whole pipeline's figures are in the next section.");
  line("");
  line("| input | pan | <= 10 | <= 20 | tilt | roll | test patterns |");
  line("|---|---|---|---|---|---|---|");
  for (const auto& [key, label] : {std::pair{"robot/unknown", "SAD, 640x480"}, std::pair{"robot/census", "census, 640x480"},
                                   std::pair{"robot320/unknown", "SAD, 320x240"}}) {
    const ExpFigures f = FiguresOf(by_exp[std::string(key) + "/gray+depth"]);
    line("| " + std::string(label) + " | **" + F1(f.angle[0].mae) + "** | " + F1(f.angle[0].w10) + " % | " +
         F1(f.angle[0].w20) + " % | " + F1(f.angle[1].mae) + " | " + F1(f.angle[2].mae) + " | " +
         std::to_string(f.patterns) + " |");
    std::string k = key;
    std::replace(k.begin(), k.end(), '/', '.');
    if (k != "robot.unknown") {
      figs.Add(k + ".gray+depth.pan.mae", f.angle[0].mae);
      figs.Add(k + ".gray+depth.tilt.mae", f.angle[1].mae);
      figs.Add(k + ".gray+depth.patterns", static_cast<double>(f.patterns));
    }
  }
  line("");

  // Charts.
  const std::string figdir = p.out + "/figures";
  auto pan_err_by = [&](const std::string& key, int angle) {
    std::vector<std::pair<double, double>> v;
    for (const auto& fold : by_exp[key]) {
      for (const Prediction& q : fold) v.push_back({q.truth[angle], q.q[0] - q.truth[0]});
    }
    return v;
  };
  bool charts_ok = true;
  {
    // The five experiments at a glance: gray+depth pan error, ours against the thesis'.
    Chart c;
    c.title = "Mean |pan error| per experiment, gray+depth: this engine against the thesis";
    c.x_label = "experiment";
    c.y_label = "mean |pan error| (degrees)";
    PlotSeries ours{"hpe eval (int8)", {}, {}, PlotSeries::Style::kBars},
        thesis{"thesis", {}, {}, PlotSeries::Style::kBars};
    const char* const short_names[] = {"portrait known", "portrait unknown", "portrait lighting", "robot known",
                                       "robot unknown"};
    for (size_t i = 0; i < std::size(tables); ++i) {
      c.categories.push_back(short_names[i]);
      ours.y.push_back(FiguresOf(by_exp[std::string(tables[i].collection) + "/" + tables[i].kind + "/gray+depth"]).angle[0].mae);
      thesis.y.push_back(Thesis(tables[i].collection, tables[i].kind, "gray+depth")->pan);
    }
    c.series = {ours, thesis};
    charts_ok = charts_ok && WriteChart(c, figdir, "pan_error_against_the_thesis", &err);
    line("## At a glance");
    line("");
    line("![pan error against the thesis](figures/pan_error_against_the_thesis.png)");
    line("");
  }
  // Mean |pan error| per range of the true pan (angle 0) or tilt (1), one bar per experiment.
  auto binned_chart = [&](const std::string& name, const std::string& title, const std::string& x_label, int angle,
                          double lo, double step, int bins, std::vector<std::string> keys, const std::string& fig) {
    Chart c;
    c.title = title;
    c.x_label = x_label;
    c.y_label = "mean |pan error| (degrees)";
    c.categories = BinNames(lo, step, bins);
    for (const std::string& k : keys) {
      PlotSeries s{k, {}, BinnedMae(pan_err_by(k + "/gray+depth", angle), lo, step, bins), PlotSeries::Style::kBars};
      for (size_t b = 0; b < s.y.size(); ++b) figs.Add(fig + "." + k + "." + c.categories[b], s.y[b]);
      c.series.push_back(s);
    }
    charts_ok = charts_ok && WriteChart(c, figdir, name, &err);
  };
  binned_chart("pan_error_by_pan_range", "Pan error by pan range (gray+depth; thesis figures 3.7, 3.14)",
               "true pan (degrees)", 0, -90, 20, 9, {"portrait/known", "portrait/unknown", "robot/known", "robot/unknown"},
               "by_pan_range");
  binned_chart("pan_error_by_tilt_range", "Pan error by tilt range, unknown users (gray+depth; thesis figure 3.9)",
               "true tilt (degrees)", 1, -60, 20, 6, {"portrait/unknown", "robot/unknown"}, "by_tilt_range");
  {
    // Thesis figure 3.8: the signed pan error of one unknown person.
    const std::vector<Prediction>& preds = fold_preds["portrait_unknown_gd_p0"];
    Chart c;
    c.title = "Pan error histogram, unknown person " + std::to_string(cols[0].first_person) +
              " (portrait, gray+depth; thesis figure 3.8)";
    c.x_label = "pan estimate - truth (degrees; the end bins hold everything beyond)";
    c.y_label = "share of the frames (%)";
    c.categories = BinNames(-45, 10, 9);
    PlotSeries s;
    s.name = "person " + std::to_string(cols[0].first_person);
    s.style = PlotSeries::Style::kBars;
    s.y.assign(9, 0);
    double mean = 0;
    for (const Prediction& q : preds) {
      const double e = q.q[0] - q.truth[0];
      mean += e;
      const int b = std::clamp(static_cast<int>(std::floor((e + 45) / 10)), 0, 8);
      s.y[static_cast<size_t>(b)] += 100.0 / static_cast<double>(std::max<size_t>(1, preds.size()));
    }
    mean /= static_cast<double>(std::max<size_t>(1, preds.size()));
    figs.Add("histogram.portrait_p0.mean_signed_pan_error", mean);
    c.series.push_back(s);
    charts_ok = charts_ok && WriteChart(c, figdir, "pan_error_histogram", &err);
    line("## Error analysis");
    line("");
    line("![pan error by pan range](figures/pan_error_by_pan_range.png)");
    line("");
    line("![pan error by tilt range](figures/pan_error_by_tilt_range.png)");
    line("");
    line("![pan error histogram](figures/pan_error_histogram.png)");
    line("");
    line("The unknown person's mean signed pan error is " + F1(mean) +
         " degrees: a displacement of the kind the thesis describes under figure 3.8 shows as a histogram off "
         "centre.");
    line("");
  }

  // The whole pipeline: Kalman, distance, head size, looking at the robot, time.
  line("## The whole pipeline on the unknown persons (hpe run, gray+depth unknown-user models)");
  line("");
  line("Each fold's model runs `hpe run` over its test person's dataset: head finding, pattern, int8 networks, "
       "Kalman filter and the looking-at-robot decision, as on the robot. Frames with a pose on the true head:");
  line("");
  line("| collection | frames with a person | with a pose | pan raw | pan filtered | tilt raw | tilt filtered | "
       "roll raw | thesis pan raw -> filtered |");
  line("|---|---|---|---|---|---|---|---|---|");
  std::vector<std::pair<double, double>> by_dist_raw, by_dist_filt, by_size;
  auto pipeline_name = [](const std::string& col) -> std::string {
    if (col == "scan") return "the real head scan (robot, never trained on)";
    if (col == "robot-census") return "robot, census stereo";
    if (col == "robot320") return "robot, 320x240";
    return col;
  };
  for (const char* col : {"portrait", "robot", "robot-census", "robot320", "scan"}) {
    std::vector<Score> raw[3], filt[3];
    int64_t persons = 0, poses = 0;
    bool any = false;
    for (const PipelineRun& r : runs) {
      if (r.collection != col) continue;
      any = true;
      std::vector<double> er[3], ef[3];
      for (const RunFrame& k : run_frames[r.name]) {
        if (!k.person) continue;
        ++persons;
        if (!k.pose || !k.on_head) continue;
        ++poses;
        for (int a = 0; a < 3; ++a) {
          if (!std::isfinite(k.truth[a]) || !std::isfinite(k.raw[a])) continue;
          er[a].push_back(k.raw[a] - k.truth[a]);
          if (std::isfinite(k.filt[a])) ef[a].push_back(k.filt[a] - k.truth[a]);
        }
        if (std::string(col) == "robot") {
          by_dist_raw.push_back({k.z_mm, k.raw[0] - k.truth[0]});
          by_dist_filt.push_back({k.z_mm, k.filt[0] - k.truth[0]});
          by_size.push_back({k.head_w_px, k.raw[0] - k.truth[0]});
        }
      }
      for (int a = 0; a < 3; ++a) {
        raw[a].push_back(ScoreOf(er[a]));
        filt[a].push_back(ScoreOf(ef[a]));
      }
    }
    if (!any) continue;
    Score r0 = MeanOf(raw[0]), f0 = MeanOf(filt[0]), r1 = MeanOf(raw[1]), f1 = MeanOf(filt[1]), r2 = MeanOf(raw[2]);
    const std::string name = pipeline_name(col);
    line("| " + name + " | " + std::to_string(persons) + " | " + std::to_string(poses) + " | " + F1(r0.mae) + " | " +
         F1(f0.mae) + " | " + F1(r1.mae) + " | " + F1(f1.mae) + " | " + F1(r2.mae) + " | " +
         (std::string(col) == "robot" ? "9.7 -> 9.1" : "") + " |");
    const std::string k = std::string("pipeline.") + col;
    figs.Add(k + ".frames_with_person", static_cast<double>(persons));
    figs.Add(k + ".poses", static_cast<double>(poses));
    figs.Add(k + ".pan_raw.mae", r0.mae);
    figs.Add(k + ".pan_filtered.mae", f0.mae);
    figs.Add(k + ".tilt_raw.mae", r1.mae);
    figs.Add(k + ".tilt_filtered.mae", f1.mae);
    figs.Add(k + ".roll_raw.mae", r2.mae);
  }
  line("");
  {
    // Thesis figure 3.16: raw and filtered pan against the truth.
    const auto it = run_frames.find("run robot_unknown_gd_p0");
    if (it != run_frames.end()) {
      Chart c;
      c.title = "Pan of robot person " + std::to_string(cols[1].first_person) +
                " (unknown user), daylight: network and Kalman filter (thesis figures 3.15, 3.16)";
      c.x_label = "time (s)";
      c.y_label = "pan (degrees)";
      c.y_from_zero = false;
      c.width = 900;
      PlotSeries truth{"truth", {}, {}, PlotSeries::Style::kLine}, raw{"network (raw)", {}, {}, PlotSeries::Style::kPoints},
          filt{"Kalman-filtered", {}, {}, PlotSeries::Style::kLine};
      const std::vector<RunFrame>& v = it->second;
      const size_t n = std::min<size_t>(v.size(), static_cast<size_t>(p.frames));
      for (size_t i = 0; i < n; ++i) {
        truth.x.push_back(v[i].t_s);
        truth.y.push_back(v[i].truth[0]);
        raw.x.push_back(v[i].t_s);
        raw.y.push_back(v[i].pose ? v[i].raw[0] : kNaN);
        filt.x.push_back(v[i].t_s);
        filt.y.push_back(v[i].filtered ? v[i].filt[0] : kNaN);
      }
      c.series = {truth, raw, filt};
      charts_ok = charts_ok && WriteChart(c, figdir, "kalman_pan", &err);
      line("![raw and filtered pan](figures/kalman_pan.png)");
      line("");
    }
  }
  {
    Chart c;
    c.title = "Pan error against distance, robot unknown users (whole pipeline)";
    c.x_label = "true distance of the head (m)";
    c.y_label = "mean |pan error| (degrees)";
    c.categories = BinNames(1000, 500, 5, 0.001);
    PlotSeries a{"raw", {}, BinnedMae(by_dist_raw, 1000, 500, 5), PlotSeries::Style::kBars};
    PlotSeries b{"filtered", {}, BinnedMae(by_dist_filt, 1000, 500, 5), PlotSeries::Style::kBars};
    for (size_t i = 0; i < a.y.size(); ++i) {
      figs.Add("by_distance.raw." + c.categories[i], a.y[i]);
      figs.Add("by_distance.filtered." + c.categories[i], b.y[i]);
    }
    c.series = {a, b};
    charts_ok = charts_ok && WriteChart(c, figdir, "pan_error_by_distance", &err);
    Chart s;
    s.title = "Pan error against the head's width in the image, robot unknown users";
    s.x_label = "head box width (pixels)";
    s.y_label = "mean |pan error| (degrees)";
    s.categories = BinNames(20, 10, 8);
    s.series = {{"raw", {}, BinnedMae(by_size, 20, 10, 8), PlotSeries::Style::kBars}};
    for (size_t i = 0; i < s.series[0].y.size(); ++i) figs.Add("by_head_width." + s.categories[i], s.series[0].y[i]);
    charts_ok = charts_ok && WriteChart(s, figdir, "pan_error_by_head_width", &err);
    line("![pan error by distance](figures/pan_error_by_distance.png)");
    line("");
    line("![pan error by head width](figures/pan_error_by_head_width.png)");
    line("");
  }
  {
    // Looking at the robot: the engine's flag against the truth's off-axis
    // angle (the same geometry, 15 degrees), on every frame with a person.
    line("Looking at the robot (`PoseResult.looking_at_robot`, default cone 15 degrees with hysteresis) against the "
         "truth (the true face direction within 15 degrees of the line from the head to the camera), every frame "
         "with a person:");
    line("");
    line("| collection | frames | truly looking | flagged | precision | recall |");
    line("|---|---|---|---|---|---|");
    for (const char* col : {"portrait", "robot"}) {
      int64_t n = 0, tp = 0, fp = 0, fn = 0, truly = 0, flagged = 0;
      for (const PipelineRun& r : runs) {
        if (r.collection != col) continue;
        for (const RunFrame& k : run_frames[r.name]) {
          if (!k.person) continue;
          ++n;
          const bool t = OffAxisDeg(k.truth[0], k.truth[1], k.x_mm, k.y_mm, k.z_mm) <= 15.0;
          truly += t;
          flagged += k.looking;
          tp += t && k.looking;
          fp += !t && k.looking;
          fn += t && !k.looking;
        }
      }
      const double prec = tp + fp > 0 ? 100.0 * static_cast<double>(tp) / static_cast<double>(tp + fp) : kNaN;
      const double rec = tp + fn > 0 ? 100.0 * static_cast<double>(tp) / static_cast<double>(tp + fn) : kNaN;
      line("| " + std::string(col) + " | " + std::to_string(n) + " | " + std::to_string(truly) + " | " +
           std::to_string(flagged) + " | " + F1(prec) + " % | " + F1(rec) + " % |");
      figs.Add(std::string("looking.") + col + ".precision", prec);
      figs.Add(std::string("looking.") + col + ".recall", rec);
    }
    line("");
  }
  {
    line("Time per frame on this machine (median over every frame of these runs, one core, ms; the detector runs "
         "only while searching, so its median is 0 where heads are tracked; not in figures.csv, it varies from run "
         "to run):");
    line("");
    line("| runs | stereo | detector | skin, blobs, head | pose | whole frame, median | mean |");
    line("|---|---|---|---|---|---|---|");
    for (const char* col : {"portrait", "robot", "robot-census", "robot320", "scan"}) {
      std::vector<double> ms[5];
      double total = 0;
      for (const PipelineRun& r : runs) {
        if (r.collection != col) continue;
        for (const RunFrame& k : run_frames[r.name]) {
          for (int s = 0; s < 5; ++s) ms[s].push_back(k.ms[s]);
          total += std::isfinite(k.ms[4]) ? k.ms[4] : 0;
        }
      }
      if (ms[4].empty()) continue;
      line("| " + pipeline_name(col) + " | " + F2(Median(ms[0])) + " | " + F2(Median(ms[1])) + " | " +
           F2(Median(ms[2])) + " | " + F2(Median(ms[3])) + " | " + F2(Median(ms[4])) + " | " +
           F2(total / static_cast<double>(ms[4].size())) + " |");
    }
    line("");
  }
  {
    // Training curves (pan) of the first unknown-user fold of each collection.
    for (const char* col : {"portrait", "robot"}) {
      const std::string name = std::string(col) + "_unknown_gd_p0";
      std::vector<std::map<std::string, std::string>> rows;
      std::string cerr;
      if (!ReadCsv(p.out + "/runs/" + name + "/curve.csv", &rows, &cerr)) continue;
      Chart c;
      c.title = std::string("Training curve, ") + col + " unknown users fold 0, pan (gray+depth)";
      c.x_label = "epoch";
      c.y_label = "mean |pan error| (degrees)";
      PlotSeries tr{"train", {}, {}, PlotSeries::Style::kLine}, cr{"cross-evaluation", {}, {}, PlotSeries::Style::kLine};
      for (const auto& r : rows) {
        if (Str(r, "angle") != "pan") continue;
        tr.x.push_back(Num(r, "epoch"));
        tr.y.push_back(Num(r, "train_mae_deg"));
        cr.x.push_back(Num(r, "epoch"));
        cr.y.push_back(Num(r, "cross_mae_deg"));
      }
      c.series = {tr, cr};
      charts_ok = charts_ok && WriteChart(c, figdir, std::string("training_curve_") + col, &err);
      line("![training curve " + std::string(col) + "](figures/training_curve_" + col + ".png)");
      line("");
    }
  }
  if (!charts_ok) {
    std::fprintf(stderr, "hpe eval: %s\n", err.c_str());
    return cli::kExitFailure;
  }
  line("## Steps");
  line("");
  char b[160];
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  std::snprintf(b, sizeof b,
                "This run: %.0f s wall with --jobs %lld (render %.0f s, pattern extraction %.0f s, training %.0f s, "
                "pipeline runs %.0f s; steps kept from an earlier run take no time).",
                wall, static_cast<long long>(p.jobs), stage_s["render"], stage_s["extract"], stage_s["train"],
                stage_s["run"]);
  line(b);
  line(std::to_string(renders.size()) + " datasets in `data/`, " + std::to_string(exps.size()) +
       " trainings in `runs/NAME/` (model.blob, predictions.csv, report.csv, curve.png, train.log), " +
       std::to_string(runs.size()) + " pipeline runs (`runs/NAME/run.csv`); every child's output in its log.");
  if (scan_dir.empty()) line("The real head scan was not rendered: no `--scan-mesh` and no ../shared/data.");
  const std::string report_path = p.out + "/report.md", figures_path = p.out + "/figures.csv";
  if (!cli::WriteFileAtomic(figures_path, figs.csv.data(), figs.csv.size(), &err) ||
      !cli::WriteFileAtomic(report_path, md.data(), md.size(), &err)) {
    std::fprintf(stderr, "hpe eval: %s\n", err.c_str());
    return cli::kExitFailure;
  }
  std::fprintf(stderr, "hpe eval: wrote %s, %s and %s/ (%.0f s)\n", report_path.c_str(), figures_path.c_str(),
               figdir.c_str(), wall);
  return cli::kExitOk;
}

}  // namespace hpe::tools
