#pragma once
// Polygon meshes in and out: OBJ, OFF, PLY (ASCII and binary) and STL (ASCII and binary) become
// ImportMesh log entries (components, with a flat sheet when the surface is developable), and
// scenes or single components are written as PLY and STL (OBJ: mesh_export.hpp).
// Schema, options and tolerances: docs/mesh-formats.md.
//
// The readers are our own rather than CGAL::IO's: CGAL's readers answer "false" for a bad file,
// and a researcher needs the file, the line (or element) and the reason. Every bad input throws
// InputError naming them, e.g. "cube.obj:12: face refers to vertex 9, but the file defines 8".

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "papercraft/model/operation.hpp"
#include "papercraft/model/scene.hpp"

namespace papercraft::model {

enum class MeshFormat { Obj, Off, Ply, Stl };
std::string to_string(MeshFormat format);
/// The format named by a file's extension (.obj, .off, .ply, .stl; any case). InputError naming
/// the file otherwise.
MeshFormat mesh_format_of(const std::filesystem::path& path);

/// A polygon soup as a file holds it, in file units, before any repair.
struct PolygonSoup {
  std::vector<Eigen::Vector3d> positions;
  std::vector<std::vector<std::uint32_t>> polygons;
  /// Where each polygon was read: the line in text files, the element index in binary ones
  /// (kept for messages).
  std::vector<std::uint32_t> polygon_lines;
  bool polygon_lines_are_lines = true;
  /// One texture point per vertex (OBJ vt used consistently, PLY s/t or u/v, OFF ST), or empty.
  /// If they form an isometric development of the surface, they become its material
  /// coordinates (our own OBJ and PLY exports write the material coordinates there).
  std::vector<Eigen::Vector2d> texture;
};

/// Parses a mesh held in memory. `source` names it in messages (usually the file path).
PolygonSoup parse_mesh(std::string_view bytes, MeshFormat format, const std::string& source);
/// As parse_mesh, but the file may hold points only (a scan's point cloud): a PLY without an
/// `element face`, an OBJ of `v` lines alone. The soup's polygons are then empty.
PolygonSoup parse_mesh_or_points(std::string_view bytes, MeshFormat format, const std::string& source);
/// Reads a mesh file; the format follows the extension.
PolygonSoup read_mesh_file(const std::filesystem::path& path);

/// Where a file's coordinates go in the scene: metres = R(up axis) * (scale * file point) +
/// translation. Material (flat-sheet) coordinates are scaled only.
struct Placement {
  enum class UpAxis { Z, Y };
  double scale = 1.0;  // file units to metres (0.001 for a file in millimetres)
  Eigen::Vector3d translation_m = Eigen::Vector3d::Zero();
  UpAxis up_axis = UpAxis::Z;  // Y: the file is Y-up, turned +90 deg about X so +Y becomes +Z
  void validate() const;       // InputError naming the bad value
  Eigen::Vector3d apply(const Eigen::Vector3d& file_point) const;
};

struct MeshImportOptions {
  Placement placement;
  /// Weld vertices at identical coordinates. Auto: STL only (it stores every triangle apart).
  enum class Merge { Auto, Always, Never };
  Merge merge_vertices = Merge::Auto;
  /// Zero-area faces are an error unless dropped (they cannot be paper faces).
  bool drop_degenerate_faces = false;
  /// Look for material coordinates: the file's texture points if they are an isometric
  /// development, else an unfolding face by face. Off: always a component without a sheet.
  bool develop = true;
  bool use_texture_coordinates = true;
  /// A developable surface that does not unfold into one piece of paper (an open cylinder) is
  /// cut open along edges (vertices split) so that it does; off: it is imported without a sheet.
  bool cut_to_develop = false;
  /// An interior vertex whose angle defect |2 pi - sum of angles| exceeds this is not
  /// developable (files in single precision carry defects of about 1e-7).
  double developable_tolerance_rad = 1e-6;
  void validate() const;
};

/// What preparing a mesh did and found: what `papercraft import` prints.
struct MeshImportReport {
  std::string source;
  std::size_t file_vertices = 0, file_polygons = 0;
  std::size_t merged_vertices = 0;      // welded away (identical coordinates)
  std::size_t unused_vertices = 0;      // referenced by no face, dropped
  std::size_t dropped_degenerate = 0;   // zero-area faces dropped (drop_degenerate_faces)
  std::size_t flipped_faces = 0;        // reversed to orient the surface consistently
  std::size_t split_vertices = 0;       // non-manifold vertices split into one per fan of faces
  std::size_t split_polygons = 0;       // non-planar or non-convex polygons divided
  std::size_t vertices = 0, faces = 0;  // of the ImportMesh
  std::size_t pieces = 0, closed_pieces = 0, boundary_loops = 0;
  long euler_characteristic = 0;
  // Angle defects (2 pi - sum of face angles) at interior vertices.
  std::size_t interior_vertices = 0;
  std::size_t non_developable_vertices = 0;  // |defect| > developable_tolerance_rad
  double max_abs_defect_rad = 0.0;
  std::uint32_t worst_vertex = 0;            // index in the ImportMesh
  Eigen::Vector3d worst_position_m = Eigen::Vector3d::Zero();
  // The sheet.
  bool has_sheet = false;
  std::string sheet_from;       // "texture coordinates" or "development", when has_sheet
  std::string no_sheet_reason;  // when !has_sheet
  std::size_t cut_vertices = 0; // extra vertices made by cut_to_develop
  double material_mismatch_m = 0.0;  // largest disagreement of a vertex's unfolded positions
  /// Several lines of text, one fact a line.
  std::string to_text() const;
  /// The repairs made, as one line's list ("1 non-manifold vertices split, 2 degenerate faces
  /// dropped"), or "" when the file was taken as it is.
  std::string repairs_text() const;
};

struct MeshImport {
  ImportMesh mesh;  // ready for apply() / Scene::apply()
  MeshImportReport report;
  /// Per ImportMesh vertex, the file's vertex it comes from (the first of those welded into
  /// it; copies made by splitting name the vertex they copy): provenance as data.
  std::vector<std::uint32_t> vertex_origin;
};

/// Repairs and checks a soup into a valid ImportMesh: placement, welding, degenerate faces,
/// consistent orientation (closed pieces outward), non-planar or non-convex polygons divided
/// into planar convex pieces, and the development. InputError names the file and the polygon
/// (line) or edge for what cannot be a surface: an edge of more than two faces, a
/// non-orientable surface, a zero-area face, an index out of range.
MeshImport prepare_mesh_import(const PolygonSoup& soup, MeshFormat format,
                               const MeshImportOptions& options, const std::string& source);
/// read_mesh_file + prepare_mesh_import.
MeshImport import_mesh_file(const std::filesystem::path& path, const MeshImportOptions& options);

/// Angle-defect statistics of an ImportMesh (built as a trial component): fills the defect
/// fields of `report` and returns the per-vertex defects (NaN at boundary vertices).
std::vector<double> analyse_defects(const ImportMesh& mesh, double tolerance_rad,
                                    MeshImportReport& report);

// --- writers -------------------------------------------------------------------------------

struct MeshExportOptions {
  enum class Encoding { Ascii, Binary };
  Encoding encoding = Encoding::Ascii;
  double scale = 1.0;  // metres to file units (1000 writes millimetres)
  void validate() const;
};

/// PLY of the live faces of every component: x y z (scaled), s t (material coordinates,
/// scaled; 0 0 for components without a sheet) per vertex, the polygon and the component's front
/// colour per face. Deterministic bytes; lossless numbers in ASCII (shortest round-trip form),
/// doubles in binary.
std::string scene_to_ply(const Scene& scene, const MeshExportOptions& options);
/// STL of the live faces of every component, each convex face as a fan of triangles with the
/// face's normal. ASCII numbers are lossless; binary STL stores 32-bit floats.
std::string scene_to_stl(const Scene& scene, const MeshExportOptions& options);
/// A scene holding only the named component (same settings and colours), for writing one
/// component with any scene writer. InputError listing the names if there is none.
Scene scene_with_only(const Scene& scene, const std::string& component);

}  // namespace papercraft::model
