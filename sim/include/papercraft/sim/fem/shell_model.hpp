#pragma once
// The shell model: parts (triangle meshes of one material each, e.g. the components of a scene and
// their supports), supports (fixed degrees of freedom, ground contact), ties between parts (glued
// pins and tapes, rigid end plates) and loads (self-weight, point, line and surface loads).
// docs/fem.md describes the formulation; shell_analysis.hpp runs the analyses.
//
// Units are SI: metres, newtons, pascals, kilograms, radians. Every node has six degrees of freedom
// in global axes: the translations ux, uy, uz and the rotation-vector components rx, ry, rz.
// Z is up (docs/architecture.md, "Data model"); the ground, when enabled, is the plane
// z = height_m.
//
// A scene-level driver (fabrication side) adds one part per component and per support, ties the
// supports' top faces to the components they carry (tie_to_part) and enables ground contact;
// every analysis first checks that each connected group of parts is supported against all six
// rigid-body motions and names the parts of a group that is not.

#include <Eigen/Core>
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "papercraft/sim/fem/mesh.hpp"

namespace papercraft::sim::fem {

/// Linear-elastic shell material and its thickness: isotropic, or orthotropic in plane stress
/// (paper: axis 1 the machine direction MD, axis 2 the cross direction CD, docs/fem.md §1).
struct ShellMaterial {
  /// E (isotropic) or E1 = E_MD (orthotropic).
  double young_modulus_pa = 0.0;
  /// ν (isotropic) or ν12 = ν_MD,CD, the contraction along 2 under stress along 1; ν21 follows
  /// from the reciprocity ν21 = ν12 E2 / E1 (the compliance matrix is symmetric; R. M. Jones,
  /// *Mechanics of Composite Materials*, 2nd ed., 1999, ch. 2).
  double poisson_ratio = 0.3;
  double thickness_m = 0.0;
  /// Mass density; the self-weight per area is density · thickness · |g| (for paper that is the
  /// grammage times g). Zero means massless.
  double density_kg_m3 = 0.0;
  /// E2 = E_CD; 0 = isotropic (the element uses the isotropic law, E2 = E1 exactly).
  double young_modulus_2_pa = 0.0;
  /// In-plane shear modulus G12 of an orthotropic material; 0 = Huber's approximation
  /// G12 = √(E1 E2) / (2 (1 + √(ν12 ν21))) (M. T. Huber, "Die Theorie der kreuzweise bewehrten
  /// Eisenbetonplatte", Der Bauingenieur 4, 1923; the isotropic E / (2 (1 + ν)) when E1 = E2).
  /// Ignored when isotropic.
  double shear_modulus_pa = 0.0;

  bool orthotropic() const { return young_modulus_2_pa > 0.0; }
  /// E2 (= E for isotropic), ν21 (= ν), G12 (given, Huber's, or E / (2 (1 + ν))).
  double young_modulus_2() const { return orthotropic() ? young_modulus_2_pa : young_modulus_pa; }
  double poisson_ratio_21() const;
  double shear_modulus() const;
  /// Plate bending stiffness D = E t³ / (12 (1 − ν²)) (along axis 1 when orthotropic:
  /// D11 = E1 t³ / (12 (1 − ν12 ν21))).
  double bending_stiffness_n_m() const;
  /// Mass per area, kg/m² (= grammage).
  double mass_per_area_kg_m2() const { return density_kg_m3 * thickness_m; }
  /// Throws InputError (prefixed by `where`) unless E > 0, t > 0, density ≥ 0, all finite, and
  /// the plane-stress law is positive definite: −1 < ν < 0.5 (isotropic); E2 > 0, G12 ≥ 0 and
  /// ν12 ν21 < 1 (orthotropic).
  void validate(const std::string& where) const;
};

/// Degrees of freedom of a node (bits of a DofMask).
enum DofBit : unsigned {
  kUx = 1u,
  kUy = 2u,
  kUz = 4u,
  kRx = 8u,
  kRy = 16u,
  kRz = 32u,
};
using DofMask = unsigned;
inline constexpr DofMask kTranslations = kUx | kUy | kUz;
inline constexpr DofMask kRotations = kRx | kRy | kRz;
inline constexpr DofMask kAllDofs = kTranslations | kRotations;
/// "ux,uy,rz" etc.
std::string dof_mask_to_string(DofMask mask);
/// Name of DOF k ∈ [0, 6): "ux", "uy", "uz", "rx", "ry", "rz".
const char* dof_name(int k);

/// How nodes resting on the ground are supported.
enum class GroundContactKind {
  Glued,         ///< all six DOFs fixed (a glued tab, §5.1 "pinned to the ground")
  Sticking,      ///< translations fixed, rotations free (paper resting on a table, with friction)
  Frictionless,  ///< only uz fixed; the model must be held horizontally in some other way
};
/// "glued", "sticking" or "frictionless".
const char* to_string(GroundContactKind kind);
/// The degrees of freedom that ground contact of this kind fixes at a node on the ground: all six
/// (Glued), the translations (Sticking) or uz alone (Frictionless).
DofMask held_dofs(GroundContactKind kind);
/// The kind that to_string names `text`, among `accepted` (all three by default). Otherwise
/// InputError("ground hold '<text>'", "must be glued, sticking or frictionless"), naming only the
/// accepted kinds: {Glued, Sticking} gives "must be glued or sticking".
GroundContactKind parse_ground_contact(const std::string& text,
                                       const std::vector<GroundContactKind>& accepted = {
                                           GroundContactKind::Glued, GroundContactKind::Sticking,
                                           GroundContactKind::Frictionless});

struct GroundContact {
  bool enabled = false;
  double height_m = 0.0;
  /// Nodes with z ≤ height_m + tolerance_m rest on the ground.
  double tolerance_m = 1e-9;
  GroundContactKind kind = GroundContactKind::Sticking;
  /// Unilateral contact (linear statics only): nodes whose ground reaction would pull them down
  /// are released and may lift off; released nodes that would sink below the ground are pressed
  /// back on (active-set iteration). Not allowed with Glued.
  bool unilateral = false;
  void validate() const;
};

enum class TieKind {
  Rigid,  ///< translations and rotations (a glued seam or overlap: transmits forces and moments)
  Hinge,  ///< translations only (a joint that transmits no moment)
};
const char* to_string(TieKind kind);

/// A linear tie: the slave node follows a weighted combination of master nodes, each carrying the
/// slave rigidly: u_s = Σ w_k (u_k + θ_k × (x_s − x_k)) and (Rigid) θ_s = Σ w_k θ_k. One master
/// with weight 1 is a rigid link (or a merged node when the two coincide); three masters with
/// barycentric weights tie a node to a point of a triangle. In geometrically nonlinear analyses
/// the link offsets x_s − x_k are not rotated (exact for coincident nodes).
struct Tie {
  int slave = -1;
  std::vector<int> masters;
  std::vector<double> weights;
  TieKind kind = TieKind::Rigid;
  std::string label;  ///< for messages ("tape 3", "pin support 2 -> roof")
};

struct NodalLoad {
  int node = -1;
  Eigen::Vector3d force_n = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment_n_m = Eigen::Vector3d::Zero();
};

/// A force per length along a chain of nodes (lumped: each segment's share goes half to each end).
struct LineLoad {
  std::vector<int> nodes;
  Eigen::Vector3d force_per_length_n_m = Eigen::Vector3d::Zero();
};

/// A load per area on every triangle of a part: a fixed traction vector plus a pressure along
/// each triangle's normal (right-hand rule over its vertex order). Lumped: a third of each
/// triangle's force to each of its nodes.
struct SurfaceLoad {
  int part = -1;
  Eigen::Vector3d traction_n_m2 = Eigen::Vector3d::Zero();
  double pressure_pa = 0.0;
};

class ShellModel {
 public:
  struct Part {
    std::string name;
    long component_id = -1;  ///< the caller's id (a scene component, a support); -1 if none
    int first_node = 0;
    int node_count = 0;
    int first_element = 0;
    int element_count = 0;
    ShellMaterial material;
  };

  /// Adds a part; validates the mesh and the material (InputError naming the part). Returns the
  /// part index. Its vertex v becomes global node part.first_node + v.
  int add_part(const std::string& name, long component_id, const TriangleMesh& mesh,
               const ShellMaterial& material);
  /// A node with six DOFs that belongs to no element (e.g. the centre of a rigid end plate, which
  /// nodes are tied to). Returns its global index.
  int add_reference_node(const Eigen::Vector3d& position_m, const std::string& name);

  // --- Supports ---
  void fix(int node, DofMask dofs);
  void fix(const std::vector<int>& nodes, DofMask dofs);
  void set_ground_contact(const GroundContact& contact);

  // --- Ties ---
  void tie(int slave, int master, TieKind kind = TieKind::Rigid, const std::string& label = {});
  void tie_interpolated(int slave, const std::vector<int>& masters,
                        const std::vector<double>& weights, TieKind kind = TieKind::Rigid,
                        const std::string& label = {});
  /// Ties every node of `slaves` to the closest point of the surface of part `master_part`
  /// (barycentric weights of the closest triangle): glue between overlapping faces (a pin) or a
  /// tape along an edge, with non-matching meshes. Throws InputError naming the node if a slave is
  /// farther than max_gap_m from that surface.
  void tie_to_part(const std::vector<int>& slaves, int master_part, double max_gap_m,
                   TieKind kind = TieKind::Rigid, const std::string& label = {});
  /// Every node of `nodes` tied rigidly to `reference_node` (a rigid end plate, *RIGID BODY).
  void tie_rigid_body(int reference_node, const std::vector<int>& nodes,
                      const std::string& label = {});
  /// Ties every node of a later part that coincides (within tolerance_m) with a node of an earlier
  /// part to the earliest such node: glued seams between matching meshes. Returns the number of
  /// ties added.
  int tie_coincident_nodes(double tolerance_m, TieKind kind = TieKind::Rigid,
                           const std::string& label = "coincident");

  // --- Material directions (orthotropic parts) ---
  /// The direction of material axis 1 (MD) at element `e`, in global axes; the element uses its
  /// projection on its plane. Every element of an orthotropic part needs one (an analysis throws
  /// InputError naming the element otherwise); isotropic parts ignore it.
  void set_material_direction(int e, const Eigen::Vector3d& direction);
  /// The same direction for every element of part `part`.
  void set_part_material_direction(int part, const Eigen::Vector3d& direction);
  /// Zero where none was set.
  const Eigen::Vector3d& material_direction(int e) const;

  // --- Loads ---
  /// Self-weight of every part: density · thickness · acceleration per area (lumped). Default none.
  void set_gravity(const Eigen::Vector3d& acceleration_m_s2);
  void add_nodal_load(int node, const Eigen::Vector3d& force_n,
                      const Eigen::Vector3d& moment_n_m = Eigen::Vector3d::Zero());
  void add_line_load(const std::vector<int>& nodes, const Eigen::Vector3d& force_per_length_n_m);
  void add_surface_load(int part, const Eigen::Vector3d& traction_n_m2, double pressure_pa = 0.0);

  // --- Access ---
  int node_count() const { return static_cast<int>(positions_.size()); }
  int element_count() const { return static_cast<int>(elements_.size()); }
  int part_count() const { return static_cast<int>(parts_.size()); }
  const std::vector<Part>& parts() const { return parts_; }
  const Part& part(int index) const;
  /// Global node of vertex `vertex` of part `part`.
  int node(int part, int vertex) const;
  const Eigen::Vector3d& position(int node) const;
  const std::vector<Eigen::Vector3d>& positions() const { return positions_; }
  const std::array<int, 3>& element(int e) const { return elements_[static_cast<size_t>(e)]; }
  int element_part(int e) const { return element_part_[static_cast<size_t>(e)]; }
  /// Part of a node, or −1 for a reference node.
  int node_part(int node) const { return node_part_[static_cast<size_t>(node)]; }
  bool is_reference_node(int node) const { return node_part(node) < 0; }
  /// "node 12 (vertex 5 of part 'strip', component 3)" / "reference node 40 ('top plate')".
  std::string describe_node(int node) const;
  /// "part 'strip' (component 3)".
  std::string describe_part(int part) const;

  const std::vector<DofMask>& fixed_dofs() const { return fixed_; }
  const GroundContact& ground_contact() const { return ground_; }
  const std::vector<Tie>& ties() const { return ties_; }
  const Eigen::Vector3d& gravity() const { return gravity_; }
  const std::vector<NodalLoad>& nodal_loads() const { return nodal_loads_; }
  const std::vector<LineLoad>& line_loads() const { return line_loads_; }
  const std::vector<SurfaceLoad>& surface_loads() const { return surface_loads_; }
  /// Nodes in ground contact (empty unless enabled).
  std::vector<int> ground_contact_nodes() const;

  /// Consistent nodal load vector (6 per node, global axes) of every load: gravity, nodal, line
  /// and surface loads, lumped as described above.
  Eigen::VectorXd load_vector() const;

  /// Checks what can be checked without solving (InputError naming the element): node indices,
  /// ties (a slave that is fixed, tied twice, or tied in a cycle), loads finite. The rigid-body
  /// check needs the supports of the whole model and runs in every analysis.
  void validate() const;

 private:
  void check_node(int node, const char* what) const;

  std::vector<Part> parts_;
  std::vector<Eigen::Vector3d> positions_;
  std::vector<int> node_part_;
  std::vector<std::string> reference_names_;  // by node, empty for mesh nodes
  std::vector<std::array<int, 3>> elements_;
  std::vector<int> element_part_;
  std::vector<Eigen::Vector3d> material_direction_;  // by element
  std::vector<DofMask> fixed_;
  GroundContact ground_;
  std::vector<Tie> ties_;
  Eigen::Vector3d gravity_ = Eigen::Vector3d::Zero();
  std::vector<NodalLoad> nodal_loads_;
  std::vector<LineLoad> line_loads_;
  std::vector<SurfaceLoad> surface_loads_;
};

/// Global nodes of part `part` whose position satisfies `predicate`, ascending.
std::vector<int> select_nodes(const ShellModel& model, int part,
                              const std::function<bool(const Eigen::Vector3d&)>& predicate);

}  // namespace papercraft::sim::fem
