#include "tools/train/extract.h"

#include <sys/stat.h>

#include <atomic>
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

// Everything that decides the patterns of this dataset.
std::string CacheKey(const std::string& dir, const ExtractOptions& o, const std::vector<uint8_t>& frames_csv,
                     const std::vector<uint8_t>& calib, const std::vector<uint8_t>& cascade) {
  const pipeline::PipelineConfig d = tools::RunPipelineConfig();
  std::ostringstream k;
  k << "hpe train patterns v1; engine " << EngineVersionKey() << "; pipeline disparities " << d.stereo.num_disparities << " from calibration " << d.range_from_calibration
    << " " << d.near_mm << ".." << d.far_mm
    << " block " << d.stereo.block_size << " min_neighbors " << d.detect.min_neighbors << " seed_detector " << !o.depth_only
    << (o.samples == pose::SampleRegion::kHeadBand ? " samples band" : "")
    << (o.cost == stereo::CostKind::kCensus ? " cost census" : "")
    << "; pattern " << o.pattern_key << " inputs " << o.inputs << "; frames.csv " << frames_csv.size() << " crc "
    << Hex32(Crc32(frames_csv)) << "; calibration blob crc " << Hex32(Crc32(calib)) << "; cascade blob crc "
    << Hex32(Crc32(cascade)) << "; dir " << fs::absolute(dir).lexically_normal().string();
  return k.str();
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
  cfg.stereo.cost = o.cost;
  auto pipe = std::make_unique<pipeline::Pipeline>();
  Status st = pipe->Init(cfg, &assets->calib, &assets->cascade, nullptr);
  if (st != Status::kOk) {
    *error = dir + ": pipeline refused its configuration: " + StatusName(st);
    return false;
  }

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
    st = tools::ProcessFrame(pipe.get(), im, f.time_us, &r);
    if (st != Status::kOk) {
      *error = dir + ": frame " + std::to_string(f.frame) + " refused: " + StatusName(st);
      return false;
    }
    ++s.frames;
    const bool person = f.person >= 0 && f.pan && f.tilt && f.roll;
    s.with_person += person;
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
      } else if (!pattern(pipe->head_points(), pose::PointMm{r.head_x_mm, r.head_y_mm, r.head_z_mm},
                         std::span<uint8_t>(buf))) {
        ++s.no_pattern;
      } else {
        PatternLabel l;
        l.angle_deg[0] = *f.pan;
        l.angle_deg[1] = *f.tilt;
        l.angle_deg[2] = *f.roll;
        l.person = static_cast<int32_t>(f.person);
        l.lamp = f.lighting == "lamp" ? 1 : 0;
        l.frame = f.frame;
        l.time_us = f.time_us;
        l.head_mm[0] = r.head_x_mm;
        l.head_mm[1] = r.head_y_mm;
        l.head_mm[2] = r.head_z_mm;
        set.Add(buf.data(), l);
        ++s.patterns;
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
