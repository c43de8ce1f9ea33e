// The budget of the printable solid: "the jungle's solid (union of all components) built in under
// 30 s here". Setup (not timed): the jungle loaded as `papercraft print3d` loads it. One iteration
// is print3d::make_print3d at §7.3's 1:6 without slicing or the Table 2 fit: every sheet
// thickened (offset or face prisms), the touching pairs, the unions island by island with exact
// constructions, CGAL's checks and the printability. Counters: triangles of the solid, islands.
// Run: build/bin/bench_print3d.

#include <benchmark/benchmark.h>

#include <filesystem>

#include "papercraft/fab/fabricate.hpp"
#include "papercraft/print3d/print3d.hpp"

namespace {

using namespace papercraft;

void BM_JungleSolidAtOneToSix(benchmark::State& state) {
  const fab::LoadedScene loaded = fab::load_for_fabrication(
      std::filesystem::path(PAPERCRAFT_SOURCE_DIR) / "data/scenes/jungle.json");
  print3d::Print3dOptions o;
  o.scale = 1.0 / 6.0;
  o.slice = false;
  o.paper_time = false;
  std::size_t triangles = 0, islands = 0;
  for (auto _ : state) {
    const print3d::Print3dReport r = print3d::make_print3d(loaded, o);
    triangles = r.solid.solid.triangles.size();
    islands = r.islands.size();
    benchmark::DoNotOptimize(triangles);
  }
  state.counters["triangles"] = static_cast<double>(triangles);
  state.counters["islands"] = static_cast<double>(islands);
}
BENCHMARK(BM_JungleSolidAtOneToSix)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
