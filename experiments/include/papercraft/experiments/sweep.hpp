#pragma once
// Sweeps of the support search (PaperCraft3D §6.1: "We tested different combinations to see what
// provided the best compromise"): the cartesian product of settings of kI, kD, S_min, d_m and the
// other weights and thresholds, each placed on one loaded scene, one CSV row per setting.

#include <string>
#include <vector>

#include "papercraft/check/physics.hpp"
#include "papercraft/fab/fabricate.hpp"

namespace papercraft::experiments {

/// One swept setting: its name (sweep_parameter_names) and its values.
struct SweepParameter {
  std::string name;
  std::vector<double> values;
};

/// kI, kD, S_min, min_margin, d_m, spacing, resolution, max_supports.
const std::vector<std::string>& sweep_parameter_names();

/// NAME=START:STOP:STEP (values rounded to 12 digits, so 0:1:0.1 gives 0.3) or NAME=V1,V2,...;
/// InputError naming the spec ("--param '...'") and the reason.
SweepParameter parse_sweep_parameter(const std::string& spec);

/// The settings of a sweep: one SupportOptions per row (the first parameter outermost), each
/// validated, with the parameters' values of each row.
struct SweepSettings {
  std::vector<SweepParameter> parameters;
  std::vector<fab::SupportOptions> options;
  std::vector<std::vector<double>> values;
};

/// Every setting of the product of `parameters` over `base`; a kD swept without kI sets
/// kI = 1 - kD and the other way round. InputError for a parameter given twice, more than
/// 100000 settings, a non-integer resolution or max_supports, or a setting that fails
/// SupportOptions::validate (named "sweep setting kD=1.5, ...").
SweepSettings expand_sweep(const fab::SupportOptions& base, std::vector<SweepParameter> parameters);

/// A row's placement verified and extended until it passes (check/physics.hpp), in figures.
struct SweepPhysicsRow {
  std::size_t supports = 0;  ///< after the supports verification added
  int supports_added = 0;
  int verified_models = 0;
  int samples_over_d_m = 0;  ///< by the shell model, of the final placement
  int verifications = 0;
  std::string reasons;  ///< the models not verified: why no support was added
};

struct SweepResult {
  SweepSettings settings;
  /// Per row with `physics` given to run_sweep, else empty.
  std::vector<SweepPhysicsRow> physics;
  std::vector<fab::SupportResult> results;  ///< per row
  std::vector<double> row_seconds;          ///< a row's search, plus the pool it built
  std::vector<char> reused_problem;         ///< 1 where the row reused an earlier row's pool
  std::size_t pools_built = 0;
  double seconds = 0.0;
};

/// Runs every setting on `loaded`. Settings that differ only in what SupportProblem::solve may
/// change share one problem (the pool, samples and visibility coverages), built once in order of
/// first appearance; each group's searches run over the cores (SupportProblem::solve_all: the
/// same results as one by one).
/// With `physics` (sweep --physics shell), each row's placement is then verified and extended as
/// fabricate --physics shell does (check::place_verified_supports, one row after another).
SweepResult run_sweep(const fab::LoadedScene& loaded, const SweepSettings& settings,
                      const check::PhysicsOptions* physics = nullptr);

/// The sweep's CSV: the swept values, the options, pool size, supports, models, stable models,
/// mean I and D, the largest S, the smallest margin, whether the pool was reused, search passes,
/// seconds (zero unless `times`), status and the models' reasons; with physics rows, their figures
/// after those (physics_supports, supports_added, verified_models, shell_samples_over_d_m,
/// verifications, physics_reasons).
std::string sweep_csv(const fab::LoadedScene& loaded, const SweepResult& sweep, bool times);

}  // namespace papercraft::experiments
