// hpe synth: synthetic stereo head sequences with exact ground truth.
#include <algorithm>
#include <cstdio>
#include <cstring>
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
  // The options write straight into SynthOptions (its defaults are the command's); the float
  // ones through doubles, as before (the demo's bytes depend on these values).
  synth::SynthOptions o;
  std::string preset;
  double baseline = 90, focal = 0, fps = 15, tilt_range = 60;
  bool no_mask = false, no_noise = false, quiet = false, force = false;
  cli::Args args("hpe synth", "-o DIR [options]",
                 "Renders synthetic stereo sequences of parametric people in a textured room, with exact\n"
                 "head pose, head position, disparity and head mask, into a dataset directory.");
  args.Option("--output", "DIR", "dataset directory to write (created)", &o.out_dir);
  args.Alias("-o", "--output");
  args.Option("--seed", "N", "seed: the same command gives the same bytes", &o.seed, 0,
              static_cast<uint64_t>(INT64_MAX));
  args.Option("--persons", "N", "number of distinct persons", &o.persons, 1, 10000);
  args.Option("--first-person", "ID", "person ids start here (disjoint persons for training and test sets)",
              &o.first_person, 0, 1000000);
  args.Option("--frames", "N", "frames per person and lighting", &o.frames, 1, 1000000);
  args.Option("--empty", "N", "the room alone for N frames before and after each person's frames (person -1)",
              &o.empty_frames, 0, 100000);
  args.Size("--size", "320x240 or 640x480 (--preset demo: 640x480 unless given)", &o.width, &o.height, 1, 100000);
  args.Choice("--lighting", "daylight, the warm side lamp, or both (each frame under each)", &o.lightings,
              {{"daylight", {synth::LightingKind::kDaylight}},
               {"lamp", {synth::LightingKind::kLamp}},
               {"both", {synth::LightingKind::kDaylight, synth::LightingKind::kLamp}}});
  args.Choice("--scenario", "portrait (seated, near, angles peaked at 0) or robot (walking, uniform angles)",
              &o.scenario, {{"portrait", synth::Scenario::kPortrait}, {"robot", synth::Scenario::kRobot}});
  args.Choice("--preset", "demo: 640x480 (or --size 320x240), 8 frames of the room, 60 of one person turning left, right, up, down, "
              "walking closer, 8 of the room", &preset, {"demo"});
  args.Choice("--people", "classic (the first datasets' people, unchanged) or real (also open V collars, "
              "turtlenecks, short sleeves, skin-coloured shirts, caps, beanies, long hair in front of the shoulders, "
              "30 % beards)", &o.people, {{"classic", synth::PeopleKind::kClassic}, {"real", synth::PeopleKind::kReal}});
  std::string distance;
  args.Option("--distance", "MIN:MAX", "portrait and robot: neck distance from the camera in mm (default portrait "
              "1300:2200, with --people real 600:1300; robot 1100:3000)", &distance);
  args.Option("--jobs", "N", "worker threads", &o.jobs, 1, 64);
  args.Option("--baseline", "MM", "stereo baseline in mm", &baseline, 10, 1000);
  args.Option("--focal", "PX", "focal length in pixels (0: 515 at 640 wide, scaled)", &focal, 0, 10000);
  args.Option("--fps", "HZ", "frame rate for time_us", &fps, 1, 240);
  args.Option("--tilt-range", "DEG", "robot scenario: tilt uniform in +-DEG", &tilt_range, 0, 90);
  std::string gaze = "uniform";
  args.Option("--gaze", "G",
              "robot scenario: uniform (pan +-90, tilt +-DEG, roll +-20, uniform) or targets (looking at targets "
              "around the room as in the thesis' robot scenario: pan +-90 uniform, tilt toward targets 0.4-2.4 m "
              "high, roll N(0, 6 deg))",
              &gaze);
  std::string motion = "natural";
  args.Option("--motion", "M",
              "portrait and robot: natural (the head rests 0.25-1.6 s between gaze shifts) or restless (at most 0.05 s, "
              "shifts 1.5 times as fast: many poses in few frames, for training sets)",
              &motion);
  args.Flag("--no-mask", "do not write the head masks", &no_mask);
  bool no_disparity = false;
  args.Flag("--no-disparity", "do not write the ground-truth disparity maps (hpe train and hpe run do not read them)",
            &no_disparity);
  args.Flag("--force", "DIR may hold an old dataset: its frames, CSVs and calibrations are deleted first", &force);
  int64_t preview = -1;
  args.Option("--preview", "FRAME", "also write DIR/preview.png: stereo pair, disparity and colour of FRAME", &preview,
              -1, INT64_MAX);
  args.Flag("--distort", "lens distortion + vertical misalignment in the images; calib.ini undoes them, "
            "calib_rectified.ini is the ideal pair; ground truth stays rectified", &o.distort);
  args.Flag("--raw", "also write raw/NNNNNN.raw: Videre-style interlaced GRBG (byte 2i right, 2i+1 left)", &o.raw);
  args.Flag("--no-noise", "noise-free sensor (for tests)", &no_noise);
  args.Option("--mesh", "FILE.glb", "real head scan (glTF binary) instead of the parametric head", &o.mesh_path);
  args.Option("--texture", "FILE", "colour texture of --mesh (JPEG or PPM)", &o.texture_path);
  int32_t portraits = 0;
  args.Option("--portraits", "N", "instead: write DIR/portraits_{daylight,lamp}.png, close-ups of N persons", &portraits,
              0, 100);
  args.Flag("--quiet", "no progress bar", &quiet);
  args.Epilog(
      "Angles: degrees; pan > 0 = face turned toward image right, tilt > 0 = looking up, roll > 0 = top of\n"
      "the head toward image right. Head centre x_mm, y_mm, z_mm in the left camera frame (x right, y down,\n"
      "z forward). Disparity PFM: pixels, +inf invalid, x_right = x_left - d.");
  if (auto rc = args.Parse(argc, argv)) return *rc;
  const std::string& out = o.out_dir;
  if (out.empty()) return args.UsageError("missing -o DIR");

  if (!distance.empty()) {
    double lo = 0, hi = 0;
    char tail = 0;
    if (std::sscanf(distance.c_str(), "%lf:%lf%c", &lo, &hi, &tail) != 2 || !(lo >= 300) || !(hi > lo) ||
        !(hi <= 10000))
      return args.UsageError("--distance wants MIN:MAX in mm, 300 <= MIN < MAX <= 10000");
    o.distance_min = static_cast<float>(lo);
    o.distance_max = static_cast<float>(hi);
  }
  if (portraits > 0) {  // the contact sheets only
    std::string err;
    std::error_code ec;
    std::filesystem::create_directories(out, ec);
    for (auto lk : {synth::LightingKind::kDaylight, synth::LightingKind::kLamp}) {
      const std::string path = out + (lk == synth::LightingKind::kLamp ? "/portraits_lamp.png" : "/portraits_daylight.png");
      const int tile = o.people == synth::PeopleKind::kReal ? 160 : 128;
      if (!synth::WritePortraitSheet(path, o.seed, portraits, lk, tile, &err, o.mesh_path, o.texture_path, o.people)) {
        std::fprintf(stderr, "hpe synth: %s\n", err.c_str());
        return cli::kExitFailure;
      }
      std::printf("%s\n", path.c_str());
    }
    return cli::kExitOk;
  }
  o.baseline = static_cast<float>(baseline);
  o.focal = static_cast<float>(focal);
  o.fps = static_cast<float>(fps);
  o.tilt_range = static_cast<float>(tilt_range);
  if (gaze != "uniform" && gaze != "targets") return args.UsageError("--gaze must be uniform or targets");
  o.gaze_targets = gaze == "targets";
  if (motion != "natural" && motion != "restless") return args.UsageError("--motion must be natural or restless");
  o.restless = motion == "restless";
  o.mask = !no_mask;
  o.disparity = !no_disparity;
  o.noise = !no_noise;
  o.progress = !quiet;
  if (o.mesh_path.empty() != o.texture_path.empty()) return args.UsageError("--mesh and --texture go together");
  const bool size_given = std::any_of(argv + 1, argv + argc, [](const char* a) {
    return std::strcmp(a, "--size") == 0 || std::strncmp(a, "--size=", 7) == 0;
  });
  if (!((o.width == 320 && o.height == 240) || (o.width == 640 && o.height == 480))) {
    return args.UsageError("--size must be 320x240 or 640x480");
  }
  if (preset == "demo") {
    if (!size_given) {
      o.width = 640;
      o.height = 480;
    }
    o.frames = 60;
    o.empty_frames = 8;
    o.persons = 1;
    o.scenario = synth::Scenario::kDemo;
    o.lightings = {synth::LightingKind::kDaylight};
  }
  if (no_disparity && preview >= 0) return args.UsageError("--preview shows the disparity: not with --no-disparity");
  // Checked before the rendering: the preview's frame, and a directory that
  // already holds frames (an old dataset's would mix with the new ones).
  const int64_t expected = static_cast<int64_t>(o.persons) * static_cast<int64_t>(o.lightings.size()) *
                           (o.frames + 2 * static_cast<int64_t>(o.empty_frames));
  if (preview >= expected) {
    std::fprintf(stderr, "hpe synth: --preview %lld: the dataset has frames 0..%lld\n", static_cast<long long>(preview),
                 static_cast<long long>(expected - 1));
    return cli::kExitFailure;
  }
  {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::exists(out, ec) && !fs::is_directory(out, ec)) {
      std::fprintf(stderr, "hpe synth: '%s' exists and is not a directory\n", out.c_str());
      return cli::kExitFailure;
    }
    if (fs::is_directory(out, ec) && !fs::is_empty(out, ec)) {
      if (!force) {
        std::fprintf(stderr,
                     "hpe synth: '%s' is not empty: an old dataset's frames would mix with the new ones; give a new "
                     "or empty directory, or --force to delete the dataset files in it\n",
                     out.c_str());
        return cli::kExitFailure;
      }
      std::string why;
      if (!synth::ClearDataset(out, &why)) {
        std::fprintf(stderr, "hpe synth: %s\n", why.c_str());
        return cli::kExitFailure;
      }
    }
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
