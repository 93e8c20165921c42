// Fuzz target for the head-scan texture loader (tools/synth/scan.h): JPEG
// through libjpeg (when built with it) and binary PPM.
#include <cstdlib>
#include <string>

#include "tests/fuzz/fuzz_target.h"
#include "tools/synth/scan.h"

#if HPE_SYNTH_JPEG
#include <cstdio>
#include <jpeglib.h>
#endif

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<uint8_t> bytes(data, data + size);
  hpe::synth::ScanTexture t;
  std::string err;
  if (hpe::synth::DecodeTexture(bytes, "fuzz.tex", &t, &err)) {
    if (t.width < 2 || t.height < 2 || t.rgb.size() != static_cast<size_t>(t.width) * t.height * 3) std::abort();
    (void)t.Sample(0.5f, 0.5f);
  } else if (err.find("fuzz.tex") == std::string::npos) {
    std::abort();  // a refusal names the file
  }
  return 0;
}

std::vector<std::vector<uint8_t>> FuzzSeeds() {
  std::vector<std::vector<uint8_t>> seeds;
  const std::string ppm = std::string("P6\n4 3\n255\n") + std::string(36, '\x80');
  seeds.emplace_back(ppm.begin(), ppm.end());
#if HPE_SYNTH_JPEG
  // A 16x8 JPEG made here (libjpeg's encoder), so the decoder starts from a valid file.
  jpeg_compress_struct c;
  jpeg_error_mgr e;
  c.err = jpeg_std_error(&e);
  jpeg_create_compress(&c);
  unsigned char* out = nullptr;
  unsigned long out_size = 0;
  jpeg_mem_dest(&c, &out, &out_size);
  c.image_width = 16;
  c.image_height = 8;
  c.input_components = 3;
  c.in_color_space = JCS_RGB;
  jpeg_set_defaults(&c);
  jpeg_set_quality(&c, 80, TRUE);
  jpeg_start_compress(&c, TRUE);
  unsigned char row[16 * 3];
  for (int y = 0; y < 8; ++y) {
    for (int x = 0; x < 16 * 3; ++x) row[x] = static_cast<unsigned char>(x * 5 + y * 20);
    JSAMPROW r = row;
    jpeg_write_scanlines(&c, &r, 1);
  }
  jpeg_finish_compress(&c);
  jpeg_destroy_compress(&c);
  seeds.emplace_back(out, out + out_size);
  std::free(out);
#endif
  hpe::synth::ScanTexture t;
  std::string err;
  for (const auto& s : seeds)
    if (!hpe::synth::DecodeTexture(s, "seed", &t, &err)) std::abort();
  return seeds;
}
