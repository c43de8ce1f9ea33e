#include "verify_command.hpp"

#include "command_entry.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "papercraft/check/verify.hpp"
#include "papercraft/common/errors.hpp"
#include "papercraft/common/files.hpp"
#include "papercraft/common/format.hpp"
#include "papercraft/fab/print/grain.hpp"
#include "papercraft/viz/field_render.hpp"
#include "papercraft/viz/render.hpp"
#include "simulate_command.hpp"

namespace papercraft::cli {
namespace {

namespace fem = sim::fem;

// Every part's mesh in one (global node numbers), with the sag fields and the failing regions.
viz::FieldMesh sag_mesh(const check::Verification& v) {
  const check::SimulationResult& r = v.result;
  viz::FieldMesh m;
  for (int n = 0; n < r.model.node_count(); ++n) {
    PAPERCRAFT_ASSERT(!r.model.is_reference_node(n), "the scene model has no reference nodes");
    m.points.push_back(r.model.position(n));
  }
  viz::FieldMesh::Scalars sag{"sag_m", {}}, sag_nl{"sag_nonlinear_m", {}}, over{"sag_over_d_m", {}};
  const bool nonlinear = r.has_nonlinear;
  for (int n = 0; n < r.model.node_count(); ++n) {
    const double s = -r.statics.displacements_m[static_cast<std::size_t>(n)].z();
    sag.values.push_back(s);
    sag_nl.values.push_back(
        nonlinear ? -r.nonlinear.displacements_m[static_cast<std::size_t>(n)].z() : s);
    over.values.push_back(std::max(s, sag_nl.values.back()) > v.d_m_m ? 1.0 : 0.0);
  }
  viz::FieldMesh::Scalars failing{"failing", v.failing};
  viz::FieldMesh::Scalars component{"component", {}}, support{"support", {}}, face{"face_id", {}};
  for (const check::SimPart& p : r.parts) {
    const fem::ShellModel::Part& mp = r.model.part(p.part);
    for (std::size_t t = 0; t < p.mesh.mesh.triangles.size(); ++t) {
      const auto& tri = p.mesh.mesh.triangles[t];
      m.triangles.push_back(
          {mp.first_node + tri[0], mp.first_node + tri[1], mp.first_node + tri[2]});
      component.values.push_back(p.scene_component);
      support.values.push_back(p.support);
      face.values.push_back(static_cast<double>(p.mesh.triangle_face_id[t]));
    }
  }
  m.point_vectors = {{"displacement_m", r.statics.displacements_m}};
  if (nonlinear)
    m.point_vectors.push_back({"displacement_nonlinear_m", r.nonlinear.displacements_m});
  m.point_scalars = {sag, sag_nl, over, failing};
  m.cell_scalars = {component, support, face};
  return m;
}

check::VerifyOptions verify_options(const VerifyCommandOptions& options) {
  check::VerifyOptions vo;
  vo.shell.mesh_size_m = options.mesh_size_m;
  vo.shell.support_mesh_factor = options.support_mesh_factor;
  vo.shell.buckling_mesh_factor = options.buckling_mesh_factor;
  vo.shell.ground = check::parse_ground_hold(options.ground);
  vo.shell.young_modulus_pa = options.young_modulus_pa;
  vo.shell.poisson_ratio = options.poisson_ratio;
  vo.shell.thickness_m = options.thickness_m;
  vo.shell.isotropic = options.isotropic;
  vo.shell.grain_default = check::parse_grain_default(options.grain_default);
  vo.shell.buckling_threads = options.threads;
  vo.nonlinear = check::parse_nonlinear_mode(options.nonlinear);
  vo.min_buckling_factor = options.min_buckling_factor;
  vo.validate();
  return vo;
}

// The failing regions from every key view asked for (0: nothing fails; else the verdict's code,
// verify.hpp's Verdict order), in physical units.
void add_renders(const VerifyCommandOptions& options, const model::Scene& supported,
                 const viz::FieldMesh& mesh, const std::string& stem, OutputSet& out,
                 fab::Json& files) {
  viz::FieldRenderOptions ro;
  ro.scalar = "failing";
  ro.title = "failing (verify.md)";
  ro.range_max = 4.0;
  ro.width_px = options.width_px;
  ro.height_px = options.height_px;
  render_field_views(supported, mesh, ro, options.render_views, stem, "failing", out, files);
}

void print_summary(const check::Verification& v, const std::string& name,
                   const std::filesystem::path& output_dir) {
  std::printf("verified '%s' as built: %zu models, %zu supports, %d samples over d_m -> %s\n",
              name.c_str(), v.models.size(), v.supports.size(), v.samples_over_d_m,
              output_dir.string().c_str());
  for (const check::ModelCheck& m : v.models) {
    std::printf("  %s: %s (%s)\n", m.name.c_str(), check::to_string(m.verdict).c_str(),
                m.reason.c_str());
  }
  std::printf("  %s\n", v.analysis.c_str());
}

}  // namespace

int run_verify(const VerifyCommandOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  check::VerifyOptions vo = verify_options(options);
  check_support_flags(options.flags);
  if (options.scale && (!(*options.scale > 0.0) || !std::isfinite(*options.scale))) {
    throw InputError("--scale " + format_double(*options.scale), "must be a positive number");
  }
  const fab::LoadedScene loaded = fab::load_for_fabrication(options.scene, options.flags, options.scale);
  if (!options.layout.empty()) {
    vo.shell.face_md =
        fab::face_grain_from_layout(read_text_file(options.layout), options.layout.string(), loaded.scene);
  }
  check::paper_material(loaded.paper, vo.shell);  // bad material values fail here, before any work
  if (options.render) viz::require_display("pass --no-render");
  for (const std::string& view : options.render_views)
    loaded.scene.view(view);  // InputError naming an unknown view
  const fab::SupportOptions placement = fab::resolve_support_options(loaded.scene, options.flags);
  const check::Verification v = check::run_verification(loaded, placement, options.place, vo);

  const std::string stem = loaded.stem();
  OutputSet out(options.output_dir);
  out.replaces("", stem + "_failing_", ".png");
  fab::Json files = fab::Json::array({"verify.json", "verify.md", stem + "_sag.vtu"});
  const viz::FieldMesh mesh = sag_mesh(v);
  out.add_file(stem + "_sag.vtu",
               [&](const std::filesystem::path& p) { viz::write_field_vtu(mesh, p); });
  if (options.render) add_renders(options, v.placement.supported, mesh, stem, out, files);
  fab::Json summary = check::verification_json(loaded, v, vo);
  if (options.times) {
    summary["seconds"] = {
        {"placement", v.placement_seconds},
        {"mesh", v.result.mesh_seconds},
        {"static", v.result.static_seconds},
        {"buckling", v.result.buckling_seconds},
        {"nonlinear", v.result.nonlinear_seconds},
        {"total", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()}};
  }
  summary["files"] = files;
  out.add_text("verify.json", summary.dump(2) + "\n");
  out.add_text("verify.md", check::verification_markdown(loaded, v));
  out.commit();
  std::fputs(out.removed_message().c_str(), stdout);
  print_summary(v, loaded.scene.name, options.output_dir);
  return v.all_verified() ? 0 : 3;
}

}  // namespace papercraft::cli

PAPERCRAFT_COMMAND_ENTRY(verify, papercraft::cli::VerifyCommandOptions, papercraft::cli::run_verify)
