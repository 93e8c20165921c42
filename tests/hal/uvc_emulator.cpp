#include "tests/hal/uvc_emulator.h"

#include <sys/ioctl.h>
#include <linux/usbdevice_fs.h>
#include <umockdev.h>

#include <cerrno>
#include <chrono>
#include <cstring>

namespace hpe::test {

uint8_t EmulatedLeft(uint32_t n, int x, int y) {
  if (y == 0 && x < 4) return static_cast<uint8_t>(n >> (8 * x));
  return static_cast<uint8_t>(x * 7 + y * 13 + n * 29 + ((x * y) >> 3));
}
uint8_t EmulatedRight(uint32_t n, int x, int y) {
  return static_cast<uint8_t>((x + 9) * 7 + y * 13 + n * 29 + 101 + ((x * y) >> 4));
}

namespace {

void Hex(std::string* s, std::initializer_list<int> bytes) {
  static const char* d = "0123456789ABCDEF";
  for (int b : bytes) {
    s->push_back(d[(b >> 4) & 15]);
    s->push_back(d[b & 15]);
  }
}

gboolean OnIoctl(UMockdevIoctlBase*, UMockdevIoctlClient* client, gpointer self) {
  return static_cast<UvcEmulator*>(self)->HandleIoctl(client) ? TRUE : FALSE;
}

int ProbeLength(uint16_t bcd) { return bcd >= 0x0150 ? 48 : (bcd >= 0x0110 ? 34 : 26); }

}  // namespace

std::string UvcEmulator::Descriptors() const {
  const int w = cfg_.width, h = cfg_.height;
  const uint32_t fsize = static_cast<uint32_t>(w) * h * 2;
  const uint32_t interval = 333333;  // 30 fps, 100 ns units
  std::vector<int> b;
  auto put = [&](std::initializer_list<int> v) { b.insert(b.end(), v.begin(), v.end()); };
  auto put16 = [&](uint32_t v) { put({static_cast<int>(v & 255), static_cast<int>((v >> 8) & 255)}); };
  auto put32 = [&](uint32_t v) {
    put({static_cast<int>(v & 255), static_cast<int>((v >> 8) & 255), static_cast<int>((v >> 16) & 255),
         static_cast<int>((v >> 24) & 255)});
  };
  // Interface association, VideoControl interface 0 with its header.
  put({0x08, 0x0B, 0x00, 0x02, 0x0E, 0x03, 0x00, 0x00});
  put({0x09, 0x04, 0x00, 0x00, 0x00, 0x0E, 0x01, 0x00, 0x00});
  put({0x0D, 0x24, 0x01});
  put16(cfg_.bcd_uvc);
  put16(0x0D);
  put32(48000000);
  put({0x01, 0x01});
  // VideoStreaming interface 1, alternate 0.
  put({0x09, 0x04, 0x01, 0x00, cfg_.isochronous ? 0x00 : 0x01, 0x0E, 0x02, 0x00, 0x00});
  put({0x0E, 0x24, 0x01, 0x01});
  put16(0x0E + 0x1B + 0x1E);
  put({0x81, 0x00, 0x03, 0x00, 0x00, 0x00, 0x01, 0x00});
  put({0x1B, 0x24, 0x04, 0x01, 0x01, 'Y', 'U', 'Y', '2', 0x00, 0x00, 0x10, 0x00, 0x80, 0x00, 0x00, 0xAA, 0x00, 0x38,
       0x9B, 0x71, 0x10, 0x01, 0x00, 0x00, 0x00, 0x00});
  put({0x1E, 0x24, 0x05, 0x01, 0x00});
  put16(static_cast<uint32_t>(w));
  put16(static_cast<uint32_t>(h));
  put32(fsize * 8 * 30);
  put32(fsize * 8 * 30);
  put32(fsize);
  put32(interval);
  put({0x01});
  put32(interval);
  if (!cfg_.isochronous) {
    put({0x07, 0x05, 0x81, 0x02, 0x00, 0x02, 0x00});
  } else {
    // Alternate 1: 1024 x 1 (too small); alternate 2: 1024 x 3 = 3072 bytes per microframe.
    put({0x09, 0x04, 0x01, 0x01, 0x01, 0x0E, 0x02, 0x00, 0x00});
    put({0x07, 0x05, 0x81, 0x05, 0x00, 0x04, 0x01});
    put({0x09, 0x04, 0x01, 0x02, 0x01, 0x0E, 0x02, 0x00, 0x00});
    put({0x07, 0x05, 0x81, 0x05, 0x00, 0x14, 0x01});
  }
  const uint32_t total = 9 + static_cast<uint32_t>(b.size());
  std::string s;
  Hex(&s, {0x12, 0x01, 0x00, 0x02, 0xEF, 0x02, 0x01, 0x40, 0x09, 0x12, 0x50, 0x48, 0x00, 0x01, 0x00, 0x00, 0x00,
           0x01});
  Hex(&s, {0x09, 0x02, static_cast<int>(total & 255), static_cast<int>(total >> 8), 0x02, 0x01, 0x00, 0x80, 0xFA});
  for (int v : b) Hex(&s, {v});
  return s;
}

UvcEmulator::UvcEmulator(const EmulatorConfig& cfg) : cfg_(cfg) {
  testbed_ = umockdev_testbed_new();
  if (testbed_ == nullptr) return;
  handler_ = umockdev_ioctl_base_new();
  g_signal_connect_after(handler_, "handle-ioctl", G_CALLBACK(OnIoctl), this);
  node_ = "/dev/bus/usb/001/001";
  sysfs_ = "/sys/devices/usb1";
  GError* err = nullptr;
  if (!umockdev_testbed_attach_ioctl(testbed_, node_.c_str(), handler_, &err)) {
    if (err != nullptr) g_error_free(err);
    return;
  }
  const std::string desc = std::string("P: /devices/usb1\nN: bus/usb/001/001\nE: SUBSYSTEM=usb\nE: DRIVER=usb\n"
                                       "E: BUSNUM=001\nE: DEVNUM=001\nE: DEVNAME=/dev/bus/usb/001/001\n"
                                       "E: DEVTYPE=usb_device\nA: bConfigurationValue=1\\n\nA: busnum=1\\n\n"
                                       "A: devnum=1\\n\nA: speed=480\\n\nH: descriptors=") +
                           Descriptors() + "\n";
  if (!umockdev_testbed_add_from_string(testbed_, desc.c_str(), &err)) {
    if (err != nullptr) g_error_free(err);
    return;
  }
  ok_ = true;
}

UvcEmulator::~UvcEmulator() {
  {
    std::lock_guard<std::mutex> l(mu_);
    for (auto* q : {&ready_, &held_, &discarded_}) {
      for (auto* d : *q) umockdev_ioctl_data_unref(d);
      q->clear();
    }
  }
  if (handler_ != nullptr) g_object_unref(handler_);
  if (testbed_ != nullptr) g_object_unref(testbed_);
}

namespace {
int64_t NowUs() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
}  // namespace

bool UvcEmulator::CanStartFrame() {
  if (frame_open_ || cfg_.frame_interval_us <= 0) return true;
  return NowUs() >= next_frame_us_;
}

void UvcEmulator::ReleaseHeld() {
  while (!paused_ && !held_.empty() && CanStartFrame()) {
    UMockdevIoctlData* d = held_.front();
    held_.pop_front();
    auto* urb = reinterpret_cast<usbdevfs_urb*>(d->data);
    urb->actual_length =
        static_cast<int>(FillPayload(static_cast<uint8_t*>(urb->buffer), static_cast<size_t>(urb->buffer_length)));
    urb->status = 0;
    ready_.push_back(d);
  }
}

void UvcEmulator::ScriptFault(uint32_t frame, FrameFault f) {
  std::lock_guard<std::mutex> l(mu_);
  faults_[frame] = f;
}
void UvcEmulator::StallNextTransfer() {
  std::lock_guard<std::mutex> l(mu_);
  stall_next_ = true;
}
void UvcEmulator::SetPaused(bool paused) {
  std::lock_guard<std::mutex> l(mu_);
  paused_ = paused;
  ReleaseHeld();
}
void UvcEmulator::Unplug() {
  {
    std::lock_guard<std::mutex> l(mu_);
    unplugged_ = true;
    for (auto* q : {&ready_, &held_, &discarded_}) {
      for (auto* d : *q) umockdev_ioctl_data_unref(d);
      q->clear();
    }
  }
  umockdev_testbed_uevent(testbed_, sysfs_.c_str(), "remove");
}
void UvcEmulator::Replug() {
  {
    std::lock_guard<std::mutex> l(mu_);
    unplugged_ = false;
    if (frame_open_) {
      frame_open_ = false;
      ++frame_;
    }
    alt_ = 0;
  }
  umockdev_testbed_uevent(testbed_, sysfs_.c_str(), "add");
}
int UvcEmulator::probe_sets() const {
  std::lock_guard<std::mutex> l(mu_);
  return probe_sets_;
}
int UvcEmulator::commits() const {
  std::lock_guard<std::mutex> l(mu_);
  return commits_;
}
int UvcEmulator::last_probe_length() const {
  std::lock_guard<std::mutex> l(mu_);
  return last_probe_len_;
}
int UvcEmulator::alt_setting() const {
  std::lock_guard<std::mutex> l(mu_);
  return alt_;
}
int UvcEmulator::clear_halts() const {
  std::lock_guard<std::mutex> l(mu_);
  return clear_halts_;
}
uint32_t UvcEmulator::frames_started() const {
  std::lock_guard<std::mutex> l(mu_);
  return frames_started_;
}

// One payload (header + frame bytes) into dst, at most cap bytes. mu_ held.
size_t UvcEmulator::FillPayload(uint8_t* dst, size_t cap) {
  if (cap < 13) return 0;
  const int w = cfg_.width;
  const size_t fbytes = static_cast<size_t>(w) * cfg_.height * 2;
  const size_t per = cap - 12;
  if (!frame_open_) {
    frame_open_ = true;
    offset_ = 0;
    payload_in_frame_ = 0;
    fid_ = !fid_;
    ++frames_started_;
    next_frame_us_ = NowUs() + cfg_.frame_interval_us;
  }
  const auto it = faults_.find(frame_);
  const FrameFault fault = it == faults_.end() ? FrameFault::kNone : it->second;
  const size_t payloads = (fbytes + per - 1) / per;
  if (fault == FrameFault::kFidToggle && payload_in_frame_ == static_cast<int>(payloads / 2)) fid_ = !fid_;
  size_t n = fbytes - offset_ < per ? fbytes - offset_ : per;
  const bool last = offset_ + n == fbytes;
  uint8_t info = static_cast<uint8_t>((fid_ ? 0x01 : 0) | 0x04 | 0x08 | 0x80);
  if (last && fault != FrameFault::kMissingEof) info |= 0x02;
  if (fault == FrameFault::kErrorBit && payload_in_frame_ == 1) info |= 0x40;
  dst[0] = (fault == FrameFault::kCorruptHeader && payload_in_frame_ == 1) ? 1 : 12;
  dst[1] = info;
  const uint32_t pts = frame_ * 1600000u;  // 48 MHz clock, 30 fps
  std::memcpy(dst + 2, &pts, 4);
  const uint32_t stc = pts + static_cast<uint32_t>(payload_in_frame_) * 1000u;
  std::memcpy(dst + 6, &stc, 4);
  dst[10] = static_cast<uint8_t>(payload_in_frame_);
  dst[11] = 0;
  size_t sent = n;
  if (fault == FrameFault::kShort && last) sent = n / 2;
  if (!cfg_.frames.empty()) {
    const std::vector<uint8_t>& f = cfg_.frames[frame_ % cfg_.frames.size()];
    std::memcpy(dst + 12, f.data() + offset_, sent);
  }
  for (size_t i = 0; cfg_.frames.empty() && i < sent; ++i) {
    const size_t o = offset_ + i;
    const size_t p = o / 2;
    const int x = static_cast<int>(p % static_cast<size_t>(w)), y = static_cast<int>(p / static_cast<size_t>(w));
    dst[12 + i] = (o & 1) ? EmulatedRight(frame_, x, y) : EmulatedLeft(frame_, x, y);
  }
  offset_ += n;
  ++payload_in_frame_;
  if (last) {
    frame_open_ = false;
    ++frame_;
  }
  return 12 + sent;
}

bool UvcEmulator::HandleIoctl(UMockdevIoctlClient* client) {
  const gulong request = umockdev_ioctl_client_get_request(client);
  UMockdevIoctlData* arg = umockdev_ioctl_client_get_arg(client);
  std::lock_guard<std::mutex> l(mu_);
  auto fail = [&](int e) {
    umockdev_ioctl_client_complete(client, -1, e);
    return true;
  };
  if (unplugged_) return fail(ENODEV);
  switch (request) {
    case USBDEVFS_GET_CAPABILITIES: {
      UMockdevIoctlData* d = umockdev_ioctl_data_resolve(arg, 0, sizeof(guint32), nullptr);
      *reinterpret_cast<guint32*>(d->data) = USBDEVFS_CAP_BULK_SCATTER_GATHER | USBDEVFS_CAP_BULK_CONTINUATION |
                                             USBDEVFS_CAP_NO_PACKET_SIZE_LIM | USBDEVFS_CAP_REAP_AFTER_DISCONNECT |
                                             USBDEVFS_CAP_ZERO_PACKET;
      umockdev_ioctl_client_complete(client, 0, 0);
      umockdev_ioctl_data_unref(d);
      return true;
    }
    case USBDEVFS_CLAIMINTERFACE:
    case USBDEVFS_RELEASEINTERFACE:
    case USBDEVFS_RESET:
    case USBDEVFS_RESETEP:
    case USBDEVFS_DISCONNECT_CLAIM:
      umockdev_ioctl_client_complete(client, 0, 0);
      return true;
    case USBDEVFS_CLEAR_HALT:
      ++clear_halts_;
      umockdev_ioctl_client_complete(client, 0, 0);
      return true;
    case USBDEVFS_GETDRIVER:
    case USBDEVFS_IOCTL:
      return fail(ENODATA);
    case USBDEVFS_SETINTERFACE: {
      const auto* si = *reinterpret_cast<usbdevfs_setinterface* const*>(arg->data);
      alt_ = static_cast<int>(si->altsetting);
      umockdev_ioctl_client_complete(client, 0, 0);
      return true;
    }
    case USBDEVFS_SUBMITURB: {
      auto* real = *reinterpret_cast<usbdevfs_urb* const*>(arg->data);
      const bool iso = real->type == USBDEVFS_URB_TYPE_ISO;
      const size_t sz = sizeof(usbdevfs_urb) +
                        (iso ? static_cast<size_t>(real->number_of_packets) * sizeof(usbdevfs_iso_packet_desc) : 0);
      UMockdevIoctlData* d = umockdev_ioctl_data_resolve(arg, 0, sz, nullptr);
      auto* urb = reinterpret_cast<usbdevfs_urb*>(d->data);
      auto* buf = static_cast<uint8_t*>(urb->buffer);  // the client's memory (same process)
      bool queue = true;
      if (urb->type == USBDEVFS_URB_TYPE_CONTROL) {
        const uint8_t rt = buf[0], req = buf[1];
        const int sel = buf[3];
        const int len = buf[6] | buf[7] << 8;
        urb->status = 0;
        urb->actual_length = 0;
        const bool probe_or_commit = (sel == 1 || sel == 2) && (buf[4] | buf[5] << 8) == 1;
        if (rt == 0x80 && req == 0x00 && len == 2) {  // GET_STATUS (device)
          buf[8] = buf[9] = 0;
          urb->actual_length = 2;
        } else if (rt == 0xC0 && req == 0x5C) {  // calibration words, big-endian, zero-padded
          const std::string& cal = cfg_.calibration;
          if (cal.empty()) {
            urb->status = -EPIPE;
          } else {
            const size_t from = static_cast<size_t>(buf[2] | buf[3] << 8) * 4;
            // Stored as big-endian words: the text's bytes in order, 4 a word.
            int n = 0;
            for (; n < len; ++n) {
              const size_t at = from + static_cast<size_t>(n);
              buf[8 + n] = at < cal.size() ? static_cast<uint8_t>(cal[at]) : 0;
              if (at >= cal.size() + 4) break;
            }
            urb->actual_length = n;
          }
        } else if (!probe_or_commit || len != ProbeLength(cfg_.bcd_uvc)) {
          urb->status = -EPIPE;
        } else if (rt == 0xA1 && req == 0x81) {
          std::memcpy(buf + 8, probe_, static_cast<size_t>(len));
          urb->actual_length = len;
        } else if (rt == 0x21 && req == 0x01) {
          std::memcpy(probe_, buf + 8, static_cast<size_t>(len));
          last_probe_len_ = len;
          const uint32_t fsize = static_cast<uint32_t>(cfg_.width) * cfg_.height * 2;
          const uint32_t payload = cfg_.isochronous ? 3072u : cfg_.max_payload;
          std::memcpy(probe_ + 18, &fsize, 4);
          std::memcpy(probe_ + 22, &payload, 4);
          if (sel == 1) ++probe_sets_;
          if (sel == 2) ++commits_;
          urb->actual_length = len;
        } else {
          urb->status = -EPIPE;
        }
      } else if (urb->endpoint == 0x81 && (urb->type == USBDEVFS_URB_TYPE_BULK || iso)) {
        if (stall_next_) {
          stall_next_ = false;
          urb->status = -EPIPE;
          urb->actual_length = 0;
        } else if (paused_ || !held_.empty() || !CanStartFrame()) {
          held_.push_back(umockdev_ioctl_data_ref(d));
          queue = false;
        } else if (iso) {
          size_t at = 0;
          int total = 0;
          for (int k = 0; k < urb->number_of_packets; ++k) {
            usbdevfs_iso_packet_desc& p = urb->iso_frame_desc[k];
            p.actual_length = static_cast<unsigned>(FillPayload(buf + at, p.length));
            p.status = 0;
            at += p.length;
            total += static_cast<int>(p.actual_length);
          }
          urb->actual_length = total;
          urb->status = 0;
        } else {
          urb->actual_length = static_cast<int>(FillPayload(buf, static_cast<size_t>(urb->buffer_length)));
          urb->status = 0;
        }
      } else {
        umockdev_ioctl_data_unref(d);
        return fail(EINVAL);
      }
      if (queue) ready_.push_back(umockdev_ioctl_data_ref(d));
      umockdev_ioctl_client_complete(client, 0, 0);
      umockdev_ioctl_data_unref(d);
      return true;
    }
    case USBDEVFS_REAPURB:
    case USBDEVFS_REAPURBNDELAY: {
      UMockdevIoctlData* d = nullptr;
      if (!discarded_.empty()) {
        d = discarded_.front();
        discarded_.pop_front();
        reinterpret_cast<usbdevfs_urb*>(d->data)->status = -ENOENT;
      } else if ((ReleaseHeld(), !ready_.empty())) {
        d = ready_.front();
        ready_.pop_front();
      } else {
        return fail(EAGAIN);
      }
      UMockdevIoctlData* ptr = umockdev_ioctl_data_resolve(arg, 0, sizeof(gpointer), nullptr);
      umockdev_ioctl_data_set_ptr(ptr, 0, d);
      umockdev_ioctl_client_complete(client, 0, 0);
      umockdev_ioctl_data_unref(ptr);
      umockdev_ioctl_data_unref(d);
      return true;
    }
    case USBDEVFS_DISCARDURB: {
      const gulong addr = *reinterpret_cast<const gulong*>(arg->data);
      for (auto* q : {&held_, &ready_}) {
        for (auto it = q->begin(); it != q->end(); ++it) {
          if ((*it)->client_addr == addr) {
            discarded_.push_back(*it);
            q->erase(it);
            umockdev_ioctl_client_complete(client, 0, 0);
            return true;
          }
        }
      }
      return fail(EINVAL);
    }
    default:
      return false;
  }
}

}  // namespace hpe::test
