// The physical check from Python (check/simulation.hpp, check/verify.hpp): supports placed as
// fabrication places them, the shell model of the supported scene and the per-sample comparison
// with D(m) (Eqs. 5-6) and Eq. 4, and the verification as built with a verdict per model. Per-sample
// figures come back as NumPy arrays, the shell model's parts as meshes with their displacements.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "papercraft/check/simulation.hpp"
#include "papercraft/check/verify.hpp"
#include "support_bindings.hpp"

namespace papercraft::python {

namespace {

using check::SimulateOptions;
using check::VerifyOptions;

KwargSetters simulate_setters(SimulateOptions& o) {
  auto optional_real = [](std::optional<double>& field) {
    return [&field](const py::handle& v) { field = v.is_none() ? std::nullopt : std::optional<double>(v.cast<double>()); };
  };
  KwargSetters s;
  s["mesh_size_m"] = [&o](const py::handle& v) { o.mesh_size_m = v.cast<double>(); };
  s["support_mesh_factor"] = [&o](const py::handle& v) { o.support_mesh_factor = v.cast<double>(); };
  s["buckling"] = [&o](const py::handle& v) { o.buckling = v.cast<bool>(); };
  s["buckling_variants"] = [&o](const py::handle& v) { o.buckling_variants = v.cast<bool>(); };
  s["buckling_mesh_factor"] = [&o](const py::handle& v) { o.buckling_mesh_factor = v.cast<double>(); };
  s["ground"] = [&o](const py::handle& v) { o.ground = check::parse_ground_hold(v.cast<std::string>()); };
  s["glue_component_seams"] = [&o](const py::handle& v) { o.glue_component_seams = v.cast<bool>(); };
  s["nonlinear"] = [&o](const py::handle& v) { o.nonlinear = v.cast<bool>(); };
  s["isotropic"] = [&o](const py::handle& v) { o.isotropic = v.cast<bool>(); };
  s["young_modulus_pa"] = optional_real(o.young_modulus_pa);
  s["poisson_ratio"] = optional_real(o.poisson_ratio);
  s["thickness_m"] = optional_real(o.thickness_m);
  s["show_progress"] = [&o](const py::handle& v) { o.show_progress = v.cast<bool>(); };
  return s;
}

// The §5.3 samples of the comparison, one array per column of deformation.csv.
py::dict rows_dict(const std::vector<check::DeformationRow>& rows) {
  std::vector<int> model, sample, nearest;
  std::vector<Eigen::Vector3d> position;
  std::vector<double> tilt, sag, displacement, sag_nl, distance, l_m, eq4, d_supports, d_fold, d_d, clamp, eq4_clamp;
  py::list component;
  for (const check::DeformationRow& r : rows) {
    model.push_back(r.model);
    sample.push_back(r.sample);
    nearest.push_back(r.nearest_support);
    position.push_back(r.position);
    tilt.push_back(r.tilt_deg);
    sag.push_back(r.shell_sag_m);
    displacement.push_back(r.shell_displacement_m);
    sag_nl.push_back(r.shell_sag_nonlinear_m);
    distance.push_back(r.support_distance_m);
    l_m.push_back(r.l_m);
    eq4.push_back(r.eq4_sag_m);
    d_supports.push_back(r.d_d_supports);
    d_fold.push_back(r.d_d_fold);
    d_d.push_back(r.d_d);
    clamp.push_back(r.clamp_distance_m);
    eq4_clamp.push_back(r.eq4_clamp_sag_m);
    component.append(r.component);
  }
  py::dict d;
  d["model"] = ints(model);
  d["component"] = component;
  d["sample"] = ints(sample);
  d["position"] = points3(position);
  d["tilt_deg"] = doubles(tilt);
  d["shell_sag_m"] = doubles(sag);
  d["shell_displacement_m"] = doubles(displacement);
  d["shell_sag_nonlinear_m"] = doubles(sag_nl);
  d["support_distance_m"] = doubles(distance);
  d["nearest_support"] = ints(nearest);
  d["l_m"] = doubles(l_m);
  d["eq4_sag_m"] = doubles(eq4);
  d["d_d_supports"] = doubles(d_supports);
  d["d_d_fold"] = doubles(d_fold);
  d["d_d"] = doubles(d_d);
  d["clamp_distance_m"] = doubles(clamp);
  d["eq4_clamp_sag_m"] = doubles(eq4_clamp);
  return d;
}

// Each part of the shell model: its mesh (physical metres) and the linear static displacement of
// its nodes.
py::list parts_list(const check::SimulationResult& r) {
  py::list out;
  for (const check::SimPart& part : r.parts) {
    const sim::fem::TriangleMesh& mesh = part.mesh.mesh;
    const int first = r.model.part(part.part).first_node;
    std::vector<Eigen::Vector3d> u;
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
      const std::size_t node = static_cast<std::size_t>(first) + v;
      u.push_back(node < r.statics.displacements_m.size() ? r.statics.displacements_m[node] : Eigen::Vector3d::Zero());
    }
    py::array_t<int> triangles({static_cast<py::ssize_t>(mesh.triangles.size()), static_cast<py::ssize_t>(3)});
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      for (int k = 0; k < 3; ++k) triangles.mutable_at(static_cast<py::ssize_t>(t), k) = mesh.triangles[t][static_cast<std::size_t>(k)];
    }
    py::dict d;
    d["component"] = part.component;
    d["support"] = part.support;
    d["vertices"] = points3(mesh.vertices);
    d["triangles"] = triangles;
    d["displacements_m"] = points3(u);
    out.append(d);
  }
  return out;
}

struct SimulationHandle {
  std::shared_ptr<fab::LoadedScene> loaded;
  SimulateOptions options;
  check::Simulation simulation;
};

struct VerificationHandle {
  std::shared_ptr<fab::LoadedScene> loaded;
  VerifyOptions options;
  check::Verification verification;
};

py::dict model_check_dict(const check::ModelCheck& c) {
  py::dict d;
  d["name"] = c.name;
  d["verdict"] = check::to_string(c.verdict);
  py::list failures;
  for (const check::Verdict v : c.failures) failures.append(check::to_string(v));
  d["failures"] = failures;
  d["reason"] = c.reason;
  d["largest_sag_m"] = c.largest_sag_m;
  d["linear_largest_sag_m"] = c.linear_largest_sag_m;
  d["samples"] = c.samples;
  d["samples_over_d_m"] = c.samples_over_d_m;
  d["lowest_buckling_factor"] = c.lowest_buckling_factor;
  d["support_polygon_margin_m"] = c.support_polygon_margin_m;
  d["centre_of_mass"] = c.centre_of_mass;
  return d;
}

py::dict support_check_dict(const check::SupportCheck& s) {
  py::dict d;
  d["name"] = s.name;
  d["model"] = s.model;
  d["kind"] = s.kind;
  d["load_n"] = s.load_n;
  d["critical_load_n"] = s.critical_load_n;
  d["buckling_factor"] = s.buckling_factor;
  d["mode"] = s.mode;
  d["status"] = s.status;
  return d;
}

std::shared_ptr<SimulationHandle> simulate(const std::shared_ptr<fab::LoadedScene>& loaded,
                                           const std::optional<fab::SupportOptions>& placement, bool as_is,
                                           const py::kwargs& kwargs) {
  auto h = std::make_shared<SimulationHandle>();
  h->loaded = loaded;
  apply_kwargs(kwargs, simulate_setters(h->options), "simulate");
  h->options.validate();
  const fab::SupportOptions options = resolve_options(*loaded, placement, py::kwargs(), "simulate");
  py::gil_scoped_release release;
  h->simulation = check::run_simulation(*loaded, options, as_is, h->options);
  return h;
}

std::shared_ptr<VerificationHandle> verify(const std::shared_ptr<fab::LoadedScene>& loaded,
                                           const std::optional<fab::SupportOptions>& placement, bool place,
                                           const std::string& nonlinear, double min_buckling_factor,
                                           const py::kwargs& kwargs) {
  auto h = std::make_shared<VerificationHandle>();
  h->loaded = loaded;
  apply_kwargs(kwargs, simulate_setters(h->options.shell), "verify");
  h->options.nonlinear = check::parse_nonlinear_mode(nonlinear);
  h->options.min_buckling_factor = min_buckling_factor;
  h->options.validate();
  const fab::SupportOptions options = resolve_options(*loaded, placement, py::kwargs(), "verify");
  py::gil_scoped_release release;
  h->verification = check::run_verification(*loaded, options, place, h->options);
  return h;
}

void bind_simulation(py::module_& m) {
  py::class_<SimulationHandle, std::shared_ptr<SimulationHandle>>(
      m, "Simulation", "The shell model of a supported scene and its comparison with D(m) (check::run_simulation).")
      .def_property_readonly("samples", [](const SimulationHandle& h) { return rows_dict(h.simulation.rows); },
                             "Per §5.3 sample: position, shell sag, Eq. 4's sag, l_m, d_D (Eq. 6), ... as arrays.")
      .def_property_readonly("parts", [](const SimulationHandle& h) { return parts_list(h.simulation.result); })
      .def_property_readonly("largest_sag_m", [](const SimulationHandle& h) { return h.simulation.result.largest_sag.value_m; })
      .def_property_readonly("support_count", [](const SimulationHandle& h) { return h.simulation.placed.support_count(); })
      .def("summary", [](const SimulationHandle& h) {
        return to_python(check::simulation_json(*h.loaded, h.simulation, h.options));
      }, "simulate.json (without 'seconds' and 'files') as a dict.")
      .def("deformation_csv", [](const SimulationHandle& h) { return check::deformation_csv(h.simulation.rows); });
  m.def("simulate", &simulate, py::arg("loaded"), py::arg("placement") = py::none(), py::kw_only(),
        py::arg("as_is") = false,
        "Places supports (SupportOptions `placement`, default the scene's), solves the shell model under self-weight "
        "and compares it with D(m) per sample; SimulateOptions fields as keywords (mesh_size_m, buckling, ...).");
}

void bind_verification(py::module_& m) {
  py::class_<VerificationHandle, std::shared_ptr<VerificationHandle>>(
      m, "Verification", "A supported scene verified as built, a verdict per model (check::run_verification).")
      .def_property_readonly("all_verified", [](const VerificationHandle& h) { return h.verification.all_verified(); })
      .def_property_readonly("models",
                             [](const VerificationHandle& h) {
                               py::list out;
                               for (const auto& c : h.verification.models) out.append(model_check_dict(c));
                               return out;
                             })
      .def_property_readonly("supports",
                             [](const VerificationHandle& h) {
                               py::list out;
                               for (const auto& s : h.verification.supports) out.append(support_check_dict(s));
                               return out;
                             })
      .def_property_readonly("samples", [](const VerificationHandle& h) { return rows_dict(h.verification.rows); })
      .def_property_readonly("samples_over_d_m", [](const VerificationHandle& h) { return h.verification.samples_over_d_m; })
      .def_property_readonly("failing", [](const VerificationHandle& h) { return doubles(h.verification.failing); },
                             "Per shell-model node: 0, or the verdict code of what fails there.")
      .def_property_readonly("parts", [](const VerificationHandle& h) { return parts_list(h.verification.result); })
      .def("summary", [](const VerificationHandle& h) {
        return to_python(check::verification_json(*h.loaded, h.verification, h.options));
      }, "verify.json (without 'seconds' and 'files') as a dict.")
      .def("markdown", [](const VerificationHandle& h) { return check::verification_markdown(*h.loaded, h.verification); });
  m.def("verify", &verify, py::arg("loaded"), py::arg("placement") = py::none(), py::kw_only(), py::arg("place") = true,
        py::arg("nonlinear") = "auto", py::arg("min_buckling_factor") = 1.0,
        "Verifies a scene as built: supports placed first (place=True) or the scene's own support components; "
        "SimulateOptions fields as keywords.");
}

}  // namespace

void bind_check(py::module_& m) {
  bind_simulation(m);
  bind_verification(m);
}

}  // namespace papercraft::python
