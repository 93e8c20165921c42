// `hpe synth`: writes a dataset directory (DESIGN.md section 7):
//   calib.ini                     SVS calibration of the rectified pair
//   frames.csv                    one row per frame (header row; names relative to DIR)
//   persons.csv                   person parameters and head-frame landmarks (mm)
//   left/NNNNNN.pgm right/...pgm  gray images as the camera delivers them
//   colour/NNNNNN.ppm             left camera colour (demosaiced GRBG)
//   disparity/NNNNNN.pfm          left-view ground truth, pixels, +inf invalid;
//                                 d = f * B / Z, x_right = x_left - d
//   mask/NNNNNN.pgm               head mask (255 = head incl. hair, ears, glasses)
//   raw/NNNNNN.raw                optional interlaced GRBG frame (see SynthOptions::raw)
// Angles in degrees, convention of engine/core/fixed_point.h; x_mm, y_mm, z_mm:
// the head centre (centre of the skull ellipsoid) in the left camera frame.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "tools/synth/world.h"

namespace hpe::synth {

struct SynthOptions {
  std::string out_dir;
  uint64_t seed = 1;
  int persons = 1;
  int first_person = 0;  // person ids first_person .. first_person + persons - 1 (disjoint train/test sets)
  int frames = 100;  // per person and lighting
  // The room alone (person -1, no pose) for this many frames before and after
  // each sequence's person frames: the person walks in, and out again.
  int empty_frames = 0;
  int width = 320, height = 240;
  float focal = 0;  // pixels; 0: 515 * width / 640
  float baseline = 90;  // mm
  float fps = 15;
  std::vector<LightingKind> lightings{LightingKind::kDaylight};
  Scenario scenario = Scenario::kPortrait;
  float tilt_range = 60;
  bool gaze_targets = false;  // robot: look at targets around the room (MotionConfig::gaze_targets)
  bool restless = false;      // MotionConfig::restless (hpe synth --motion restless)
  // classic: today's people (bytes unchanged); real: open collars, turtlenecks, short
  // sleeves, skin-coloured shirts, hats, hair in front of the shoulders, more beards.
  PeopleKind people = PeopleKind::kClassic;
  // Neck pivot distance range (mm) for portrait and robot; 0, 0: the scenario's
  // default (portrait 1300-2200, robot 1100-3000; portrait with real people 600-1300).
  float distance_min = 0, distance_max = 0;
  int jobs = 1;
  bool mask = true;
  bool disparity = true;  // the ground-truth disparity PFMs (1.2 MB a frame at 640x480)
  bool noise = true;
  bool progress = true;
  // Also raw/NNNNNN.raw: the Videre-style interlaced frame, 2 bytes per pixel,
  // byte 2i = right camera's GRBG mosaic, byte 2i+1 = left's (IIDC UYVY order).
  bool raw = false;
  // Images as a real rig delivers them: lens distortion, principal-point offsets
  // and a small vertical misalignment, undone by calib.ini (rectified 0);
  // calib_rectified.ini describes the ideal pair. Ground truth (disparity, mask)
  // stays in the rectified left view.
  bool distort = false;
  std::string mesh_path, texture_path;  // a real head scan instead of the parametric head
};

// The physical camera behind one rectified view (only with --distort): its
// own principal point, radial distortion (normalised, SVS kappa1/kappa2 =
// OpenCV k1/k2) and the rectifying rotation rect (q_rectified = rect * p_raw).
struct RawCamera {
  float f = 0, cx = 0, cy = 0, k1 = 0, k2 = 0;
  Mat3 rect = Mat3::Identity();
};

struct CalibInfo {
  int width, height;
  float f, cx, cy, baseline;  // the rectified pair
  bool distorted = false;
  RawCamera raw[2];  // left, right
};

CalibInfo MakeCalib(const SynthOptions& o);
// SVS text: the physical rig when c.distorted (rectified 0), else the rectified pair.
std::string CalibIni(const CalibInfo& c);
// Raw pixel -> rectified pixel of the same camera (for --distort) and back.
void RawToRectified(const CalibInfo& c, int cam, float u, float v, float* ur, float* vr);
void RectifiedToRaw(const CalibInfo& c, int cam, float ur, float vr, float* u, float* v);

// Writes the dataset; returns false with a message on failure. frames_done: total frames.
bool WriteDataset(const SynthOptions& o, std::string* error, int64_t* frames_done);

// Deletes what WriteDataset, WritePreview and hpe train's cache put into
// `dir` (frame directories, CSVs, calibrations, preview, cache), nothing else:
// hpe synth --force.
bool ClearDataset(const std::string& dir, std::string* error);

// DIR/preview.png for one frame of a written dataset: left | right on top,
// colourised ground-truth disparity | left colour below.
bool WritePreview(const std::string& dir, int64_t frame, std::string* error);

// A contact sheet of close-ups (persons x poses: frontal, pan +-45, pan 90,
// tilt +30, tilt -30, roll 20) under `lighting`, written as PNG. PeopleKind::kReal
// frames the tiles wider (head, neck and collar; 160 px) and adds an eighth
// column, the frontal upper body (shirt, sleeves, arms, hair in front).
// With mesh_path/texture_path set, the heads are the real scan (written only
// outside the repository: the scan's licence needs attribution).
bool WritePortraitSheet(const std::string& path, uint64_t seed, int persons, LightingKind lighting, int tile,
                        std::string* error, const std::string& mesh_path = "", const std::string& texture_path = "",
                        PeopleKind people = PeopleKind::kClassic);

}  // namespace hpe::synth
