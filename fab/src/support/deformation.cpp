// Deformation, PaperCraft3D §5.3: a sheet sags by less than d_m within l_m of a support (Eq. 4
// solved for L); the model is sampled with points about evenly spread, each scored by Eq. 6,
// d_D = l / l_m − 1 within 2 l_m of its nearest support or fold and 1 beyond, and D(m) is their
// mean (Eq. 5). Also §5.3's column buckling: the load each support carries and what it can.

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <queue>

#include "candidates.hpp"
#include "support_problem_impl.hpp"
#include "papercraft/sim/cantilever.hpp"
#include "papercraft/sim/column.hpp"

namespace papercraft::fab {

using Eigen::Vector3d;

double SupportProblem::Impl::l_m(double tilt_rad) const {
  // Eq. 4 solved for L at d = d_m (sim/cantilever.hpp), for the sheet's tilt; a steep sheet does
  // not sag in linear theory, but cannot stand taller than its self-weight buckling length
  // (Greenhill, sim/column.hpp), so that bounds it.
  const double linear = sim::linear_max_unsupported_length_m(options.d_m_m, sheet, tilt_rad);
  return std::min(linear, sim::self_weight_buckling_length_m(sheet));
}

// §5.3: "if a large face is supported at its edges, bending may occur in the middle". A fold
// whose faces meet at a real angle is a stiff line the sheet hangs from as a cantilever from
// its clamp (Eq. 4's setting), so with fold supports each sample starts at Eq. 6 for its
// distance to the nearest such fold of its model instead of at 1.
void SupportProblem::Impl::make_baseline() {
  baseline.assign(scene.models.size(), {});
  std::vector<std::vector<std::pair<Vector3d, Vector3d>>> folds(scene.models.size());
  if (options.fold_supports) {
    const double min_rad = options.fold_support_min_deg * std::numbers::pi / 180.0;
    for (std::size_t ci = 0; ci < scene.scene->components().size(); ++ci) {
      const int m = scene.component_model[ci];
      if (m < 0) continue;
      const model::Component& comp = scene.scene->components()[ci].component;
      for (model::EdgeId e : comp.live_edges()) {
        const model::Edge& edge = comp.edge(e);
        if (!edge.is_interior() || std::abs(edge.fold_angle_rad) < min_rad) continue;
        folds[static_cast<std::size_t>(m)].emplace_back(scene.physical_scale * comp.position(edge.vertices[0]),
                                                        scene.physical_scale * comp.position(edge.vertices[1]));
      }
    }
  }
  for (std::size_t m = 0; m < scene.models.size(); ++m) {
    for (const Sample& s : samples[m]) {
      double nearest = INFINITY;
      for (const auto& [a, b] : folds[m]) {
        const Vector3d ab = b - a;
        const double t = std::clamp((s.position - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
        nearest = std::min(nearest, (a + t * ab - s.position).norm());
      }
      baseline[m].push_back(std::isfinite(nearest) ? deformation_term(nearest, s.l_m) : 1.0);
    }
  }
}

void SupportProblem::Impl::make_samples() {
  samples.assign(scene.models.size(), {});
  const double h = std::max(options.sample_spacing_factor * l_m(0.0), 0.002);
  const std::vector<detail::FacePiece> grid = detail::segment_faces(scene, h);
  for (const detail::FacePiece& piece : grid) {
    const FabFace& f = scene.faces[static_cast<std::size_t>(piece.face)];
    samples[static_cast<std::size_t>(f.model)].push_back({piece.centroid, piece.face, l_m(f.tilt_rad), piece.area_m2});
  }
  // The faces' corners too (the tip of a cantilever is where it sags most), once each.
  for (std::size_t m = 0; m < scene.models.size(); ++m) {
    std::map<std::array<long long, 3>, bool> seen;
    for (int fi : scene.models[m].faces) {
      const FabFace& f = scene.faces[static_cast<std::size_t>(fi)];
      for (const Vector3d& p : f.polygon) {
        const std::array<long long, 3> key{std::llround(p.x() * 1e7), std::llround(p.y() * 1e7), std::llround(p.z() * 1e7)};
        if (!seen.emplace(key, true).second) continue;
        samples[m].push_back({p, fi, l_m(f.tilt_rad), 0.0});
      }
    }
  }
}

// Straight-line distances (the paper's), or along the surface through a graph of the samples.
void SupportProblem::Impl::make_reach() {
  reach.assign(candidates.size(), {});
  for (const Candidate& c : candidates) {
    const std::vector<Sample>& ss = samples[static_cast<std::size_t>(c.model)];
    Reach& r = reach[static_cast<std::size_t>(c.id)];
    std::vector<double> dist(ss.size(), INFINITY);
    for (std::size_t i = 0; i < ss.size(); ++i) {
      double d = (ss[i].position - c.top).norm();
      if (c.kind == Candidate::Kind::Curvature) d = std::min(d, (ss[i].position - c.bottom).norm());
      dist[i] = d;
    }
    if (options.geodesic_distance) dist = along_surface(c, dist);
    for (std::size_t i = 0; i < ss.size(); ++i) {
      const double v = deformation_term(dist[i], ss[i].l_m);
      if (v < 1.0) {
        r.sample.push_back(static_cast<std::uint32_t>(i));
        r.d_d.push_back(v);
      }
    }
  }
}

// Distances along the surface: Dijkstra over the model's samples, linking samples on the same
// face, or on faces sharing a corner, within 1.5 sample spacings; the sources are the samples
// on the candidate's own face, at their straight-line distance.
std::vector<double> SupportProblem::Impl::along_surface(const Candidate& c, const std::vector<double>& straight) const {
  const std::vector<Sample>& ss = samples[static_cast<std::size_t>(c.model)];
  const double h = std::max(options.sample_spacing_factor * l_m(0.0), 0.002);
  auto touching = [&](int fa, int fb) {
    if (fa == fb) return true;
    for (const Vector3d& p : scene.faces[static_cast<std::size_t>(fa)].polygon) {
      for (const Vector3d& q : scene.faces[static_cast<std::size_t>(fb)].polygon) {
        if ((p - q).norm() < 1e-7) return true;
      }
    }
    return false;
  };
  std::vector<double> dist(ss.size(), INFINITY);
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (std::size_t i = 0; i < ss.size(); ++i) {
    if (ss[i].face == c.face || (c.kind == Candidate::Kind::Curvature && straight[i] < 1.5 * h)) {
      dist[i] = straight[i];
      queue.emplace(dist[i], i);
    }
  }
  const double limit = 2.0 * l_m(0.0) * 4.0;
  while (!queue.empty()) {
    const auto [d, i] = queue.top();
    queue.pop();
    if (d > dist[i] || d > limit) continue;
    for (std::size_t j = 0; j < ss.size(); ++j) {
      const double step = (ss[j].position - ss[i].position).norm();
      if (step > 1.5 * h || !touching(ss[i].face, ss[j].face)) continue;
      if (d + step < dist[j]) {
        dist[j] = d + step;
        queue.emplace(dist[j], j);
      }
    }
  }
  return dist;
}

// Each sample's weight goes to its nearest support (ground pieces included): the supports'
// shares of the model's weight, in newtons.
std::vector<std::pair<int, double>> SupportProblem::Impl::loads(int m, const std::vector<int>& supports) const {
  const std::vector<Sample>& ss = samples[static_cast<std::size_t>(m)];
  std::vector<double> load(supports.size(), 0.0);
  const double g = 9.80665;
  for (const Sample& s : ss) {
    if (s.weight <= 0.0) continue;
    double best = INFINITY;
    std::size_t at = supports.size();
    for (std::size_t k = 0; k < supports.size(); ++k) {
      const Candidate& c = candidates[static_cast<std::size_t>(supports[k])];
      if (!carries_ground_load(c)) continue;
      const double d = (s.position - c.top).norm();
      if (d < best) {
        best = d;
        at = k;
      }
    }
    if (at < supports.size()) load[at] += s.weight * scene.grammage_kg_m2 * g;
  }
  std::vector<std::pair<int, double>> out;
  for (std::size_t k = 0; k < supports.size(); ++k) out.emplace_back(supports[k], load[k]);
  return out;
}

double SupportProblem::Impl::critical_load(const Candidate& c) const {
  if (c.kind != Candidate::Kind::Vertical && c.kind != Candidate::Kind::Angled) return INFINITY;
  // §5.3 column buckling, with the correct section and the wall buckling the paper's Euler
  // formula misses (sim/column.hpp); fixed at both glued ends as the paper assumes.
  return sim::check_prism_column(modulus_pa, c.side_m, thickness_m, c.length_m).critical_load_n;
}

double deformation_term(double distance_m, double l_m) {
  // Eq. 6: l / l_m(v) - 1 if l <= 2 l_m(v), 1 otherwise.
  return distance_m <= 2.0 * l_m ? distance_m / l_m - 1.0 : 1.0;
}

double SupportProblem::max_unsupported_length_m(double tilt_rad) const { return impl_->l_m(tilt_rad); }
std::size_t SupportProblem::sample_count(int model) const {
  return impl_->samples.at(static_cast<std::size_t>(model)).size();
}

std::vector<Vector3d> SupportProblem::sample_points(int model) const {
  std::vector<Vector3d> out;
  for (const Impl::Sample& s : impl_->samples.at(static_cast<std::size_t>(model))) out.push_back(s.position);
  return out;
}

std::vector<double> SupportProblem::sample_baseline(int model) const {
  return impl_->baseline.at(static_cast<std::size_t>(model));
}

std::vector<double> SupportProblem::sample_reach_m(int model) const {
  std::vector<double> out;
  for (const Impl::Sample& s : impl_->samples.at(static_cast<std::size_t>(model))) out.push_back(s.l_m);
  return out;
}

double SupportProblem::deformation(int model, const std::vector<int>& supports) const {
  const auto& ss = impl_->samples.at(static_cast<std::size_t>(model));
  std::vector<double> best = impl_->baseline.at(static_cast<std::size_t>(model));
  for (int id : supports) {
    const Impl::Reach& r = impl_->reach.at(static_cast<std::size_t>(id));
    for (std::size_t k = 0; k < r.sample.size(); ++k) best[r.sample[k]] = std::min(best[r.sample[k]], r.d_d[k]);
  }
  double sum = 0.0;
  for (double b : best) sum += b;
  return ss.empty() ? 0.0 : sum / static_cast<double>(ss.size());  // Eq. 5
}

}  // namespace papercraft::fab
