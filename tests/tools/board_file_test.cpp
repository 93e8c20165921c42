// The board file of `hpe run --board` (tools/lib/board/board_file.h).
#include "tools/lib/board/board_file.h"

#include <gtest/gtest.h>

#include <string>

namespace hpe::tools {
namespace {

TEST(BoardFile, ReadsEveryKeyWithCommentsAndBlanks) {
  const std::string text =
      "# the robot's head\n"
      "source = usb:1209:4850\n"
      "\n"
      "usb_swap=1\n"
      "  usb_bayer = 0   # a gray head\n"
      "usb_device = /dev/bus/usb/001/004\r\n"
      "gpio_chip = gpiochip0\n"
      "looking_line = 17\n"
      "led_line = 4095\n"
      "active_low = 1\n"
      "usb_size = 320x240\n"
      "grab_timeout_ms = 2500\n"
      "calib = /var/lib/hpe/calib/current\n"
      "model = /usr/share/hpe/default_pose.blob\n"
      "cascade = /usr/share/hpe/frontalface_default.blob\n"
      "state_dir = /var/lib/hpe\n"
      "near_mm = 800\n"
      "far_mm = 3500\n"
      "min_neighbors = 3\n"
      "status_every = 1\n";
  BoardFile b;
  std::string err;
  ASSERT_TRUE(ParseBoardFile(text, "board.txt", &b, &err)) << err;
  EXPECT_EQ(*b.source, "usb:1209:4850");
  EXPECT_TRUE(*b.usb_swap);
  EXPECT_FALSE(*b.usb_bayer);
  EXPECT_EQ(*b.usb_device, "/dev/bus/usb/001/004");
  EXPECT_EQ(*b.gpio_chip, "gpiochip0");
  EXPECT_EQ(*b.looking_line, 17);
  EXPECT_EQ(*b.led_line, 4095);
  EXPECT_TRUE(*b.active_low);
  EXPECT_EQ(*b.usb_size, "320x240");
  EXPECT_EQ(*b.grab_timeout_ms, 2500);
  EXPECT_EQ(*b.calib, "/var/lib/hpe/calib/current");
  EXPECT_EQ(*b.model, "/usr/share/hpe/default_pose.blob");
  EXPECT_EQ(*b.cascade, "/usr/share/hpe/frontalface_default.blob");
  EXPECT_EQ(*b.state_dir, "/var/lib/hpe");
  EXPECT_EQ(*b.near_mm, 800);
  EXPECT_EQ(*b.far_mm, 3500);
  EXPECT_EQ(*b.min_neighbors, 3);
  EXPECT_EQ(*b.status_every, 1);
  BoardFile empty;
  ASSERT_TRUE(ParseBoardFile("# nothing\n\n", "b", &empty, &err));
  EXPECT_FALSE(empty.source || empty.gpio_chip || empty.looking_line || empty.usb_swap);
}

TEST(BoardFile, RefusesMalformedLinesNamingTheLine) {
  const struct {
    const char* text;
    const char* want;
  } cases[] = {
      {"gpio_chip gpiochip0\n", "b: line 1: expected key = value"},
      {"\nled_line = 4096\n", "b: line 2: led_line must be a line offset 0..4095, not '4096'"},
      {"led_line = -1\n", "line 1: led_line must be a line offset"},
      {"looking_line = 1x\n", "line 1: looking_line must be a line offset"},
      {"usb_swap = yes\n", "line 1: usb_swap must be 0 or 1, not 'yes'"},
      {"led_line = 3\nled_line = 4\n", "line 2: led_line is given twice"},
      {"colour = red\n", "line 1: unknown key 'colour'"},
      {"source = /data/set\n", "line 1: source must be usb or usb:VID:PID"},
      {"gpio_chip =\n", "line 1: gpio_chip has no value"},
      {"looking_line = 99999999999999999999\n", "line 1: looking_line must be a line offset"},
      {"near_mm = 50\n", "line 1: near_mm must be a distance in mm 100..20000, not '50'"},
      {"status_every = 1.5\n", "line 1: status_every must be seconds 0..3600, not '1.5'"},
      {"usb_size = 640\n", "line 1: usb_size must be WxH"},
      {"usb_size = 0x480\n", "line 1: usb_size must be WxH"},
      {"model =   # none\n", "line 1: model has no value"},
  };
  for (const auto& c : cases) {
    BoardFile b;
    b.led_line = 9;
    std::string err;
    EXPECT_FALSE(ParseBoardFile(c.text, "b", &b, &err)) << c.text;
    EXPECT_NE(err.find(c.want), std::string::npos) << c.text << " -> " << err;
    EXPECT_EQ(*b.led_line, 9) << "unchanged on failure";
  }
}

}  // namespace
}  // namespace hpe::tools
