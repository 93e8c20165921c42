// hpe eval's work list: each step is one `hpe` subcommand run as a child
// process (its output in a log file), done once per set of arguments. A step
// whose key file holds the same arguments and whose outputs all exist is not
// run again, so an interrupted or repeated evaluation resumes.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace hpe::eval {

struct Task {
  std::string name;                  // shown in the progress bar and in errors
  std::vector<std::string> args;     // after "hpe": {"synth", "-o", ...}
  std::vector<std::string> outputs;  // files (or directories) that must exist afterwards
  std::string key_path;              // holds the arguments once the step succeeded
  std::string log_path;              // the child's stdout and stderr
};

// True if the step's key file holds its arguments and its outputs exist.
bool TaskDone(const Task& t);

// Runs the steps not done yet, up to `jobs` at once, in order. Stops
// starting new ones after the first failure and waits for the rest; false
// with a message naming the step, its exit status, its log and the log's
// last lines. `on_step(done, name)` is called as steps finish (and for the
// steps already done).
bool RunTasks(const std::vector<Task>& tasks, int jobs, const std::string& hpe_exe,
              const std::function<void(int, const std::string&)>& on_step, std::string* error);

}  // namespace hpe::eval
