// A small software renderer: z-buffered triangles, perspective-correct
// attributes, deferred Lambert + ambient shading, a directional light and a
// point lamp with a hard shadow map. Everything in millimetres; the world frame
// is the left camera's (x right, y down, z forward).
#pragma once

#include <cstdint>
#include <vector>

#include "tools/synth/mesh.h"
#include "tools/synth/person.h"

namespace hpe::synth {

// Pinhole camera. Pixel (x, y) has its centre at integer coordinates;
// image point = (f * Xc / Zc + cx, f * Yc / Zc + cy), Xc = R (P - position).
struct Camera {
  int width = 320, height = 240;
  float f = 257.5f, cx = 160, cy = 120;
  Mat3 rotation = Mat3::Identity();  // world -> camera
  Vec3 position = Vec3::Zero();
};

struct Lighting {
  Vec3 sky{0.5f, 0.5f, 0.5f}, ground{0.3f, 0.3f, 0.3f};  // hemispherical ambient (irradiance)
  Vec3 sun_dir{0, -1, 0};                                // unit, toward the light
  Vec3 sun{0, 0, 0};
  bool lamp = false;
  Vec3 lamp_pos = Vec3::Zero(), lamp_target = Vec3::Zero(), lamp_colour = Vec3::Zero();
  float lamp_ref = 700;  // distance (mm) at which the lamp gives lamp_colour
  bool shadows = true;
  Vec3 window{1.5f, 1.6f, 1.8f};  // radiance of the window pane
};

// One mesh placed in the world: p_world = rotation * p + translation.
struct Instance {
  const Mesh* mesh = nullptr;
  Mat3 rotation = Mat3::Identity();
  Vec3 translation = Vec3::Zero();
  const PersonParams* person = nullptr;  // albedo from the person's materials
  uint32_t seed = 0;                     // texture seed for room materials
};

struct View {
  std::vector<float> rgb;    // linear radiance, 3 per pixel
  std::vector<float> depth;  // Z along the optical axis (mm), +inf where nothing
  std::vector<uint8_t> object;  // object id, 0 nothing
};

Vec3 RoomAlbedo(Material m, const Vec3& tex, float footprint, uint32_t seed);

class Renderer {
 public:
  // Renders every view of `cams` (texture filtering follows cams[0], so the
  // views agree); views[i] is resized as needed.
  void Render(const std::vector<Instance>& scene, const Lighting& light, const std::vector<Camera>& cams,
              std::vector<View>* views);

 private:
  struct XVertex {
    Vec3 pos = Vec3::Zero(), normal = Vec3::Zero(), tex = Vec3::Zero();
    float u, v;
  };
  struct XTri {
    uint32_t a, b, c;
    Material material;
    uint8_t object;
    const PersonParams* person;
    uint32_t seed;
  };
  struct GBuffer {
    int width = 0, height = 0;
    std::vector<float> invz, b1, b2;
    std::vector<int32_t> tri;
  };
  void Transform(const std::vector<Instance>& scene);
  void Rasterize(const Camera& cam, GBuffer* g, bool depth_only);
  float LampVisibility(const Vec3& p) const;

  std::vector<XVertex> xv_;
  std::vector<XTri> xt_;
  GBuffer g_, shadow_;
  Camera lamp_cam_;
  bool have_shadow_ = false;
};

}  // namespace hpe::synth
