#include "tools/common/cli.h"

#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace hpe::cli {

Args::Args(std::string command, std::string synopsis, std::string description)
    : command_(std::move(command)), synopsis_(std::move(synopsis)), description_(std::move(description)) {
  opts_.push_back(Opt{"--help", "", "show this help and exit", Opt::kFlag});
}

void Args::Flag(const std::string& name, const std::string& help, bool* out) {
  Opt o{name, "", help, Opt::kFlag};
  o.flag = out;
  opts_.push_back(o);
}
void Args::Option(const std::string& name, const std::string& metavar, const std::string& help,
                  std::string* out) {
  Opt o{name, metavar, help, Opt::kString};
  o.str = out;
  opts_.push_back(o);
}
void Args::Option(const std::string& name, const std::string& metavar, const std::string& help,
                  int64_t* out, int64_t min, int64_t max) {
  Opt o{name, metavar, help, Opt::kInt};
  o.i = out;
  o.imin = min;
  o.imax = max;
  opts_.push_back(o);
}
void Args::Option(const std::string& name, const std::string& metavar, const std::string& help,
                  double* out, double min, double max) {
  Opt o{name, metavar, help, Opt::kReal};
  o.d = out;
  o.dmin = min;
  o.dmax = max;
  opts_.push_back(o);
}
void Args::Alias(const std::string& alias, const std::string& name) { aliases_.emplace_back(alias, name); }
void Args::Positional(const std::string& name, const std::string& help, std::string* out, bool required) {
  pos_.push_back(Pos{name, help, out, required});
}
void Args::Rest(std::vector<std::string>* out) { rest_ = out; }
void Args::Epilog(const std::string& text) { epilog_ = text; }

Args::Opt* Args::Find(const std::string& name) {
  std::string n = name;
  for (const auto& [a, target] : aliases_) {
    if (a == name) n = target;
  }
  for (auto& o : opts_) {
    if (o.name == n) return &o;
  }
  return nullptr;
}

std::string Args::Help() const {
  std::ostringstream s;
  s << "usage: " << command_ << " " << synopsis_ << "\n\n" << description_ << "\n";
  if (!pos_.empty()) {
    s << "\narguments:\n";
    for (const auto& p : pos_) {
      s << "  " << p.name << std::string(p.name.size() < 22 ? 22 - p.name.size() : 1, ' ') << p.help
        << (p.required ? "" : " (optional)") << "\n";
    }
  }
  s << "\noptions:\n";
  for (const auto& o : opts_) {
    std::string lhs = o.name;
    for (const auto& [a, target] : aliases_) {
      if (target == o.name) lhs = a + ", " + lhs;
    }
    if (!o.metavar.empty()) lhs += " " + o.metavar;
    s << "  " << lhs << std::string(lhs.size() < 22 ? 22 - lhs.size() : 1, ' ') << o.help;
    if (o.kind == Opt::kInt && o.i) s << " [" << o.imin << ".." << o.imax << ", default " << *o.i << "]";
    if (o.kind == Opt::kReal && o.d) s << " [" << o.dmin << ".." << o.dmax << ", default " << *o.d << "]";
    if (o.kind == Opt::kString && o.str && !o.str->empty()) s << " [default " << *o.str << "]";
    s << "\n";
  }
  if (!epilog_.empty()) s << "\n" << epilog_ << "\n";
  return s.str();
}

int Args::UsageError(const std::string& message) const {
  std::fprintf(stderr, "%s: %s\n(see '%s --help')\n", command_.c_str(), message.c_str(), command_.c_str());
  return kExitUsage;
}

std::optional<int> Args::Parse(int argc, char** argv) {
  size_t next_pos = 0;
  bool only_positional = false;
  for (int k = 1; k < argc; ++k) {
    std::string a = argv[k];
    if (!only_positional && a == "--") {
      only_positional = true;
      continue;
    }
    if (!only_positional && a.size() > 1 && a[0] == '-' && !(a.size() > 1 && std::isdigit(static_cast<unsigned char>(a[1])))) {
      std::string name = a, value;
      bool has_value = false;
      const size_t eq = a.find('=');
      if (a.rfind("--", 0) == 0 && eq != std::string::npos) {
        name = a.substr(0, eq);
        value = a.substr(eq + 1);
        has_value = true;
      }
      Opt* o = Find(name);
      if (o == nullptr) return UsageError("unknown option '" + name + "'");
      if (o->name == "--help") {
        std::fputs(Help().c_str(), stdout);
        return kExitOk;
      }
      if (o->kind == Opt::kFlag) {
        if (has_value) return UsageError("option '" + name + "' takes no value");
        *o->flag = true;
        continue;
      }
      if (!has_value) {
        if (k + 1 >= argc) return UsageError("option '" + name + "' needs a value " + o->metavar);
        value = argv[++k];
      }
      if (o->kind == Opt::kString) {
        *o->str = value;
      } else if (o->kind == Opt::kInt) {
        char* end = nullptr;
        errno = 0;
        const long long v = std::strtoll(value.c_str(), &end, 10);
        if (errno != 0 || end == value.c_str() || *end != '\0') {
          return UsageError("option '" + name + "' needs an integer, not '" + value + "'");
        }
        if (v < o->imin || v > o->imax) {
          return UsageError("option '" + name + "' must be in " + std::to_string(o->imin) + ".." +
                            std::to_string(o->imax) + ", not " + value);
        }
        *o->i = v;
      } else {
        char* end = nullptr;
        const double v = std::strtod(value.c_str(), &end);
        if (end == value.c_str() || *end != '\0') {
          return UsageError("option '" + name + "' needs a number, not '" + value + "'");
        }
        if (!(v >= o->dmin && v <= o->dmax)) {
          std::ostringstream r;
          r << "option '" << name << "' must be in " << o->dmin << ".." << o->dmax << ", not " << value;
          return UsageError(r.str());
        }
        *o->d = v;
      }
      o->seen = true;
      continue;
    }
    if (next_pos < pos_.size()) {
      *pos_[next_pos++].out = a;
    } else if (rest_ != nullptr) {
      rest_->push_back(a);
    } else {
      return UsageError("unexpected argument '" + a + "'");
    }
  }
  for (size_t i = next_pos; i < pos_.size(); ++i) {
    if (pos_[i].required) return UsageError("missing argument " + pos_[i].name);
  }
  return std::nullopt;
}

bool ParseSize(const std::string& s, int* w, int* h) {
  const size_t x = s.find('x');
  if (x == std::string::npos || x == 0 || x + 1 >= s.size()) return false;
  char* e1 = nullptr;
  char* e2 = nullptr;
  const std::string a = s.substr(0, x), b = s.substr(x + 1);
  const long ww = std::strtol(a.c_str(), &e1, 10);
  const long hh = std::strtol(b.c_str(), &e2, 10);
  if (*e1 != '\0' || *e2 != '\0' || ww <= 0 || hh <= 0 || ww > 100000 || hh > 100000) return false;
  *w = static_cast<int>(ww);
  *h = static_cast<int>(hh);
  return true;
}

bool ParseIntList(const std::string& s, std::vector<int64_t>* out) {
  out->clear();
  size_t start = 0;
  while (start <= s.size()) {
    const size_t comma = s.find(',', start);
    const std::string part = s.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(part.c_str(), &end, 10);
    if (part.empty() || errno != 0 || *end != '\0') return false;
    out->push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return !out->empty();
}

int64_t MonotonicMicros() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::string ExecutableDir() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return ".";
  const std::string p(buf, static_cast<size_t>(n));
  const size_t slash = p.rfind('/');
  return slash == std::string::npos ? "." : p.substr(0, slash);
}

Progress::Progress(std::string label, int64_t total)
    : label_(std::move(label)), total_(total > 0 ? total : 1), start_us_(MonotonicMicros()),
      tty_(isatty(STDERR_FILENO) == 1) {}

Progress::~Progress() { Finish(); }

void Progress::Update(int64_t done) {
  if (!tty_ || finished_) return;
  const int64_t now = MonotonicMicros();
  if (done < total_ && now - last_draw_us_ < 100'000) return;
  last_draw_us_ = now;
  if (done > total_) done = total_;
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(done * kWidth / total_);
  const double secs = static_cast<double>(now - start_us_) / 1e6;
  const double eta = done > 0 ? secs * static_cast<double>(total_ - done) / static_cast<double>(done) : 0.0;
  std::fprintf(stderr, "\r%s [%.*s%*s] %lld/%lld %5.1fs eta %5.1fs", label_.c_str(), filled,
               "==============================", kWidth - filled, "", static_cast<long long>(done),
               static_cast<long long>(total_), secs, eta);
  std::fflush(stderr);
}

void Progress::Finish() {
  if (!tty_ || finished_) return;
  Update(total_);
  finished_ = true;
  std::fputc('\n', stderr);
}

bool ReadFile(const std::string& path, std::vector<uint8_t>* out, std::string* error) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    if (error) *error = "cannot open '" + path + "': " + std::strerror(errno);
    return false;
  }
  f.seekg(0, std::ios::end);
  const std::streamoff n = f.tellg();
  if (n < 0) {
    if (error) *error = "cannot read '" + path + "'";
    return false;
  }
  f.seekg(0);
  out->resize(static_cast<size_t>(n));
  if (n > 0 && !f.read(reinterpret_cast<char*>(out->data()), n)) {
    if (error) *error = "cannot read '" + path + "'";
    return false;
  }
  return true;
}

bool WriteFileAtomic(const std::string& path, const void* data, size_t size, std::string* error) {
  const std::string tmp = path + ".tmp";
  FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) {
    if (error) *error = "cannot write '" + path + "': " + std::strerror(errno);
    return false;
  }
  const bool ok = (size == 0 || std::fwrite(data, 1, size, f) == size);
  const bool closed = std::fclose(f) == 0;
  if (!ok || !closed || std::rename(tmp.c_str(), path.c_str()) != 0) {
    if (error) *error = "cannot write '" + path + "': " + std::strerror(errno);
    std::remove(tmp.c_str());
    return false;
  }
  return true;
}

}  // namespace hpe::cli
