// The paper way's time model fitted to PaperCraft3D's Table 2 with Ceres (paper_time.hpp).

#include "papercraft/print3d/paper_time.hpp"

#include <ceres/ceres.h>

#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/files.hpp"
#include "papercraft/common/format.hpp"
#include "papercraft/common/json_reader.hpp"
#include "papercraft/model/scene_io.hpp"
#include "internal.hpp"


namespace papercraft::print3d {
namespace fs = std::filesystem;
namespace {

constexpr std::array<const char*, 3> kStageNames = {"cutting", "folding", "gluing"};
constexpr std::array<const char*, 3> kFeatureNames = {"cut_length_m", "folds", "joints"};

double stage_hours(const Table2Row& row, std::size_t stage) {
  return stage == 0 ? row.cutting_h : stage == 1 ? row.folding_h : row.gluing_h;
}

// hours − rate × feature for one stage of one scene.
struct StageResidual {
  double feature, hours;
  template <class T>
  bool operator()(const T* rate, T* residual) const {
    residual[0] = T(hours) - rate[0] * T(feature);
    return true;
  }
};

}  // namespace

double StageFit::feature_of(const SceneFeatures& f) const {
  if (feature == "cut_length_m") return f.cut_length_m;
  if (feature == "folds") return f.folds;
  return f.joints;
}

SceneFeatures measure_scene_features(const model::Scene& scene, double physical_scale) {
  SceneFeatures f;
  for (const model::SceneComponent& sc : scene.components()) {
    const model::Component& c = sc.component;
    if (c.empty()) continue;
    ++f.pieces;
    for (const model::EdgeId e : c.live_edges()) {
      const model::Edge& edge = c.edge(e);
      if (edge.kind == model::EdgeKind::Boundary) {
        f.cut_length_m += physical_scale * (c.position(edge.vertices[1]) - c.position(edge.vertices[0])).norm();
      } else if (edge.kind == model::EdgeKind::Fold) {
        ++f.folds;
      }
    }
    for (const model::FaceId face : c.live_faces())
      f.paper_area_m2 += physical_scale * physical_scale * c.face_area(face);
  }
  f.joints = static_cast<int>(scene.pins.size() + scene.tapes.size());
  return f;
}

fs::path default_table2_file() { return detail::data_dir() / "measurements" / "papercraft3d-table2-hours.json"; }
fs::path default_scenes_dir() { return detail::data_dir() / "scenes"; }

std::vector<Table2Row> load_table2(const fs::path& file) {
  const std::string where = file.string();
  const auto doc = parse_json<nlohmann::json>(read_text_file(file), where);
  StrictJsonObject<nlohmann::json> top(doc, where);
  if (top.string("format") != "papercraft.fabrication-hours")
    top.fail("format", "must be \"papercraft.fabrication-hours\"");
  top.integer("format_version");
  top.string("source");
  top.string_or("note", "");
  top.find("print_comparison");
  std::vector<Table2Row> rows;
  const auto& list = top.at("rows");
  if (!list.is_array()) top.fail("rows", "must be an array");
  for (std::size_t i = 0; i < list.size(); ++i) {
    StrictJsonObject<nlohmann::json> r(list[i], where + ": rows[" + std::to_string(i) + "]");
    Table2Row row;
    row.scene = r.string("scene");
    row.scene_file = r.string("scene_file");
    row.cutting_h = r.number("cutting_h");
    row.folding_h = r.number("folding_h");
    row.gluing_h = r.number("gluing_h");
    row.total_h = r.number("total_h");
    r.string_or("note", "");
    r.finish();
    rows.push_back(row);
  }
  top.finish();
  return rows;
}

PaperTimeModel fit_paper_time(const std::vector<Table2Row>& rows, const std::vector<SceneFeatures>& features) {
  if (rows.size() < 2 || rows.size() != features.size())
    throw InputError("Table 2 fit", "needs at least two rows, each with its scene's features");
  PaperTimeModel m;
  m.rows = rows;
  m.features = features;
  std::array<double, 3> rates = {0.0, 0.0, 0.0};
  ceres::Problem problem;
  for (std::size_t s = 0; s < 3; ++s) {
    m.stages[s].stage = kStageNames[s];
    m.stages[s].feature = kFeatureNames[s];
    double sum_x2 = 0.0;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const double x = m.stages[s].feature_of(features[i]);
      sum_x2 += x * x;
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<StageResidual, 1, 1>(
                                   new StageResidual{x, stage_hours(rows[i], s)}),
                               nullptr, &rates[s]);
    }
    if (!(sum_x2 > 0.0))
      throw InputError("Table 2 fit", std::string("the feature ") + kFeatureNames[s] + " is zero on every scene");
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.num_threads = 1;  // deterministic
  options.function_tolerance = 1e-16;
  options.gradient_tolerance = 1e-16;
  options.parameter_tolerance = 1e-14;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  m.iterations = static_cast<int>(summary.iterations.size());
  m.solver_report = summary.BriefReport();
  PAPERCRAFT_ASSERT(summary.IsSolutionUsable(), "a linear least-squares problem has a solution");
  const auto n = static_cast<double>(rows.size());
  for (std::size_t s = 0; s < 3; ++s) {
    StageFit& fit = m.stages[s];
    fit.rate = rates[s];
    double rss = 0.0, sum_x2 = 0.0;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const double x = fit.feature_of(features[i]);
      rss += std::pow(stage_hours(rows[i], s) - fit.rate * x, 2);
      sum_x2 += x * x;
    }
    // One parameter: n − 1 degrees of freedom.
    fit.residual_sigma = std::sqrt(rss / (n - 1.0));
    fit.rate_sigma = fit.residual_sigma / std::sqrt(sum_x2);
  }
  return m;
}

PaperTimeModel fit_paper_time_from_files(const fs::path& table2_file, const fs::path& scenes_dir) {
  const std::vector<Table2Row> rows = load_table2(table2_file);
  std::vector<SceneFeatures> features;
  for (const Table2Row& row : rows) {
    const model::Scene scene = model::load_scene(scenes_dir / row.scene_file);
    features.push_back(measure_scene_features(scene, scene.settings.physical_scale));
  }
  return fit_paper_time(rows, features);
}

PaperTimeEstimate estimate_paper_time(const PaperTimeModel& model, const SceneFeatures& features,
                                      const std::string& scene_file_name) {
  PaperTimeEstimate e;
  e.features = features;
  e.model = model;
  double var = 0.0;
  for (std::size_t s = 0; s < 3; ++s) {
    const StageFit& fit = model.stages[s];
    const double x = fit.feature_of(features);
    e.stage_h[s] = fit.rate * x;
    e.stage_sigma_h[s] = std::sqrt(std::pow(fit.residual_sigma, 2) + std::pow(x * fit.rate_sigma, 2));
    e.total_h += e.stage_h[s];
    var += std::pow(e.stage_sigma_h[s], 2);
  }
  e.total_sigma_h = std::sqrt(var);
  for (const Table2Row& row : model.rows)
    if (row.scene_file == scene_file_name) e.table_row = row;
  return e;
}

}  // namespace papercraft::print3d
