// Elastica solves (both methods, with and without the error estimate) and a full calibration of
// the shipped synthetic MD/CD file.

#include <benchmark/benchmark.h>

#include <filesystem>

#include "papercraft/sim/calibration.hpp"
#include "papercraft/sim/elastica.hpp"
#include "papercraft/sim/measurements.hpp"

namespace {
using namespace papercraft::sim;

void BM_ElasticaShooting(benchmark::State& state) {
  const double kappa = static_cast<double>(state.range(0));
  ElasticaOptions o;
  o.estimate_error = false;
  for (auto _ : state) benchmark::DoNotOptimize(solve_heavy_elastica(kappa, 0.0, o));
}
BENCHMARK(BM_ElasticaShooting)->Arg(1)->Arg(5)->Arg(30)->Unit(benchmark::kMicrosecond);

void BM_ElasticaShootingWithErrorEstimate(benchmark::State& state) {
  const double kappa = static_cast<double>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(solve_heavy_elastica(kappa, 0.0));
}
BENCHMARK(BM_ElasticaShootingWithErrorEstimate)->Arg(1)->Arg(5)->Unit(benchmark::kMicrosecond);

void BM_ElasticaCollocation(benchmark::State& state) {
  ElasticaOptions o;
  o.method = ElasticaMethod::Collocation;
  o.collocation_intervals = static_cast<int>(state.range(0));
  o.estimate_error = false;
  for (auto _ : state) benchmark::DoNotOptimize(solve_heavy_elastica(5.0, 0.0, o));
}
BENCHMARK(BM_ElasticaCollocation)->Arg(32)->Arg(64)->Unit(benchmark::kMicrosecond);

void BM_CalibrateSyntheticMdCd(benchmark::State& state) {
  const MeasurementSet data = read_cantilever_csv(std::filesystem::path(PAPERCRAFT_SOURCE_DIR) /
                                                  "data/measurements/synthetic-printer-80gsm-md-cd.csv");
  for (auto _ : state) benchmark::DoNotOptimize(calibrate(data));
}
BENCHMARK(BM_CalibrateSyntheticMdCd)->Unit(benchmark::kMillisecond);

}  // namespace
