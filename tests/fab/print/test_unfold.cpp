// Unfolding (PaperCraft3D §6.3, fab/unfold.hpp): sheets through their material coordinates,
// overlaps divided and taped, oversized pieces divided along edges, meshes without a sheet
// unfolded into overlap-free pieces, and the errors. Every unfolding is folded back (fold_back.hpp)
// and must reproduce its component within 1e-9 relative.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <limits>
#include <numbers>
#include <random>

#include "fold_back.hpp"
#include "papercraft/common/errors.hpp"
#include "papercraft/fab/print/assembly_order.hpp"
#include "papercraft/fab/print/fabrication.hpp"
#include "papercraft/fab/print/guides.hpp"
#include "papercraft/fab/print/layout.hpp"
#include "papercraft/fab/print/unfold.hpp"
#include "papercraft/model/mesh_io.hpp"
#include "papercraft/model/operations.hpp"
#include "papercraft/model/scene_io.hpp"

namespace papercraft::fab::testing {
namespace {

using model::Component;
using model::Crease;
using model::CreateSheet;
using model::EdgeSelector;
using model::Extend;
using model::Fold;
using model::PointSpec;

PrintableArea letter() { return SheetSpec{}.printable(); }

UnfoldOptions options(double scale = 1.0) {
  UnfoldOptions o;
  o.scale = scale;
  o.printable = letter();
  return o;
}

CreateSheet rectangle(double w, double h) {
  CreateSheet s;
  s.width_m = w;
  s.height_m = h;
  return s;
}

void crease(Component& c, double u0, double v0, double u1, double v1) {
  Crease op;
  op.p0 = PointSpec::material(u0, v0);
  op.p1 = PointSpec::material(u1, v1);
  model::apply(c, op);
}

void fold(Component& c, double u, double v, double angle_deg) {
  Fold op;
  op.edge = EdgeSelector::near_material(u, v);
  op.angle_deg = angle_deg;
  model::apply(c, op);
}

// Every check of an unfolding of one component: structure, pairs, fold-back from the piece frames.
void expect_sound(const Unfolding& u, const Component& c, int component_index, double scale) {
  EXPECT_EQ(check_unfolding(u), "");
  EXPECT_EQ(check_pairs(u, component_index, c), "");
  const FoldBack fb = fold_back(u, piece_points(u), component_index, c, scale);
  std::size_t faces = 0;
  for (const Piece& p : u.pieces) faces += p.component == component_index ? p.faces.size() : 0;
  EXPECT_EQ(fb.faces, faces);
  EXPECT_EQ(faces, c.live_face_count());
  EXPECT_LE(fb.relative(), 1e-9) << "folded back within " << fb.max_error_mm << " mm of "
                                 << fb.extent_mm << " mm";
}

TEST(UnfoldSheet, FlatRectangleIsOnePieceAtItsMaterialCoordinates) {
  Component c;
  model::apply(c, rectangle(0.1, 0.05));
  const Unfolding u = unfold_component(c, "card", 0, options(1.0));
  ASSERT_EQ(u.pieces.size(), 1u);
  const Piece& p = u.pieces[0];
  EXPECT_EQ(p.faces.size(), 1u);
  EXPECT_TRUE(p.cut_edges.empty());
  EXPECT_TRUE(p.folds.empty());
  EXPECT_NEAR(p.area_mm2, 5000.0, 1e-9);
  for (const PieceVertex& v : p.vertices) EXPECT_EQ(v.position_mm, 1000.0 * c.material(v.source));
  ASSERT_EQ(p.outline.size(), 1u);
  EXPECT_EQ(p.outline[0].size(), 4u);
  // At half scale: a quarter of the area.
  EXPECT_NEAR(unfold_component(c, "card", 0, options(0.5)).pieces[0].area_mm2, 1250.0, 1e-9);
  expect_sound(u, c, 0, 1.0);
}

TEST(UnfoldSheet, FoldedStripStaysOnePieceWithItsValleysAndMountains) {
  // A 200 x 50 mm strip creased every 50 mm, folded valley, mountain, valley (a zigzag).
  Component c;
  model::apply(c, rectangle(0.2, 0.05));
  for (double u : {0.05, 0.1, 0.15}) crease(c, u, 0.0, u, 0.05);
  fold(c, 0.05, 0.025, 90.0);
  fold(c, 0.1, 0.025, -60.0);
  fold(c, 0.15, 0.025, 120.0);
  c.check_invariants();
  const Unfolding u = unfold_component(c, "zigzag", 0, options(1.0));
  ASSERT_EQ(u.pieces.size(), 1u);
  const Piece& p = u.pieces[0];
  EXPECT_EQ(p.faces.size(), 4u);
  EXPECT_TRUE(p.cut_edges.empty());
  ASSERT_EQ(p.folds.size(), 3u);
  int valleys = 0, mountains = 0;
  for (const FoldEdge& f : p.folds) {
    valleys += f.is_valley();
    mountains += f.is_mountain();
  }
  EXPECT_EQ(valleys, 2);
  EXPECT_EQ(mountains, 1);
  EXPECT_NEAR(p.area_mm2, 10000.0, 1e-9);
  expect_sound(u, c, 0, 1.0);
}

// An L-shaped sheet whose lower arm is extended up over the upper arm (§6.3: "Due to possible
// extending operations, parts of an unfolded model may overlap").
Component overlapping_l() {
  Component c;
  CreateSheet s;
  s.shape = CreateSheet::Shape::Outline;
  s.outline = {{0.0, 0.0}, {0.1, 0.0}, {0.1, 0.04}, {0.04, 0.04}, {0.04, 0.1}, {0.0, 0.1}};
  model::apply(c, s);
  Extend e;
  e.edge = EdgeSelector::near_material(0.07, 0.04);  // the top of the lower arm
  e.p0 = PointSpec::material(0.1, 0.07);
  e.p1 = PointSpec::material(0.02, 0.07);  // reaches over the upper arm (x < 0.04)
  model::apply(c, e);
  c.check_invariants();  // extensions are coplanar: the sheet overlaps itself in place
  return c;
}

TEST(UnfoldSheet, OverlappingExtensionIsDividedAlongAnEdgeAndTapedInternally) {
  const Component c = overlapping_l();
  const Unfolding u = unfold_component(c, "l", 0, options(1.0));
  ASSERT_EQ(u.pieces.size(), 2u);
  EXPECT_EQ(u.stats.cuts_overlap, 1u);
  EXPECT_EQ(u.stats.cuts_size, 0u);
  EXPECT_GE(u.stats.rejected_overlap, 1u);
  // One cut edge on each piece, pointing at each other, with the fold angle to tape it at.
  ASSERT_EQ(u.pieces[0].cut_edges.size(), 1u);
  ASSERT_EQ(u.pieces[1].cut_edges.size(), 1u);
  const CutEdge& a = u.pieces[0].cut_edges[0];
  const CutEdge& b = u.pieces[1].cut_edges[0];
  EXPECT_EQ(a.partner_piece, 1);
  EXPECT_EQ(b.partner_piece, 0);
  EXPECT_EQ(a.source, b.source);
  EXPECT_EQ(a.reason, CutReason::Overlap);
  EXPECT_EQ(a.angle_rad, 0.0);  // taped flat
  // The cut runs between the extension and the arm it overlaps: on the extension's piece.
  EXPECT_EQ(u.pieces[1].faces.size(), 1u);
  // Each part is free of overlaps, and together they were not.
  const std::vector<Eigen::Vector2d> ext = u.pieces[1].face_polygon(0);
  bool overlapped = false;
  for (std::size_t k = 0; k < u.pieces[0].faces.size(); ++k) {
    overlapped = overlapped || papercraft::fab::testing::convex_overlap_for_tests(
                                   u.pieces[0].face_polygon(static_cast<int>(k)), ext);
  }
  EXPECT_TRUE(overlapped);
  expect_sound(u, c, 0, 1.0);
}

TEST(UnfoldSheet, FoldedExtensionThatComesBackOverTheSheetIsCutAndFoldsBack) {
  // A 100 x 40 mm card creased at x = 60 mm; a flap extended up from the right of its top edge, and
  // from the flap's left edge a second one slanting back down over the card. The flaps are folded
  // up by 60 degrees, so in 3D nothing meets, but on the sheet the second flap covers the card.
  Component c;
  model::apply(c, rectangle(0.1, 0.04));
  crease(c, 0.06, 0.0, 0.06, 0.04);  // so that the first flap sits on the top edge's right part
  Extend up;
  up.edge = EdgeSelector::near_material(0.08, 0.04);
  up.p0 = PointSpec::material(0.1, 0.08);
  up.p1 = PointSpec::material(0.06, 0.08);
  model::apply(c, up);
  Extend back;
  back.edge = EdgeSelector::near_material(0.06, 0.06);
  back.p0 = PointSpec::material(0.02, 0.07);
  back.p1 = PointSpec::material(0.02, 0.02);
  model::apply(c, back);
  fold(c, 0.08, 0.04, 60.0);
  c.check_invariants();
  const Unfolding u = unfold_component(c, "flaps", 0, options(1.0));
  ASSERT_EQ(u.pieces.size(), 2u);
  EXPECT_EQ(u.stats.cuts_overlap, 1u);
  ASSERT_EQ(u.pieces[0].cut_edges.size(), 1u);
  const double angle = u.pieces[0].cut_edges[0].angle_rad;
  EXPECT_TRUE(angle == 0.0 || std::abs(std::abs(angle) - std::numbers::pi / 3) < 1e-12) << angle;
  expect_sound(u, c, 0, 1.0);
}

TEST(UnfoldSheet, PieceLargerThanThePrintableAreaIsDividedAlongEdges) {
  // A 1 m strip of ten 100 x 50 mm faces: on letter (259.4 mm long inside 10 mm margins) at most
  // two faces fit in a piece, so five pieces joined by four taped cuts.
  Component c;
  model::apply(c, rectangle(1.0, 0.05));
  for (int i = 1; i < 10; ++i) crease(c, 0.1 * i, 0.0, 0.1 * i, 0.05);
  fold(c, 0.5, 0.025, 30.0);
  const Unfolding u = unfold_component(c, "strip", 0, options(1.0));
  EXPECT_EQ(u.pieces.size(), 5u);
  EXPECT_EQ(u.stats.cuts_size, 4u);
  EXPECT_EQ(u.stats.cuts_overlap, 0u);
  for (const Piece& p : u.pieces) {
    EXPECT_EQ(p.faces.size(), 2u);
    EXPECT_TRUE(papercraft::fab::testing::fits_for_tests(p, letter()));
  }
  expect_sound(u, c, 0, 1.0);
  // On a 1.2 m roll it stays whole.
  SheetSpec roll;
  roll.paper = parse_paper("1200x300mm");
  UnfoldOptions o = options(1.0);
  o.printable = roll.printable();
  EXPECT_EQ(unfold_component(c, "strip", 0, o).pieces.size(), 1u);
}

TEST(UnfoldSheet, FaceLargerThanThePrintableAreaNamesItsSizeAndTheLargestScale) {
  // 500 x 400 mm: on letter's 195.9 x 259.4 mm it fits turned, at 259.4 / 500 or 195.9 / 400:
  // the largest scale is 195.9 / 400 = 0.489750, printed rounded down as 0.4897.
  Component c;
  model::apply(c, rectangle(0.5, 0.4));
  try {
    unfold_component(c, "floor", 0, options(1.0));
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("component 'floor'"), std::string::npos) << m;
    EXPECT_NE(m.find("face f0"), std::string::npos) << m;
    EXPECT_NE(m.find("500.0 x 400.0 mm"), std::string::npos) << m;
    EXPECT_NE(m.find("largest scale at which every face fits is 0.4897"), std::string::npos) << m;
  }
  EXPECT_EQ(unfold_component(c, "floor", 0, options(0.4897)).pieces.size(), 1u);
  EXPECT_THROW(unfold_component(c, "floor", 0, options(0.4898)), InputError);
  // Bad options.
  EXPECT_THROW(unfold_component(c, "floor", 0, options(0.0)), InputError);
  EXPECT_THROW(unfold_component(c, "floor", 0, options(-1.0)), InputError);
}

// --- meshes without a sheet
// ------------------------------------------------------------------------

Component mesh(const std::vector<Eigen::Vector3d>& positions,
               const std::vector<std::vector<std::uint32_t>>& faces) {
  model::ImportMesh m;
  m.positions = positions;
  m.faces = faces;
  Component c;
  model::apply(c, m);
  return c;
}

Component cube(double side) {
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < 8; ++i)
    p.push_back(side * Eigen::Vector3d(i & 1, (i >> 1) & 1, (i >> 2) & 1));
  return mesh(p,
              {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}});
}

TEST(UnfoldMesh, CubeUnfoldsIntoOneNetOfSixSquares) {
  const Component c = cube(0.05);
  ASSERT_FALSE(c.has_sheet());
  const Unfolding u = unfold_component(c, "cube", -1, options(1.0));
  ASSERT_EQ(u.pieces.size(), 1u);
  const Piece& p = u.pieces[0];
  EXPECT_EQ(p.faces.size(), 6u);
  EXPECT_EQ(p.folds.size(), 5u);           // a spanning tree of the six faces
  EXPECT_EQ(p.cut_edges.size(), 2u * 7u);  // the other seven edges, both sides in the one net
  EXPECT_EQ(u.stats.cuts_development, 7u);
  for (const FoldEdge& f : p.folds)
    EXPECT_NEAR(f.angle_rad, -std::numbers::pi / 2, 1e-12);  // convex: mountains
  EXPECT_NEAR(p.area_mm2, 6 * 2500.0, 1e-9);
  expect_sound(u, c, -1, 1.0);
  // Same input, same pieces: the layout JSON byte for byte.
  const Unfolding again = unfold_component(c, "cube", -1, options(1.0));
  const SheetSpec spec;
  EXPECT_EQ(layout_to_json(u, layout_pieces(u, spec), "cube"),
            layout_to_json(again, layout_pieces(again, spec), "cube"));
}

TEST(UnfoldMesh, SaddleFanThatCannotLieFlatIsSplitUntilFreeOfOverlaps) {
  // Eight triangles round a vertex whose angles add up to far more than 360 degrees: a whole
  // fan would overlap itself, so the unfolding must cut it into several pieces.
  std::vector<Eigen::Vector3d> p = {Eigen::Vector3d::Zero()};
  for (int i = 0; i < 8; ++i) {
    const double a = 2 * std::numbers::pi * i / 8;
    p.push_back(Eigen::Vector3d(0.05 * std::cos(a), 0.05 * std::sin(a), (i % 2 ? 0.05 : -0.05)));
  }
  std::vector<std::vector<std::uint32_t>> f;
  for (std::uint32_t i = 0; i < 8; ++i) f.push_back({0, 1 + i, 1 + (i + 1) % 8});
  const Component c = mesh(p, f);
  const Unfolding u = unfold_component(c, "saddle", -1, options(1.0));
  EXPECT_GE(u.pieces.size(), 2u);
  EXPECT_GE(u.stats.cuts_overlap, 1u);
  expect_sound(u, c, -1, 1.0);
}

TEST(UnfoldMesh, FlatTriangulatedRegionsCloseAroundTheirVerticesAgain) {
  // A flat square split into a fan of 8 triangles about its centre: the unfolding has no cut at
  // all (the last edge of the fan closes exactly: its corners are snapped into one).
  std::vector<Eigen::Vector3d> p = {Eigen::Vector3d(0.05, 0.05, 0.0)};
  const double ring[8][2] = {{0, 0},     {0.05, 0},   {0.1, 0}, {0.1, 0.05},
                             {0.1, 0.1}, {0.05, 0.1}, {0, 0.1}, {0, 0.05}};
  for (const auto& r : ring) p.push_back(Eigen::Vector3d(r[0], r[1], 0.0));
  std::vector<std::vector<std::uint32_t>> f;
  for (std::uint32_t i = 0; i < 8; ++i) f.push_back({0, 1 + i, 1 + (i + 1) % 8});
  model::ImportMesh m;
  m.positions = p;
  m.faces = f;  // no material: imported without a sheet on purpose
  Component c;
  model::apply(c, m);
  ASSERT_FALSE(c.has_sheet());
  const Unfolding u = unfold_component(c, "fan", -1, options(1.0));
  ASSERT_EQ(u.pieces.size(), 1u);
  EXPECT_EQ(u.pieces[0].folds.size(), 8u);
  EXPECT_TRUE(u.pieces[0].cut_edges.empty());
  EXPECT_EQ(u.pieces[0].vertices.size(), 9u);
  expect_sound(u, c, -1, 1.0);
}

// --- the example scenes
// ------------------------------------------------------------------------------

// Folds back every component of a scene from the pieces on their sheets, and checks the sheets.
void expect_scene_sound(const model::Scene& scene, const Unfolding& u, const SheetLayout& layout) {
  EXPECT_EQ(check_unfolding(u), "");
  EXPECT_EQ(check_layout(u, layout), "");
  const auto points = sheet_points(u, layout);
  for (std::size_t i = 0; i < scene.components().size(); ++i) {
    const model::Component& c = scene.components()[i].component;
    bool present = false;
    for (const Piece& p : u.pieces) present = present || p.component == static_cast<int>(i);
    if (!present) continue;
    const std::string& name = scene.components()[i].name;
    EXPECT_EQ(check_pairs(u, static_cast<int>(i), c), "") << name;
    const FoldBack fb = fold_back(u, points, static_cast<int>(i), c, u.scale);
    EXPECT_EQ(fb.faces, c.live_face_count()) << name;
    EXPECT_LE(fb.relative(), 1e-9) << name << ": folded back within " << fb.max_error_mm << " mm";
  }
}

// One test for the three scenes (each test is a process here, and starting one costs ~1 s).
void unfold_example_scene(const char* file, const char* ground) {
  SCOPED_TRACE(file);
  const model::Scene scene =
      model::load_scene(std::string(PAPERCRAFT_SOURCE_DIR) + "/data/scenes/" + file);
  // At the scene's own scale (1) its ground sheet is one face larger than a letter sheet.
  try {
    unfold_scene(scene, options(scene.settings.physical_scale));
    FAIL() << file << ": no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("component '" + std::string(ground) + "': face f0"), std::string::npos) << m;
    EXPECT_NE(m.find("largest scale at which every face fits is"), std::string::npos) << m;
  }
  const ScaleLimit limit = largest_fitting_scale(scene, letter());
  EXPECT_EQ(limit.component, ground);
  const double scale = std::floor(limit.scale * 1000.0) / 1000.0;
  const Unfolding u = unfold_scene(scene, options(scale));
  const SheetLayout layout = layout_pieces(u, SheetSpec{});
  expect_scene_sound(scene, u, layout);
  std::size_t faces = 0;
  for (const auto& c : scene.components()) faces += c.component.live_face_count();
  EXPECT_EQ(u.stats.faces, faces);
  EXPECT_GE(u.pieces.size(), scene.components().size());
  std::printf("%s at scale %g: %zu faces, %zu pieces, %d letter sheets, paper use %.3f\n", file,
              scale, faces, u.pieces.size(), layout.sheet_count, layout.paper_use(u));
  // Without the ground, twice as large: pieces larger than the sheet are divided along edges.
  std::vector<std::string> models;
  for (const auto& c : scene.components()) {
    if (c.name != ground) models.push_back(c.name);
  }
  const ScaleLimit model_limit = largest_fitting_scale(scene, letter(), models);
  const double big = std::floor(model_limit.scale * 100.0) / 100.0;
  ASSERT_GT(big, scale);
  const Unfolding v = unfold_scene(scene, options(big), models);
  const SheetLayout vl = layout_pieces(v, SheetSpec{});
  expect_scene_sound(scene, v, vl);
  // The stage set's models are limited by faces that are whole pieces (the backdrop's halves):
  // nothing to divide there. The others have pieces larger than a sheet at this scale.
  if (std::string(file) != "stage_set.json") {
    EXPECT_GT(v.stats.cuts_size, 0u);
  }
  std::printf(
      "%s without '%s' at scale %g: %zu pieces (%zu size cuts), %d sheets, paper use %.3f\n", file,
      ground, big, v.pieces.size(), v.stats.cuts_size, vl.sheet_count, vl.paper_use(v));
  // Deterministic: the same bytes again.
  EXPECT_EQ(layout_to_json(v, vl, file),
            layout_to_json(unfold_scene(scene, options(big), models), vl, file));
}

TEST(ExampleScenes, UnfoldOntoLetterSheetsAndFoldBackExactly) {
  unfold_example_scene("stage_set.json", "floor");
  unfold_example_scene("jungle.json", "ground");
  unfold_example_scene("media_centre.json", "plaza");
}

// --- real meshes from Debian packages (docs/references.md)
// --------------------------------------------------

namespace fs = std::filesystem;
const fs::path kCgalData = "/usr/share/doc/libcgal-dev/data.tar.gz";
const char* const kMeshes[] = {"cube_quad.off",  "icosahedron.off", "octahedron.off", "sphere.off",
                               "cross_quad.off", "torus_quad.off",  "star.off",       "pig.off",
                               "cylinder.off",   "open_cube.off",   "elephant.off"};

// CGAL's sample meshes (libcgal-demo), unpacked once into the build tree beside the model tests'.
fs::path cgal_mesh(const std::string& name) {
  const fs::path dir = fs::path(PAPERCRAFT_BINARY_DIR) / "tests" / "cgal_meshes_unfold";
  if (!fs::exists(dir / "data" / "meshes" / "elephant.off") && fs::exists(kCgalData)) {
    const fs::path tmp = dir.string() + ".tmp-" + std::to_string(::getpid());
    fs::create_directories(tmp);
    std::string command = "tar xzf " + kCgalData.string() + " -C " + tmp.string();
    for (const char* m : kMeshes) command += std::string(" data/meshes/") + m;
    const bool ok = std::system(command.c_str()) == 0;
    std::error_code ec;
    if (ok) fs::rename(tmp, dir, ec);
    fs::remove_all(tmp, ec);
  }
  return dir / "data" / "meshes" / name;
}

struct MeshCase {
  const char* file;
  double scale;  // the file's units to printed metres
  bool sheet;    // imported with a development (material coordinates)
};

void unfold_debian_mesh(const MeshCase& m) {
  SCOPED_TRACE(m.file);
  const fs::path path = cgal_mesh(m.file);
  ASSERT_TRUE(fs::exists(path)) << "could not unpack " << m.file << " from " << kCgalData;
  const model::MeshImport imported = model::import_mesh_file(path, {});
  Component c;
  model::apply(c, imported.mesh);
  EXPECT_EQ(c.has_sheet(), m.sheet) << m.file;
  const Unfolding u = unfold_component(c, m.file, -1, options(m.scale));
  expect_sound(u, c, -1, m.scale);
  const SheetLayout layout = layout_pieces(u, SheetSpec{});
  EXPECT_EQ(check_layout(u, layout), "");
  const FoldBack fb = fold_back(u, sheet_points(u, layout), -1, c, m.scale);
  EXPECT_LE(fb.relative(), 1e-9) << m.file;
  std::printf(
      "%s (%zu faces) at scale %g: %zu pieces (cuts: %zu overlap, %zu size, %zu development), %d "
      "sheets, paper use %.3f\n",
      m.file, u.stats.faces, m.scale, u.pieces.size(), u.stats.cuts_overlap, u.stats.cuts_size,
      u.stats.cuts_development, layout.sheet_count, layout.paper_use(u));
}

TEST(DebianMeshes, UnfoldIntoOverlapFreePiecesThatFoldBack) {
  if (!fs::exists(kCgalData))
    GTEST_SKIP() << "needs the Debian package libcgal-demo (" << kCgalData
                 << "); scripts/install-deps installs it";
  for (const MeshCase& m :
       {MeshCase{"cube_quad.off", 0.04, false}, MeshCase{"icosahedron.off", 0.06, false},
        MeshCase{"octahedron.off", 0.025, false}, MeshCase{"sphere.off", 0.12, false},
        MeshCase{"cross_quad.off", 0.02, false}, MeshCase{"torus_quad.off", 0.06, false},
        MeshCase{"star.off", 0.1, false}, MeshCase{"pig.off", 0.15, false},
        MeshCase{"cylinder.off", 0.05, true}, MeshCase{"open_cube.off", 0.001, false},
        MeshCase{"elephant.off", 0.15, false}}) {
    unfold_debian_mesh(m);
  }
  // CGAL's cube of side 2 at 0.04: 80 mm squares, a 240 x 320 mm cross does not fit a letter
  // sheet, so at least two pieces; at 0.03 (60 mm, a 180 x 240 net) one piece.
  const model::MeshImport imported = model::import_mesh_file(cgal_mesh("cube_quad.off"), {});
  Component c;
  model::apply(c, imported.mesh);
  EXPECT_GE(unfold_component(c, "cube", -1, options(0.04)).pieces.size(), 2u);
  const Unfolding one = unfold_component(c, "cube", -1, options(0.03));
  EXPECT_EQ(one.pieces.size(), 1u);
  EXPECT_EQ(layout_pieces(one, SheetSpec{}).sheet_count, 1);
}

// One CGAL mesh as the only component of a scene (as `papercraft unfold` makes it), and the
// fabrication settings with tabs of the Blender comparison's width.
model::Scene mesh_scene(const std::string& file, const std::string& name) {
  model::Scene scene;
  model::apply(scene.add_component(name).component, model::import_mesh_file(cgal_mesh(file), {}).mesh);
  return scene;
}
FabricationSettings settings_with_tabs_mm(double width_mm) {
  FabricationSettings settings;
  settings.guides.width_mm = width_mm;
  return settings;
}

// The edge weights order the joins: the dearer a concave edge is to cut, the fewer concave edges
// the unfolding cuts (CGAL's pig at 150 mm, 1,782 triangles); the unfolding records its weights.
TEST(DebianMeshes, AHigherConcaveWeightCutsFewerConcaveEdges) {
  if (!fs::exists(kCgalData)) GTEST_SKIP() << "needs the Debian package libcgal-demo (" << kCgalData << ")";
  const model::Scene scene = mesh_scene("pig.off", "pig");
  std::vector<std::size_t> concave_cuts;
  for (const double weight : {0.0, 1.0, 5.0}) {
    UnfoldOptions o = options(0.15);
    o.concave_weight = weight;
    const Unfolding u = unfold_component(scene.components().front().component, "pig", 0, o);
    EXPECT_EQ(u.concave_weight, weight);
    EXPECT_EQ(u.flat_weight, UnfoldOptions{}.flat_weight);
    EXPECT_EQ(check_unfolding(u), "");
    std::size_t concave = 0;
    for (const Piece& p : u.pieces) {
      for (const CutEdge& c : p.cut_edges) concave += c.angle_rad > 0.0;  // valley: concave
    }
    concave_cuts.push_back(concave);
  }
  std::printf("  concave cut sides at concave weight 0, 1, 5: %zu, %zu, %zu\n", concave_cuts[0], concave_cuts[1],
              concave_cuts[2]);
  EXPECT_GT(concave_cuts[0], concave_cuts[1]);
  EXPECT_GT(concave_cuts[1], concave_cuts[2]);
  UnfoldOptions bad = options(0.15);
  bad.concave_weight = -1.0;
  EXPECT_THROW(unfold_component(scene.components().front().component, "pig", 0, bad), InputError);
}

// `papercraft unfold`'s tabs on real meshes: a tape-guide pair (strip + glue tab) on every cut edge,
// the tabs packed with their pieces and kept clear of every other piece, no tab over a face of its
// own piece (tried on both sides, shortened, narrowed down to a depth of 3 mm; where none fits, the edge is
// marked on both faces to be taped from behind - those are counted; the Blender add-on's tabs
// over faces for the same meshes are in bench/blender/README.md).
TEST(DebianMeshes, EveryCutEdgeGetsATabPackedClearOfTheOtherPieces) {
  if (!fs::exists(kCgalData))
    GTEST_SKIP() << "needs the Debian package libcgal-demo (" << kCgalData << ")";
  struct Case {
    const char* file;
    double scale;
    std::size_t taped_behind;  // edges with no room for a tab (measured)
  };
    // With tabs at least 3 mm deep (GuideOptions::min_tab_depth_mm): measured.
  for (const Case& m : {Case{"sphere.off", 0.15, 66}, Case{"pig.off", 0.15, 144}, Case{"elephant.off", 0.15, 2564}}) {
    SCOPED_TRACE(m.file);
    const model::Scene scene = mesh_scene(m.file, m.file);
    const FabricationSettings settings = settings_with_tabs_mm(5.0);
    UnfoldOptions o;
    o.scale = m.scale;
    o.printable = guided_printable_area(settings);
    const Unfolding u = unfold_component(scene.components().front().component, m.file, 0, o);
    const Guides g = add_guides(scene, u, settings.guides);
    ASSERT_EQ(check_guides(u, g), "");
    std::size_t cut_sides = 0;
    for (const Piece& p : u.pieces) cut_sides += p.cut_edges.size();
    EXPECT_EQ(g.stats.cut_edge_pairs * 2, cut_sides);
    const PieceAttachments att = guide_attachments(u, g);
    const SheetLayout l = layout_pieces(u, settings.sheet, att);
    EXPECT_EQ(check_layout(u, l), "");  // tabs inside the printable area, clear of the other pieces
    const GuideOverlapCount n = count_guide_overlaps(u, g);
    EXPECT_EQ(n.outward + g.stats.taped_behind, g.stats.cut_edge_pairs);
    EXPECT_EQ(n.over_guides, 0u);
    EXPECT_EQ(n.over_faces, 0u);
    EXPECT_EQ(g.stats.taped_behind, m.taped_behind);
    EXPECT_EQ(g.stats.overlapping, 0u);
    std::size_t behind = 0;
    for (const Guide& guide : g.guides) {
      if (!guide.behind) continue;
      ++behind;
      EXPECT_EQ(guide.role, GuideRole::Inward);
      EXPECT_EQ(guide.shaded, SheetSide::Back);
      EXPECT_TRUE(g.guides[static_cast<std::size_t>(guide.pair)].behind);
    }
    EXPECT_EQ(behind, 2 * m.taped_behind);
    EXPECT_GT(l.attachment_area_mm2(), 0.0);
    // Every glue tab is at least the minimum depth, measured here from its hinge; the edges that
    // got none are counted by why.
    EXPECT_EQ(g.stats.taped_behind, g.stats.taped_behind_too_small + g.stats.taped_behind_no_room);
    EXPECT_EQ(g.stats.tabs + g.stats.taped_behind, g.stats.cut_edge_pairs);
    EXPECT_EQ(g.stats.tabs_under_min_depth, 0u);
    std::size_t tabs = 0;
    for (const Guide& guide : g.guides) {
      if (guide.kind != GuideKind::Tape || guide.role != GuideRole::Outward) continue;
      ++tabs;
      const Eigen::Vector2d d = (guide.hinge_to - guide.hinge_from).normalized();
      double depth = 0.0;
      for (const Eigen::Vector2d& q : guide.outline_mm) {
        const Eigen::Vector2d r = q - guide.hinge_from;
        depth = std::max(depth, std::abs(d.x() * r.y() - d.y() * r.x()));
      }
      EXPECT_GE(depth, settings.guides.min_tab_depth_mm - 1e-9) << "guide " << guide.number;
      EXPECT_NEAR(depth, guide.depth_mm, 1e-9) << "guide " << guide.number;
    }
    EXPECT_EQ(tabs, g.stats.tabs);
    std::printf("%s at %g: tabs at least %g mm deep: %zu (median %.2f mm, %zu on the partner's side, %zu steep ends); "
                "taped from behind %zu (%zu too small, %zu no room)\n",
                m.file, m.scale, settings.guides.min_tab_depth_mm, g.stats.tabs, g.stats.tab_depth_median_mm,
                g.stats.tabs_on_partner_side, g.stats.tabs_steep_ends, g.stats.taped_behind, g.stats.taped_behind_too_small,
                g.stats.taped_behind_no_room);
    std::printf("%s at %g: %zu pieces, %zu tabs, %zu edges taped from behind, %d sheets, paper use %.3f "
                "(tabs %.0f mm2)\n",
                m.file, m.scale, u.pieces.size(), n.outward, g.stats.taped_behind, l.sheet_count, l.paper_use(u),
                l.attachment_area_mm2());
  }
}

// unfold_and_pack: a cube of 80 mm squares (CGAL's cube_quad at 0.04) unfolds into two nets of 3
// squares that need two letter sheets; limited to 70 % of the sheet, its pieces (one or two
// squares) share one sheet with their tabs: the area's lower bound.
TEST(DebianMeshes, SmallerPiecesAreTriedWhenTheSheetsExceedTheAreasLowerBound) {
  if (!fs::exists(kCgalData)) GTEST_SKIP() << "needs the Debian package libcgal-demo (" << kCgalData << ")";
  const model::Scene scene = mesh_scene("cube_quad.off", "cube");
  const FabricationSettings settings = settings_with_tabs_mm(5.0);
  auto unfold = [&](const PrintableArea& area) {
    UnfoldOptions o;
    o.scale = 0.04;
    o.printable = area;
    return unfold_component(scene.components().front().component, "cube", 0, o);
  };
  const PackedPieces packed = unfold_and_pack(unfold, scene, settings);
  ASSERT_EQ(packed.trials.size(), 2u);
  EXPECT_EQ(packed.trials[0], (std::pair<double, int>{1.0, 2}));
  EXPECT_EQ(packed.trials[1], (std::pair<double, int>{0.7, 1}));
  EXPECT_EQ(packed.piece_limit, 0.7);
  EXPECT_EQ(packed.layout.sheet_count, 1);
  EXPECT_EQ(check_layout(packed.unfolding, packed.layout), "");
  EXPECT_EQ(check_guides(packed.unfolding, packed.guides), "");
  // Six 80 mm squares and their tabs on one 195.9 x 259.4 mm printable area.
  EXPECT_NEAR(packed.layout.paper_use(packed.unfolding),
              (6 * 6400.0 + packed.layout.attachment_area_mm2()) / (195.9 * 259.4), 1e-9);
  EXPECT_GT(packed.layout.paper_use(packed.unfolding), 0.8);
  // Without tabs the same: the whole-area nets need two sheets, the 70 % pieces one.
  const PackedPieces bare = unfold_and_pack(unfold, scene, settings, false);
  EXPECT_TRUE(bare.guides.guides.empty());
  EXPECT_TRUE(bare.layout.attachments_mm.empty());
  ASSERT_EQ(bare.trials.size(), 2u);
  EXPECT_EQ(bare.trials[1], (std::pair<double, int>{0.7, 1}));
  EXPECT_NEAR(bare.layout.paper_use(bare.unfolding), 6 * 6400.0 / (195.9 * 259.4), 1e-9);
}

// Edges with no room for a tab at least 3 mm deep (CGAL's pig at 0.15: 144) are taped from behind:
// the assembly order names each such pair once, in the step that tapes the closed-up edges, and
// says how.
TEST(DebianMeshes, EdgesTapedFromBehindAreNamedOnceInTheAssemblyOrder) {
  if (!fs::exists(kCgalData)) GTEST_SKIP() << "needs the Debian package libcgal-demo (" << kCgalData << ")";
  const model::Scene scene = mesh_scene("pig.off", "pig");
  const FabricationSettings settings = settings_with_tabs_mm(5.0);
  UnfoldOptions o;
  o.scale = 0.15;
  o.printable = guided_printable_area(settings);
  const Unfolding u = unfold_scene(scene, o);
  const Guides g = add_guides(scene, u, settings.guides);
  ASSERT_EQ(g.stats.taped_behind, 144u);  // with tabs at least 3 mm deep
  const SheetLayout l = layout_pieces(u, settings.sheet, guide_attachments(u, g));
  const AssemblyOrder order = assembly_order(scene, u, l, g, {}, {});
  std::map<int, int> steps_of;  // guide number -> steps naming it
  bool explained = false;
  for (const AssemblyStep& step : order.steps) {
    for (int n : step.guides) ++steps_of[n];
    explained = explained || step.text.find("no tab: tape those edges together from behind") != std::string::npos;
  }
  EXPECT_TRUE(explained);
  std::set<int> behind;
  for (const Guide& guide : g.guides) {
    if (guide.behind) behind.insert(guide.number);
  }
  EXPECT_EQ(behind.size(), 144u);
  for (int n : behind) EXPECT_EQ(steps_of[n], 1) << "guide " << n;
  for (int n = 1; n <= g.pair_count(); ++n) EXPECT_EQ(steps_of[n], 1) << "guide " << n;
}

// A flat square frame (8 quads round a square hole) unfolds into one piece with a hole; the
// sheets fill each side of it as its outline with the hole cut out, not face by face.
TEST(UnfoldMesh, APieceWithAHoleIsDrawnAsItsOutlineWithTheHoleCutOut) {
  std::vector<Eigen::Vector3d> p;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) p.push_back(Eigen::Vector3d(0.03 * i, 0.03 * j, 0.0));
  std::vector<std::vector<std::uint32_t>> f;
  for (std::uint32_t j = 0; j < 3; ++j)
    for (std::uint32_t i = 0; i < 3; ++i) {
      if (i == 1 && j == 1) continue;
      const std::uint32_t a = 4 * j + i;
      f.push_back({a, a + 1, a + 5, a + 4});
    }
  model::Scene scene;
  model::SceneComponent& sc = scene.add_component("frame");
  model::ImportMesh m;
  m.positions = p;
  m.faces = f;
  model::apply(sc.component, m);
  const Unfolding u = unfold_scene(scene, options(1.0));
  ASSERT_EQ(u.pieces.size(), 1u);
  const Piece& piece = u.pieces[0];
  ASSERT_EQ(piece.outline.size(), 2u);
  EXPECT_NEAR(piece.area_mm2, 8 * 900.0, 1e-6);
  const SheetLayout l = layout_pieces(u, SheetSpec{});
  const std::vector<SheetDrawing> sheets = draw_sheets(scene, u, l, Guides{}, 4.0);
  ASSERT_EQ(sheets.size(), 1u);
  auto signed_area = [](const std::vector<Eigen::Vector2d>& ring) {
    double a = 0.0;
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const Eigen::Vector2d& x = ring[k];
      const Eigen::Vector2d& y = ring[(k + 1) % ring.size()];
      a += 0.5 * (x.x() * y.y() - x.y() * y.x());
    }
    return a;
  };
  for (const SheetSideDrawing* side : {&sheets[0].front, &sheets[0].back}) {
    ASSERT_EQ(side->polygons.size(), 1u) << "one fill for the 8 faces";
    const SheetPolygon& whole = side->polygons[0];
    ASSERT_EQ(whole.holes.size(), 1u);
    EXPECT_EQ(whole.points.size(), piece.outline[0].size());
    EXPECT_NEAR(signed_area(whole.points), 81 * 100.0, 1e-6);   // the outer square, 90 mm
    EXPECT_NEAR(signed_area(whole.holes[0]), -9 * 100.0, 1e-6);  // the hole, 30 mm, clockwise
    for (std::size_t k = 0; k < whole.points.size(); ++k) {
      const Eigen::Vector2d expected =
          l.placements[0].apply(piece.vertices[static_cast<std::size_t>(piece.outline[0][k])].position_mm);
      EXPECT_LT((whole.points[k] - expected).norm(), 1e-12);
    }
  }
  EXPECT_NO_THROW(validate_sheet(sheets[0]));
}


// --- any turn (the fit check and the message) and the sizes people ask for -------------------

// The largest factor by which a polygon can grow and fit a w x h area, from a sweep of 20,000
// turns in [0, pi): the test's own figure, apart from fab's rotating calipers.
double swept_fit_factor(const std::vector<Eigen::Vector2d>& poly, double w, double h) {
  double best = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const double t = i * std::numbers::pi / 20000.0, c = std::cos(t), s = std::sin(t);
    Eigen::AlignedBox2d box;
    for (const Eigen::Vector2d& p : poly) box.extend(Eigen::Vector2d(c * p.x() - s * p.y(), s * p.x() + c * p.y()));
    best = std::max(best, std::min(w / box.sizes().x(), h / box.sizes().y()));
  }
  return best;
}

TEST(AnyTurn, LargestFittingScaleIsTheBestOfEveryTurn) {
  // Twenty convex polygons (seeded), long and thin to nearly round, each one face of a mesh.
  std::mt19937 rng(22);
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * (rng() / 4294967296.0); };
  for (int trial = 0; trial < 20; ++trial) {
    const double a = uniform(0.2, 0.6), b = uniform(0.01, 0.3), tilt = uniform(0.0, 3.0);
    std::vector<double> angles;
    for (int k = 0; k < 7; ++k) angles.push_back(uniform(0.0, 2 * std::numbers::pi));
    std::sort(angles.begin(), angles.end());
    std::vector<Eigen::Vector3d> points;
    std::vector<Eigen::Vector2d> mm;
    std::vector<std::uint32_t> face;
    for (double t : angles) {
      const Eigen::Vector2d q(a * std::cos(t), b * std::sin(t));
      const Eigen::Vector2d r(std::cos(tilt) * q.x() - std::sin(tilt) * q.y(), std::sin(tilt) * q.x() + std::cos(tilt) * q.y());
      face.push_back(static_cast<std::uint32_t>(points.size()));
      points.push_back(Eigen::Vector3d(r.x(), r.y(), 0.0));
      mm.push_back(1000.0 * r);
    }
    model::Scene scene;
    scene.add_component("polygon").component = mesh(points, {face});
    const ScaleLimit limit = largest_fitting_scale(scene, letter());
    const double swept = swept_fit_factor(mm, letter().width_mm, letter().height_mm);
    // Never below the sweep (but for the 1e-6 mm placement inset), and not above it by more than
    // the sweep's step can miss.
    EXPECT_GE(limit.scale, swept * (1 - 1e-7)) << trial;
    EXPECT_LE(limit.scale, swept * (1 + 2e-3)) << trial;
    // The limit is one at which the face really fits, and 0.1 % more is one at which it does not.
    EXPECT_NO_THROW(unfold_scene(scene, options(limit.scale * (1 - 1e-6)))) << trial;
    EXPECT_THROW(unfold_scene(scene, options(limit.scale * 1.001)), InputError) << trial;
  }
}

TEST(AnyTurn, ALongThinFaceFitsLetterAlongItsDiagonal) {
  // 300 x 31 mm: longer than Letter's 279.4 mm. Inside 5 mm margins (205.9 x 269.4 mm) it fits
  // turned about 54 degrees (the factor is 1.029 by the test's sweep); inside 10 mm margins
  // (195.9 x 259.4 mm) it does not (0.98686), and the message says so.
  Component c;
  model::apply(c, rectangle(0.300, 0.031));
  SheetSpec five;
  five.margin_mm = 5.0;
  UnfoldOptions o = options(1.0);
  o.printable = five.printable();
  const Unfolding u = unfold_component(c, "strip", 0, o);
  ASSERT_EQ(u.pieces.size(), 1u);
  const SheetLayout l = layout_pieces(u, five);
  EXPECT_EQ(l.sheet_count, 1);
  EXPECT_EQ(check_layout(u, l), "");
  const double deg = std::fmod(std::abs(l.placements[0].rotation_rad) * 180.0 / std::numbers::pi, 90.0);
  EXPECT_GT(deg, 30.0) << deg;
  EXPECT_LT(deg, 60.0) << deg;
  std::vector<std::vector<Eigen::Vector2d>> on_sheet;
  for (const Piece& p : u.pieces) on_sheet.push_back(l.placed_vertices(p));
  EXPECT_LE(fold_back(u, on_sheet, 0, c, 1.0).relative(), 1e-9);
  try {
    unfold_component(c, "strip", 0, options(1.0));
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("300.0 x 31.0 mm at scale 1 and does not fit"), std::string::npos) << m;
    EXPECT_NE(m.find("at any turn"), std::string::npos) << m;
    EXPECT_NE(m.find("The largest scale at which every face fits is 0.9868"), std::string::npos) << m;
  }
  const Unfolding fits = unfold_component(c, "strip", 0, options(0.9868));
  EXPECT_EQ(check_layout(fits, layout_pieces(fits, SheetSpec{})), "");
  EXPECT_THROW(unfold_component(c, "strip", 0, options(0.9869)), InputError);
}

TEST(AnyTurn, TheSuggestedScaleIsOneAtWhichEveryFaceOfTheSceneFits) {
  // 'a' (300 x 240 mm) fails first, at up to 0.8162 (195.9 / 240); 'b' (600 x 490 mm) needs
  // 0.3997 (195.9 / 490 = 0.39979).
  model::Scene scene;
  model::apply(scene.add_component("a").component, rectangle(0.30, 0.24));
  model::apply(scene.add_component("b").component, rectangle(0.60, 0.49));
  std::string m;
  try {
    unfold_scene(scene, options(1.0));
  } catch (const InputError& e) {
    m = e.what();
  }
  EXPECT_NE(m.find("component 'a': face f0 is 300.0 x 240.0 mm"), std::string::npos) << m;
  EXPECT_NE(m.find("The largest scale at which every face fits is 0.3997 (limited by face f0 of 'b')"), std::string::npos)
      << m;
  const Unfolding u = unfold_scene(scene, options(0.3997));
  EXPECT_EQ(u.pieces.size(), 2u);
  EXPECT_THROW(unfold_scene(scene, options(0.3999)), InputError);
  // Only 'a': its own limit.
  try {
    unfold_scene(scene, options(1.0), {"a"});
  } catch (const InputError& e) {
    m = e.what();
  }
  EXPECT_NE(m.find("every face fits is 0.8162"), std::string::npos) << m;
  EXPECT_EQ(m.find("limited by"), std::string::npos) << m;
}

// A closed box of w x d x h metres, six quads.
Component box(double w, double d, double h) {
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < 8; ++i) p.push_back(Eigen::Vector3d(w * (i & 1), d * ((i >> 1) & 1), h * ((i >> 2) & 1)));
  return mesh(p, {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}});
}

TEST(Sizes, SizeMmPrintsTheLargestSideAtThatSize) {
  model::Scene scene;
  scene.add_component("box").component = box(0.2, 0.1, 0.05);
  EXPECT_DOUBLE_EQ(largest_dimension_m(scene), 0.2);
  const double s = scale_for_size(scene, 150.0);
  EXPECT_NEAR(s, 0.75, 1e-12);
  const Unfolding u = unfold_scene(scene, options(s));
  const SheetLayout l = layout_pieces(u, SheetSpec{});
  ASSERT_EQ(check_layout(u, l), "");
  // Measured on the sheet: the longest printed edge is the box's 200 mm side, now 150 mm.
  double longest = 0.0;
  for (const Piece& p : u.pieces) {
    const std::vector<Eigen::Vector2d> v = l.placed_vertices(p);
    for (const PieceFace& f : p.faces) {
      for (std::size_t i = 0; i < f.corners.size(); ++i) {
        longest = std::max(longest, (v[static_cast<std::size_t>(f.corners[i])] -
                                     v[static_cast<std::size_t>(f.corners[(i + 1) % f.corners.size()])])
                                        .norm());
      }
    }
  }
  EXPECT_NEAR(longest, 150.0, 0.1);
  std::vector<std::vector<Eigen::Vector2d>> on_sheet;
  for (const Piece& p : u.pieces) on_sheet.push_back(l.placed_vertices(p));
  EXPECT_LE(fold_back(u, on_sheet, 0, scene.components()[0].component, s).relative(), 1e-9);
  for (const double bad : {0.0, -5.0, std::numeric_limits<double>::infinity()}) {
    EXPECT_THROW(scale_for_size(scene, bad), InputError) << bad;
  }
  EXPECT_THROW(largest_dimension_m(model::Scene{}), InputError);
}

TEST(Sizes, FitSheetsFindsALargestScaleThatFitsWhereASlightlyLargerOneDoesNot) {
  model::Scene scene;
  scene.add_component("box").component = box(1.0, 0.6, 0.4);
  FabricationSettings settings;
  auto unfold_at = [&](double scale, const PrintableArea& area) {
    UnfoldOptions o;
    o.scale = scale;
    o.printable = area;
    return unfold_scene(scene, o);
  };
  double previous = 0.0;
  for (const int sheets : {1, 2}) {
    SCOPED_TRACE(sheets);
    SheetFitOptions fo;
    fo.sheets = sheets;
    const SheetFit fit = largest_scale_for_sheets(unfold_at, scene, {}, settings, fo);
    EXPECT_EQ(fit.status, SheetFit::Status::Fits) << fit.reason;
    EXPECT_LE(fit.packed.layout.sheet_count, sheets);
    EXPECT_DOUBLE_EQ(fit.packed.unfolding.scale, fit.scale);
    EXPECT_GT(fit.scale, previous);
    previous = fit.scale;
    // A scale tried just above it (within 1 %) took more sheets, and does so again when packed anew.
    double above = 0.0;
    for (const auto& [scale, n] : fit.tried) {
      if (scale > fit.scale && n > sheets && (above == 0.0 || scale < above)) above = scale;
    }
    ASSERT_GT(above, 0.0);
    EXPECT_LE(above, 1.01 * fit.scale);
    const PackedPieces again = unfold_and_pack([&](const PrintableArea& a) { return unfold_at(above, a); }, scene, settings);
    EXPECT_GT(again.layout.sheet_count, sheets);
    std::printf("--fit-sheets %d: scale %.6g (%zu tried), %.6g takes %d sheets\n", sheets, fit.scale, fit.tried.size(),
                above, again.layout.sheet_count);
  }
  // One face that fits at its largest scale: that scale.
  model::Scene card;
  model::apply(card.add_component("card").component, rectangle(0.5, 0.4));
  SheetFitOptions one;
  const SheetFit fit = largest_scale_for_sheets(
      [&](double scale, const PrintableArea& area) {
        UnfoldOptions o;
        o.scale = scale;
        o.printable = area;
        return unfold_scene(card, o);
      },
      card, {}, settings, one);
  EXPECT_EQ(fit.status, SheetFit::Status::LargestFace);
  EXPECT_EQ(fit.tried.size(), 1u);
  SheetFitOptions none;
  none.sheets = 0;
  EXPECT_THROW(none.validate(), InputError);
}


// Numbers a builder can read (CGAL's pig at 150 mm, where tabs are small): every guide number is at
// least 2 mm high, inside its guide where it fits and else beside it, on the face the guide lies on
// or is hinged to; single-sided, every guide and label is on the front and the backs are empty.
TEST(DebianMeshes, GuideNumbersAreAtLeastTwoMillimetresAndSingleSidedPutsEverythingOnTheFront) {
  if (!fs::exists(kCgalData)) GTEST_SKIP() << "needs the Debian package libcgal-demo (" << kCgalData << ")";
  const model::Scene scene = mesh_scene("pig.off", "pig");
  FabricationSettings settings;
  UnfoldOptions o;
  o.scale = scale_for_size(scene, 150.0);
  o.printable = guided_printable_area(settings);
  const Unfolding u = unfold_scene(scene, o);
  const Guides g = add_guides(scene, u, settings.guides);
  const SheetLayout l = layout_pieces(u, settings.sheet, guide_attachments(u, g));
  std::size_t beside = 0;
  for (const bool single : {false, true}) {
    SCOPED_TRACE(single);
    const std::vector<SheetDrawing> sheets = draw_sheets(scene, u, l, g, settings.label_height_mm, single);
    std::size_t front_texts = 0, back_texts = 0;
    for (const SheetDrawing& d : sheets) {
      for (const SheetText& t : d.front.texts) EXPECT_GE(t.height_mm, 2.0) << t.text;
      for (const SheetText& t : d.back.texts) EXPECT_GE(t.height_mm, 2.0) << t.text;
      front_texts += d.front.texts.size();
      back_texts += d.back.texts.size();
      if (single) {
        EXPECT_TRUE(d.back.empty());
      }
      EXPECT_NO_THROW(validate_sheet(d));
    }
    // One number per guide and one label per piece, on the side each is printed on.
    EXPECT_EQ(front_texts + back_texts, g.guides.size() + u.pieces.size());
    if (single) {
      EXPECT_EQ(back_texts, 0u);
    }
  }
  // Where the numbers go, from the sheets: every number of a guide of at most 4 mm2 (too small for
  // a 2 mm number) lies outside its guide.
  const std::vector<SheetDrawing> sheets = draw_sheets(scene, u, l, g, settings.label_height_mm, false);
  for (const Guide& guide : g.guides) {
    const Placement& pl = l.placements[static_cast<std::size_t>(guide.piece)];
    std::vector<Eigen::Vector2d> poly;
    for (const Eigen::Vector2d& q : guide.outline_mm) poly.push_back(pl.apply(q));
    double area = 0.0;
    for (std::size_t i = 0; i < poly.size(); ++i) area += 0.5 * (poly[i].x() * poly[(i + 1) % poly.size()].y() - poly[(i + 1) % poly.size()].x() * poly[i].y());
    if (area > 4.0) continue;
    const SheetSideDrawing& side = guide.shaded == SheetSide::Front ? sheets[static_cast<std::size_t>(pl.sheet)].front
                                                                    : sheets[static_cast<std::size_t>(pl.sheet)].back;
    bool found = false;
    for (const SheetText& t : side.texts) {
      if (t.text != std::to_string(guide.number)) continue;
      found = true;
      bool inside = true;
      for (std::size_t i = 0; i < poly.size(); ++i) {
        const Eigen::Vector2d e = poly[(i + 1) % poly.size()] - poly[i], r = t.position - poly[i];
        inside = inside && e.x() * r.y() - e.y() * r.x() >= 0.0;
      }
      beside += !inside;
      EXPECT_FALSE(inside) << "guide " << guide.number;
    }
    EXPECT_TRUE(found) << "guide " << guide.number;
  }
  EXPECT_GT(beside, 0u);
  std::printf("pig at 150 mm: %zu guides, %zu numbers of small guides printed beside them\n", g.guides.size(), beside);
}

}  // namespace
}  // namespace papercraft::fab::testing
