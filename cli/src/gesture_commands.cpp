#include "gesture_commands.hpp"

#include "command_entry.hpp"

#include <cstdio>
#include <map>
#include <string>

#include "papercraft/common/errors.hpp"
#include "papercraft/model/gestures.hpp"
#include "papercraft/model/scene_io.hpp"

namespace papercraft::cli {

int run_replay(const ReplayOptions& options) {
  const model::SessionReplay replay = model::load_session(options.session);
  model::save_scene(replay.scene, options.output);
  std::map<std::string, int> counts;
  std::size_t operations = 0;
  for (const model::ReplayedEvent& event : replay.events) {
    ++counts[event.result.gesture];
    operations += event.result.operations().size();
    if (options.verbose) {
      std::printf("event %zu (%s): %s\n", event.index, event.type.c_str(),
                  event.result.gesture.c_str());
      for (const model::GestureEffect& effect : event.result.effects) {
        std::printf("  %s\n", model::describe(effect).c_str());
      }
    }
  }
  std::string kinds;
  for (const auto& [name, n] : counts)
    kinds += (kinds.empty() ? "" : ", ") + name + " x" + std::to_string(n);
  std::printf("replayed %zu events of '%s' (%s): %zu operations, %zu components -> %s\n",
              replay.events.size(), options.session.string().c_str(), kinds.c_str(), operations,
              replay.scene.components().size(), options.output.string().c_str());
  return 0;
}

}  // namespace papercraft::cli

PAPERCRAFT_COMMAND_ENTRY(replay, papercraft::cli::ReplayOptions, papercraft::cli::run_replay)
