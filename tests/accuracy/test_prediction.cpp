// The predicted errors (accuracy/prediction.hpp, tolerance.hpp) on the cantilevered strip
// (tests/fab/scenes/cantilever_strip.json: 20 mm wide, an 80 mm flap on the ground and 60 mm
// rising at 10° from the fold at y = 80 mm, nothing under it): the hand-build Monte Carlo model
// against hand-worked values, its determinism, and the shell model's sag term.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <string>

#include "papercraft/accuracy/prediction.hpp"
#include "papercraft/common/errors.hpp"
#include "papercraft/sim/cantilever.hpp"

namespace papercraft::accuracy {
namespace {

constexpr double kPi = 3.141592653589793238462643383279502884;
const std::string kScenes = std::string(PAPERCRAFT_SOURCE_DIR) + "/tests/fab/scenes/";

struct Strip {
  fab::LoadedScene loaded;
  long far_left = -1, far_right = -1, tip_left = -1;  // flap corners at y = 0; the tip corner at x = 0
};

Strip strip() {
  Strip s;
  s.loaded = fab::load_for_fabrication(kScenes + "cantilever_strip.json");
  const model::Component& c = s.loaded.scene.component("strip").component;
  double tip_y = -1.0;
  for (model::VertexId v : c.live_vertices()) {
    const Eigen::Vector3d p = c.vertex(v).position;
    if (p.y() < 1e-9 && p.x() < 1e-9) s.far_left = static_cast<long>(v.value);
    if (p.y() < 1e-9 && p.x() > 0.02 - 1e-9) s.far_right = static_cast<long>(v.value);
    if (p.x() < 1e-9 && p.y() > tip_y) {
      tip_y = p.y();
      s.tip_left = static_cast<long>(v.value);
    }
  }
  return s;
}

MeasurementFile pairs_file(const Strip& s, const std::string& fabricated = "") {
  const std::string provenance = fabricated.empty() ? "virtual-only" : "synthetic";
  const std::string text =
      "scene,pair,a_component,a_vertex,b_component,b_vertex,virtual_distance,fabricated_distance,units,measured_by,"
      "date,source,provenance\n"
      "cantilever_strip,flap,strip," + std::to_string(s.far_left) + ",strip," + std::to_string(s.far_right) +
      ",20," + fabricated + ",mm,nobody (synthetic),2027,test,"  + provenance + "\n"
      "cantilever_strip,tip,strip," + std::to_string(s.far_left) + ",strip," + std::to_string(s.tip_left) +
      ",139.5," + fabricated + ",mm,nobody (synthetic),2027,test," + provenance + "\n";
  return parse_measurement_csv(text, "pairs.csv");
}

fab::PrintableArea letter() { return {195.9, 259.4, "letter with 10 mm margins"}; }

ToleranceOptions zero() {
  ToleranceOptions t;
  t.cut_sd_mm = 0.0;
  t.fold_angle_sd_deg = 0.0;
  t.tab_offset_sd_mm = 0.0;
  t.thickness_mm = 0.0;
  t.samples = 2000;
  return t;
}

double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size()); }
double sd(const std::vector<double>& v) {
  const double m = mean(v);
  double ss = 0.0;
  for (double x : v) ss += (x - m) * (x - m);
  return std::sqrt(ss / static_cast<double>(v.size() - 1));
}

struct StripModel {
  Strip s = strip();
  std::vector<TrackedPoint> points = locate_pairs(pairs_file(s), s.loaded);
  BuildGeometry geometry{s.loaded.scene, 1.0, letter(), s.loaded.ground_components()};
};

TEST(HandBuild, OnePieceOneFoldAndZeroTolerancesGiveZeroSpread) {
  const StripModel u;
  EXPECT_EQ(u.geometry.pieces(), 1);
  EXPECT_EQ(u.geometry.folds(), 1);
  EXPECT_EQ(u.geometry.tab_joints(), 0);
  const auto e = sample_distance_errors(u.geometry, u.points, zero(), 0.0, all_error_sources());
  for (const auto& pair : e)
    for (double x : pair) EXPECT_EQ(x, 0.0);
}

TEST(HandBuild, CuttingErrorSpreadsTheFlapsWidthBySqrtTwoSigma) {
  // The flap's two far corners lie on the cut outline and on one face each: their x offsets are
  // independent N(0, σ), so the 20 mm width varies with SD √2·σ (to first order).
  const StripModel u;
  for (double sigma_mm : {0.3, 0.6}) {
    ToleranceOptions t = zero();
    t.cut_sd_mm = sigma_mm;
    const auto e = sample_distance_errors(u.geometry, u.points, t, 0.0, {ErrorSource::Cutting});
    EXPECT_NEAR(sd(e[0]) / (std::sqrt(2.0) * sigma_mm * 1e-3), 1.0, 0.04) << sigma_mm;
    EXPECT_NEAR(mean(e[0]), 0.0, 4.0 * std::sqrt(2.0) * sigma_mm * 1e-3 / std::sqrt(2000.0));
  }
}

TEST(HandBuild, FoldAngleErrorMovesTheTipAsTheHingeGeometrySays) {
  // d² = a² + b² + 2ab·cos φ (a = 80 mm flap, b = 60 mm rising part, φ = the fold's turn, 10°):
  // SD(d) = ab·sin φ / d · σ to first order; the flap's width does not change.
  const StripModel u;
  ToleranceOptions t = zero();
  t.fold_angle_sd_deg = 2.0;
  const auto e = sample_distance_errors(u.geometry, u.points, t, 0.0, {ErrorSource::FoldAngle});
  const double a = 0.08, b = 0.06, phi = 10.0 * kPi / 180.0;
  const double d = std::sqrt(a * a + b * b + 2.0 * a * b * std::cos(phi));
  const double expected = a * b * std::sin(phi) / d * 2.0 * kPi / 180.0;
  EXPECT_NEAR(sd(e[1]) / expected, 1.0, 0.05) << sd(e[1]) << " by hand " << expected;
  for (double x : e[0]) EXPECT_NEAR(x, 0.0, 1e-15);
}

TEST(HandBuild, ThicknessAtTheFoldShiftsTheRisingPartByHalfTTanHalfTheTurn) {
  // Deterministic: the rising face moves (t/2)·tan(φ/2) away from the fold line, along itself.
  const StripModel u;
  const double t_m = 0.1e-3, phi = 10.0 * kPi / 180.0;
  const auto e = sample_distance_errors(u.geometry, u.points, zero(), t_m, {ErrorSource::Thickness});
  const Eigen::Vector3d along(0.0, std::cos(phi), std::sin(phi));
  const Eigen::Vector3d a = u.points[2].nominal_m, b = u.points[3].nominal_m;
  const Eigen::Vector3d moved = b + 0.5 * t_m * std::tan(0.5 * phi) * along;
  const double expected = (moved - a).norm() - (b - a).norm();
  EXPECT_NEAR(sd(e[1]), 0.0, 1e-15);
  EXPECT_NEAR(e[1][0], expected, 1e-12);
  EXPECT_GT(e[1][0], 0.0);
}

TEST(HandBuild, SeededAndDeterministic) {
  const StripModel u;
  ToleranceOptions t;
  t.samples = 300;
  const auto first = sample_distance_errors(u.geometry, u.points, t, 1e-4, all_error_sources());
  EXPECT_EQ(sample_distance_errors(u.geometry, u.points, t, 1e-4, all_error_sources()), first);
  t.seed = 2;
  EXPECT_NE(sample_distance_errors(u.geometry, u.points, t, 1e-4, all_error_sources()), first);
}

TEST(HandBuild, QuantileIsType7) {
  EXPECT_DOUBLE_EQ(quantile({3.0, 1.0, 2.0, 4.0}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(quantile({1.0, 2.0, 3.0, 4.0, 5.0}, 0.025), 1.1);
  EXPECT_DOUBLE_EQ(quantile({1.0, 2.0, 3.0, 4.0, 5.0}, 1.0), 5.0);
}

TEST(Prediction, TheSagTermIsTheCantileverTipsDeflection) {
  // The flap's corners are glued to the ground: the flap pair does not change. The tip sags by
  // the shell model's largest sag w (0.982 × Eq. 4, test_verify), moving at right angles to the
  // rising part (linear theory: no axial shortening), so by w·(0, tan 10°, −1); the far flap
  // corner stays. The distance changes by |b − a + u| − |b − a|.
  const Strip s = strip();
  const MeasurementFile file = pairs_file(s);
  check::VerifyOptions vo;
  vo.shell.show_progress = false;
  vo.shell.buckling = false;
  vo.nonlinear = check::NonlinearMode::Never;
  const check::Verification v = check::run_verification(s.loaded, fab::resolve_support_options(s.loaded.scene, {}),
                                                        false, vo);
  const std::vector<TrackedPoint> points = locate_pairs(file, s.loaded);
  const std::vector<double> sag = sag_terms(points, s.loaded, v);
  ASSERT_EQ(sag.size(), 2u);
  EXPECT_NEAR(sag[0], 0.0, 1e-12);
  const double w = v.models.front().linear_largest_sag_m;
  const double phi = 10.0 * kPi / 180.0;
  EXPECT_NEAR(w / sim::linear_tip_deflection_m(0.06, s.loaded.paper.sheet(), phi), 0.982, 0.02);
  const Eigen::Vector3d a = points[2].nominal_m, b = points[3].nominal_m;
  const Eigen::Vector3d u(0.0, w * std::tan(phi), -w);
  const double expected = (b - a + u).norm() - (b - a).norm();
  EXPECT_NEAR(sag[1] / expected, 1.0, 0.03) << sag[1] << " by hand " << expected << " (w " << w << ")";
  EXPECT_GT(w, 0.004);
}

TEST(Prediction, WholePredictionBandsDominantSourcesAndOutsiders) {
  const Strip s = strip();
  // Synthetic "measurements": 20.0 mm (inside any band) and 139.6 + 9 mm (far outside).
  const MeasurementFile file = parse_measurement_csv(
      "scene,pair,a_component,a_vertex,b_component,b_vertex,virtual_distance,fabricated_distance,units,measured_by,"
      "date,source,provenance\n"
      "cantilever_strip,flap,strip," + std::to_string(s.far_left) + ",strip," + std::to_string(s.far_right) +
          ",20,20.0,mm,nobody (synthetic),2027,test,synthetic\n"
      "cantilever_strip,tip,strip," + std::to_string(s.far_left) + ",strip," + std::to_string(s.tip_left) +
          ",139.5,148.5,mm,nobody (synthetic),2027,test,synthetic\n",
      "pairs.csv");
  PredictOptions po;
  po.show_progress = false;
  po.place = false;
  po.verify.shell.show_progress = false;
  po.verify.shell.buckling = false;
  po.verify.nonlinear = check::NonlinearMode::Never;
  po.printable = letter();
  po.tolerances.samples = 1000;
  AccuracyReport r = make_report(file);
  attach_prediction(r, predict_errors(file, s.loaded, fab::resolve_support_options(s.loaded.scene, {}), po));
  ASSERT_TRUE(r.prediction);
  const Prediction& p = *r.prediction;
  EXPECT_DOUBLE_EQ(*p.tolerances.thickness_mm, 0.1);  // the paper type's 100 µm
  ASSERT_EQ(p.pairs.size(), 2u);
  // The flap: only the cut corners act (the fold, tabs and thickness do not reach it).
  EXPECT_EQ(p.pairs[0].dominant_source, "cutting");
  EXPECT_NEAR(p.pairs[0].dominant_share, 1.0, 1e-12);
  EXPECT_FALSE(p.pairs[0].outside_band);
  EXPECT_LT(p.pairs[0].low_pct, 0.0);
  EXPECT_GT(p.pairs[0].high_pct, 0.0);
  // The tip: the sag lengthens the pair (the tip moves down and away from the far corner, about
  // +0.8 mm, Prediction.TheSagTermIsTheCantileverTipsDeflection); the 9 mm reading is outside.
  EXPECT_GT(p.pairs[1].sag_m, 5e-4);
  EXPECT_TRUE(p.pairs[1].outside_band);
  EXPECT_EQ(p.outside_band, 1);
  EXPECT_NE(p.pairs[1].dominant_source, "tab_offset");
  EXPECT_LT(p.pairs[1].low_pct, p.pairs[1].median_pct);
  EXPECT_LT(p.pairs[1].median_pct, p.pairs[1].high_pct);
  const Json j = accuracy_json(r);
  EXPECT_EQ(j["prediction"]["outside_band"].get<int>(), 1);
  EXPECT_EQ(j["prediction"]["pairs"][0]["dominant_source"], "cutting");
}

TEST(Prediction, BadPairsAreInputErrorsNamingLineAndColumn) {
  const Strip s = strip();
  const std::string head =
      "scene,pair,a_component,a_vertex,b_component,b_vertex,virtual_distance,fabricated_distance,units,measured_by,"
      "date,source,provenance\n";
  auto message = [&](const std::string& row) {
    try {
      locate_pairs(parse_measurement_csv(head + row, "p.csv"), s.loaded);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(message("cantilever_strip,x,lid,1,strip,2,20,20,mm,me,2027,t,measured\n"),
            "p.csv:2:20: a_component: no component 'lid' in scene 'cantilever_strip' (" + kScenes +
                "cantilever_strip.json)");
  EXPECT_NE(message("cantilever_strip,x,strip,1,strip,999,20,20,mm,me,2027,t,measured\n")
                .find("p.csv:2:34: b_vertex: component 'strip' has no live vertex 999"),
            std::string::npos);
  EXPECT_NE(message("cantilever_strip,x,,,strip,1,20,20,mm,me,2027,t,measured\n")
                .find("p.csv:2:20: a_component: pair 'x': the point is not located"),
            std::string::npos);
}

TEST(Prediction, MaterialPointsLieWhereTheirSheetPutsThem) {
  // The strip's sheet is 20 × 140 mm, the fold at material y = 80 mm: (10, 40) mm is the middle of
  // the flap on the ground, (10, 110) mm lies 30 mm up the rising part at 10°.
  const Strip s = strip();
  const MeasurementFile file = parse_measurement_csv(
      "scene,pair,a_component,a_material_u,a_material_v,b_component,b_material_u,b_material_v,virtual_distance,"
      "fabricated_distance,units,measured_by,date,source,provenance\n"
      "cantilever_strip,m,strip,10,40,strip,10,110,69.6,,mm,nobody,2027,test,virtual-only\n",
      "m.csv");
  const std::vector<TrackedPoint> points = locate_pairs(file, s.loaded);
  ASSERT_EQ(points.size(), 2u);
  const model::Component& c = s.loaded.scene.component("strip").component;
  const Eigen::Vector3d origin = c.vertex(model::VertexId(static_cast<std::uint32_t>(s.far_left))).position;
  const double phi = 10.0 * kPi / 180.0;
  EXPECT_LT((points[0].nominal_m - (origin + Eigen::Vector3d(0.01, 0.04, 0.0))).norm(), 1e-12);
  EXPECT_LT((points[1].nominal_m - (origin + Eigen::Vector3d(0.01, 0.08 + 0.03 * std::cos(phi), 0.03 * std::sin(phi))))
                .norm(),
            1e-12);
  EXPECT_EQ(points[0].vertex, -1);
  EXPECT_GE(points[1].face, 0);
  // Off the sheet: named.
  try {
    locate_pairs(parse_measurement_csv("scene,pair,a_component,a_material_u,a_material_v,b_component,b_vertex,"
                                       "virtual_distance,fabricated_distance,units,measured_by,date,source,provenance\n"
                                       "cantilever_strip,m,strip,30,40,strip,0,50,,mm,nobody,2027,t,virtual-only\n",
                                       "m.csv"),
                 s.loaded);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("m.csv:2:26: a_material_u: the material point strip at (0.03, 0.04) m on "
                                         "its sheet lies on no live face of 'strip'"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace papercraft::accuracy
