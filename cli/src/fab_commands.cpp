#include "fab_commands.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/files.hpp"
#include "papercraft/common/progress.hpp"
#include "papercraft/fab/fab_scene.hpp"
#include "papercraft/fab/fabrication.hpp"
#include "papercraft/fab/sheet_output.hpp"
#include "papercraft/fab/support_components.hpp"
#include "papercraft/fab/supports.hpp"
#include "papercraft/fab/visibility.hpp"
#include "papercraft/model/scene_io.hpp"
#include "papercraft/sim/paper_type.hpp"
#include "papercraft/viz/render.hpp"

namespace papercraft::cli {
namespace {

using json = nlohmann::ordered_json;
using fab::Candidate;
using fab::ModelSupports;
using fab::SupportOptions;
using fab::SupportResult;

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

std::string stem_of(const std::filesystem::path& scene) {
  std::string stem = scene.stem().string();
  return stem.empty() ? "scene" : stem;
}

// Defaults, then the scene's settings.supports, then the flags (the most specific wins).
SupportOptions resolve_options(const model::Scene& scene, const SupportFlags& flags) {
  SupportOptions o = fab::apply_scene_settings(scene.settings.supports);
  if (flags.k_visibility) o.k_visibility = *flags.k_visibility;
  if (flags.k_deformation) o.k_deformation = *flags.k_deformation;
  if (flags.k_visibility && !flags.k_deformation) o.k_deformation = 1.0 - *flags.k_visibility;
  if (flags.k_deformation && !flags.k_visibility) o.k_visibility = 1.0 - *flags.k_deformation;
  if (flags.s_min_m) o.s_min_m = *flags.s_min_m;
  if (flags.min_margin_m) o.min_margin_m = *flags.min_margin_m;
  if (!flags.base.empty()) o.base = fab::parse_base(flags.base);
  if (flags.d_m_m) o.d_m_m = *flags.d_m_m;
  if (flags.candidate_spacing_m) o.candidate_spacing_m = *flags.candidate_spacing_m;
  if (!flags.views.empty()) o.views = flags.views;
  if (!flags.thicknesses_m.empty()) o.thicknesses_m = flags.thicknesses_m;
  if (flags.resolution_px) o.resolution_px = *flags.resolution_px;
  if (flags.geodesic_distance) o.geodesic_distance = true;
  if (flags.max_supports_per_model) o.max_supports_per_model = *flags.max_supports_per_model;
  if (flags.no_pair_step) o.pair_when_stuck = false;
  if (flags.no_retry) o.retry_failed_first = false;
  o.validate();
  return o;
}

// The scene, its paper and its fabrication view, with any ring views added to both the
// fabrication view (physical units) and the scene (model units, so renders can use them).
struct Loaded {
  model::Scene scene;
  sim::PaperType paper;
  fab::FabScene fab;
};

std::unique_ptr<Loaded> load(const std::filesystem::path& path, const SupportFlags& flags,
                             std::optional<double> scale = std::nullopt) {
  auto out = std::make_unique<Loaded>();
  out->scene = model::load_scene(path);
  if (scale) out->scene.settings.physical_scale = *scale;  // fabricate --scale: the printed size
  if (flags.paper_type.empty()) {
    out->paper = sim::resolve_scene_paper_type(out->scene.settings.paper_type, path);
  } else {
    // --paper-type: a name, or a file taken from the working directory (a calibrated type);
    // the supported scene written out names it by absolute path so it resolves from anywhere.
    out->paper = sim::resolve_paper_type(flags.paper_type);
    const bool is_file = flags.paper_type.find('/') != std::string::npos ||
                         std::filesystem::path(flags.paper_type).extension() == ".json";
    out->scene.settings.paper_type =
        is_file ? std::filesystem::absolute(flags.paper_type).lexically_normal().string() : flags.paper_type;
  }
  try {
    out->fab = fab::build_fab_scene(out->scene, out->paper.grammage_kg_m2.value);
  } catch (const InputError& e) {
    throw e.within(path.string());
  }
  if (flags.ring_views > 0) {
    for (const fab::ViewCamera& v : fab::ring_views(out->fab, flags.ring_views, flags.ring_elevation_deg)) {
      if (out->scene.views.end() != std::find_if(out->scene.views.begin(), out->scene.views.end(),
                                                 [&](const model::Camera& c) { return c.name == v.name; })) {
        throw InputError(path.string(), "already has a view named '" + v.name + "' (--ring-views names its views so)");
      }
      out->fab.views.push_back(v);
      model::Camera c;
      c.name = v.name;
      c.eye = v.eye / out->fab.physical_scale;
      c.target = v.target / out->fab.physical_scale;
      c.up = v.up;
      c.vertical_fov_deg = v.vertical_fov_deg;
      c.width_px = v.width_px;
      c.height_px = v.height_px;
      out->scene.views.push_back(c);
    }
  }
  return out;
}

json options_json(const SupportOptions& o) {
  return {{"k_visibility", o.k_visibility},
          {"k_deformation", o.k_deformation},
          {"s_min_m", o.s_min_m},
          {"min_margin_m", o.uses_margin() ? json(o.min_margin_m) : json(nullptr)},
          {"base", fab::to_string(o.base)},
          {"d_m_m", o.d_m_m},
          {"views", o.views},
          {"candidate_spacing_m", o.candidate_spacing_m},
          {"thicknesses_m", o.thicknesses_m},
          {"resolution_px", o.resolution_px},
          {"geodesic_distance", o.geodesic_distance},
          {"steep_deg", o.steep_deg},
          {"tab_max_height_m", o.tab_max_height_m},
          {"tab_max_mass_kg", o.tab_max_mass_kg},
          {"load_safety_factor", o.load_safety_factor},
          {"max_supports_per_model", o.max_supports_per_model},
          {"pair_when_stuck", o.pair_when_stuck},
          {"retry_failed_first", o.retry_failed_first}};
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string steps_csv(const SupportResult& r, const fab::FabScene& fab, bool times) {
  std::ostringstream out;
  out << "model,step,candidate,kind,delta_z,visibility,deformation,stability_m,margin_m,seconds\n";
  for (const fab::SupportStep& s : r.steps) {
    out << csv_field(fab.models[static_cast<std::size_t>(s.model)].name) << ',' << s.step << ',' << s.candidate << ','
        << fab::to_string(r.candidates[static_cast<std::size_t>(s.candidate)].kind) << ',' << format_double(s.delta_z)
        << ',' << format_double(s.visibility) << ',' << format_double(s.deformation) << ','
        << format_double(s.stability_m) << ',' << format_double(s.margin_m) << ',' << format_double(times ? s.seconds : 0.0) << '\n';
  }
  return out.str();
}

std::string candidates_csv(const SupportResult& r, const fab::FabScene& fab) {
  std::vector<int> chosen_step(r.candidates.size(), 0);
  for (const ModelSupports& m : r.models) {
    for (std::size_t k = 0; k < m.chosen.size(); ++k) chosen_step[static_cast<std::size_t>(m.chosen[k])] = static_cast<int>(k + 1);
  }
  std::ostringstream out;
  out << "id,model,kind,face,top_x_m,top_y_m,top_z_m,bottom_x_m,bottom_y_m,bottom_z_m,side_m,length_m,chosen_step\n";
  for (const Candidate& c : r.candidates) {
    out << c.id << ',' << csv_field(fab.models[static_cast<std::size_t>(c.model)].name) << ',' << fab::to_string(c.kind)
        << ',' << c.face;
    for (const Eigen::Vector3d& p : {c.top, c.bottom}) {
      out << ',' << format_double(p.x()) << ',' << format_double(p.y()) << ',' << format_double(p.z());
    }
    out << ',' << format_double(c.side_m) << ',' << format_double(c.length_m) << ','
        << chosen_step[static_cast<std::size_t>(c.id)] << '\n';
  }
  return out.str();
}

json result_json(const SupportResult& r, const fab::FabScene& fab, const std::vector<fab::AddedSupport>& added,
                 const SupportOptions& options, const sim::PaperType& paper) {
  std::map<int, const fab::AddedSupport*> by_candidate;
  for (const fab::AddedSupport& a : added) by_candidate[a.candidate] = &a;
  std::map<Candidate::Kind, std::size_t> kinds;
  for (const Candidate& c : r.candidates) ++kinds[c.kind];
  json pool = json::object();
  for (const auto& [kind, n] : kinds) pool[fab::to_string(kind)] = n;
  json models = json::array();
  for (std::size_t m = 0; m < r.models.size(); ++m) {
    const ModelSupports& s = r.models[m];
    json supports = json::array();
    for (int id : s.chosen) {
      const Candidate& c = r.candidates[static_cast<std::size_t>(id)];
      json j = {{"candidate", id},
                {"kind", fab::to_string(c.kind)},
                {"top_m", vec(c.top)},
                {"bottom_m", vec(c.bottom)},
                {"side_m", c.side_m},
                {"length_m", c.length_m},
                {"load_n", r.support_load_n[static_cast<std::size_t>(id)]}};
      const double critical = r.support_critical_n[static_cast<std::size_t>(id)];
      j["critical_load_n"] = std::isfinite(critical) ? json(critical) : json(nullptr);
      if (const auto it = by_candidate.find(id); it != by_candidate.end()) {
        j["component"] = it->second->component.empty() ? json(nullptr) : json(it->second->component);
        j["attached_to"] = it->second->attached_to;
        j["stands_on"] = it->second->stands_on.empty() ? json(nullptr) : json(it->second->stands_on);
      }
      supports.push_back(j);
    }
    models.push_back({{"model", fab.models[m].name},
                      {"status", fab::to_string(s.status)},
                      {"reason", s.reason},
                      {"mass_kg", fab.models[m].mass_kg},
                      {"visibility", s.visibility},
                      {"deformation", s.deformation},
                      {"stability_m", std::isfinite(s.stability_m) ? json(s.stability_m) : json(nullptr)},
                      {"support_polygon_margin_m", std::isfinite(s.margin_m) ? json(s.margin_m) : json(nullptr)},
                      {"stable_s", s.stable_s},
                      {"all_supported", s.all_supported},
                      {"none_overloaded", s.none_overloaded},
                      {"pair_steps", s.pair_steps},
                      {"candidates_lost_to_others", s.candidates_lost_to_others},
                      {"unsupported_fraction", s.unsupported_fraction},
                      {"unsupported_points_m", [&] {
                         json points = json::array();
                         for (const Eigen::Vector3d& p : s.unsupported_points) points.push_back(vec(p));
                         return points;
                       }()},
                      {"supports", supports}});
  }
  return {{"format", "papercraft3d-supports"},
          {"version", 1},
          {"scene", fab.scene ? fab.scene->name : ""},
          {"paper", {{"name", paper.name}, {"young_modulus_bending_pa", paper.young_modulus_bending_pa.value}}},
          {"physical_scale", fab.physical_scale},
          {"options", options_json(options)},
          {"candidates", r.candidates.size()},
          {"candidate_kinds", pool},
          {"discarded_through_models", r.discarded_through_models},
          {"search_passes", r.passes},
          {"model_order", [&] {
             json names = json::array();
             for (int m : r.model_order) names.push_back(fab.models[static_cast<std::size_t>(m)].name);
             return names;
           }()},
          {"all_stable", r.all_stable()},
          {"models", models}};
}

void print_result(const SupportResult& r, const fab::FabScene& fab) {
  for (std::size_t m = 0; m < r.models.size(); ++m) {
    const ModelSupports& s = r.models[m];
    std::printf("  %-28s %-19s %2zu supports  I %.4f  D %+.4f  S %.4f m  margin %+.4f m\n",
                fab.models[m].name.c_str(), fab::to_string(s.status), s.chosen.size(), s.visibility, s.deformation,
                s.stability_m, s.margin_m);
    if (!s.reason.empty()) std::printf("      %s\n", s.reason.c_str());
  }
}

// --- sweep parameters ----------------------------------------------------------------------------

struct SweepParam {
  std::string name;
  std::vector<double> values;
};

const std::vector<std::string>& sweep_names() {
  static const std::vector<std::string> names{"kI", "kD", "S_min", "min_margin", "d_m", "spacing", "resolution", "max_supports"};
  return names;
}

double parse_number(const std::string& text, const std::string& where) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || !std::isfinite(v)) throw InputError(where, "'" + text + "' is not a number");
  return v;
}

SweepParam parse_param(const std::string& spec) {
  const std::string where = "--param '" + spec + "'";
  const std::size_t eq = spec.find('=');
  if (eq == std::string::npos) throw InputError(where, "must be NAME=START:STOP:STEP or NAME=V1,V2,...");
  SweepParam p;
  p.name = spec.substr(0, eq);
  const auto& names = sweep_names();
  if (std::find(names.begin(), names.end(), p.name) == names.end()) {
    std::string known;
    for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    throw InputError(where, "'" + p.name + "' is not a sweepable setting (known: " + known + ")");
  }
  const std::string range = spec.substr(eq + 1);
  if (std::count(range.begin(), range.end(), ':') == 2) {
    const std::size_t a = range.find(':'), b = range.find(':', a + 1);
    const double start = parse_number(range.substr(0, a), where);
    const double stop = parse_number(range.substr(a + 1, b - a - 1), where);
    const double step = parse_number(range.substr(b + 1), where);
    if (!(step > 0.0)) throw InputError(where, "the step must be positive");
    if (stop < start) throw InputError(where, "STOP is below START");
    const double count = std::floor((stop - start) / step + 1e-9) + 1.0;
    if (count > 10000) throw InputError(where, "gives more than 10000 values");
    for (int k = 0; k < static_cast<int>(count); ++k) {
      // Rounded to 12 digits so 0:1:0.1 gives 0.3, not 0.30000000000000004.
      const double v = start + k * step;
      p.values.push_back(std::round(v * 1e12) / 1e12);
    }
  } else {
    std::stringstream list(range);
    std::string item;
    while (std::getline(list, item, ',')) p.values.push_back(parse_number(item, where));
  }
  if (p.values.empty()) throw InputError(where, "gives no values");
  return p;
}

// The text files the rest of `fabricate` writes beside the sheets (write_fabrication), and its
// summary, written last.
const char* const kFabricationTexts[] = {"layout.json", "guides.json", "assembly.md", "assembly.json"};
constexpr const char* kFabricationSummary = "fabricate.json";

// The rest of `fabricate` (§6.2-6.4) on the supported scene: staged into `out` with the supports' files.
void write_fabrication(const FabricateOptions& options, const Loaded& loaded, const SupportResult& result,
                       const std::vector<fab::AddedSupport>& added, const model::Scene& supported,
                       fab::FabricationSettings settings, double support_seconds, const json& support_files, OutputSet& out) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::string> ground;
  for (std::size_t i = 0; i < loaded.scene.components().size(); ++i) {
    if (loaded.fab.ground_component[i]) ground.push_back(loaded.scene.components()[i].name);
  }
  std::vector<fab::AssemblySupport> supports;
  for (const fab::AddedSupport& a : added) {
    if (a.component.empty()) continue;  // a tab support extends its model's own face
    supports.push_back({a.component, result.candidates[static_cast<std::size_t>(a.candidate)].kind == Candidate::Kind::Curvature});
  }
  settings.scale = supported.settings.physical_scale;
  fab::Fabrication f;
  try {
    f = fab::fabricate_supported_scene(supported, ground, supports, settings);
  } catch (const InputError& e) {
    throw e.within(options.scene.string());
  }
  const std::string stem = stem_of(options.scene);
  json files = support_files;
  out.add_text("layout.json", fab::layout_to_json(f.unfolding, f.layout, options.scene.filename().string()));
  out.add_text("guides.json", fab::guides_to_json(f.unfolding, f.guides));
  out.add_text("assembly.md", fab::assembly_to_markdown(f.order, "'" + supported.name + "' (" + options.scene.filename().string() + ")"));
  out.add_text("assembly.json", fab::assembly_to_json(f.order));
  for (const char* name : kFabricationTexts) files.push_back(name);
  const auto write_start = std::chrono::steady_clock::now();
  const fab::SheetOutputFiles written = fab::write_sheets_in_parallel(f.sheets, out);
  const double write_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - write_start).count();
  for (const auto* list : {&written.png, &written.svg}) {
    for (const std::string& name : *list) files.push_back(name);
  }
  if (!written.pdf.empty()) files.push_back(written.pdf);
  files.push_back(kFabricationSummary);

  std::size_t faces = 0, cut_sides = 0, support_count = 0;
  for (const fab::Piece& p : f.unfolding.pieces) {
    faces += p.faces.size();
    cut_sides += p.cut_edges.size();
  }
  for (const ModelSupports& m : result.models) support_count += m.chosen.size();
  const fab::GuideStats& g = f.guides.stats;
  json sheets = json::array();
  for (int s = 0; s < f.layout.sheet_count; ++s) {
    json pieces = json::array();
    for (int p : f.layout.sheets[static_cast<std::size_t>(s)]) pieces.push_back(fab::piece_label(p));
    sheets.push_back({{"name", fab::sheet_name(s)}, {"pieces", pieces}});
  }
  json summary = {
      {"format", "papercraft3d-fabricate"},
      {"version", 1},
      {"scene", supported.name},
      {"source", options.scene.filename().string()},
      {"scale", f.unfolding.scale},
      {"paper", {{"name", settings.sheet.paper.name}, {"width_mm", settings.sheet.paper.width_mm},
                 {"height_mm", settings.sheet.paper.height_mm}, {"margin_mm", settings.sheet.margin_mm},
                 {"spacing_mm", settings.sheet.spacing_mm}}},
      {"layout", {{"margin_mm", f.layout_spec.margin_mm}, {"spacing_mm", f.layout_spec.spacing_mm},
                  {"packing", f.layout.heuristic}}},
      {"supports", {{"placed", support_count}, {"components", supports.size()}, {"all_stable", result.all_stable()}}},
      {"pieces", f.unfolding.pieces.size()},
      {"faces", faces},
      {"cut_edges", cut_sides / 2},
      {"sheet_count", f.layout.sheet_count},
      {"sheets", sheets},
      {"piece_area_mm2", f.unfolding.total_area_mm2()},
      {"paper_use", f.layout.paper_use(f.unfolding)},
      {"guides", {{"pairs", f.guides.pair_count()}, {"tape_pairs", g.tape_pairs}, {"cut_edge_pairs", g.cut_edge_pairs},
                  {"scene_tape_pairs", g.scene_tape_pairs}, {"pin_pairs", g.pin_pairs}, {"fold_pairs", g.fold_pairs},
                  {"textures_transferred", g.textures_transferred}, {"skipped_folds", f.guides.skipped_folds.size()},
                  {"skipped_relations", f.guides.skipped_relations.size()}}},
      {"steps", f.order.steps.size()},
      {"models", f.order.models.size()},
      {"files", files}};
  if (options.times) {
    const double total = support_seconds + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    summary["seconds"] = {{"supports", support_seconds}, {"unfold", f.seconds.unfold}, {"layout", f.seconds.layout},
                          {"guides", f.seconds.guides}, {"sheets", f.seconds.sheets}, {"write_sheets", write_seconds},
                          {"order", f.seconds.order}, {"total", total}};
  }
  out.add_text(kFabricationSummary, summary.dump(2) + "\n");
  std::printf("unfolded at scale %g: %zu pieces on %d %s sheets (paper use %.1f %%), %d guide pairs, %zu assembly steps\n",
              f.unfolding.scale, f.unfolding.pieces.size(), f.layout.sheet_count, settings.sheet.paper.name.c_str(),
              100.0 * f.layout.paper_use(f.unfolding), f.guides.pair_count(), f.order.steps.size());
}

}  // namespace

int run_fabricate(const FabricateOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  // The sheet settings are checked before any work.
  fab::FabricationSettings sheet_settings;
  if (options.scale && (!(*options.scale > 0.0) || !std::isfinite(*options.scale))) {
    throw InputError("--scale " + format_double(*options.scale), "must be a positive number");
  }
  if (!options.supports_only) {
    sheet_settings.sheet.paper = fab::parse_paper(options.paper);
    sheet_settings.sheet.margin_mm = options.margin_mm;
    sheet_settings.sheet.spacing_mm = options.spacing_mm;
    (void)fab::guided_printable_area(sheet_settings);
  }
  const std::unique_ptr<Loaded> loaded = load(options.scene, options.flags, options.scale);
  const SupportOptions support_options = resolve_options(loaded->scene, options.flags);
  if (options.render && !viz::display_available()) {
    throw InputError("render", "no X display (DISPLAY is not set): Debian's VTK renders only through X; run under "
                               "`xvfb-run -a`, or pass --no-render");
  }
  const std::string stem = stem_of(options.scene);
  fab::SupportResult result;
  {
    const fab::SupportProblem problem(loaded->fab, loaded->paper, support_options);
    result = problem.solve();
  }
  model::Scene supported = loaded->scene;
  const std::vector<fab::AddedSupport> added = fab::add_supports_to_scene(supported, loaded->fab, result, loaded->paper.thickness_m.value);

  OutputSet out(options.output_dir);
  // Files an earlier run into the same directory may have left that this one would not replace:
  // renders of views or models the scene no longer has, sheets beyond this run's, and, for
  // supports alone, the fabrication files of an earlier full run (made for other supports).
  // They are removed at commit.
  out.replaces("", stem + "_supported_", ".png");
  out.replaces("visibility", "model_", ".png");
  // A full run writes these again (more or fewer sheets, though); with supports alone they go.
  out.replaces("", [](const std::string& file) {
    return fab::is_sheet_file_name(file) ||
           std::find(std::begin(kFabricationTexts), std::end(kFabricationTexts), file) != std::end(kFabricationTexts) ||
           file == kFabricationSummary;
  });
  json summary = result_json(result, loaded->fab, added, support_options, loaded->paper);
  if (options.times) summary["seconds"] = {{"setup", result.seconds_setup}, {"total", result.seconds_total}};
  json files = json::array({"supports.json", "support_steps.csv", "candidates.csv", stem + "_supported.json"});
  out.add_text("support_steps.csv", steps_csv(result, loaded->fab, options.times));
  out.add_text("candidates.csv", candidates_csv(result, loaded->fab));
  out.add_text(stem + "_supported.json", model::serialize_scene(supported));
  if (options.render) {
    viz::RenderOptions render_options;
    render_options.width_px = options.width_px;
    render_options.height_px = options.height_px;
    Progress progress("rendering key views", supported.views.size());
    for (std::size_t v = 0; v < supported.views.size(); ++v) {
      const viz::Image image = viz::render(supported, supported.views[v], render_options);
      const std::string name = stem + "_supported_" + supported.views[v].name + ".png";
      out.add_file(name, [&](const std::filesystem::path& p) { viz::write_png(image, p); });
      files.push_back(name);
      progress.update(v + 1);
    }
    progress.finish();
  }
  if (options.visibility_png) {
    // Fig. 8: each model black, its supports white, from every key view the search used.
    std::vector<fab::ViewCamera> views;
    for (const fab::ViewCamera& v : loaded->fab.views) {
      if (support_options.views.empty() ||
          std::find(support_options.views.begin(), support_options.views.end(), v.name) != support_options.views.end()) {
        views.push_back(v);
      }
    }
    fab::VisibilityOptions vo;
    vo.resolution_px = support_options.resolution_px;
    fab::VisibilityEngine engine(loaded->fab.triangles, loaded->fab.triangle_owner,
                                 static_cast<int>(loaded->fab.models.size()), views, vo);
    for (std::size_t m = 0; m < result.models.size(); ++m) {
      for (int id : result.models[m].chosen) {
        engine.add_support(result.candidates[static_cast<std::size_t>(id)].triangles, static_cast<int>(m));
      }
    }
    for (std::size_t m = 0; m < result.models.size(); ++m) {
      for (int v = 0; v < engine.view_count(); ++v) {
        const std::string name = "visibility/model_" + std::to_string(m + 1) + "_" + views[static_cast<std::size_t>(v)].name + ".png";
        out.add_file(name, [&](const std::filesystem::path& p) {
          fab::write_colour_coded_png(p, engine, v, static_cast<int>(m));
        });
        files.push_back(name);
      }
    }
  }
  summary["files"] = files;
  out.add_text("supports.json", summary.dump(2) + "\n");
  const double support_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (!options.supports_only) {
    write_fabrication(options, *loaded, result, added, supported, sheet_settings, support_seconds, files, out);
  }
  out.commit();
  std::size_t total = 0;
  for (const ModelSupports& m : result.models) total += m.chosen.size();
  std::printf("placed %zu supports on %zu models of '%s' (%zu candidates, %.2f s) -> %s\n", total,
              result.models.size(), loaded->scene.name.c_str(), result.candidates.size(), result.seconds_total,
              options.output_dir.string().c_str());
  std::fputs(out.removed_message().c_str(), stdout);
  print_result(result, loaded->fab);
  return result.all_stable() ? 0 : 3;
}

int run_sweep(const SweepOptions& options) {
  if (options.params.empty()) throw InputError("sweep", "needs at least one --param NAME=START:STOP:STEP");
  std::vector<SweepParam> params;
  for (const std::string& spec : options.params) {
    SweepParam p = parse_param(spec);
    for (const SweepParam& q : params) {
      if (q.name == p.name) throw InputError("--param " + p.name, "is given twice");
    }
    params.push_back(std::move(p));
  }
  const std::unique_ptr<Loaded> loaded = load(options.scene, options.flags);
  const SupportOptions base = resolve_options(loaded->scene, options.flags);
  const bool sweeps_ki = std::any_of(params.begin(), params.end(), [](const SweepParam& p) { return p.name == "kI"; });
  const bool sweeps_kd = std::any_of(params.begin(), params.end(), [](const SweepParam& p) { return p.name == "kD"; });

  // Every setting of the product, checked before any work.
  std::size_t rows = 1;
  for (const SweepParam& p : params) rows *= p.values.size();
  if (rows > 100000) throw InputError("sweep", "has " + std::to_string(rows) + " settings (more than 100000)");
  std::vector<SupportOptions> settings;
  std::vector<std::vector<double>> values;
  for (std::size_t row = 0; row < rows; ++row) {
    SupportOptions o = base;
    std::vector<double> v;
    std::size_t rest = row;
    std::vector<std::size_t> index(params.size());
    for (std::size_t k = params.size(); k-- > 0;) {
      index[k] = rest % params[k].values.size();
      rest /= params[k].values.size();
    }
    for (std::size_t k = 0; k < params.size(); ++k) {
      const double x = params[k].values[index[k]];
      v.push_back(x);
      const std::string& n = params[k].name;
      if (n == "kI") o.k_visibility = x;
      if (n == "kD") o.k_deformation = x;
      if (n == "S_min") o.s_min_m = x;
      if (n == "min_margin") o.min_margin_m = x;
      if (n == "d_m") o.d_m_m = x;
      if (n == "spacing") o.candidate_spacing_m = x;
      if (n == "resolution" || n == "max_supports") {
        if (x != std::round(x)) throw InputError("--param " + n, "needs whole numbers, not " + format_double(x));
        (n == "resolution" ? o.resolution_px : o.max_supports_per_model) = static_cast<int>(x);
      }
    }
    if (sweeps_kd && !sweeps_ki) o.k_visibility = 1.0 - o.k_deformation;
    if (sweeps_ki && !sweeps_kd) o.k_deformation = 1.0 - o.k_visibility;
    try {
      o.validate();
    } catch (const InputError& e) {
      std::string setting;
      for (std::size_t k = 0; k < params.size(); ++k) setting += (k ? ", " : "") + params[k].name + "=" + format_double(v[k]);
      throw e.within("sweep setting " + setting);
    }
    settings.push_back(o);
    values.push_back(v);
  }

  // Settings that differ only in what solve() may change share one problem (its pool, samples
  // and visibility coverages).
  auto pool_key = [](SupportOptions o) {
    o.k_visibility = o.k_deformation = o.s_min_m = o.min_margin_m = 0.0;
    o.max_supports_per_model = 0;
    o.base = SupportOptions::Base::SupportPolygon;
    return options_json(o).dump();
  };
  // Rows grouped by pool, in order of first appearance; each pool is built once and its rows'
  // searches run over the cores (SupportProblem::solve_all: same results as one by one).
  std::vector<std::string> keys;
  std::map<std::string, std::vector<std::size_t>> rows_of;
  for (std::size_t row = 0; row < settings.size(); ++row) {
    const std::string key = pool_key(settings[row]);
    if (!rows_of.count(key)) keys.push_back(key);
    rows_of[key].push_back(row);
  }
  std::vector<SupportResult> results(settings.size());
  std::vector<double> row_seconds(settings.size(), 0.0);
  std::vector<char> reused(settings.size(), 1);
  const auto start = std::chrono::steady_clock::now();
  for (const std::string& key : keys) {
    const std::vector<std::size_t>& rows_here = rows_of[key];
    const auto build_start = std::chrono::steady_clock::now();
    const fab::SupportProblem problem(loaded->fab, loaded->paper, settings[rows_here.front()]);
    const double build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - build_start).count();
    std::vector<SupportOptions> group;
    for (std::size_t row : rows_here) group.push_back(settings[row]);
    std::vector<SupportResult> solved = problem.solve_all(group);
    for (std::size_t k = 0; k < rows_here.size(); ++k) {
      const std::size_t row = rows_here[k];
      // A row's time: its search, plus building the pool for the row that built it.
      row_seconds[row] = solved[k].seconds_total - solved[k].seconds_setup + (k == 0 ? build_seconds : 0.0);
      reused[row] = k != 0;
      results[row] = std::move(solved[k]);
    }
  }
  std::ostringstream csv;
  for (const SweepParam& p : params) csv << p.name << ',';
  csv << "k_visibility,k_deformation,s_min_m,d_m_m,candidate_spacing_m,resolution_px,candidates,supports,models,"
         "stable_models,visibility_mean,deformation_mean,stability_max_m,margin_min_m,reused_problem,search_passes,seconds,"
         "status,reasons\n";
  for (std::size_t row = 0; row < settings.size(); ++row) {
    const SupportOptions& o = settings[row];
    const SupportResult& r = results[row];
    const double seconds = row_seconds[row];
    std::size_t supports = 0, stable = 0;
    double i_sum = 0.0, d_sum = 0.0, s_max = 0.0, margin_min = INFINITY;
    std::string reasons;
    for (std::size_t m = 0; m < r.models.size(); ++m) {
      const ModelSupports& s = r.models[m];
      supports += s.chosen.size();
      stable += s.status == ModelSupports::Status::Stable;
      i_sum += s.visibility;
      d_sum += s.deformation;
      s_max = std::max(s_max, s.stability_m);
      margin_min = std::min(margin_min, s.margin_m);
      if (!s.reason.empty()) reasons += (reasons.empty() ? "" : " | ") + loaded->fab.models[m].name + ": " + s.reason;
    }
    const double n = static_cast<double>(std::max<std::size_t>(r.models.size(), 1));
    for (double v : values[row]) csv << format_double(v) << ',';
    csv << format_double(o.k_visibility) << ',' << format_double(o.k_deformation) << ',' << format_double(o.s_min_m) << ','
        << format_double(o.d_m_m) << ',' << format_double(o.candidate_spacing_m) << ',' << o.resolution_px << ','
        << r.candidates.size() << ',' << supports << ',' << r.models.size() << ',' << stable << ','
        << format_double(i_sum / n) << ',' << format_double(d_sum / n) << ',' << format_double(s_max) << ','
        << format_double(margin_min) << ',' << (reused[row] ? "yes" : "no") << ',' << r.passes << ',' << format_double(options.times ? seconds : 0.0) << ','
        << (r.all_stable() ? "stable" : "incomplete") << ',' << csv_field(reasons) << '\n';
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::filesystem::path output =
      options.output_csv.empty() ? std::filesystem::path("sweep-" + stem_of(options.scene) + ".csv") : options.output_csv;
  write_file_atomically(output, csv.str());
  std::printf("swept %zu settings of '%s' (%zu candidate pools built, %.2f s) -> %s\n", settings.size(),
              loaded->scene.name.c_str(), keys.size(), total, output.string().c_str());
  return 0;
}

}  // namespace papercraft::cli
