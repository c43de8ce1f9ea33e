#pragma once
// `papercraft report`: accuracy reports of built scenes (docs/accuracy.md). `report accuracy`
// reads a vertex-pair measurement file (data/measurements/README.md) and, with a scene, predicts
// the errors of the same pairs (accuracy/prediction.hpp). Plain options struct; CLI11 stays in
// main.cpp.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "fab_commands.hpp"

namespace papercraft::cli {

struct ReportAccuracyOptions {
  std::filesystem::path csv;
  std::filesystem::path output_dir;
  /// The scene to predict on; empty: the measured errors alone.
  std::filesystem::path scene;
  /// Printed size over model size; unset: the file's scale column, else the scene's.
  std::optional<double> scale;
  std::string paper = "letter";  // the sheets the pieces are unfolded for (layout.hpp parse_paper)
  double margin_mm = 10.0;
  // The hand-build Monte Carlo model (accuracy::ToleranceOptions).
  int samples = 2000;
  std::uint64_t seed = 1;
  double cut_sd_mm = 0.3;
  double fold_sd_deg = 2.0;
  double tab_sd_mm = 0.5;
  std::optional<double> thickness_mm;
  bool fold_thickness = true;
  bool tab_thickness = true;
  // The shell model's sag (check::run_verification, linear).
  bool sag = true;
  bool place = true;  ///< supports placed first as fabricate places them; off: the scene's own
  SupportFlags flags;
  double mesh_size_m = 0.01;
  bool show_progress = true;
};

/// Writes into output_dir, all together or nothing: accuracy.json, accuracy.md, accuracy.html
/// (the figure embedded), accuracy.png and accuracy.svg. Returns 0. Bad input throws InputError
/// (exit status 2) before anything is written.
int run_report_accuracy(const ReportAccuracyOptions& options);

}  // namespace papercraft::cli
