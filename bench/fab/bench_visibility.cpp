// Visibility (§5.4, Eq. 7) on the jungle scene of §7.1 with 4 key views at 512 x 512 and 1,000
// candidate prisms 5-20 mm wide from random points of the models down to z = 0:
//   - building the cached buffers (single rays and 8-ray packets, Mrays/s),
//   - coverage() + visibility_with() for every candidate (what one greedy step costs),
//   - refresh() of every coverage after a support is added (a later step, no rays),
//   - the naive path, visibility_by_rerender, on a subset, per candidate,
// and, at the end, the ratio of the naive path to the incremental one per candidate.
// The Decision_* benchmarks are the measurement behind casting candidates against a small Embree
// scene per call rather than a hand-written Möller–Trumbore loop (see the report in the README).

#include <benchmark/benchmark.h>
#include <Eigen/Geometry>
#include <embree3/rtcore.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numbers>
#include <random>

#include "papercraft/fab/support/visibility.hpp"
#include "papercraft/model/scene_io.hpp"

namespace {
using namespace papercraft;
using fab::Triangle;
using Eigen::Vector3d;

struct Fixture {
  std::vector<Triangle> triangles;
  std::vector<int> owner;
  int models = 0;
  std::vector<fab::ViewCamera> views;
  std::vector<std::vector<Triangle>> candidates;
  std::vector<int> candidate_model;
};

std::vector<Triangle> prism(const Vector3d& top, double width, double angle) {
  // Equilateral cross-section of side `width`: circumradius width / sqrt(3).
  const double r = width / std::sqrt(3.0);
  Vector3d lo[3], hi[3];
  for (int i = 0; i < 3; ++i) {
    const double a = angle + 2.0 * std::numbers::pi * i / 3.0;
    lo[i] = Vector3d(top.x() + r * std::cos(a), top.y() + r * std::sin(a), 0.0);
    hi[i] = Vector3d(lo[i].x(), lo[i].y(), top.z());
  }
  std::vector<Triangle> t{{hi[0], hi[1], hi[2]}, {lo[0], lo[2], lo[1]}};
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    t.push_back({lo[i], lo[j], hi[j]});
    t.push_back({lo[i], hi[j], hi[i]});
  }
  return t;
}

const Fixture& fixture() {
  static const Fixture fixed = [] {
    Fixture x;
    const model::Scene scene =
        model::load_scene(std::filesystem::path(PAPERCRAFT_SOURCE_DIR) / "data/scenes/jungle.json");
    int index = 0;
    for (const model::SceneComponent& sc : scene.components()) {
      const model::Component& c = sc.component;
      for (model::FaceId f : c.live_faces()) {
        const auto& vs = c.face(f).vertices;
        // Faces lying on the ground are neither model nor support (the header's -1).
        bool on_ground = true;
        for (model::VertexId v : vs) on_ground = on_ground && std::abs(c.position(v).z()) < 1e-6;
        for (std::size_t k = 1; k + 1 < vs.size(); ++k) {
          // Each fan triangle split in 4 at its edge midpoints: the same surface in the few
          // thousand triangles this benchmark wants (the faces alone give about 540).
          const Vector3d a = c.position(vs[0]), b = c.position(vs[k]), d = c.position(vs[k + 1]);
          const Vector3d ab = 0.5 * (a + b), bd = 0.5 * (b + d), da = 0.5 * (d + a);
          for (const Triangle& t : {Triangle{a, ab, da}, Triangle{ab, b, bd}, Triangle{da, bd, d},
                                    Triangle{ab, bd, da}}) {
            x.triangles.push_back(t);
            x.owner.push_back(on_ground ? -1 : index);
          }
        }
      }
      ++index;
    }
    x.models = index;
    const auto& g = scene.settings.ground;
    const Vector3d c(g.center_m.x(), g.center_m.y(), g.height_m);
    const Vector3d hx(0.5 * g.size_m.x(), 0, 0), hy(0, 0.5 * g.size_m.y(), 0);
    x.triangles.push_back({c - hx - hy, c + hx - hy, c + hx + hy});
    x.triangles.push_back({c - hx - hy, c + hx + hy, c - hx + hy});
    x.owner.insert(x.owner.end(), 2, -1);
    for (const model::Camera& cam : scene.views) {
      fab::ViewCamera v;
      v.name = cam.name;
      v.eye = cam.eye;
      v.target = cam.target;
      v.up = cam.up;
      v.vertical_fov_deg = cam.vertical_fov_deg;
      v.width_px = v.height_px = 512;  // the budget's 4 views at 512 x 512
      x.views.push_back(v);
    }
    // Candidates from area-weighted random points of the models (seeded).
    std::vector<double> cumulative;
    std::vector<std::size_t> ids;
    double total = 0;
    for (std::size_t i = 0; i < x.triangles.size(); ++i) {
      if (x.owner[i] < 0) continue;
      const Triangle& t = x.triangles[i];
      total += 0.5 * (t.b - t.a).cross(t.c - t.a).norm();
      cumulative.push_back(total);
      ids.push_back(i);
    }
    std::mt19937 rng(20240501);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    while (x.candidates.size() < 1000) {
      const std::size_t k = static_cast<std::size_t>(
          std::lower_bound(cumulative.begin(), cumulative.end(), u(rng) * total) - cumulative.begin());
      const Triangle& t = x.triangles[ids[std::min(k, ids.size() - 1)]];
      double a = u(rng), b = u(rng);
      if (a + b > 1) a = 1 - a, b = 1 - b;
      const Vector3d p = t.a + a * (t.b - t.a) + b * (t.c - t.a);
      if (p.z() < 0.01) continue;  // a support needs some height
      x.candidates.push_back(prism(p, 0.005 + 0.015 * u(rng), 2 * std::numbers::pi * u(rng)));
      x.candidate_model.push_back(x.owner[ids[std::min(k, ids.size() - 1)]]);
    }
    std::printf("jungle: %zu triangles, %d models, %zu views, %zu candidates\n", x.triangles.size(),
                x.models, x.views.size(), x.candidates.size());
    return x;
  }();
  return fixed;
}

fab::VisibilityOptions options(bool packets) {
  fab::VisibilityOptions o;
  o.resolution_px = 512;
  o.packets = packets;
  return o;
}


void BM_BuildBuffers(benchmark::State& state) {
  const Fixture& f = fixture();
  const bool packets = state.range(0) != 0;
  std::size_t rays = 0;
  for (auto _ : state) {
    fab::VisibilityEngine e(f.triangles, f.owner, f.models, f.views, options(packets));
    rays += e.rays_cast();
    benchmark::DoNotOptimize(e.model_pixels(0, 0));
  }
  state.counters["Mrays/s"] = benchmark::Counter(static_cast<double>(rays) * 1e-6, benchmark::Counter::kIsRate);
  state.SetLabel(packets ? "packets of 8" : "single rays");
}
BENCHMARK(BM_BuildBuffers)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

// One greedy step's visibility work: coverage and Eq. 7 with the candidate, for all candidates.
void BM_CoverageAllCandidates(benchmark::State& state) {
  const Fixture& f = fixture();
  const bool packets = state.range(0) != 0;
  const fab::VisibilityEngine e(f.triangles, f.owner, f.models, f.views, options(packets));
  std::size_t rays = 0, covered = 0;
  double sum = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < f.candidates.size(); ++i) {
      const fab::Coverage c = e.coverage(f.candidates[i]);
      rays += c.rays_cast;
      for (const auto& v : c.views) covered += v.pixels.size();
      sum += e.visibility_with(f.candidate_model[i], c);
    }
  }
  benchmark::DoNotOptimize(sum);
  const double n = static_cast<double>(state.iterations()) * static_cast<double>(f.candidates.size());
  state.counters["rays/candidate"] = static_cast<double>(rays) / n;
  state.counters["covered px/candidate"] = static_cast<double>(covered) / n;
  state.counters["Mrays/s"] = benchmark::Counter(static_cast<double>(rays) * 1e-6, benchmark::Counter::kIsRate);
  state.SetLabel(packets ? "packets of 8" : "single rays");
}
BENCHMARK(BM_CoverageAllCandidates)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

// A later greedy step: the coverages computed once, brought up to date after one more support.
void BM_RefreshAllCandidates(benchmark::State& state) {
  const Fixture& f = fixture();
  fab::VisibilityEngine e(f.triangles, f.owner, f.models, f.views, options(true));
  std::vector<fab::Coverage> all;
  for (const auto& c : f.candidates) all.push_back(e.coverage(c));
  e.add_support(f.candidates[0], f.candidate_model[0]);
  double sum = 0;
  for (auto _ : state) {
    state.PauseTiming();
    std::vector<fab::Coverage> copy = all;
    state.ResumeTiming();
    for (std::size_t i = 0; i < copy.size(); ++i) {
      e.refresh(copy[i]);
      sum += e.visibility_with(f.candidate_model[i], copy[i]);
    }
  }
  benchmark::DoNotOptimize(sum);
}
BENCHMARK(BM_RefreshAllCandidates)->Unit(benchmark::kMillisecond);

void BM_AddSupport(benchmark::State& state) {
  const Fixture& f = fixture();
  for (auto _ : state) {
    state.PauseTiming();
    fab::VisibilityEngine e(f.triangles, f.owner, f.models, f.views, options(true));
    state.ResumeTiming();
    for (std::size_t i = 0; i < 20; ++i) e.add_support(f.candidates[i], f.candidate_model[i]);
  }
  state.SetLabel("20 supports");
}
BENCHMARK(BM_AddSupport)->Unit(benchmark::kMillisecond);

// The naive path: every view rendered again from scratch per candidate (on a subset).
void BM_RerenderSubset(benchmark::State& state) {
  const Fixture& f = fixture();
  const fab::VisibilityEngine e(f.triangles, f.owner, f.models, f.views, options(true));
  const std::size_t subset = 10;
  double sum = 0;
  for (auto _ : state)
    for (std::size_t i = 0; i < subset; ++i)
      sum += e.visibility_by_rerender(f.candidate_model[i], f.candidates[i]);
  benchmark::DoNotOptimize(sum);
  state.SetLabel("10 candidates");
}
BENCHMARK(BM_RerenderSubset)->Unit(benchmark::kMillisecond);

// --- the measurement behind the choice of caster for candidates ---------------------------------

struct EmbreeDevice {
  RTCDevice d = rtcNewDevice("threads=1");
  ~EmbreeDevice() { rtcReleaseDevice(d); }
};

RTCScene prism_scene(RTCDevice d, const std::vector<Triangle>& t) {
  RTCScene s = rtcNewScene(d);
  rtcSetSceneFlags(s, RTC_SCENE_FLAG_ROBUST);
  RTCGeometry g = rtcNewGeometry(d, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                         3 * sizeof(float), 3 * t.size()));
  auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                            3 * sizeof(unsigned), t.size()));
  for (std::size_t i = 0; i < t.size(); ++i) {
    const Vector3d* p[3] = {&t[i].a, &t[i].b, &t[i].c};
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) vb[9 * i + 3 * j + k] = static_cast<float>((*p[j])[k]);
    for (unsigned j = 0; j < 3; ++j) ib[3 * i + j] = static_cast<unsigned>(3 * i + j);
  }
  rtcCommitGeometry(g);
  rtcAttachGeometry(s, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(s);
  return s;
}

// The fixed cost of the chosen path: one small Embree scene per coverage() call.
void BM_Decision_EmbreePrismSceneBuild(benchmark::State& state) {
  const EmbreeDevice dev;
  const auto& c = fixture().candidates;
  std::size_t i = 0;
  for (auto _ : state) {
    RTCScene s = prism_scene(dev.d, c[i++ % c.size()]);
    rtcReleaseScene(s);
  }
}
BENCHMARK(BM_Decision_EmbreePrismSceneBuild)->Unit(benchmark::kMicrosecond);

// Rays at a prism from 1 m through a 64 x 64 grid of its screen box: Embree packets of 8 against
// the prism's scene, and a plain Möller–Trumbore loop over its 8 triangles (single precision).
struct RayGrid {
  Vector3d eye = Vector3d(0.0, -1.0, 0.05);
  std::vector<Vector3d> dirs;
  RayGrid() {
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x)
        dirs.push_back(Vector3d(-0.012 + 0.024 * x / 63.0, 1.0, 0.06 - 0.12 * y / 63.0));
  }
};

void BM_Decision_EmbreePackets(benchmark::State& state) {
  const EmbreeDevice dev;
  RTCScene s = prism_scene(dev.d, prism(Vector3d(0, 0, 0.1), 0.01, 0.3));
  const RayGrid g;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  std::size_t hits = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < g.dirs.size(); i += 8) {
      alignas(32) RTCRayHit8 rh;
      alignas(32) int valid[8];
      for (int k = 0; k < 8; ++k) {
        valid[k] = -1;
        rh.ray.org_x[k] = static_cast<float>(g.eye.x());
        rh.ray.org_y[k] = static_cast<float>(g.eye.y());
        rh.ray.org_z[k] = static_cast<float>(g.eye.z());
        rh.ray.dir_x[k] = static_cast<float>(g.dirs[i + k].x());
        rh.ray.dir_y[k] = static_cast<float>(g.dirs[i + k].y());
        rh.ray.dir_z[k] = static_cast<float>(g.dirs[i + k].z());
        rh.ray.tnear[k] = 0;
        rh.ray.tfar[k] = INFINITY;
        rh.ray.time[k] = 0;
        rh.ray.mask[k] = ~0u;
        rh.ray.id[k] = 0;
        rh.ray.flags[k] = 0;
        rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
      }
      rtcIntersect8(valid, s, &ctx, &rh);
      for (int k = 0; k < 8; ++k) hits += rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
    }
  }
  benchmark::DoNotOptimize(hits);
  rtcReleaseScene(s);
  state.counters["Mrays/s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * static_cast<double>(g.dirs.size()) * 1e-6,
      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Decision_EmbreePackets)->Unit(benchmark::kMicrosecond);

void BM_Decision_MollerTrumbore(benchmark::State& state) {
  const auto tris = prism(Vector3d(0, 0, 0.1), 0.01, 0.3);
  const RayGrid g;
  struct Pre {
    Eigen::Vector3f a, e1, e2;
  };
  std::vector<Pre> pre;
  for (const Triangle& t : tris)
    pre.push_back({t.a.cast<float>(), (t.b - t.a).cast<float>(), (t.c - t.a).cast<float>()});
  const Eigen::Vector3f o = g.eye.cast<float>();
  std::size_t hits = 0;
  for (auto _ : state) {
    for (const Vector3d& dd : g.dirs) {
      const Eigen::Vector3f d = dd.cast<float>();
      float best = INFINITY;
      for (const Pre& p : pre) {
        const Eigen::Vector3f h = d.cross(p.e2);
        const float det = p.e1.dot(h);
        if (std::abs(det) < 1e-12f) continue;
        const float inv = 1.0f / det;
        const Eigen::Vector3f s = o - p.a;
        const float uu = s.dot(h) * inv;
        if (uu < 0 || uu > 1) continue;
        const Eigen::Vector3f q = s.cross(p.e1);
        const float vv = d.dot(q) * inv;
        if (vv < 0 || uu + vv > 1) continue;
        const float t = p.e2.dot(q) * inv;
        if (t > 0 && t < best) best = t;
      }
      hits += best < INFINITY;
    }
  }
  benchmark::DoNotOptimize(hits);
  state.counters["Mrays/s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * static_cast<double>(g.dirs.size()) * 1e-6,
      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Decision_MollerTrumbore)->Unit(benchmark::kMicrosecond);

// Prints the naive-to-incremental ratio per candidate after the runs.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      // With --benchmark_repetitions, the medians stand for the runs.
      std::string name = r.benchmark_name();
      const std::string median = "_median";
      if (r.run_type == Run::RT_Aggregate) {
        if (name.size() <= median.size() || name.compare(name.size() - median.size(), median.size(), median) != 0)
          continue;
        name.resize(name.size() - median.size());
      }
      // CPU time: the machine is shared, and all of this is single-threaded.
      const double ms = r.GetAdjustedCPUTime() * to_ms(r.time_unit);
      if (name == "BM_CoverageAllCandidates/1") per_candidate_["incremental"] = ms / 1000.0;
      if (name == "BM_RerenderSubset") per_candidate_["rerender"] = ms / 10.0;
      if (name == "BM_RefreshAllCandidates") per_candidate_["refresh"] = ms / 1000.0;
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    const auto inc = per_candidate_.find("incremental"), re = per_candidate_.find("rerender");
    if (inc == per_candidate_.end() || re == per_candidate_.end()) return;
    std::printf("\nper candidate (CPU time): incremental (coverage + Eq. 7) %.4f ms, re-render "
                "%.2f ms, ratio %.0fx\n", inc->second, re->second, re->second / inc->second);
    const auto rf = per_candidate_.find("refresh");
    if (rf != per_candidate_.end())
      std::printf("per candidate in a later step: refresh + Eq. 7 %.5f ms (%.0fx below re-render)\n",
                  rf->second, re->second / rf->second);
  }

 private:
  static double to_ms(benchmark::TimeUnit u) {
    switch (u) {
      case benchmark::kNanosecond: return 1e-6;
      case benchmark::kMicrosecond: return 1e-3;
      case benchmark::kMillisecond: return 1.0;
      case benchmark::kSecond: return 1e3;
    }
    return 1.0;
  }
  std::map<std::string, double> per_candidate_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
