// Fuzz target: FOLD files (model::parse_fold), folded with the default options.
#include "fuzz_harness.hpp"
#include "papercraft/model/fold_format.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace papercraft;
  fuzz::expect_input_error_only([&] {
    model::parse_fold(fuzz::as_text(data, size), "fuzz.fold", model::FoldImportOptions{});
  });
  return 0;
}
