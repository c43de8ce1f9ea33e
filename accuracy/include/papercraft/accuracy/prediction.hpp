#pragma once
// The errors the testbed predicts for a report's pairs on a scene (docs/accuracy.md): the shell
// model's sag of the supported scene (check::run_verification: the deformed distance against the
// nominal one) and the hand-build Monte Carlo model (tolerance.hpp) on the scene's pieces.

#include "papercraft/accuracy/accuracy.hpp"
#include "papercraft/check/verify.hpp"
#include "papercraft/fab/fabricate.hpp"

namespace papercraft::accuracy {

struct PredictOptions {
  ToleranceOptions tolerances;
  /// The shell model's sag term (off: the hand-build model alone).
  bool sag = true;
  /// Supports placed first as fabricate places them (§6.1); off: the scene's own supports.
  bool place = true;
  check::VerifyOptions verify;
  /// The printable area the pieces are unfolded for (fab::guided_printable_area of the sheet).
  fab::PrintableArea printable;
  bool show_progress = true;
  /// InputError naming the bad value.
  void validate() const;
};

/// Where each of the file's pairs lies on `loaded` (physical metres): InputError naming the file,
/// line and column for an unlocated pair, a component the scene does not have, a vertex the
/// component does not have (or that is not live), a material point on none of its faces, or a
/// row whose scale is not the scene's.
std::vector<TrackedPoint> locate_pairs(const MeasurementFile& file, const fab::LoadedScene& loaded);

/// The sag term per pair (deformed − nominal distance, metres) from a verification of `loaded`.
std::vector<double> sag_terms(const std::vector<TrackedPoint>& points, const fab::LoadedScene& loaded,
                              const check::Verification& verification);

/// The whole prediction: locate, sag (unless off), the Monte Carlo model with every source and
/// with each source alone. InputError as locate_pairs and the verification say.
Prediction predict_errors(const MeasurementFile& file, const fab::LoadedScene& loaded,
                          const fab::SupportOptions& placement, const PredictOptions& options);

/// The report with its prediction (and the measured errors set beside each predicted pair).
void attach_prediction(AccuracyReport& report, Prediction prediction);

}  // namespace papercraft::accuracy
