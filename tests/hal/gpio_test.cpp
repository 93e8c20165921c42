// hal/gpio: the status logic against a plain reference, the driver on the
// fake outputs, and GpiodOutputs (libgpiod v1) against an emulated gpiochip.
#include "hal/gpio/gpio.h"

#include <gtest/gtest.h>

#include <memory>

#include "tests/support/heap_guard.h"
#if defined(HPE_GPIO_TEST_UMOCKDEV)
#include "tests/hal/gpiochip_emulator.h"
#include "tests/hal/umockdev_active.h"
#endif

namespace hpe::hal {
namespace {

constexpr int64_t kMs = 1000;

TEST(StatusIndicator, LedFollowsTrackStatusWithSlowBlink) {
  StatusIndicator ind;
  ASSERT_TRUE(ind.ParamsValid());
  EXPECT_FALSE(ind.Update({false, TrackStatus::kNoPerson, 0}).led);
  // Searching from t = 100 ms: on for 500 ms, off for 500 ms, ...
  for (int64_t t = 100; t < 3100; t += 33) {
    const bool want = ((t - 100) % 1000) < 500;
    EXPECT_EQ(ind.Update({false, TrackStatus::kSearching, t * kMs}).led, want) << t;
  }
  EXPECT_TRUE(ind.Update({false, TrackStatus::kTracking, 3200 * kMs}).led);
  EXPECT_FALSE(ind.Update({false, TrackStatus::kNoPerson, 3300 * kMs}).led);
  // Searching again restarts the blink phase: on at once.
  EXPECT_TRUE(ind.Update({false, TrackStatus::kSearching, 3333 * kMs}).led);
}

TEST(StatusIndicator, LookingLineHasHysteresisInTime) {
  StatusIndicator ind({200 * kMs, 500 * kMs, 1000 * kMs});
  // 30 fps frames; looking from frame 10 to 40 with one dropout at 20,
  // then a short blip at 60..63, then looking from 80 on.
  auto looking_at = [](int f) { return (f >= 10 && f < 40 && f != 20) || (f >= 60 && f < 63) || f >= 80; };
  // Reference: on after looking held >= 200 ms, off after not-looking held >= 500 ms.
  bool ref = false;
  int64_t since = 0;
  bool last = false;
  for (int f = 0; f < 120; ++f) {
    const int64_t t = f * 33333;
    const bool lk = looking_at(f);
    if (f == 0 || lk != last) since = t;
    last = lk;
    if (lk && t - since >= 200 * kMs) ref = true;
    if (!lk && t - since >= 500 * kMs) ref = false;
    const IndicatorOutput o = ind.Update({lk, TrackStatus::kTracking, t});
    EXPECT_EQ(o.looking_line, ref) << "frame " << f;
  }
  // Spot checks: on at frame 17 (looking since 10; 6 frames are 199.998 ms, 7
  // pass 200 ms), the dropout at 20 changes nothing, off at 56 (not looking
  // since 40; 15 frames are 499.995 ms).
  StatusIndicator b({200 * kMs, 500 * kMs, 1000 * kMs});
  int first_on = -1, first_off = -1;
  for (int f = 0; f < 80; ++f) {
    const bool v = b.Update({looking_at(f), TrackStatus::kTracking, f * 33333}).looking_line;
    if (v && first_on < 0) first_on = f;
    if (!v && first_on >= 0 && first_off < 0) first_off = f;
  }
  EXPECT_EQ(first_on, 17);
  EXPECT_EQ(first_off, 56);
}

TEST(IndicatorDriver, WritesOnlyChangesToTheFakeAndNeverAllocates) {
  FakeGpioOutputs out;
  ASSERT_EQ(out.Open({"/dev/gpiochip0", 3, 4, false, "hpe"}), GpioStatus::kOk);
  IndicatorDriver drv(&out, {});
  int64_t allocs = test::CountAllocations([&] {
    for (int f = 0; f < 300; ++f) {
      const TrackStatus ts = f < 100 ? TrackStatus::kNoPerson : (f < 200 ? TrackStatus::kSearching : TrackStatus::kTracking);
      ASSERT_EQ(drv.Update({f >= 220, ts, f * 33333}), GpioStatus::kOk);
    }
  });
  EXPECT_EQ(allocs, 0);
  EXPECT_TRUE(out.value(OutputLine::kLed));
  EXPECT_TRUE(out.value(OutputLine::kLooking));
  // LED: first write, on at 100 (searching), off/on blinks over 3.3 s (~6 changes), on at tracking.
  EXPECT_LE(out.writes(OutputLine::kLed), 10);
  EXPECT_EQ(out.writes(OutputLine::kLooking), 2);  // initial off, then on once
  FakeGpioOutputs same;
  EXPECT_EQ(same.Open({"/dev/gpiochip0", 3, 3, false, "hpe"}), GpioStatus::kInvalidArgument);
}

#if defined(HPE_GPIO_TEST_UMOCKDEV)
using test::UmockdevActive;
#define SKIP_WITHOUT_UMOCKDEV() \
  if (!UmockdevActive()) GTEST_SKIP() << "umockdev preload not active: the emulated gpiochip cannot run"

TEST(GpiodOutputs, RequestsBothLinesOnceAndFollowsTheLookingFlag) {
  SKIP_WITHOUT_UMOCKDEV();
  test::GpioChipEmulator chip;
  ASSERT_TRUE(chip.ok());
  GpiodOutputs out;
  ASSERT_EQ(out.Open({"/dev/gpiochip0", 2, 5, false, "hpe-test"}), GpioStatus::kOk);
  EXPECT_TRUE(chip.requested(2));
  EXPECT_TRUE(chip.requested(5));
  EXPECT_EQ(chip.consumer(2), "hpe-test");
  IndicatorDriver drv(&out, {200 * kMs, 500 * kMs, 1000 * kMs});
  auto looking_at = [](int f) { return (f >= 10 && f < 40 && f != 20) || f >= 80; };
  int changes = 0;
  bool prev = false;
  for (int f = 0; f < 120; ++f) {
    ASSERT_EQ(drv.Update({looking_at(f), TrackStatus::kTracking, f * 33333}), GpioStatus::kOk);
    EXPECT_EQ(chip.value(2), drv.last().looking_line) << f;
    EXPECT_TRUE(chip.value(5));  // tracking: LED on
    if (f == 16) {
      EXPECT_FALSE(chip.value(2));
    }
    if (f == 17) {
      EXPECT_TRUE(chip.value(2));
    }
    if (f == 55) {
      EXPECT_TRUE(chip.value(2));
    }
    if (f == 20) {
      EXPECT_TRUE(chip.value(2));
    }
    if (f == 56) {
      EXPECT_FALSE(chip.value(2));
    }
    changes += drv.last().looking_line != prev;
    prev = drv.last().looking_line;
  }
  EXPECT_EQ(changes, 3);                // on at 17, off at 56, on at 87
  EXPECT_EQ(chip.writes(2), 1 + 3);     // the first write, then one per change
  EXPECT_EQ(chip.requests(2), 1);       // requested at start-up only
  EXPECT_EQ(chip.requests(5), 1);
  out.Close();
}

TEST(GpiodOutputs, LedBlinksOnTheChipWhileSearching) {
  SKIP_WITHOUT_UMOCKDEV();
  test::GpioChipEmulator chip;
  ASSERT_TRUE(chip.ok());
  GpiodOutputs out;
  ASSERT_EQ(out.Open({"/dev/gpiochip0", -1, 1, false, "hpe"}), GpioStatus::kOk);
  IndicatorDriver drv(&out, {});
  ASSERT_EQ(drv.Update({false, TrackStatus::kNoPerson, 0}), GpioStatus::kOk);
  EXPECT_FALSE(chip.value(1));
  for (int64_t t = 0; t < 2000; t += 50) {
    ASSERT_EQ(drv.Update({false, TrackStatus::kSearching, (1000 + t) * kMs}), GpioStatus::kOk);
    EXPECT_EQ(chip.value(1), (t % 1000) < 500) << t;
  }
  EXPECT_EQ(chip.writes(1), 1 + 4);  // first write, then on/off/on/off edges after the start
  EXPECT_FALSE(chip.requested(0));
}

TEST(GpiodOutputs, ClearErrorsForMissingChipLineAndBusyLine) {
  SKIP_WITHOUT_UMOCKDEV();
  test::GpioChipEmulator chip;
  ASSERT_TRUE(chip.ok());
  chip.MarkBusy(6);
  GpiodOutputs out;
  EXPECT_EQ(out.Open({"/dev/gpiochip7", 1, 2, false, "hpe"}), GpioStatus::kNoChip);
  EXPECT_EQ(out.Open({"/dev/gpiochip0", 9, 2, false, "hpe"}), GpioStatus::kNoLine);
  EXPECT_EQ(out.Open({"/dev/gpiochip0", 1, 6, false, "hpe"}), GpioStatus::kBusy);
  EXPECT_EQ(out.Open({"/dev/gpiochip0", 1, 1, false, "hpe"}), GpioStatus::kInvalidArgument);
  EXPECT_EQ(out.Set(OutputLine::kLed, true), GpioStatus::kNotOpen);
}
#endif

}  // namespace
}  // namespace hpe::hal
