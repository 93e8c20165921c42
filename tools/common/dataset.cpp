#include "tools/common/dataset.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>

#include "tools/common/cli.h"
#include "tools/common/image_io.h"

namespace hpe::dataset {

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> f;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      f.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur.push_back(c);
    }
  }
  f.push_back(cur);
  return f;
}

namespace {

bool ParseNumber(const std::string& s, double* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  *v = std::strtod(s.c_str(), &end);
  return errno == 0 && end != s.c_str() && *end == '\0' && std::isfinite(*v);
}

bool ParseInt(const std::string& s, int64_t* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  *v = std::strtoll(s.c_str(), &end, 10);
  return errno == 0 && end != s.c_str() && *end == '\0';
}

}  // namespace

bool ParseFramesCsv(const std::string& text, const std::string& dir, std::vector<FrameRecord>* out,
                    std::string* error) {
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line)) {
    *error = "frames.csv is empty";
    return false;
  }
  const std::vector<std::string> header = SplitCsvLine(line);
  std::map<std::string, size_t> col;
  for (size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  for (const char* need : {"frame", "time_us", "left", "right", "colour"}) {
    if (!col.count(need)) {
      *error = std::string("frames.csv: header has no '") + need + "' column";
      return false;
    }
  }
  const std::string prefix = dir.empty() ? "" : dir + "/";
  out->clear();
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> f = SplitCsvLine(line);
    const std::string where = "frames.csv line " + std::to_string(line_no) + ": ";
    if (f.size() != header.size()) {
      *error = where + std::to_string(f.size()) + " fields, the header has " + std::to_string(header.size());
      return false;
    }
    FrameRecord r;
    if (!ParseInt(f[col["frame"]], &r.frame) || !ParseInt(f[col["time_us"]], &r.time_us)) {
      *error = where + "frame and time_us must be integers";
      return false;
    }
    for (const char* name : {"left", "right", "colour"}) {
      const std::string& v = f[col[name]];
      if (v.empty() || v.find("..") != std::string::npos || v[0] == '/') {
        *error = where + "'" + name + "' must be a file name inside the dataset directory";
        return false;
      }
    }
    r.left = prefix + f[col["left"]];
    r.right = prefix + f[col["right"]];
    r.colour = prefix + f[col["colour"]];
    for (const char* name : {"disparity", "mask"}) {
      if (!col.count(name) || f[col[name]].empty()) continue;
      const std::string& v = f[col[name]];
      if (v.find("..") != std::string::npos || v[0] == '/') {
        *error = where + "'" + name + "' must be a file name inside the dataset directory";
        return false;
      }
      (name[0] == 'd' ? r.disparity : r.mask) = prefix + v;
    }
    // Angles in degrees within +-180, positions in mm within +-1 km.
    const auto opt = [&](const char* name, std::optional<double>* dst, double limit) -> bool {
      if (!col.count(name) || f[col[name]].empty()) return true;
      double v = 0;
      if (!ParseNumber(f[col[name]], &v)) {
        *error = where + "'" + name + "' is not a number";
        return false;
      }
      if (!(v >= -limit && v <= limit)) {
        char b[64];
        std::snprintf(b, sizeof b, "%.6g", v);
        *error = where + "'" + name + "' is " + b + ", outside -" + std::to_string(static_cast<int>(limit)) + ".." +
                 std::to_string(static_cast<int>(limit));
        return false;
      }
      *dst = v;
      return true;
    };
    if (!opt("pan", &r.pan, 180) || !opt("tilt", &r.tilt, 180) || !opt("roll", &r.roll, 180) ||
        !opt("x_mm", &r.x_mm, 1e6) || !opt("y_mm", &r.y_mm, 1e6) || !opt("z_mm", &r.z_mm, 1e6)) {
      return false;
    }
    if (col.count("person") && !f[col["person"]].empty() && !ParseInt(f[col["person"]], &r.person)) {
      *error = where + "'person' is not an integer";
      return false;
    }
    if (col.count("lighting")) r.lighting = f[col["lighting"]];
    out->push_back(std::move(r));
  }
  if (out->empty()) {
    *error = "frames.csv has no frames";
    return false;
  }
  return true;
}

bool ReadDataset(const std::string& dir, Dataset* out, std::string* error) {
  std::vector<uint8_t> bytes;
  if (!cli::ReadFile(dir + "/frames.csv", &bytes, error)) return false;
  Dataset d;
  d.dir = dir;
  d.calib_ini = dir + "/calib.ini";
  struct stat st {};
  if (::stat(d.calib_ini.c_str(), &st) != 0) {
    *error = dir + " has no calib.ini";
    return false;
  }
  std::string e;
  if (!ParseFramesCsv(std::string(bytes.begin(), bytes.end()), dir, &d.frames, &e)) {
    *error = dir + "/" + e;
    return false;
  }
  *out = std::move(d);
  return true;
}

bool OnTrueHead(const FrameRecord& frame, int width, int height, int x, int y, bool* on_head, std::string* error) {
  if (frame.mask.empty()) {
    *error = "frame " + std::to_string(frame.frame) + " has no ground-truth mask";
    return false;
  }
  io::Image mask;
  if (!io::ReadPnm(frame.mask, &mask, error, 1)) return false;
  if (mask.width != width || mask.height != height) {
    *error = frame.mask + ": the mask is not " + std::to_string(width) + "x" + std::to_string(height);
    return false;
  }
  int x0 = width, y0 = height, x1 = -1, y1 = -1;
  for (int my = 0; my < height; ++my) {
    const uint8_t* row = mask.row(my);
    for (int mx = 0; mx < width; ++mx) {
      if (row[mx] < 128) continue;
      x0 = mx < x0 ? mx : x0;
      x1 = mx > x1 ? mx : x1;
      y0 = my < y0 ? my : y0;
      y1 = my;
    }
  }
  *on_head = x1 >= 0 && x >= x0 && x <= x1 && y >= y0 && y <= y1;
  return true;
}

}  // namespace hpe::dataset
