#include "hal/camera/usb_camera.h"

#include <fcntl.h>
#include <libusb-1.0/libusb.h>
#include <unistd.h>

#include <cstring>

namespace hpe::hal {

const UsbId kKnownStereoCameras[] = {
    {0x1209, 0x4850},  // hpe emulated stereo camera (tests/hal)
};
const int kNumKnownStereoCameras = static_cast<int>(sizeof(kKnownStereoCameras) / sizeof(kKnownStereoCameras[0]));

namespace {

constexpr uint8_t kClassVideo = 0x0e;
constexpr uint8_t kSubclassControl = 0x01;
constexpr uint8_t kSubclassStreaming = 0x02;
constexpr uint8_t kCsInterface = 0x24;
constexpr uint8_t kVcHeader = 0x01;
constexpr uint8_t kVsFormatUncompressed = 0x04;
constexpr uint8_t kVsFrameUncompressed = 0x05;
constexpr uint8_t kSetCur = 0x01;
constexpr uint8_t kGetCur = 0x81;
constexpr uint8_t kProbe = 0x01;
constexpr uint8_t kCommit = 0x02;
constexpr unsigned kControlTimeoutMs = 500;

uint32_t Le32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 | static_cast<uint32_t>(p[2]) << 16 |
         static_cast<uint32_t>(p[3]) << 24;
}
void PutLe16(uint8_t* p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v);
  p[1] = static_cast<uint8_t>(v >> 8);
}
void PutLe32(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}

CameraStatus FromLibusb(int err) {
  switch (err) {
    case LIBUSB_SUCCESS: return CameraStatus::kOk;
    case LIBUSB_ERROR_NO_DEVICE: return CameraStatus::kDisconnected;
    case LIBUSB_ERROR_NOT_FOUND: return CameraStatus::kNoDevice;
    case LIBUSB_ERROR_ACCESS:
    case LIBUSB_ERROR_BUSY: return CameraStatus::kAccessDenied;
    case LIBUSB_ERROR_TIMEOUT: return CameraStatus::kTimeout;
    default: return CameraStatus::kIoError;
  }
}

int OnHotplug(libusb_context*, libusb_device* dev, libusb_hotplug_event event, void* user) {
  if (event == LIBUSB_HOTPLUG_EVENT_DEVICE_LEFT) static_cast<UsbCamera*>(user)->OnDeviceLeft(dev);
  return 0;  // stay registered
}

bool Known(uint16_t vid, uint16_t pid) {
  for (int i = 0; i < kNumKnownStereoCameras; ++i)
    if (kKnownStereoCameras[i].vid == vid && kKnownStereoCameras[i].pid == pid) return true;
  return false;
}

// What a device offers for the requested size, from its configuration.
struct Layout {
  int vc = -1, vs = -1;
  uint16_t bcd_uvc = 0;
  uint8_t format = 0, frame = 0;
  uint32_t interval = 0;
  bool uyvy = false;
  bool bulk = false;
  uint8_t bulk_ep = 0;
};

bool FindLayout(const libusb_config_descriptor* cfg, int w, int h, Layout* out) {
  Layout l;
  for (int i = 0; i < cfg->bNumInterfaces; ++i) {
    const libusb_interface& itf = cfg->interface[i];
    if (itf.num_altsetting < 1) continue;
    const libusb_interface_descriptor& a0 = itf.altsetting[0];
    if (a0.bInterfaceClass != kClassVideo) continue;
    if (a0.bInterfaceSubClass == kSubclassControl && l.vc < 0) {
      l.vc = a0.bInterfaceNumber;
      const uint8_t* e = a0.extra;
      for (int at = 0; at + 2 < a0.extra_length && e[at] >= 3;) {
        if (e[at + 1] == kCsInterface && e[at + 2] == kVcHeader && e[at] >= 5 && at + 5 <= a0.extra_length)
          l.bcd_uvc = static_cast<uint16_t>(e[at + 3] | e[at + 4] << 8);
        at += e[at];
      }
    } else if (a0.bInterfaceSubClass == kSubclassStreaming && l.vs < 0) {
      const uint8_t* e = a0.extra;
      uint8_t cur_format = 0;
      bool cur_ok = false, cur_uyvy = false;
      bool found = false;
      for (int at = 0; at + 2 < a0.extra_length && e[at] >= 3 && at + e[at] <= a0.extra_length;) {
        const uint8_t len = e[at];
        if (e[at + 1] == kCsInterface && e[at + 2] == kVsFormatUncompressed && len >= 21) {
          cur_format = e[at + 3];
          cur_ok = std::memcmp(e + at + 5, "YUY2", 4) == 0 || std::memcmp(e + at + 5, "UYVY", 4) == 0;
          cur_uyvy = std::memcmp(e + at + 5, "UYVY", 4) == 0;
        } else if (e[at + 1] == kCsInterface && e[at + 2] == kVsFrameUncompressed && len >= 26 && cur_ok && !found) {
          const int fw = e[at + 5] | e[at + 6] << 8;
          const int fh = e[at + 7] | e[at + 8] << 8;
          if (fw == w && fh == h) {
            l.format = cur_format;
            l.frame = e[at + 3];
            l.interval = Le32(e + at + 21);
            l.uyvy = cur_uyvy;
            found = true;
          }
        }
        at += len;
      }
      if (!found) continue;
      l.vs = a0.bInterfaceNumber;
      for (int k = 0; k < a0.bNumEndpoints; ++k) {
        const libusb_endpoint_descriptor& ep = a0.endpoint[k];
        if ((ep.bEndpointAddress & LIBUSB_ENDPOINT_IN) &&
            (ep.bmAttributes & LIBUSB_TRANSFER_TYPE_MASK) == LIBUSB_TRANSFER_TYPE_BULK) {
          l.bulk = true;
          l.bulk_ep = ep.bEndpointAddress;
        }
      }
    }
  }
  if (l.vc < 0 || l.vs < 0) return false;
  *out = l;
  return true;
}

}  // namespace

UsbCamera::UsbCamera(const UsbCameraConfig& cfg) : cfg_(cfg) {}

UsbCamera::~UsbCamera() { Close(); }

int64_t UsbCamera::Now() { return cfg_.clock != nullptr ? cfg_.clock->NowMicros() : posix_clock_.NowMicros(); }

CameraStatus UsbCamera::Open() {
  if (open_) return CameraStatus::kOk;
  const StreamFormat f = cfg_.format;
  if (f.width <= 0 || f.height <= 0 || f.width > 4096 || f.height > 4096 || cfg_.transfers < 1 ||
      cfg_.transfers > 16 || cfg_.iso_packets < 1 || cfg_.iso_packets > 128 ||
      (cfg_.bayer_grbg && (f.width < 2 || f.height < 2)) ||
      (cfg_.no_device_discovery && cfg_.device_path == nullptr)) {
    return CameraStatus::kInvalidArgument;
  }
  if (cfg_.no_device_discovery) {
    // Must be set before the context exists (qemu: discovery never returns).
    (void)libusb_set_option(nullptr, LIBUSB_OPTION_NO_DEVICE_DISCOVERY);
  }
  if (libusb_init(&ctx_) != 0) return CameraStatus::kIoError;
  frame_bytes_ = static_cast<size_t>(f.width) * f.height * 2;
  frame_a_.assign(frame_bytes_, 0);
  frame_b_.assign(frame_bytes_, 0);
  if (cfg_.bayer_grbg) {
    mosaic_l_.assign(static_cast<size_t>(f.width) * f.height, 0);
    mosaic_r_.assign(static_cast<size_t>(f.width) * f.height, 0);
  }
  if (!cfg_.no_device_discovery && libusb_has_capability(LIBUSB_CAP_HAS_HOTPLUG)) {
    hotplug_ = libusb_hotplug_register_callback(
                   ctx_, LIBUSB_HOTPLUG_EVENT_DEVICE_LEFT, static_cast<libusb_hotplug_flag>(0),
                   LIBUSB_HOTPLUG_MATCH_ANY, LIBUSB_HOTPLUG_MATCH_ANY, LIBUSB_HOTPLUG_MATCH_ANY, &OnHotplug,
                   this, &hotplug_handle_) == LIBUSB_SUCCESS;
  }
  const CameraStatus s = OpenDevice();
  if (s != CameraStatus::kOk) {
    if (hotplug_) libusb_hotplug_deregister_callback(ctx_, hotplug_handle_);
    hotplug_ = false;
    libusb_exit(ctx_);
    ctx_ = nullptr;
    return s;
  }
  open_ = true;
  return CameraStatus::kOk;
}

CameraStatus UsbCamera::OpenDevice() {
  libusb_device_handle* h = nullptr;
  if (cfg_.no_device_discovery) {
    wrapped_fd_ = ::open(cfg_.device_path, O_RDWR | O_CLOEXEC);
    if (wrapped_fd_ < 0) return CameraStatus::kNoDevice;
    const int r = libusb_wrap_sys_device(ctx_, static_cast<intptr_t>(wrapped_fd_), &h);
    if (r != 0) {
      ::close(wrapped_fd_);
      wrapped_fd_ = -1;
      return FromLibusb(r);
    }
  } else {
    libusb_device** list = nullptr;
    const ssize_t n = libusb_get_device_list(ctx_, &list);
    if (n < 0) return FromLibusb(static_cast<int>(n));
    libusb_device* pick = nullptr;
    int pick_rank = 99;
    for (ssize_t i = 0; i < n; ++i) {
      libusb_device_descriptor d;
      if (libusb_get_device_descriptor(list[i], &d) != 0) continue;
      int rank = 99;
      if (cfg_.vendor_id != 0 || cfg_.product_id != 0) {
        if (d.idVendor == cfg_.vendor_id && d.idProduct == cfg_.product_id) rank = 0;
      } else if (Known(d.idVendor, d.idProduct)) {
        rank = 1;
      } else {
        rank = 2;  // any UVC device with the format: checked below
      }
      if (rank >= pick_rank) continue;
      libusb_config_descriptor* c = nullptr;
      if (libusb_get_active_config_descriptor(list[i], &c) != 0 &&
          libusb_get_config_descriptor(list[i], 0, &c) != 0)
        continue;
      Layout l;
      const bool ok = FindLayout(c, cfg_.format.width, cfg_.format.height, &l);
      libusb_free_config_descriptor(c);
      if (!ok && rank != 0) continue;
      pick = list[i];
      pick_rank = rank;
    }
    if (pick == nullptr) {
      libusb_free_device_list(list, 1);
      return CameraStatus::kNoDevice;
    }
    const int r = libusb_open(pick, &h);
    libusb_free_device_list(list, 1);
    if (r != 0) return FromLibusb(r);
  }
  libusb_config_descriptor* c = nullptr;
  if (libusb_get_active_config_descriptor(libusb_get_device(h), &c) != 0) {
    libusb_close(h);
    return CameraStatus::kIoError;
  }
  Layout l;
  const bool ok = FindLayout(c, cfg_.format.width, cfg_.format.height, &l);
  libusb_free_config_descriptor(c);
  if (!ok) {
    libusb_close(h);
    return CameraStatus::kUnsupported;
  }
  (void)libusb_set_auto_detach_kernel_driver(h, 1);
  const int r = libusb_claim_interface(h, l.vs);
  if (r != 0) {
    libusb_close(h);
    return r == LIBUSB_ERROR_NO_DEVICE ? CameraStatus::kDisconnected : CameraStatus::kAccessDenied;
  }
  handle_ = h;
  vc_interface_ = l.vc;
  vs_interface_ = l.vs;
  format_index_ = l.format;
  frame_index_ = l.frame;
  frame_interval_ = l.interval;
  order_ = l.uyvy ? camera::InterlaceOrder::kIidcUyvy : camera::InterlaceOrder::kUvcYuy2;
  stats_.bcd_uvc = l.bcd_uvc;
  stats_.bulk = l.bulk;
  endpoint_ = l.bulk_ep;
  const CameraStatus s = Negotiate();
  if (s != CameraStatus::kOk) CloseDevice();
  return s;
}

CameraStatus UsbCamera::Negotiate() {
  const int len = stats_.bcd_uvc >= 0x0150 ? 48 : (stats_.bcd_uvc >= 0x0110 ? 34 : 26);
  stats_.probe_length = len;
  uint8_t b[48] = {};
  const uint16_t idx = static_cast<uint16_t>(vs_interface_);
  // What the device proposes (some devices refuse GET_CUR before a SET_CUR: ignored).
  (void)libusb_control_transfer(handle_, 0xA1, kGetCur, kProbe << 8, idx, b, static_cast<uint16_t>(len),
                                kControlTimeoutMs);
  PutLe16(b + 0, 1);  // bmHint: keep dwFrameInterval
  b[2] = format_index_;
  b[3] = frame_index_;
  PutLe32(b + 4, frame_interval_);
  int r = libusb_control_transfer(handle_, 0x21, kSetCur, kProbe << 8, idx, b, static_cast<uint16_t>(len),
                                  kControlTimeoutMs);
  if (r != len) return r == LIBUSB_ERROR_NO_DEVICE ? CameraStatus::kDisconnected : CameraStatus::kNegotiationFailed;
  uint8_t got[48] = {};
  r = libusb_control_transfer(handle_, 0xA1, kGetCur, kProbe << 8, idx, got, static_cast<uint16_t>(len),
                              kControlTimeoutMs);
  if (r < 26) return r == LIBUSB_ERROR_NO_DEVICE ? CameraStatus::kDisconnected : CameraStatus::kNegotiationFailed;
  if (got[2] != format_index_ || got[3] != frame_index_) return CameraStatus::kNegotiationFailed;
  stats_.max_frame = Le32(got + 18);
  stats_.max_payload = Le32(got + 22);
  if (stats_.max_payload == 0 || stats_.max_payload > (1u << 22)) return CameraStatus::kNegotiationFailed;
  if (stats_.max_frame != 0 && stats_.max_frame < frame_bytes_) return CameraStatus::kNegotiationFailed;
  r = libusb_control_transfer(handle_, 0x21, kSetCur, kCommit << 8, idx, got, static_cast<uint16_t>(len),
                              kControlTimeoutMs);
  if (r != len) return r == LIBUSB_ERROR_NO_DEVICE ? CameraStatus::kDisconnected : CameraStatus::kNegotiationFailed;
  return CameraStatus::kOk;
}

CameraStatus UsbCamera::Start() {
  if (!open_) return CameraStatus::kNotOpen;
  if (started_) return CameraStatus::kOk;
  const CameraStatus s = StartStreaming();
  if (s != CameraStatus::kOk) return s;
  started_ = true;
  return CameraStatus::kOk;
}

CameraStatus UsbCamera::StartStreaming() {
  if (handle_ == nullptr) return CameraStatus::kDisconnected;
  size_t tsize = stats_.max_payload;
  int packets = 0;
  int alt = 0;
  uint8_t ep = endpoint_;
  int packet_size = 0;
  if (!stats_.bulk) {
    // Smallest isochronous alternate setting that carries dwMaxPayloadTransferSize.
    libusb_config_descriptor* c = nullptr;
    if (libusb_get_active_config_descriptor(libusb_get_device(handle_), &c) != 0) return CameraStatus::kIoError;
    int best = -1, best_size = 0;
    uint8_t best_ep = 0;
    for (int i = 0; i < c->bNumInterfaces; ++i) {
      const libusb_interface& itf = c->interface[i];
      if (itf.num_altsetting < 1 || itf.altsetting[0].bInterfaceNumber != vs_interface_) continue;
      for (int a = 1; a < itf.num_altsetting; ++a) {
        const libusb_interface_descriptor& d = itf.altsetting[a];
        for (int k = 0; k < d.bNumEndpoints; ++k) {
          const libusb_endpoint_descriptor& e = d.endpoint[k];
          if (!(e.bEndpointAddress & LIBUSB_ENDPOINT_IN) ||
              (e.bmAttributes & LIBUSB_TRANSFER_TYPE_MASK) != LIBUSB_TRANSFER_TYPE_ISOCHRONOUS)
            continue;
          const int size = (e.wMaxPacketSize & 0x7ff) * (1 + ((e.wMaxPacketSize >> 11) & 3));
          if (size >= static_cast<int>(stats_.max_payload) && (best < 0 || size < best_size)) {
            best = d.bAlternateSetting;
            best_size = size;
            best_ep = e.bEndpointAddress;
          }
        }
      }
    }
    libusb_free_config_descriptor(c);
    if (best < 0) return CameraStatus::kUnsupported;
    alt = best;
    ep = best_ep;
    packet_size = best_size;
    packets = cfg_.iso_packets;
    tsize = static_cast<size_t>(packet_size) * packets;
    const int r = libusb_set_interface_alt_setting(handle_, vs_interface_, alt);
    if (r != 0) return FromLibusb(r);
  }
  stats_.alt_setting = alt;
  assembler_.Restart(frame_a_.data(), frame_b_.data(), frame_bytes_);  // counters survive reconnects
  ready_seq_ = taken_seq_ = 0;
  slots_.resize(static_cast<size_t>(cfg_.transfers));
  stopping_ = false;
  for (Slot& s : slots_) {
    s.self = this;
    s.buf.assign(tsize, 0);
    s.t = libusb_alloc_transfer(packets);
    if (s.t == nullptr) return CameraStatus::kIoError;
    if (stats_.bulk) {
      libusb_fill_bulk_transfer(s.t, handle_, ep, s.buf.data(), static_cast<int>(tsize), &UsbCamera::OnTransfer, &s,
                                0);
    } else {
      libusb_fill_iso_transfer(s.t, handle_, ep, s.buf.data(), static_cast<int>(tsize), packets,
                               &UsbCamera::OnTransfer, &s, 0);
      libusb_set_iso_packet_lengths(s.t, static_cast<unsigned>(packet_size));
    }
  }
  streaming_ = true;
  last_frame_us_ = posix_clock_.NowMicros();
  for (Slot& s : slots_) {
    const int r = libusb_submit_transfer(s.t);
    ++stats_.submissions;
    if (r != 0) {
      StopStreaming();
      return FromLibusb(r);
    }
    s.in_flight = true;
  }
  return CameraStatus::kOk;
}

CameraStatus UsbCamera::ReadCalibrationText(char* out, size_t cap, size_t* len) {
  *len = 0;
  if (!open_) return CameraStatus::kNotOpen;
  if (handle_ == nullptr) return CameraStatus::kDisconnected;
  constexpr int kWordsPerRequest = 64;
  uint8_t buf[kWordsPerRequest * 4];
  for (size_t word = 0; word * 4 < kMaxCalibrationBytes; word += kWordsPerRequest) {
    const int r = libusb_control_transfer(handle_, 0xC0, kVendorReadCalibration, static_cast<uint16_t>(word), 0, buf,
                                          sizeof(buf), kControlTimeoutMs);
    if (r == LIBUSB_ERROR_PIPE) return word == 0 ? CameraStatus::kUnsupported : CameraStatus::kOk;
    if (r < 0) return FromLibusb(r);
    for (int i = 0; i + 4 <= r; i += 4) {
      const uint32_t w = static_cast<uint32_t>(buf[i]) << 24 | static_cast<uint32_t>(buf[i + 1]) << 16 |
                         static_cast<uint32_t>(buf[i + 2]) << 8 | buf[i + 3];
      if (w == 0 || w == 0xffffffffu) return CameraStatus::kOk;
      for (int k = 0; k < 4; ++k) {
        const char ch = static_cast<char>(buf[i + k]);
        if (ch == '\0') return CameraStatus::kOk;  // text ends inside the word
        if (*len < cap) out[(*len)++] = ch;
      }
    }
    if (r < static_cast<int>(sizeof(buf))) return CameraStatus::kOk;  // short answer: the end
  }
  return CameraStatus::kOk;
}

CameraStatus LoadCalibrationText(UsbCamera* cam, const char* fallback_path, std::string* text, bool* from_device) {
  text->clear();
  *from_device = false;
  if (cam != nullptr) {
    char buf[UsbCamera::kMaxCalibrationBytes];
    size_t n = 0;
    if (cam->ReadCalibrationText(buf, sizeof(buf), &n) == CameraStatus::kOk && n > 0) {
      text->assign(buf, n);
      *from_device = true;
      return CameraStatus::kOk;
    }
  }
  if (fallback_path == nullptr) return CameraStatus::kNoDevice;
  const int fd = ::open(fallback_path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) return CameraStatus::kNoDevice;
  char buf[4096];
  for (;;) {
    const ssize_t r = ::read(fd, buf, sizeof(buf));
    if (r <= 0) break;
    text->append(buf, static_cast<size_t>(r));
  }
  ::close(fd);
  return text->empty() ? CameraStatus::kNoDevice : CameraStatus::kOk;
}

void UsbCamera::OnDeviceLeft(libusb_device* dev) {
  if (handle_ != nullptr && dev == libusb_get_device(handle_)) disconnected_ = true;
}

bool UsbCamera::DeviceGone() {
  if (handle_ == nullptr) return true;
  uint8_t st[2];
  return libusb_control_transfer(handle_, 0x80, LIBUSB_REQUEST_GET_STATUS, 0, 0, st, 2, 200) ==
         LIBUSB_ERROR_NO_DEVICE;
}

void UsbCamera::OnTransfer(libusb_transfer* t) {
  Slot* s = static_cast<Slot*>(t->user_data);
  s->self->HandleTransfer(s);
}

void UsbCamera::HandleTransfer(Slot* s) {
  libusb_transfer* t = s->t;
  s->in_flight = false;
  switch (t->status) {
    case LIBUSB_TRANSFER_COMPLETED: {
      auto push = [&](const uint8_t* p, size_t n) {
        if (assembler_.Push(p, n) == AssemblyEvent::kFrameReady) {
          ++ready_seq_;
          ready_time_us_ = Now();
        }
      };
      if (t->type == LIBUSB_TRANSFER_TYPE_ISOCHRONOUS) {
        for (int i = 0; i < t->num_iso_packets; ++i) {
          const libusb_iso_packet_descriptor& d = t->iso_packet_desc[i];
          if (d.status != LIBUSB_TRANSFER_COMPLETED) continue;
          push(libusb_get_iso_packet_buffer_simple(t, static_cast<unsigned>(i)), d.actual_length);
        }
      } else {
        push(t->buffer, static_cast<size_t>(t->actual_length));
      }
      break;
    }
    case LIBUSB_TRANSFER_NO_DEVICE:
      disconnected_ = true;
      return;
    case LIBUSB_TRANSFER_STALL:
      ++stats_.stalls;
      s->stalled = true;  // cleared and resubmitted outside the callback
      return;
    case LIBUSB_TRANSFER_CANCELLED:
      return;
    default:
      ++stats_.transfer_errors;
      break;
  }
  if (stopping_ || disconnected_) return;
  const int r = libusb_submit_transfer(t);
  ++stats_.submissions;
  if (r == 0) {
    s->in_flight = true;
  } else if (r == LIBUSB_ERROR_NO_DEVICE) {
    disconnected_ = true;
  } else {
    ++stats_.transfer_errors;
  }
}

void UsbCamera::StopStreaming() {
  if (!streaming_) return;
  stopping_ = true;
  for (Slot& s : slots_)
    if (s.in_flight) (void)libusb_cancel_transfer(s.t);
  // A vanished device may never hand its transfers back: wait briefly, then
  // libusb_close (CloseDevice) takes them off libusb's in-flight list.
  const int64_t deadline = posix_clock_.NowMicros() + (disconnected_ ? 50000 : 1000000);
  for (;;) {
    bool any = false;
    for (Slot& s : slots_) any = any || s.in_flight;
    if (!any || posix_clock_.NowMicros() > deadline) break;
    timeval tv{0, 10000};
    (void)libusb_handle_events_timeout_completed(ctx_, &tv, nullptr);
  }
  bool stuck = false;
  for (Slot& s : slots_) stuck = stuck || s.in_flight;
  if (stuck) CloseDevice();  // detaches the stuck transfers from libusb
  for (Slot& s : slots_) {
    if (s.t != nullptr) libusb_free_transfer(s.t);
    s.t = nullptr;
    s.in_flight = false;
  }
  slots_.clear();
  streaming_ = false;
  stopping_ = false;
}

void UsbCamera::CloseDevice() {
  if (handle_ != nullptr) {
    (void)libusb_release_interface(handle_, vs_interface_);
    libusb_close(handle_);
    handle_ = nullptr;
  }
  if (wrapped_fd_ >= 0) {
    ::close(wrapped_fd_);
    wrapped_fd_ = -1;
  }
}

CameraStatus UsbCamera::TryReconnect() {
  const int64_t now = posix_clock_.NowMicros();
  if (now < next_reconnect_us_) return CameraStatus::kDisconnected;
  next_reconnect_us_ = now + static_cast<int64_t>(cfg_.reconnect_interval_ms) * 1000;
  StopStreaming();
  CloseDevice();
  disconnected_ = false;
  CameraStatus s = OpenDevice();
  if (s == CameraStatus::kOk) s = StartStreaming();
  if (s != CameraStatus::kOk) {
    StopStreaming();
    CloseDevice();
    disconnected_ = true;
    return CameraStatus::kDisconnected;
  }
  ++stats_.reconnects;
  down_counted_ = false;
  next_probe_us_ = 0;
  return CameraStatus::kOk;
}

CameraStatus UsbCamera::Decode(const uint8_t* raw, const StereoFrameBuffers& out) {
  const int32_t w = cfg_.format.width, h = cfg_.format.height;
  const ConstGrayView rv(raw, 2 * w, h);
  if (!cfg_.bayer_grbg) {
    return camera::Deinterlace(rv, order_, cfg_.swap_left_right, out.left, out.right) == Status::kOk
               ? CameraStatus::kOk
               : CameraStatus::kInvalidArgument;
  }
  const GrayView ml(mosaic_l_.data(), w, h), mr(mosaic_r_.data(), w, h);
  if (camera::Deinterlace(rv, order_, cfg_.swap_left_right, ml, mr) != Status::kOk ||
      camera::DemosaicGrbgToGray(ml, out.left) != Status::kOk ||
      camera::DemosaicGrbgToGray(mr, out.right) != Status::kOk ||
      (!out.colour.empty() && camera::DemosaicGrbg(ml, out.colour) != Status::kOk)) {
    return CameraStatus::kInvalidArgument;
  }
  return CameraStatus::kOk;
}

CameraStatus UsbCamera::Grab(const StereoFrameBuffers& out, int32_t timeout_ms, FrameInfo* info) {
  if (!open_) return CameraStatus::kNotOpen;
  if (!started_) return CameraStatus::kNotStarted;
  if (!BuffersFit(out, cfg_.format)) return CameraStatus::kInvalidArgument;
  const int64_t deadline = posix_clock_.NowMicros() + static_cast<int64_t>(timeout_ms > 0 ? timeout_ms : 0) * 1000;
  for (;;) {
    if (disconnected_) {
      if (!down_counted_) {
        ++stats_.disconnects;
        down_counted_ = true;
      }
      if (!cfg_.auto_reconnect) return CameraStatus::kDisconnected;
      if (TryReconnect() != CameraStatus::kOk) {
        const int64_t now = posix_clock_.NowMicros();
        if (now >= deadline) return CameraStatus::kDisconnected;
        const int64_t wait = next_reconnect_us_ - now < deadline - now ? next_reconnect_us_ - now : deadline - now;
        if (wait > 0) ::usleep(static_cast<useconds_t>(wait));
        continue;
      }
    }
    if (ready_seq_ > taken_seq_) {
      stats_.superseded += ready_seq_ - taken_seq_ - 1;
      taken_seq_ = ready_seq_;
      const CameraStatus s = Decode(assembler_.ready_frame(), out);
      if (s != CameraStatus::kOk) return s;
      if (info != nullptr) {
        info->frame_number = delivered_;
        info->timestamp_us = ready_time_us_;
        info->has_device_pts = assembler_.last_has_pts();
        info->device_pts = assembler_.last_pts();
        info->dropped_frames = assembler_.counters().dropped() + stats_.superseded;
        info->reconnects = stats_.reconnects;
      }
      stats_.assembler = assembler_.counters();
      ++delivered_;
      last_frame_us_ = posix_clock_.NowMicros();
      return CameraStatus::kOk;
    }
    for (Slot& s : slots_) {
      if (!s.stalled) continue;
      s.stalled = false;
      const int cr = libusb_clear_halt(handle_, s.t->endpoint);
      if (cr == LIBUSB_ERROR_NO_DEVICE) {
        disconnected_ = true;
        break;
      }
      const int r = libusb_submit_transfer(s.t);
      if (r == 0) {
        s.in_flight = true;
      } else if (r == LIBUSB_ERROR_NO_DEVICE) {
        disconnected_ = true;
      }
    }
    if (disconnected_) continue;
    const int64_t now = posix_clock_.NowMicros();
    if (now - last_frame_us_ > 250000 && now >= next_probe_us_) {
      // Nothing for a while: is the device still there?
      next_probe_us_ = now + 250000;
      if (DeviceGone()) {
        disconnected_ = true;
        continue;
      }
    }
    if (now >= deadline) {
      stats_.assembler = assembler_.counters();
      return CameraStatus::kTimeout;
    }
    const int64_t left_us = deadline - now < 20000 ? deadline - now : 20000;
    timeval tv{0, static_cast<suseconds_t>(left_us)};
    int completed = 0;
    const int r = libusb_handle_events_timeout_completed(ctx_, &tv, &completed);
    if (r == LIBUSB_ERROR_NO_DEVICE) disconnected_ = true;
  }
}

CameraStatus UsbCamera::Stop() {
  if (!open_) return CameraStatus::kNotOpen;
  StopStreaming();
  if (handle_ != nullptr && !stats_.bulk) (void)libusb_set_interface_alt_setting(handle_, vs_interface_, 0);
  started_ = false;
  return CameraStatus::kOk;
}

void UsbCamera::Close() {
  if (!open_) return;
  (void)Stop();
  CloseDevice();
  if (hotplug_) libusb_hotplug_deregister_callback(ctx_, hotplug_handle_);
  hotplug_ = false;
  libusb_exit(ctx_);
  ctx_ = nullptr;
  open_ = false;
}

}  // namespace hpe::hal
