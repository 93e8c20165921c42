#include "tools/synth/world.h"

#include <algorithm>
#include <cmath>

namespace hpe::synth {
namespace {

void Add(Room* room, Mesh m, Material mat, uint32_t seed, uint8_t object = 3) {
  m.material = mat;
  m.object = object;
  for (Vertex& v : m.vertices) v.tex = v.pos;
  room->meshes.push_back(std::move(m));
  room->seeds.push_back(seed);
}

float MinJerk(float t) {
  t = Clamp(t, 0.0f, 1.0f);
  return t * t * t * (10.0f + t * (-15.0f + 6.0f * t));
}

}  // namespace

float CameraHeight(Scenario s) { return s == Scenario::kRobot ? 1400.0f : 1200.0f; }

Room BuildRoom(uint64_t seed, float camera_height) {
  Room room;
  room.floor_y = camera_height;
  Rng r(HashMix(seed, 0x800Full));
  const float fl = camera_height, ce = camera_height - 2700.0f;
  const float xl = -2600, xr = 2600, zb = 5200, zf = -900;
  const uint32_t wall_seed = static_cast<uint32_t>(r.Next());
  auto S = [&r]() { return static_cast<uint32_t>(r.Next()); };
  Add(&room, Quad({xl, fl, zf}, {xr, fl, zf}, {xr, fl, zb}, {xl, fl, zb}, 4, 6), Material::kFloor, S());
  Add(&room, Quad({xl, ce, zf}, {xl, ce, zb}, {xr, ce, zb}, {xr, ce, zf}, 2, 3), Material::kCeiling, S());
  Add(&room, Quad({xl, ce, zb}, {xl, fl, zb}, {xr, fl, zb}, {xr, ce, zb}, 4, 2), Material::kWall, wall_seed);
  Add(&room, Quad({xl, ce, zf}, {xl, fl, zf}, {xl, fl, zb}, {xl, ce, zb}, 4, 2), Material::kWall, wall_seed + 1);
  Add(&room, Quad({xr, ce, zb}, {xr, fl, zb}, {xr, fl, zf}, {xr, ce, zf}, 4, 2), Material::kWall, wall_seed + 2);
  Add(&room, Quad({xr, ce, zf}, {xr, fl, zf}, {xl, fl, zf}, {xl, ce, zf}, 2, 2), Material::kWall, wall_seed + 3);
  // Window on the left wall, with a wooden frame and a radiator below.
  const float wy0 = ce + 500, wy1 = fl - 950, wz0 = 2700, wz1 = 4300;
  Add(&room, Quad({xl + 5, wy0, wz0}, {xl + 5, wy1, wz0}, {xl + 5, wy1, wz1}, {xl + 5, wy0, wz1}, 1, 1),
      Material::kWindow, S());
  const uint32_t frame_seed = S();
  Add(&room, Box({xl, wy0 - 60, wz0 - 60}, {xl + 60, wy0, wz1 + 60}), Material::kWood, frame_seed);
  Add(&room, Box({xl, wy1, wz0 - 60}, {xl + 80, wy1 + 60, wz1 + 60}), Material::kWood, frame_seed);
  Add(&room, Box({xl, wy0, wz0 - 60}, {xl + 60, wy1, wz0}), Material::kWood, frame_seed);
  Add(&room, Box({xl, wy0, wz1}, {xl + 60, wy1, wz1 + 60}), Material::kWood, frame_seed);
  Add(&room, Box({xl, wy0, (wz0 + wz1) / 2 - 25}, {xl + 50, wy1, (wz0 + wz1) / 2 + 25}), Material::kWood, frame_seed);
  Add(&room, Box({xl, fl - 700, wz0}, {xl + 90, fl - 150, wz1}), Material::kMetal, S());
  // Posters on the back wall.
  for (int i = 0; i < 3; ++i) {
    const float x0 = -2200 + i * 1300 + r.Uniform(-150, 150), w = r.Uniform(500, 900), h = r.Uniform(600, 1000);
    const float y0 = ce + r.Uniform(500, 800);
    Add(&room, Quad({x0, y0, zb - 5}, {x0, y0 + h, zb - 5}, {x0 + w, y0 + h, zb - 5}, {x0 + w, y0, zb - 5}, 1, 1),
        Material::kPoster, S());
  }
  // Bookshelf (right of the back wall) with books.
  const uint32_t shelf_seed = S();
  const float sx0 = 700, sx1 = 1900, sz0 = 4850, sy_top = fl - 1950;
  Add(&room, Box({sx0, sy_top, zb - 60}, {sx1, fl, zb}), Material::kWood, shelf_seed);
  Add(&room, Box({sx0, sy_top, sz0}, {sx0 + 25, fl, zb - 60}), Material::kWood, shelf_seed);
  Add(&room, Box({sx1 - 25, sy_top, sz0}, {sx1, fl, zb - 60}), Material::kWood, shelf_seed);
  for (int b = 0; b < 5; ++b) {
    const float yb = sy_top + b * 480.0f;
    Add(&room, Box({sx0, yb, sz0}, {sx1, yb + 22, zb - 60}), Material::kWood, shelf_seed);
    if (b == 0) continue;
    float x = sx0 + 30;
    while (x < sx1 - 80) {
      const float bw = r.Uniform(20, 60), bh = r.Uniform(200, 330);
      if (r.Chance(0.12f)) {
        x += r.Uniform(40, 120);
        continue;
      }
      Add(&room, Box({x, yb - bh, sz0 + r.Uniform(0, 30)}, {x + bw, yb, zb - 70}), Material::kFabric, S());
      x += bw + 2;
    }
  }
  // Table (left) with a second person's hand resting on it.
  const uint32_t table_seed = S();
  const float tx0 = -2100, tx1 = -1000, tz0 = 3000, tz1 = 3900, ty = fl - 740;
  Add(&room, Box({tx0, ty - 30, tz0}, {tx1, ty, tz1}), Material::kWood, table_seed);
  for (int i = 0; i < 4; ++i) {
    const float lx = (i & 1) ? tx1 - 60 : tx0 + 10, lz = (i & 2) ? tz1 - 60 : tz0 + 10;
    Add(&room, Box({lx, ty, lz}, {lx + 50, fl, lz + 50}), Material::kWood, table_seed);
  }
  {
    const float hx = tx1 - 250, hz = tz0 + 150, hy = ty - 18;
    Mesh hand = Superellipsoid({hx, hy, hz}, {45, 18, 55}, 2.0f, 2.0f, 14, 8);
    for (int f = 0; f < 4; ++f)
      hand.Append(Superellipsoid({hx - 30 + f * 20.0f, hy - 2, hz - 85}, {8, 9, 35}, 2.0f, 2.0f, 8, 6));
    hand.Append(Superellipsoid({hx + 52, hy - 2, hz - 20}, {10, 9, 30}, 2.0f, 2.0f, 8, 6));
    hand.Append(Cylinder({hx, hy - 10, hz + 40}, {hx + 40, hy - 20, hz + 330}, 32, 40, 12));
    Add(&room, hand, Material::kDistractorSkin, S());
  }
  // Cabinet in light (skin-like) wood, back left; sofa on the right; door.
  Add(&room, Box({-2500, fl - 950, 4450}, {-1500, fl, 5150}), Material::kWood, S() | 1u);
  const uint32_t sofa_seed = S();
  Add(&room, Box({1700, fl - 430, 2400}, {2550, fl, 3800}), Material::kFabric, sofa_seed);
  Add(&room, Box({2300, fl - 880, 2400}, {2580, fl - 430, 3800}), Material::kFabric, sofa_seed);
  Add(&room, Box({1700, fl - 620, 2300}, {2580, fl - 430, 2420}), Material::kFabric, sofa_seed);
  Add(&room, Quad({xr - 5, fl - 2050, 4400}, {xr - 5, fl, 4400}, {xr - 5, fl, 3500}, {xr - 5, fl - 2050, 3500}, 1, 1),
      Material::kWood, S());
  return room;
}

Lighting MakeLighting(LightingKind kind, const Vec3& pivot, uint64_t seed, float* base_exposure) {
  Rng r(HashMix(seed, 0x11647ull));
  Lighting l;
  if (kind == LightingKind::kDaylight) {
    const float k = r.Uniform(0.85f, 1.15f);
    l.sky = Vec3(0.72f, 0.76f, 0.84f) * k;
    l.ground = Vec3(0.42f, 0.41f, 0.39f) * k;
    l.sun_dir = Vec3(-1.0f, -0.45f, r.Uniform(-0.3f, 0.3f)).normalized();
    l.sun = Vec3(0.3f, 0.31f, 0.34f) * k;
    l.window = Vec3(2.4f, 2.5f, 2.7f);
    *base_exposure = 1.25f / k;
  } else {
    l.sky = Vec3(0.2f, 0.21f, 0.22f);
    l.ground = Vec3(0.11f, 0.1f, 0.09f);
    l.sun = Vec3(0, 0, 0);
    l.lamp = true;
    const float side = r.Chance(0.5f) ? 1.0f : -1.0f;
    l.lamp_pos = pivot + Vec3(side * r.Uniform(600, 900), r.Uniform(-350, -150), r.Uniform(-350, -150));
    l.lamp_target = pivot + Vec3(0, -80, 0);
    l.lamp_colour = Vec3(1.55f, 1.0f, 0.5f);
    l.lamp_ref = (l.lamp_target - l.lamp_pos).norm();
    l.window = Vec3(0.05f, 0.06f, 0.1f);
    *base_exposure = 0.62f;
  }
  return l;
}

std::vector<MotionSample> MakeMotion(const MotionConfig& cfg, const PersonParams& person, uint64_t seed) {
  Rng r(HashMix(seed, 0x707104ull));
  const int n = cfg.frames;
  const float dt = 1.0f / cfg.fps;
  std::vector<MotionSample> out(n);
  const bool robot = cfg.scenario == Scenario::kRobot;

  // Head angles: fixations and minimum-jerk gaze shifts (pan, tilt, roll together).
  auto target = [&](float prev_pan) {
    (void)prev_pan;
    if (robot && cfg.gaze_targets) {
      const float eye = person.standing_pivot_height + 90.0f;  // the eyes are about 90 mm above the neck pivot
      const float pan = r.Uniform(-90, 90);
      const float tilt = std::atan2(r.Uniform(400, 2400) - eye, r.Uniform(1200, 4000)) * 57.29578f;
      return Vec3(pan, tilt, Clamp(r.Gauss() * 6.0f, -25, 25));
    }
    if (robot) return Vec3(r.Uniform(-90, 90), r.Uniform(-cfg.tilt_range, cfg.tilt_range), r.Uniform(-20, 20));
    return Vec3(Clamp(r.Gauss() * 35.0f, -90, 90), Clamp(r.Gauss() * 14.0f - 2.0f, -60, 60),
                Clamp(r.Gauss() * 7.0f, -30, 30));
  };
  if (cfg.scenario == Scenario::kDemo) {
    // Scripted: left, right, up, down, while walking closer.
    const float keys[][4] = {{0, 0, 0, 0},    {0.12f, 0, 0, 0},   {0.25f, 60, 0, 5},  {0.42f, -60, 0, -5},
                             {0.55f, 0, 0, 0}, {0.68f, 0, 30, 0}, {0.82f, 0, -30, 0}, {1.0f, 0, 0, 0}};
    for (int i = 0; i < n; ++i) {
      const float s = n > 1 ? static_cast<float>(i) / (n - 1) : 0.0f;
      int k = 0;
      while (k + 2 < 8 && s > keys[k + 1][0]) ++k;
      const float a = MinJerk((s - keys[k][0]) / (keys[k + 1][0] - keys[k][0]));
      MotionSample& m = out[i];
      m.pan = Lerp(keys[k][1], keys[k + 1][1], a);
      m.tilt = Lerp(keys[k][2], keys[k + 1][2], a);
      m.roll = Lerp(keys[k][3], keys[k + 1][3], a);
      const float z = Lerp(2400.0f, 1300.0f, MinJerk(s));
      m.pivot = Vec3(0, cfg.camera_height - person.standing_pivot_height + 15.0f * std::sin(s * 30.0f), z);
      m.seated = false;
      m.body_yaw = 0.3f * m.pan;
      m.exposure = 1.0f;
    }
    return out;
  }

  Vec3 cur = target(0), from = cur, to = cur;
  float seg_t = 0, seg_len = r.Uniform(0.3f, 1.2f);
  bool moving = false;
  const float ph1 = r.Uniform(0, 6.28f), ph2 = r.Uniform(0, 6.28f), ph3 = r.Uniform(0, 6.28f);
  for (int i = 0; i < n; ++i) {
    seg_t += dt;
    if (seg_t >= seg_len) {
      seg_t -= seg_len;
      from = to;
      if (moving) {
        moving = false;
        seg_len = cfg.restless ? r.Uniform(0.0f, 0.05f) : r.Uniform(0.25f, 1.6f);  // fixation
      } else {
        moving = true;
        to = target(from.x());
        const float amp = std::max(std::fabs(to.x() - from.x()), std::fabs(to.y() - from.y()));
        // Peak speed <= ~250 deg/s (restless: ~400).
        seg_len = cfg.restless ? 0.2f + amp / r.Uniform(120.0f, 240.0f) : 0.3f + amp / r.Uniform(80.0f, 160.0f);
      }
    }
    cur = moving ? Mix(from, to, MinJerk(seg_t / seg_len)) : to;
    const float t = i * dt;
    MotionSample& m = out[i];
    m.pan = Clamp(cur.x() + 0.6f * std::sin(2.1f * t + ph1), -90, 90);
    m.tilt = Clamp(cur.y() + 0.5f * std::sin(1.7f * t + ph2), -90, 90);
    m.roll = Clamp(cur.z() + 0.4f * std::sin(1.3f * t + ph3), -45, 45);
  }

  // Position: seated and swaying (portrait) or walking between waypoints (robot).
  if (!robot) {
    // With a distance range the sway stays inside it.
    const bool range = cfg.distance_max > 0;
    const float sway = range ? std::min(30.0f, 0.5f * (cfg.distance_max - cfg.distance_min)) : 30.0f;
    const float z0 = range ? r.Uniform(cfg.distance_min + sway, cfg.distance_max - sway) : r.Uniform(1300, 2200);
    const float x0 = r.Uniform(-0.12f, 0.12f) * z0;
    float seated_h = person.standing_pivot_height - r.Uniform(420, 480);
    // Near the camera (a distance range) a short person sits higher, so that the chin
    // (about 45 mm below the pivot, 100 mm nearer) stays inside 85 % of the half height.
    if (range) seated_h = std::max(seated_h, cfg.camera_height + 45.0f - 0.85f * 0.75f * cfg.half_fov_tan * (z0 - 100));
    for (int i = 0; i < n; ++i) {
      const float t = i * dt;
      out[i].pivot = Vec3(x0 + 25.0f * std::sin(0.37f * t + ph1), cfg.camera_height - seated_h + 8.0f * std::sin(0.5f * t),
                          z0 + sway * std::sin(0.23f * t + ph2));
      out[i].seated = true;
    }
  } else {
    auto waypoint = [&]() {
      const float z = cfg.distance_max > 0 ? r.Uniform(cfg.distance_min, cfg.distance_max) : r.Uniform(1100, 3000);
      const float xm = std::max(0.0f, z * cfg.half_fov_tan * 0.75f - 250.0f);
      return Vec3(r.Uniform(-xm, xm), 0, z);
    };
    Vec3 a = waypoint(), b = a;
    float t_seg = 0, len = r.Uniform(0.5f, 2.0f);
    bool walking = false;
    float step_phase = 0;
    for (int i = 0; i < n; ++i) {
      t_seg += dt;
      if (t_seg >= len) {
        t_seg -= len;
        a = b;
        walking = !walking;
        if (walking) {
          b = waypoint();
          len = std::max(0.8f, (b - a).norm() / r.Uniform(500, 1000));
        } else {
          len = r.Uniform(0.5f, 3.0f);
        }
      }
      const Vec3 p = walking ? Mix(a, b, MinJerk(t_seg / len)) : b;
      if (walking) step_phase += dt * 2.0f * kPi * 1.8f;
      const float bob = walking ? 12.0f * std::fabs(std::sin(step_phase)) : 0.0f;
      out[i].pivot = Vec3(p.x(), cfg.camera_height - person.standing_pivot_height - bob, p.z());
      out[i].seated = false;
    }
  }
  // Body yaw follows the head, smoothed; exposure drifts and steps.
  float yaw = out.empty() ? 0 : 0.5f * out[0].pan;
  const float e_ph = r.Uniform(0, 6.28f), e_per = r.Uniform(8, 25);
  float step = 1.0f;
  for (int i = 0; i < n; ++i) {
    yaw += (Clamp(0.5f * out[i].pan, -50, 50) - yaw) * 0.05f;
    out[i].body_yaw = yaw;
    if (r.Chance(0.01f)) step = r.Uniform(0.85f, 1.15f);
    out[i].exposure = step * (1.0f + 0.1f * std::sin(2 * kPi * i * dt / e_per + e_ph));
  }
  return out;
}

}  // namespace hpe::synth
