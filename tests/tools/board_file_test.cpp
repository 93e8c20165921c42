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
      "active_low = 1\n";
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
