#include "engine/face/cascade.h"

#include "engine/core/blob.h"
#include "engine/core/byte_io.h"

namespace hpe::face {
namespace {

constexpr int64_t kMaxStageMagnitude = int64_t{1} << 30;

Status ParseFeatures(ByteReader* r, Cascade* c, Refusal* why) {
  for (int32_t i = 0; i < c->feature_count; ++i) {
    HaarFeature& f = c->features[i];
    f.rect_count = r->U8();
    if (f.rect_count < 1 || f.rect_count > kMaxCascadeRects) {
      return Refuse(why, Status::kMalformed, "feature rect_count", f.rect_count, 1, kMaxCascadeRects);
    }
    for (int32_t k = 0; k < kMaxCascadeRects; ++k) {
      HaarRect& h = f.rects[k];
      h.x = r->U8();
      h.y = r->U8();
      h.w = r->U8();
      h.h = r->U8();
      h.weight = r->I8();
      if (k < f.rect_count) {
        if (h.w < 1 || h.h < 1 || h.weight == 0) return Refuse(why, Status::kMalformed, "feature rectangle (empty or weight 0)");
        if (int32_t{h.x} + h.w > c->window_width || int32_t{h.y} + h.h > c->window_height) {
          return Refuse(why, Status::kMalformed, "feature rectangle (outside the window)");
        }
      } else if (h.x != 0 || h.y != 0 || h.w != 0 || h.h != 0 || h.weight != 0) {
        return Refuse(why, Status::kMalformed, "unused feature rectangle (not zero)");
      }
    }
    // |F| bound: sum |weight| * area * 255 must stay below 2^(62 - shift).
    int64_t bound = 0;
    for (int32_t k = 0; k < f.rect_count; ++k) {
      const HaarRect& h = f.rects[k];
      const int64_t wabs = h.weight < 0 ? -int64_t{h.weight} : int64_t{h.weight};
      bound += wabs * h.w * h.h * 255;
    }
    const int shift = c->node_frac_bits + kNfFracBits;
    if (bound >= (int64_t{1} << (62 - shift)) || bound > INT32_MAX) {
      return Refuse(why, Status::kMalformed, "feature weight x area bound", bound, 0, INT32_MAX);
    }
  }
  return Status::kOk;
}

}  // namespace

Status ParseCascadePayload(std::span<const uint8_t> payload, Cascade* out, Refusal* why) {
  if (out == nullptr) return Status::kInvalidArgument;
  ByteReader r(payload);
  Cascade* c = out;
  c->window_width = r.U16();
  c->window_height = r.U16();
  c->stage_count = r.U16();
  c->feature_count = r.U16();
  const uint32_t trees = r.U32();
  const uint32_t nodes = r.U32();
  const uint32_t leaves = r.U32();
  c->node_frac_bits = r.U8();
  c->leaf_frac_bits = r.U8();
  const uint16_t reserved = r.U16();
  if (!r.ok()) return Refuse(why, Status::kMalformed, "header (truncated)");
  if (reserved != 0) return Refuse(why, Status::kMalformed, "reserved", reserved, 0, 0);
  // Windows of 3x3 or more: the normalisation rectangle needs an inner pixel.
  const auto count = [why](const char* field, int64_t v, int64_t lo, int64_t hi) {
    return Refuse(why, v < lo ? Status::kMalformed : Status::kCapacityExceeded, field, v, lo, hi);
  };
  if (c->window_width < 3 || c->window_width > kMaxCascadeWindow) {
    return count("window_width", c->window_width, 3, kMaxCascadeWindow);
  }
  if (c->window_height < 3 || c->window_height > kMaxCascadeWindow) {
    return count("window_height", c->window_height, 3, kMaxCascadeWindow);
  }
  if (c->stage_count < 1 || c->stage_count > kMaxCascadeStages) {
    return count("stage_count", c->stage_count, 1, kMaxCascadeStages);
  }
  if (c->feature_count < 1 || c->feature_count > kMaxCascadeFeatures) {
    return count("feature_count", c->feature_count, 1, kMaxCascadeFeatures);
  }
  if (trees < 1 || trees > static_cast<uint32_t>(kMaxCascadeTrees)) return count("tree_count", trees, 1, kMaxCascadeTrees);
  if (nodes < 1 || nodes > static_cast<uint32_t>(kMaxCascadeNodes)) return count("node_count", nodes, 1, kMaxCascadeNodes);
  if (leaves != nodes + trees) {
    return Refuse(why, Status::kMalformed, "leaf_count (nodes + trees)", leaves, int64_t{nodes} + trees,
                  int64_t{nodes} + trees);
  }
  if (c->node_frac_bits > kMaxNodeFracBits) {
    return Refuse(why, Status::kMalformed, "node_frac_bits", c->node_frac_bits, 0, kMaxNodeFracBits);
  }
  if (c->leaf_frac_bits > 30) return Refuse(why, Status::kMalformed, "leaf_frac_bits", c->leaf_frac_bits, 0, 30);
  c->tree_count = static_cast<int32_t>(trees);
  c->node_count = static_cast<int32_t>(nodes);
  c->leaf_count = static_cast<int32_t>(leaves);
  // Exact size before reading the sections.
  const size_t expect = CascadePayloadBytes(static_cast<size_t>(c->stage_count), trees, nodes,
                                            static_cast<size_t>(c->feature_count));
  if (payload.size() != expect) {
    return Refuse(why, Status::kMalformed, "payload size", static_cast<int64_t>(payload.size()),
                  static_cast<int64_t>(expect), static_cast<int64_t>(expect));
  }

  int32_t tree_sum = 0;
  for (int32_t s = 0; s < c->stage_count; ++s) {
    CascadeStage& st = c->stages[s];
    st.tree_count = r.U16();
    const uint16_t res = r.U16();
    st.threshold = r.I32();
    if (res != 0) return Refuse(why, Status::kMalformed, "stage reserved", res, 0, 0);
    if (st.tree_count < 1) return Refuse(why, Status::kMalformed, "stage tree_count", st.tree_count, 1, c->tree_count);
    st.first_tree = static_cast<uint16_t>(tree_sum);
    tree_sum += st.tree_count;
    if (tree_sum > c->tree_count) return Refuse(why, Status::kMalformed, "stages' trees", tree_sum, c->tree_count, c->tree_count);
  }
  if (tree_sum != c->tree_count) return Refuse(why, Status::kMalformed, "stages' trees", tree_sum, c->tree_count, c->tree_count);

  int32_t node_sum = 0;
  c->stumps_only = true;
  for (int32_t t = 0; t < c->tree_count; ++t) {
    CascadeTree& tr = c->trees[t];
    tr.node_count = r.U8();
    if (tr.node_count < 1 || tr.node_count > kMaxCascadeTreeNodes) {
      return Refuse(why, Status::kMalformed, "tree node_count", tr.node_count, 1, kMaxCascadeTreeNodes);
    }
    if (tr.node_count != 1) c->stumps_only = false;
    tr.first_node = static_cast<uint16_t>(node_sum);
    tr.first_leaf = static_cast<uint16_t>(node_sum + t);
    node_sum += tr.node_count;
    if (node_sum > c->node_count) return Refuse(why, Status::kMalformed, "trees' nodes", node_sum, c->node_count, c->node_count);
  }
  if (node_sum != c->node_count) return Refuse(why, Status::kMalformed, "trees' nodes", node_sum, c->node_count, c->node_count);

  for (int32_t t = 0; t < c->tree_count; ++t) {
    const CascadeTree& tr = c->trees[t];
    for (int32_t i = 0; i < tr.node_count; ++i) {
      CascadeNode& n = c->nodes[tr.first_node + i];
      n.feature = r.U16();
      n.left = r.I16();
      n.right = r.I16();
      n.threshold = r.I32();
      if (n.feature >= c->feature_count) return Refuse(why, Status::kMalformed, "node feature", n.feature, 0, c->feature_count - 1);
      const int16_t children[2] = {n.left, n.right};
      for (const int16_t child : children) {
        if (child > 0) {
          if (child <= i || child >= tr.node_count) return Refuse(why, Status::kMalformed, "node child", child, i + 1, tr.node_count - 1);
        } else if (-int32_t{child} > tr.node_count) {
          return Refuse(why, Status::kMalformed, "node leaf", -int32_t{child}, 0, tr.node_count);
        }
      }
    }
  }
  for (int32_t i = 0; i < c->leaf_count; ++i) c->leaves[i] = r.I32();
  HPE_RETURN_IF_ERROR(ParseFeatures(&r, c, why));
  if (!r.ok() || r.remaining() != 0) return Refuse(why, Status::kMalformed, "payload (bytes left over)");

  // Overflow bounds per stage: sum of the largest |leaf| of each tree.
  for (int32_t s = 0; s < c->stage_count; ++s) {
    const CascadeStage& st = c->stages[s];
    const int64_t thr = st.threshold;
    if (thr > kMaxStageMagnitude || thr < -kMaxStageMagnitude) {
      return Refuse(why, Status::kMalformed, "stage threshold", thr, -kMaxStageMagnitude, kMaxStageMagnitude);
    }
    int64_t bound = 0;
    for (int32_t t = st.first_tree; t < st.first_tree + st.tree_count; ++t) {
      const CascadeTree& tr = c->trees[t];
      int64_t m = 0;
      for (int32_t l = 0; l <= tr.node_count; ++l) {
        const int64_t v = c->leaves[tr.first_leaf + l];
        const int64_t a = v < 0 ? -v : v;
        if (a > m) m = a;
      }
      bound += m;
      if (bound > kMaxStageMagnitude) return Refuse(why, Status::kMalformed, "stage leaf sum", bound, 0, kMaxStageMagnitude);
    }
  }
  return Status::kOk;
}

Status LoadCascadeBlob(std::span<const uint8_t> blob, Cascade* out, Refusal* why) {
  if (out == nullptr) return Status::kInvalidArgument;
  BlobView v;
  HPE_RETURN_IF_ERROR(ParseWholeBlob(blob, BlobKind::kCascade, kCascadePayloadVersion, &v));
  return ParseCascadePayload(v.payload, out, why);
}

}  // namespace hpe::face
