// The solid model: thickened sheets, TetGen in a child process (including an input that crashes
// TetGen), 10-node tetrahedra against beam theory, and the shell model against the solid on thick
// card.

#include <gtest/gtest.h>

#include <cmath>

#include "fem_test_util.hpp"
#include "papercraft/common/errors.hpp"
#include "papercraft/sim/constants.hpp"
#include "papercraft/sim/fem/meshing.hpp"
#include "papercraft/sim/fem/solid.hpp"

namespace papercraft::sim::fem {
namespace {

SurfaceMesh rectangle(double lx, double ly, double h) {
  PolygonSurface ps;
  ps.vertices = {{0, 0, 0}, {lx, 0, 0}, {lx, ly, 0}, {0, ly, 0}};
  ps.faces = {{0, 1, 2, 3}};
  MeshingOptions o;
  o.max_edge_length_m = h;
  return mesh_polygons(ps, o);
}

double enclosed_volume(const ClosedSurface& s) {
  double v = 0;
  for (const auto& t : s.triangles)
    v += s.vertices[static_cast<size_t>(t[0])].dot(
             s.vertices[static_cast<size_t>(t[1])].cross(s.vertices[static_cast<size_t>(t[2])])) /
         6;
  return v;
}

double tet_volume(const TetMesh& m) {
  double v = 0;
  for (const auto& t : m.tets) {
    const Eigen::Vector3d a = m.nodes[static_cast<size_t>(t[0])];
    v += (m.nodes[static_cast<size_t>(t[1])] - a)
             .dot((m.nodes[static_cast<size_t>(t[2])] - a)
                      .cross(m.nodes[static_cast<size_t>(t[3])] - a)) /
         6;
  }
  return v;
}

// Thickening keeps the volume: area × t for a flat sheet, and for a 90° fold too (the mitred
// offset adds a t/2 square outside the fold and removes one inside).
TEST(FemSolid, ThickenedSheetsAreClosedWithTheirVolume) {
  const ClosedSurface flat = thicken_sheet(rectangle(0.04, 0.01, 0.004).mesh, 5e-4);
  EXPECT_NEAR(enclosed_volume(flat), 0.04 * 0.01 * 5e-4, 1e-18);
  PolygonSurface fold;
  fold.vertices = {{0, 0, 0.01},    {0.03, 0, 0.01}, {0.03, 0.02, 0.01},
                   {0, 0.02, 0.01}, {0.03, 0.02, 0}, {0, 0.02, 0}};
  fold.faces = {{0, 1, 2, 3}, {3, 2, 4, 5}};
  MeshingOptions o;
  o.max_edge_length_m = 0.004;
  const ClosedSurface folded = thicken_sheet(mesh_polygons(fold, o).mesh, 4e-4);
  EXPECT_NEAR(std::abs(enclosed_volume(folded)), (0.03 * 0.02 + 0.03 * 0.01) * 4e-4, 1e-15);
  const TetMeshingResult r = tetrahedralize(folded);
  ASSERT_EQ(r.status, TetMeshingStatus::Success) << r.reason;
  EXPECT_NEAR(tet_volume(r.mesh), std::abs(enclosed_volume(folded)),
              1e-12 * std::abs(enclosed_volume(folded)) + 1e-18);
}

TEST(FemSolid, TetgenMeshIsQuadraticAndFillsTheSolid) {
  const ClosedSurface s = thicken_sheet(rectangle(0.04, 0.01, 0.002).mesh, 5e-4);
  const TetMeshingResult r = tetrahedralize(s);
  ASSERT_EQ(r.status, TetMeshingStatus::Success) << r.reason;
  EXPECT_NEAR(tet_volume(r.mesh), enclosed_volume(s), 1e-9 * enclosed_volume(s));
  EXPECT_GT(r.mesh.nodes.size(), static_cast<size_t>(r.linear_nodes));
  const int edges[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
  for (const auto& t : r.mesh.tets)
    for (int e = 0; e < 6; ++e)
      ASSERT_LT((r.mesh.nodes[static_cast<size_t>(t[static_cast<size_t>(4 + e)])] -
                 0.5 * (r.mesh.nodes[static_cast<size_t>(t[static_cast<size_t>(edges[e][0])])] +
                        r.mesh.nodes[static_cast<size_t>(t[static_cast<size_t>(edges[e][1])])]))
                    .norm(),
                1e-15);
  EXPECT_NO_THROW(r.mesh.validate("tetgen"));
}

// A box with a box-shaped void inside (the void's shell faces inwards): TetGen leaves the void
// empty, so the tetrahedra fill the outer box less the void, to rounding.
TEST(FemSolid, HollowSolidsKeepTheirVoidsEmpty) {
  ClosedSurface s;
  auto add_box = [&s](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, bool inward) {
    const int base = static_cast<int>(s.vertices.size());
    for (int k = 0; k < 8; ++k)
      s.vertices.emplace_back((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(),
                              (k & 4) ? hi.z() : lo.z());
    const int faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                              {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    for (const auto& f : faces)
      s.triangles.push_back(inward ? std::array<int, 3>{base + f[0], base + f[2], base + f[1]}
                                   : std::array<int, 3>{base + f[0], base + f[1], base + f[2]});
  };
  add_box(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(0.01), false);
  add_box(Eigen::Vector3d::Constant(0.002), Eigen::Vector3d::Constant(0.008), true);
  const TetMeshingResult r = tetrahedralize(s);
  ASSERT_EQ(r.status, TetMeshingStatus::Success) << r.reason;
  EXPECT_NEAR(tet_volume(r.mesh), 1e-6 - 0.216e-6, 1e-12 * 1e-6);
  for (const auto& t : r.mesh.tets) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int k = 0; k < 4; ++k) c += 0.25 * r.mesh.nodes[static_cast<size_t>(t[static_cast<size_t>(k)])];
    ASSERT_FALSE((c.array() > 0.002).all() && (c.array() < 0.008).all()) << "a tetrahedron in the void";
  }
}

TEST(FemSolid, BadSurfacesAreRejectedBeforeTetgen) {
  const ClosedSurface s = thicken_sheet(rectangle(0.04, 0.01, 0.004).mesh, 5e-4);
  ClosedSurface open = s;
  open.triangles.pop_back();
  TetMeshingResult r = tetrahedralize(open);
  EXPECT_EQ(r.status, TetMeshingStatus::RejectedInput);
  EXPECT_NE(r.reason.find("must be closed and manifold"), std::string::npos) << r.reason;
  ClosedSurface inverted = s;
  for (auto& t : inverted.triangles) std::swap(t[1], t[2]);
  r = tetrahedralize(inverted);
  EXPECT_NE(r.reason.find("oriented inwards"), std::string::npos) << r.reason;
  ClosedSurface overlapping = s;
  const int nv = static_cast<int>(s.vertices.size());
  for (const Eigen::Vector3d& v : s.vertices)
    overlapping.vertices.push_back(v + Eigen::Vector3d(0.01, 0.003, 2e-4));
  for (const auto& t : s.triangles)
    overlapping.triangles.push_back({t[0] + nv, t[1] + nv, t[2] + nv});
  r = tetrahedralize(overlapping);
  EXPECT_EQ(r.status, TetMeshingStatus::RejectedInput);
  EXPECT_NE(r.reason.find("intersect"), std::string::npos) << r.reason;
  EXPECT_THROW(thicken_sheet(rectangle(0.04, 0.01, 0.004).mesh, -1.0), InputError);
}

// Two slabs 0.2 nm apart pass the validation (no intersection, no coincident vertices) but make
// Debian's TetGen 1.5.0 (libtet1.5 1.5.0-5) crash with a segmentation fault; in the child process
// that is a result, and this process carries on (and meshes the next input).
TEST(FemSolid, TetgenCrashDoesNotKillTheProgram) {
  const ClosedSurface s = thicken_sheet(rectangle(0.04, 0.01, 0.004).mesh, 5e-4);
  ClosedSurface near = s;
  const int nv = static_cast<int>(s.vertices.size());
  for (const Eigen::Vector3d& v : s.vertices)
    near.vertices.push_back(v + Eigen::Vector3d(0.0013, 0.0007, 5e-4 + 2e-10));
  for (const auto& t : s.triangles) near.triangles.push_back({t[0] + nv, t[1] + nv, t[2] + nv});
  const TetMeshingResult crashed = tetrahedralize(near);
  EXPECT_EQ(crashed.status, TetMeshingStatus::TetgenFailed);
  EXPECT_NE(crashed.reason.find("signal"), std::string::npos) << crashed.reason;
  EXPECT_EQ(tetrahedralize(s).status, TetMeshingStatus::Success);
}

// A 30 × 5 × 1 mm card cantilever (E = 3 GPa, ν = 0) under a tip load: Timoshenko beam theory,
// δ = P L³ / (3 E I) + P L / (κ G A) with κ = 5/6, within 0.5 %.
TEST(FemSolid, CantileverMatchesBeamTheory) {
  const double len = 0.03, w = 0.005, t = 0.001, e = 3e9, load = 0.01;
  const TetMeshingResult r = tetrahedralize(thicken_sheet(rectangle(len, w, 0.001).mesh, t));
  ASSERT_EQ(r.status, TetMeshingStatus::Success) << r.reason;
  SolidMaterial m;
  m.young_modulus_pa = e;
  m.poisson_ratio = 0.0;
  SolidModel model(r.mesh, m);
  std::vector<int> tip;
  for (int i = 0; i < model.node_count(); ++i) {
    if (r.mesh.nodes[static_cast<size_t>(i)].x() < 1e-12) model.fix(i, kTranslations);
    if (r.mesh.nodes[static_cast<size_t>(i)].x() > len - 1e-12) tip.push_back(i);
  }
  for (int i : tip)
    model.add_nodal_load(i, Eigen::Vector3d(0, 0, -load / static_cast<double>(tip.size())));
  const SolidStaticResult res = solve_solid_static(model);
  double dz = 0;
  for (int i : tip)
    dz += res.displacements_m[static_cast<size_t>(i)].z() / static_cast<double>(tip.size());
  const double inertia = w * t * t * t / 12, shear = (5.0 / 6.0) * (e / 2) * w * t;
  const double beam = load * len * len * len / (3 * e * inertia) + load * len / shear;
  EXPECT_NEAR(-dz / beam, 1.0, 0.005);  // measured 0.99987 (2,214 tetrahedra)
  EXPECT_LT((res.total_load_n + res.total_reaction_n).norm(), 1e-9 * load);
}

// Shells against solids on thick card (40 × 10 mm, 0.5 mm, E = 3 GPa, ν = 0.3, 700 kg/m³) under
// self-weight, clamped: the shell's tip sag within 1 % of the solid's (measured 0.28 % at 2 mm).
TEST(FemSolid, ShellMatchesSolidOnThickCard) {
  const double t = 5e-4;
  const SurfaceMesh sheet = rectangle(0.04, 0.01, 0.002);
  const TetMeshingResult r = tetrahedralize(thicken_sheet(sheet.mesh, t));
  ASSERT_EQ(r.status, TetMeshingStatus::Success) << r.reason;
  SolidMaterial sm;
  sm.young_modulus_pa = 3e9;
  sm.poisson_ratio = 0.3;
  sm.density_kg_m3 = 700;
  SolidModel solid(r.mesh, sm);
  std::vector<int> tip;
  for (int i = 0; i < solid.node_count(); ++i) {
    if (r.mesh.nodes[static_cast<size_t>(i)].x() < 1e-12) solid.fix(i, kTranslations);
    if (r.mesh.nodes[static_cast<size_t>(i)].x() > 0.04 - 1e-12) tip.push_back(i);
  }
  solid.set_gravity(Eigen::Vector3d(0, 0, -standard_gravity_m_s2));
  const SolidStaticResult sr = solve_solid_static(solid);
  double solid_tip = 0;
  for (int i : tip)
    solid_tip += sr.displacements_m[static_cast<size_t>(i)].z() / static_cast<double>(tip.size());
  ShellMaterial shm;
  shm.young_modulus_pa = 3e9;
  shm.poisson_ratio = 0.3;
  shm.thickness_m = t;
  shm.density_kg_m3 = 700;
  ShellModel shell;
  const int p = shell.add_part("card", 1, sheet.mesh, shm);
  for (int n : sheet.edge_nodes(3, 0)) shell.fix(shell.node(p, n), kAllDofs);
  shell.set_gravity(Eigen::Vector3d(0, 0, -standard_gravity_m_s2));
  const ShellStaticResult shr = solve_linear_static(shell);
  double shell_tip = 0;
  const std::vector<int> edge = sheet.edge_nodes(1, 2);
  for (int n : edge)
    shell_tip += shr.displacements_m[static_cast<size_t>(shell.node(p, n))].z() /
                 static_cast<double>(edge.size());
  EXPECT_NEAR(shell_tip / solid_tip, 1.0, 0.01);
  EXPECT_NEAR(sr.total_load_n.z(), -0.04 * 0.01 * t * 700 * standard_gravity_m_s2, 1e-12);
}

TEST(FemSolid, SolidErrors) {
  const TetMeshingResult r = tetrahedralize(thicken_sheet(rectangle(0.02, 0.01, 0.004).mesh, 1e-3));
  ASSERT_EQ(r.status, TetMeshingStatus::Success);
  SolidMaterial m;
  m.young_modulus_pa = 3e9;
  SolidModel free_body(r.mesh, m);
  free_body.add_nodal_load(0, Eigen::Vector3d(0, 0, -1));
  try {
    solve_solid_static(free_body);
    FAIL() << "unsupported solid solved";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not supported against 6 rigid-body motion"),
              std::string::npos)
        << e.what();
  }
  SolidMaterial bad = m;
  bad.poisson_ratio = 0.5;
  EXPECT_THROW(SolidModel(r.mesh, bad), InputError);
  TetMesh flipped = r.mesh;
  std::swap(flipped.tets[0][1], flipped.tets[0][2]);
  EXPECT_THROW(SolidModel(flipped, m), InputError);
  EXPECT_THROW(free_body.fix(0, kRx), InputError);
}

}  // namespace
}  // namespace papercraft::sim::fem
