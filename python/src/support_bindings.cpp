// Support placement from Python (fab/fabricate.hpp, §5-6.1): a scene loaded for fabrication, the
// support options resolved from defaults, the scene's settings and keyword overrides (as the
// command line's flags), the greedy search of Eq. 11 and its results as NumPy arrays and dicts,
// the key views' visibility maps (Eq. 7, Fig. 8), and sweeps of settings (experiments/sweep.hpp).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "papercraft/common/errors.hpp"
#include "papercraft/common/format.hpp"
#include "papercraft/experiments/sweep.hpp"
#include "papercraft/fab/fabricate.hpp"
#include "papercraft/fab/support/visibility.hpp"
#include "support_bindings.hpp"

namespace papercraft::python {

namespace {

using fab::LoadedScene;
using fab::SupportOptions;
using fab::SupportOverrides;

// The keyword arguments of every call that places supports: SupportOverrides' fields (the
// command line's flags), with the paper's symbols as aliases (kI, kD, S_min, d_m).
KwargSetters override_setters(SupportOverrides& o) {
  auto real = [](std::optional<double>& field) {
    return [&field](const py::handle& v) { field = v.is_none() ? std::nullopt : std::optional<double>(v.cast<double>()); };
  };
  auto integer = [](std::optional<int>& field) {
    return [&field](const py::handle& v) { field = v.is_none() ? std::nullopt : std::optional<int>(v.cast<int>()); };
  };
  KwargSetters s;
  s["k_visibility"] = s["kI"] = real(o.k_visibility);
  s["k_deformation"] = s["kD"] = real(o.k_deformation);
  s["s_min_m"] = s["S_min"] = real(o.s_min_m);
  s["d_m_m"] = s["d_m"] = real(o.d_m_m);
  s["candidate_spacing_m"] = s["spacing"] = real(o.candidate_spacing_m);
  s["min_margin_m"] = real(o.min_margin_m);
  s["resolution_px"] = integer(o.resolution_px);
  s["max_supports_per_model"] = integer(o.max_supports_per_model);
  s["base"] = [&o](const py::handle& v) { o.base = v.cast<std::string>(); };
  s["fold_rule"] = [&o](const py::handle& v) { o.fold_rule = v.cast<std::string>(); };
  s["paper_type"] = [&o](const py::handle& v) { o.paper_type = v.cast<std::string>(); };
  s["views"] = [&o](const py::handle& v) { o.views = v.cast<std::vector<std::string>>(); };
  s["thicknesses_m"] = [&o](const py::handle& v) { o.thicknesses_m = v.cast<std::vector<double>>(); };
  s["geodesic_distance"] = [&o](const py::handle& v) { o.geodesic_distance = v.cast<bool>(); };
  s["no_pair_step"] = [&o](const py::handle& v) { o.no_pair_step = v.cast<bool>(); };
  s["no_retry"] = [&o](const py::handle& v) { o.no_retry = v.cast<bool>(); };
  s["ring_views"] = [&o](const py::handle& v) { o.ring_views = v.cast<int>(); };
  s["ring_elevation_deg"] = [&o](const py::handle& v) { o.ring_elevation_deg = v.cast<double>(); };
  return s;
}

py::dict model_supports_dict(const fab::ModelSupports& s, const std::string& name) {
  py::dict d;
  d["name"] = name;
  d["status"] = fab::to_string(s.status);
  d["reason"] = s.reason;
  d["chosen"] = ints(s.chosen);
  d["supports"] = s.chosen.size();
  d["visibility"] = s.visibility;
  d["deformation"] = s.deformation;
  d["stability_m"] = s.stability_m;
  d["margin_m"] = s.margin_m;
  d["stable_s"] = s.stable_s;
  d["all_supported"] = s.all_supported;
  d["none_overloaded"] = s.none_overloaded;
  d["unsupported_fraction"] = s.unsupported_fraction;
  d["unsupported_points"] = points3(s.unsupported_points);
  return d;
}

py::dict candidates_dict(const std::vector<fab::Candidate>& pool) {
  std::vector<Eigen::Vector3d> top, bottom;
  std::vector<int> model, face;
  std::vector<double> side, length;
  py::list kind;
  for (const fab::Candidate& c : pool) {
    top.push_back(c.top);
    bottom.push_back(c.bottom);
    model.push_back(c.model);
    face.push_back(c.face);
    side.push_back(c.side_m);
    length.push_back(c.length_m);
    kind.append(fab::to_string(c.kind));
  }
  py::dict d;
  d["kind"] = kind;
  d["model"] = ints(model);
  d["face"] = ints(face);
  d["top"] = points3(top);
  d["bottom"] = points3(bottom);
  d["side_m"] = doubles(side);
  d["length_m"] = doubles(length);
  return d;
}

py::dict steps_dict(const std::vector<fab::SupportStep>& steps) {
  std::vector<int> model, step, candidate;
  std::vector<double> delta_z, visibility, deformation, stability, margin;
  for (const fab::SupportStep& s : steps) {
    model.push_back(s.model);
    step.push_back(s.step);
    candidate.push_back(s.candidate);
    delta_z.push_back(s.delta_z);
    visibility.push_back(s.visibility);
    deformation.push_back(s.deformation);
    stability.push_back(s.stability_m);
    margin.push_back(s.margin_m);
  }
  py::dict d;
  d["model"] = ints(model);
  d["step"] = ints(step);
  d["candidate"] = ints(candidate);
  d["delta_z"] = doubles(delta_z);
  d["visibility"] = doubles(visibility);
  d["deformation"] = doubles(deformation);
  d["stability_m"] = doubles(stability);
  d["margin_m"] = doubles(margin);
  return d;
}

// Fig. 8's maps, as fabricate --visibility-png draws them: each key view the search used, with the
// chosen supports added to the visibility buffers. Per view: the front-most owner of every pixel
// (model index, -1 for background and ground; supports as fab/support/visibility.hpp codes them)
// and model m's colour-coded RGBA image (model black, its supports white).
py::dict visibility_maps(const Placement& p, int model) {
  const LoadedScene& loaded = *p.loaded;
  const SupportOptions& o = p.placed.options;
  const fab::SupportResult& result = p.placed.result;
  if (model < 0 || model >= static_cast<int>(result.models.size())) {
    throw InputError("model " + std::to_string(model),
                     "must be 0.." + std::to_string(static_cast<int>(result.models.size()) - 1));
  }
  std::vector<fab::ViewCamera> views;
  for (const fab::ViewCamera& v : loaded.fab.views) {
    if (o.views.empty() || std::find(o.views.begin(), o.views.end(), v.name) != o.views.end()) views.push_back(v);
  }
  fab::VisibilityOptions vo;
  vo.resolution_px = o.resolution_px;
  std::optional<fab::VisibilityEngine> engine;
  {
    py::gil_scoped_release release;
    engine.emplace(loaded.fab.triangles, loaded.fab.triangle_owner, static_cast<int>(loaded.fab.models.size()),
                   views, vo);
    for (std::size_t m = 0; m < result.models.size(); ++m) {
      for (int id : result.models[m].chosen) {
        engine->add_support(result.candidates[static_cast<std::size_t>(id)].triangles, static_cast<int>(m));
      }
    }
  }
  py::dict out;
  for (int v = 0; v < engine->view_count(); ++v) {
    const auto h = static_cast<py::ssize_t>(engine->height(v));
    const auto w = static_cast<py::ssize_t>(engine->width(v));
    py::array_t<std::int32_t> owners({h, w});
    const std::vector<std::int32_t>& buffer = engine->owners(v);
    std::copy(buffer.begin(), buffer.end(), owners.mutable_data());
    py::array_t<std::uint8_t> rgba({h, w, static_cast<py::ssize_t>(4)});
    const std::vector<std::uint8_t> image = engine->colour_coded(v, model);
    std::copy(image.begin(), image.end(), rgba.mutable_data());
    py::dict d;
    d["owners"] = owners;
    d["rgba"] = rgba;
    out[py::str(views[static_cast<std::size_t>(v)].name)] = d;
  }
  return out;
}

py::dict samples_dict(const Placement& p, int model) {
  const fab::SupportProblem& problem = *p.problem;
  py::dict d;
  d["points"] = points3(problem.sample_points(model));
  d["l_m"] = doubles(problem.sample_reach_m(model));
  d["baseline"] = doubles(problem.sample_baseline(model));
  return d;
}

void bind_options(py::module_& m) {
  py::class_<SupportOptions>(m, "SupportOptions",
                             "Every weight and threshold of the support search (fab/support/supports.hpp).")
      .def(py::init<>())
      .def_readwrite("k_visibility", &SupportOptions::k_visibility)
      .def_readwrite("k_deformation", &SupportOptions::k_deformation)
      .def_readwrite("s_min_m", &SupportOptions::s_min_m)
      .def_readwrite("min_margin_m", &SupportOptions::min_margin_m)
      .def_readwrite("d_m_m", &SupportOptions::d_m_m)
      .def_readwrite("views", &SupportOptions::views)
      .def_readwrite("candidate_spacing_m", &SupportOptions::candidate_spacing_m)
      .def_readwrite("thicknesses_m", &SupportOptions::thicknesses_m)
      .def_readwrite("resolution_px", &SupportOptions::resolution_px)
      .def_readwrite("geodesic_distance", &SupportOptions::geodesic_distance)
      .def_readwrite("fold_supports", &SupportOptions::fold_supports)
      .def_readwrite("max_supports_per_model", &SupportOptions::max_supports_per_model)
      .def_readwrite("pair_when_stuck", &SupportOptions::pair_when_stuck)
      .def_readwrite("retry_failed_first", &SupportOptions::retry_failed_first)
      .def_property(
          "base", [](const SupportOptions& o) { return std::string(fab::to_string(o.base)); },
          [](SupportOptions& o, const std::string& text) { o.base = fab::parse_base(text); })
      .def_property(
          "fold_rule", [](const SupportOptions& o) { return std::string(fab::to_string(o.fold_rule)); },
          [](SupportOptions& o, const std::string& text) { o.fold_rule = fab::parse_fold_rule(text); })
      .def("validate", &SupportOptions::validate)
      .def("to_dict", [](const SupportOptions& o) { return to_python(fab::support_options_json(o)); });
}

void bind_loaded(py::module_& m) {
  py::class_<LoadedScene, std::shared_ptr<LoadedScene>>(
      m, "LoadedScene", "A scene as fabrication sees it: the scene, its paper type, its models (fab/fabricate.hpp).")
      .def_property_readonly("path", [](const LoadedScene& l) { return l.path; })
      .def_property_readonly("scene", [](const LoadedScene& l) { return l.scene; })
      .def_property_readonly("stem", &LoadedScene::stem)
      .def_property_readonly("paper_type", [](const LoadedScene& l) { return l.paper.name; })
      .def_property_readonly("physical_scale", [](const LoadedScene& l) { return l.scene.settings.physical_scale; })
      .def_property_readonly("model_names",
                             [](const LoadedScene& l) {
                               std::vector<std::string> names;
                               for (const auto& model : l.fab.models) names.push_back(model.name);
                               return names;
                             })
      .def_property_readonly("view_names",
                             [](const LoadedScene& l) {
                               std::vector<std::string> names;
                               for (const auto& v : l.fab.views) names.push_back(v.name);
                               return names;
                             })
      .def_property_readonly("ground_components", &LoadedScene::ground_components);
}

void bind_placement(py::module_& m) {
  py::class_<Placement, std::shared_ptr<Placement>>(m, "Placement",
                                                    "Supports placed on a loaded scene (fab::place_supports, §6.1).")
      .def_property_readonly("options", [](const Placement& p) { return p.placed.options; })
      .def_property_readonly("support_count", [](const Placement& p) { return p.placed.support_count(); })
      .def_property_readonly("all_stable", [](const Placement& p) { return p.placed.result.all_stable(); })
      .def_property_readonly("models",
                             [](const Placement& p) {
                               py::list out;
                               const auto& models = p.placed.result.models;
                               for (std::size_t i = 0; i < models.size(); ++i) {
                                 out.append(model_supports_dict(models[i], p.loaded->fab.models[i].name));
                               }
                               return out;
                             })
      .def_property_readonly("candidates", [](const Placement& p) { return candidates_dict(p.placed.result.candidates); })
      .def_property_readonly("steps", [](const Placement& p) { return steps_dict(p.placed.result.steps); })
      .def_property_readonly("support_load_n", [](const Placement& p) { return doubles(p.placed.result.support_load_n); })
      .def_property_readonly("supported_scene", [](const Placement& p) { return p.placed.supported; })
      .def("summary", [](const Placement& p) { return to_python(fab::supports_json(*p.loaded, p.placed)); },
           "supports.json as `fabricate --supports-only --no-times` writes it (without 'files').")
      .def("steps_csv", [](const Placement& p) { return fab::support_steps_csv(p.placed.result, p.loaded->fab, false); })
      .def("candidates_csv", [](const Placement& p) { return fab::candidates_csv(p.placed.result, p.loaded->fab); })
      .def("samples", &samples_dict, py::arg("model"),
           "The §5.3 sample points of a model (physical metres), each one's l_m and its Eq. 6 value before supports.")
      .def("visibility_maps", &visibility_maps, py::arg("model") = 0,
           "Per key view: the owner buffer (h, w) and model m's colour-coded RGBA image (h, w, 4), Fig. 8.");
}

std::shared_ptr<LoadedScene> load_for_fabrication(const std::filesystem::path& path, std::optional<double> scale,
                                                  const py::kwargs& kwargs) {
  const SupportOverrides overrides = overrides_from(kwargs, "load_for_fabrication");
  py::gil_scoped_release release;
  return std::make_shared<LoadedScene>(fab::load_for_fabrication(path, overrides, scale));
}

std::shared_ptr<Placement> place(const std::shared_ptr<LoadedScene>& loaded, const std::optional<SupportOptions>& options,
                                 const py::kwargs& kwargs) {
  const SupportOptions resolved = resolve_options(*loaded, options, kwargs, "place_supports");
  auto p = std::make_shared<Placement>();
  p->loaded = loaded;
  py::gil_scoped_release release;
  p->problem = fab::make_support_problem(*loaded, resolved);
  p->placed = fab::place_supports(*loaded, *p->problem, resolved);
  return p;
}

py::dict sweep(const std::shared_ptr<LoadedScene>& loaded, const std::vector<std::string>& params,
               const std::optional<SupportOptions>& options, const py::kwargs& kwargs) {
  const SupportOptions base = resolve_options(*loaded, options, kwargs, "sweep");
  std::vector<experiments::SweepParameter> parsed;
  for (const std::string& spec : params) parsed.push_back(experiments::parse_sweep_parameter(spec));
  std::string csv;
  std::size_t pools = 0;
  {
    py::gil_scoped_release release;
    const experiments::SweepSettings settings = experiments::expand_sweep(base, std::move(parsed));
    const experiments::SweepResult result = experiments::run_sweep(*loaded, settings);
    csv = experiments::sweep_csv(*loaded, result, false);
    pools = result.pools_built;
  }
  py::dict d;
  d["csv"] = csv;
  d["rows"] = py::list(py::module_::import("csv").attr("DictReader")(py::module_::import("io").attr("StringIO")(csv)));
  d["pools_built"] = pools;
  return d;
}

}  // namespace

SupportOverrides overrides_from(const py::kwargs& kwargs, const std::string& what) {
  SupportOverrides o;
  apply_kwargs(kwargs, override_setters(o), what);
  // One weight alone sets the other (1 - it), so a weight out of range is named as given, before
  // SupportOptions::validate would name the other one.
  for (const auto& [name, value] : {std::pair{"kI", o.k_visibility}, std::pair{"kD", o.k_deformation}}) {
    if (value && !(*value >= 0.0 && *value <= 1.0)) {
      throw InputError(std::string(name) + " " + format_double(*value), "must be in [0, 1] (Eq. 9: kI + kD = 1)");
    }
  }
  return o;
}

SupportOptions resolve_options(const LoadedScene& loaded, const std::optional<SupportOptions>& options,
                               const py::kwargs& kwargs, const std::string& what) {
  if (options) {
    if (!kwargs.empty()) throw py::type_error(what + ": give either options or keyword overrides, not both");
    options->validate();
    return *options;
  }
  return fab::resolve_support_options(loaded.scene, overrides_from(kwargs, what));
}

void bind_supports(py::module_& m) {
  bind_options(m);
  bind_loaded(m);
  bind_placement(m);
  m.def("load_for_fabrication", &load_for_fabrication, py::arg("path"), py::kw_only(), py::arg("scale") = py::none(),
        "A scene file loaded for fabrication (paper type, models, key views; ring views and paper_type as keywords).");
  m.def(
      "resolve_support_options",
      [](const std::shared_ptr<LoadedScene>& loaded, const py::kwargs& kwargs) {
        return fab::resolve_support_options(loaded->scene, overrides_from(kwargs, "resolve_support_options"));
      },
      py::arg("loaded"), "Defaults, then the scene's settings.supports, then the keyword overrides; validated.");
  m.def("place_supports", &place, py::arg("loaded"), py::arg("options") = py::none(),
        "§6.1's greedy search (Eq. 11) on a loaded scene, with a SupportOptions or keyword overrides.");
  m.def("sweep", &sweep, py::arg("loaded"), py::arg("params"), py::arg("options") = py::none(),
        "A grid of settings (NAME=START:STOP:STEP or NAME=V1,V2,...), one row each, as `papercraft sweep`.");
}

}  // namespace papercraft::python
