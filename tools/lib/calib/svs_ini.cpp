#include "tools/lib/calib/svs_ini.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "tools/common/cli.h"

namespace hpe::calib {
namespace {

// Internal: the first problem found, with its line (0: no line).
struct ParseError : std::runtime_error {
  explicit ParseError(const std::string& m) : std::runtime_error(m) {}
};

[[noreturn]] void Fail(int line, const std::string& msg) {
  if (line > 0) throw ParseError("line " + std::to_string(line) + ": " + msg);
  throw ParseError(msg);
}

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

std::string Trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && IsSpace(s[a])) ++a;
  while (b > a && IsSpace(s[b - 1])) --b;
  return s.substr(a, b - a);
}

std::string Lower(std::string s) {
  for (char& c : s) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return s;
}

std::vector<std::string> SplitWs(const std::string& s) {
  std::vector<std::string> out;
  size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && IsSpace(s[i])) ++i;
    const size_t start = i;
    while (i < s.size() && !IsSpace(s[i])) ++i;
    if (i > start) out.push_back(s.substr(start, i - start));
  }
  return out;
}

// Printable excerpt of user text for messages.
std::string Quote(const std::string& s) {
  std::string o;
  for (char c : s.substr(0, 40)) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7f) {
      o += c;
    } else {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02x", u);
      o += b;
    }
  }
  if (s.size() > 40) o += "...";
  return "'" + o + "'";
}

bool ToNumber(const std::string& tok, double* v) {
  const char* b = tok.data();
  const char* e = tok.data() + tok.size();
  if (b != e && *b == '+') ++b;
  if (b == e) return false;
  const auto r = std::from_chars(b, e, *v, std::chars_format::general);
  return r.ec == std::errc() && r.ptr == e && std::isfinite(*v);
}

struct Entry {
  int line = 0;
  std::string key;    // as written
  std::string value;  // trimmed rest of the line (scalars)
  std::vector<std::vector<double>> rows;  // matrices
  bool matrix = false;
};

struct Section {
  std::string name;  // lower case
  int line = 0;
  std::vector<Entry> entries;
  std::map<std::string, int> key_lines;  // lower-case key -> line, for duplicates
};

const char* const kKnownSections[] = {"image", "stereo", "external", "left camera", "right camera", "global"};

bool IsCamera(const std::string& n) { return n == "left camera" || n == "right camera"; }

void ParseHeader(const std::string& line0, std::string* version) {
  const std::string kPrefix = "# SVS Engine v";
  if (line0.compare(0, kPrefix.size(), kPrefix) != 0) {
    Fail(1, "not an SVS calibration file: the first line must start with '" + kPrefix + " X.Y', not " +
                Quote(line0));
  }
  const std::vector<std::string> toks = SplitWs(line0.substr(kPrefix.size()));
  int major = 0, minor = 0;
  char tail = 0;
  if (toks.empty() || std::sscanf(toks[0].c_str(), "%d.%d%c", &major, &minor, &tail) != 2 || major < 0 ||
      minor < 0) {
    Fail(1, "SVS version after 'v' must be X.Y, not " + Quote(toks.empty() ? "" : toks[0]));
  }
  if (major < 2 || (major == 2 && minor < 1)) {
    Fail(1, "SVS version " + toks[0] + " is older than 2.1 and not supported");
  }
  *version = toks[0];
}

std::vector<Section> Tokenize(const std::string& text, std::string* version) {
  if (text.size() > kSvsMaxFileBytes) {
    Fail(0, "file of " + std::to_string(text.size()) + " bytes: an SVS calibration file has at most " +
                std::to_string(kSvsMaxFileBytes) + " (cameras keep 4 KB)");
  }
  std::vector<std::string> lines;
  {
    size_t start = 0;
    while (start <= text.size()) {
      size_t nl = text.find('\n', start);
      if (nl == std::string::npos) nl = text.size();
      std::string l = text.substr(start, nl - start);
      if (!l.empty() && l.back() == '\r') l.pop_back();
      lines.push_back(std::move(l));
      start = nl + 1;
    }
  }
  // A final line end does not start another (empty) line.
  if (lines.size() > 1 && lines.back().empty() && !text.empty() && text.back() == '\n') lines.pop_back();
  if (text.empty()) Fail(0, "empty file: an SVS calibration file starts with '# SVS Engine v X.Y'");
  ParseHeader(lines[0], version);

  std::vector<Section> sections;
  for (size_t i = 1; i < lines.size(); ++i) {
    const int ln = static_cast<int>(i) + 1;
    const std::string& raw = lines[i];
    const std::string t = Trim(raw);
    if (t.empty() || raw[0] == '#' || raw[0] == ' ' || raw[0] == '\t') continue;
    if (raw[0] == '[') {
      if (t.back() != ']') Fail(ln, "section header " + Quote(t) + " has no closing ']'");
      const std::string name = Lower(Trim(t.substr(1, t.size() - 2)));
      if (name.empty()) Fail(ln, "empty section name '[]'");
      for (const Section& s : sections) {
        if (s.name == name) {
          Fail(ln, "duplicate section [" + name + "] (first at line " + std::to_string(s.line) + ")");
        }
      }
      sections.push_back(Section{name, ln, {}, {}});
      continue;
    }
    size_t k = 0;
    while (k < raw.size() && !IsSpace(raw[k])) ++k;
    Entry e;
    e.line = ln;
    e.key = raw.substr(0, k);
    e.value = Trim(raw.substr(k));
    if (sections.empty()) Fail(ln, "entry " + Quote(e.key) + " before any [section]");
    Section& sec = sections.back();
    const std::string lkey = Lower(e.key);
    const auto [where, fresh] = sec.key_lines.emplace(lkey, ln);
    if (!fresh) {
      Fail(ln, "[" + sec.name + "] " + e.key + " given twice (first at line " + std::to_string(where->second) + ")");
    }
    if (IsCamera(sec.name) && (lkey == "proj" || lkey == "rect")) {
      const size_t cols = lkey == "proj" ? 4 : 3;
      if (!e.value.empty()) {
        Fail(ln, "[" + sec.name + "] " + e.key + " takes no value on its line: its 3 rows follow on the next lines");
      }
      e.matrix = true;
      for (size_t r = 0; r < 3; ++r) {
        const size_t li = i + 1 + r;
        const int rln = static_cast<int>(li) + 1;
        if (li >= lines.size()) {
          Fail(ln, "[" + sec.name + "] " + e.key + ": row " + std::to_string(r + 1) + " of 3 missing (end of file)");
        }
        const std::vector<std::string> toks = SplitWs(lines[li]);
        if (toks.empty()) {
          Fail(rln, "[" + sec.name + "] " + e.key + ": row " + std::to_string(r + 1) + " of 3 missing (blank line)");
        }
        std::vector<double> row;
        for (const std::string& tok : toks) {
          double v = 0;
          if (!ToNumber(tok, &v)) {
            Fail(rln, "[" + sec.name + "] " + e.key + " row " + std::to_string(r + 1) + ": " + Quote(tok) +
                          " is not a finite number" +
                          (r > 0 || row.empty() ? " (a matrix has 3 rows of numbers)" : ""));
          }
          row.push_back(v);
        }
        if (row.size() != cols) {
          Fail(rln, "[" + sec.name + "] " + e.key + " row " + std::to_string(r + 1) + " has " +
                        std::to_string(row.size()) + " numbers, expected " + std::to_string(cols) + " (" +
                        e.key + " is 3x" + std::to_string(cols) + ")");
        }
        e.rows.push_back(std::move(row));
      }
      i += 3;
    } else if (e.value.empty()) {
      Fail(ln, "[" + sec.name + "] " + Quote(e.key) + " has no value (expected 'key value')");
    }
    sec.entries.push_back(std::move(e));
  }
  return sections;
}

double Number(const Section& s, const Entry& e) {
  const std::vector<std::string> toks = SplitWs(e.value);
  double v = 0;
  if (toks.size() != 1) {
    Fail(e.line, "[" + s.name + "] " + e.key + " expects one number, got " + Quote(e.value));
  }
  if (!ToNumber(toks[0], &v)) {
    Fail(e.line, "[" + s.name + "] " + e.key + ": " + Quote(e.value) + " is not a finite number");
  }
  return v;
}

int IntegerIn(const Section& s, const Entry& e, double v, int lo, int hi) {
  if (v != std::floor(v) || v < lo || v > hi) {
    Fail(e.line, "[" + s.name + "] " + e.key + " must be an integer in " + std::to_string(lo) + ".." +
                     std::to_string(hi) + ", not " + e.value);
  }
  return static_cast<int>(v);
}

using Setter = std::function<void(const Section&, const Entry&)>;
struct Known {
  const char* key;
  Setter set;
};

Setter To(double* d) {
  return [d](const Section& s, const Entry& e) { *d = Number(s, e); };
}

// Applies the entries of one section; returns the lower-case keys seen.
std::map<std::string, int> Apply(const Section& s, const std::vector<Known>& known,
                                 std::map<std::string, double>* rest, const std::vector<std::string>& rest_keys,
                                 SvsIni* out, std::vector<std::string>* warnings) {
  std::map<std::string, int> seen;
  for (const Entry& e : s.entries) {
    const std::string lk = Lower(e.key);
    seen[lk] = e.line;
    bool done = false;
    for (const Known& k : known) {
      if (lk == k.key) {
        k.set(s, e);
        done = true;
        break;
      }
    }
    if (done) continue;
    bool listed = false;
    for (const std::string& rk : rest_keys) listed = listed || rk == lk;
    if (listed && rest != nullptr) {
      (*rest)[lk] = Number(s, e);
      continue;
    }
    if (e.matrix) Fail(e.line, "[" + s.name + "] " + e.key + ": unexpected matrix");
    out->unknown[s.name + "/" + e.key] = e.value;
    if (warnings) {
      warnings->push_back("line " + std::to_string(e.line) + ": [" + s.name + "] unknown key " + Quote(e.key) +
                          " ignored");
    }
  }
  return seen;
}

void ReadCamera(const Section& s, SvsCamera* c, bool rectified, SvsIni* out, std::vector<std::string>* warnings) {
  bool has_proj = false, has_rect = false;
  const std::vector<Known> known = {
      {"pwidth", To(&c->pwidth)}, {"pheight", To(&c->pheight)}, {"dpx", To(&c->dpx)},
      {"dpy", To(&c->dpy)},       {"sx", To(&c->sx)},           {"cx", To(&c->Cx)},
      {"cy", To(&c->Cy)},         {"f", To(&c->f)},             {"fy", To(&c->fy)},
      {"alpha", To(&c->alpha)},   {"kappa1", To(&c->kappa1)},   {"kappa2", To(&c->kappa2)},
      {"kappa3", To(&c->kappa3)}, {"tau1", To(&c->tau1)},       {"tau2", To(&c->tau2)},
      {"proj",
       [&](const Section&, const Entry& e) {
         for (int r = 0; r < 3; ++r)
           for (int k = 0; k < 4; ++k) c->proj[r][k] = e.rows[r][k];
         has_proj = true;
       }},
      {"rect",
       [&](const Section&, const Entry& e) {
         for (int r = 0; r < 3; ++r)
           for (int k = 0; k < 3; ++k) c->rect[r][k] = e.rows[r][k];
         has_rect = true;
       }},
  };
  const std::map<std::string, int> seen = Apply(s, known, nullptr, {}, out, warnings);
  const std::string where = "[" + s.name + "] (line " + std::to_string(s.line) + ")";
  const std::pair<const char*, const char*> required[] = {{"f", "f"}, {"cx", "Cx"}, {"cy", "Cy"}};
  for (const auto& [key, name] : required) {
    if (!seen.count(key)) Fail(0, where + ": missing required field '" + name + "'");
  }
  if (!has_proj) Fail(0, where + ": missing required matrix 'proj' (3x4)");
  if (!has_rect) {
    if (!rectified) Fail(0, where + ": missing required matrix 'rect' (3x3; only rectified 1 files may omit it)");
    c->rect = Mat33{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  }
  auto line_of = [&](const char* k) { return seen.count(k) ? seen.at(k) : s.line; };
  if (!(c->f > 0)) {
    Fail(line_of("f"), "[" + s.name + "] f (focal length, pixels) must be positive, not " + std::to_string(c->f));
  }
  if (!(c->fy == -1 || c->fy > 0)) {
    Fail(line_of("fy"), "[" + s.name + "] fy must be positive or -1 (use f), not " + std::to_string(c->fy));
  }
  for (const char* k : {"pwidth", "pheight"}) {
    const double v = std::string(k) == "pwidth" ? c->pwidth : c->pheight;
    if (seen.count(k) && (v != std::floor(v) || v < 1 || v > kSvsMaxImageSide)) {
      Fail(seen.at(k), "[" + s.name + "] " + k + " must be an integer in 1.." + std::to_string(kSvsMaxImageSide));
    }
  }
  // rect must be a rotation (orthonormal, determinant +1) to 1e-3.
  if (has_rect) {
    double worst = 0;
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) {
        double dot = 0;
        for (int k = 0; k < 3; ++k) dot += c->rect[a][k] * c->rect[b][k];
        worst = std::max(worst, std::fabs(dot - (a == b ? 1.0 : 0.0)));
      }
    }
    const Mat33& R = c->rect;
    const double det = R[0][0] * (R[1][1] * R[2][2] - R[1][2] * R[2][1]) -
                       R[0][1] * (R[1][0] * R[2][2] - R[1][2] * R[2][0]) +
                       R[0][2] * (R[1][0] * R[2][1] - R[1][1] * R[2][0]);
    if (worst > 1e-3 || det < 0) Fail(line_of("rect"), "[" + s.name + "] rect is not a rotation matrix");
  }
  if (!(c->proj[0][0] > 0) || !(c->proj[1][1] > 0) || c->proj[1][0] != 0 || c->proj[2][0] != 0 ||
      c->proj[2][1] != 0 || !(c->proj[2][2] > 0)) {
    Fail(line_of("proj"), "[" + s.name + "] proj is not a projection [f 0 cx tx; 0 f cy 0; 0 0 1 0]");
  }
}

void Interpret(const std::vector<Section>& sections, SvsIni* out, std::vector<std::string>* warnings) {
  const Section* by_name[6] = {};
  for (const Section& s : sections) {
    bool known = false;
    for (int k = 0; k < 6; ++k) {
      if (s.name == kKnownSections[k]) {
        by_name[k] = &s;
        known = true;
      }
    }
    if (!known && warnings) {
      warnings->push_back("line " + std::to_string(s.line) + ": unknown section [" + s.name + "] skipped");
    }
  }
  for (int k = 0; k < 5; ++k) {
    if (k == 1) continue;  // [stereo] is optional (defaults)
    if (by_name[k] == nullptr) Fail(0, "missing required section [" + std::string(kKnownSections[k]) + "]");
  }

  // [image]
  {
    const Section& s = *by_name[0];
    double w = 0, h = 0, rect = 0;
    out->image["gamma"] = 0.85;
    const std::vector<std::string> rest = {
        "max_linelen", "max_lines", "max_decimation", "max_binning", "max_framediv", "gamma", "color_right",
        "color", "ix", "iy", "vergence", "linelen", "lines", "decimation", "binning", "framediv", "subwindow",
        "have_rect", "autogain", "autoexposure", "autowhite", "autobrightness", "gain", "exposure", "contrast",
        "brightness", "saturation", "red", "blue"};
    const std::vector<Known> known = {
        {"width", [&](const Section& ss, const Entry& e) {
           w = IntegerIn(ss, e, Number(ss, e), 1, kSvsMaxImageSide);
         }},
        {"height", [&](const Section& ss, const Entry& e) {
           h = IntegerIn(ss, e, Number(ss, e), 1, kSvsMaxImageSide);
         }},
        {"rectified", [&](const Section& ss, const Entry& e) { rect = IntegerIn(ss, e, Number(ss, e), 0, 1); }},
    };
    const std::map<std::string, int> seen = Apply(s, known, &out->image, rest, out, warnings);
    for (const char* req : {"width", "height"}) {
      if (!seen.count(req)) {
        Fail(0, "[image] (line " + std::to_string(s.line) + "): missing required field '" + req + "'");
      }
    }
    out->width = static_cast<int>(w);
    out->height = static_cast<int>(h);
    out->rectified = rect != 0;
  }
  // [stereo]
  out->stereo["frame"] = 1.0;
  if (by_name[1] != nullptr) {
    const std::vector<std::string> rest = {"convx", "convy", "corrxsize", "corrysize", "thresh", "unique", "lr",
                                           "specklediff", "specklesize", "ndisp", "dpp", "offx", "offy", "frame"};
    (void)Apply(*by_name[1], {}, &out->stereo, rest, out, warnings);
  }
  // [external]
  {
    const std::vector<Known> known = {{"tx", To(&out->Tx)}, {"ty", To(&out->Ty)}, {"tz", To(&out->Tz)},
                                      {"rx", To(&out->Rx)}, {"ry", To(&out->Ry)}, {"rz", To(&out->Rz)}};
    (void)Apply(*by_name[2], known, nullptr, {}, out, warnings);
  }
  ReadCamera(*by_name[3], &out->left, out->rectified, out, warnings);
  ReadCamera(*by_name[4], &out->right, out->rectified, out, warnings);
  // [global]
  if (by_name[5] != nullptr) {
    out->has_global = true;
    const std::vector<Known> known = {{"gtx", To(&out->GTx)}, {"gty", To(&out->GTy)}, {"gtz", To(&out->GTz)},
                                      {"grx", To(&out->GRx)}, {"gry", To(&out->GRy)}, {"grz", To(&out->GRz)}};
    (void)Apply(*by_name[5], known, nullptr, {}, out, warnings);
  }
}

std::string Num(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace

bool ParseSvsIni(const std::string& text, SvsIni* out, std::string* error, std::vector<std::string>* warnings) {
  try {
    SvsIni ini;
    // The camera's register block is padded with NUL (or 0xff) words: the text ends at the first NUL.
    const size_t nul = text.find('\0');
    const std::vector<Section> sections =
        Tokenize(nul == std::string::npos ? text : text.substr(0, nul), &ini.version);
    Interpret(sections, &ini, warnings);
    *out = std::move(ini);
    return true;
  } catch (const ParseError& e) {
    if (error) *error = e.what();
  } catch (const std::exception& e) {
    if (error) *error = std::string("cannot parse: ") + e.what();
  }
  return false;
}

bool ReadSvsIni(const std::string& path, SvsIni* out, std::string* error, std::vector<std::string>* warnings) {
  std::vector<uint8_t> bytes;
  std::string err;
  if (!cli::ReadFile(path, &bytes, &err)) {
    if (error) *error = err;
    return false;
  }
  if (!ParseSvsIni(std::string(bytes.begin(), bytes.end()), out, &err, warnings)) {
    if (error) *error = path + ": " + err;
    return false;
  }
  return true;
}

std::string WriteSvsIni(const SvsIni& ini) {
  std::ostringstream o;
  o << "# SVS Engine v " << ini.version << " Stereo Camera Parameter File (written by hpe)\n\n";
  o << "[image]\n";
  o << "width " << ini.width << "\nheight " << ini.height << "\nrectified " << (ini.rectified ? 1 : 0) << "\n";
  for (const auto& [k, v] : ini.image) o << k << " " << Num(v) << "\n";
  o << "\n[stereo]\n";
  for (const auto& [k, v] : ini.stereo) o << k << " " << Num(v) << "\n";
  o << "\n[external]\n";
  o << "Tx " << Num(ini.Tx) << "\nTy " << Num(ini.Ty) << "\nTz " << Num(ini.Tz) << "\n";
  o << "Rx " << Num(ini.Rx) << "\nRy " << Num(ini.Ry) << "\nRz " << Num(ini.Rz) << "\n";
  auto camera = [&](const char* name, const SvsCamera& c) {
    o << "\n[" << name << "]\n";
    if (c.pwidth != 0) o << "pwidth " << Num(c.pwidth) << "\n";
    if (c.pheight != 0) o << "pheight " << Num(c.pheight) << "\n";
    o << "dpx " << Num(c.dpx) << "\ndpy " << Num(c.dpy) << "\nsx " << Num(c.sx) << "\n";
    o << "Cx " << Num(c.Cx) << "\nCy " << Num(c.Cy) << "\nf " << Num(c.f) << "\nfy " << Num(c.fy) << "\n";
    o << "alpha " << Num(c.alpha) << "\nkappa1 " << Num(c.kappa1) << "\nkappa2 " << Num(c.kappa2) << "\nkappa3 "
      << Num(c.kappa3) << "\ntau1 " << Num(c.tau1) << "\ntau2 " << Num(c.tau2) << "\n";
    o << "proj\n";
    for (const auto& row : c.proj) o << "  " << Num(row[0]) << " " << Num(row[1]) << " " << Num(row[2]) << " " << Num(row[3]) << "\n";
    o << "rect\n";
    for (const auto& row : c.rect) o << "  " << Num(row[0]) << " " << Num(row[1]) << " " << Num(row[2]) << "\n";
  };
  camera("left camera", ini.left);
  camera("right camera", ini.right);
  if (ini.has_global) {
    o << "\n[global]\n";
    o << "GTx " << Num(ini.GTx) << "\nGTy " << Num(ini.GTy) << "\nGTz " << Num(ini.GTz) << "\n";
    o << "GRx " << Num(ini.GRx) << "\nGRy " << Num(ini.GRy) << "\nGRz " << Num(ini.GRz) << "\n";
  }
  return o.str();
}

}  // namespace hpe::calib
