// measure_scan: the alignment, then the distances both ways, the Hausdorff distance and the
// figures per model (docs/scan.md, "Outputs").

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>

#include "align.hpp"
#include "closest.hpp"
#include "papercraft/common/errors.hpp"
#include "papercraft/common/format.hpp"
#include "papercraft/common/progress.hpp"
#include "papercraft/scan/scan.hpp"

namespace papercraft::scan {

using Eigen::Vector3d;

void ScanOptions::validate() const {
  auto fraction = [](double v, const char* name, bool zero_ok) {
    if (!std::isfinite(v) || v < 0.0 || (!zero_ok && v == 0.0) || v > 1.0) {
      throw InputError(std::string("scan option ") + name, "must be in " + std::string(zero_ok ? "[0, 1]" : "(0, 1]") +
                                                              ", not " + format_double(v));
    }
  };
  fraction(convergence, "convergence", false);
  fraction(loss_scale, "loss_scale", true);
  fraction(overlap_distance, "overlap_distance", false);
  fraction(min_overlap, "min_overlap", true);
  fraction(min_model_coverage, "min_model_coverage", true);
  if (icp_points < 10) throw InputError("scan option icp_points", "must be at least 10, not " + std::to_string(icp_points));
  if (max_iterations < 0 || max_iterations > 10000) {
    throw InputError("scan option max_iterations", "must be in 0..10000, not " + std::to_string(max_iterations));
  }
  if (reference_samples < 100 || reference_samples > 100'000'000) {
    throw InputError("scan option reference_samples", "must be in 100..100000000, not " + std::to_string(reference_samples));
  }
  if (threads < 0 || threads > 1024) throw InputError("scan option threads", "must be in 0..1024, not " + std::to_string(threads));
  for (const Landmark& l : landmarks) {
    if (!l.scan_m.allFinite() || !l.reference_m.allFinite()) throw InputError("landmarks", "a coordinate is not finite");
  }
}

std::string to_string(ScanReport::Status status) {
  switch (status) {
    case ScanReport::Status::Measured: return "measured";
    case ScanReport::Status::NotAligned: return "not_aligned";
  }
  return "?";
}

DistanceStats distance_stats(std::vector<double> d) {
  DistanceStats s;
  s.count = d.size();
  if (d.empty()) return s;
  double sum = 0.0, sum2 = 0.0;
  for (double v : d) {
    sum += v;
    sum2 += v * v;
  }
  const double n = static_cast<double>(d.size());
  s.mean_m = sum / n;
  s.rms_m = std::sqrt(sum2 / n);
  // The 95th percentile by nearest rank: the smallest value with at least 95 % of them at or below it.
  const std::size_t rank = static_cast<std::size_t>(std::ceil(0.95 * n));
  const auto at = d.begin() + static_cast<std::ptrdiff_t>(std::max<std::size_t>(rank, 1) - 1);
  std::nth_element(d.begin(), at, d.end());
  s.p95_m = *at;
  s.max_m = *std::max_element(d.begin(), d.end());
  return s;
}

namespace {

/// A uniform double in [0, 1) from 53 bits of a 64-bit Mersenne Twister (the same on every
/// platform, unlike std::uniform_real_distribution).
double unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

struct Samples {
  std::vector<Vector3d> points;
  std::vector<int> triangle;
};

/// Area-uniform random points on the triangles (seeded): each sample picks a triangle by area
/// (inverse of the cumulative areas), then a point uniform on it.
Samples sample_reference(const Reference& ref, std::size_t count, unsigned seed) {
  std::vector<double> cumulative(ref.triangles.size());
  double total = 0.0;
  for (std::size_t t = 0; t < ref.triangles.size(); ++t) {
    const auto& tri = ref.triangles[t];
    const Vector3d& a = ref.vertices_m[static_cast<std::size_t>(tri[0])];
    total += 0.5 * (ref.vertices_m[static_cast<std::size_t>(tri[1])] - a).cross(ref.vertices_m[static_cast<std::size_t>(tri[2])] - a).norm();
    cumulative[t] = total;
  }
  std::mt19937_64 rng(seed);
  Samples s;
  s.points.reserve(count);
  s.triangle.reserve(count);
  for (std::size_t k = 0; k < count; ++k) {
    const double pick = unit(rng) * total;
    const std::size_t t = std::min<std::size_t>(
        static_cast<std::size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin()),
        cumulative.size() - 1);
    double u = unit(rng), v = unit(rng);
    if (u + v > 1.0) {
      u = 1.0 - u;
      v = 1.0 - v;
    }
    const auto& tri = ref.triangles[t];
    const Vector3d& a = ref.vertices_m[static_cast<std::size_t>(tri[0])];
    const Vector3d& b = ref.vertices_m[static_cast<std::size_t>(tri[1])];
    const Vector3d& c = ref.vertices_m[static_cast<std::size_t>(tri[2])];
    s.points.push_back(a + u * (b - a) + v * (c - a));
    s.triangle.push_back(static_cast<int>(t));
  }
  return s;
}

/// A standard normal variate (Box-Muller on unit()).
double gaussian(std::mt19937_64& rng) {
  const double u = 1.0 - unit(rng), v = unit(rng);
  return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * std::numbers::pi * v);
}

double bbox_diagonal(const std::vector<Vector3d>& points) {
  if (points.empty()) return 0.0;
  Vector3d lo = points.front(), hi = points.front();
  for (const Vector3d& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

void check_inputs(const ScanData& scan, const Reference& reference) {
  if (scan.points_m.empty()) throw InputError(scan.source, "the scan has no points");
  if (reference.triangles.empty()) throw InputError(reference.source, "the reference has no triangles");
  for (const Vector3d& p : scan.points_m) {
    if (!p.allFinite()) throw InputError(scan.source, "a point is not finite");
  }
  for (const auto& t : scan.triangles) {
    for (int v : t) {
      if (v < 0 || static_cast<std::size_t>(v) >= scan.points_m.size()) throw InputError(scan.source, "a triangle's vertex is out of range");
    }
  }
}

/// Per point of the aligned scan: distance, signed distance and model of the closest triangle.
void scan_to_reference(ScanReport& r, const Reference& reference, const detail::ClosestTriangles& tree, const ScanOptions& options) {
  const std::size_t n = r.aligned_points_m.size();
  Progress progress("scan: distances to the reference", n);
  const std::vector<detail::Hit> hits = tree.closest_all(r.aligned_points_m, options.threads, [&](std::size_t done) {
    if (options.show_progress) progress.update(done);
  });
  progress.finish();
  r.distance_m.resize(n);
  r.signed_distance_m.resize(n);
  r.point_model.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    r.distance_m[i] = hits[i].distance;
    const double side = tree.normal(hits[i].triangle).dot(r.aligned_points_m[i] - hits[i].point);
    r.signed_distance_m[i] = side < 0.0 ? -hits[i].distance : hits[i].distance;
    r.point_model[i] = reference.triangle_model[static_cast<std::size_t>(hits[i].triangle)];
  }
}

void per_model(ScanReport& r, const Reference& reference, const Samples& samples, const std::vector<double>& sample_distance,
               double near_m, const ScanOptions& options) {
  const std::size_t models = reference.model_names.size();
  std::vector<std::vector<double>> scan_d(models), ref_d(models);
  std::vector<double> signed_sum(models, 0.0);
  std::vector<std::vector<Vector3d>> model_points(models);
  for (std::size_t i = 0; i < r.distance_m.size(); ++i) {
    const int m = r.point_model[i];
    if (m < 0) continue;
    scan_d[static_cast<std::size_t>(m)].push_back(r.distance_m[i]);
    signed_sum[static_cast<std::size_t>(m)] += r.signed_distance_m[i];
  }
  for (std::size_t t = 0; t < reference.triangles.size(); ++t) {
    const int m = reference.triangle_model[t];
    if (m < 0) continue;
    for (int v : reference.triangles[t]) model_points[static_cast<std::size_t>(m)].push_back(reference.vertices_m[static_cast<std::size_t>(v)]);
  }
  for (std::size_t k = 0; k < samples.points.size(); ++k) {
    const int m = reference.triangle_model[static_cast<std::size_t>(samples.triangle[k])];
    if (m >= 0) ref_d[static_cast<std::size_t>(m)].push_back(sample_distance[k]);
  }
  for (std::size_t m = 0; m < models; ++m) {
    ModelFigures f;
    f.name = reference.model_names[m];
    if (m < reference.model_components.size()) f.components = reference.model_components[m];
    f.bbox_diagonal_m = bbox_diagonal(model_points[m]);
    std::size_t near = 0;
    for (double d : ref_d[m]) near += d <= near_m;
    f.coverage = ref_d[m].empty() ? 0.0 : static_cast<double>(near) / static_cast<double>(ref_d[m].size());
    f.covered = f.coverage >= options.min_model_coverage && !scan_d[m].empty();
    f.mean_signed_m = scan_d[m].empty() ? 0.0 : signed_sum[m] / static_cast<double>(scan_d[m].size());
    f.scan_to_reference = distance_stats(scan_d[m]);
    f.reference_to_scan = distance_stats(ref_d[m]);
    f.hausdorff_m = std::max(f.scan_to_reference.max_m, f.reference_to_scan.max_m);
    r.models.push_back(f);
  }
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

ScanData synthetic_scan(const Reference& reference, std::size_t count, double offset_m, double noise_m, unsigned seed) {
  const Samples samples = sample_reference(reference, count, seed);
  std::mt19937_64 rng(seed + 0x9E3779B9u);
  ScanData scan;
  scan.source = "synthetic scan of " + reference.source;
  scan.points_m.reserve(count);
  for (std::size_t k = 0; k < samples.points.size(); ++k) {
    const auto& t = reference.triangles[static_cast<std::size_t>(samples.triangle[k])];
    const Vector3d& a = reference.vertices_m[static_cast<std::size_t>(t[0])];
    const Vector3d n = (reference.vertices_m[static_cast<std::size_t>(t[1])] - a).cross(reference.vertices_m[static_cast<std::size_t>(t[2])] - a).normalized();
    const double gx = gaussian(rng), gy = gaussian(rng), gz = gaussian(rng);
    scan.points_m.push_back(samples.points[k] + offset_m * n + noise_m * Vector3d(gx, gy, gz));
  }
  return scan;
}

ScanReport measure_scan(const ScanData& scan, const Reference& reference, const ScanOptions& options) {
  options.validate();
  check_inputs(scan, reference);
  const auto start = std::chrono::steady_clock::now();
  ScanReport r;
  r.scan_points = scan.points_m.size();
  r.scan_triangles = scan.triangles.size();
  r.reference_triangles = reference.triangles.size();
  r.reference_diagonal_m = bbox_diagonal(reference.vertices_m);
  if (!(r.reference_diagonal_m > 0.0)) throw InputError(reference.source, "the reference has no extent");
  const detail::ClosestTriangles tree(reference.vertices_m, reference.triangles);
  const Samples samples = sample_reference(reference, options.reference_samples, options.seed);

  detail::Similarity t;
  if (options.align) {
    std::vector<Vector3d> icp_points;
    const std::size_t n = scan.points_m.size(), k = std::min(n, options.icp_points);
    for (std::size_t i = 0; i < k; ++i) icp_points.push_back(scan.points_m[i * n / k]);
    const detail::AlignResult a = detail::align_scan(icp_points, samples.points, tree, r.reference_diagonal_m, options);
    t = a.transform;
    r.coarse_start = a.coarse_start;
    r.icp_iterations = a.iterations;
    r.converged = a.converged;
  } else {
    r.coarse_start = "none (the scan is taken in the reference's frame)";
  }
  r.transform = t.matrix();
  r.scale = t.scale;
  r.aligned_points_m.resize(scan.points_m.size());
  for (std::size_t i = 0; i < scan.points_m.size(); ++i) r.aligned_points_m[i] = t.apply(scan.points_m[i]);
  r.align_seconds = seconds_since(start);

  scan_to_reference(r, reference, tree, options);
  const double near_m = options.overlap_distance * r.reference_diagonal_m;
  std::size_t near = 0;
  for (double d : r.distance_m) near += d <= near_m;
  r.overlap = static_cast<double>(near) / static_cast<double>(r.distance_m.size());
  if (r.overlap < options.min_overlap) {
    r.status = ScanReport::Status::NotAligned;
    r.reason = "the alignment failed: only " + format_fixed(100.0 * r.overlap, 1) + " % of the scan's points lie within " +
               format_significant(1000.0 * near_m, 3) + " mm of the reference (at least " +
               format_fixed(100.0 * options.min_overlap, 0) +
               " % must): the scan does not overlap the reference, or its units or pose are wrong";
    r.measure_seconds = seconds_since(start) - r.align_seconds;
    return r;
  }

  // Reference -> scan: each reference sample's distance to the scan's surface (a mesh) or nearest
  // point (a point cloud).
  std::vector<double> sample_distance;
  std::vector<std::array<int, 3>> scan_triangles;  // of positive area (a scan mesh may hold slivers)
  for (const auto& tri : scan.triangles) {
    const Vector3d& a = r.aligned_points_m[static_cast<std::size_t>(tri[0])];
    if ((r.aligned_points_m[static_cast<std::size_t>(tri[1])] - a).cross(r.aligned_points_m[static_cast<std::size_t>(tri[2])] - a).norm() > 0.0) {
      scan_triangles.push_back(tri);
    }
  }
  const bool mesh = !scan_triangles.empty();
  if (mesh) {
    const detail::ClosestTriangles scan_tree(r.aligned_points_m, scan_triangles);
    const std::vector<detail::Hit> hits = scan_tree.closest_all(samples.points, options.threads);
    for (const detail::Hit& h : hits) sample_distance.push_back(h.distance);
  } else {
    const detail::NearestPoints cloud(r.aligned_points_m);
    sample_distance = cloud.distances(samples.points, options.threads);
  }
  r.scan_to_reference = distance_stats(r.distance_m);
  r.reference_to_scan = distance_stats(sample_distance);
  double signed_sum = 0.0;
  for (double d : r.signed_distance_m) signed_sum += d;
  r.mean_signed_m = signed_sum / static_cast<double>(r.signed_distance_m.size());
  // Hausdorff with CGAL's Polygon_mesh_processing: scan -> reference exact per scan point;
  // reference -> scan from the reference samples to the scan mesh, or the reference's triangles
  // refined against the point cloud to 1e-4 of the diagonal.
  r.hausdorff_scan_to_reference_m = detail::pmp_max_distance_to_triangles(r.aligned_points_m, reference.vertices_m, reference.triangles);
  r.hausdorff_reference_to_scan_m =
      mesh ? detail::pmp_max_distance_to_triangles(samples.points, r.aligned_points_m, scan_triangles)
                     : detail::pmp_max_distance_to_point_set(reference.vertices_m, reference.triangles, r.aligned_points_m,
                                                             1e-4 * r.reference_diagonal_m);
  r.hausdorff_m = std::max(r.hausdorff_scan_to_reference_m, r.hausdorff_reference_to_scan_m);
  per_model(r, reference, samples, sample_distance, near_m, options);
  r.measure_seconds = seconds_since(start) - r.align_seconds;
  return r;
}

}  // namespace papercraft::scan
