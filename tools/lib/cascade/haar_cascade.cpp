#include "tools/lib/cascade/haar_cascade.h"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "engine/core/blob.h"
#include "engine/face/cascade.h"
#include "tools/common/blob_file.h"
#include "tools/lib/cascade/xml_reader.h"
#include "tools/common/cli.h"

namespace hpe::tools {
namespace {

using xml::Element;

bool Fail(std::string* error, const std::string& m) {
  if (error) *error = m;
  return false;
}

std::string Where(const Element* e) { return "line " + std::to_string(e->line) + " <" + e->name + ">"; }

bool Numbers(const Element* e, std::vector<double>* out, std::string* error) {
  out->clear();
  std::istringstream in(e->text);
  std::string tok;
  while (in >> tok) {
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(tok.c_str(), &end);
    if (end == tok.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v)) {
      return Fail(error, Where(e) + ": '" + cli::Printable(tok) + "' is not a number");
    }
    out->push_back(v);
  }
  return true;
}

bool OneNumber(const Element* parent, const char* name, double* v, std::string* error) {
  const Element* e = parent->Child(name);
  if (!e) return Fail(error, Where(parent) + ": missing <" + std::string(name) + ">");
  std::vector<double> n;
  if (!Numbers(e, &n, error)) return false;
  if (n.size() != 1) return Fail(error, Where(e) + ": expected one number");
  *v = n[0];
  return true;
}

bool IsInt(double v) { return std::floor(v) == v && std::fabs(v) < 1e6; }

// A count as the file wrote it, for a message: any double (a huge or
// fractional value would not fit an integer conversion).
std::string CountText(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

bool ParseRects(const Element* feature_el, HaarModel::Feature* f, std::string* error) {
  const Element* rects = feature_el->Child("rects");
  if (!rects) return Fail(error, Where(feature_el) + ": missing <rects>");
  for (const auto& r : rects->children) {
    std::vector<double> n;
    if (!Numbers(r.get(), &n, error)) return false;
    if (n.size() != 5) return Fail(error, Where(r.get()) + ": a rect is \"x y w h weight\" (5 numbers)");
    for (int k = 0; k < 4; ++k) {
      if (!IsInt(n[k]) || n[k] < 0) return Fail(error, Where(r.get()) + ": rect coordinates must be integers >= 0");
    }
    f->rects.push_back({static_cast<int>(n[0]), static_cast<int>(n[1]), static_cast<int>(n[2]),
                        static_cast<int>(n[3]), n[4]});
  }
  if (f->rects.empty()) return Fail(error, Where(rects) + ": a feature needs at least one rect");
  if (const Element* t = feature_el->Child("tilted")) {
    const std::string s = t->TrimmedText();
    if (s != "0" && s != "1") return Fail(error, Where(t) + ": tilted must be 0 or 1");
    f->tilted = s == "1";
  }
  return true;
}

bool ParseNew(const Element* c, HaarModel* m, std::string* error) {
  m->layout = "new";
  const Element* st = c->Child("stageType");
  const Element* ft = c->Child("featureType");
  if (!st || st->TrimmedText() != "BOOST") {
    return Fail(error, Where(c) + ": stageType must be BOOST (got '" + cli::Printable(st ? st->TrimmedText() : "") + "')");
  }
  if (!ft || ft->TrimmedText() != "HAAR") {
    return Fail(error, Where(c) + ": featureType " + (ft ? ft->TrimmedText() : "(missing)") +
                           " is not supported: only HAAR cascades convert");
  }
  double w = 0, h = 0;
  if (!OneNumber(c, "width", &w, error) || !OneNumber(c, "height", &h, error)) return false;
  if (!IsInt(w) || !IsInt(h)) return Fail(error, Where(c) + ": width and height must be integers");
  m->width = static_cast<int>(w);
  m->height = static_cast<int>(h);
  const Element* stages = c->Child("stages");
  const Element* features = c->Child("features");
  if (!stages) return Fail(error, Where(c) + ": missing <stages>");
  if (!features) return Fail(error, Where(c) + ": missing <features>");
  for (const auto& s : stages->children) {
    HaarModel::Stage stage;
    if (!OneNumber(s.get(), "stageThreshold", &stage.threshold, error)) return false;
    const Element* weak = s->Child("weakClassifiers");
    if (!weak) return Fail(error, Where(s.get()) + ": missing <weakClassifiers>");
    for (const auto& wc : weak->children) {
      const Element* in = wc->Child("internalNodes");
      const Element* lv = wc->Child("leafValues");
      if (!in || !lv) return Fail(error, Where(wc.get()) + ": a weak classifier needs <internalNodes> and <leafValues>");
      std::vector<double> nodes, leaves;
      if (!Numbers(in, &nodes, error) || !Numbers(lv, &leaves, error)) return false;
      if (nodes.empty() || nodes.size() % 4 != 0) {
        return Fail(error, Where(in) + ": internalNodes must be groups of \"left right feature threshold\"");
      }
      HaarModel::Tree tree;
      for (size_t k = 0; k < nodes.size(); k += 4) {
        if (!IsInt(nodes[k]) || !IsInt(nodes[k + 1]) || !IsInt(nodes[k + 2])) {
          return Fail(error, Where(in) + ": node indices must be integers");
        }
        tree.nodes.push_back({static_cast<int>(nodes[k]), static_cast<int>(nodes[k + 1]),
                              static_cast<int>(nodes[k + 2]), nodes[k + 3]});
      }
      tree.leaves = leaves;
      if (tree.leaves.size() != tree.nodes.size() + 1) {
        return Fail(error, Where(lv) + ": " + std::to_string(tree.nodes.size()) + " nodes need " +
                               std::to_string(tree.nodes.size() + 1) + " leaf values, got " +
                               std::to_string(tree.leaves.size()));
      }
      stage.trees.push_back(std::move(tree));
    }
    double mwc = 0;
    if (s->Child("maxWeakCount")) {
      if (!OneNumber(s.get(), "maxWeakCount", &mwc, error)) return false;
      if (mwc != static_cast<double>(stage.trees.size())) {
        return Fail(error, Where(s.get()) + ": maxWeakCount " + CountText(mwc) +
                               " but " + std::to_string(stage.trees.size()) + " weak classifiers");
      }
    }
    m->stages.push_back(std::move(stage));
  }
  if (c->Child("stageNum")) {
    double n = 0;
    if (!OneNumber(c, "stageNum", &n, error)) return false;
    if (n != static_cast<double>(m->stages.size())) {
      return Fail(error, Where(c) + ": stageNum " + CountText(n) + " but " +
                             std::to_string(m->stages.size()) + " stages");
    }
  }
  for (const auto& f : features->children) {
    HaarModel::Feature feat;
    if (!ParseRects(f.get(), &feat, error)) return false;
    m->features.push_back(std::move(feat));
  }
  return true;
}

bool ParseOld(const Element* c, HaarModel* m, std::string* error) {
  m->layout = "old";
  const Element* size = c->Child("size");
  std::vector<double> wh;
  if (!Numbers(size, &wh, error)) return false;
  if (wh.size() != 2 || !IsInt(wh[0]) || !IsInt(wh[1])) return Fail(error, Where(size) + ": size must be \"W H\"");
  m->width = static_cast<int>(wh[0]);
  m->height = static_cast<int>(wh[1]);
  const Element* stages = c->Child("stages");
  if (!stages) return Fail(error, Where(c) + ": missing <stages>");
  for (const auto& s : stages->children) {
    HaarModel::Stage stage;
    if (!OneNumber(s.get(), "stage_threshold", &stage.threshold, error)) return false;
    const Element* trees = s->Child("trees");
    if (!trees) return Fail(error, Where(s.get()) + ": missing <trees>");
    for (const auto& t : trees->children) {
      HaarModel::Tree tree;
      const int n = static_cast<int>(t->children.size());
      if (n == 0) return Fail(error, Where(t.get()) + ": a tree needs at least one node");
      for (int i = 0; i < n; ++i) {
        const Element* node = t->children[i].get();
        const Element* fe = node->Child("feature");
        if (!fe) return Fail(error, Where(node) + ": missing <feature>");
        HaarModel::Feature feat;
        if (!ParseRects(fe, &feat, error)) return false;
        HaarModel::Node nd;
        nd.feature = static_cast<int>(m->features.size());
        m->features.push_back(std::move(feat));
        if (!OneNumber(node, "threshold", &nd.threshold, error)) return false;
        int* child[2] = {&nd.left, &nd.right};
        const char* val_name[2] = {"left_val", "right_val"};
        const char* node_name[2] = {"left_node", "right_node"};
        for (int k = 0; k < 2; ++k) {
          double v = 0;
          if (node->Child(val_name[k])) {
            if (!OneNumber(node, val_name[k], &v, error)) return false;
            *child[k] = -static_cast<int>(tree.leaves.size());
            tree.leaves.push_back(v);
          } else if (node->Child(node_name[k])) {
            if (!OneNumber(node, node_name[k], &v, error)) return false;
            if (!IsInt(v) || v <= i || v >= n) {
              return Fail(error, Where(node) + ": " + node_name[k] + " must name a later node of the same tree");
            }
            *child[k] = static_cast<int>(v);
          } else {
            return Fail(error, Where(node) + ": needs <" + val_name[k] + "> or <" + node_name[k] + ">");
          }
        }
        tree.nodes.push_back(nd);
      }
      if (tree.leaves.size() != tree.nodes.size() + 1) {
        return Fail(error, Where(t.get()) + ": not a binary tree (" + std::to_string(tree.nodes.size()) +
                               " nodes, " + std::to_string(tree.leaves.size()) + " leaves)");
      }
      stage.trees.push_back(std::move(tree));
    }
    m->stages.push_back(std::move(stage));
  }
  return true;
}

void Put16(std::vector<uint8_t>* o, uint32_t v) {
  o->push_back(static_cast<uint8_t>(v));
  o->push_back(static_cast<uint8_t>(v >> 8));
}
void Put32(std::vector<uint8_t>* o, uint32_t v) {
  Put16(o, v & 0xffffu);
  Put16(o, v >> 16);
}

}  // namespace

bool ParseHaarCascadeXml(const std::string& text, HaarModel* out, std::string* error) {
  *out = HaarModel{};
  std::string err;
  auto root = xml::Parse(text, &err);
  if (!root) return Fail(error, "XML: " + err);
  if (root->name != "opencv_storage") {
    return Fail(error, "root element is <" + root->name + ">, not <opencv_storage>: not an OpenCV cascade");
  }
  if (root->children.empty()) return Fail(error, "<opencv_storage> is empty");
  const Element* c = root->children[0].get();
  if (c->Child("stageType") || c->Child("featureType") || c->Child("features")) return ParseNew(c, out, error);
  if (c->Child("size") && c->Child("stages")) return ParseOld(c, out, error);
  return Fail(error, Where(c) + ": neither a new-layout cascade (stageType, featureType, features) nor an "
                                "old-layout one (size, stages)");
}

bool ConvertHaarCascade(const HaarModel& m, std::vector<uint8_t>* payload, CascadeConversion* info,
                        std::string* error) {
  using namespace hpe::face;
  if (m.width < 3 || m.height < 3 || m.width > kMaxCascadeWindow || m.height > kMaxCascadeWindow) {
    return Fail(error, "window " + std::to_string(m.width) + "x" + std::to_string(m.height) +
                           " outside 3x3..64x64");
  }
  if (m.stages.empty()) return Fail(error, "no stages");
  if (m.features.empty()) return Fail(error, "no features");
  if (static_cast<int>(m.stages.size()) > kMaxCascadeStages) return Fail(error, "more than 64 stages");
  if (static_cast<int>(m.features.size()) > kMaxCascadeFeatures) return Fail(error, "more than 8192 features");
  size_t trees = 0, nodes = 0;
  for (const auto& s : m.stages) {
    if (s.trees.empty()) return Fail(error, "a stage without weak classifiers");
    if (s.trees.size() > 65535) return Fail(error, "a stage with more than 65535 trees");
    trees += s.trees.size();
    for (const auto& t : s.trees) {
      if (t.nodes.empty() || static_cast<int>(t.nodes.size()) > kMaxCascadeTreeNodes) {
        return Fail(error, "a tree with 0 or more than 64 nodes");
      }
      nodes += t.nodes.size();
      const int n = static_cast<int>(t.nodes.size());
      for (int i = 0; i < n; ++i) {
        const auto& nd = t.nodes[i];
        if (nd.feature < 0 || nd.feature >= static_cast<int>(m.features.size())) {
          return Fail(error, "node refers to feature " + std::to_string(nd.feature) + " of " +
                                 std::to_string(m.features.size()));
        }
        for (int ch : {nd.left, nd.right}) {
          if ((ch > 0 && (ch <= i || ch >= n)) || (ch <= 0 && -ch > n)) {
            return Fail(error, "tree child index " + std::to_string(ch) + " out of range");
          }
        }
      }
    }
  }
  if (trees > static_cast<size_t>(kMaxCascadeTrees)) return Fail(error, "more than 8192 trees");
  if (nodes > static_cast<size_t>(kMaxCascadeNodes)) return Fail(error, "more than 16384 nodes");

  // Integer weights per feature.
  std::vector<int> mult(m.features.size(), 1);
  std::vector<std::vector<int>> iw(m.features.size());
  std::vector<double> fbound(m.features.size(), 0);
  int max_mult = 1;
  for (size_t i = 0; i < m.features.size(); ++i) {
    const auto& f = m.features[i];
    if (f.tilted) {
      return Fail(error, "feature " + std::to_string(i) +
                             " uses tilted (45 degree) rectangles: tilted Haar features are not supported "
                             "by the engine");
    }
    if (static_cast<int>(f.rects.size()) > kMaxCascadeRects) {
      return Fail(error, "feature " + std::to_string(i) + " has more than 3 rects");
    }
    for (const auto& r : f.rects) {
      if (r.w < 1 || r.h < 1 || r.x + r.w > m.width || r.y + r.h > m.height) {
        return Fail(error, "feature " + std::to_string(i) + ": rect " + std::to_string(r.x) + " " +
                               std::to_string(r.y) + " " + std::to_string(r.w) + " " + std::to_string(r.h) +
                               " outside the " + std::to_string(m.width) + "x" + std::to_string(m.height) +
                               " window");
      }
    }
    bool found = false;
    for (int k = 1; k <= 16 && !found; ++k) {
      bool ok = true;
      for (const auto& r : f.rects) {
        const double v = static_cast<double>(static_cast<float>(r.weight)) * k;
        if (std::fabs(v - std::round(v)) > 1e-4 || std::fabs(std::round(v)) > 127 || std::round(v) == 0) ok = false;
      }
      if (ok) {
        found = true;
        mult[i] = k;
        for (const auto& r : f.rects) {
          const int v = static_cast<int>(std::lround(static_cast<double>(static_cast<float>(r.weight)) * k));
          iw[i].push_back(v);
          fbound[i] += std::abs(v) * static_cast<double>(r.w) * r.h * 255.0;
        }
      }
    }
    if (!found) {
      return Fail(error, "feature " + std::to_string(i) + ": rect weights are not small integer multiples");
    }
    if (mult[i] > max_mult) max_mult = mult[i];
  }
  // Node Q format.
  double max_t = 0, max_fb = 0;
  for (const auto& s : m.stages)
    for (const auto& t : s.trees)
      for (const auto& nd : t.nodes) {
        max_t = std::max(max_t, std::fabs(static_cast<double>(static_cast<float>(nd.threshold))) * mult[nd.feature]);
        max_fb = std::max(max_fb, fbound[nd.feature]);
      }
  int qn = kMaxNodeFracBits;
  while (qn > 0 && (std::ldexp(max_t, qn) > 2147483000.0 || std::ldexp(max_fb, qn + kNfFracBits) >= std::ldexp(1.0, 61))) --qn;
  if (std::ldexp(max_t, qn) > 2147483000.0 || std::ldexp(max_fb, qn + kNfFracBits) >= std::ldexp(1.0, 61)) {
    return Fail(error, "node thresholds or features too large for the engine's fixed point");
  }
  // Leaf Q format.
  const float kThresholdEps = 1e-5f;
  auto stage_thr = [&](const HaarModel::Stage& s) {
    return static_cast<double>(static_cast<float>(s.threshold) - kThresholdEps);
  };
  int ql = 30;
  for (; ql >= 0; --ql) {
    bool ok = true;
    for (const auto& s : m.stages) {
      double b = 0;
      for (const auto& t : s.trees) {
        double mx = 0;
        for (double l : t.leaves) mx = std::max(mx, std::fabs(static_cast<double>(static_cast<float>(l))));
        b += std::ldexp(mx, ql) + 1;
      }
      if (b > std::ldexp(1.0, 30) || std::ldexp(std::fabs(stage_thr(s)), ql) + 1 > std::ldexp(1.0, 30)) ok = false;
    }
    if (ok) break;
  }
  if (ql < 0) return Fail(error, "leaf values too large for the engine's fixed point");

  payload->clear();
  Put16(payload, static_cast<uint32_t>(m.width));
  Put16(payload, static_cast<uint32_t>(m.height));
  Put16(payload, static_cast<uint32_t>(m.stages.size()));
  Put16(payload, static_cast<uint32_t>(m.features.size()));
  Put32(payload, static_cast<uint32_t>(trees));
  Put32(payload, static_cast<uint32_t>(nodes));
  Put32(payload, static_cast<uint32_t>(nodes + trees));
  payload->push_back(static_cast<uint8_t>(qn));
  payload->push_back(static_cast<uint8_t>(ql));
  Put16(payload, 0);
  for (const auto& s : m.stages) {
    Put16(payload, static_cast<uint32_t>(s.trees.size()));
    Put16(payload, 0);
    Put32(payload, static_cast<uint32_t>(static_cast<int32_t>(std::llround(std::ldexp(stage_thr(s), ql)))));
  }
  for (const auto& s : m.stages)
    for (const auto& t : s.trees) payload->push_back(static_cast<uint8_t>(t.nodes.size()));
  for (const auto& s : m.stages)
    for (const auto& t : s.trees)
      for (const auto& nd : t.nodes) {
        Put16(payload, static_cast<uint32_t>(nd.feature));
        Put16(payload, static_cast<uint16_t>(static_cast<int16_t>(nd.left)));
        Put16(payload, static_cast<uint16_t>(static_cast<int16_t>(nd.right)));
        const double t_real = static_cast<double>(static_cast<float>(nd.threshold)) * mult[nd.feature];
        Put32(payload, static_cast<uint32_t>(static_cast<int32_t>(std::llround(std::ldexp(t_real, qn)))));
      }
  for (const auto& s : m.stages)
    for (const auto& t : s.trees)
      for (double l : t.leaves) {
        Put32(payload, static_cast<uint32_t>(static_cast<int32_t>(
                           std::llround(std::ldexp(static_cast<double>(static_cast<float>(l)), ql)))));
      }
  for (size_t i = 0; i < m.features.size(); ++i) {
    const auto& f = m.features[i];
    payload->push_back(static_cast<uint8_t>(f.rects.size()));
    for (int k = 0; k < kMaxCascadeRects; ++k) {
      if (k < static_cast<int>(f.rects.size())) {
        const auto& r = f.rects[k];
        payload->push_back(static_cast<uint8_t>(r.x));
        payload->push_back(static_cast<uint8_t>(r.y));
        payload->push_back(static_cast<uint8_t>(r.w));
        payload->push_back(static_cast<uint8_t>(r.h));
        payload->push_back(static_cast<uint8_t>(static_cast<int8_t>(iw[i][k])));
      } else {
        for (int b = 0; b < 5; ++b) payload->push_back(0);
      }
    }
  }
  if (info) {
    info->node_frac_bits = qn;
    info->leaf_frac_bits = ql;
    info->max_weight_multiplier = max_mult;
    info->trees = trees;
    info->nodes = nodes;
  }
  return true;
}

bool CascadeXmlToBlob(const std::string& text, std::vector<uint8_t>* blob, std::string* error,
                      CascadeConversion* info) {
  HaarModel m;
  if (!ParseHaarCascadeXml(text, &m, error)) return false;
  std::vector<uint8_t> payload;
  if (!ConvertHaarCascade(m, &payload, info, error)) return false;
  *blob = MakeBlob(BlobKind::kCascade, face::kCascadePayloadVersion, payload);
  if (blob->empty()) return Fail(error, "cannot wrap the cascade in a blob");
  return true;
}

bool LoadCascadeFileAsBlob(const std::string& path, std::vector<uint8_t>* blob, std::string* error) {
  std::vector<uint8_t> bytes;
  std::string err;
  if (!cli::ReadFile(path, &bytes, &err)) return Fail(error, err);
  if (bytes.size() >= 4 && std::memcmp(bytes.data(), "HPEB", 4) == 0) {
    *blob = std::move(bytes);
    return true;
  }
  if (!CascadeXmlToBlob(std::string(bytes.begin(), bytes.end()), blob, &err)) return Fail(error, path + ": " + err);
  return true;
}

std::string OpenCvCascadePath(const std::string& file_name) {
  const char* dir = std::getenv("HPE_OPENCV_CASCADES");
  return std::string(dir && *dir ? dir : "/usr/share/opencv4/haarcascades") + "/" + file_name;
}

std::string DefaultFrontalFaceCascadePath() {
  if (xml::Available()) return OpenCvCascadePath("haarcascade_frontalface_default.xml");
  const char* blob = std::getenv("HPE_CASCADE_BLOB");
  if (blob && *blob) return blob;
  const std::string installed = cli::ExecutableDir() + "/../share/hpe/frontalface_default.blob";
  if (access(installed.c_str(), R_OK) == 0) return installed;
  return HPE_DEFAULT_CASCADE_BLOB;
}

}  // namespace hpe::tools
