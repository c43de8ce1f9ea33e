// `papercraft report scan` run as a user runs it, on synthetic scans (labelled synthetic: made
// here from the reference with a known motion and seeded noise, written as XYZ in millimetres):
// every file, the same bytes again, per model against a scene, and every bad input with its exit
// status. Renders, so under xvfb.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "cli_helpers.hpp"
#include "papercraft/common/format.hpp"
#include "papercraft/fab/fabricate.hpp"
#include "papercraft/scan/scan.hpp"
#include "papercraft/viz/field_render.hpp"

namespace papercraft::cli::testing {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The scalene prism of test_scan (0.3 x 0.17 x 0.2 m), as an OBJ in millimetres.
const char* const kPrismObj =
    "v 0 0 0\nv 300 0 0\nv 80 0 170\nv 0 200 0\nv 300 200 0\nv 80 200 170\n"
    "f 1 2 3\nf 4 6 5\nf 1 5 2\nf 1 4 5\nf 2 6 3\nf 2 5 6\nf 3 4 1\nf 3 6 4\n";

/// A synthetic scan of `ref`: `count` points with `noise_m` noise, rotated 35 degrees about
/// (1, 2, 3) and moved (120, -50, 300) mm, written as XYZ in millimetres.
void write_synthetic_xyz(const scan::Reference& ref, std::size_t count, double noise_m, const fs::path& path) {
  scan::ScanData s = scan::synthetic_scan(ref, count, 0.0, noise_m, 5);
  const Eigen::Matrix3d r = Eigen::AngleAxisd(35.0 * std::numbers::pi / 180.0, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  std::ostringstream out;
  out << "# synthetic scan\n";
  for (const Eigen::Vector3d& p : s.points_m) {
    const Eigen::Vector3d q = 1000.0 * (r * p + Eigen::Vector3d(0.12, -0.05, 0.3));
    out << format_double(q.x()) << " " << format_double(q.y()) << " " << format_double(q.z()) << "\n";
  }
  write(path, out.str());
}

TEST(ScanCli, SyntheticPrismScanWritesEveryFileTheSameAgain) {
  const fs::path dir = scratch("scan_prism");
  write(dir / "prism.obj", kPrismObj);
  write_synthetic_xyz(scan::reference_from_mesh(dir / "prism.obj", scan::Units::Millimetre), 20000, 0.0002, dir / "scan.xyz");
  const std::string args = "report scan " + (dir / "scan.xyz").string() + " --reference " + (dir / "prism.obj").string() +
                           " --units mm --no-times -o ";
  const CommandResult r = run(args + (dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* f : {"scan.json", "scan.md", "scan.html", "scan_distances.vtp", "scan_distance.png"})
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  const auto j = nlohmann::json::parse(read(dir / "out/scan.json"));
  EXPECT_EQ(j["status"], "measured");
  // Noise 0.2 mm per axis: RMS distance 0.2 mm (10 %).
  EXPECT_NEAR(j["rms_mm"].get<double>(), 0.2, 0.02);
  for (const char* k : {"mean_mm", "p95_mm", "max_mm", "hausdorff_mm", "scale"}) EXPECT_TRUE(j[k].is_number()) << k;
  EXPECT_EQ(j["transform"].size(), 4u);
  const viz::VtuSummary vtp = viz::read_vtp_summary(dir / "out/scan_distances.vtp");
  EXPECT_EQ(vtp.points, 20000);
  EXPECT_NEAR(vtp.max_point_magnitude("distance_mm"), j["max_mm"].get<double>(), 1e-9);
  EXPECT_NE(read(dir / "out/scan.html").find("data:image/png;base64,iVBORw0KGgo"), std::string::npos) << "the PNG embedded";
  // Again: the same bytes.
  ASSERT_EQ(run(args + (dir / "again").string()).status, 0);
  for (const char* f : {"scan.json", "scan.md", "scan.html", "scan_distances.vtp"})
    EXPECT_EQ(read(dir / "out" / f), read(dir / "again" / f)) << f;
}

TEST(ScanCli, StageSetScanHasFiguresPerModel) {
  const fs::path dir = scratch("scan_stage");
  const std::string scene = std::string(PAPERCRAFT_SOURCE_DIR) + "/data/scenes/stage_set.json";
  const fab::LoadedScene loaded = fab::load_for_fabrication(scene);
  const scan::Reference ref = scan::reference_from_fab_scene(loaded.fab, scene);
  write_synthetic_xyz(ref, 50000, 0.0003, dir / "stage.xyz");
  const CommandResult r = run("report scan " + (dir / "stage.xyz").string() + " --reference " + scene +
                              " --units mm --no-render -o " + (dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = nlohmann::json::parse(read(dir / "out/scan.json"));
  ASSERT_EQ(j["models"].size(), ref.model_names.size());
  for (const auto& m : j["models"]) {
    EXPECT_TRUE(m["covered"].get<bool>()) << m["name"];
    EXPECT_NEAR(m["rms_mm"].get<double>(), 0.3, 0.05) << m["name"];
  }
  EXPECT_FALSE(fs::exists(dir / "out/scan_distance.png"));
}

TEST(ScanCli, BadInputExitsTwoAndNoOverlapExitsThree) {
  const fs::path dir = scratch("scan_bad");
  write(dir / "prism.obj", kPrismObj);
  const std::string ref = " --reference " + (dir / "prism.obj").string() + " --no-render -o " + (dir / "out").string();
  write(dir / "ok.xyz", "0 0 0\n300 0 0\n");
  CommandResult r = run("report scan " + (dir / "ok.xyz").string() + ref + " --units furlong");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("unknown units"), std::string::npos) << r.output;
  r = run("report scan " + (dir / "ok.xyz").string() + ref);
  EXPECT_EQ(r.status, 2) << "--units is required: " << r.output;
  write(dir / "empty.ply", "");
  r = run("report scan " + (dir / "empty.ply").string() + ref + " --units mm");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("empty.ply: the file is empty"), std::string::npos) << r.output;
  write(dir / "bad.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nbogus line\nend_header\n");
  r = run("report scan " + (dir / "bad.ply").string() + ref + " --units mm");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("bad.ply:6"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out")) << "nothing written";
  // A scan 5 m off, taken as registered: the alignment fails, said so, no figures, exit 3.
  write(dir / "far.xyz", "5000 0 0\n5300 0 0\n5080 0 170\n5000 200 0\n");
  r = run("report scan " + (dir / "far.xyz").string() + ref + " --units mm --no-align");
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_NE(r.output.find("does not overlap the reference"), std::string::npos) << r.output;
  const auto j = nlohmann::json::parse(read(dir / "out/scan.json"));
  EXPECT_EQ(j["status"], "not_aligned");
  EXPECT_TRUE(j["rms_mm"].is_null());
  EXPECT_FALSE(fs::exists(dir / "out/scan_distances.vtp"));
}

}  // namespace
}  // namespace papercraft::cli::testing
