#pragma once
// Slicing the printable solid with PrusaSlicer's command line (Debian package `prusa-slicer`),
// headless `--export-gcode` with the project's own profile (data/print3d/prusaslicer-pla.ini),
// and the estimates read back from the G-code's comments. docs/print3d.md, "Slicing".

#include <Eigen/Core>
#include <filesystem>
#include <string>

#include "papercraft/print3d/solid.hpp"

namespace papercraft::print3d {

struct SlicerOptions {
  std::string executable = "prusa-slicer";  ///< a name looked up on PATH, or a path
  std::filesystem::path profile;            ///< empty: the project's data/print3d/prusaslicer-pla.ini
  Eigen::Vector3d printer_m = Eigen::Vector3d(0.2, 0.2, 0.2);
  double nozzle_m = 0.4e-3;
  /// PLA: 1.24 g/cm³ (NatureWorks Ingeo 4043D technical data sheet, specific gravity 1.24).
  double filament_density_kg_m3 = 1240.0;
  double filament_diameter_m = 1.75e-3;
  double price_per_kg = 20.0;  ///< a setting (currency per kg of filament), not a market figure
  double timeout_s = 1800.0;
  void validate() const;
};

enum class SliceStatus {
  Sliced,
  NotRun,         ///< slicing was not asked for
  SlicerMissing,  ///< the executable is not on PATH (reason names the Debian package)
  SlicerFailed,   ///< it ran and failed (reason: its last lines of output)
};
const char* to_string(SliceStatus status);

/// The estimates PrusaSlicer writes into its G-code's comments, and the support extrusion summed
/// over the G-code's ";TYPE:Support material" blocks.
struct GcodeEstimates {
  double print_time_s = 0.0;       ///< "; estimated printing time (normal mode) = 1h 2m 3s"
  double filament_mm = 0.0;        ///< "; filament used [mm] = "
  double filament_cm3 = 0.0;       ///< "; filament used [cm3] = "
  double filament_g = 0.0;         ///< "; total filament used [g] = " (or "; filament used [g] = ")
  double support_filament_mm = 0.0;  ///< extrusion (relative E) in the support blocks
  int layers = 0;                  ///< ";LAYER_CHANGE" lines
  bool has_time = false, has_filament = false;
};
/// Parses G-code text; InputError naming the line if a recognised comment has a malformed value.
GcodeEstimates parse_gcode_estimates(const std::string& gcode, const std::string& where);

/// "1d 2h 3m 4s" (any subset, in this order) in seconds; InputError for anything else.
double parse_slicer_duration(const std::string& text, const std::string& where);

struct SliceReport {
  SliceStatus status = SliceStatus::NotRun;
  std::string reason;
  std::string slicer_version;  ///< the first line of `prusa-slicer --help`, e.g. PrusaSlicer-2.5.0
  std::string command;         ///< what was run (file names only)
  GcodeEstimates estimates;
  double support_g = 0.0;      ///< support_filament_mm as mass (filament cross-section × density)
  double cost = 0.0;           ///< filament_g × price_per_kg / 1000
  std::string gcode;           ///< the G-code written
  std::string profile_text;    ///< the profile as passed to the slicer (with the overrides)
};

/// The project's profile (or options.profile) with the options' printer volume, nozzle and
/// filament values in place of its own: what the slicer is given.
std::string slicer_profile_text(const SlicerOptions& options);

/// Writes the solid as binary STL and the profile (with the printer volume, nozzle and filament
/// overrides) into a private temporary directory, runs the slicer there and reads the G-code.
SliceReport slice_solid(const SolidMesh& solid, const SlicerOptions& options);

/// The executable's full path found on PATH (or the path itself when it has a '/'), empty if none.
std::string find_executable(const std::string& name);

}  // namespace papercraft::print3d
