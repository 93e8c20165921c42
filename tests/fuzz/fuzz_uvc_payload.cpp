// Fuzz target for the UVC payload header parser and the frame assembler
// (hal/camera/uvc_payload.h): the input is cut into payloads (one length byte,
// then that many bytes) and pushed into an assembler with a small frame size
// taken from the first byte. Buffers are exactly as large as claimed.
#include <cstdlib>
#include <cstring>
#include <vector>

#include "hal/camera/uvc_payload.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const size_t frame_bytes = 1 + data[0] % 64;
  std::vector<uint8_t> a(frame_bytes), b(frame_bytes);
  hpe::hal::UvcFrameAssembler as;
  as.Reset(a.data(), b.data(), frame_bytes);
  size_t at = 1;
  uint64_t ready = 0;
  while (at < size) {
    const size_t n = data[at] < size - at - 1 ? data[at] : size - at - 1;
    ++at;
    std::vector<uint8_t> p(data + at, data + at + n);  // exact-size copy: ASan sees overreads
    hpe::hal::UvcPayloadHeader h;
    const hpe::hal::PayloadParse r = hpe::hal::ParseUvcPayloadHeader(p.data(), p.size(), &h);
    if (r == hpe::hal::PayloadParse::kOk && (h.length < 2 || h.length > 12 || h.length > n)) std::abort();
    if (as.Push(p.data(), p.size()) == hpe::hal::AssemblyEvent::kFrameReady) {
      ++ready;
      const uint8_t* f = as.ready_frame();
      if (f != a.data() && f != b.data()) std::abort();
    }
    if (as.filled() > frame_bytes) std::abort();
    at += n;
  }
  if (as.counters().frames_ok < ready) std::abort();
  return 0;
}

std::vector<std::vector<uint8_t>> FuzzSeeds() {
  // Frame of 4 bytes: two payloads (fid 0), then one with EOF; then an error payload.
  return {{3, 4, 2, 0, 1, 2, 5, 2, 2, 3, 4, 5},
          {7, 14, 12, 0x8F, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 3, 2, 0x41, 9},
          {0, 2, 1, 0, 0, 2, 2, 3}};
}
