#pragma once
// A Monte Carlo tolerance model of building a scene by hand from its printed pieces
// (docs/accuracy.md, "The hand-build model"). It acts on the scene's real fabricated geometry:
// the pieces the unfolding of §6.3 cuts each component into, the folds inside each piece and the
// glue-tab joints between pieces. Each component is rebuilt along a spanning tree of its faces
// from a root face (one resting on the ground, else its largest): a child face follows its parent
// through the joint between them, perturbed by
//   - the fold-angle error (a fold made by hand turns a little more or less than the virtual one),
//   - the paper's thickness at the joint (a fold's faces move off the crease line by
//     (t/2)·tan(|θ|/2), the mid-surface's corner for a sharp fold of turn θ; a face glued onto a
//     tab lies one thickness t off it, along its normal),
//   - the glue-tab offset (a piece glued to a tab slides along and across the seam);
// every corner on a piece's outline moves on the sheet by the cutting error; and each component
// but the ground is placed by its glued joints with the glue-tab offset (in x and y). Seeded:
// the same options give the same samples, bit for bit.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "papercraft/fab/print/unfold.hpp"
#include "papercraft/model/scene.hpp"

namespace papercraft::accuracy {

struct ToleranceOptions {
  int samples = 2000;
  std::uint64_t seed = 1;
  /// Standard deviation of a hand cut's corner off the printed line, on the sheet, per axis.
  /// ASSUMPTION (no published figure found): about the width of a cut line (0.25 mm) plus a
  /// blade's wander along a steel rule.
  double cut_sd_mm = 0.3;
  /// Standard deviation of a hand fold's angle off the virtual one. ASSUMPTION (no published
  /// figure found): folds made along a scored line by eye, without a jig.
  double fold_angle_sd_deg = 2.0;
  /// The paper's thickness; unset: the scene's paper type (data/papers, ISO 534 thickness).
  std::optional<double> thickness_mm;
  /// Standard deviation of a glued joint's slip along and across the seam (pieces on glue tabs,
  /// components on the ground or on each other). ASSUMPTION (no published figure found): tabs
  /// aligned by eye to printed guides while the glue is wet.
  double tab_offset_sd_mm = 0.5;
  bool fold_thickness = true;  ///< the thickness term at folds
  bool tab_thickness = true;   ///< the thickness term at glue tabs
  /// InputError naming the bad value.
  void validate() const;
};

/// The error sources one can switch on one at a time (one-at-a-time shares).
enum class ErrorSource { Cutting, FoldAngle, Thickness, TabOffset };
std::string to_string(ErrorSource source);
const std::vector<ErrorSource>& all_error_sources();

/// A point of a component whose position the model follows: a vertex (on every face that holds
/// it) or a point on one face.
struct TrackedPoint {
  int component = -1;       ///< index of the scene component
  long vertex = -1;         ///< a vertex id, or −1 for a point on `face`
  long face = -1;           ///< the face holding a material point
  Eigen::Vector3d nominal_m = Eigen::Vector3d::Zero();  ///< physical position
};

/// The scene's components as the hand-build model sees them: every face with its joint to its
/// parent face and the cut corners of its piece.
class BuildGeometry {
 public:
  /// Unfolds `scene` at `scale` for `printable` (fab::unfold_scene, the same pieces fabricate
  /// prints) and builds each component's face tree. Ground components (`ground`, by name) stay
  /// put. InputError from the unfolding (a face too large for the sheet).
  BuildGeometry(const model::Scene& scene, double scale, const fab::PrintableArea& printable,
                const std::vector<std::string>& ground);

  int pieces() const { return pieces_; }
  int folds() const { return folds_; }
  int tab_joints() const { return tab_joints_; }

  /// The positions of `points` in one built scene: `thickness_m` is the paper's; `enabled` says
  /// which sources act (the random numbers are drawn all the same, so the sources of a sample are
  /// the same draws whichever are on). `sample` and `seed` pick the draws.
  std::vector<Eigen::Vector3d> build(const std::vector<TrackedPoint>& points, const ToleranceOptions& options,
                                     double thickness_m, const std::vector<ErrorSource>& enabled,
                                     int sample) const;

  struct Joint;
  struct FaceNode;
  struct ComponentTree;
  struct Data;

 private:
  std::shared_ptr<const Data> data_;
  int pieces_ = 0, folds_ = 0, tab_joints_ = 0;
};

/// Per point pair (indices into `points`, two per pair), `samples` built distances minus the
/// nominal distance, metres: samples[pair][k].
std::vector<std::vector<double>> sample_distance_errors(const BuildGeometry& geometry,
                                                        const std::vector<TrackedPoint>& points,
                                                        const ToleranceOptions& options, double thickness_m,
                                                        const std::vector<ErrorSource>& enabled);

/// The q-quantile (0 ≤ q ≤ 1) of `values` by linear interpolation between order statistics
/// (Hyndman & Fan's type 7, R's default); `values` need not be sorted.
double quantile(std::vector<double> values, double q);

}  // namespace papercraft::accuracy
