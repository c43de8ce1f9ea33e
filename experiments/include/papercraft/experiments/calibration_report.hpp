#pragma once
// The outputs of `papercraft calibrate`: the fitted paper type file(s), a JSON summary, and a plot
// (SVG and PNG) of the data against both models. All files of one run are committed together
// through an OutputSet, so a failed run leaves nothing behind (docs/architecture.md, "Errors").

#include <filesystem>
#include <string>
#include <vector>

#include "papercraft/experiments/plot.hpp"
#include "papercraft/sim/calibration.hpp"

namespace papercraft::experiments {

struct CalibrationReportOptions {
  std::filesystem::path output_dir;
  /// Name of the fitted paper type; empty = "<paper_id>-calibrated". Only allowed when the data
  /// hold a single paper_id.
  std::string paper_type_name;
  bool write_svg = true;
  bool write_png = true;
  double png_scale = 2.0;  ///< pixels per point

  void validate() const;
};

struct CalibrationReportOutcome {
  std::vector<std::string> files;                ///< names written inside output_dir, sorted
  std::vector<std::string> paper_types_written;  ///< names of the fitted paper types
  std::vector<std::string> paper_ids_failed;     ///< selected fit did not converge: no type file
};

/// The figure: one panel per series and observable kind, with the data (error bars = the
/// uncertainties used in the fit), the elastica and linear fits, the reference paper type's
/// prediction if given, and the region where Eq. 4 overestimates by more than the threshold
/// shaded. Model curves use the series' mean grammage and the clamp angle of its first row.
Figure calibration_figure(const sim::MeasurementSet& data, const sim::CalibrationResult& result,
                          const sim::PaperType* reference = nullptr);

/// Writes calibration-summary.json, calibration.svg / calibration.png and one
/// <paper type name>.json per paper_id whose selected fits converged. Throws InputError (nothing
/// written) for an unusable output directory or options.
CalibrationReportOutcome write_calibration_report(const sim::MeasurementSet& data,
                                                  const sim::CalibrationResult& result,
                                                  const CalibrationReportOptions& options,
                                                  const sim::PaperType* reference = nullptr);

}  // namespace papercraft::experiments
