#include "tools/train/pattern_set.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "engine/core/crc32.h"
#include "engine/pose/pose_model.h"

namespace hpe::train {
namespace {

constexpr char kMagic[8] = {'H', 'P', 'E', 'T', 'P', 'A', 'T', '2'};

void PutU32(std::vector<uint8_t>* o, uint32_t v) {
  for (int i = 0; i < 4; ++i) o->push_back(static_cast<uint8_t>(v >> (8 * i)));
}
void PutU64(std::vector<uint8_t>* o, uint64_t v) {
  for (int i = 0; i < 8; ++i) o->push_back(static_cast<uint8_t>(v >> (8 * i)));
}
void PutF64(std::vector<uint8_t>* o, double d) {
  uint64_t v;
  std::memcpy(&v, &d, 8);
  PutU64(o, v);
}

struct Reader {
  const std::vector<uint8_t>& b;
  size_t at = 0;
  bool ok = true;
  bool Need(size_t n) {
    if (!ok || b.size() - at < n || at > b.size()) ok = false;
    return ok;
  }
  uint32_t U32() {
    if (!Need(4)) return 0;
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(b[at + static_cast<size_t>(i)]) << (8 * i);
    at += 4;
    return v;
  }
  uint64_t U64() {
    if (!Need(8)) return 0;
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(b[at + static_cast<size_t>(i)]) << (8 * i);
    at += 8;
    return v;
  }
  double F64() {
    const uint64_t v = U64();
    double d;
    std::memcpy(&d, &v, 8);
    return d;
  }
};

}  // namespace

const char* AngleName(Angle a) {
  switch (a) {
    case Angle::kPan: return "pan";
    case Angle::kTilt: return "tilt";
    case Angle::kRoll: return "roll";
  }
  return "?";
}

void PatternSet::Add(const uint8_t* p, const PatternLabel& label) {
  bytes.insert(bytes.end(), p, p + inputs);
  labels.push_back(label);
}

bool PatternSet::Append(const PatternSet& other, int32_t dataset, std::string* error) {
  if (other.size() == 0) return true;
  if (inputs == 0) inputs = other.inputs;
  if (other.inputs != inputs) {
    if (error) *error = "patterns of " + std::to_string(other.inputs) + " inputs cannot join " + std::to_string(inputs);
    return false;
  }
  bytes.insert(bytes.end(), other.bytes.begin(), other.bytes.end());
  for (PatternLabel l : other.labels) {
    l.dataset = dataset;
    labels.push_back(l);
  }
  return true;
}

PatternSet SliceInputs(const PatternSet& set, int32_t first, int32_t count) {
  PatternSet out;
  out.inputs = count;
  out.labels = set.labels;
  out.bytes.resize(set.size() * static_cast<size_t>(count));
  for (size_t i = 0; i < set.size(); ++i) {
    const uint8_t* p = set.pattern(i) + first;
    std::copy(p, p + count, out.bytes.begin() + static_cast<std::ptrdiff_t>(i * static_cast<size_t>(count)));
  }
  return out;
}

void AddMirrored(PatternSet* set) {
  constexpr int kCols = 24, kRows = 32, kCells = kCols * kRows;
  const size_t n = set->size();
  std::vector<uint8_t> m(static_cast<size_t>(set->inputs));
  for (size_t i = 0; i < n; ++i) {
    const uint8_t* p = set->pattern(i);
    for (int b = 0; b + kCells <= set->inputs; b += kCells) {
      for (int r = 0; r < kRows; ++r) {
        for (int c = 0; c < kCols; ++c) m[static_cast<size_t>(b + r * kCols + c)] = p[b + r * kCols + (kCols - 1 - c)];
      }
    }
    PatternLabel l = set->labels[i];
    l.angle_deg[static_cast<int>(Angle::kPan)] = -l.angle_deg[static_cast<int>(Angle::kPan)];
    l.angle_deg[static_cast<int>(Angle::kRoll)] = -l.angle_deg[static_cast<int>(Angle::kRoll)];
    l.head_mm[0] = -l.head_mm[0];
    set->Add(m.data(), l);
  }
}

void AddPanBalanced(PatternSet* set, int max_copies) {
  constexpr int kBins = 9;  // |pan| in 10-degree bins, 90 and beyond in the last
  auto bin_of = [](const PatternLabel& l) {
    const double a = std::fabs(l.angle_deg[static_cast<int>(Angle::kPan)]);
    return std::min(kBins - 1, static_cast<int>(a / 10.0));
  };
  size_t count[kBins] = {};
  for (const PatternLabel& l : set->labels) ++count[bin_of(l)];
  const size_t fullest = *std::max_element(count, count + kBins);
  int copies[kBins];
  for (int b = 0; b < kBins; ++b) {
    const long want = count[b] == 0 ? 1 : std::lround(static_cast<double>(fullest) / static_cast<double>(count[b]));
    copies[b] = static_cast<int>(std::clamp<long>(want, 1, std::max(1, max_copies)));
  }
  const size_t n = set->size();
  std::vector<uint8_t> p(static_cast<size_t>(set->inputs));
  for (size_t i = 0; i < n; ++i) {
    const PatternLabel l = set->labels[i];
    std::copy(set->pattern(i), set->pattern(i) + set->inputs, p.begin());
    for (int k = 1; k < copies[bin_of(l)]; ++k) set->Add(p.data(), l);
  }
}

void ToLineOfSight(PatternSet* set) {
  for (PatternLabel& l : set->labels) {
    const pose::LineOfSight los = pose::LineOfSightOf(pose::PointMm{l.head_mm[0], l.head_mm[1], l.head_mm[2]});
    l.angle_deg[static_cast<int>(Angle::kPan)] += los.pan.raw() / 256.0;
    l.angle_deg[static_cast<int>(Angle::kTilt)] += los.tilt.raw() / 256.0;
  }
}

void AddShifted(PatternSet* set, int cells) {
  constexpr int kCols = 24, kRows = 32, kCells = kCols * kRows;
  const size_t n = set->size();
  const int shifts[4][2] = {{-cells, 0}, {cells, 0}, {0, -cells}, {0, cells}};  // (dc, dr)
  std::vector<uint8_t> m(static_cast<size_t>(set->inputs));
  for (size_t i = 0; i < n; ++i) {
    for (const auto& s : shifts) {
      const uint8_t* p = set->pattern(i);
      for (int b = 0; b + kCells <= set->inputs; b += kCells) {
        for (int r = 0; r < kRows; ++r) {
          for (int c = 0; c < kCols; ++c) {
            const int sr = r - s[1], sc = c - s[0];
            m[static_cast<size_t>(b + r * kCols + c)] =
                sr >= 0 && sr < kRows && sc >= 0 && sc < kCols ? p[b + sr * kCols + sc] : uint8_t{0};
          }
        }
      }
      const PatternLabel l = set->labels[i];
      set->Add(m.data(), l);
    }
  }
}

void AddStretched(PatternSet* set, int percent, size_t count) {
  constexpr int kCols = 24, kRows = 32, kCells = kCols * kRows;
  const double up = 1.0 + percent / 100.0, down = 1.0 - percent / 100.0;
  const double scales[4][2] = {{up, 1.0}, {down, 1.0}, {1.0, up}, {1.0, down}};  // (x, y) content scale
  // Source cell of destination cell d along an axis of n cells: the cell whose
  // centre, scaled by s about the axis centre, is nearest d's centre.
  auto source = [](int d, int n, double s) {
    const double x = (d + 0.5 - n / 2.0) / s + n / 2.0;
    return x < 0 ? -1 : static_cast<int>(std::floor(x));
  };
  std::vector<uint8_t> m(static_cast<size_t>(set->inputs));
  for (size_t i = 0; i < count; ++i) {
    for (const auto& s : scales) {
      const uint8_t* p = set->pattern(i);
      for (int b = 0; b + kCells <= set->inputs; b += kCells) {
        for (int r = 0; r < kRows; ++r) {
          const int sr = source(r, kRows, s[1]);
          for (int c = 0; c < kCols; ++c) {
            const int sc = source(c, kCols, s[0]);
            m[static_cast<size_t>(b + r * kCols + c)] =
                sr >= 0 && sr < kRows && sc >= 0 && sc < kCols ? p[b + sr * kCols + sc] : uint8_t{0};
          }
        }
      }
      const PatternLabel l = set->labels[i];
      set->Add(m.data(), l);
    }
  }
}

void ExtractStats::Add(const ExtractStats& o) {
  frames += o.frames;
  with_person += o.with_person;
  heads += o.heads;
  patterns += o.patterns;
  off_true_head += o.off_true_head;
  unchecked += o.unchecked;
  no_pattern += o.no_pattern;
  heads_without_person += o.heads_without_person;
}

std::string ExtractStats::Describe() const {
  return std::to_string(frames) + " frames, " + std::to_string(with_person) + " with a person, head found in " +
         std::to_string(heads) + ", " + std::to_string(patterns) + " patterns on the true head; left out: " +
         std::to_string(off_true_head) + " heads off the true head, " + std::to_string(unchecked) +
         " without a mask to check, " + std::to_string(no_pattern) + " refused by the pattern builder; " +
         std::to_string(heads_without_person) + " heads without a person";
}

std::vector<uint8_t> SerializePatternSet(const std::string& key, const PatternSet& set, const ExtractStats& s) {
  std::vector<uint8_t> o(kMagic, kMagic + 8);
  PutU32(&o, static_cast<uint32_t>(key.size()));
  o.insert(o.end(), key.begin(), key.end());
  for (int64_t v : {s.frames, s.with_person, s.heads, s.patterns, s.off_true_head, s.unchecked, s.no_pattern,
                    s.heads_without_person}) {
    PutU64(&o, static_cast<uint64_t>(v));
  }
  PutU32(&o, static_cast<uint32_t>(set.inputs));
  PutU32(&o, static_cast<uint32_t>(set.size()));
  for (const PatternLabel& l : set.labels) {
    for (double a : l.angle_deg) PutF64(&o, a);
    PutU32(&o, static_cast<uint32_t>(l.person));
    PutU32(&o, static_cast<uint32_t>(l.lamp));
    PutU64(&o, static_cast<uint64_t>(l.frame));
    PutU64(&o, static_cast<uint64_t>(l.time_us));
    for (int32_t v : l.head_mm) PutU32(&o, static_cast<uint32_t>(v));
  }
  o.insert(o.end(), set.bytes.begin(), set.bytes.end());
  PutU32(&o, Crc32(std::span<const uint8_t>(o.data(), o.size())));
  return o;
}

bool ParsePatternSet(const std::vector<uint8_t>& file, const std::string& key, PatternSet* set, ExtractStats* stats,
                     std::string* error) {
  auto fail = [&](const char* why) {
    if (error) *error = why;
    return false;
  };
  if (file.size() < 8 + 4 + 4 || std::memcmp(file.data(), kMagic, 8) != 0) return fail("not a pattern cache");
  const uint32_t crc = static_cast<uint32_t>(file[file.size() - 4]) | static_cast<uint32_t>(file[file.size() - 3]) << 8 |
                       static_cast<uint32_t>(file[file.size() - 2]) << 16 |
                       static_cast<uint32_t>(file[file.size() - 1]) << 24;
  if (Crc32(std::span<const uint8_t>(file.data(), file.size() - 4)) != crc) return fail("pattern cache CRC mismatch");
  Reader r{file, 8};
  const uint32_t klen = r.U32();
  if (!r.Need(klen)) return fail("pattern cache truncated");
  if (std::string(file.begin() + static_cast<std::ptrdiff_t>(r.at),
                  file.begin() + static_cast<std::ptrdiff_t>(r.at + klen)) != key) {
    return fail("pattern cache made with another engine, pattern or dataset");
  }
  r.at += klen;
  ExtractStats s;
  for (int64_t* v : {&s.frames, &s.with_person, &s.heads, &s.patterns, &s.off_true_head, &s.unchecked, &s.no_pattern,
                     &s.heads_without_person}) {
    *v = static_cast<int64_t>(r.U64());
  }
  PatternSet out;
  out.inputs = static_cast<int32_t>(r.U32());
  const uint32_t n = r.U32();
  if (!r.ok || out.inputs <= 0 || out.inputs > 4096) return fail("pattern cache header bad");
  const size_t per_label = 3 * 8 + 4 + 4 + 8 + 8 + 3 * 4;
  if (!r.Need(static_cast<size_t>(n) * per_label)) return fail("pattern cache truncated");
  out.labels.resize(n);
  for (PatternLabel& l : out.labels) {
    for (double& a : l.angle_deg) a = r.F64();
    l.person = static_cast<int32_t>(r.U32());
    l.lamp = static_cast<int32_t>(r.U32());
    l.frame = static_cast<int64_t>(r.U64());
    l.time_us = static_cast<int64_t>(r.U64());
    for (int32_t& v : l.head_mm) v = static_cast<int32_t>(r.U32());
  }
  const size_t nbytes = static_cast<size_t>(n) * static_cast<size_t>(out.inputs);
  if (!r.Need(nbytes) || file.size() - r.at != nbytes + 4) return fail("pattern cache size wrong");
  out.bytes.assign(file.begin() + static_cast<std::ptrdiff_t>(r.at),
                   file.begin() + static_cast<std::ptrdiff_t>(r.at + nbytes));
  *set = std::move(out);
  if (stats) *stats = s;
  return true;
}

}  // namespace hpe::train
