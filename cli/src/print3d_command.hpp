#pragma once
// `papercraft print3d`: the scene 3D printed instead of built from paper (PaperCraft3D §7.3,
// print3d/print3d.hpp): the printable solid (STL, 3MF), its printability, PrusaSlicer's
// estimates and the paper way's time beside them. Plain options struct; CLI11 stays in main.cpp.

#include <filesystem>
#include <optional>
#include <array>
#include <string>

namespace papercraft::cli {

struct Print3dCommandOptions {
  std::filesystem::path scene;
  std::filesystem::path output_dir;
  std::string scale;        ///< "1:6" or a number (printed size over the paper build's); empty: fit
  std::string fit_printer;  ///< "WxDxH" in mm: the printer, and the largest scale that fits it
  std::string printer;      ///< "WxDxH" in mm: the printer volume (default 200x200x200)
  double nozzle_mm = 0.4;
  std::optional<double> wall_mm;
  double overhang_deg = 45.0;
  bool slice = true;
  std::string slicer = "prusa-slicer";
  double price_per_kg = 20.0;
  bool paper_time = true;
  bool times = true;  ///< wall times in print3d.json (the only varying fields)
  bool stiffness = true;        ///< both builds' sag under self-weight (print3d/stiffness.hpp)
  bool paper_stiffness = true;  ///< off: the print's only (the jungle's shell model is slow)
  bool render = true;           ///< renders of the solid (needs X), embedded in print3d.html
  int width_px = 1200, height_px = 900;
};

/// Writes into output_dir, all together or nothing: print3d.json, print3d.md, print3d.html,
/// STEM_print.stl, STEM_print.3mf, STEM_slicer.ini, when sliced STEM_print.gcode and, when
/// rendering, STEM_print_oblique.png and STEM_print_below.png (thin features and overhangs
/// coloured; embedded in print3d.html). Returns 0 when the solid is
/// closed, fits the printer and was sliced; 3 when it was written but does not fit, or the slicer
/// is missing or failed (print3d.json says which). Bad input throws InputError (exit status 2).
int run_print3d(const Print3dCommandOptions& options);

/// "200x200x180" (mm) as metres; InputError naming `flag` otherwise.
std::array<double, 3> parse_volume_mm(const std::string& text, const std::string& flag);
/// "1:6", "1/6" or "0.1667"; InputError naming the flag otherwise.
double parse_scale(const std::string& text);

}  // namespace papercraft::cli
