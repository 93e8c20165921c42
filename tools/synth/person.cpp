#include "tools/synth/person.h"

#include "tools/synth/scan.h"

#include <cmath>
#include <cstdio>
#include <limits>

namespace hpe::synth {
namespace {

inline float Gauss2(float dx, float sx, float dy, float sy) {
  return std::exp(-0.5f * (dx * dx / (sx * sx) + dy * dy / (sy * sy)));
}

// Base skull point for surface parameters (u, v): u = 0.5 faces the camera
// (longitude 0), v = 0 is the crown. X, Y: the point's face-plane position.
struct HeadBase {
  Vec3 pos = Vec3::Zero();     // before facial features and hair
  Vec3 radial = Vec3::Zero();  // unit direction from the centre
  float lon_deg;
  float front;  // 1 on the face, 0 at the sides and back
};

HeadBase BaseHeadPoint(const PersonParams& p, float u, float v) {
  const float lon = (u - 0.5f) * 2.0f * kPi, lat = (0.5f - v) * kPi;
  const float dx = std::sin(lon) * std::cos(lat), dy = -std::sin(lat), dz = -std::cos(lon) * std::cos(lat);
  const float low = Smooth(0.05f, 0.95f, dy);
  HeadBase b;
  const float zs = dz < 0 ? p.half_depth_front * (1.0f - 0.18f * low) : p.half_depth_back * (1.0f - 0.45f * low);
  b.pos = Vec3(p.half_width * dx * (1.0f - p.jaw * low), p.half_height * dy, zs * dz);
  b.radial = Vec3(dx, dy, dz);
  b.lon_deg = std::fabs(Deg(lon));
  b.front = Smooth(0.35f, 0.8f, std::cos(lon));
  return b;
}

float NoseTipY(const PersonParams& p) { return p.eye_y + 37.0f; }
float MouthY(const PersonParams& p) { return p.eye_y + 62.0f; }

// Forward (-z) displacement of the face features at face-plane (X, Y).
float FaceRelief(const PersonParams& p, float X, float Y) {
  const float ax = std::fabs(X);
  const float top = p.eye_y - 4.0f, tip = NoseTipY(p);
  float d = 0;
  // Nose: a ridge from the bridge to the tip, then a quick fall under it.
  const float yn = (Y - top) / (tip - top);
  if (yn > -0.5f && Y < tip + 25.0f) {
    float prof;
    if (yn < 0) prof = 0.25f * p.nose_length * Smooth(-0.5f, 0.0f, yn);
    else if (yn <= 1) prof = p.nose_length * (0.25f + 0.75f * std::pow(yn, 1.4f));
    else prof = p.nose_length * std::exp(-0.5f * ((Y - tip) / 4.5f) * ((Y - tip) / 4.5f));
    const float sigma = (4.0f + 5.0f * Clamp(yn, 0.0f, 1.0f)) * p.nose_width;
    d += prof * std::exp(-0.5f * X * X / (sigma * sigma));
  }
  d += 6.0f * Gauss2(ax - 12.0f * p.nose_width, 5.0f, Y - (tip - 2.0f), 5.0f);  // nostril wings
  // Brow ridge, eye sockets with the eyeball bulge, cheekbones, lips, chin.
  d += 5.0f * std::exp(-0.5f * ((Y - (p.eye_y - 17.0f)) / 7.0f) * ((Y - (p.eye_y - 17.0f)) / 7.0f)) *
       (1.0f - Smooth(45.0f, 62.0f, ax));
  d -= 10.0f * Gauss2(ax - p.eye_x, 13.0f, Y - p.eye_y, 9.0f);
  d += 5.0f * Gauss2(ax - p.eye_x, 7.0f, Y - p.eye_y, 5.5f);
  d += 5.0f * Gauss2(ax - 44.0f, 13.0f, Y - (p.eye_y + 24.0f), 13.0f);
  d += 4.5f * Gauss2(X, 15.0f, Y - MouthY(p), 6.0f);
  d -= 1.5f * Gauss2(X, 18.0f, Y - (MouthY(p) + 2.0f), 1.8f);
  d += p.chin * Gauss2(X, 17.0f, Y - (p.half_height - 18.0f), 12.0f);
  return d;
}

// Hair coverage 0..1 at a base point.
float HairCover(const PersonParams& p, const HeadBase& b) {
  if (p.hair_style == HairStyle::kBald) return 0.0f;
  float front = -72, side = -22, back = 45;
  if (p.hair_style == HairStyle::kMedium) { front = -66; side = 5; back = 75; }
  if (p.hair_style == HairStyle::kLong) { front = -64; side = 60; back = 110; }
  if (p.fringe) front = p.eye_y - 27.0f;
  if (p.covers_ears) side = std::max(side, 48.0f);
  const float L = b.lon_deg;
  float hl;
  if (L < 35) hl = front;
  else if (L < 80) hl = Lerp(front, side, Smooth(35, 80, L));
  else if (L < 110) hl = side;
  else hl = Lerp(side, back, Smooth(110, 170, L));
  return 1.0f - Smooth(hl - 5.0f, hl + 5.0f, b.pos.y());
}

float BeardCover(const PersonParams& p, const HeadBase& b) {
  if (!p.beard && !p.moustache) return 0.0f;
  const float X = b.pos.x(), Y = b.pos.y(), mouth = MouthY(p);
  float c = 0;
  if (p.moustache) c = std::max(c, Gauss2(X, 16.0f, Y - (mouth - 9.0f), 3.5f) > 0.4f ? 1.0f : 0.0f);
  if (p.beard) {
    const float lower = Smooth(mouth - 14.0f, mouth - 2.0f, Y) * (1.0f - Smooth(70.0f, 100.0f, b.lon_deg));
    const float lips = Gauss2(X, 20.0f, Y - mouth, 6.0f) > 0.5f ? 1.0f : 0.0f;
    c = std::max(c, lower * (1.0f - lips));
  }
  return c;
}

Vec3 SkinAt(const PersonParams& p, float X, float Y, float front, const Vec3& tex, float footprint) {
  const float ax = std::fabs(X);
  Vec3 c = p.skin * (1.0f + 0.05f * Fbm(tex, 9.0f, 2, footprint, p.texture_seed));
  // Cheek redness, slightly darker under the jaw.
  c = Mix(c, c.cwiseProduct(Vec3(1.1f, 0.85f, 0.85f)),
          0.5f * Gauss2(ax - 40.0f, 15.0f, Y - (p.eye_y + 30.0f), 12.0f) * front);
  if (front <= 0.01f) return c;
  // Eye sockets darker (soft), then the eye: sclera, iris, pupil, upper lash line.
  const float ex = (ax - p.eye_x) / 12.5f, ey = (Y - p.eye_y) / 5.0f;
  c = c * (1.0f - 0.38f * front * Gauss2(ax - p.eye_x, 15.0f, Y - (p.eye_y - 1.0f), 8.0f));
  const float r2 = ex * ex + ey * ey;
  if (r2 < 1.0f) {
    const float dist = std::sqrt((ax - p.eye_x) * (ax - p.eye_x) + (Y - p.eye_y) * (Y - p.eye_y));
    Vec3 e(0.42f, 0.40f, 0.38f);
    if (dist < 5.5f) e = p.iris;
    if (dist < 2.3f) e = Vec3(0.02f, 0.02f, 0.02f);
    if (ey < -0.55f) e = Vec3(0.03f, 0.025f, 0.02f);  // lid shadow and lashes
    c = Mix(c, e, Smooth(1.0f, 0.75f, r2) * front);
  }
  // Brows: an arch above each eye in the hair colour.
  const float bx = (ax - p.eye_x) / 21.0f;
  if (bx > -1.2f && bx < 1.2f) {
    const float yb = p.eye_y - 15.0f - 3.0f * (1.0f - bx * bx);
    const float w = (1.0f - Smooth(p.brow_thickness * 0.4f, p.brow_thickness * 0.6f, std::fabs(Y - yb))) *
                    (1.0f - Smooth(0.8f, 1.15f, std::fabs(bx)));
    c = Mix(c, p.hair * 0.7f, 0.9f * w * front);
  }
  // Nostrils, lips and the mouth line.
  const float tip = NoseTipY(p);
  if (Gauss2(ax - 7.0f * p.nose_width, 3.2f, Y - (tip + 3.0f), 2.0f) > 0.5f) c = c * 0.25f;
  const float mouth = MouthY(p);
  const float lx = X / 23.0f, ly = (Y - mouth) / 7.0f;
  if (lx * lx + ly * ly < 1.0f) c = Mix(c, p.lips, front * Smooth(1.0f, 0.6f, lx * lx + ly * ly));
  if (std::fabs(Y - mouth) < 1.3f && ax < 23.0f) c = c * (1.0f - 0.8f * front * Smooth(23.0f, 15.0f, ax));
  return c;
}

Vec3 HairAt(const PersonParams& p, const Vec3& tex, float footprint) {
  // Strands: noise stretched along y.
  const Vec3 q(tex.x() * 3.0f, tex.y() * 0.6f, tex.z() * 3.0f);
  return p.hair * (1.0f + 0.35f * Fbm(q, 24.0f, 3, footprint * 3.0f, p.texture_seed + 7));
}

// Height (head frame y) of a hat's lower edge at longitude lon_deg (0 = front).
float HatEdgeY(const PersonParams& p, float lon_deg) {
  const bool cap = p.hat == Hat::kCap;
  const float front = p.eye_y - (cap ? 38.0f : 30.0f), side = p.eye_y - (cap ? 32.0f : 29.0f);
  const float back = cap ? -8.0f : 18.0f;
  if (lon_deg < 35) return front;
  if (lon_deg < 80) return Lerp(front, side, Smooth(35, 80, lon_deg));
  if (lon_deg < 110) return side;
  return Lerp(side, back, Smooth(110, 170, lon_deg));
}

// Surface parameter v of the skull at head-frame height y (BaseHeadPoint: y = -H cos(pi v)).
float SkullV(const PersonParams& p, float y) { return std::acos(Clamp(-y / p.half_height, -1.0f, 1.0f)) / kPi; }

// The head surface (skin, relief, hair shell) moved out along the radial by `lift`.
Vec3 HeadSurface(const PersonParams& p, float u, float v, float lift) {
  const HeadBase b = BaseHeadPoint(p, u, v);
  Vec3 pos = b.pos;
  pos.z() -= FaceRelief(p, b.pos.x(), b.pos.y()) * b.front;
  return pos + b.radial * (p.hair_thickness * HairCover(p, b) + lift);
}

// Front (-z) surface of the torso superellipsoid of BuildPerson at body-frame
// (x, y); +inf where (x, y) is outside its silhouette.
float TorsoFrontZ(const PersonParams& p, float x, float y) {
  const float a = p.shoulder_width * 0.5f, s = (y - 370.0f) / 265.0f;
  if (std::fabs(s) >= 1) return std::numeric_limits<float>::infinity();
  const float scale = std::pow(1.0f - std::pow(std::fabs(s), 2.5f), 0.4f);  // e_vertical 5
  const float xs = std::fabs(x) / (a * scale);
  if (xs >= 1) return std::numeric_limits<float>::infinity();
  return 10.0f - 115.0f * scale * std::pow(1.0f - std::pow(xs, 1.3f), 1.0f / 1.3f);  // e_horizontal 2.6
}

// A cloth colour: random hue, saturation and value.
Vec3 RandomColour(Rng* r) {
  const float h = r->Uniform(0, 6), s = r->Uniform(0.1f, 0.85f), v = r->Uniform(0.08f, 0.75f);
  const int i = static_cast<int>(h) % 6;
  const float f = h - std::floor(h), a = v * (1 - s), b = v * (1 - s * f), c = v * (1 - s * (1 - f));
  const Vec3 table[6] = {{v, c, a}, {b, v, a}, {a, v, c}, {a, b, v}, {c, a, v}, {v, a, b}};
  return table[i];
}

// The new attributes of PeopleKind::kReal, from their own stream: every value is
// drawn whether it is used or not, so one attribute never shifts another.
void AddRealAttributes(uint64_t seed, int id, PersonParams* p) {
  Rng r(HashMix(HashMix(seed, static_cast<uint64_t>(id)), 0x4EA1BE0Bull));
  p->kind = PeopleKind::kReal;
  const float collar = r.Uniform();
  p->collar = collar < 0.40f ? Collar::kRound : collar < 0.75f ? Collar::kOpenV : Collar::kTurtleneck;
  p->collar_width = r.Uniform(120, 160);
  p->collar_depth = r.Uniform(120, 180);
  p->short_sleeves = r.Chance(0.4f);
  p->skin_shirt = r.Chance(0.2f);
  const Vec3 tint(r.Uniform(0.93f, 1.07f), r.Uniform(0.93f, 1.07f), r.Uniform(0.93f, 1.07f));
  const float shade = r.Uniform(0.85f, 1.1f);
  if (p->skin_shirt) p->shirt = p->skin.cwiseProduct(tint) * shade;
  const float hat = r.Uniform();
  p->hat = hat < 0.75f ? Hat::kNone : hat < 0.90f ? Hat::kCap : Hat::kBeanie;
  p->hat_colour = RandomColour(&r);
  p->hair_front = r.Chance(0.5f) && p->hair_style == HairStyle::kLong;
  // Beards 15 % -> 30 %: P(beard) = 0.15 + 0.85 * 0.15 / 0.85.
  if (r.Chance(0.15f / 0.85f) && !p->beard) {
    p->beard = true;
    p->moustache = false;
  }
}

Mesh Colour(Mesh m, Material mat) {
  m.material = mat;
  m.object = 1;
  return m;
}

}  // namespace

std::string PersonParams::Describe() const {
  static const char* kStyles[] = {"bald", "short", "medium", "long"};
  char buf[256];
  std::snprintf(buf, sizeof(buf), "%s%s%s%s%s", kStyles[static_cast<int>(hair_style)], fringe ? "+fringe" : "",
                covers_ears ? "+ears" : "", glasses ? " glasses" : "", beard ? " beard" : (moustache ? " moustache" : ""));
  std::string d = buf;  // the classic attributes only, as before; then the new ones where set
  if (hair_front) d += " hair-front";
  if (hat != Hat::kNone) d += hat == Hat::kCap ? " cap" : " beanie";
  if (collar != Collar::kRound) d += collar == Collar::kOpenV ? " v-neck" : " turtleneck";
  if (short_sleeves) d += " short-sleeves";
  if (skin_shirt) d += " skin-shirt";
  return d;
}

PersonParams RandomPerson(uint64_t seed, int id, PeopleKind kind) {
  Rng r(HashMix(seed, 0x5E550000ull + static_cast<uint64_t>(id)));
  PersonParams p;
  p.id = id;
  p.half_width = r.Uniform(69, 80);
  p.half_height = r.Uniform(106, 120);
  p.half_depth_front = r.Uniform(88, 100);
  p.half_depth_back = r.Uniform(92, 106);
  p.jaw = r.Uniform(0.18f, 0.4f);
  p.chin = r.Uniform(3, 10);
  p.nose_length = r.Uniform(19, 29);
  p.nose_width = r.Uniform(0.85f, 1.2f);
  p.eye_x = r.Uniform(29, 34);
  p.eye_y = r.Uniform(-12, -5);
  p.ear_scale = r.Uniform(0.85f, 1.15f);
  p.brow_thickness = r.Uniform(3.5f, 6.5f);
  // Skin tones from light to dark (linear albedo).
  const Vec3 light(0.70f, 0.50f, 0.40f), mid(0.50f, 0.32f, 0.22f), dark(0.20f, 0.12f, 0.08f);
  const float t = r.Uniform();
  p.skin = t < 0.6f ? Mix(light, mid, t / 0.6f) : Mix(mid, dark, (t - 0.6f) / 0.4f);
  p.skin = p.skin * r.Uniform(0.92f, 1.08f);
  const Vec3 hairs[] = {{0.03f, 0.025f, 0.02f}, {0.09f, 0.05f, 0.025f}, {0.2f, 0.11f, 0.05f},
                        {0.5f, 0.38f, 0.2f},    {0.3f, 0.1f, 0.04f},    {0.4f, 0.4f, 0.4f}};
  p.hair = hairs[r.Int(6)] * r.Uniform(0.85f, 1.15f);
  const Vec3 irises[] = {{0.08f, 0.04f, 0.02f}, {0.12f, 0.15f, 0.2f}, {0.1f, 0.12f, 0.06f}};
  p.iris = irises[r.Int(3)];
  p.lips = Mix(p.skin.cwiseProduct(Vec3(0.95f, 0.55f, 0.55f)), Vec3(0.35f, 0.1f, 0.1f), r.Uniform(0.0f, 0.3f));
  const float hs = r.Uniform();
  p.hair_style = hs < 0.08f ? HairStyle::kBald : hs < 0.5f ? HairStyle::kShort : hs < 0.75f ? HairStyle::kMedium
                                                                                         : HairStyle::kLong;
  p.hair_thickness = p.hair_style == HairStyle::kShort ? r.Uniform(5, 10) : r.Uniform(12, 22);
  p.fringe = p.hair_style != HairStyle::kBald && r.Chance(0.3f);
  p.covers_ears = p.hair_style == HairStyle::kLong || (p.hair_style == HairStyle::kMedium && r.Chance(0.5f));
  if (p.covers_ears) p.hair_thickness = std::max(p.hair_thickness, 18.0f);
  p.glasses = r.Chance(0.25f);
  p.beard = r.Chance(0.15f);
  p.moustache = !p.beard && r.Chance(0.12f);
  p.shirt = RandomColour(&r);
  p.shirt2 = RandomColour(&r);
  p.shirt_pattern = r.Int(3);
  p.trousers = Vec3(0.06f, 0.07f, 0.1f) * r.Uniform(0.6f, 2.5f);
  p.glasses_colour = r.Chance(0.5f) ? Vec3(0.03f, 0.03f, 0.03f) : Vec3(0.25f, 0.12f, 0.05f);
  p.shoulder_width = r.Uniform(380, 460);
  p.standing_pivot_height = r.Uniform(1450, 1630);
  p.texture_seed = static_cast<uint32_t>(r.Next());
  if (kind == PeopleKind::kReal) AddRealAttributes(seed, id, &p);
  return p;
}

Person BuildPerson(const PersonParams& p) {
  Person person;
  person.params = p;
  // Head surface: skull + features + hair volume + beard.
  Mesh skin = GridSurface(128, 90, false, [&p](float u, float v) {
    const HeadBase b = BaseHeadPoint(p, u, v);
    Vec3 pos = b.pos;
    pos.z() -= FaceRelief(p, b.pos.x(), b.pos.y()) * b.front;
    pos = pos + b.radial * (p.hair_thickness * HairCover(p, b) + 4.0f * BeardCover(p, b));
    return pos;
  });
  for (Vertex& v : skin.vertices) v.tex = v.pos;
  person.head.push_back(Colour(skin, Material::kSkin));

  // Landmarks from the surface.
  const Mesh& s = person.head.front();
  float best = 1e9f;
  for (const Vertex& v : s.vertices)
    if (std::fabs(v.pos.x()) < 6 && v.pos.y() > p.eye_y + 15 && v.pos.y() < p.eye_y + 50 && v.pos.z() < best) {
      best = v.pos.z();
      person.nose_tip = v.pos;
    }
  float eye_z = 1e9f, front_z = 1e9f;
  for (const Vertex& v : s.vertices) {
    if (std::fabs(std::fabs(v.pos.x()) - p.eye_x) < 4 && std::fabs(v.pos.y() - p.eye_y) < 4)
      eye_z = std::min(eye_z, v.pos.z());
    if (std::fabs(v.pos.x()) < p.eye_x + 24 && std::fabs(v.pos.y() - p.eye_y) < 12)
      front_z = std::min(front_z, v.pos.z());
  }
  float chin = 0;  // lowest point of the chin (head frame y)
  for (const Vertex& v : s.vertices)
    if (std::fabs(v.pos.x()) < 20 && v.pos.z() < -30) chin = std::max(chin, v.pos.y());
  person.eye_left = Vec3(p.eye_x, p.eye_y, eye_z);
  person.eye_right = Vec3(-p.eye_x, p.eye_y, eye_z);

  // Ears at the sides (under the hair when it covers them).
  const float ear_y = p.eye_y + 14.0f, ear_z = 8.0f;
  const float side_x = p.half_width * (1.0f - p.jaw * Smooth(0.05f, 0.95f, ear_y / p.half_height)) *
                       std::sqrt(std::max(0.0f, 1.0f - (ear_y / p.half_height) * (ear_y / p.half_height)));
  for (int sgn = -1; sgn <= 1; sgn += 2) {
    const Vec3 c(sgn * (side_x + 3.0f), ear_y, ear_z);
    (sgn > 0 ? person.ear_left : person.ear_right) = Vec3(sgn * (side_x + 8.0f), ear_y, ear_z);
    if (p.covers_ears) continue;
    Mesh ear = Superellipsoid(Vec3(0, 0, 0), Vec3(7.0f, 31.0f * p.ear_scale, 17.0f * p.ear_scale), 2.0f, 2.0f, 16, 12);
    TransformMesh(&ear, RotY(sgn * 0.25f) * RotX(-0.15f), c);
    for (Vertex& v : ear.vertices) v.tex = v.pos;
    person.head.push_back(Colour(ear, Material::kEar));
  }

  // Long hair down the back.
  if (p.hair_style == HairStyle::kLong) {
    Mesh back = Superellipsoid(Vec3(0, 80, 35), Vec3(p.half_width * 0.95f + 10, 110, 55), 3.0f, 2.0f, 24, 12);
    for (Vertex& v : back.vertices) v.tex = v.pos;
    person.head.push_back(Colour(back, Material::kHair));
  }
  person.pivot = Vec3(0, p.half_height * 0.72f, 18);

  // Long hair in front of the shoulders: a flat lock on each side, from the
  // temple past the jaw onto the chest, resting on the torso (neutral pose).
  if (p.hair_style == HairStyle::kLong && p.hair_front) {
    for (int sgn = -1; sgn <= 1; sgn += 2) {
      const float hx = p.half_width;
      const Vec3 p0(sgn * hx * 0.8f, -20, 8), p1(sgn * (hx + 14), 150, -40);
      Vec3 p2(sgn * (hx + 22), person.pivot.y() + 220, 0);
      p2.z() = TorsoFrontZ(p, p2.x(), 220) + person.pivot.z() - 16.0f;  // 5 mm off the chest
      Mesh lock = GridSurface(16, 24, true, [&](float u, float v) {
        const Vec3 c = p0 * ((1 - v) * (1 - v)) + p1 * (2 * v * (1 - v)) + p2 * (v * v);
        const float end = std::sqrt(Clamp(v / 0.06f, 0, 1) * Clamp((1 - v) / 0.12f, 0, 1) *
                                    (2 - Clamp((1 - v) / 0.12f, 0, 1)));
        const float w = Lerp(26, 36, v) * end, t = Lerp(16, 10, v) * end;
        const float a = 2 * kPi * u;
        return Vec3(c.x() + w * std::cos(a), c.y(), c.z() + t * std::sin(a));
      });
      for (Vertex& v : lock.vertices) v.tex = v.pos;
      person.head.push_back(Colour(lock, Material::kHair));
    }
  }

  // Hats sit on the hair shell above the hairline; the last rows tuck the rim
  // into the head so no gap shows from below. A cap has a visor.
  if (p.hat != Hat::kNone) {
    const bool cap = p.hat == Hat::kCap;
    Mesh hat = GridSurface(64, 28, true, [&](float u, float v) {
      const float lon = std::fabs(Deg((u - 0.5f) * 2.0f * kPi));
      const float edge = SkullV(p, HatEdgeY(p, lon)), t = std::min(1.0f, v / 0.93f);
      const float crown = cap ? 5.0f + 3.0f * (1 - t) : 8.0f + 14.0f * (1 - t) * (1 - t);
      const float cuff = cap ? 0.0f : 3.0f * Smooth(0.62f, 0.66f, t);
      const float lift = v <= 0.93f ? crown + cuff : Lerp(crown + cuff, -3.0f, (v - 0.93f) / 0.07f);
      return HeadSurface(p, u, edge * t, lift);
    });
    for (Vertex& v : hat.vertices) v.tex = v.pos;
    person.head.push_back(Colour(hat, Material::kHat));
    if (cap) {
      const float edge_v = SkullV(p, HatEdgeY(p, 0));
      Mesh brim = GridSurface(20, 6, false, [&](float u, float v) -> Vec3 {
        const float lon = (u - 0.5f) * Rad(120.0f);
        const Vec3 base = HeadSurface(p, 0.5f + lon / (2 * kPi), edge_v, 5.0f);
        const float len = 70.0f * std::pow(std::max(0.0f, std::cos(lon * 1.45f)), 0.6f);
        const Vec3 out(std::sin(lon), 0, -std::cos(lon));
        return base + out * (len * v) + Vec3(0, 10.0f * v * v, 0);
      });
      for (Vertex& v : brim.vertices) {
        v.tex = v.pos;
        v.u = -1;
      }
      person.head.push_back(Colour(brim, Material::kHat));
    }
  }

  // Glasses: two rims, a bridge, two temples.
  if (p.glasses) {
    Mesh g;
    const float zg = front_z - 3.0f, hw = 21.0f, hh = 14.0f, t = 2.5f;
    for (int sgn = -1; sgn <= 1; sgn += 2) {
      const float cx = sgn * p.eye_x, cy = p.eye_y + 1.0f;
      g.Append(Box(Vec3(cx - hw, cy - hh, zg - 2), Vec3(cx + hw, cy - hh + t, zg + 2)));
      g.Append(Box(Vec3(cx - hw, cy + hh - t, zg - 2), Vec3(cx + hw, cy + hh, zg + 2)));
      g.Append(Box(Vec3(cx - hw, cy - hh, zg - 2), Vec3(cx - hw + t, cy + hh, zg + 2)));
      g.Append(Box(Vec3(cx + hw - t, cy - hh, zg - 2), Vec3(cx + hw, cy + hh, zg + 2)));
      g.Append(Cylinder(Vec3(sgn * (p.eye_x + hw - 1), cy - hh + 2, zg), Vec3(sgn * (side_x + 3), cy - hh + 4, 20), 1.6f,
                        1.6f, 6));
    }
    g.Append(Box(Vec3(-p.eye_x + hw - 1, p.eye_y - 9, zg - 1.5f), Vec3(p.eye_x - hw + 1, p.eye_y - 6, zg + 1.5f)));
    for (Vertex& v : g.vertices) v.tex = v.pos;
    person.head.push_back(Colour(g, Material::kGlasses));
  }

  // Body, in the body frame (origin at the neck pivot).
  auto add = [](std::vector<Mesh>* parts, Mesh m, Material mat) {
    m.material = mat;
    m.object = 2;
    for (Vertex& v : m.vertices) v.tex = v.pos;
    parts->push_back(std::move(m));
  };
  const float sw = p.shoulder_width;
  std::vector<Mesh> upper;
  add(&upper, Cylinder(Vec3(0, -40, -5), Vec3(0, 130, 8), 50, 56, 20), Material::kNeck);
  add(&upper, Superellipsoid(Vec3(0, 370, 10), Vec3(sw * 0.5f, 265, 115), 5.0f, 2.6f, 32, 16), Material::kShirt);
  if (p.collar == Collar::kTurtleneck) {
    // Shirt material over the neck from the torso up to 15 mm below the chin,
    // with a folded roll at the top.
    const float top = chin + 15.0f - person.pivot.y();
    auto neck_z = [](float y) { return -5.0f + 13.0f * (y + 40.0f) / 170.0f; };
    auto neck_r = [](float y) { return 50.0f + 6.0f * (y + 40.0f) / 170.0f; };
    add(&upper, Cylinder(Vec3(0, top, neck_z(top)), Vec3(0, 135, neck_z(135)), neck_r(top) + 6, neck_r(135) + 9, 20),
        Material::kShirt);
    add(&upper, Cylinder(Vec3(0, top - 1, neck_z(top)), Vec3(0, top + 24, neck_z(top + 24)), neck_r(top) + 11,
                         neck_r(top + 24) + 11, 20),
        Material::kShirt);
  }
  person.body = upper;
  person.body_seated = upper;
  for (int sgn = -1; sgn <= 1; sgn += 2) {
    const Vec3 shoulder(sgn * (sw * 0.5f - 28), 175, 10);
    if (p.kind == PeopleKind::kClassic) {  // arms straight down, close to the torso
      for (std::vector<Mesh>* parts : {&person.body, &person.body_seated}) {
        add(parts, Cylinder(shoulder, Vec3(sgn * (sw * 0.5f + 5), 700, 30), 46, 36, 14), Material::kShirt);
        add(parts, Superellipsoid(Vec3(sgn * (sw * 0.5f + 8), 765, 38), Vec3(24, 55, 38), 2.0f, 2.0f, 12, 8),
            Material::kEar);
      }
      continue;
    }
    // Real people: standing, the arms hang a little away from the torso; seated, the
    // forearms rest forward on the thighs. Short sleeves end halfway to the elbow.
    for (int seated = 0; seated <= 1; ++seated) {
      std::vector<Mesh>* parts = seated ? &person.body_seated : &person.body;
      const Vec3 elbow = seated ? Vec3(sgn * (sw * 0.5f + 14), 440, 28) : Vec3(sgn * (sw * 0.5f + 22), 440, 22);
      const Vec3 wrist = seated ? Vec3(sgn * 135.0f, 505, -290) : Vec3(sgn * (sw * 0.5f + 40), 690, 30);
      const Vec3 hand = seated ? Vec3(sgn * 128.0f, 515, -350) : Vec3(sgn * (sw * 0.5f + 44), 755, 36);
      const Material fore = p.short_sleeves ? Material::kEar : Material::kShirt;
      if (p.short_sleeves) {
        const Vec3 end = Mix(shoulder, elbow, 0.5f), dir = (elbow - shoulder).normalized();
        add(parts, Cylinder(shoulder, end, 48, 46, 14), Material::kShirt);
        add(parts, Cylinder(end - dir * 20.0f, elbow, 38, 36, 14), Material::kEar);
      } else {
        add(parts, Cylinder(shoulder, elbow, 46, 41, 14), Material::kShirt);
      }
      add(parts, Superellipsoid(elbow, Vec3(39, 39, 39), 2.0f, 2.0f, 12, 8), fore);
      add(parts, Cylinder(elbow, wrist, p.short_sleeves ? 36 : 40, p.short_sleeves ? 31 : 35, 14), fore);
      add(parts, Superellipsoid(hand, seated ? Vec3(40, 22, 55) : Vec3(24, 55, 38), 2.0f, 2.0f, 12, 8),
          Material::kEar);
    }
  }
  for (int sgn = -1; sgn <= 1; sgn += 2) {
    add(&person.body, Cylinder(Vec3(sgn * 95, 600, 10), Vec3(sgn * 100, p.standing_pivot_height + 20, 25), 72, 52, 14),
        Material::kTrousers);
    add(&person.body_seated, Cylinder(Vec3(sgn * 95, 600, 0), Vec3(sgn * 105, 630, -430), 75, 62, 14),
        Material::kTrousers);
    add(&person.body_seated, Cylinder(Vec3(sgn * 105, 620, -440), Vec3(sgn * 105, 1150, -470), 58, 48, 14),
        Material::kTrousers);
  }
  return person;
}

Vec3 HeadAlbedo(const PersonParams& p, Material m, float u, float v, const Vec3& tex, float footprint) {
  switch (m) {
    case Material::kSkin: {
      const HeadBase b = BaseHeadPoint(p, u, v);
      const float hair = HairCover(p, b), beard = BeardCover(p, b);
      Vec3 c = SkinAt(p, b.pos.x(), b.pos.y(), b.front, tex, footprint);
      if (beard > 0) c = Mix(c, HairAt(p, tex, footprint) * 0.9f, beard);
      if (hair > 0) c = Mix(c, HairAt(p, tex, footprint), hair);
      return c;
    }
    case Material::kEar:
    case Material::kNeck:
      return p.skin * (m == Material::kNeck ? 0.92f : 0.97f) *
             (1.0f + 0.05f * Fbm(tex, 9.0f, 2, footprint, p.texture_seed));
    case Material::kHair:
      return HairAt(p, tex, footprint);
    case Material::kGlasses:
      return p.glasses_colour;
    case Material::kHat: {
      Vec3 c = p.hat_colour * (1.0f + 0.06f * Fbm(tex, 8.0f, 2, footprint, p.texture_seed + 11));
      if (u < -0.5f) return c * 0.9f;  // the cap's visor
      if (p.hat == Hat::kCap) {
        // Six panels: darker seams.
        const float seam = std::fabs(u * 6.0f - std::round(u * 6.0f)) * 2.0f * kPi * 85.0f / 6.0f;  // mm
        if (v < 0.9f) c = c * (1.0f - 0.35f * (1.0f - Smooth(0.6f, 0.6f + footprint, seam)));
        return c;
      }
      // Knit ribs around the head (band-limited like the shirt stripes); darker cuff.
      const float period = 7.0f, fade = Clamp((period / footprint - 3.0f) / 2.0f, 0.0f, 1.0f);
      c = c * (1.0f + 0.18f * fade * std::sin(2.0f * kPi * u * 80.0f));
      return v > 0.61f ? c * 0.8f : c;
    }
    case Material::kScan: {
      if (p.scan == nullptr) return p.skin;
      // The scan's texture with this person's skin tone (ratio to the scan's mean skin).
      const Vec3 t = p.scan->Sample(u, v), mean = p.scan->mean;
      return t.cwiseProduct(p.skin.cwiseQuotient(mean));
    }
    case Material::kShirt: {
      const float weave = 0.08f * Fbm(tex, 14.0f, 2, footprint, p.texture_seed + 3);
      const float folds = 0.12f * Fbm(tex, 90.0f, 2, footprint, p.texture_seed + 5);
      // Band-limited stripes: edges soften and the pattern fades to its mean as
      // the pixel footprint approaches the period (no moire, the views agree).
      auto stripe = [footprint](float coord, float period) {
        const float ph = 0.5f + 0.5f * std::sin(2.0f * kPi * coord / period);
        const float w = Clamp(2.0f * footprint / period, 0.08f, 0.5f);
        const float fade = Clamp((period / footprint - 3.0f) / 2.0f, 0.0f, 1.0f);
        return Lerp(0.5f, Smooth(0.5f - w, 0.5f + w, ph), fade);
      };
      if (p.collar == Collar::kOpenV && tex.z() < 2.0f) {
        // Open collar: skin in a V from the neck down the chest (body frame).
        const float top = 100.0f, depth = p.collar_depth, half = 0.5f * p.collar_width;
        const float d = tex.y() < top ? half - std::fabs(tex.x()) : half * (1 - (tex.y() - top) / depth) - std::fabs(tex.x());
        if (d > 0 && tex.y() < top + depth)
          return d < 5.0f ? p.shirt * 0.7f * (1.0f + weave)  // the hem
                          : p.skin * 0.92f * (1.0f + 0.05f * Fbm(tex, 9.0f, 2, footprint, p.texture_seed));
      }
      Vec3 c = p.shirt;
      if (p.shirt_pattern == 1) c = Mix(p.shirt, p.shirt2, stripe(tex.y(), 40.0f));
      if (p.shirt_pattern == 2) {
        const float a = stripe(tex.y(), 50.0f), b2 = stripe(tex.x(), 50.0f);
        c = Mix(p.shirt, Mix(p.shirt, p.shirt2, 0.6f), a + b2 - 2.0f * a * b2);
      }
      return c * (1.0f + weave + folds);
    }
    case Material::kTrousers:
      return p.trousers * (1.0f + 0.15f * Fbm(tex, 20.0f, 2, footprint, p.texture_seed + 9));
    default:
      return Vec3(0.5f, 0.5f, 0.5f);
  }
}

}  // namespace hpe::synth
