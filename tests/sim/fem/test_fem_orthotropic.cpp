// The orthotropic plane-stress law of the shell element (docs/fem.md §1, "Orthotropic paper"):
// cantilever strips along MD and CD against the beam formula with E_MD and E_CD, a turned
// material frame, the isotropic special case, the transformed Q̄ against its closed form, and
// membrane and bending patch tests on an irregular mesh with the material axes at 30°.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "fem_test_util.hpp"
#include "papercraft/common/errors.hpp"
#include "shell_element.hpp"

namespace papercraft::sim::fem {
namespace {

using test::mapped_grid;

// Printer paper, orthotropic: the bending modulus 2.3 GPa of PaperCraft3D §5.3 split by the MD/CD
// ratio 2 of docs/references.md (Niskanen, Paper Physics: 2-2.5) keeping √(E_MD E_CD) = 2.3 GPa
// (data/papers/printer-80gsm-orthotropic.json); ν_MD,CD = 0.3 (docs/references.md).
constexpr double kEmd = 2.3e9 * std::numbers::sqrt2;
constexpr double kEcd = 2.3e9 / std::numbers::sqrt2;

ShellMaterial orthotropic_paper() {
  ShellMaterial m = test::printer_paper();
  m.young_modulus_pa = kEmd;
  m.young_modulus_2_pa = kEcd;
  m.poisson_ratio = 0.3;
  return m;
}

constexpr double kLength = 0.08, kWidth = 0.008;

// A strip of length 80 mm and width 8 mm clamped at one end, under its own weight, along the
// global x axis (`along_y`: along y), with the material's MD along `md`. Returns the largest sag.
double strip_sag(const ShellMaterial& m, bool along_y, const Eigen::Vector3d& md) {
  ShellModel model;
  const int p = model.add_part("strip", 1, mapped_grid(40, 4, [&](double s, double w) {
                                 const double a = kLength * s, b = kWidth * (w - 0.5);
                                 return along_y ? Eigen::Vector3d(-b, a, 0) : Eigen::Vector3d(a, b, 0);
                               }),
                               m);
  model.set_part_material_direction(p, md);
  model.fix(select_nodes(model, p,
                         [&](const Eigen::Vector3d& x) {
                           return std::abs(along_y ? x.y() : x.x()) < 1e-12;
                         }),
            kAllDofs);
  model.set_gravity(Eigen::Vector3d(0, 0, -9.80665));
  const ShellStaticResult r = solve_linear_static(model);
  double sag = 0.0;
  for (const Eigen::Vector3d& u : r.displacements_m) sag = std::max(sag, -u.z());
  return sag;
}

// Euler-Bernoulli, Eq. 4 of the paper: d = 3 ρ g L⁴ / (2 E t²).
double beam_sag(const ShellMaterial& m, double e) {
  return 3.0 * m.density_kg_m3 * 9.80665 * std::pow(kLength, 4) /
         (2.0 * e * m.thickness_m * m.thickness_m);
}

TEST(FemOrthotropic, StripAlongMdBendsWithEmd) {
  const ShellMaterial m = orthotropic_paper();
  const double sag = strip_sag(m, false, Eigen::Vector3d::UnitX());
  // A narrow strip is a beam of modulus 1/S11 = E_MD; the clamp holds the anticlastic curvature
  // near the root (a plate effect of order ν12 ν21 = 0.045), so within 1.5 %.
  EXPECT_NEAR(sag / beam_sag(m, kEmd), 1.0, 0.015) << sag;
  // 3 · 800 · 9.80665 · 0.08⁴ / (2 · 3.2527e9 · (1e-4)²) = 14.82 mm.
  EXPECT_NEAR(beam_sag(m, kEmd), 14.82e-3, 0.01e-3);
}

TEST(FemOrthotropic, StripAlongCdBendsWithEcd) {
  const ShellMaterial m = orthotropic_paper();
  const double sag = strip_sag(m, false, Eigen::Vector3d::UnitY());
  EXPECT_NEAR(sag / beam_sag(m, kEcd), 1.0, 0.015) << sag;
  // E_MD / E_CD = 2: the CD strip sags twice as much, to the plate effect.
  const double md_sag = strip_sag(m, false, Eigen::Vector3d::UnitX());
  EXPECT_NEAR(sag / md_sag, 2.0, 0.02);
  std::printf("strip sag: MD %.4f mm (%.4f of Eq. 4 with E_MD), CD %.4f mm (%.4f of Eq. 4 with E_CD)\n", md_sag * 1e3,
              md_sag / beam_sag(m, kEmd), sag * 1e3, sag / beam_sag(m, kEcd));
}

TEST(FemOrthotropic, TurnedStripWithTurnedMaterialIsTheSame) {
  const ShellMaterial m = orthotropic_paper();
  // The strip at 90° with MD and CD swapped: the same problem turned, the same answer to rounding.
  const double along_x_md = strip_sag(m, false, Eigen::Vector3d::UnitX());
  const double along_y_md = strip_sag(m, true, Eigen::Vector3d::UnitY());
  EXPECT_NEAR(along_y_md / along_x_md, 1.0, 1e-9);
  const double along_x_cd = strip_sag(m, false, Eigen::Vector3d::UnitY());
  const double along_y_cd = strip_sag(m, true, -Eigen::Vector3d::UnitX());
  EXPECT_NEAR(along_y_cd / along_x_cd, 1.0, 1e-9);
  // The sign of the direction does not matter (MD is an axis, not an arrow).
  EXPECT_NEAR(strip_sag(m, false, -Eigen::Vector3d::UnitX()) / along_x_md, 1.0, 1e-9);
}

TEST(FemOrthotropic, EqualModuliAreTheIsotropicMaterialAtAnyAngle) {
  ShellMaterial iso = test::printer_paper();
  ShellMaterial ortho = iso;
  ortho.young_modulus_2_pa = iso.young_modulus_pa;  // Huber's G12 is then E / (2 (1 + ν))
  EXPECT_NEAR(ortho.shear_modulus(), iso.young_modulus_pa / 2.6, 1e-6);
  const double a = strip_sag(iso, false, Eigen::Vector3d::Zero());
  const double b = strip_sag(ortho, false, Eigen::Vector3d(1, 2, 0.5));
  EXPECT_NEAR(b / a, 1.0, 1e-10);
}

TEST(FemOrthotropic, TransformedStiffnessMatchesTheClosedForm) {
  const ShellMaterial m = orthotropic_paper();
  const Eigen::Matrix3d q = detail::orthotropic_q(m);
  const double den = 1.0 - 0.3 * 0.3 * kEcd / kEmd;
  EXPECT_NEAR(q(0, 0), kEmd / den, 1e-3);
  EXPECT_NEAR(q(1, 1), kEcd / den, 1e-3);
  EXPECT_NEAR(q(0, 1), 0.3 * kEcd / den, 1e-3);
  // Huber: √(E1 E2) / (2 (1 + √(ν12 ν21))) = 2.3e9 / (2 (1 + 0.3/√2)).
  EXPECT_NEAR(q(2, 2), 2.3e9 / (2.0 * (1.0 + 0.3 / std::numbers::sqrt2)), 1e-3);
  // Jones, Mechanics of Composite Materials, ch. 2: the transformed reduced stiffnesses.
  const double th = 0.4, c = std::cos(th), s = std::sin(th);
  const double q11 = q(0, 0), q22 = q(1, 1), q12 = q(0, 1), q66 = q(2, 2);
  const Eigen::Matrix3d qb = detail::rotate_constitutive(q, th);
  const double scale = q11;
  EXPECT_NEAR(qb(0, 0) / scale,
              (q11 * std::pow(c, 4) + 2 * (q12 + 2 * q66) * s * s * c * c + q22 * std::pow(s, 4)) / scale,
              1e-14);
  EXPECT_NEAR(qb(1, 1) / scale,
              (q11 * std::pow(s, 4) + 2 * (q12 + 2 * q66) * s * s * c * c + q22 * std::pow(c, 4)) / scale,
              1e-14);
  EXPECT_NEAR(qb(0, 1) / scale,
              ((q11 + q22 - 4 * q66) * s * s * c * c + q12 * (std::pow(s, 4) + std::pow(c, 4))) / scale,
              1e-14);
  EXPECT_NEAR(qb(0, 2) / scale,
              ((q11 - q12 - 2 * q66) * s * std::pow(c, 3) + (q12 - q22 + 2 * q66) * std::pow(s, 3) * c) / scale,
              1e-14);
  EXPECT_NEAR(qb(1, 2) / scale,
              ((q11 - q12 - 2 * q66) * std::pow(s, 3) * c + (q12 - q22 + 2 * q66) * s * std::pow(c, 3)) / scale,
              1e-14);
  EXPECT_NEAR(qb(2, 2) / scale,
              ((q11 + q22 - 2 * q12 - 2 * q66) * s * s * c * c + q66 * (std::pow(s, 4) + std::pow(c, 4))) / scale,
              1e-14);
  // A quarter turn swaps the axes.
  const Eigen::Matrix3d quarter = detail::rotate_constitutive(q, std::numbers::pi / 2);
  EXPECT_NEAR(quarter(0, 0), q22, 1e-3);
  EXPECT_NEAR(quarter(1, 1), q11, 1e-3);
  EXPECT_NEAR(std::abs(quarter(0, 2)), 0.0, 1e-3);
}

// Patch tests (Irons): on an irregular mesh of a square, the nodal values of a constant-strain
// (membrane) or constant-curvature (bending) field give every element that strain and stress
// Q̄ ε (global axes, MD at 30° to x), and zero force at every interior node.
struct Patch {
  TriangleMesh mesh;
  std::vector<bool> interior;
};

Patch irregular_patch() {
  Patch p;
  p.mesh = mapped_grid(5, 5, [](double x, double y) {
    const double bump = std::sin(std::numbers::pi * x) * std::sin(std::numbers::pi * y);
    return Eigen::Vector3d(0.05 * (x + 0.12 * bump * std::cos(7 * y)),
                           0.05 * (y + 0.1 * bump * std::sin(5 * x)), 0.0);
  });
  for (const Eigen::Vector3d& v : p.mesh.vertices) {
    const double e = 1e-12;
    p.interior.push_back(v.x() > e && v.y() > e && v.x() < 0.05 - e && v.y() < 0.05 - e);
  }
  return p;
}

// Assembles K u for the nodal field `u` (6 per node, global axes) and returns the largest force
// at an interior node over the largest force anywhere.
double interior_force_share(const Patch& p, const ShellMaterial& m, const Eigen::Vector3d& md,
                            const Eigen::VectorXd& u) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(u.size());
  for (const auto& t : p.mesh.triangles) {
    const detail::TriangleFrame frame =
        detail::triangle_frame(p.mesh.vertices[static_cast<size_t>(t[0])],
                               p.mesh.vertices[static_cast<size_t>(t[1])],
                               p.mesh.vertices[static_cast<size_t>(t[2])]);
    const double angle = detail::material_angle_rad(m, frame.rotation, md, "patch element");
    const detail::Mat18 k = detail::global_stiffness(frame, m, angle);
    detail::Vec18 ue;
    for (int i = 0; i < 3; ++i) ue.segment<6>(6 * i) = u.segment<6>(6 * t[static_cast<size_t>(i)]);
    const detail::Vec18 fe = k * ue;
    for (int i = 0; i < 3; ++i) f.segment<6>(6 * t[static_cast<size_t>(i)]) += fe.segment<6>(6 * i);
  }
  double inner = 0.0, all = 0.0;
  for (size_t n = 0; n < p.interior.size(); ++n) {
    const double force = f.segment<3>(6 * static_cast<int>(n)).norm();
    const double moment = f.segment<3>(6 * static_cast<int>(n) + 3).norm() / 0.01;
    all = std::max({all, force, moment});
    if (p.interior[n]) inner = std::max({inner, force, moment});
  }
  return inner / all;
}

TEST(FemOrthotropic, MembranePatchTest) {
  const ShellMaterial m = orthotropic_paper();
  const Eigen::Vector3d md(std::cos(std::numbers::pi / 6), std::sin(std::numbers::pi / 6), 0.0);
  const Patch p = irregular_patch();
  // u = εxx x + ½ γ y, v = ½ γ x + εyy y plus a rigid rotation ω: θz = ω.
  const double exx = 1e-4, eyy = -3e-5, gxy = 6e-5, omega = 2e-5;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(6 * static_cast<int>(p.mesh.vertices.size()));
  for (size_t n = 0; n < p.mesh.vertices.size(); ++n) {
    const Eigen::Vector3d& x = p.mesh.vertices[n];
    const int d = 6 * static_cast<int>(n);
    u(d) = exx * x.x() + 0.5 * gxy * x.y() - omega * x.y();
    u(d + 1) = 0.5 * gxy * x.x() + eyy * x.y() + omega * x.x();
    u(d + 5) = omega;
  }
  EXPECT_LT(interior_force_share(p, m, md, u), 1e-9);
  // Every element's stress, turned to global axes, is Q̄(30°) ε.
  const Eigen::Vector3d sigma = detail::rotate_constitutive(detail::orthotropic_q(m), std::numbers::pi / 6) *
                                Eigen::Vector3d(exx, eyy, gxy);
  for (const auto& t : p.mesh.triangles) {
    const detail::TriangleFrame frame =
        detail::triangle_frame(p.mesh.vertices[static_cast<size_t>(t[0])],
                               p.mesh.vertices[static_cast<size_t>(t[1])],
                               p.mesh.vertices[static_cast<size_t>(t[2])]);
    const double angle = detail::material_angle_rad(m, frame.rotation, md, "patch element");
    detail::Vec9 mem;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d ul =
          frame.rotation * u.segment<3>(6 * t[static_cast<size_t>(i)]);
      const Eigen::Vector3d rl = frame.rotation * u.segment<3>(6 * t[static_cast<size_t>(i)] + 3);
      mem.segment<3>(3 * i) << ul.x(), ul.y(), rl.z();
    }
    const Eigen::Vector3d local =
        detail::membrane_constitutive(m, angle) * (detail::membrane_strain_centroid(frame.xy) * mem);
    // Local stress to global: σ_g = T(−φ) σ_l with φ the angle of local x from global x.
    const double phi = std::atan2(frame.rotation(0, 1), frame.rotation(0, 0));
    const double c = std::cos(phi), s = std::sin(phi);
    const Eigen::Vector3d global(c * c * local(0) + s * s * local(1) - 2 * c * s * local(2),
                                 s * s * local(0) + c * c * local(1) + 2 * c * s * local(2),
                                 c * s * (local(0) - local(1)) + (c * c - s * s) * local(2));
    EXPECT_NEAR((global - sigma).norm() / sigma.norm(), 0.0, 1e-9);
  }
}

TEST(FemOrthotropic, BendingPatchTest) {
  const ShellMaterial m = orthotropic_paper();
  const Eigen::Vector3d md(std::cos(std::numbers::pi / 6), std::sin(std::numbers::pi / 6), 0.0);
  const Patch p = irregular_patch();
  // w = ½ (κx x² + κy y² + κxy x y) + a rigid tilt; rotation vectors rx = ∂w/∂y, ry = −∂w/∂x.
  const double kx = 0.2, ky = -0.1, kxy = 0.15;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(6 * static_cast<int>(p.mesh.vertices.size()));
  for (size_t n = 0; n < p.mesh.vertices.size(); ++n) {
    const double x = p.mesh.vertices[n].x(), y = p.mesh.vertices[n].y();
    const int d = 6 * static_cast<int>(n);
    u(d + 2) = 0.5 * (kx * x * x + ky * y * y + kxy * x * y) + 1e-3 * x;
    u(d + 3) = ky * y + 0.5 * kxy * x;
    u(d + 4) = -(kx * x + 0.5 * kxy * y + 1e-3);
  }
  EXPECT_LT(interior_force_share(p, m, md, u), 1e-9);
}

TEST(FemOrthotropic, BadMaterialsAreRefusedByName) {
  ShellMaterial m = orthotropic_paper();
  m.poisson_ratio = 1.5;  // ν12 ν21 = 2.25 / 2 > 1
  EXPECT_THROW(m.validate("paper"), InputError);
  m = orthotropic_paper();
  m.young_modulus_2_pa = -1.0;
  EXPECT_THROW(m.validate("paper"), InputError);
  // An orthotropic part without a material direction: the analysis names the element.
  ShellModel model;
  const int p = model.add_part("card", 1, test::mapped_grid(2, 2, [](double x, double y) {
                                 return Eigen::Vector3d(0.01 * x, 0.01 * y, 0);
                               }),
                               orthotropic_paper());
  model.fix(select_nodes(model, p, [](const Eigen::Vector3d& x) { return x.x() < 1e-9; }), kAllDofs);
  model.set_gravity(Eigen::Vector3d(0, 0, -9.80665));
  try {
    solve_linear_static(model);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("element 0 of part 'card'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no material direction"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace papercraft::sim::fem
