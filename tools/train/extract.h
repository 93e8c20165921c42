// Patterns from the engine's own pipeline: every frame of a dataset directory
// goes through engine/pipeline as `hpe run --source DIR` runs it (the same
// calibration and cascade loaders, the same PipelineConfig defaults, one
// Pipeline carried through the whole dataset in frame order). Where the
// engine finds a head on the true head (dataset::OnTrueHead), the head's
// samples (Pipeline::head_points()) become a pattern through `PatternFn`
// (engine/pose's PatternBuilder in `hpe train`), labelled with the frame's
// ground truth. Heads off the true head or without a mask to check are left
// out and counted.
//
// The result is cached per dataset (extraction runs the whole pipeline,
// 5-15 ms a frame): DIR/.hpe-train-cache/ or --cache-dir, keyed by the engine
// version (the last commit of engine/ when this tool was configured), the
// pipeline and pattern parameters, and frames.csv's CRC.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "engine/core/geometry.h"
#include "engine/pose/pose_model.h"
#include "engine/stereo/stereo_matcher.h"
#include "tools/train/pattern_set.h"

namespace hpe::train {

// Builds one pattern of `inputs` bytes from a head's samples; false = no
// pattern for this head. Called from several threads at once: must not
// change shared state.
// centre: the engine's head centre (PoseResult head_x/y/z_mm), for a centred-window pattern.
using PatternFn =
    std::function<bool(std::span<const HeadSample> head, const pose::PointMm& centre, std::span<uint8_t> out)>;

struct ExtractOptions {
  int32_t inputs = 0;             // bytes per pattern
  std::string pattern_key;        // describes PatternFn (builder params, variant): part of the cache key
  std::string cascade_path;       // "" = OpenCV's frontalface_default (as hpe run)
  bool depth_only = false;        // hpe run --depth-only (otherwise hpe run's RunPipelineConfig)
  stereo::CostKind cost = stereo::CostKind::kSad;  // hpe run --cost
  pose::SampleRegion samples = pose::SampleRegion::kHeadMask;  // the pipeline's head samples (PipelineConfig::samples)
  bool silhouette_cut = false;    // heads found by colour cut by the silhouette (FaceTrackerParams::silhouette_cut)
  // Diagnostic, never for a shipped model (hpe train --truth-heads): samples
  // from the dataset's ground truth instead of the pipeline's head.
  //   kAll    the true mask's pixels (thinned to the pipeline's 2048 samples)
  //           at their true disparity, on every frame with a person; labels'
  //           head centre = the true one;
  //   kMask   the true mask's pixels at the pipeline's disparity (invalid ones
  //           left out), on the frames where the pipeline's head is on the
  //           true head;
  //   kDepth  the pipeline's own samples at their true disparity, those on
  //           the true mask (the others would take the background's depth),
  //           on the same frames.
  // How far the networks get when head finding and stereo (or one of them) are perfect.
  enum class Truth : uint8_t { kNone, kAll, kMask, kDepth } truth = Truth::kNone;
  std::string cache_dir;          // "" = DIR/.hpe-train-cache
  bool use_cache = true;
};

// The engine version the cache is keyed by.
const char* EngineVersionKey();

struct DatasetPatterns {
  std::string dir;
  PatternSet set;      // labels' dataset field = 0 (the caller renumbers)
  ExtractStats stats;
  bool from_cache = false;
};

// One dataset. `progress(done_frames)` (may be empty) after each frame.
bool ExtractDataset(const std::string& dir, const ExtractOptions& options, const PatternFn& pattern,
                    DatasetPatterns* out, const std::function<void(int64_t)>& progress, std::string* error);

// Several datasets on up to `jobs` threads (one Pipeline each, one dataset
// per thread at a time); results in argument order. Progress on stderr.
bool ExtractDatasets(const std::vector<std::string>& dirs, const ExtractOptions& options, const PatternFn& pattern,
                     int jobs, bool quiet, std::vector<DatasetPatterns>* out, std::string* error);

// Global person keys: persons.csv rows (identical for the same person in
// datasets rendered with the same seed) or DIR#ID. Sets every label's
// person_key in `set` (whose labels carry dataset indices into dirs) and
// returns the keys' descriptions ("DIR person ID").
std::vector<std::string> AssignPersonKeys(const std::vector<std::string>& dirs, PatternSet* set);

}  // namespace hpe::train
