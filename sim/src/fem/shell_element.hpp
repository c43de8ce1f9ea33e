#pragma once
// The flat triangular shell element (internal): DKT plate bending + Allman membrane with drilling
// rotations + a drilling penalty, in the element's local frame. docs/fem.md §1.
//
// Local DOFs per node, in this order: u, v (in-plane), w (normal), θx, θy, θz (rotation-vector
// components about the local axes). Nodes are counter-clockwise about the local z axis.

#include <Eigen/Core>
#include <array>
#include <string>

#include "papercraft/sim/fem/shell_model.hpp"

namespace papercraft::sim::fem::detail {

using Mat18 = Eigen::Matrix<double, 18, 18>;
using Vec18 = Eigen::Matrix<double, 18, 1>;
using Mat9 = Eigen::Matrix<double, 9, 9>;
using Vec9 = Eigen::Matrix<double, 9, 1>;
using Mat3x9 = Eigen::Matrix<double, 3, 9>;
using LocalXY = std::array<Eigen::Vector2d, 3>;

/// Factor γ/G of the drilling penalty γ t A (θ̄ − ω)² (docs/fem.md): it only removes Allman's
/// spurious constant-rotation mode; the shell benchmarks (Scordelis–Lo, pinched cylinder, twisted
/// beam) change by at most 1e-4 relative between factors 1e-4 and 1e-2 (measured).
inline constexpr double kDrillingPenaltyFactor = 1e-3;

/// Membrane stiffness (9×9 on u0 v0 θz0 u1 v1 θz1 u2 v2 θz2): Allman's triangle, i.e. the
/// six-node quadratic (LST) field whose mid-side displacements come from the corner drilling
/// rotations (Allman 1984), integrated exactly, plus the drilling penalty.
Mat9 membrane_stiffness(const LocalXY& xy, const ShellMaterial& m, double material_angle_rad = 0.0,
                        double drilling_factor = kDrillingPenaltyFactor);
/// Membrane strains (ε_xx, ε_yy, γ_xy) at the centroid from the 9 membrane DOFs.
Mat3x9 membrane_strain_centroid(const LocalXY& xy);

/// DKT bending stiffness (9×9 on w0 θx0 θy0 w1 θx1 θy1 w2 θx2 θy2): Batoz, Bathe & Ho (1980),
/// built from the quadratic rotation field with the discrete Kirchhoff constraints at the
/// corners and mid-sides, integrated exactly (3-point rule).
Mat9 bending_stiffness(const LocalXY& xy, const ShellMaterial& m, double material_angle_rad = 0.0);
/// Curvatures (κ_xx, κ_yy, 2κ_xy) at a point of area coordinates (l0, l1, l2).
Mat3x9 bending_curvature(const LocalXY& xy, double l0, double l1, double l2);

/// Index of local DOF k ∈ [0, 6) of node i in the 18-vector.
inline int local_dof(int node, int k) { return 6 * node + k; }

/// Full local stiffness 18×18 (membrane and bending uncoupled in a flat element).
/// `material_angle_rad`: the angle of material axis 1 (MD) from the local x axis (orthotropic
/// materials; isotropic ones ignore it).
Mat18 local_stiffness(const LocalXY& xy, const ShellMaterial& m, double material_angle_rad = 0.0);

/// Membrane (plane stress) and bending constitutive matrices in the local axes, material axis 1
/// at `material_angle_rad` from local x: isotropic E/(1 − ν²)[1 ν 0; ν 1 0; 0 0 (1 − ν)/2], or
/// the orthotropic Q rotated, Q̄ = Rᵀ Q R (docs/fem.md §1).
Eigen::Matrix3d membrane_constitutive(const ShellMaterial& m,
                                      double material_angle_rad = 0.0);  // × t inside: N = t D ε
Eigen::Matrix3d bending_constitutive(const ShellMaterial& m,
                                     double material_angle_rad = 0.0);  // D_b: M = D_b κ
/// Q in the material axes (1, 2) of an orthotropic material (any material: E2 = E1 if isotropic).
Eigen::Matrix3d orthotropic_q(const ShellMaterial& m);
/// Q̄ = Rᵀ Q R for axis 1 at `material_angle_rad` from local x.
Eigen::Matrix3d rotate_constitutive(const Eigen::Matrix3d& q, double material_angle_rad);
/// The angle of `direction` (global) projected on the plane of a frame with rows `rotation`, from
/// its local x axis; 0 for isotropic materials. InputError (`where`, e.g. the element) for an
/// orthotropic material with no direction or one normal to the plane.
double material_angle_rad(const ShellMaterial& m, const Eigen::Matrix3d& rotation,
                          const Eigen::Vector3d& direction, const std::string& where);

/// Local frame of a triangle: rows e1 (along the first edge), e2, e3 (normal, right-hand rule
/// over the vertex order); local coordinates of the vertices relative to their centroid.
struct TriangleFrame {
  Eigen::Matrix3d rotation;  ///< rows e1, e2, e3: local = rotation · global
  LocalXY xy;
  Eigen::Vector3d centroid;
  double area = 0.0;
};
TriangleFrame triangle_frame(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                             const Eigen::Vector3d& c);

/// Global element stiffness: T^T K_local T with T = blockdiag(rotation) over the six 3-vectors.
Mat18 global_stiffness(const TriangleFrame& frame, const ShellMaterial& m,
                       double material_angle_rad = 0.0);
/// Rotates a local 18-matrix to global axes (or back with transpose=true applied to vectors).
Mat18 to_global(const Mat18& local, const Eigen::Matrix3d& rotation);
Vec18 vector_to_local(const Vec18& global, const Eigen::Matrix3d& rotation);
Vec18 vector_to_global(const Vec18& local, const Eigen::Matrix3d& rotation);

}  // namespace papercraft::sim::fem::detail
