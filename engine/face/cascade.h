// A boosted Haar cascade (OpenCV's trained frontal-face cascades, converted by
// `hpe cascade`) in integers, and the parser of its blob.
//
// Blob: BlobKind::kCascade, payload version kCascadePayloadVersion (1). Payload,
// all fields little-endian, packed, in this order:
//
//   offset size field
//        0    2 window_width       classifier window W, 1..kMaxCascadeWindow
//        2    2 window_height      classifier window H, 1..kMaxCascadeWindow
//        4    2 stage_count        1..kMaxCascadeStages
//        6    2 feature_count      1..kMaxCascadeFeatures
//        8    4 tree_count         1..kMaxCascadeTrees (sum of the stages' tree counts)
//       12    4 node_count         1..kMaxCascadeNodes (sum of the trees' node counts)
//       16    4 leaf_count         node_count + tree_count (a binary tree of n nodes has n + 1 leaves)
//       20    1 node_frac_bits     Q format of node thresholds, 0..kMaxNodeFracBits
//       21    1 leaf_frac_bits     Q format of leaf values and stage thresholds, 0..30
//       22    2 reserved           0
//       24      stages   stage_count x 8 bytes:
//                 u16 tree_count (>= 1), u16 reserved 0, i32 threshold (Q leaf_frac_bits)
//               trees    tree_count x 1 byte: u8 node_count, 1..kMaxCascadeTreeNodes
//               nodes    node_count x 10 bytes, tree by tree, each tree's nodes 0..n-1:
//                 u16 feature (< feature_count), i16 left, i16 right,
//                 i32 threshold (Q node_frac_bits, in units of the window's
//                 normalisation factor nf, see below)
//                 child c > 0: node c of the same tree, c > this node's index, c < n;
//                 child c <= 0: leaf -c of the tree, -c <= n
//               leaves   leaf_count x i32 (Q leaf_frac_bits), tree by tree, n + 1 each
//               features feature_count x 16 bytes:
//                 u8 rect_count (1..3), then 3 x {u8 x, u8 y, u8 w, u8 h, i8 weight}
//                 (used rects: w, h >= 1, x + w <= W, y + h <= H, weight != 0;
//                 unused rects all zero)
//   The payload ends exactly after the features.
//
// Evaluation (OpenCV's CascadeClassifier, HAAR, BOOST): a window at (x, y) of
// the integral images passes when every stage passes. Window normalisation:
// over the inner rectangle (1, 1, W - 2, H - 2) of area A, s = pixel sum,
// q = squared sum, nf2 = A * q - s^2, nf = sqrt(nf2). A window with
// nf <= 10 * A (gray standard deviation <= 10) is rejected before any stage.
// Node: F = sum of weight * rect sum over its feature's rects (gray levels);
// go left when F < t * nf, computed as F * 2^(node_frac_bits + 12) <
// threshold * floor(nf * 2^12). Tree: from node 0 until a leaf. Stage: the
// sum of the trees' leaves; the stage fails when sum < stage threshold.
//
// ParseCascade checks every count against the capacities below, every index,
// every rect against the window, and that no sum can overflow (|F| * 2^(node
// bits + 12) < 2^62; per stage sum of max |leaf| and |threshold| <= 2^30).
// The Cascade owns copies of everything (about 400 KB): keep it in static
// storage.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "engine/core/refusal.h"
#include "engine/core/status.h"

namespace hpe::face {

inline constexpr uint16_t kCascadePayloadVersion = 1;
inline constexpr int32_t kMaxCascadeWindow = 64;
inline constexpr int32_t kMaxCascadeStages = 64;
inline constexpr int32_t kMaxCascadeFeatures = 8192;
inline constexpr int32_t kMaxCascadeTrees = 8192;
inline constexpr int32_t kMaxCascadeNodes = 16384;
inline constexpr int32_t kMaxCascadeLeaves = kMaxCascadeNodes + kMaxCascadeTrees;
inline constexpr int32_t kMaxCascadeTreeNodes = 64;
inline constexpr int32_t kMaxCascadeRects = 3;
inline constexpr int32_t kMaxNodeFracBits = 30;
// Fraction bits of floor(nf * 2^kNfFracBits) in the node comparison.
inline constexpr int32_t kNfFracBits = 12;

inline constexpr size_t kCascadeHeaderBytes = 24;
inline constexpr size_t kCascadeStageBytes = 8;
inline constexpr size_t kCascadeTreeBytes = 1;
inline constexpr size_t kCascadeNodeBytes = 10;
inline constexpr size_t kCascadeLeafBytes = 4;
inline constexpr size_t kCascadeFeatureBytes = 16;

struct HaarRect {
  uint8_t x = 0, y = 0, w = 0, h = 0;  // pixels inside the window
  int8_t weight = 0;                    // integer weight (0: unused)
};

struct HaarFeature {
  uint8_t rect_count = 0;  // 1..3
  HaarRect rects[kMaxCascadeRects];
};

struct CascadeStage {
  int32_t threshold = 0;  // Q leaf_frac_bits
  uint16_t tree_count = 0;
  uint16_t first_tree = 0;
};

struct CascadeTree {
  uint16_t first_node = 0;  // index into nodes
  uint16_t first_leaf = 0;  // index into leaves
  uint8_t node_count = 0;
};

struct CascadeNode {
  int32_t threshold = 0;  // Q node_frac_bits
  uint16_t feature = 0;
  int16_t left = 0;   // > 0 node index in the tree, <= 0 leaf -left
  int16_t right = 0;
};

struct Cascade {
  int32_t window_width = 0;
  int32_t window_height = 0;
  int32_t stage_count = 0;
  int32_t feature_count = 0;
  int32_t tree_count = 0;
  int32_t node_count = 0;
  int32_t leaf_count = 0;
  int32_t node_frac_bits = 0;
  int32_t leaf_frac_bits = 0;
  bool stumps_only = false;  // every tree is a single node (derived)
  CascadeStage stages[kMaxCascadeStages];
  CascadeTree trees[kMaxCascadeTrees];
  CascadeNode nodes[kMaxCascadeNodes];
  int32_t leaves[kMaxCascadeLeaves];
  HaarFeature features[kMaxCascadeFeatures];
};

// Parses a payload (no blob header). On failure *out is left in an
// unspecified but safe state and the status says why: kMalformed for bad
// counts, indices, rects or sizes, kCapacityExceeded for counts above the
// capacities, kInvalidArgument for a null out.
// why (optional): the field refused, with its value and range (core/refusal.h).
Status ParseCascadePayload(std::span<const uint8_t> payload, Cascade* out, Refusal* why = nullptr);

// Parses a whole blob (container checks first, kind kCascade, version 1).
Status LoadCascadeBlob(std::span<const uint8_t> blob, Cascade* out, Refusal* why = nullptr);

// Bytes of a payload with these counts (for writers).
constexpr size_t CascadePayloadBytes(size_t stages, size_t trees, size_t nodes, size_t features) {
  return kCascadeHeaderBytes + stages * kCascadeStageBytes + trees * kCascadeTreeBytes +
         nodes * kCascadeNodeBytes + (nodes + trees) * kCascadeLeafBytes + features * kCascadeFeatureBytes;
}

}  // namespace hpe::face
