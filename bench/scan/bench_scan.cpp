// The budget of `report scan`: "a 1-million-point scan against the stage set aligned and measured
// in under 10 s here". Setup (not timed): the stage set at its physical scale as the reference
// (its models kept), and a synthetic scan of it: 1,000,000 points uniform on its area (seed 1),
// 0.3 mm Gaussian noise per axis, rotated 35 degrees about (1, 2, 3) and moved (120, -50, 300)
// mm. One iteration is scan::measure_scan with the default options: the coarse start (principal
// axes, 25 starts ranked, 4 refined), ICP on 20,000 points, the distances of every scan point,
// 100,000 reference samples against the cloud, PMP's Hausdorff both ways and the figures per
// model. Arg: threads for the closest-point queries (0: all). Counters: the RMS distance (mm),
// ICP iterations, the alignment's and the measurement's seconds.
// Run: build/bin/bench_scan.

#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <numbers>

#include "papercraft/fab/fabricate.hpp"
#include "papercraft/scan/scan.hpp"

namespace {

using namespace papercraft;

struct Setup {
  scan::Reference reference;
  scan::ScanData scan;
};

const Setup& stage_set_scan() {
  static const Setup s = [] {
    const fab::LoadedScene loaded = fab::load_for_fabrication(std::string(PAPERCRAFT_SOURCE_DIR) + "/data/scenes/stage_set.json");
    Setup out;
    out.reference = scan::reference_from_fab_scene(loaded.fab, "stage_set.json");
    out.scan = scan::synthetic_scan(out.reference, 1'000'000, 0.0, 0.0003, 1);
    const Eigen::Matrix3d r =
        Eigen::AngleAxisd(35.0 * std::numbers::pi / 180.0, Eigen::Vector3d(1.0, 2.0, 3.0).normalized()).toRotationMatrix();
    for (Eigen::Vector3d& p : out.scan.points_m) p = r * p + Eigen::Vector3d(0.12, -0.05, 0.3);
    return out;
  }();
  return s;
}

void BM_ScanStageSetMillionPoints(benchmark::State& state) {
  const Setup& s = stage_set_scan();
  scan::ScanOptions options;
  options.threads = static_cast<int>(state.range(0));
  scan::ScanReport r;
  for (auto _ : state) {
    r = scan::measure_scan(s.scan, s.reference, options);
    benchmark::DoNotOptimize(r.hausdorff_m);
  }
  state.counters["rms_mm"] = 1000.0 * r.scan_to_reference.rms_m;
  state.counters["icp_iterations"] = r.icp_iterations;
  state.counters["align_s"] = r.align_seconds;
  state.counters["measure_s"] = r.measure_seconds;
  state.counters["measured"] = r.measured() ? 1.0 : 0.0;
}
BENCHMARK(BM_ScanStageSetMillionPoints)->Arg(0)->Arg(1)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
