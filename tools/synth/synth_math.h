// Small float maths for the synthetic renderer (host only): Eigen's float
// vector and 3x3 matrix, the rotations of the angle convention, a seeded PRNG
// and band-limited value noise for solid textures.
#pragma once

#include <cmath>
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace hpe::synth {

constexpr float kPi = 3.14159265358979f;
inline float Deg(float rad) { return rad * 180.0f / kPi; }
inline float Rad(float deg) { return deg * kPi / 180.0f; }
inline float Clamp(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }
inline float Lerp(float a, float b, float t) { return a + (b - a) * t; }
inline float Smooth(float e0, float e1, float x) {
  const float t = Clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

using Vec3 = Eigen::Vector3f;
using Mat3 = Eigen::Matrix3f;

inline Vec3 Mix(const Vec3& a, const Vec3& b, float t) { return a + (b - a) * t; }

// Right-handed rotations about the camera axes (x right, y down, z forward).
inline Mat3 RotX(float a) {
  const float c = std::cos(a), s = std::sin(a);
  Mat3 r;
  r << 1, 0, 0,
       0, c, -s,
       0, s, c;
  return r;
}
inline Mat3 RotY(float a) {
  const float c = std::cos(a), s = std::sin(a);
  Mat3 r;
  r << c, 0, s,
       0, 1, 0,
       -s, 0, c;
  return r;
}
inline Mat3 RotZ(float a) {
  const float c = std::cos(a), s = std::sin(a);
  Mat3 r;
  r << c, -s, 0,
       s, c, 0,
       0, 0, 1;
  return r;
}

// The project's angle convention (engine/core/fixed_point.h) as a rotation
// from the head frame to the camera frame. Head frame: x toward the person's
// left (image right when frontal), y down, z from the face into the skull (the
// face looks along -z, into the camera). R = RotY(-pan) * RotX(-tilt) * RotZ(roll):
// roll first about the face axis, then tilt about the head's lateral axis, then
// pan about the camera's vertical axis. pan > 0 turns the face toward image
// right, tilt > 0 looks up (-y), roll > 0 tips the top of the head to image right.
inline Mat3 HeadRotation(float pan_deg, float tilt_deg, float roll_deg) {
  return RotY(-Rad(pan_deg)) * RotX(-Rad(tilt_deg)) * RotZ(Rad(roll_deg));
}

// splitmix64-seeded xorshift-style generator; deterministic everywhere.
class Rng {
 public:
  explicit Rng(uint64_t seed) : s_(seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull) { Next(); }
  uint64_t Next() {
    uint64_t z = (s_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  float Uniform() { return static_cast<float>(Next() >> 40) * (1.0f / 16777216.0f); }
  float Uniform(float lo, float hi) { return lo + (hi - lo) * Uniform(); }
  int Int(int n) { return static_cast<int>(Next() % static_cast<uint64_t>(n)); }
  bool Chance(float p) { return Uniform() < p; }
  float Gauss() {
    float u1 = Uniform();
    if (u1 < 1e-7f) u1 = 1e-7f;
    return std::sqrt(-2.0f * std::log(u1)) * std::cos(2.0f * kPi * Uniform());
  }

 private:
  uint64_t s_;
};

inline uint64_t HashMix(uint64_t a, uint64_t b) {
  uint64_t z = a * 0x9E3779B97F4A7C15ull ^ (b + 0x7F4A7C159E3779B9ull + (a << 6) + (a >> 2));
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// 3D value noise in [-1, 1], smooth (C1), period-free.
inline float Lattice(int x, int y, int z, uint32_t seed) {
  uint32_t h = static_cast<uint32_t>(x) * 0x8DA6B343u ^ static_cast<uint32_t>(y) * 0xD8163841u ^
               static_cast<uint32_t>(z) * 0xCB1AB31Fu ^ seed * 0x27D4EB2Du;
  h ^= h >> 15;
  h *= 0x2C1B3C6Du;
  h ^= h >> 12;
  h *= 0x297A2D39u;
  h ^= h >> 15;
  return static_cast<float>(h & 0xFFFFFFu) * (2.0f / 16777215.0f) - 1.0f;
}
inline float ValueNoise(float x, float y, float z, uint32_t seed) {
  const float fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
  const int ix = static_cast<int>(fx), iy = static_cast<int>(fy), iz = static_cast<int>(fz);
  float tx = x - fx, ty = y - fy, tz = z - fz;
  tx = tx * tx * (3 - 2 * tx);
  ty = ty * ty * (3 - 2 * ty);
  tz = tz * tz * (3 - 2 * tz);
  const float c000 = Lattice(ix, iy, iz, seed), c100 = Lattice(ix + 1, iy, iz, seed);
  const float c010 = Lattice(ix, iy + 1, iz, seed), c110 = Lattice(ix + 1, iy + 1, iz, seed);
  const float c001 = Lattice(ix, iy, iz + 1, seed), c101 = Lattice(ix + 1, iy, iz + 1, seed);
  const float c011 = Lattice(ix, iy + 1, iz + 1, seed), c111 = Lattice(ix + 1, iy + 1, iz + 1, seed);
  const float a = Lerp(Lerp(c000, c100, tx), Lerp(c010, c110, tx), ty);
  const float b = Lerp(Lerp(c001, c101, tx), Lerp(c011, c111, tx), ty);
  return Lerp(a, b, tz);
}
// Fractal noise with `octaves` octaves starting at wavelength `wavelength`
// (same units as p); octaves whose wavelength is below 3 pixel footprints fade
// out, so textures stay band-limited (the stereo pair then agrees after
// sub-pixel warping). Result roughly in [-1, 1].
inline float Fbm(const Vec3& p, float wavelength, int octaves, float footprint, uint32_t seed) {
  float sum = 0, amp = 1, norm = 0, wl = wavelength;
  for (int o = 0; o < octaves; ++o) {
    const float fade = Clamp((wl / footprint - 3.0f) / 3.0f, 0.0f, 1.0f);
    if (fade <= 0) break;
    const float inv = 1.0f / wl;
    sum += amp * fade * ValueNoise(p.x() * inv, p.y() * inv, p.z() * inv, seed + o * 101u);
    norm += amp;
    amp *= 0.55f;
    wl *= 0.5f;
  }
  return norm > 0 ? sum / norm * 1.6f : 0.0f;
}

}  // namespace hpe::synth
