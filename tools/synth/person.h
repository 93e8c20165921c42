// The project's own parametric person: a head made of a deformed ellipsoid
// with nose, brows, eye sockets, cheeks, lips and chin, painted eyes, brows,
// lips and hair, ears, optional glasses and beard, a neck and a body.
//
// Head frame (millimetres): origin at the head centre (centre of the skull
// ellipsoid), x toward the person's left (image right when facing the camera),
// y down, z from the face into the skull: a frontal face looks along -z, into
// the camera. The head turns about the neck pivot `pivot` (head frame).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tools/synth/mesh.h"

namespace hpe::synth {

struct ScanTexture;

enum class HairStyle : uint8_t { kBald, kShort, kMedium, kLong };
enum class Collar : uint8_t { kRound, kOpenV, kTurtleneck };
enum class Hat : uint8_t { kNone, kCap, kBeanie };

// classic: the people of the first datasets (their bytes never change). real:
// the same persons plus what real people have (open collars, turtlenecks, short
// sleeves, skin-coloured shirts, hats, long hair in front of the shoulders,
// more beards), drawn from a second Rng so the classic draws stay as they were.
enum class PeopleKind : uint8_t { kClassic, kReal };

struct PersonParams {
  int id = 0;
  float half_width = 75, half_height = 112, half_depth_front = 95, half_depth_back = 100;
  float jaw = 0.3f;         // narrowing of the lower face (0..0.5)
  float chin = 6;           // chin protrusion (mm)
  float nose_length = 24;   // nose tip protrusion (mm)
  float nose_width = 1.0f;  // scale
  float eye_x = 32;         // half distance between the eyes (mm)
  float eye_y = -8;         // eye height (mm, y down)
  float ear_scale = 1.0f;
  float brow_thickness = 4.5f;
  Vec3 skin{0.6f, 0.42f, 0.33f};  // linear albedo
  Vec3 hair{0.05f, 0.035f, 0.02f};
  Vec3 iris{0.1f, 0.06f, 0.03f};
  Vec3 lips{0.5f, 0.25f, 0.22f};
  HairStyle hair_style = HairStyle::kShort;
  float hair_thickness = 10;
  bool fringe = false;       // hair down over the forehead
  bool covers_ears = false;  // hair over the ears
  bool glasses = false;
  bool beard = false;
  bool moustache = false;
  Vec3 shirt{0.2f, 0.3f, 0.6f};
  Vec3 shirt2{0.8f, 0.8f, 0.8f};
  int shirt_pattern = 0;  // 0 plain, 1 stripes, 2 checks
  Vec3 trousers{0.1f, 0.1f, 0.15f};
  Vec3 glasses_colour{0.05f, 0.05f, 0.05f};
  // PeopleKind::kReal only (the defaults are the classic person).
  PeopleKind kind = PeopleKind::kClassic;  // real: also arms away from the torso / forearms forward when seated
  Collar collar = Collar::kRound;
  float collar_width = 140, collar_depth = 150;  // open V: width at the top, depth (mm)
  bool short_sleeves = false;  // skin from halfway down the upper arm
  bool skin_shirt = false;     // shirt colour near the skin tone
  Hat hat = Hat::kNone;
  Vec3 hat_colour{0.1f, 0.1f, 0.3f};
  bool hair_front = false;  // long hair hanging in front of the shoulders
  float shoulder_width = 420;
  float standing_pivot_height = 1550;  // neck pivot above the floor when standing (mm)
  uint32_t texture_seed = 1;
  const ScanTexture* scan = nullptr;  // set when the head is a real scan (kScan)

  std::string Describe() const;
};

// Many distinct persons from one seed (id mixes into the seed). kReal draws the
// classic person first, then the new attributes from their own Rng.
PersonParams RandomPerson(uint64_t seed, int id, PeopleKind kind = PeopleKind::kClassic);

struct Person {
  PersonParams params;
  // Skin + hair (+ beard) surface, ears, glasses, long hair, hat: object 1, head frame.
  std::vector<Mesh> head;
  // Neck, torso (open collar painted on it), turtleneck, arms, legs: object 2, body frame (origin = neck pivot, y down,
  // facing -z), standing and seated.
  std::vector<Mesh> body, body_seated;
  Vec3 pivot = Vec3::Zero();  // neck pivot in the head frame
  // Landmarks in the head frame.
  Vec3 nose_tip = Vec3::Zero(), ear_left = Vec3::Zero(), ear_right = Vec3::Zero();
  Vec3 eye_left = Vec3::Zero(), eye_right = Vec3::Zero();
};

Person BuildPerson(const PersonParams& p);

// Albedo of the head surface at surface parameters (u, v) (linear RGB), for
// the renderer's shading pass. tex: solid-texture position (mm, head frame).
Vec3 HeadAlbedo(const PersonParams& p, Material m, float u, float v, const Vec3& tex, float footprint);

}  // namespace hpe::synth
