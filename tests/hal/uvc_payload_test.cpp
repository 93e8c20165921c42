// hal/camera/uvc_payload: header fields and frame assembly, including every
// fault the USB backend relies on it to catch; zero heap over 300 frames.
#include "hal/camera/uvc_payload.h"

#include <gtest/gtest.h>

#include <vector>

#include "tests/support/heap_guard.h"

namespace hpe::hal {
namespace {

std::vector<uint8_t> Payload(bool fid, bool eof, const std::vector<uint8_t>& data, uint8_t extra_bits = 0,
                             bool pts = false, uint32_t pts_value = 0) {
  std::vector<uint8_t> p;
  p.push_back(pts ? 6 : 2);
  p.push_back(static_cast<uint8_t>((fid ? 1 : 0) | (eof ? 2 : 0) | (pts ? 4 : 0) | extra_bits));
  if (pts)
    for (int i = 0; i < 4; ++i) p.push_back(static_cast<uint8_t>(pts_value >> (8 * i)));
  p.insert(p.end(), data.begin(), data.end());
  return p;
}

TEST(UvcPayloadHeader, ParsesFieldsAndRejectsBadLengths) {
  const uint8_t full[12] = {12, 0x8F, 0x78, 0x56, 0x34, 0x12, 0x01, 0x02, 0x03, 0x04, 0xFF, 0x0F};
  UvcPayloadHeader h;
  ASSERT_EQ(ParseUvcPayloadHeader(full, 12, &h), PayloadParse::kOk);
  EXPECT_EQ(h.length, 12);
  EXPECT_TRUE(h.fid);
  EXPECT_TRUE(h.eof);
  EXPECT_TRUE(h.has_pts);
  EXPECT_TRUE(h.has_scr);
  EXPECT_FALSE(h.error);
  EXPECT_EQ(h.pts, 0x12345678u);
  EXPECT_EQ(h.scr_stc, 0x04030201u);
  EXPECT_EQ(h.scr_sof, 0x7FFu);  // 11 bits
  const uint8_t err[2] = {2, 0x40};
  ASSERT_EQ(ParseUvcPayloadHeader(err, 2, &h), PayloadParse::kOk);
  EXPECT_TRUE(h.error);
  EXPECT_EQ(ParseUvcPayloadHeader(err, 0, &h), PayloadParse::kEmpty);
  EXPECT_EQ(ParseUvcPayloadHeader(err, 1, &h), PayloadParse::kTooShort);
  const uint8_t one[2] = {1, 0};
  EXPECT_EQ(ParseUvcPayloadHeader(one, 2, &h), PayloadParse::kBadLength);
  const uint8_t thirteen[13] = {13, 0};
  EXPECT_EQ(ParseUvcPayloadHeader(thirteen, 13, &h), PayloadParse::kBadLength);
  const uint8_t longer[4] = {8, 0};
  EXPECT_EQ(ParseUvcPayloadHeader(longer, 4, &h), PayloadParse::kTooShort);
  const uint8_t pts_no_room[4] = {4, 0x04, 0, 0};  // PTS announced in a 4-byte header
  EXPECT_EQ(ParseUvcPayloadHeader(pts_no_room, 4, &h), PayloadParse::kBadLength);
}

TEST(UvcFrameAssembler, AssemblesFramesAndCountsEveryFault) {
  std::vector<uint8_t> a(6), b(6);
  UvcFrameAssembler as;
  as.Reset(a.data(), b.data(), 6);
  auto push = [&](const std::vector<uint8_t>& p) { return as.Push(p.data(), p.size()); };
  // A good frame in two payloads, with PTS.
  EXPECT_EQ(push(Payload(false, false, {1, 2, 3}, 0, true, 77)), AssemblyEvent::kNone);
  EXPECT_EQ(push(Payload(false, true, {4, 5, 6})), AssemblyEvent::kFrameReady);
  EXPECT_EQ(std::vector<uint8_t>(as.ready_frame(), as.ready_frame() + 6), (std::vector<uint8_t>{1, 2, 3, 4, 5, 6}));
  EXPECT_TRUE(as.last_has_pts());
  EXPECT_EQ(as.last_pts(), 77u);
  // Short: EOF after 3 bytes.
  EXPECT_EQ(push(Payload(true, true, {9, 9, 9})), AssemblyEvent::kFrameDropped);
  // Error bit.
  EXPECT_EQ(push(Payload(false, false, {1, 1, 1}, 0x40)), AssemblyEvent::kNone);
  EXPECT_EQ(push(Payload(false, true, {1, 1, 1})), AssemblyEvent::kFrameDropped);
  // Overflow: 7 bytes.
  EXPECT_EQ(push(Payload(true, false, {1, 2, 3, 4})), AssemblyEvent::kNone);
  EXPECT_EQ(push(Payload(true, true, {5, 6, 7})), AssemblyEvent::kFrameDropped);
  // Missing EOF: 6 bytes, then the FID toggles -> kept.
  EXPECT_EQ(push(Payload(false, false, {6, 5, 4, 3, 2, 1})), AssemblyEvent::kNone);
  EXPECT_EQ(push(Payload(true, false, {7, 7, 7})), AssemblyEvent::kFrameReady);
  EXPECT_EQ(std::vector<uint8_t>(as.ready_frame(), as.ready_frame() + 6), (std::vector<uint8_t>{6, 5, 4, 3, 2, 1}));
  // FID toggle mid-frame: the 3 bytes of fid=1 are cut short by fid=0.
  EXPECT_EQ(push(Payload(false, false, {8, 8, 8})), AssemblyEvent::kFrameDropped);
  EXPECT_EQ(push(Payload(false, true, {8, 8, 8})), AssemblyEvent::kFrameReady);
  // A bad header in the middle of a frame.
  EXPECT_EQ(push(Payload(true, false, {1, 2, 3})), AssemblyEvent::kNone);
  const uint8_t bad[3] = {1, 0, 0};
  EXPECT_EQ(as.Push(bad, 3), AssemblyEvent::kNone);
  EXPECT_EQ(push(Payload(true, true, {4, 5, 6})), AssemblyEvent::kFrameDropped);
  // Empty payloads are ignored.
  EXPECT_EQ(as.Push(nullptr, 0), AssemblyEvent::kNone);
  const AssemblerCounters& c = as.counters();
  EXPECT_EQ(c.frames_ok, 3u);
  EXPECT_EQ(c.dropped_short, 2u);
  EXPECT_EQ(c.dropped_error, 1u);
  EXPECT_EQ(c.dropped_overflow, 1u);
  EXPECT_EQ(c.dropped_header, 1u);
  EXPECT_EQ(c.missing_eof, 1u);
  EXPECT_EQ(c.dropped(), 5u);
}

TEST(UvcFrameAssembler, ToggleThenWholeFrameInOnePayloadKeepsBothIntact) {
  std::vector<uint8_t> a(2), b(2);
  UvcFrameAssembler as;
  as.Reset(a.data(), b.data(), 2);
  std::vector<uint8_t> p1 = Payload(false, false, {1, 2});
  std::vector<uint8_t> p2 = Payload(true, true, {3, 4});
  EXPECT_EQ(as.Push(p1.data(), p1.size()), AssemblyEvent::kNone);
  EXPECT_EQ(as.Push(p2.data(), p2.size()), AssemblyEvent::kFrameReady);
  EXPECT_EQ(as.ready_frame()[0], 3);
  EXPECT_EQ(as.counters().frames_ok, 2u);
  // The first frame was not overwritten while the second was written.
  const uint8_t* other = as.ready_frame() == a.data() ? b.data() : a.data();
  EXPECT_EQ(other[0], 1);
  EXPECT_EQ(other[1], 2);
}

TEST(UvcFrameAssembler, NoHeapOver300Frames) {
  constexpr size_t kFrame = 640 * 480 * 2;
  std::vector<uint8_t> a(kFrame), b(kFrame), payload(32768);
  UvcFrameAssembler as;
  as.Reset(a.data(), b.data(), kFrame);
  int ready = 0;
  const int64_t allocs = test::CountAllocations([&] {
    bool fid = false;
    for (int f = 0; f < 300; ++f) {
      size_t off = 0;
      while (off < kFrame) {
        const size_t n = kFrame - off < payload.size() - 2 ? kFrame - off : payload.size() - 2;
        payload[0] = 2;
        payload[1] = static_cast<uint8_t>((fid ? 1 : 0) | (off + n == kFrame ? 2 : 0));
        off += n;
        ready += as.Push(payload.data(), n + 2) == AssemblyEvent::kFrameReady;
      }
      fid = !fid;
    }
  });
  EXPECT_EQ(allocs, 0);
  EXPECT_EQ(ready, 300);
}

}  // namespace
}  // namespace hpe::hal
