#pragma once
// Verification of a supported scene as it will be built (docs/verify.md): the shell model of
// check/simulate.hpp with every joint the printout makes and no other, under self-weight, and a
// verdict per model with its figures.
//
// As built: the guides (fab/print/guides.hpp, §6.2) make a tab for every edge the unfolding cuts
// (an edge between two faces of one component, continuous in the component's mesh, so joined in
// the shell model as in the paper) and for every scene tape (glued node to part, support seams
// node to node); pins glue the overlap of their faces (an area, not a point); faces resting on the
// ground and faces pinned to ground components are held (§5.1). Edges that only meet in space (the
// corners of a box folded from a cross) get no guide and stay open: simulate's --glue-seams is
// not used. Supports are those placed by §6.1 (`place`) or the prism components a supported scene
// holds (fabricate's STEM_supported.json), each with its seam tape and its glued tabs.

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "papercraft/check/simulate.hpp"
#include "papercraft/fab/fabricate.hpp"

namespace papercraft::check {

/// A model's verdict, the first of these that applies (most severe first: a mechanism or a
/// model that tips is not saved by anything below it).
enum class Verdict {
  Verified,        ///< "verified": none of the below
  Mechanism,       ///< "mechanism": a component moves as a rigid body by more than d_m
  Unstable,        ///< "unstable": the deformed centre of mass is outside the support polygon
  SupportBuckles,  ///< "support_buckles": a support's buckling factor is below the bound
  Sags,            ///< "sags": the largest sag exceeds d_m
};
std::string to_string(Verdict verdict);

/// When the geometrically nonlinear solution (docs/fem.md §2) is computed.
enum class NonlinearMode {
  Auto,    ///< "auto": where the linear sag is large against the thickness and near or over d_m
  Always,  ///< "always"
  Never,   ///< "never": linear only
};
/// "auto", "always" or "never"; InputError naming the value otherwise.
NonlinearMode parse_nonlinear_mode(const std::string& text);
std::string to_string(NonlinearMode mode);

struct VerifyOptions {
  /// The shell model (mesh sizes, ground hold, material overrides). Verification sets what "as
  /// built" fixes: no glued coincident edges, the as-built buckling variant only; its own
  /// nonlinear rule below.
  SimulateOptions shell;
  NonlinearMode nonlinear = NonlinearMode::Auto;
  /// Auto: the nonlinear solution is computed when some model's linear sag exceeds this share of
  /// d_m and is larger than the paper's thickness (linear plate theory holds for deflections
  /// small against the thickness: Timoshenko & Woinowsky-Krieger, Theory of Plates and Shells,
  /// ch. 13; a strip rising at 10° sags 1.0035 × its linear value, docs/fem.md §11, so 0.8 keeps
  /// every model whose verdict the nonlinear solution could change).
  double nonlinear_share_of_d_m = 0.8;
  /// Auto: at most this many load steps (tried ones included) and Newton iterations in all
  /// (docs/fem.md §2), so that a scene with near-mechanisms, where Newton crawls, ends in bounded
  /// time; the verdicts that are not certain by then use the linear solution, and the report says
  /// so. Deterministic, unlike a time limit. Always: no bound (sim's 1000 steps).
  int nonlinear_max_load_steps = 20;
  int nonlinear_max_newton_iterations = 40;
  /// A support buckles when its buckling factor (critical load / its load) is below this.
  double min_buckling_factor = 1.0;
  /// A component is a mechanism when more than this share of its displacement's squared norm is
  /// a rigid-body motion and it moves more than d_m: a cantilever of uniform stiffness under its
  /// own weight (Eq. 4's deflection curve) is 99.2 % rigid by that measure, so 0.999 leaves only
  /// parts whose bending is concentrated at a joint (a hinge).
  double mechanism_rigid_share = 0.999;
  /// InputError naming the bad value.
  void validate() const;
};

/// One support as verification reports it.
struct SupportCheck {
  std::string name;     ///< its component ("" for a tab support, part of its model's face)
  int model = -1;       ///< index into Verification::models
  std::string kind;     ///< fab::to_string(Candidate::Kind)
  double load_n = 0.0;  ///< the ground's reaction on its foot along its axis (SupportBuckling)
  double critical_load_n = std::numeric_limits<double>::infinity();  ///< as built, lowest mode
  double buckling_factor = std::numeric_limits<double>::infinity();  ///< critical / load
  std::string mode;           ///< "local" or "global" (SupportBuckling::mode_kind), "" without one
  double global_share = 0.0;  ///< SupportBuckling::global_share (NaN without a mode)
  std::string status;         ///< SupportBuckling::status_text
  bool shared = false;        ///< its buckling analysis was an earlier congruent support's
};

/// One model's verdict and its figures.
struct ModelCheck {
  std::string name;  ///< its components (supports left out) joined by '+'
  Verdict verdict = Verdict::Verified;
  std::vector<Verdict> failures;  ///< every verdict that applies, most severe first
  std::string reason;             ///< one line with the figures of the verdict
  std::vector<int> parts;     ///< SimulationResult::parts of its components (supports not included)
  std::vector<int> supports;  ///< indices into Verification::supports
  /// Largest downward deflection of its components (nonlinear where it was solved to full load).
  double largest_sag_m = 0.0;
  double linear_largest_sag_m = 0.0;
  bool sag_nonlinear = false;  ///< largest_sag_m is the nonlinear solution's
  std::string sag_component;
  long sag_face = -1;
  Eigen::Vector3d sag_position = Eigen::Vector3d::Zero();
  int samples = 0, samples_over_d_m = 0;  ///< §5.3 samples and those sagging more than d_m
  /// The nonlinear analysis stopped before full load once this model sagged more than d_m: the
  /// figures are at that load factor, lower bounds of the full load's.
  bool lower_bound = false;
  /// Its nonlinear solution, on a model of its own components, its supports and the ground
  /// (models share no joints, fab_scene.hpp), when it was solved.
  bool nonlinear_solved = false;
  std::string nonlinear_status;  ///< sim's status, and its reason where it is not success
  double nonlinear_load_factor = 0.0;
  bool nonlinear_stopped = false;  ///< stopped once it sagged more than d_m
  int nonlinear_load_steps = 0, nonlinear_newton_iterations = 0, nonlinear_dofs = 0;
  double lowest_buckling_factor = std::numeric_limits<double>::infinity();
  int weakest_support = -1;                                  ///< index into Verification::supports
  Eigen::Vector3d centre_of_mass = Eigen::Vector3d::Zero();  ///< deformed, with its supports
  /// Signed distance of the centre of mass (x, y) inside the convex hull of its held nodes
  /// (positive inside; −inf without any).
  double support_polygon_margin_m = -std::numeric_limits<double>::infinity();
  /// The components that move as rigid bodies (VerifyOptions::mechanism_rigid_share), the most
  /// rigid first: each with its rigid share and largest displacement (linear).
  struct RigidComponent {
    std::string component;
    double rigid_share = 0.0, displacement_m = 0.0;
  };
  std::vector<RigidComponent> mechanism;
  /// Every component of the model that moves more than d_m (linear), with its rigid share.
  std::vector<RigidComponent> moving;
};

struct Verification {
  bool placed = false;               ///< supports were placed by §6.1 first
  fab::PlacedSupports placement;     ///< the supports and the supported scene
  SimulationResult result;           ///< the shell model as built and its solutions
  std::vector<DeformationRow> rows;  ///< per §5.3 sample (support components' faces left out)
  std::vector<ModelCheck> models;
  std::vector<SupportCheck> supports;
  double d_m_m = 0.0;
  int samples_over_d_m = 0;
  bool nonlinear = false;  ///< the nonlinear solution was computed
  std::string analysis;    ///< which solutions and why, for a person
  /// Per model node: 0 where nothing fails, else the Verdict of the failure there (sagging more
  /// than d_m, a buckling support, a mechanism's component, an unstable model).
  std::vector<double> failing;
  double placement_seconds = 0.0, seconds = 0.0;
  bool all_verified() const;
};

/// The prism supports a supported scene holds as components (fabricate's STEM_supported.json:
/// components named support_N with a seam tape and pinned tabs, support_components.hpp), their
/// geometry read back from the components: axis along the creases, top at the first pin's end.
std::vector<SimSupport> supports_in_scene(const model::Scene& scene);

/// Verifies `loaded` (supports placed first with `placement` when `place`, else the scene's own
/// support components): InputError within the scene's file for a scene that cannot be verified
/// (a model with no ground contact or a free component, named before any solve; bad values).
Verification run_verification(const fab::LoadedScene& loaded, const fab::SupportOptions& placement,
                              bool place, const VerifyOptions& options);

/// Verifies a placement made on `loaded` with `problem` (fab::place_supports, or one extended
/// from it as check/physics.hpp does), the same way: InputError within the scene's file.
Verification verify_placement(const fab::LoadedScene& loaded, const fab::SupportProblem& problem,
                              const fab::PlacedSupports& placed, const VerifyOptions& options);

/// verify.json without "seconds" and "files" (docs/verify.md): samples_over_d_m, models (name,
/// verdict, figures), supports (name, load_n, buckling_factor, ...), the analysis.
fab::Json verification_json(const fab::LoadedScene& loaded, const Verification& verification,
                            const VerifyOptions& options);
/// verify.md: the same for a person.
std::string verification_markdown(const fab::LoadedScene& loaded, const Verification& verification);

}  // namespace papercraft::check
