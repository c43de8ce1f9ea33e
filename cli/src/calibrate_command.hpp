#pragma once
// `papercraft calibrate`: fit paper bending stiffness and Young's modulus to cantilever
// measurements. Plain options struct; CLI11 stays in main.cpp.

#include <string>

namespace papercraft::cli {

struct CalibrateOptions {
  std::string csv;                  ///< measurements file (data/measurements/README.md schema)
  std::string model = "elastica";   ///< "linear" (Eq. 4) or "elastica"
  bool robust = false;              ///< robust loss against outliers
  std::string loss = "huber";       ///< "huber" or "cauchy" (with robust)
  double loss_scale = 0.0;          ///< 0 = the loss's classical default
  bool fit_clamp_offset = false;    ///< also fit a clamp-angle offset
  std::string output_dir;           ///< default: calibration-<csv stem>
  std::string paper_type;           ///< reference/base paper type, by name or .json path
  std::string papers_dir;           ///< directory searched for paper types by name
  std::string name;                 ///< name of the fitted paper type (single paper_id only)
  bool no_png = false;
  bool no_svg = false;
  bool quiet = false;               ///< no per-series text on stdout

  /// Throws InputError naming the first bad option.
  void validate() const;
};

/// Runs the calibration and writes its outputs. Returns 0 when every selected fit converged, 1
/// when some did not (the summary says which; no paper type is written for them). Bad input
/// throws InputError (the CLI maps it to exit status 2).
int run_calibrate(const CalibrateOptions& options);

}  // namespace papercraft::cli
