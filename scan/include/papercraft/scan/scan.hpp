#pragma once
// Scans of built and 3D-printed models measured against what was designed (PaperCraft3D §7.2,
// fabrication accuracy): a scan (a mesh or a point cloud, in units a caller states) is aligned
// rigidly to a reference (a scene's physical geometry, its models kept apart, or a mesh file),
// optionally with one uniform scale, then its distances to the reference, and the reference's to
// it, are summarised as a whole and per model. docs/scan.md has the method, the outputs and the
// figures measured.
//
// Alignment: a coarse start (the principal axes of both, every proper signed permutation of the
// axes tried, or landmark pairs; and the scan as given), then ICP on a robust loss (Cauchy on
// point-to-plane residuals, Ceres) with closest points from CGAL's AABB tree on the reference
// triangles. CGAL and Ceres stay in scan/src.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "papercraft/fab/support/fab_scene.hpp"

namespace papercraft::scan {

/// The units of a scan's (or a reference mesh's) coordinates, stated by the caller.
enum class Units { Millimetre, Centimetre, Metre, Inch };
/// "mm", "cm", "m" or "in"; InputError naming the value otherwise.
Units parse_units(const std::string& text);
std::string to_string(Units units);
/// Metres per unit (an inch is 25.4 mm exactly, by definition).
double metres_per_unit(Units units);

enum class ScanFormat { Ply, Obj, Stl, Xyz };
/// By extension (.ply, .obj, .stl, .xyz; any case); InputError naming the file otherwise.
ScanFormat scan_format_of(const std::filesystem::path& path);

/// A scan in metres: points, and triangles when it is a mesh (polygons fanned).
struct ScanData {
  std::string source;
  std::vector<Eigen::Vector3d> points_m;
  std::vector<std::array<int, 3>> triangles;  ///< empty for a point cloud
  bool is_mesh() const { return !triangles.empty(); }
};

/// Parses a scan held in memory: PLY (ASCII or binary; faces optional), OBJ (`v` and optional
/// `f`), STL (ASCII or binary), XYZ (one point a line: x y z, further columns such as normals or
/// colours ignored, `#` comments). PLY, OBJ and STL go through model/'s mesh readers. InputError
/// naming `source`, the line (text) or element (binary) and the reason; an empty file, a file of
/// no points, a non-finite coordinate are errors.
ScanData parse_scan(std::string_view bytes, ScanFormat format, Units units, const std::string& source);
ScanData read_scan(const std::filesystem::path& path, Units units);

/// What a scan is measured against: triangles in metres with the model each belongs to.
struct Reference {
  std::string source;
  std::vector<Eigen::Vector3d> vertices_m;
  std::vector<std::array<int, 3>> triangles;
  std::vector<int> triangle_model;       ///< per triangle: index into model_names, -1 for none
  std::vector<std::string> model_names;  ///< a scene's models (FabScene::models); "ground" last if present
  /// Per model, the scene components it is made of (empty for a mesh file).
  std::vector<std::vector<std::string>> model_components;
};
/// A scene's live faces at its physical scale (fab::build_fab_scene), fanned into triangles,
/// every model kept (FabModel names); the ground components' faces are one more model "ground".
Reference reference_from_fab_scene(const fab::FabScene& fab, const std::string& source);
/// A mesh file's triangles in metres, one model named after the file's stem.
Reference reference_from_mesh(const std::filesystem::path& path, Units units);

/// A synthetic scan (tests and benchmarks; say so where it is used): `count` points uniform on
/// the reference's area (seeded), each moved `offset_m` along its triangle's normal (the winding's
/// front) and by Gaussian noise of `noise_m` per axis. A point cloud; the same bytes for a seed.
ScanData synthetic_scan(const Reference& reference, std::size_t count, double offset_m, double noise_m, unsigned seed);

/// A landmark: the same physical point in the scan and in the reference (metres).
struct Landmark {
  Eigen::Vector3d scan_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d reference_m = Eigen::Vector3d::Zero();
};
/// A landmarks file: one pair a line, six numbers "sx sy sz rx ry rz" (commas or blanks between
/// them; `#` comments): the scan's point in `scan_units`, the reference's in `reference_units`.
/// InputError naming the file, the line and the value.
std::vector<Landmark> read_landmarks(const std::filesystem::path& path, Units scan_units, Units reference_units);
std::vector<Landmark> parse_landmarks(std::string_view text, Units scan_units, Units reference_units,
                                      const std::string& source);

struct ScanOptions {
  /// Align the scan (coarse start, then ICP); false: the scan is already in the reference's
  /// frame and is only measured (the overlap is still checked).
  bool align = true;
  /// Fit one uniform scale too (a scan in unknown units, a print at another scale).
  bool scale_free = false;
  /// At least 3 pairs (not on one line): the coarse start is their best rigid (or similarity)
  /// fit (Umeyama), instead of the principal axes.
  std::vector<Landmark> landmarks;
  /// ICP: at most this many scan points take part (an even stride through the scan).
  std::size_t icp_points = 20000;
  int max_iterations = 60;
  /// ICP stops when an iteration moves the points by less than this times the reference's
  /// bounding-box diagonal (RMS over the ICP points).
  double convergence = 1e-9;
  /// Cauchy loss scale as a fraction of the reference's diagonal; 0: adaptive, 3 x the median
  /// residual of the iteration (at least 1e-5 of the diagonal).
  double loss_scale = 0.0;
  /// A scan point overlaps the reference when it lies within this fraction of the reference's
  /// diagonal of it; the alignment fails when fewer than `min_overlap` of the points do.
  double overlap_distance = 0.02;
  double min_overlap = 0.5;
  /// The reference is sampled with this many points (CGAL PMP sample_triangle_mesh, random
  /// uniform on the area with the seed) for the reference -> scan distances.
  std::size_t reference_samples = 100000;
  unsigned seed = 1;
  /// A model counts as covered when at least this share of its reference samples have a scan
  /// point (or triangle) within `overlap_distance` x diagonal.
  double min_model_coverage = 0.5;
  /// Threads for the closest-point queries (0: the machine's); results are the same for any count.
  int threads = 0;
  bool show_progress = false;
  /// InputError naming the bad value.
  void validate() const;
};

/// Distances of a set of points to a surface.
struct DistanceStats {
  std::size_t count = 0;
  double mean_m = 0.0, rms_m = 0.0, p95_m = 0.0, max_m = 0.0;
};
/// count, mean, RMS, 95th percentile (nearest rank), max of `d` (all >= 0).
DistanceStats distance_stats(std::vector<double> d);

struct ModelFigures {
  std::string name;
  std::vector<std::string> components;
  bool covered = false;
  double coverage = 0.0;  ///< share of the model's reference samples near the scan
  double bbox_diagonal_m = 0.0;
  DistanceStats scan_to_reference;   ///< over the scan points whose closest triangle is the model's
  DistanceStats reference_to_scan;   ///< over the model's reference samples
  double hausdorff_m = 0.0;          ///< max of the two directions' largest
  double mean_signed_m = 0.0;        ///< scan -> reference, + on the front side of the faces
};

struct ScanReport {
  enum class Status {
    Measured,     ///< "measured"
    NotAligned,   ///< "not_aligned": too little of the scan overlaps the reference; no figures
  };
  Status status = Status::Measured;
  std::string reason;
  std::string coarse_start;   ///< "landmarks", "principal axes", "as given" or "none (--no-align)"
  int icp_iterations = 0;
  bool converged = false;
  /// Scan metres -> reference metres: p_ref = transform * [p_scan; 1]; its 3x3 part is
  /// scale x rotation.
  Eigen::Matrix4d transform = Eigen::Matrix4d::Identity();
  double scale = 1.0;
  double overlap = 0.0;       ///< share of the scan points within the overlap distance
  double reference_diagonal_m = 0.0;
  std::size_t scan_points = 0, scan_triangles = 0, reference_triangles = 0;
  DistanceStats scan_to_reference, reference_to_scan;
  double mean_signed_m = 0.0;
  /// max(PMP::max_distance_to_triangle_mesh(scan points, reference),
  /// reference samples -> scan): the symmetric Hausdorff distance.
  double hausdorff_m = 0.0;
  double hausdorff_scan_to_reference_m = 0.0, hausdorff_reference_to_scan_m = 0.0;
  std::vector<ModelFigures> models;
  /// Per scan point: the aligned position, the unsigned and signed distance to the reference
  /// and the model of its closest triangle (-1 none).
  std::vector<Eigen::Vector3d> aligned_points_m;
  std::vector<double> distance_m, signed_distance_m;
  std::vector<int> point_model;
  double align_seconds = 0.0, measure_seconds = 0.0;
  bool measured() const { return status == Status::Measured; }
};
std::string to_string(ScanReport::Status status);

/// Aligns and measures. InputError for bad options, a scan or reference of no points or
/// triangles, degenerate landmarks; an alignment that leaves the scan off the reference is a
/// report with status NotAligned and the reason (no figures).
ScanReport measure_scan(const ScanData& scan, const Reference& reference, const ScanOptions& options);

}  // namespace papercraft::scan
