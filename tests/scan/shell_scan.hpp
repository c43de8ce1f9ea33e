#pragma once
// A synthetic scan of a scene as the shell model says it stands (check/simulation.hpp): the
// supported scene's shell mesh with every node moved by its static displacement u, measured
// against the nominal supported scene, taken in its frame (a registered scanner). The distances
// are the sag: a node inside a flat patch of paper (every element around it in one plane of
// normal n) moved by a small u lies |n . u| from the nominal surface; no node lies farther than
// |u| from it (its nominal position is on the surface). Per model, the largest distance is at
// least the largest |n . u| of those nodes and at most the largest |u|.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "papercraft/check/simulation.hpp"
#include "papercraft/fab/fabricate.hpp"
#include "papercraft/scan/scan.hpp"

namespace papercraft::scan_test {

struct ShellScan {
  check::Simulation simulation;
  fab::FabScene fab;  ///< of the supported scene
  scan::Reference reference;
  scan::ScanData scan;                ///< point k is shell node k, displaced
  std::vector<double> normal_part_m;  ///< per node: |n . u| inside a flat patch, NaN elsewhere
  std::vector<int> node_model;        ///< per node: its model in `fab` (-1: ground)
};

inline ShellScan shell_scan(const fab::LoadedScene& loaded) {
  ShellScan s;
  check::SimulateOptions so;
  so.buckling = false;
  so.show_progress = false;
  s.simulation = check::run_simulation(loaded, fab::resolve_support_options(loaded.scene, {}), false, so);
  s.fab = fab::build_fab_scene(s.simulation.placed.supported, loaded.paper.grammage_kg_m2.value);
  s.reference = scan::reference_from_fab_scene(s.fab, "supported scene");
  const sim::fem::ShellModel& model = s.simulation.result.model;
  const std::vector<Eigen::Vector3d>& u = s.simulation.result.statics.displacements_m;
  const std::size_t nodes = model.positions().size();
  s.scan.source = "shell model (synthetic scan)";
  for (std::size_t n = 0; n < nodes; ++n) s.scan.points_m.push_back(model.positions()[n] + u[n]);
  std::vector<Eigen::Vector3d> normal(nodes, Eigen::Vector3d::Zero());
  std::vector<bool> flat(nodes, true);
  for (int e = 0; e < model.element_count(); ++e) {
    const auto& t = model.element(e);
    s.scan.triangles.push_back(t);
    const Eigen::Vector3d& a = model.position(t[0]);
    const Eigen::Vector3d n = (model.position(t[1]) - a).cross(model.position(t[2]) - a).normalized();
    for (int v : t) {
      const auto k = static_cast<std::size_t>(v);
      if (normal[k].isZero()) normal[k] = n;
      else if (std::abs(normal[k].dot(n)) < 1.0 - 1e-12) flat[k] = false;
    }
  }
  s.normal_part_m.assign(nodes, std::numeric_limits<double>::quiet_NaN());
  s.node_model.assign(nodes, -1);
  for (const check::SimPart& part : s.simulation.result.parts) {
    const int m = s.fab.component_model[static_cast<std::size_t>(part.scene_component)];
    for (int v = 0; v < static_cast<int>(part.mesh.mesh.vertices.size()); ++v) {
      const auto k = static_cast<std::size_t>(model.node(part.part, v));
      s.node_model[k] = m;
      if (flat[k] && part.support < 0) s.normal_part_m[k] = std::abs(normal[k].dot(u[k]));
    }
  }
  return s;
}

/// The checks above, on models whose largest |u| is under 1 % of their diagonal (the shell's
/// linear solution is meant for small displacements; a floppy flap moved centimetres is not).
/// Node by node, inside flat patches of the model's own components, the distance is |n . u|
/// within 1e-6 relative + 1e-9 m for at least `share` of them (the others: nodes whose foot
/// leaves their face, or that come nearer another surface). Returns how many models were compared.
inline int expect_distances_are_the_sag(const ShellScan& s, double share) {
  scan::ScanOptions o;
  o.align = false;
  o.reference_samples = 20000;
  const scan::ScanReport r = scan::measure_scan(s.scan, s.reference, o);
  EXPECT_TRUE(r.measured()) << r.reason;
  if (!r.measured()) return 0;
  const std::vector<Eigen::Vector3d>& u = s.simulation.result.statics.displacements_m;
  std::map<int, double> largest_u, largest_normal;
  std::map<int, std::size_t> flat_nodes, matched;
  for (std::size_t k = 0; k < u.size(); ++k) {
    const int m = s.node_model[k];
    if (m < 0) continue;
    largest_u[m] = std::max(largest_u[m], u[k].norm());
    EXPECT_LE(r.distance_m[k], u[k].norm() + 1e-12) << "node " << k;
    if (std::isnan(s.normal_part_m[k])) continue;
    largest_normal[m] = std::max(largest_normal[m], s.normal_part_m[k]);
    ++flat_nodes[m];
    matched[m] += std::abs(r.distance_m[k] - s.normal_part_m[k]) <= 1e-6 * s.normal_part_m[k] + 1e-9;
  }
  int compared = 0;
  for (const auto& [m, umax] : largest_u) {
    const scan::ModelFigures& f = r.models[static_cast<std::size_t>(m)];
    if (umax >= 0.01 * f.bbox_diagonal_m || flat_nodes[m] == 0) continue;
    ++compared;
    EXPECT_TRUE(f.covered) << f.name;
    // Glue tabs and seams lay two sheets at one place: a node moving off one may come nearer the
    // other (the stage set's column: 0.339 mm against |n . u| = 0.435 mm), hence 3/4.
    EXPECT_GE(f.scan_to_reference.max_m, 0.75 * largest_normal[m] - 1e-9) << f.name;
    EXPECT_LE(f.scan_to_reference.max_m, umax + 1e-9) << f.name;
    EXPECT_GE(static_cast<double>(matched[m]), share * static_cast<double>(flat_nodes[m])) << f.name;
    ::testing::Test::RecordProperty(f.name.substr(0, f.name.find('+')) + "_max_mm",
                                    std::to_string(1000.0 * f.scan_to_reference.max_m) + " (largest |n.u| " +
                                        std::to_string(1000.0 * largest_normal[m]) + ", |u| " + std::to_string(1000.0 * umax) + ")");
  }
  return compared;
}

}  // namespace papercraft::scan_test
