// Curved and twisted shells: the MacNeal–Harder (1985) obstacle course problems in docs/references.md
// (Scordelis–Lo roof, pinched cylinder with end diaphragms, twisted beam), with flat triangles on
// structured meshes; each within a stated tolerance at a stated mesh, and converging.

#include <gtest/gtest.h>

#include <cmath>

#include "fem_test_util.hpp"

namespace papercraft::sim::fem {
namespace {

using test::mapped_grid;
constexpr double kPi = 3.14159265358979323846;

bool on(double a, double b) { return std::abs(a - b) < 1e-9; }

// Scordelis–Lo roof: R = 25, L = 50, t = 0.25, 40° half-angle, E = 4.32e8, ν = 0, self-weight 90
// per area, rigid end diaphragms (u_y = u_z = 0). Quarter model (x ∈ [0, L/2] from mid-span,
// φ ∈ [0, 40°] from the crown), n × n cells. Vertical displacement at the middle of the free edge;
// reference 0.3024 (MacNeal & Harder).
double scordelis_lo(int n) {
  const double r = 25, len = 50, t = 0.25, phi0 = 40 * kPi / 180;
  ShellMaterial m;
  m.young_modulus_pa = 4.32e8;
  m.poisson_ratio = 0.0;
  m.thickness_m = t;
  m.density_kg_m3 = 90.0 / t;  // weight 90 per area with g = 1
  ShellModel model;
  const int p = model.add_part("roof", -1,
                               mapped_grid(n, n,
                                           [&](double u, double v) {
                                             const double ph = v * phi0;
                                             return Eigen::Vector3d(u * len / 2, r * std::sin(ph),
                                                                    r * std::cos(ph));
                                           }),
                               m);
  model.set_gravity(Eigen::Vector3d(0, 0, -1));
  model.fix(select_nodes(model, p, [](const Eigen::Vector3d& x) { return on(x.x(), 0); }),
            kUx | kRy | kRz);
  model.fix(select_nodes(model, p, [](const Eigen::Vector3d& x) { return on(x.y(), 0); }),
            kUy | kRx | kRz);
  model.fix(select_nodes(model, p, [&](const Eigen::Vector3d& x) { return on(x.x(), len / 2); }),
            kUy | kUz);
  const ShellStaticResult res = solve_linear_static(model);
  return -res.displacements_m[static_cast<size_t>(model.node(p, grid_vertex(n, 0, n)))].z() /
         0.3024;
}

// Pinched cylinder with end diaphragms: R = 300, L = 600, t = 3, E = 3e6, ν = 0.3, two opposite
// unit loads at mid-length. Octant model (P/4 at the loaded point), n × n cells. Radial
// displacement under the load; reference 1.8248e-5.
double pinched_cylinder(int n) {
  const double r = 300, len = 600;
  ShellMaterial m;
  m.young_modulus_pa = 3e6;
  m.poisson_ratio = 0.3;
  m.thickness_m = 3;
  ShellModel model;
  const int p = model.add_part("cylinder", -1,
                               mapped_grid(n, n,
                                           [&](double u, double v) {
                                             const double ph = v * kPi / 2;
                                             return Eigen::Vector3d(u * len / 2, r * std::sin(ph),
                                                                    r * std::cos(ph));
                                           }),
                               m);
  model.fix(select_nodes(model, p, [](const Eigen::Vector3d& x) { return on(x.x(), 0); }),
            kUx | kRy | kRz);
  model.fix(select_nodes(model, p, [](const Eigen::Vector3d& x) { return on(x.y(), 0); }),
            kUy | kRx | kRz);
  model.fix(select_nodes(model, p, [](const Eigen::Vector3d& x) { return on(x.z(), 0); }),
            kUz | kRx | kRy);
  model.fix(select_nodes(model, p, [&](const Eigen::Vector3d& x) { return on(x.x(), len / 2); }),
            kUy | kUz);
  const int loaded = model.node(p, grid_vertex(n, 0, 0));
  model.add_nodal_load(loaded, Eigen::Vector3d(0, 0, -0.25));
  const ShellStaticResult res = solve_linear_static(model);
  return -res.displacements_m[static_cast<size_t>(loaded)].z() / 1.8248e-5;
}

// Twisted beam: length 12, width 1.1, thickness 0.32, twisted 90° from root to tip, E = 29e6,
// ν = 0.22, clamped root, unit tip load spread over the tip nodes. The root's width runs along y,
// the tip's along z: a load along z is in the tip's plane (reference 5.424e-3), one along y out of
// it (1.754e-3). Mean tip displacement in the load direction; nw cells across, 12 nw along.
double twisted_beam(int nw, int direction) {
  const int nl = 12 * nw;
  const double len = 12, w = 1.1;
  ShellMaterial m;
  m.young_modulus_pa = 29e6;
  m.poisson_ratio = 0.22;
  m.thickness_m = 0.32;
  ShellModel model;
  const int p = model.add_part("beam", -1,
                               mapped_grid(nl, nw,
                                           [&](double u, double v) {
                                             const double s = (v - 0.5) * w, a = 0.5 * kPi * u;
                                             return Eigen::Vector3d(u * len, s * std::cos(a),
                                                                    s * std::sin(a));
                                           }),
                               m);
  model.fix(select_nodes(model, p, [](const Eigen::Vector3d& x) { return on(x.x(), 0); }),
            kAllDofs);
  const auto tip = select_nodes(model, p, [&](const Eigen::Vector3d& x) { return on(x.x(), len); });
  const Eigen::Vector3d f = Eigen::Vector3d::Unit(direction) / static_cast<double>(tip.size());
  for (int node : tip) model.add_nodal_load(node, f);
  const ShellStaticResult res = solve_linear_static(model);
  double d = 0;
  for (int node : tip)
    d +=
        res.displacements_m[static_cast<size_t>(node)](direction) / static_cast<double>(tip.size());
  return d / (direction == 2 ? 5.424e-3 : 1.754e-3);
}

// Measured here: 0.9596, 0.9758, 0.9886, 0.9924 at n = 4, 8, 16, 32 (flat facets approach the
// curved roof from below).
TEST(FemShells, ScordelisLoRoof) {
  const double r16 = scordelis_lo(16), r32 = scordelis_lo(32);
  EXPECT_NEAR(r32, 1.0, 0.015);
  EXPECT_GT(r32, r16);
  EXPECT_GT(r16, scordelis_lo(8));
}

// Measured: 0.9046, 0.9932, 1.0036 at n = 8, 16, 32.
TEST(FemShells, PinchedCylinder) {
  EXPECT_NEAR(pinched_cylinder(32), 1.0, 0.01);
  EXPECT_NEAR(pinched_cylinder(16), 1.0, 0.02);
  EXPECT_LT(pinched_cylinder(8), 0.95);  // coarse meshes are stiff: the test can fail
}

// Measured (nw = 2, 4, 8): in-plane 0.9927, 0.9943, 0.9950; out-of-plane 0.9700, 0.9886, 0.9949.
TEST(FemShells, TwistedBeam) {
  EXPECT_NEAR(twisted_beam(8, 2), 1.0, 0.01);
  EXPECT_NEAR(twisted_beam(8, 1), 1.0, 0.01);
  EXPECT_NEAR(twisted_beam(2, 2), 1.0, 0.01);
  EXPECT_LT(std::abs(twisted_beam(4, 1) - 1.0), std::abs(twisted_beam(2, 1) - 1.0));
}

}  // namespace
}  // namespace papercraft::sim::fem
