#include "tools/info/memory_table.h"

#include "engine/face/face_tracker.h"
#include "engine/stereo/reproject.h"
#include "engine/stereo/stereo_matcher.h"
#include "engine/face/cascade.h"
#include "engine/face/detect.h"

namespace hpe::tools {

std::span<const StageMemory> EngineMemoryTable() {
  static const StageMemory kTable[] = {
      {"core", 0, "no static storage: views, containers and helpers live in their owners"},
      {"face.track", sizeof(face::FaceTracker),
       "skin model (H+/H-, LUT), probability map, masks, blob labels and tables"},
      {"stereo matcher", stereo::StereoMatcher::kWorkspaceBytes,
       "StereoMatcher workspace at this build's capacity (prefiltered pair, census ring, column sums, speckle)"},
      {"stereo matcher @640x480", stereo::MatcherWorkspaceBytes(640, 480), "same, vga profile"},
      {"stereo matcher @320x240", stereo::MatcherWorkspaceBytes(320, 240), "same, qvga profile"},
      {"stereo depth table", stereo::DepthTable::kBytes, "Z(mm) per 1/16 px disparity"},
      {"face/cascade", sizeof(hpe::face::Cascade), "parsed Haar cascade (stages, trees, nodes, leaves, features)"},
      {"face/detect", hpe::face::FaceDetector::kStaticBytes(),
       "pyramid image, integral + squared integral, compiled nodes, candidates, grouping table"},
  };
  return kTable;
}

}  // namespace hpe::tools
