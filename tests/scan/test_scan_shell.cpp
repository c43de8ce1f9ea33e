// A synthetic scan of the shelf as its shell model stands (tests/scan/shell_scan.hpp): the
// distances per model are the sag.

#include "shell_scan.hpp"

namespace {

using namespace papercraft;

TEST(ScanShell, ShelfPerModelDistancesAreTheShellModelsSag) {
  const fab::LoadedScene loaded = fab::load_for_fabrication(std::string(PAPERCRAFT_SOURCE_DIR) + "/tests/fab/scenes/shelf.json");
  const scan_test::ShellScan s = scan_test::shell_scan(loaded);
  // The shelf sags 0.386 mm at most with its supports (Verify.ShelfWithPlacedSupports...).
  EXPECT_NEAR(s.simulation.result.largest_sag.value_m, 0.386e-3, 0.01e-3);
  EXPECT_EQ(scan_test::expect_distances_are_the_sag(s, 0.8), 1);
}

}  // namespace
