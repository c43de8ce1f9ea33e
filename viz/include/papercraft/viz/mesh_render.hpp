#pragma once
// Offscreen renders of a plain triangle mesh with a colour per triangle and a legend (e.g. a
// printable solid with its thin features and overhangs marked: `papercraft print3d` fills it
// from print3d's report, so viz knows nothing of print3d). Renders need an X display
// (`xvfb-run -a`, docs/architecture.md, "Build pitfalls").

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "papercraft/model/scene.hpp"
#include "papercraft/viz/render.hpp"

namespace papercraft::viz {

struct ColouredMesh {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<int, 3>> triangles;
  std::vector<Eigen::Vector3d> colours;  ///< per triangle, RGB in [0, 1]
  struct LegendEntry {
    std::string label;
    Eigen::Vector3d colour = Eigen::Vector3d::Zero();
  };
  std::vector<LegendEntry> legend;  ///< drawn top left, each label in its colour
  std::string title;                ///< drawn above the legend ("" for none)
  /// InvariantError if an index or the colours' count is wrong (the caller built it).
  void check() const;
};

/// Renders the mesh from `view` (same units as the mesh), lit, with the legend; the ground plane
/// of `ground` if given. InputError without an X display or for a bad size.
Image render_coloured_mesh(const ColouredMesh& mesh, const model::Camera& view, int width_px, int height_px,
                           const model::GroundPlane* ground = nullptr);

/// A camera on the box [lo, hi] from the horizontal direction `azimuth_deg` (0: from −y, 90:
/// from +x) and `elevation_deg` above the horizontal (negative: from below), far enough that the
/// box's bounding sphere fills the vertical field of view.
model::Camera camera_around(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double azimuth_deg,
                            double elevation_deg, int width_px, int height_px);

}  // namespace papercraft::viz
