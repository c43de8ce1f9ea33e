// Fuzz target: paper-type JSON (sim::parse_paper_type). An accepted paper must give its sheet
// stiffness in both grain directions and survive being written and read back.
#include "fuzz_harness.hpp"
#include "papercraft/sim/paper_type.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace papercraft;
  fuzz::expect_input_error_only([&] {
    const sim::PaperType paper = sim::parse_paper_type(std::string(fuzz::as_text(data, size)), "fuzz");
    paper.sheet();
    paper.sheet(sim::GrainDirection::Machine);
    paper.sheet(sim::GrainDirection::Cross);
    try {
      sim::parse_paper_type(sim::paper_type_to_json(paper), "written");
    } catch (const InputError& e) {
      fuzz::report("written paper type refused", e.what());
    }
  });
  return 0;
}
