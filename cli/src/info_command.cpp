// `papercraft info`: its own command family (cli/CMakeLists.txt), so that loading a scene to
// print what it holds starts no rendering or fabrication library.
#include <cstdio>

#include "command_entry.hpp"
#include "papercraft/model/scene_io.hpp"
#include "scene_commands.hpp"
#include "scene_summary.hpp"

namespace papercraft::cli {

using json = nlohmann::ordered_json;
using model::Scene;

int run_info(const InfoOptions& options) {
  const Scene scene = model::load_scene(options.scene);
  const json summary = scene_summary(scene, options.scene);
  if (options.json) {
    std::printf("%s\n", summary.dump(2).c_str());
    return 0;
  }
  const json& paper = summary["paper"];
  std::printf("scene '%s' (%s): physical scale %g\n", scene.name.c_str(),
              options.scene.string().c_str(), scene.settings.physical_scale);
  std::printf("  paper '%s': %.0f g/m2, %.0f um, E = %.2f GPa (%s)\n",
              paper["name"].get<std::string>().c_str(), paper["grammage_g_m2"].get<double>(),
              paper["thickness_m"].get<double>() * 1e6,
              paper["young_modulus_bending_pa"].get<double>() * 1e-9,
              paper["young_modulus_source"].get<std::string>().c_str());
  for (const json& c : summary["components"]) {
    std::printf("  %-16s %4zu faces  %4d boundary %4d crease %4d fold edges  %.4f m2  %zu ops\n",
                c["name"].get<std::string>().c_str(), c["faces"].get<std::size_t>(),
                c["edges"]["boundary"].get<int>(), c["edges"]["crease"].get<int>(),
                c["edges"]["fold"].get<int>(), c["area_m2"].get<double>(),
                c["operations"].get<std::size_t>());
  }
  std::printf("  views:");
  for (const model::Camera& v : scene.views) std::printf(" %s", v.name.c_str());
  std::printf("\n");
  return 0;
}

}  // namespace papercraft::cli

PAPERCRAFT_COMMAND_ENTRY(info, papercraft::cli::InfoOptions, papercraft::cli::run_info)
