#include "hal/camera/uvc_payload.h"

#include <cstring>

namespace hpe::hal {

namespace {
uint32_t Le32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 | static_cast<uint32_t>(p[2]) << 16 |
         static_cast<uint32_t>(p[3]) << 24;
}
}  // namespace

PayloadParse ParseUvcPayloadHeader(const uint8_t* p, size_t n, UvcPayloadHeader* h) {
  *h = UvcPayloadHeader{};
  if (n == 0) return PayloadParse::kEmpty;
  if (n < 2) return PayloadParse::kTooShort;
  const uint8_t len = p[0];
  if (len < 2 || len > 12) return PayloadParse::kBadLength;
  if (len > n) return PayloadParse::kTooShort;
  const uint8_t info = p[1];
  h->length = len;
  h->fid = (info & 0x01) != 0;
  h->eof = (info & 0x02) != 0;
  h->has_pts = (info & 0x04) != 0;
  h->has_scr = (info & 0x08) != 0;
  h->still = (info & 0x20) != 0;
  h->error = (info & 0x40) != 0;
  size_t need = 2 + (h->has_pts ? 4u : 0u) + (h->has_scr ? 6u : 0u);
  if (need > len) return PayloadParse::kBadLength;
  size_t at = 2;
  if (h->has_pts) {
    h->pts = Le32(p + at);
    at += 4;
  }
  if (h->has_scr) {
    h->scr_stc = Le32(p + at);
    h->scr_sof = static_cast<uint16_t>((p[at + 4] | p[at + 5] << 8) & 0x7ff);
  }
  return PayloadParse::kOk;
}

void UvcFrameAssembler::Reset(uint8_t* buffer_a, uint8_t* buffer_b, size_t frame_bytes) {
  *this = UvcFrameAssembler{};
  buffer_ = buffer_a;
  other_ = buffer_b;
  frame_bytes_ = frame_bytes;
}

AssemblyEvent UvcFrameAssembler::EndFrame(bool by_eof) {
  AssemblyEvent ev = AssemblyEvent::kNone;
  if (in_frame_) {
    if (discarding_) {
      ev = AssemblyEvent::kFrameDropped;  // counted when the fault was seen
    } else if (filled_ == frame_bytes_) {
      ++counters_.frames_ok;
      if (!by_eof) ++counters_.missing_eof;
      last_has_pts_ = cur_has_pts_;
      last_pts_ = cur_pts_;
      ready_ = buffer_;
      uint8_t* t = buffer_;
      buffer_ = other_;
      other_ = t;
      ev = AssemblyEvent::kFrameReady;
    } else {
      ++counters_.dropped_short;
      ev = AssemblyEvent::kFrameDropped;
    }
  }
  filled_ = 0;
  discarding_ = false;
  in_frame_ = false;
  cur_has_pts_ = false;
  return ev;
}

AssemblyEvent UvcFrameAssembler::Push(const uint8_t* payload, size_t n) {
  UvcPayloadHeader h;
  const PayloadParse pr = ParseUvcPayloadHeader(payload, n, &h);
  if (pr == PayloadParse::kEmpty) return AssemblyEvent::kNone;
  if (pr != PayloadParse::kOk) {
    // Nothing of this payload can be trusted, not even its FID.
    if (in_frame_ && !discarding_) {
      ++counters_.dropped_header;
      discarding_ = true;
    }
    return AssemblyEvent::kNone;
  }
  AssemblyEvent ev = AssemblyEvent::kNone;
  if (have_fid_ && h.fid != fid_ && in_frame_) {
    // A new frame started without the EOF of the last one.
    ev = EndFrame(false);
  }
  have_fid_ = true;
  fid_ = h.fid;
  const size_t data_n = n - h.length;
  if (!in_frame_) {
    in_frame_ = true;
  }
  if (h.has_pts && !cur_has_pts_) {
    cur_has_pts_ = true;
    cur_pts_ = h.pts;
  }
  if (h.error && !discarding_) {
    ++counters_.dropped_error;
    discarding_ = true;
  }
  if (!discarding_ && data_n > 0) {
    if (data_n > frame_bytes_ - filled_) {
      ++counters_.dropped_overflow;
      discarding_ = true;
    } else {
      std::memcpy(buffer_ + filled_, payload + h.length, data_n);
      filled_ += data_n;
    }
  }
  if (h.eof) {
    // A toggle in this payload may have ended the last frame already; a
    // ready frame wins over a drop in what is reported.
    const AssemblyEvent end = EndFrame(true);
    if (ev == AssemblyEvent::kNone || end == AssemblyEvent::kFrameReady) ev = end;
    // The next payload starts a new frame whatever its FID.
    have_fid_ = false;
  }
  return ev;
}

}  // namespace hpe::hal
