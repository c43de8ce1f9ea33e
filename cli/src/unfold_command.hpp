#pragma once
// `papercraft unfold` (issue 6, PaperCraft3D §6.3): a mesh or a scene unfolded into overlap-free
// pieces and packed onto sheets. Plain options (CLI11 stays in main.cpp).

#include <filesystem>
#include <string>
#include <vector>

namespace papercraft::cli {

struct UnfoldCommandOptions {
  std::filesystem::path input;  // .obj .off .ply .stl mesh, or a scene .json
  std::filesystem::path output_dir;
  double scale = 0.0;            // printed size over model size; 0: the scene's (meshes: 1)
  std::string paper = "letter";  // letter, a4, a3, legal, tabloid, WxHmm
  double margin_mm = 10.0;
  double spacing_mm = 2.0;
  std::vector<std::string> components;  // scenes: only these (default all)
  bool quiet = false;
};

/// Writes DIR/layout.json and DIR/sheet-N.svg (N from 1), staged and renamed together; prints
/// pieces, sheets and paper use. Bad input throws InputError (exit 2).
int run_unfold(const UnfoldCommandOptions& options);

}  // namespace papercraft::cli
