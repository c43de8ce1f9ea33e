#pragma once
// A scene (PaperCraft3D §3.3, §6 overview): components, the ground plane, the physical scale,
// the paper type and the user's bookmarked key views.

#include <Eigen/Core>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "papercraft/model/component.hpp"
#include "papercraft/model/operations.hpp"

namespace papercraft::model {

/// A key view (§5.4, §6: "user-bookmarked views of the scene"). Perspective camera, Z up.
struct Camera {
  std::string name;
  Eigen::Vector3d eye = Eigen::Vector3d(0.0, -1.0, 0.5);
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  double vertical_fov_deg = 40.0;
  int width_px = 1024;
  int height_px = 768;
  /// InputError naming the view if a value is unusable.
  void validate() const;
};

/// The ground plane z = height_m (docs/architecture.md, "Data model": Z is up, the ground is
/// z = 0), drawn as a rectangle of size_m around center_m.
struct GroundPlane {
  double height_m = 0.0;
  Eigen::Vector2d center_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d size_m = Eigen::Vector2d(1.0, 1.0);
  Eigen::Vector3d color = Eigen::Vector3d(0.82, 0.82, 0.80);
};

/// The support search's settings a scene file may fix (`settings.supports`, PaperCraft3D §6.1):
/// only what the file sets is held; the defaults live with the search (fab/supports.hpp) and the
/// command line overrides both.
struct SupportSettings {
  std::optional<double> k_visibility, k_deformation;  // kI, kD of Eq. 9
  std::optional<double> s_min_m;                      // S_min of Eq. 2
  std::optional<double> min_margin_m;                 // least support-polygon margin of a stable model
  std::optional<std::string> base;                    // Eq. 2's base: support_polygon, contact_area
  std::optional<double> d_m_m;                        // d_m of Eq. 4
  std::optional<std::vector<std::string>> views;      // key views to hide supports from
  std::optional<double> candidate_spacing_m;
  std::optional<std::vector<double>> thicknesses_m;
  std::optional<int> resolution_px;
  std::optional<bool> geodesic_distance;
  std::optional<std::string> physics;                 // "none" or "shell": fabricate --physics
  std::optional<std::string> fold_rule;               // "paper" or "supported_far_side" (D's fold supports)
  bool operator==(const SupportSettings&) const = default;
};

struct SceneSettings {
  /// Physical size of the fabricated scene over its model size (§6: "users specify the scale at
  /// which they want to print their scene").
  double physical_scale = 1.0;
  /// A paper type by name (data/papers/NAME.json) or by file path (§6: "the paper type they will
  /// be using").
  std::string paper_type = "printer-80gsm";
  GroundPlane ground;
  SupportSettings supports;
};

/// Where a component came from when it does not start with its own sheet: a cut into a new
/// component in another component's log, or a duplicate of another component (§4.2) taken when
/// that component's log had `operation` entries.
struct ComponentOrigin {
  enum class Kind { Cut, Duplicate };
  Kind kind = Kind::Cut;
  std::string component;
  std::uint32_t operation = 0;  // Cut: index of the cut in that log; Duplicate: entries replayed
  bool operator==(const ComponentOrigin&) const = default;
};

/// §4.2 colour and texture: a named entry faces are painted with. The texture is an image file
/// (read with OpenImageIO) laid on the sheet through the material coordinates: the image is
/// `texture_size_m` wide on the sheet (its height follows its aspect ratio), turned by
/// `texture_rotate_deg` and shifted by `texture_offset_m` — the adjustable mapping of §4.2.
struct Appearance {
  std::string name;
  Eigen::Vector3d color = Eigen::Vector3d(0.9, 0.9, 0.9);
  std::string texture;        // as written in the scene file (relative to it), "" for none
  std::string texture_path;   // resolved path
  double texture_size_m = 0.1;
  double texture_rotate_deg = 0.0;
  Eigen::Vector2d texture_offset_m = Eigen::Vector2d::Zero();
  int texture_width_px = 0, texture_height_px = 0;  // read from the file
  /// Texture coordinates of a material point (the image's u, v; repeats outside [0, 1]).
  Eigen::Vector2d texture_coordinates(const Eigen::Vector2d& material) const;
};

/// A face of a component and a point on it (material coordinates; default: the face's centroid).
struct FaceAnchor {
  std::string component;
  FaceSelector face;
  std::optional<Eigen::Vector2d> point_m;
};

/// An edge of a component.
struct EdgeAnchor {
  std::string component;
  EdgeSelector edge;
};

/// §4.2 pin: face a of one model on face b of another, at the two points, turned by
/// `rotate_deg` about the pin axis and shifted by `offset_m` within b's plane, `gap_m` apart (the
/// paper's thickness keeps glued sheets apart). By default a's back lies on b's front (normals
/// aligned); `flip` puts a on b's back side ("pinned to the wrong side of f1, it can be flipped
/// over"), and `front_down` glues a's front instead of its back (normals opposite). A lasting
/// relation: fabrication turns it into pin guides (§6.2).
struct Pin {
  FaceAnchor a, b;
  bool flip = false;
  bool front_down = false;
  double rotate_deg = 0.0;
  Eigen::Vector2d offset_m = Eigen::Vector2d::Zero();
  double gap_m = 1e-4;  // 80 g/m² printer paper is about 0.1 mm thick (docs/references.md)
  bool operator==(const Pin& o) const;
};

/// §4.2 tape: edge a of one model onto edge b of another; the faces meet at `angle_deg` across
/// the tape (the kernel's fold-angle convention: 0 continues b's face flat, + valley towards b's
/// front), slid by `slide_m` along it; `reversed` runs a's edge the same way as b's. Both edges
/// may belong to one component (two different boundary edges): a seam, such as a support tube's
/// (fab/support_components.hpp), which nothing moves.
struct Tape {
  EdgeAnchor a, b;
  double angle_deg = 0.0;
  double slide_m = 0.0;
  bool reversed = false;
  bool operator==(const Tape& o) const;
};

/// A named set of components that move together (§4.2 "groups").
struct Group {
  std::string name;
  std::vector<std::string> members;
  bool operator==(const Group&) const = default;
};

struct SceneComponent {
  std::string name;
  Eigen::Vector3d color = Eigen::Vector3d(0.93, 0.93, 0.90);       // front side, RGB in [0, 1]
  Eigen::Vector3d back_color = Eigen::Vector3d(0.93, 0.93, 0.90);  // back side
  Component component;
  std::optional<ComponentOrigin> origin;
  /// For split-off components: the source element of each element (index = id here).
  std::vector<VertexId> vertex_origin;
  std::vector<EdgeId> edge_origin;
  std::vector<FaceId> face_origin;
};

class Scene {
 public:
  std::string name = "scene";
  std::string description;
  SceneSettings settings;
  std::vector<Camera> views;

  /// Adds an empty component; InputError if the name is empty or taken.
  SceneComponent& add_component(const std::string& name);
  const std::vector<SceneComponent>& components() const { return components_; }
  std::vector<SceneComponent>& components() { return components_; }
  /// By name; InputError listing the names if there is none.
  SceneComponent& component(const std::string& name);
  const SceneComponent& component(const std::string& name) const;
  bool has_component(const std::string& name) const;
  const Camera& view(const std::string& name) const;

  /// Applies one log entry to a component. Scene-level effects: a cut into a new component adds
  /// that component (named by the cut); undoing such a cut removes it again (refused while the
  /// new component has operations of its own) and redoing it brings it back unchanged.
  ApplyResult apply(const std::string& component, const Operation& operation);

  /// Reorders the components to follow `names` (components not named keep their order, last).
  void order_components(const std::vector<std::string>& names);

  /// Runs Component::check_invariants on every component (InvariantError names the component).
  void check_invariants() const;

  // --- §4.2 assembly ---------------------------------------------------------------------------
  std::vector<Appearance> appearances;
  std::vector<Group> groups;
  std::vector<Pin> pins;
  std::vector<Tape> tapes;
  /// Folder that relative paths in the scene (textures) are taken from.
  std::string base_directory = ".";

  /// Adds an appearance, reading its texture (if any) with OpenImageIO; InputError if the name is
  /// taken or the image cannot be read.
  void add_appearance(Appearance appearance);
  /// Index of an appearance in `appearances`; InputError listing the names if there is none.
  int appearance_index(const std::string& name) const;
  /// The components a name stands for: a component, or the members of a group.
  std::vector<std::string> members_of(const std::string& component_or_group) const;
  /// Everything that moves with a component: its groups and whatever is pinned or taped to it,
  /// transitively.
  std::vector<std::string> attached(const std::string& component) const;
  void define_group(const std::string& name, const std::vector<std::string>& members);

  /// Pins or tapes; with `move`, first places a's model and everything attached to it (§4.2: "A
  /// subsequent tap of face f1 of a second model m1 indicates a desired location and alignment of
  /// the first model"), appending the rigid motion to their logs.
  void pin(const Pin& pin, bool move);
  void tape(const Tape& tape, bool move);
  /// Rigid motion, uniform scale and paint of a component or group (appended to the logs).
  void move(const std::string& target, const Transform& motion);
  void scale(const std::string& target, double factor, const Eigen::Vector3d& center);
  void paint(const std::string& target, const std::optional<FaceSelector>& face,
             const std::string& appearance);
  /// §4.2 duplicate: a copy of a component (as `new_name`) or of a group (members named
  /// member + suffix, the pins and tapes among them copied too); returns the new names.
  std::vector<std::string> duplicate(const std::string& target, const std::string& new_name_or_suffix);

  /// World geometry of anchors (for assembly, gestures and fabrication).
  Eigen::Vector3d anchor_point(const FaceAnchor& anchor) const;
  Eigen::Vector3d anchor_normal(const FaceAnchor& anchor) const;

 private:
  std::vector<SceneComponent> components_;
  /// Components removed by undoing the cut that made them, keyed by (source, record index).
  std::map<std::pair<std::string, std::uint32_t>, SceneComponent> detached_;
};

}  // namespace papercraft::model
