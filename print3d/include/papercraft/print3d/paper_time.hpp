#pragma once
// The paper way's time for a scene: a model of the hours of cutting, folding and gluing fitted to
// PaperCraft3D's Table 2 (three scenes) against features measured on our example scenes, fitted
// with Ceres. Three points per stage: the fit is stated with its uncertainty, and it is a fit
// between related scenes (ours are made after §7.1), not a law. docs/print3d.md, "Paper time".

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "papercraft/model/scene.hpp"

namespace papercraft::print3d {

/// What a builder of the paper scene handles, measured on the scene at its physical scale.
struct SceneFeatures {
  double cut_length_m = 0.0;  ///< the sheets' outlines (live boundary edges): what scissors cut
  int folds = 0;              ///< live fold edges
  int joints = 0;             ///< pins and tapes: what is glued
  int pieces = 0;             ///< components
  double paper_area_m2 = 0.0; ///< live faces, one side
};
SceneFeatures measure_scene_features(const model::Scene& scene, double physical_scale);

/// One row of Table 2.
struct Table2Row {
  std::string scene;
  std::string scene_file;
  double cutting_h = 0.0, folding_h = 0.0, gluing_h = 0.0, total_h = 0.0;
};
/// data/measurements/papercraft3d-table2-hours.json (InputError naming the file and the field).
std::vector<Table2Row> load_table2(const std::filesystem::path& file);
/// The source tree's file ($PAPERCRAFT_DATA_DIR/measurements/... when that is set).
std::filesystem::path default_table2_file();

/// Each stage's hours proportional to one feature (hours = rate × feature): cutting to the cut
/// length, folding to the folds, gluing to the joints. One rate per stage from three points.
struct StageFit {
  std::string stage;    ///< "cutting", "folding", "gluing"
  std::string feature;  ///< "cut_length_m", "folds", "joints"
  double rate = 0.0;          ///< hours per unit of the feature (Ceres' least squares)
  double rate_sigma = 0.0;    ///< its standard error: residual_sigma / sqrt(sum of feature²)
  double residual_sigma = 0.0;  ///< sqrt(RSS / (n − 1)), hours: the scatter about the fit
  double feature_of(const SceneFeatures& f) const;
};

struct PaperTimeModel {
  std::array<StageFit, 3> stages;
  std::vector<Table2Row> rows;
  std::vector<SceneFeatures> features;  ///< per row, of our scene of that name
  int iterations = 0;                   ///< Ceres' iterations
  std::string solver_report;            ///< Ceres' brief report
};

/// Fits the rates with Ceres (one problem, nine residuals). InputError for fewer than two rows or
/// a feature that is zero on every row.
PaperTimeModel fit_paper_time(const std::vector<Table2Row>& rows, const std::vector<SceneFeatures>& features);
/// Loads the Table 2 file and the scenes it names from `scenes_dir`, measures them and fits.
PaperTimeModel fit_paper_time_from_files(const std::filesystem::path& table2_file,
                                         const std::filesystem::path& scenes_dir);
std::filesystem::path default_scenes_dir();

/// A scene's predicted hours per stage with a standard uncertainty (the residual scatter and the
/// rate's error: sqrt(s² + (x·σ_rate)²)); the total's adds the stages' in quadrature.
struct PaperTimeEstimate {
  SceneFeatures features;
  std::array<double, 3> stage_h{}, stage_sigma_h{};
  double total_h = 0.0, total_sigma_h = 0.0;
  PaperTimeModel model;
  std::optional<Table2Row> table_row;  ///< the scene's own row of Table 2, when it has one
};
PaperTimeEstimate estimate_paper_time(const PaperTimeModel& model, const SceneFeatures& features,
                                      const std::string& scene_file_name);

}  // namespace papercraft::print3d
