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

bool ParseLine(const std::string& v, int* out) {
  if (v.empty() || v.size() > 4 || v.find_first_not_of("0123456789") != std::string::npos) return false;
  *out = std::stoi(v);
  return *out <= 4095;
}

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
    bool flag = false;
    int line_no = 0;
    if (key == "source") {
      if (value.rfind("usb", 0) != 0) return fail("source must be usb or usb:VID:PID");
      b.source = value;
    } else if (key == "usb_device") {
      b.usb_device = value;
    } else if (key == "gpio_chip") {
      b.gpio_chip = value;
    } else if (key == "usb_swap" || key == "usb_bayer" || key == "active_low") {
      if (!ParseBool(value, &flag)) return fail(key + " must be 0 or 1, not '" + value + "'");
      (key == "usb_swap" ? b.usb_swap : key == "usb_bayer" ? b.usb_bayer : b.active_low) = flag;
    } else if (key == "looking_line" || key == "led_line") {
      if (!ParseLine(value, &line_no)) return fail(key + " must be a line offset 0..4095, not '" + value + "'");
      (key == "looking_line" ? b.looking_line : b.led_line) = line_no;
    } else {
      return fail("unknown key '" + key + "'");
    }
  }
  *out = b;
  return true;
}

}  // namespace hpe::tools
