#pragma once
// The library entry points of fabrication (PaperCraft3D §5-6): a scene loaded for fabrication,
// the support options resolved from defaults, the scene's settings and a caller's overrides,
// supports placed on it (the greedy search of Eq. 11 and the supports as components), and the
// supported scene printed (§6.2-6.4). Every front end (the `papercraft` commands, the benchmarks,
// the tests) calls these, so "supports placed as fabricate places them" holds by construction.
// The JSON and CSV writers of the results live beside them.

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "papercraft/fab/print/fabrication.hpp"
#include "papercraft/fab/support/fab_scene.hpp"
#include "papercraft/fab/support/support_components.hpp"
#include "papercraft/fab/support/supports.hpp"
#include "papercraft/model/scene.hpp"
#include "papercraft/sim/paper_type.hpp"

namespace papercraft::fab {

/// Every weight and threshold of the search as a caller's override (a command line's flags):
/// unset values come from the scene's `settings.supports`, then from SupportOptions' defaults.
struct SupportOverrides {
  std::optional<double> k_visibility, k_deformation;  ///< kI, kD (Eq. 9); one alone sets the other
  std::optional<double> s_min_m, d_m_m, candidate_spacing_m;
  std::optional<double> min_margin_m;  ///< off unless given (or set in the scene)
  std::string base;                    ///< Eq. 2's base: support_polygon or contact_area
  std::vector<std::string> views;      ///< empty: the scene's setting, else every key view
  std::vector<double> thicknesses_m;   ///< empty: the scene's setting or the default
  std::optional<int> resolution_px;
  bool geodesic_distance = false;
  std::string fold_rule;               ///< which folds hold in D: paper or supported_far_side
  std::optional<int> max_supports_per_model;
  bool no_pair_step = false;  ///< the paper's one-support step only (SupportOptions::pair_when_stuck)
  bool no_retry = false;      ///< one pass in the scene's order (SupportOptions::retry_failed_first)
  std::string paper_type;     ///< a name or a file; empty: the scene's settings.paper_type
  int ring_views = 0;         ///< extra key views on a ring around the models (§5.4)
  double ring_elevation_deg = 30.0;
};

/// Defaults, then the scene's settings.supports, then the overrides (the most specific wins);
/// validated (InputError naming the bad value).
SupportOptions resolve_support_options(const model::Scene& scene, const SupportOverrides& overrides);

/// A scene as fabrication sees it: the scene, its paper type and its fabrication view (physical
/// units), with any ring views added to both.
struct LoadedScene {
  LoadedScene() = default;
  /// Copies and moves keep fab.scene pointing at this object's own scene.
  LoadedScene(const LoadedScene& other);
  LoadedScene(LoadedScene&& other) noexcept;
  LoadedScene& operator=(const LoadedScene& other);
  LoadedScene& operator=(LoadedScene&& other) noexcept;
  ~LoadedScene() = default;

  std::filesystem::path path;
  model::Scene scene;
  sim::PaperType paper;
  FabScene fab;
  /// The names of the components that are ground (FabScene::ground_component).
  std::vector<std::string> ground_components() const;
  /// "scene" for a path without a stem, else the file's stem (names the output files).
  std::string stem() const;
};

/// Loads `path` (model::load_scene), resolves its paper type (overrides.paper_type, else the
/// scene's; a file given by the caller is recorded by absolute path so the supported scene written
/// out resolves it from anywhere), builds its FabScene and adds the ring views. `physical_scale`,
/// when set, replaces the scene's (fabricate --scale: supports are placed for the printed size).
/// InputError naming the file and the reason.
LoadedScene load_for_fabrication(const std::filesystem::path& path, const SupportOverrides& overrides = {},
                                 std::optional<double> physical_scale = std::nullopt);

/// What placing supports gives: everything the outputs need.
struct PlacedSupports {
  SupportOptions options;
  SupportResult result;
  model::Scene supported;            ///< the scene with the supports as components (model units)
  std::vector<AddedSupport> added;   ///< what add_supports_to_scene added, per chosen support
  /// The supports as the print pipeline's assembly order takes them (tab supports, which extend
  /// their model's face, are not components).
  std::vector<AssemblySupport> assembly_supports() const;
  std::size_t support_count() const;
};

/// The setting-independent part of the search for `loaded` (SupportProblem), its InputErrors
/// (no key views, a view that sees nothing of the scene) named within the scene's file.
std::unique_ptr<SupportProblem> make_support_problem(const LoadedScene& loaded, const SupportOptions& options);

/// §6.1 on a loaded scene: the candidate pool, the greedy search of Eq. 11 (SupportProblem), and
/// the chosen supports added to a copy of the scene as components.
PlacedSupports place_supports(const LoadedScene& loaded, const SupportOptions& options);
/// The same with a problem the caller keeps (built from `loaded` with `options`), whose samples
/// and l_m serve it afterwards (the shell check compares with them).
PlacedSupports place_supports(const LoadedScene& loaded, const SupportProblem& problem,
                              const SupportOptions& options);

/// §6.2-6.4 on the supported scene, at its physical scale: unfolding, layout, guides, sheets and
/// the assembly order (fabricate_supported_scene). InputError named within the scene's file.
Fabrication print_supported_scene(const LoadedScene& loaded, const PlacedSupports& placed,
                                  FabricationSettings settings);

// --- Writers of the results (the files `fabricate --supports-only` and `fabricate` write) -----

using Json = nlohmann::ordered_json;

/// The options as supports.json records them.
Json support_options_json(const SupportOptions& options);
/// supports.json without "seconds" and "files": the pool, per model its status, reasons, terms
/// and supports (with each support's component, load and buckling load).
Json supports_json(const LoadedScene& loaded, const PlacedSupports& placed);
/// support_steps.csv: one row per greedy step (wall times as zero unless `times`).
std::string support_steps_csv(const SupportResult& result, const FabScene& fab, bool times);
/// candidates.csv: the whole pool and the step each chosen candidate was taken in.
std::string candidates_csv(const SupportResult& result, const FabScene& fab);
/// fabricate.json without "seconds" and "files".
Json fabrication_json(const LoadedScene& loaded, const PlacedSupports& placed, const Fabrication& fabrication,
                      const FabricationSettings& settings);
/// A CSV field, quoted when it holds a comma, a quote or a line break.
std::string csv_field(const std::string& text);

}  // namespace papercraft::fab
