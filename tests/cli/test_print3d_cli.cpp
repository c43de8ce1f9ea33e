// `papercraft print3d` run as a user runs it: the files, a real PrusaSlicer run, the same bytes
// again, and every bad input with its exit status.

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli_helpers.hpp"

namespace papercraft::cli::testing {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(Print3dCli, PlanarDemoIsSlicedWithTimeMassAndEveryFile) {
  const fs::path dir = scratch("print3d_demo");
  const CommandResult r = run("print3d " + planar_demo_scene() + " -o " + dir.string() + " --scale 0.4 --no-times");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* f : {"print3d.json", "print3d.md", "print3d.html", "planar_demo_print.stl", "planar_demo_print.3mf",
                        "planar_demo_slicer.ini", "planar_demo_print.gcode", "planar_demo_print_oblique.png",
                        "planar_demo_print_below.png"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  // The renders are PNGs, embedded whole in the self-contained page.
  const std::string png = read(dir / "planar_demo_print_oblique.png");
  ASSERT_GT(png.size(), 1000U);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  const std::string html = read(dir / "print3d.html");
  EXPECT_NE(html.find("src=\"data:image/png;base64,iVBOR"), std::string::npos);
  EXPECT_EQ(html.find("http"), std::string::npos);
  EXPECT_NE(html.find("<th>stiffness: largest sag under self-weight</th>"), std::string::npos);
  const auto j = nlohmann::json::parse(read(dir / "print3d.json"));
  EXPECT_EQ(j["status"], "printable");
  EXPECT_GT(j["print_time_h"].get<double>(), 0.05);
  EXPECT_GT(j["filament_g"].get<double>(), 1.0);
  EXPECT_GE(j["support_g"].get<double>(), 0.0);
  EXPECT_TRUE(j["fits_printer"].get<bool>());
  EXPECT_DOUBLE_EQ(j["scale"].get<double>(), 0.4);
  EXPECT_EQ(j["slicing"]["slicer_version"].get<std::string>().rfind("PrusaSlicer-", 0), 0U);
  EXPECT_TRUE(j["paper_time_h"].is_number());
  EXPECT_EQ(j["solid"]["edge_uses"]["boundary"], 0);
  // Both builds' stiffness: the paper build's shell model is solved on the demo; the print's
  // figure is solved or says why not.
  EXPECT_EQ(j["stiffness"]["paper"]["status"], "solved");
  EXPECT_GT(j["stiffness"]["paper"]["max_sag_mm"].get<double>(), 0.0);
  EXPECT_FALSE(j["stiffness"]["paper"]["where"].get<std::string>().empty());
  EXPECT_FALSE(j["stiffness"]["print"]["reason"].get<std::string>().empty());
  EXPECT_NE(read(dir / "print3d.md").find(j["slicing"]["slicer_version"].get<std::string>()), std::string::npos);
  // Two more runs with the same flags: the same solid, byte for byte (PrusaSlicer slices on
  // several threads, and its G-code's last digits can differ between runs of the same input).
  const std::string quick = " --scale 0.4 --no-times --no-slice --no-stiffness --no-render";
  const fs::path once = scratch("print3d_demo_once"), again = scratch("print3d_demo_again");
  ASSERT_EQ(run("print3d " + planar_demo_scene() + " -o " + once.string() + quick).status, 0);
  ASSERT_EQ(run("print3d " + planar_demo_scene() + " -o " + again.string() + quick).status, 0);
  for (const char* f : {"planar_demo_print.stl", "planar_demo_print.3mf", "planar_demo_slicer.ini", "print3d.json",
                        "print3d.html"})
    EXPECT_EQ(read(once / f), read(again / f)) << f;
}

TEST(Print3dCli, AMissingSlicerStillWritesTheSolidAndExitsThree) {
  const fs::path dir = scratch("print3d_noslicer");
  const CommandResult r = run("print3d " + planar_demo_scene() + " -o " + dir.string() +
                              " --scale 0.4 --no-paper-time --no-stiffness --slicer prusa-slicer-not-here");
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_NE(r.output.find("Debian package prusa-slicer"), std::string::npos) << r.output;
  const auto j = nlohmann::json::parse(read(dir / "print3d.json"));
  EXPECT_EQ(j["slicing"]["status"], "slicer_missing");
  EXPECT_TRUE(j["print_time_h"].is_null());
  EXPECT_TRUE(fs::exists(dir / "planar_demo_print.stl"));
  EXPECT_FALSE(fs::exists(dir / "planar_demo_print.gcode"));
}

TEST(Print3dCli, BadScalesAndPrintersExitTwoNamingTheValue) {
  const fs::path dir = scratch("print3d_bad");
  const std::string base = "print3d " + planar_demo_scene() + " -o " + dir.string() + " --no-slice --no-paper-time --no-stiffness ";
  CommandResult r = run(base + "--scale 1:6 --fit-printer 200x200x200");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("not both"), std::string::npos) << r.output;
  r = run(base + "--scale 1:1000");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("nothing is printable"), std::string::npos) << r.output;
  r = run(base + "--fit-printer 200x200x0.5");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("cannot hold any part"), std::string::npos) << r.output;
  r = run(base + "--fit-printer 200x200");
  EXPECT_EQ(r.status, 2) << r.output;
  r = run(base + "--wall-mm 0.2");
  EXPECT_EQ(r.status, 2) << r.output;
  r = run(base + "--width 10");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--width"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "print3d.json"));  // nothing half-written
  // Too large for the printer at the scale asked: written, exit 3, with the largest scale that fits.
  r = run(base + "--scale 1 --printer 100x100x100");
  EXPECT_EQ(r.status, 3) << r.output;
  const auto j = nlohmann::json::parse(read(dir / "print3d.json"));
  EXPECT_EQ(j["status"], "does_not_fit");
  EXPECT_FALSE(j["fits_printer"].get<bool>());
  EXPECT_LT(j["largest_scale_that_fits"].get<double>(), 1.0);
}

}  // namespace
}  // namespace papercraft::cli::testing
