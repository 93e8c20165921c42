// hpe synth: synthetic stereo head sequences with exact ground truth.
#include <cstdio>
#include <filesystem>
#include <string>

#include "hal/clock/clock.h"
#include "tools/common/cli.h"
#include "tools/hpe/commands.h"
#include "tools/synth/dataset.h"

namespace hpe::tools {
namespace {

hal::ClockPosix g_clock;  // the clock of hal/clock

}  // namespace

int RunSynth(int argc, char** argv) {
  std::string out, size = "320x240", lighting = "daylight", scenario = "portrait", preset;
  int64_t seed = 1, persons = 1, frames = 100, jobs = 1;
  double baseline = 90, focal = 0, fps = 15, tilt_range = 60;
  bool no_mask = false, no_noise = false, quiet = false;
  cli::Args args("hpe synth", "-o DIR [options]",
                 "Renders synthetic stereo sequences of parametric people in a textured room, with exact\n"
                 "head pose, head position, disparity and head mask, into a dataset directory.");
  args.Option("--output", "DIR", "dataset directory to write (created)", &out);
  args.Alias("-o", "--output");
  args.Option("--seed", "N", "seed: the same command gives the same bytes", &seed, 0, INT64_MAX);
  args.Option("--persons", "N", "number of distinct persons", &persons, 1, 10000);
  int64_t first_person = 0;
  args.Option("--first-person", "ID", "person ids start here (disjoint persons for training and test sets)",
              &first_person, 0, 1000000);
  args.Option("--frames", "N", "frames per person and lighting", &frames, 1, 1000000);
  int64_t empty = 0;
  args.Option("--empty", "N", "the room alone for N frames before and after each person's frames (person -1)",
              &empty, 0, 100000);
  args.Option("--size", "WxH", "320x240 or 640x480", &size);
  args.Option("--lighting", "L", "daylight, lamp or both", &lighting);
  args.Option("--scenario", "S", "portrait (seated, near, angles peaked at 0) or robot (walking, uniform angles)",
              &scenario);
  args.Option("--preset", "NAME", "demo: 640x480, 8 frames of the room, 60 of one person turning left, right, up, down, walking closer, 8 of the room",
              &preset);
  args.Option("--jobs", "N", "worker threads", &jobs, 1, 64);
  args.Option("--baseline", "MM", "stereo baseline in mm", &baseline, 10, 1000);
  args.Option("--focal", "PX", "focal length in pixels (0: 515 at 640 wide, scaled)", &focal, 0, 10000);
  args.Option("--fps", "HZ", "frame rate for time_us", &fps, 1, 240);
  args.Option("--tilt-range", "DEG", "robot scenario: tilt uniform in +-DEG", &tilt_range, 0, 90);
  args.Flag("--no-mask", "do not write the head masks", &no_mask);
  int64_t preview = -1;
  args.Option("--preview", "FRAME", "also write DIR/preview.png: stereo pair, disparity and colour of FRAME", &preview,
              -1, INT64_MAX);
  bool distort = false;
  args.Flag("--distort", "lens distortion + vertical misalignment in the images; calib.ini undoes them, "
            "calib_rectified.ini is the ideal pair; ground truth stays rectified", &distort);
  bool raw = false;
  args.Flag("--raw", "also write raw/NNNNNN.raw: Videre-style interlaced GRBG (byte 2i right, 2i+1 left)", &raw);
  args.Flag("--no-noise", "noise-free sensor (for tests)", &no_noise);
  std::string mesh, texture;
  args.Option("--mesh", "FILE.glb", "real head scan (glTF binary) instead of the parametric head", &mesh);
  args.Option("--texture", "FILE", "colour texture of --mesh (JPEG or PPM)", &texture);
  int64_t portraits = 0;
  args.Option("--portraits", "N", "instead: write DIR/portraits_{daylight,lamp}.png, close-ups of N persons", &portraits,
              0, 100);
  args.Flag("--quiet", "no progress bar", &quiet);
  args.Epilog(
      "Angles: degrees; pan > 0 = face turned toward image right, tilt > 0 = looking up, roll > 0 = top of\n"
      "the head toward image right. Head centre x_mm, y_mm, z_mm in the left camera frame (x right, y down,\n"
      "z forward). Disparity PFM: pixels, +inf invalid, x_right = x_left - d.");
  if (auto rc = args.Parse(argc, argv)) return *rc;
  if (out.empty()) return args.UsageError("missing -o DIR");

  if (portraits > 0) {  // the contact sheets only
    std::string err;
    std::error_code ec;
    std::filesystem::create_directories(out, ec);
    for (auto lk : {synth::LightingKind::kDaylight, synth::LightingKind::kLamp}) {
      const std::string path = out + (lk == synth::LightingKind::kLamp ? "/portraits_lamp.png" : "/portraits_daylight.png");
      if (!synth::WritePortraitSheet(path, static_cast<uint64_t>(seed), static_cast<int>(portraits), lk, 128, &err, mesh,
                                       texture)) {
        std::fprintf(stderr, "hpe synth: %s\n", err.c_str());
        return cli::kExitFailure;
      }
      std::printf("%s\n", path.c_str());
    }
    return cli::kExitOk;
  }
  synth::SynthOptions o;
  o.out_dir = out;
  o.seed = static_cast<uint64_t>(seed);
  o.persons = static_cast<int>(persons);
  o.first_person = static_cast<int>(first_person);
  o.frames = static_cast<int>(frames);
  o.empty_frames = static_cast<int>(empty);
  o.jobs = static_cast<int>(jobs);
  o.baseline = static_cast<float>(baseline);
  o.focal = static_cast<float>(focal);
  o.fps = static_cast<float>(fps);
  o.tilt_range = static_cast<float>(tilt_range);
  o.mask = !no_mask;
  o.noise = !no_noise;
  o.progress = !quiet;
  o.raw = raw;
  o.distort = distort;
  if (mesh.empty() != texture.empty()) return args.UsageError("--mesh and --texture go together");
  o.mesh_path = mesh;
  o.texture_path = texture;
  if (preset == "demo") {
    o.width = 640;
    o.height = 480;
    o.frames = 60;
    o.empty_frames = 8;
    o.persons = 1;
    o.scenario = synth::Scenario::kDemo;
    o.lightings = {synth::LightingKind::kDaylight};
  } else if (!preset.empty()) {
    return args.UsageError("unknown --preset '" + preset + "' (known: demo)");
  } else {
    int w = 0, h = 0;
    if (!cli::ParseSize(size, &w, &h) || !((w == 320 && h == 240) || (w == 640 && h == 480)))
      return args.UsageError("--size must be 320x240 or 640x480");
    o.width = w;
    o.height = h;
    if (lighting == "daylight") o.lightings = {synth::LightingKind::kDaylight};
    else if (lighting == "lamp") o.lightings = {synth::LightingKind::kLamp};
    else if (lighting == "both") o.lightings = {synth::LightingKind::kDaylight, synth::LightingKind::kLamp};
    else return args.UsageError("--lighting must be daylight, lamp or both");
    if (scenario == "portrait") o.scenario = synth::Scenario::kPortrait;
    else if (scenario == "robot") o.scenario = synth::Scenario::kRobot;
    else return args.UsageError("--scenario must be portrait or robot");
  }
  std::string error;
  int64_t n = 0;
  const int64_t t0 = g_clock.NowMicros();
  if (!synth::WriteDataset(o, &error, &n)) {
    std::fprintf(stderr, "hpe synth: %s\n", error.c_str());
    return cli::kExitFailure;
  }
  const double sec = (g_clock.NowMicros() - t0) * 1e-6;
  if (preview >= 0 && (preview >= n || !synth::WritePreview(out, preview, &error))) {
    std::fprintf(stderr, "hpe synth: preview: %s\n", preview >= n ? "no such frame" : error.c_str());
    return cli::kExitFailure;
  }
  std::printf("hpe synth: %lld frames (%dx%d) in %.2f s (%.1f frames/s, %d jobs) -> %s\n", static_cast<long long>(n),
              o.width, o.height, sec, sec > 0 ? n / sec : 0.0, o.jobs, out.c_str());
  return cli::kExitOk;
}

}  // namespace hpe::tools
