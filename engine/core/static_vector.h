// Fixed-capacity containers: the capacity is a template parameter and the
// storage lives inside the object (no heap). Full containers refuse more with
// Status::kCapacityExceeded instead of growing.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>

#include "engine/core/status.h"

namespace hpe {

// A vector of at most N elements of a default-constructible T.
template <typename T, size_t N>
class StaticVector {
  static_assert(N > 0);
  static_assert(std::is_default_constructible_v<T>);

 public:
  static constexpr size_t kCapacity = N;

  constexpr size_t size() const { return size_; }
  constexpr bool empty() const { return size_ == 0; }
  constexpr bool full() const { return size_ == N; }
  static constexpr size_t capacity() { return N; }

  constexpr Status PushBack(const T& v) {
    if (size_ == N) return Status::kCapacityExceeded;
    items_[size_++] = v;
    return Status::kOk;
  }
  constexpr void PopBack() {
    if (size_ > 0) --size_;
  }
  constexpr void Clear() { size_ = 0; }
  // Shrinks, or grows with value-initialised elements, up to N.
  constexpr Status Resize(size_t n) {
    if (n > N) return Status::kCapacityExceeded;
    for (size_t i = size_; i < n; ++i) items_[i] = T{};
    size_ = n;
    return Status::kOk;
  }
  // Removes element i, keeping the order of the rest.
  constexpr Status Erase(size_t i) {
    if (i >= size_) return Status::kOutOfRange;
    for (size_t k = i + 1; k < size_; ++k) items_[k - 1] = items_[k];
    --size_;
    return Status::kOk;
  }

  // Unchecked access: i < size() is the caller's invariant.
  constexpr T& operator[](size_t i) { return items_[i]; }
  constexpr const T& operator[](size_t i) const { return items_[i]; }
  constexpr T& back() { return items_[size_ - 1]; }
  constexpr const T& back() const { return items_[size_ - 1]; }

  constexpr T* begin() { return items_.data(); }
  constexpr T* end() { return items_.data() + size_; }
  constexpr const T* begin() const { return items_.data(); }
  constexpr const T* end() const { return items_.data() + size_; }
  constexpr T* data() { return items_.data(); }
  constexpr const T* data() const { return items_.data(); }
  constexpr std::span<T> span() { return {items_.data(), size_}; }
  constexpr std::span<const T> span() const { return {items_.data(), size_}; }

 private:
  std::array<T, N> items_{};
  size_t size_ = 0;
};

// A FIFO of at most N elements; Push on a full ring refuses (PushOverwrite
// drops the oldest instead).
template <typename T, size_t N>
class RingBuffer {
  static_assert(N > 0);

 public:
  static constexpr size_t kCapacity = N;

  constexpr size_t size() const { return size_; }
  constexpr bool empty() const { return size_ == 0; }
  constexpr bool full() const { return size_ == N; }

  constexpr Status Push(const T& v) {
    if (size_ == N) return Status::kCapacityExceeded;
    items_[(head_ + size_) % N] = v;
    ++size_;
    return Status::kOk;
  }
  constexpr void PushOverwrite(const T& v) {
    if (size_ == N) {
      items_[head_] = v;
      head_ = (head_ + 1) % N;
    } else {
      items_[(head_ + size_) % N] = v;
      ++size_;
    }
  }
  constexpr Status Pop(T* out) {
    if (size_ == 0) return Status::kNoData;
    if (out != nullptr) *out = items_[head_];
    head_ = (head_ + 1) % N;
    --size_;
    return Status::kOk;
  }
  // i = 0 is the oldest; i < size() is the caller's invariant.
  constexpr const T& operator[](size_t i) const { return items_[(head_ + i) % N]; }
  constexpr void Clear() { head_ = size_ = 0; }

 private:
  std::array<T, N> items_{};
  size_t head_ = 0;
  size_t size_ = 0;
};

}  // namespace hpe
