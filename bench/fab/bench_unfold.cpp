// Unfolding + layout (PaperCraft3D §6.3) timed on a Debian mesh (CGAL's elephant.off, 5,558
// triangles, libcgal-demo) and on the jungle scene. Counters: faces, pieces, sheets, paper use
// (area of the pieces over the printable area of the sheets used). Run build/bin/bench_unfold.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "papercraft/fab/print/layout.hpp"
#include "papercraft/fab/print/unfold.hpp"
#include "papercraft/model/mesh_io.hpp"
#include "papercraft/model/operations.hpp"
#include "papercraft/model/scene_io.hpp"

namespace {

namespace fs = std::filesystem;
using namespace papercraft;

// CGAL's sample mesh, unpacked once into the build tree (as the tests do).
fs::path cgal_mesh(const std::string& name) {
  const fs::path archive = "/usr/share/doc/libcgal-dev/data.tar.gz";
  const fs::path dir = fs::path(PAPERCRAFT_BINARY_DIR) / "bench" / "cgal_meshes";
  const fs::path file = dir / "data" / "meshes" / name;
  if (!fs::exists(file) && fs::exists(archive)) {
    fs::create_directories(dir);
    const std::string command =
        "tar xzf " + archive.string() + " -C " + dir.string() + " data/meshes/" + name;
    if (std::system(command.c_str()) != 0) return {};
  }
  return file;
}

void report(benchmark::State& state, const fab::Unfolding& u, const fab::SheetLayout& l) {
  state.counters["faces"] = static_cast<double>(u.stats.faces);
  state.counters["pieces"] = static_cast<double>(u.pieces.size());
  state.counters["sheets"] = l.sheet_count;
  state.counters["paper_use"] = l.paper_use(u);
  state.counters["overlap_tests"] = static_cast<double>(u.stats.overlap_tests);
}

void run_mesh(benchmark::State& state, const char* name, double scale) {
  const fs::path path = cgal_mesh(name);
  if (path.empty() || !fs::exists(path)) {
    state.SkipWithError(
        "needs the Debian package libcgal-demo (/usr/share/doc/libcgal-dev/data.tar.gz)");
    return;
  }
  const model::MeshImport m = model::import_mesh_file(path, {});
  model::Component c;
  model::apply(c, m.mesh);
  const fab::SheetSpec spec;
  fab::UnfoldOptions o;
  o.scale = scale;
  o.printable = spec.printable();
  fab::Unfolding u;
  fab::SheetLayout l;
  for (auto _ : state) {
    u = fab::unfold_component(c, name, -1, o);
    l = fab::layout_pieces(u, spec);
    benchmark::DoNotOptimize(l.sheet_count);
  }
  report(state, u, l);
}

// elephant.off is 1 unit long: at 0.15 a 150 mm elephant, as the tests unfold it.
void BM_UnfoldLayout_Elephant(benchmark::State& state) { run_mesh(state, "elephant.off", 0.15); }
BENCHMARK(BM_UnfoldLayout_Elephant)->Unit(benchmark::kMillisecond);

// fandisk.off: 12,946 triangles of a CAD part with sharp edges, 150 mm.
void BM_UnfoldLayout_Fandisk(benchmark::State& state) { run_mesh(state, "fandisk.off", 0.15); }
BENCHMARK(BM_UnfoldLayout_Fandisk)->Unit(benchmark::kMillisecond);

// The jungle scene at the largest scale its ground sheet fits a letter sheet (0.268).
void BM_UnfoldLayout_Jungle(benchmark::State& state) {
  const model::Scene scene =
      model::load_scene(std::string(PAPERCRAFT_SOURCE_DIR) + "/data/scenes/jungle.json");
  const fab::SheetSpec spec;
  fab::UnfoldOptions o;
  o.printable = spec.printable();
  o.scale = std::floor(fab::largest_fitting_scale(scene, o.printable).scale * 1000.0) / 1000.0;
  fab::Unfolding u;
  fab::SheetLayout l;
  for (auto _ : state) {
    u = fab::unfold_scene(scene, o);
    l = fab::layout_pieces(u, spec);
    benchmark::DoNotOptimize(l.sheet_count);
  }
  report(state, u, l);
  state.counters["scale"] = o.scale;
}
BENCHMARK(BM_UnfoldLayout_Jungle)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
