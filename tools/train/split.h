// Train / cross-evaluation / test sets (thesis appendix A.5).
//   known users:   the frames, shuffled by the seed, 80 / 10 / 10 %.
//   unknown users: by person: persons shuffled by the seed, about 20 % of them
//                  (at least one) for the test, about 10 % (at least one) for the
//                  cross-evaluation, the rest for training; no person is in two
//                  sets. With only two persons there is no person left for the
//                  cross-evaluation: it takes 10 % of the training person's frames
//                  (said in the split's note).
//   persons:       the named persons are the test set; the cross-evaluation by
//                  person from the others as for unknown users.
// Persons are PatternLabel::person_key (one key per distinct person over all
// datasets). Deterministic: same labels + seed -> same sets.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tools/train/pattern_set.h"

namespace hpe::train {

enum class SplitMode { kKnown, kUnknown, kPersons };

struct Split {
  std::vector<size_t> train, cross, test;  // indices into the labels, ascending
  std::vector<int32_t> train_persons, cross_persons, test_persons;  // person keys, ascending
  std::string note;  // how it was made, in words
};

// test_person_keys: only for kPersons. False with a message when a set would
// be empty (too few frames or persons, an unknown person).
bool MakeSplit(const std::vector<PatternLabel>& labels, SplitMode mode, const std::vector<int32_t>& test_person_keys,
               uint64_t seed, Split* out, std::string* error);

// A deterministic permutation of 0..n-1 (Fisher-Yates on the engine's PCG32).
std::vector<size_t> Shuffled(size_t n, uint64_t seed);

}  // namespace hpe::train
