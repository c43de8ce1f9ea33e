#pragma once
// The accuracy report's figure (docs/accuracy.md, "Outputs"), drawn with Cairo: the percent
// error per pair with its error bar (and, with a prediction, the predicted median and 95 % band),
// and the distribution of the errors (a histogram with the mean and ± one standard deviation).
// Cairo stays in plot.cpp; this header is std only.

#include <string>
#include <vector>

#include "papercraft/accuracy/accuracy.hpp"

namespace papercraft::accuracy {

/// The figure as PNG bytes (2 pixels per point) and as SVG text. Deterministic for a given Cairo
/// build and font set.
std::string accuracy_png(const AccuracyReport& report);
std::string accuracy_svg(const AccuracyReport& report);

/// What the figure draws, for checks: the page size in points and every piece of text with its
/// ink box (x0, y0, x1, y1 in points, y down).
struct PlotText {
  std::string text;
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
};
struct PlotLayout {
  double width_pt = 0.0, height_pt = 0.0;
  std::vector<PlotText> texts;
};
PlotLayout accuracy_plot_layout(const AccuracyReport& report);

}  // namespace papercraft::accuracy
