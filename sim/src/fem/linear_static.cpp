// Linear statics of the shell model, with optional unilateral ground contact (active set).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/files.hpp"
#include "papercraft/sim/fem/shell_analysis.hpp"
#include "shell_system.hpp"

namespace papercraft::sim::fem {

const char* to_string(AnalysisStatus status) {
  switch (status) {
    case AnalysisStatus::Success:
      return "success";
    case AnalysisStatus::MemoryLimit:
      return "memory limit";
    case AnalysisStatus::NotConverged:
      return "not converged";
    case AnalysisStatus::NotPositiveDefinite:
      return "not positive definite";
  }
  return "unknown";
}

void SolverOptions::validate() const {
  if (!(max_factor_bytes > 0.0))
    throw InputError("solver options",
                     "max_factor_bytes must be positive, got " + format_double(max_factor_bytes));
  if (max_refinement_steps < 0 || max_refinement_steps > 100)
    throw InputError("solver options", "max_refinement_steps must lie in [0, 100]");
  if (!(target_relative_residual > 0.0))
    throw InputError("solver options", "target_relative_residual must be positive");
  if (!(max_relative_residual > 0.0))
    throw InputError("solver options", "max_relative_residual must be positive");
  if (!(min_rcond >= 0.0 && min_rcond < 1.0))
    throw InputError("solver options", "min_rcond must lie in [0, 1)");
}

void LinearStaticOptions::validate() const {
  solver.validate();
  if (max_contact_iterations < 1)
    throw InputError("linear static options", "max_contact_iterations must be at least 1");
}

ShellStaticResult solve_linear_static(const ShellModel& model, const LinearStaticOptions& options) {
  options.validate();
  model.validate();
  const auto t0 = std::chrono::steady_clock::now();
  const GroundContact& ground = model.ground_contact();
  const std::vector<int> candidates = model.ground_contact_nodes();
  std::set<int> active(candidates.begin(), candidates.end());
  ShellStaticResult result;
  std::vector<detail::ElementData> elements;
  for (int iteration = 1;; ++iteration) {
    std::unique_ptr<detail::LinearSolve> s;
    const std::vector<int> active_nodes(active.begin(), active.end());
    try {
      s = detail::linear_solve(model, active_nodes, options.solver, std::move(elements));
    } catch (const InputError& e) {
      if (iteration == 1) throw;
      // Lift-off left a part without support: the model tips over or falls; an outcome, not
      // bad input (it was supported with all contact nodes active).
      result.status = AnalysisStatus::NotConverged;
      result.reason =
          std::string("after lift-off at the ground the model is no longer held: ") + e.what();
      result.contact_iterations = iteration;
      return result;
    }
    elements = s->elements;  // reused by the next iteration
    if (s->status != AnalysisStatus::Success) {
      result.status = s->status;
      result.reason = s->reason;
      result.stats = s->stats;
      return result;
    }
    const auto t_post = std::chrono::steady_clock::now();
    detail::postprocess(model, s->dofs, s->elements, s->u_full, s->load_full,
                        options.compute_resultants, result);
    result.stats = s->stats;
    result.stats.postprocess_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_post).count();
    result.contact_iterations = iteration;
    result.contact_nodes = active_nodes;
    if (!ground.enabled || !ground.unilateral) break;
    // Active set: release contact nodes pulled down (the ground cannot pull), re-activate
    // released nodes that would sink into the ground.
    const double scale = std::max(result.total_load_n.norm(), 1e-300);
    bool changed = false;
    std::set<int> next;
    for (int n : candidates) {
      const bool is_active = active.count(n) > 0;
      if (is_active) {
        if (result.reaction_forces_n[static_cast<size_t>(n)].z() < -1e-12 * scale)
          changed = true;  // released
        else
          next.insert(n);
      } else {
        const double z = model.position(n).z() + result.displacements_m[static_cast<size_t>(n)].z();
        if (z < ground.height_m - 1e-12 * std::max(1.0, std::abs(ground.height_m))) {
          next.insert(n);
          changed = true;
        }
      }
    }
    if (!changed) break;
    if (iteration >= options.max_contact_iterations) {
      result.status = AnalysisStatus::NotConverged;
      result.reason = "the contact active set did not settle in " +
                      std::to_string(options.max_contact_iterations) + " iterations";
      break;
    }
    active = std::move(next);
  }
  result.stats.total_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace papercraft::sim::fem
