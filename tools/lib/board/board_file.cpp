#include "tools/lib/board/board_file.h"

#include <set>
#include <sstream>

namespace hpe::tools {
namespace {

std::string Trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return std::string();
  const size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

bool ParseBool(const std::string& v, bool* out) {
  if (v == "0" || v == "1") {
    *out = v == "1";
    return true;
  }
  return false;
}

bool ParseInt(const std::string& v, int lo, int hi, int* out) {
  if (v.empty() || v.size() > 6 || v.find_first_not_of("0123456789") != std::string::npos) return false;
  *out = std::stoi(v);
  return *out >= lo && *out <= hi;
}

bool ParseSize(const std::string& v) {
  const size_t x = v.find('x');
  int w = 0, h = 0;
  return x != std::string::npos && ParseInt(v.substr(0, x), 1, 4096, &w) && ParseInt(v.substr(x + 1), 1, 4096, &h);
}

struct IntKey {
  const char* key;
  const char* what;
  int lo, hi;
  std::optional<int> BoardFile::*field;
};
constexpr IntKey kIntKeys[] = {
    {"looking_line", "a line offset", 0, 4095, &BoardFile::looking_line},
    {"led_line", "a line offset", 0, 4095, &BoardFile::led_line},
    {"grab_timeout_ms", "milliseconds", 10, 60000, &BoardFile::grab_timeout_ms},
    {"near_mm", "a distance in mm", 100, 20000, &BoardFile::near_mm},
    {"far_mm", "a distance in mm", 200, 20000, &BoardFile::far_mm},
    {"min_neighbors", "an integer", 1, 100, &BoardFile::min_neighbors},
    {"status_every", "seconds", 0, 3600, &BoardFile::status_every},
};

struct PathKey {
  const char* key;
  std::optional<std::string> BoardFile::*field;
};
constexpr PathKey kPathKeys[] = {
    {"usb_device", &BoardFile::usb_device}, {"gpio_chip", &BoardFile::gpio_chip}, {"calib", &BoardFile::calib},
    {"model", &BoardFile::model},           {"cascade", &BoardFile::cascade},     {"state_dir", &BoardFile::state_dir},
};

}  // namespace

bool ParseBoardFile(const std::string& text, const std::string& name, BoardFile* out, std::string* error) {
  BoardFile b;
  std::set<std::string> seen;
  std::istringstream in(text);
  std::string raw;
  int n = 0;
  const auto fail = [&](const std::string& why) {
    *error = name + ": line " + std::to_string(n) + ": " + why;
    return false;
  };
  while (std::getline(in, raw)) {
    ++n;
    const size_t hash = raw.find('#');
    const std::string line = Trim(hash == std::string::npos ? raw : raw.substr(0, hash));
    if (line.empty()) continue;
    const size_t eq = line.find('=');
    if (eq == std::string::npos) return fail("expected key = value");
    const std::string key = Trim(line.substr(0, eq)), value = Trim(line.substr(eq + 1));
    if (value.empty()) return fail(key + " has no value");
    if (!seen.insert(key).second) return fail(key + " is given twice");
    bool flag = false, known = false;
    for (const IntKey& k : kIntKeys) {
      if (key != k.key) continue;
      int v = 0;
      if (!ParseInt(value, k.lo, k.hi, &v)) {
        return fail(key + " must be " + k.what + " " + std::to_string(k.lo) + ".." + std::to_string(k.hi) + ", not '" +
                    value + "'");
      }
      b.*k.field = v;
      known = true;
    }
    for (const PathKey& k : kPathKeys) {
      if (key != k.key) continue;
      b.*k.field = value;
      known = true;
    }
    if (known) continue;
    if (key == "source") {
      if (value.rfind("usb", 0) != 0) return fail("source must be usb or usb:VID:PID");
      b.source = value;
    } else if (key == "usb_size") {
      if (!ParseSize(value)) return fail("usb_size must be WxH (1..4096 each), not '" + value + "'");
      b.usb_size = value;
    } else if (key == "usb_swap" || key == "usb_bayer" || key == "active_low") {
      if (!ParseBool(value, &flag)) return fail(key + " must be 0 or 1, not '" + value + "'");
      (key == "usb_swap" ? b.usb_swap : key == "usb_bayer" ? b.usb_bayer : b.active_low) = flag;
    } else {
      return fail("unknown key '" + key + "'");
    }
  }
  *out = b;
  return true;
}

}  // namespace hpe::tools
