// `papercraft report accuracy` run as a user runs it: the paper's Table 3, the prediction on our
// stage set's pairs, and every kind of bad input (exit status 2, nothing written).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_helpers.hpp"

namespace {

using namespace papercraft::cli::testing;
namespace fs = std::filesystem;

const std::string kData = std::string(PAPERCRAFT_SOURCE_DIR) + "/data/";
const std::string kTable3 = kData + "measurements/papercraft3d-table3-stage-set.csv";
const std::string kPairs = kData + "measurements/stage-set-pairs.csv";
const std::string kStageSet = kData + "scenes/stage_set.json";

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ReportAccuracyCli, Table3GivesThePapersFiguresInEveryFile) {
  const fs::path dir = scratch("report_table3") / "out";
  const CommandResult r = run("report accuracy " + kTable3 + " -o " + dir.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("mean 1.47 % +- 1.01 % (sample SD, n - 1; population 0.96 %), largest 2.99 % (h), "
                          "within 1/2/3 %: 4/7/10 of 10"),
            std::string::npos)
      << r.output;
  const nlohmann::json j = nlohmann::json::parse(read(dir / "accuracy.json"));
  EXPECT_NEAR(j["mean_error_pct"].get<double>(), 1.4696261416419842, 1e-12);
  EXPECT_NEAR(j["sd_error_pct"].get<double>(), 1.0090911924632686, 1e-12);
  EXPECT_EQ(j["sd_kind"], "sample (n - 1)");
  EXPECT_NEAR(j["max_error_pct"].get<double>(), 2.9850746268656745, 1e-12);
  EXPECT_EQ(j["within_3pct"].get<int>(), 10);
  EXPECT_TRUE(j["within_3pct_all"].get<bool>());
  EXPECT_EQ(j["pairs"].size(), 10u);
  EXPECT_EQ(j["provenance"], "published");
  const std::string png = read(dir / "accuracy.png");
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_NE(read(dir / "accuracy.svg").find("<svg"), std::string::npos);
  const std::string html = read(dir / "accuracy.html");
  EXPECT_NE(html.find("data:image/png;base64,"), std::string::npos);
  EXPECT_NE(read(dir / "accuracy.md").find("within 3 %: 10 of 10 (all)"), std::string::npos);
  // Same inputs, same bytes.
  const fs::path again = scratch("report_table3_again") / "out";
  ASSERT_EQ(run("report accuracy " + kTable3 + " -o " + again.string()).status, 0);
  for (const char* f : {"accuracy.json", "accuracy.md", "accuracy.html", "accuracy.png", "accuracy.svg"})
    EXPECT_EQ(read(dir / f), read(again / f)) << f;
}

TEST(ReportAccuracyCli, PredictsOnTheStageSetsPairsSeeded) {
  const fs::path dir = scratch("report_stage_set") / "out";
  const std::string args = "report accuracy " + kPairs + " --scene " + kStageSet + " --samples 400 --seed 7 -o ";
  const CommandResult r = run(args + dir.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(read(dir / "accuracy.json"));
  EXPECT_EQ(j["mean_error_pct"], nullptr);  // nothing measured yet
  const nlohmann::json& p = j["prediction"];
  EXPECT_EQ(p["scale"].get<double>(), 0.4);  // from the file's scale column
  EXPECT_EQ(p["model"]["samples"].get<int>(), 400);
  EXPECT_EQ(p["model"]["seed"].get<int>(), 7);
  EXPECT_DOUBLE_EQ(p["model"]["thickness_mm"].get<double>(), 0.1);  // printer-80gsm
  EXPECT_TRUE(p["model"]["sag"].get<bool>());
  ASSERT_EQ(p["pairs"].size(), 10u);
  EXPECT_TRUE(p["warnings"].empty()) << p["warnings"].dump();
  for (const auto& q : p["pairs"]) {
    EXPECT_LT(q["low_pct"].get<double>(), q["median_pct"].get<double>()) << q["pair"];
    EXPECT_LT(q["median_pct"].get<double>(), q["high_pct"].get<double>()) << q["pair"];
  }
  // B lies along one face's top edge: only the cut corners move it. D joins the two wings'
  // tops: the folds that stand them up dominate.
  EXPECT_EQ(p["pairs"][1]["dominant_source"], "cutting");
  EXPECT_EQ(p["pairs"][3]["dominant_source"], "fold_angle");
  // Seeded: the same run again gives the same bytes; a larger cutting error widens B's band.
  const fs::path again = scratch("report_stage_set_again") / "out";
  ASSERT_EQ(run(args + again.string()).status, 0);
  EXPECT_EQ(read(dir / "accuracy.json"), read(again / "accuracy.json"));
  const fs::path wide = scratch("report_stage_set_wide") / "out";
  ASSERT_EQ(run(args + wide.string() + " --cut-sd-mm 0.9 --no-sag").status, 0);
  const nlohmann::json w = nlohmann::json::parse(read(wide / "accuracy.json"))["prediction"]["pairs"][1];
  const nlohmann::json b = p["pairs"][1];
  EXPECT_NEAR((w["high_pct"].get<double>() - w["low_pct"].get<double>()) /
                  (b["high_pct"].get<double>() - b["low_pct"].get<double>()),
              3.0, 0.3);
}

void expect_bad(const std::string& name, const std::string& csv_text, const std::string& extra,
                const std::string& message) {
  const fs::path base = scratch("report_bad_" + name);
  const fs::path csv = base / "m.csv";
  write(csv, csv_text);
  const fs::path dir = base / "out";
  const CommandResult r = run("report accuracy " + csv.string() + " -o " + dir.string() + " " + extra);
  EXPECT_EQ(r.status, 2) << name << ": " << r.output;
  EXPECT_NE(r.output.find(message), std::string::npos) << name << ": " << r.output;
  EXPECT_FALSE(fs::exists(dir)) << name;
}

TEST(ReportAccuracyCli, BadInputExitsTwoAndWritesNothing) {
  const std::string head =
      "scene,pair,a_component,a_vertex,b_component,b_vertex,virtual_distance,fabricated_distance,units,measured_by,"
      "date,source,provenance\n";
  expect_bad("unit", head + "stage_set,x,box,0,box,7,34.64,35,inch,me,2027,t,measured\n", "",
             "m.csv:2:34: units: unknown unit 'inch' (mm, cm or m)");
  expect_bad("distance", head + "stage_set,x,box,0,box,7,0,35,mm,me,2027,t,measured\n", "",
             "m.csv:2:25: virtual_distance: must be positive, got 0");
  expect_bad("provenance", head + "stage_set,x,box,0,box,7,34.64,35,mm,me,2027,t,remembered\n", "",
             "m.csv:2:47: provenance: unknown provenance 'remembered'");
  const std::string scene = "--scene " + kStageSet + " --scale 0.4 --no-sag --samples 50";
  expect_bad("component", head + "stage_set,x,lid,0,box,7,34.64,35,mm,me,2027,t,measured\n", scene,
             "m.csv:2:13: a_component: no component 'lid' in scene 'stage_set'");
  expect_bad("vertex", head + "stage_set,x,box,0,box,70,34.64,35,mm,me,2027,t,measured\n", scene,
             "m.csv:2:23: b_vertex: component 'box' has no live vertex 70");
  expect_bad("scale", head.substr(0, head.size() - 1) + ",scale\n" +
                          "stage_set,x,box,0,box,7,34.64,35,mm,me,2027,t,measured,0.5\n",
             "--scene " + kStageSet + " --scale 0.4 --no-sag",
             "m.csv:2: scale: the pair's distances are at scale 0.5 but the scene is prepared at 0.4");
  // Table 3's pairs are not located on any scene.
  const fs::path dir = scratch("report_bad_unlocated") / "out";
  const CommandResult r = run("report accuracy " + kTable3 + " -o " + dir.string() + " " + scene);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("papercraft3d-table3-stage-set.csv:9:1: a_component: pair 'a': the point is not located"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir));
  // Bad tolerances and a missing file.
  expect_bad("cut", head + "stage_set,x,box,0,box,7,34.64,35,mm,me,2027,t,measured\n", scene + " --cut-sd-mm -1",
             "--cut-sd-mm -1: must lie in [0, 50]");
  const CommandResult missing = run("report accuracy /nonexistent.csv -o " + (scratch("report_missing") / "o").string());
  EXPECT_EQ(missing.status, 2) << missing.output;
  EXPECT_NE(missing.output.find("/nonexistent.csv"), std::string::npos);
}

}  // namespace
