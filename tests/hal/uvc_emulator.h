// An emulated UVC stereo camera, in-process, with umockdev: a testbed with one
// USB device (descriptors below) and an ioctl handler that answers the usbdevfs
// ioctls libusb sends (claim, set interface, control probe/commit, bulk or
// isochronous streaming URBs, reap, discard) on umockdev's own thread.
//
// The camera streams frames of `width` x `height` pixels, 2 bytes per pixel,
// in UVC YUY2 order (byte 2i = left camera, 2i+1 = right): frame n is the
// interlaced pair EmulatedLeft/EmulatedRight(n). Faults are scripted per frame
// number or switched on at any time from the test thread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <string>
#include <vector>

struct _UMockdevTestbed;
struct _UMockdevIoctlBase;
struct _UMockdevIoctlClient;
struct _UMockdevIoctlData;

namespace hpe::test {

// Pixel of the synthetic pair; the first four left pixels of row 0 carry n
// (little-endian) so a test can tell which frame it got.
uint8_t EmulatedLeft(uint32_t n, int x, int y);
uint8_t EmulatedRight(uint32_t n, int x, int y);

enum class FrameFault : uint8_t {
  kNone,
  kShort,          // the last payload carries half its bytes
  kCorruptHeader,  // one payload's bHeaderLength is 1 (invalid)
  kMissingEof,     // no EOF bit: the frame ends with the next FID toggle
  kFidToggle,      // FID toggles in the middle of the frame
  kErrorBit,       // one payload has the ERR bit
};

struct EmulatorConfig {
  int width = 640;
  int height = 480;
  uint16_t bcd_uvc = 0x0110;      // 0x0100, 0x0110 or 0x0150 -> probe block 26, 34, 48
  bool isochronous = false;       // else bulk on alternate setting 0
  uint32_t max_payload = 32768;   // dwMaxPayloadTransferSize (bulk); iso: 3072
  int frame_interval_us = 0;
  // When not empty: the frames to send (each width * height * 2 bytes, as the
  // camera's wire bytes), in turn, instead of the EmulatedLeft/Right pair.
  std::vector<std::vector<uint8_t>> frames;
  std::string calibration;        // SVS text served by vendor request 0x5C; empty: the request stalls      // 0: as fast as the host takes them; else a frame starts at most this often
};

class UvcEmulator {
 public:
  explicit UvcEmulator(const EmulatorConfig& cfg);
  ~UvcEmulator();
  UvcEmulator(const UvcEmulator&) = delete;
  UvcEmulator& operator=(const UvcEmulator&) = delete;

  bool ok() const { return ok_; }
  const std::string& device_node() const { return node_; }

  void ScriptFault(uint32_t frame, FrameFault f);
  void StallNextTransfer();
  void SetPaused(bool paused);   // while paused, streaming URBs are held (no data: timeouts)
  void Unplug();                 // every ioctl fails with ENODEV, uevent remove
  void Replug();                 // answers again, uevent add; the stream restarts at the next frame

  // Observed by the handler.
  int probe_sets() const;
  int commits() const;
  int last_probe_length() const;
  int alt_setting() const;
  int clear_halts() const;
  uint32_t frames_started() const;

  bool HandleIoctl(_UMockdevIoctlClient* client);

 private:
  size_t FillPayload(uint8_t* dst, size_t cap);
  std::string Descriptors() const;

  EmulatorConfig cfg_;
  bool ok_ = false;
  std::string node_;
  std::string sysfs_;
  _UMockdevTestbed* testbed_ = nullptr;
  _UMockdevIoctlBase* handler_ = nullptr;

  mutable std::mutex mu_;
  std::deque<_UMockdevIoctlData*> ready_;     // reapable URBs
  std::deque<_UMockdevIoctlData*> held_;      // streaming URBs held while paused
  std::deque<_UMockdevIoctlData*> discarded_;
  bool paused_ = false;
  bool unplugged_ = false;
  bool stall_next_ = false;
  std::map<uint32_t, FrameFault> faults_;
  uint8_t probe_[48] = {};
  int probe_sets_ = 0, commits_ = 0, last_probe_len_ = 0, alt_ = 0, clear_halts_ = 0;
  // Stream state.
  uint32_t frame_ = 0;      // frame being sent
  size_t offset_ = 0;       // bytes of it sent
  bool fid_ = false;
  bool frame_open_ = false;
  int payload_in_frame_ = 0;
  uint32_t frames_started_ = 0;
  int64_t next_frame_us_ = 0;
  bool CanStartFrame();   // pacing; mu_ held
  void ReleaseHeld();     // fills held URBs that may go now; mu_ held
};

}  // namespace hpe::test
