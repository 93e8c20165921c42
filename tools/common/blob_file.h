// Host-side blob helpers shared by every tool that writes a blob: wraps a
// payload in the engine's container (engine/core/blob.h) and writes it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/blob.h"
#include "engine/core/refusal.h"
#include "engine/core/status.h"

namespace hpe::tools {

// Header + payload, ready to write.
std::vector<uint8_t> MakeBlob(BlobKind kind, uint16_t payload_version, const std::vector<uint8_t>& payload);

// Writes header + payload to `path` atomically. False with *error set on failure.
bool WriteBlobFile(const std::string& path, BlobKind kind, uint16_t payload_version,
                   const std::vector<uint8_t>& payload, std::string* error);

// C++ source that links the blob into the firmware:
//   alignas(8) extern const uint8_t SYMBOL[] = {...}; extern const size_t SYMBOL_size = N;
std::string BlobToCpp(const std::vector<uint8_t>& blob, const std::string& symbol, const std::string& origin);

// A name BlobToCpp may use: a C/C++ identifier ([A-Za-z_][A-Za-z0-9_]*), not
// a keyword of either, and SYMBOL_size not one either.
bool IsCIdentifier(const std::string& symbol);

// A parser's refusal in words: "malformed: hidden units is 500, allowed 1..80",
// "malformed: reserved bytes", or the status name alone when no field was named.
std::string RefusalText(Status s, const Refusal& why);

// Parses a kind name ("mlp") or number; false if unknown.
bool ParseBlobKind(const std::string& s, BlobKind* kind);

}  // namespace hpe::tools
