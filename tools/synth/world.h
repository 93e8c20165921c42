// The room, the two lighting conditions and the people's motion.
#pragma once

#include <cstdint>
#include <vector>

#include "tools/synth/mesh.h"
#include "tools/synth/render.h"

namespace hpe::synth {

enum class Scenario : uint8_t { kPortrait, kRobot, kDemo };
enum class LightingKind : uint8_t { kDaylight, kLamp };

struct Room {
  std::vector<Mesh> meshes;
  std::vector<uint32_t> seeds;  // texture seed per mesh
  float floor_y = 1200;         // camera height above the floor (mm; y down)
};

// A textured room around a camera standing camera_height above the floor:
// walls, floor, ceiling, window, posters, shelf with books, table, cabinet,
// sofa, door, and a skin-coloured distractor (a second person's hand).
Room BuildRoom(uint64_t seed, float camera_height);

// One frame of a person's motion.
struct MotionSample {
  float pan = 0, tilt = 0, roll = 0;  // degrees, the project's convention (synth_math.h)
  Vec3 pivot = Vec3::Zero();          // neck pivot, left camera frame (mm)
  float body_yaw = 0;                 // degrees, same sign as pan
  bool seated = true;
  float exposure = 1;                 // relative exposure (auto-exposure drift)
};

struct MotionConfig {
  Scenario scenario = Scenario::kPortrait;
  int frames = 100;
  float fps = 15;
  float camera_height = 1200;
  float half_fov_tan = 0.62f;  // (width / 2) / f
  float tilt_range = 60;       // robot: uniform tilt in +-tilt_range
  // robot: instead, the person looks at targets spread around the room (the
  // thesis' robot scenario, 3.3: pointing at targets, head turned to them):
  // pan uniform in +-90, tilt toward a target 0.4-2.4 m above the floor and
  // 1.2-4 m away from the eyes, roll N(0, 6 deg). tilt_range is then unused.
  bool gaze_targets = false;
  // Portrait and robot: the head hardly rests (fixations of at most 0.05 s
  // instead of 0.25-1.6 s, gaze shifts about 1.5 times as fast), so that a short
  // sequence shows many poses: training data, where every frame should teach
  // a pose the others do not.
  bool restless = false;
  // Neck pivot distance from the camera (z, mm) for portrait and robot; 0, 0:
  // the scenario's own range (portrait 1300-2200, robot 1100-3000).
  float distance_min = 0, distance_max = 0;
};

std::vector<MotionSample> MakeMotion(const MotionConfig& cfg, const PersonParams& person, uint64_t seed);

Lighting MakeLighting(LightingKind kind, const Vec3& person_pivot, uint64_t seed, float* base_exposure);

// Camera height above the floor for a scenario (mm).
float CameraHeight(Scenario s);

}  // namespace hpe::synth
