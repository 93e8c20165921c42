#include "tools/common/cli.h"

#include "hal/clock/clock.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <type_traits>
#include <sstream>

namespace hpe::cli {

// One declared option. `bind` adds it to the CLI11 app of a Parse() call;
// `commit` (choices, lists, sizes) stores the parsed text into the caller's
// variable after a successful parse; `range` is the help's "[...]" text.
struct Args::Opt {
  std::string name, metavar, help;
  std::function<CLI::Option*(CLI::App&, const std::string& names)> bind;
  std::function<void()> commit;
  std::function<std::string()> range;
  std::string text;  // the value as given (choices, lists, sizes)
  bool repeated = false;
  bool seen = false;
};

namespace {

template <class T>
std::string ToText(T v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// The whole string as an integer of T's range, or nullopt.
template <class T>
std::optional<T> ParseInteger(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  if constexpr (std::is_signed_v<T>) {
    const long long v = std::strtoll(text.c_str(), &end, 10);
    if (errno != 0 || *end != '\0' || v < std::numeric_limits<T>::min() || v > std::numeric_limits<T>::max()) {
      return std::nullopt;
    }
    return static_cast<T>(v);
  } else {
    if (text[0] == '-') return std::nullopt;
    const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
    if (errno != 0 || *end != '\0' || v > std::numeric_limits<T>::max()) return std::nullopt;
    return static_cast<T>(v);
  }
}

template <class T>
std::string RangeText(T min, T max) {
  return ToText(min) + ".." + ToText(max);
}

// A CLI11 check: "" when `text` is an integer in [min, max], else the reason.
template <class T>
CLI::Validator IntegerIn(T min, T max) {
  return CLI::Validator(
      [min, max](std::string& text) -> std::string {
        const std::optional<T> v = ParseInteger<T>(text);
        if (!v) return "needs an integer, not '" + text + "'";
        if (*v < min || *v > max) return "must be in " + RangeText(min, max) + ", not " + text;
        return std::string();
      },
      "");
}

CLI::Validator RealIn(double min, double max) {
  return CLI::Validator(
      [min, max](std::string& text) -> std::string {
        char* end = nullptr;
        errno = 0;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || errno == ERANGE || *end != '\0' || !std::isfinite(v)) {
          return "needs a number, not '" + text + "'";
        }
        if (!(v >= min && v <= max)) return "must be in " + RangeText(min, max) + ", not " + text;
        return std::string();
      },
      "");
}

std::vector<std::string> SplitOn(const std::string& s, char sep) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const size_t at = s.find(sep, start);
    parts.push_back(s.substr(start, at == std::string::npos ? std::string::npos : at - start));
    if (at == std::string::npos) return parts;
    start = at + 1;
  }
}

}  // namespace

Args::Args(std::string command, std::string synopsis, std::string description)
    : command_(std::move(command)), synopsis_(std::move(synopsis)), description_(std::move(description)) {}

Args::~Args() = default;

Args::Opt& Args::Add(const std::string& name, const std::string& metavar, const std::string& help) {
  opts_.push_back(std::make_unique<Opt>());
  Opt& o = *opts_.back();
  o.name = name;
  o.metavar = metavar;
  o.help = help;
  return o;
}

void Args::Flag(const std::string& name, const std::string& help, bool* out) {
  Add(name, "", help).bind = [out](CLI::App& app, const std::string& names) { return app.add_flag(names, *out); };
}

void Args::Option(const std::string& name, const std::string& metavar, const std::string& help,
                  std::string* out) {
  Opt& o = Add(name, metavar, help);
  o.bind = [out](CLI::App& app, const std::string& names) { return app.add_option(names, *out); };
  o.range = [out]() { return out->empty() ? std::string() : "default " + *out; };
}

namespace {

template <class T>
void BindInteger(std::function<CLI::Option*(CLI::App&, const std::string&)>* bind,
                 std::function<std::string()>* range, T* out, T min, T max) {
  *bind = [out, min, max](CLI::App& app, const std::string& names) {
    return app.add_option(names, *out)->check(IntegerIn<T>(min, max));
  };
  *range = [out, min, max]() { return RangeText(min, max) + ", default " + ToText(*out); };
}

}  // namespace

void Args::Option(const std::string& name, const std::string& metavar, const std::string& help,
                  int64_t* out, int64_t min, int64_t max) {
  Opt& o = Add(name, metavar, help);
  BindInteger(&o.bind, &o.range, out, min, max);
}
void Args::Option(const std::string& name, const std::string& metavar, const std::string& help,
                  int32_t* out, int32_t min, int32_t max) {
  Opt& o = Add(name, metavar, help);
  BindInteger(&o.bind, &o.range, out, min, max);
}
void Args::Option(const std::string& name, const std::string& metavar, const std::string& help,
                  uint32_t* out, uint32_t min, uint32_t max) {
  Opt& o = Add(name, metavar, help);
  BindInteger(&o.bind, &o.range, out, min, max);
}
void Args::Option(const std::string& name, const std::string& metavar, const std::string& help,
                  uint64_t* out, uint64_t min, uint64_t max) {
  Opt& o = Add(name, metavar, help);
  BindInteger(&o.bind, &o.range, out, min, max);
}
void Args::Option(const std::string& name, const std::string& metavar, const std::string& help,
                  double* out, double min, double max) {
  Opt& o = Add(name, metavar, help);
  o.bind = [out, min, max](CLI::App& app, const std::string& names) {
    return app.add_option(names, *out)->check(RealIn(min, max));
  };
  o.range = [out, min, max]() { return RangeText(min, max) + ", default " + ToText(*out); };
}

void Args::ChoiceIndex(const std::string& name, const std::string& help, std::vector<std::string> words,
                       std::function<void(size_t)> set, std::function<std::string()> current) {
  std::string metavar;
  for (const std::string& w : words) metavar += (metavar.empty() ? "" : "|") + w;
  Opt& o = Add(name, metavar, help);
  Opt* self = &o;
  o.bind = [self, words, metavar](CLI::App& app, const std::string& names) {
    return app.add_option(names, self->text)
        ->check(CLI::Validator(
            [words, metavar](std::string& text) -> std::string {
              for (const std::string& w : words) {
                if (w == text) return std::string();
              }
              return "must be one of " + metavar + ", not '" + text + "'";
            },
            ""));
  };
  o.commit = [self, words, set]() {
    for (size_t i = 0; i < words.size(); ++i) {
      if (words[i] == self->text) set(i);
    }
  };
  o.range = [current]() {
    const std::string c = current();
    return c.empty() ? std::string() : "default " + c;
  };
}

void Args::Choice(const std::string& name, const std::string& help, std::string* out,
                  const std::vector<std::string>& choices) {
  ChoiceIndex(
      name, help, choices, [out, choices](size_t i) { *out = choices[i]; }, [out]() { return *out; });
}

void Args::Repeated(const std::string& name, const std::string& metavar, const std::string& help,
                    std::vector<std::string>* out) {
  Opt& o = Add(name, metavar, help);
  o.repeated = true;
  o.bind = [out](CLI::App& app, const std::string& names) {
    return app.add_option(names, *out)->expected(1)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  };
  o.range = []() { return std::string("repeatable"); };
}

void Args::List(const std::string& name, const std::string& metavar, const std::string& help,
                std::vector<int32_t>* out, size_t count, int32_t min, int32_t max) {
  Opt& o = Add(name, metavar, help);
  Opt* self = &o;
  o.bind = [self, count, min, max](CLI::App& app, const std::string& names) {
    return app.add_option(names, self->text)
        ->check(CLI::Validator(
            [count, min, max](std::string& text) -> std::string {
              const std::vector<std::string> parts = SplitOn(text, ',');
              if (count != 0 && parts.size() != count) {
                return "needs " + std::to_string(count) + " comma-separated integers, not '" + text + "'";
              }
              for (const std::string& p : parts) {
                const std::optional<int32_t> v = ParseInteger<int32_t>(p);
                if (!v) return "needs comma-separated integers, not '" + text + "'";
                if (*v < min || *v > max) return "each value must be in " + RangeText(min, max) + ", not " + p;
              }
              return std::string();
            },
            ""));
  };
  o.commit = [self, out]() {
    out->clear();
    for (const std::string& p : SplitOn(self->text, ',')) out->push_back(*ParseInteger<int32_t>(p));
  };
  o.range = [min, max]() { return "each " + RangeText(min, max); };
}

void Args::Size(const std::string& name, const std::string& help, int32_t* width, int32_t* height, int32_t min,
                int32_t max) {
  Opt& o = Add(name, "WxH", help);
  Opt* self = &o;
  o.bind = [self, min, max](CLI::App& app, const std::string& names) {
    return app.add_option(names, self->text)
        ->check(CLI::Validator(
            [min, max](std::string& text) -> std::string {
              const std::vector<std::string> parts = SplitOn(text, 'x');
              std::optional<int32_t> w, h;
              if (parts.size() == 2) {
                w = ParseInteger<int32_t>(parts[0]);
                h = ParseInteger<int32_t>(parts[1]);
              }
              if (!w || !h) return "needs WxH (e.g. 640x480), not '" + text + "'";
              if (*w < min || *w > max || *h < min || *h > max) {
                return "each side must be in " + RangeText(min, max) + ", not " + text;
              }
              return std::string();
            },
            ""));
  };
  o.commit = [self, width, height]() {
    const std::vector<std::string> parts = SplitOn(self->text, 'x');
    *width = *ParseInteger<int32_t>(parts[0]);
    *height = *ParseInteger<int32_t>(parts[1]);
  };
  o.range = [width, height]() {
    return *width > 0 && *height > 0 ? "default " + std::to_string(*width) + "x" + std::to_string(*height)
                                     : std::string();
  };
}

void Args::Alias(const std::string& alias, const std::string& name) { aliases_.emplace_back(alias, name); }
void Args::Positional(const std::string& name, const std::string& help, std::string* out, bool required) {
  pos_.push_back(Pos{name, help, out, required});
}
void Args::Rest(std::vector<std::string>* out) { rest_ = out; }
void Args::Epilog(const std::string& text) { epilog_ = text; }

const Args::Opt* Args::Find(const std::string& name) const {
  std::string n = name;
  for (const auto& [a, target] : aliases_) {
    if (a == name) n = target;
  }
  for (const auto& o : opts_) {
    if (o->name == n) return o.get();
  }
  return nullptr;
}

bool Args::Given(const std::string& name) const {
  const Opt* o = Find(name);
  return o != nullptr && o->seen;
}

std::string Args::Help() const {
  std::ostringstream s;
  s << "usage: " << command_ << " " << synopsis_ << "\n\n" << description_ << "\n";
  const auto column = [&s](const std::string& lhs) {
    s << "  " << lhs << std::string(lhs.size() < 22 ? 22 - lhs.size() : 1, ' ');
  };
  if (!pos_.empty()) {
    s << "\narguments:\n";
    for (const auto& p : pos_) {
      column(p.name);
      s << p.help << (p.required ? "" : " (optional)") << "\n";
    }
  }
  s << "\noptions:\n";
  column("-h, --help");
  s << "show this help and exit\n";
  for (const auto& o : opts_) {
    std::string lhs = o->name;
    for (const auto& [a, target] : aliases_) {
      if (target == o->name) lhs = a + ", " + lhs;
    }
    if (!o->metavar.empty()) lhs += " " + o->metavar;
    column(lhs);
    s << o->help;
    const std::string range = o->range ? o->range() : std::string();
    if (!range.empty()) s << " [" << range << "]";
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
  CLI::App app(description_, command_);
  app.set_help_flag("-h,--help", "show this help and exit");
  std::vector<std::pair<Opt*, CLI::Option*>> bound;
  for (const auto& o : opts_) {
    o->seen = false;
    std::string names;
    for (const auto& [a, target] : aliases_) {
      if (target == o->name) names += a + ",";
    }
    names += o->name;
    CLI::Option* opt = o->bind(app, names);
    if (!o->repeated) opt->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
    bound.emplace_back(o.get(), opt);
  }
  for (const Pos& p : pos_) {
    CLI::Option* opt = app.add_option(p.name, *p.out);
    if (p.required) opt->required();
  }
  std::vector<std::string> rest;
  if (rest_ != nullptr) app.add_option("ARGS", rest);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::fputs(Help().c_str(), stdout);
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    // An unknown option or a stray argument first (CLI11 checks the required ones before).
    const std::vector<std::string> extra = app.remaining();
    if (!extra.empty()) {
      const std::string& first = extra[0];
      if (first.size() > 1 && first[0] == '-') return UsageError("unknown option '" + first + "'");
      return UsageError("unexpected argument '" + first + "'");
    }
    // "--n: 1 required INT missing": name the option and its value as the help does.
    const std::string message = e.what();
    if (dynamic_cast<const CLI::ArgumentMismatch*>(&e) != nullptr) {
      for (const auto& [o, opt] : bound) {
        if (message.rfind(opt->get_name() + ":", 0) == 0 && !o->metavar.empty()) {
          return UsageError("option '" + o->name + "' needs a value " + o->metavar);
        }
      }
    }
    return UsageError(message);
  }
  for (const auto& [o, opt] : bound) {
    o->seen = opt->count() > 0;
    if (o->seen && o->commit) o->commit();
  }
  if (rest_ != nullptr) *rest_ = rest;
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


namespace {
hal::ClockPosix g_progress_clock;
}  // namespace

std::string Printable(const std::string& text, size_t max) {
  std::string out;
  for (size_t i = 0; i < text.size() && i < max; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02x", c);
      out += b;
    }
  }
  if (text.size() > max) out += "...";
  return out;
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
    : label_(std::move(label)), total_(total > 0 ? total : 1), start_us_(g_progress_clock.NowMicros()),
      tty_(isatty(STDERR_FILENO) == 1) {}

Progress::~Progress() { Finish(); }

void Progress::Update(int64_t done, const std::string& detail) {
  detail_ = detail;
  Update(done);
}

void Progress::Update(int64_t done) {
  if (!tty_ || finished_) return;
  const int64_t now = g_progress_clock.NowMicros();
  if (done < total_ && now - last_draw_us_ < 100'000) return;
  last_draw_us_ = now;
  if (done > total_) done = total_;
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(done * kWidth / total_);
  const double secs = static_cast<double>(now - start_us_) / 1e6;
  const double eta = done > 0 ? secs * static_cast<double>(total_ - done) / static_cast<double>(done) : 0.0;
  std::fprintf(stderr, "\r%s [%.*s%*s] %lld/%lld %5.1fs eta %5.1fs%s", label_.c_str(), filled,
               "==============================", kWidth - filled, "", static_cast<long long>(done),
               static_cast<long long>(total_), secs, eta, detail_.c_str());
  std::fflush(stderr);
}

void Progress::Finish() {
  if (!tty_ || finished_) return;
  Update(total_);
  finished_ = true;
  std::fputc('\n', stderr);
}

bool ReadFile(const std::string& path, std::vector<uint8_t>* out, std::string* error) {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return fail("cannot open '" + path + "': " + std::strerror(errno));
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  struct stat st{};
  if (::fstat(fd, &st) != 0) return fail("cannot read '" + path + "': " + std::strerror(errno));
  // Checked on the opened file, before any allocation.
  if (S_ISDIR(st.st_mode)) return fail("'" + path + "' is a directory, not a file");
  if (!S_ISREG(st.st_mode)) return fail("'" + path + "' is not a regular file (a device, FIFO or socket)");
  if (st.st_size < 0 || static_cast<uint64_t>(st.st_size) > kMaxInputFileBytes) {
    return fail("'" + path + "' is " + std::to_string(static_cast<long long>(st.st_size)) +
                " bytes, more than an input may be (" + std::to_string(kMaxInputFileBytes >> 20) + " MiB)");
  }
  out->resize(static_cast<size_t>(st.st_size));
  size_t got = 0;
  while (got < out->size()) {
    const ssize_t n = ::read(fd, out->data() + got, out->size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return fail("cannot read '" + path + "': " + std::strerror(errno));
    if (n == 0) return fail("cannot read '" + path + "': it became shorter while being read");
    got += static_cast<size_t>(n);
  }
  return true;
}

namespace {

bool WriteAll(int fd, const void* data, size_t size) {
  const uint8_t* p = static_cast<const uint8_t*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= static_cast<size_t>(n);
  }
  return true;
}

// The file a path names after following symbolic links (the path itself if
// it does not exist yet); false for a dangling or looping link.
bool FinalTarget(const std::string& path, std::string* target) {
  std::string p = path;
  for (int hops = 0; hops < 40; ++hops) {
    struct stat st{};
    if (::lstat(p.c_str(), &st) != 0) {
      *target = p;
      return errno == ENOENT;
    }
    if (!S_ISLNK(st.st_mode)) {
      *target = p;
      return true;
    }
    std::vector<char> buf(static_cast<size_t>(st.st_size > 0 ? st.st_size : 4096) + 1);
    const ssize_t n = ::readlink(p.c_str(), buf.data(), buf.size() - 1);
    if (n < 0) return false;
    const std::string link(buf.data(), static_cast<size_t>(n));
    if (!link.empty() && link[0] == '/') {
      p = link;
    } else {
      const size_t slash = p.rfind('/');
      p = (slash == std::string::npos ? std::string() : p.substr(0, slash + 1)) + link;
    }
  }
  return false;
}

}  // namespace

namespace {

// One output on its way: a regular file's bytes already in a synced
// temporary beside the target (renamed by Finish), or a device's bytes kept
// until Finish writes them in place.
struct Staged {
  std::string path, target, tmp;
  bool device = false;
  std::vector<uint8_t> device_bytes;
};

bool Stage(const std::string& path, const void* data, size_t size, bool sync, Staged* out, std::string* error) {
  auto fail = [&](const std::string& why) {
    if (error) *error = "cannot write '" + path + "': " + why;
    return false;
  };
  Staged s;
  s.path = path;
  if (!FinalTarget(path, &s.target)) return fail("a loop of symbolic links");
  struct stat st{};
  const bool exists = ::stat(s.target.c_str(), &st) == 0;
  if (exists && S_ISDIR(st.st_mode)) return fail("it is a directory");
  if (exists && !S_ISREG(st.st_mode)) {
    // A device or a FIFO is written in place (never replaced by a file); it
    // must open for writing now.
    const int fd = ::open(s.target.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0 && errno != ENXIO) return fail(std::strerror(errno));  // ENXIO: a FIFO nobody reads yet
    if (fd >= 0) ::close(fd);
    s.device = true;
    const uint8_t* p = static_cast<const uint8_t*>(data);
    s.device_bytes.assign(p, p + size);
    *out = std::move(s);
    return true;
  }
  // A regular file (or a new one): a temporary beside it with the old file's
  // permissions, synced.
  s.tmp = s.target + ".tmp." + std::to_string(static_cast<long long>(::getpid()));
  const mode_t mode = exists ? (st.st_mode & 07777) : 0666;
  int fd = ::open(s.tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode);
  if (fd < 0 && errno == EEXIST && ::unlink(s.tmp.c_str()) == 0) {  // left by a crashed run of the same pid
    fd = ::open(s.tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode);
  }
  if (fd < 0) return fail(std::strerror(errno));
  bool ok = WriteAll(fd, data, size);
  int e = errno;
  if (ok && exists && ::fchmod(fd, mode) != 0) ok = false, e = errno;  // not narrowed by the umask
  if (ok && sync && ::fsync(fd) != 0) ok = false, e = errno;
  if (::close(fd) != 0 && ok) ok = false, e = errno;
  if (!ok) {
    ::unlink(s.tmp.c_str());
    return fail(std::strerror(e));
  }
  *out = std::move(s);
  return true;
}

// `file` with its directory resolved (realpath), so that "a.csv" and
// "./a.csv" are one file; as given when the directory does not resolve.
std::string CanonicalFile(const std::string& file) {
  const size_t slash = file.rfind('/');
  const std::string dir = slash == std::string::npos ? "." : slash == 0 ? "/" : file.substr(0, slash);
  char* real = ::realpath(dir.c_str(), nullptr);
  if (real == nullptr) return file;
  std::string out = std::string(real) + "/" + (slash == std::string::npos ? file : file.substr(slash + 1));
  std::free(real);
  return out;
}

bool Finish(Staged* s, std::string* error) {
  if (s->device) {
    const int fd = ::open(s->target.c_str(), O_WRONLY | O_CLOEXEC);
    bool ok = fd >= 0 && WriteAll(fd, s->device_bytes.data(), s->device_bytes.size());
    const int e = errno;
    if (fd >= 0) ::close(fd);
    if (!ok && error) *error = "cannot write '" + s->path + "': " + std::strerror(e);
    return ok;
  }
  if (::rename(s->tmp.c_str(), s->target.c_str()) != 0) {
    if (error) *error = "cannot write '" + s->path + "': " + std::strerror(errno);
    ::unlink(s->tmp.c_str());
    return false;
  }
  s->tmp.clear();
  return true;
}

}  // namespace

int GuardedMain(const char* program, int (*body)(int, char**), int argc, char** argv) {
  try {
    return body(argc, argv);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "%s: out of memory\n", program);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
  } catch (...) {
    std::fprintf(stderr, "%s: an unknown exception stopped the command\n", program);
  }
  return kExitFailure;
}

bool CheckOutputPath(const std::string& path, std::string* error) {
  auto fail = [&](const std::string& why) {
    if (error) *error = "cannot write '" + path + "': " + why;
    return false;
  };
  std::string target;
  if (!FinalTarget(path, &target)) return fail("a loop of symbolic links");
  struct stat st{};
  if (::stat(target.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) return fail("it is a directory");
    if (!S_ISREG(st.st_mode)) return true;  // a device or a FIFO: written in place
  }
  const size_t slash = target.rfind('/');
  const std::string dir = slash == std::string::npos ? "." : slash == 0 ? "/" : target.substr(0, slash);
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) return fail("its directory '" + dir + "' does not exist");
  if (::access(dir.c_str(), W_OK) != 0) return fail("its directory '" + dir + "' is not writable");
  return true;
}

bool WriteFileAtomic(const std::string& path, const void* data, size_t size, std::string* error, bool sync) {
  Staged s;
  return Stage(path, data, size, sync, &s, error) && Finish(&s, error);
}

bool SameOutputFile(const std::string& a, const std::string& b) {
  std::string ta, tb;
  if (!FinalTarget(a, &ta) || !FinalTarget(b, &tb)) return a == b;
  return CanonicalFile(ta) == CanonicalFile(tb);
}

struct OutputSet::Impl {
  std::vector<Staged> staged;
};

OutputSet::OutputSet() : impl_(std::make_unique<Impl>()) {}

OutputSet::~OutputSet() {
  for (const Staged& s : impl_->staged) {
    if (!s.tmp.empty()) ::unlink(s.tmp.c_str());
  }
}

bool OutputSet::Add(const std::string& path, std::vector<uint8_t> bytes, std::string* error, bool sync) {
  // The same file twice would share one temporary, and the second rename
  // would fail after the first had replaced the file.
  for (const Staged& other : impl_->staged) {
    if (SameOutputFile(other.path, path)) {
      if (error) *error = "'" + path + "' is named by two outputs ('" + other.path + "' and '" + path + "')";
      return false;
    }
  }
  Staged s;
  if (!Stage(path, bytes.data(), bytes.size(), sync, &s, error)) return false;
  impl_->staged.push_back(std::move(s));
  return true;
}

bool OutputSet::Commit(std::string* error) {
  bool ok = true;
  for (Staged& s : impl_->staged) {
    if (ok) {
      ok = Finish(&s, error);
    } else if (!s.tmp.empty()) {
      ::unlink(s.tmp.c_str());
      s.tmp.clear();
    }
  }
  impl_->staged.clear();
  return ok;
}

}  // namespace hpe::cli
