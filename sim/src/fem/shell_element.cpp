#include "shell_element.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "papercraft/common/errors.hpp"

namespace papercraft::sim::fem::detail {
namespace {

// Area-coordinate derivatives: ∂L_i/∂x = b_i / (2A), ∂L_i/∂y = c_i / (2A) with
// b_i = y_{i+1} − y_{i+2}, c_i = x_{i+2} − x_{i+1} (indices cyclic).
struct AreaDerivatives {
  std::array<double, 3> dx{}, dy{};
  double area = 0.0;
};

AreaDerivatives area_derivatives(const LocalXY& p) {
  AreaDerivatives d;
  const double two_a =
      (p[1].x() - p[0].x()) * (p[2].y() - p[0].y()) - (p[2].x() - p[0].x()) * (p[1].y() - p[0].y());
  d.area = 0.5 * two_a;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    d.dx[static_cast<size_t>(i)] = (p[j].y() - p[k].y()) / two_a;
    d.dy[static_cast<size_t>(i)] = (p[k].x() - p[j].x()) / two_a;
  }
  return d;
}

// Derivatives of the six quadratic (T6) shape functions at area coordinates l: corners
// N_i = L_i (2 L_i − 1), mid-side k (edge k → k+1) N_{3+k} = 4 L_k L_{k+1}.
void t6_derivatives(const AreaDerivatives& a, const std::array<double, 3>& l,
                    std::array<double, 6>& nx, std::array<double, 6>& ny) {
  for (size_t i = 0; i < 3; ++i) {
    nx[i] = (4.0 * l[i] - 1.0) * a.dx[i];
    ny[i] = (4.0 * l[i] - 1.0) * a.dy[i];
  }
  for (size_t k = 0; k < 3; ++k) {
    const size_t j = (k + 1) % 3;
    nx[3 + k] = 4.0 * (l[k] * a.dx[j] + l[j] * a.dx[k]);
    ny[3 + k] = 4.0 * (l[k] * a.dy[j] + l[j] * a.dy[k]);
  }
}

// Degree-2 rule on the triangle: interior points (2/3, 1/6, 1/6) and permutations, weight A/3.
const std::array<std::array<double, 3>, 3> kGauss3 = {{{2.0 / 3.0, 1.0 / 6.0, 1.0 / 6.0},
                                                       {1.0 / 6.0, 2.0 / 3.0, 1.0 / 6.0},
                                                       {1.0 / 6.0, 1.0 / 6.0, 2.0 / 3.0}}};

// Allman: the 12 LST parameters (u, v at corners 0..2, then at mid-sides 0..2) from the 9 DOFs
// (u, v, θz per corner). Along edge i → j the normal displacement is quadratic with mid-side
// value (ℓ/8)(θ_i − θ_j) along the left normal z × s (Allman 1984, the normal-outward form
// (ℓ/8)(θ_j − θ_i) n): u_m = ½(u_i + u_j) + ⅛(θ_i − θ_j)(y_i − y_j),
//                     v_m = ½(v_i + v_j) + ⅛(θ_i − θ_j)(x_j − x_i).
Eigen::Matrix<double, 12, 9> allman_transformation(const LocalXY& p) {
  Eigen::Matrix<double, 12, 9> t = Eigen::Matrix<double, 12, 9>::Zero();
  for (int i = 0; i < 3; ++i) {
    t(2 * i, 3 * i) = 1.0;
    t(2 * i + 1, 3 * i + 1) = 1.0;
  }
  for (int k = 0; k < 3; ++k) {
    const int i = k, j = (k + 1) % 3;
    const int ru = 6 + 2 * k, rv = 7 + 2 * k;
    t(ru, 3 * i) = 0.5;
    t(ru, 3 * j) = 0.5;
    t(rv, 3 * i + 1) = 0.5;
    t(rv, 3 * j + 1) = 0.5;
    const double dy = p[i].y() - p[j].y();
    const double dx = p[j].x() - p[i].x();
    t(ru, 3 * i + 2) = dy / 8.0;
    t(ru, 3 * j + 2) = -dy / 8.0;
    t(rv, 3 * i + 2) = dx / 8.0;
    t(rv, 3 * j + 2) = -dx / 8.0;
  }
  return t;
}

// LST strain matrix (3 × 12) at area coordinates l, on the 12 parameters.
Eigen::Matrix<double, 3, 12> lst_strain(const AreaDerivatives& a, const std::array<double, 3>& l) {
  std::array<double, 6> nx{}, ny{};
  t6_derivatives(a, l, nx, ny);
  Eigen::Matrix<double, 3, 12> b = Eigen::Matrix<double, 3, 12>::Zero();
  for (size_t n = 0; n < 6; ++n) {
    const int c = static_cast<int>(2 * n);
    b(0, c) = nx[n];
    b(1, c + 1) = ny[n];
    b(2, c) = ny[n];
    b(2, c + 1) = nx[n];
  }
  return b;
}

// Rotation of the displacement field ω = ½(∂v/∂x − ∂u/∂y) (1 × 12) at area coordinates l.
Eigen::Matrix<double, 1, 12> lst_rotation(const AreaDerivatives& a,
                                          const std::array<double, 3>& l) {
  std::array<double, 6> nx{}, ny{};
  t6_derivatives(a, l, nx, ny);
  Eigen::Matrix<double, 1, 12> r = Eigen::Matrix<double, 1, 12>::Zero();
  for (size_t n = 0; n < 6; ++n) {
    r(0, static_cast<int>(2 * n)) = -0.5 * ny[n];
    r(0, static_cast<int>(2 * n + 1)) = 0.5 * nx[n];
  }
  return r;
}

// DKT: the 12 parameters of the quadratic rotation field β = (βx, βy) (corners 0..2, then
// mid-sides 0..2) from the 9 DOFs (w, θx, θy per corner). Kirchhoff: β = −∇w, and with rotation
// vectors βx = θy, βy = −θx. Along edge i → j (unit tangent s, normal n = (s_y, −s_x), length ℓ),
// w is the cubic Hermite interpolant of the corner values and slopes ∂w/∂s = −β_s, so at the
// mid-side β_s = −1.5 (w_j − w_i)/ℓ − ¼(β_s,i + β_s,j); β_n varies linearly,
// β_n = ½(β_n,i + β_n,j).
Eigen::Matrix<double, 12, 9> dkt_transformation(const LocalXY& p) {
  Eigen::Matrix<double, 12, 9> t = Eigen::Matrix<double, 12, 9>::Zero();
  Eigen::Matrix2d rot_to_beta;  // β = P (θx, θy)
  rot_to_beta << 0.0, 1.0, -1.0, 0.0;
  for (int i = 0; i < 3; ++i) t.block<2, 2>(2 * i, 3 * i + 1) = rot_to_beta;
  for (int k = 0; k < 3; ++k) {
    const int i = k, j = (k + 1) % 3;
    const Eigen::Vector2d e = p[j] - p[i];
    const double len = e.norm();
    const Eigen::Vector2d s = e / len;
    const Eigen::Vector2d n(s.y(), -s.x());
    const Eigen::Matrix2d m = -0.25 * s * s.transpose() + 0.5 * n * n.transpose();
    const int r = 6 + 2 * k;
    t.block<2, 1>(r, 3 * i) = 1.5 / len * s;
    t.block<2, 1>(r, 3 * j) = -1.5 / len * s;
    t.block<2, 2>(r, 3 * i + 1) = m * rot_to_beta;
    t.block<2, 2>(r, 3 * j + 1) = m * rot_to_beta;
  }
  return t;
}

Eigen::Matrix<double, 3, 12> beta_curvature(const AreaDerivatives& a,
                                            const std::array<double, 3>& l) {
  // κ = (∂βx/∂x, ∂βy/∂y, ∂βx/∂y + ∂βy/∂x): the same pattern as the LST strains.
  return lst_strain(a, l);
}

}  // namespace

Eigen::Matrix3d orthotropic_q(const ShellMaterial& m) {
  // Plane stress in the material axes (1 = MD, 2 = CD), engineering shear strain:
  // Q11 = E1/(1 − ν12ν21), Q22 = E2/(1 − ν12ν21), Q12 = ν12 E2/(1 − ν12ν21), Q66 = G12
  // (Jones, Mechanics of Composite Materials, 2nd ed., ch. 2).
  const double e1 = m.young_modulus_pa, e2 = m.young_modulus_2();
  const double nu12 = m.poisson_ratio, nu21 = m.poisson_ratio_21();
  const double den = 1.0 - nu12 * nu21;
  Eigen::Matrix3d q;
  q << e1 / den, nu12 * e2 / den, 0.0, nu12 * e2 / den, e2 / den, 0.0, 0.0, 0.0, m.shear_modulus();
  return q;
}

Eigen::Matrix3d rotate_constitutive(const Eigen::Matrix3d& q, double material_angle_rad) {
  // Axis 1 at angle θ from the local x axis: the material strains are ε_m = R ε_local with
  // ε11 = c²εxx + s²εyy + cs γxy, ε22 = s²εxx + c²εyy − cs γxy,
  // γ12 = −2cs εxx + 2cs εyy + (c² − s²) γxy, and the energy εᵀQε is the same in both frames, so
  // Q̄ = Rᵀ Q R (the transformed reduced stiffness of Jones, ch. 2).
  const double c = std::cos(material_angle_rad), s = std::sin(material_angle_rad);
  Eigen::Matrix3d r;
  r << c * c, s * s, c * s, s * s, c * c, -c * s, -2.0 * c * s, 2.0 * c * s, c * c - s * s;
  return r.transpose() * q * r;
}

Eigen::Matrix3d membrane_constitutive(const ShellMaterial& m, double material_angle_rad) {
  if (m.orthotropic()) return rotate_constitutive(orthotropic_q(m), material_angle_rad);
  const double nu = m.poisson_ratio;
  const double c = m.young_modulus_pa / (1.0 - nu * nu);
  Eigen::Matrix3d d;
  d << c, c * nu, 0.0, c * nu, c, 0.0, 0.0, 0.0, c * (1.0 - nu) / 2.0;
  return d;
}

Eigen::Matrix3d bending_constitutive(const ShellMaterial& m, double material_angle_rad) {
  const double t = m.thickness_m;
  return membrane_constitutive(m, material_angle_rad) * (t * t * t / 12.0);
}

double material_angle_rad(const ShellMaterial& m, const Eigen::Matrix3d& rotation,
                          const Eigen::Vector3d& direction, const std::string& where) {
  if (!m.orthotropic()) return 0.0;
  const Eigen::Vector3d local = rotation * direction;
  const double in_plane = std::hypot(local.x(), local.y());
  if (!(in_plane > 1e-6 * direction.norm()) || !(in_plane > 0.0))
    throw InputError(where, direction.isZero()
                                ? "is orthotropic but has no material direction"
                                : "has a material direction normal to its plane");
  return std::atan2(local.y(), local.x());
}

Mat9 membrane_stiffness(const LocalXY& xy, const ShellMaterial& m, double material_angle_rad,
                        double drilling_factor) {
  const AreaDerivatives a = area_derivatives(xy);
  const Eigen::Matrix<double, 12, 9> t = allman_transformation(xy);
  const Eigen::Matrix3d d = membrane_constitutive(m, material_angle_rad) * m.thickness_m;
  Eigen::Matrix<double, 12, 12> k12 = Eigen::Matrix<double, 12, 12>::Zero();
  for (const auto& l : kGauss3) {
    const Eigen::Matrix<double, 3, 12> b = lst_strain(a, l);
    const Eigen::Matrix<double, 3, 12> db = d * b;
    k12.noalias() += (a.area / 3.0) * b.transpose().lazyProduct(db);
  }
  const Eigen::Matrix<double, 12, 9> k12t = k12.lazyProduct(t);
  Mat9 k = t.transpose().lazyProduct(k12t);
  // Drilling penalty γ t A (θ̄ − ω_c)², θ̄ the mean nodal drilling rotation and ω_c the rotation of
  // the displacement field at the centroid (after Hughes & Brezzi 1989), γ = factor · G.
  const std::array<double, 3> centroid = {1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0};
  Eigen::Matrix<double, 1, 9> g = -lst_rotation(a, centroid) * t;
  for (int i = 0; i < 3; ++i) g(0, 3 * i + 2) += 1.0 / 3.0;
  const double shear_modulus = m.shear_modulus();
  k.noalias() += drilling_factor * shear_modulus * m.thickness_m * a.area * g.transpose() * g;
  return k;
}

Mat3x9 membrane_strain_centroid(const LocalXY& xy) {
  const AreaDerivatives a = area_derivatives(xy);
  const std::array<double, 3> centroid = {1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0};
  return lst_strain(a, centroid) * allman_transformation(xy);
}

Mat9 bending_stiffness(const LocalXY& xy, const ShellMaterial& m, double material_angle_rad) {
  const AreaDerivatives a = area_derivatives(xy);
  const Eigen::Matrix<double, 12, 9> t = dkt_transformation(xy);
  const Eigen::Matrix3d d = bending_constitutive(m, material_angle_rad);
  Mat9 k = Mat9::Zero();
  for (const auto& l : kGauss3) {
    const Mat3x9 b = beta_curvature(a, l).lazyProduct(t);
    const Mat3x9 db = d * b;
    k.noalias() += (a.area / 3.0) * b.transpose().lazyProduct(db);
  }
  return k;
}

Mat3x9 bending_curvature(const LocalXY& xy, double l0, double l1, double l2) {
  const AreaDerivatives a = area_derivatives(xy);
  return beta_curvature(a, {l0, l1, l2}) * dkt_transformation(xy);
}

Mat18 local_stiffness(const LocalXY& xy, const ShellMaterial& m, double material_angle_rad) {
  const Mat9 km = membrane_stiffness(xy, m, material_angle_rad);
  const Mat9 kb = bending_stiffness(xy, m, material_angle_rad);
  static const std::array<int, 3> kMembraneDofs = {0, 1, 5};  // u, v, θz
  static const std::array<int, 3> kBendingDofs = {2, 3, 4};   // w, θx, θy
  Mat18 k = Mat18::Zero();
  for (int i = 0; i < 3; ++i)
    for (int a = 0; a < 3; ++a)
      for (int j = 0; j < 3; ++j)
        for (int b = 0; b < 3; ++b) {
          k(local_dof(i, kMembraneDofs[static_cast<size_t>(a)]),
            local_dof(j, kMembraneDofs[static_cast<size_t>(b)])) = km(3 * i + a, 3 * j + b);
          k(local_dof(i, kBendingDofs[static_cast<size_t>(a)]),
            local_dof(j, kBendingDofs[static_cast<size_t>(b)])) = kb(3 * i + a, 3 * j + b);
        }
  return k;
}

TriangleFrame triangle_frame(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                             const Eigen::Vector3d& c) {
  TriangleFrame f;
  const Eigen::Vector3d e1 = (b - a).normalized();
  const Eigen::Vector3d n = (b - a).cross(c - a);
  f.area = 0.5 * n.norm();
  const Eigen::Vector3d e3 = n.normalized();
  const Eigen::Vector3d e2 = e3.cross(e1);
  f.rotation.row(0) = e1.transpose();
  f.rotation.row(1) = e2.transpose();
  f.rotation.row(2) = e3.transpose();
  f.centroid = (a + b + c) / 3.0;
  const std::array<const Eigen::Vector3d*, 3> p = {&a, &b, &c};
  for (size_t i = 0; i < 3; ++i) {
    const Eigen::Vector3d local = f.rotation * (*p[i] - f.centroid);
    f.xy[i] = Eigen::Vector2d(local.x(), local.y());
  }
  return f;
}

Mat18 to_global(const Mat18& local, const Eigen::Matrix3d& r) {
  Mat18 g;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      g.block<3, 3>(3 * i, 3 * j) = r.transpose() * local.block<3, 3>(3 * i, 3 * j) * r;
  return g;
}

Vec18 vector_to_local(const Vec18& global, const Eigen::Matrix3d& r) {
  Vec18 l;
  for (int i = 0; i < 6; ++i) l.segment<3>(3 * i) = r * global.segment<3>(3 * i);
  return l;
}

Vec18 vector_to_global(const Vec18& local, const Eigen::Matrix3d& r) {
  Vec18 g;
  for (int i = 0; i < 6; ++i) g.segment<3>(3 * i) = r.transpose() * local.segment<3>(3 * i);
  return g;
}

Mat18 global_stiffness(const TriangleFrame& frame, const ShellMaterial& m,
                       double material_angle_rad) {
  return to_global(local_stiffness(frame.xy, m, material_angle_rad), frame.rotation);
}

}  // namespace papercraft::sim::fem::detail
