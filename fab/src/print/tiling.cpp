// Full-size scenes: faces larger than the printable area divided into tiles by creases
// (tiling.hpp; PaperCraft3D §6.3, §4.1 creasing).
#include "papercraft/fab/print/tiling.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <Eigen/Geometry>
#include <set>

#include "geometry/flat_geometry.hpp"
#include "papercraft/common/errors.hpp"
#include "papercraft/common/format.hpp"
#include "papercraft/model/operations.hpp"

namespace papercraft::fab {

using Eigen::Vector2d;

void TilingOptions::validate() const {
  if (!(slack_mm >= 0.0 && slack_mm <= 10.0)) {
    throw InputError("tiling slack_mm " + format_double(slack_mm), "must lie in [0, 10] mm");
  }
  if (!(overlap_mm >= 0.0 && std::isfinite(overlap_mm))) {
    throw InputError("tiling overlap_mm " + format_double(overlap_mm), "must be finite and not negative");
  }
}

std::size_t Tiling::tile_count() const {
  std::size_t n = 0;
  for (const TiledFace& f : faces) n += f.tiles.size();
  return n;
}

std::size_t Tiling::seam_edge_count() const {
  std::size_t n = 0;
  for (const TiledFace& f : faces) n += f.seam_edges.size();
  return n;
}

bool Tiling::is_seam(int component, model::EdgeId edge) const {
  for (const TiledFace& f : faces) {
    if (f.component == component && std::find(f.seam_edges.begin(), f.seam_edges.end(), edge) != f.seam_edges.end()) {
      return true;
    }
  }
  return false;
}

namespace {

// A face's material polygon in printed millimetres.
std::vector<Vector2d> face_mm(const model::Component& c, model::FaceId f, double scale) {
  std::vector<Vector2d> p;
  for (model::VertexId v : c.face(f).vertices) p.push_back(1000.0 * scale * c.material(v));
  return p;
}

// The grid of one face: lines (material metres, two points each) along the sides of its
// minimum-area bounding rectangle, cutting it into equal cells of at most tile_w x tile_h.
struct Grid {
  int columns = 1, rows = 1;
  double width_mm = 0.0, height_mm = 0.0;
  std::vector<std::pair<Vector2d, Vector2d>> lines;
};

Grid plan_grid(const std::vector<Vector2d>& polygon_mm, double scale, double tile_w, double tile_h) {
  const std::vector<Vector2d> hull = detail::convex_hull(polygon_mm);
  const detail::Orientation o = detail::min_area_orientation(hull);
  const double c = std::cos(o.angle_rad), s = std::sin(o.angle_rad);
  Eigen::AlignedBox2d box;
  for (const Vector2d& p : hull) box.extend(detail::rotate(p, c, s));
  const double w = box.sizes().x(), h = box.sizes().y();
  // Both ways of laying the area on the rectangle; fewer tiles, then fewer lines.
  auto cells = [](double extent, double tile) { return std::max(1, static_cast<int>(std::ceil(extent / tile - 1e-12))); };
  const int a_cols = cells(w, tile_w), a_rows = cells(h, tile_h);
  const int b_cols = cells(w, tile_h), b_rows = cells(h, tile_w);
  const bool first = a_cols * a_rows < b_cols * b_rows ||
                     (a_cols * a_rows == b_cols * b_rows && a_cols + a_rows <= b_cols + b_rows);
  Grid g;
  g.columns = first ? a_cols : b_cols;
  g.rows = first ? a_rows : b_rows;
  g.width_mm = std::max(w, h);
  g.height_mm = std::min(w, h);
  // Back from the turned frame (rotate by -angle) to material metres; the lines reach past the
  // rectangle so that the kernel's line crosses the whole face.
  const double to_m = 1.0 / (1000.0 * scale);
  auto back = [&](double x, double y) -> Vector2d { return detail::rotate({x, y}, c, -s) * to_m; };
  const double pad = 0.1 * std::max(w, h);
  for (int i = 1; i < g.columns; ++i) {
    const double x = box.min().x() + w * i / g.columns;
    g.lines.emplace_back(back(x, box.min().y() - pad), back(x, box.max().y() + pad));
  }
  for (int j = 1; j < g.rows; ++j) {
    const double y = box.min().y() + h * j / g.rows;
    g.lines.emplace_back(back(box.min().x() - pad, y), back(box.max().x() + pad, y));
  }
  return g;
}

// Does the line through a and b (material) cross face f's interior?
bool line_crosses(const model::Component& c, model::FaceId f, const Vector2d& a, const Vector2d& b) {
  const Vector2d d = (b - a).normalized();
  const double tolerance = 10.0 * c.feature_tolerance();
  double lo = 0.0, hi = 0.0;
  for (model::VertexId v : c.face(f).vertices) {
    const Vector2d q = c.material(v) - a;
    const double side = d.x() * q.y() - d.y() * q.x();
    lo = std::min(lo, side);
    hi = std::max(hi, side);
  }
  return lo < -tolerance && hi > tolerance;
}

// Creases every tile the line crosses (Scope::Face: only the tiles, not the flat region around).
void crease_tiles(model::Component& c, std::vector<model::FaceId>& tiles, const Vector2d& a, const Vector2d& b) {
  std::vector<model::FaceId> next;
  for (model::FaceId t : tiles) {
    if (!line_crosses(c, t, a, b)) {
      next.push_back(t);
      continue;
    }
    const std::vector<model::FaceId> before = c.live_faces();
    model::Crease op;
    op.face = model::FaceSelector::by_id(t);
    op.p0 = model::PointSpec::material(a.x(), a.y());
    op.p1 = model::PointSpec::material(b.x(), b.y());
    op.scope = model::Crease::Scope::Face;
    model::crease(c, op);
    for (model::FaceId f : c.live_faces()) {
      if (!std::binary_search(before.begin(), before.end(), f)) next.push_back(f);
    }
  }
  std::sort(next.begin(), next.end());
  tiles = std::move(next);
}

std::vector<model::EdgeId> seams_between(const model::Component& c, const std::vector<model::FaceId>& tiles) {
  std::set<model::EdgeId> seams;
  for (model::FaceId t : tiles) {
    for (model::EdgeId e : c.face(t).edges) {
      const model::Edge& edge = c.edge(e);
      if (!edge.is_interior()) continue;
      const model::FaceId other = edge.faces[0] == t ? edge.faces[1] : edge.faces[0];
      if (std::binary_search(tiles.begin(), tiles.end(), other)) seams.insert(e);
    }
  }
  return {seams.begin(), seams.end()};
}

// A pin anchored by id on a face that is now tiled is anchored on one of its tiles: the one holding
// its point (anchored by point, material coordinates), or else the one whose centre is nearest the
// other anchor's point (its partner's face sits there). The pin's guides are then clipped to that
// tile (docs/unfolding.md, "Full-size scenes").
void anchor_pins_on_tiles(const model::Scene& original, Tiling& out) {
  for (model::Pin& pin : out.scene.pins) {
    model::FaceAnchor* anchors[2] = {&pin.a, &pin.b};
    for (int s = 0; s < 2; ++s) {
      model::FaceAnchor& anchor = *anchors[s];
      if (anchor.face.kind != model::FaceSelector::Kind::Id) continue;
      for (const TiledFace& t : out.faces) {
        if (t.name != anchor.component || t.face != anchor.face.id) continue;
        if (anchor.point_m) {
          anchor.face = model::FaceSelector::containing_material(anchor.point_m->x(), anchor.point_m->y());
          break;
        }
        const model::Component& c = out.scene.components()[static_cast<std::size_t>(t.component)].component;
        const Eigen::Vector3d target = original.anchor_point(*anchors[1 - s]);
        model::FaceId best = t.tiles.front();
        double nearest = std::numeric_limits<double>::infinity();
        for (model::FaceId tile : t.tiles) {
          const double d = (c.face_centroid(tile) - target).squaredNorm();
          if (d < nearest) {
            nearest = d;
            best = tile;
          }
        }
        anchor.face = model::FaceSelector::by_id(best);
        break;
      }
    }
  }
}

}  // namespace

Tiling tile_large_faces(const model::Scene& scene, double scale, const PrintableArea& area, const TilingOptions& options,
                        const std::vector<std::string>& only) {
  options.validate();
  Tiling out;
  out.scene = scene;
  if (!options.enabled) return out;
  // The unfolding's own test (unfold.cpp fits_printable) with the placement inset and rounding.
  const double fit_w = area.width_mm - 2 * detail::kPlacementInsetMm - 1e-9;
  const double fit_h = area.height_mm - 2 * detail::kPlacementInsetMm - 1e-9;
  const double tile_w = fit_w - 2 * options.slack_mm, tile_h = fit_h - 2 * options.slack_mm;
  auto& comps = out.scene.components();
  for (std::size_t i = 0; i < comps.size(); ++i) {
    model::SceneComponent& sc = comps[i];
    if (!only.empty() && std::find(only.begin(), only.end(), sc.name) == only.end()) continue;
    if (sc.component.empty() || !sc.component.has_sheet()) continue;
    for (model::FaceId f : sc.component.live_faces()) {
      const std::vector<Vector2d> poly = face_mm(sc.component, f, scale);
      if (detail::fits(detail::convex_hull(poly), fit_w, fit_h)) continue;
      const double least = kMinTileOverlaps * options.overlap_mm;
      if (!(std::min(tile_w, tile_h) >= least)) {
        throw InputError("printable area " + area.description,
                         "too small for a tile of face " + model::to_string(f) + " of '" + sc.name +
                             "' with its overlaps: a tile needs at least " + format_fixed(least + 2 * options.slack_mm, 1) +
                             " mm a side (" + format_significant(kMinTileOverlaps, 3) + " overlaps of " +
                             format_significant(options.overlap_mm, 3) + " mm); use larger paper or smaller margins");
      }
      const Grid g = plan_grid(poly, scale, tile_w, tile_h);
      TiledFace tf;
      tf.component = static_cast<int>(i);
      tf.name = sc.name;
      tf.face = f;
      tf.width_mm = g.width_mm;
      tf.height_mm = g.height_mm;
      tf.columns = g.columns;
      tf.rows = g.rows;
      tf.tiles = {f};
      try {
        for (const auto& [a, b] : g.lines) crease_tiles(sc.component, tf.tiles, a, b);
      } catch (const InputError& e) {
        throw e.within("tiling face " + model::to_string(f) + " of '" + sc.name + "'");
      }
      tf.seam_edges = seams_between(sc.component, tf.tiles);
      out.faces.push_back(std::move(tf));
    }
  }
  anchor_pins_on_tiles(scene, out);
  return out;
}

std::size_t count_tile_seams(const Tiling& tiling, const Unfolding& unfolding) {
  std::size_t n = 0;
  for (const Piece& p : unfolding.pieces) {
    for (const CutEdge& e : p.cut_edges) {
      // Each pair once: from the side with the smaller (piece, index).
      const auto self = static_cast<int>(&e - p.cut_edges.data());
      if (std::pair(e.partner_piece, e.partner_cut) < std::pair(p.id, self)) continue;
      if (tiling.is_seam(p.component, e.source)) ++n;
    }
  }
  return n;
}

}  // namespace papercraft::fab
