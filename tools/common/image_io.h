// Host image files: PGM/PPM (P5/P6, 8-bit and 16-bit), PFM (Middlebury
// disparity, one channel) and PNG (written with libpng, for pictures people
// look at). Every reader refuses malformed files with a message and never
// reads past the file's bytes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hpe::io {

// 8-bit image, rows packed top to bottom; channels 1 (gray) or 3 (R, G, B).
struct Image {
  int width = 0;
  int height = 0;
  int channels = 1;
  std::vector<uint8_t> pixels;  // width * height * channels bytes

  uint8_t* row(int y) { return pixels.data() + static_cast<size_t>(y) * width * channels; }
  const uint8_t* row(int y) const { return pixels.data() + static_cast<size_t>(y) * width * channels; }
};

// 16-bit gray (PGM with maxval > 255, big-endian on disk, e.g. KITTI ground truth).
struct Image16 {
  int width = 0;
  int height = 0;
  std::vector<uint16_t> pixels;
};

// One float channel, rows top to bottom in memory (PFM stores them bottom to
// top; the reader and writer flip). Invalid disparity is +inf.
struct FloatImage {
  int width = 0;
  int height = 0;
  std::vector<float> data;

  float& at(int x, int y) { return data[static_cast<size_t>(y) * width + x]; }
  float at(int x, int y) const { return data[static_cast<size_t>(y) * width + x]; }
};

// Largest image the readers accept (refuses nonsense sizes before allocating).
inline constexpr int kMaxFileImageSide = 16384;

// P5 or P6 with maxval <= 255. Samples are scaled to 0..255 when maxval is
// below 255 (round(v 255 / maxval)); a sample above maxval is refused. A P6
// read as gray (want_channels = 1) is converted with the integer luma rule
// Y = (77 R + 150 G + 29 B + 128) >> 8; want_channels = 0 keeps the file's
// channels.
bool ReadPnm(const std::string& path, Image* out, std::string* error, int want_channels = 0);
bool DecodePnm(const std::vector<uint8_t>& bytes, Image* out, std::string* error, int want_channels = 0);
// P5 with any maxval: the samples as they are (data such as disparities,
// not scaled); a sample above maxval is refused.
bool ReadPgm16(const std::string& path, Image16* out, std::string* error);
bool DecodePgm16(const std::vector<uint8_t>& bytes, const std::string& path, Image16* out, std::string* error);
// P5 for 1 channel, P6 for 3; written atomically.
bool WritePnm(const std::string& path, const Image& img, std::string* error);
// The file bytes Write* would write (path only names the image in errors):
// for cli::OutputSet, which writes several outputs all or none.
bool EncodePnm(const std::string& path, const Image& img, std::vector<uint8_t>* bytes, std::string* error);

// "Pf" (one channel) or "PF" (three channels: refused); scale sign gives the
// byte order (negative = little-endian).
bool ReadPfm(const std::string& path, FloatImage* out, std::string* error);
bool DecodePfm(const std::vector<uint8_t>& bytes, FloatImage* out, std::string* error);
// Little-endian "Pf", scale -1.
bool WritePfm(const std::string& path, const FloatImage& img, std::string* error);
bool EncodePfm(const std::string& path, const FloatImage& img, std::vector<uint8_t>* bytes, std::string* error);

// Gray or RGB PNG (8-bit) through libpng (Debian's libpng-dev), written
// atomically. A board build without libpng refuses, saying so (PngAvailable()).
bool WritePng(const std::string& path, const Image& img, std::string* error);
bool EncodePng(const std::string& path, const Image& img, std::vector<uint8_t>* bytes, std::string* error);
bool PngAvailable();

// A one-pixel rectangle outline on an RGB image, clipped to it.
void DrawBox(Image* img, int x, int y, int w, int h, uint8_t r, uint8_t g, uint8_t b);

// Disparity (pixels, +inf invalid) to a colour picture: near = warm, far =
// cool, invalid = black. max_disparity <= 0 takes the image's maximum.
Image ColorizeDisparity(const FloatImage& disparity, float max_disparity = 0.0f);

}  // namespace hpe::io
