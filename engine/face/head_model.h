// Head selection by the Gaussian body model (thesis 2.3.4, figure 2.16) and
// the depth check of a face detection (thesis 2.3.2).
//
// Geometry: rectified pinhole stereo, focal length and principal point in
// 1/16 px, baseline in micrometres; disparity d in 1/16 px gives
//   Z [mm] = f * B / d,   size [mm] = size [px] * Z / f   (eq. 2.10).
// Camera frame: x right, y down, z forward, millimetres.
//
// Score: for each measure m (width, height, area, height/width ratio) with
// mean mu and deviation sigma, z = (m - mu) / sigma; the thesis' product of
// Gaussians (eq. 2.11) is, up to a constant common to all blobs,
//   log S = -sum z^2 / 2,
// so the engine ranks blobs by cost = sum z^2 / 2 in Q16 (lower is better)
// and reports confidence = 255 * exp(-cost) (Q0.8).
#pragma once

#include <cstdint>
#include <span>

#include "engine/core/geometry.h"
#include "engine/core/image_view.h"
#include "engine/core/status.h"
#include "engine/face/blobs.h"

namespace hpe::face {

// One Gaussian of the body model: mean and standard deviation.
struct Gaussian {
  int32_t mean = 0;
  int32_t sigma = 1;  // > 0
};

// Thesis figure 2.16 (width, height in mm; area in mm^2; ratio in Q8).
struct BodyModel {
  Gaussian width_mm{200, 40};
  Gaussian height_mm{275, 40};
  Gaussian area_mm2{30000, 13000};
  Gaussian ratio_q8{361, 90};  // 1.41 +- 0.35
};

struct HeadParams {
  BodyModel model;
  // The head's centre must be above this camera-frame height (y down): faces
  // do not occur close to the ground, laps and tables are below them. Set it
  // to the camera's height above the floor minus the lowest head centre
  // expected (a seated adult's is ~1.1 m above the floor); the default suits
  // cameras 1.2-1.6 m high. -5000..5000 mm.
  int32_t max_center_y_mm = 500;
  // Blobs with a larger cost are not heads (4.5: one measure at 3 sigma, or
  // all four at 1.5 sigma).
  int32_t max_cost_q16 = 9 << 15;
  // Inside a tracking gate (SelectHead with a prior) the head was just there:
  // that evidence allows a worse fit (a head half in shadow, hair or collar
  // taken for skin under warm light). >= max_cost_q16.
  int32_t max_cost_gated_q16 = 9 << 16;
  // The head's centre lies this far behind the median depth of what is seen
  // of it: the face and hair of a skin head, the whole silhouette's front of
  // a depth head (measured on the training renders, not on the test sets).
  // 0..300 mm.
  int32_t centre_behind_skin_mm = 60;
  int32_t centre_behind_depth_mm = 30;
  Status Validate() const;
};

struct HeadCandidate {
  int32_t blob_index = -1;
  int32_t width_mm = 0, height_mm = 0;
  int32_t area_mm2 = 0;
  int32_t ratio_q8 = 0;
  int32_t distance_mm = 0;                      // Z of the median disparity
  int32_t center_x_mm = 0, center_y_mm = 0;     // of the blob centroid at Z
  int32_t cost_q16 = 0;
  uint8_t confidence = 0;                       // 255 * exp(-cost)
  // The head's centre (camera frame, mm), set by the tracker once the head
  // is chosen: the middle of the head's box (crown to chin) and of its
  // columns, centre_behind_*_mm behind the visible surface's median depth.
  int32_t centre_x_mm = 0, centre_y_mm = 0, centre_z_mm = 0;
};

// The per-frame functions below (ScoreBlob, SelectHead, VerifyFaceByDepth)
// take a camera and parameters that have passed Validate() (FaceTracker::Init
// checks them once); they do not check them again.
//
// Scores one blob (its median disparity must be set). kNoData if the blob has
// no valid disparity.
Status ScoreBlob(const Blob& blob, int32_t blob_index, const CameraGeometry& g, const HeadParams& p,
                 HeadCandidate* out);

// Where the head is expected (while tracking): an ellipsoid around the last
// head's centre, camera frame, millimetres: radius_mm across and in depth,
// half of it vertically (a head moves little up and down).
struct HeadPrior {
  int32_t x_mm = 0, y_mm = 0, z_mm = 0;
  int32_t radius_mm = 0;  // > 0
};

// True if the candidate's centre lies inside the prior's ellipsoid.
bool InsideGate(const HeadCandidate& c, const HeadPrior& prior);

// The blob with the lowest cost that passes max_cost and max_center_y (and,
// with a prior, whose centre lies inside the prior's ellipsoid; max_cost_gated
// then). kNoData when none
// does.
Status SelectHead(std::span<const Blob> blobs, const CameraGeometry& g, const HeadParams& p,
                  HeadCandidate* best, const HeadPrior* prior = nullptr);

struct FaceCheckParams {
  // A face's width: the Viola-Jones boxes of faces measure 130-200 mm.
  int32_t min_face_width_mm = 100, max_face_width_mm = 250;
  // The body below the face: in a box 2 face widths wide and 2 face heights
  // high under the face, at least min_body_valid_share_q8 (Q8) of the pixels
  // have a disparity, and at least min_body_share_q8 of those lie within
  // +-max_body_depth_mm of the face's depth. (Shares of the valid pixels:
  // plain clothing has little texture, so much of a real body has no match.)
  int32_t max_body_depth_mm = 400;
  int32_t min_body_share_q8 = 128;       // 50 % of the valid pixels
  int32_t min_body_valid_share_q8 = 38;  // 15 % of the box
  int32_t min_valid_share_q8 = 64;  // of the face box, 25 %
  // Above the head (0.75..1.25 face heights above the box, its middle half
  // wide) at most this share (Q8) may lie at the face's depth: the face must
  // be the top of a silhouette.
  int32_t max_above_share_q8 = 128;  // 50 %
  // The nearest depth the disparity range sees (mm; 0 = not known): a box
  // that fails the check, would be wider than a typical face at that depth
  // and has no valid depth, scattered disparities (less than half of them
  // within a pixel of their median) or a depth within 1/8 of nearest_mm is a
  // face nearer than the range (kNearerThanRange), whose disparity is not
  // measured. nearest_mm is set by the pipeline from its
  // matcher's range. 0..20000; typical: min..max_face_width_mm.
  int32_t nearest_mm = 0;
  // The farthest person distance looked for (mm; 0 = no limit): a face
  // deeper than farthest_mm + farthest_mm / 8 fails (kBeyondRange). Set by the
  // pipeline from its far_mm. 0..20000.
  int32_t farthest_mm = 0;
  int32_t typical_face_width_mm = 165;
  Status Validate() const;
};

// Why a detection failed (or passed) the depth check.
enum class FaceCheck : uint8_t {
  kPassed = 0,
  kNoDepth,     // too few valid disparities in the face
  kWrongSize,   // its width in millimetres is not a face's
  kNoBody,      // nothing person-like at its depth below it
  kNotTop,      // what is above it is at its depth (a face on a wall or a poster)
  kNearerThanRange,  // its size puts it nearer than the disparity range sees
  kBeyondRange,      // deeper than the farthest person distance looked for
};
const char* FaceCheckName(FaceCheck c);

// Thesis 2.3.2: keeps a Viola-Jones detection only if its width in metres
// fits a face, it sits on top of a person-sized depth region (the body
// below it at about its depth) and it is the top of that silhouette (not at
// the depth of what is above it). Sets *distance_mm to the face's depth and,
// if `why` is given, the verdict. kNoData if it fails the check.
Status VerifyFaceByDepth(const Rect& box, DisparityView disparity,
                         const CameraGeometry& g, const FaceCheckParams& p, int32_t* distance_mm,
                         FaceCheck* why = nullptr);

}  // namespace hpe::face
