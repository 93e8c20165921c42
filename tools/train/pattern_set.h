// The training data of `hpe train`: one pattern (the engine's 2x24x32 or
// 24x32 bytes, thesis 2.4) per frame where the engine found the true head,
// with the frame's ground truth. The trainer sees only this matrix; how the
// patterns were made (engine/pipeline + engine/pose, tools/train/extract.h) is
// not its business.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace hpe::train {

enum class Angle : int { kPan = 0, kTilt = 1, kRoll = 2 };
inline constexpr int kNumAngles = 3;
const char* AngleName(Angle a);

struct PatternLabel {
  double angle_deg[kNumAngles] = {0, 0, 0};  // ground truth pan, tilt, roll (degrees, README convention)
  int32_t dataset = 0;     // index of the DATASET argument the frame came from
  int32_t person = 0;      // the frame's person id in its dataset (frames.csv)
  int32_t person_key = 0;  // global person index over all datasets (PersonTable); -1 unknown
  int32_t lamp = 0;        // lighting: 0 daylight (or unknown), 1 lamp
  int64_t frame = 0;       // frames.csv frame number
  int64_t time_us = 0;
  int32_t head_mm[3] = {0, 0, 0};  // the engine's head centre x, y, z (camera frame, mm; PoseResult)
};


struct PatternSet {
  int32_t inputs = 0;            // bytes per pattern (1536 or 768)
  std::vector<uint8_t> bytes;    // size() x inputs, pattern i at bytes[i * inputs]
  std::vector<PatternLabel> labels;

  size_t size() const { return labels.size(); }
  const uint8_t* pattern(size_t i) const { return bytes.data() + i * static_cast<size_t>(inputs); }
  void Add(const uint8_t* pattern, const PatternLabel& label);
  // Appends `other` (same inputs), setting every label's dataset to `dataset`.
  bool Append(const PatternSet& other, int32_t dataset, std::string* error);
};

// Turns each label's pan and tilt into the angles relative to the line of
// sight to the engine's head centre (pose::LineOfSightOf, the engine's own
// integer rule): what a line-of-sight model's networks learn and output.
void ToLineOfSight(PatternSet* set);

// Inputs [first, first + count) of every pattern (count > 0, first + count
// <= set.inputs), labels kept.
PatternSet SliceInputs(const PatternSet& set, int32_t first, int32_t count);

// Appends the mirror image of every pattern: each block of 768 inputs is a
// 32-row x 24-column grid (engine/pose/pattern.h), mirrored as column c ->
// 23 - c; pan, roll and the head centre's x are negated, tilt kept (a head turned to image right,
// mirrored, is turned to image left; README's angle convention). set.inputs
// must be a multiple of 768.
void AddMirrored(PatternSet* set);

// Appends copies of the patterns of the rarer pan ranges (|pan| in 10-degree
// bins): a bin with c patterns, the fullest with C, ends with
// min(max_copies, round(C / c)) times its c (at least once). Against the
// networks' pull toward the frequent near-frontal poses. Deterministic: the
// copies follow the originals in their order.
void AddPanBalanced(PatternSet* set, int max_copies);

// Appends four shifted copies of every pattern (augmentation against a box
// that is a little off): each 32 x 24 block moved by `cells` columns left,
// right and rows up, down; the cells moved in are 0 (the empty value of the
// default PatternParams). Labels kept. set.inputs must be a multiple of 768.
void AddShifted(PatternSet* set, int cells);

// Appends four stretched copies of each of the first `count` patterns
// (augmentation against a head box that is a little too wide or narrow, too
// tall or short: the box's size jitters with the mask's edge): each 32 x 24
// block resampled about its centre with the content widened, narrowed, made
// taller and shorter by `percent` % (cell centre x' = 12 + (x - 12) * s,
// nearest cell; cells that fall outside are 0, the empty value). Labels kept.
// count <= set->size(); set->inputs must be a multiple of 768.
void AddStretched(PatternSet* set, int percent, size_t count);

// What extraction did with a dataset's frames.
struct ExtractStats {
  int64_t frames = 0;              // frames read
  int64_t with_person = 0;         // frames with a person and ground-truth angles
  int64_t heads = 0;               // ... where the engine found a head
  int64_t patterns = 0;            // ... on the true head with a pattern: the training patterns
  int64_t off_true_head = 0;       // heads not on the true head (dataset::OnTrueHead): left out
  int64_t unchecked = 0;           // heads without a ground-truth mask to check: left out
  int64_t no_pattern = 0;          // heads on the true head whose pattern the builder refused
  int64_t heads_without_person = 0;
  void Add(const ExtractStats& o);
  std::string Describe() const;
};

// Cache file: magic, key text, stats, inputs, count, labels, bytes, CRC-32 of
// everything before it. Read refuses another key, a short file or a wrong CRC
// (the caller then extracts afresh).
std::vector<uint8_t> SerializePatternSet(const std::string& key, const PatternSet& set, const ExtractStats& stats);
bool ParsePatternSet(const std::vector<uint8_t>& file, const std::string& key, PatternSet* set, ExtractStats* stats,
                     std::string* error);

}  // namespace hpe::train
