#include "tools/common/image_io.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "tools/common/cli.h"

#if HPE_HAVE_PNG
#include <png.h>
#endif

namespace hpe::io {
namespace {

bool Fail(std::string* error, const std::string& msg) {
  if (error) *error = msg;
  return false;
}

// Netpbm header tokens: whitespace-separated, '#' comments to end of line.
class HeaderScanner {
 public:
  explicit HeaderScanner(const std::vector<uint8_t>& b) : b_(b) {}

  bool Token(std::string* out) {
    out->clear();
    while (pos_ < b_.size()) {
      const char c = static_cast<char>(b_[pos_]);
      if (c == '#') {
        while (pos_ < b_.size() && b_[pos_] != '\n' && b_[pos_] != '\r') ++pos_;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++pos_;
      } else {
        break;
      }
    }
    while (pos_ < b_.size() && !std::isspace(static_cast<unsigned char>(b_[pos_])) && b_[pos_] != '#') {
      if (out->size() > 32) return false;
      out->push_back(static_cast<char>(b_[pos_++]));
    }
    return !out->empty();
  }

  bool Int(long* v, long lo, long hi) {
    std::string t;
    if (!Token(&t)) return false;
    for (char c : t) {
      if (!std::isdigit(static_cast<unsigned char>(c))) return false;
    }
    if (t.size() > 9) return false;
    *v = std::stol(t);
    return *v >= lo && *v <= hi;
  }

  // Exactly one whitespace byte ends the header.
  bool EndOfHeader() {
    if (pos_ >= b_.size() || !std::isspace(static_cast<unsigned char>(b_[pos_]))) return false;
    ++pos_;
    return true;
  }

  size_t pos() const { return pos_; }

 private:
  const std::vector<uint8_t>& b_;
  size_t pos_ = 0;
};

struct PnmHeader {
  int channels = 1;
  long width = 0, height = 0, maxval = 0;
  size_t data_offset = 0;
};

bool ParsePnmHeader(const std::vector<uint8_t>& bytes, PnmHeader* h, std::string* error) {
  HeaderScanner s(bytes);
  std::string magic;
  if (!s.Token(&magic)) return Fail(error, "empty file or no PNM magic");
  if (magic == "P5") {
    h->channels = 1;
  } else if (magic == "P6") {
    h->channels = 3;
  } else {
    return Fail(error, "not a binary PGM/PPM (magic '" + cli::Printable(magic, 8) + "', want P5 or P6)");
  }
  if (!s.Int(&h->width, 1, kMaxFileImageSide) || !s.Int(&h->height, 1, kMaxFileImageSide)) {
    return Fail(error, "bad PNM size (want 1.." + std::to_string(kMaxFileImageSide) + " per side)");
  }
  if (!s.Int(&h->maxval, 1, 65535)) return Fail(error, "bad PNM maxval (want 1..65535)");
  if (!s.EndOfHeader()) return Fail(error, "PNM header not followed by one whitespace byte");
  h->data_offset = s.pos();
  const size_t bps = h->maxval > 255 ? 2 : 1;
  const size_t need = static_cast<size_t>(h->width) * static_cast<size_t>(h->height) * h->channels * bps;
  if (bytes.size() - h->data_offset < need) {
    return Fail(error, "PNM pixel data truncated: " + std::to_string(bytes.size() - h->data_offset) + " of " +
                           std::to_string(need) + " bytes");
  }
  return true;
}

std::string WithPath(const std::string& path, const std::string& err) { return path + ": " + err; }

}  // namespace

bool DecodePnm(const std::vector<uint8_t>& bytes, Image* out, std::string* error, int want_channels) {
  PnmHeader h;
  if (!ParsePnmHeader(bytes, &h, error)) return false;
  if (h.maxval > 255) return Fail(error, "16-bit PNM where 8-bit was expected (maxval " + std::to_string(h.maxval) + ")");
  if (want_channels != 0 && want_channels != 1 && want_channels != 3) return Fail(error, "bad channel request");
  if (want_channels == 3 && h.channels == 1) return Fail(error, "gray PGM where a colour PPM was expected");
  const size_t n = static_cast<size_t>(h.width) * static_cast<size_t>(h.height);
  const uint8_t* src = bytes.data() + h.data_offset;
  // maxval below 255: samples above it are refused, the rest scaled to 0..255.
  std::vector<uint8_t> scaled;
  if (h.maxval < 255) {
    scaled.resize(n * h.channels);
    const uint32_t m = static_cast<uint32_t>(h.maxval);
    for (size_t i = 0; i < scaled.size(); ++i) {
      if (src[i] > m) {
        const size_t px = i / h.channels;
        return Fail(error, "sample " + std::to_string(src[i]) + " above the maxval " + std::to_string(m) +
                               " at pixel " + std::to_string(px % h.width) + "," + std::to_string(px / h.width));
      }
      scaled[i] = static_cast<uint8_t>((src[i] * 255u + m / 2) / m);
    }
    src = scaled.data();
  }
  Image img;
  img.width = static_cast<int>(h.width);
  img.height = static_cast<int>(h.height);
  if (want_channels == 1 && h.channels == 3) {
    img.channels = 1;
    img.pixels.resize(n);
    for (size_t i = 0; i < n; ++i) {
      const uint32_t r = src[3 * i], g = src[3 * i + 1], b = src[3 * i + 2];
      img.pixels[i] = static_cast<uint8_t>((77 * r + 150 * g + 29 * b + 128) >> 8);
    }
  } else {
    img.channels = h.channels;
    img.pixels.assign(src, src + n * h.channels);
  }
  *out = std::move(img);
  return true;
}

bool ReadPnm(const std::string& path, Image* out, std::string* error, int want_channels) {
  std::vector<uint8_t> bytes;
  if (!cli::ReadFile(path, &bytes, error)) return false;
  std::string e;
  if (!DecodePnm(bytes, out, &e, want_channels)) return Fail(error, WithPath(path, e));
  return true;
}

bool ReadPgm16(const std::string& path, Image16* out, std::string* error) {
  std::vector<uint8_t> bytes;
  if (!cli::ReadFile(path, &bytes, error)) return false;
  return DecodePgm16(bytes, path, out, error);
}

bool DecodePgm16(const std::vector<uint8_t>& bytes, const std::string& path, Image16* out, std::string* error) {
  PnmHeader h;
  std::string e;
  if (!ParsePnmHeader(bytes, &h, &e)) return Fail(error, WithPath(path, e));
  if (h.channels != 1) return Fail(error, WithPath(path, "colour PPM where a PGM was expected"));
  const size_t n = static_cast<size_t>(h.width) * static_cast<size_t>(h.height);
  const uint8_t* src = bytes.data() + h.data_offset;
  Image16 img;
  img.width = static_cast<int>(h.width);
  img.height = static_cast<int>(h.height);
  img.pixels.resize(n);
  for (size_t i = 0; i < n; ++i) {
    img.pixels[i] = h.maxval > 255 ? static_cast<uint16_t>((src[2 * i] << 8) | src[2 * i + 1]) : src[i];
    if (img.pixels[i] > h.maxval) {
      return Fail(error, WithPath(path, "sample " + std::to_string(img.pixels[i]) + " above the maxval " +
                                            std::to_string(h.maxval) + " at pixel " +
                                            std::to_string(i % static_cast<size_t>(h.width)) + "," +
                                            std::to_string(i / static_cast<size_t>(h.width))));
    }
  }
  *out = std::move(img);
  return true;
}

bool EncodePnm(const std::string& path, const Image& img, std::vector<uint8_t>* bytes, std::string* error) {
  if (img.width <= 0 || img.height <= 0 || (img.channels != 1 && img.channels != 3) ||
      img.pixels.size() != static_cast<size_t>(img.width) * img.height * img.channels) {
    return Fail(error, path + ": bad image (size/channels do not match the pixels)");
  }
  std::string head = std::string(img.channels == 1 ? "P5" : "P6") + "\n" + std::to_string(img.width) + " " +
                     std::to_string(img.height) + "\n255\n";
  std::vector<uint8_t> out(head.begin(), head.end());
  out.insert(out.end(), img.pixels.begin(), img.pixels.end());
  *bytes = std::move(out);
  return true;
}

bool WritePnm(const std::string& path, const Image& img, std::string* error) {
  std::vector<uint8_t> out;
  return EncodePnm(path, img, &out, error) &&
         cli::WriteFileAtomic(path, out.data(), out.size(), error, /*sync=*/false);  // frame images: many
}

bool DecodePfm(const std::vector<uint8_t>& bytes, FloatImage* out, std::string* error) {
  HeaderScanner s(bytes);
  std::string magic, w, h, scale;
  if (!s.Token(&magic)) return Fail(error, "empty file or no PFM magic");
  if (magic == "PF") return Fail(error, "3-channel PFM where a 1-channel (Pf) disparity was expected");
  if (magic != "Pf") return Fail(error, "not a PFM (magic '" + cli::Printable(magic, 8) + "', want Pf)");
  long width = 0, height = 0;
  if (!s.Int(&width, 1, kMaxFileImageSide) || !s.Int(&height, 1, kMaxFileImageSide)) {
    return Fail(error, "bad PFM size");
  }
  if (!s.Token(&scale)) return Fail(error, "PFM scale missing");
  char* end = nullptr;
  const double sc = std::strtod(scale.c_str(), &end);
  if (end == scale.c_str() || *end != '\0' || sc == 0.0 || !std::isfinite(sc)) {
    return Fail(error, "bad PFM scale '" + cli::Printable(scale) + "'");
  }
  if (!s.EndOfHeader()) return Fail(error, "PFM header not followed by one whitespace byte");
  const size_t n = static_cast<size_t>(width) * static_cast<size_t>(height);
  if (bytes.size() - s.pos() < n * 4) return Fail(error, "PFM data truncated");
  const bool little = sc < 0;
  FloatImage img;
  img.width = static_cast<int>(width);
  img.height = static_cast<int>(height);
  img.data.resize(n);
  const uint8_t* src = bytes.data() + s.pos();
  for (long y = 0; y < height; ++y) {
    const uint8_t* row = src + static_cast<size_t>(height - 1 - y) * width * 4;  // bottom row first on disk
    for (long x = 0; x < width; ++x) {
      const uint8_t* p = row + x * 4;
      const uint32_t u = little ? (p[0] | (p[1] << 8) | (p[2] << 16) | (static_cast<uint32_t>(p[3]) << 24))
                                : (p[3] | (p[2] << 8) | (p[1] << 16) | (static_cast<uint32_t>(p[0]) << 24));
      float f;
      std::memcpy(&f, &u, 4);
      img.data[static_cast<size_t>(y) * width + x] = f;
    }
  }
  *out = std::move(img);
  return true;
}

bool ReadPfm(const std::string& path, FloatImage* out, std::string* error) {
  std::vector<uint8_t> bytes;
  if (!cli::ReadFile(path, &bytes, error)) return false;
  std::string e;
  if (!DecodePfm(bytes, out, &e)) return Fail(error, WithPath(path, e));
  return true;
}

bool EncodePfm(const std::string& path, const FloatImage& img, std::vector<uint8_t>* bytes, std::string* error) {
  if (img.width <= 0 || img.height <= 0 || img.data.size() != static_cast<size_t>(img.width) * img.height) {
    return Fail(error, path + ": bad float image");
  }
  const std::string head = "Pf\n" + std::to_string(img.width) + " " + std::to_string(img.height) + "\n-1\n";
  std::vector<uint8_t> out(head.begin(), head.end());
  out.reserve(head.size() + img.data.size() * 4);
  for (int y = img.height - 1; y >= 0; --y) {
    for (int x = 0; x < img.width; ++x) {
      uint32_t u;
      const float f = img.at(x, y);
      std::memcpy(&u, &f, 4);
      for (int b = 0; b < 4; ++b) out.push_back(static_cast<uint8_t>(u >> (8 * b)));
    }
  }
  *bytes = std::move(out);
  return true;
}

bool WritePfm(const std::string& path, const FloatImage& img, std::string* error) {
  std::vector<uint8_t> out;
  return EncodePfm(path, img, &out, error) &&
         cli::WriteFileAtomic(path, out.data(), out.size(), error, /*sync=*/false);  // frame images: many
}

bool PngAvailable() { return HPE_HAVE_PNG != 0; }

bool EncodePng(const std::string& path, const Image& img, std::vector<uint8_t>* bytes, std::string* error) {
  if (img.width <= 0 || img.height <= 0 || (img.channels != 1 && img.channels != 3) ||
      img.pixels.size() != static_cast<size_t>(img.width) * img.height * img.channels) {
    return Fail(error, path + ": bad image (size/channels do not match the pixels)");
  }
#if HPE_HAVE_PNG
  // libpng's simplified API: no setjmp here, errors come back in image.message.
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(img.width);
  png.height = static_cast<png_uint_32>(img.height);
  png.format = img.channels == 1 ? PNG_FORMAT_GRAY : PNG_FORMAT_RGB;
  png.flags = PNG_IMAGE_FLAG_FAST;  // pictures people look at: speed over size
  const png_int_32 stride = img.width * img.channels;
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&png, nullptr, &size, 0, img.pixels.data(), stride, nullptr)) {
    const std::string why = png.message;
    png_image_free(&png);
    return Fail(error, path + ": libpng: " + why);
  }
  std::vector<uint8_t> out(size);
  if (!png_image_write_to_memory(&png, out.data(), &size, 0, img.pixels.data(), stride, nullptr)) {
    const std::string why = png.message;
    png_image_free(&png);
    return Fail(error, path + ": libpng: " + why);
  }
  out.resize(size);
  *bytes = std::move(out);
  return true;
#else
  (void)bytes;
  return Fail(error, path + ": this build writes no PNG (built without libpng, Debian's libpng-dev); "
                            "PGM/PPM files are written everywhere");
#endif
}

bool WritePng(const std::string& path, const Image& img, std::string* error) {
  std::vector<uint8_t> out;
  return EncodePng(path, img, &out, error) &&
         cli::WriteFileAtomic(path, out.data(), out.size(), error, /*sync=*/false);  // frame images: many
}

void DrawBox(Image* img, int x0, int y0, int w, int h, uint8_t r, uint8_t g, uint8_t b) {
  if (img->channels != 3) return;
  auto put = [&](int x, int y) {
    if (x < 0 || y < 0 || x >= img->width || y >= img->height) return;
    uint8_t* q = img->row(y) + 3 * x;
    q[0] = r;
    q[1] = g;
    q[2] = b;
  };
  for (int x = x0; x < x0 + w; ++x) {
    put(x, y0);
    put(x, y0 + h - 1);
  }
  for (int y = y0; y < y0 + h; ++y) {
    put(x0, y);
    put(x0 + w - 1, y);
  }
}

Image ColorizeDisparity(const FloatImage& disparity, float max_disparity) {
  Image img;
  img.width = disparity.width;
  img.height = disparity.height;
  img.channels = 3;
  img.pixels.assign(static_cast<size_t>(img.width) * img.height * 3, 0);
  float maxd = max_disparity;
  if (maxd <= 0.0f) {
    for (float d : disparity.data) {
      if (std::isfinite(d)) maxd = std::max(maxd, d);
    }
  }
  if (maxd <= 0.0f) maxd = 1.0f;
  for (size_t i = 0; i < disparity.data.size(); ++i) {
    const float d = disparity.data[i];
    if (!std::isfinite(d) || d < 0.0f) continue;
    // Piecewise-linear "jet": blue (far) -> cyan -> yellow -> red (near).
    const float t = std::clamp(d / maxd, 0.0f, 1.0f);
    const float r = std::clamp(1.5f - std::fabs(4.0f * t - 3.0f), 0.0f, 1.0f);
    const float g = std::clamp(1.5f - std::fabs(4.0f * t - 2.0f), 0.0f, 1.0f);
    const float b = std::clamp(1.5f - std::fabs(4.0f * t - 1.0f), 0.0f, 1.0f);
    img.pixels[3 * i] = static_cast<uint8_t>(std::lround(r * 255.0f));
    img.pixels[3 * i + 1] = static_cast<uint8_t>(std::lround(g * 255.0f));
    img.pixels[3 * i + 2] = static_cast<uint8_t>(std::lround(b * 255.0f));
  }
  return img;
}

}  // namespace hpe::io
