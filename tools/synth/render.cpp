#include "tools/synth/render.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hpe::synth {
namespace {

constexpr float kNear = 30.0f;  // mm

Vec3 SeedColour(uint32_t seed, float lo, float hi) {
  return Vec3(Lerp(lo, hi, 0.5f + 0.5f * Lattice(1, 2, 3, seed)), Lerp(lo, hi, 0.5f + 0.5f * Lattice(4, 5, 6, seed)),
              Lerp(lo, hi, 0.5f + 0.5f * Lattice(7, 8, 9, seed)));
}

}  // namespace

Vec3 RoomAlbedo(Material m, const Vec3& tex, float fp, uint32_t seed) {
  switch (m) {
    case Material::kWall: {
      static const Vec3 kWalls[4] = {{0.62f, 0.57f, 0.48f}, {0.55f, 0.56f, 0.58f}, {0.5f, 0.57f, 0.48f}, {0.6f, 0.5f, 0.45f}};
      const Vec3 base = kWalls[seed % 4];
      return base * (1.0f + 0.16f * Fbm(tex, 260.0f, 4, fp, seed) + 0.07f * Fbm(tex, 35.0f, 2, fp, seed + 17));
    }
    case Material::kFloor: {
      const float plank = std::floor(tex.x() / 140.0f);
      const float edge = std::fabs(tex.x() - (plank * 140.0f + 70.0f));
      const float tint = 0.85f + 0.15f * Lattice(static_cast<int>(plank), 0, 0, seed);
      const Vec3 q(tex.x() * 3.0f, tex.y(), tex.z() * 0.25f);
      Vec3 c = Vec3(0.36f, 0.22f, 0.12f) * (tint * (1.0f + 0.25f * Fbm(q, 60.0f, 3, fp * 3.0f, seed + 3)));
      if (edge > 67.0f && fp < 6.0f) c = c * 0.55f;
      return c;
    }
    case Material::kCeiling:
      return Vec3(0.72f, 0.72f, 0.7f) * (1.0f + 0.06f * Fbm(tex, 300.0f, 3, fp, seed));
    case Material::kWood: {
      const Vec3 q(tex.x(), tex.y() * 0.12f, tex.z());
      const float rings = std::sin(0.06f * (tex.x() + tex.z()) + 7.0f * Fbm(q, 140.0f, 2, fp * 8.0f, seed));
      const Vec3 base = SeedColour(seed, 0.0f, 1.0f) * 0.08f + Vec3(0.45f, 0.28f, 0.15f);
      return base * (0.85f + 0.15f * rings + 0.1f * Fbm(tex, 40.0f, 2, fp, seed + 5));
    }
    case Material::kFabric: {
      const Vec3 base = SeedColour(seed, 0.08f, 0.6f);
      return base * (1.0f + 0.12f * Fbm(tex, 12.0f, 2, fp, seed) + 0.15f * Fbm(tex, 90.0f, 2, fp, seed + 1));
    }
    case Material::kPoster: {
      const float s = 1.0f / 120.0f;
      Vec3 c(0.5f + 0.45f * ValueNoise(tex.x() * s, tex.y() * s, tex.z() * s, seed),
             0.5f + 0.45f * ValueNoise(tex.x() * s, tex.y() * s, tex.z() * s, seed + 1),
             0.5f + 0.45f * ValueNoise(tex.x() * s, tex.y() * s, tex.z() * s, seed + 2));
      c = c * (1.0f + 0.25f * Fbm(tex, 40.0f, 2, fp, seed + 3));
      return Vec3(Clamp(c.x(), 0.03f, 0.9f), Clamp(c.y(), 0.03f, 0.9f), Clamp(c.z(), 0.03f, 0.9f));
    }
    case Material::kDistractorSkin:
      return Vec3(0.58f, 0.4f, 0.3f) * (1.0f + 0.05f * Fbm(tex, 9.0f, 2, fp, seed));
    case Material::kMetal:
      return Vec3(0.35f, 0.36f, 0.38f) * (1.0f + 0.1f * Fbm(tex, 50.0f, 2, fp, seed));
    case Material::kWindow:
      return Vec3(1, 1, 1);
    default:
      return Vec3(0.5f, 0.5f, 0.5f);
  }
}

void Renderer::Transform(const std::vector<Instance>& scene) {
  xv_.clear();
  xt_.clear();
  for (const Instance& in : scene) {
    const uint32_t base = static_cast<uint32_t>(xv_.size());
    for (const Vertex& v : in.mesh->vertices)
      xv_.push_back({in.rotation * v.pos + in.translation, in.rotation * v.normal, v.tex, v.u, v.v});
    const std::vector<uint32_t>& ix = in.mesh->indices;
    for (size_t i = 0; i + 2 < ix.size(); i += 3)
      xt_.push_back({base + ix[i], base + ix[i + 1], base + ix[i + 2], in.mesh->material, in.mesh->object, in.person,
                     in.seed});
  }
}

void Renderer::Rasterize(const Camera& cam, GBuffer* g, bool depth_only) {
  const int w = cam.width, h = cam.height;
  g->width = w;
  g->height = h;
  const size_t n = static_cast<size_t>(w) * h;
  g->invz.assign(n, 0.0f);
  if (!depth_only) {
    g->tri.assign(n, -1);
    g->b1.resize(n);
    g->b2.resize(n);
  }
  const bool identity = cam.rotation(0, 0) == 1 && cam.rotation(1, 1) == 1 && cam.rotation(2, 2) == 1;
  struct CV {
    Vec3 q = Vec3::Zero();  // camera frame
    Vec3 bary = Vec3::Zero();
  };
  for (size_t t = 0; t < xt_.size(); ++t) {
    const XTri& tr = xt_[t];
    CV in[3];
    const uint32_t id[3] = {tr.a, tr.b, tr.c};
    int behind = 0;
    for (int k = 0; k < 3; ++k) {
      const Vec3 d = xv_[id[k]].pos - cam.position;
      in[k].q = identity ? d : Vec3(cam.rotation * d);
      in[k].bary = Vec3(k == 0, k == 1, k == 2);
      behind += in[k].q.z() < kNear;
    }
    if (behind == 3) continue;
    // Clip against the near plane (Sutherland-Hodgman, one plane).
    CV poly[4];
    int np = 0;
    if (behind == 0) {
      poly[0] = in[0], poly[1] = in[1], poly[2] = in[2];
      np = 3;
    } else {
      for (int k = 0; k < 3; ++k) {
        const CV& a = in[k];
        const CV& b = in[(k + 1) % 3];
        const bool ain = a.q.z() >= kNear, bin = b.q.z() >= kNear;
        if (ain) poly[np++] = a;
        if (ain != bin) {
          const float s = (kNear - a.q.z()) / (b.q.z() - a.q.z());
          poly[np++] = {Mix(a.q, b.q, s), Mix(a.bary, b.bary, s)};
        }
      }
    }
    for (int k = 1; k + 1 < np; ++k) {
      const CV* v[3] = {&poly[0], &poly[k], &poly[k + 1]};
      float sx[3], sy[3], iz[3];
      for (int j = 0; j < 3; ++j) {
        iz[j] = 1.0f / v[j]->q.z();
        sx[j] = cam.f * v[j]->q.x() * iz[j] + cam.cx;
        sy[j] = cam.f * v[j]->q.y() * iz[j] + cam.cy;
      }
      const double area = (static_cast<double>(sx[1]) - sx[0]) * (static_cast<double>(sy[2]) - sy[0]) -
                          (static_cast<double>(sx[2]) - sx[0]) * (static_cast<double>(sy[1]) - sy[0]);
      if (std::fabs(area) < 1e-12) continue;
      const double inv_area = 1.0 / area;
      const int x0 = std::max(0, static_cast<int>(std::ceil(std::min({sx[0], sx[1], sx[2]}))));
      const int x1 = std::min(w - 1, static_cast<int>(std::floor(std::max({sx[0], sx[1], sx[2]}))));
      const int y0 = std::max(0, static_cast<int>(std::ceil(std::min({sy[0], sy[1], sy[2]}))));
      const int y1 = std::min(h - 1, static_cast<int>(std::floor(std::max({sy[0], sy[1], sy[2]}))));
      if (x0 > x1 || y0 > y1) continue;
      // Normalised edge functions l_j(x, y) = A_j (x - ox) + B_j (y - oy) + C_j,
      // relative to the first vertex so tiny triangles do not lose precision.
      const double ox = sx[0], oy = sy[0];
      double A[3], B[3], C[3];
      for (int j = 0; j < 3; ++j) {
        const int p = (j + 1) % 3, q = (j + 2) % 3;
        const double px = sx[p] - ox, py = sy[p] - oy, qx = sx[q] - ox, qy = sy[q] - oy;
        A[j] = (py - qy) / area;
        B[j] = (qx - px) / area;
        C[j] = (px * qy - qx * py) / area;
      }
      (void)inv_area;
      const double eps = -1e-7;
      for (int y = y0; y <= y1; ++y) {
        const double rx = x0 - ox, ry = y - oy;
        double l0 = A[0] * rx + B[0] * ry + C[0], l1 = A[1] * rx + B[1] * ry + C[1], l2 = A[2] * rx + B[2] * ry + C[2];
        float* zrow = g->invz.data() + static_cast<size_t>(y) * w;
        for (int x = x0; x <= x1; ++x, l0 += A[0], l1 += A[1], l2 += A[2]) {
          if (l0 < eps || l1 < eps || l2 < eps) continue;
          const float z = static_cast<float>(l0 * iz[0] + l1 * iz[1] + l2 * iz[2]);
          if (z <= zrow[x]) continue;
          zrow[x] = z;
          if (depth_only) continue;
          const size_t i = static_cast<size_t>(y) * w + x;
          g->tri[i] = static_cast<int32_t>(t);
          const float inv = 1.0f / z;
          const float w0 = static_cast<float>(l0) * iz[0] * inv, w1 = static_cast<float>(l1) * iz[1] * inv,
                      w2 = static_cast<float>(l2) * iz[2] * inv;
          g->b1[i] = w0 * v[0]->bary.y() + w1 * v[1]->bary.y() + w2 * v[2]->bary.y();
          g->b2[i] = w0 * v[0]->bary.z() + w1 * v[1]->bary.z() + w2 * v[2]->bary.z();
        }
      }
    }
  }
}

float Renderer::LampVisibility(const Vec3& p) const {
  if (!have_shadow_) return 1.0f;
  const Vec3 q = lamp_cam_.rotation * (p - lamp_cam_.position);
  if (q.z() < kNear) return 1.0f;
  const float fx = lamp_cam_.f * q.x() / q.z() + lamp_cam_.cx, fy = lamp_cam_.f * q.y() / q.z() + lamp_cam_.cy;
  const int w = shadow_.width, h = shadow_.height;
  if (fx < 0 || fy < 0 || fx > w - 1.001f || fy > h - 1.001f) return 1.0f;
  const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
  const float tx = fx - ix, ty = fy - iy;
  const float bias = 10.0f + 0.01f * q.z();
  auto lit = [&](int x, int y) {
    const float iz = shadow_.invz[static_cast<size_t>(y) * w + x];
    return (iz <= 0.0f || q.z() <= 1.0f / iz + bias) ? 1.0f : 0.0f;
  };
  return Lerp(Lerp(lit(ix, iy), lit(ix + 1, iy), tx), Lerp(lit(ix, iy + 1), lit(ix + 1, iy + 1), tx), ty);
}

void Renderer::Render(const std::vector<Instance>& scene, const Lighting& light, const std::vector<Camera>& cams,
                      std::vector<View>* views) {
  Transform(scene);
  have_shadow_ = false;
  if (light.lamp && light.shadows) {
    // A perspective shadow map from the lamp toward its target.
    const Vec3 fwd = (light.lamp_target - light.lamp_pos).normalized();
    const Vec3 right = Vec3::UnitY().cross(fwd).normalized();
    const Vec3 down = fwd.cross(right);
    lamp_cam_.width = lamp_cam_.height = 640;
    lamp_cam_.cx = lamp_cam_.cy = 319.5f;
    lamp_cam_.f = 320.0f / std::tan(Rad(58.0f));
    lamp_cam_.position = light.lamp_pos;
    lamp_cam_.rotation << right.transpose(), down.transpose(), fwd.transpose();
    Rasterize(lamp_cam_, &shadow_, true);
    have_shadow_ = true;
  }
  views->resize(cams.size());
  const Vec3 tex_eye = cams[0].position;
  const float tex_f = cams[0].f;
  for (size_t c = 0; c < cams.size(); ++c) {
    const Camera& cam = cams[c];
    Rasterize(cam, &g_, false);
    View& out = (*views)[c];
    const size_t n = static_cast<size_t>(cam.width) * cam.height;
    out.rgb.assign(3 * n, 0.0f);
    out.depth.assign(n, std::numeric_limits<float>::infinity());
    out.object.assign(n, 0);
    for (size_t i = 0; i < n; ++i) {
      const int32_t t = g_.tri[i];
      if (t < 0) continue;
      const XTri& tr = xt_[t];
      const XVertex& a = xv_[tr.a];
      const XVertex& b = xv_[tr.b];
      const XVertex& cc = xv_[tr.c];
      const float b1 = g_.b1[i], b2 = g_.b2[i], b0 = 1.0f - b1 - b2;
      const Vec3 p = a.pos * b0 + b.pos * b1 + cc.pos * b2;
      Vec3 nrm = (a.normal * b0 + b.normal * b1 + cc.normal * b2).normalized();
      const Vec3 view_dir = (cam.position - p).normalized();
      if (nrm.dot(view_dir) < 0) nrm = -nrm;
      out.depth[i] = 1.0f / g_.invz[i];
      out.object[i] = tr.object;
      Vec3 radiance = light.window;
      if (tr.material != Material::kWindow) {
        const Vec3 tex = a.tex * b0 + b.tex * b1 + cc.tex * b2;
        const Vec3 to_eye = tex_eye - p;
        const float cosv = std::fabs(nrm.dot(to_eye.normalized()));
        const float footprint = to_eye.norm() / tex_f / std::max(0.25f, cosv);
        const float u = a.u * b0 + b.u * b1 + cc.u * b2, v = a.v * b0 + b.v * b1 + cc.v * b2;
        const Vec3 albedo = tr.person != nullptr ? HeadAlbedo(*tr.person, tr.material, u, v, tex, footprint)
                                                 : RoomAlbedo(tr.material, tex, footprint, tr.seed);
        Vec3 e = Mix(light.ground, light.sky, 0.5f - 0.5f * nrm.y());
        e += light.sun * std::max(0.0f, nrm.dot(light.sun_dir));
        if (light.lamp) {
          const Vec3 d = light.lamp_pos - p;
          const float dist = d.norm();
          const float ndl = nrm.dot(d) / dist;
          if (ndl > 0) {
            const float att = (light.lamp_ref * light.lamp_ref) / (dist * dist);
            e += light.lamp_colour * (ndl * att * LampVisibility(p));
          }
        }
        radiance = albedo.cwiseProduct(e);
      }
      out.rgb[3 * i] = radiance.x();
      out.rgb[3 * i + 1] = radiance.y();
      out.rgb[3 * i + 2] = radiance.z();
    }
  }
}

}  // namespace hpe::synth
