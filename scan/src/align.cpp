// The alignment of a scan to its reference (docs/scan.md, "Alignment"): a coarse start from
// landmarks (Umeyama's fit) or from principal axes (every proper signed permutation of the axes
// tried, and the scan as given), the best few refined briefly and the best of those to the end,
// by ICP: closest points on the reference's triangles (CGAL AABB tree), then the pose (and the
// scale, when asked) that minimises a Cauchy loss of the point-to-plane residuals (Ceres).

#include "align.hpp"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "papercraft/common/errors.hpp"

namespace papercraft::scan::detail {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Eigen::Matrix4d Similarity::matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = scale * rotation;
  m.topRightCorner<3, 1>() = translation;
  return m;
}

Similarity fit_points(const std::vector<Vector3d>& from, const std::vector<Vector3d>& to, bool with_scale,
                      const std::string& what) {
  PAPERCRAFT_ASSERT(from.size() == to.size(), "fit_points: sizes differ");
  if (from.size() < 3) throw InputError(what, "at least 3 point pairs are needed, not " + std::to_string(from.size()));
  Eigen::Matrix3Xd a(3, static_cast<Eigen::Index>(from.size())), b(3, static_cast<Eigen::Index>(to.size()));
  for (std::size_t i = 0; i < from.size(); ++i) {
    a.col(static_cast<Eigen::Index>(i)) = from[i];
    b.col(static_cast<Eigen::Index>(i)) = to[i];
  }
  for (const Eigen::Matrix3Xd* m : {&a, &b}) {
    const Eigen::Matrix3Xd centred = m->colwise() - m->rowwise().mean();
    const Vector3d sv = Eigen::JacobiSVD<Eigen::Matrix3Xd>(centred).singularValues();
    if (!(sv(1) > 1e-9 * sv(0))) throw InputError(what, "the points lie on one line (or at one point): no pose follows from them");
  }
  const Eigen::Matrix4d m = Eigen::umeyama(a, b, with_scale);
  Similarity s;
  s.scale = with_scale ? m.topLeftCorner<3, 3>().col(0).norm() : 1.0;
  s.rotation = m.topLeftCorner<3, 3>() / s.scale;
  s.translation = m.topRightCorner<3, 1>();
  return s;
}

namespace {

/// One point-to-plane residual of the increment δ about the centroid c of the current points:
/// n · (e^σ R(ω) (x − c) + τ − (q − c)).
struct PointToPlane {
  Vector3d x, q, n;
  template <typename T>
  bool operator()(const T* omega, const T* tau, const T* log_scale, T* residual) const {
    const T p[3] = {T(x.x()), T(x.y()), T(x.z())};
    T r[3];
    ceres::AngleAxisRotatePoint(omega, p, r);
    const T s = exp(log_scale[0]);
    T sum = T(0.0);
    for (int k = 0; k < 3; ++k) sum += T(n[k]) * (s * r[k] + tau[k] - T(q[k]));
    residual[0] = sum;
    return true;
  }
};

double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

/// How well a pose fits: the mean closest distance, each clipped at `clip_m` (the overlap
/// distance), so that scan points beyond the reference (a floor scanned beyond the model) weigh
/// no more than a miss. Lower is better.
double clipped_mean(const std::vector<double>& d, double clip_m) {
  double sum = 0.0;
  for (double v : d) sum += std::min(v, clip_m);
  return d.empty() ? 0.0 : sum / static_cast<double>(d.size());
}

struct IcpState {
  Similarity transform;
  int iterations = 0;
  bool converged = false;
  double median_m = 0.0;  ///< median closest distance at the end
  double score_m = 0.0;   ///< clipped_mean at the end
};

/// The Ceres step of one ICP iteration: the increment (rotation, translation, log scale) about the
/// centroid of the current points, composed onto `t`.
Similarity solve_increment(const std::vector<Vector3d>& xs, const std::vector<Hit>& hits, const ClosestTriangles& reference,
                           const Similarity& t, double loss_scale, bool scale_free) {
  Vector3d c = Vector3d::Zero();
  for (const Vector3d& x : xs) c += x;
  c /= static_cast<double>(xs.size());
  double omega[3] = {0.0, 0.0, 0.0}, tau[3] = {0.0, 0.0, 0.0}, log_scale[1] = {0.0};
  ceres::CauchyLoss loss(loss_scale);
  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  for (std::size_t i = 0; i < xs.size(); ++i) {
    auto* cost = new ceres::AutoDiffCostFunction<PointToPlane, 1, 3, 3, 1>(
        new PointToPlane{xs[i] - c, hits[i].point - c, reference.normal(hits[i].triangle)});
    problem.AddResidualBlock(cost, &loss, omega, tau, log_scale);
  }
  if (!scale_free) problem.SetParameterBlockConstant(log_scale);
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 10;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  double rotation[9];
  ceres::AngleAxisToRotationMatrix(omega, ceres::ColumnMajorAdapter3x3(rotation));
  const Matrix3d dr = Eigen::Map<const Matrix3d>(rotation);
  const double ds = std::exp(log_scale[0]);
  Similarity next;
  next.rotation = dr * t.rotation;
  next.scale = ds * t.scale;
  next.translation = ds * (dr * (t.translation - c)) + c + Vector3d(tau[0], tau[1], tau[2]);
  return next;
}

IcpState icp(const std::vector<Vector3d>& points, Similarity start, const ClosestTriangles& reference, double diagonal_m,
             int max_iterations, const ScanOptions& options) {
  IcpState state;
  state.transform = start;
  std::vector<Vector3d> xs(points.size());
  std::vector<Hit> hits;
  auto closest_now = [&] {
    for (std::size_t i = 0; i < points.size(); ++i) xs[i] = state.transform.apply(points[i]);
    hits = reference.closest_all(xs, options.threads);
    std::vector<double> d(hits.size());
    for (std::size_t i = 0; i < hits.size(); ++i) d[i] = hits[i].distance;
    state.score_m = clipped_mean(d, options.overlap_distance * diagonal_m);
    return median_of(d);
  };
  state.median_m = closest_now();
  for (int it = 0; it < max_iterations; ++it) {
    const double loss_scale =
        options.loss_scale > 0.0 ? options.loss_scale * diagonal_m : std::max(3.0 * state.median_m, 1e-5 * diagonal_m);
    const Similarity next = solve_increment(xs, hits, reference, state.transform, loss_scale, options.scale_free);
    double moved2 = 0.0;
    for (const Vector3d& p : points) moved2 += (next.apply(p) - state.transform.apply(p)).squaredNorm();
    state.transform = next;
    state.iterations = it + 1;
    state.median_m = closest_now();
    if (std::sqrt(moved2 / static_cast<double>(points.size())) < options.convergence * diagonal_m) {
      state.converged = true;
      break;
    }
  }
  return state;
}

void principal_axes(const std::vector<Vector3d>& p, Vector3d& centre, Matrix3d& axes, double& spread) {
  centre = Vector3d::Zero();
  for (const Vector3d& v : p) centre += v;
  centre /= static_cast<double>(p.size());
  Matrix3d cov = Matrix3d::Zero();
  for (const Vector3d& v : p) cov += (v - centre) * (v - centre).transpose();
  cov /= static_cast<double>(p.size());
  const Eigen::SelfAdjointEigenSolver<Matrix3d> eig(cov);
  axes = eig.eigenvectors();
  spread = cov.trace();
}

/// The 24 poses that put the scan's principal axes on the reference's (every proper signed
/// permutation), and the scan as given.
std::vector<Similarity> principal_axes_starts(const std::vector<Vector3d>& scan, const std::vector<Vector3d>& reference,
                                              bool scale_free) {
  Vector3d cs, cr;
  Matrix3d es, er;
  double ss = 0.0, sr = 0.0;
  principal_axes(scan, cs, es, ss);
  principal_axes(reference, cr, er, sr);
  const double scale = scale_free && ss > 0.0 ? std::sqrt(sr / ss) : 1.0;
  std::vector<Similarity> out;
  out.emplace_back();  // the scan as given
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const auto& perm : perms) {
    for (int signs = 0; signs < 8; ++signs) {
      Matrix3d p = Matrix3d::Zero();
      for (int k = 0; k < 3; ++k) p(perm[k], k) = (signs >> k) & 1 ? -1.0 : 1.0;
      const Matrix3d r = er * p * es.transpose();
      if (r.determinant() < 0.0) continue;
      Similarity s;
      s.rotation = r;
      s.scale = scale;
      s.translation = cr - scale * (r * cs);
      out.push_back(s);
    }
  }
  return out;
}

std::vector<Vector3d> every_kth(const std::vector<Vector3d>& p, std::size_t count) {
  if (p.size() <= count) return p;
  std::vector<Vector3d> out;
  out.reserve(count);
  for (std::size_t i = 0; i < count; ++i) out.push_back(p[i * p.size() / count]);
  return out;
}

}  // namespace

AlignResult align_scan(const std::vector<Vector3d>& scan_points, const std::vector<Vector3d>& reference_samples,
                       const ClosestTriangles& reference, double diagonal_m, const ScanOptions& options) {
  AlignResult out;
  std::vector<Similarity> starts;
  if (!options.landmarks.empty()) {
    std::vector<Vector3d> from, to;
    for (const Landmark& l : options.landmarks) {
      from.push_back(l.scan_m);
      to.push_back(l.reference_m);
    }
    starts.push_back(fit_points(from, to, options.scale_free, "landmarks"));
    out.coarse_start = "landmarks";
  } else {
    starts = principal_axes_starts(scan_points, reference_samples, options.scale_free);
  }
  // Rank the starts by the clipped mean distance of a few points; refine the best four briefly.
  const std::vector<Vector3d> few = every_kth(scan_points, 2000);
  std::vector<std::pair<double, std::size_t>> ranked;
  for (std::size_t k = 0; k < starts.size(); ++k) {
    std::vector<double> d;
    d.reserve(few.size());
    for (const Vector3d& p : few) d.push_back(reference.closest(starts[k].apply(p)).distance);
    ranked.emplace_back(clipped_mean(d, options.overlap_distance * diagonal_m), k);
  }
  std::sort(ranked.begin(), ranked.end());
  IcpState best;
  std::size_t best_start = ranked.front().second;
  best.score_m = INFINITY;
  for (std::size_t r = 0; r < std::min<std::size_t>(4, ranked.size()); ++r) {
    const IcpState trial = icp(few, starts[ranked[r].second], reference, diagonal_m, 8, options);
    if (trial.score_m < best.score_m) {
      best = trial;
      best_start = ranked[r].second;
    }
  }
  if (options.landmarks.empty()) out.coarse_start = best_start == 0 ? "as given" : "principal axes";
  const IcpState final_state = icp(scan_points, best.transform, reference, diagonal_m, options.max_iterations, options);
  out.transform = final_state.transform;
  out.iterations = best.iterations + final_state.iterations;
  out.converged = final_state.converged;
  return out;
}

}  // namespace papercraft::scan::detail
