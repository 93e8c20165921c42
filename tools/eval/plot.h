// The report's charts (cairo): grouped bars over named categories, or lines
// and points over a numeric x axis; each written as PNG and SVG.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hpe::eval {

struct PlotSeries {
  std::string name;
  std::vector<double> x;  // lines: the x values; bars: unused (one y per category)
  std::vector<double> y;  // NaN = no value (a gap in a line, no bar)
  enum class Style { kLine, kPoints, kBars } style = Style::kLine;
};

struct Chart {
  std::string title, x_label, y_label;
  std::vector<std::string> categories;  // bar charts: one group of bars per category
  std::vector<PlotSeries> series;
  bool y_from_zero = true;  // else the axis spans the data's range
  int width = 800, height = 420;
};

// Encoded images; empty on a cairo failure.
std::vector<uint8_t> ChartPng(const Chart& chart);
std::vector<uint8_t> ChartSvg(const Chart& chart);

}  // namespace hpe::eval
