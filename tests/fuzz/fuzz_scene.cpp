// Fuzz target: scene JSON (model::parse_scene). A scene the reader accepts must also survive
// being written and read back (serialize_scene's output is a scene file).
#include "fuzz_harness.hpp"
#include "papercraft/model/scene_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace papercraft;
  const std::string base = fuzz::data_directory() + "/scenes";
  fuzz::expect_input_error_only([&] {
    const model::Scene scene = model::parse_scene(fuzz::as_text(data, size), "fuzz.json", base);
    const std::string text = model::serialize_scene(scene);
    try {
      model::parse_scene(text, "written.json", base);
    } catch (const InputError& e) {
      fuzz::report("written scene refused", e.what());
    }
  });
  return 0;
}
