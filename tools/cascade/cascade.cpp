// hpe cascade IN.xml -o OUT.blob [--cpp OUT.cpp]: OpenCV Haar cascade XML ->
// the engine's integer cascade blob (engine/face/cascade.h).
#include <cstdio>
#include <string>
#include <vector>

#include "engine/face/cascade.h"
#include "tools/common/blob_file.h"
#include "tools/lib/cascade/haar_cascade.h"
#include "tools/common/cli.h"
#include "tools/hpe/commands.h"

namespace hpe::tools {

int RunCascade(int argc, char** argv) {
  std::string in, out, cpp, symbol = "kCascadeBlob";
  cli::Args args("hpe cascade", "IN.xml -o OUT.blob [--cpp OUT.cpp]",
                 "Converts an OpenCV Haar cascade (new or old XML layout, HAAR features, BOOST stages) "
                 "into the engine's cascade blob with integer thresholds and weights.");
  args.Positional("IN.xml", "OpenCV cascade, e.g. " + DefaultFrontalFaceCascadePath(), &in);
  args.Option("--output", "OUT.blob", "blob to write", &out);
  args.Alias("-o", "--output");
  args.Option("--cpp", "OUT.cpp", "also write the blob as C++ source for the firmware", &cpp);
  args.Option("--symbol", "NAME", "C++ symbol of --cpp (default kCascadeBlob)", &symbol);
  if (auto rc = args.Parse(argc, argv)) return *rc;
  if (!IsCIdentifier(symbol)) return args.UsageError("--symbol must be a C identifier (not a keyword): " + symbol);
  if (out.empty() && cpp.empty()) return args.UsageError("give -o OUT.blob and/or --cpp OUT.cpp");

  std::vector<uint8_t> bytes;
  std::string err;
  if (!cli::ReadFile(in, &bytes, &err)) {
    std::fprintf(stderr, "hpe cascade: %s\n", err.c_str());
    return cli::kExitFailure;
  }
  std::vector<uint8_t> blob;
  CascadeConversion info;
  if (!CascadeXmlToBlob(std::string(bytes.begin(), bytes.end()), &blob, &err, &info)) {
    std::fprintf(stderr, "hpe cascade: %s: %s\n", in.c_str(), err.c_str());
    return cli::kExitFailure;
  }
  // The engine's own parser must accept what we wrote.
  static face::Cascade check;
  const Status s = face::LoadCascadeBlob(blob, &check);
  if (s != Status::kOk) {
    std::fprintf(stderr, "hpe cascade: internal error: the engine refuses the converted blob (%s)\n",
                 StatusName(s));
    return cli::kExitFailure;
  }
  cli::OutputSet outputs;  // -o and --cpp: both or neither
  if (!out.empty() && !outputs.Add(out, blob, &err)) {
    std::fprintf(stderr, "hpe cascade: %s\n", err.c_str());
    return cli::kExitFailure;
  }
  if (!cpp.empty()) {
    const std::string src = BlobToCpp(blob, symbol, in);
    if (!outputs.Add(cpp, std::vector<uint8_t>(src.begin(), src.end()), &err)) {
      std::fprintf(stderr, "hpe cascade: %s\n", err.c_str());
      return cli::kExitFailure;
    }
  }
  if (!outputs.Commit(&err)) {
    std::fprintf(stderr, "hpe cascade: %s\n", err.c_str());
    return cli::kExitFailure;
  }
  std::printf("cascade: %dx%d window, %d stages, %zu trees, %zu nodes, %d features, %s%s\n",
              check.window_width, check.window_height, check.stage_count, info.trees, info.nodes,
              check.feature_count, check.stumps_only ? "stumps" : "trees", "");
  std::printf("fixed point: node thresholds Q%d (x nf in Q%d), leaves and stage thresholds Q%d, "
              "weight multiplier <= %d; blob %zu bytes\n",
              info.node_frac_bits, face::kNfFracBits, info.leaf_frac_bits, info.max_weight_multiplier, blob.size());
  return cli::kExitOk;
}

}  // namespace hpe::tools
