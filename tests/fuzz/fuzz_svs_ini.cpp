// Fuzz target for the SVS .ini parser (tools/lib/calib/svs_ini.h): any bytes are
// refused with a message or parsed; a parsed file written back parses to the
// same values; small parsed files go on through the host map generation.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "tests/fuzz/fuzz_target.h"
#include "tools/lib/calib/remap.h"
#include "tools/lib/calib/svs_ini.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  hpe::calib::SvsIni ini;
  std::string error;
  std::vector<std::string> warnings;
  if (!hpe::calib::ParseSvsIni(text, &ini, &error, &warnings)) {
    if (error.empty()) std::abort();  // every refusal says why
    return 0;
  }
  ini.unknown.clear();  // not written back
  hpe::calib::SvsIni again;
  if (!hpe::calib::ParseSvsIni(hpe::calib::WriteSvsIni(ini), &again, &error)) std::abort();
  if (!(again == ini)) std::abort();
  if (static_cast<int64_t>(ini.width) * ini.height <= 4096) {
    hpe::calib::CalibrationPayload p;
    if (hpe::calib::BuildCalibration(ini, false, 640, 480, &p, &error)) {
      (void)hpe::calib::EncodeCalibrationPayload(p);
    }
  }
  return 0;
}

std::vector<std::vector<uint8_t>> FuzzSeeds() {
  std::vector<std::string> texts;
  hpe::calib::SvsIni ini = hpe::calib::ExampleSvsIni();
  texts.push_back(hpe::calib::WriteSvsIni(ini));
  ini.rectified = true;
  texts.push_back(hpe::calib::WriteSvsIni(ini));
  ini = hpe::calib::ExampleSvsIni();
  hpe::calib::ScaleSvsIni(&ini, 32, 24);  // small enough for the map generation above
  texts.push_back(hpe::calib::WriteSvsIni(ini));
  std::string crlf;
  for (char c : texts[0]) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  texts.push_back(crlf);
  texts.push_back("# SVS Engine v 2.1\n[image]\nwidth 8\nheight 8\n[external]\nTx -10\n");
  std::vector<std::vector<uint8_t>> seeds;
  for (const std::string& t : texts) seeds.emplace_back(t.begin(), t.end());
  return seeds;
}
