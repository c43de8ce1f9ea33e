// Fuzz target: gesture sessions (model::replay_session), replayed against the scenes they name
// under data/sessions.
#include "fuzz_harness.hpp"
#include "papercraft/model/gestures.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace papercraft;
  const std::string base = fuzz::data_directory() + "/sessions";
  fuzz::expect_input_error_only([&] {
    const std::string_view text = fuzz::as_text(data, size);
    model::is_gesture_session(text);
    const model::SessionReplay replay = model::replay_session(text, "fuzz.json", base);
    for (const model::SceneComponent& c : replay.scene.components()) c.component.check_invariants();
  });
  return 0;
}
