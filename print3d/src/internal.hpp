#pragma once
// Helpers shared by print3d's sources (not installed): where the project's data lives, and text
// trimming for the files print3d reads.

#include <filesystem>
#include <string>

namespace papercraft::print3d::detail {

/// PAPERCRAFT_DATA_DIR when set, else the source tree's data/ (the build's definition).
std::filesystem::path data_dir();

/// `s` without leading and trailing blanks (spaces, tabs, carriage returns).
std::string trim(const std::string& s);

}  // namespace papercraft::print3d::detail
