#pragma once
// The finer physical model of a fabricated scene (docs/fem.md §11): one shell model
// (sim/fem) of every component and every chosen support, loaded by its own weight, and the
// check of what the paper's D(m) and Eq. 4 assume against what that model predicts.
//
// The adapter: each non-ground component and each support component is one part (its live faces
// as sim's PolygonSurface, meshed by CGAL with a size bound); pins glue the nodes of face a that
// lie over face b to b's part (tie_to_part), tapes glue the nodes along edge a to b's part; faces
// resting on the ground (§5.1 "any face of a model that is either pinned to or resting on the
// ground") and faces pinned to a ground component have their nodes fixed. Self-weight from the
// scene's paper type (grammage → density, thickness, the bending modulus of Eq. 4). Every
// analysis first checks each connected group of parts for rigid-body motions its supports leave
// free (sim/fem), so a free component is an InputError naming it, not a singular factorization.

#include <Eigen/Core>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "papercraft/fab/support/fab_scene.hpp"
#include "papercraft/fab/support/support_components.hpp"
#include "papercraft/fab/support/supports.hpp"
#include "papercraft/model/scene.hpp"
#include "papercraft/sim/fem/meshing.hpp"
#include "papercraft/sim/fem/shell_analysis.hpp"
#include "papercraft/sim/fem/shell_model.hpp"
#include "papercraft/sim/paper_type.hpp"

namespace papercraft::check {

// The check reads what the support pipeline made: its scene, pool, result and components.
using fab::AddedSupport;
using fab::Candidate;
using fab::FabFace;
using fab::FabScene;
using fab::GroundOptions;
using fab::SupportProblem;
using fab::SupportResult;

/// How faces on the ground are held: sim's ground contact, glued (all six DOFs of their nodes
/// fixed: glued down, §5.1 "pinned to the ground") or sticking (translations fixed: resting with
/// friction; a face of nodes so held is still clamped as a whole, a single node is a hinge).
using GroundHold = sim::fem::GroundContactKind;
/// "glued" or "sticking" (sim::fem::parse_ground_contact); InputError naming the value otherwise.
GroundHold parse_ground_hold(const std::string& text);

/// Where a face's paper machine direction (MD) lies when no layout gives it (docs/verify.md,
/// "Orthotropic paper"): along the component's material (sheet) x or y axis; a face of a
/// component without a sheet takes its first edge.
enum class GrainDefault {
  MaterialX,  ///< "material-x"
  MaterialY,  ///< "material-y"
};
/// "material-x" or "material-y"; InputError naming the value otherwise.
GrainDefault parse_grain_default(const std::string& text);
std::string to_string(GrainDefault grain);

/// Each face's MD in the scene's axes, by component name and face id (fab/print/grain.hpp reads
/// it from a layout).
using FaceGrain = std::map<std::string, std::map<long, Eigen::Vector3d>>;

struct SimulateOptions {
  /// Upper bound on the triangles' edges of the components, metres (ours: 1 cm resolves the
  /// sag of a sheet between supports a few centimetres apart; docs/fem.md §11 has the study).
  double mesh_size_m = 0.01;
  /// Support parts: edges at most this times the prism side (and at most mesh_size_m), so each
  /// panel is crossed by a few elements.
  double support_mesh_factor = 0.5;
  /// Each prism support's buckling load from its own, finer model (edges ≤ factor × side):
  /// docs/fem.md §9 measured 3.105 N at h = side/5 against 3.06 N converged on a 10 mm prism.
  bool buckling = true;
  double buckling_mesh_factor = 0.25;
  int buckling_modes = 1;
  /// Also the two variants beside the support as built: closed ends (the paper's column) and the
  /// seam open. Off, only the as-built critical load is solved (a third of the work).
  bool buckling_variants = true;
  /// The distinct support shapes' analyses run on this many threads (each on its own model: the
  /// results are the same for any count).
  int buckling_threads = 1;
  GroundHold ground = GroundHold::Glued;
  /// A face is on the ground as fab_scene.hpp's GroundOptions says.
  GroundOptions ground_options;
  /// Nodes of a pinned face within the pin's gap plus this of the other face are glued to it;
  /// taped edges likewise.
  double tie_tolerance_m = 5e-4;
  /// Also glue the coincident edges within each model component (boundary edges that meet in
  /// space without a fold or tape between them, as a box folded from a cross has at its corners).
  /// Off: the components as they are built (support tubes' seams are scene tapes, glued as tapes).
  bool glue_component_seams = false;
  /// Also the geometrically nonlinear static solution (co-rotational, docs/fem.md §2): the linear
  /// one stays what the comparison with Eq. 4 (also linear) uses; the nonlinear one says how far a
  /// floppy part really sags. Its outcome is a status (a limit point ends it), not an error.
  bool nonlinear = false;
  /// Material overrides (what-if studies); unset: the paper type's values. An E override makes
  /// the material isotropic.
  std::optional<double> young_modulus_pa, poisson_ratio, thickness_m;
  /// The paper orthotropic (E_MD, E_CD, ν_MD,CD, G12 by Huber) where the paper type gives both
  /// E_MD and E_CD, unless this is set; else isotropic with its bending modulus.
  bool isotropic = false;
  /// Orthotropic: each face's MD from here (a layout), the others by grain_default.
  FaceGrain face_md;
  GrainDefault grain_default = GrainDefault::MaterialX;
  bool show_progress = true;
  /// InputError naming the bad value.
  void validate() const;
};

/// A chosen support as the simulation sees it (from SupportResult and add_supports_to_scene).
struct SimSupport {
  int candidate = -1;
  Candidate::Kind kind = Candidate::Kind::Vertical;
  std::string component;   ///< its component in the supported scene; "" for a tab (part of the model)
  std::string attached_to;
  double side_m = 0.0, length_m = 0.0;
  Eigen::Vector3d top = Eigen::Vector3d::Zero(), bottom = Eigen::Vector3d::Zero();  // physical
  double placement_load_n = 0.0;  ///< SupportResult::support_load_n (nearest-support shares)
  double placement_critical_n = std::numeric_limits<double>::infinity();  ///< sim/column's check
};
std::vector<SimSupport> sim_supports(const SupportResult& result, const std::vector<AddedSupport>& added);

/// The paper's shell material for a paper type (and the overrides). Orthotropic where the paper
/// type gives E_MD and E_CD (and neither `isotropic` nor an E override is set): E1 = E_MD,
/// E2 = E_CD, ν12 = ν_MD,CD (else 0.3), G12 by Huber's approximation. Otherwise isotropic: E the
/// bending modulus of Eq. 4, ν the geometric mean √(ν_MD,CD ν_CD,MD) where both are known (an isotropic
/// stand-in that respects ν₁₂/E₁ = ν₂₁/E₂ for E₁ ≈ E₂), else the one given, else 0.3; density =
/// grammage / thickness. `source` says where each value came from.
sim::fem::ShellMaterial paper_material(const sim::PaperType& paper, const SimulateOptions& options,
                                       std::string* source = nullptr);
/// Which material model paper_material gives and why, for a person: "orthotropic (E_MD ..., E_CD
/// ...)" or "isotropic: the paper type gives no E_MD and E_CD" and the like.
std::string material_model_text(const sim::PaperType& paper, const SimulateOptions& options);

/// One part of the model: a component of the supported scene.
struct SimPart {
  std::string component;
  int scene_component = -1;
  int support = -1;              ///< index into SimulationResult::supports, -1 for a model component
  int part = -1;                 ///< ShellModel part
  double mesh_size_m = 0.0;
  sim::fem::SurfaceMesh mesh;    ///< physical metres
  std::vector<model::VertexId> vertices;  ///< surface vertex k is the component's vertices[k]
  int fixed_nodes = 0, tied_nodes = 0;
};

/// Whether a support has a buckling factor, or why not.
enum class BucklingStatus {
  Ok,                     ///< "ok": the critical loads and, under an axial load, the factor
  OkBracing,              ///< "ok (no axial load from the ground: it braces the model)"
  Tab,                    ///< "tab (part of the model's face, not a column)"
  NoComponent,            ///< "no component": its component is not in the scene model
  NoGluedTopTab,          ///< "no glued top tab off the ground"
  NoGluedFoot,            ///< "no glued foot"
  NotComputed,            ///< "not computed (--no-buckling)"
  SolveFailed,            ///< the as-built variant's solve: the solver's message
  ClosedEndsSolveFailed,  ///< "closed ends: " and the solver's message
  OpenSeamSolveFailed,    ///< "open seam: " and the solver's message
};
/// The status's text; `solver_message` completes the *SolveFailed ones.
std::string to_string(BucklingStatus status, const std::string& solver_message = "");

/// The isolated buckling check of one prism support: its component alone, its foot clamped, its
/// top on a rigid plate that may only move along the axis (the paper's fixed-fixed column),
/// loaded along the axis. support_components.hpp folds three panels into a tube, tapes the last
/// panel's free edge to the first's (a scene tape: the seam) and glues one tab at each end, so
/// three variants: the seam glued by its tape and only the tabs held (critical_load_n: the
/// component as built); the seam glued and every node of the tube's end outlines held too (closed
/// ends bearing on the face and the ground: the paper's fixed-fixed column); and the seam open,
/// its tape left out (an open section whose free edges buckle early).
struct SupportBuckling {
  int support = -1;
  BucklingStatus status = BucklingStatus::NotComputed;  ///< Ok, or why there is no factor
  std::string solver_message;    ///< the solver's status and reason, for the *SolveFailed statuses
  /// The status as simulate.json's "buckling_status" says it (to_string).
  std::string status_text() const;
  double axial_load_n = 0.0;     ///< from the scene solution: the ground's reaction on its foot along its axis
  double self_weight_n = 0.0;    ///< the support's own weight (included in axial_load_n)
  double critical_load_n = std::numeric_limits<double>::infinity();  ///< FEM, lowest mode: seam glued, tabs held
  double closed_critical_load_n = std::numeric_limits<double>::infinity();  ///< seam glued, closed ends
  double open_seam_critical_load_n = std::numeric_limits<double>::infinity();  ///< seam open, tabs held
  double factor = std::numeric_limits<double>::infinity();           ///< critical (as built) / axial load
  bool cached = false;           ///< same geometry as an earlier support: its loads were reused
  /// The as-built lowest mode's share of lateral motion that translates whole cross-sections
  /// (binned along the axis): near 1 for Euler's global column mode, near 0 when the walls ripple
  /// and the sections distort (local plate buckling, docs/fem.md §9). NaN without a mode.
  double global_share = std::numeric_limits<double>::quiet_NaN();
  /// "global" (global_share ≥ 0.5), "local", or "" without a mode.
  std::string mode_kind() const;
  double euler_paper_n = 0.0;    ///< §5.3 as printed: 4π²EI/L², I = √3/32 (m_o⁴ − m_i⁴)
  int triangles = 0, dofs = 0;
  double seconds = 0.0;
};

struct SimulationResult {
  sim::fem::ShellModel model;
  sim::fem::ShellMaterial material;
  std::string material_source;
  std::string material_model;  ///< material_model_text
  /// Orthotropic: faces (of the scene model) whose MD came from SimulateOptions::face_md, and
  /// from grain_default.
  long grain_from_layout_faces = 0, grain_default_faces = 0;
  std::vector<SimPart> parts;
  std::vector<SimSupport> supports;
  sim::fem::ShellStaticResult statics;
  std::vector<SupportBuckling> buckling;  ///< one per support
  int pin_ties = 0, tape_ties = 0, seam_ties = 0, fixed_nodes = 0;
  /// Largest displacement magnitude and largest downward (−z) deflection: where.
  struct Extreme {
    double value_m = 0.0;
    int node = -1;
    int part = -1;
    long face_id = -1;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
  };
  Extreme largest_displacement, largest_sag;
  /// With SimulateOptions::nonlinear: the result (displacements at the load factor reached) and
  /// its extremes.
  bool has_nonlinear = false;
  sim::fem::NonlinearStaticResult nonlinear;
  Extreme nonlinear_largest_displacement, nonlinear_largest_sag;
  double nonlinear_seconds = 0.0;
  double mesh_seconds = 0.0, static_seconds = 0.0, buckling_seconds = 0.0, total_seconds = 0.0;
  const SimPart* part_of_component(int scene_component) const;
};

/// Builds and solves the shell model of `scene` (the supported scene: add_supports_to_scene's
/// output, or any scene taken as it is) with `supports` (may be empty). InputError for bad input:
/// a free component (named, with its free motions), a bad face (named), bad material values, a
/// pin or tape whose faces do not meet.
SimulationResult simulate_scene(const model::Scene& scene, const sim::PaperType& paper,
                                const std::vector<SimSupport>& supports, const SimulateOptions& options = {});

/// One row of the comparison of the shell model with D(m) (Eqs. 5-6) and Eq. 4: a §5.3 sample
/// point of a model (the V(m) that D averages over; face corners included).
struct DeformationRow {
  int model = 0;
  std::string model_name;
  std::string component;
  int sample = 0;                ///< index among the model's samples (SupportProblem::sample_points)
  long vertex_id = -1;           ///< the component vertex at this sample (a face corner), -1 if none
  long face_id = -1;             ///< the face it lies on
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< physical metres
  double tilt_deg = 0.0;         ///< of that face
  double shell_sag_m = 0.0;      ///< −u_z (downward positive) of the shell model at the point
  double shell_displacement_m = 0.0;  ///< |u|
  double shell_sag_nonlinear_m = std::numeric_limits<double>::quiet_NaN();  ///< −u_z, nonlinear (NaN if not run)
  double support_distance_m = 0.0;    ///< to the nearest c(m ∩ x) (Eq. 5's distance), infinite if none
  int nearest_support = -1;      ///< candidate id
  double l_m = 0.0;              ///< l_m(v) (Eq. 4 solved at d_m, capped by Greenhill)
  double eq4_sag_m = 0.0;        ///< Eq. 4's vertical tip deflection of a cantilever of that length
  double d_d_supports = 1.0;     ///< Eq. 6 over the contacts alone (the paper's D)
  double d_d_fold = 1.0;         ///< Eq. 6 for the nearest fold line (SupportProblem::sample_baseline; 1 without)
  double d_d = 1.0;              ///< the term the search's D averages: min of the two
  double clamp_distance_m = 0.0; ///< straight distance to the nearest node the model fixes or glues to another part
  double eq4_clamp_sag_m = 0.0;  ///< Eq. 4 at that distance
};

/// The comparison for every model of `original` (the scene before supports were added; its
/// SupportProblem gives the samples and l_m) with the contacts of `result` (ground pieces and
/// chosen supports). `sim` must be the simulation of the supported scene made from `original`;
/// Eq. 4 takes its material (SimulationResult::material), so both sides see the same paper.
std::vector<DeformationRow> compare_deformation(const SimulationResult& sim, const FabScene& original,
                                                const SupportProblem& problem, const SupportResult& result);

/// CSV (one header line, one line per row, shortest round-trip numbers, infinities as "inf").
std::string deformation_csv(const std::vector<DeformationRow>& rows);

}  // namespace papercraft::check
