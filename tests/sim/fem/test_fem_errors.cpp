// Bad input gets clear errors (docs/architecture.md, "Errors"): unsupported parts named with their
// free motions, mechanisms named at the failing DOF, bad materials and degenerate triangles, bad
// ties; expected outcomes (memory bound, lift-off) come back as statuses. Plus ground contact.

#include <gtest/gtest.h>

#include "fem_test_util.hpp"
#include "papercraft/common/errors.hpp"

namespace papercraft::sim::fem {
namespace {

TriangleMesh square(double a, int n = 4, double z = 0.0, double x0 = 0.0) {
  return test::mapped_grid(
      n, n, [&](double u, double v) { return Eigen::Vector3d(x0 + a * u, a * v, z); });
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(FemErrors, UnsupportedPartIsNamedWithItsFreeMotions) {
  ShellModel model;
  model.add_part("roof", 7, square(0.1), test::printer_paper());
  model.set_gravity(Eigen::Vector3d(0, 0, -9.8));
  const std::string e = error_of([&] { solve_linear_static(model); });
  EXPECT_TRUE(
      contains(e, "part 'roof' (component 7) is not supported against 6 rigid-body motions"))
      << e;
  EXPECT_TRUE(contains(e, "translation along (0, 0, 1)")) << e;
}

TEST(FemErrors, OnlyTheFreeGroupIsNamed) {
  ShellModel model;
  const int base = model.add_part("base", 1, square(0.1), test::printer_paper());
  model.add_part("flap", 2, square(0.1, 4, 0.0, 0.5), test::printer_paper());
  model.fix(select_nodes(model, base, [](const Eigen::Vector3d& x) { return x.x() < 1e-12; }),
            kAllDofs);
  model.set_gravity(Eigen::Vector3d(0, 0, -9.8));
  const std::string e = error_of([&] { solve_linear_static(model); });
  EXPECT_TRUE(contains(e, "part 'flap' (component 2)")) << e;
  EXPECT_FALSE(contains(e, "part 'base'")) << e;
  // Tied to the base (a glued seam along their common edge line), the flap is held.
  ShellModel joined;
  const int b = joined.add_part("base", 1, square(0.1), test::printer_paper());
  joined.add_part("flap", 2, square(0.1, 4, 0.0, 0.1), test::printer_paper());
  joined.fix(select_nodes(joined, b, [](const Eigen::Vector3d& x) { return x.x() < 1e-12; }),
             kAllDofs);
  EXPECT_EQ(joined.tie_coincident_nodes(1e-9), 5);
  joined.set_gravity(Eigen::Vector3d(0, 0, -9.8));
  EXPECT_EQ(solve_linear_static(joined).status, AnalysisStatus::Success);
}

TEST(FemErrors, PartialSupportNamesTheRemainingMotions) {
  ShellModel model;
  const int p = model.add_part("sheet", 3, square(0.1), test::printer_paper());
  model.fix(model.node(p, grid_vertex(4, 0, 0)), kTranslations);
  model.fix(model.node(p, grid_vertex(4, 4, 0)),
            kTranslations);  // two points: a hinge line along x
  const std::string e = error_of([&] { solve_linear_static(model); });
  EXPECT_TRUE(
      contains(e, "against 1 rigid-body motion (rotation about (1, 0, 0) through (0.05, 0, 0) m)"))
      << e;
}

// A flap joined to a clamped base only by a hinge tie at one node: the group is held against
// rigid motion as a whole, but the flap can swing; the factorization finds the singularity and
// the message names a DOF of the flap.
TEST(FemErrors, MechanismIsNamedAtTheFailingDof) {
  ShellModel model;
  const int base = model.add_part("base", 1, square(0.1), test::printer_paper());
  const int flap = model.add_part("flap", 2, square(0.1, 4, 0.0, 0.1), test::printer_paper());
  model.fix(select_nodes(model, base, [](const Eigen::Vector3d& x) { return x.x() < 1e-12; }),
            kAllDofs);
  model.tie(model.node(flap, grid_vertex(4, 0, 2)), model.node(base, grid_vertex(4, 4, 2)),
            TieKind::Hinge, "hinge");
  model.set_gravity(Eigen::Vector3d(0, 0, -9.8));
  const std::string e = error_of([&] { solve_linear_static(model); });
  EXPECT_TRUE(contains(e, "singular")) << e;
  EXPECT_TRUE(contains(e, "mechanism")) << e;
  EXPECT_TRUE(contains(e, "part 'flap' (component 2)")) << e;
}

TEST(FemErrors, BadMaterialsAndDegenerateTriangles) {
  ShellModel model;
  ShellMaterial m = test::printer_paper();
  m.young_modulus_pa = -2.3e9;
  EXPECT_TRUE(contains(error_of([&] { model.add_part("p", 1, square(0.1), m); }),
                       "part 'p' (component 1): young_modulus_pa must be positive"));
  m = test::printer_paper();
  m.thickness_m = 0.0;
  EXPECT_TRUE(contains(error_of([&] { model.add_part("p", 1, square(0.1), m); }),
                       "thickness_m must be positive"));
  m = test::printer_paper();
  m.poisson_ratio = 0.5;
  EXPECT_TRUE(contains(error_of([&] { model.add_part("p", 1, square(0.1), m); }),
                       "poisson_ratio must lie in (-1, 0.5)"));
  m = test::printer_paper();
  m.density_kg_m3 = -1;
  EXPECT_TRUE(contains(error_of([&] { model.add_part("p", 1, square(0.1), m); }), "density_kg_m3"));
  TriangleMesh sliver;
  sliver.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 1e-9, 0}, {0, 1, 0}};
  sliver.triangles = {{0, 1, 3}, {0, 1, 2}};
  EXPECT_TRUE(contains(error_of([&] { model.add_part("p", 1, sliver, test::printer_paper()); }),
                       "triangle 1 (vertices 0, 1, 2) is degenerate"));
  sliver.triangles = {{0, 1, 3}, {1, 1, 2}};
  EXPECT_TRUE(contains(error_of([&] { model.add_part("p", 1, sliver, test::printer_paper()); }),
                       "a vertex is repeated"));
  sliver.triangles = {{0, 1, 3}, {1, 2, 9}};
  EXPECT_TRUE(contains(error_of([&] { model.add_part("p", 1, sliver, test::printer_paper()); }),
                       "out of range"));
  sliver.triangles = {{0, 1, 3}};
  EXPECT_TRUE(contains(error_of([&] { model.add_part("p", 1, sliver, test::printer_paper()); }),
                       "vertex 2 belongs to no triangle"));
  EXPECT_EQ(model.part_count(), 0);
}

TEST(FemErrors, BadTiesAndNodes) {
  ShellModel model;
  const int a = model.add_part("a", 1, square(0.1), test::printer_paper());
  const int b = model.add_part("b", 2, square(0.1, 4, 0.0, 0.1), test::printer_paper());
  const int na = model.node(a, grid_vertex(4, 4, 0)), nb = model.node(b, grid_vertex(4, 0, 0));
  EXPECT_TRUE(contains(error_of([&] { model.tie(na, na); }), "tied to itself"));
  EXPECT_TRUE(contains(error_of([&] { model.tie_interpolated(nb, {na}, {0.5}); }),
                       "weights must sum to 1"));
  EXPECT_TRUE(contains(error_of([&] { model.fix(100000, kUx); }), "out of range"));
  EXPECT_TRUE(contains(error_of([&] { model.node(b, 25); }), "vertex 25 out of range"));
  EXPECT_NO_THROW(ShellModel(model).tie_to_part({nb}, a, 1e-9));  // on a's edge: within the gap
  EXPECT_TRUE(
      contains(error_of([&] { model.tie_to_part({model.node(b, grid_vertex(4, 4, 4))}, a, 1e-3); }),
               "more than max_gap_m"));
  model.tie(nb, na, TieKind::Rigid, "seam");
  ShellModel fixed_slave = model;
  fixed_slave.fix(nb, kUz);
  fixed_slave.fix(
      select_nodes(fixed_slave, a, [](const Eigen::Vector3d& x) { return x.x() < 1e-12; }),
      kAllDofs);
  EXPECT_TRUE(contains(error_of([&] { solve_linear_static(fixed_slave); }),
                       "is tied and also has DOF uz fixed"));
  ShellModel twice = model;
  twice.tie(nb, na, TieKind::Rigid, "second");
  twice.fix(select_nodes(twice, a, [](const Eigen::Vector3d& x) { return x.x() < 1e-12; }),
            kAllDofs);
  EXPECT_TRUE(contains(error_of([&] { solve_linear_static(twice); }), "is already tied by"));
  ShellModel cycle;
  const int c1 = cycle.add_part("c1", 1, square(0.1), test::printer_paper());
  const int c2 = cycle.add_part("c2", 2, square(0.1, 4, 0.0, 0.1), test::printer_paper());
  cycle.fix(select_nodes(cycle, c1, [](const Eigen::Vector3d& x) { return x.x() < 1e-12; }),
            kAllDofs);
  cycle.tie(cycle.node(c2, 0), cycle.node(c1, 4), TieKind::Rigid, "one");
  cycle.tie(cycle.node(c1, 4), cycle.node(c2, 0), TieKind::Rigid, "two");
  EXPECT_TRUE(contains(error_of([&] { solve_linear_static(cycle); }), "cycle"));
  ShellModel unused = ShellModel();
  const int u = unused.add_part("u", 1, square(0.1), test::printer_paper());
  unused.fix(select_nodes(unused, u, [](const Eigen::Vector3d& x) { return x.x() < 1e-12; }),
             kAllDofs);
  unused.add_reference_node(Eigen::Vector3d(0, 0, 1), "lonely");
  EXPECT_TRUE(contains(error_of([&] { solve_linear_static(unused); }),
                       "reference node 25 ('lonely') is not supported"));
}

TEST(FemErrors, OptionsAreValidated) {
  ShellModel model;
  LinearStaticOptions o;
  o.solver.max_factor_bytes = 0;
  EXPECT_TRUE(contains(error_of([&] { solve_linear_static(model, o); }),
                       "max_factor_bytes must be positive"));
  BucklingOptions b;
  b.modes = 0;
  EXPECT_TRUE(contains(error_of([&] { solve_linear_buckling(model, b); }), "modes must lie in"));
  NonlinearStaticOptions n;
  n.min_load_step = 0.5;
  EXPECT_TRUE(contains(error_of([&] { solve_nonlinear_static(model, n); }), "min_load_step"));
  EXPECT_TRUE(contains(error_of([&] { solve_linear_static(model); }), "has no elements"));
}

// The memory bound is checked after the symbolic analysis, before any numerical work: an
// outcome, reported with the predicted size.
TEST(FemErrors, MemoryBoundIsAStatus) {
  ShellModel model;
  const int p = model.add_part("plate", 1, square(0.2, 16), test::printer_paper());
  model.fix(select_nodes(model, p, [](const Eigen::Vector3d& x) { return x.x() < 1e-12; }),
            kAllDofs);
  model.set_gravity(Eigen::Vector3d(0, 0, -9.8));
  LinearStaticOptions o;
  o.solver.max_factor_bytes = 1000.0;
  const ShellStaticResult r = solve_linear_static(model, o);
  EXPECT_EQ(r.status, AnalysisStatus::MemoryLimit);
  EXPECT_TRUE(contains(r.reason, "above the bound")) << r.reason;
}

// Ground contact: a sheet lying on the ground under its own weight does not move; pulled up at a
// corner, the corner region lifts off (unilateral contact) and no remaining contact node pulls
// the sheet down; bilateral contact would hold the corner down instead.
TEST(FemErrors, UnilateralGroundContactLetsACornerLiftOff) {
  auto sheet = [](bool unilateral) {
    ShellModel model;
    const int p = model.add_part("sheet", 1, square(0.1, 10), test::printer_paper());
    GroundContact g;
    g.enabled = true;
    g.kind = GroundContactKind::Sticking;
    g.unilateral = unilateral;
    model.set_ground_contact(g);
    model.set_gravity(Eigen::Vector3d(0, 0, -9.80665));
    model.add_nodal_load(model.node(p, grid_vertex(10, 10, 10)), Eigen::Vector3d(0, 0, 2e-3));
    return model;
  };
  const ShellModel uni = sheet(true);
  const ShellStaticResult r = solve_linear_static(uni);
  ASSERT_EQ(r.status, AnalysisStatus::Success) << r.reason;
  EXPECT_GT(r.contact_iterations, 1);
  // Measured: 46 of the 121 nodes stay down (the 2 mN pull is a quarter of the sheet's weight).
  EXPECT_LT(r.contact_nodes.size(), 121u);
  EXPECT_GT(r.contact_nodes.size(), 20u);
  const int corner = uni.node(0, grid_vertex(10, 10, 10));
  EXPECT_GT(r.displacements_m[static_cast<size_t>(corner)].z(), 0.0);
  for (int n = 0; n < uni.node_count(); ++n) {
    EXPECT_GE(r.reaction_forces_n[static_cast<size_t>(n)].z(), -1e-12);
    EXPECT_GE(r.displacements_m[static_cast<size_t>(n)].z(), -1e-12);
  }
  EXPECT_LT((r.total_load_n + r.total_reaction_n).norm(), 1e-9 * r.total_load_n.norm() + 1e-15);
  const ShellStaticResult bilateral = solve_linear_static(sheet(false));
  EXPECT_EQ(bilateral.displacements_m[static_cast<size_t>(corner)].z(), 0.0);
}

// Ground contact by name: to_string's names read back, held_dofs says what each kind fixes, and
// an unknown name (or one not accepted) is an InputError naming it and the accepted names.
TEST(FemErrors, GroundContactKindsByName) {
  for (GroundContactKind kind :
       {GroundContactKind::Glued, GroundContactKind::Sticking, GroundContactKind::Frictionless})
    EXPECT_EQ(parse_ground_contact(to_string(kind)), kind);
  EXPECT_EQ(held_dofs(GroundContactKind::Glued), kAllDofs);
  EXPECT_EQ(held_dofs(GroundContactKind::Sticking), kTranslations);
  EXPECT_EQ(held_dofs(GroundContactKind::Frictionless), kUz);
  EXPECT_EQ(error_of([] { parse_ground_contact("tacky"); }),
            "ground hold 'tacky': must be glued, sticking or frictionless");
  const std::vector<GroundContactKind> glued_or_sticking = {GroundContactKind::Glued,
                                                            GroundContactKind::Sticking};
  EXPECT_EQ(parse_ground_contact("sticking", glued_or_sticking), GroundContactKind::Sticking);
  EXPECT_EQ(error_of([&] { parse_ground_contact("frictionless", glued_or_sticking); }),
            "ground hold 'frictionless': must be glued or sticking");
}

}  // namespace
}  // namespace papercraft::sim::fem
