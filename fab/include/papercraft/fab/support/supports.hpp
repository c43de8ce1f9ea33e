#pragma once
// Support placement (PaperCraft3D §5 and §6.1): the stability S (Eqs. 2-3), the deformation D
// (Eqs. 4-6), the visibility I (Eq. 7, visibility.hpp) and the greedy search of Eq. 11 over a pool
// of candidate supports, with the termination conditions of §6.1.

#include <Eigen/Core>
#include <optional>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "papercraft/fab/support/fab_scene.hpp"
#include "papercraft/fab/support/visibility.hpp"
#include "papercraft/sim/paper_type.hpp"

namespace papercraft::fab {

/// Every weight and threshold of the search. Values the paper gives carry its section; the rest
/// are ours (the paper does not state them) and are named as such.
struct SupportOptions {
  double k_visibility = 0.3;    ///< kI of Eq. 9 (§6.1: "k_D = 0.7 and k_I = 0.3")
  double k_deformation = 0.7;   ///< kD; kI + kD = 1 (§6.1)
  double s_min_m = 0.01;        ///< S_min of Eq. 2 (ours: 1 cm)
  /// Off (NaN, the default): "stable" is the paper's S <= S_min. Set: a stable model also needs
  /// its centre of mass at least this far inside its support polygon (the margin reported beside
  /// S; 0 = over the polygon at all). S is a centroid distance, so it can pass a model whose centre
  /// of mass lies just outside the polygon (the stage set's steps at scale 0.4: S 10 mm, margin
  /// -1 mm); this asks for the exact condition as well.
  double min_margin_m = std::numeric_limits<double>::quiet_NaN();
  bool uses_margin() const { return !std::isnan(min_margin_m); }
  /// What c(m ∩ g) of Eq. 2 is the centroid of. §5.2 calls it "the centroid of the model's base";
  /// Table 1 defines m ∩ g as "the planar region where they are attached".
  enum class Base {
    /// The support polygon (convex hull of every contact), as one would call a table's base the
    /// rectangle between its legs. Default: a narrow prism then moves the base as much as a wide
    /// flap does, so supports can bring S below S_min.
    SupportPolygon,
    /// The contact regions themselves, weighted by area (Table 1 read literally): a few square
    /// millimetres of prism foot hardly move the centroid of a ground-resting flap, so S may stay
    /// above S_min however many supports are added.
    ContactArea,
  };
  Base base = Base::SupportPolygon;
  double d_m_m = 0.003;         ///< d_m, the largest acceptable sag (ours: 3 mm), gives l_m by Eq. 4
  std::vector<std::string> views;       ///< key views to hide supports from; empty: all of them
  double candidate_spacing_m = 0.04;    ///< faces are segmented until every edge is shorter (§6.1)
  std::vector<double> thicknesses_m{0.008, 0.012, 0.016};  ///< prism sides (§6.1 "several thicknesses")
  int resolution_px = 512;      ///< of the visibility renderings
  double steep_deg = 60.0;      ///< faces steeper than this get angled supports (§5.1)
  double tab_max_height_m = 0.03;   ///< tab supports only this close to the ground (§5.1) ...
  double tab_max_mass_kg = 0.005;   ///< ... and only for models this light (ours: 5 g)
  double tab_depth_m = 0.015;       ///< the folded tab's depth on the ground
  double min_support_length_m = 0.005;  ///< lower faces count as resting on the ground
  bool curvature_supports = true;       ///< one per bend (§5.1)
  bool geodesic_distance = false;       ///< D along the surface instead of the straight line
  /// Folds count as line supports in D (§5.3 "if a large face is supported at its edges, bending
  /// may occur in the middle"): each sample starts at Eq. 6 for its distance to the nearest fold
  /// of at least fold_support_min_deg, not at 1. Off: Eq. 5 over the supports alone, so even a
  /// box's top needs prisms within l_m of every point.
  bool fold_supports = true;
  double fold_support_min_deg = 30.0;   ///< ours: a shallower fold (a bend's strips) is not stiff
  /// Which folds count as line supports for which samples (docs/supports.md, "Folds as line
  /// supports").
  enum class FoldRule {
    /// As the paper's §5.3 reads ("if a large face is supported at its edges"): every fold of the
    /// model, for every sample of the model, by straight distance. Default.
    Paper,
    /// Ours: a fold holds the samples of its own component on one side only if its far side is
    /// held: the faces reached from the fold's other face without crossing the fold's line
    /// include one resting on the ground or one pinned or taped to another component (the
    /// ground's included). A strip cantilevered from a fold does not hold the fold.
    SupportedFarSide,
  };
  FoldRule fold_rule = FoldRule::Paper;
  double sample_spacing_factor = 1.0 / 3.0;  ///< sample points every factor × l_m (§5.3)
  double load_safety_factor = 2.0;      ///< a support is overloaded above critical / this
  int max_supports_per_model = 60;
  /// Ours, not the paper's: when S is above S_min and no single candidate brings it down, take the
  /// member of the best pair that does (two side struts of a column on one glue flap). Off: the
  /// paper's one-support step, and such a model ends pool_exhausted.
  bool pair_when_stuck = true;
  /// Ours, not the paper's (it leaves the models' order open): when a model ends short of stable
  /// having lost candidates to other models' supports, search once more with those models first (the pool's candidates that intersect a placed
  /// support are discarded, §6.1, so the first models pick from the whole pool) and keep the pass
  /// with more stable models, the first on a tie. Off: one pass in the scene's model order.
  bool retry_failed_first = true;
  GroundOptions ground;
  /// InputError naming the bad value: weights not summing to 1, negative thresholds, ...
  void validate() const;
};

/// One candidate support (§5.1, §6.1).
struct Candidate {
  enum class Kind {
    Ground,     ///< a piece of a face resting on the ground: pre-selected, zero length
    Vertical,   ///< a triangular prism from a face's centroid straight down to the ground
    Angled,     ///< for steep faces, tilted by half the angle between face and ground normals
    Tab,        ///< a low, light face's lower boundary edge extended to the ground with a tab
    Curvature,  ///< between the first and last strips of a bend
  };
  Kind kind = Kind::Vertical;
  int id = 0;
  int model = 0;
  int face = 0;                    ///< FabScene face it attaches to
  Eigen::Vector3d top = Eigen::Vector3d::Zero();     ///< attachment point: c(m ∩ x)
  Eigen::Vector3d bottom = Eigen::Vector3d::Zero();  ///< foot on the ground (second end for Curvature)
  Eigen::Vector3d attach_normal = Eigen::Vector3d::UnitZ();  ///< normal of the glued face, pointing towards the support
  double side_m = 0.0;             ///< prism outer side (tab: its width)
  double length_m = 0.0;
  double footprint_area_m2 = 0.0;
  Eigen::Vector2d footprint_centroid = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> footprint;  ///< corners on the ground (for the support polygon)
  std::vector<Triangle> triangles;          ///< its surface (visibility, intersection)
  int curvature_component = -1;    ///< Curvature: the component and history record of its bend
  std::uint32_t curvature_record = 0;
  int face_end = -1;               ///< Curvature: the face at its second end
  int edge_slot = -1;              ///< Tab: the face's lower boundary edge (index in its edge list)
};

/// One greedy step (§6.1, Eq. 11), for the log.
struct SupportStep {
  int model = 0;
  int step = 0;
  int candidate = -1;
  double delta_z = 0.0;            ///< Z before minus Z after (Eq. 11's term)
  double visibility = 0.0, deformation = 0.0, stability_m = 0.0, margin_m = 0.0;
  double seconds = 0.0;            ///< wall time of the step
};

/// The outcome for one model (§6.1 "Termination": S ≤ S_min, every sheet supported, no support
/// overloaded). Status values are the reasons.
struct ModelSupports {
  enum class Status {
    Stable,           ///< all three conditions met
    PoolExhausted,    ///< candidates ran out first (the paper's "unable to find a solution")
    LimitReached,     ///< max_supports_per_model reached first
    NoSupportPossible,  ///< no ground contact and no candidate at all
  };
  Status status = Status::Stable;
  std::string reason;              ///< which conditions failed, in words
  std::vector<int> chosen;         ///< candidate ids, in the order added
  int pair_steps = 0;              ///< steps taken through SupportOptions::pair_when_stuck
  /// Its candidates discarded before its turn for intersecting other models' supports (§6.1).
  int candidates_lost_to_others = 0;
  double visibility = 0.0, deformation = 0.0, stability_m = 0.0;
  double margin_m = 0.0;           ///< signed distance of the projected centre of mass inside the
                                   ///< support polygon (convex hull of the contacts); < 0: outside
  bool stable_s = false, all_supported = false, none_overloaded = false;
  double unsupported_fraction = 0.0;  ///< sample points farther than l_m from every support
  std::vector<Eigen::Vector3d> unsupported_points;  ///< where they are (physical metres)
};

struct SupportResult {
  std::vector<Candidate> candidates;     ///< the whole pool (ids index it)
  std::vector<ModelSupports> models;     ///< per FabScene model
  std::vector<SupportStep> steps;
  std::vector<double> support_load_n;    ///< per candidate (chosen ones), its share of the weight
  std::vector<double> support_critical_n;  ///< per candidate, the buckling load (sim/column.hpp)
  double seconds_total = 0.0;
  double seconds_setup = 0.0;            ///< candidates, samples, coverages (shared by sweeps)
  std::size_t discarded_through_models = 0;
  /// The order the kept pass searched the models in (FabScene model indices), and how many
  /// passes ran (2 when SupportOptions::retry_failed_first searched again).
  std::vector<int> model_order;
  int passes = 1;
  bool all_stable() const;
};

/// The expensive, setting-independent part of a search, reusable across settings (sweeps): the
/// candidate pool, sample points, and every candidate's visibility coverage and distances.
class SupportProblem {
 public:
  SupportProblem(const FabScene& scene, const sim::PaperType& paper, const SupportOptions& options);
  ~SupportProblem();
  SupportProblem(const SupportProblem&) = delete;
  SupportProblem& operator=(const SupportProblem&) = delete;

  /// Runs the greedy search with `options` (only the weights and thresholds that do not change
  /// the pool may differ from the construction's: k_visibility, k_deformation, s_min_m, min_margin_m,
  /// max_supports_per_model, load_safety_factor). InputError otherwise.
  SupportResult solve(const SupportOptions& options) const;
  SupportResult solve() const;
  /// solve() for each of `settings` (the same restrictions apply), spread over up to `threads`
  /// threads (0: one per core). Results come in the order given, each equal to what solve() of
  /// that setting returns, bit for bit; an InputError of a setting is thrown after all finish
  /// (the first in order). Progress is shown per setting, not per model.
  std::vector<SupportResult> solve_all(const std::vector<SupportOptions>& settings, int threads = 0) const;

  const std::vector<Candidate>& candidates() const;
  /// Stability terms of a model with the given supports (for tests and reports).
  double stability_m(int model, const std::vector<int>& supports) const;
  double margin_m(int model, const std::vector<int>& supports) const;
  double deformation(int model, const std::vector<int>& supports) const;
  double max_unsupported_length_m(double tilt_rad) const;  ///< l_m (Eq. 4 with d_m)
  std::size_t sample_count(int model) const;
  /// The §5.3 sample points of a model (physical metres) and each one's l_m(v).
  std::vector<Eigen::Vector3d> sample_points(int model) const;
  std::vector<double> sample_reach_m(int model) const;
  /// Each sample's Eq. 6 value before any support: for the nearest fold line that holds it
  /// (SupportOptions::fold_rule) with fold supports, 1 otherwise.
  std::vector<double> sample_baseline(int model) const;
  /// The same under `rule` (the problem's other options), for comparing the two rules on one
  /// placement.
  std::vector<double> sample_baseline(int model, SupportOptions::FoldRule rule) const;
  /// Eq. 7 for model m with the given supports of it, from the key views of this problem.
  double visibility(int model, const std::vector<int>& supports) const;
  /// The key views this problem uses (after SupportOptions::views).
  const std::vector<ViewCamera>& views() const;
  /// Eq. 7 for model m from each key view alone, with `supports` (candidates of any model, each
  /// added as a support of its own model, as the greedy search adds them).
  std::vector<double> visibility_per_view(int model, const std::vector<int>& supports) const;
  /// Eq. 7 for model m with `supports` (as visibility_per_view) and each of `extra` (candidates
  /// of m) added alone, scored as the greedy search scores a step (Eq. 11), without casting a ray.
  std::vector<double> visibility_with_each(int model, const std::vector<int>& supports,
                                           const std::vector<int>& extra) const;
  /// Whether two candidates' bodies intersect (§6.1 discards such candidates).
  bool clashes(int a, int b) const;
  /// Each support's share of model m's weight with the contacts `supports` (ground pieces
  /// included), and the support's buckling load (§5.3's column check, sim/column.hpp).
  std::vector<std::pair<int, double>> support_loads(int model, const std::vector<int>& supports) const;
  double critical_load_n(int candidate) const;

 private:
  struct Impl;
  // Owned, so that a constructor that throws (a view that sees nothing) frees what it built.
  std::unique_ptr<Impl> impl_;
};

/// `base` with what the scene file's `settings.supports` sets (model/scene.hpp SupportSettings).
SupportOptions apply_scene_settings(const model::SupportSettings& settings, SupportOptions base = {});

/// `count` extra key views on a ring around the scene's models, `elevation_deg` above the
/// horizontal, all looking at the models' bounding-box centre from far enough to frame them (for
/// the §5.4 study of many views). Named ring_1..ring_count; the first looks from -y.
std::vector<ViewCamera> ring_views(const FabScene& scene, int count, double elevation_deg = 30.0,
                                   int size_px = 512);

const char* to_string(Candidate::Kind kind);
const char* to_string(SupportOptions::Base base);
/// "support_polygon" or "contact_area"; InputError naming the value otherwise.
SupportOptions::Base parse_base(const std::string& text);
const char* to_string(ModelSupports::Status status);
/// "paper" or "supported_far_side".
const char* to_string(SupportOptions::FoldRule rule);
/// "paper" or "supported_far_side"; InputError naming the value otherwise.
SupportOptions::FoldRule parse_fold_rule(const std::string& text);

/// Eq. 6, d_D: l / l_m(v) - 1 for a sample `distance_m` from the nearest contact when that is
/// within 2 l_m(v), else 1 (from -1, at a contact, to 1, too far from any).
double deformation_term(double distance_m, double l_m);

}  // namespace papercraft::fab
