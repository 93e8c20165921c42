// SVS .ini parser and writer (tools/lib/calib/svs_ini.h).
#include "tools/lib/calib/svs_ini.h"

#include <gtest/gtest.h>

#include <span>
#include <string>
#include <vector>

#include "engine/core/blob.h"
#include "engine/core/crc32.h"
#include "engine/stereo/calibration.h"
#include "tools/common/blob_file.h"
#include "tools/lib/calib/remap.h"

namespace hpe::calib {
namespace {

// A realistic file as a Videre 640x480 head stores it (HAL-NOTES section 2
// typical values): comments, indented matrix rows, %e numbers.
const char kRealistic[] =
    "# SVS Engine v 4.4 Stereo Camera Parameter File\n"
    "\n"
    "\n"
    "[image]\n"
    "max_linelen 640\n"
    "max_lines 480\n"
    "max_decimation 1\n"
    "max_binning 2\n"
    "max_framediv 1\n"
    "gamma 0.850000\n"
    "color_right 0\n"
    "color 0\n"
    "ix 0\n"
    "iy 0\n"
    "vergence 0.000000\n"
    "rectified 0\n"
    "width 640\n"
    "height 480\n"
    "linelen 640\n"
    "lines 480\n"
    "decimation 1\n"
    "binning 1\n"
    "framediv 0\n"
    "subwindow 0\n"
    "have_rect 1\n"
    "autogain 0\n"
    "autoexposure 0\n"
    "gain 30\n"
    "exposure 80\n"
    "\n"
    "[stereo]\n"
    "convx 7\n"
    "convy 7\n"
    "corrxsize 11\n"
    "corrysize 11\n"
    "thresh 12\n"
    "unique 10\n"
    "lr 1\n"
    "specklediff 8\n"
    "specklesize 100\n"
    "ndisp 64\n"
    "dpp 16\n"
    "offx 0\n"
    "offy 0\n"
    "frame 1.000000\n"
    "\n"
    "[external]\n"
    "Tx -88.981234\n"
    "Ty 0.153871\n"
    "Tz -0.347210\n"
    "Rx 0.002012\n"
    "Ry -0.004301\n"
    "Rz 0.001288\n"
    "\n"
    "[left camera]\n"
    "pwidth 640\n"
    "pheight 480\n"
    "dpx 0.006000\n"
    "dpy 0.006000\n"
    "sx 1.000000\n"
    "Cx 318.421906\n"
    "Cy 241.734802\n"
    "f 514.862854\n"
    "fy 515.308044\n"
    "alpha 0.000000\n"
    "kappa1 -0.162314\n"
    "kappa2 0.151420\n"
    "kappa3 0.000000\n"
    "tau1 0.000410\n"
    "tau2 -0.000270\n"
    "proj\n"
    "  5.150000e+02 0.000000e+00 3.202534e+02 0.000000e+00\n"
    "  0.000000e+00 5.150000e+02 2.403150e+02 0.000000e+00\n"
    "  0.000000e+00 0.000000e+00 1.000000e+00 0.000000e+00\n"
    "rect\n"
    "  9.999972e-01 6.012643e-04 2.299667e-03\n"
    "  -5.987343e-04 9.999992e-01 -1.100689e-03\n"
    "  -2.300327e-03 1.099309e-03 9.999968e-01\n"
    "\n"
    "[right camera]\n"
    "pwidth 640\n"
    "pheight 480\n"
    "dpx 0.006000\n"
    "dpy 0.006000\n"
    "sx 1.000000\n"
    "Cx 322.074310\n"
    "Cy 238.912201\n"
    "f 516.121887\n"
    "fy -1\n"
    "alpha 0.000000\n"
    "kappa1 -0.158109\n"
    "kappa2 0.147203\n"
    "kappa3 0.000000\n"
    "tau1 -0.000190\n"
    "tau2 0.000120\n"
    "proj\n"
    "  5.150000e+02 0.000000e+00 3.202534e+02 -4.582536e+04\n"
    "  0.000000e+00 5.150000e+02 2.403150e+02 0.000000e+00\n"
    "  0.000000e+00 0.000000e+00 1.000000e+00 0.000000e+00\n"
    "rect\n"
    "  9.999978e-01 -6.990994e-04 -2.000313e-03\n"
    "  7.008994e-04 9.999994e-01 8.992992e-04\n"
    "  1.999683e-03 -9.006992e-04 9.999976e-01\n"
    "\n"
    "[global]\n"
    "GTx 0.000000\n"
    "GTy 0.000000\n"
    "GTz 0.000000\n"
    "GRx 0.000000\n"
    "GRy 0.000000\n"
    "GRz 0.000000\n";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test bug: '" << from << "' not in the file";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// Deletes the section starting with `header` up to the next blank line.
std::string DropSection(std::string text, const std::string& header) {
  const size_t a = text.find(header);
  EXPECT_NE(a, std::string::npos);
  const size_t b = text.find("\n\n", a);
  return text.erase(a, b - a + 2);
}

// The example rig's calibration blobs (640x480 and scaled to 320x240) and the example .ini text,
// as hpe calib made them before its geometry moved onto Eigen (7d4d50c; size and CRC-32 of the whole
// file): the bytes must not change. The blobs are the same on aarch64 (checked under qemu); the .ini
// text prints doubles to 17 digits, whose last digits differ there (libm): checked on x86-64.
TEST(CalibSvsIni, ExampleBlobsKeepTheirBytes) {
  const struct {
    int width, height;
    size_t size;
    uint32_t crc;
  } cases[] = {{640, 480, 2457656, 0x473f1dbcu}, {320, 240, 614456, 0xa2281758u}};
  for (const auto& c : cases) {
    SvsIni ini = ExampleSvsIni();
    if (c.width != ini.width) {
      ASSERT_TRUE(ScaleSvsIni(&ini, c.width, c.height));
    }
    CalibrationPayload payload;
    std::string err;
    ASSERT_TRUE(BuildCalibration(ini, false, 640, 480, &payload, &err)) << err;
    const std::vector<uint8_t> blob = tools::MakeBlob(BlobKind::kCalibration, stereo::kCalibrationPayloadVersion,
                                                      EncodeCalibrationPayload(payload));
    EXPECT_EQ(blob.size(), c.size) << c.width;
    EXPECT_EQ(Crc32(std::span<const uint8_t>(blob)), c.crc) << c.width;
  }
#if defined(__x86_64__)
  const std::string text = WriteSvsIni(ExampleSvsIni());
  EXPECT_EQ(text.size(), 1332u);
  EXPECT_EQ(Crc32(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(text.data()), text.size())), 0x8efc1d3au);
#endif
}

// A calibration whose rectified view comes mostly from outside the camera's
// image (a radial distortion far too large) is refused with its numbers; the
// example camera's maps come from inside (issue 13: senseless calibrations).
TEST(CalibSvsIni, RefusesMapsThatLeaveTheImage) {
  SvsIni ini = ExampleSvsIni();
  CalibrationPayload payload;
  std::string err;
  ASSERT_TRUE(BuildCalibration(ini, false, 640, 480, &payload, &err)) << err;
  ini.left.kappa1 = 40.0;
  EXPECT_FALSE(BuildCalibration(ini, false, 640, 480, &payload, &err));
  EXPECT_NE(err.find("the left rectified image comes only"), std::string::npos) << err;
  EXPECT_NE(err.find("kappa1 40"), std::string::npos) << err;
  EXPECT_NE(err.find("not a calibration of this camera"), std::string::npos) << err;
}

TEST(CalibSvsIni, AcceptsRealisticFile) {
  SvsIni ini;
  std::string err;
  std::vector<std::string> warnings;
  ASSERT_TRUE(ParseSvsIni(kRealistic, &ini, &err, &warnings)) << err;
  EXPECT_TRUE(warnings.empty());
  EXPECT_EQ(ini.version, "4.4");
  EXPECT_EQ(ini.width, 640);
  EXPECT_EQ(ini.height, 480);
  EXPECT_FALSE(ini.rectified);
  EXPECT_DOUBLE_EQ(ini.image.at("gamma"), 0.85);
  EXPECT_DOUBLE_EQ(ini.stereo.at("ndisp"), 64);
  EXPECT_DOUBLE_EQ(ini.stereo.at("corrxsize"), 11);
  EXPECT_DOUBLE_EQ(ini.Tx, -88.981234);
  EXPECT_DOUBLE_EQ(ini.left.f, 514.862854);
  EXPECT_DOUBLE_EQ(ini.left.FocalY(), 515.308044);
  EXPECT_DOUBLE_EQ(ini.right.FocalY(), 516.121887);  // fy -1 -> f
  EXPECT_DOUBLE_EQ(ini.left.kappa1, -0.162314);
  EXPECT_DOUBLE_EQ(ini.right.kappa2, 0.147203);
  EXPECT_DOUBLE_EQ(ini.left.Cx, 318.421906);
  EXPECT_DOUBLE_EQ(ini.right.proj[0][3], -4.582536e+04);
  EXPECT_DOUBLE_EQ(ini.left.rect[1][0], -5.987343e-04);
  EXPECT_TRUE(ini.has_global);
  // Baseline from the right proj agrees with -Tx to a few micrometres.
  EXPECT_NEAR(-ini.right.proj[0][3] / ini.right.proj[0][0], -ini.Tx, 0.005);
}

TEST(CalibSvsIni, DefaultsCrLfNulPaddingAndCaseInsensitiveSections) {
  std::string text = kRealistic;
  text = Replace(text, "[left camera]", "[Left Camera]");
  text = Replace(text, "[stereo]", "[STEREO]");
  text = Replace(text, "kappa3 0.000000\ntau1 0.000410\ntau2 -0.000270\n", "");  // defaults 0
  text = Replace(text, "fy 515.308044\n", "");                                     // default -1
  std::string crlf;
  for (char c : text) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  crlf += std::string(64, '\0');  // the camera's register block is NUL-padded
  SvsIni ini;
  std::string err;
  ASSERT_TRUE(ParseSvsIni(crlf, &ini, &err)) << err;
  EXPECT_EQ(ini.left.fy, -1);
  EXPECT_DOUBLE_EQ(ini.left.FocalY(), ini.left.f);
  EXPECT_EQ(ini.left.kappa3, 0);
  EXPECT_EQ(ini.left.tau1, 0);
  EXPECT_EQ(ini.left.tau2, 0);
  EXPECT_DOUBLE_EQ(ini.stereo.at("frame"), 1.0);
}

TEST(CalibSvsIni, OptionalSectionsDefault) {
  std::string text = DropSection(DropSection(kRealistic, "[stereo]"), "[image]");
  text = Replace(text, "[external]", "[image]\nwidth 640\nheight 480\n\n[external]");
  text = text.substr(0, text.find("\n[global]") + 1);
  SvsIni ini;
  std::string err;
  ASSERT_TRUE(ParseSvsIni(text, &ini, &err)) << err;
  EXPECT_DOUBLE_EQ(ini.stereo.at("frame"), 1.0);
  EXPECT_DOUBLE_EQ(ini.image.at("gamma"), 0.85);
  EXPECT_FALSE(ini.has_global);
}

TEST(CalibSvsIni, RectifiedFileMayOmitRect) {
  std::string text = Replace(kRealistic, "rectified 0", "rectified 1");
  const size_t a = text.find("rect\n  9.999972e-01");
  text.erase(a, text.find("\n\n", a) - a + 1);
  SvsIni ini;
  std::string err;
  ASSERT_TRUE(ParseSvsIni(text, &ini, &err)) << err;
  EXPECT_TRUE(ini.rectified);
  EXPECT_EQ(ini.left.rect[0][0], 1);
  EXPECT_EQ(ini.left.rect[0][1], 0);
}

TEST(CalibSvsIni, UnknownKeysAndSectionsWarnWithTheirLine) {
  std::string text = Replace(kRealistic, "gain 30\n", "gain 30\nshutter_mode fast\n");
  text += "\n[vendor]\nserial 1234\n";
  SvsIni ini;
  std::string err;
  std::vector<std::string> warnings;
  ASSERT_TRUE(ParseSvsIni(text, &ini, &err, &warnings)) << err;
  ASSERT_EQ(warnings.size(), 2u);
  const std::string all = warnings[0] + "\n" + warnings[1];
  EXPECT_NE(all.find("line 29: [image] unknown key 'shutter_mode' ignored"), std::string::npos) << all;
  EXPECT_NE(all.find("line 114: unknown section [vendor] skipped"), std::string::npos) << all;
  EXPECT_EQ(ini.unknown.at("image/shutter_mode"), "fast");
}

TEST(CalibSvsIni, WriterRoundTrips) {
  const SvsIni a = ExampleSvsIni();
  const std::string text = WriteSvsIni(a);
  SvsIni b;
  std::string err;
  ASSERT_TRUE(ParseSvsIni(text, &b, &err)) << err << "\n" << text;
  EXPECT_TRUE(a == b);
  SvsIni c;
  ASSERT_TRUE(ParseSvsIni(kRealistic, &c, &err)) << err;
  SvsIni d;
  ASSERT_TRUE(ParseSvsIni(WriteSvsIni(c), &d, &err)) << err;
  EXPECT_TRUE(c == d);
}

struct BadCase {
  const char* name;
  std::string text;
  const char* message;  // expected substring of the error
};

std::vector<BadCase> BadCases() {
  const std::string t = kRealistic;
  std::string no_rows = t.substr(0, t.find("rect\n  9.999978e-01")) + "rect\n  1 0 0\n  0 1 0\n";
  return {
      {"empty", "", "empty file"},
      {"not_svs", "[image]\nwidth 640\n", "line 1: not an SVS calibration file"},
      {"bad_version", Replace(t, "v 4.4", "v four"), "line 1: SVS version after 'v' must be X.Y"},
      {"old_version", Replace(t, "v 4.4", "v 1.9"), "line 1: SVS version 1.9 is older than 2.1"},
      {"missing_left", DropSection(t, "[left camera]"), "missing required section [left camera]"},
      {"missing_image", DropSection(t, "[image]"), "missing required section [image]"},
      {"missing_external", DropSection(t, "[external]"), "missing required section [external]"},
      {"missing_f", Replace(t, "f 516.121887\n", ""), "[right camera] (line 80): missing required field 'f'"},
      {"missing_cx", Replace(t, "Cx 318.421906\n", ""), "[left camera] (line 55): missing required field 'Cx'"},
      {"missing_width", Replace(t, "width 640\n", ""), "[image] (line 4): missing required field 'width'"},
      {"missing_proj", Replace(t, "proj\n  5.150000e+02 0.000000e+00 3.202534e+02 0.000000e+00\n"
                                  "  0.000000e+00 5.150000e+02 2.403150e+02 0.000000e+00\n"
                                  "  0.000000e+00 0.000000e+00 1.000000e+00 0.000000e+00\n", ""),
       "[left camera] (line 55): missing required matrix 'proj'"},
      {"missing_rect", Replace(t, "rect\n  9.999972e-01 6.012643e-04 2.299667e-03\n"
                                  "  -5.987343e-04 9.999992e-01 -1.100689e-03\n"
                                  "  -2.300327e-03 1.099309e-03 9.999968e-01\n", ""),
       "missing required matrix 'rect'"},
      {"proj_short_row", Replace(t, "  0.000000e+00 5.150000e+02 2.403150e+02 0.000000e+00\n",
                                 "  0.000000e+00 5.150000e+02 2.403150e+02\n"),
       "line 73: [left camera] proj row 2 has 3 numbers, expected 4"},
      {"rect_long_row", Replace(t, "  9.999972e-01 6.012643e-04 2.299667e-03\n",
                                "  9.999972e-01 6.012643e-04 2.299667e-03 0\n"),
       "line 76: [left camera] rect row 1 has 4 numbers, expected 3"},
      {"matrix_not_number", Replace(t, "-5.987343e-04 9.999992e-01", "-5.987343e-04 x9.99"),
       "line 77: [left camera] rect row 2: 'x9.99' is not a finite number"},
      {"matrix_rows_missing", no_rows, "[right camera] rect: row 3 of 3 missing (end of file)"},
      {"matrix_row_blank", Replace(t, "rect\n  9.999972e-01", "rect\n\n  9.999972e-01"),
       "line 76: [left camera] rect: row 1 of 3 missing (blank line)"},
      {"matrix_value_on_line", Replace(t, "proj\n  5.150000e+02 0.000000e+00 3.202534e+02 0.0",
                                       "proj 1\n  5.150000e+02 0.000000e+00 3.202534e+02 0.0"),
       "line 71: [left camera] proj takes no value"},
      {"width_zero", Replace(t, "width 640", "width 0"), "line 17: [image] width must be an integer in 1..16384"},
      {"width_huge", Replace(t, "width 640", "width 20000"), "line 17: [image] width must be an integer in 1..16384"},
      {"height_fraction", Replace(t, "height 480", "height 480.5"), "line 18: [image] height must be an integer"},
      {"negative_f", Replace(t, "f 514.862854", "f -514.862854"), "line 63: [left camera] f (focal length, pixels) must be positive"},
      {"zero_fy", Replace(t, "fy 515.308044", "fy 0"), "line 64: [left camera] fy must be positive or -1"},
      {"pwidth_zero", Replace(t, "pwidth 640", "pwidth 0"), "line 56: [left camera] pwidth must be an integer"},
      {"duplicate_section", t + "\n[image]\nwidth 640\n", "duplicate section [image] (first at line 4)"},
      {"duplicate_key", Replace(t, "Cy 238.912201\n", "Cy 238.912201\ncy 239\n"),
       "line 88: [right camera] cy given twice (first at line 87)"},
      {"entry_before_section", Replace(t, "\n\n[image]", "\nwidth 640\n[image]"), "line 3: entry 'width' before any [section]"},
      {"no_value", Replace(t, "kappa1 -0.162314", "kappa1"), "line 66: [left camera] 'kappa1' has no value"},
      {"trailing_junk", Replace(t, "f 514.862854", "f 514.862854 px"), "line 63: [left camera] f expects one number"},
      {"not_a_number", Replace(t, "Cy 241.734802", "Cy abc"), "line 62: [left camera] Cy: 'abc' is not a finite number"},
      {"nan", Replace(t, "Tx -88.981234", "Tx nan"), "line 48: [external] Tx: 'nan' is not a finite number"},
      {"rectified_two", Replace(t, "rectified 0", "rectified 2"), "line 16: [image] rectified must be an integer in 0..1"},
      {"rect_not_rotation", Replace(t, "  9.999972e-01 6.012643e-04", "  1.5 6.012643e-04"),
       "line 75: [left camera] rect is not a rotation matrix"},
      {"proj_not_projection", Replace(t, "  5.150000e+02 0.000000e+00 3.202534e+02 -4.582536e+04",
                                      "  -5.150000e+02 0.000000e+00 3.202534e+02 -4.582536e+04"),
       "[right camera] proj is not a projection"},
      {"unclosed_section", Replace(t, "[stereo]", "[stereo"), "line 31: section header '[stereo' has no closing ']'"},
      {"empty_section", Replace(t, "[stereo]", "[ ]"), "line 31: empty section name"},
      {"too_large", t + std::string(300 * 1024, '#'), "an SVS calibration file has at most 262144"},
  };
}

TEST(CalibSvsIni, RejectsEachMalformedVariantWithItsOwnMessage) {
  std::vector<std::string> messages;
  for (const BadCase& c : BadCases()) {
    SvsIni ini;
    std::string err;
    EXPECT_FALSE(ParseSvsIni(c.text, &ini, &err)) << c.name << " was accepted";
    EXPECT_NE(err.find(c.message), std::string::npos)
        << c.name << ": expected '" << c.message << "', got '" << err << "'";
    messages.push_back(err);
  }
  // Every variant gets a message of its own.
  for (size_t i = 0; i < messages.size(); ++i) {
    for (size_t j = i + 1; j < messages.size(); ++j) {
      if (std::string(BadCases()[i].message) != BadCases()[j].message) {
        EXPECT_NE(messages[i], messages[j]) << BadCases()[i].name << " vs " << BadCases()[j].name;
      }
    }
  }
}

TEST(CalibSvsIni, EveryPrefixIsRefusedOrParsedWithoutCrashing) {
  const std::string t = kRealistic;
  int accepted = 0;
  for (size_t n = 0; n < t.size(); n += 7) {
    SvsIni ini;
    std::string err;
    if (ParseSvsIni(t.substr(0, n), &ini, &err)) {
      ++accepted;
    } else {
      EXPECT_FALSE(err.empty());
    }
  }
  EXPECT_LT(accepted, 40);  // only prefixes ending inside [global] parse
}

}  // namespace
}  // namespace hpe::calib
