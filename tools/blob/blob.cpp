// hpe blob: inspect / check / pack blobs, emit them as C++ for the firmware.
#include <cstdio>
#include <string>
#include <vector>

#include "engine/core/blob.h"
#include "engine/core/crc32.h"
#include "engine/face/cascade.h"
#include "engine/pose/pose_model.h"
#include "engine/stereo/calibration.h"
#include "tools/common/blob_file.h"
#include "tools/common/cli.h"
#include "tools/common/pose_model.h"
#include "tools/hpe/commands.h"

namespace hpe::tools {
namespace {

// The payload version this build's parser of `kind` reads; 0: no engine
// parser checks one (kalman, skin_model, test_vector); -1: not a kind.
int PayloadVersionThisBuildReads(BlobKind kind) {
  switch (kind) {
    case BlobKind::kCalibration: return stereo::kCalibrationPayloadVersion;
    case BlobKind::kCascade: return face::kCascadePayloadVersion;
    case BlobKind::kMlp: return pose::kPoseModelPayloadVersion;
    case BlobKind::kKalman:
    case BlobKind::kSkinModel:
    case BlobKind::kTestVector: return 0;
    case BlobKind::kAny: break;
  }
  return -1;
}

}  // namespace

int RunBlob(int argc, char** argv) {
  std::string action, file, output, symbol = "hpe_blob", kind_name;
  uint32_t version = 1;
  cli::Args args("hpe blob", "ACTION FILE [options]",
                 "Actions:\n"
                 "  info FILE                      parse FILE, print kind, versions, size and CRC\n"
                 "                                 (exit 1 with the parser's status if malformed, and\n"
                 "                                 after the facts if the engine would refuse it: an\n"
                 "                                 unknown kind, a payload version it does not read,\n"
                 "                                 bytes after the blob)\n"
                 "  cpp FILE -o OUT.cpp [--symbol NAME]\n"
                 "                                 emit the blob as a C++ array to link into the firmware\n"
                 "  pack PAYLOAD -o OUT --kind KIND [--version N]\n"
                 "                                 wrap a raw payload file in a blob header\n"
                 "KIND: calibration, cascade, mlp, kalman, skin_model, test_vector.");
  args.Positional("ACTION", "info | cpp | pack", &action);
  args.Positional("FILE", "blob (info, cpp) or raw payload (pack)", &file);
  args.Option("--output", "FILE", "output file (cpp, pack)", &output);
  args.Alias("-o", "--output");
  args.Option("--symbol", "NAME", "C++ symbol for cpp", &symbol);
  args.Option("--kind", "KIND", "blob kind for pack", &kind_name);
  args.Option("--version", "N", "payload format version for pack", &version, 1, 65535);
  if (auto rc = args.Parse(argc, argv)) return *rc;

  std::vector<uint8_t> bytes;
  std::string err;
  if (!cli::ReadFile(file, &bytes, &err)) {
    std::fprintf(stderr, "hpe blob: %s\n", err.c_str());
    return cli::kExitFailure;
  }
  if (action == "pack") {
    BlobKind kind{};
    if (!ParseBlobKind(kind_name, &kind)) return args.UsageError("--kind must name a blob kind");
    if (output.empty()) return args.UsageError("pack needs -o OUT");
    if (!WriteBlobFile(output, kind, static_cast<uint16_t>(version), bytes, &err)) {
      std::fprintf(stderr, "hpe blob: %s\n", err.c_str());
      return cli::kExitFailure;
    }
    return cli::kExitOk;
  }
  if (action != "info" && action != "cpp") return args.UsageError("unknown action '" + action + "'");
  BlobView view;
  const Status st = ParseBlob(bytes, BlobKind::kAny, kAnyPayloadVersion, &view);
  if (st != Status::kOk) {
    std::fprintf(stderr, "hpe blob: %s is not a valid blob: %s\n", file.c_str(), StatusName(st));
    return cli::kExitFailure;
  }
  if (action == "info") {
    std::printf("file:             %s\n", file.c_str());
    std::printf("kind:             %s (%u)\n", BlobKindName(view.kind), static_cast<unsigned>(view.kind));
    std::printf("container:        version %u\n", kBlobContainerVersion);
    std::printf("payload version:  %u\n", view.payload_version);
    std::printf("payload bytes:    %zu\n", view.payload.size());
    std::printf("payload crc32:    0x%08x (verified)\n", Crc32(view.payload));
    if (view.total_bytes != bytes.size()) {
      std::printf("trailing bytes:   %zu after the blob\n", bytes.size() - view.total_bytes);
    }
    if (view.kind == BlobKind::kMlp) {
      std::fputs(DescribePoseModel(std::span<const uint8_t>(bytes.data(), view.total_bytes)).c_str(), stdout);
    }
    // What the engine would refuse, after the facts above.
    const int reads = PayloadVersionThisBuildReads(view.kind);
    std::string verdict;
    if (reads < 0) {
      verdict = "kind " + std::to_string(static_cast<unsigned>(view.kind)) + " is not one this build knows";
    } else if (reads > 0 && view.payload_version != reads) {
      verdict = std::string(BlobKindName(view.kind)) + " payload version " + std::to_string(view.payload_version) +
                ": this build reads version " + std::to_string(reads);
    } else if (view.total_bytes != bytes.size()) {
      verdict = std::to_string(bytes.size() - view.total_bytes) + " trailing bytes after the blob";
    }
    if (!verdict.empty()) {
      std::fprintf(stderr, "hpe blob: %s: the engine refuses it: %s\n", file.c_str(), verdict.c_str());
      return cli::kExitFailure;
    }
    return cli::kExitOk;
  }
  if (output.empty()) return args.UsageError("cpp needs -o OUT.cpp");
  if (!IsCIdentifier(symbol)) return args.UsageError("--symbol must be a C identifier (not a keyword): " + symbol);
  const std::vector<uint8_t> blob(bytes.begin(), bytes.begin() + static_cast<ptrdiff_t>(view.total_bytes));
  const std::string src = BlobToCpp(blob, symbol, file);
  if (!cli::WriteFileAtomic(output, src.data(), src.size(), &err)) {
    std::fprintf(stderr, "hpe blob: %s\n", err.c_str());
    return cli::kExitFailure;
  }
  return cli::kExitOk;
}

}  // namespace hpe::tools
