// Fuzz target: cantilever calibration CSV (sim::parse_cantilever_csv).
#include "fuzz_harness.hpp"
#include "papercraft/sim/measurements.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace papercraft;
  fuzz::expect_input_error_only([&] {
    const sim::MeasurementSet set =
        sim::parse_cantilever_csv(std::string(fuzz::as_text(data, size)), "fuzz.csv");
    for (const sim::CantileverMeasurement& row : set.rows) row.observable_count();
  });
  return 0;
}
