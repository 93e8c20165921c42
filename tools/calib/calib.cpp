// hpe calib: SVS .ini -> calibration blob (geometry + Q11.5 remap tables).
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "engine/core/blob.h"
#include "engine/core/crc32.h"
#include "engine/stereo/calibration.h"
#include "tools/common/blob_file.h"
#include "tools/lib/calib/remap.h"
#include "tools/lib/calib/svs_ini.h"
#include "tools/common/cli.h"
#include "tools/lib/engine/engine_setup.h"
#include "tools/common/image_io.h"
#include "tools/hpe/commands.h"

namespace hpe::tools {
namespace {

struct TableStats {
  double outside_percent = 0;  // entries with no in-image source pixel
  double max_shift_px = 0;     // largest |source - destination| over inside entries
};

TableStats Stats(const stereo::RemapTable& t) {
  TableStats s;
  if (!t.IsValid()) return s;
  int64_t outside = 0;
  const int32_t max_x = (t.width - 1) * stereo::kRemapOne, max_y = (t.height - 1) * stereo::kRemapOne;
  for (int32_t y = 0; y < t.height; ++y) {
    for (int32_t x = 0; x < t.width; ++x) {
      const int32_t sx = t.SourceX(x, y), sy = t.SourceY(x, y);
      if (sx < 0 || sy < 0 || sx > max_x || sy > max_y) {
        ++outside;
        continue;
      }
      const double dx = sx / 32.0 - x, dy = sy / 32.0 - y;
      s.max_shift_px = std::max(s.max_shift_px, std::sqrt(dx * dx + dy * dy));
    }
  }
  s.outside_percent = 100.0 * static_cast<double>(outside) / (static_cast<double>(t.width) * t.height);
  return s;
}

void PrintGeometry(const stereo::Calibration& c) {
  auto q16 = [](int32_t v) { return v / 65536.0; };
  std::printf("image:            %dx%d\n", c.width, c.height);
  std::printf("input:            %s%s\n", c.rectified_input ? "rectified by the camera (no tables)" : "raw (remap tables)",
              c.swap_inputs ? ", left/right streams swapped" : "");
  std::printf("focal length:     %.4f px\n", q16(c.focal_q16));
  std::printf("baseline:         %.3f mm\n", c.baseline_um / 1000.0);
  std::printf("principal point:  left (%.3f, %.3f) px, right x %.3f px\n", q16(c.cx_left_q16), q16(c.cy_q16),
              q16(c.cx_right_q16));
  const double doffs = q16(c.cx_left_q16) - q16(c.cx_right_q16);
  std::printf("depth at d=64 px: %.1f mm (Z = f*B/(d - %.3f))\n",
              q16(c.focal_q16) * c.baseline_um / 1000.0 / (64.0 - doffs), doffs);
  if (!c.rectified_input) {
    const TableStats l = Stats(c.left), r = Stats(c.right);
    std::printf("left table:       %.2f%% outside, max shift %.2f px\n", l.outside_percent, l.max_shift_px);
    std::printf("right table:      %.2f%% outside, max shift %.2f px\n", r.outside_percent, r.max_shift_px);
  }
}

int Check(const std::string& path) {
  std::vector<uint8_t> bytes;
  std::string err;
  if (!cli::ReadFile(path, &bytes, &err)) {
    std::fprintf(stderr, "hpe calib: %s\n", err.c_str());
    return cli::kExitFailure;
  }
  stereo::Calibration c;
  Refusal why;
  const Status st = stereo::ParseCalibrationBlob(bytes, &c, &why);
  if (st != Status::kOk) {
    std::fprintf(stderr, "hpe calib: %s is not a valid calibration blob for this engine (%dx%d): %s\n",
                 path.c_str(), kMaxImageWidth, kMaxImageHeight, tools::RefusalText(st, why).c_str());
    return cli::kExitFailure;
  }
  std::printf("file:             %s (%zu bytes, calibration payload v%u, crc verified)\n", path.c_str(),
              bytes.size(), stereo::kCalibrationPayloadVersion);
  PrintGeometry(c);
  return cli::kExitOk;
}

int Apply(const std::string& blob_path, const std::string& left_path, const std::string& right_path,
          const std::string& prefix) {
  std::vector<uint8_t> bytes;
  std::string err;
  if (!cli::ReadFile(blob_path, &bytes, &err)) {
    std::fprintf(stderr, "hpe calib: %s\n", err.c_str());
    return cli::kExitFailure;
  }
  stereo::Calibration c;
  Refusal why;
  const Status st = stereo::ParseCalibrationBlob(bytes, &c, &why);
  if (st != Status::kOk) {
    std::fprintf(stderr, "hpe calib: %s is not a valid calibration blob: %s\n", blob_path.c_str(),
                 tools::RefusalText(st, why).c_str());
    return cli::kExitFailure;
  }
  io::Image in[2], out[2];
  const std::string paths[2] = {left_path, right_path};
  for (int k = 0; k < 2; ++k) {
    if (!io::ReadPnm(paths[k], &in[k], &err, 1)) {
      std::fprintf(stderr, "hpe calib: %s\n", err.c_str());
      return cli::kExitFailure;
    }
    if (in[k].width != c.width || in[k].height != c.height) {
      std::fprintf(stderr, "hpe calib: %s is %dx%d, the calibration is for %dx%d\n", paths[k].c_str(), in[k].width,
                   in[k].height, c.width, c.height);
      return cli::kExitFailure;
    }
    out[k] = in[k];
  }
  const Status rs = stereo::RectifyStereo(c, ConstGrayView(in[0].pixels.data(), c.width, c.height),
                                          ConstGrayView(in[1].pixels.data(), c.width, c.height),
                                          GrayView(out[0].pixels.data(), c.width, c.height),
                                          GrayView(out[1].pixels.data(), c.width, c.height));
  if (rs != Status::kOk) {
    std::fprintf(stderr, "hpe calib: rectification failed: %s\n", StatusName(rs));
    return cli::kExitFailure;
  }
  const char* names[2] = {"-left.pgm", "-right.pgm"};
  for (int k = 0; k < 2; ++k) {
    if (!io::WritePnm(prefix + names[k], out[k], &err)) {
      std::fprintf(stderr, "hpe calib: %s\n", err.c_str());
      return cli::kExitFailure;
    }
    std::printf("wrote %s%s\n", prefix.c_str(), names[k]);
  }
  return cli::kExitOk;
}

}  // namespace

int RunCalib(int argc, char** argv) {
  std::string input, output, cpp, symbol = "hpe_calibration_blob", example;
  bool swap = false, check = false, apply = false;
  std::vector<std::string> rest;
  cli::Args args("hpe calib", "IN.ini|usb[:VID:PID] -o OUT.blob [--left-right-swap] [--cpp OUT.cpp] [--scale-to WxH]\n"
                 "       hpe calib --check BLOB\n"
                 "       hpe calib --apply BLOB LEFT.pgm RIGHT.pgm -o PREFIX",
                 "Reads an SVS calibration file (.ini) and writes the engine's calibration blob:\n"
                 "rectified geometry (focal length, baseline, principal point) in integers and\n"
                 "one Q11.5 remap table per camera for integer bilinear rectification (none when\n"
                 "the file says 'rectified 1'). With --check, parses a blob as the engine does\n"
                 "and prints its geometry. With --apply, rectifies a stereo pair through a blob\n"
                 "with the engine (PREFIX-left.pgm, PREFIX-right.pgm). INPUT usb or usb:VID:PID\n"
                 "reads the SVS text the stereo camera stores (as hpe run --source usb does).");
  args.Positional("INPUT", "the SVS .ini, or usb[:VID:PID] for the camera's own (or the blob, with --check)", &input,
                  false);
  std::string save_text;
  int32_t usb_w = 640, usb_h = 480;
  args.Option("--save-text", "FILE", "with INPUT usb: also keep the camera's SVS text in FILE", &save_text);
  args.Size("--usb-size", "with INPUT usb: the frame size to open the camera with", &usb_w, &usb_h, 1, 16384);
  args.Option("--output", "FILE", "the calibration blob to write", &output);
  args.Alias("-o", "--output");
  args.Flag("--left-right-swap",
            "the camera sends the left imager on the stream its driver calls right: "
            "the engine exchanges the inputs before rectifying",
            &swap);
  args.Option("--cpp", "FILE", "also write the blob as C++ source to link into the firmware", &cpp);
  args.Option("--symbol", "NAME", "C++ symbol for --cpp", &symbol);
  int32_t scale_w = 0, scale_h = 0;
  args.Size("--scale-to", "rescale the calibration to another image size first (e.g. 320x240 from a 640x480 file)",
            &scale_w, &scale_h, 1, 16384);
  args.Flag("--check", "parse INPUT as a calibration blob and print its geometry", &check);
  args.Flag("--apply", "rectify LEFT.pgm RIGHT.pgm (the camera's streams) through the blob INPUT", &apply);
  args.Rest(&rest);
  args.Option("--write-example", "FILE",
              "write a realistic 640x480 SVS .ini (f 515 px, baseline 89 mm) to FILE and exit", &example);
  args.Epilog("exit codes: 0 success, 1 bad input file or write failure, 2 bad usage");
  if (auto rc = args.Parse(argc, argv)) return *rc;
  if (!IsCIdentifier(symbol)) return args.UsageError("--symbol must be a C identifier (not a keyword): " + symbol);

  const bool scale = args.Given("--scale-to");
  if (!example.empty()) {
    calib::SvsIni ex = calib::ExampleSvsIni();
    if (scale_w > 0 && !calib::ScaleSvsIni(&ex, scale_w, scale_h)) {
      return args.UsageError("--scale-to must be 1..16384 on each side");
    }
    const std::string text = calib::WriteSvsIni(ex);
    std::string err;
    if (!cli::WriteFileAtomic(example, text.data(), text.size(), &err)) {
      std::fprintf(stderr, "hpe calib: %s\n", err.c_str());
      return cli::kExitFailure;
    }
    if (input.empty()) return cli::kExitOk;
  }
  if (input.empty()) return args.UsageError("missing argument INPUT");
  if (apply) {
    if (rest.size() != 2 || output.empty() || check || swap || !cpp.empty() || scale) {
      return args.UsageError("--apply takes BLOB LEFT.pgm RIGHT.pgm -o PREFIX");
    }
    return Apply(input, rest[0], rest[1], output);
  }
  if (!rest.empty()) return args.UsageError("unexpected argument '" + rest[0] + "'");
  if (check) {
    if (!output.empty() || !cpp.empty() || swap || scale) {
      return args.UsageError("--check takes only the blob to check");
    }
    return Check(input);
  }
  if (output.empty()) return args.UsageError("needs -o OUT.blob");

  calib::SvsIni ini;
  std::string err;
  std::vector<std::string> warnings;
  cli::OutputSet outputs;  // -o, --cpp, --save-text: all or none
  uint16_t vid = 0, pid = 0;
  const bool from_camera = input.rfind("usb", 0) == 0 && access(input.c_str(), F_OK) != 0;
  if (from_camera) {
    if (!ParseUsbSource(input, &vid, &pid)) return args.UsageError(input + ": the camera is usb or usb:VID:PID");
    hal::UsbCameraConfig uc;
    uc.vendor_id = vid;
    uc.product_id = pid;
    uc.format = {usb_w, usb_h};
    hal::UsbCamera cam(uc);
    const hal::CameraStatus cs = cam.Open();
    if (cs != hal::CameraStatus::kOk) {
      std::fprintf(stderr, "hpe calib: the USB camera cannot be opened: %s\n", hal::CameraStatusName(cs));
      return cli::kExitFailure;
    }
    std::vector<uint8_t> text;
    const bool got = ReadCameraCalibration(&cam, &text, &err);
    cam.Close();
    if (!got) {
      std::fprintf(stderr, "hpe calib: %s\n", err.c_str());
      return cli::kExitFailure;
    }
    if (!save_text.empty() && !outputs.Add(save_text, text, &err)) {
      std::fprintf(stderr, "hpe calib: %s\n", err.c_str());
      return cli::kExitFailure;
    }
    if (!calib::ParseSvsIni(std::string(text.begin(), text.end()), &ini, &err, &warnings)) {
      std::fprintf(stderr, "hpe calib: the camera's calibration: %s\n", err.c_str());
      return cli::kExitFailure;
    }
    input = "the camera's calibration";
  } else if (!save_text.empty() || args.Given("--usb-size")) {
    return args.UsageError("--save-text and --usb-size are for INPUT usb");
  } else if (!calib::ReadSvsIni(input, &ini, &err, &warnings)) {
    std::fprintf(stderr, "hpe calib: %s\n", err.c_str());
    return cli::kExitFailure;
  }
  for (const std::string& w : warnings) std::fprintf(stderr, "hpe calib: warning: %s: %s\n", input.c_str(), w.c_str());
  if (scale_w > 0 && !calib::ScaleSvsIni(&ini, scale_w, scale_h)) {
    return args.UsageError("--scale-to must be 1..16384 on each side");
  }
  calib::CalibrationPayload payload;
  if (!calib::BuildCalibration(ini, swap, kMaxImageWidth, kMaxImageHeight, &payload, &err)) {
    std::fprintf(stderr, "hpe calib: %s: %s\n", input.c_str(), err.c_str());
    return cli::kExitFailure;
  }
  const std::vector<uint8_t> bytes = calib::EncodeCalibrationPayload(payload);
  if (bytes.empty()) {
    std::fprintf(stderr, "hpe calib: %s: a geometry value does not fit the blob's integer fields\n", input.c_str());
    return cli::kExitFailure;
  }
  const std::vector<uint8_t> blob = MakeBlob(BlobKind::kCalibration, stereo::kCalibrationPayloadVersion, bytes);
  stereo::Calibration parsed;
  const Status st = stereo::ParseCalibrationBlob(blob, &parsed);
  if (st != Status::kOk) {  // cannot happen: the encoder and the parser disagree
    std::fprintf(stderr, "hpe calib: internal error: the engine refuses the blob: %s\n", StatusName(st));
    return cli::kExitFailure;
  }
  if (!outputs.Add(output, blob, &err)) {
    std::fprintf(stderr, "hpe calib: %s\n", err.c_str());
    return cli::kExitFailure;
  }
  if (!cpp.empty()) {
    const std::string src = BlobToCpp(blob, symbol, input);
    if (!outputs.Add(cpp, std::vector<uint8_t>(src.begin(), src.end()), &err)) {
      std::fprintf(stderr, "hpe calib: %s\n", err.c_str());
      return cli::kExitFailure;
    }
  }
  if (!outputs.Commit(&err)) {  // every output or none
    std::fprintf(stderr, "hpe calib: %s\n", err.c_str());
    return cli::kExitFailure;
  }
  std::printf("wrote:            %s (%zu bytes, crc32 0x%08x)\n", output.c_str(), blob.size(),
              Crc32(std::span<const uint8_t>(bytes)));
  PrintGeometry(parsed);
  return cli::kExitOk;
}

}  // namespace hpe::tools
