#include "tools/train/curve.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hpe::train {

std::string CurveCsv(const std::vector<CurveSeries>& series) {
  std::string s = "angle,epoch,train_mse,cross_mse,train_mae_deg,cross_mae_deg,kept\n";
  char line[256];
  for (const CurveSeries& c : series) {
    for (const EpochError& e : c.epochs) {
      std::snprintf(line, sizeof line, "%s,%d,%.8f,%.8f,%.4f,%.4f,%d\n", c.angle.c_str(), e.epoch, e.train_mse,
                    e.cross_mse, e.train_mae_deg, e.cross_mae_deg, e.epoch == c.best_epoch ? 1 : 0);
      s += line;
    }
  }
  return s;
}

namespace {

cairo_status_t AppendBytes(void* closure, const unsigned char* data, unsigned int length) {
  auto* out = static_cast<std::vector<uint8_t>*>(closure);
  out->insert(out->end(), data, data + length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

std::vector<uint8_t> CurvePng(const std::vector<CurveSeries>& series, const std::string& title) {
  constexpr int kW = 800, kPanelH = 260, kTop = 36, kLeft = 70, kRight = 20, kBottom = 40;
  const int panels = std::max<int>(1, static_cast<int>(series.size()));
  const int height = kTop + panels * kPanelH;
  cairo_surface_t* surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, kW, height);
  cairo_t* cr = cairo_create(surf);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 14);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_move_to(cr, kLeft, 22);
  cairo_show_text(cr, title.c_str());
  char buf[128];
  for (int p = 0; p < static_cast<int>(series.size()); ++p) {
    const CurveSeries& c = series[static_cast<size_t>(p)];
    const double y0 = kTop + p * kPanelH + 10, y1 = kTop + (p + 1) * kPanelH - kBottom;
    const double x0 = kLeft, x1 = kW - kRight;
    int max_epoch = 1;
    double max_err = 1;
    for (const EpochError& e : c.epochs) {
      max_epoch = std::max(max_epoch, e.epoch);
      max_err = std::max({max_err, e.train_mae_deg, e.cross_mae_deg});
    }
    // A round upper limit for the error axis.
    const double top = std::ceil(max_err / 5.0) * 5.0;
    auto X = [&](double epoch) { return x0 + (x1 - x0) * epoch / max_epoch; };
    auto Y = [&](double err) { return y1 - (y1 - y0) * std::min(err, top) / top; };
    cairo_set_line_width(cr, 1);
    cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
    for (int k = 0; k <= 5; ++k) {
      const double v = top * k / 5;
      cairo_move_to(cr, x0, Y(v));
      cairo_line_to(cr, x1, Y(v));
    }
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_font_size(cr, 11);
    for (int k = 0; k <= 5; ++k) {
      const double v = top * k / 5;
      std::snprintf(buf, sizeof buf, "%.0f", v);
      cairo_move_to(cr, x0 - 28, Y(v) + 4);
      cairo_show_text(cr, buf);
    }
    for (int k = 0; k <= 4; ++k) {
      const int ep = max_epoch * k / 4;
      std::snprintf(buf, sizeof buf, "%d", ep);
      cairo_move_to(cr, X(ep) - 6, y1 + 16);
      cairo_show_text(cr, buf);
    }
    cairo_rectangle(cr, x0, y0, x1 - x0, y1 - y0);
    cairo_stroke(cr);
    cairo_move_to(cr, x0, y1 + 32);
    std::snprintf(buf, sizeof buf, "%s: mean |error| (deg) per epoch; kept epoch %d", c.angle.c_str(), c.best_epoch);
    cairo_show_text(cr, buf);
    // Lines: train (blue), cross-evaluation (orange).
    const double colours[2][3] = {{0.12, 0.35, 0.75}, {0.9, 0.45, 0.05}};
    for (int s = 0; s < 2; ++s) {
      cairo_set_source_rgb(cr, colours[s][0], colours[s][1], colours[s][2]);
      cairo_set_line_width(cr, 2);
      bool first = true;
      for (const EpochError& e : c.epochs) {
        const double v = s == 0 ? e.train_mae_deg : e.cross_mae_deg;
        if (first) cairo_move_to(cr, X(e.epoch), Y(v));
        else cairo_line_to(cr, X(e.epoch), Y(v));
        first = false;
      }
      cairo_stroke(cr);
      cairo_move_to(cr, x1 - 150, y0 + 16 + 14 * s);
      cairo_show_text(cr, s == 0 ? "train" : "cross-evaluation");
    }
    cairo_set_source_rgb(cr, 0.2, 0.6, 0.2);
    const double dash[2] = {4.0, 3.0};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_set_line_width(cr, 1);
    cairo_move_to(cr, X(c.best_epoch), y0);
    cairo_line_to(cr, X(c.best_epoch), y1);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
  }
  std::vector<uint8_t> out;
  cairo_surface_flush(surf);
  if (cairo_surface_write_to_png_stream(surf, AppendBytes, &out) != CAIRO_STATUS_SUCCESS) out.clear();
  cairo_destroy(cr);
  cairo_surface_destroy(surf);
  return out;
}

}  // namespace hpe::train
