// hpe install: puts a model, calibration or cascade on the board without
// risking it: the file is checked as the engine will load it, written into
// the slot not in use, and only then made current (tools/lib/slots/slots.h).
#include <cstdio>
#include <string>
#include <vector>

#include "engine/core/blob.h"
#include "engine/core/crc32.h"
#include "engine/face/cascade.h"
#include "engine/pose/model_self_test.h"
#include "engine/pose/pose_model.h"
#include "engine/stereo/calibration.h"
#include "tools/common/blob_file.h"
#include "tools/common/cli.h"
#include "tools/hpe/commands.h"
#include "tools/lib/slots/slots.h"
#include "tools/lib/calib/calib_file.h"
#include "tools/lib/cascade/haar_cascade.h"

namespace hpe::tools {
namespace {

// Checks `blob` as a KIND the way hpe run loads it. *what: one line about
// it. False with the reason in *error.
bool CheckBlob(const std::string& kind, const std::vector<uint8_t>& blob, std::string* what, std::string* error) {
  char line[160];
  if (kind == "model") {
    static pose::PoseModel model;  // large (the networks' fixed arrays)
    model = pose::PoseModel{};
    Refusal why;
    Status st = model.Parse(blob, &why);
    if (st != Status::kOk) {
      *error = std::string("not a pose model this build runs: ") + RefusalText(st, why);
      return false;
    }
    pose::ModelSelfTestReport rep;
    st = pose::SelfTestModel(model, &rep);
    if (st != Status::kOk) {
      *error = std::string("the model fails its self-test: ") + pose::SelfTestFailureName(rep.failure) + " (" +
               pose::PoseAngleName(rep.network) + " network" +
               (rep.pattern >= 0 ? ", built-in pattern " + std::to_string(rep.pattern) : std::string()) +
               (rep.failure == pose::SelfTestFailure::kRunFailed ? std::string(": ") + StatusName(rep.run_status)
                                                                  : std::string()) +
               ")";
      return false;
    }
    std::snprintf(line, sizeof line, "pose model, %d inputs, self-test passed on %d built-in patterns", model.inputs(),
                  pose::kSelfTestPatterns);
  } else if (kind == "calib") {
    static stereo::Calibration calib;
    Refusal why;
    const Status st = stereo::ParseCalibrationBlob(blob, &calib, &why);
    if (st != Status::kOk) {
      *error = std::string("not a calibration this build reads: ") + RefusalText(st, why);
      return false;
    }
    std::snprintf(line, sizeof line, "calibration for %dx%d images", calib.width, calib.height);
  } else {
    static face::Cascade cascade;
    Refusal why;
    const Status st = face::LoadCascadeBlob(blob, &cascade, &why);
    if (st != Status::kOk) {
      *error = std::string("not a cascade this build reads: ") + RefusalText(st, why);
      return false;
    }
    std::snprintf(line, sizeof line, "face cascade");
  }
  *what = line;
  return true;
}

// The file as blob bytes: a calibration may be SVS .ini text, a cascade
// OpenCV XML where this build reads XML (converted as hpe calib / hpe
// cascade do); a model must be a blob.
bool ReadAsBlob(const std::string& kind, const std::string& path, std::vector<uint8_t>* blob, std::string* error) {
  if (kind == "calib") return calib::LoadCalibrationFileAsBlob(path, blob, error);
  if (kind == "cascade") return LoadCascadeFileAsBlob(path, blob, error);
  return cli::ReadFile(path, blob, error);
}

std::string Hex(uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "%08x", v);
  return b;
}

void PrintStatus(const std::string& state_dir) {
  for (const char* kind : {"model", "calib", "cascade"}) {
    const std::string dir = state_dir + "/" + kind, cur = slots::CurrentSlot(dir);
    std::printf("%-8s", kind);
    if (cur.empty()) {
      std::printf(" none installed (hpe run uses its default)\n");
      continue;
    }
    for (const char* slot_name : {"a.blob", "b.blob"}) {
      const std::string slot = slot_name;
      std::vector<uint8_t> bytes;
      std::string err, what;
      const bool read = cli::ReadFile(dir + "/" + slot, &bytes, &err);
      const bool ok = read && CheckBlob(kind, bytes, &what, &err);
      std::printf("%s slot %s%s: %s", slot == "a.blob" ? "" : ";", slot.substr(0, 1).c_str(), slot == cur ? " (current)" : "",
                  !read ? "empty" : ok ? (std::to_string(bytes.size()) + " bytes, crc " + Hex(Crc32(bytes))).c_str()
                                       : ("broken: " + err).c_str());
    }
    std::printf("\n");
  }
}

}  // namespace

int RunInstall(int argc, char** argv) {
  std::string kind, file, state_dir = "/var/lib/hpe";
  bool rollback = false, status = false, check_only = false;
  cli::Args args("hpe install", "model|calib|cascade FILE | --rollback KIND | --status [options]",
                 "Installs a pose model (hpe train), a calibration (hpe calib, or an SVS .ini) or a face cascade\n"
                 "(hpe cascade) on the board, where hpe run --state-dir finds it. The file is checked first as\n"
                 "the engine will load it (container, CRC, kind, version, sizes against this build; a model\n"
                 "also runs its self-test on built-in patterns) and refused with the reason if it fails; it is\n"
                 "then written into the slot not in use (A/B, under DIR/KIND/) and made current by renaming\n"
                 "a link, so a power cut at any point leaves a working slot and the previous one is kept.\n"
                 "The running service picks it up on SIGHUP (systemctl reload hpe) and keeps the files it\n"
                 "runs on if the new ones fail to load.");
  args.Positional("KIND", "model, calib or cascade", &kind, false);
  args.Positional("FILE", "the file to install", &file, false);
  args.Option("--state-dir", "DIR", "where the slots are", &state_dir);
  args.Flag("--rollback", "make the other slot of KIND current again (checked first)", &rollback);
  args.Flag("--status", "list each kind's slots, which is current, and whether each passes the check", &status);
  args.Flag("--check", "check FILE as install would, install nothing", &check_only);
  if (auto rc = args.Parse(argc, argv)) return *rc;
  if (state_dir.empty()) return args.UsageError("--state-dir must name a directory");
  if (status) {
    if (!kind.empty() || rollback || check_only) return args.UsageError("--status takes no KIND, FILE or other mode");
    PrintStatus(state_dir);
    return cli::kExitOk;
  }
  if (!slots::IsKind(kind)) {
    return args.UsageError(kind.empty() ? "KIND is missing (model, calib or cascade)"
                                        : "KIND must be model, calib or cascade, not '" + kind + "'");
  }
  const std::string dir = state_dir + "/" + kind;
  std::string err, what;
  if (rollback) {
    if (!file.empty() || check_only) return args.UsageError("--rollback takes KIND only");
    const std::string cur = slots::CurrentSlot(dir);
    if (cur.empty()) {
      std::fprintf(stderr, "hpe install: no %s installed under %s: nothing to roll back\n", kind.c_str(), dir.c_str());
      return cli::kExitFailure;
    }
    const std::string other = slots::OtherSlot(cur);
    std::vector<uint8_t> bytes;
    if (!cli::ReadFile(dir + "/" + other, &bytes, &err)) {
      std::fprintf(stderr, "hpe install: no previous %s to roll back to: %s\n", kind.c_str(), err.c_str());
      return cli::kExitFailure;
    }
    if (!CheckBlob(kind, bytes, &what, &err)) {
      std::fprintf(stderr, "hpe install: the previous %s (%s/%s) is refused, %s stays current: %s\n", kind.c_str(),
                   dir.c_str(), other.c_str(), cur.c_str(), err.c_str());
      return cli::kExitFailure;
    }
    if (!slots::Switch(dir, other, nullptr, &err)) {
      std::fprintf(stderr, "hpe install: %s\n", err.c_str());
      return cli::kExitFailure;
    }
    std::printf("hpe install: %s rolled back to slot %s (%s); reload the service (systemctl reload hpe)\n",
                kind.c_str(), other.substr(0, 1).c_str(), what.c_str());
    return cli::kExitOk;
  }
  if (file.empty()) return args.UsageError("FILE is missing");
  std::vector<uint8_t> blob;
  if (!ReadAsBlob(kind, file, &blob, &err) || !CheckBlob(kind, blob, &what, &err)) {
    std::fprintf(stderr, "hpe install: %s refused, nothing changed: %s\n", file.c_str(), err.c_str());
    return cli::kExitFailure;
  }
  if (check_only) {
    std::printf("hpe install: %s: %s, %zu bytes, crc %s: would install\n", file.c_str(), what.c_str(), blob.size(),
                Hex(Crc32(blob)).c_str());
    return cli::kExitOk;
  }
  const std::string previous = slots::CurrentSlot(dir);
  std::string slot;
  if (!slots::Install(dir, blob, nullptr, &slot, &err)) {
    std::fprintf(stderr, "hpe install: %s\n", err.c_str());
    return cli::kExitFailure;
  }
  std::printf("hpe install: %s: %s, %zu bytes, crc %s: installed into %s/%s%s; reload the service (systemctl "
              "reload hpe)\n",
              file.c_str(), what.c_str(), blob.size(), Hex(Crc32(blob)).c_str(), dir.c_str(), slot.c_str(),
              previous.empty() ? "" : (" (slot " + previous.substr(0, 1) + " kept for --rollback)").c_str());
  return cli::kExitOk;
}

}  // namespace hpe::tools
