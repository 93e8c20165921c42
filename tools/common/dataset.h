// Reading a dataset directory (DESIGN.md section 7, written by `hpe synth`):
// frames.csv with a header row, the image files it names (relative to the
// directory), calib.ini. Refuses malformed files with the line they fail on.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace hpe::dataset {

struct FrameRecord {
  int64_t frame = 0;
  int64_t time_us = 0;
  std::string left, right, colour;  // absolute paths (directory + name)
  std::string disparity;            // ground-truth PFM, empty when absent
  std::string mask;                 // ground-truth head mask PGM (255 = head), empty when absent
  // Ground truth where the dataset has it (angles in degrees, the README's
  // convention; head centre in mm, left camera frame).
  std::optional<double> pan, tilt, roll, x_mm, y_mm, z_mm;
  int64_t person = -1;              // -1: no person in the frame (or unknown)
  std::string lighting;
};

struct Dataset {
  std::string dir;
  std::string calib_ini;  // path of calib.ini
  std::vector<FrameRecord> frames;
};

// One line of a CSV without quoting (the project's own CSVs): the fields
// between commas, carriage returns dropped.
std::vector<std::string> SplitCsvLine(const std::string& line);

// Parses frames.csv text (dir is prefixed to the file columns).
bool ParseFramesCsv(const std::string& text, const std::string& dir, std::vector<FrameRecord>* out,
                    std::string* error);
bool ReadDataset(const std::string& dir, Dataset* out, std::string* error);

// The scoring rule of "the head found is the true head": the point (x, y)
// (the centre of the engine's head box) lies in the bounding box of the
// frame's ground-truth head mask (pixels >= 128). False with a message when
// the frame has no mask or it cannot be read or has another size than
// width x height; *on_head is then untouched.
bool OnTrueHead(const FrameRecord& frame, int width, int height, int x, int y, bool* on_head, std::string* error);

}  // namespace hpe::dataset
