// hpe train: patterns from the engine's own pipeline -> one float network per
// angle (Eigen) -> the int8 model blob, with the float and int8 errors side by
// side on the test set.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <iterator>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <thread>
#include <tuple>

#include "engine/pose/pattern.h"
#include "engine/pose/pose_model.h"
#include "tools/common/angle_errors.h"
#include "tools/common/cli.h"
#include "tools/common/dataset.h"
#include "tools/common/kalman_fit.h"
#include "tools/hpe/commands.h"
#include "tools/train/curve.h"
#include "tools/train/extract.h"
#include "tools/train/mlp_trainer.h"
#include "tools/train/model_export.h"
#include "tools/train/split.h"

namespace hpe::tools {
namespace {

using train::Angle;
using train::kNumAngles;

bool ParseVariant(const std::string& s, pose::PatternVariant* v) {
  for (pose::PatternVariant c : {pose::PatternVariant::kGrayDepth, pose::PatternVariant::kGray,
                                 pose::PatternVariant::kDepth}) {
    if (s == pose::PatternVariantName(c)) {
      *v = c;
      return true;
    }
  }
  return false;
}

bool ParseAngles(const std::string& s, std::vector<Angle>* out) {
  out->clear();
  std::stringstream in(s);
  std::string t;
  std::set<int> seen;
  while (std::getline(in, t, ',')) {
    Angle a;
    if (t == "pan") a = Angle::kPan;
    else if (t == "tilt") a = Angle::kTilt;
    else if (t == "roll") a = Angle::kRoll;
    else return false;
    if (!seen.insert(static_cast<int>(a)).second) return false;
    out->push_back(a);
  }
  std::sort(out->begin(), out->end());
  return !out->empty();
}

// "3,5" (those ids in every dataset) or "1:3" (dataset 1, person 3; datasets
// counted from 0 in command-line order).
bool ParsePersons(const std::string& s, std::vector<std::pair<int, int>>* out) {
  std::stringstream in(s);
  std::string t;
  while (std::getline(in, t, ',')) {
    int d = -1, p = -1;
    char* end = nullptr;
    const size_t colon = t.find(':');
    if (colon != std::string::npos) {
      const std::string head = t.substr(0, colon);  // alive while `end` points into it
      d = static_cast<int>(std::strtol(head.c_str(), &end, 10));
      if (*end != '\0' || colon == 0 || d < 0) return false;
      t = t.substr(colon + 1);
    }
    if (t.empty()) return false;
    p = static_cast<int>(std::strtol(t.c_str(), &end, 10));
    if (*end != '\0' || p < 0) return false;
    out->push_back({d, p});
  }
  return !out->empty();
}

std::string PatternKey(const pose::PatternParams& p, pose::PatternVariant v) {
  std::ostringstream k;
  k << pose::PatternVariantName(v) << " grid " << static_cast<int>(p.grid) << " cell " << static_cast<int>(p.cell_rule)
    << " box_trim " << p.box_trim_per_mille << " depth_trim " << p.depth_trim_per_mille << " span "
    << p.depth_span_mm << " min " << p.min_samples << " empty " << static_cast<int>(p.empty_depth) << "/"
    << static_cast<int>(p.empty_gray) << " fill_holes " << p.fill_holes << (p.fill_spans ? " fill_spans" : "")
    << (p.centred_window ? " centred_window" : "");
  return k.str();
}

struct Scores {
  double mae = 0, within10 = 0, within20 = 0;  // degrees, fractions
};
Scores Score(const std::vector<double>& pred, const std::vector<double>& truth) {
  std::vector<double> err(pred.size());
  for (size_t i = 0; i < pred.size(); ++i) err[i] = pred[i] - truth[i];
  const tools::AngleErrorSums a = tools::SumAngleErrors(err);
  const double n = std::max<double>(1.0, static_cast<double>(a.n));
  Scores s;
  s.mae = a.abs_sum / n;
  s.within10 = static_cast<double>(a.within10) / n;
  s.within20 = static_cast<double>(a.within20) / n;
  return s;
}

std::string Basename(const std::string& p) {
  std::string s = p;
  while (s.size() > 1 && s.back() == '/') s.pop_back();
  const size_t k = s.rfind('/');
  return k == std::string::npos ? s : s.substr(k + 1);
}

}  // namespace

int RunTrain(int argc, char** argv) {
  std::string dataset0, output, variant_s = "gray+depth", split_s = "unknown", angles_s = "pan,tilt,roll";
  std::string curve_path, method_s = "adam", cache_dir, cascade_path, report_path;
  std::vector<std::string> more;
  int64_t hidden = 70, seed = 1, epochs = 200, jobs = 1, batch = 32, patience = 25;
  double learning_rate = 0, weight_decay = 0, input_dropout = 0, hidden_dropout = 0, weight_average = 0;
  bool quiet = false, no_cache = false, depth_only = false, no_mirror = false, camera_frame = false,
       fill_spans = false, centred_window = false;
  // Pattern parameters (engine/pose/pattern.h); they travel in the model blob.
  std::string grid_s = "mm", cell_rule_s = "mean";
  int64_t box_trim = 0, depth_trim = 20, depth_span = 0, shift_augment = 0, stretch_augment = 0, balance_pan = 1;
  cli::Args args("hpe train", "DATASET... -o MODEL.blob [options]",
                 "Trains the head-pose networks (thesis 2.5) on patterns the engine itself extracts:\n"
                 "every frame of each DATASET (hpe synth's format) runs through the engine pipeline as\n"
                 "`hpe run --source DATASET` does; where its head is on the true head, the head's samples\n"
                 "become a pattern (engine/pose, 2x24x32 gray+depth or 24x32 gray / depth) labelled with the\n"
                 "frame's ground truth. One network per angle (inputs -> hidden sigmoid -> sigmoid output,\n"
                 "(angle + 90) / 180), early stopping on the cross-evaluation set; the int8 model blob carries\n"
                 "the networks, the Kalman noise fitted on the data and where the model came from. The float\n"
                 "and the int8 networks' errors on the test set are printed side by side. Same inputs and\n"
                 "seed give the same blob bytes.");
  args.Positional("DATASET", "dataset directory (hpe synth -o DIR); more may follow", &dataset0);
  args.Rest(&more);
  args.Option("--output", "MODEL.blob", "the int8 model blob (required)", &output);
  args.Alias("-o", "--output");
  args.Option("--variant", "V", "pattern: gray+depth (1536 inputs), gray or depth (768)", &variant_s);
  args.Option("--hidden", "N", "hidden units", &hidden, 1, 128);
  args.Option("--split", "S",
              "known (random 80/10/10 % of the frames), unknown (by person), or test persons ID[,ID...] "
              "(D:ID = person ID of the D-th dataset, from 0)",
              &split_s);
  args.Option("--seed", "N", "seed of the split, the initial weights and the mini-batch order", &seed, 0,
              INT64_MAX);
  args.Option("--angles", "LIST", "networks to train, from pan,tilt,roll", &angles_s);
  args.Option("--epochs", "N", "at most N epochs per network", &epochs, 1, 100000);
  args.Option("--patience", "N", "stop after N epochs without a better cross-evaluation error", &patience, 1,
              100000);
  args.Option("--method", "M", "adam (mini-batch) | rprop (iRprop-, full batch) | backprop (SGD + momentum)",
              &method_s);
  args.Option("--batch", "N", "mini-batch size for adam and backprop", &batch, 1, 100000);
  args.Option("--learning-rate", "X", "0 = the method's default (adam 0.001, backprop 0.05, rprop step 0.01)",
              &learning_rate, 0.0, 10.0);
  args.Option("--weight-decay", "X", "L2 weight decay on the weights (not the biases)", &weight_decay, 0.0, 1.0);
  args.Option("--input-dropout", "X", "adam, backprop: share of the inputs emptied at random in each step", &input_dropout,
              0.0, 0.9);
  args.Option("--hidden-dropout", "X", "adam, backprop: share of the hidden units silenced at random in each step",
              &hidden_dropout, 0.0, 0.9);
  double huber = 0;
  args.Option("--huber", "DEG",
              "Huber loss: quadratic within DEG degrees of the target, linear beyond (0 = squared error)", &huber, 0.0,
              90.0);
  args.Option("--weight-average", "D",
              "Polyak averaging: after every step the averaged weights move toward the weights by 1 - D; early "
              "stopping and the model use the averaged weights (0 = off; e.g. 0.9999)",
              &weight_average, 0.0, 0.999999);
  args.Option("--curve", "PNG", "training curve (train and cross-evaluation error per epoch); CSV beside it", &curve_path);
  std::string predictions_path;
  args.Option("--predictions", "CSV", "every test pattern: dataset, frame, person, truth, float and int8 angles",
              &predictions_path);
  args.Option("--report", "CSV", "per-angle test figures (float and int8) as CSV", &report_path);
  args.Option("--jobs", "N", "threads: datasets extracted in parallel, angles trained in parallel", &jobs, 1, 64);
  args.Option("--cache-dir", "DIR", "where the extracted patterns are cached [DATASET/.hpe-train-cache]", &cache_dir);
  args.Flag("--no-cache", "extract afresh and write no cache", &no_cache);
  args.Option("--cascade", "FILE", "face cascade as for hpe run [OpenCV's frontalface_default]", &cascade_path);
  args.Flag("--depth-only", "extract as hpe run --depth-only (no detector, no skin model)", &depth_only);
  bool silhouette_cut = false;
  args.Flag("--silhouette-cut",
            "heads found by colour are cut out by the depth silhouette (FaceTrackerParams::silhouette_cut); the "
            "model tells the pipeline to cut its heads so (as --depth-only's models do)",
            &silhouette_cut);
  train::ExtractOptions::Truth truth_heads = train::ExtractOptions::Truth::kNone;
  args.Choice("--truth-heads",
              "diagnostic, not for a shipped model: patterns from the datasets' ground truth: all (the true head mask "
              "at the true disparity, every frame with a person), mask (the true mask at the pipeline's disparity) or "
              "depth (the pipeline's samples at the true disparity), the last two on the frames where the pipeline's "
              "head is on the true head: how far the networks get with perfect head finding and stereo",
              &truth_heads, {{"all", train::ExtractOptions::Truth::kAll}, {"mask", train::ExtractOptions::Truth::kMask},
                       {"depth", train::ExtractOptions::Truth::kDepth}});
  stereo::CostKind cost = stereo::CostKind::kSad;
  args.Choice("--cost",
              "stereo matching cost of the extraction, as hpe run --cost; the model records it (hpe blob info: stereo) "
              "and hpe run then matches with it",
              &cost,
              {{"sad", stereo::CostKind::kSad}, {"census", stereo::CostKind::kCensus}});
  args.Flag("--no-mirror", "do not add the mirror images of the training patterns (pan, roll negated)", &no_mirror);
  bool mirror_test = false;
  args.Flag("--mirror-test",
            "diagnostic: also report the float networks' test error with each output averaged with the output on the "
            "mirrored pattern (pan and roll negated)",
            &mirror_test);
  args.Flag("--camera-frame",
            "train pan and tilt in the camera frame, not relative to the line of sight to the head (the default)",
            &camera_frame);
  std::string samples_s = "mask";
  args.Option("--samples", "S",
              "the head's pixels the patterns are built from: mask (the tracker's head mask) or band (also the pixels "
              "at the head's depth beside it: hair, the back of the head)",
              &samples_s);
  args.Flag("--fill-spans", "fill the empty cells between filled cells of a pattern row or column (pattern.h 3c)",
            &fill_spans);
  args.Flag("--centred-window",
            "the pattern box is the 240 x 320 mm window on the engine's head centre, not the samples' extent (grid mm)",
            &centred_window);
  args.Option("--grid", "G", "pattern grid: mm (camera-frame x, y) or px (rectified image u, v)", &grid_s);
  args.Option("--cell-rule", "R", "pattern cell value: mean or nearest (the sample nearest the cell centre)",
              &cell_rule_s);
  args.Option("--box-trim", "N", "per mille of the head samples left outside the pattern box at each end", &box_trim,
              0, 100);
  args.Option("--depth-trim", "N", "per mille of the filled cells outside the depth range at each end", &depth_trim, 0,
              200);
  args.Option("--depth-span", "MM",
              "depth scaled over a fixed MM from the head's nearest cells instead of its own range (0 = its own)",
              &depth_span, 0, 2000);
  args.Option("--shift-augment", "N",
              "add copies of the training patterns shifted by N cells left, right, up and down (0 = none)",
              &shift_augment, 0, 3);
  args.Option("--stretch-augment", "P",
              "add copies of the training patterns widened, narrowed, made taller and shorter by P % (0 = none)",
              &stretch_augment, 0, 25);
  args.Option("--balance-pan", "N",
              "repeat the training patterns of the rarer |pan| ranges (10-degree bins) up to N times each, toward "
              "as many as the fullest range (1 = off)",
              &balance_pan, 1, 4);
  std::string train_lighting_s, test_lighting_s;
  args.Option("--train-lighting", "L",
              "train and cross-evaluate on the frames under L only (daylight or lamp; thesis 3.2.3)", &train_lighting_s);
  args.Option("--test-lighting", "L", "test on the frames under L only (daylight or lamp)", &test_lighting_s);
  bool allow_empty_test = false;
  args.Flag("--allow-empty-test",
            "with --test-lighting: no test patterns under that light (the test person's head never found there) is "
            "not a failure; the model is written and the test figures are empty",
            &allow_empty_test);
  std::string motion_from_s;
  args.Option("--motion-from", "DIR[,DIR...]",
              "fit the Kalman process noise to the ground-truth motion of every person in these datasets instead of "
              "the training persons' (restless training sets: the filter should expect the motion it will see)",
              &motion_from_s);
  args.Flag("--quiet", "no progress bars", &quiet);
  if (auto rc = args.Parse(argc, argv)) return *rc;

  std::vector<std::string> dirs{dataset0};
  dirs.insert(dirs.end(), more.begin(), more.end());
  if (output.empty()) return args.UsageError("-o MODEL.blob is required");
  // -1: any lighting; else PatternLabel::lamp.
  auto parse_lighting = [](const std::string& s, int* lamp) {
    *lamp = s.empty() ? -1 : s == "daylight" ? 0 : s == "lamp" ? 1 : -2;
    return *lamp != -2;
  };
  int train_lamp = -1, test_lamp = -1;
  if (!parse_lighting(train_lighting_s, &train_lamp) || !parse_lighting(test_lighting_s, &test_lamp)) {
    return args.UsageError("--train-lighting and --test-lighting must be daylight or lamp");
  }
  // Every output is checked before the minutes of work, and written at the
  // end all together or not at all.
  cli::OutputSet outputs;
  std::string curve_csv_path;  // the curve's numbers beside its picture: F.png -> F.csv
  if (!curve_path.empty()) {
    curve_csv_path = curve_path;
    if (curve_csv_path.size() > 4 && curve_csv_path.substr(curve_csv_path.size() - 4) == ".png") {
      curve_csv_path.resize(curve_csv_path.size() - 4);
    }
    curve_csv_path += ".csv";
  }
  const std::pair<const char*, const std::string*> named[] = {{"-o", &output},
                                                              {"--curve", &curve_path},
                                                              {"--curve's CSV", &curve_csv_path},
                                                              {"--report", &report_path},
                                                              {"--predictions", &predictions_path}};
  for (size_t i = 0; i < std::size(named); ++i) {
    const std::string& path = *named[i].second;
    if (path.empty()) continue;
    std::string why;
    if (!cli::CheckOutputPath(path, &why)) {
      std::fprintf(stderr, "hpe train: %s\n", why.c_str());
      return cli::kExitFailure;
    }
    for (size_t j = 0; j < i; ++j) {
      if (!named[j].second->empty() && cli::SameOutputFile(*named[j].second, path)) {
        return args.UsageError(std::string(named[j].first) + " and " + named[i].first + " name the same file '" + path +
                               "'");
      }
    }
  }
  std::vector<dataset::Dataset> motion_sets;
  if (!motion_from_s.empty()) {
    std::vector<std::string> motion_dirs;
    std::stringstream list(motion_from_s + ",");
    for (std::string dir; std::getline(list, dir, ',');) motion_dirs.push_back(dir);
    for (const std::string& dir : motion_dirs) {
      if (dir.empty()) return args.UsageError("--motion-from: an empty directory name in '" + motion_from_s + "'");
    }
    for (const std::string& dir : motion_dirs) {
      dataset::Dataset ds;
      std::string why;
      if (!dataset::ReadDataset(dir, &ds, &why)) {
        std::fprintf(stderr, "hpe train: --motion-from: %s\n", why.c_str());
        return cli::kExitFailure;
      }
      const bool has_person = std::any_of(ds.frames.begin(), ds.frames.end(),
                                          [](const dataset::FrameRecord& f) { return f.person >= 0; });
      if (!has_person) {
        std::fprintf(stderr, "hpe train: --motion-from: %s has no frame with a person (no motion to fit)\n",
                     dir.c_str());
        return cli::kExitFailure;
      }
      motion_sets.push_back(std::move(ds));
    }
  }
  pose::PatternVariant variant;
  if (!ParseVariant(variant_s, &variant)) return args.UsageError("--variant must be gray+depth, gray or depth");
  std::vector<Angle> angles;
  if (!ParseAngles(angles_s, &angles)) return args.UsageError("--angles must list pan, tilt and/or roll, once each");
  train::TrainMethod method;
  if (!train::ParseTrainMethod(method_s, &method)) return args.UsageError("--method must be adam, rprop or backprop");
  train::SplitMode split_mode = train::SplitMode::kPersons;
  std::vector<std::pair<int, int>> test_persons;
  if (split_s == "known") split_mode = train::SplitMode::kKnown;
  else if (split_s == "unknown") split_mode = train::SplitMode::kUnknown;
  else if (!ParsePersons(split_s, &test_persons)) {
    return args.UsageError("--split must be known, unknown or a list of person ids (ID or D:ID, comma-separated)");
  }
  for (const auto& [d, p] : test_persons) {
    if (d >= static_cast<int>(dirs.size())) return args.UsageError("--split names dataset " + std::to_string(d) +
                                                                   " but only " + std::to_string(dirs.size()) +
                                                                   " are given");
  }

  // 1. Patterns, with the engine's own pipeline and pattern builder.
  pose::PatternParams pattern_params;
  if (grid_s == "mm") pattern_params.grid = pose::PatternGrid::kMillimetres;
  else if (grid_s == "px") pattern_params.grid = pose::PatternGrid::kPixels;
  else return args.UsageError("--grid must be mm or px");
  if (cell_rule_s == "mean") pattern_params.cell_rule = pose::CellRule::kMean;
  else if (cell_rule_s == "nearest") pattern_params.cell_rule = pose::CellRule::kNearestCentre;
  else return args.UsageError("--cell-rule must be mean or nearest");
  pattern_params.box_trim_per_mille = static_cast<int32_t>(box_trim);
  pattern_params.depth_trim_per_mille = static_cast<int32_t>(depth_trim);
  pattern_params.depth_span_mm = static_cast<int32_t>(depth_span);
  pattern_params.fill_spans = fill_spans;
  pattern_params.centred_window = centred_window;
  if (centred_window && pattern_params.grid != pose::PatternGrid::kMillimetres) {
    return args.UsageError("--centred-window needs --grid mm");
  }
  pose::PatternBuilder builder;
  if (builder.Init(pattern_params) != Status::kOk) {
    std::fprintf(stderr, "hpe train: pattern parameters refused\n");
    return cli::kExitFailure;
  }
  train::ExtractOptions xo;
  if (samples_s == "mask") xo.samples = pose::SampleRegion::kHeadMask;
  else if (samples_s == "band") xo.samples = pose::SampleRegion::kHeadBand;
  else return args.UsageError("--samples must be mask or band");
  // The cache holds the gray+depth pattern; the gray and depth variants are
  // its halves (pattern.h's layout), so one extraction serves all three.
  xo.inputs = pose::PatternInputs(pose::PatternVariant::kGrayDepth);
  xo.pattern_key = PatternKey(pattern_params, pose::PatternVariant::kGrayDepth);
  xo.cascade_path = cascade_path;
  xo.depth_only = depth_only;
  xo.silhouette_cut = silhouette_cut;
  xo.truth = truth_heads;
  xo.cost = cost;
  xo.cache_dir = cache_dir;
  xo.use_cache = !no_cache;
  const train::PatternFn pattern = [&builder](std::span<const HeadSample> head, const pose::PointMm& centre,
                                             std::span<uint8_t> out) {
    return builder.Build(head, pose::PatternVariant::kGrayDepth, out, nullptr, &centre) == Status::kOk;
  };
  std::vector<train::DatasetPatterns> per_dataset;
  std::string err;
  if (!train::ExtractDatasets(dirs, xo, pattern, static_cast<int>(jobs), quiet, &per_dataset, &err)) {
    std::fprintf(stderr, "hpe train: %s\n", err.c_str());
    return cli::kExitFailure;
  }
  train::PatternSet full;
  full.inputs = xo.inputs;
  train::ExtractStats total;
  for (size_t d = 0; d < per_dataset.size(); ++d) {
    const train::DatasetPatterns& dp = per_dataset[d];
    std::fprintf(stderr, "hpe train: %s: %s%s\n", dirs[d].c_str(), dp.stats.Describe().c_str(),
                 dp.from_cache ? " (from the cache)" : "");
    if (!full.Append(dp.set, static_cast<int32_t>(d), &err)) {
      std::fprintf(stderr, "hpe train: %s\n", err.c_str());
      return cli::kExitFailure;
    }
    total.Add(dp.stats);
  }
  // pattern.h's layout: [768 depth][768 gray]; gray-only and depth-only are the halves.
  train::PatternSet all = variant == pose::PatternVariant::kGrayDepth ? std::move(full)
                          : variant == pose::PatternVariant::kGray
                              ? train::SliceInputs(full, pose::kPatternCells, pose::kPatternCells)
                              : train::SliceInputs(full, 0, pose::kPatternCells);
  full = train::PatternSet();
  // A head beside the optical axis shows the camera the side of its face:
  // the networks learn the angles relative to the line of sight, and the
  // engine subtracts the head's direction (engine/pose/pose_model.h).
  if (!camera_frame) train::ToLineOfSight(&all);
  const std::vector<std::string> person_names = train::AssignPersonKeys(dirs, &all);
  std::fprintf(stderr, "hpe train: %zu patterns (%s) of %zu persons; poses for %.1f %% of the %lld frames with a person\n",
               all.size(), variant_s.c_str(), person_names.size(),
               total.with_person > 0 ? 100.0 * static_cast<double>(total.patterns) / static_cast<double>(total.with_person) : 0.0,
               static_cast<long long>(total.with_person));

  // 2. Split.
  std::vector<int32_t> test_keys;
  for (const auto& [d, p] : test_persons) {
    bool found = false;
    for (const train::PatternLabel& l : all.labels) {
      if (l.person == p && (d < 0 || l.dataset == d)) {
        if (std::find(test_keys.begin(), test_keys.end(), l.person_key) == test_keys.end()) test_keys.push_back(l.person_key);
        found = true;
      }
    }
    if (!found) {
      std::fprintf(stderr, "hpe train: no patterns of test person %s%d\n",
                   d >= 0 ? (std::to_string(d) + ":").c_str() : "", p);
      return cli::kExitFailure;
    }
  }
  train::Split split;
  if (!train::MakeSplit(all.labels, split_mode, test_keys, static_cast<uint64_t>(seed), &split, &err)) {
    std::fprintf(stderr, "hpe train: %s\n", err.c_str());
    return cli::kExitFailure;
  }
  // Lighting: the thesis' "changed lighting conditions" trains under one
  // light and tests under the other (the persons' split is kept).
  for (auto [set, lamp, what] : {std::tuple{&split.train, train_lamp, "training"},
                                 std::tuple{&split.cross, train_lamp, "cross-evaluation"},
                                 std::tuple{&split.test, test_lamp, "test"}}) {
    if (lamp < 0) continue;
    std::erase_if(*set, [&, lamp = lamp](size_t i) { return all.labels[i].lamp != lamp; });
    if (set->empty()) {
      std::fprintf(stderr, "hpe train: no %s patterns under the %s\n", what, lamp ? "lamp" : "daylight");
      if (set == &split.test && allow_empty_test) continue;
      return cli::kExitFailure;
    }
  }
  if (train_lamp >= 0 || test_lamp >= 0) {
    split.note += std::string("; training under ") + (train_lamp < 0 ? "any light" : train_lamp ? "the lamp" : "daylight") +
                  ", test under " + (test_lamp < 0 ? "any light" : test_lamp ? "the lamp" : "daylight");
  }
  std::fprintf(stderr, "hpe train: split %s: %zu train, %zu cross-evaluation, %zu test patterns\n", split.note.c_str(),
               split.train.size(), split.cross.size(), split.test.size());
  for (size_t k = 0; k < person_names.size() && split_mode != train::SplitMode::kKnown; ++k) {
    const bool te = std::count(split.test_persons.begin(), split.test_persons.end(), static_cast<int32_t>(k)) > 0;
    const bool cr = std::count(split.cross_persons.begin(), split.cross_persons.end(), static_cast<int32_t>(k)) > 0;
    std::fprintf(stderr, "hpe train:   person %zu = %s: %s\n", k, person_names[k].c_str(),
                 te ? "test" : cr ? "cross-evaluation" : "train");
  }

  // 3. One network per angle, on up to --jobs threads.
  train::FixEigenBlocking();
  // Training patterns, and with --mirror (default) their mirror images as
  // well: columns reversed, pan and roll negated, tilt kept.
  train::PatternSet train_set;
  train_set.inputs = all.inputs;
  for (size_t i : split.train) train_set.Add(all.pattern(i), all.labels[i]);
  if (!no_mirror) train::AddMirrored(&train_set);
  if (balance_pan > 1) train::AddPanBalanced(&train_set, static_cast<int>(balance_pan));
  const size_t unshifted = train_set.size();
  if (shift_augment > 0) train::AddShifted(&train_set, static_cast<int>(shift_augment));
  if (stretch_augment > 0) train::AddStretched(&train_set, static_cast<int>(stretch_augment), unshifted);
  std::vector<size_t> train_rows(train_set.size());
  for (size_t i = 0; i < train_rows.size(); ++i) train_rows[i] = i;
  const Eigen::MatrixXf train_x = train::PatternMatrix(train_set.bytes.data(), train_set.inputs, train_rows);
  auto train_degrees = [&](Angle a) {
    std::vector<double> v;
    for (const train::PatternLabel& l : train_set.labels) v.push_back(l.angle_deg[static_cast<int>(a)]);
    return v;
  };
  const Eigen::MatrixXf cross_x = train::PatternMatrix(all.bytes.data(), all.inputs, split.cross);
  const Eigen::MatrixXf test_x = train::PatternMatrix(all.bytes.data(), all.inputs, split.test);
  auto degrees = [&](const std::vector<size_t>& idx, Angle a) {
    std::vector<double> v;
    v.reserve(idx.size());
    for (size_t i : idx) v.push_back(all.labels[i].angle_deg[static_cast<int>(a)]);
    return v;
  };
  train::TrainOptions to;
  to.hidden = static_cast<int>(hidden);
  to.max_epochs = static_cast<int>(epochs);
  to.patience = static_cast<int>(patience);
  to.method = method;
  to.batch = static_cast<int>(batch);
  to.learning_rate = learning_rate;
  to.weight_decay = weight_decay;
  to.input_dropout = input_dropout;
  to.hidden_dropout = hidden_dropout;
  to.weight_average = weight_average;
  to.huber_deg = huber;
  std::vector<train::TrainResult> results(angles.size());
  std::vector<train::EpochError> latest(angles.size());
  std::vector<int> best_epoch(angles.size(), 0);
  std::mutex mu;
  // One bar over every angle's epochs, with each network's current errors.
  std::optional<cli::Progress> progress;
  if (!quiet) progress.emplace("hpe train", static_cast<int64_t>(epochs) * static_cast<int64_t>(angles.size()));
  auto draw = [&] {
    if (!progress) return;
    std::string detail;
    int64_t done = 0;
    char b[160];
    for (size_t k = 0; k < angles.size(); ++k) {
      std::snprintf(b, sizeof b, " | %s %d train %.2f cross %.2f deg", train::AngleName(angles[k]), latest[k].epoch,
                    latest[k].train_mae_deg, latest[k].cross_mae_deg);
      detail += b;
      done += latest[k].epoch;
    }
    progress->Update(done, detail);
  };
  std::atomic<size_t> next{0};
  auto worker = [&] {
    for (size_t k = next++; k < angles.size(); k = next++) {
      train::TrainOptions o = to;
      // Each angle its own stream of initial weights and batches.
      o.seed = static_cast<uint64_t>(seed) * 3 + static_cast<uint64_t>(angles[k]) + 1;
      results[k] = train::TrainMlp(train_x, train_degrees(angles[k]), cross_x, degrees(split.cross, angles[k]), o,
                                   [&, k](const train::EpochError& e) {
                                     std::lock_guard<std::mutex> g(mu);
                                     latest[k] = e;
                                     draw();
                                   });
    }
  };
  {
    const int n = std::max(1, std::min<int>(static_cast<int>(jobs), static_cast<int>(angles.size())));
    std::vector<std::thread> threads;
    for (int t = 1; t < n; ++t) threads.emplace_back(worker);
    worker();
    for (std::thread& t : threads) t.join();
    if (progress) progress->Finish();
  }
  std::vector<train::CurveSeries> curves;
  for (size_t k = 0; k < angles.size(); ++k) {
    const train::TrainResult& r = results[k];
    std::fprintf(stderr, "hpe train: %s: %s, %d hidden, kept epoch %d of %zu: cross-evaluation %.2f deg\n",
                 train::AngleName(angles[k]), train::TrainMethodName(method), to.hidden, r.best_epoch,
                 r.curve.size() - 1, r.best_cross_mae_deg);
    curves.push_back(train::CurveSeries{train::AngleName(angles[k]), r.curve, r.best_epoch});
  }
  if (!curve_path.empty()) {
    // A long list of test persons would run off the picture's title.
    const std::string split_title =
        split_s.size() <= 32 ? split_s : std::to_string(test_persons.size()) + " named test persons";
    const std::vector<uint8_t> png = train::CurvePng(
        curves, "hpe train " + variant_s + ", " + train::TrainMethodName(method) + ", " + std::to_string(hidden) +
                    " hidden, split " + split_title + ": mean |error| per epoch");
    const std::string csv = train::CurveCsv(curves);
    if (png.empty() || !outputs.Add(curve_path, png, &err) ||
        !outputs.Add(curve_csv_path, std::vector<uint8_t>(csv.begin(), csv.end()), &err)) {
      std::fprintf(stderr, "hpe train: cannot write the training curve: %s\n", err.empty() ? "cairo failed" : err.c_str());
      return cli::kExitFailure;
    }
  }

  // 4. Export: int8 blob with the Kalman noise and the provenance.
  train::ExportInput ex;
  ex.variant = variant;
  ex.pattern_params = pattern_params;
  ex.line_of_sight = !camera_frame;
  ex.samples = xo.samples;
  ex.silhouette_cut = silhouette_cut || depth_only;  // every training head was the silhouette's
  ex.census_stereo = cost == stereo::CostKind::kCensus;
  for (size_t k = 0; k < angles.size(); ++k) {
    ex.nets[static_cast<int>(angles[k])] = results[k].net;
    ex.has[static_cast<int>(angles[k])] = true;
    // Measurement noise: the float network's residuals on the cross-evaluation set.
    const std::vector<double> pred = train::PredictDegrees(results[k].net, cross_x);
    const std::vector<double> truth = degrees(split.cross, angles[k]);
    for (size_t i = 0; i < pred.size(); ++i) ex.residuals[static_cast<int>(angles[k])].push_back(pred[i] - truth[i]);
  }
  // Process noise: the ground-truth motion of the training persons'
  // sequences (every frame of theirs, with or without a pattern), or of
  // every person in the --motion-from datasets (read before the extraction).
  const tools::AngleAxis axes[kNumAngles] = {tools::AngleAxis::kPan, tools::AngleAxis::kTilt, tools::AngleAxis::kRoll};
  for (const dataset::Dataset& ds : motion_sets) {
    for (int a = 0; a < kNumAngles; ++a) {
      std::vector<std::vector<tools::TimedAngle>> seqs = tools::TruthSequences(ds.frames, axes[a]);
      ex.motion[a].insert(ex.motion[a].end(), seqs.begin(), seqs.end());
    }
  }
  if (motion_sets.empty()) {
    std::set<std::pair<int32_t, int64_t>> train_persons;  // (dataset, person id) of the training patterns
    for (size_t i : split.train) train_persons.insert({all.labels[i].dataset, all.labels[i].person});
    std::set<int32_t> train_datasets;
    for (const auto& dp : train_persons) train_datasets.insert(dp.first);
    for (int32_t d : train_datasets) {
      dataset::Dataset ds;
      if (!dataset::ReadDataset(dirs[static_cast<size_t>(d)], &ds, &err)) {
        std::fprintf(stderr, "hpe train: %s\n", err.c_str());
        return cli::kExitFailure;
      }
      // Frames of other persons break the sequences.
      for (dataset::FrameRecord& f : ds.frames) {
        if (!train_persons.count({d, f.person})) f.person = -1;
      }
      for (int a = 0; a < kNumAngles; ++a) {
        std::vector<std::vector<tools::TimedAngle>> seqs = tools::TruthSequences(ds.frames, axes[a]);
        ex.motion[a].insert(ex.motion[a].end(), seqs.begin(), seqs.end());
      }
    }
  }
  ex.mean_pattern.assign(static_cast<size_t>(all.inputs), 0.0);
  for (size_t i : split.train) {
    const uint8_t* p = all.pattern(i);
    for (int k = 0; k < all.inputs; ++k) ex.mean_pattern[static_cast<size_t>(k)] += p[k];
  }
  for (double& m : ex.mean_pattern) m /= static_cast<double>(std::max<size_t>(1, split.train.size()));
  std::string cmdline = "hpe";
  for (int i = 0; i < argc; ++i) cmdline += std::string(" ") + argv[i];
  std::string described;
  for (size_t d = 0; d < dirs.size(); ++d) {
    described += (d ? "; " : "") + Basename(dirs[d]) + ": " + std::to_string(per_dataset[d].stats.frames) + " frames, " +
                 std::to_string(per_dataset[d].stats.patterns) + " patterns";
  }
  const char* sde = std::getenv("SOURCE_DATE_EPOCH");
  std::string date = "date not recorded (SOURCE_DATE_EPOCH unset)";
  if (sde != nullptr && *sde != '\0') {
    const time_t t = static_cast<time_t>(std::strtoll(sde, nullptr, 10));
    char b[64];
    std::tm tm{};
    gmtime_r(&t, &tm);
    std::strftime(b, sizeof b, "%Y-%m-%d %H:%M:%S UTC", &tm);
    date = b;
  }
  // The blob holds at most pose::kMaxProvenanceBytes: a longer text is cut
  // before the date (at a UTF-8 character's start), with a mark.
  std::string body = cmdline + "\ndatasets: " + described + "\nsplit: " + split.note;
  const std::string tail = "\ndate: " + date;
  const std::string cut_mark = " [cut to the model blob's " + std::to_string(pose::kMaxProvenanceBytes) + " bytes]";
  if (body.size() + tail.size() > static_cast<size_t>(pose::kMaxProvenanceBytes)) {
    body.resize(static_cast<size_t>(pose::kMaxProvenanceBytes) - tail.size() - cut_mark.size());
    while (!body.empty() && (static_cast<uint8_t>(body.back()) & 0xC0) == 0x80) body.pop_back();
    if (!body.empty() && static_cast<uint8_t>(body.back()) >= 0xC0) body.pop_back();
    body += cut_mark;
    std::fprintf(stderr, "hpe train: the provenance is cut to the model blob's %d bytes\n", pose::kMaxProvenanceBytes);
  }
  ex.provenance = body + tail;
  train::ExportOutput eo;
  if (!train::ExportModel(ex, &eo, &err)) {
    std::fprintf(stderr, "hpe train: export failed: %s\n", err.c_str());
    return cli::kExitFailure;
  }

  // 5. Test set: float against int8 (the engine's own inference on the blob).
  std::vector<std::vector<double>> int8_deg;
  std::vector<const uint8_t*> test_patterns;
  for (size_t i : split.test) test_patterns.push_back(all.pattern(i));
  if (!train::RunInt8(eo.blob, test_patterns, &int8_deg, &err)) {
    std::fprintf(stderr, "hpe train: the engine refused the exported model: %s\n", err.c_str());
    return cli::kExitFailure;
  }
  std::string report = "angle,test_frames,float_mae_deg,float_within10,float_within20,int8_mae_deg,int8_within10,"
                       "int8_within20,int8_vs_float_mean_abs_deg,r_deg2,q_deg2_s3\n";
  std::printf("%-5s %6s | %-26s | %-26s | %s\n", "angle", "test", "float: mean |err|  <=10  <=20",
              "int8:  mean |err|  <=10  <=20", "|int8 - float|");
  bool int8_ok = true;
  std::vector<std::vector<double>> float_deg(angles.size());
  for (size_t k = 0; k < angles.size(); ++k) {
    const int a = static_cast<int>(angles[k]);
    const std::vector<double> truth = degrees(split.test, angles[k]);
    const std::vector<double> fl = train::PredictDegrees(results[k].net, test_x);
    float_deg[k] = fl;
    const std::vector<double>& q = int8_deg[static_cast<size_t>(a)];
    const Scores sf = Score(fl, truth), sq = Score(q, truth);
    double diff = 0;
    for (size_t i = 0; i < fl.size(); ++i) diff += std::fabs(fl[i] - q[i]);
    diff /= std::max<double>(1.0, static_cast<double>(fl.size()));
    int8_ok = int8_ok && diff <= 0.3;
    std::printf("%-5s %6zu |    %6.2f deg   %5.1f%% %5.1f%% |    %6.2f deg   %5.1f%% %5.1f%% | %.3f deg\n",
                train::AngleName(angles[k]), truth.size(), sf.mae, 100 * sf.within10, 100 * sf.within20, sq.mae,
                100 * sq.within10, 100 * sq.within20, diff);
    char line[256];
    std::snprintf(line, sizeof line, "%s,%zu,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n", train::AngleName(angles[k]),
                  truth.size(), sf.mae, sf.within10, sf.within20, sq.mae, sq.within10, sq.within20, diff, eo.r_deg2[a],
                  eo.q_deg2_s3[a]);
    report += line;
    if (mirror_test) {
      // On the test and the cross-evaluation persons (the latter to choose by).
      for (const std::vector<size_t>* idx : {&split.test, &split.cross}) {
        train::PatternSet m;
        m.inputs = all.inputs;
        for (size_t i : *idx) m.Add(all.pattern(i), all.labels[i]);
        train::AddMirrored(&m);
        std::vector<size_t> plain_rows, mirror_rows;
        for (size_t i = 0; i < idx->size(); ++i) plain_rows.push_back(i);
        for (size_t i = idx->size(); i < m.size(); ++i) mirror_rows.push_back(i);
        const std::vector<double> fp = train::PredictDegrees(results[k].net, train::PatternMatrix(m.bytes.data(), m.inputs, plain_rows));
        const std::vector<double> fm = train::PredictDegrees(results[k].net, train::PatternMatrix(m.bytes.data(), m.inputs, mirror_rows));
        const double sign = angles[k] == Angle::kTilt ? 1.0 : -1.0;  // the mirror negates pan and roll
        const std::vector<double> t = degrees(*idx, angles[k]);
        std::vector<double> alone(fp.size()), avg(fp.size());
        for (size_t i = 0; i < fp.size(); ++i) {
          alone[i] = sign * fm[i];
          avg[i] = 0.5 * (fp[i] + alone[i]);
        }
        const Scores sp = Score(fp, t), sm = Score(avg, t);
        std::printf("%-5s %s, float: %.2f deg, mirror-averaged %.2f deg %.1f%% %.1f%% (the mirrored pattern alone %.2f)\n",
                    train::AngleName(angles[k]), idx == &split.test ? "test" : "cross-evaluation", sp.mae, sm.mae,
                    100 * sm.within10, 100 * sm.within20, Score(alone, t).mae);
      }
    }
  }
  // Per dataset (a dataset is one scenario): the test persons' frames with a
  // person, how many gave a pattern (a pose on the true head), and the errors.
  if (dirs.size() > 1 && split_mode != train::SplitMode::kKnown) {
    std::set<std::pair<int32_t, int64_t>> test_persons_of;
    for (size_t i : split.test) test_persons_of.insert({all.labels[i].dataset, all.labels[i].person});
    for (size_t d = 0; d < dirs.size(); ++d) {
      std::vector<size_t> rows;  // positions in split.test
      for (size_t t = 0; t < split.test.size(); ++t) {
        if (all.labels[split.test[t]].dataset == static_cast<int32_t>(d)) rows.push_back(t);
      }
      if (rows.empty()) continue;
      dataset::Dataset ds;
      int64_t frames_with_person = 0;
      if (dataset::ReadDataset(dirs[d], &ds, &err)) {
        for (const dataset::FrameRecord& f : ds.frames) {
          frames_with_person += f.person >= 0 && f.pan && test_persons_of.count({static_cast<int32_t>(d), f.person});
        }
      }
      std::printf("%s: test persons' %lld frames with a person, %zu poses on the true head (%.1f %%):",
                  dirs[d].c_str(), static_cast<long long>(frames_with_person), rows.size(),
                  frames_with_person > 0 ? 100.0 * static_cast<double>(rows.size()) / static_cast<double>(frames_with_person)
                                         : 0.0);
      for (size_t k = 0; k < angles.size(); ++k) {
        const int a = static_cast<int>(angles[k]);
        std::vector<double> fl, q, truth;
        for (size_t t : rows) {
          fl.push_back(float_deg[k][t]);
          q.push_back(int8_deg[static_cast<size_t>(a)][t]);
          truth.push_back(all.labels[split.test[t]].angle_deg[a]);
        }
        const Scores sf = Score(fl, truth), sq = Score(q, truth);
        std::printf(" %s float %.2f deg %.1f/%.1f %%, int8 %.2f deg %.1f/%.1f %%;", train::AngleName(angles[k]), sf.mae,
                    100 * sf.within10, 100 * sf.within20, sq.mae, 100 * sq.within10, 100 * sq.within20);
      }
      std::printf("\n");
    }
  }
  if (!predictions_path.empty()) {
    std::string csv = "dataset,frame,person,lighting";
    for (Angle a : angles) {
      const std::string n = train::AngleName(a);
      csv += "," + n + "," + n + "_float," + n + "_int8";
    }
    csv += "\n";
    char b[64];
    for (size_t t = 0; t < split.test.size(); ++t) {
      const train::PatternLabel& l = all.labels[split.test[t]];
      csv += dirs[static_cast<size_t>(l.dataset)] + "," + std::to_string(l.frame) + "," + std::to_string(l.person) + "," +
             (l.lamp ? "lamp" : "daylight");
      // In the camera frame, as frames.csv has them.
      const pose::LineOfSight los = pose::LineOfSightOf(pose::PointMm{l.head_mm[0], l.head_mm[1], l.head_mm[2]});
      for (size_t k = 0; k < angles.size(); ++k) {
        const int a = static_cast<int>(angles[k]);
        const double off = camera_frame                          ? 0.0
                           : angles[k] == train::Angle::kPan  ? los.pan.raw() / 256.0
                           : angles[k] == train::Angle::kTilt ? los.tilt.raw() / 256.0
                                                              : 0.0;
        std::snprintf(b, sizeof b, ",%.3f,%.3f,%.3f", l.angle_deg[a] - off, float_deg[k][t] - off,
                      int8_deg[static_cast<size_t>(a)][t] - off);
        csv += b;
      }
      csv += "\n";
    }
    if (!outputs.Add(predictions_path, std::vector<uint8_t>(csv.begin(), csv.end()), &err)) {
      std::fprintf(stderr, "hpe train: %s\n", err.c_str());
      return cli::kExitFailure;
    }
  }
  std::printf("kalman noise:");
  for (Angle a : angles) {
    std::printf(" %s r %.2f deg^2, q %.1f deg^2/s^3;", train::AngleName(a), eo.r_deg2[static_cast<int>(a)],
                eo.q_deg2_s3[static_cast<int>(a)]);
  }
  std::printf("\n");
  if (!report_path.empty() && !outputs.Add(report_path, std::vector<uint8_t>(report.begin(), report.end()), &err)) {
    std::fprintf(stderr, "hpe train: %s\n", err.c_str());
    return cli::kExitFailure;
  }
  if (!outputs.Add(output, eo.blob, &err) || !outputs.Commit(&err)) {
    std::fprintf(stderr, "hpe train: %s\n", err.c_str());
    return cli::kExitFailure;
  }
  std::fprintf(stderr, "hpe train: wrote %s (%zu bytes)%s\n", output.c_str(), eo.blob.size(),
               int8_ok ? "" : "; NOTE: int8 differs from float by more than 0.3 deg on average");
  return cli::kExitOk;
}

}  // namespace hpe::tools
