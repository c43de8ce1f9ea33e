#pragma once
// The mesh and FOLD subcommands of `papercraft`, with plain options structs (no CLI11
// here: only main.cpp includes it). Each returns the exit status; bad input throws
// papercraft::InputError, which main turns into "papercraft: error: ..." and status 2.

#include <filesystem>
#include <string>
#include <vector>

namespace papercraft::cli {

struct ImportCommandOptions {
  std::filesystem::path input;  // .obj .off .ply .stl or .fold
  std::filesystem::path scene;
  std::string name;             // of the new component
  bool create = false;          // start the scene file if it does not exist
  double scale = 1.0;           // file units to metres
  std::vector<double> translate_m;  // empty or X Y Z
  bool y_up = false;
  std::string merge = "auto";   // auto (STL only), always, never
  bool drop_degenerate = false;
  bool cut_to_develop = false;
  bool no_sheet = false;        // never look for material coordinates
  double fold_fraction = 1.0;   // FOLD: share of the crease pattern's fold angles
  int frame = -1;               // FOLD: frame of the folded state (-1 automatic)
  std::vector<double> color;    // empty or R G B in [0, 1]
};
/// Reads the file, prepares an import_mesh entry (the data goes into the scene file, so replay
/// needs no external file), adds it as a new component and saves the scene atomically. Prints
/// what preparing the mesh did and its angle-defect report.
int run_import(const ImportCommandOptions& options);

struct ExportCommandOptions {
  std::filesystem::path scene;
  std::filesystem::path output;  // .obj (+ .mtl beside it), .ply, .stl or .fold
  std::string component;         // empty: every component (FOLD: the only one)
  double scale = 1.0;            // metres to file units (PLY and STL)
  bool binary = false;           // PLY and STL
};
int run_export(const ExportCommandOptions& options);

}  // namespace papercraft::cli
