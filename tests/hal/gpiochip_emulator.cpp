#include "tests/hal/gpiochip_emulator.h"

#include <fcntl.h>
#include <linux/gpio.h>
#include <sys/ioctl.h>
#include <umockdev.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace hpe::test {

namespace {
gboolean OnIoctl(UMockdevIoctlBase*, UMockdevIoctlClient* client, gpointer self) {
  return static_cast<GpioChipEmulator*>(self)->HandleIoctl(client) ? TRUE : FALSE;
}
}  // namespace

GpioChipEmulator::GpioChipEmulator() {
  testbed_ = umockdev_testbed_new();
  if (testbed_ == nullptr) return;
  handler_ = umockdev_ioctl_base_new();
  g_signal_connect_after(handler_, "handle-ioctl", G_CALLBACK(OnIoctl), this);
  if (!umockdev_testbed_attach_ioctl(testbed_, "/dev/gpiochip0", handler_, nullptr)) return;
  for (int i = 0; i < kLines; ++i) {
    char node[32];
    std::snprintf(node, sizeof(node), "/dev/hpe_line%d", i);
    if (!umockdev_testbed_attach_ioctl(testbed_, node, handler_, nullptr)) return;
  }
  const char* desc =
      "P: /devices/platform/gpio-mock/gpiochip0\n"
      "N: gpiochip0\n"
      "E: DEVNAME=/dev/gpiochip0\n"
      "E: SUBSYSTEM=gpio\n"
      "E: MAJOR=254\n"
      "E: MINOR=0\n"
      "A: dev=254:0\\n\n"
      "A: label=hpe-mock\\n\n"
      "A: ngpio=8\\n\n";
  if (!umockdev_testbed_add_from_string(testbed_, desc, nullptr)) return;
  // The line-handle nodes: devices of their own so that open() reaches the handler.
  for (int i = 0; i < kLines; ++i) {
    char d[256];
    std::snprintf(d, sizeof(d),
                  "P: /devices/platform/gpio-mock/hpe_line%d\nN: hpe_line%d\nE: DEVNAME=/dev/hpe_line%d\n"
                  "E: SUBSYSTEM=hpe_gpio_line\nA: dev=253:%d\\n\n",
                  i, i, i, i);
    if (!umockdev_testbed_add_from_string(testbed_, d, nullptr)) return;
  }
  ok_ = true;
}

GpioChipEmulator::~GpioChipEmulator() {
  if (handler_ != nullptr) g_object_unref(handler_);
  if (testbed_ != nullptr) g_object_unref(testbed_);
}

void GpioChipEmulator::MarkBusy(int line) {
  std::lock_guard<std::mutex> l(mu_);
  busy_[line] = true;
}
bool GpioChipEmulator::value(int line) const {
  std::lock_guard<std::mutex> l(mu_);
  return value_[line];
}
bool GpioChipEmulator::requested(int line) const {
  std::lock_guard<std::mutex> l(mu_);
  return requested_[line];
}
int GpioChipEmulator::requests(int line) const {
  std::lock_guard<std::mutex> l(mu_);
  return requests_[line];
}
int GpioChipEmulator::writes(int line) const {
  std::lock_guard<std::mutex> l(mu_);
  return writes_[line];
}
std::string GpioChipEmulator::consumer(int line) const {
  std::lock_guard<std::mutex> l(mu_);
  return consumer_[line];
}

bool GpioChipEmulator::HandleIoctl(UMockdevIoctlClient* client) {
  const gulong request = umockdev_ioctl_client_get_request(client);
  UMockdevIoctlData* arg = umockdev_ioctl_client_get_arg(client);
  const std::string node = umockdev_ioctl_client_get_devnode(client);
  int handle_line = -1;
  if (node.rfind("/dev/hpe_line", 0) == 0) handle_line = node.back() - '0';
  std::lock_guard<std::mutex> l(mu_);
  auto done = [&](UMockdevIoctlData* d, int result, int err) {
    umockdev_ioctl_client_complete(client, result, err);
    if (d != nullptr) umockdev_ioctl_data_unref(d);
    return true;
  };
  switch (request) {
    case GPIO_GET_CHIPINFO_IOCTL: {
      UMockdevIoctlData* d = umockdev_ioctl_data_resolve(arg, 0, sizeof(gpiochip_info), nullptr);
      auto* ci = reinterpret_cast<gpiochip_info*>(d->data);
      std::memset(ci, 0, sizeof(*ci));
      std::snprintf(ci->name, sizeof(ci->name), "gpiochip0");
      std::snprintf(ci->label, sizeof(ci->label), "hpe-mock");
      ci->lines = kLines;
      return done(d, 0, 0);
    }
    case GPIO_GET_LINEINFO_IOCTL: {
      UMockdevIoctlData* d = umockdev_ioctl_data_resolve(arg, 0, sizeof(gpioline_info), nullptr);
      auto* li = reinterpret_cast<gpioline_info*>(d->data);
      const uint32_t off = li->line_offset;
      if (off >= kLines) return done(d, -1, EINVAL);
      std::memset(li->name, 0, sizeof(li->name));
      std::memset(li->consumer, 0, sizeof(li->consumer));
      std::snprintf(li->name, sizeof(li->name), "line%u", off);
      li->flags = 0;
      if (requested_[off] || busy_[off]) {
        li->flags |= GPIOLINE_FLAG_KERNEL | GPIOLINE_FLAG_IS_OUT;
        std::snprintf(li->consumer, sizeof(li->consumer), "%s", busy_[off] ? "other" : consumer_[off].c_str());
      }
      return done(d, 0, 0);
    }
    case GPIO_GET_LINEHANDLE_IOCTL: {
      UMockdevIoctlData* d = umockdev_ioctl_data_resolve(arg, 0, sizeof(gpiohandle_request), nullptr);
      auto* rq = reinterpret_cast<gpiohandle_request*>(d->data);
      if (rq->lines != 1 || rq->lineoffsets[0] >= kLines) return done(d, -1, EINVAL);
      const uint32_t off = rq->lineoffsets[0];
      if (busy_[off]) return done(d, -1, EBUSY);
      char path[32];
      std::snprintf(path, sizeof(path), "/dev/hpe_line%u", off);
      const int fd = ::open(path, O_RDWR | O_CLOEXEC);
      if (fd < 0) {
        std::fprintf(stderr, "gpiochip emulator: open %s: %s\n", path, std::strerror(errno));
        return done(d, -1, EIO);
      }
      rq->fd = fd;
      ++requests_[off];
      requested_[off] = true;
      consumer_[off] = std::string(rq->consumer_label, strnlen(rq->consumer_label, sizeof(rq->consumer_label)));
      if (rq->flags & GPIOHANDLE_REQUEST_OUTPUT) value_[off] = rq->default_values[0] != 0;
      return done(d, 0, 0);
    }
    case GPIOHANDLE_SET_LINE_VALUES_IOCTL: {
      if (handle_line < 0 || handle_line >= kLines) return done(nullptr, -1, ENOTTY);
      UMockdevIoctlData* d = umockdev_ioctl_data_resolve(arg, 0, sizeof(gpiohandle_data), nullptr);
      value_[handle_line] = reinterpret_cast<gpiohandle_data*>(d->data)->values[0] != 0;
      ++writes_[handle_line];
      return done(d, 0, 0);
    }
    case GPIOHANDLE_GET_LINE_VALUES_IOCTL: {
      if (handle_line < 0 || handle_line >= kLines) return done(nullptr, -1, ENOTTY);
      UMockdevIoctlData* d = umockdev_ioctl_data_resolve(arg, 0, sizeof(gpiohandle_data), nullptr);
      reinterpret_cast<gpiohandle_data*>(d->data)->values[0] = value_[handle_line] ? 1 : 0;
      return done(d, 0, 0);
    }
    default:
      return false;
  }
}

}  // namespace hpe::test
