// `papercraft replay` and `papercraft build` on recorded gesture sessions (docs/gestures.md), run
// as a user would: the example session builds, its replayed scene file
// builds to the same model, and a bad session exits with status 2, names the file, the event and
// the reason, and writes nothing.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_helpers.hpp"

namespace papercraft::cli::testing {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

std::string camp_session() {
  return std::string(PAPERCRAFT_SOURCE_DIR) + "/data/sessions/camp.json";
}

json read_json(const fs::path& path) {
  std::ifstream in(path);
  return json::parse(in);
}

TEST(GestureCli, HelpListsReplay) {
  const CommandResult r = run("--help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.output.find("replay"), std::string::npos) << r.output;
  EXPECT_EQ(run("replay --help").status, 0);
  EXPECT_EQ(run("replay").status, 2);
}

TEST(GestureCli, BuildAcceptsASessionAndReplayWritesTheSameScene) {
  const fs::path dir = scratch("gestures_build");
  const CommandResult built = run("build " + camp_session() + " -o " + (dir / "session").string());
  ASSERT_EQ(built.status, 0) << built.output;
  for (const char* name :
       {"camp.obj", "camp.mtl", "camp.vtp", "camp_edges.vtp", "camp_summary.json"}) {
    EXPECT_TRUE(fs::exists(dir / "session" / name)) << name;
  }
  const json from_session = read_json(dir / "session" / "camp_summary.json");
  EXPECT_GE(from_session["totals"]["components"].get<int>(), 4);

  const CommandResult replayed =
      run("replay " + camp_session() + " -o " + (dir / "camp.json").string() + " -v");
  ASSERT_EQ(replayed.status, 0) << replayed.output;
  EXPECT_NE(replayed.output.find("replayed "), std::string::npos) << replayed.output;
  EXPECT_NE(replayed.output.find("symmetric_fold"), std::string::npos) << replayed.output;
  EXPECT_NE(replayed.output.find("\"op\":\"symmetric_fold\""), std::string::npos)
      << replayed.output;
  const json scene = read_json(dir / "camp.json");
  EXPECT_EQ(scene["format"], "papercraft3d-scene");

  // The replayed scene file builds to the same components (names, faces, edges, areas, bounds).
  const CommandResult rebuilt =
      run("build " + (dir / "camp.json").string() + " -o " + (dir / "scene").string());
  ASSERT_EQ(rebuilt.status, 0) << rebuilt.output;
  const json from_scene = read_json(dir / "scene" / "camp_summary.json");
  EXPECT_EQ(from_scene["components"], from_session["components"]);
  EXPECT_EQ(from_scene["totals"], from_session["totals"]);
  std::ifstream a(dir / "session" / "camp.obj"), b(dir / "scene" / "camp.obj");
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(a)), {}),
            std::string((std::istreambuf_iterator<char>(b)), {}));
}

TEST(GestureCli, BadSessionsExitWithStatusTwoAndWriteNothing) {
  const fs::path dir = scratch("gestures_bad");
  const std::string camera =
      R"("camera": {"eye": [0.32, -0.22, 0.38], "target": [0.1, 0.075, 0.0], "fov_deg": 50, "width_px": 1024, "height_px": 768})";
  const std::string head =
      R"({"format": "papercraft3d-gestures", "version": 1, )" + camera + R"(, "events": [
    {"type": "sheet", "name": "sheet", "shape": "rectangle", "width_m": 0.2, "height_m": 0.15}, )";
  const std::string one_finger = R"([{"start": [0.5, 0.5], "end": [0.6, 0.5]}])";
  const std::vector<std::pair<std::string, std::string>> cases = {
      // The top of the screen shows the ground far beyond the sheet: the touch meets no face.
      {head + R"({"submode": "fold", "touches": [{"start": [0.5, 0.97], "end": [0.5, 0.9]}]}]})",
       "bad.json: events[1] (modeling/fold): touch 0 starts at (0.5, 0.97) and touches no face of "
       "component 'sheet'"},
      {head + R"({"type": "state", "submode": "bend"}, {"touches": )" + one_finger + "}]}",
       "bad.json: events[2] (modeling/bend): a bend (a two-finger pinch) needs 2 touches; this "
       "gesture has 1"},
      {head + R"({"type": "state", "submode": "spin"}]})",
       "bad.json: events[1]: submode 'spin' is unknown in the modeling mode (known: extend, fold, "
       "bend, crease_cut, view)"},
      {head + R"({"submode": "view", "touches": )" + one_finger + R"(, "force": 1}]})",
       "bad.json: events[1]: has an unknown field 'force'"},
      {"{\"format\": \"papercraft3d-gestures\", \"version\": 1,, }",
       "bad.json:1:50: malformed JSON"},
  };
  for (const auto& [text, expected] : cases) {
    write(dir / "bad.json", text);
    for (const std::string& command :
         {"replay " + (dir / "bad.json").string() + " -o " + (dir / "out.json").string(),
          "build " + (dir / "bad.json").string() + " -o " + (dir / "built").string()}) {
      const CommandResult r = run(command);
      EXPECT_EQ(r.status, 2) << command << "\n" << r.output;
      EXPECT_NE(r.output.find(expected), std::string::npos)
          << "expected: " << expected << "\ngot: " << r.output;
      EXPECT_FALSE(fs::exists(dir / "out.json"));
      EXPECT_FALSE(fs::exists(dir / "built"));
    }
  }
  // A session whose starting scene file is missing names both files.
  write(
      dir / "missing.json",
      R"({"format": "papercraft3d-gestures", "version": 1, "scene": "nowhere.json", "events": []})");
  const CommandResult r =
      run("replay " + (dir / "missing.json").string() + " -o " + (dir / "out.json").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("missing.json: scene: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("nowhere.json"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out.json"));
}

}  // namespace
}  // namespace papercraft::cli::testing
