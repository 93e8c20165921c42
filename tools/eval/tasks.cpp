#include "tools/eval/tasks.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <functional>
#include <map>

#include "tools/common/cli.h"

extern char** environ;

namespace hpe::eval {
namespace {

std::string KeyText(const Task& t) {
  std::string s;
  for (const std::string& a : t.args) s += a + "\n";
  return s;
}

std::string LastLines(const std::string& path, int n) {
  std::vector<uint8_t> bytes;
  std::string err;
  if (!cli::ReadFile(path, &bytes, &err)) return "";
  std::string s(bytes.begin(), bytes.end());
  while (!s.empty() && s.back() == '\n') s.pop_back();
  // The last n lines (progress bars are off in the children: --quiet).
  size_t pos = s.size();
  for (int k = 0; k < n; ++k) {
    const size_t p = pos == 0 ? std::string::npos : s.rfind('\n', pos - 1);
    if (p == std::string::npos) return s;
    pos = p;
  }
  return s.substr(pos + 1);
}

}  // namespace

bool TaskDone(const Task& t) {
  std::vector<uint8_t> bytes;
  std::string err;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(t.key_path, ec)) return false;
  if (!cli::ReadFile(t.key_path, &bytes, &err)) return false;
  if (std::string(bytes.begin(), bytes.end()) != KeyText(t)) return false;
  for (const std::string& o : t.outputs) {
    if (!std::filesystem::exists(o, ec)) return false;
  }
  return true;
}

bool RunTasks(const std::vector<Task>& tasks, int jobs, const std::string& hpe_exe,
              const std::function<void(int, const std::string&)>& on_step, std::string* error) {
  int finished = 0;
  std::map<pid_t, size_t> running;
  std::string failure;
  size_t next = 0;
  auto start = [&](const Task& t) -> bool {
    std::error_code ec;
    std::filesystem::create_directories(std::filesystem::path(t.log_path).parent_path(), ec);
    std::filesystem::remove(t.key_path, ec);  // redone: not done until it succeeds again
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, t.log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    std::vector<std::string> argv_s{"hpe"};
    argv_s.insert(argv_s.end(), t.args.begin(), t.args.end());
    std::vector<char*> argv;
    for (std::string& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    const int rc = posix_spawn(&pid, hpe_exe.c_str(), &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) {
      failure = t.name + ": cannot start " + hpe_exe + ": " + std::strerror(rc);
      return false;
    }
    running[pid] = static_cast<size_t>(&t - tasks.data());
    return true;
  };
  while (true) {
    while (failure.empty() && static_cast<int>(running.size()) < jobs && next < tasks.size()) {
      const Task& t = tasks[next++];
      if (TaskDone(t)) {
        on_step(++finished, t.name + " (done before)");
        continue;
      }
      if (!start(t)) break;
    }
    if (running.empty()) break;
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      failure = std::string("waitpid: ") + std::strerror(errno);
      break;
    }
    auto it = running.find(pid);
    if (it == running.end()) continue;
    const Task& t = tasks[it->second];
    running.erase(it);
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (!ok) {
      if (failure.empty()) {
        failure = t.name + " failed (" +
                  (WIFEXITED(status) ? "exit " + std::to_string(WEXITSTATUS(status))
                                     : "signal " + std::to_string(WTERMSIG(status))) +
                  "); the end of its log, " + t.log_path + ":\n" + LastLines(t.log_path, 6);
      }
      continue;
    }
    std::string err;
    const std::string key = KeyText(t);
    if (!cli::WriteFileAtomic(t.key_path, key.data(), key.size(), &err) && failure.empty()) failure = err;
    on_step(++finished, t.name);
  }
  if (!failure.empty()) {
    *error = failure;
    return false;
  }
  return true;
}

}  // namespace hpe::eval
