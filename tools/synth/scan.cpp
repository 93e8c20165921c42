#include "tools/synth/scan.h"

#include <cstdint>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "tools/common/cli.h"
#include "tools/common/image_io.h"

#if HPE_SYNTH_JPEG
#include <csetjmp>
#include <jpeglib.h>
#endif

namespace hpe::synth {
namespace {

// A minimal JSON reader for the glTF header chunk.
struct Json {
  enum Type { kNull, kBool, kNum, kStr, kArr, kObj } type = kNull;
  double num = 0;
  std::string str;
  std::vector<Json> arr;
  // Members in file order (two vectors: a vector of pairs would need Json complete here).
  std::vector<std::string> keys;
  std::vector<Json> values;
  const Json* Get(const std::string& k) const {
    for (size_t i = 0; i < keys.size(); ++i)
      if (keys[i] == k) return &values[i];
    return nullptr;
  }
  double Num(const std::string& k, double dflt) const {
    const Json* v = Get(k);
    return v && v->type == kNum ? v->num : dflt;
  }
  // A whole number 0..max under key k (dflt when absent); false when it is
  // there but not such a number (a string, a fraction, negative, too large).
  bool Whole(const std::string& k, uint64_t dflt, uint64_t max, uint64_t* out) const {
    const Json* v = Get(k);
    if (v == nullptr) {
      *out = dflt;
      return true;
    }
    if (v->type != kNum || !(v->num >= 0) || v->num > static_cast<double>(max) || v->num != std::floor(v->num)) {
      return false;
    }
    *out = static_cast<uint64_t>(v->num);
    return true;
  }
};

// A glTF index (accessor, buffer view): a whole number below 2^31.
bool WholeIndex(const Json& v, int* out) {
  if (v.type != Json::kNum || !(v.num >= 0) || v.num >= 2147483648.0 || v.num != std::floor(v.num)) return false;
  *out = static_cast<int>(v.num);
  return true;
}

class JsonParser {
 public:
  JsonParser(const char* p, size_t n) : p_(p), end_(p + n) {}
  bool Parse(Json* out, int depth = 0) {
    Ws();
    if (p_ >= end_ || depth > 64) return false;
    const char c = *p_;
    if (c == '{') {
      out->type = Json::kObj;
      ++p_;
      Ws();
      if (p_ < end_ && *p_ == '}') return ++p_, true;
      for (;;) {
        Json key;
        Ws();
        if (p_ >= end_ || *p_ != '"' || !Str(&key.str)) return false;
        Ws();
        if (p_ >= end_ || *p_++ != ':') return false;
        Json v;
        if (!Parse(&v, depth + 1)) return false;
        out->keys.push_back(key.str);
        out->values.push_back(std::move(v));
        Ws();
        if (p_ >= end_) return false;
        if (*p_ == ',') { ++p_; continue; }
        if (*p_ == '}') return ++p_, true;
        return false;
      }
    }
    if (c == '[') {
      out->type = Json::kArr;
      ++p_;
      Ws();
      if (p_ < end_ && *p_ == ']') return ++p_, true;
      for (;;) {
        Json v;
        if (!Parse(&v, depth + 1)) return false;
        out->arr.push_back(std::move(v));
        Ws();
        if (p_ >= end_) return false;
        if (*p_ == ',') { ++p_; continue; }
        if (*p_ == ']') return ++p_, true;
        return false;
      }
    }
    if (c == '"') {
      out->type = Json::kStr;
      return Str(&out->str);
    }
    if (Word("true")) { out->type = Json::kBool; out->num = 1; return true; }
    if (Word("false")) { out->type = Json::kBool; return true; }
    if (Word("null")) return true;
    char buf[64];
    size_t n = 0;
    while (p_ < end_ && n < sizeof(buf) - 1 && (std::strchr("+-0123456789.eE", *p_) != nullptr)) buf[n++] = *p_++;
    if (n == 0) return false;
    buf[n] = 0;
    out->type = Json::kNum;
    out->num = std::strtod(buf, nullptr);
    return true;
  }

 private:
  void Ws() {
    while (p_ < end_ && (*p_ == ' ' || *p_ == '\n' || *p_ == '\r' || *p_ == '\t')) ++p_;
  }
  bool Word(const char* w) {
    const size_t n = std::strlen(w);
    if (static_cast<size_t>(end_ - p_) >= n && std::memcmp(p_, w, n) == 0) return p_ += n, true;
    return false;
  }
  bool Str(std::string* s) {
    ++p_;  // opening quote
    while (p_ < end_ && *p_ != '"') {
      if (*p_ == '\\') {
        if (++p_ >= end_) return false;
        if (*p_ == 'u') {  // keep \uXXXX escapes as '?': names only
          if (end_ - p_ < 5) return false;
          p_ += 5;
          s->push_back('?');
          continue;
        }
      }
      s->push_back(*p_++);
    }
    if (p_ >= end_) return false;
    ++p_;
    return true;
  }
  const char* p_;
  const char* end_;
};

uint32_t Le32(const uint8_t* p) { return p[0] | (p[1] << 8) | (p[2] << 16) | (static_cast<uint32_t>(p[3]) << 24); }

// Reads accessor `index` into floats (components per element in *comps).
// Every offset, length, stride and count must be a whole number that keeps
// the accessor inside its buffer view and the view inside the binary chunk.
bool ReadAccessor(const Json& root, const std::vector<uint8_t>& bin, int index, std::vector<double>* out, int* comps,
                  std::string* error) {
  const Json* accs = root.Get("accessors");
  const Json* views = root.Get("bufferViews");
  if (!accs || !views || index < 0 || index >= static_cast<int>(accs->arr.size())) {
    return *error = "accessor " + std::to_string(index) + " does not exist", false;
  }
  const Json& a = accs->arr[index];
  const std::string what = "accessor " + std::to_string(index);
  uint64_t view = 0;
  if (!a.Whole("bufferView", UINT32_MAX, UINT32_MAX, &view) || view >= views->arr.size()) {
    return *error = what + " has no buffer view", false;
  }
  const Json& bv = views->arr[view];
  const Json* type = a.Get("type");
  const std::string t = type ? type->str : "";
  *comps = t == "SCALAR" ? 1 : t == "VEC2" ? 2 : t == "VEC3" ? 3 : t == "VEC4" ? 4 : 0;
  uint64_t ct = 0;
  if (!a.Whole("componentType", 0, 65535, &ct)) ct = 0;
  const int csize = ct == 5126 || ct == 5125 ? 4 : ct == 5123 || ct == 5122 ? 2 : ct == 5121 || ct == 5120 ? 1 : 0;
  if (*comps == 0 || csize == 0) return *error = what + ": unsupported type or component type", false;
  uint64_t count = 0, a_off = 0, v_off = 0, v_len = 0, stride = 0;
  if (!a.Whole("count", UINT64_MAX, 100000000, &count) || count == UINT64_MAX) {
    return *error = what + ": count missing or not 0..10^8", false;
  }
  constexpr uint64_t kU32 = UINT32_MAX;
  if (!a.Whole("byteOffset", 0, kU32, &a_off) || !bv.Whole("byteOffset", 0, kU32, &v_off) ||
      !bv.Whole("byteLength", UINT64_MAX, kU32, &v_len) || v_len == UINT64_MAX || !bv.Whole("byteStride", 0, 252, &stride)) {
    return *error = what + ": byteOffset, byteLength or byteStride not a whole number in range", false;
  }
  const uint64_t elem = static_cast<uint64_t>(*comps) * static_cast<uint64_t>(csize);
  if (stride == 0) stride = elem;
  if (stride < elem) return *error = what + ": byteStride smaller than an element", false;
  const uint64_t view_end = v_off + v_len;  // both < 2^32: no overflow
  if (view_end > bin.size()) {
    return *error = what + ": buffer view of " + std::to_string(v_len) + " bytes at " + std::to_string(v_off) +
                    " outside the binary chunk of " + std::to_string(bin.size()),
           false;
  }
  const uint64_t base = v_off + a_off;
  if (count > 0 && base + (count - 1) * stride + elem > view_end) {  // count <= 10^8, stride <= 252
    return *error = what + ": " + std::to_string(count) + " elements do not fit its buffer view", false;
  }
  const size_t n = static_cast<size_t>(count);
  out->resize(n * static_cast<size_t>(*comps));
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < *comps; ++c) {
      const uint8_t* p = bin.data() + base + i * stride + static_cast<size_t>(c) * csize;
      double v = 0;
      if (ct == 5126) {
        float f;
        const uint32_t u = Le32(p);
        std::memcpy(&f, &u, 4);
        v = f;
      } else if (ct == 5125) v = Le32(p);
      else if (ct == 5123) v = p[0] | (p[1] << 8);
      else if (ct == 5121) v = p[0];
      else if (ct == 5122) v = static_cast<int16_t>(p[0] | (p[1] << 8));
      else v = static_cast<int8_t>(p[0]);
      (*out)[i * *comps + c] = v;
    }
  return true;
}

#if HPE_SYNTH_JPEG
struct JpegErr {
  jpeg_error_mgr mgr;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};
void JpegFail(j_common_ptr cinfo) {
  JpegErr* e = reinterpret_cast<JpegErr*>(cinfo->err);
  (*cinfo->err->format_message)(cinfo, e->message);
  std::longjmp(e->jump, 1);
}
// libjpeg's warnings (a truncated or corrupt file, which it would fill with
// grey) are errors here; nothing is printed.
void JpegMessage(j_common_ptr cinfo, int level) {
  if (level < 0) JpegFail(cinfo);
}
bool DecodeJpeg(const std::vector<uint8_t>& bytes, io::Image* img, std::string* error) {
  jpeg_decompress_struct cinfo;
  JpegErr err;
  cinfo.err = jpeg_std_error(&err.mgr);
  err.mgr.error_exit = JpegFail;
  err.mgr.emit_message = JpegMessage;
  if (setjmp(err.jump)) {
    jpeg_destroy_decompress(&cinfo);
    *error = std::string("JPEG: ") + err.message;
    return false;
  }
  jpeg_create_decompress(&cinfo);
  jpeg_mem_src(&cinfo, bytes.data(), static_cast<unsigned long>(bytes.size()));
  jpeg_read_header(&cinfo, TRUE);
  cinfo.out_color_space = JCS_RGB;
  jpeg_start_decompress(&cinfo);
  if (cinfo.output_width > 16384 || cinfo.output_height > 16384 || cinfo.output_components != 3) {
    jpeg_destroy_decompress(&cinfo);
    *error = "JPEG: unsupported size or components";
    return false;
  }
  img->width = static_cast<int>(cinfo.output_width);
  img->height = static_cast<int>(cinfo.output_height);
  img->channels = 3;
  img->pixels.resize(static_cast<size_t>(img->width) * img->height * 3);
  while (cinfo.output_scanline < cinfo.output_height) {
    JSAMPROW row = img->row(static_cast<int>(cinfo.output_scanline));
    jpeg_read_scanlines(&cinfo, &row, 1);
  }
  jpeg_finish_decompress(&cinfo);
  jpeg_destroy_decompress(&cinfo);
  return true;
}
#endif

}  // namespace

bool JpegSupported() { return HPE_SYNTH_JPEG != 0; }

Vec3 ScanTexture::Sample(float u, float v) const {
  if (width == 0) return Vec3(0.5f, 0.5f, 0.5f);
  const float fx = Clamp(u, 0.0f, 1.0f) * (width - 1), fy = Clamp(1.0f - v, 0.0f, 1.0f) * (height - 1);
  const int x0 = std::min(static_cast<int>(fx), width - 2), y0 = std::min(static_cast<int>(fy), height - 2);
  const float tx = fx - x0, ty = fy - y0;
  auto at = [&](int x, int y) {
    const float* p = rgb.data() + (static_cast<size_t>(y) * width + x) * 3;
    return Vec3(p[0], p[1], p[2]);
  };
  return Mix(Mix(at(x0, y0), at(x0 + 1, y0), tx), Mix(at(x0, y0 + 1), at(x0 + 1, y0 + 1), tx), ty);
}

bool LoadGlb(const std::string& path, ScanMesh* out, std::string* error) {
  std::vector<uint8_t> f;
  if (!cli::ReadFile(path, &f, error)) return false;
  return ParseGlb(f, path, out, error);
}

bool ParseGlb(const std::vector<uint8_t>& f, const std::string& path, ScanMesh* out, std::string* error) {
  if (f.size() < 20 || Le32(f.data()) != 0x46546C67u || Le32(f.data() + 4) != 2) return *error = path + ": not glTF 2 binary", false;
  if (Le32(f.data() + 8) != f.size()) {
    return *error = path + ": the header says " + std::to_string(Le32(f.data() + 8)) + " bytes, the file has " +
                    std::to_string(f.size()),
           false;
  }
  const uint32_t jlen = Le32(f.data() + 12);
  if (Le32(f.data() + 16) != 0x4E4F534Au || 20ull + jlen > f.size()) return *error = path + ": bad JSON chunk", false;
  Json root;
  JsonParser parser(reinterpret_cast<const char*>(f.data() + 20), jlen);
  if (!parser.Parse(&root) || root.type != Json::kObj) return *error = path + ": bad JSON", false;
  std::vector<uint8_t> bin;
  const size_t boff = 20 + ((jlen + 3) & ~3u);
  if (boff + 8 <= f.size() && Le32(f.data() + boff + 4) == 0x004E4942u) {
    const uint32_t blen = Le32(f.data() + boff);
    if (boff + 8 + static_cast<uint64_t>(blen) > f.size()) {
      return *error = path + ": BIN chunk of " + std::to_string(blen) + " bytes in a file of " + std::to_string(f.size()),
             false;
    }
    bin.assign(f.begin() + boff + 8, f.begin() + boff + 8 + blen);
  }
  const Json* meshes = root.Get("meshes");
  if (!meshes || meshes->arr.empty()) return *error = path + ": no mesh", false;
  const Json* prims = meshes->arr[0].Get("primitives");
  if (!prims || prims->arr.empty()) return *error = path + ": no primitive", false;
  const Json& prim = prims->arr[0];
  const Json* attrs = prim.Get("attributes");
  if (!attrs || !attrs->Get("POSITION") || !attrs->Get("TEXCOORD_0") || !prim.Get("indices"))
    return *error = path + ": needs POSITION, TEXCOORD_0 and indices", false;
  std::vector<double> pos, uv, idx;
  int cp = 0, cu = 0, ci = 0, a_pos = 0, a_uv = 0, a_idx = 0;
  if (!WholeIndex(*attrs->Get("POSITION"), &a_pos) || !WholeIndex(*attrs->Get("TEXCOORD_0"), &a_uv) ||
      !WholeIndex(*prim.Get("indices"), &a_idx)) {
    return *error = path + ": POSITION, TEXCOORD_0 and indices must be accessor numbers", false;
  }
  if (!ReadAccessor(root, bin, a_pos, &pos, &cp, error) || !ReadAccessor(root, bin, a_uv, &uv, &cu, error) ||
      !ReadAccessor(root, bin, a_idx, &idx, &ci, error)) {
    *error = path + ": " + *error;
    return false;
  }
  if (cp != 3 || cu != 2 || ci != 1 || pos.size() / 3 != uv.size() / 2) return *error = path + ": unexpected layout", false;
  if (pos.size() < 9 || idx.size() < 3 || idx.size() % 3 != 0) {
    return *error = path + ": " + std::to_string(pos.size() / 3) + " vertices and " + std::to_string(idx.size()) +
                    " indices: a head needs at least one triangle (3 vertices, a multiple of 3 indices)",
           false;
  }
  for (double v : pos) {
    if (!std::isfinite(v)) return *error = path + ": a vertex position is not a finite number", false;
  }
  for (double v : uv) {
    if (!std::isfinite(v)) return *error = path + ": a texture coordinate is not a finite number", false;
  }
  const size_t nv = pos.size() / 3;
  out->positions.resize(nv);
  for (size_t i = 0; i < nv; ++i)
    out->positions[i] = Vec3(static_cast<float>(pos[3 * i]), static_cast<float>(pos[3 * i + 1]), static_cast<float>(pos[3 * i + 2]));
  out->uv.assign(uv.begin(), uv.end());
  out->indices.clear();
  for (double d : idx) {
    // Written so that a NaN (a float accessor used as indices) is refused too.
    if (!(d >= 0 && d < static_cast<double>(nv)) || d != std::floor(d)) {
      char v[32];
      std::snprintf(v, sizeof v, "%.9g", d);
      return *error = path + ": index " + v + " is not a vertex number below " + std::to_string(nv), false;
    }
    out->indices.push_back(static_cast<uint32_t>(d));
  }
  return true;
}

bool LoadTexture(const std::string& path, ScanTexture* out, std::string* error) {
  std::vector<uint8_t> bytes;
  if (!cli::ReadFile(path, &bytes, error)) return false;
  return DecodeTexture(bytes, path, out, error);
}

bool DecodeTexture(const std::vector<uint8_t>& bytes, const std::string& path, ScanTexture* out, std::string* error) {
  io::Image img;
  std::string why;
  if (bytes.size() > 2 && bytes[0] == 0xFF && bytes[1] == 0xD8) {
#if HPE_SYNTH_JPEG
    if (!DecodeJpeg(bytes, &img, &why)) return *error = path + ": " + why, false;
#else
    return *error = path + ": JPEG textures need libjpeg at build time (convert to PPM)", false;
#endif
  } else if (!io::DecodePnm(bytes, &img, &why, 3)) {
    return *error = path + ": not a JPEG or binary PPM texture (" + why + ")", false;
  }
  if (img.width < 2 || img.height < 2) return *error = path + ": a texture needs at least 2x2 texels", false;
  out->width = img.width;
  out->height = img.height;
  out->rgb.resize(static_cast<size_t>(img.width) * img.height * 3);
  float lut[256];
  for (int i = 0; i < 256; ++i) lut[i] = std::pow(i / 255.0f, 2.2f);
  Vec3 sum = Vec3::Zero();
  double n = 0;
  for (size_t i = 0; i < out->rgb.size() / 3; ++i) {
    const Vec3 c(lut[img.pixels[3 * i]], lut[img.pixels[3 * i + 1]], lut[img.pixels[3 * i + 2]]);
    out->rgb[3 * i] = c.x();
    out->rgb[3 * i + 1] = c.y();
    out->rgb[3 * i + 2] = c.z();
    const float y = 0.3f * c.x() + 0.59f * c.y() + 0.11f * c.z();
    if (y > 0.05f && y < 0.9f && c.x() > c.z()) {  // skin-like texels
      sum += c;
      n += 1;
    }
  }
  out->mean = n > 0 ? Vec3(sum * static_cast<float>(1.0 / n)) : Vec3(0.5f, 0.4f, 0.3f);
  return true;
}

ScanHead MakeScanHead(const ScanMesh& scan, float mm_per_unit, const Vec3& scale) {
  ScanHead h;
  float top = -1e30f;
  for (const Vec3& p : scan.positions) top = std::max(top, p.y());
  const float yc = top - 112.0f / mm_per_unit;
  float zmin = 1e30f, zmax = -1e30f;
  for (const Vec3& p : scan.positions)
    if (std::fabs(p.y() - yc) < 0.3f && std::fabs(p.x()) < 0.6f) {
      zmin = std::min(zmin, p.z());
      zmax = std::max(zmax, p.z());
    }
  const float zc = 0.5f * (zmin + zmax);
  std::vector<int> remap(scan.positions.size(), -1);
  Mesh& m = h.mesh;
  for (size_t i = 0; i < scan.positions.size(); ++i) {
    const Vec3& p = scan.positions[i];
    // Y up, face +Z  ->  y down, face -z (a rotation of 180 degrees about x).
    const Vec3 q(p.x() * mm_per_unit * scale.x(), -(p.y() - yc) * mm_per_unit * scale.y(),
                 -(p.z() - zc) * mm_per_unit * scale.z());
    if (q.y() > 150.0f) continue;  // below the neck: the body takes over
    remap[i] = static_cast<int>(m.vertices.size());
    Vertex v;
    v.pos = v.tex = q;
    v.u = scan.uv[2 * i];
    v.v = scan.uv[2 * i + 1];
    m.vertices.push_back(v);
  }
  for (size_t t = 0; t + 2 < scan.indices.size(); t += 3) {
    const int a = remap[scan.indices[t]], b = remap[scan.indices[t + 1]], c = remap[scan.indices[t + 2]];
    if (a < 0 || b < 0 || c < 0) continue;
    m.indices.insert(m.indices.end(), {static_cast<uint32_t>(a), static_cast<uint32_t>(b), static_cast<uint32_t>(c)});
  }
  m.RecomputeNormals();
  m.material = Material::kScan;
  m.object = 1;
  float best = 1e30f, el = -1e30f, er = 1e30f;
  for (const Vertex& v : m.vertices) {
    if (v.pos.z() < best && std::fabs(v.pos.x()) < 10 && v.pos.y() > -40 && v.pos.y() < 60)
      best = v.pos.z(), h.nose_tip = v.pos;
    if (v.pos.y() > -25 && v.pos.y() < 35 && v.pos.z() > -30) {
      if (v.pos.x() > el) el = v.pos.x(), h.ear_left = v.pos;
      if (v.pos.x() < er) er = v.pos.x(), h.ear_right = v.pos;
    }
  }
  return h;
}

}  // namespace hpe::synth
