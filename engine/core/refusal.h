// Why a parser refused its input: the blob parsers (calibration, cascade,
// pose model) take an optional Refusal* and, when they refuse, say which field
// and, where the field has one, its value and the range allowed. The host
// prints it (tools/common/blob_file.h RefusalText); the board may ignore it.
// field points to a string literal (static storage).
#pragma once

#include <cstdint>

#include "engine/core/status.h"

namespace hpe {

struct Refusal {
  const char* field = nullptr;  // nullptr: the parser did not say
  int64_t value = 0, min = 0, max = 0;
  bool has_range = false;
};

// Returns s, recording field (and value, min..max) into *why when why is not null.
constexpr Status Refuse(Refusal* why, Status s, const char* field) {
  if (why != nullptr) *why = Refusal{field, 0, 0, 0, false};
  return s;
}
constexpr Status Refuse(Refusal* why, Status s, const char* field, int64_t value, int64_t min, int64_t max) {
  if (why != nullptr) *why = Refusal{field, value, min, max, true};
  return s;
}

}  // namespace hpe
