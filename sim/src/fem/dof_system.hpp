#pragma once
// Degrees of freedom of a shell model after supports and ties (internal). docs/fem.md §3.
//
// Every node has six DOFs (full numbering 6·node + k). Fixed DOFs are removed; tied (slave) DOFs
// are eliminated: each is a linear combination of the remaining free DOFs (u = T u_free, with
// chains of ties substituted), so the reduced stiffness Tᵀ K T stays symmetric positive definite
// and the ties hold exactly. Before any solve, check_supported() verifies that every connected
// group of parts has no free rigid-body motion and names the parts of a group that does.

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "papercraft/sim/fem/shell_model.hpp"
#include "shell_element.hpp"
#include "sparse_solver.hpp"

namespace papercraft::sim::fem::detail {

struct DofSystem {
  int node_count = 0;
  int free_count = 0;
  /// For full DOF d, entries [start[d], start[d+1]) of (index, coef): u_d = Σ coef · u_free[index].
  std::vector<int> start;
  std::vector<int> index;
  std::vector<double> coef;
  std::vector<int> free_to_full;
  std::vector<DofMask> fixed;  ///< per node, after ground contact

  int full_count() const { return 6 * node_count; }
  Eigen::VectorXd expand(const Eigen::VectorXd& free_values) const;
  /// Tᵀ f: loads on the full DOFs gathered onto the free ones (loads on fixed DOFs drop out).
  Eigen::VectorXd reduce(const Eigen::VectorXd& full_forces) const;
};

/// Fixed DOFs per node: the model's fixes plus ground contact on the nodes in `contact_nodes`
/// (slave nodes of ties excepted: they follow their masters).
std::vector<DofMask> effective_fixes(const ShellModel& model,
                                     const std::vector<int>& contact_nodes);

/// Builds the DOF system. Throws InputError for a slave DOF that is also fixed, a node tied twice
/// in the same DOF, or a cycle of ties.
DofSystem build_dof_system(const ShellModel& model, const std::vector<DofMask>& fixed);

/// Moves the residual forces of tied (slave) DOFs onto their masters' DOFs (full numbering),
/// through chains of ties: afterwards the residual sits on free and fixed DOFs only, and at the
/// fixed ones it is the support reaction.
Eigen::VectorXd transmit_tie_forces(const ShellModel& model, Eigen::VectorXd full_residual);

/// Throws InputError naming the parts (and reference nodes) of every connected group with a free
/// rigid-body motion, and which motions are free.
void check_supported(const ShellModel& model, const std::vector<DofMask>& fixed);

/// "DOF uz of node 12 (vertex 5 of part 'strip', component 3)".
std::string describe_free_dof(const ShellModel& model, const DofSystem& dofs, int free_index);

/// Element data computed once per analysis. The local stiffness is recomputed when needed
/// (a few microseconds) rather than stored (2.6 kB per element).
struct ElementData {
  TriangleFrame frame;
  const ShellMaterial* material = nullptr;
  double material_angle_rad = 0.0;  ///< MD from the local x axis (orthotropic parts)
  Mat18 k_local() const { return local_stiffness(frame.xy, *material, material_angle_rad); }
};
/// Element e's material angle in the frame with rows `rotation` (material_angle_rad of
/// shell_element.hpp with the model's direction); InputError naming the element and its part.
double element_material_angle(const ShellModel& model, int e, const Eigen::Matrix3d& rotation);
std::vector<ElementData> element_data(const ShellModel& model);

/// Full DOF indices of element e (18, node-major).
std::array<int, 18> element_dofs(const ShellModel& model, int e);

/// Assembles Σ_e Tᵀ K_e T (upper triangle) from element matrices in global axes. The sparsity
/// pattern depends on the connectivity and the ties only; it is built once and every assembly
/// refills the same matrix (so the solver can reuse its symbolic analysis).
class Assembler {
 public:
  Assembler(const ShellModel& model, const DofSystem& dofs);
  void assemble(const std::function<void(int, Mat18&)>& element_matrix);
  SparseUpper& matrix() { return matrix_; }
  const SparseUpper& matrix() const { return matrix_; }

 private:
  struct Entry {
    int local;  // element DOF 0..17
    int index;  // free DOF
    double coef;
  };
  const ShellModel& model_;
  std::vector<int> entry_start_;  // per element
  std::vector<Entry> entries_;    // sorted by index within an element
  SparseUpper matrix_;
};

/// One-shot assembly (builds an Assembler).
SparseUpper assemble(const ShellModel& model, const DofSystem& dofs,
                     const std::function<void(int, Mat18&)>& element_matrix);

/// Throws InputError explaining a failed factorization of the reduced stiffness (mechanism or
/// missing stiffness), naming the DOF, its node and its part.
[[noreturn]] void throw_singular(const ShellModel& model, const DofSystem& dofs,
                                 const SparseSymmetricSolver& solver, FactorOutcome outcome,
                                 const char* what);

}  // namespace papercraft::sim::fem::detail
