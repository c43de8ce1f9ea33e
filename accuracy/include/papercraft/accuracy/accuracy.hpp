#pragma once
// Accuracy reports (PaperCraft3D §7.2, Table 3): the errors of a build's vertex-pair distances
// against the virtual scene, and, for a scene, the errors the testbed predicts for the same pairs:
// the shell model's sag of the supported scene (check/verify.hpp) and a seeded Monte Carlo model
// of building by hand on the scene's real pieces and folds (tolerance.hpp). docs/accuracy.md.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "papercraft/accuracy/measurements.hpp"
#include "papercraft/accuracy/tolerance.hpp"

namespace papercraft::accuracy {

using Json = nlohmann::ordered_json;

/// One pair's measured error (§7.2: "percent error", |fabricated − virtual| / virtual).
struct PairError {
  std::string pair;
  double virtual_m = 0.0;
  std::optional<double> measured_m;  ///< the fabricated (or printed) distance
  double error_m = 0.0;              ///< measured − virtual (signed)
  double error_pct = 0.0;            ///< signed, % of virtual
  double abs_error_pct = 0.0;        ///< |error_pct|, the paper's percent error
  /// The error bar, % of virtual: the row's uncertainty of both readings combined
  /// (√2 · u / virtual), else the rounding of the two values as written (the sum of half a unit of
  /// each one's last digit, / virtual).
  double uncertainty_pct = 0.0;
  bool uncertainty_from_rounding = false;
};

/// Statistics over the pairs with a measured distance (abs_error_pct).
struct ErrorStats {
  int count = 0;
  double mean_pct = 0.0;
  double sd_sample_pct = 0.0;      ///< with n − 1 (the usual "±" of a small sample)
  double sd_population_pct = 0.0;  ///< with n
  double max_pct = 0.0;
  std::string max_pair;
  double mean_signed_pct = 0.0;
  int within_1pct = 0, within_2pct = 0, within_3pct = 0;  ///< abs_error_pct ≤ 1, 2, 3
};
ErrorStats error_stats(const std::vector<PairError>& errors);

/// The errors of the fabricated (printed: the printed_distance column) distances, one per pair
/// with such a value, in file order.
std::vector<PairError> pair_errors(const MeasurementFile& file, bool printed = false);

/// What the testbed predicts for one pair on a scene.
struct PairPrediction {
  std::string pair;
  Eigen::Vector3d a_m = Eigen::Vector3d::Zero(), b_m = Eigen::Vector3d::Zero();  ///< nominal, physical
  double nominal_m = 0.0;            ///< the scene's distance at the printed size
  double csv_virtual_m = 0.0;        ///< what the file says
  double sag_m = 0.0;                ///< deformed − nominal distance under self-weight (shell model)
  bool sag_nonlinear = false;
  /// The predicted error distribution (sag + the hand-build model), % of nominal, signed.
  double median_pct = 0.0, low_pct = 0.0, high_pct = 0.0;  ///< median and the 95 % band
  double mean_pct = 0.0, sd_pct = 0.0;
  /// One source at a time: each source's mean squared error (% squared) and its share of their
  /// sum; "sag" is the shell model's term.
  std::vector<std::pair<std::string, double>> source_mse_pct2;
  std::string dominant_source;
  double dominant_share = 0.0;
  /// The measured error, when the row has one, and whether it lies outside the 95 % band.
  std::optional<double> measured_pct;
  bool outside_band = false;
};

struct Prediction {
  std::string scene_file;
  std::string scene_name;
  double scale = 1.0;
  std::string paper;
  ToleranceOptions tolerances;   ///< resolved (thickness filled in)
  std::string thickness_source;  ///< where the thickness came from
  bool sag = true;               ///< the shell term was computed
  std::string sag_analysis;      ///< the verification's analysis line
  int pieces = 0, folds = 0, tab_joints = 0;
  std::vector<PairPrediction> pairs;
  std::vector<std::string> warnings;
  int outside_band = 0;
};

/// The whole report.
struct AccuracyReport {
  std::string file;
  std::vector<std::string> comments;
  std::vector<PairMeasurement> rows;
  std::vector<PairError> errors;           ///< fabricated
  ErrorStats stats;
  std::vector<PairError> printed_errors;   ///< 3D-printed, where given
  ErrorStats printed_stats;
  std::optional<Prediction> prediction;
  /// "published", "synthetic", ... : the provenances in the file, comma-separated.
  std::string provenance;
};

/// The report of a measurement file alone.
AccuracyReport make_report(const MeasurementFile& file);

/// accuracy.json: pairs, mean_error_pct, sd_error_pct (sample) with sd_kind, sd_population_pct,
/// max_error_pct, within_1pct/2pct/3pct, within_3pct_all, printed, prediction.
Json accuracy_json(const AccuracyReport& report);
/// accuracy.md: the same for a person (the plot linked as accuracy.png).
std::string accuracy_markdown(const AccuracyReport& report);
/// accuracy.html: self-contained, the plot embedded as a base64 PNG.
std::string accuracy_html(const AccuracyReport& report, const std::string& png_bytes);

/// RFC 4648 base64 of `bytes` (for the embedded figures).
std::string base64(const std::string& bytes);

}  // namespace papercraft::accuracy
