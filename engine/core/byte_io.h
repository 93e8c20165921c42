// Bounds-checked little-endian reading and writing of byte spans, for every
// parser and serialiser in the engine (blobs and their payloads).
//
// ByteReader never reads past its span: a read that does not fit returns 0,
// leaves the position unchanged and latches the error; ok() then stays false.
// A parser reads its fields and checks ok() once.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace hpe {

class ByteReader {
 public:
  constexpr explicit ByteReader(std::span<const uint8_t> bytes) : bytes_(bytes) {}

  constexpr bool ok() const { return ok_; }
  constexpr size_t position() const { return pos_; }
  constexpr size_t remaining() const { return bytes_.size() - pos_; }

  constexpr uint8_t U8() { return static_cast<uint8_t>(Take(1)); }
  constexpr uint16_t U16() { return static_cast<uint16_t>(Take(2)); }
  constexpr uint32_t U32() { return static_cast<uint32_t>(Take(4)); }
  constexpr uint64_t U64() { return Take(8); }
  constexpr int8_t I8() { return static_cast<int8_t>(U8()); }
  constexpr int16_t I16() { return static_cast<int16_t>(U16()); }
  constexpr int32_t I32() { return static_cast<int32_t>(U32()); }
  constexpr int64_t I64() { return static_cast<int64_t>(U64()); }

  // A view of the next n bytes (empty and error latched when they do not fit).
  constexpr std::span<const uint8_t> Bytes(size_t n) {
    if (!ok_ || n > remaining()) {
      ok_ = false;
      return {};
    }
    const std::span<const uint8_t> s = bytes_.subspan(pos_, n);
    pos_ += n;
    return s;
  }

  constexpr void Skip(size_t n) { (void)Bytes(n); }

 private:
  constexpr uint64_t Take(size_t n) {
    if (!ok_ || n > remaining()) {
      ok_ = false;
      return 0;
    }
    uint64_t v = 0;
    for (size_t i = 0; i < n; ++i) v |= static_cast<uint64_t>(bytes_[pos_ + i]) << (8 * i);
    pos_ += n;
    return v;
  }

  std::span<const uint8_t> bytes_;
  size_t pos_ = 0;
  bool ok_ = true;
};

class ByteWriter {
 public:
  constexpr explicit ByteWriter(std::span<uint8_t> out) : out_(out) {}

  constexpr bool ok() const { return ok_; }
  constexpr size_t position() const { return pos_; }

  constexpr void U8(uint8_t v) { Put(v, 1); }
  constexpr void U16(uint16_t v) { Put(v, 2); }
  constexpr void U32(uint32_t v) { Put(v, 4); }
  constexpr void U64(uint64_t v) { Put(v, 8); }
  constexpr void I16(int16_t v) { Put(static_cast<uint16_t>(v), 2); }
  constexpr void I32(int32_t v) { Put(static_cast<uint32_t>(v), 4); }
  constexpr void I64(int64_t v) { Put(static_cast<uint64_t>(v), 8); }
  constexpr void Bytes(std::span<const uint8_t> b) {
    if (!ok_ || b.size() > out_.size() - pos_) {
      ok_ = false;
      return;
    }
    for (size_t i = 0; i < b.size(); ++i) out_[pos_ + i] = b[i];
    pos_ += b.size();
  }

 private:
  constexpr void Put(uint64_t v, size_t n) {
    if (!ok_ || n > out_.size() - pos_) {
      ok_ = false;
      return;
    }
    for (size_t i = 0; i < n; ++i) out_[pos_ + i] = static_cast<uint8_t>(v >> (8 * i));
    pos_ += n;
  }

  std::span<uint8_t> out_;
  size_t pos_ = 0;
  bool ok_ = true;
};

}  // namespace hpe
