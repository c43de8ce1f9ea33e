#pragma once
// Result fields on triangle meshes (the shell model of a fabricated scene, docs/fem.md §11): VTK
// XML UnstructuredGrid (.vtu) files for ParaView, and offscreen renders with a scalar field as
// colour and a colour bar. The mesh is plain data (no sim/ types), so viz stays independent of the
// physics; `papercraft simulate` fills it from check/simulate.hpp's SimulationResult. Renders need
// an X display (`xvfb-run -a`, docs/architecture.md, "Tests").

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "papercraft/model/scene.hpp"
#include "papercraft/viz/render.hpp"

namespace papercraft::viz {

/// Triangles with named point and cell fields. Every field has one value per point (point_*) or
/// per triangle (cell_*).
struct FieldMesh {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<int, 3>> triangles;
  struct Scalars {
    std::string name;
    std::vector<double> values;
  };
  struct Vectors {
    std::string name;
    std::vector<Eigen::Vector3d> values;
  };
  std::vector<Scalars> point_scalars, cell_scalars;
  std::vector<Vectors> point_vectors, cell_vectors;

  /// InvariantError if an index or a field's length is wrong (the caller built it).
  void check() const;
  const Scalars* point_scalar(const std::string& name) const;
  const Vectors* point_vector(const std::string& name) const;
};

/// Writes the mesh as a VTK XML UnstructuredGrid (triangles, binary appended data), atomically.
void write_field_vtu(const FieldMesh& mesh, const std::filesystem::path& path);

/// Writes the mesh as VTK XML PolyData (.vtp), atomically: its triangles as polygons or, for a
/// mesh of no triangles (a point cloud), one vertex cell per point; every field as point or cell
/// data (binary appended, uncompressed: deterministic bytes).
void write_field_vtp(const FieldMesh& mesh, const std::filesystem::path& path);

/// What a .vtu file holds (read back with VTK's reader; for tests and checks).
struct VtuSummary {
  long long points = 0, cells = 0;
  std::vector<std::string> point_arrays, cell_arrays;
  /// Largest magnitude of the named point array's tuples (0 if absent).
  double max_point_magnitude(const std::string& name) const;
  std::vector<std::pair<std::string, double>> point_array_max;  // name, largest tuple norm
};
VtuSummary read_vtu_summary(const std::filesystem::path& path);
/// The same of a .vtp file (write_field_vtp's).
VtuSummary read_vtp_summary(const std::filesystem::path& path);

struct FieldRenderOptions {
  /// The point scalar shown as colour.
  std::string scalar;
  /// Shown values are scalar × display_factor (e.g. 1000 for millimetres), titled so.
  double display_factor = 1.0;
  std::string title;            ///< colour bar title, e.g. "|u| (mm)"
  /// Top of the colour range in shown units (values above are drawn red); 0: the field's largest.
  double range_max = 0.0;
  /// The surface drawn displaced by this point vector field times warp_factor (0: undeformed).
  std::string warp_vector;
  double warp_factor = 0.0;
  int width_px = 0, height_px = 0;  ///< 0: the view's own size
  bool show_ground = true;
  /// A mesh of no triangles (a point cloud) is drawn as points this many pixels wide.
  double point_size_px = 2.0;
  /// InputError if a value is unusable.
  void validate() const;
};

/// Renders the mesh from `view` (same units as the mesh) coloured by the scalar (blue = lowest,
/// red = highest, over the field's own range), with a colour bar (a mesh without triangles: its
/// points); the ground plane of `ground` if
/// given. InputError without an X display or for an unknown field name.
Image render_field(const FieldMesh& mesh, const model::Camera& view, const FieldRenderOptions& options,
                   const model::GroundPlane* ground = nullptr);

}  // namespace papercraft::viz
