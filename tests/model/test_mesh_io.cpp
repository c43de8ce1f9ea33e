// Mesh readers (OBJ, OFF, PLY, STL), the repairs that make a soup a paper surface, the
// development onto a flat sheet, and every kind of bad file. Meshes are written here by hand;
// expected values are hand-computed (stated next to each).
#include <bit>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "fixtures.hpp"
#include "papercraft/common/files.hpp"
#include "papercraft/model/analysis.hpp"
#include "papercraft/model/mesh_io.hpp"

namespace papercraft::model::testing {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

MeshImport import_text(const std::string& text, MeshFormat format, MeshImportOptions options = {}) {
  return prepare_mesh_import(parse_mesh(text, format, "test"), format, options, "test");
}

Component build(const ImportMesh& mesh) {
  Component c;
  checked(c, mesh);
  return c;
}

// A unit cube, counter-clockwise seen from outside (OBJ, 1-based).
const char* kCubeObj = R"(# unit cube
v 0 0 0
v 1 0 0
v 0 1 0
v 1 1 0
v 0 0 1
v 1 0 1
v 0 1 1
v 1 1 1
f 1 3 4 2
f 5 6 8 7
f 1 2 6 5
f 3 7 8 4
f 1 5 7 3
f 2 4 8 6
)";

// --- readers -----------------------------------------------------------------------------------

TEST(MeshReaders, ObjFacesWithTextureNormalsNegativeIndicesAndContinuations) {
  const PolygonSoup s = parse_mesh(
      "o square\nv 0 0 0\nv 2 0 0\nv 2 1 0\nv 0 1 0  # a comment\nvt 0 0\nvt 2 0\nvt 2 1\nvt 0 1\nvn 0 0 1\n"
      "f 1/1/1 2/2/1 \\\n 3/3/1\nf -4/-4 -2/-2 -1/-1\nusemtl paper\ns off\nl 1 2\n",
      MeshFormat::Obj, "a.obj");
  ASSERT_EQ(s.positions.size(), 4u);
  ASSERT_EQ(s.polygons.size(), 2u);
  EXPECT_EQ(s.polygons[0], (std::vector<std::uint32_t>{0, 1, 2}));
  EXPECT_EQ(s.polygons[1], (std::vector<std::uint32_t>{0, 2, 3}));  // -4 of 4 is vertex 1
  EXPECT_EQ(s.polygon_lines[0], 11u);  // a continued face is named by its first line (11-12)
  EXPECT_EQ(s.polygon_lines[1], 13u);
  ASSERT_EQ(s.texture.size(), 4u);
  EXPECT_EQ(s.texture[2], Vector2d(2, 1));
  EXPECT_EQ(s.positions[1], Vector3d(2, 0, 0));
}

TEST(MeshReaders, ObjTextureSeamsAreNotPerVertexMaterial) {
  // Vertex 1 has texture point 1 in one face and 3 in the other: no per-vertex texture.
  const PolygonSoup s = parse_mesh("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvt 5 5\n"
                                   "f 1/1 2/2 3/3\nf 2/4 4/2 3/3\n",
                                   MeshFormat::Obj, "seam.obj");
  EXPECT_TRUE(s.texture.empty());
}

TEST(MeshReaders, ObjErrorsNameTheLine) {
  EXPECT_INPUT_ERROR(parse_mesh("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", MeshFormat::Obj, "bad.obj"),
                     "bad.obj:4: face refers to vertex 9, but the file defines 3 vertices");
  EXPECT_INPUT_ERROR(parse_mesh("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", MeshFormat::Obj, "bad.obj"),
                     "bad.obj:4: vertex index 0 (OBJ indices start at 1)");
  EXPECT_INPUT_ERROR(parse_mesh("v 0 0 0\nv 1 0 0\nf -3 1 2\n", MeshFormat::Obj, "bad.obj"),
                     "bad.obj:3: face refers to vertex -3, but only 2 are defined before it");
  EXPECT_INPUT_ERROR(parse_mesh("v 0 zero 0\n", MeshFormat::Obj, "bad.obj"),
                     "bad.obj:1: coordinate 'zero' is not a finite number");
  EXPECT_INPUT_ERROR(parse_mesh("v 0 0\n", MeshFormat::Obj, "bad.obj"), "bad.obj:1: vertex needs x, y and z");
  EXPECT_INPUT_ERROR(parse_mesh("v 0 0 0\nv 1 0 0\nf 1 2\n", MeshFormat::Obj, "bad.obj"),
                     "bad.obj:3: a face needs at least 3 vertices, this one has 2");
  EXPECT_INPUT_ERROR(parse_mesh("v 0 0 nan\n", MeshFormat::Obj, "bad.obj"), "is not a finite number");
  EXPECT_INPUT_ERROR(parse_mesh("cstype bspline\ncurv 0 1 1 2\n", MeshFormat::Obj, "bad.obj"),
                     "bad.obj:1: free-form geometry ('cstype') is not supported");
  EXPECT_INPUT_ERROR(import_text("# nothing\n", MeshFormat::Obj), "the file holds no faces");
  // Finite but so large that areas overflow: named as such, not as a zero-area face.
  EXPECT_INPUT_ERROR(import_text("v 0 0 0\nv 1e300 0 0\nv 0 1e300 0\nf 1 2 3\n", MeshFormat::Obj),
                     "vertex 1 of the file has a coordinate of magnitude 1e+300 (placed), beyond 1e100");
  MeshImportOptions shrunk;
  shrunk.placement.scale = 1e-300;  // placed, they are small enough (1 m, in the kernel's range)
  EXPECT_EQ(import_text("v 0 0 0\nv 1e300 0 0\nv 0 1e300 0\nf 1 2 3\n", MeshFormat::Obj, shrunk).mesh.faces.size(), 1u);
}

TEST(MeshReaders, OffVariantsAndCounts) {
  const PolygonSoup s = parse_mesh(
      "OFF # a comment\n4 1 0\n\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3 255 0 0\n", MeshFormat::Off, "q.off");
  ASSERT_EQ(s.polygons.size(), 1u);
  EXPECT_EQ(s.polygons[0], (std::vector<std::uint32_t>{0, 1, 2, 3}));  // the colour is skipped
  EXPECT_EQ(s.polygon_lines[0], 8u);
  // Counts on the header line; normals and colours per vertex; texture at the end.
  const PolygonSoup t = parse_mesh("STCNOFF 3 1 0\n0 0 0 0 0 1 1 0 0 1 0.5 0.25\n1 0 0 0 0 1 1 0 0 1 1 0\n"
                                   "0 1 0 0 0 1 1 0 0 1 0 1\n3 0 1 2\n",
                                   MeshFormat::Off, "t.off");
  ASSERT_EQ(t.texture.size(), 3u);
  EXPECT_EQ(t.texture[0], Vector2d(0.5, 0.25));
  EXPECT_EQ(t.positions[2], Vector3d(0, 1, 0));
}

TEST(MeshReaders, OffErrors) {
  EXPECT_INPUT_ERROR(parse_mesh("", MeshFormat::Off, "e.off"), "e.off: empty file (no OFF header)");
  EXPECT_INPUT_ERROR(parse_mesh("PLY\n", MeshFormat::Off, "e.off"), "e.off:1: the file does not start with an OFF header");
  EXPECT_INPUT_ERROR(parse_mesh("4OFF\n1 0 0\n", MeshFormat::Off, "e.off"), "OFF variant '4OFF' is not supported");
  EXPECT_INPUT_ERROR(parse_mesh("OFF BINARY\n", MeshFormat::Off, "e.off"), "binary OFF is not supported");
  EXPECT_INPUT_ERROR(parse_mesh("OFF\n4 1 0\n0 0 0\n1 0 0\n", MeshFormat::Off, "e.off"),
                     "e.off: the header announces 4 vertices, but the file ends after 2");
  EXPECT_INPUT_ERROR(parse_mesh("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", MeshFormat::Off, "e.off"),
                     "e.off:6: face 0 refers to vertex '3', but the file has vertices 0 to 2");
  EXPECT_INPUT_ERROR(parse_mesh("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n", MeshFormat::Off, "e.off"),
                     "e.off:6: face 0 announces 4 vertices but lists 3");
  // A header announcing billions of elements must fail cleanly, not allocate.
  EXPECT_INPUT_ERROR(parse_mesh("OFF\n3 4000000000 0\n0 0 0\n1 0 0\n0 1 0\n", MeshFormat::Off, "e.off"),
                     "the header announces 4000000000 faces, but the file ends after 0");
  EXPECT_INPUT_ERROR(parse_mesh("OFF\n-3 1 0\n", MeshFormat::Off, "e.off"), "e.off:2: bad counts");
}

std::string ply_header(const std::string& format, const std::string& vertex_props, const std::string& face_list) {
  return "ply\nformat " + format + " 1.0\ncomment hand-made\nelement vertex 4\n" + vertex_props +
         "element face 2\nproperty list " + face_list + " vertex_indices\nend_header\n";
}

TEST(MeshReaders, PlyAsciiAndBinaryOfBothByteOrders) {
  const std::string props = "property float x\nproperty float y\nproperty float z\nproperty double s\nproperty double t\n";
  const std::string ascii = ply_header("ascii", props, "uchar int") +
                            "0 0 0 0 0\n2 0 0 2 0\n2 1 0 2 1\n0 1 0 0 1\n3 0 1 2\n3 0 2 3\n";
  const PolygonSoup a = parse_mesh(ascii, MeshFormat::Ply, "a.ply");
  ASSERT_EQ(a.positions.size(), 4u);
  ASSERT_EQ(a.polygons.size(), 2u);
  EXPECT_EQ(a.polygons[1], (std::vector<std::uint32_t>{0, 2, 3}));
  EXPECT_EQ(a.texture[2], Vector2d(2, 1));
  EXPECT_EQ(a.polygon_lines[1], 18u);  // 12 header lines, 4 vertex lines, then the faces
  // The same in binary, little- and big-endian, written byte by byte here.
  for (const bool little : {true, false}) {
    std::string bin = ply_header(little ? "binary_little_endian" : "binary_big_endian", props, "uchar int");
    auto put = [&](std::uint64_t bits, int n) {
      for (int i = 0; i < n; ++i) {
        const int shift = 8 * (little ? i : n - 1 - i);
        bin += static_cast<char>((bits >> shift) & 0xFF);
      }
    };
    const double v[4][5] = {{0, 0, 0, 0, 0}, {2, 0, 0, 2, 0}, {2, 1, 0, 2, 1}, {0, 1, 0, 0, 1}};
    for (const auto& row : v) {
      for (int c = 0; c < 3; ++c) put(std::bit_cast<std::uint32_t>(static_cast<float>(row[c])), 4);
      for (int c = 3; c < 5; ++c) put(std::bit_cast<std::uint64_t>(row[c]), 8);
    }
    for (const auto& f : {std::vector<int>{0, 1, 2}, std::vector<int>{0, 2, 3}}) {
      put(3, 1);
      for (int i : f) put(static_cast<std::uint32_t>(i), 4);
    }
    const PolygonSoup b = parse_mesh(bin, MeshFormat::Ply, "b.ply");
    EXPECT_EQ(b.positions, a.positions) << (little ? "little" : "big");
    EXPECT_EQ(b.polygons, a.polygons);
    EXPECT_EQ(b.texture, a.texture);
    // Truncated: the last index is cut off.
    EXPECT_INPUT_ERROR(parse_mesh(bin.substr(0, bin.size() - 2), MeshFormat::Ply, "b.ply"),
                       "b.ply: face 1: the file ends at byte");
  }
}

TEST(MeshReaders, PlyBadHeadersAndBodies) {
  const std::string props = "property float x\nproperty float y\nproperty float z\n";
  EXPECT_INPUT_ERROR(parse_mesh("plyx\n", MeshFormat::Ply, "h.ply"), "h.ply:1: not a PLY file");
  EXPECT_INPUT_ERROR(parse_mesh("ply\nformat ascii 1.0\nelement vertex 1\nproperty flaot x\nend_header\n", MeshFormat::Ply, "h.ply"),
                     "h.ply:4: unknown property type 'flaot'");
  EXPECT_INPUT_ERROR(parse_mesh("ply\nformat ascii 1.0\nelement vertex 1\n" + props, MeshFormat::Ply, "h.ply"),
                     "h.ply: the PLY header has no 'end_header' line");
  EXPECT_INPUT_ERROR(parse_mesh("ply\nformat ascii 2.0\n", MeshFormat::Ply, "h.ply"), "h.ply:2: PLY version '2.0' is not supported");
  EXPECT_INPUT_ERROR(parse_mesh("ply\nformat ascii 1.0\nelement vertex 3\n" + props + "end_header\n0 0 0\n1 0 0\n0 1 0\n",
                                MeshFormat::Ply, "h.ply"),
                     "declares no 'element face' (a point cloud is not a surface)");
  EXPECT_INPUT_ERROR(parse_mesh("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nelement face 0\n"
                                "property list uchar int vertex_indices\nend_header\n",
                                MeshFormat::Ply, "h.ply"),
                     "h.ply:3: element vertex needs properties x, y and z");
  EXPECT_INPUT_ERROR(parse_mesh(ply_header("ascii", props, "uchar int") + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 7\n",
                                MeshFormat::Ply, "h.ply"),
                     "h.ply:16: face 1 refers to vertex 7, but the file has 4 vertices");
  EXPECT_INPUT_ERROR(parse_mesh(ply_header("ascii", props, "uchar int") + "0 0 0\n1 0 0\n1 1 0\n0 one 0\n",
                                MeshFormat::Ply, "h.ply"),
                     "h.ply:14: vertex 3: 'one' is not a finite number");
  EXPECT_INPUT_ERROR(parse_mesh(ply_header("ascii", props, "uchar int") + "0 0 0\n1 0 0\n", MeshFormat::Ply, "h.ply"),
                     "vertex 2: the file ends");
  // An element of no properties reads nothing: a huge count of it would loop for ever (fuzz_ply's
  // finding, tests/data/ply/no-properties-huge-count.ply as it was found).
  EXPECT_INPUT_ERROR(parse_mesh("ply\nformat ascii 1.0\nelement note 60000000000200000\nelement vertex 3\n" + props +
                                    "element face 0\nproperty list uchar int vertex_indices\nend_header\n",
                                MeshFormat::Ply, "h.ply"),
                     "h.ply:3: element 'note' has no properties but announces 60000000000200000 entries");
  {
    const std::string path = std::string(PAPERCRAFT_SOURCE_DIR) + "/tests/data/ply/no-properties-huge-count.ply";
    EXPECT_INPUT_ERROR(read_mesh_file(path), "has no properties but announces 60000000000200000 entries");
  }
  // A binary header announcing more elements than there are bytes fails before allocating.
  EXPECT_INPUT_ERROR(parse_mesh("ply\nformat binary_little_endian 1.0\nelement vertex 999999999\n" + props +
                                    "element face 0\nproperty list uchar int vertex_indices\nend_header\nxyz",
                                MeshFormat::Ply, "h.ply"),
                     "h.ply:3: element 'vertex' announces 999999999 entries, more than the 3 bytes left");
}

std::string binary_stl(const std::vector<std::array<Vector3d, 3>>& triangles, const std::string& head = "hand-made") {
  std::string out = head;
  out.resize(80, ' ');
  auto put32 = [&](std::uint32_t u) {
    for (int i = 0; i < 4; ++i) out += static_cast<char>((u >> (8 * i)) & 0xFF);
  };
  put32(static_cast<std::uint32_t>(triangles.size()));
  for (const auto& t : triangles) {
    for (int c = 0; c < 3; ++c) put32(0);
    for (const Vector3d& p : t) {
      for (int c = 0; c < 3; ++c) put32(std::bit_cast<std::uint32_t>(static_cast<float>(p[c])));
    }
    out += std::string(2, '\0');
  }
  return out;
}

// The regular tetrahedron on alternate corners of the unit cube, outward.
std::vector<std::array<Vector3d, 3>> tetrahedron() {
  const Vector3d a(0, 0, 0), b(1, 1, 0), c(1, 0, 1), d(0, 1, 1);
  return {{a, d, b}, {a, b, c}, {a, c, d}, {b, d, c}};
}

TEST(MeshReaders, StlBinaryAndAsciiReadTheSameTriangles) {
  const std::string bin = binary_stl(tetrahedron(), "solid-looking header?");  // not "solid " + text
  const PolygonSoup b = parse_mesh(bin, MeshFormat::Stl, "t.stl");
  ASSERT_EQ(b.polygons.size(), 4u);
  EXPECT_EQ(b.positions.size(), 12u);  // STL stores every triangle apart
  EXPECT_FALSE(b.polygon_lines_are_lines);
  std::string ascii = "solid tet\n";
  for (const auto& t : tetrahedron()) {
    ascii += " facet normal 0 0 0\n  outer loop\n";
    for (const Vector3d& p : t) ascii += "   vertex " + format_double(p.x()) + " " + format_double(p.y()) + " " + format_double(p.z()) + "\n";
    ascii += "  endloop\n endfacet\n";
  }
  ascii += "endsolid tet\n";
  const PolygonSoup a = parse_mesh(ascii, MeshFormat::Stl, "t.stl");
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.polygons, b.polygons);
  EXPECT_EQ(a.polygon_lines[1], 9u);  // the second 'facet' line
  // A binary file whose header begins with "solid" is still binary when its size says so.
  const PolygonSoup c = parse_mesh(binary_stl(tetrahedron(), "solid by some exporter"), MeshFormat::Stl, "c.stl");
  EXPECT_EQ(c.positions, b.positions);
}

TEST(MeshReaders, StlErrors) {
  const std::string bin = binary_stl(tetrahedron());
  EXPECT_INPUT_ERROR(parse_mesh(bin.substr(0, bin.size() - 7), MeshFormat::Stl, "cut.stl"),
                     "cut.stl: binary STL header announces 4 triangles (84 + 50 x 4 = 284 bytes), but the file has 277 bytes "
                     "(truncated, or not an STL file)");
  EXPECT_INPUT_ERROR(parse_mesh("hello", MeshFormat::Stl, "s.stl"),
                     "s.stl: neither ASCII STL (no 'solid' at the start) nor binary STL (5 bytes, shorter than the 84-byte header)");
  EXPECT_INPUT_ERROR(parse_mesh("solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n  endloop\n",
                                MeshFormat::Stl, "s.stl"),
                     "s.stl:6: a facet has 2 vertices; STL facets are triangles");
  EXPECT_INPUT_ERROR(parse_mesh("solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n"
                                "  endloop\n endfacet\n",
                                MeshFormat::Stl, "s.stl"),
                     "s.stl:8: the file ends inside a solid (missing 'endsolid'; truncated?)");
  EXPECT_INPUT_ERROR(parse_mesh("solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 q\n", MeshFormat::Stl, "s.stl"),
                     "s.stl:4: coordinate 'q' is not a finite number");
  EXPECT_INPUT_ERROR(parse_mesh("solid x\n  outer loop\n", MeshFormat::Stl, "s.stl"),
                     "s.stl:2: expected 'facet normal' or 'endsolid', found '  outer loop'");
  EXPECT_INPUT_ERROR(mesh_format_of("model.3ds"), "model.3ds: unknown mesh format '.3ds'");
  EXPECT_EQ(mesh_format_of("A/B.StL"), MeshFormat::Stl);
}

// --- preparation ------------------------------------------------------------------------------

TEST(MeshImport, StlTetrahedronIsWeldedClosedOutwardAndNotDevelopable) {
  const MeshImport m = import_text(binary_stl(tetrahedron()), MeshFormat::Stl);
  const MeshImportReport& r = m.report;
  EXPECT_EQ(r.merged_vertices, 8u);  // 12 stored, 4 distinct
  // Each welded vertex names its first corner in the file: a, d, b (triangle 0), then c.
  EXPECT_EQ(m.vertex_origin, (std::vector<std::uint32_t>{0, 1, 2, 5}));
  EXPECT_EQ(m.mesh.positions.size(), 4u);
  EXPECT_EQ(m.mesh.faces.size(), 4u);
  EXPECT_EQ(r.flipped_faces, 0u);
  EXPECT_EQ(r.pieces, 1u);
  EXPECT_EQ(r.closed_pieces, 1u);
  EXPECT_EQ(r.boundary_loops, 0u);
  EXPECT_EQ(r.euler_characteristic, 2);
  // Three 60-degree corners at each vertex: defect 2 pi - pi = pi.
  EXPECT_EQ(r.interior_vertices, 4u);
  EXPECT_EQ(r.non_developable_vertices, 4u);
  EXPECT_NEAR(r.max_abs_defect_rad, std::numbers::pi, 1e-6);  // float coordinates
  EXPECT_FALSE(r.has_sheet);
  EXPECT_NE(r.no_sheet_reason.find("not developable: 4 of 4 interior vertices"), std::string::npos) << r.no_sheet_reason;
  const Component c = build(m.mesh);
  EXPECT_FALSE(c.has_sheet());
  // Outward: every face normal points away from the centroid (0.5, 0.5, 0.5).
  for (FaceId f : c.live_faces()) EXPECT_GT(c.face_normal(f).dot(c.face_centroid(f) - Vector3d(0.5, 0.5, 0.5)), 0.0);
  // Every dihedral of the regular tetrahedron is acos(1/3) = 70.53 deg, a fold of 109.47 deg.
  for (EdgeId e : c.live_edges()) EXPECT_NEAR(std::abs(c.edge(e).fold_angle_rad), std::numbers::pi - std::acos(1.0 / 3.0), 1e-6);
  EXPECT_NE(r.to_text().find("sheet: none"), std::string::npos);
}

TEST(MeshImport, InconsistentAndInwardFacesAreReoriented) {
  // One face reversed: flipped back; the cube ends outward with all 6 faces kept.
  std::string one = kCubeObj;
  one.replace(one.find("f 5 6 8 7"), 9, "f 7 8 6 5");
  const MeshImport a = import_text(one, MeshFormat::Obj);
  EXPECT_EQ(a.report.flipped_faces, 1u);
  // Every face reversed (inward): the closed surface is turned outward.
  std::string all = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\n"
                    "f 2 4 3 1\nf 7 8 6 5\nf 5 6 2 1\nf 4 8 7 3\nf 3 7 5 1\nf 6 8 4 2\n";
  const MeshImport b = import_text(all, MeshFormat::Obj);
  EXPECT_EQ(b.report.flipped_faces, 6u);
  const MeshImport ref = import_text(kCubeObj, MeshFormat::Obj);
  EXPECT_EQ(ref.report.flipped_faces, 0u);
  for (const MeshImport* m : {&a, &b, &ref}) {
    const Component c = build(m->mesh);
    for (FaceId f : c.live_faces()) EXPECT_GT(c.face_normal(f).dot(c.face_centroid(f) - Vector3d::Constant(0.5)), 0.0);
    const AngleDefects d = angle_defects(c);
    EXPECT_EQ(d.interior_vertices, 8u);
    EXPECT_NEAR(d.max_abs_rad, kPi / 2, 1e-12);
  }
  // An open surface keeps the orientation most of its faces were given: two squares, the
  // second reversed, become both as the first.
  const MeshImport open = import_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\nf 1 2 3 4\nf 2 3 6 5\n", MeshFormat::Obj);
  EXPECT_EQ(open.report.flipped_faces, 1u);
  const Component c = build(open.mesh);
  for (FaceId f : c.live_faces()) EXPECT_NEAR(c.face_normal(f).z(), 1.0, 1e-15);
}

TEST(MeshImport, WhatCannotBeASurfaceIsRefusedNamingItsLine) {
  // A fin: three triangles on the edge (0,0,0)-(1,0,0).
  EXPECT_INPUT_ERROR(import_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n", MeshFormat::Obj),
                     "test: the edge between vertices 0 and 1 at (0, 0, 0) - (1, 0, 0) has 3 faces (polygon 0 (line 6), "
                     "polygon 1 (line 7), polygon 2 (line 8)); a paper surface has at most two faces on an edge (non-manifold edge)");
  // A Moebius strip of three quads: the cross-section turns half a turn around the loop, so
  // the last quad joins the first with its sides swapped.
  std::string moebius;
  for (int k = 0; k < 3; ++k) {
    const double t = 2 * kPi * k / 3;
    const Vector3d c(2 * std::cos(t), 2 * std::sin(t), 0), d = 0.5 * (std::cos(t / 2) * c.normalized() + std::sin(t / 2) * Vector3d::UnitZ());
    for (const Vector3d& p : {Vector3d(c + d), Vector3d(c - d)}) {
      moebius += "v " + format_double(p.x()) + " " + format_double(p.y()) + " " + format_double(p.z()) + "\n";
    }
  }
  moebius += "f 1 3 4 2\nf 3 5 6 4\nf 5 2 1 6\n";  // A_k = 2k + 1, B_k = 2k + 2
  EXPECT_INPUT_ERROR(import_text(moebius, MeshFormat::Obj),
                     "cannot be oriented consistently (it is non-orientable, like a Moebius strip)");
  // Degenerate faces: collinear, repeated vertex, too few after welding.
  const std::string square = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\n";
  EXPECT_INPUT_ERROR(import_text(square + "f 1 2 3 4\nf 1 2 5\n", MeshFormat::Obj),
                     "test: polygon 1 (line 7) has zero area (its vertices are collinear); a degenerate face cannot be paper "
                     "(drop_degenerate_faces / --drop-degenerate skips such faces)");
  EXPECT_INPUT_ERROR(import_text(square + "f 1 2 3 1 4\n", MeshFormat::Obj), "polygon 0 (line 6) visits a vertex twice");
  EXPECT_INPUT_ERROR(import_text(square + "f 1 2 2 1\n", MeshFormat::Obj), "polygon 0 (line 6) has fewer than 3 distinct vertices");
  MeshImportOptions drop;
  drop.drop_degenerate_faces = true;
  const MeshImport kept = import_text(square + "f 1 2 3 4\nf 1 2 5\n", MeshFormat::Obj, drop);
  EXPECT_EQ(kept.report.dropped_degenerate, 1u);
  EXPECT_EQ(kept.report.unused_vertices, 1u);  // vertex 5 belonged only to the dropped face
  EXPECT_EQ(kept.mesh.faces.size(), 1u);
  EXPECT_INPUT_ERROR(import_text("v 1 1 1\nv 1 1 1\nv 1 1 1\nf 1 2 3\n", MeshFormat::Obj), "zero extent");
}

TEST(MeshImport, NonManifoldVerticesAreSplitIntoOneVertexPerFan) {
  // Two triangles touching at one vertex (a bow tie): vertex 0 becomes two vertices.
  const MeshImport m = import_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nv -1 0 0\nv -1 -1 0\nf 1 2 3\nf 1 4 5\n", MeshFormat::Obj);
  EXPECT_EQ(m.report.split_vertices, 1u);
  EXPECT_EQ(m.mesh.positions.size(), 6u);
  EXPECT_EQ(m.report.pieces, 2u);
  EXPECT_TRUE(m.report.has_sheet);  // two flat triangles, laid side by side on the sheet
  build(m.mesh);
}

TEST(MeshImport, NonConvexAndNonPlanarPolygonsAreDivided) {
  // A flat L-shaped hexagon (2 x 2 with the 1 x 1 corner square missing): CGAL's optimal
  // convex partition gives two convex faces, no new vertex.
  const MeshImport l = import_text("v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\nf 1 2 3 4 5 6\n", MeshFormat::Obj);
  EXPECT_EQ(l.report.split_polygons, 1u);
  ASSERT_EQ(l.mesh.faces.size(), 2u);
  EXPECT_EQ(l.mesh.positions.size(), 6u);
  ASSERT_TRUE(l.report.has_sheet);
  // Flat, front side up: the material coordinates are the world (x, y).
  for (std::size_t i = 0; i < 6; ++i) EXPECT_LE((l.mesh.material[i] - l.mesh.positions[i].head<2>()).norm(), 1e-15) << i;
  const Component lc = build(l.mesh);
  EXPECT_NEAR(total_live_area(lc), 3.0, 1e-15);
  for (EdgeId e : lc.live_edges()) {
    if (lc.edge(e).is_interior()) {
      EXPECT_EQ(lc.edge(e).kind, EdgeKind::Crease);
    }
  }
  // A warped quad (one corner lifted by 0.2) becomes two triangles joined by a fold.
  const MeshImport q = import_text("v 0 0 0\nv 1 0 0\nv 1 1 0.2\nv 0 1 0\nf 1 2 3 4\n", MeshFormat::Obj);
  EXPECT_EQ(q.report.split_polygons, 1u);
  ASSERT_EQ(q.mesh.faces.size(), 2u);
  const Component qc = build(q.mesh);
  int folds = 0;
  for (EdgeId e : qc.live_edges()) folds += qc.edge(e).kind == EdgeKind::Fold;
  EXPECT_EQ(folds, 1);
  EXPECT_TRUE(q.report.has_sheet);  // two triangles always unfold
  // Of the two diagonals, 1-3 gives the better triangles (smallest angles 45.0 and 46.1 deg,
  // against 44.4 deg for 0-2), so the ear at vertex 2 is cut first.
  EXPECT_EQ(q.mesh.faces[0], (std::vector<std::uint32_t>{1, 2, 3}));
  EXPECT_EQ(q.mesh.faces[1], (std::vector<std::uint32_t>{0, 1, 3}));
}

// Three unit squares in a strip along x, the second turned up 90 degrees and the third turned
// back level (a step): developable, a disc, so it becomes a sheet 3 x 1.
const char* kStepObj = R"(v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 1 0 1
v 1 1 1
v 2 0 1
v 2 1 1
f 1 2 3 4
f 2 5 6 3
f 5 7 8 6
)";

TEST(MeshImport, ADevelopableFoldedStripGetsASheet) {
  const MeshImport m = import_text(kStepObj, MeshFormat::Obj);
  ASSERT_TRUE(m.report.has_sheet) << m.report.no_sheet_reason;
  EXPECT_EQ(m.report.sheet_from, "development");
  EXPECT_EQ(m.report.interior_vertices, 0u);
  // The material strip is 3 x 1: its bounding box, whatever its placement on the sheet.
  Eigen::AlignedBox2d box;
  for (const Vector2d& p : m.mesh.material) box.extend(p);
  const Vector2d size = box.sizes();
  EXPECT_NEAR(std::max(size.x(), size.y()), 3.0, 1e-12);
  EXPECT_NEAR(std::min(size.x(), size.y()), 1.0, 1e-12);
  Component c = build(m.mesh);
  EXPECT_TRUE(c.has_sheet());
  // The two folds: +90 (valley: the second square rises to the first's front) and -90.
  std::vector<double> angles;
  for (EdgeId e : c.live_edges()) {
    if (c.edge(e).kind == EdgeKind::Fold) angles.push_back(c.edge(e).fold_angle_rad);
  }
  std::sort(angles.begin(), angles.end());
  ASSERT_EQ(angles.size(), 2u);
  EXPECT_NEAR(angles[0], -kPi / 2, 1e-12);
  EXPECT_NEAR(angles[1], kPi / 2, 1e-12);
  // Paper operations apply: unfold the step flat by folding its two hinges to 0.
  for (EdgeId e : c.live_edges()) {
    if (c.edge(e).kind != EdgeKind::Fold) continue;
    Fold f;
    f.edge = EdgeSelector::by_id(e);
    f.angle_deg = 0.0;
    checked(c, f);
  }
  EXPECT_EQ(angle_defects(c).interior_vertices, 0u);
  for (FaceId f : c.live_faces()) EXPECT_NEAR(std::abs(c.face_normal(f).dot(c.face_normal(c.live_faces()[0]))), 1.0, 1e-12);
}

// A cylinder of radius 1 and height 2, open at both ends: 12 sides, two rows of quads, so the
// middle ring of 12 vertices is interior, each with four 90-degree corners (zero defect).
std::string open_cylinder() {
  std::string s;
  const int n = 12;
  for (int row = 0; row < 3; ++row) {
    for (int k = 0; k < n; ++k) {
      const double a = 2 * kPi * k / n;
      s += "v " + format_double(std::cos(a)) + " " + format_double(std::sin(a)) + " " + std::to_string(row) + "\n";
    }
  }
  for (int row = 0; row < 2; ++row) {
    for (int k = 0; k < n; ++k) {
      const int a = row * n + k + 1, b = row * n + (k + 1) % n + 1;
      s += "f " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(b + n) + " " + std::to_string(a + n) + "\n";
    }
  }
  return s;
}

TEST(MeshImport, AnOpenCylinderIsDevelopableButNeedsACut) {
  const MeshImport m = import_text(open_cylinder(), MeshFormat::Obj);
  EXPECT_EQ(m.report.interior_vertices, 12u);
  EXPECT_EQ(m.report.non_developable_vertices, 0u);
  EXPECT_LT(m.report.max_abs_defect_rad, 1e-14);
  EXPECT_EQ(m.report.boundary_loops, 2u);
  EXPECT_EQ(m.report.euler_characteristic, 0);
  EXPECT_FALSE(m.report.has_sheet);
  EXPECT_NE(m.report.no_sheet_reason.find("not into one piece"), std::string::npos) << m.report.no_sheet_reason;
  EXPECT_NE(m.report.no_sheet_reason.find("needs a cut"), std::string::npos);
  // Cut open along one line of edges: the 3 vertices on the seam are doubled, and the sheet is
  // a 2 x (12 * 2 sin(15 deg)) = 2 x 6.2117 rectangle.
  MeshImportOptions cut;
  cut.cut_to_develop = true;
  const MeshImport o = import_text(open_cylinder(), MeshFormat::Obj, cut);
  ASSERT_TRUE(o.report.has_sheet) << o.report.no_sheet_reason;
  EXPECT_EQ(o.report.cut_vertices, 3u);
  EXPECT_EQ(o.mesh.positions.size(), 39u);
  // The copies along the seam name the file vertices they copy, at the same place.
  ASSERT_EQ(o.vertex_origin.size(), 39u);
  for (std::size_t i = 0; i < 39; ++i) EXPECT_EQ(o.mesh.positions[i], m.mesh.positions[o.vertex_origin[i]]) << i;
  Eigen::AlignedBox2d box;
  for (const Vector2d& p : o.mesh.material) box.extend(p);
  const double perimeter = 12 * 2 * std::sin(kPi / 12);
  EXPECT_NEAR(std::max(box.sizes().x(), box.sizes().y()), perimeter, 1e-12);
  EXPECT_NEAR(std::min(box.sizes().x(), box.sizes().y()), 2.0, 1e-12);
  const Component c = build(o.mesh);
  EXPECT_TRUE(c.has_sheet());
  int boundary = 0;
  for (EdgeId e : c.live_edges()) boundary += !c.edge(e).is_interior();
  EXPECT_EQ(boundary, 12 + 12 + 2 + 2);  // two rims and both sides of the seam
}

TEST(MeshImport, AFlatRingIsNotADiscButStillOneSheet) {
  // A 3 x 3 square with the middle square missing: 8 unit squares around a hole.
  std::string s;
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 4; ++x) s += "v " + std::to_string(x) + " " + std::to_string(y) + " 0\n";
  }
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 3; ++x) {
      if (x == 1 && y == 1) continue;
      const int a = y * 4 + x + 1;
      s += "f " + std::to_string(a) + " " + std::to_string(a + 1) + " " + std::to_string(a + 5) + " " + std::to_string(a + 4) + "\n";
    }
  }
  const MeshImport m = import_text(s, MeshFormat::Obj);
  EXPECT_EQ(m.report.boundary_loops, 2u);
  EXPECT_EQ(m.report.euler_characteristic, 0);
  ASSERT_TRUE(m.report.has_sheet) << m.report.no_sheet_reason;
  for (std::size_t i = 0; i < m.mesh.positions.size(); ++i) {
    EXPECT_LE((m.mesh.material[i] - m.mesh.positions[i].head<2>()).norm(), 1e-14);
  }
}

TEST(MeshImport, PlacementScalesTurnsYUpAndTranslates) {
  MeshImportOptions o;
  o.placement.scale = 0.001;  // millimetres
  o.placement.up_axis = Placement::UpAxis::Y;
  o.placement.translation_m = Vector3d(1, 2, 3);
  const MeshImport m = import_text("v 0 0 0\nv 10 0 0\nv 0 20 0\nf 1 2 3\n", MeshFormat::Obj, o);
  // (x, y, z) mm Y-up -> (x, -z, y) m Z-up, then + (1, 2, 3).
  EXPECT_EQ(m.mesh.positions[0], Vector3d(1, 2, 3));
  EXPECT_EQ(m.mesh.positions[1], Vector3d(1.01, 2, 3));
  EXPECT_EQ(m.mesh.positions[2], Vector3d(1, 2, 3.02));
  ASSERT_TRUE(m.report.has_sheet);
  // The triangle's sheet has its 10 mm and 20 mm legs.
  EXPECT_NEAR((m.mesh.material[1] - m.mesh.material[0]).norm(), 0.01, 1e-15);
  EXPECT_NEAR((m.mesh.material[2] - m.mesh.material[0]).norm(), 0.02, 1e-15);
  // Options are checked.
  for (const double bad : {0.0, -1.0, static_cast<double>(NAN), static_cast<double>(INFINITY)}) {
    MeshImportOptions b;
    b.placement.scale = bad;
    EXPECT_INPUT_ERROR(b.validate(), "scale: must be a positive finite factor");
  }
  MeshImportOptions t;
  t.placement.translation_m.x() = NAN;
  EXPECT_INPUT_ERROR(t.validate(), "translation: must be finite");
  MeshImportOptions d;
  d.developable_tolerance_rad = 1.0;
  EXPECT_INPUT_ERROR(d.validate(), "developable tolerance: must be in [0, 0.1] rad");
}

TEST(MeshImport, TextureCoordinatesThatAreADevelopmentBecomeTheSheet) {
  // The step strip with its own flat layout as vt (a 3 x 1 strip starting at (5, 5)).
  std::string s = kStepObj;
  s = s.substr(0, s.find("f "));
  s += "vt 5 5\nvt 6 5\nvt 6 6\nvt 5 6\nvt 7 5\nvt 7 6\nvt 8 5\nvt 8 6\n"
       "f 1/1 2/2 3/3 4/4\nf 2/2 5/5 6/6 3/3\nf 5/5 7/7 8/8 6/6\n";
  const MeshImport m = import_text(s, MeshFormat::Obj);
  ASSERT_TRUE(m.report.has_sheet);
  EXPECT_EQ(m.report.sheet_from, "texture coordinates");
  EXPECT_EQ(m.mesh.material[6], Vector2d(8, 5));
  // Texture points in [0, 1] (not isometric): ignored, the surface is developed instead.
  std::string t = kStepObj;
  t = t.substr(0, t.find("f "));
  t += "vt 0 0\nvt 0.3 0\nvt 0.3 1\nvt 0 1\nvt 0.6 0\nvt 0.6 1\nvt 1 0\nvt 1 1\n"
       "f 1/1 2/2 3/3 4/4\nf 2/2 5/5 6/6 3/3\nf 5/5 7/7 8/8 6/6\n";
  const MeshImport n = import_text(t, MeshFormat::Obj);
  ASSERT_TRUE(n.report.has_sheet);
  EXPECT_EQ(n.report.sheet_from, "development");
  MeshImportOptions off;
  off.develop = false;
  EXPECT_FALSE(import_text(t, MeshFormat::Obj, off).report.has_sheet);
}

TEST(MeshImport, TheCubeReportNamesTheWorstVertex) {
  const MeshImport m = import_text(kCubeObj, MeshFormat::Obj);
  EXPECT_FALSE(m.report.has_sheet);
  EXPECT_EQ(m.report.non_developable_vertices, 8u);
  EXPECT_NEAR(m.report.max_abs_defect_rad, kPi / 2, 1e-12);
  EXPECT_EQ(m.report.worst_vertex, 0u);  // all equal: the first one
  const std::string text = m.report.to_text();
  EXPECT_NE(text.find("angle defects: 8 interior vertices, 8 not developable; largest |defect| 90 deg (1.5708 rad) at vertex 0 (0, 0, 0)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("sheet: none (not developable: 8 of 8 interior vertices have an angle defect above 1e-06 rad"),
            std::string::npos)
      << text;
}

}  // namespace
}  // namespace papercraft::model::testing
