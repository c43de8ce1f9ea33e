// A synthetic scan of the stage set as its shell model stands (tests/scan/shell_scan.hpp): per
// model, the distances are the sag (the stage set's supports and shell solve: about 11 s).

#include "shell_scan.hpp"

namespace {

using namespace papercraft;

TEST(ScanShell, StageSetPerModelDistancesAreTheShellModelsSag) {
  const fab::LoadedScene loaded = fab::load_for_fabrication(std::string(PAPERCRAFT_SOURCE_DIR) + "/data/scenes/stage_set.json");
  const scan_test::ShellScan s = scan_test::shell_scan(loaded);
  // Flat nodes at exactly |n . u|: 84 % (the trees, sagging 1 um) to over 99 % (backdrop: 1.470 mm
  // largest distance, 1.4699 mm largest |n . u|) per model; the box (41 mm, linear) is left out.
  EXPECT_GE(scan_test::expect_distances_are_the_sag(s, 0.8), 8) << "most of the eleven models";
}

}  // namespace
