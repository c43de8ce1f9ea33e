// The budget of verification: "verify of the supported jungle (static solve plus the buckling
// factor of every support) under 20 s here". Setup (not timed): the jungle at its own scale, its
// supports placed as `fabricate --supports-only` places them, the supported scene written and read
// back as `papercraft verify jungle_supported.json` reads it. One iteration is that verification
// (check::run_verification without placing): the shell model as built, its linear solution, the
// buckling of each distinct support shape on its own model, and the verdicts. Args: the nonlinear
// mode (0 never: static plus buckling, the budget's scope; 1 auto, what the command does by
// default) and the buckling threads (`verify --threads`, 2 by default). Counters: the static
// solve, the buckling and the nonlinear solution, seconds.
//
// The second budget: "`fabricate --physics shell` on the stage set under 60 s". One iteration is
// check::place_verified_supports on the stage set printed at 0.4 (scripts/demo's scale) with the
// scene's support settings and the default verification: the paper's placement, then verify, add,
// verify until every model passes. Counters: supports of the paper's placement and of the verified
// one, verifications, and whether every model ended verified.
// Run: build/bin/bench_verify.

#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <memory>

#include "papercraft/check/physics.hpp"
#include "papercraft/check/verify.hpp"
#include "papercraft/fab/fabricate.hpp"
#include "papercraft/model/scene_io.hpp"

namespace {

using namespace papercraft;

// The supported jungle, loaded once. The LoadedScene is initialised in place, never assigned:
// its FabScene points at its scene.
const fab::LoadedScene& supported_jungle() {
  static const std::unique_ptr<fab::LoadedScene> j = [] {
    const std::filesystem::path path =
        std::filesystem::path(PAPERCRAFT_SOURCE_DIR) / "data/scenes/jungle.json";
    const fab::LoadedScene loaded = fab::load_for_fabrication(path);
    const fab::PlacedSupports placed =
        fab::place_supports(loaded, fab::resolve_support_options(loaded.scene, {}));
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / "papercraft_bench_verify";
    std::filesystem::create_directories(dir);
    // The scene's textures are named relative to it: beside the copy too, as a user keeps them.
    const std::filesystem::path textures = dir / "textures";
    if (!std::filesystem::exists(textures)) {
      std::filesystem::create_directory_symlink(
          std::filesystem::path(PAPERCRAFT_SOURCE_DIR) / "data/scenes/textures", textures);
    }
    const std::filesystem::path file = dir / "jungle_supported.json";
    std::ofstream(file) << model::serialize_scene(placed.supported);
    return std::make_unique<fab::LoadedScene>(fab::load_for_fabrication(file));
  }();
  return *j;
}

void BM_VerifySupportedJungle(benchmark::State& state) {
  const fab::LoadedScene& loaded = supported_jungle();
  check::VerifyOptions options;
  options.shell.show_progress = false;
  options.nonlinear = state.range(0) ? check::NonlinearMode::Auto : check::NonlinearMode::Never;
  options.shell.buckling_threads = static_cast<int>(state.range(1));
  const fab::SupportOptions placement = fab::resolve_support_options(loaded.scene, {});
  double static_s = 0.0, buckling_s = 0.0, nonlinear_s = 0.0;
  std::size_t supports = 0, verified = 0;
  for (auto _ : state) {
    const check::Verification v = check::run_verification(loaded, placement, false, options);
    static_s += v.result.static_seconds;
    buckling_s += v.result.buckling_seconds;
    nonlinear_s += v.result.nonlinear_seconds;
    supports = v.supports.size();
    verified = 0;
    for (const check::ModelCheck& m : v.models) verified += m.verdict == check::Verdict::Verified;
    benchmark::DoNotOptimize(v.samples_over_d_m);
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["static_s"] = static_s / n;
  state.counters["buckling_s"] = buckling_s / n;
  state.counters["nonlinear_s"] = nonlinear_s / n;
  state.counters["supports"] = static_cast<double>(supports);
  state.counters["verified_models"] = static_cast<double>(verified);
}
BENCHMARK(BM_VerifySupportedJungle)
    ->Args({0, 1})
    ->Args({0, 2})
    ->Args({1, 2})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

void BM_FabricatePhysicsShellStageSet(benchmark::State& state) {
  const std::filesystem::path path =
      std::filesystem::path(PAPERCRAFT_SOURCE_DIR) / "data/scenes/stage_set.json";
  const fab::LoadedScene loaded = fab::load_for_fabrication(path, {}, 0.4);
  const fab::SupportOptions options = fab::resolve_support_options(loaded.scene, {});
  check::PhysicsOptions physics;
  physics.verify.shell.show_progress = false;
  std::size_t paper = 0, verified = 0, rounds = 0;
  bool all = false;
  for (auto _ : state) {
    const check::PhysicsPlacement p = check::place_verified_supports(loaded, options, physics);
    paper = p.paper.support_count();
    verified = p.placed.support_count();
    rounds = p.rounds.size();
    all = p.all_verified();
  }
  state.counters["paper_supports"] = static_cast<double>(paper);
  state.counters["verified_supports"] = static_cast<double>(verified);
  state.counters["verifications"] = static_cast<double>(rounds);
  state.counters["all_verified"] = all ? 1.0 : 0.0;
}
BENCHMARK(BM_FabricatePhysicsShellStageSet)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
