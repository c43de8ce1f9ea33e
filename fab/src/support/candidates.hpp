#pragma once
// Internal: the candidate pool of §6.1 ("we segment the faces of the scene until all edge lengths
// are below a predefined length ... and then attach supports at several different thicknesses to
// the centroid of each of these newly-created faces") and the geometric tests on it.

#include <vector>

#include "papercraft/fab/support/supports.hpp"

namespace papercraft::fab::detail {

/// A convex piece of a face after segmentation.
struct FacePiece {
  int face = 0;
  std::vector<Eigen::Vector3d> polygon;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // area centroid
  double area_m2 = 0.0;
};

/// Cuts every face into convex pieces no wider than `spacing` along either axis of the face's
/// frame (a grid laid on the sheet).
std::vector<FacePiece> segment_faces(const FabScene& scene, double spacing_m);

/// The whole pool, ids in order: ground pieces first, then supports per piece and thickness, tabs,
/// curvature supports. Candidates that pass through a model are left out (and counted).
std::vector<Candidate> make_candidates(const FabScene& scene, const std::vector<FacePiece>& pieces,
                                       const SupportOptions& options, std::size_t* discarded);

/// The triangles of a triangular prism of outer side `side` from a to b.
std::vector<Triangle> prism_triangles(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double side);

/// The shortest of the three edges of a ground-standing prism support (Vertical or Angled), in
/// metres, between the glued face's plane and the ground: the tube as support_components.cpp folds
/// it (panel 0 horizontal in the face's plane, the third edge on the face's downhill side). Under a
/// face tilted towards the steep angle a short support's downhill edge reaches the face below
/// the ground: then it is negative and the tube cannot be folded (§5.1).
double shortest_tube_edge_m(const Candidate& c);

/// True if two supports' bodies cross (their ends trimmed, so supports sharing a face do not).
bool supports_intersect(const Candidate& a, const Candidate& b);

}  // namespace papercraft::fab::detail
