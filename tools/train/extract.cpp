#include "tools/train/extract.h"

#include <sys/stat.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include "engine/core/blob.h"
#include "engine/core/crc32.h"
#include "engine/face/cascade.h"
#include "engine/pipeline/pipeline.h"
#include "engine/stereo/calibration.h"
#include "tools/lib/engine/engine_setup.h"
#include "tools/common/cli.h"
#include "tools/common/dataset.h"
#include "tools/common/image_io.h"

#ifndef HPE_TRAIN_ENGINE_VERSION
#define HPE_TRAIN_ENGINE_VERSION "unknown"
#endif

namespace hpe::train {
namespace fs = std::filesystem;

const char* EngineVersionKey() { return HPE_TRAIN_ENGINE_VERSION; }

namespace {

std::string Hex32(uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "%08x", v);
  return b;
}

uint32_t Crc(const std::string& s) {
  return Crc32(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(s.data()), s.size()));
}

const char* TruthKey(ExtractOptions::Truth t) {
  switch (t) {
    case ExtractOptions::Truth::kNone: return "";
    case ExtractOptions::Truth::kAll: return " truth heads";
    case ExtractOptions::Truth::kMask: return " truth mask";
    case ExtractOptions::Truth::kDepth: return " truth depth on mask";
  }
  return " truth ?";
}

// Everything that decides the patterns of this dataset.
std::string CacheKey(const std::string& dir, const ExtractOptions& o, const std::vector<uint8_t>& frames_csv,
                     const std::vector<uint8_t>& calib, const std::vector<uint8_t>& cascade) {
  const pipeline::PipelineConfig d = tools::RunPipelineConfig();
  std::ostringstream k;
  k << "hpe train patterns v1; engine " << EngineVersionKey() << "; pipeline disparities " << d.stereo.num_disparities << " from calibration " << d.range_from_calibration
    << " " << d.near_mm << ".." << d.far_mm
    << " block " << d.stereo.block_size << " min_neighbors " << d.detect.min_neighbors << " seed_detector " << !o.depth_only
    << (o.samples == pose::SampleRegion::kHeadBand ? " samples band" : "")
    << (o.silhouette_cut ? " silhouette cut" : "")
    << (o.cost == stereo::CostKind::kCensus ? " cost census" : "")
    << TruthKey(o.truth)
    << "; pattern " << o.pattern_key << " inputs " << o.inputs << "; frames.csv " << frames_csv.size() << " crc "
    << Hex32(Crc32(frames_csv)) << "; calibration blob crc " << Hex32(Crc32(calib)) << "; cascade blob crc "
    << Hex32(Crc32(cascade)) << "; dir " << fs::absolute(dir).lexically_normal().string();
  return k.str();
}

// Ground truth of a frame for ExtractOptions::truth.
struct TruthImages {
  io::Image mask;
  io::FloatImage disparity;
};

bool ReadTruth(const dataset::FrameRecord& f, int width, int height, TruthImages* t, std::string* error) {
  if (f.mask.empty() || f.disparity.empty()) {
    *error = "frame " + std::to_string(f.frame) + " has no ground-truth mask or disparity (--truth-heads)";
    return false;
  }
  if (!io::ReadPnm(f.mask, &t->mask, error, 1) || !io::ReadPfm(f.disparity, &t->disparity, error)) return false;
  if (t->mask.width != width || t->mask.height != height || t->disparity.width != width ||
      t->disparity.height != height) {
    *error = "frame " + std::to_string(f.frame) + ": mask or disparity size differs from the image's";
    return false;
  }
  return true;
}

// The true disparity at (x, y) in the engine's 1/16 px, 0 when none.
int32_t TrueDisparityQ4(const io::FloatImage& d, int x, int y) {
  const float v = d.at(x, y);
  return v > 0.0f && v < 4096.0f ? static_cast<int32_t>(v * 16.0f + 0.5f) : 0;
}

bool MakeSample(const CameraGeometry& g, int x, int y, int32_t disparity_q4, uint8_t gray, HeadSample* s) {
  const int32_t z = disparity_q4 > 0 ? DepthMm(g, disparity_q4) : 0;
  if (z <= 0) return false;
  s->z_mm = z;
  s->x_mm = CameraMm(g, 16 * x, g.cx_q4, z);
  s->y_mm = CameraMm(g, 16 * y, g.cy_q4, z);
  s->u = static_cast<int16_t>(x);
  s->v = static_cast<int16_t>(y);
  s->gray = gray;
  return true;
}

// The true mask's pixels on a grid thinned as Pipeline::CollectHeadPoints
// thins its box, each at the true disparity (pipeline_disparity empty) or at
// the pipeline's.
void MaskSamples(const TruthImages& t, const io::Image& left, const CameraGeometry& g,
                 ImageView<const int16_t> pipeline_disparity, std::vector<HeadSample>* out) {
  out->clear();
  const io::Image& mask = t.mask;
  int x0 = mask.width, y0 = mask.height, x1 = -1, y1 = -1;
  for (int y = 0; y < mask.height; ++y) {
    for (int x = 0; x < mask.width; ++x) {
      if (mask.row(y)[x] < 128) continue;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  }
  if (x1 < 0) return;
  const int64_t area = static_cast<int64_t>(x1 - x0 + 1) * (y1 - y0 + 1);
  int step = 1;
  while (area / (step * step) > pipeline::Pipeline::kMaxHeadPoints) ++step;
  for (int y = y0; y <= y1; y += step) {
    for (int x = x0; x <= x1; x += step) {
      if (mask.row(y)[x] < 128) continue;
      const int32_t d = pipeline_disparity.data() != nullptr ? pipeline_disparity.Row(y)[x]
                                                              : TrueDisparityQ4(t.disparity, x, y);
      HeadSample s;
      if (MakeSample(g, x, y, d, left.row(y)[x], &s)) out->push_back(s);
    }
  }
}

PatternLabel Label(const dataset::FrameRecord& f, const pose::PointMm& centre) {
  PatternLabel l;
  l.angle_deg[0] = *f.pan;
  l.angle_deg[1] = *f.tilt;
  l.angle_deg[2] = *f.roll;
  l.person = static_cast<int32_t>(f.person);
  l.lamp = f.lighting == "lamp" ? 1 : 0;
  l.frame = f.frame;
  l.time_us = f.time_us;
  l.head_mm[0] = centre.x_mm;
  l.head_mm[1] = centre.y_mm;
  l.head_mm[2] = centre.z_mm;
  return l;
}

}  // namespace

bool ExtractDataset(const std::string& dir, const ExtractOptions& o, const PatternFn& pattern, DatasetPatterns* out,
                    const std::function<void(int64_t)>& progress, std::string* error) {
  out->dir = dir;
  dataset::Dataset ds;
  if (!dataset::ReadDataset(dir, &ds, error)) return false;
  std::vector<uint8_t> frames_csv;
  if (!cli::ReadFile((fs::path(dir) / "frames.csv").string(), &frames_csv, error)) return false;
  // Calibration and cascade exactly as hpe run loads them: blobs, parsed by the engine.
  auto assets = std::make_unique<tools::EngineAssets>();
  if (!tools::LoadEngineAssets(ds.calib_ini, o.cascade_path, assets.get(), error)) return false;
  const std::vector<uint8_t>& calib_blob = assets->calib_blob;
  const std::vector<uint8_t>& cascade_blob = assets->cascade_blob;

  const std::string key = CacheKey(dir, o, frames_csv, calib_blob, cascade_blob);
  const fs::path cache_dir = o.cache_dir.empty() ? fs::path(dir) / ".hpe-train-cache" : fs::path(o.cache_dir);
  const fs::path cache_file = cache_dir / ("patterns-" + Hex32(Crc(key)) + ".bin");
  if (o.use_cache) {
    std::vector<uint8_t> bytes;
    std::string why;
    if (cli::ReadFile(cache_file.string(), &bytes, &why) &&
        ParsePatternSet(bytes, key, &out->set, &out->stats, &why) && out->set.inputs == o.inputs) {
      out->from_cache = true;
      return true;
    }
  }

  pipeline::PipelineConfig cfg = tools::RunPipelineConfig();
  cfg.seed_detector = !o.depth_only;
  cfg.samples = o.samples;
  cfg.face.silhouette_cut = o.silhouette_cut;
  cfg.stereo.cost = o.cost;
  auto pipe = std::make_unique<pipeline::Pipeline>();
  Status st = pipe->Init(cfg, &assets->calib, &assets->cascade, nullptr);
  if (st != Status::kOk) {
    *error = dir + ": pipeline refused its configuration: " + StatusName(st);
    return false;
  }

  const CameraGeometry geometry = stereo::GeometryOf(assets->calib);
  PatternSet set;
  set.inputs = o.inputs;
  ExtractStats s;
  std::vector<uint8_t> buf(static_cast<size_t>(o.inputs));
  for (size_t i = 0; i < ds.frames.size(); ++i) {
    const dataset::FrameRecord& f = ds.frames[i];
    tools::FrameImages im;
    if (!tools::ReadFrameImages(f, &im, error)) {
      *error = dir + ": frame " + std::to_string(f.frame) + ": " + *error;
      return false;
    }
    const io::Image& left = im.left;
    pipeline::PoseResult r;
    st = o.truth == ExtractOptions::Truth::kAll ? Status::kOk : tools::ProcessFrame(pipe.get(), im, f.time_us, &r);
    if (st != Status::kOk) {
      *error = dir + ": frame " + std::to_string(f.frame) + " refused: " + StatusName(st);
      return false;
    }
    ++s.frames;
    const bool person = f.person >= 0 && f.pan && f.tilt && f.roll;
    s.with_person += person;
    using Truth = ExtractOptions::Truth;
    if (o.truth == Truth::kAll) {
      if (!person || !f.x_mm || !f.y_mm || !f.z_mm) {
        if (progress) progress(static_cast<int64_t>(i + 1));
        continue;
      }
      TruthImages t;
      if (!ReadTruth(f, left.width, left.height, &t, error)) {
        *error = dir + ": " + *error;
        return false;
      }
      std::vector<HeadSample> truth;
      MaskSamples(t, left, geometry, ImageView<const int16_t>(), &truth);
      ++s.heads;
      const pose::PointMm centre{static_cast<int32_t>(std::lround(*f.x_mm)), static_cast<int32_t>(std::lround(*f.y_mm)),
                                 static_cast<int32_t>(std::lround(*f.z_mm))};
      if (!pattern(truth, centre, std::span<uint8_t>(buf))) {
        ++s.no_pattern;
      } else {
        set.Add(buf.data(), Label(f, centre));
        ++s.patterns;
      }
      if (progress) progress(static_cast<int64_t>(i + 1));
      continue;
    }
    if (r.head_found && !person) ++s.heads_without_person;
    if (r.head_found && person) {
      ++s.heads;
      bool on = false;
      std::string why;
      if (!dataset::OnTrueHead(f, left.width, left.height, r.head_box.x + r.head_box.w / 2,
                               r.head_box.y + r.head_box.h / 2, &on, &why)) {
        ++s.unchecked;
      } else if (!on) {
        ++s.off_true_head;
      } else {
        const pose::PointMm centre{r.head_x_mm, r.head_y_mm, r.head_z_mm};
        std::span<const HeadSample> head = pipe->head_points();
        std::vector<HeadSample> mixed;
        if (o.truth != Truth::kNone) {
          TruthImages t;
          if (!ReadTruth(f, left.width, left.height, &t, error)) {
            *error = dir + ": " + *error;
            return false;
          }
          if (o.truth == Truth::kMask) {
            MaskSamples(t, left, geometry, pipe->disparity(), &mixed);
          } else {
            // Samples off the true head would take the background's depth.
            for (const HeadSample& p : head) {
              HeadSample q;
              if (t.mask.row(p.v)[p.u] >= 128 &&
                  MakeSample(geometry, p.u, p.v, TrueDisparityQ4(t.disparity, p.u, p.v), p.gray, &q)) {
                mixed.push_back(q);
              }
            }
          }
          head = mixed;
        }
        if (!pattern(head, centre, std::span<uint8_t>(buf))) {
          ++s.no_pattern;
        } else {
          set.Add(buf.data(), Label(f, centre));
          ++s.patterns;
        }
      }
    }
    if (progress) progress(static_cast<int64_t>(i + 1));
  }
  out->set = std::move(set);
  out->stats = s;
  out->from_cache = false;
  if (o.use_cache) {
    std::error_code ec;
    fs::create_directories(cache_dir, ec);
    const std::vector<uint8_t> bytes = SerializePatternSet(key, out->set, s);
    std::string why;
    if (ec || !cli::WriteFileAtomic(cache_file.string(), bytes.data(), bytes.size(), &why)) {
      std::fprintf(stderr, "hpe train: note: cannot write the pattern cache %s (%s)\n", cache_file.c_str(),
                   ec ? ec.message().c_str() : why.c_str());
    }
  }
  return true;
}

bool ExtractDatasets(const std::vector<std::string>& dirs, const ExtractOptions& o, const PatternFn& pattern, int jobs,
                     bool quiet, std::vector<DatasetPatterns>* out, std::string* error) {
  out->assign(dirs.size(), DatasetPatterns{});
  // Frame counts for one progress bar over every dataset.
  int64_t total = 0;
  for (const std::string& d : dirs) {
    dataset::Dataset ds;
    if (!dataset::ReadDataset(d, &ds, error)) return false;
    total += static_cast<int64_t>(ds.frames.size());
  }
  std::unique_ptr<cli::Progress> bar;
  if (!quiet) bar = std::make_unique<cli::Progress>("hpe train: patterns", total);
  std::mutex mu;
  std::atomic<int64_t> done{0};
  std::atomic<size_t> next{0};
  std::vector<std::string> errors(dirs.size());
  std::vector<char> ok(dirs.size(), 0);
  auto worker = [&] {
    for (size_t i = next++; i < dirs.size(); i = next++) {
      int64_t mine = 0;
      ok[i] = ExtractDataset(dirs[i], o, pattern, &(*out)[i],
                             [&](int64_t n) {
                               done += n - mine;
                               mine = n;
                               std::lock_guard<std::mutex> g(mu);
                               if (bar) bar->Update(done);
                             },
                             &errors[i]);
      if ((*out)[i].from_cache) {
        dataset::Dataset ds;
        std::string e;
        if (dataset::ReadDataset(dirs[i], &ds, &e)) done += static_cast<int64_t>(ds.frames.size());
        std::lock_guard<std::mutex> g(mu);
        if (bar) bar->Update(done);
      }
    }
  };
  const int n = std::max(1, std::min<int>(jobs, static_cast<int>(dirs.size())));
  std::vector<std::thread> threads;
  for (int t = 1; t < n; ++t) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  if (bar) bar->Finish();
  for (size_t i = 0; i < dirs.size(); ++i) {
    if (!ok[i]) {
      *error = errors[i];
      return false;
    }
  }
  return true;
}

std::vector<std::string> AssignPersonKeys(const std::vector<std::string>& dirs, PatternSet* set) {
  std::map<std::string, int32_t> index;
  std::vector<std::string> names;
  // Per dataset: person id -> persons.csv row (empty when absent).
  std::vector<std::map<int32_t, std::string>> rows(dirs.size());
  for (size_t d = 0; d < dirs.size(); ++d) {
    std::vector<uint8_t> bytes;
    std::string e;
    if (!cli::ReadFile((fs::path(dirs[d]) / "persons.csv").string(), &bytes, &e)) continue;
    std::istringstream in(std::string(bytes.begin(), bytes.end()));
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      if (line.empty()) continue;
      rows[d][static_cast<int32_t>(std::atoi(line.c_str()))] = line;
    }
  }
  for (PatternLabel& l : set->labels) {
    const size_t d = static_cast<size_t>(l.dataset);
    std::string key;
    if (d < rows.size() && rows[d].count(l.person)) key = "row:" + rows[d][l.person];
    else key = "dir:" + (d < dirs.size() ? dirs[d] : std::string("?")) + "#" + std::to_string(l.person);
    auto [pos, inserted] = index.emplace(key, static_cast<int32_t>(names.size()));
    if (inserted) names.push_back((d < dirs.size() ? dirs[d] : std::string("?")) + " person " + std::to_string(l.person));
    l.person_key = pos->second;
  }
  return names;
}

}  // namespace hpe::train
