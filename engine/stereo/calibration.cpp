#include "engine/stereo/calibration.h"

#include <cstring>

#include "engine/core/rounding.h"

#include "engine/core/byte_io.h"

namespace hpe::stereo {
namespace {

bool InRangeQ16(int32_t v_q16, int32_t size) {
  const int64_t v = v_q16;
  const int64_t s = static_cast<int64_t>(size) << 16;
  return v >= -s && v <= 2 * s;
}

// Row by row with memcpy: a byte loop here may alias the views' own fields
// (uint8_t stores alias anything), so the compiler reloads the width after
// every byte and vectorises nothing (6 aarch64 instructions a pixel).
void CopyGray(const ConstGrayView& src, const GrayView& dst) {
  const int32_t w = src.width(), h = src.height();
  for (int32_t y = 0; y < h; ++y) std::memcpy(dst.Row(y), src.Row(y), static_cast<size_t>(w));
}

bool HasCalibSize(const Calibration& c, const ConstGrayView& v) {
  return v.IsValid() && v.width() == c.width && v.height() == c.height;
}

// Kept out of line: inlined twice into RectifyStereo, GCC for armhf spills
// integers into VFP registers, which the engine rules (rightly) refuse.
[[gnu::noinline]] Status RectifyOne(const Calibration& c, const RemapTable& table, const ConstGrayView& in,
                                    const GrayView& out) {
  if (c.rectified_input) {
    CopyGray(in, out);
    return Status::kOk;
  }
  return RemapBilinear(in, table, out);
}

}  // namespace

Status ParseCalibrationPayload(std::span<const uint8_t> payload, Calibration* out, Refusal* why) {
  if (out == nullptr) return Status::kInvalidArgument;
  if (payload.size() < kCalibrationHeaderBytes) {
    return Refuse(why, Status::kBlobTruncated, "payload size", static_cast<int64_t>(payload.size()), kCalibrationHeaderBytes, INT32_MAX);
  }
  ByteReader r(payload);
  const uint16_t width = r.U16();
  const uint16_t height = r.U16();
  const uint8_t flags = r.U8();
  const uint8_t frac_bits = r.U8();
  const uint16_t reserved = r.U16();
  const int32_t focal_q16 = r.I32();
  const int32_t baseline_um = r.I32();
  const int32_t cx_left_q16 = r.I32();
  const int32_t cy_q16 = r.I32();
  const int32_t cx_right_q16 = r.I32();
  const uint32_t table_bytes = r.U32();
  if (!r.ok()) return Refuse(why, Status::kBlobTruncated, "header");

  if (width == 0 || width > kMaxImageWidth) {
    return Refuse(why, width == 0 ? Status::kMalformed : Status::kCapacityExceeded, "width", width, 1, kMaxImageWidth);
  }
  if (height == 0 || height > kMaxImageHeight) {
    return Refuse(why, height == 0 ? Status::kMalformed : Status::kCapacityExceeded, "height", height, 1,
                  kMaxImageHeight);
  }
  if ((flags & ~kCalibKnownFlags) != 0) return Refuse(why, Status::kMalformed, "flags (unknown bits)", flags, 0, kCalibKnownFlags);
  if (frac_bits != kRemapFracBits) return Refuse(why, Status::kMalformed, "frac_bits", frac_bits, kRemapFracBits, kRemapFracBits);
  if (reserved != 0) return Refuse(why, Status::kMalformed, "reserved", reserved, 0, 0);
  if (focal_q16 <= 0 || focal_q16 >= kCalibMaxFocalQ16) {
    return Refuse(why, Status::kMalformed, "focal_q16", focal_q16, 1, kCalibMaxFocalQ16 - 1);
  }
  if (baseline_um <= 0 || baseline_um > kCalibMaxBaselineUm) {
    return Refuse(why, Status::kMalformed, "baseline_um", baseline_um, 1, kCalibMaxBaselineUm);
  }
  if (!InRangeQ16(cx_left_q16, width)) return Refuse(why, Status::kMalformed, "cx_left_q16 (outside the image)");
  if (!InRangeQ16(cx_right_q16, width)) return Refuse(why, Status::kMalformed, "cx_right_q16 (outside the image)");
  if (!InRangeQ16(cy_q16, height)) return Refuse(why, Status::kMalformed, "cy_q16 (outside the image)");
  const bool rectified = (flags & kCalibFlagRectifiedInput) != 0;
  // width, height <= capacity, so this cannot overflow.
  const size_t want_table = rectified ? 0 : kRemapEntryBytes * static_cast<size_t>(width) * height;
  if (table_bytes != want_table) {
    return Refuse(why, Status::kMalformed, "table_bytes", table_bytes, static_cast<int64_t>(want_table),
                  static_cast<int64_t>(want_table));
  }
  const size_t need = kCalibrationHeaderBytes + 2 * want_table;
  if (payload.size() != need) {
    return Refuse(why, payload.size() < need ? Status::kBlobTruncated : Status::kMalformed, "payload size",
                  static_cast<int64_t>(payload.size()), static_cast<int64_t>(need), static_cast<int64_t>(need));
  }

  Calibration c;
  c.width = width;
  c.height = height;
  c.rectified_input = rectified;
  c.swap_inputs = (flags & kCalibFlagSwapInputs) != 0;
  c.focal_q16 = focal_q16;
  c.baseline_um = baseline_um;
  c.cx_left_q16 = cx_left_q16;
  c.cy_q16 = cy_q16;
  c.cx_right_q16 = cx_right_q16;
  if (!rectified) {
    c.left = RemapTable{r.Bytes(want_table), width, height};
    c.right = RemapTable{r.Bytes(want_table), width, height};
    if (!r.ok() || !c.left.IsValid() || !c.right.IsValid()) return Refuse(why, Status::kBlobTruncated, "tables");
  }
  *out = c;
  return Status::kOk;
}

Status ParseCalibrationBlob(std::span<const uint8_t> blob, Calibration* out, Refusal* why) {
  if (out == nullptr) return Status::kInvalidArgument;
  BlobView view;
  HPE_RETURN_IF_ERROR(ParseWholeBlob(blob, BlobKind::kCalibration, kCalibrationPayloadVersion, &view));
  return ParseCalibrationPayload(view.payload, out, why);
}

Status RectifyStereo(const Calibration& calib, ConstGrayView in_first, ConstGrayView in_second,
                     GrayView out_left, GrayView out_right) {
  const ConstGrayView& in_left = calib.swap_inputs ? in_second : in_first;
  const ConstGrayView& in_right = calib.swap_inputs ? in_first : in_second;
  if (!HasCalibSize(calib, in_left) || !HasCalibSize(calib, in_right) || !HasCalibSize(calib, out_left) ||
      !HasCalibSize(calib, out_right)) {
    return Status::kInvalidArgument;
  }
  HPE_RETURN_IF_ERROR(RectifyOne(calib, calib.left, in_left, out_left));
  return RectifyOne(calib, calib.right, in_right, out_right);
}

Status RectifyColour(const Calibration& calib, ConstRgbView in_left, RgbView out_left) {
  const auto fits = [&](int32_t w, int32_t h, bool valid) { return valid && w == calib.width && h == calib.height; };
  if (!fits(in_left.width(), in_left.height(), in_left.IsValid()) ||
      !fits(out_left.width(), out_left.height(), out_left.IsValid())) {
    return Status::kInvalidArgument;
  }
  if (!calib.rectified_input) return RemapBilinearRgb(in_left, calib.left, out_left);
  for (int32_t y = 0; y < calib.height; ++y) {
    const Rgb888* s = in_left.Row(y);
    Rgb888* d = out_left.Row(y);
    for (int32_t x = 0; x < calib.width; ++x) d[x] = s[x];
  }
  return Status::kOk;
}

CameraGeometry GeometryOf(const Calibration& calibration) {
  CameraGeometry g;
  g.focal_q4 = RoundingShiftRight32(calibration.focal_q16, 12);  // Q16.16 -> 1/16 px
  g.baseline_um = calibration.baseline_um;
  g.cx_q4 = RoundingShiftRight32(calibration.cx_left_q16, 12);
  g.cy_q4 = RoundingShiftRight32(calibration.cy_q16, 12);
  return g;
}

}  // namespace hpe::stereo
