// Non-owning image views with a row stride, and fixed-capacity owning images.
//
// Layout: row-major, pixel (x, y) of an ImageView<T> is at
//   reinterpret_cast<T*>(data_bytes + y * stride_bytes) + x
// with stride_bytes >= width * sizeof(T). Pixel types: uint8_t (8-bit gray),
// Rgb888 (interleaved R, G, B bytes), int16_t (disparity, 1/16 px), uint16_t.
// A view never owns its pixels; whoever made the buffer keeps it alive.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "engine/core/build_info.h"
#include "engine/core/status.h"

namespace hpe {

struct Rgb888 {
  uint8_t r = 0, g = 0, b = 0;
  friend constexpr bool operator==(const Rgb888&, const Rgb888&) = default;
};
static_assert(sizeof(Rgb888) == 3 && alignof(Rgb888) == 1);

// Largest image any stage handles: 640x480 (DESIGN.md section 3), or 320x240
// when the board profile (CMake HPE_BOARD_PROFILE=qvga) chooses it.
inline constexpr int32_t kMaxImageWidth = kProfileMaxWidth;
inline constexpr int32_t kMaxImageHeight = kProfileMaxHeight;

template <typename T>
class ImageView {
  using Byte = std::conditional_t<std::is_const_v<T>, const uint8_t, uint8_t>;
  using Void = std::conditional_t<std::is_const_v<T>, const void, void>;

 public:
  constexpr ImageView() = default;
  constexpr ImageView(T* data, int32_t width, int32_t height, int32_t stride_bytes)
      : data_(data), width_(width), height_(height), stride_(stride_bytes) {}
  // Tightly packed rows.
  constexpr ImageView(T* data, int32_t width, int32_t height)
      : ImageView(data, width, height, width * static_cast<int32_t>(sizeof(T))) {}

  // Read-only view of a mutable one.
  template <typename U, typename = std::enable_if_t<std::is_same_v<const U, T> && !std::is_same_v<U, T>>>
  constexpr ImageView(const ImageView<U>& v)  // NOLINT(google-explicit-constructor)
      : data_(v.data()), width_(v.width()), height_(v.height()), stride_(v.stride_bytes()) {}

  constexpr T* data() const { return data_; }
  constexpr int32_t width() const { return width_; }
  constexpr int32_t height() const { return height_; }
  constexpr int32_t stride_bytes() const { return stride_; }
  constexpr bool empty() const { return data_ == nullptr || width_ <= 0 || height_ <= 0; }

  // Dimensions positive, stride large enough and a multiple of the pixel's
  // alignment (so every row is aligned), no negative strides.
  constexpr bool IsValid() const {
    return data_ != nullptr && width_ > 0 && height_ > 0 &&
           stride_ >= width_ * static_cast<int32_t>(sizeof(T)) && stride_ % static_cast<int32_t>(alignof(T)) == 0;
  }

  // Unchecked: 0 <= y < height is the caller's invariant. Rows are aligned for
  // T because IsValid() requires the stride to be a multiple of alignof(T).
  T* Row(int32_t y) const {
    Byte* row = reinterpret_cast<Byte*>(data_) + static_cast<ptrdiff_t>(y) * stride_;
    return static_cast<T*>(static_cast<Void*>(row));
  }
  T& At(int32_t x, int32_t y) const { return Row(y)[x]; }

  constexpr bool Contains(int32_t x, int32_t y) const {
    return x >= 0 && y >= 0 && x < width_ && y < height_;
  }

  // Window (x, y, w, h) that must lie inside this view; kOutOfRange otherwise.
  Status Sub(int32_t x, int32_t y, int32_t w, int32_t h, ImageView* out) const {
    if (x < 0 || y < 0 || w <= 0 || h <= 0 || x > width_ - w || y > height_ - h) {
      return Status::kOutOfRange;
    }
    *out = ImageView(Row(y) + x, w, h, stride_);
    return Status::kOk;
  }

 private:
  T* data_ = nullptr;
  int32_t width_ = 0;
  int32_t height_ = 0;
  int32_t stride_ = 0;
};

using GrayView = ImageView<uint8_t>;
using ConstGrayView = ImageView<const uint8_t>;
using RgbView = ImageView<Rgb888>;
using ConstRgbView = ImageView<const Rgb888>;

template <typename A, typename B>
constexpr bool SameSize(const ImageView<A>& a, const ImageView<B>& b) {
  return a.width() == b.width() && a.height() == b.height();
}

// An image that owns MaxW x MaxH pixels inside the object; the used size is
// set at run time up to the capacity. Large ones belong in static storage.
template <typename T, int32_t MaxW, int32_t MaxH>
class StaticImage {
  static_assert(MaxW > 0 && MaxH > 0);

 public:
  static constexpr int32_t kMaxWidth = MaxW;
  static constexpr int32_t kMaxHeight = MaxH;
  static constexpr size_t kBytes = sizeof(T) * static_cast<size_t>(MaxW) * MaxH;

  // Sets the used size; rows are packed (stride = width * sizeof(T)).
  Status Resize(int32_t w, int32_t h) {
    if (w <= 0 || h <= 0 || w > MaxW || h > MaxH) return Status::kCapacityExceeded;
    width_ = w;
    height_ = h;
    return Status::kOk;
  }
  void Fill(const T& v) {
    for (size_t i = 0; i < static_cast<size_t>(width_) * height_; ++i) pixels_[i] = v;
  }
  int32_t width() const { return width_; }
  int32_t height() const { return height_; }
  ImageView<T> view() { return ImageView<T>(pixels_, width_, height_); }
  ImageView<const T> view() const { return ImageView<const T>(pixels_, width_, height_); }

 private:
  T pixels_[static_cast<size_t>(MaxW) * MaxH] = {};
  int32_t width_ = 0;
  int32_t height_ = 0;
};

}  // namespace hpe
