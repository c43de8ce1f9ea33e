// The `papercraft` program: usage, build outputs, and every bad input through the CLI
// (exit status 2, a message naming file / operation / reason, and no partial output).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_helpers.hpp"

namespace papercraft::cli::testing {
namespace {

namespace fs = std::filesystem;

TEST(Cli, HelpListsTheSubcommands) {
  const CommandResult r = run("--help");
  EXPECT_EQ(r.status, 0);
  for (const char* command : {"build", "render", "info"}) {
    EXPECT_NE(r.output.find(command), std::string::npos) << r.output;
  }
  EXPECT_EQ(run("build --help").status, 0);
  const CommandResult bad = run("twirl");
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_EQ(run("").status, 2);
}

TEST(Cli, BuildWritesMeshesAndASummary) {
  const fs::path dir = scratch("build") / "out";
  const CommandResult r = run("build " + planar_demo_scene() + " -o " + dir.string());
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* name : {"planar_demo.obj", "planar_demo.mtl", "planar_demo.vtp", "planar_demo_edges.vtp", "planar_demo_summary.json"}) {
    EXPECT_TRUE(fs::exists(dir / name)) << name;
  }
  std::ifstream in(dir / "planar_demo_summary.json");
  const auto summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["totals"]["components"], 9);
  EXPECT_EQ(summary["totals"]["faces"], 24);
  // The OBJ names each component and uses its colour.
  std::ifstream obj(dir / "planar_demo.obj");
  const std::string text((std::istreambuf_iterator<char>(obj)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("o backdrop"), std::string::npos);
  EXPECT_NE(text.find("usemtl backdrop_front"), std::string::npos);
  // Same input, same bytes.
  const fs::path again = dir.parent_path() / "again";
  ASSERT_EQ(run("build " + planar_demo_scene() + " -o " + again.string()).status, 0);
  std::ifstream a(dir / "planar_demo.obj"), b(again / "planar_demo.obj");
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(a)), {}), std::string((std::istreambuf_iterator<char>(b)), {}));
}

TEST(Cli, InfoReplaysAndDescribes) {
  const CommandResult r = run("info " + planar_demo_scene());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("box"), std::string::npos);
  const CommandResult j = run("info --json " + planar_demo_scene());
  ASSERT_EQ(j.status, 0);
  EXPECT_EQ(nlohmann::json::parse(j.output)["components"].size(), 9u);
}

const char* kHead = R"({"format": "papercraft3d-scene", "version": 1, "components": [{"name": "sheet", "log": [
  {"op": "create_sheet", "shape": "rectangle", "width_m": 0.2, "height_m": 0.3},
  {"op": "crease", "p0": [0.1, 0.0], "p1": [0.1, 0.3]})";

std::string with(const std::string& tail) { return std::string(kHead) + tail + "]}]}"; }

TEST(Cli, BadInputExitsWithStatusTwoAndWritesNothing) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"{\"format\": \"papercraft3d-scene\",, }", "bad.json:1:33: malformed JSON"},
      {with(R"(, {"op": "twist"})"), "operation 2: field 'op' names an unknown operation 'twist'"},
      {with(R"(, {"op": "crease", "face": 1, "p0": [0.5, 0], "p1": [0.5, 0.3]})"),
       "operation 2 (crease): the crease line through (0.5, 0) and (0.5, 0.3) misses face f1"},
      {with(R"(, {"op": "fold", "edge": [0.0, 0.2], "angle_deg": 90})"),
       "operation 2 (fold): edge e3 is a boundary edge; fold needs a crease or fold edge"},
      {with(R"(, {"op": "fold", "edge": [0.1, 0.2], "angle_deg": 1e400})"), "number overflow parsing '1e400'"},
      {with(R"(, {"op": "fold", "edge": [0.1, 0.2], "angle_deg": NaN})"), "malformed JSON"},
      {R"({"format": "papercraft3d-scene", "version": 1, "components": [{"name": "z", "log": [
         {"op": "create_sheet", "shape": "rectangle", "width_m": 0.0, "height_m": 0.3}]}]})",
       "operation 0 (create_sheet): sheet width is 0 m; a sheet needs positive size (zero-area sheet)"},
      {R"({"format": "papercraft3d-scene", "version": 1, "settings": {"paper_type": "no-such-paper"},
         "components": [{"name": "s", "log": [
         {"op": "create_sheet", "shape": "rectangle", "width_m": 0.1, "height_m": 0.1}]}]})",
       "settings.paper_type"},
  };
  const fs::path dir = scratch("bad");
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const fs::path scene = dir / "bad.json";
    write(scene, cases[i].first);
    const fs::path out = dir / ("out" + std::to_string(i));
    const CommandResult r = run("build " + scene.string() + " -o " + out.string());
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find(cases[i].second), std::string::npos) << "case " << i << ": " << r.output;
    EXPECT_NE(r.output.find(scene.string()), std::string::npos) << "the message names the file: " << r.output;
    EXPECT_FALSE(fs::exists(out)) << "case " << i << " left output behind";
  }
  const CommandResult missing = run("build " + (dir / "nope.json").string() + " -o " + (dir / "o").string());
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.output.find("nope.json: no such file"), std::string::npos) << missing.output;
}

TEST(Cli, RenderErrorsAreInputErrors) {
  const fs::path dir = scratch("render_errors");
  const CommandResult view = run("render " + planar_demo_scene() + " --view nowhere -o " + (dir / "x.png").string());
  EXPECT_EQ(view.status, 2);
  EXPECT_NE(view.output.find("view 'nowhere': no such view (the scene has 'front', 'top', 'corner')"),
            std::string::npos) << view.output;
  // Without an X display the render refuses cleanly (no VTK abort), and build --render leaves
  // no partial output directory.
  const CommandResult no_x = run("render " + planar_demo_scene() + " --view front -o " + (dir / "x.png").string(), "env -u DISPLAY");
  EXPECT_EQ(no_x.status, 2) << no_x.output;
  EXPECT_NE(no_x.output.find("xvfb-run -a"), std::string::npos) << no_x.output;
  EXPECT_FALSE(fs::exists(dir / "x.png"));
  const CommandResult build = run("build " + planar_demo_scene() + " --render -o " + (dir / "out").string(), "env -u DISPLAY");
  EXPECT_EQ(build.status, 2) << build.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
}  // namespace papercraft::cli::testing
