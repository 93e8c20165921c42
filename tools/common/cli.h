// Small command-line toolkit shared by every `hpe` subcommand: an argument
// parser (CLI11) with generated --help, the exit-code convention, a progress
// bar and whole-file I/O that never leaves a half-written file behind.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace hpe::cli {

// DESIGN.md section 7: 0 success, 1 failure, 2 bad usage.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

// A subcommand's command line, parsed by CLI11 (Debian's libcli11-dev). Declare
// the options, positionals and the rest, then Parse(). Every typed option is
// converted and range-checked by the parser, so a subcommand receives its
// values in their own types; a bad value, an unknown option or a missing
// argument is a usage error (exit 2) naming the option. -h and --help print
// Help() to stdout (exit 0) whatever else is on the command line. An option
// given twice keeps the last value (Repeated() keeps them all). The help shows
// each option's range and its default (the bound variable's value at Parse()).
class Args {
 public:
  // command: "hpe stereo"; synopsis: "LEFT RIGHT -o DISP.pfm [options]".
  Args(std::string command, std::string synopsis, std::string description);
  ~Args();
  Args(const Args&) = delete;
  Args& operator=(const Args&) = delete;

  void Flag(const std::string& name, const std::string& help, bool* out);
  void Option(const std::string& name, const std::string& metavar, const std::string& help,
              std::string* out);
  // Integers and reals in [min, max] (inclusive).
  void Option(const std::string& name, const std::string& metavar, const std::string& help,
              int64_t* out, int64_t min, int64_t max);
  void Option(const std::string& name, const std::string& metavar, const std::string& help,
              int32_t* out, int32_t min, int32_t max);
  void Option(const std::string& name, const std::string& metavar, const std::string& help,
              uint32_t* out, uint32_t min, uint32_t max);
  void Option(const std::string& name, const std::string& metavar, const std::string& help,
              uint64_t* out, uint64_t min, uint64_t max);
  void Option(const std::string& name, const std::string& metavar, const std::string& help,
              double* out, double min, double max);
  // One word of a fixed set, e.g. Choice("--cost", "matching cost", &cost,
  // {{"sad", CostKind::kSad}, {"census", CostKind::kCensus}}). The help lists
  // the words (metavar "sad|census") and the default (the word of *out).
  template <class T>
  void Choice(const std::string& name, const std::string& help, T* out,
              std::vector<std::pair<std::string, T>> choices);
  void Choice(const std::string& name, const std::string& help, std::string* out,
              const std::vector<std::string>& choices);
  // Every occurrence adds one value: --mesh a.glb --mesh b.glb.
  void Repeated(const std::string& name, const std::string& metavar, const std::string& help,
                std::vector<std::string>* out);
  // Comma-separated integers, each in [min, max]: exactly `count` of them
  // (--roi x,y,w,h: 4), or one or more when count is 0.
  void List(const std::string& name, const std::string& metavar, const std::string& help,
            std::vector<int32_t>* out, size_t count, int32_t min, int32_t max);
  // "WxH", each side in [min, max].
  void Size(const std::string& name, const std::string& help, int32_t* width, int32_t* height,
            int32_t min, int32_t max);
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
  // Whether the last Parse() saw the option (by name or alias).
  bool Given(const std::string& name) const;
  std::string Help() const;
  // Prints "COMMAND: message" and a hint to stderr, returns kExitUsage.
  int UsageError(const std::string& message) const;

 private:
  struct Opt;
  struct Pos {
    std::string name, help;
    std::string* out;
    bool required;
  };
  // A word of `words` on the command line: set(index of the word).
  void ChoiceIndex(const std::string& name, const std::string& help, std::vector<std::string> words,
                   std::function<void(size_t)> set, std::function<std::string()> current);
  Opt& Add(const std::string& name, const std::string& metavar, const std::string& help);
  const Opt* Find(const std::string& name) const;

  std::string command_, synopsis_, description_, epilog_;
  std::vector<std::unique_ptr<Opt>> opts_;
  std::vector<std::pair<std::string, std::string>> aliases_;
  std::vector<Pos> pos_;
  std::vector<std::string>* rest_ = nullptr;
};

template <class T>
void Args::Choice(const std::string& name, const std::string& help, T* out,
                  std::vector<std::pair<std::string, T>> choices) {
  std::vector<std::string> words;
  std::vector<T> values;
  for (auto& [w, v] : choices) {
    words.push_back(w);
    values.push_back(v);
  }
  ChoiceIndex(
      name, help, words, [out, values](size_t i) { *out = values[i]; },
      [out, words, values]() {
        for (size_t i = 0; i < values.size(); ++i) {
          if (values[i] == *out) return words[i];
        }
        return std::string();
      });
}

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
  // The same with a short text after the bar (e.g. the current errors).
  void Update(int64_t done, const std::string& detail);
  void Finish();

 private:
  std::string label_;
  int64_t total_;
  int64_t start_us_;
  int64_t last_draw_us_ = 0;
  bool tty_;
  bool finished_ = false;
  std::string detail_;
};

// Whole-file I/O.
// ReadFile refuses, before allocating, a path that is not a regular file (a
// directory, a device, a FIFO) and a file larger than kMaxInputFileBytes,
// with a message naming the path.
// WriteFileAtomic follows symbolic links to the file they name; a regular
// file (or a new one) is written to a temporary beside it, synced and renamed
// over it with the old file's permissions, so a failure leaves the old file
// as it was; a device or a FIFO is written in place, never replaced.
// sync = false skips the fsync before the rename (still atomic for the
// process, not across a power cut): for the thousands of frame images a
// dataset or --pictures writes.
inline constexpr uint64_t kMaxInputFileBytes = uint64_t{1} << 30;  // 1 GiB
bool ReadFile(const std::string& path, std::vector<uint8_t>* out, std::string* error);
bool WriteFileAtomic(const std::string& path, const void* data, size_t size, std::string* error, bool sync = true);

// Before long work: false (and why) if `path` cannot be an output: a
// directory, a link loop, or a new file in a directory that is missing or
// not writable.
bool CheckOutputPath(const std::string& path, std::string* error);

// Whether two output paths name one file (links followed, the directory
// resolved: "a.csv", "./a.csv" and a link to it are one file).
bool SameOutputFile(const std::string& a, const std::string& b);

// The outputs of one command, all or none: Add writes each to its temporary
// (as WriteFileAtomic; a device is only checked to open) and fails at once
// if it cannot; Commit renames them all (and writes the devices). A set
// destroyed without Commit removes its temporaries and changes nothing, so a
// command that fails before Commit has written nothing.
class OutputSet {
 public:
  OutputSet();
  ~OutputSet();
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;
  bool Add(const std::string& path, std::vector<uint8_t> bytes, std::string* error, bool sync = true);
  bool Commit(std::string* error);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};


// Runs a program's body and turns an exception that escaped it (a library's:
// OpenCV, CLI11, the standard library's bad_alloc) into a message naming the
// program and exit status 1, so that no command ends by std::terminate.
int GuardedMain(const char* program, int (*body)(int, char**), int argc, char** argv);

// The directory of the running program (/proc/self/exe), "." if unknown: the
// demo and the benchmark programs live beside it.
std::string ExecutableDir();

// Text from a file, fit for a message: at most `max` bytes, bytes outside
// printable ASCII as \xHH, "..." when cut.
std::string Printable(const std::string& text, size_t max = 40);

}  // namespace hpe::cli
