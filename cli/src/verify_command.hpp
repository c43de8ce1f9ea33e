#pragma once
// `papercraft verify`: the scene's models checked as they will be built (check/verify.hpp), with
// the scene's own supports or, with --place, supports placed first as `fabricate --supports-only`
// places them (the same support flags). Plain options struct; CLI11 stays in main.cpp.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "fab_commands.hpp"

namespace papercraft::cli {

struct VerifyCommandOptions {
  std::filesystem::path scene;
  std::filesystem::path output_dir;
  /// Place supports first (§6.1 with the support flags); off: the scene's own support components.
  bool place = false;
  SupportFlags flags;
  /// Printed size over model size; unset: the scene's settings.physical_scale.
  std::optional<double> scale;
  // The shell model (check::SimulateOptions, check::VerifyOptions).
  double mesh_size_m = 0.01;
  double support_mesh_factor = 0.5;
  double buckling_mesh_factor = 0.25;
  std::string ground = "glued";
  std::string nonlinear = "auto";
  double min_buckling_factor = 1.0;
  /// The supports' buckling analyses side by side (the same results for any count).
  int threads = 2;
  std::optional<double> young_modulus_pa, poisson_ratio, thickness_m;
  /// Orthotropic paper (docs/verify.md "Orthotropic paper"): isotropic anyway; the layout that
  /// gives each face's MD; the default for the faces it does not give.
  bool isotropic = false;
  std::filesystem::path layout;
  std::string grain_default = "material-x";
  // Outputs.
  bool render = true;
  std::vector<std::string> render_views;  ///< empty: every key view
  int width_px = 0, height_px = 0;
  bool times = true;  ///< wall times in verify.json (the only varying fields)
};

/// Writes into output_dir, all together or nothing: verify.json, verify.md, STEM_sag.vtu (the sag
/// field, linear and nonlinear, and the failing regions) and, unless render is off,
/// STEM_failing_VIEW.png. Returns 0 when every model is verified, 3 otherwise. Bad input throws
/// InputError (exit status 2).
int run_verify(const VerifyCommandOptions& options);

}  // namespace papercraft::cli
