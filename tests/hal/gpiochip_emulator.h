// An emulated gpiochip for libgpiod v1, in-process with umockdev: /dev/gpiochip0
// (8 lines, label "hpe-mock") answering the v1 character-device ioctls (chip
// info, line info, line-handle request, set/get values). Each line handle is
// another emulated node (/dev/hpe_lineN) that the handler opens and hands back
// as the request's fd, so value writes arrive tagged with their line.
#pragma once

#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

struct _UMockdevTestbed;
struct _UMockdevIoctlBase;
struct _UMockdevIoctlClient;

namespace hpe::test {

class GpioChipEmulator {
 public:
  static constexpr int kLines = 8;
  GpioChipEmulator();
  ~GpioChipEmulator();
  GpioChipEmulator(const GpioChipEmulator&) = delete;
  GpioChipEmulator& operator=(const GpioChipEmulator&) = delete;

  bool ok() const { return ok_; }
  void MarkBusy(int line);           // requested by another consumer: requests fail with EBUSY
  bool value(int line) const;
  bool requested(int line) const;
  int requests(int line) const;      // line-handle requests seen
  int writes(int line) const;        // value writes seen
  std::string consumer(int line) const;

  bool HandleIoctl(_UMockdevIoctlClient* client);

 private:
  bool ok_ = false;
  _UMockdevTestbed* testbed_ = nullptr;
  _UMockdevIoctlBase* handler_ = nullptr;
  mutable std::mutex mu_;
  bool busy_[kLines] = {};
  bool requested_[kLines] = {};
  bool value_[kLines] = {};
  int requests_[kLines] = {};
  int writes_[kLines] = {};
  std::string consumer_[kLines];
  std::vector<int> fds_;
};

}  // namespace hpe::test
