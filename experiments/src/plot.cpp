#include "papercraft/experiments/plot.hpp"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/files.hpp"
#include "papercraft/common/format.hpp"

namespace papercraft::experiments {
namespace {

constexpr double kPi = 3.141592653589793238462643383279502884;
constexpr const char* kFont = "DejaVu Sans";  // Debian fonts-dejavu-core; fontconfig falls back
constexpr double kMarginLeft = 62.0, kMarginRight = 16.0, kMarginTop = 30.0, kMarginBottom = 44.0;
constexpr double kTitleHeight = 34.0, kFootnoteLine = 15.0;

struct Box {
  double x0, y0, x1, y1;  // device points; y grows downwards
};

struct Range {
  double lo, hi;
};

Range data_range(const PlotPanel& p, bool x_axis) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const auto& s : p.series) {
    const auto& v = x_axis ? s.x : s.y;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const double e = (!x_axis && !s.y_error.empty()) ? s.y_error[i] : 0.0;
      lo = std::min(lo, v[i] - e);
      hi = std::max(hi, v[i] + e);
    }
  }
  if (p.shade_from_x && x_axis) hi = std::max(hi, *p.shade_from_x);
  if (!std::isfinite(lo)) return {0.0, 1.0};
  lo = std::min(lo, 0.0);  // plots of lengths, deflections and angles start at zero
  if (hi <= lo) hi = lo + 1.0;
  return {lo, hi + 0.05 * (hi - lo)};
}

std::string tick_label(double v, double step) {
  int decimals = 0;
  if (step < 1.0) decimals = static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  decimals = std::clamp(decimals, 0, 6);
  return format_fixed(std::abs(v) < 0.5 * step * 1e-6 ? 0.0 : v, decimals);
}

void set_color(cairo_t* cr, const Rgb& c) { cairo_set_source_rgb(cr, c[0], c[1], c[2]); }

void text_at(cairo_t* cr, double x, double y, const std::string& text, double size,
             double align_x = 0.0, double align_y = 0.0, bool bold = false) {
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, text.c_str(), &ext);
  cairo_move_to(cr, x - align_x * ext.x_advance,
                y + align_y * (-ext.y_bearing));
  cairo_show_text(cr, text.c_str());
}

void draw_panel(cairo_t* cr, const PlotPanel& p, const Box& outer) {
  const Box plot{outer.x0 + kMarginLeft, outer.y0 + kMarginTop, outer.x1 - kMarginRight,
                 outer.y1 - kMarginBottom};
  Range xr = p.x_range ? Range{(*p.x_range)[0], (*p.x_range)[1]} : data_range(p, true);
  Range yr = p.y_range ? Range{(*p.y_range)[0], (*p.y_range)[1]} : data_range(p, false);
  const std::vector<double> xt = nice_ticks(xr.lo, xr.hi);
  const std::vector<double> yt = nice_ticks(yr.lo, yr.hi);
  auto px = [&](double x) { return plot.x0 + (x - xr.lo) / (xr.hi - xr.lo) * (plot.x1 - plot.x0); };
  auto py = [&](double y) { return plot.y1 - (y - yr.lo) / (yr.hi - yr.lo) * (plot.y1 - plot.y0); };

  // Title.
  set_color(cr, {0, 0, 0});
  text_at(cr, 0.5 * (outer.x0 + outer.x1), outer.y0 + 18.0, p.title, 12.0, 0.5, 0.0, true);

  // Shaded region.
  if (p.shade_from_x && *p.shade_from_x < xr.hi) {
    const double xs = std::max(px(*p.shade_from_x), plot.x0);
    cairo_rectangle(cr, xs, plot.y0, plot.x1 - xs, plot.y1 - plot.y0);
    cairo_set_source_rgb(cr, 0.93, 0.93, 0.93);
    cairo_fill(cr);
    if (!p.shade_label.empty()) {
      cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
      text_at(cr, plot.x1 - 4.0, plot.y1 - 6.0, p.shade_label, 8.5, 1.0);
    }
  }

  // Grid and ticks.
  cairo_set_line_width(cr, 0.5);
  for (double t : xt) {
    if (t < xr.lo || t > xr.hi) continue;
    cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
    cairo_move_to(cr, px(t), plot.y0);
    cairo_line_to(cr, px(t), plot.y1);
    cairo_stroke(cr);
    set_color(cr, {0, 0, 0});
    text_at(cr, px(t), plot.y1 + 13.0, tick_label(t, xt.size() > 1 ? xt[1] - xt[0] : 1.0), 9.0,
            0.5);
  }
  for (double t : yt) {
    if (t < yr.lo || t > yr.hi) continue;
    cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
    cairo_move_to(cr, plot.x0, py(t));
    cairo_line_to(cr, plot.x1, py(t));
    cairo_stroke(cr);
    set_color(cr, {0, 0, 0});
    text_at(cr, plot.x0 - 5.0, py(t) + 3.0, tick_label(t, yt.size() > 1 ? yt[1] - yt[0] : 1.0),
            9.0, 1.0);
  }
  cairo_set_line_width(cr, 1.0);
  set_color(cr, {0, 0, 0});
  cairo_rectangle(cr, plot.x0, plot.y0, plot.x1 - plot.x0, plot.y1 - plot.y0);
  cairo_stroke(cr);

  // Axis labels.
  text_at(cr, 0.5 * (plot.x0 + plot.x1), outer.y1 - 10.0, p.x_label, 10.0, 0.5);
  cairo_save(cr);
  cairo_translate(cr, outer.x0 + 14.0, 0.5 * (plot.y0 + plot.y1));
  cairo_rotate(cr, -kPi / 2);
  text_at(cr, 0.0, 0.0, p.y_label, 10.0, 0.5);
  cairo_restore(cr);

  // Data, clipped to the plot area.
  cairo_save(cr);
  cairo_rectangle(cr, plot.x0, plot.y0, plot.x1 - plot.x0, plot.y1 - plot.y0);
  cairo_clip(cr);
  for (const auto& s : p.series) {
    set_color(cr, s.color);
    cairo_set_line_width(cr, s.line_width_pt);
    if (s.style == SeriesStyle::Markers) {
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        if (!s.y_error.empty() && s.y_error[i] > 0) {
          cairo_set_line_width(cr, 0.8);
          cairo_move_to(cr, px(s.x[i]), py(s.y[i] - s.y_error[i]));
          cairo_line_to(cr, px(s.x[i]), py(s.y[i] + s.y_error[i]));
          cairo_stroke(cr);
        }
        cairo_new_sub_path(cr);
        cairo_arc(cr, px(s.x[i]), py(s.y[i]), 2.6, 0, 2 * kPi);
        cairo_fill(cr);
      }
      continue;
    }
    const double dash = s.style == SeriesStyle::DashedLine ? 6.0 : 1.5;
    if (s.style != SeriesStyle::Line) cairo_set_dash(cr, &dash, 1, 0.0);
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (i == 0) cairo_move_to(cr, px(s.x[i]), py(s.y[i]));
      else cairo_line_to(cr, px(s.x[i]), py(s.y[i]));
    }
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0.0);
  }
  cairo_restore(cr);

  // Notes (top left) and legend (below the notes).
  double y = plot.y0 + 14.0;
  set_color(cr, {0.1, 0.1, 0.1});
  for (const auto& note : p.notes) {
    text_at(cr, plot.x0 + 6.0, y, note, 8.5);
    y += 11.5;
  }
  y += 3.0;
  for (const auto& s : p.series) {
    if (s.label.empty()) continue;
    set_color(cr, s.color);
    const double lx = plot.x0 + 8.0;
    if (s.style == SeriesStyle::Markers) {
      cairo_new_sub_path(cr);
      cairo_arc(cr, lx + 9.0, y - 3.0, 2.6, 0, 2 * kPi);
      cairo_fill(cr);
    } else {
      cairo_set_line_width(cr, s.line_width_pt);
      const double dash = s.style == SeriesStyle::DashedLine ? 6.0 : 1.5;
      if (s.style != SeriesStyle::Line) cairo_set_dash(cr, &dash, 1, 0.0);
      cairo_move_to(cr, lx, y - 3.0);
      cairo_line_to(cr, lx + 18.0, y - 3.0);
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0.0);
    }
    set_color(cr, {0.1, 0.1, 0.1});
    text_at(cr, lx + 24.0, y, s.label, 8.5);
    y += 11.5;
  }
}

struct Layout {
  double width, height;
  int rows;
};

Layout layout(const Figure& f) {
  const int n = static_cast<int>(f.panels.size());
  const int cols = std::max(1, std::min(f.columns, n));
  const int rows = (n + cols - 1) / cols;
  return {cols * f.panel_width_pt,
          kTitleHeight + rows * f.panel_height_pt +
              static_cast<double>(f.alerts.size() + f.footnotes.size()) * kFootnoteLine + 10.0,
          rows};
}

void draw_figure(cairo_t* cr, const Figure& f) {
  const Layout l = layout(f);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  set_color(cr, {0, 0, 0});
  text_at(cr, 0.5 * l.width, 22.0, f.title, 14.0, 0.5, 0.0, true);
  const int cols = std::max(1, std::min(f.columns, static_cast<int>(f.panels.size())));
  for (std::size_t i = 0; i < f.panels.size(); ++i) {
    const int r = static_cast<int>(i) / cols;
    const int c = static_cast<int>(i) % cols;
    const Box box{c * f.panel_width_pt, kTitleHeight + r * f.panel_height_pt,
                  (c + 1) * f.panel_width_pt, kTitleHeight + (r + 1) * f.panel_height_pt};
    draw_panel(cr, f.panels[i], box);
  }
  double y = kTitleHeight + l.rows * f.panel_height_pt + 12.0;
  for (const auto& note : f.alerts) {
    set_color(cr, {0.60, 0.0, 0.0});
    text_at(cr, 12.0, y, note, 10.0, 0.0, 0.0, true);
    y += kFootnoteLine;
  }
  for (const auto& note : f.footnotes) {
    set_color(cr, {0.30, 0.30, 0.30});
    text_at(cr, 12.0, y, note, 9.0);
    y += kFootnoteLine;
  }
}

void check_status(cairo_status_t status, const std::filesystem::path& path) {
  if (status != CAIRO_STATUS_SUCCESS)
    throw InputError(path.string(), std::string("Cairo could not write the plot: ") +
                                        cairo_status_to_string(status));
}

}  // namespace

void Figure::validate() const {
  if (panels.empty()) throw InputError("figure '" + title + "'", "has no panels");
  if (columns < 1) throw InputError("figure '" + title + "'", "columns must be at least 1");
  if (!(panel_width_pt > 100 && panel_height_pt > 80))
    throw InputError("figure '" + title + "'", "panels must be at least 100 x 80 pt");
  for (const auto& p : panels) {
    for (const auto& s : p.series) {
      const std::string where = "figure '" + title + "', panel '" + p.title + "', series '" +
                                s.label + "'";
      if (s.x.size() != s.y.size())
        throw InputError(where, "x and y have different sizes");
      if (!s.y_error.empty() && s.y_error.size() != s.y.size())
        throw InputError(where, "y_error and y have different sizes");
      for (std::size_t i = 0; i < s.x.size(); ++i)
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]))
          throw InputError(where, "point " + std::to_string(i) + " is not finite");
    }
  }
}

std::vector<double> nice_ticks(double lo, double hi, int target_count) {
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi) || target_count < 2) return {lo};
  const double raw = (hi - lo) / (target_count - 1);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  // The 1-2-5 step whose tick count is closest to the target (ties: the coarser step).
  double step = magnitude;
  double best = std::numeric_limits<double>::infinity();
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    const double candidate = m * magnitude;
    const double count = std::floor(hi / candidate + 1e-9) - std::ceil(lo / candidate - 1e-9) + 1;
    const double miss = std::abs(count - target_count);
    if (miss <= best) {
      best = miss;
      step = candidate;
    }
  }
  std::vector<double> ticks;
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + 1e-9 * step; t += step)
    ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  return ticks;
}

namespace {

cairo_status_t append_to_string(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

// Cairo numbers SVG surfaces with a process-wide counter (<g id="surface17">); give the page
// surface a fixed id so the same figure gives the same bytes however many were drawn before.
void normalize_surface_id(std::string& svg) {
  const std::string marker = "<g id=\"surface";
  const std::size_t at = svg.find(marker);
  if (at == std::string::npos) return;
  std::size_t end = at + marker.size();
  while (end < svg.size() && svg[end] >= '0' && svg[end] <= '9') ++end;
  const std::string id = "surface" + svg.substr(at + marker.size(), end - at - marker.size());
  for (const std::string& form : {"\"" + id + "\"", "#" + id + "\""}) {
    const std::string replacement = form.front() == '#' ? "#surface1\"" : "\"surface1\"";
    for (std::size_t p = svg.find(form); p != std::string::npos;
         p = svg.find(form, p + replacement.size()))
      svg.replace(p, form.size(), replacement);
  }
}

}  // namespace

void write_svg(const Figure& figure, const std::filesystem::path& path) {
  figure.validate();
  const Layout l = layout(figure);
  std::string svg;
  cairo_surface_t* surface =
      cairo_svg_surface_create_for_stream(append_to_string, &svg, l.width, l.height);
  cairo_svg_surface_restrict_to_version(surface, CAIRO_SVG_VERSION_1_1);
  cairo_t* cr = cairo_create(surface);
  draw_figure(cr, figure);
  const cairo_status_t drawing = cairo_status(cr);
  cairo_destroy(cr);
  cairo_surface_finish(surface);
  const cairo_status_t finishing = cairo_surface_status(surface);
  cairo_surface_destroy(surface);
  check_status(drawing, path);
  check_status(finishing, path);
  normalize_surface_id(svg);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(svg.data(), static_cast<std::streamsize>(svg.size()));
  out.flush();
  if (!out) throw InputError(path.string(), "cannot write the SVG file");
}

void write_png(const Figure& figure, const std::filesystem::path& path, double scale) {
  figure.validate();
  if (!(scale > 0.1 && scale <= 8.0))
    throw InputError("PNG scale", "must lie in (0.1, 8], got " + format_double(scale));
  const Layout l = layout(figure);
  cairo_surface_t* surface =
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, static_cast<int>(std::ceil(l.width * scale)),
                                 static_cast<int>(std::ceil(l.height * scale)));
  cairo_t* cr = cairo_create(surface);
  cairo_scale(cr, scale, scale);
  draw_figure(cr, figure);
  const cairo_status_t drawing = cairo_status(cr);
  cairo_destroy(cr);
  const cairo_status_t writing = cairo_surface_write_to_png(surface, path.c_str());
  cairo_surface_destroy(surface);
  check_status(drawing, path);
  check_status(writing, path);
}

}  // namespace papercraft::experiments
