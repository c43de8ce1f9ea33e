#pragma once
// The JSON summary of a loaded scene that `info --json` prints and `build` writes: its
// components (faces, edges by kind, area, bounds, operations), its paper type and key views.

#include <filesystem>
#include <nlohmann/json.hpp>

#include "papercraft/model/scene.hpp"

namespace papercraft::cli {

nlohmann::ordered_json scene_summary(const model::Scene& scene, const std::filesystem::path& source);

}  // namespace papercraft::cli
