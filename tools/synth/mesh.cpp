#include "tools/synth/mesh.h"

#include <cmath>

namespace hpe::synth {

void Mesh::Append(const Mesh& other) {
  const uint32_t base = static_cast<uint32_t>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  for (uint32_t i : other.indices) indices.push_back(base + i);
}

void Mesh::RecomputeNormals() {
  for (Vertex& v : vertices) v.normal = Vec3::Zero();
  for (size_t t = 0; t + 2 < indices.size(); t += 3) {
    Vertex& a = vertices[indices[t]];
    Vertex& b = vertices[indices[t + 1]];
    Vertex& c = vertices[indices[t + 2]];
    const Vec3 n = (b.pos - a.pos).cross(c.pos - a.pos);  // area-weighted
    a.normal += n;
    b.normal += n;
    c.normal += n;
  }
  for (Vertex& v : vertices) v.normal = v.normal.normalized();
}

Mesh GridSurface(int nu, int nv, bool wrap_u, const std::function<Vec3(float, float)>& f) {
  Mesh m;
  const int cols = wrap_u ? nu : nu + 1;
  for (int j = 0; j <= nv; ++j) {
    const float v = static_cast<float>(j) / nv;
    for (int i = 0; i < cols; ++i) {
      const float u = static_cast<float>(i) / nu;
      Vertex vx;
      vx.pos = f(u, v);
      vx.tex = vx.pos;
      vx.u = u;
      vx.v = v;
      m.vertices.push_back(vx);
    }
  }
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      const uint32_t i1 = wrap_u ? (i + 1) % nu : i + 1;
      const uint32_t a = j * cols + i, b = j * cols + i1, c = (j + 1) * cols + i1, d = (j + 1) * cols + i;
      // Orientation fixed below from the geometry: emit both halves of the quad.
      m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
    }
  }
  m.RecomputeNormals();
  return m;
}

Mesh Superellipsoid(const Vec3& c, const Vec3& r, float e_vertical, float e_horizontal, int nu, int nv) {
  auto spow = [](float x, float e) {
    const float s = x < 0 ? -1.0f : 1.0f;
    return s * std::pow(std::fabs(x), 2.0f / e);
  };
  Mesh m = GridSurface(nu, nv, true, [&](float u, float v) {
    const float lon = u * 2 * kPi, lat = (0.5f - v) * kPi;  // v = 0: top (-y)
    const float cl = spow(std::cos(lat), e_vertical), sl = spow(std::sin(lat), e_vertical);
    return Vec3(c.x() + r.x() * cl * spow(std::sin(lon), e_horizontal), c.y() - r.y() * sl,
                c.z() - r.z() * cl * spow(std::cos(lon), e_horizontal));
  });
  return m;
}

Mesh Quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, int n, int mm) {
  Mesh m;
  for (int j = 0; j <= mm; ++j) {
    const float t = static_cast<float>(j) / mm;
    for (int i = 0; i <= n; ++i) {
      const float s = static_cast<float>(i) / n;
      Vertex v;
      v.pos = Mix(Mix(a, b, s), Mix(d, c, s), t);
      v.tex = v.pos;
      v.u = s;
      v.v = t;
      m.vertices.push_back(v);
    }
  }
  for (int j = 0; j < mm; ++j)
    for (int i = 0; i < n; ++i) {
      const uint32_t p = j * (n + 1) + i;
      m.indices.insert(m.indices.end(), {p, p + 1, p + n + 2, p, p + n + 2, p + n + 1});
    }
  const Vec3 nrm = (b - a).cross(d - a).normalized();
  for (Vertex& v : m.vertices) v.normal = nrm;
  return m;
}

Mesh Box(const Vec3& lo, const Vec3& hi) {
  Mesh m;
  const Vec3 p[8] = {{lo.x(), lo.y(), lo.z()}, {hi.x(), lo.y(), lo.z()}, {hi.x(), hi.y(), lo.z()},
                     {lo.x(), hi.y(), lo.z()}, {lo.x(), lo.y(), hi.z()}, {hi.x(), lo.y(), hi.z()},
                     {hi.x(), hi.y(), hi.z()}, {lo.x(), hi.y(), hi.z()}};
  const int faces[6][4] = {{0, 1, 2, 3}, {5, 4, 7, 6}, {4, 0, 3, 7}, {1, 5, 6, 2}, {4, 5, 1, 0}, {3, 2, 6, 7}};
  for (const auto& f : faces) m.Append(Quad(p[f[0]], p[f[1]], p[f[2]], p[f[3]], 1, 1));
  return m;
}

Mesh Cylinder(const Vec3& p0, const Vec3& p1, float r0, float r1, int segments) {
  const Vec3 axis = (p1 - p0).normalized();
  const Vec3 helper = std::fabs(axis.y()) < 0.9f ? Vec3(0, 1, 0) : Vec3(1, 0, 0);
  const Vec3 e1 = axis.cross(helper).normalized(), e2 = axis.cross(e1);
  Mesh m = GridSurface(segments, 3, true, [&](float u, float v) -> Vec3 {
    const float a = u * 2 * kPi;
    const Vec3 radial = e1 * std::cos(a) + e2 * std::sin(a);
    if (v < 0.34f) return p0 + radial * (r0 * (v < 0.1f ? 0.0f : 1.0f));
    if (v > 0.66f) return p1 + radial * (r1 * (v > 0.9f ? 0.0f : 1.0f));
    return Mix(p0 + radial * r0, p1 + radial * r1, (v - 0.34f) / 0.32f);
  });
  return m;
}

void TransformMesh(Mesh* m, const Mat3& r, const Vec3& t) {
  for (Vertex& v : m->vertices) {
    v.pos = r * v.pos + t;
    v.normal = r * v.normal;
  }
}

}  // namespace hpe::synth
