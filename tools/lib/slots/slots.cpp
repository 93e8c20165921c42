#include "tools/lib/slots/slots.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace hpe::tools::slots {
namespace {

bool Fail(std::string* error, const std::string& what, const std::string& path) {
  *error = what + " " + path + ": " + std::strerror(errno);
  return false;
}

bool Step(const StepHook& hook, const char* name, std::string* error) {
  if (!hook || hook(name)) return true;
  *error = std::string("stopped before step '") + name + "'";
  return false;
}

bool SyncDir(const std::string& dir, std::string* error) {
  const int fd = open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return Fail(error, "cannot open", dir);
  const bool ok = fsync(fd) == 0;
  const int e = errno;
  close(fd);
  errno = e;
  return ok || Fail(error, "cannot sync", dir);
}

}  // namespace

bool IsKind(const std::string& kind) { return kind == "model" || kind == "calib" || kind == "cascade"; }

std::string CurrentSlot(const std::string& kind_dir) {
  char buf[64];
  const ssize_t n = readlink((kind_dir + "/current").c_str(), buf, sizeof buf - 1);
  if (n <= 0) return std::string();
  const std::string s(buf, static_cast<size_t>(n));
  return s == "a.blob" || s == "b.blob" ? s : std::string();
}

std::string OtherSlot(const std::string& slot) { return slot == "a.blob" ? "b.blob" : "a.blob"; }

bool Switch(const std::string& kind_dir, const std::string& slot, const StepHook& hook, std::string* error) {
  const std::string link_tmp = kind_dir + "/.current.tmp", current = kind_dir + "/current";
  if (!Step(hook, "link", error)) return false;
  unlink(link_tmp.c_str());  // a link left by an earlier cut
  if (symlink(slot.c_str(), link_tmp.c_str()) != 0) return Fail(error, "cannot link", link_tmp);
  if (!Step(hook, "switch", error)) return false;
  if (rename(link_tmp.c_str(), current.c_str()) != 0) return Fail(error, "cannot rename over", current);
  if (!Step(hook, "sync switch", error)) return false;
  return SyncDir(kind_dir, error);
}

bool Install(const std::string& kind_dir, const std::vector<uint8_t>& blob, const StepHook& hook, std::string* slot,
             std::string* error) {
  std::error_code ec;
  std::filesystem::create_directories(kind_dir, ec);
  if (ec) {
    *error = "cannot make " + kind_dir + ": " + ec.message();
    return false;
  }
  const std::string target = OtherSlot(CurrentSlot(kind_dir));
  const std::string tmp = kind_dir + "/." + target + ".tmp", path = kind_dir + "/" + target;
  if (!Step(hook, "write", error)) return false;
  const int fd = open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return Fail(error, "cannot create", tmp);
  size_t done = 0;
  while (done < blob.size()) {
    const ssize_t w = write(fd, blob.data() + done, blob.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      const int e = errno;
      close(fd);
      unlink(tmp.c_str());
      errno = e;
      return Fail(error, "cannot write", tmp);
    }
    done += static_cast<size_t>(w);
  }
  if (!Step(hook, "sync", error)) {
    close(fd);
    return false;
  }
  if (fsync(fd) != 0 || close(fd) != 0) {
    const int e = errno;
    unlink(tmp.c_str());
    errno = e;
    return Fail(error, "cannot sync", tmp);
  }
  if (!Step(hook, "rename slot", error)) return false;
  if (rename(tmp.c_str(), path.c_str()) != 0) return Fail(error, "cannot rename into", path);
  if (!Step(hook, "sync dir", error)) return false;
  if (!SyncDir(kind_dir, error)) return false;
  *slot = target;
  return Switch(kind_dir, target, hook, error);
}

}  // namespace hpe::tools::slots
