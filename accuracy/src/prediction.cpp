#include "papercraft/accuracy/prediction.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/format.hpp"
#include "papercraft/common/progress.hpp"

namespace papercraft::accuracy {

void PredictOptions::validate() const {
  tolerances.validate();
  verify.validate();
  if (!(printable.width_mm > 0.0) || !(printable.height_mm > 0.0))
    throw InputError("printable area", "must be positive");
}

namespace {

[[noreturn]] void fail_row(const PairMeasurement& m, int column, const std::string& what, const std::string& reason) {
  throw InputError(m.where() + ":" + std::to_string(column) + ": " + what, reason);
}

// The live face of `c` whose material polygon holds `material` (model metres), −1 if none.
long face_holding(const model::Component& c, const Eigen::Vector2d& material) {
  for (model::FaceId f : c.live_faces()) {
    const auto& vs = c.face(f).vertices;
    const double sign = c.face_material_area(f) >= 0.0 ? 1.0 : -1.0;
    const double tolerance = 1e-9 * std::sqrt(std::abs(c.face_material_area(f)));
    bool inside = true;
    for (std::size_t i = 0; i < vs.size() && inside; ++i) {
      const Eigen::Vector2d a = c.vertex(vs[i]).material, b = c.vertex(vs[(i + 1) % vs.size()]).material;
      const Eigen::Vector2d e = b - a, d = material - a;
      inside = sign * (e.x() * d.y() - e.y() * d.x()) >= -tolerance * e.norm();
    }
    if (inside) return static_cast<long>(f.value);
  }
  return -1;
}

TrackedPoint locate(const PairMeasurement& m, const PointRef& p, const std::string& side,
                    const fab::LoadedScene& loaded) {
  const int column = m.column(side + "_component");
  const model::Scene& scene = loaded.scene;
  const double scale = scene.settings.physical_scale;
  if (!p.located())
    fail_row(m, column, side + "_component",
             "pair '" + m.pair + "': the point is not located (the file does not say where it is); a "
             "prediction on a scene needs both points of every pair");
  if (!scene.has_component(p.component))
    fail_row(m, column, side + "_component",
             "no component '" + p.component + "' in scene '" + scene.name + "' (" + loaded.path.string() + ")");
  TrackedPoint t;
  for (std::size_t i = 0; i < scene.components().size(); ++i)
    if (scene.components()[i].name == p.component) t.component = static_cast<int>(i);
  const model::Component& c = scene.component(p.component).component;
  if (p.vertex >= 0) {
    const model::VertexId v(static_cast<std::uint32_t>(p.vertex));
    const auto live = c.live_vertices();
    if (std::find(live.begin(), live.end(), v) == live.end())
      fail_row(m, m.column(side + "_vertex"), side + "_vertex",
               "component '" + p.component + "' has no live vertex " + std::to_string(p.vertex) + " (its " +
                   std::to_string(live.size()) + " live vertices have ids " +
                   (live.empty() ? std::string("none") : std::to_string(live.front().value) + ".." +
                                                            std::to_string(live.back().value)) + ")");
    t.vertex = p.vertex;
    t.nominal_m = c.vertex(v).position * scale;
    return t;
  }
  const Eigen::Vector2d material = *p.material_m / scale;
  t.face = face_holding(c, material);
  if (t.face < 0)
    fail_row(m, m.column(side + "_material_u"), side + "_material_u",
             "the material point " + p.text() + " lies on no live face of '" + p.component + "'");
  const model::FaceFrame frame = c.face_frame(model::FaceId(static_cast<std::uint32_t>(t.face)));
  t.nominal_m = frame.to_world(material) * scale;
  return t;
}

// The displacement of a tracked point in the shell model: its vertex's node, or the node of its
// component's part nearest to it.
Eigen::Vector3d displacement_at(const TrackedPoint& t, const std::string& component,
                                const check::SimulationResult& r) {
  for (const check::SimPart& p : r.parts) {
    if (p.component != component || p.support >= 0) continue;
    const int first = r.model.part(p.part).first_node;
    if (t.vertex >= 0) {
      for (std::size_t k = 0; k < p.vertices.size(); ++k) {
        if (static_cast<long>(p.vertices[k].value) != t.vertex) continue;
        const int node = p.mesh.vertex_node[k];
        if (node >= 0) return r.statics.displacements_m[static_cast<std::size_t>(first + node)];
      }
    }
    double best = std::numeric_limits<double>::infinity();
    int best_node = -1;
    for (std::size_t n = 0; n < p.mesh.mesh.vertices.size(); ++n) {
      const double d = (p.mesh.mesh.vertices[n] - t.nominal_m).norm();
      if (d < best) {
        best = d;
        best_node = static_cast<int>(n);
      }
    }
    if (best_node >= 0) return r.statics.displacements_m[static_cast<std::size_t>(first + best_node)];
  }
  return Eigen::Vector3d::Zero();  // a ground component: not in the shell model, it does not move
}

void fill_distribution(PairPrediction& p, const std::vector<double>& mc_m) {
  std::vector<double> pct(mc_m.size());
  double sum = 0.0;
  for (std::size_t k = 0; k < mc_m.size(); ++k) {
    pct[k] = 100.0 * (p.sag_m + mc_m[k]) / p.nominal_m;
    sum += pct[k];
  }
  p.mean_pct = sum / static_cast<double>(pct.size());
  double ss = 0.0;
  for (double v : pct) ss += (v - p.mean_pct) * (v - p.mean_pct);
  p.sd_pct = std::sqrt(ss / static_cast<double>(pct.size() - 1));
  p.median_pct = quantile(pct, 0.5);
  p.low_pct = quantile(pct, 0.025);
  p.high_pct = quantile(pct, 0.975);
}

}  // namespace

std::vector<TrackedPoint> locate_pairs(const MeasurementFile& file, const fab::LoadedScene& loaded) {
  std::vector<TrackedPoint> points;
  const double scale = loaded.scene.settings.physical_scale;
  for (const PairMeasurement& m : file.pairs) {
    if (m.scale && std::abs(*m.scale - scale) > 1e-9 * scale)
      throw InputError(m.where() + ": scale",
                       "the pair's distances are at scale " + format_double(*m.scale) + " but the scene is prepared at " +
                           format_double(scale) + " (pass --scale " + format_double(*m.scale) + ")");
    points.push_back(locate(m, m.a, "a", loaded));
    points.push_back(locate(m, m.b, "b", loaded));
  }
  return points;
}

std::vector<double> sag_terms(const std::vector<TrackedPoint>& points, const fab::LoadedScene& loaded,
                              const check::Verification& verification) {
  std::vector<double> out;
  for (std::size_t i = 0; i + 1 < points.size(); i += 2) {
    const TrackedPoint& a = points[i];
    const TrackedPoint& b = points[i + 1];
    const auto& comps = loaded.scene.components();
    const Eigen::Vector3d ua = displacement_at(a, comps[static_cast<std::size_t>(a.component)].name, verification.result);
    const Eigen::Vector3d ub = displacement_at(b, comps[static_cast<std::size_t>(b.component)].name, verification.result);
    out.push_back(((a.nominal_m + ua) - (b.nominal_m + ub)).norm() - (a.nominal_m - b.nominal_m).norm());
  }
  return out;
}

Prediction predict_errors(const MeasurementFile& file, const fab::LoadedScene& loaded,
                          const fab::SupportOptions& placement, const PredictOptions& options) {
  options.validate();
  Prediction out;
  out.scene_file = loaded.path.string();
  out.scene_name = loaded.scene.name;
  out.scale = loaded.scene.settings.physical_scale;
  out.paper = loaded.paper.name;
  out.tolerances = options.tolerances;
  if (!out.tolerances.thickness_mm) {
    out.tolerances.thickness_mm = loaded.paper.thickness_m.value * 1e3;
    out.thickness_source = "paper type '" + loaded.paper.name + "': " + loaded.paper.thickness_m.source;
  } else {
    out.thickness_source = "given (--thickness-mm)";
  }
  const std::vector<TrackedPoint> points = locate_pairs(file, loaded);
  for (const PairMeasurement& m : file.pairs)
    if (m.scene != loaded.scene.name)
      out.warnings.push_back(m.where() + ": pair '" + m.pair + "' names scene '" + m.scene + "', predicted on '" +
                             loaded.scene.name + "'");

  std::vector<double> sag(file.pairs.size(), 0.0);
  out.sag = options.sag;
  if (options.sag) {
    check::VerifyOptions vo = options.verify;
    vo.shell.show_progress = options.show_progress;
    const check::Verification v = check::run_verification(loaded, placement, options.place, vo);
    sag = sag_terms(points, loaded, v);
    out.sag_analysis = v.analysis;
  }

  const BuildGeometry geometry(loaded.scene, out.scale, options.printable, loaded.ground_components());
  out.pieces = geometry.pieces();
  out.folds = geometry.folds();
  out.tab_joints = geometry.tab_joints();
  const double t = *out.tolerances.thickness_mm * 1e-3;
  const std::vector<ErrorSource>& sources = all_error_sources();
  std::optional<Progress> progress;
  if (options.show_progress) progress.emplace("hand-build Monte Carlo", sources.size() + 1);
  const auto all = sample_distance_errors(geometry, points, out.tolerances, t, sources);
  if (progress) progress->update(1);
  std::vector<std::vector<std::vector<double>>> alone;
  for (std::size_t s = 0; s < sources.size(); ++s) {
    alone.push_back(sample_distance_errors(geometry, points, out.tolerances, t, {sources[s]}));
    if (progress) progress->update(s + 2);
  }
  if (progress) progress->finish();

  for (std::size_t i = 0; i < file.pairs.size(); ++i) {
    const PairMeasurement& m = file.pairs[i];
    PairPrediction p;
    p.pair = m.pair;
    p.a_m = points[2 * i].nominal_m;
    p.b_m = points[2 * i + 1].nominal_m;
    p.nominal_m = (p.a_m - p.b_m).norm();
    if (!(p.nominal_m > 0.0))
      throw InputError(m.where(), "pair '" + m.pair + "': its two points coincide on the scene");
    p.csv_virtual_m = m.virtual_m;
    p.sag_m = sag[i];
    fill_distribution(p, all[i]);
    const double sag_pct = 100.0 * p.sag_m / p.nominal_m;
    p.source_mse_pct2.push_back({"sag", sag_pct * sag_pct});
    for (std::size_t s = 0; s < sources.size(); ++s) {
      double mse = 0.0;
      for (double e : alone[s][i]) mse += (100.0 * e / p.nominal_m) * (100.0 * e / p.nominal_m);
      p.source_mse_pct2.push_back({to_string(sources[s]), mse / static_cast<double>(alone[s][i].size())});
    }
    double total = 0.0;
    for (const auto& [name, mse] : p.source_mse_pct2) {
      total += mse;
      if (mse > p.dominant_share) {
        p.dominant_share = mse;
        p.dominant_source = name;
      }
    }
    p.dominant_share = total > 0.0 ? p.dominant_share / total : 0.0;
    if (total == 0.0) p.dominant_source = "none";
    const double tolerance = m.virtual_rounding_m + 1e-3 * p.nominal_m;
    if (std::abs(m.virtual_m - p.nominal_m) > tolerance)
      out.warnings.push_back(m.where() + ": pair '" + m.pair + "': the file's virtual distance " +
                             format_significant(m.virtual_m, 6) + " m differs from the scene's " +
                             format_significant(p.nominal_m, 6) + " m");
    out.pairs.push_back(std::move(p));
  }
  return out;
}

void attach_prediction(AccuracyReport& report, Prediction prediction) {
  prediction.outside_band = 0;
  for (PairPrediction& p : prediction.pairs) {
    for (const PairError& e : report.errors) {
      if (e.pair != p.pair) continue;
      p.measured_pct = e.error_pct;
      p.outside_band = e.error_pct < p.low_pct || e.error_pct > p.high_pct;
      if (p.outside_band) ++prediction.outside_band;
    }
  }
  report.prediction = std::move(prediction);
}

}  // namespace papercraft::accuracy
