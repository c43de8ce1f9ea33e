// The report's figures on the paper's Table 3 (data/measurements/papercraft3d-table3-stage-set.csv),
// its files and its figure.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "papercraft/accuracy/accuracy.hpp"
#include "papercraft/accuracy/plot.hpp"

namespace papercraft::accuracy {
namespace {

const std::string kTable3 = std::string(PAPERCRAFT_SOURCE_DIR) + "/data/measurements/papercraft3d-table3-stage-set.csv";

TEST(AccuracyReport, Table3ReproducesThePapersFigures) {
  // PaperCraft3D §7.2: "an average percent error of 1.5 % ± 1 %", Table 3's caption: "all
  // accurate to within 3 %". From the printed cm values: errors 0, 0.431, 2.5, 1.293, 2.804,
  // 0.926, 0.917, 2.985, 1.145, 1.695 % (by hand: |f − v| / v).
  const MeasurementFile file = read_measurement_csv(kTable3);
  ASSERT_EQ(file.pairs.size(), 10u);
  const AccuracyReport r = make_report(file);
  EXPECT_EQ(r.provenance, "published");
  ASSERT_EQ(r.errors.size(), 10u);
  const double by_hand[] = {0.0, 0.1 / 23.2, 0.1 / 4.0, 0.3 / 23.2, 0.3 / 10.7,
                            0.1 / 10.8, 0.1 / 10.9, 0.2 / 6.7, 0.3 / 26.2, 0.1 / 5.9};
  for (std::size_t i = 0; i < 10; ++i) EXPECT_NEAR(r.errors[i].abs_error_pct, 100.0 * by_hand[i], 1e-9) << i;
  EXPECT_EQ(r.stats.count, 10);
  EXPECT_NEAR(r.stats.mean_pct, 1.4696261416419842, 1e-12);
  EXPECT_EQ(std::round(r.stats.mean_pct * 100.0) / 100.0, 1.47);
  EXPECT_NEAR(r.stats.sd_sample_pct, 1.0090911924632686, 1e-12);      // "± 1 %": the sample SD
  EXPECT_NEAR(r.stats.sd_population_pct, 0.9573079604997795, 1e-12);  // with n: 0.96 %
  EXPECT_NEAR(r.stats.max_pct, 2.9850746268656745, 1e-12);
  EXPECT_EQ(r.stats.max_pair, "h");
  EXPECT_EQ(r.stats.within_1pct, 4);  // a, b, f, g
  EXPECT_EQ(r.stats.within_2pct, 7);  // and d, i, j
  EXPECT_EQ(r.stats.within_3pct, 10);
  // Signed: +0 −0.431 +2.5 +1.293 −2.804 +0.926 +0.917 +2.985 +1.145 −1.695, mean 0.4837 %.
  EXPECT_NEAR(r.stats.mean_signed_pct, (0.0 - 0.1 / 23.2 + 0.1 / 4.0 + 0.3 / 23.2 - 0.3 / 10.7 + 0.1 / 10.8 +
                                        0.1 / 10.9 + 0.2 / 6.7 + 0.3 / 26.2 - 0.1 / 5.9) * 10.0,
              1e-9);
  // No uncertainty in the table: the error bar of (c) is the rounding of 4.0 and 4.1 (0.05 cm each).
  EXPECT_TRUE(r.errors[2].uncertainty_from_rounding);
  EXPECT_NEAR(r.errors[2].uncertainty_pct, 100.0 * 0.1 / 4.0, 1e-9);

  const Json j = accuracy_json(r);
  EXPECT_NEAR(j["mean_error_pct"].get<double>(), 1.4696261416419842, 1e-12);
  EXPECT_NEAR(j["sd_error_pct"].get<double>(), 1.0090911924632686, 1e-12);
  EXPECT_EQ(j["sd_kind"], "sample (n - 1)");
  EXPECT_NEAR(j["max_error_pct"].get<double>(), 2.9850746268656745, 1e-12);
  EXPECT_EQ(j["within_3pct"].get<int>(), 10);
  EXPECT_EQ(j["within_1pct"].get<int>(), 4);
  EXPECT_EQ(j["within_2pct"].get<int>(), 7);
  EXPECT_TRUE(j["within_3pct_all"].get<bool>());
  EXPECT_EQ(j["pairs"].size(), 10u);
  EXPECT_EQ(j["pairs"][7]["pair"], "h");
  EXPECT_NEAR(j["pairs"][7]["error_pct"].get<double>(), 100.0 * 0.2 / 6.7, 1e-9);
  EXPECT_FALSE(j.contains("prediction"));

  const std::string md = accuracy_markdown(r);
  EXPECT_NE(md.find("mean percent error 1.47 % ± 1.01 % (sample standard deviation, n − 1; the population one, n, "
                    "is 0.96 %)"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("within 3 %: 10 of 10 (all)"), std::string::npos);
  EXPECT_NE(md.find("| h | unlocated | unlocated | 6.7 | 6.9 | 2.99 | ± 1.49 (rounding) | published |"),
            std::string::npos)
      << md;
}

TEST(AccuracyReport, PrintedDistancesAndUncertaintiesAndVirtualOnlyRows) {
  // Synthetic rows: a build and a 3D print of two pairs, and one pair not measured yet.
  const MeasurementFile f = parse_measurement_csv(
      "scene,pair,virtual_distance,fabricated_distance,printed_distance,uncertainty,units,measured_by,date,source,"
      "provenance\n"
      "s,p,100,102,99.5,0.5,mm,nobody (synthetic),2027,test,synthetic\n"
      "s,q,50,49,50.25,0.5,mm,nobody (synthetic),2027,test,synthetic\n"
      "s,r,80,,,,mm,nobody,2027,test,virtual-only\n",
      "m.csv");
  const AccuracyReport r = make_report(f);
  EXPECT_EQ(r.provenance, "synthetic, virtual-only");
  ASSERT_EQ(r.errors.size(), 2u);
  EXPECT_NEAR(r.errors[0].error_pct, 2.0, 1e-12);
  EXPECT_NEAR(r.errors[1].error_pct, -2.0, 1e-12);
  EXPECT_NEAR(r.stats.mean_pct, 2.0, 1e-12);
  EXPECT_NEAR(r.stats.sd_sample_pct, 0.0, 1e-12);
  EXPECT_EQ(r.stats.within_1pct, 0);
  EXPECT_EQ(r.stats.within_2pct, 2);
  // √2 · 0.5 mm of 100 mm.
  EXPECT_NEAR(r.errors[0].uncertainty_pct, std::sqrt(2.0) * 0.5, 1e-12);
  EXPECT_FALSE(r.errors[0].uncertainty_from_rounding);
  ASSERT_EQ(r.printed_errors.size(), 2u);
  EXPECT_NEAR(r.printed_stats.mean_pct, 0.5, 1e-12);      // 0.5 % and 0.5 %
  EXPECT_NEAR(r.printed_stats.mean_signed_pct, 0.0, 1e-12);  // −0.5 % and +0.5 %
  const Json j = accuracy_json(r);
  EXPECT_EQ(j["printed"]["count"].get<int>(), 2);
  EXPECT_EQ(j["pairs"][2]["fabricated_m"], nullptr);
  EXPECT_FALSE(j["pairs"][2].contains("error_pct"));
  EXPECT_NE(accuracy_markdown(r).find("Over the 2 3D-printed pairs: mean percent error 0.50 %"), std::string::npos);
}

TEST(AccuracyReport, HtmlEmbedsTheFigureAndNothingOutside) {
  const AccuracyReport r = make_report(read_measurement_csv(kTable3));
  const std::string png = accuracy_png(r);
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  const std::string html = accuracy_html(r, png);
  EXPECT_NE(html.find("src=\"data:image/png;base64," + base64(png) + "\""), std::string::npos);
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_EQ(html.find("accuracy.png"), std::string::npos);  // self-contained
  const std::string svg = accuracy_svg(r);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  // Deterministic.
  EXPECT_EQ(accuracy_png(r), png);
}

TEST(AccuracyReport, Base64IsRfc4648) {
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64(std::string("\xff\x00\x10", 3)), "/wAQ");
}

void expect_inside(const PlotLayout& layout) {
  ASSERT_FALSE(layout.texts.empty());
  for (const PlotText& t : layout.texts) {
    EXPECT_GE(t.x0, 0.0) << t.text;
    EXPECT_GE(t.y0, 0.0) << t.text;
    EXPECT_LE(t.x1, layout.width_pt) << t.text;
    EXPECT_LE(t.y1, layout.height_pt) << t.text;
  }
}

TEST(AccuracyPlot, EveryTextLiesOnThePage) {
  AccuracyReport r = make_report(read_measurement_csv(kTable3));
  const PlotLayout layout = accuracy_plot_layout(r);
  expect_inside(layout);
  bool title = false, axis = false;
  for (const PlotText& t : layout.texts) {
    title = title || t.text.rfind("Accuracy: ", 0) == 0;
    axis = axis || t.text.find("error (%)") != std::string::npos;
  }
  EXPECT_TRUE(title);
  EXPECT_TRUE(axis);
  // A very long file name and pair labels shrink to fit instead of running off the page.
  r.file = std::string(400, 'x') + ".csv";
  for (PairMeasurement& m : r.rows) m.pair = "a pair with a long label " + m.pair;
  for (PairError& e : r.errors) e.pair = "a pair with a long label " + e.pair;
  expect_inside(accuracy_plot_layout(r));
}

}  // namespace
}  // namespace papercraft::accuracy
