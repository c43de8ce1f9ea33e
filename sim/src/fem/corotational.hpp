#pragma once
// Co-rotational kinematics of the flat shell triangle (internal). docs/fem.md §2.
//
// The element frame follows the rigid motion of the three nodes: its normal is the current
// triangle's normal, its in-plane axes are turned so that the deformational in-plane
// displacements have no mean rotation (a best-fit frame, independent of the node numbering).
// The local deformation is then
//   translations: p_i − P_i (current minus reference centroidal coordinates in each frame; the
//                 normal component is zero by construction),
//   rotations:    log(F R_i F₀ᵀ) (the node's rotation relative to the frame's, as a rotation
//                 vector in local axes),
// and the energy is ½ dᵀ K_local d with the linear element of shell_element.hpp. Its first and
// second derivatives with respect to nodal translation increments and spin increments
// (R_i ← exp(b_i) R_i, b_i in global axes) are the internal forces/moments and the consistent
// tangent, computed by second-order automatic differentiation (dual2.hpp).

#include <Eigen/Core>
#include <array>

#include "shell_element.hpp"

namespace papercraft::sim::fem::detail {

struct CorotReference {
  Eigen::Matrix3d frame;  ///< rows e1, e2, e3 of the reference frame (local = frame · global)
  LocalXY xy;             ///< reference centroidal local coordinates
  Mat18 k_local;
};

CorotReference corotational_reference(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                      const Eigen::Vector3d& c, const ShellMaterial& m,
                                      double material_angle_rad = 0.0);
/// The reference of element e of `model` (its positions, material and material direction).
CorotReference corotational_reference(const ShellModel& model, int e);

struct CorotState {
  std::array<Eigen::Vector3d, 3> x;  ///< current positions
  std::array<Eigen::Matrix3d, 3> r;  ///< current nodal rotations (reference → current)
};

/// Local deformation d (18, local DOF order) at a state; plain evaluation.
Vec18 corotational_deformation(const CorotReference& ref, const CorotState& state);

struct CorotDerivatives {
  double energy = 0.0;
  Vec18 gradient;                          ///< per node: force (3), moment (3) in global axes
  Mat18 hessian;                           ///< consistent tangent
  Vec18 local_forces;                      ///< K_local d
  Eigen::Matrix<double, 18, 18> jacobian;  ///< ∂d/∂(a, b)
};

/// Energy, gradient and Hessian at a state (derivatives with respect to increments from it).
CorotDerivatives corotational_derivatives(const CorotReference& ref, const CorotState& state);

/// Geometric stiffness of a prestress at the reference configuration: Σ_k f_k ∂²d_k, for
/// local element forces f (K_local times the linear local deformation of the prestress).
/// `jacobian_out`, if not null, receives ∂d/∂(a, b) at the reference.
Mat18 corotational_geometric_stiffness(const CorotReference& ref, const CorotState& reference,
                                       const Vec18& local_forces,
                                       Eigen::Matrix<double, 18, 18>* jacobian_out = nullptr);

/// Rotation matrix of a rotation vector (Rodrigues) and its inverse (rotation vector of a
/// rotation matrix, angle in [0, π]).
Eigen::Matrix3d rotation_from_vector(const Eigen::Vector3d& v);
Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& r);

}  // namespace papercraft::sim::fem::detail
