// hal/camera/usb_camera against the emulated UVC stereo camera (uvc_emulator.h):
// enumerate, negotiate, stream, faults, unplug and replug. Skips where the
// umockdev preload is not active.
#include "hal/camera/usb_camera.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "tests/hal/umockdev_active.h"
#include "tests/hal/uvc_emulator.h"
#include "tests/support/heap_guard.h"
#if defined(HPE_HAL_TEST_SYNTH)
#include "tools/lib/sensor/sensor.h"
#endif

namespace hpe::hal {
namespace {

using test::EmulatedLeft;
using test::EmulatedRight;
using test::EmulatorConfig;
using test::FrameFault;
using test::UvcEmulator;

using test::UmockdevActive;

#define SKIP_WITHOUT_UMOCKDEV()                                                                        \
  do {                                                                                                 \
    if (!UmockdevActive())                                                                             \
      GTEST_SKIP() << "umockdev preload not active (link with -lumockdev-preload or run under "        \
                      "umockdev-wrapper); the emulated camera cannot run";                             \
  } while (0)

struct Images {
  Images(int width, int height)
      : w(width), h(height), l(static_cast<size_t>(width) * height), r(static_cast<size_t>(width) * height) {}
  StereoFrameBuffers buffers() { return {GrayView(l.data(), w, h), GrayView(r.data(), w, h), RgbView()}; }
  uint32_t FrameId() const { return l[0] | l[1] << 8 | l[2] << 16 | static_cast<uint32_t>(l[3]) << 24; }
  // Pixels that differ from the emulated pair of frame n.
  int64_t Mismatches(uint32_t n) const {
    int64_t bad = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        bad += l[static_cast<size_t>(y) * w + x] != EmulatedLeft(n, x, y);
        bad += r[static_cast<size_t>(y) * w + x] != EmulatedRight(n, x, y);
      }
    return bad;
  }
  int w, h;
  std::vector<uint8_t> l, r;
};

UsbCameraConfig Config(int w, int h) {
  UsbCameraConfig c;
  c.vendor_id = 0x1209;
  c.product_id = 0x4850;
  c.format = {w, h};
  c.transfers = 4;
  c.reconnect_interval_ms = 50;
  return c;
}

int64_t MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - t0).count();
}

TEST(UsbCamera, EnumeratesAndNegotiatesEachProbeBlockLength) {
  SKIP_WITHOUT_UMOCKDEV();
  for (auto [bcd, len] : {std::pair<uint16_t, int>{0x0100, 26}, {0x0110, 34}, {0x0150, 48}}) {
    EmulatorConfig ec;
    ec.width = 64;
    ec.height = 32;
    ec.bcd_uvc = bcd;
    UvcEmulator emu(ec);
    ASSERT_TRUE(emu.ok());
    UsbCamera cam(Config(64, 32));
    ASSERT_EQ(cam.Open(), CameraStatus::kOk) << std::hex << bcd;
    EXPECT_EQ(cam.stats().bcd_uvc, bcd);
    EXPECT_EQ(cam.stats().probe_length, len);
    EXPECT_EQ(emu.last_probe_length(), len);
    EXPECT_GE(emu.probe_sets(), 1);
    EXPECT_EQ(emu.commits(), 1);
    EXPECT_TRUE(cam.stats().bulk);
    EXPECT_EQ(cam.stats().max_payload, 32768u);
    EXPECT_EQ(cam.stats().max_frame, 64u * 32u * 2u);
    cam.Close();
  }
}

TEST(UsbCamera, FindsTheCameraFromTheBuiltInListAndReportsMissingDevices) {
  SKIP_WITHOUT_UMOCKDEV();
  EmulatorConfig ec;
  ec.width = 64;
  ec.height = 32;
  UvcEmulator emu(ec);
  ASSERT_TRUE(emu.ok());
  UsbCameraConfig c = Config(64, 32);
  c.vendor_id = c.product_id = 0;  // built-in list
  UsbCamera cam(c);
  EXPECT_EQ(cam.Open(), CameraStatus::kOk);
  cam.Close();
  UsbCameraConfig other = Config(64, 32);
  other.product_id = 0x0001;
  UsbCamera none(other);
  EXPECT_EQ(none.Open(), CameraStatus::kNoDevice);
  UsbCamera wrong_size(Config(320, 240));  // the camera has no 320x240 mode
  EXPECT_EQ(wrong_size.Open(), CameraStatus::kUnsupported);
}

TEST(UsbCamera, Streams300FramesAt640x480ByteIdentical) {
  SKIP_WITHOUT_UMOCKDEV();
  UvcEmulator emu(EmulatorConfig{});
  ASSERT_TRUE(emu.ok());
  UsbCamera cam(Config(640, 480));
  ASSERT_EQ(cam.Open(), CameraStatus::kOk);
  ASSERT_EQ(cam.Start(), CameraStatus::kOk);
  Images img(640, 480);
  int64_t mismatches = 0;
  uint32_t last = 0;
  int got = 0;
  int64_t allocations = 0;
  const auto t0 = std::chrono::steady_clock::now();
  {
    test::HeapGuard guard;
    for (int i = 0; i < 300; ++i) {
      FrameInfo info;
      const CameraStatus s = cam.Grab(img.buffers(), 2000, &info);
      ASSERT_EQ(s, CameraStatus::kOk) << CameraStatusName(s) << " at " << i;
      const uint32_t n = img.FrameId();
      mismatches += img.Mismatches(n);
      EXPECT_EQ(info.frame_number, static_cast<uint64_t>(i));
      EXPECT_TRUE(info.has_device_pts);
      EXPECT_EQ(info.device_pts, n * 1600000u);
      if (i > 0) {
        EXPECT_GT(n, last);
      }
      last = n;
      ++got;
    }
    allocations = guard.allocations();
  }
  const int64_t ms = MsSince(t0);
  EXPECT_EQ(got, 300);
  EXPECT_EQ(mismatches, 0);
  EXPECT_EQ(cam.stats().assembler.dropped(), 0u);
  // libusb's Linux backend callocs its URB array in each libusb_submit_transfer
  // (one per payload here: 614400 / 32756 -> 19 per frame); nothing else may
  // allocate: not the HAL, not the decode. With the sanitizers malloc is not
  // counted (heap_guard.h) and the count must be zero.
  std::printf("[ measured ] 300 frames 640x480 in %lld ms; %lld heap allocations on the grab thread "
              "(%s), %llu frames assembled, %llu superseded\n",
              static_cast<long long>(ms), static_cast<long long>(allocations),
              test::HeapGuard::MallocIsCounted() ? "malloc counted" : "operator new only",
              static_cast<unsigned long long>(cam.stats().assembler.frames_ok),
              static_cast<unsigned long long>(cam.stats().superseded));
  std::printf("[ measured ] %llu libusb_submit_transfer calls\n",
              static_cast<unsigned long long>(cam.stats().submissions));
  if (test::HeapGuard::MallocIsCounted()) {
    EXPECT_LE(static_cast<uint64_t>(allocations), cam.stats().submissions);
  } else {
    EXPECT_EQ(allocations, 0);
  }
  EXPECT_EQ(cam.Stop(), CameraStatus::kOk);
  cam.Close();
}

TEST(UsbCamera, DropsAndCountsShortCorruptAndErrorFramesKeepsMissingEof) {
  SKIP_WITHOUT_UMOCKDEV();
  EmulatorConfig ec;
  ec.width = 160;
  ec.height = 120;
  ec.max_payload = 4096;
  ec.frame_interval_us = 20000;  // paced, so that every frame is grabbed
  UvcEmulator emu(ec);
  ASSERT_TRUE(emu.ok());
  emu.ScriptFault(3, FrameFault::kShort);
  emu.ScriptFault(5, FrameFault::kCorruptHeader);
  emu.ScriptFault(7, FrameFault::kMissingEof);
  emu.ScriptFault(9, FrameFault::kFidToggle);
  emu.ScriptFault(11, FrameFault::kErrorBit);
  UsbCameraConfig c = Config(160, 120);
  c.transfers = 1;  // one at a time: every frame is grabbed, none superseded
  UsbCamera cam(c);
  ASSERT_EQ(cam.Open(), CameraStatus::kOk);
  ASSERT_EQ(cam.Start(), CameraStatus::kOk);
  Images img(160, 120);
  std::vector<uint32_t> ids;
  for (int i = 0; i < 12; ++i) {
    FrameInfo info;
    ASSERT_EQ(cam.Grab(img.buffers(), 2000, &info), CameraStatus::kOk) << i;
    EXPECT_EQ(img.Mismatches(img.FrameId()), 0) << "frame " << img.FrameId();
    ids.push_back(img.FrameId());
  }
  // Frames 3, 5, 9 and 11 are lost; 7 (no EOF) completes at the next FID
  // toggle, but the emulator sends frame 8 right behind that toggle, so 7 may
  // be superseded by 8 before a Grab takes it.
  const bool has7 = std::find(ids.begin(), ids.end(), 7u) != ids.end();
  const std::vector<uint32_t> want = has7 ? std::vector<uint32_t>{0, 1, 2, 4, 6, 7, 8, 10, 12, 13, 14, 15}
                                          : std::vector<uint32_t>{0, 1, 2, 4, 6, 8, 10, 12, 13, 14, 15, 16};
  EXPECT_EQ(ids, want);
  EXPECT_EQ(cam.stats().superseded, has7 ? 0u : 1u);
  const AssemblerCounters& a = cam.stats().assembler;
  EXPECT_EQ(a.dropped_short, 3u);  // the short frame, both halves of the toggled one
  EXPECT_EQ(a.dropped_header, 1u);
  EXPECT_EQ(a.dropped_error, 1u);
  EXPECT_EQ(a.missing_eof, 1u);
  FrameInfo info;
  ASSERT_EQ(cam.Grab(img.buffers(), 2000, &info), CameraStatus::kOk);
  EXPECT_EQ(info.dropped_frames, 5u + cam.stats().superseded);
  cam.Close();
}

TEST(UsbCamera, RecoversFromAStall) {
  SKIP_WITHOUT_UMOCKDEV();
  EmulatorConfig ec;
  ec.width = 160;
  ec.height = 120;
  UvcEmulator emu(ec);
  ASSERT_TRUE(emu.ok());
  UsbCamera cam(Config(160, 120));
  ASSERT_EQ(cam.Open(), CameraStatus::kOk);
  ASSERT_EQ(cam.Start(), CameraStatus::kOk);
  Images img(160, 120);
  ASSERT_EQ(cam.Grab(img.buffers(), 2000, nullptr), CameraStatus::kOk);
  emu.StallNextTransfer();
  for (int i = 0; i < 10; ++i) {
    ASSERT_EQ(cam.Grab(img.buffers(), 2000, nullptr), CameraStatus::kOk) << i;
    EXPECT_EQ(img.Mismatches(img.FrameId()), 0);
  }
  EXPECT_EQ(cam.stats().stalls, 1u);
  EXPECT_GE(emu.clear_halts(), 1);
  cam.Close();
}

TEST(UsbCamera, TimesOutWhenTheCameraSendsNothingThenResumes) {
  SKIP_WITHOUT_UMOCKDEV();
  EmulatorConfig ec;
  ec.width = 160;
  ec.height = 120;
  UvcEmulator emu(ec);
  ASSERT_TRUE(emu.ok());
  UsbCamera cam(Config(160, 120));
  ASSERT_EQ(cam.Open(), CameraStatus::kOk);
  ASSERT_EQ(cam.Start(), CameraStatus::kOk);
  Images img(160, 120);
  ASSERT_EQ(cam.Grab(img.buffers(), 2000, nullptr), CameraStatus::kOk);
  emu.SetPaused(true);
  // Drain what was already queued, then the camera is silent.
  CameraStatus s = CameraStatus::kOk;
  for (int i = 0; i < 20 && s == CameraStatus::kOk; ++i) s = cam.Grab(img.buffers(), 200, nullptr);
  EXPECT_EQ(s, CameraStatus::kTimeout);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(cam.Grab(img.buffers(), 150, nullptr), CameraStatus::kTimeout);
  const int64_t ms = MsSince(t0);
  EXPECT_LT(ms, 2000) << "a 150 ms timeout took " << ms << " ms";
  emu.SetPaused(false);
  for (int i = 0; i < 5; ++i) {
    ASSERT_EQ(cam.Grab(img.buffers(), 2000, nullptr), CameraStatus::kOk) << i;
    EXPECT_EQ(img.Mismatches(img.FrameId()), 0);
  }
  cam.Close();
}

TEST(UsbCamera, UnplugDuringStreamingThenReplugStreamsAgain) {
  SKIP_WITHOUT_UMOCKDEV();
  EmulatorConfig ec;
  ec.width = 160;
  ec.height = 120;
  UvcEmulator emu(ec);
  ASSERT_TRUE(emu.ok());
  UsbCamera cam(Config(160, 120));
  ASSERT_EQ(cam.Open(), CameraStatus::kOk);
  ASSERT_EQ(cam.Start(), CameraStatus::kOk);
  Images img(160, 120);
  for (int i = 0; i < 5; ++i) ASSERT_EQ(cam.Grab(img.buffers(), 2000, nullptr), CameraStatus::kOk);
  emu.Unplug();
  CameraStatus s = CameraStatus::kOk;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 50 && s == CameraStatus::kOk; ++i) s = cam.Grab(img.buffers(), 300, nullptr);
  EXPECT_EQ(s, CameraStatus::kDisconnected) << CameraStatusName(s);
  EXPECT_EQ(cam.Grab(img.buffers(), 200, nullptr), CameraStatus::kDisconnected);
  EXPECT_LT(MsSince(t0), 5000);
  emu.Replug();
  FrameInfo info;
  s = CameraStatus::kDisconnected;
  for (int i = 0; i < 20 && s != CameraStatus::kOk; ++i) s = cam.Grab(img.buffers(), 500, &info);
  ASSERT_EQ(s, CameraStatus::kOk) << CameraStatusName(s);
  EXPECT_EQ(info.reconnects, 1u);
  EXPECT_EQ(cam.stats().disconnects, 1u);
  for (int i = 0; i < 10; ++i) {
    ASSERT_EQ(cam.Grab(img.buffers(), 2000, &info), CameraStatus::kOk) << i;
    EXPECT_EQ(img.Mismatches(img.FrameId()), 0);
  }
  cam.Close();
}

TEST(UsbCamera, WithoutReconnectAnUnplugIsAClearError) {
  SKIP_WITHOUT_UMOCKDEV();
  EmulatorConfig ec;
  ec.width = 64;
  ec.height = 32;
  UvcEmulator emu(ec);
  ASSERT_TRUE(emu.ok());
  UsbCameraConfig c = Config(64, 32);
  c.auto_reconnect = false;
  UsbCamera cam(c);
  ASSERT_EQ(cam.Open(), CameraStatus::kOk);
  ASSERT_EQ(cam.Start(), CameraStatus::kOk);
  Images img(64, 32);
  ASSERT_EQ(cam.Grab(img.buffers(), 2000, nullptr), CameraStatus::kOk);
  emu.Unplug();
  CameraStatus s = CameraStatus::kOk;
  for (int i = 0; i < 50 && s == CameraStatus::kOk; ++i) s = cam.Grab(img.buffers(), 300, nullptr);
  EXPECT_EQ(s, CameraStatus::kDisconnected);
  EXPECT_EQ(cam.Grab(img.buffers(), 100, nullptr), CameraStatus::kDisconnected);
  cam.Close();
}

TEST(UsbCamera, IsochronousPicksTheAlternateSettingThatFits) {
  SKIP_WITHOUT_UMOCKDEV();
  EmulatorConfig ec;
  ec.width = 160;
  ec.height = 120;
  ec.isochronous = true;
  UvcEmulator emu(ec);
  ASSERT_TRUE(emu.ok());
  UsbCamera cam(Config(160, 120));
  ASSERT_EQ(cam.Open(), CameraStatus::kOk);
  EXPECT_FALSE(cam.stats().bulk);
  ASSERT_EQ(cam.Start(), CameraStatus::kOk);
  EXPECT_EQ(cam.stats().alt_setting, 2);  // alternate 1 carries 1024 bytes, 2 carries 3072
  EXPECT_EQ(emu.alt_setting(), 2);
  Images img(160, 120);
  for (int i = 0; i < 20; ++i) {
    ASSERT_EQ(cam.Grab(img.buffers(), 2000, nullptr), CameraStatus::kOk) << i;
    EXPECT_EQ(img.Mismatches(img.FrameId()), 0);
  }
  EXPECT_EQ(cam.stats().assembler.dropped(), 0u);
  EXPECT_EQ(cam.Stop(), CameraStatus::kOk);
  EXPECT_EQ(emu.alt_setting(), 0);
  cam.Close();
}

#if defined(HPE_HAL_TEST_SYNTH)
// Colour heads: each camera's byte is a GRBG mosaic. Frames made the way
// `hpe synth --raw` writes them (two mosaics interlaced; here in the UVC YUY2
// byte order) decode to the gray and colour images the renderer writes, bit
// for bit: its own DemosaicBilinear and RgbToGray are the oracle.
TEST(UsbCamera, BayerStreamDecodesToTheRenderersImages) {
  SKIP_WITHOUT_UMOCKDEV();
  const int w = 96, h = 64;
  EmulatorConfig ec;
  ec.width = w;
  ec.height = h;
  ec.frame_interval_us = 10000;
  std::vector<std::vector<uint8_t>> want_l, want_r, want_rgb;
  uint64_t s = 12345;
  auto next = [&] {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<uint8_t>(s >> 56);
  };
  for (int k = 0; k < 4; ++k) {
    std::vector<uint8_t> ml(static_cast<size_t>(w) * h), mr(ml.size()), raw(2 * ml.size());
    for (size_t i = 0; i < ml.size(); ++i) {
      ml[i] = next();
      mr[i] = next();
      raw[2 * i] = ml[i];  // YUY2: even byte = left
      raw[2 * i + 1] = mr[i];
    }
    ec.frames.push_back(raw);
    std::vector<uint8_t> rgb_l, rgb_r, gl, gr;
    hpe::synth::DemosaicBilinear(ml.data(), w, h, &rgb_l);
    hpe::synth::DemosaicBilinear(mr.data(), w, h, &rgb_r);
    hpe::synth::RgbToGray(rgb_l, &gl);
    hpe::synth::RgbToGray(rgb_r, &gr);
    want_l.push_back(gl);
    want_r.push_back(gr);
    want_rgb.push_back(rgb_l);
  }
  UvcEmulator emu(ec);
  ASSERT_TRUE(emu.ok());
  UsbCameraConfig c = Config(w, h);
  c.bayer_grbg = true;
  UsbCamera cam(c);
  ASSERT_EQ(cam.Open(), CameraStatus::kOk);
  ASSERT_EQ(cam.Start(), CameraStatus::kOk);
  Images img(w, h);
  std::vector<Rgb888> colour(static_cast<size_t>(w) * h);
  int seen[4] = {};
  for (int i = 0; i < 24; ++i) {
    StereoFrameBuffers b = img.buffers();
    b.colour = RgbView(colour.data(), w, h);
    ASSERT_EQ(cam.Grab(b, 2000, nullptr), CameraStatus::kOk) << i;
    int match = -1;
    for (int k = 0; k < 4; ++k)
      if (img.l == want_l[k]) match = k;
    ASSERT_GE(match, 0) << "frame " << i << " is none of the rendered ones";
    EXPECT_EQ(img.r, want_r[match]);
    const auto* cb = reinterpret_cast<const uint8_t*>(colour.data());
    EXPECT_TRUE(std::equal(cb, cb + colour.size() * 3, want_rgb[match].begin()));
    ++seen[match];
  }
  for (int k = 0; k < 4; ++k) EXPECT_GT(seen[k], 0) << k;
  cam.Close();
}
#endif

TEST(UsbCamera, ReadsTheCalibrationTextFromTheDeviceElseTheFile) {
  SKIP_WITHOUT_UMOCKDEV();
  std::string cal = "# SVS Engine v 4.0 Stereo Camera Parameter File\n\n[image]\nwidth 64\nheight 32\n";
  while (cal.size() < 1500) cal += "[left camera]\nf 512.25\nCx 31.5\n";  // spans several requests
  {
    EmulatorConfig ec;
    ec.width = 64;
    ec.height = 32;
    ec.calibration = cal;
    UvcEmulator emu(ec);
    ASSERT_TRUE(emu.ok());
    UsbCamera cam(Config(64, 32));
    ASSERT_EQ(cam.Open(), CameraStatus::kOk);
    std::string text;
    bool from_device = false;
    ASSERT_EQ(LoadCalibrationText(&cam, nullptr, &text, &from_device), CameraStatus::kOk);
    EXPECT_TRUE(from_device);
    EXPECT_EQ(text, cal);
    cam.Close();
  }
  {
    EmulatorConfig ec;
    ec.width = 64;
    ec.height = 32;  // no calibration: the vendor request stalls
    UvcEmulator emu(ec);
    ASSERT_TRUE(emu.ok());
    UsbCamera cam(Config(64, 32));
    ASSERT_EQ(cam.Open(), CameraStatus::kOk);
    char buf[16];
    size_t n = 99;
    EXPECT_EQ(cam.ReadCalibrationText(buf, sizeof(buf), &n), CameraStatus::kUnsupported);
    EXPECT_EQ(n, 0u);
    const std::string path = std::string(HPE_SOURCE_DIR) + "/tests/hal/data/calib_fallback.ini";
    std::string text;
    bool from_device = true;
    ASSERT_EQ(LoadCalibrationText(&cam, path.c_str(), &text, &from_device), CameraStatus::kOk);
    EXPECT_FALSE(from_device);
    EXPECT_EQ(text.rfind("# SVS Engine", 0), 0u);
    EXPECT_EQ(LoadCalibrationText(&cam, "/nonexistent/calib.ini", &text, &from_device), CameraStatus::kNoDevice);
    cam.Close();
  }
}

}  // namespace
}  // namespace hpe::hal
