#pragma once
// Rigid (or similarity) alignment of a scan to the reference: coarse starts and ICP with a
// robust loss (docs/scan.md, "Alignment"). Private to scan/.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "closest.hpp"
#include "papercraft/scan/scan.hpp"

namespace papercraft::scan::detail {

/// p' = scale * rotation * p + translation.
struct Similarity {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double scale = 1.0;
  Eigen::Vector3d apply(const Eigen::Vector3d& p) const { return scale * (rotation * p) + translation; }
  Eigen::Matrix4d matrix() const;
};

/// Umeyama's least-squares fit of `to` ≈ T(`from`) (with scale when `with_scale`). InputError when
/// the points are too few or on one line.
Similarity fit_points(const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& to,
                      bool with_scale, const std::string& what);

struct AlignResult {
  Similarity transform;
  std::string coarse_start;
  int iterations = 0;
  bool converged = false;
};

/// The coarse start (landmarks, or the best of the scan as given and the 24 principal-axes
/// poses), then ICP. `scan_points` are the ICP points; `reference_samples` area-uniform points
/// on the reference (for its principal axes).
AlignResult align_scan(const std::vector<Eigen::Vector3d>& scan_points, const std::vector<Eigen::Vector3d>& reference_samples,
                       const ClosestTriangles& reference, double diagonal_m, const ScanOptions& options);

}  // namespace papercraft::scan::detail
