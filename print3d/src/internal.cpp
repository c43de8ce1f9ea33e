// print3d's shared helpers (internal.hpp).

#include "internal.hpp"

#include <cstdlib>

#ifndef PAPERCRAFT_PRINT3D_DATA_DIR
#error "PAPERCRAFT_PRINT3D_DATA_DIR must be defined by the build (the source tree's data/ directory)"
#endif

namespace papercraft::print3d::detail {

std::filesystem::path data_dir() {
  if (const char* dir = std::getenv("PAPERCRAFT_DATA_DIR"); dir && *dir) return std::filesystem::path(dir);
  return std::filesystem::path(PAPERCRAFT_PRINT3D_DATA_DIR);
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

}  // namespace papercraft::print3d::detail
