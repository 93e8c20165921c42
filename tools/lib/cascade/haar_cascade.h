// OpenCV Haar cascades on the host: reading the XML (both layouts) into a
// float model, and converting that model into the engine's integer cascade
// blob (engine/face/cascade.h documents the payload).
//
// New layout (OpenCV >= 2.4 traincascade, e.g. haarcascade_frontalface_default
// and _alt2 as Debian ships them): opencv_storage/cascade with stageType BOOST,
// featureType HAAR, width, height, stages/_/{maxWeakCount, stageThreshold,
// weakClassifiers/_/{internalNodes "left right feature threshold"...,
// leafValues}}, features/_/{rects/_ "x y w h weight", tilted}.
// Old layout (haartraining, e.g. haarcascade_licence_plate_rus_16stages):
// opencv_storage/NAME(type_id opencv-haar-classifier) with size "W H",
// stages/_/{trees/_/_ nodes {feature/{rects, tilted}, threshold,
// left_val|left_node, right_val|right_node}, stage_threshold}.
//
// Conversion to integers, matching OpenCV's float evaluation:
//  - thresholds and leaves are first rounded to float as OpenCV stores them;
//    stage thresholds get OpenCV's THRESHOLD_EPS (1e-5) subtracted;
//  - rect weights must be integers after scaling each feature by a small
//    integer m (1..16); the thresholds of the nodes using it are scaled by m;
//  - node thresholds in Q node_frac_bits, leaves and stage thresholds in Q
//    leaf_frac_bits, each the largest Q (<= 30) whose values and sums fit the
//    engine's overflow bounds; rounding to nearest, ties away from zero;
//  - tilted (45 degree) features are refused.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hpe::tools {

struct HaarModel {
  struct Rect {
    int x = 0, y = 0, w = 0, h = 0;
    double weight = 0;
  };
  struct Feature {
    std::vector<Rect> rects;
    bool tilted = false;
  };
  struct Node {
    int left = 0, right = 0;  // > 0 node of the same tree, <= 0 leaf -value
    int feature = 0;
    double threshold = 0;
  };
  struct Tree {
    std::vector<Node> nodes;
    std::vector<double> leaves;
  };
  struct Stage {
    double threshold = 0;
    std::vector<Tree> trees;
  };
  int width = 0, height = 0;
  std::vector<Stage> stages;
  std::vector<Feature> features;
  std::string layout;  // "new" or "old"
};

struct CascadeConversion {
  int node_frac_bits = 0;
  int leaf_frac_bits = 0;
  int max_weight_multiplier = 1;
  size_t trees = 0, nodes = 0;
};

// Parses an OpenCV Haar cascade XML document. False with *error on failure
// (always, saying so, in a build without pugixml: see xml_reader.h).
bool ParseHaarCascadeXml(const std::string& text, HaarModel* out, std::string* error);

// Converts to a cascade payload (BlobKind::kCascade, version 1).
bool ConvertHaarCascade(const HaarModel& model, std::vector<uint8_t>* payload, CascadeConversion* info,
                        std::string* error);

// XML text -> whole blob (header + payload).
bool CascadeXmlToBlob(const std::string& text, std::vector<uint8_t>* blob, std::string* error,
                      CascadeConversion* info = nullptr);

// A cascade file, either a blob ("HPEB...") or OpenCV XML (converted on the
// fly), as blob bytes.
bool LoadCascadeFileAsBlob(const std::string& path, std::vector<uint8_t>* blob, std::string* error);

// The default face cascade. Where XML is read (pugixml, the host): OpenCV's
// frontal-face cascade as Debian's opencv-data installs it
// ($HPE_OPENCV_CASCADES overrides the directory). In a board build without
// pugixml: that cascade as a blob, $HPE_CASCADE_BLOB, else the installed one
// (BINDIR/../share/hpe/frontalface_default.blob, as the board package puts
// it), else the one the host build converts at build time
// (build/host/cascades/frontalface_default.blob, the same bytes:
// cascade_xml_test checks the conversion).
std::string DefaultFrontalFaceCascadePath();
std::string OpenCvCascadePath(const std::string& file_name);

}  // namespace hpe::tools
