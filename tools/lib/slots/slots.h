// The A/B slots `hpe install` writes and `hpe run --state-dir` reads:
//
//   STATE/KIND/a.blob, STATE/KIND/b.blob   the two slots (KIND: model, calib, cascade)
//   STATE/KIND/current -> a.blob | b.blob  a relative symbolic link: the slot in use
//
// An install writes only the slot `current` does not name (a temporary,
// fsync, rename, fsync of the directory), then points `current` at it (a new
// link, rename over the old, fsync of the directory). A power cut at any
// point leaves `current` naming a complete, checked slot: the old one until
// the last rename, the new one after it. Rollback points `current` back at
// the other slot.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace hpe::tools::slots {

// "model", "calib", "cascade".
bool IsKind(const std::string& kind);

// The slot file `current` names ("a.blob", "b.blob"), empty if none (no
// link, or one naming anything else).
std::string CurrentSlot(const std::string& kind_dir);
std::string OtherSlot(const std::string& slot);  // "a.blob" <-> "b.blob"; "" -> "a.blob"

// Called before every step of an install or rollback with the step's name
// ("write", "sync", "rename slot", "sync dir", "link", "switch", "sync
// switch"); returning false stops there as a power cut would (the test of
// every step uses this). nullptr: no hook.
using StepHook = std::function<bool(const char* step)>;

// Writes `blob` into the inactive slot of kind_dir (created with its parents
// if missing) and switches `current` to it. *slot: the slot written. False
// with *error (errno's text, the path) on failure, or when the hook stopped it.
bool Install(const std::string& kind_dir, const std::vector<uint8_t>& blob, const StepHook& hook, std::string* slot,
             std::string* error);

// Points `current` at `slot` (which must exist).
bool Switch(const std::string& kind_dir, const std::string& slot, const StepHook& hook, std::string* error);

}  // namespace hpe::tools::slots
