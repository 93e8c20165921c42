#include "tools/eval/plot.h"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace hpe::eval {
namespace {

constexpr double kColours[][3] = {{0.12, 0.35, 0.75}, {0.90, 0.45, 0.05}, {0.20, 0.60, 0.20},
                                  {0.75, 0.15, 0.20}, {0.50, 0.30, 0.65}, {0.40, 0.40, 0.40}};
constexpr int kNumColours = sizeof kColours / sizeof kColours[0];

cairo_status_t AppendBytes(void* closure, const unsigned char* data, unsigned int length) {
  auto* out = static_cast<std::vector<uint8_t>*>(closure);
  out->insert(out->end(), data, data + length);
  return CAIRO_STATUS_SUCCESS;
}

// A step of 1, 2 or 5 times a power of ten giving about `n` ticks over span.
double NiceStep(double span, int n) {
  if (!(span > 0)) return 1;
  const double raw = span / n;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10 * p;
}

void Text(cairo_t* cr, double x, double y, const std::string& s, double align = 0) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_move_to(cr, x - align * e.x_advance, y);
  cairo_show_text(cr, s.c_str());
}

std::string Num(double v, double step) {
  char b[32];
  std::snprintf(b, sizeof b, step >= 1 ? "%.0f" : step >= 0.1 ? "%.1f" : "%.2f", v);
  return b;
}

void Draw(cairo_t* cr, const Chart& c) {
  const double W = c.width, H = c.height;
  const double left = 64, right = 16, top = 52, bottom = 52;
  const bool bars = !c.categories.empty();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_font_size(cr, 14);
  Text(cr, left, 20, c.title);

  double ymin = std::numeric_limits<double>::infinity(), ymax = -ymin;
  double xmin = ymin, xmax = -ymin;
  for (const PlotSeries& s : c.series) {
    for (size_t i = 0; i < s.y.size(); ++i) {
      if (!std::isfinite(s.y[i])) continue;
      ymin = std::min(ymin, s.y[i]);
      ymax = std::max(ymax, s.y[i]);
      if (!bars && i < s.x.size()) {
        xmin = std::min(xmin, s.x[i]);
        xmax = std::max(xmax, s.x[i]);
      }
    }
  }
  if (!std::isfinite(ymin)) ymin = 0, ymax = 1;
  if (c.y_from_zero) ymin = std::min(0.0, ymin);
  if (ymax <= ymin) ymax = ymin + 1;
  const double ystep = NiceStep(ymax - ymin, 5);
  ymin = std::floor(ymin / ystep) * ystep;
  ymax = std::ceil(ymax / ystep) * ystep;
  if (!bars) {
    if (!std::isfinite(xmin)) xmin = 0, xmax = 1;
    if (xmax <= xmin) xmax = xmin + 1;
  }
  const double x0 = left, x1 = W - right, y0 = top, y1 = H - bottom;
  auto Y = [&](double v) { return y1 - (y1 - y0) * (v - ymin) / (ymax - ymin); };
  auto X = [&](double v) { return x0 + (x1 - x0) * (v - xmin) / (xmax - xmin); };

  cairo_set_font_size(cr, 11);
  cairo_set_line_width(cr, 1);
  for (double v = ymin; v <= ymax + ystep * 0.01; v += ystep) {
    cairo_set_source_rgb(cr, 0.87, 0.87, 0.87);
    cairo_move_to(cr, x0, Y(v));
    cairo_line_to(cr, x1, Y(v));
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    Text(cr, x0 - 6, Y(v) + 4, Num(v, ystep), 1);
  }
  const size_t ncat = c.categories.size();
  if (bars) {
    for (size_t k = 0; k < ncat; ++k) {
      Text(cr, x0 + (x1 - x0) * (k + 0.5) / static_cast<double>(ncat), y1 + 15, c.categories[k], 0.5);
    }
  } else {
    const double xstep = NiceStep(xmax - xmin, 8);
    for (double v = std::ceil(xmin / xstep) * xstep; v <= xmax + xstep * 0.01; v += xstep) {
      cairo_move_to(cr, X(v), y1);
      cairo_line_to(cr, X(v), y1 + 4);
      cairo_stroke(cr);
      Text(cr, X(v), y1 + 15, Num(v, xstep), 0.5);
    }
  }
  cairo_rectangle(cr, x0, y0, x1 - x0, y1 - y0);
  cairo_stroke(cr);
  Text(cr, (x0 + x1) / 2, H - 18, c.x_label, 0.5);
  cairo_save(cr);
  cairo_translate(cr, 14, (y0 + y1) / 2);
  cairo_rotate(cr, -M_PI / 2);
  Text(cr, 0, 0, c.y_label, 0.5);
  cairo_restore(cr);

  int nbar_series = 0;
  for (const PlotSeries& s : c.series) nbar_series += s.style == PlotSeries::Style::kBars;
  int bar_index = 0;
  for (size_t si = 0; si < c.series.size(); ++si) {
    const PlotSeries& s = c.series[si];
    const double* col = kColours[si % kNumColours];
    cairo_set_source_rgb(cr, col[0], col[1], col[2]);
    if (s.style == PlotSeries::Style::kBars && bars) {
      const double group = (x1 - x0) / static_cast<double>(ncat);
      const double bw = group * 0.8 / std::max(1, nbar_series);
      for (size_t k = 0; k < ncat && k < s.y.size(); ++k) {
        if (!std::isfinite(s.y[k])) continue;
        const double bx = x0 + group * k + group * 0.1 + bw * bar_index;
        cairo_rectangle(cr, bx, Y(s.y[k]), bw * 0.92, Y(std::max(ymin, 0.0)) - Y(s.y[k]));
        cairo_fill(cr);
      }
      ++bar_index;
    } else if (!bars) {
      cairo_set_line_width(cr, 1.6);
      bool pen = false;
      for (size_t i = 0; i < s.y.size() && i < s.x.size(); ++i) {
        if (!std::isfinite(s.y[i])) {
          pen = false;
          continue;
        }
        if (s.style == PlotSeries::Style::kPoints) {
          cairo_arc(cr, X(s.x[i]), Y(s.y[i]), 2.0, 0, 2 * M_PI);
          cairo_fill(cr);
          continue;
        }
        if (pen) cairo_line_to(cr, X(s.x[i]), Y(s.y[i]));
        else cairo_move_to(cr, X(s.x[i]), Y(s.y[i]));
        pen = true;
      }
      if (s.style == PlotSeries::Style::kLine) cairo_stroke(cr);
    }
  }
  // Legend: one row between the title and the plot.
  double lx = x0;
  for (size_t si = 0; si < c.series.size(); ++si) {
    const double* col = kColours[si % kNumColours];
    cairo_set_source_rgb(cr, col[0], col[1], col[2]);
    cairo_rectangle(cr, lx, top - 17, 10, 8);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_text_extents_t e;
    cairo_text_extents(cr, c.series[si].name.c_str(), &e);
    Text(cr, lx + 14, top - 9, c.series[si].name);
    lx += 14 + e.x_advance + 18;
  }
}

}  // namespace

std::vector<uint8_t> ChartPng(const Chart& chart) {
  std::vector<uint8_t> out;
  cairo_surface_t* surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, chart.width, chart.height);
  cairo_t* cr = cairo_create(surf);
  Draw(cr, chart);
  cairo_surface_flush(surf);
  if (cairo_status(cr) != CAIRO_STATUS_SUCCESS ||
      cairo_surface_write_to_png_stream(surf, AppendBytes, &out) != CAIRO_STATUS_SUCCESS) {
    out.clear();
  }
  cairo_destroy(cr);
  cairo_surface_destroy(surf);
  return out;
}

std::vector<uint8_t> ChartSvg(const Chart& chart) {
  std::vector<uint8_t> out;
  cairo_surface_t* surf = cairo_svg_surface_create_for_stream(AppendBytes, &out, chart.width, chart.height);
  cairo_t* cr = cairo_create(surf);
  Draw(cr, chart);
  const bool ok = cairo_status(cr) == CAIRO_STATUS_SUCCESS;
  cairo_destroy(cr);
  cairo_surface_finish(surf);  // writes the document's end
  if (!ok || cairo_surface_status(surf) != CAIRO_STATUS_SUCCESS) out.clear();
  cairo_surface_destroy(surf);
  return out;
}

}  // namespace hpe::eval
