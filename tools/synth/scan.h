// A real textured head scan as a person's head: glTF binary (.glb: POSITION,
// TEXCOORD_0, indices of the first mesh primitive) plus a colour texture
// (JPEG through libjpeg, or binary PPM). Used by `hpe synth --mesh --texture`.
#pragma once

#include <string>
#include <vector>

#include "tools/synth/mesh.h"

namespace hpe::synth {

struct ScanTexture {
  int width = 0, height = 0;
  std::vector<float> rgb;  // linear, 3 per texel, row 0 = top of the image
  Vec3 mean = Vec3::Zero();  // mean linear colour of the skin texels
  // Bilinear lookup; row = (1 - v) * height (the OpenGL / three.js convention).
  Vec3 Sample(float u, float v) const;
};

struct ScanMesh {
  std::vector<Vec3> positions;  // file units and axes
  std::vector<float> uv;        // 2 per vertex
  std::vector<uint32_t> indices;
};

// Errors name the path. A file whose header length is not its size, whose
// numbers (offsets, lengths, strides, counts, accessor numbers) are not whole
// numbers that keep every accessor inside the binary chunk, or that has no
// triangle, is refused.
bool LoadGlb(const std::string& path, ScanMesh* out, std::string* error);
bool ParseGlb(const std::vector<uint8_t>& bytes, const std::string& path, ScanMesh* out, std::string* error);
// JPEG (needs libjpeg at build time; a truncated or corrupt one is refused,
// not filled) or PPM (P6), at least 2x2.
bool LoadTexture(const std::string& path, ScanTexture* out, std::string* error);
bool DecodeTexture(const std::vector<uint8_t>& bytes, const std::string& path, ScanTexture* out, std::string* error);
bool JpegSupported();

// Converts a scan with Y up, face toward +Z (any scale) to the head frame of
// person.h (mm: x person's left, y down, face toward -z, origin at the head
// centre), scaled so the head is `head_height_mm` tall from crown to chin, cut
// below the neck. Landmarks come out in the same frame.
struct ScanHead {
  Mesh mesh;
  Vec3 nose_tip = Vec3::Zero(), ear_left = Vec3::Zero(), ear_right = Vec3::Zero();
};
ScanHead MakeScanHead(const ScanMesh& scan, float head_height_mm, const Vec3& scale);

}  // namespace hpe::synth
