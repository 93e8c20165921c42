// The `usb` frame source: a stereo camera speaking USB Video Class over libusb,
// both imagers pixel-interlaced in one 16-bit YUV422 stream (README "About the
// camera"; HAL-NOTES sections 1 and 3).
//
// Open: finds the device (vendor:product, or the built-in list, or the first
// device with a VideoStreaming interface offering an uncompressed YUY2/UYVY
// format of the requested size), reads bcdUVC from the VideoControl header,
// claims the streaming interface and negotiates with probe/commit (26, 34 or
// 48-byte blocks for UVC 1.0, 1.1, 1.5). Start: bulk transfers when the
// streaming interface's alternate setting 0 has a bulk endpoint, else the
// smallest isochronous alternate setting whose bandwidth covers
// dwMaxPayloadTransferSize; `transfers` of them in flight. Grab: runs the
// libusb event loop until a whole frame is assembled (uvc_payload.h), then
// decodes it (engine/camera) into the caller's images.
//
// Memory: Open and Start allocate (device list, frame buffers, transfers);
// Grab allocates nothing itself. libusb's Linux backend allocates its URB
// array in every libusb_submit_transfer (one calloc per resubmitted transfer);
// that is libusb's, outside this code (tests/hal/usb_camera_test.cpp counts it).
//
// Unplug detection: a libusb hotplug "device left" callback where libusb has
// hotplug, and in any case a GET_STATUS request when no frame came for 250 ms
// (LIBUSB_ERROR_NO_DEVICE: gone); transfers that completed with
// LIBUSB_TRANSFER_NO_DEVICE say it as well.
//
// Faults: an incomplete, oversized or error-flagged frame is dropped and
// counted; a stalled endpoint is cleared and streaming goes on; a transfer
// error is counted and the transfer resubmitted; the device going away gives
// kDisconnected, and with auto_reconnect every later Grab looks for it again
// (every reconnect_interval_ms) and resumes streaming when it is back.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/camera/stereo_decode.h"
#include "hal/camera/frame_source.h"
#include "hal/camera/uvc_payload.h"
#include "hal/clock/clock.h"

struct libusb_context;
struct libusb_device;
struct libusb_device_handle;
struct libusb_transfer;

namespace hpe::hal {

struct UsbCameraConfig {
  uint16_t vendor_id = 0;   // 0 with product_id 0: the built-in list, then any UVC device
  uint16_t product_id = 0;
  StreamFormat format{640, 480};
  bool swap_left_right = false;   // after the byte order the format's fourcc implies
  bool bayer_grbg = false;        // each camera's bytes are a GRBG mosaic: demosaic to gray (+ colour)
  int32_t transfers = 4;          // in flight, 1..16
  int32_t iso_packets = 32;       // packets per isochronous transfer
  bool auto_reconnect = true;
  int32_t reconnect_interval_ms = 100;
  // Where device discovery cannot run (qemu-user): no libusb discovery, open
  // `device_path` (a usbfs node) and wrap its descriptor instead.
  bool no_device_discovery = false;
  const char* device_path = nullptr;
  Clock* clock = nullptr;         // timestamps; null: CLOCK_MONOTONIC
};

// Counters beyond FrameInfo, for logs and tests.
struct UsbCameraStats {
  AssemblerCounters assembler;
  uint64_t superseded = 0;        // complete frames overwritten before a Grab took them
  uint64_t stalls = 0;
  uint64_t transfer_errors = 0;
  uint64_t disconnects = 0;
  uint64_t submissions = 0;       // libusb_submit_transfer calls while streaming
  uint32_t reconnects = 0;
  uint16_t bcd_uvc = 0;
  int32_t probe_length = 0;
  bool bulk = true;
  int32_t alt_setting = 0;
  uint32_t max_payload = 0;
  uint32_t max_frame = 0;
};

// Built-in VID:PID list (the emulated test camera is 1209:4850, a pid.codes test id).
struct UsbId {
  uint16_t vid, pid;
};
extern const UsbId kKnownStereoCameras[];
extern const int kNumKnownStereoCameras;

class UsbCamera final : public FrameSource {
 public:
  explicit UsbCamera(const UsbCameraConfig& cfg);
  ~UsbCamera() override;
  UsbCamera(const UsbCamera&) = delete;
  UsbCamera& operator=(const UsbCamera&) = delete;

  CameraStatus Open() override;
  CameraStatus Start() override;
  CameraStatus Grab(const StereoFrameBuffers& out, int32_t timeout_ms, FrameInfo* info) override;
  CameraStatus Stop() override;
  void Close() override;
  StreamFormat format() const override { return cfg_.format; }

  const UsbCameraStats& stats() const { return stats_; }

  // The SVS calibration text the camera stores (Videre-style: up to 4 KB read
  // as big-endian 32-bit words until a word 0 or 0xffffffff), through the
  // vendor request kVendorReadCalibration (bmRequestType 0xC0, wValue = word
  // index, 64 words a request). Valid after Open. kUnsupported when the
  // camera stalls the request (it has none: use a file, LoadCalibrationText);
  // `*len` bytes of text are written to out (not NUL-terminated unless room).
  static constexpr uint8_t kVendorReadCalibration = 0x5C;
  static constexpr size_t kMaxCalibrationBytes = 4096;
  CameraStatus ReadCalibrationText(char* out, size_t cap, size_t* len);

  // libusb hotplug entry ("device left"); not for other callers.
  void OnDeviceLeft(libusb_device* dev);

 private:
  struct Slot {
    UsbCamera* self = nullptr;
    libusb_transfer* t = nullptr;
    std::vector<uint8_t> buf;
    bool in_flight = false;
    bool stalled = false;
  };
  static void OnTransfer(libusb_transfer* t);
  bool DeviceGone();
  void HandleTransfer(Slot* s);
  CameraStatus OpenDevice();
  CameraStatus Negotiate();
  CameraStatus StartStreaming();
  void StopStreaming();
  void CloseDevice();
  CameraStatus TryReconnect();
  int64_t Now();
  CameraStatus Decode(const uint8_t* raw, const StereoFrameBuffers& out);

  UsbCameraConfig cfg_;
  ClockPosix posix_clock_;
  libusb_context* ctx_ = nullptr;
  libusb_device_handle* handle_ = nullptr;
  int wrapped_fd_ = -1;
  bool open_ = false;
  bool started_ = false;       // the caller asked for streaming
  bool streaming_ = false;     // transfers are set up
  bool disconnected_ = false;
  bool down_counted_ = false;      // this disconnect is in stats_.disconnects
  bool stopping_ = false;
  int64_t next_reconnect_us_ = 0;
  int64_t last_frame_us_ = 0;      // host time of the last frame or (re)start, for the liveness probe
  int64_t next_probe_us_ = 0;
  int hotplug_handle_ = 0;
  bool hotplug_ = false;
  // Device layout found at OpenDevice.
  int vc_interface_ = -1;
  int vs_interface_ = -1;
  uint8_t format_index_ = 0;
  uint8_t frame_index_ = 0;
  uint32_t frame_interval_ = 0;
  uint8_t endpoint_ = 0;
  camera::InterlaceOrder order_ = camera::InterlaceOrder::kUvcYuy2;
  size_t frame_bytes_ = 0;
  std::vector<uint8_t> frame_a_, frame_b_, mosaic_l_, mosaic_r_;
  std::vector<Slot> slots_;
  UvcFrameAssembler assembler_;
  uint64_t ready_seq_ = 0, taken_seq_ = 0;
  int64_t ready_time_us_ = 0;
  uint64_t delivered_ = 0;
  UsbCameraStats stats_;
};

// Calibration text from the camera when it has one, else from `fallback_path`
// (an SVS .ini file; null: none). `*from_device` says which. kNoDevice when
// neither gives text.
CameraStatus LoadCalibrationText(UsbCamera* cam, const char* fallback_path, std::string* text, bool* from_device);

}  // namespace hpe::hal
