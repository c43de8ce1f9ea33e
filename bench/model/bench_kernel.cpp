// Kernel speed on a 10,000-face component (crease, fold and undo each under 5 ms).
// The component is a 1 m square sheet creased into a 100 x 100 grid of 10,000 faces.
#include <benchmark/benchmark.h>

#include <cstdio>

#include "papercraft/model/operations.hpp"

namespace {

using namespace papercraft::model;

constexpr int kGrid = 100;           // 100 x 100 = 10,000 faces
constexpr double kSide = 1.0;        // metres
constexpr double kCell = kSide / kGrid;

Crease line(double u0, double v0, double u1, double v1) {
  Crease c;
  c.p0 = PointSpec::material(u0, v0);
  c.p1 = PointSpec::material(u1, v1);
  c.face = FaceSelector::containing_material(0.5 * (u0 + u1), 0.5 * (v0 + v1));
  return c;
}

const Component& grid() {
  static const Component component = [] {
    Component c;
    CreateSheet sheet;
    sheet.width_m = kSide;
    sheet.height_m = kSide;
    apply(c, sheet);
    for (int i = 1; i < kGrid; ++i) {
      apply(c, line(i * kCell, 0.0, i * kCell, kSide));
      apply(c, line(0.0, i * kCell, kSide, i * kCell));
    }
    if (c.live_face_count() != kGrid * kGrid) std::abort();
    c.check_invariants();
    return c;
  }();
  return component;
}

// A crease between grid lines, through the whole sheet: splits a column of 100 faces.
void BM_Crease10k(benchmark::State& state) {
  Component c = grid();
  const Crease op = line(0.5 + 0.5 * kCell, 0.0, 0.5 + 0.5 * kCell, kSide);
  for (auto _ : state) {
    apply(c, op);
    state.PauseTiming();
    apply(c, Undo{});
    state.ResumeTiming();
  }
  state.counters["faces"] = static_cast<double>(c.live_face_count());
}
BENCHMARK(BM_Crease10k)->Unit(benchmark::kMillisecond);

// The same crease naming the face by id: the difference is the cost of finding the face that
// contains a material point (a scan of the live faces).
void BM_Crease10kFaceById(benchmark::State& state) {
  Component c = grid();
  Crease op = line(0.5 + 0.5 * kCell, 0.0, 0.5 + 0.5 * kCell, kSide);
  op.face = FaceSelector::by_id(resolve(c, *op.face));
  for (auto _ : state) {
    apply(c, op);
    state.PauseTiming();
    apply(c, Undo{});
    state.ResumeTiming();
  }
}
BENCHMARK(BM_Crease10kFaceById)->Unit(benchmark::kMillisecond);

// A diagonal crease: crosses about 200 faces.
void BM_CreaseDiagonal10k(benchmark::State& state) {
  Component c = grid();
  const Crease op = line(0.0031, 0.0, kSide, kSide - 0.0031);
  for (auto _ : state) {
    apply(c, op);
    state.PauseTiming();
    apply(c, Undo{});
    state.ResumeTiming();
  }
}
BENCHMARK(BM_CreaseDiagonal10k)->Unit(benchmark::kMillisecond);

Fold half_fold() {
  Fold f;
  f.edge = EdgeSelector::near_material(0.5, 0.5 * kCell);  // the middle grid line
  f.angle_deg = 90.0;
  f.moving_side = FaceSelector::containing_material(0.75, 0.5 + 0.5 * kCell);
  return f;
}

// Folding the middle line by 90 degrees turns 5,000 faces (100 hinge edges).
void BM_Fold10k(benchmark::State& state) {
  Component c = grid();
  const Fold op = half_fold();
  for (auto _ : state) {
    apply(c, op);
    state.PauseTiming();
    apply(c, Undo{});
    state.ResumeTiming();
  }
  state.counters["moved_vertices"] = static_cast<double>(c.records().back().vertices_after.size());
}
BENCHMARK(BM_Fold10k)->Unit(benchmark::kMillisecond);

void BM_UndoFold10k(benchmark::State& state) {
  Component c = grid();
  const Fold op = half_fold();
  for (auto _ : state) {
    state.PauseTiming();
    apply(c, op);
    state.ResumeTiming();
    apply(c, Undo{});
  }
}
// Undo takes microseconds, so a fixed count keeps the untimed re-folds (and the slots left by
// undone creases) bounded.
BENCHMARK(BM_UndoFold10k)->Unit(benchmark::kMillisecond)->Iterations(400);

void BM_UndoCrease10k(benchmark::State& state) {
  Component c = grid();
  const Crease op = line(0.5 + 0.5 * kCell, 0.0, 0.5 + 0.5 * kCell, kSide);
  for (auto _ : state) {
    state.PauseTiming();
    apply(c, op);
    state.ResumeTiming();
    apply(c, Undo{});
  }
}
BENCHMARK(BM_UndoCrease10k)->Unit(benchmark::kMillisecond)->Iterations(400);

void BM_RedoFold10k(benchmark::State& state) {
  Component c = grid();
  apply(c, half_fold());
  for (auto _ : state) {
    state.PauseTiming();
    apply(c, Undo{});
    state.ResumeTiming();
    apply(c, Redo{});
  }
}
BENCHMARK(BM_RedoFold10k)->Unit(benchmark::kMillisecond)->Iterations(400);

// The invariant check on the same component (run after every operation in tests).
void BM_CheckInvariants10k(benchmark::State& state) {
  const Component& c = grid();
  for (auto _ : state) c.check_invariants();
}
BENCHMARK(BM_CheckInvariants10k)->Unit(benchmark::kMillisecond);

// Building the grid from scratch: 198 creases over a growing flat region.
void BM_BuildGrid10k(benchmark::State& state) {
  for (auto _ : state) {
    Component c;
    CreateSheet sheet;
    sheet.width_m = kSide;
    sheet.height_m = kSide;
    apply(c, sheet);
    for (int i = 1; i < kGrid; ++i) {
      apply(c, line(i * kCell, 0.0, i * kCell, kSide));
      apply(c, line(0.0, i * kCell, kSide, i * kCell));
    }
    benchmark::DoNotOptimize(c.live_face_count());
  }
}
BENCHMARK(BM_BuildGrid10k)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
