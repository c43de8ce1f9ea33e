#include "papercraft/accuracy/plot.hpp"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/format.hpp"

namespace papercraft::accuracy {

namespace {

constexpr double kPi = 3.141592653589793238462643383279502884;
constexpr const char* kFont = "DejaVu Sans";  // Debian fonts-dejavu-core; fontconfig falls back
constexpr double kWidth = 860.0, kHeight = 430.0, kPad = 14.0;
constexpr double kTitleSize = 15.0, kLabelSize = 10.5, kTickSize = 9.0, kNoteSize = 8.5;

struct Box {
  double x0, y0, x1, y1;
};

class Painter {
 public:
  Painter(cairo_t* cr, PlotLayout& layout) : cr_(cr), layout_(layout) {}
  cairo_t* cr() const { return cr_; }

  // Text at (x, y): align_x 0 left, 0.5 centre, 1 right; y is the baseline. The font shrinks
  // until the text is at most max_width wide, so nothing runs off the page.
  // Too long even at 6 pt, the middle of the text gives way to an ellipsis.
  void text(double x, double y, std::string t, double size, double align_x = 0.0, bool bold = false,
            double max_width = kWidth - 2.0 * kPad, bool vertical = false) {
    cairo_select_font_face(cr_, kFont, CAIRO_FONT_SLANT_NORMAL, bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
    cairo_text_extents_t e;
    for (;;) {
      cairo_set_font_size(cr_, size);
      cairo_text_extents(cr_, t.c_str(), &e);
      if (e.x_advance <= max_width || size <= 6.0) break;
      size = std::max(6.0, size * 0.92);
    }
    if (e.x_advance > max_width) {
      std::vector<std::string> glyphs;  // UTF-8 code points
      for (unsigned char c : t) {
        if ((c & 0xC0) != 0x80 || glyphs.empty()) glyphs.emplace_back();
        glyphs.back() += static_cast<char>(c);
      }
      while (e.x_advance > max_width && glyphs.size() > 1) {
        glyphs.erase(glyphs.begin() + static_cast<std::ptrdiff_t>(glyphs.size() / 2));
        const std::size_t half = glyphs.size() / 2;
        t.clear();
        for (std::size_t k = 0; k < glyphs.size(); ++k) t += (k == half ? "\u2026" : "") + glyphs[k];
        cairo_text_extents(cr_, t.c_str(), &e);
      }
    }
    cairo_save(cr_);
    cairo_translate(cr_, x, y);
    if (vertical) cairo_rotate(cr_, -kPi / 2.0);
    const double ox = -align_x * e.x_advance;
    cairo_move_to(cr_, ox, 0.0);
    cairo_show_text(cr_, t.c_str());
    cairo_restore(cr_);
    PlotText box{t, 0, 0, 0, 0};
    if (vertical) {
      box = {t, x + e.y_bearing, y - (ox + e.x_bearing + e.width), x + e.y_bearing + e.height, y - (ox + e.x_bearing)};
    } else {
      box = {t, x + ox + e.x_bearing, y + e.y_bearing, x + ox + e.x_bearing + e.width, y + e.y_bearing + e.height};
    }
    layout_.texts.push_back(box);
  }

  void rgb(double r, double g, double b) { cairo_set_source_rgb(cr_, r, g, b); }
  void line(double x0, double y0, double x1, double y1, double width) {
    cairo_set_line_width(cr_, width);
    cairo_move_to(cr_, x0, y0);
    cairo_line_to(cr_, x1, y1);
    cairo_stroke(cr_);
  }
  void rect(double x0, double y0, double x1, double y1) {
    cairo_rectangle(cr_, std::min(x0, x1), std::min(y0, y1), std::abs(x1 - x0), std::abs(y1 - y0));
    cairo_fill(cr_);
  }

 private:
  cairo_t* cr_;
  PlotLayout& layout_;
};

std::vector<double> ticks(double lo, double hi) {
  const double raw = (hi - lo) / 6.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  std::vector<double> out;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) out.push_back(std::abs(v) < 1e-12 ? 0.0 : v);
  return out;
}

void frame(Painter& p, const Box& b, double lo, double hi, const std::function<double(double)>& y_of,
           const std::string& title, const std::string& y_label) {
  p.rgb(0, 0, 0);
  cairo_set_line_width(p.cr(), 1.0);
  cairo_rectangle(p.cr(), b.x0, b.y0, b.x1 - b.x0, b.y1 - b.y0);
  cairo_stroke(p.cr());
  for (double t : ticks(lo, hi)) {
    const double y = y_of(t);
    p.rgb(0.88, 0.88, 0.88);
    p.line(b.x0, y, b.x1, y, 0.6);
    p.rgb(0, 0, 0);
    p.text(b.x0 - 4.0, y + 3.0, format_trimmed(t, 2), kTickSize, 1.0, false, 40.0);
  }
  p.text(0.5 * (b.x0 + b.x1), b.y0 - 8.0, title, kLabelSize + 1.0, 0.5, true, b.x1 - b.x0);
  p.text(b.x0 - 38.0, 0.5 * (b.y0 + b.y1), y_label, kLabelSize, 0.5, false, b.y1 - b.y0, true);
}

// Left: the signed percent error per pair with its error bar; the predicted median and 95 % band.
void per_pair_panel(Painter& p, const AccuracyReport& r, const Box& b) {
  std::vector<std::string> labels;
  for (const PairMeasurement& m : r.rows) labels.push_back(m.pair);
  double lo = -3.5, hi = 3.5;
  for (const PairError& e : r.errors) {
    lo = std::min(lo, e.error_pct - e.uncertainty_pct);
    hi = std::max(hi, e.error_pct + e.uncertainty_pct);
  }
  if (r.prediction)
    for (const PairPrediction& q : r.prediction->pairs) {
      lo = std::min(lo, q.low_pct);
      hi = std::max(hi, q.high_pct);
    }
  const double pad = 0.06 * (hi - lo);
  lo -= pad;
  hi += pad;
  auto y_of = [&](double v) { return b.y1 - (v - lo) / (hi - lo) * (b.y1 - b.y0); };
  frame(p, b, lo, hi, y_of, "Error per pair", "error (%), (fabricated - virtual) / virtual");
  for (double ref : {-3.0, 3.0}) {
    p.rgb(0.8, 0.2, 0.2);
    cairo_set_dash(p.cr(), std::vector<double>{4.0, 3.0}.data(), 2, 0.0);
    p.line(b.x0, y_of(ref), b.x1, y_of(ref), 0.8);
    cairo_set_dash(p.cr(), nullptr, 0, 0.0);
  }
  const double slot = (b.x1 - b.x0) / static_cast<double>(std::max<std::size_t>(labels.size(), 1));
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const double x = b.x0 + (static_cast<double>(i) + 0.5) * slot;
    p.rgb(0, 0, 0);
    p.text(x, b.y1 + 13.0, labels[i], kTickSize, 0.5, false, slot - 2.0);
    if (r.prediction) {
      for (const PairPrediction& q : r.prediction->pairs) {
        if (q.pair != labels[i]) continue;
        p.rgb(0.75, 0.82, 0.95);
        p.rect(x - 0.3 * slot, y_of(q.low_pct), x + 0.3 * slot, y_of(q.high_pct));
        p.rgb(0.15, 0.3, 0.75);
        p.line(x - 0.3 * slot, y_of(q.median_pct), x + 0.3 * slot, y_of(q.median_pct), 1.6);
      }
    }
    for (const PairError& e : r.errors) {
      if (e.pair != labels[i]) continue;
      p.rgb(0, 0, 0);
      p.line(x, y_of(e.error_pct - e.uncertainty_pct), x, y_of(e.error_pct + e.uncertainty_pct), 1.0);
      p.line(x - 3, y_of(e.error_pct - e.uncertainty_pct), x + 3, y_of(e.error_pct - e.uncertainty_pct), 1.0);
      p.line(x - 3, y_of(e.error_pct + e.uncertainty_pct), x + 3, y_of(e.error_pct + e.uncertainty_pct), 1.0);
      cairo_arc(p.cr(), x, y_of(e.error_pct), 3.2, 0.0, 2.0 * kPi);
      cairo_fill(p.cr());
    }
  }
  p.rgb(0.3, 0.3, 0.3);
  p.text(0.5 * (b.x0 + b.x1), b.y1 + 27.0,
         r.prediction ? "pair; dots: measured with error bars; blue: predicted median and 95 % band; red: ±3 %"
                      : "pair; dots: measured with error bars; red: ±3 %",
         kNoteSize, 0.5, false, b.x1 - b.x0);
}

// Right: the distribution of |error| (0.5 % bins), the mean and ± one sample standard deviation.
void distribution_panel(Painter& p, const AccuracyReport& r, const Box& b) {
  const ErrorStats& s = r.stats;
  double top = 4.0;
  for (const PairError& e : r.errors) top = std::max(top, std::ceil(e.abs_error_pct * 2.0 + 1e-9) / 2.0 + 0.5);
  const int bins = static_cast<int>(std::round(top / 0.5));
  std::vector<int> count(static_cast<std::size_t>(bins), 0);
  for (const PairError& e : r.errors)
    ++count[static_cast<std::size_t>(std::clamp(static_cast<int>(std::floor(e.abs_error_pct / 0.5)), 0, bins - 1))];
  const double most = std::max(1, *std::max_element(count.begin(), count.end()));
  auto x_of = [&](double v) { return b.x0 + v / top * (b.x1 - b.x0); };
  auto y_of = [&](double c) { return b.y1 - c / (most * 1.4) * (b.y1 - b.y0); };  // room for the notes
  frame(p, b, 0.0, most * 1.4, y_of, "Distribution of |error|", "pairs");
  if (s.count > 0) {
    p.rgb(0.85, 0.85, 0.85);
    p.rect(x_of(std::max(0.0, s.mean_pct - s.sd_sample_pct)), b.y0, x_of(s.mean_pct + s.sd_sample_pct), b.y1);
  }
  p.rgb(0.35, 0.55, 0.35);
  for (int k = 0; k < bins; ++k)
    if (count[static_cast<std::size_t>(k)] > 0) p.rect(x_of(0.5 * k) + 1, y_of(count[static_cast<std::size_t>(k)]), x_of(0.5 * (k + 1)) - 1, b.y1);
  p.rgb(0, 0, 0);
  for (double t : ticks(0.0, top)) p.text(x_of(t), b.y1 + 13.0, format_trimmed(t, 2), kTickSize, 0.5, false, 40.0);
  if (s.count > 0) {
    p.rgb(0.7, 0.1, 0.1);
    p.line(x_of(s.mean_pct), b.y0, x_of(s.mean_pct), b.y1, 1.5);
    p.rgb(0, 0, 0);
    p.text(b.x0 + 6.0, b.y0 + 14.0, "mean " + format_fixed(s.mean_pct, 2) + " % ± " + format_fixed(s.sd_sample_pct, 2) +
                                         " % (sample SD, n − 1)", kNoteSize, 0.0, false, b.x1 - b.x0 - 12.0);
    p.text(b.x0 + 6.0, b.y0 + 26.0, "within 3 %: " + std::to_string(s.within_3pct) + " of " + std::to_string(s.count),
           kNoteSize, 0.0, false, b.x1 - b.x0 - 12.0);
  } else {
    p.text(b.x0 + 6.0, b.y0 + 14.0, "no measured distances", kNoteSize, 0.0, false, b.x1 - b.x0 - 12.0);
  }
  p.rgb(0.3, 0.3, 0.3);
  p.text(0.5 * (b.x0 + b.x1), b.y1 + 27.0, "|error| (%); grey: mean ± one SD", kNoteSize, 0.5, false, b.x1 - b.x0);
}

void draw(cairo_t* cr, const AccuracyReport& r, PlotLayout& layout) {
  layout.width_pt = kWidth;
  layout.height_pt = kHeight;
  Painter p(cr, layout);
  p.rgb(1, 1, 1);
  cairo_paint(cr);
  p.rgb(0, 0, 0);
  p.text(kWidth / 2.0, kPad + kTitleSize, "Accuracy: " + r.file, kTitleSize, 0.5, true);
  const double top = kPad + kTitleSize + 34.0, bottom = kHeight - 58.0;
  per_pair_panel(p, r, {66.0, top, 500.0, bottom});
  distribution_panel(p, r, {570.0, top, kWidth - kPad - 6.0, bottom});
  p.rgb(0.3, 0.3, 0.3);
  std::string note = "Provenance: " + r.provenance + ".";
  if (r.prediction) note += " Prediction: scene '" + r.prediction->scene_name + "', " +
                            std::to_string(r.prediction->tolerances.samples) + " samples, seed " +
                            std::to_string(r.prediction->tolerances.seed) + ".";
  p.text(kPad, kHeight - kPad, note, kNoteSize, 0.0, false);
}

cairo_status_t append(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

std::string accuracy_png(const AccuracyReport& report) {
  constexpr double kScale = 2.0;
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, static_cast<int>(kWidth * kScale),
                                                        static_cast<int>(kHeight * kScale));
  cairo_t* cr = cairo_create(surface);
  cairo_scale(cr, kScale, kScale);
  PlotLayout layout;
  draw(cr, report, layout);
  cairo_destroy(cr);
  std::string bytes;
  const cairo_status_t status = cairo_surface_write_to_png_stream(surface, append, &bytes);
  cairo_surface_destroy(surface);
  PAPERCRAFT_ASSERT(status == CAIRO_STATUS_SUCCESS, "Cairo could not encode the PNG");
  return bytes;
}

std::string accuracy_svg(const AccuracyReport& report) {
  std::string bytes;
  cairo_surface_t* surface = cairo_svg_surface_create_for_stream(append, &bytes, kWidth, kHeight);
  cairo_t* cr = cairo_create(surface);
  PlotLayout layout;
  draw(cr, report, layout);
  cairo_destroy(cr);
  cairo_surface_finish(surface);
  cairo_surface_destroy(surface);
  return bytes;
}

PlotLayout accuracy_plot_layout(const AccuracyReport& report) {
  cairo_surface_t* surface = cairo_recording_surface_create(CAIRO_CONTENT_COLOR, nullptr);
  cairo_t* cr = cairo_create(surface);
  PlotLayout layout;
  draw(cr, report, layout);
  cairo_destroy(cr);
  cairo_surface_destroy(surface);
  return layout;
}

}  // namespace papercraft::accuracy
