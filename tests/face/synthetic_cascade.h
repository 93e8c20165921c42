// A tiny hand-written Haar cascade (6x6 window, 2 stages, a stump and a
// two-node tree) in both OpenCV XML layouts, for tests and fuzz seeds, and as
// the model those layouts describe (no XML reader needed: the board builds
// have none). All three convert to the same blob (cascade_xml_test checks it).
#pragma once

#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "engine/core/blob.h"
#include "engine/face/cascade.h"
#include "tools/common/blob_file.h"
#include "tools/lib/cascade/haar_cascade.h"

namespace hpe::test {

// Feature 0: -1 x whole window + 2 x right half. Feature 1: -1 x whole + 2 x bottom half.
inline std::string SyntheticCascadeNewXml(const std::string& stump_threshold = "2.25") {
  return R"(<?xml version="1.0"?>
<!-- synthetic cascade for tests -->
<opencv_storage>
<cascade type_id="opencv-cascade-classifier"><stageType>BOOST</stageType>
  <featureType>HAAR</featureType>
  <height>6</height>
  <width>6</width>
  <stageParams><maxWeakCount>1</maxWeakCount></stageParams>
  <featureParams><maxCatCount>0</maxCatCount></featureParams>
  <stageNum>2</stageNum>
  <stages>
    <_>
      <maxWeakCount>1</maxWeakCount>
      <stageThreshold>0.</stageThreshold>
      <weakClassifiers>
        <_>
          <internalNodes>0 -1 0 )" + stump_threshold + R"(</internalNodes>
          <leafValues>-1. 1.</leafValues></_></weakClassifiers></_>
    <_>
      <maxWeakCount>1</maxWeakCount>
      <stageThreshold>2.0000000298023224e-01</stageThreshold>
      <weakClassifiers>
        <_>
          <internalNodes>
            1 0 1 0.1 -1 -2 2 3.</internalNodes>
          <leafValues>0.5 -0.5 0.25</leafValues></_></weakClassifiers></_></stages>
  <features>
    <_><rects><_>0 0 6 6 -1.</_><_>3 0 3 6 2.</_></rects></_>
    <_><rects><_>0 0 6 6 -1.</_><_>0 3 6 3 2.</_></rects></_>
    <_><rects><_>0 0 6 6 -1.</_><_>3 0 3 6 2.</_></rects><tilted>0</tilted></_></features></cascade>
</opencv_storage>
)";
}

inline std::string SyntheticCascadeOldXml(const std::string& stump_threshold = "2.25") {
  const std::string f0 = "<feature><rects><_>0 0 6 6 -1.</_><_>3 0 3 6 2.</_></rects><tilted>0</tilted></feature>";
  const std::string f1 = "<feature><rects><_>0 0 6 6 -1.</_><_>0 3 6 3 2.</_></rects><tilted>0</tilted></feature>";
  return R"(<?xml version="1.0"?>
<opencv_storage>
<synthetic type_id="opencv-haar-classifier">
  <size>6 6</size>
  <stages>
    <_>
      <!-- stage 0 -->
      <trees>
        <_>
          <_>
            )" + f0 + R"(
            <threshold>)" + stump_threshold + R"(</threshold>
            <left_val>-1.</left_val>
            <right_val>1.</right_val></_></_></trees>
      <stage_threshold>0.</stage_threshold>
      <parent>-1</parent>
      <next>-1</next></_>
    <_>
      <trees>
        <_>
          <_>
            )" + f1 + R"(
            <threshold>0.1</threshold>
            <left_node>1</left_node>
            <right_val>0.5</right_val></_>
          <_>
            )" + f0 + R"(
            <threshold>3.</threshold>
            <left_val>-0.5</left_val>
            <right_val>0.25</right_val></_></_></trees>
      <stage_threshold>2.0000000298023224e-01</stage_threshold>
      <parent>0</parent>
      <next>-1</next></_></stages></synthetic>
</opencv_storage>
)";
}

// The same classifier as a model (the stump threshold as strtod reads it).
inline tools::HaarModel SyntheticCascadeModel(const std::string& stump_threshold = "2.25") {
  tools::HaarModel m;
  m.width = m.height = 6;
  m.layout = "new";
  using R = tools::HaarModel::Rect;
  m.features = {{{R{0, 0, 6, 6, -1.0}, R{3, 0, 3, 6, 2.0}}, false},
                {{R{0, 0, 6, 6, -1.0}, R{0, 3, 6, 3, 2.0}}, false},
                {{R{0, 0, 6, 6, -1.0}, R{3, 0, 3, 6, 2.0}}, false}};
  tools::HaarModel::Stage s0;
  s0.threshold = 0.0;
  s0.trees.push_back({{{0, -1, 0, std::strtod(stump_threshold.c_str(), nullptr)}}, {-1.0, 1.0}});
  tools::HaarModel::Stage s1;
  s1.threshold = 2.0000000298023224e-01;
  s1.trees.push_back({{{1, 0, 1, 0.1}, {-1, -2, 2, 3.0}}, {0.5, -0.5, 0.25}});
  m.stages = {s0, s1};
  return m;
}

// The model's whole blob (header + payload); empty if the converter refused it.
inline std::vector<uint8_t> SyntheticCascadeBlob(const std::string& stump_threshold = "2.25") {
  std::vector<uint8_t> payload;
  std::string err;
  if (!tools::ConvertHaarCascade(SyntheticCascadeModel(stump_threshold), &payload, nullptr, &err)) return {};
  return tools::MakeBlob(BlobKind::kCascade, face::kCascadePayloadVersion, payload);
}

}  // namespace hpe::test
