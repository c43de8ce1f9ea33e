#pragma once
// The table of paper against print (not installed): one source for print3d.md and print3d.html.

#include <array>
#include <string>
#include <vector>

#include "papercraft/print3d/print3d.hpp"

namespace papercraft::print3d::detail {

/// The rows (what, paper build, 3D print), as §7.3 compares them.
std::vector<std::array<std::string, 3>> comparison_rows(const Print3dReport& report);

}  // namespace papercraft::print3d::detail
