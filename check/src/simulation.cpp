// The library entry point of the physical check (check/include/papercraft/check/simulation.hpp).
#include "papercraft/check/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/limits.hpp"
#include "papercraft/sim/constants.hpp"

namespace papercraft::check {
namespace {

namespace fem = sim::fem;
using fab::Json;

Json vec(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }
Json finite_or_null(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json extreme_json(const SimulationResult& r, const SimulationResult::Extreme& e) {
  if (e.node < 0) return nullptr;
  const bool nonlinear = &e == &r.nonlinear_largest_displacement || &e == &r.nonlinear_largest_sag;
  const std::vector<Eigen::Vector3d>& u = nonlinear ? r.nonlinear.displacements_m : r.statics.displacements_m;
  return {{"value_m", e.value_m},
          {"component", r.parts.at(static_cast<std::size_t>(e.part)).component},
          {"face_id", e.face_id},
          {"position_m", vec(e.position)},
          {"node", e.node},
          {"displacement_m", vec(u[static_cast<std::size_t>(e.node)])}};
}

// Per model: how often the shell model and D(m) agree on which samples sag more than d_m.
Json deformation_summary(const std::vector<DeformationRow>& rows, const fab::FabScene& fab, double d_m) {
  Json models = Json::array();
  for (std::size_t m = 0; m < fab.models.size(); ++m) {
    std::size_t n = 0, shell_over = 0, d_unsupported = 0, over_but_supported = 0, under_but_unsupported = 0;
    double sum = 0.0, worst = -INFINITY, worst_eq4 = 0.0;
    for (const DeformationRow& r : rows) {
      if (r.model != static_cast<int>(m)) continue;
      ++n;
      sum += r.shell_sag_m;
      if (r.shell_sag_m > worst) worst = r.shell_sag_m, worst_eq4 = r.eq4_sag_m;
      const bool over = r.shell_sag_m > d_m, unsupported = r.d_d > 0.0;
      shell_over += over;
      d_unsupported += unsupported;
      over_but_supported += over && !unsupported;
      under_but_unsupported += !over && unsupported;
    }
    models.push_back({{"model", fab.models[m].name},
                      {"samples", n},
                      {"mean_shell_sag_m", n ? sum / static_cast<double>(n) : 0.0},
                      {"max_shell_sag_m", n ? Json(worst) : Json(nullptr)},
                      {"eq4_sag_at_that_sample_m", n ? finite_or_null(worst_eq4) : Json(nullptr)},
                      {"samples_shell_sag_over_d_m", shell_over},
                      {"samples_d_d_positive", d_unsupported},
                      {"shell_over_d_m_where_d_d_le_0", over_but_supported},
                      {"shell_within_d_m_where_d_d_gt_0", under_but_unsupported}});
  }
  return models;
}

Json parts_json(const SimulationResult& sim) {
  Json parts = Json::array();
  for (const SimPart& p : sim.parts) {
    const fem::ShellModel::Part& mp = sim.model.part(p.part);
    double worst = 0.0, sag = 0.0;
    for (int n = mp.first_node; n < mp.first_node + mp.node_count; ++n) {
      worst = std::max(worst, sim.statics.displacements_m[static_cast<std::size_t>(n)].norm());
      sag = std::max(sag, -sim.statics.displacements_m[static_cast<std::size_t>(n)].z());
    }
    parts.push_back({{"component", p.component},
                     {"support", p.support >= 0 ? Json(p.support) : Json(nullptr)},
                     {"mesh_size_m", p.mesh_size_m},
                     {"nodes", mp.node_count},
                     {"triangles", mp.element_count},
                     {"fixed_nodes", p.fixed_nodes},
                     {"tied_nodes", p.tied_nodes},
                     {"max_displacement_m", worst},
                     {"max_sag_m", sag}});
  }
  return parts;
}

Json supports_json(const SimulationResult& sim) {
  Json supports = Json::array();
  for (std::size_t k = 0; k < sim.supports.size(); ++k) {
    const SimSupport& s = sim.supports[k];
    const SupportBuckling& b = sim.buckling[k];
    supports.push_back({{"component", s.component.empty() ? Json(nullptr) : Json(s.component)},
                        {"candidate", s.candidate},
                        {"kind", fab::to_string(s.kind)},
                        {"attached_to", s.attached_to},
                        {"side_m", s.side_m},
                        {"length_m", s.length_m},
                        {"axial_load_n", b.axial_load_n},
                        {"self_weight_n", b.self_weight_n},
                        {"placement_load_n", s.placement_load_n},
                        {"critical_load_n", finite_or_null(b.critical_load_n)},
                        {"closed_ends_critical_load_n", finite_or_null(b.closed_critical_load_n)},
                        {"open_seam_critical_load_n", finite_or_null(b.open_seam_critical_load_n)},
                        {"buckling_shared_with_earlier_support", b.cached},
                        {"buckling_factor", finite_or_null(b.factor)},
                        {"placement_critical_load_n", finite_or_null(s.placement_critical_n)},
                        {"paper_euler_load_n", b.euler_paper_n},
                        {"buckling_status", b.status_text()},
                        {"buckling_triangles", b.triangles},
                        {"buckling_dofs", b.dofs}});
  }
  return supports;
}

double lowest_buckling_factor(const SimulationResult& sim) {
  double lowest = INFINITY;
  for (const SupportBuckling& b : sim.buckling) lowest = std::min(lowest, b.factor);
  return lowest;
}

Json options_json(const Simulation& s, const SimulateOptions& so) {
  return {{"as_is", s.as_is},
          {"mesh_size_m", so.mesh_size_m},
          {"support_mesh_factor", so.support_mesh_factor},
          {"buckling", so.buckling},
          {"buckling_mesh_factor", so.buckling_mesh_factor},
          {"ground", to_string(so.ground)},
          {"tie_tolerance_m", so.tie_tolerance_m},
          {"glue_component_seams", so.glue_component_seams},
          {"nonlinear", so.nonlinear},
          {"d_m_m", s.placed.options.d_m_m},
          {"gravity_m_s2", sim::standard_gravity_m_s2}};
}

Json mesh_and_solve_json(const SimulationResult& sim, Json& solve) {
  int triangles = 0;
  for (const SimPart& p : sim.parts) triangles += static_cast<int>(p.mesh.mesh.triangles.size());
  solve = {{"relative_residual", sim.statics.stats.relative_residual},
           {"rcond", sim.statics.stats.rcond},
           {"factor_nonzeros", sim.statics.stats.factor_nonzeros},
           {"total_load_n", vec(sim.statics.total_load_n)},
           {"total_reaction_n", vec(sim.statics.total_reaction_n)}};
  return {{"parts", sim.parts.size()},
          {"nodes", sim.model.node_count()},
          {"triangles", triangles},
          {"dofs", sim.statics.stats.dofs},
          {"fixed_nodes", sim.fixed_nodes},
          {"pin_tied_nodes", sim.pin_ties},
          {"tape_tied_nodes", sim.tape_ties},
          {"seam_tied_nodes", sim.seam_ties}};
}

}  // namespace

Simulation run_simulation(const fab::LoadedScene& loaded, fab::SupportOptions placement, bool as_is,
                          const SimulateOptions& options) {
  Simulation s;
  s.as_is = as_is;
  if (as_is) {
    // Only the samples and l_m are needed (no search): no visibility weight.
    placement.k_visibility = 0.0;
    placement.k_deformation = 1.0;
  }
  // The shell model's face bound (papercraft/common/limits.hpp), before the support problem's
  // samples are made for faces the model could not take.
  std::size_t faces = 0;
  for (const model::SceneComponent& c : loaded.scene.components()) faces += c.component.live_face_count();
  check_size(loaded.path.string() + ": scene '" + loaded.scene.name + "'", "faces for the shell model", faces,
             kMaxShellFaces, "meshing 80,000 faces took 8.6 GiB of memory; fewer, larger faces");
  const auto start = std::chrono::steady_clock::now();
  const std::unique_ptr<fab::SupportProblem> owned = fab::make_support_problem(loaded, placement);
  const fab::SupportProblem& problem = *owned;
  if (as_is) {
    s.placed.options = placement;
    s.placed.result.candidates = problem.candidates();
    s.placed.result.models.resize(loaded.fab.models.size());
    s.placed.supported = loaded.scene;
  } else {
    s.placed = fab::place_supports(loaded, problem, placement);
  }
  s.placement_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  try {
    s.result = simulate_scene(s.placed.supported, loaded.paper, sim_supports(s.placed.result, s.placed.added), options);
  } catch (const InputError& e) {
    throw e.within(loaded.path.string());
  }
  s.rows = compare_deformation(s.result, loaded.fab, problem, s.placed.result);
  return s;
}

fab::Json simulation_json(const fab::LoadedScene& loaded, const Simulation& s, const SimulateOptions& so) {
  const SimulationResult& sim = s.result;
  const fem::ShellMaterial& mat = sim.material;
  Json solve;
  Json mesh = mesh_and_solve_json(sim, solve);
  Json summary = {
      {"format", "papercraft3d-simulation"},
      {"version", 1},
      {"scene", loaded.scene.name},
      {"paper",
       {{"name", loaded.paper.name},
        {"young_modulus_pa", mat.young_modulus_pa},
        {"poisson_ratio", mat.poisson_ratio},
        {"thickness_m", mat.thickness_m},
        {"density_kg_m3", mat.density_kg_m3},
        {"grammage_kg_m2", mat.mass_per_area_kg_m2()},
        {"sources", sim.material_source},
        {"material_model", sim.material_model}}},
      {"options", options_json(s, so)},
      {"placement",
       {{"supports", sim.supports.size()},
        {"all_stable", s.as_is ? Json(nullptr) : Json(s.placed.result.all_stable())}}},
      {"mesh", mesh},
      {"solve", solve},
      {"largest_displacement", extreme_json(sim, sim.largest_displacement)},
      {"largest_sag", extreme_json(sim, sim.largest_sag)},
      {"lowest_buckling_factor", finite_or_null(lowest_buckling_factor(sim))},
      {"components", parts_json(sim)},
      {"supports", supports_json(sim)},
      {"deformation", deformation_summary(s.rows, loaded.fab, s.placed.options.d_m_m)}};
  if (sim.has_nonlinear) {
    summary["nonlinear"] = {{"status", fem::to_string(sim.nonlinear.status)},
                            {"reason", sim.nonlinear.reason},
                            {"load_factor", sim.nonlinear.load_factor},
                            {"load_steps", sim.nonlinear.steps.size()},
                            {"newton_iterations", sim.nonlinear.total_newton_iterations},
                            {"largest_displacement", extreme_json(sim, sim.nonlinear_largest_displacement)},
                            {"largest_sag", extreme_json(sim, sim.nonlinear_largest_sag)}};
  }
  return summary;
}

}  // namespace papercraft::check
