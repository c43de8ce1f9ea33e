#pragma once
// Shared machinery of the shell analyses (internal): one linear solve of a model with a given set
// of ground-contact nodes, and the post-processing of a displacement field.

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "dof_system.hpp"
#include "papercraft/sim/fem/shell_analysis.hpp"
#include "sparse_solver.hpp"

namespace papercraft::sim::fem::detail {

struct LinearSolve {
  DofSystem dofs;
  std::vector<ElementData> elements;
  SparseUpper stiffness;
  std::unique_ptr<SparseSymmetricSolver> solver;
  Eigen::VectorXd load_full;  ///< 6 per node
  Eigen::VectorXd u_free;
  Eigen::VectorXd u_full;
  AnalysisStatus status = AnalysisStatus::Success;
  std::string reason;
  SolveStats stats;
};

/// Builds, checks (rigid-body modes), assembles, factorizes and solves K u = f with the model's
/// fixes plus ground contact at `contact_nodes`. Throws InputError for an unsupported or singular
/// model; a memory-limit refusal comes back as status.
std::unique_ptr<LinearSolve> linear_solve(const ShellModel& model,
                                          const std::vector<int>& contact_nodes,
                                          const SolverOptions& options,
                                          std::vector<ElementData> elements = {});

/// Fills displacements, rotations, reactions, totals, the largest displacement and (optionally)
/// the element resultants of `result` from a full displacement vector.
void postprocess(const ShellModel& model, const DofSystem& dofs,
                 const std::vector<ElementData>& elements, const Eigen::VectorXd& u_full,
                 const Eigen::VectorXd& load_full, bool resultants, ShellStaticResult& result);

/// Per-element global displacement vector (18) from the full vector.
Vec18 element_vector(const ShellModel& model, const Eigen::VectorXd& full, int e);

/// Local element forces K_local · (T u_e) of a linear displacement field.
Vec18 element_local_forces(const ShellModel& model, const ElementData& data,
                           const Eigen::VectorXd& u_full, int e);

}  // namespace papercraft::sim::fem::detail
