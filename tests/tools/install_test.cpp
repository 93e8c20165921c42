// hpe install (tools/install): the check before anything is written, the
// A/B slots, rollback, and a process killed at every step of an install.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "engine/core/crc32.h"
#include "engine/pose/model_self_test.h"
#include "engine/pose/pose_model.h"
#include "tools/hpe/commands.h"
#include "tools/lib/slots/slots.h"
#include "tools/lib/cascade/haar_cascade.h"

namespace hpe::tools {
namespace {

namespace fs = std::filesystem;

std::vector<uint8_t> ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

void WriteBytes(const std::string& path, const std::vector<uint8_t>& b) {
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

// The payload's CRC in the header again after an edit (engine/core/blob.h).
void FixCrc(std::vector<uint8_t>* blob) {
  const uint32_t c = Crc32(std::span<const uint8_t>(blob->data() + 24, blob->size() - 24));
  for (int i = 0; i < 4; ++i) (*blob)[16 + i] = static_cast<uint8_t>(c >> (8 * i));
}

struct Outcome {
  int rc;
  std::string out, err;
};
Outcome Install(std::vector<std::string> args) {
  args.insert(args.begin(), "install");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  const int rc = RunInstall(static_cast<int>(argv.size()), argv.data());
  Outcome r{rc, testing::internal::GetCapturedStdout(), testing::internal::GetCapturedStderr()};
  return r;
}

class InstallTest : public testing::Test {
 protected:
  void SetUp() override {
    state_ = (fs::temp_directory_path() / ("hpe_install_" + std::to_string(getpid()) + "_" +
                                           testing::UnitTest::GetInstance()->current_test_info()->name()))
                 .string();
    fs::remove_all(state_);
    model_ = ReadBytes(HPE_TEST_DEFAULT_MODEL);
    ASSERT_GT(model_.size(), 1000u);
    // A second valid model: the same networks, one provenance character changed.
    other_ = model_;
    other_.back() = other_.back() == 'x' ? 'y' : 'x';
    FixCrc(&other_);
    WriteBytes(state_ + ".model.blob", model_);
    WriteBytes(state_ + ".other.blob", other_);
  }
  void TearDown() override {
    fs::remove_all(state_);
    for (const char* s : {".model.blob", ".other.blob", ".bad.blob"}) fs::remove(state_ + s);
  }
  std::string Current(const std::string& kind) const { return slots::CurrentSlot(state_ + "/" + kind); }
  std::vector<uint8_t> CurrentBytes(const std::string& kind) const {
    return ReadBytes(state_ + "/" + kind + "/" + Current(kind));
  }
  std::string state_;
  std::vector<uint8_t> model_, other_;
};

TEST_F(InstallTest, WritesTheOtherSlotEachTimeAndRollsBack) {
  Outcome r = Install({"model", state_ + ".model.blob", "--state-dir", state_});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("self-test passed on 12 built-in patterns"), std::string::npos) << r.out;
  EXPECT_EQ(Current("model"), "a.blob");
  r = Install({"model", state_ + ".other.blob", "--state-dir", state_});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("(slot a kept for --rollback)"), std::string::npos) << r.out;
  EXPECT_EQ(Current("model"), "b.blob");
  EXPECT_EQ(CurrentBytes("model"), other_);
  EXPECT_EQ(ReadBytes(state_ + "/model/a.blob"), model_);
  r = Install({"--rollback", "model", "--state-dir", state_});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(Current("model"), "a.blob");
  EXPECT_EQ(CurrentBytes("model"), model_);
  // A third install overwrites the slot not in use (b), never the current one.
  r = Install({"model", state_ + ".other.blob", "--state-dir", state_});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(Current("model"), "b.blob");
  EXPECT_EQ(ReadBytes(state_ + "/model/a.blob"), model_);
  // Calibration (SVS .ini, converted) and cascade (the default one).
  r = Install({"calib", HPE_TEST_EXAMPLE_INI, "--state-dir", state_});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("calibration for 640x480 images"), std::string::npos) << r.out;
  r = Install({"cascade", DefaultFrontalFaceCascadePath(), "--state-dir", state_});
  ASSERT_EQ(r.rc, 0) << r.err;
  r = Install({"--status", "--state-dir", state_});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("model    slot a: " + std::to_string(model_.size()) + " bytes"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("; slot b (current): "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("calib    slot a (current)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("cascade  slot a (current)"), std::string::npos) << r.out;
  // Rolling back to a slot that was never written is refused.
  r = Install({"--rollback", "calib", "--state-dir", state_});
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("no previous calib to roll back to"), std::string::npos) << r.err;
  EXPECT_EQ(Current("calib"), "a.blob");
}

TEST_F(InstallTest, RefusesBadBlobsAndKeepsTheCurrentSlot) {
  ASSERT_EQ(Install({"model", state_ + ".model.blob", "--state-dir", state_}).rc, 0);
  std::vector<uint8_t> corrupt = model_;
  corrupt[corrupt.size() / 2] ^= 0x40;
  std::vector<uint8_t> truncated(model_.begin(), model_.begin() + static_cast<std::ptrdiff_t>(model_.size() / 3));
  std::vector<uint8_t> wrong_version = model_;
  wrong_version[8] = 2;  // payload_version 2: not what this build reads
  std::vector<uint8_t> trailing = model_;
  trailing.push_back('\n');
  std::vector<uint8_t> wrong_kind = model_;
  wrong_kind[6] = 1;  // kind 1: a calibration
  // A model whose pan network ignores its input: w1 of the first network zeroed.
  std::vector<uint8_t> deaf = model_;
  const int hidden = deaf[24 + 20] | deaf[24 + 21] << 8, inputs = deaf[24 + 2] | deaf[24 + 3] << 8;
  const size_t w1 = 24 + 20 + 32 + static_cast<size_t>(11 * hidden);
  for (size_t i = 0; i < static_cast<size_t>(hidden) * inputs; ++i) deaf[w1 + i] = 0;
  FixCrc(&deaf);
  const struct {
    const char* name;
    const std::vector<uint8_t>& bytes;
    const char* reason;
  } cases[] = {
      {"corrupt", corrupt, "blob_bad_crc"},
      {"truncated", truncated, "blob_truncated"},
      {"wrong version", wrong_version, "blob_bad_version"},
      {"trailing bytes", trailing, "blob_trailing_bytes"},
      {"wrong kind", wrong_kind, "blob_bad_kind"},
      {"deaf network", deaf, "self-test: the same output for every pattern"},
  };
  for (const auto& c : cases) {
    WriteBytes(state_ + ".bad.blob", c.bytes);
    const Outcome r = Install({"model", state_ + ".bad.blob", "--state-dir", state_});
    EXPECT_EQ(r.rc, 1) << c.name;
    EXPECT_NE(r.err.find("refused, nothing changed"), std::string::npos) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.reason), std::string::npos) << c.name << ": " << r.err;
    EXPECT_EQ(Current("model"), "a.blob") << c.name;
    EXPECT_EQ(CurrentBytes("model"), model_) << c.name;
    EXPECT_FALSE(fs::exists(state_ + "/model/b.blob")) << c.name << ": nothing written";
  }
  // A calibration as a model, a model as a calibration: refused by kind.
  Outcome r = Install({"calib", state_ + ".model.blob", "--state-dir", state_});
  EXPECT_EQ(r.rc, 1);
  EXPECT_FALSE(fs::exists(state_ + "/calib/current"));
  r = Install({"frobnicate", state_ + ".model.blob", "--state-dir", state_});
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("KIND must be model, calib or cascade, not 'frobnicate'"), std::string::npos) << r.err;
  r = Install({"model", state_ + ".model.blob", "--check", "--state-dir", state_});
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("would install"), std::string::npos);
  EXPECT_FALSE(fs::exists(state_ + "/model/b.blob")) << "--check writes nothing";
}

// Kills (SIGKILL) a child in the middle of an install, before each step in
// turn, from an empty state and from one with a model installed. Afterwards
// `current` names a complete model that parses and passes its self-test (the
// old one, or the new one once the link was switched), or nothing at all when
// there was nothing before the switch; and the next install goes through.
// Under qemu-user a forked child cannot be relied on (qemu's own threads), so
// the cross builds stop the install in-process at the step instead: the same
// state, since Install does nothing more after a stop than a killed process.
TEST_F(InstallTest, KilledAtEveryStepLeavesAWorkingSlot) {
  const char* steps[] = {"write", "sync", "rename slot", "sync dir", "link", "switch", "sync switch"};
  static pose::PoseModel model;
  for (const bool had_one : {false, true}) {
    for (const char* stop_at : steps) {
      SCOPED_TRACE(std::string(had_one ? "installed before, " : "empty, ") + "killed before '" + stop_at + "'");
      fs::remove_all(state_);
      const std::string dir = state_ + "/model";
      std::string slot, err;
      if (had_one) {
        ASSERT_TRUE(slots::Install(dir, model_, nullptr, &slot, &err)) << err;
      }
#if HPE_TEST_UNDER_QEMU
      const slots::StepHook stop_here = [&](const char* step) { return std::string(step) != stop_at; };
      std::string s, e;
      ASSERT_FALSE(slots::Install(dir, other_, stop_here, &s, &e));
      EXPECT_NE(e.find(stop_at), std::string::npos) << e;
#else
      const pid_t pid = fork();
      ASSERT_GE(pid, 0);
      if (pid == 0) {
        const slots::StepHook kill_here = [&](const char* step) {
          if (std::string(step) == stop_at) raise(SIGKILL);
          return true;
        };
        std::string s, e;
        (void)slots::Install(dir, other_, kill_here, &s, &e);
        _exit(0);  // not reached for a step Install takes
      }
      int wst = 0;
      ASSERT_EQ(waitpid(pid, &wst, 0), pid);
      ASSERT_TRUE(WIFSIGNALED(wst) && WTERMSIG(wst) == SIGKILL) << "the child was killed at the step";
#endif
      const bool switched = std::string(stop_at) == "sync switch";
      const std::string cur = slots::CurrentSlot(dir);
      if (!had_one && !switched) {
        EXPECT_EQ(cur, "") << "nothing current: hpe run uses its default";
      } else {
        ASSERT_FALSE(cur.empty());
        const std::vector<uint8_t> bytes = ReadBytes(dir + "/" + cur);
        EXPECT_EQ(bytes, switched ? other_ : model_);
        model = pose::PoseModel{};
        ASSERT_EQ(model.Parse(bytes), Status::kOk);
        pose::ModelSelfTestReport rep;
        EXPECT_EQ(pose::SelfTestModel(model, &rep), Status::kOk);
      }
      // The next install recovers (stale temporaries replaced) and switches.
      ASSERT_TRUE(slots::Install(dir, other_, nullptr, &slot, &err)) << err;
      EXPECT_EQ(ReadBytes(dir + "/" + slots::CurrentSlot(dir)), other_);
    }
  }
}

TEST(ModelSelfTest, TheDefaultModelPassesAndAnUnparsedOneIsRefused) {
  const std::vector<uint8_t> blob = ReadBytes(HPE_TEST_DEFAULT_MODEL);
  static pose::PoseModel model;
  ASSERT_EQ(model.Parse(blob), Status::kOk);
  pose::ModelSelfTestReport rep;
  ASSERT_EQ(pose::SelfTestModel(model, &rep), Status::kOk) << pose::SelfTestFailureName(rep.failure);
  // The pan network's outputs over the built-in patterns span a real range.
  EXPECT_GT(rep.max_y_q15[0] - rep.min_y_q15[0], 1000);
  EXPECT_NE(rep.output_crc[0], 0u);
  static pose::PoseModel unparsed;
  EXPECT_EQ(pose::SelfTestModel(unparsed, &rep), Status::kNotInitialised);
}

}  // namespace
}  // namespace hpe::tools
