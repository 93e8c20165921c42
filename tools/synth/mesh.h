// Triangle meshes for the synthetic renderer and the builders the parametric
// people and the room are made of (all sizes in millimetres).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "tools/synth/synth_math.h"

namespace hpe::synth {

// What a surface looks like; the renderer's shading pass maps it to an albedo.
enum class Material : uint8_t {
  kNone = 0,
  kSkin,      // face/head skin with features painted from uv (Person)
  kHair,
  kEar,       // skin without facial features
  kNeck,
  kShirt,
  kTrousers,
  kGlasses,
  kWall,
  kFloor,
  kCeiling,
  kWood,
  kFabric,
  kPoster,
  kWindow,
  kDistractorSkin,  // a second person's hand: skin-coloured clutter
  kMetal,
  kScan,  // a real head scan's colour texture (ScanTexture)
  kHat,   // cap or beanie (Person); u < 0 marks a cap's brim
  kCount
};

struct Vertex {
  Vec3 pos = Vec3::Zero();     // object frame
  Vec3 normal = Vec3::Zero();  // object frame, unit
  Vec3 tex = Vec3::Zero();     // solid-texture coordinate (mm, object frame, fixed to the surface)
  float u = 0, v = 0;  // surface parameters (the head's longitude/latitude)
};

struct Mesh {
  std::vector<Vertex> vertices;
  std::vector<uint32_t> indices;  // 3 per triangle, counter-clockwise seen from outside
  Material material = Material::kNone;
  uint8_t object = 0;  // object id written to the id buffer (head parts share one)
  bool two_sided = true;

  void Append(const Mesh& other);
  void RecomputeNormals();
};

// A closed (u wraps) grid surface: f(u, v) with u, v in [0, 1], nu x nv quads.
// v = 0 and v = 1 are poles (collapsed rows are fine).
Mesh GridSurface(int nu, int nv, bool wrap_u, const std::function<Vec3(float, float)>& f);
// Superellipsoid centred at c with half-sizes r; e = exponent (2 = ellipsoid,
// larger = boxier).
Mesh Superellipsoid(const Vec3& c, const Vec3& r, float e_vertical, float e_horizontal, int nu, int nv);
// Axis-aligned box [lo, hi] with outward faces (12 triangles, flat normals).
Mesh Box(const Vec3& lo, const Vec3& hi);
// Quad a, b, c, d (counter-clockwise from the visible side) split n x m.
Mesh Quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, int n, int m);
// Cylinder (capped) between p0 and p1 with radii r0, r1.
Mesh Cylinder(const Vec3& p0, const Vec3& p1, float r0, float r1, int segments);

// Moves and rotates every vertex: p' = R p + t (tex is left as it is).
void TransformMesh(Mesh* m, const Mat3& r, const Vec3& t);

}  // namespace hpe::synth
