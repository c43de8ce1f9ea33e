#pragma once
// A scene as fabrication sees it (PaperCraft3D §5-6): world geometry at the physical scale, the
// ground g, and the component models M.
//
// §6.1: "Any 3D scene contains a set of component models M ... and the ground plane (itself a
// model) g." Here a model is a set of components glued together by pins and tapes (they stand or
// fall together); components lying flat on the ground (a stage floor, a plaza) belong to g, and
// being pinned to them does not join models. §5.1: "if certain parts of a model are already
// resting on the ground, these faces are treated as already-existing supports with zero vertical
// length ... This includes any face of a model that is either pinned to or resting on the ground."

#include <Eigen/Core>
#include <string>
#include <vector>

#include "papercraft/fab/support/visibility.hpp"
#include "papercraft/model/scene.hpp"

namespace papercraft::fab {

struct GroundOptions {
  /// A face rests on the ground if every vertex is within this of the ground plane (pinned faces
  /// lie a paper thickness or two above whatever they are glued to) ...
  double height_tolerance_m = 0.002;
  /// ... and its normal is within this of vertical.
  double tilt_tolerance_deg = 10.0;
  void validate() const;
};

/// A live face of a component, in physical world coordinates (model coordinates times the scene's
/// physical scale).
struct FabFace {
  int component = 0;                 // index into scene.components()
  model::FaceId face;
  std::vector<Eigen::Vector3d> polygon;
  std::vector<Eigen::Vector2d> material;  // physical metres on the sheet (empty without a sheet)
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   // front
  Eigen::Vector3d vertex_average = Eigen::Vector3d::Zero();  // Eq. 3's per-face point
  double area_m2 = 0.0;
  double tilt_rad = 0.0;             // angle between the face's plane and the horizontal
  bool on_ground = false;
  int model = -1;                    // index into FabScene::models, -1 for ground faces
};

struct FabModel {
  std::string name;                  // its components' names joined by '+'
  std::vector<int> components;
  std::vector<int> faces;            // indices into FabScene::faces (ground-resting ones included)
  double area_m2 = 0.0;
  double mass_kg = 0.0;              // area × grammage of the scene's paper
};

struct FabScene {
  const model::Scene* scene = nullptr;
  double physical_scale = 1.0;
  double ground_height_m = 0.0;      // physical
  double grammage_kg_m2 = 0.0;
  std::vector<FabFace> faces;
  std::vector<FabModel> models;
  std::vector<bool> ground_component;  // per scene component: lies on the ground (part of g)
  std::vector<int> component_model;    // per scene component: its model, -1 for ground components
  /// Every live face as triangles (fans), with the model each belongs to (-1 for the ground's).
  std::vector<Triangle> triangles;
  std::vector<int> triangle_owner;
  std::vector<int> triangle_face;    // index into faces
  /// The key views at the physical scale.
  std::vector<ViewCamera> views;
};

/// Builds the fabrication view; `grammage_kg_m2` of the scene's paper type. InputError if the
/// scene has no models (nothing to fabricate) or a key view is bad.
FabScene build_fab_scene(const model::Scene& scene, double grammage_kg_m2, const GroundOptions& options = {});

}  // namespace papercraft::fab
