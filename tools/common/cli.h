// Small command-line toolkit shared by every `hpe` subcommand: an argument
// parser with generated --help, the exit-code convention, a progress bar and
// whole-file I/O that never leaves a half-written file behind.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace hpe::cli {

// DESIGN.md section 7: 0 success, 1 failure, 2 bad usage.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

class Args {
 public:
  // command: "hpe stereo"; synopsis: "LEFT RIGHT -o DISP.pfm [options]".
  Args(std::string command, std::string synopsis, std::string description);

  void Flag(const std::string& name, const std::string& help, bool* out);
  void Option(const std::string& name, const std::string& metavar, const std::string& help,
              std::string* out);
  void Option(const std::string& name, const std::string& metavar, const std::string& help,
              int64_t* out, int64_t min, int64_t max);
  void Option(const std::string& name, const std::string& metavar, const std::string& help,
              double* out, double min, double max);
  // Names starting with "-" are accepted as aliases: Alias("-o", "--output").
  void Alias(const std::string& alias, const std::string& name);
  void Positional(const std::string& name, const std::string& help, std::string* out,
                  bool required = true);
  // Everything after the named positionals (for subcommand groups).
  void Rest(std::vector<std::string>* out);
  void Epilog(const std::string& text);

  // nullopt: parsed, go on. Otherwise the exit code to return: 0 after
  // --help (printed to stdout), 2 after a usage error (printed to stderr).
  std::optional<int> Parse(int argc, char** argv);
  std::string Help() const;
  // Prints "COMMAND: message" and a hint to stderr, returns kExitUsage.
  int UsageError(const std::string& message) const;

 private:
  struct Opt {
    std::string name, metavar, help;
    enum Kind { kFlag, kString, kInt, kReal } kind;
    bool* flag = nullptr;
    std::string* str = nullptr;
    int64_t* i = nullptr;
    double* d = nullptr;
    int64_t imin = 0, imax = 0;
    double dmin = 0, dmax = 0;
    bool seen = false;
  };
  struct Pos {
    std::string name, help;
    std::string* out;
    bool required;
  };
  Opt* Find(const std::string& name);

  std::string command_, synopsis_, description_, epilog_;
  std::vector<Opt> opts_;
  std::vector<std::pair<std::string, std::string>> aliases_;
  std::vector<Pos> pos_;
  std::vector<std::string>* rest_ = nullptr;
};

// "640x480" -> (640, 480).
bool ParseSize(const std::string& s, int* w, int* h);
// "x,y,w,h" -> four integers.
bool ParseIntList(const std::string& s, std::vector<int64_t>* out);

// A progress bar on stderr, drawn only when stderr is a terminal, redrawn at
// most 10 times a second. Finish() (or the destructor) ends the line.
class Progress {
 public:
  Progress(std::string label, int64_t total);
  ~Progress();
  void Update(int64_t done);
  void Finish();

 private:
  std::string label_;
  int64_t total_;
  int64_t start_us_;
  int64_t last_draw_us_ = 0;
  bool tty_;
  bool finished_ = false;
};

// Whole-file I/O. WriteFileAtomic writes FILE.tmp then renames it over FILE,
// so a failure never leaves a truncated output.
bool ReadFile(const std::string& path, std::vector<uint8_t>* out, std::string* error);
bool WriteFileAtomic(const std::string& path, const void* data, size_t size, std::string* error);

int64_t MonotonicMicros();

// The directory of the running program (/proc/self/exe), "." if unknown: the
// demo and the benchmark programs live beside it.
std::string ExecutableDir();

}  // namespace hpe::cli
