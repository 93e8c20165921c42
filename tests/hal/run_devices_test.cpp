// `hpe run` on the board's devices, emulated in-process with umockdev:
//   - usb: the UVC stereo camera (uvc_emulator.h) streaming frames that
//     `hpe synth --distort --raw` rendered (raw, unrectified, Bayer, IIDC byte
//     order), its calibration read from the camera; unplugged and replugged
//     in the middle of the run;
//   - gpio: the looking line and the status LED on the emulated gpiochip
//     (gpiochip_emulator.h), driven frame by frame from a dataset replay.
// One executable per device (the CTest label), built from this file with
// HPE_RUN_TEST_USB or HPE_RUN_TEST_GPIO. Skips where umockdev cannot run.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/hal/umockdev_active.h"
#include "tools/common/dataset.h"
#include "tools/common/image_io.h"
#include "tools/hpe/commands.h"
#if defined(HPE_RUN_TEST_USB)
#include <signal.h>
#include <unistd.h>

#include "tests/hal/uvc_emulator.h"
#include "tools/lib/slots/slots.h"
#else
#include "tests/hal/gpiochip_emulator.h"
#endif

namespace hpe {
namespace {

using test::UmockdevActive;

int Hpe(int (*cmd)(int, char**), std::vector<std::string> args) {
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  return cmd(static_cast<int>(argv.size()), argv.data());
}

// A small rendered sequence: one person seated 1.2 to 1.6 m away, `frames`
// frames (with `empty` frames of the room alone before and after), at
// `size` (the GPIO test's scenes are small: it is slow under ASan).
std::string RenderSet(const std::string& name, bool distort_raw, int empty = 0, int frames = 8,
                      const std::string& size = "640x480") {
  const std::string dir = (std::filesystem::temp_directory_path() / ("hpe_run_devices_" + name)).string();
  std::filesystem::remove_all(dir);
  std::vector<std::string> a = {"synth",   "-o",  dir,  "--scenario", "portrait", "--persons", "1",
                                "--frames", std::to_string(frames), "--size", size, "--distance", "1200:1600",
                                "--seed",   "7201", "--quiet", "--empty", std::to_string(empty)};
  if (distort_raw) {
    a.push_back("--distort");
    a.push_back("--raw");
  }
  EXPECT_EQ(Hpe(tools::RunSynth, a), 0);
  return dir;
}

[[maybe_unused]] std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::vector<std::string> Fields(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream in(line);
  for (std::string x; std::getline(in, x, ',');) f.push_back(x);
  if (!line.empty() && line.back() == ',') f.push_back("");
  return f;
}

#if defined(HPE_RUN_TEST_USB)

std::vector<uint8_t> ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

// The emulated camera streaming a rendered set's raw frames (640x480, 25 fps)
// with the set's calib.ini (raw: with the remap tables' distortion) in its
// calibration area. The rendered raw frames are IIDC-ordered (byte 2i right,
// 2i+1 left); the emulated camera calls its format YUY2 (left on 2i), so runs
// on it pass --usb-swap.
bool CameraOfRawSet(const std::string& dir, const dataset::Dataset& ds, test::EmulatorConfig* ec) {
  ec->width = 640;
  ec->height = 480;
  ec->frame_interval_us = 40000;
  for (const dataset::FrameRecord& f : ds.frames) {
    ec->frames.push_back(ReadBytes(dir + "/raw/" + std::filesystem::path(f.left).stem().string() + ".raw"));
    if (ec->frames.back().size() != 640u * 480u * 2u) {
      ADD_FAILURE() << "raw frame of " << f.left << ": " << ec->frames.back().size() << " bytes";
      return false;
    }
  }
  const std::vector<uint8_t> ini = ReadBytes(ds.calib_ini);
  ec->calibration.assign(ini.begin(), ini.end());
  return !ini.empty();
}

TEST(RunUsb, RawDistortedStreamWithTheCamerasCalibrationSurvivesUnplugAndReplug) {
  if (!UmockdevActive()) GTEST_SKIP() << "umockdev preload not active: the emulated camera cannot run";
  const std::string dir = RenderSet("usb", true);
  dataset::Dataset ds;
  std::string err;
  ASSERT_TRUE(dataset::ReadDataset(dir, &ds, &err)) << err;
  test::EmulatorConfig ec;
  ASSERT_TRUE(CameraOfRawSet(dir, ds, &ec));
  test::UvcEmulator emu(ec);
  ASSERT_TRUE(emu.ok());

  std::atomic<bool> done{false};
  std::thread plug([&] {
    while (!done && emu.frames_started() < 14) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (done) return;
    emu.Unplug();
    std::this_thread::sleep_for(std::chrono::milliseconds(600));
    emu.Replug();
  });
  const std::string csv = dir + "/usb.csv";
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  const int rc = Hpe(tools::RunRun, {"run", "--source", "usb:1209:4850", "--usb-swap", "--usb-bayer", "--frames", "30",
                              "--grab-timeout-ms", "300", "-o", csv});
  const std::string out = testing::internal::GetCapturedStdout();
  const std::string log = testing::internal::GetCapturedStderr();
  done = true;
  plug.join();
  ASSERT_EQ(rc, 0) << log;
  EXPECT_NE(log.find("calibration read from the camera"), std::string::npos) << log;
  EXPECT_NE(log.find("the camera is gone"), std::string::npos) << log;
  EXPECT_NE(log.find("the camera is back (reconnect 1)"), std::string::npos) << log;
  EXPECT_TRUE(std::regex_search(log, std::regex("30 frames from the USB camera \\(640x480")) ) << log;
  EXPECT_TRUE(std::regex_search(log, std::regex("1 unplugged, 1 reconnects"))) << log;

  // Per-frame lines as for the demo: the header, then 30 frames.
  const std::vector<std::string> lines = Lines(out);
  ASSERT_EQ(lines.size(), 31u) << out;
  EXPECT_EQ(lines[0].rfind("frame,time_us,status,source,head_x", 0), 0u);
  // The head: found in nearly every frame (the person is in every one), on
  // the person's head: inside the union of the true head boxes of the
  // rendered frames (the stream cycles through them).
  int x0 = 640, y0 = 480, x1 = 0, y1 = 0;
  for (const dataset::FrameRecord& f : ds.frames) {
    io::Image m;
    ASSERT_TRUE(io::ReadPnm(f.mask, &m, &err, 1)) << err;
    for (int y = 0; y < m.height; ++y)
      for (int x = 0; x < m.width; ++x)
        if (m.pixels[static_cast<size_t>(y) * m.width + x] >= 128) {
          x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
        }
  }
  int found = 0, on_head = 0;
  int64_t last_time = -1;
  for (size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> f = Fields(lines[i]);
    ASSERT_GE(f.size(), 27u) << lines[i];
    EXPECT_EQ(f[0], std::to_string(i - 1));  // live frames are numbered as delivered
    const int64_t t = std::stoll(f[1]);
    EXPECT_GT(t, last_time);
    last_time = t;
    if (f[4].empty()) continue;
    ++found;
    const int cx = std::stoi(f[4]) + std::stoi(f[6]) / 2, cy = std::stoi(f[5]) + std::stoi(f[7]) / 2;
    on_head += cx >= x0 && cx <= x1 && cy >= y0 && cy <= y1;
  }
  std::printf("[ usb run: head found in %d of 30 frames, %d on the true head ]\n%s", found, on_head, log.c_str());
  EXPECT_GE(found, 27);
  EXPECT_EQ(on_head, found);
  EXPECT_TRUE(std::filesystem::exists(csv));
}

// The service's own command line (toolchains/package/hpe.service's
// ExecStart, with the packaged hpe.conf) against the emulated camera: it
// starts, logs one status line a second, reloads on SIGHUP (a good model in
// the slot: taken; a broken one: refused, the run goes on), and stops cleanly
// on SIGTERM with its summary.
TEST(RunUsb, TheServiceStartsReloadsOnSighupAndStopsOnSigterm) {
  if (!UmockdevActive()) GTEST_SKIP() << "umockdev preload not active: the emulated camera cannot run";
  const std::string dir = RenderSet("service", true);
  dataset::Dataset ds;
  std::string err;
  ASSERT_TRUE(dataset::ReadDataset(dir, &ds, &err)) << err;
  test::EmulatorConfig ec;
  ASSERT_TRUE(CameraOfRawSet(dir, ds, &ec));
  test::UvcEmulator emu(ec);
  ASSERT_TRUE(emu.ok());

  // ExecStart, word by word, with the repository's hpe.conf for /etc/hpe/hpe.conf.
  const std::string pkg = std::string(HPE_TEST_SOURCE_DIR) + "/toolchains/package";
  std::ifstream unit(pkg + "/hpe.service");
  std::string line, exec;
  while (std::getline(unit, line)) {
    if (line.rfind("ExecStart=", 0) == 0) exec = line.substr(10);
  }
  ASSERT_EQ(exec.rfind("/usr/bin/hpe run ", 0), 0u) << exec;
  std::vector<std::string> args;
  std::istringstream words(exec.substr(std::string("/usr/bin/hpe ").size()));
  for (std::string w; words >> w;) args.push_back(w == "/etc/hpe/hpe.conf" ? pkg + "/hpe.conf" : w);
  // The board: this camera's byte order and colour head; the slots in a temporary state directory.
  const std::string state = dir + "/state";
  for (const char* a : {"--usb-swap", "--usb-bayer"}) args.push_back(a);
  args.push_back("--state-dir");
  args.push_back(state);
  args.push_back("--grab-timeout-ms");
  args.push_back("300");

  std::atomic<bool> done{false};
  std::thread operator_thread([&] {
    const auto wait_frames = [&](uint64_t n) {
      while (!done && emu.frames_started() < n) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    };
    std::string slot, e;
    wait_frames(30);
    if (done) return;
    (void)tools::slots::Install(state + "/model", ReadBytes(HPE_TEST_DEFAULT_MODEL), nullptr, &slot, &e);
    kill(getpid(), SIGHUP);
    wait_frames(50);
    std::vector<uint8_t> broken = ReadBytes(HPE_TEST_DEFAULT_MODEL);
    broken[broken.size() / 2] ^= 1;  // a bad CRC, in the slot without hpe install's check
    (void)tools::slots::Install(state + "/model", broken, nullptr, &slot, &e);
    kill(getpid(), SIGHUP);
    wait_frames(80);
    kill(getpid(), SIGTERM);
  });
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  const auto started = std::chrono::steady_clock::now();
  const int rc = Hpe(tools::RunRun, args);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const std::string out = testing::internal::GetCapturedStdout();
  const std::string log = testing::internal::GetCapturedStderr();
  done = true;
  operator_thread.join();
  ASSERT_EQ(rc, 0) << log;
  EXPECT_EQ(out, "") << "--quiet: nothing per frame";
  EXPECT_NE(log.find("calibration read from the camera"), std::string::npos) << log;
  EXPECT_TRUE(std::regex_search(log, std::regex("hpe run: reloaded: calibration the camera's calibration, cascade [^,]+, "
                                                "pose model " + state + "/model/current\n")))
      << log;
  EXPECT_NE(log.find("hpe run: reload refused, running on the previous files: pose model " + state +
                     "/model/current refused: blob_bad_crc"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("1 reloads (SIGHUP), 1 refused"), std::string::npos) << log;
  EXPECT_NE(log.find("; stopped by a signal"), std::string::npos) << log;
  // One status line a second (status_every = 1 in hpe.conf), not one per
  // frame: the run lasts at least 80 frames of 40 ms (the camera's pace), so
  // at least 2 lines, and never more than one per second it ran (a bound by
  // construction, whatever the machine's speed: no timing threshold).
  int status_lines = 0;
  for (const std::string& l : Lines(log)) status_lines += l.rfind("hpe run: status: ", 0) == 0;
  EXPECT_GE(status_lines, 2) << log;
  EXPECT_LE(status_lines, static_cast<int>(seconds)) << seconds << " s\n" << log;
  EXPECT_TRUE(std::regex_search(log, std::regex("hpe run: status: [0-9]+ frames, [0-9.]+ fps, (tracking|searching|no_person)")))
      << log;
  std::printf("%s", log.c_str());
}

// `hpe calib usb:VID:PID` converts the text the camera stores exactly as
// `hpe calib FILE` converts the same text from a file.
TEST(RunUsb, CalibFromTheCameraEqualsCalibFromTheFile) {
  if (!UmockdevActive()) GTEST_SKIP() << "umockdev preload not active: the emulated camera cannot run";
  const std::string dir = RenderSet("calib", true, 0, 1);  // for its calib.ini
  test::EmulatorConfig ec;
  ec.width = 640;
  ec.height = 480;
  const std::vector<uint8_t> ini = ReadBytes(dir + "/calib.ini");
  ec.calibration.assign(ini.begin(), ini.end());
  test::UvcEmulator emu(ec);
  ASSERT_TRUE(emu.ok());
  testing::internal::CaptureStdout();
  ASSERT_EQ(Hpe(tools::RunCalib, {"calib", "usb:1209:4850", "-o", dir + "/camera.blob", "--save-text",
                                  dir + "/camera.ini"}),
            0);
  ASSERT_EQ(Hpe(tools::RunCalib, {"calib", dir + "/calib.ini", "-o", dir + "/file.blob"}), 0);
  testing::internal::GetCapturedStdout();
  EXPECT_EQ(ReadBytes(dir + "/camera.ini"), ini);
  const std::vector<uint8_t> from_camera = ReadBytes(dir + "/camera.blob");
  EXPECT_GT(from_camera.size(), 2u * 4 * 640 * 480);  // raw camera: two remap tables
  EXPECT_EQ(from_camera, ReadBytes(dir + "/file.blob"));
}

TEST(RunUsb, ClearErrorsWithoutACameraOrACalibration) {
  if (!UmockdevActive()) GTEST_SKIP() << "umockdev preload not active: the emulated camera cannot run";
  {
    test::EmulatorConfig ec;  // no stored calibration: the vendor request stalls
    ec.width = 640;
    ec.height = 480;
    test::UvcEmulator emu(ec);
    ASSERT_TRUE(emu.ok());
    testing::internal::CaptureStderr();
    EXPECT_EQ(Hpe(tools::RunRun, {"run", "--source", "usb:1209:4850", "--frames", "3"}), 1);
    const std::string log = testing::internal::GetCapturedStderr();
    EXPECT_NE(log.find("the camera offers no stored calibration"), std::string::npos) << log;
    EXPECT_NE(log.find("pass --calib FILE"), std::string::npos) << log;
  }
  testing::internal::CaptureStderr();
  EXPECT_EQ(Hpe(tools::RunRun, {"run", "--source", "usb:1209:4851", "--frames", "3"}), 1);  // another product id
  const std::string log = testing::internal::GetCapturedStderr();
  EXPECT_NE(log.find("cannot be opened: no_device"), std::string::npos) << log;
  testing::internal::CaptureStderr();
  EXPECT_EQ(Hpe(tools::RunRun, {"run", "--source", "usb:12:4850"}), 2);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("usb:VID:PID"), std::string::npos);
}

#else  // HPE_RUN_TEST_GPIO

TEST(RunGpio, LookingLineAndLedFollowTheRunOnTheEmulatedChip) {
  if (!UmockdevActive()) GTEST_SKIP() << "umockdev preload not active: the emulated gpiochip cannot run";
  // The room alone for 9 frames (0.6 s) before and after the person, at 320x240.
  const std::string dir = RenderSet("gpio", false, 9, 6, "320x240");
  test::GpioChipEmulator chip;
  ASSERT_TRUE(chip.ok());
  const std::string csv = dir + "/gpio.csv";
  testing::internal::CaptureStderr();
  // No pose model: the looking line follows the tracking flag.
  const int rc = Hpe(tools::RunRun, {"run", "--source", dir, "--quiet", "--no-pose", "--gpio-chip", "/dev/gpiochip0",
                                     "--looking-line", "3", "--led-line", "6", "-o", csv});
  const std::string log = testing::internal::GetCapturedStderr();
  ASSERT_EQ(rc, 0) << log;
  // Requested once at start-up, by hpe.
  EXPECT_EQ(chip.requests(3), 1);
  EXPECT_EQ(chip.requests(6), 1);
  EXPECT_EQ(chip.consumer(3), "hpe");
  // The outputs the run implies, replayed from the CSV through the
  // hysteresis rules: the LED is on while tracking (off without a person);
  // the looking line is on once looking held for 200 ms, off after 500 ms
  // without.
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  bool line_on = false, raw = false, first = true;
  int64_t since = 0;
  std::string status, last_status;
  int changes = 0;
  bool led = false;
  int64_t searching_since = 0;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = Fields(line);
    const int64_t t = std::stoll(f[1]);
    const bool looking = f[2] == "tracking";
    status = f[2];
    if (status == "searching" && last_status != "searching") searching_since = t;
    last_status = status;
    led = status == "tracking" || (status == "searching" && (t - searching_since) % 1000000 < 500000);
    if (first || looking != raw) {
      raw = looking;
      since = t;
      first = false;
    }
    const bool next = raw ? (t - since >= 200000 ? true : line_on) : (t - since >= 500000 ? false : line_on);
    changes += next != line_on;
    line_on = next;
  }
  std::printf("[ gpio run: looking line %d changes, %s at the end; LED %s (last status %s) ]\n", changes,
              line_on ? "on" : "off", led ? "on" : "off", status.c_str());
  EXPECT_EQ(changes, 2);  // on while the person is tracked, off 0.5 s after they left
  EXPECT_EQ(chip.value(3), line_on);
  EXPECT_EQ(chip.value(6), led);
  EXPECT_EQ(chip.writes(3), 1 + changes);  // the first write, then one per change
  EXPECT_NE(log.find("GPIO /dev/gpiochip0: looking line 3"), std::string::npos) << log;
  // The same lines from a board file (hpe run --board).
  const std::string board = dir + "/board.txt";
  {
    std::ofstream f(board);
    f << "# test robot\ngpio_chip = /dev/gpiochip0\nlooking_line = 3\nled_line = 6\n";
  }
  testing::internal::CaptureStderr();
  EXPECT_EQ(Hpe(tools::RunRun, {"run", "--source", dir, "--quiet", "--no-pose", "--frames", "3", "--board", board}), 0);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("GPIO /dev/gpiochip0: looking line 3"), std::string::npos);
  EXPECT_EQ(chip.requests(3), 2);
  EXPECT_EQ(chip.requests(6), 2);
  // A busy line is a clear error before any frame.
  chip.MarkBusy(3);
  testing::internal::CaptureStderr();
  EXPECT_EQ(Hpe(tools::RunRun, {"run", "--source", dir, "--quiet", "--gpio-chip", "/dev/gpiochip0", "--looking-line", "3"}),
            1);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("busy"), std::string::npos);
}

TEST(RunGpio, GpioOptionsAreCheckedBeforeAnyDeviceIsTouched) {
  testing::internal::CaptureStderr();
  EXPECT_EQ(Hpe(tools::RunRun, {"run", "--looking-line", "3"}), 2);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("need --gpio-chip"), std::string::npos);
  testing::internal::CaptureStderr();
  EXPECT_EQ(Hpe(tools::RunRun, {"run", "--gpio-chip", "/dev/gpiochip0", "--looking-line", "2", "--led-line", "2"}), 2);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("different lines"), std::string::npos);
}

#endif

}  // namespace
}  // namespace hpe
