#include "engine/filter/looking.h"

#include "engine/core/int_math.h"
#include "engine/core/rounding.h"
#include "engine/core/angle_math.h"

namespace hpe::filter {
namespace {

constexpr int32_t kMaxMm = 100'000;
constexpr int32_t k180Q8 = 180 * 256;

int64_t ClampMm(int32_t v) { return v > kMaxMm ? kMaxMm : (v < -kMaxMm ? -kMaxMm : v); }

}  // namespace

Status LookingParams::Validate() const {
  if (cone_deg_q8 < 1 || cone_deg_q8 > 90 * 256) return Status::kInvalidArgument;
  if (exit_margin_deg_q8 < 0 || exit_margin_deg_q8 > 30 * 256) return Status::kInvalidArgument;
  if (min_frames < 1 || min_frames > 1000) return Status::kInvalidArgument;
  return Status::kOk;
}

int32_t OffAxisDegQ8(const GazeInput& in) {
  if (in.z_mm <= 0) return k180Q8;
  // Face direction, Q30.
  const int64_t sp = SinDegQ30(in.pan.raw()), cp = CosDegQ30(in.pan.raw());
  const int64_t st = SinDegQ30(in.tilt.raw()), ct = CosDegQ30(in.tilt.raw());
  const int64_t dx = RoundingShiftRight(sp * ct, 30);
  const int64_t dy = -st;
  const int64_t dz = -RoundingShiftRight(cp * ct, 30);
  // Unit vector from the head to the camera, Q30.
  const int64_t hx = ClampMm(in.x_mm), hy = ClampMm(in.y_mm), hz = ClampMm(in.z_mm);
  const int64_t n = IsqrtRound64(static_cast<uint64_t>(hx * hx + hy * hy + hz * hz));  // >= 1
  const int64_t vx = RoundedDiv(-hx * (int64_t{1} << 30), n);
  const int64_t vy = RoundedDiv(-hy * (int64_t{1} << 30), n);
  const int64_t vz = RoundedDiv(-hz * (int64_t{1} << 30), n);
  // cos and |sin| of the angle between them, Q30 (each product < 2^61).
  const int64_t dot = RoundingShiftRight(dx * vx + dy * vy + dz * vz, 30);
  const int64_t cx = RoundingShiftRight(dy * vz - dz * vy, 30);
  const int64_t cy = RoundingShiftRight(dz * vx - dx * vz, 30);
  const int64_t cz = RoundingShiftRight(dx * vy - dy * vx, 30);
  const uint64_t cross2 = static_cast<uint64_t>(cx * cx) + static_cast<uint64_t>(cy * cy) +
                          static_cast<uint64_t>(cz * cz);
  const int64_t cross = IsqrtRound64(cross2);
  const int32_t deg_q16 = Atan2DegQ16(cross, dot);  // 0 .. 180
  return static_cast<int32_t>(RoundingShiftRight(deg_q16, 8));
}

Status LookingDetector::Init(const LookingParams& params) {
  HPE_RETURN_IF_ERROR(params.Validate());
  params_ = params;
  initialised_ = true;
  Reset();
  return Status::kOk;
}

void LookingDetector::Reset() {
  looking_ = false;
  pending_ = 0;
  last_off_axis_ = k180Q8;
}

bool LookingDetector::Decide(bool inside_enter, bool inside_exit) {
  const bool want = looking_ ? inside_exit : inside_enter;
  if (want == looking_) {
    pending_ = 0;
  } else if (++pending_ >= params_.min_frames) {
    looking_ = want;
    pending_ = 0;
  }
  return looking_;
}

bool LookingDetector::Update(const GazeInput& in) {
  if (!initialised_) return false;
  last_off_axis_ = OffAxisDegQ8(in);
  return Decide(last_off_axis_ <= params_.cone_deg_q8,
                last_off_axis_ <= params_.cone_deg_q8 + params_.exit_margin_deg_q8);
}

bool LookingDetector::UpdateNoPose() {
  if (!initialised_) return false;
  last_off_axis_ = k180Q8;
  return Decide(false, false);
}

}  // namespace hpe::filter
