#pragma once
// The fabrication subcommands of `papercraft` (issue 5: support placement, PaperCraft3D §5-6.1;
// issue 6: guides, unfolding, sheets and the assembly order, §6.2-6.4): `fabricate` (with
// `--supports-only` it stops after the supports) and `sweep`. Plain options structs; CLI11 stays in
// main.cpp.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace papercraft::cli {

/// Every weight and threshold of the search as a command-line override: unset values come from
/// the scene's `settings.supports`, then from the defaults (fab/supports.hpp, docs/supports.md).
struct SupportFlags {
  std::optional<double> k_visibility, k_deformation;  // kI, kD (Eq. 9); one alone sets the other
  std::optional<double> s_min_m, d_m_m, candidate_spacing_m;
  std::optional<double> min_margin_m;  // off unless given (or set in the scene)
  std::string base;                          // Eq. 2's base: support_polygon or contact_area
  std::vector<std::string> views;            // empty: the scene's setting, else every key view
  std::vector<double> thicknesses_m;         // empty: the scene's setting or the default
  std::optional<int> resolution_px;
  bool geodesic_distance = false;
  std::optional<int> max_supports_per_model;
  bool no_pair_step = false;                 // the paper's one-support step only (SupportOptions::pair_when_stuck)
  bool no_retry = false;                     // one pass in the scene's order (SupportOptions::retry_failed_first)
  std::string paper_type;                    // empty: the scene's settings.paper_type
  int ring_views = 0;                        // extra key views on a ring around the models (§5.4)
  double ring_elevation_deg = 30.0;
};

struct FabricateOptions {
  std::filesystem::path scene;
  std::filesystem::path output_dir;
  bool supports_only = false;  // stop after the supports (no guides, unfolding, sheets, order)
  SupportFlags flags;
  /// Printed size over model size; unset: the scene's settings.physical_scale. Set, it is the
  /// scene's physical scale for the supports too (they are placed for the printed size).
  std::optional<double> scale;
  std::string paper = "letter";  // letter, a4, a3, legal, tabloid or WxHmm (layout.hpp parse_paper)
  double margin_mm = 10.0;
  double spacing_mm = 2.0;
  bool render = true;          // renders of every key view with the supports (white)
  bool visibility_png = false; // Fig. 8's colour-coded renders, one per model and view
  int width_px = 0, height_px = 0;
  bool times = true;           // wall times in the files (the only fields that vary between runs)
};
/// Places supports and writes, into output_dir: supports.json, support_steps.csv (one row per
/// greedy step), candidates.csv, STEM_supported.json (the scene with the supports as components)
/// and, unless render is off, STEM_supported_VIEW.png. Without supports_only it goes on with the
/// supported scene (fab/fabrication.hpp): layout.json, guides.json, both sides of every sheet
/// (sheet-NN-front.png/.svg, sheet-NN-back.png/.svg at 300 dpi, sheets.pdf), assembly.md,
/// assembly.json and fabricate.json (the summary). All files appear together or not at all.
/// Returns 0 when every model is stable, 3 when the search ended with a model short of a
/// condition (the files say which and why; the sheets are written all the same).
int run_fabricate(const FabricateOptions& options);

struct SweepOptions {
  std::filesystem::path scene;
  std::vector<std::string> params;  // NAME=START:STOP:STEP or NAME=V1,V2,...
  std::filesystem::path output_csv; // default: sweep-STEM.csv
  SupportFlags flags;
  bool times = true;
};
/// One row per setting (the cartesian product of the params, first param outermost): supports,
/// final I, D, S and status. Settings that leave the candidate pool alone (kI, kD, S_min, max
/// supports) reuse one SupportProblem.
int run_sweep(const SweepOptions& options);

}  // namespace papercraft::cli
