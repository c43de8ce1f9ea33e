// Support placement: PaperCraft3D §5.2 (stability, Eqs. 2-3), §5.3 (deformation, Eqs. 4-6, and
// column buckling), §5.4 (visibility, Eq. 7) and §6.1 (the greedy maximisation of Eq. 11).

#include "papercraft/fab/support/supports.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <exception>
#include <memory>
#include <optional>
#include <thread>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <queue>
#include <set>

#include "candidates.hpp"
#include "geometry/flat_geometry.hpp"
#include "papercraft/common/errors.hpp"
#include "papercraft/common/files.hpp"
#include "papercraft/common/progress.hpp"
#include "papercraft/sim/cantilever.hpp"
#include "papercraft/sim/column.hpp"

namespace papercraft::fab {

using Eigen::Vector2d;
using Eigen::Vector3d;

const char* to_string(Candidate::Kind kind) {
  switch (kind) {
    case Candidate::Kind::Ground: return "ground";
    case Candidate::Kind::Vertical: return "vertical";
    case Candidate::Kind::Angled: return "angled";
    case Candidate::Kind::Tab: return "tab";
    case Candidate::Kind::Curvature: return "curvature";
  }
  return "?";
}

const char* to_string(ModelSupports::Status status) {
  switch (status) {
    case ModelSupports::Status::Stable: return "stable";
    case ModelSupports::Status::PoolExhausted: return "pool_exhausted";
    case ModelSupports::Status::LimitReached: return "limit_reached";
    case ModelSupports::Status::NoSupportPossible: return "no_support_possible";
  }
  return "?";
}

const char* to_string(SupportOptions::Base base) {
  return base == SupportOptions::Base::SupportPolygon ? "support_polygon" : "contact_area";
}

SupportOptions::Base parse_base(const std::string& text) {
  if (text == "support_polygon") return SupportOptions::Base::SupportPolygon;
  if (text == "contact_area") return SupportOptions::Base::ContactArea;
  throw InputError("base '" + text + "'", "must be support_polygon or contact_area");
}

bool SupportResult::all_stable() const {
  return std::all_of(models.begin(), models.end(),
                     [](const ModelSupports& m) { return m.status == ModelSupports::Status::Stable; });
}

void SupportOptions::validate() const {
  auto bad = [](const std::string& what, const std::string& why) { throw InputError(what, why); };
  const auto num = [](double v) { return format_double(v); };
  for (const auto& [name, v] : {std::pair{"kI", k_visibility}, std::pair{"kD", k_deformation}}) {
    if (!(v >= 0.0 && v <= 1.0)) bad(name, "must be in [0, 1], not " + num(v));
  }
  if (std::abs(k_visibility + k_deformation - 1.0) > 1e-9) {
    bad("kI + kD", "must be 1 (§6.1: \"the constraint that kI + kD = 1\"), not " + num(k_visibility) + " + " +
                       num(k_deformation) + " = " + num(k_visibility + k_deformation));
  }
  if (!(s_min_m >= 0.0) || !std::isfinite(s_min_m)) bad("S_min", "must be a non-negative length in metres, not " + num(s_min_m));
  if (uses_margin() && !std::isfinite(min_margin_m)) bad("min margin", "must be a finite length in metres, not " + num(min_margin_m));
  if (!(d_m_m > 0.0) || !std::isfinite(d_m_m)) bad("d_m", "must be a positive length in metres, not " + num(d_m_m));
  if (!(candidate_spacing_m > 0.0) || !std::isfinite(candidate_spacing_m)) {
    bad("candidate spacing", "must be a positive length in metres, not " + num(candidate_spacing_m));
  }
  if (thicknesses_m.empty()) bad("thicknesses", "need at least one support thickness");
  for (double t : thicknesses_m) {
    if (!(t > 0.0) || !std::isfinite(t)) bad("thicknesses", "must be positive lengths in metres, not " + num(t));
    if (t >= candidate_spacing_m) {
      bad("thicknesses", "a support side of " + num(t) + " m is not smaller than the candidate spacing " +
                             num(candidate_spacing_m) + " m (§6.1 segments faces into pieces wider than a support)");
    }
  }
  if (resolution_px < 16 || resolution_px > 8192) bad("resolution", "must be 16..8192 pixels, not " + std::to_string(resolution_px));
  if (!(steep_deg > 0.0 && steep_deg < 90.0)) bad("steep angle", "must be in (0, 90) degrees, not " + num(steep_deg));
  if (!(tab_max_height_m >= 0.0) || !(tab_max_mass_kg >= 0.0) || !(tab_depth_m > 0.0)) {
    bad("tab limits", "must be non-negative (depth positive)");
  }
  if (!(min_support_length_m >= 0.0)) bad("minimum support length", "must be non-negative, not " + num(min_support_length_m));
  if (!(sample_spacing_factor > 0.0 && sample_spacing_factor <= 2.0)) {
    bad("sample spacing factor", "must be in (0, 2], not " + num(sample_spacing_factor));
  }
  if (!(fold_support_min_deg > 0.0 && fold_support_min_deg <= 180.0)) {
    bad("fold support angle", "must be in (0, 180] degrees, not " + num(fold_support_min_deg));
  }
  if (!(load_safety_factor >= 1.0)) bad("load safety factor", "must be at least 1, not " + num(load_safety_factor));
  if (max_supports_per_model < 0) bad("max supports", "must be non-negative, not " + std::to_string(max_supports_per_model));
  ground.validate();
}

SupportOptions apply_scene_settings(const model::SupportSettings& settings, SupportOptions base) {
  if (settings.k_visibility) base.k_visibility = *settings.k_visibility;
  if (settings.k_deformation) base.k_deformation = *settings.k_deformation;
  // One weight alone fixes the other (kI + kD = 1).
  if (settings.k_visibility && !settings.k_deformation) base.k_deformation = 1.0 - *settings.k_visibility;
  if (settings.k_deformation && !settings.k_visibility) base.k_visibility = 1.0 - *settings.k_deformation;
  if (settings.s_min_m) base.s_min_m = *settings.s_min_m;
  if (settings.min_margin_m) base.min_margin_m = *settings.min_margin_m;
  if (settings.base) base.base = parse_base(*settings.base);
  if (settings.d_m_m) base.d_m_m = *settings.d_m_m;
  if (settings.views) base.views = *settings.views;
  if (settings.candidate_spacing_m) base.candidate_spacing_m = *settings.candidate_spacing_m;
  if (settings.thicknesses_m) base.thicknesses_m = *settings.thicknesses_m;
  if (settings.resolution_px) base.resolution_px = *settings.resolution_px;
  if (settings.geodesic_distance) base.geodesic_distance = *settings.geodesic_distance;
  return base;
}

std::vector<ViewCamera> ring_views(const FabScene& scene, int count, double elevation_deg, int size_px) {
  if (count < 1 || count > 360) throw InputError("ring views", "must be 1..360, not " + std::to_string(count));
  if (!(elevation_deg > -90.0 && elevation_deg < 90.0)) {
    throw InputError("ring elevation", "must be in (-90, 90) degrees, not " + format_double(elevation_deg));
  }
  Vector3d lo = Vector3d::Constant(INFINITY), hi = Vector3d::Constant(-INFINITY);
  for (std::size_t t = 0; t < scene.triangles.size(); ++t) {
    if (scene.triangle_owner[t] < 0) continue;
    for (const Vector3d& p : {scene.triangles[t].a, scene.triangles[t].b, scene.triangles[t].c}) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  if (!std::isfinite(lo.x())) throw InputError("ring views", "the scene has no models to look at");
  const Vector3d centre = 0.5 * (lo + hi);
  const double radius = 0.5 * (hi - lo).norm();
  const double fov_deg = 40.0;
  // Far enough that the bounding sphere fits the field of view, with a 10 % border.
  const double distance = 1.1 * radius / std::sin(0.5 * fov_deg * std::numbers::pi / 180.0);
  const double e = elevation_deg * std::numbers::pi / 180.0;
  std::vector<ViewCamera> views;
  for (int k = 0; k < count; ++k) {
    const double a = -0.5 * std::numbers::pi + 2.0 * std::numbers::pi * k / count;
    ViewCamera v;
    v.name = "ring_" + std::to_string(k + 1);
    v.eye = centre + distance * Vector3d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
    v.target = centre;
    v.up = Vector3d::UnitZ();
    v.vertical_fov_deg = fov_deg;
    v.width_px = v.height_px = size_px;
    views.push_back(v);
  }
  return views;
}

namespace {

// Axis-aligned box of a candidate's triangles (empty for none), for the quick rejection
// detail::supports_intersect starts with.
struct Box3 {
  Vector3d lo = Vector3d::Constant(INFINITY), hi = Vector3d::Constant(-INFINITY);
  explicit Box3(const std::vector<Triangle>& triangles) {
    for (const Triangle& t : triangles) {
      for (const Vector3d& p : {t.a, t.b, t.c}) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
    }
  }
  bool overlaps(const Box3& o) const { return !((lo.array() > o.hi.array()).any() || (o.lo.array() > hi.array()).any()); }
};

struct Sample {
  Vector3d position;
  int face = 0;
  double l_m = 0.0;     // §5.3 l_m(v)
  double weight = 0.0;  // area it stands for (load sharing)
};

// (sample, d_D) for the samples a candidate reaches within 2 l_m (Eq. 6's first branch).
struct Reach {
  std::vector<std::uint32_t> sample;
  std::vector<double> d_d;
};

double d_d(double distance, double l_m) { return deformation_term(distance, l_m); }

// The support polygon's hull (Eq. 2's base): contacts closer than 1e-12 m count as one.
std::vector<Vector2d> convex_hull(std::vector<Vector2d> p) {
  return detail::convex_hull(std::move(p), 1e-12, detail::HullTurns::Rounded);
}

// The area centroid of a convex polygon (counter-clockwise); a segment's midpoint or the point
// itself when it has no area.
Vector2d polygon_centroid(const std::vector<Vector2d>& hull) {
  if (hull.empty()) return Vector2d::Zero();
  double area2 = 0.0;
  Vector2d sum = Vector2d::Zero();
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Vector2d& a = hull[i];
    const Vector2d& b = hull[(i + 1) % hull.size()];
    const double cross = a.x() * b.y() - a.y() * b.x();
    area2 += cross;
    sum += cross * (a + b);
  }
  if (std::abs(area2) > 1e-14) return sum / (3.0 * area2);
  Vector2d lo = hull[0], hi = hull[0];
  for (const Vector2d& p : hull) {
    if (p.x() < lo.x() || (p.x() == lo.x() && p.y() < lo.y())) lo = p;
    if (p.x() > hi.x() || (p.x() == hi.x() && p.y() > hi.y())) hi = p;
  }
  return 0.5 * (lo + hi);
}

// Signed distance of q inside the convex polygon (counter-clockwise): > 0 inside.
double signed_margin(const std::vector<Vector2d>& hull, const Vector2d& q) {
  if (hull.empty()) return -INFINITY;
  if (hull.size() == 1) return -(q - hull[0]).norm();
  if (hull.size() == 2) {
    const Vector2d d = hull[1] - hull[0];
    const double t = std::clamp((q - hull[0]).dot(d) / d.squaredNorm(), 0.0, 1.0);
    return -(hull[0] + t * d - q).norm();
  }
  double inside = INFINITY, outside = 0.0;
  bool in = true;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Vector2d a = hull[i], b = hull[(i + 1) % hull.size()];
    const Vector2d d = (b - a).normalized();
    const double side = d.x() * (q - a).y() - d.y() * (q - a).x();
    inside = std::min(inside, side);
    if (side < 0.0) in = false;
    const double t = std::clamp((q - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    const double dist = (a + t * (b - a) - q).norm();
    outside = i == 0 ? dist : std::min(outside, dist);
  }
  return in ? inside : -outside;
}

}  // namespace

struct SupportProblem::Impl {
  const FabScene& scene;
  sim::PaperType paper;
  SupportOptions options;
  sim::SheetStiffness sheet;
  double thickness_m = 0.0, modulus_pa = 0.0;
  std::vector<Candidate> candidates;
  std::size_t discarded = 0;
  std::vector<std::vector<Sample>> samples;   // per model
  /// Per model and sample: Eq. 6 for the nearest fold line (1 without fold supports), the value
  /// each sample starts from before any support is added.
  std::vector<std::vector<double>> baseline;
  std::vector<Reach> reach;                   // per candidate
  std::vector<ViewCamera> views;              // the selected key views
  VisibilityOptions visibility_options;
  std::vector<Coverage> coverage;             // per candidate, against the models alone
  std::unique_ptr<VisibilityEngine> engine;   // the models alone: each solve() starts from a copy
  std::vector<Box3> body_box;                 // per candidate, of its triangles
  std::vector<Vector2d> model_centroid_xy;    // Eq. 3 projected
  double setup_seconds = 0.0;

  Impl(const FabScene& s, const sim::PaperType& p, const SupportOptions& o) : scene(s), paper(p), options(o) {}

  double l_m(double tilt_rad) const {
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
  void make_baseline() {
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
        baseline[m].push_back(std::isfinite(nearest) ? d_d(nearest, s.l_m) : 1.0);
      }
    }
  }

  void make_samples() {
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
  void make_reach() {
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
        const double v = d_d(dist[i], ss[i].l_m);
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
  std::vector<double> along_surface(const Candidate& c, const std::vector<double>& straight) const {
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

  Vector2d centroid_xy(const FabModel& m) const {
    // Eq. 3: c(m) = (1 / a(m)) Σ_f a(f) (Σ_{v ∈ V(f)} v) / |V(f)|, then projected on the ground.
    Vector3d sum = Vector3d::Zero();
    double area = 0.0;
    for (int fi : m.faces) {
      const FabFace& f = scene.faces[static_cast<std::size_t>(fi)];
      sum += f.area_m2 * f.vertex_average;
      area += f.area_m2;
    }
    return (sum / area).head<2>();
  }

  bool carries_ground_load(const Candidate& c) const { return c.kind != Candidate::Kind::Curvature; }

  // Eq. 2: S = |proj(c(m), g) - c(m ∩ g)|, the base being the ground pieces and the footprints:
  // the centroid of their convex hull, or of the pieces themselves by area (SupportOptions::Base).
  double stability(int m, const std::vector<int>& supports) const {
    return stability(m, supports, options.base);
  }
  double stability(int m, const std::vector<int>& supports, SupportOptions::Base base) const {
    return stability_of(m, base_terms(supports), base);
  }

  // The terms Eq. 2's base is made of: the contacts' area-weighted footprint centroids and the
  // hull of their corners (the support polygon).
  struct BaseTerms {
    Vector2d sum = Vector2d::Zero();
    double area = 0.0;
    std::vector<Vector2d> hull;
  };
  BaseTerms base_terms(const std::vector<int>& supports) const {
    BaseTerms t;
    std::vector<Vector2d> corners;
    for (int id : supports) {
      const Candidate& c = candidates[static_cast<std::size_t>(id)];
      if (!carries_ground_load(c)) continue;
      t.sum += c.footprint_area_m2 * c.footprint_centroid;
      t.area += c.footprint_area_m2;
      corners.insert(corners.end(), c.footprint.begin(), c.footprint.end());
    }
    t.hull = convex_hull(corners);
    return t;
  }
  double stability_of(int m, const BaseTerms& t, SupportOptions::Base base) const {
    if (t.area <= 0.0 && t.hull.empty()) return INFINITY;
    Vector2d centre = t.area > 0.0 ? Vector2d(t.sum / t.area) : Vector2d::Zero();
    if (base == SupportOptions::Base::SupportPolygon) centre = polygon_centroid(t.hull);
    return (model_centroid_xy[static_cast<std::size_t>(m)] - centre).norm();
  }
  // Eq. 2 for the supports of `now` plus one more candidate, without going over them again: the
  // hull of (hull of A) ∪ B is the hull of A ∪ B, and the candidate comes last in either sum.
  double stability_with(int m, const BaseTerms& now, int id, SupportOptions::Base base) const {
    const Candidate& c = candidates[static_cast<std::size_t>(id)];
    if (!carries_ground_load(c)) return stability_of(m, now, base);
    return stability_of(m, base_terms_with(now, id), base);
  }
  BaseTerms base_terms_with(const BaseTerms& now, int id) const {
    const Candidate& c = candidates[static_cast<std::size_t>(id)];
    if (!carries_ground_load(c)) return now;
    BaseTerms with;
    with.sum = now.sum + c.footprint_area_m2 * c.footprint_centroid;
    with.area = now.area + c.footprint_area_m2;
    with.hull = now.hull;
    with.hull.insert(with.hull.end(), c.footprint.begin(), c.footprint.end());
    with.hull = convex_hull(std::move(with.hull));
    return with;
  }
  // Whether two candidates' bodies intersect (§6.1), with the cached boxes as the first test.
  bool clash(int a, int b) const {
    return body_box[static_cast<std::size_t>(a)].overlaps(body_box[static_cast<std::size_t>(b)]) &&
           detail::supports_intersect(candidates[static_cast<std::size_t>(a)], candidates[static_cast<std::size_t>(b)]);
  }
  // Of model m's available candidates, the pair that does not clash and brings S (now, from
  // `base_now`) down most; {-1, -1} if none lowers it (SupportOptions::pair_when_stuck).
  std::pair<int, int> best_lowering_pair(int m, const BaseTerms& base_now, double S, const std::vector<char>& available,
                                         SupportOptions::Base base) const {
    std::vector<int> ids;
    for (const Candidate& c : candidates) {
      if (c.model == m && available[static_cast<std::size_t>(c.id)] && carries_ground_load(c)) ids.push_back(c.id);
    }
    double best_s = S - 1e-12;
    std::pair<int, int> best{-1, -1};
    for (std::size_t i = 0; i < ids.size(); ++i) {
      const BaseTerms with_a = base_terms_with(base_now, ids[i]);
      for (std::size_t j = i + 1; j < ids.size(); ++j) {
        const double s2 = stability_with(m, with_a, ids[j], base);
        if (!(s2 < best_s) || clash(ids[i], ids[j])) continue;
        best_s = s2;
        best = {ids[i], ids[j]};
      }
    }
    return best;
  }

  double margin(int m, const std::vector<int>& supports) const {
    return signed_margin(base_terms(supports).hull, model_centroid_xy[static_cast<std::size_t>(m)]);
  }

  // Each sample's weight goes to its nearest support (ground pieces included): the supports'
  // shares of the model's weight, in newtons.
  std::vector<std::pair<int, double>> loads(int m, const std::vector<int>& supports) const {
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

  double critical_load(const Candidate& c) const {
    if (c.kind != Candidate::Kind::Vertical && c.kind != Candidate::Kind::Angled) return INFINITY;
    // §5.3 column buckling, with the correct section and the wall buckling the paper's Euler
    // formula misses (sim/column.hpp); fixed at both glued ends as the paper assumes.
    return sim::check_prism_column(modulus_pa, c.side_m, thickness_m, c.length_m).critical_load_n;
  }
};

SupportProblem::SupportProblem(const FabScene& scene, const sim::PaperType& paper, const SupportOptions& options)
    : impl_(new Impl(scene, paper, options)) {
  const auto start = std::chrono::steady_clock::now();
  options.validate();
  Impl& d = *impl_;
  d.modulus_pa = paper.young_modulus_pa();
  d.thickness_m = paper.thickness_m.value;
  d.sheet = paper.sheet();
  // The key views the supports hide from (§6 "what views they want to consider").
  if (options.views.empty()) {
    d.views = scene.views;
  } else {
    for (const std::string& name : options.views) {
      const auto it = std::find_if(scene.views.begin(), scene.views.end(), [&](const ViewCamera& v) { return v.name == name; });
      if (it == scene.views.end()) {
        std::string known;
        for (const ViewCamera& v : scene.views) known += (known.empty() ? "'" : ", '") + v.name + "'";
        throw InputError("view '" + name + "'", "is not a key view of the scene" +
                                                    (known.empty() ? std::string(" (it has none)") : " (it has " + known + ")"));
      }
      d.views.push_back(*it);
    }
  }
  if (d.views.empty() && options.k_visibility > 0.0) {
    throw InputError("views", "the scene has no key views, so visibility (kI > 0) cannot be measured");
  }
  d.visibility_options.resolution_px = options.resolution_px;
  Progress progress("support candidates", 4);
  const std::vector<detail::FacePiece> pieces = detail::segment_faces(scene, options.candidate_spacing_m);
  d.candidates = detail::make_candidates(scene, pieces, options, &d.discarded);
  progress.update(1);
  d.make_samples();
  d.make_baseline();
  for (const FabModel& m : scene.models) d.model_centroid_xy.push_back(d.centroid_xy(m));
  d.make_reach();
  for (const Candidate& c : d.candidates) d.body_box.emplace_back(c.triangles);
  progress.update(2);
  if (!d.views.empty()) {
    d.engine = std::make_unique<VisibilityEngine>(scene.triangles, scene.triangle_owner,
                                                  static_cast<int>(scene.models.size()), d.views, d.visibility_options);
    const VisibilityEngine& engine = *d.engine;
    for (int v = 0; v < engine.view_count(); ++v) {
      std::size_t seen = 0;
      for (std::size_t m = 0; m < scene.models.size(); ++m) seen += engine.model_pixels(v, static_cast<int>(m));
      if (seen == 0) throw InputError("view '" + d.views[static_cast<std::size_t>(v)].name + "'", "sees nothing of the scene");
    }
    d.coverage.resize(d.candidates.size());
    for (const Candidate& c : d.candidates) {
      if (c.kind != Candidate::Kind::Ground) d.coverage[static_cast<std::size_t>(c.id)] = engine.coverage(c.triangles);
    }
  }
  progress.update(3);
  progress.finish();
  d.setup_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

SupportProblem::~SupportProblem() { delete impl_; }

const std::vector<Candidate>& SupportProblem::candidates() const { return impl_->candidates; }
double SupportProblem::stability_m(int model, const std::vector<int>& supports) const {
  return impl_->stability(model, supports);
}
double SupportProblem::margin_m(int model, const std::vector<int>& supports) const {
  return impl_->margin(model, supports);
}
double SupportProblem::max_unsupported_length_m(double tilt_rad) const { return impl_->l_m(tilt_rad); }
std::size_t SupportProblem::sample_count(int model) const {
  return impl_->samples.at(static_cast<std::size_t>(model)).size();
}

std::vector<Vector3d> SupportProblem::sample_points(int model) const {
  std::vector<Vector3d> out;
  for (const Sample& s : impl_->samples.at(static_cast<std::size_t>(model))) out.push_back(s.position);
  return out;
}

std::vector<double> SupportProblem::sample_baseline(int model) const {
  return impl_->baseline.at(static_cast<std::size_t>(model));
}

std::vector<double> SupportProblem::sample_reach_m(int model) const {
  std::vector<double> out;
  for (const Sample& s : impl_->samples.at(static_cast<std::size_t>(model))) out.push_back(s.l_m);
  return out;
}

const std::vector<ViewCamera>& SupportProblem::views() const { return impl_->views; }

double SupportProblem::visibility(int model, const std::vector<int>& supports) const {
  const Impl& d = *impl_;
  if (d.views.empty()) return 0.0;
  VisibilityEngine engine(*d.engine);
  for (int id : supports) {
    const Candidate& c = d.candidates.at(static_cast<std::size_t>(id));
    if (c.kind != Candidate::Kind::Ground) engine.add_support(c.triangles, model);
  }
  return engine.visibility(model);
}

double SupportProblem::deformation(int model, const std::vector<int>& supports) const {
  const auto& ss = impl_->samples.at(static_cast<std::size_t>(model));
  std::vector<double> best = impl_->baseline.at(static_cast<std::size_t>(model));
  for (int id : supports) {
    const Reach& r = impl_->reach.at(static_cast<std::size_t>(id));
    for (std::size_t k = 0; k < r.sample.size(); ++k) best[r.sample[k]] = std::min(best[r.sample[k]], r.d_d[k]);
  }
  double sum = 0.0;
  for (double b : best) sum += b;
  return ss.empty() ? 0.0 : sum / static_cast<double>(ss.size());  // Eq. 5
}

namespace {
// Set in solve_all's workers: their searches draw no progress line of their own.
thread_local bool quiet_search = false;
}  // namespace

SupportResult SupportProblem::solve() const { return solve(impl_->options); }

std::vector<SupportResult> SupportProblem::solve_all(const std::vector<SupportOptions>& settings, int threads) const {
  std::vector<SupportResult> results(settings.size());
  std::vector<std::exception_ptr> errors(settings.size());
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t workers =
      std::min<std::size_t>(settings.size(), threads > 0 ? static_cast<std::size_t>(threads) : cores);
  std::atomic<std::size_t> next{0}, done{0};
  Progress progress("support searches", settings.size());
  // Each search reads the problem only (its engine and coverages are its own copies).
  auto work = [&](bool report) {
    quiet_search = true;
    for (std::size_t i = next++; i < settings.size(); i = next++) {
      try {
        results[i] = solve(settings[i]);
      } catch (...) {
        errors[i] = std::current_exception();
      }
      ++done;
      if (report) progress.update(done.load());
    }
    quiet_search = false;
  };
  std::vector<std::thread> pool;
  for (std::size_t w = 1; w < workers; ++w) pool.emplace_back(work, false);
  work(true);
  for (std::thread& t : pool) t.join();
  progress.finish();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  return results;
}

SupportResult SupportProblem::solve(const SupportOptions& options) const {
  const auto start = std::chrono::steady_clock::now();
  options.validate();
  const Impl& d = *impl_;
  {
    // Only settings that leave the pool, samples and coverages alone may change.
    SupportOptions a = options, b = d.options;
    a.k_visibility = b.k_visibility;
    a.k_deformation = b.k_deformation;
    a.s_min_m = b.s_min_m;
    a.min_margin_m = b.min_margin_m;
    a.max_supports_per_model = b.max_supports_per_model;
    a.load_safety_factor = b.load_safety_factor;
    a.base = b.base;
    if (a.d_m_m != b.d_m_m || a.candidate_spacing_m != b.candidate_spacing_m || a.thicknesses_m != b.thicknesses_m ||
        a.views != b.views || a.resolution_px != b.resolution_px || a.geodesic_distance != b.geodesic_distance ||
        a.steep_deg != b.steep_deg || a.curvature_supports != b.curvature_supports ||
        a.sample_spacing_factor != b.sample_spacing_factor || a.tab_max_height_m != b.tab_max_height_m ||
        a.fold_supports != b.fold_supports || a.fold_support_min_deg != b.fold_support_min_deg ||
        a.tab_max_mass_kg != b.tab_max_mass_kg) {
      throw InputError("solve", "these settings change the candidate pool; build a new SupportProblem for them");
    }
  }
  const int model_count = static_cast<int>(d.scene.models.size());
  // One search over the models in `order`, each taking its supports from what the models before
  // it left in the pool (§6.1 discards candidates that intersect a support already placed).
  auto pass = [&](const std::vector<int>& order, const std::string& title) {
    SupportResult result;
    result.candidates = d.candidates;
    result.discarded_through_models = d.discarded;
    result.seconds_setup = d.setup_seconds;
    result.support_load_n.assign(d.candidates.size(), 0.0);
    result.support_critical_n.assign(d.candidates.size(), INFINITY);
    std::unique_ptr<VisibilityEngine> engine;
    if (!d.views.empty()) engine = std::make_unique<VisibilityEngine>(*d.engine);
    // This search's coverages, copied from the problem's on first use (most are never scored).
    std::vector<Coverage> coverage(d.candidates.size());
    std::vector<char> coverage_copied(d.candidates.size(), 0);
    std::vector<char> available(d.candidates.size(), 1);
    for (const Candidate& c : d.candidates) {
      if (c.kind == Candidate::Kind::Ground) available[static_cast<std::size_t>(c.id)] = 0;
    }
    const double kI = options.k_visibility, kD = options.k_deformation;
    const bool use_margin = options.uses_margin();
    std::optional<Progress> progress;
    if (!quiet_search) progress.emplace(title, static_cast<std::size_t>(model_count));
    result.models.resize(static_cast<std::size_t>(model_count));
    // Per model, its candidates discarded for intersecting the supports of other models.
    std::vector<int> lost(static_cast<std::size_t>(model_count), 0);
    std::size_t done = 0;
    for (int m : order) {
      ModelSupports out;
      out.candidates_lost_to_others = lost[static_cast<std::size_t>(m)];
      const auto& ss = d.samples[static_cast<std::size_t>(m)];
      std::vector<double> best = d.baseline[static_cast<std::size_t>(m)];
      std::vector<int> contacts;  // ground pieces and chosen supports
      for (const Candidate& c : d.candidates) {
        if (c.model == m && c.kind == Candidate::Kind::Ground) contacts.push_back(c.id);
      }
      auto absorb = [&](int id) {
        const Reach& r = d.reach[static_cast<std::size_t>(id)];
        for (std::size_t k = 0; k < r.sample.size(); ++k) best[r.sample[k]] = std::min(best[r.sample[k]], r.d_d[k]);
      };
      for (int id : contacts) absorb(id);
      auto deformation_now = [&]() {
        double sum = 0.0;
        for (double b : best) sum += b;
        return ss.empty() ? 0.0 : sum / static_cast<double>(ss.size());
      };
      auto deformation_with = [&](int id, double now) {
        const Reach& r = d.reach[static_cast<std::size_t>(id)];
        double gain = 0.0;
        for (std::size_t k = 0; k < r.sample.size(); ++k) gain += std::max(0.0, best[r.sample[k]] - r.d_d[k]);
        return ss.empty() ? now : now - gain / static_cast<double>(ss.size());
      };
      // Whether a candidate brings some sample that is still farther than l_m within it.
      auto reaches_unsupported = [&](int id) {
        const Reach& r = d.reach[static_cast<std::size_t>(id)];
        for (std::size_t k = 0; k < r.sample.size(); ++k) {
          if (best[r.sample[k]] > 0.0 && r.d_d[k] <= 0.0) return true;
        }
        return false;
      };
      auto overload = [&](const std::vector<int>& supports) {
        double worst = 0.0;
        for (const auto& [id, load] : d.loads(m, supports)) {
          worst = std::max(worst, load * options.load_safety_factor / d.critical_load(d.candidates[static_cast<std::size_t>(id)]));
        }
        return worst;  // > 1: overloaded
      };
      bool any_candidate = !contacts.empty();
      for (const Candidate& c : d.candidates) any_candidate = any_candidate || (c.model == m && available[static_cast<std::size_t>(c.id)]);
      int step = 0;
      for (;;) {
        const double S = d.stability(m, contacts, options.base);
        const double D = deformation_now();
        const double I = engine ? engine->visibility(m) : 0.0;
        // With a required margin, "stable" is S <= S_min and the margin met (SupportOptions).
        const double margin_now = use_margin ? d.margin(m, contacts) : 0.0;
        const bool s_met = S <= options.s_min_m;
        out.stable_s = s_met && (!use_margin || margin_now >= options.min_margin_m);
        out.all_supported = std::all_of(best.begin(), best.end(), [](double b) { return b <= 0.0; });
        const double worst = overload(contacts);
        out.none_overloaded = worst <= 1.0;
        out.stability_m = S;
        out.deformation = D;
        out.visibility = I;
        if (!any_candidate) {
          out.status = ModelSupports::Status::NoSupportPossible;
          out.reason = "no face rests on the ground and no candidate support reaches the ground";
          break;
        }
        if (out.stable_s && out.all_supported && out.none_overloaded) {
          out.status = ModelSupports::Status::Stable;
          break;
        }
        if (static_cast<int>(out.chosen.size()) >= options.max_supports_per_model) {
          out.status = ModelSupports::Status::LimitReached;
          break;
        }
        // Eq. 11's next term: the candidate that lowers Z = kI I + kD D the most. While S > S_min
        // only candidates that bring S down are considered (the paper counts instability as part
        // of D without a formula; this keeps Eqs. 5-9 as written and still drives S to S_min); once
        // S <= S_min only those that keep it so (a met condition is never given up); while a
        // support is overloaded only candidates that relieve it; while parts of the sheet are
        // unsupported only candidates that bring some of them within l_m (Eq. 6 also rewards
        // bringing supported points closer still, which alone need not ever terminate).
        const double z_now = kI * I + kD * D;
        // Eq. 11's ΔZ for adding candidate `id` to the supports so far.
        auto delta_z = [&](int id, double z, double deformation) {
          double i_new = 0.0;
          if (engine) {
            const auto k = static_cast<std::size_t>(id);
            if (!coverage_copied[k]) {
              coverage[k] = d.coverage[k];
              coverage_copied[k] = 1;
            }
            Coverage& cov = coverage[k];
            engine->refresh(cov);  // up to date with every support added so far (no ray cast)
            i_new = engine->visibility_with(m, cov);
          }
          return z - (kI * i_new + kD * deformation_with(id, deformation));
        };
        // Best by ΔZ among candidates that keep S <= S_min (strict), and among all that make
        // progress (relaxed): when no candidate can help without unsettling S, one that does is
        // taken, and S is brought back by the following steps.
        int chosen = -1, relaxed = -1;
        double chosen_dz = -INFINITY, relaxed_dz = -INFINITY;
        std::vector<int> with;
        const Impl::BaseTerms base_now = d.base_terms(contacts);
        for (const Candidate& c : d.candidates) {
          if (c.model != m || !available[static_cast<std::size_t>(c.id)]) continue;
          const double s_with = d.stability_with(m, base_now, c.id, options.base);
          // Short of S_min: only candidates that lower S; S met but not the margin: only those
          // that widen the margin.
          if (!out.stable_s && !s_met && !(s_with < S - 1e-12)) continue;
          with.assign(contacts.begin(), contacts.end());
          with.push_back(c.id);
          const double margin_with = use_margin ? d.margin(m, with) : 0.0;
          if (!out.stable_s && s_met && !(margin_with > margin_now + 1e-12)) continue;
          if (out.stable_s && !out.none_overloaded && !(overload(with) < worst)) continue;
          if (out.stable_s && out.none_overloaded && !out.all_supported && !reaches_unsupported(c.id)) continue;
          const bool keeps_s =
              !out.stable_s || (s_with <= options.s_min_m && (!use_margin || margin_with >= options.min_margin_m));
          const double dz = delta_z(c.id, z_now, D);
          if (keeps_s && dz > chosen_dz) {
            chosen_dz = dz;
            chosen = c.id;
          }
          if (dz > relaxed_dz) {
            relaxed_dz = dz;
            relaxed = c.id;
          }
        }
        if (chosen < 0) {
          chosen = relaxed;
          chosen_dz = relaxed_dz;
        }
        if (chosen < 0 && !s_met && options.pair_when_stuck) {
          // No single candidate brings S down, but two may: struts on the two sides of a column
          // that stands on one glue flap each pull the base sideways, together back under the
          // centre of mass. Not in the paper (its step adds one support); without it such a model
          // ends pool_exhausted with a pair in the pool that makes it stable. Of the pairs that do
          // not intersect, the one that brings S down most is taken: its member that alone leaves S
          // the lower now (the lower id on a tie), and the other passes the "lowers S" test next.
          const auto [pair_a, pair_b] = d.best_lowering_pair(m, base_now, S, available, options.base);
          if (pair_a >= 0) {
            const double s_a = d.stability_with(m, base_now, pair_a, options.base);
            const double s_b = d.stability_with(m, base_now, pair_b, options.base);
            chosen = s_b < s_a ? pair_b : pair_a;
            chosen_dz = delta_z(chosen, z_now, D);
            ++out.pair_steps;
          }
        }
        if (chosen < 0) {
          out.status = ModelSupports::Status::PoolExhausted;
          break;
        }
        const auto step_start = std::chrono::steady_clock::now();
        const Candidate& c = d.candidates[static_cast<std::size_t>(chosen)];
        contacts.push_back(chosen);
        out.chosen.push_back(chosen);
        absorb(chosen);
        available[static_cast<std::size_t>(chosen)] = 0;
        // §6.1: "we discard supports remaining in X that intersect the previously added support".
        for (const Candidate& other : d.candidates) {
          if (!available[static_cast<std::size_t>(other.id)]) continue;
          if (d.clash(chosen, other.id)) {
            available[static_cast<std::size_t>(other.id)] = 0;
            if (other.model != m && other.model >= 0) ++lost[static_cast<std::size_t>(other.model)];
          }
        }
        if (engine) {
          // The new support now hides and is hidden by the other candidates. Their coverages catch
          // up with it (and with every support added since they were last scored) from the cached
          // depths, without casting a ray, when they are next scored (DESIGN.md §5).
          engine->add_support(c.triangles, m);
        }
        SupportStep log;
        log.model = m;
        log.step = ++step;
        log.candidate = chosen;
        log.delta_z = chosen_dz;
        log.visibility = engine ? engine->visibility(m) : 0.0;
        log.deformation = deformation_now();
        log.stability_m = d.stability(m, contacts, options.base);
        log.margin_m = d.margin(m, contacts);
        log.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - step_start).count();
        result.steps.push_back(log);
      }
      // The reasons, in words, for anything short of stable.
      std::vector<std::string> failed;
      if (!out.stable_s && out.stability_m > options.s_min_m) {
        failed.push_back("S = " + std::to_string(out.stability_m) + " m exceeds S_min");
      } else if (!out.stable_s) {
        failed.push_back("the centre of mass is " + std::to_string(d.margin(m, contacts)) +
                         " m inside the support polygon, less than the required margin " + std::to_string(options.min_margin_m) +
                         " m");
      }
      if (!out.all_supported) {
        std::size_t loose = 0;
        for (double b : best) loose += b > 0.0;
        failed.push_back(std::to_string(loose) + " of " + std::to_string(best.size()) +
                         " sample points are farther than l_m from every support and fold (unsupported_points)");
      }
      if (!out.none_overloaded) failed.push_back("a support carries more than its buckling load allows");
      if (out.status != ModelSupports::Status::Stable && out.reason.empty()) {
        std::string joined;
        for (const auto& f : failed) joined += (joined.empty() ? "" : "; ") + f;
        out.reason = (out.status == ModelSupports::Status::PoolExhausted ? "no candidate left that helps: "
                                                                         : "support limit reached: ") + joined;
      }
      out.margin_m = d.margin(m, contacts);
      std::size_t loose = 0;
      for (std::size_t k = 0; k < best.size(); ++k) {
        if (best[k] <= 0.0) continue;
        ++loose;
        out.unsupported_points.push_back(ss[k].position);
      }
      out.unsupported_fraction = ss.empty() ? 0.0 : static_cast<double>(loose) / static_cast<double>(ss.size());
      for (const auto& [id, load] : d.loads(m, contacts)) {
        result.support_load_n[static_cast<std::size_t>(id)] = load;
        result.support_critical_n[static_cast<std::size_t>(id)] = d.critical_load(d.candidates[static_cast<std::size_t>(id)]);
      }
      result.models[static_cast<std::size_t>(m)] = std::move(out);
      if (progress) progress->update(++done);
    }
    if (progress) progress->finish();
    return result;
  };
  std::vector<int> order(static_cast<std::size_t>(model_count));
  for (int m = 0; m < model_count; ++m) order[static_cast<std::size_t>(m)] = m;
  SupportResult result = pass(order, "support placement");
  result.model_order = order;
  // Searched first, a model has the candidates the others' supports took from it back; one that
  // lost none would have the same candidates again (only the others' supports, hiding or hidden,
  // would be missing from its visibility), so there is a second pass only if one did.
  const bool retry_helps = std::any_of(result.models.begin(), result.models.end(), [](const ModelSupports& ms) {
    return ms.status != ModelSupports::Status::Stable && ms.candidates_lost_to_others > 0;
  });
  if (options.retry_failed_first && retry_helps) {
    // Ours, not the paper's (which leaves the order open): the models that ended short of stable
    // search again first, with the whole pool to pick from; the pass with more stable models is
    // kept, the first on a tie. The stage set at 0.4: its column, on one glue flap, finds the
    // struts of its back panels discarded by the backdrop's supports when it comes sixth, and is
    // stable with four supports when it comes first (the other models stay stable).
    std::vector<int> again = order;
    std::stable_partition(again.begin(), again.end(), [&](int m) {
      return result.models[static_cast<std::size_t>(m)].status != ModelSupports::Status::Stable;
    });
    SupportResult second = pass(again, "support placement, unstable models first");
    auto stable_count = [](const SupportResult& r) {
      return std::count_if(r.models.begin(), r.models.end(),
                           [](const ModelSupports& ms) { return ms.status == ModelSupports::Status::Stable; });
    };
    if (stable_count(second) > stable_count(result)) {
      second.model_order = again;
      result = std::move(second);
    }
    result.passes = 2;
  }
  result.seconds_total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() + d.setup_seconds;
  return result;
}

double deformation_term(double distance_m, double l_m) {
  // Eq. 6: l / l_m(v) - 1 if l <= 2 l_m(v), 1 otherwise.
  return distance_m <= 2.0 * l_m ? distance_m / l_m - 1.0 : 1.0;
}

}  // namespace papercraft::fab
