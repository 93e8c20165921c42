// UVC payload headers and frame assembly: pure code (no libusb, no OS, no
// heap), so it is fuzzed on its own (tests/fuzz/fuzz_uvc_payload.cpp).
//
// A payload (one bulk transfer, or one isochronous packet) starts with a
// header (UVC 1.5, "Video and Still Image Payload Headers"):
//   byte 0  bHeaderLength, 2..12, counts the header itself
//   byte 1  bmHeaderInfo: bit 0 FID (toggles per frame), 1 EOF, 2 PTS (4 bytes
//           follow), 3 SCR (6 bytes follow: 4 source clock, 2 SOF counter),
//           4 RES, 5 STI, 6 ERR, 7 EOH
// then, in that order, the PTS and SCR fields (little-endian), then the
// frame bytes.
#pragma once

#include <cstddef>
#include <cstdint>

namespace hpe::hal {

struct UvcPayloadHeader {
  uint8_t length = 0;  // bHeaderLength
  bool fid = false;
  bool eof = false;
  bool error = false;
  bool still = false;
  bool has_pts = false;
  bool has_scr = false;
  uint32_t pts = 0;        // device clock ticks (dwClockFrequency), valid when has_pts
  uint32_t scr_stc = 0;    // source time clock, valid when has_scr
  uint16_t scr_sof = 0;    // 11-bit USB SOF counter, valid when has_scr
};

enum class PayloadParse : uint8_t {
  kOk = 0,
  kEmpty,         // zero bytes (a bulk zero-length packet or an empty iso packet): not an error
  kTooShort,      // fewer bytes than 2, or than bHeaderLength
  kBadLength,     // bHeaderLength < 2 or > 12, or too small for the PTS/SCR fields it announces
};

// Parses the header at the start of `p` (n bytes). On kOk, `*h` is filled and
// the frame bytes are p[h->length, n).
PayloadParse ParseUvcPayloadHeader(const uint8_t* p, size_t n, UvcPayloadHeader* h);

// What a payload did to the frame being assembled.
enum class AssemblyEvent : uint8_t {
  kNone = 0,       // bytes appended (or an empty payload ignored)
  kFrameReady,     // a frame of exactly the expected size completed; see TakeFrame
  kFrameDropped,   // a frame was discarded (reason in the counters)
};

struct AssemblerCounters {
  uint64_t frames_ok = 0;
  uint64_t dropped_short = 0;      // ended (EOF or FID toggle) before the expected size
  uint64_t dropped_overflow = 0;   // more bytes than the expected size
  uint64_t dropped_error = 0;      // a payload with the ERR bit
  uint64_t dropped_header = 0;     // a payload whose header does not parse
  uint64_t missing_eof = 0;        // frames completed by an FID toggle instead of EOF (kept)
  uint64_t dropped() const { return dropped_short + dropped_overflow + dropped_error + dropped_header; }
};

// Assembles frames of `frame_bytes` bytes into two caller-owned buffers used
// in turn: while one holds the last complete frame (ready_frame()), the next
// frame is written into the other.
// A frame ends at a payload with EOF, or when the FID toggles (a missing
// EOF: the frame so far is complete only if it has exactly frame_bytes).
// Frames with an error bit, a bad header, too few or too many bytes are
// dropped and counted; after a drop, bytes are ignored until the next frame
// starts (FID toggle or the payload after an EOF).
class UvcFrameAssembler {
 public:
  // buffer_a, buffer_b: at least frame_bytes bytes each, owned by the caller.
  void Reset(uint8_t* buffer_a, uint8_t* buffer_b, size_t frame_bytes);
  // One payload. kFrameReady: ready_frame() now points at a whole frame (and
  // last_pts() is its presentation time); it stays valid until the next frame
  // completes. When one payload both ends a frame (FID toggle) and carries a
  // whole frame with EOF, the later frame is the ready one.
  AssemblyEvent Push(const uint8_t* payload, size_t n);
  // Reset, but the counters go on (a stream restarted after a reconnect).
  void Restart(uint8_t* buffer_a, uint8_t* buffer_b, size_t frame_bytes) {
    const AssemblerCounters keep = counters_;
    Reset(buffer_a, buffer_b, frame_bytes);
    counters_ = keep;
  }
  const uint8_t* ready_frame() const { return ready_; }

  const AssemblerCounters& counters() const { return counters_; }
  bool last_has_pts() const { return last_has_pts_; }
  uint32_t last_pts() const { return last_pts_; }
  size_t filled() const { return filled_; }

 private:
  AssemblyEvent EndFrame(bool by_eof);

  uint8_t* buffer_ = nullptr;   // being filled
  uint8_t* other_ = nullptr;
  const uint8_t* ready_ = nullptr;
  size_t frame_bytes_ = 0;
  size_t filled_ = 0;
  bool have_fid_ = false;
  bool fid_ = false;
  bool discarding_ = false;   // the current frame is already known bad
  bool in_frame_ = false;     // bytes or headers of the current frame seen
  bool cur_has_pts_ = false;
  uint32_t cur_pts_ = 0;
  bool last_has_pts_ = false;
  uint32_t last_pts_ = 0;
  AssemblerCounters counters_;
};

}  // namespace hpe::hal
