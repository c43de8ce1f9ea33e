#include "simulate_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/files.hpp"
#include "papercraft/fab/fab_scene.hpp"
#include "papercraft/fab/simulate.hpp"
#include "papercraft/fab/support_components.hpp"
#include "papercraft/fab/supports.hpp"
#include "papercraft/model/scene_io.hpp"
#include "papercraft/sim/paper_type.hpp"
#include "papercraft/viz/field_render.hpp"
#include "papercraft/viz/render.hpp"

namespace papercraft::cli {
namespace {

using json = nlohmann::ordered_json;
namespace fem = sim::fem;

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }
json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

fab::SupportOptions support_options(const model::Scene& scene, const SimulateCommandOptions& o) {
  fab::SupportOptions s = fab::apply_scene_settings(scene.settings.supports);
  if (o.k_visibility) s.k_visibility = *o.k_visibility;
  if (o.k_deformation) s.k_deformation = *o.k_deformation;
  if (o.k_visibility && !o.k_deformation) s.k_deformation = 1.0 - *o.k_visibility;
  if (o.k_deformation && !o.k_visibility) s.k_visibility = 1.0 - *o.k_deformation;
  if (o.s_min_m) s.s_min_m = *o.s_min_m;
  if (o.d_m_m) s.d_m_m = *o.d_m_m;
  if (o.candidate_spacing_m) s.candidate_spacing_m = *o.candidate_spacing_m;
  if (!o.views.empty()) s.views = o.views;
  if (!o.thicknesses_m.empty()) s.thicknesses_m = o.thicknesses_m;
  if (o.resolution_px) s.resolution_px = *o.resolution_px;
  if (o.max_supports_per_model) s.max_supports_per_model = *o.max_supports_per_model;
  s.validate();
  return s;
}

// Every part's mesh in one: global node numbers (the parts' nodes are consecutive), with the
// displacement and stress fields.
viz::FieldMesh field_mesh(const fab::SimulationResult& r) {
  viz::FieldMesh m;
  const fem::ShellModel& model = r.model;
  for (int n = 0; n < model.node_count(); ++n) {
    PAPERCRAFT_ASSERT(!model.is_reference_node(n), "the scene model has no reference nodes");
    m.points.push_back(model.position(n));
  }
  viz::FieldMesh::Vectors u{"displacement_m", r.statics.displacements_m};
  viz::FieldMesh::Vectors rot{"rotation_rad", r.statics.rotations_rad};
  viz::FieldMesh::Scalars mag{"displacement_magnitude_m", {}}, sag{"sag_m", {}}, held{"fixed_dofs", {}};
  for (int n = 0; n < model.node_count(); ++n) {
    mag.values.push_back(u.values[static_cast<std::size_t>(n)].norm());
    sag.values.push_back(-u.values[static_cast<std::size_t>(n)].z());
    held.values.push_back(static_cast<double>(model.fixed_dofs()[static_cast<std::size_t>(n)]));
  }
  viz::FieldMesh::Scalars top{"von_mises_top_pa", {}}, bottom{"von_mises_bottom_pa", {}}, worst{"von_mises_max_pa", {}};
  viz::FieldMesh::Scalars component{"component", {}}, support{"support", {}}, face{"face_id", {}};
  viz::FieldMesh::Vectors membrane{"membrane_force_n_m", {}}, moment{"moment_n", {}};
  for (const fab::SimPart& p : r.parts) {
    const fem::ShellModel::Part& mp = model.part(p.part);
    for (std::size_t t = 0; t < p.mesh.mesh.triangles.size(); ++t) {
      const auto& tri = p.mesh.mesh.triangles[t];
      m.triangles.push_back({mp.first_node + tri[0], mp.first_node + tri[1], mp.first_node + tri[2]});
      const fem::ElementResultants& e = r.statics.elements.at(static_cast<std::size_t>(mp.first_element) + t);
      top.values.push_back(e.von_mises_top_pa);
      bottom.values.push_back(e.von_mises_bottom_pa);
      worst.values.push_back(std::max(e.von_mises_top_pa, e.von_mises_bottom_pa));
      membrane.values.push_back(e.membrane_n_m);
      moment.values.push_back(e.moment_n);
      component.values.push_back(p.scene_component);
      support.values.push_back(p.support);
      face.values.push_back(static_cast<double>(p.mesh.triangle_face_id[t]));
    }
  }
  m.point_vectors = {u, rot};
  if (r.has_nonlinear && r.nonlinear.displacements_m.size() == u.values.size()) {
    m.point_vectors.push_back({"displacement_nonlinear_m", r.nonlinear.displacements_m});
  }
  m.point_scalars = {mag, sag, held};
  m.cell_scalars = {top, bottom, worst, component, support, face};
  m.cell_vectors = {membrane, moment};
  return m;
}

json extreme_json(const fab::SimulationResult& r, const fab::SimulationResult::Extreme& e) {
  if (e.node < 0) return nullptr;
  const bool nonlinear = &e == &r.nonlinear_largest_displacement || &e == &r.nonlinear_largest_sag;
  const std::vector<Eigen::Vector3d>& U = nonlinear ? r.nonlinear.displacements_m : r.statics.displacements_m;
  return {{"value_m", e.value_m},
          {"component", r.parts.at(static_cast<std::size_t>(e.part)).component},
          {"face_id", e.face_id},
          {"position_m", vec(e.position)},
          {"node", e.node},
          {"displacement_m", vec(U[static_cast<std::size_t>(e.node)])}};
}

// Per model: how often the shell model and D(m) agree on which samples sag more than d_m.
json deformation_summary(const std::vector<fab::DeformationRow>& rows, const fab::FabScene& fab, double d_m) {
  json models = json::array();
  for (std::size_t m = 0; m < fab.models.size(); ++m) {
    std::size_t n = 0, shell_over = 0, d_unsupported = 0, over_but_supported = 0, under_but_unsupported = 0;
    double sum = 0.0, worst = -INFINITY, worst_eq4 = 0.0;
    for (const fab::DeformationRow& r : rows) {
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
                      {"max_shell_sag_m", n ? json(worst) : json(nullptr)},
                      {"eq4_sag_at_that_sample_m", n ? finite_or_null(worst_eq4) : json(nullptr)},
                      {"samples_shell_sag_over_d_m", shell_over},
                      {"samples_d_d_positive", d_unsupported},
                      {"shell_over_d_m_where_d_d_le_0", over_but_supported},
                      {"shell_within_d_m_where_d_d_gt_0", under_but_unsupported}});
  }
  return models;
}

std::string stem_of(const std::filesystem::path& scene) {
  const std::string stem = scene.stem().string();
  return stem.empty() ? "scene" : stem;
}

}  // namespace

int run_simulate(const SimulateCommandOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const std::string where = options.scene.string();
  model::Scene scene = model::load_scene(options.scene);
  const sim::PaperType paper = sim::resolve_scene_paper_type(scene.settings.paper_type, options.scene);
  fab::SimulateOptions so;
  so.mesh_size_m = options.mesh_size_m;
  so.support_mesh_factor = options.support_mesh_factor;
  so.buckling = options.buckling;
  so.buckling_mesh_factor = options.buckling_mesh_factor;
  so.ground = fab::parse_ground_hold(options.ground);
  so.glue_component_seams = options.glue_seams;
  so.nonlinear = options.nonlinear;
  so.young_modulus_pa = options.young_modulus_pa;
  so.poisson_ratio = options.poisson_ratio;
  so.thickness_m = options.thickness_m;
  so.validate();
  fab::paper_material(paper, so);  // bad material values fail here, before any work
  if (options.render && !viz::display_available()) {
    throw InputError("render", "no X display (DISPLAY is not set): Debian's VTK renders only through X; run under "
                               "`xvfb-run -a`, or pass --no-render");
  }
  for (const std::string& v : options.render_views) scene.view(v);  // InputError naming an unknown view

  fab::FabScene fab;
  try {
    fab = fab::build_fab_scene(scene, paper.grammage_kg_m2.value);
  } catch (const InputError& e) {
    throw e.within(where);
  }
  fab::SupportOptions placement = support_options(scene, options);
  if (options.as_is) {
    // Only the samples and l_m are needed (no search): no visibility weight.
    placement.k_visibility = 0.0;
    placement.k_deformation = 1.0;
  }
  const auto t_place = std::chrono::steady_clock::now();
  const fab::SupportProblem problem(fab, paper, placement);
  fab::SupportResult result;
  model::Scene supported = scene;
  std::vector<fab::AddedSupport> added;
  if (options.as_is) {
    result.candidates = problem.candidates();
    result.models.resize(fab.models.size());
  } else {
    result = problem.solve();
    added = fab::add_supports_to_scene(supported, fab, result, paper.thickness_m.value);
  }
  const double placement_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_place).count();

  fab::SimulationResult sim;
  try {
    sim = fab::simulate_scene(supported, paper, fab::sim_supports(result, added), so);
  } catch (const InputError& e) {
    throw e.within(where);
  }
  const std::vector<fab::DeformationRow> rows = fab::compare_deformation(sim, fab, problem, result, paper);

  const std::string stem = stem_of(options.scene);
  OutputSet out(options.output_dir);
  // Displacement renders of views an earlier run drew and this one does not (--view, --no-render)
  // would disagree with this run's simulate.json: removed at commit.
  out.replaces("", stem + "_displacement_", ".png");
  json files = json::array({"simulate.json", stem + "_fields.vtu", stem + "_deformation.csv"});
  const viz::FieldMesh mesh = field_mesh(sim);
  out.add_file(stem + "_fields.vtu", [&](const std::filesystem::path& p) { viz::write_field_vtu(mesh, p); });
  out.add_text(stem + "_deformation.csv", fab::deformation_csv(rows));
  if (options.render) {
    const double s = supported.settings.physical_scale;
    model::GroundPlane ground = supported.settings.ground;
    ground.height_m *= s;
    ground.center_m *= s;
    ground.size_m *= s;
    viz::FieldRenderOptions ro;
    ro.scalar = "displacement_magnitude_m";
    ro.display_factor = 1000.0;
    ro.title = "|u| (mm)";
    ro.warp_vector = "displacement_m";
    ro.warp_factor = options.warp;
    ro.range_max = options.colour_max_mm;
    ro.width_px = options.width_px;
    ro.height_px = options.height_px;
    for (const model::Camera& view : supported.views) {
      if (!options.render_views.empty() &&
          std::find(options.render_views.begin(), options.render_views.end(), view.name) == options.render_views.end()) {
        continue;
      }
      model::Camera physical = view;
      physical.eye *= s;
      physical.target *= s;
      const viz::Image image = viz::render_field(mesh, physical, ro, &ground);
      const std::string name = stem + "_displacement_" + view.name + ".png";
      out.add_file(name, [&](const std::filesystem::path& p) { viz::write_png(image, p); });
      files.push_back(name);
    }
  }

  // The summary.
  const fem::ShellMaterial& mat = sim.material;
  json parts = json::array();
  for (const fab::SimPart& p : sim.parts) {
    const fem::ShellModel::Part& mp = sim.model.part(p.part);
    double worst = 0.0, sag = 0.0;
    for (int n = mp.first_node; n < mp.first_node + mp.node_count; ++n) {
      worst = std::max(worst, sim.statics.displacements_m[static_cast<std::size_t>(n)].norm());
      sag = std::max(sag, -sim.statics.displacements_m[static_cast<std::size_t>(n)].z());
    }
    parts.push_back({{"component", p.component},
                     {"support", p.support >= 0 ? json(p.support) : json(nullptr)},
                     {"mesh_size_m", p.mesh_size_m},
                     {"nodes", mp.node_count},
                     {"triangles", mp.element_count},
                     {"fixed_nodes", p.fixed_nodes},
                     {"tied_nodes", p.tied_nodes},
                     {"max_displacement_m", worst},
                     {"max_sag_m", sag}});
  }
  json supports = json::array();
  double lowest_factor = INFINITY;
  for (std::size_t k = 0; k < sim.supports.size(); ++k) {
    const fab::SimSupport& s = sim.supports[k];
    const fab::SupportBuckling& b = sim.buckling[k];
    lowest_factor = std::min(lowest_factor, b.factor);
    supports.push_back({{"component", s.component.empty() ? json(nullptr) : json(s.component)},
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
                        {"buckling_status", b.status},
                        {"buckling_triangles", b.triangles},
                        {"buckling_dofs", b.dofs}});
  }
  int triangles = 0;
  for (const fab::SimPart& p : sim.parts) triangles += static_cast<int>(p.mesh.mesh.triangles.size());
  json summary = {
      {"format", "papercraft3d-simulation"},
      {"version", 1},
      {"scene", scene.name},
      {"paper", {{"name", paper.name},
                 {"young_modulus_pa", mat.young_modulus_pa},
                 {"poisson_ratio", mat.poisson_ratio},
                 {"thickness_m", mat.thickness_m},
                 {"density_kg_m3", mat.density_kg_m3},
                 {"grammage_kg_m2", mat.mass_per_area_kg_m2()},
                 {"sources", sim.material_source}}},
      {"options", {{"as_is", options.as_is},
                   {"mesh_size_m", so.mesh_size_m},
                   {"support_mesh_factor", so.support_mesh_factor},
                   {"buckling", so.buckling},
                   {"buckling_mesh_factor", so.buckling_mesh_factor},
                   {"ground", fab::to_string(so.ground)},
                   {"tie_tolerance_m", so.tie_tolerance_m},
                   {"glue_component_seams", so.glue_component_seams},
                   {"nonlinear", so.nonlinear},
                   {"d_m_m", placement.d_m_m},
                   {"gravity_m_s2", 9.80665}}},
      {"placement", {{"supports", sim.supports.size()}, {"all_stable", options.as_is ? json(nullptr) : json(result.all_stable())}}},
      {"mesh", {{"parts", sim.parts.size()},
                {"nodes", sim.model.node_count()},
                {"triangles", triangles},
                {"dofs", sim.statics.stats.dofs},
                {"fixed_nodes", sim.fixed_nodes},
                {"pin_tied_nodes", sim.pin_ties},
                {"tape_tied_nodes", sim.tape_ties},
                {"seam_tied_nodes", sim.seam_ties}}},
      {"solve", {{"relative_residual", sim.statics.stats.relative_residual},
                 {"rcond", sim.statics.stats.rcond},
                 {"factor_nonzeros", sim.statics.stats.factor_nonzeros},
                 {"total_load_n", vec(sim.statics.total_load_n)},
                 {"total_reaction_n", vec(sim.statics.total_reaction_n)}}},
      {"largest_displacement", extreme_json(sim, sim.largest_displacement)},
      {"largest_sag", extreme_json(sim, sim.largest_sag)},
      {"lowest_buckling_factor", finite_or_null(lowest_factor)},
      {"components", parts},
      {"supports", supports},
      {"deformation", deformation_summary(rows, fab, placement.d_m_m)}};
  if (sim.has_nonlinear) {
    summary["nonlinear"] = {{"status", fem::to_string(sim.nonlinear.status)},
                            {"reason", sim.nonlinear.reason},
                            {"load_factor", sim.nonlinear.load_factor},
                            {"load_steps", sim.nonlinear.steps.size()},
                            {"newton_iterations", sim.nonlinear.total_newton_iterations},
                            {"largest_displacement", extreme_json(sim, sim.nonlinear_largest_displacement)},
                            {"largest_sag", extreme_json(sim, sim.nonlinear_largest_sag)}};
  }
  if (options.times) {
    summary["seconds"] = {{"nonlinear", sim.nonlinear_seconds},{"placement", placement_seconds},
                          {"mesh", sim.mesh_seconds},
                          {"static", sim.static_seconds},
                          {"static_factor", sim.statics.stats.factor_s},
                          {"buckling", sim.buckling_seconds},
                          {"total", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()}};
  }
  summary["files"] = files;
  out.add_text("simulate.json", summary.dump(2) + "\n");
  out.commit();
  std::fputs(out.removed_message().c_str(), stdout);

  std::printf("simulated '%s': %zu parts, %d nodes, %d triangles, %d DOFs, %zu supports -> %s\n", scene.name.c_str(),
              sim.parts.size(), sim.model.node_count(), triangles, sim.statics.stats.dofs, sim.supports.size(),
              options.output_dir.string().c_str());
  if (sim.largest_displacement.node >= 0) {
    const auto& e = sim.largest_displacement;
    std::printf("  largest displacement %.4g mm on '%s' (face %ld) at (%.4f, %.4f, %.4f) m\n", e.value_m * 1e3,
                sim.parts[static_cast<std::size_t>(e.part)].component.c_str(), e.face_id, e.position.x(), e.position.y(),
                e.position.z());
  }
  if (std::isfinite(lowest_factor)) std::printf("  lowest support buckling factor %.4g\n", lowest_factor);
  std::printf("  static solve %.2f s, buckling %.2f s\n", sim.static_seconds, sim.buckling_seconds);
  return 0;
}

}  // namespace papercraft::cli
