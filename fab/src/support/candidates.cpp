#include "candidates.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <Eigen/Geometry>
#include <array>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "papercraft/common/errors.hpp"

namespace papercraft::fab::detail {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Triangle3 = Kernel::Triangle_3;
using Point3 = Kernel::Point_3;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, std::vector<Triangle3>::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

Point3 point(const Vector3d& p) { return {p.x(), p.y(), p.z()}; }
Triangle3 cgal(const Triangle& t) { return {point(t.a), point(t.b), point(t.c)}; }

// A triangle whose corners are collinear (a face's fan over a vertex that lies on one of its
// edges makes them) covers no more than its neighbours do, and CGAL's triangle tests require
// non-degenerate triangles: the clash tests leave such triangles out.
bool is_degenerate(const Triangle& t) { return cgal(t).is_degenerate(); }

double cross2(const Vector2d& a, const Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Sutherland-Hodgman: the part of a convex polygon with n·p <= c.
std::vector<Vector2d> clip(const std::vector<Vector2d>& poly, const Vector2d& n, double c) {
  std::vector<Vector2d> out;
  const std::size_t k = poly.size();
  for (std::size_t i = 0; i < k; ++i) {
    const Vector2d& p = poly[i];
    const Vector2d& q = poly[(i + 1) % k];
    const double dp = n.dot(p) - c, dq = n.dot(q) - c;
    if (dp <= 0.0) out.push_back(p);
    if ((dp < 0.0 && dq > 0.0) || (dp > 0.0 && dq < 0.0)) out.push_back(p + (q - p) * (dp / (dp - dq)));
  }
  return out;
}

double area2(const std::vector<Vector2d>& p) {
  double a = 0.0;
  for (std::size_t i = 1; i + 1 < p.size(); ++i) a += cross2(p[i] - p[0], p[i + 1] - p[0]);
  return 0.5 * a;
}

// An affine isometry from a face's 2D frame to the world: the sheet if the face has one, else a
// frame of its own plane.
struct FaceMap {
  std::vector<Vector2d> flat;
  Vector3d origin;
  Vector2d flat_origin;
  Eigen::Matrix<double, 3, 2> axes;
  Vector3d to_world(const Vector2d& m) const { return origin + axes * (m - flat_origin); }
};

FaceMap face_map(const FabFace& f) {
  FaceMap map;
  const Vector3d p0 = f.polygon[0];
  // The longest edge from vertex 0 anchors the frame, for conditioning.
  std::size_t best = 1;
  for (std::size_t i = 2; i < f.polygon.size(); ++i) {
    if ((f.polygon[i] - p0).norm() > (f.polygon[best] - p0).norm()) best = i;
  }
  const Vector3d e3 = (f.polygon[best] - p0).normalized();
  const Vector3d n3 = f.normal.cross(e3);
  if (!f.material.empty()) {
    map.flat = f.material;
    const Vector2d e2 = (f.material[best] - f.material[0]).normalized();
    const Vector2d n2(-e2.y(), e2.x());
    // World images of the flat axes: u = e2.x e + n2.x n..., as in FaceFrame.
    map.axes.col(0) = e2.x() * e3 + n2.x() * n3;
    map.axes.col(1) = e2.y() * e3 + n2.y() * n3;
    map.flat_origin = f.material[0];
  } else {
    for (const Vector3d& p : f.polygon) map.flat.emplace_back((p - p0).dot(e3), (p - p0).dot(n3));
    map.axes.col(0) = e3;
    map.axes.col(1) = n3;
    map.flat_origin = Vector2d::Zero();
  }
  map.origin = p0;
  return map;
}

Vector3d any_perpendicular(const Vector3d& axis) {
  Vector3d u = axis.cross(Vector3d::UnitZ());
  if (u.norm() < 1e-6) u = axis.cross(Vector3d::UnitX());
  return u.normalized();
}

// The prism's ends trimmed where its caps would cross the planes they stand on.
std::vector<Triangle> trimmed_body(const Candidate& c) {
  if (c.kind == Candidate::Kind::Ground || c.kind == Candidate::Kind::Tab) return {};
  const Vector3d axis = (c.bottom - c.top).normalized();
  const double r = c.side_m / std::sqrt(3.0);
  // Cut back until the end's nearest corner is 0.5 mm off the plane it meets: clear of the face
  // it is glued to and of sheets lying on the ground (a pin gap or two, 0.1-0.2 mm), but close
  // enough that a model face the foot would run into is still caught.
  auto trim = [&](const Vector3d& plane_normal) {
    const double along = std::abs(axis.dot(plane_normal));
    const double across = axis.cross(plane_normal).norm();
    return along > 1e-3 ? (0.0005 + r * across) / along : r * 1e3;
  };
  const double top_trim = trim(c.attach_normal);
  const double bottom_trim = c.kind == Candidate::Kind::Curvature ? top_trim : trim(Vector3d::UnitZ());
  if (top_trim + bottom_trim >= c.length_m) return {};
  return prism_triangles(c.top + top_trim * axis, c.bottom - bottom_trim * axis, c.side_m);
}

// The prism as it is seen: from just under the glued face (its end cut back where the tilted
// axis would poke through the face, plus half a millimetre so the face wins every depth tie) to
// its foot (for a curvature support, to just short of the end strip as well).
std::vector<Triangle> visible_body(const Candidate& c) {
  const Vector3d axis = (c.bottom - c.top).normalized();
  const double r = c.side_m / std::sqrt(3.0);
  auto cut = [&](const Vector3d& plane_normal) {
    const double along = std::abs(axis.dot(plane_normal));
    const double across = axis.cross(plane_normal).norm();
    return 0.0005 + (along > 1e-3 ? r * across / along : r);
  };
  const double top = cut(c.attach_normal);
  const double bottom = c.kind == Candidate::Kind::Curvature ? top : 0.0;
  if (top + bottom >= 0.5 * c.length_m) return prism_triangles(c.top, c.bottom, c.side_m);
  return prism_triangles(c.top + top * axis, c.bottom - bottom * axis, c.side_m);
}

void fill_footprint(Candidate& c) {
  c.footprint.clear();
  const std::vector<Triangle> tris = c.triangles;
  // The bottom cap is the last triangle of a prism: its corners on the ground.
  if (!tris.empty()) {
    const Triangle& bottom = tris.back();
    for (const Vector3d& p : {bottom.a, bottom.b, bottom.c}) c.footprint.emplace_back(p.x(), p.y());
  }
  c.footprint_area_m2 = std::sqrt(3.0) / 4.0 * c.side_m * c.side_m;
  c.footprint_centroid = Vector2d(c.bottom.x(), c.bottom.y());
}

}  // namespace

double shortest_tube_edge_m(const Candidate& c) {
  // The frame of Prism (support_components.cpp): axis d, panel 0 along u (horizontal in the
  // face's plane where possible) facing away from the face, n = u x d.
  const Vector3d d = (c.bottom - c.top).normalized();
  const Vector3d& top_plane = c.attach_normal;
  Vector3d u = top_plane.cross(Vector3d::UnitZ());
  if (u.norm() < 1e-6) u = d.cross(Vector3d::UnitX()).norm() > 1e-6 ? Vector3d(d.cross(Vector3d::UnitX())) : Vector3d::UnitY();
  u = (u - u.dot(d) * d).normalized();
  if (u.cross(d).dot(top_plane) > 1e-9) u = -u;
  const Vector3d n = u.cross(d);
  const double side = c.side_m, h = side * std::sqrt(3.0) / 6.0;
  const std::array<Vector3d, 3> offset{Vector3d(-0.5 * side * u - h * n), Vector3d(0.5 * side * u - h * n),
                                       Vector3d(2.0 * h * n)};
  double shortest = INFINITY;
  for (const Vector3d& o : offset) {
    // Each edge runs along d from the face's plane to the ground's (z = c.bottom.z()).
    const double t_top = -o.dot(top_plane) / d.dot(top_plane);
    const double t_bottom = (c.bottom - c.top - o).z() / d.z();
    shortest = std::min(shortest, t_bottom - t_top);
  }
  return shortest;
}

std::vector<Triangle> prism_triangles(const Vector3d& a, const Vector3d& b, double side) {
  const Vector3d axis = (b - a).normalized();
  const Vector3d u = any_perpendicular(axis), w = axis.cross(u);
  const double r = side / std::sqrt(3.0);  // circumradius of the equilateral section
  std::array<Vector3d, 3> top, bottom;
  for (int k = 0; k < 3; ++k) {
    const double angle = std::numbers::pi / 2 + 2.0 * std::numbers::pi * k / 3.0;
    const Vector3d offset = r * (std::cos(angle) * u + std::sin(angle) * w);
    top[static_cast<std::size_t>(k)] = a + offset;
    bottom[static_cast<std::size_t>(k)] = b + offset;
  }
  std::vector<Triangle> tris;
  for (std::size_t k = 0; k < 3; ++k) {
    const std::size_t l = (k + 1) % 3;
    tris.push_back({top[k], bottom[k], bottom[l]});
    tris.push_back({top[k], bottom[l], top[l]});
  }
  tris.push_back({top[0], top[2], top[1]});
  tris.push_back({bottom[0], bottom[1], bottom[2]});  // kept last: the footprint
  return tris;
}

std::vector<FacePiece> segment_faces(const FabScene& scene, double spacing) {
  std::vector<FacePiece> pieces;
  for (std::size_t fi = 0; fi < scene.faces.size(); ++fi) {
    const FabFace& f = scene.faces[fi];
    if (f.model < 0) continue;  // the ground's own faces need no supports
    const FaceMap map = face_map(f);
    Vector2d lo = map.flat[0], hi = map.flat[0];
    for (const Vector2d& p : map.flat) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    std::vector<Vector2d> poly = map.flat;
    if (area2(poly) < 0) std::reverse(poly.begin(), poly.end());
    const int nx = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) / spacing)));
    const int ny = std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) / spacing)));
    const double sx = (hi.x() - lo.x()) / nx, sy = (hi.y() - lo.y()) / ny;
    for (int i = 0; i < nx; ++i) {
      for (int j = 0; j < ny; ++j) {
        std::vector<Vector2d> cell = clip(poly, Vector2d(-1, 0), -(lo.x() + i * sx));
        cell = clip(cell, Vector2d(1, 0), lo.x() + (i + 1) * sx);
        cell = clip(cell, Vector2d(0, -1), -(lo.y() + j * sy));
        cell = clip(cell, Vector2d(0, 1), lo.y() + (j + 1) * sy);
        if (cell.size() < 3) continue;
        const double a = area2(cell);
        if (!(a > 1e-9 * spacing * spacing)) continue;
        Vector2d centroid = Vector2d::Zero();
        for (std::size_t k = 1; k + 1 < cell.size(); ++k) {
          const double t = 0.5 * cross2(cell[k] - cell[0], cell[k + 1] - cell[0]);
          centroid += t * (cell[0] + cell[k] + cell[k + 1]) / 3.0;
        }
        centroid /= a;
        FacePiece piece;
        piece.face = static_cast<int>(fi);
        for (const Vector2d& p : cell) piece.polygon.push_back(map.to_world(p));
        piece.centroid = map.to_world(centroid);
        piece.area_m2 = a;
        pieces.push_back(std::move(piece));
      }
    }
  }
  return pieces;
}

namespace {

// Appends a candidate with the next id.
void push_candidate(std::vector<Candidate>& out, Candidate c) {
  c.id = static_cast<int>(out.size());
  out.push_back(std::move(c));
}

void add_ground_pieces(const FabScene& scene, const std::vector<FacePiece>& pieces, std::vector<Candidate>& out) {
  // Ground pieces first: the pre-selected supports (§5.1, §6.1 "All faces of the model already
  // lying on the ground are treated as pre-selected supports").
  for (const FacePiece& p : pieces) {
    const FabFace& f = scene.faces[static_cast<std::size_t>(p.face)];
    if (!f.on_ground) continue;
    Candidate c;
    c.kind = Candidate::Kind::Ground;
    c.model = f.model;
    c.face = p.face;
    c.top = c.bottom = p.centroid;
    c.attach_normal = Vector3d::UnitZ();
    c.footprint_area_m2 = p.area_m2;
    c.footprint_centroid = Vector2d(p.centroid.x(), p.centroid.y());
    for (const Vector3d& q : p.polygon) c.footprint.emplace_back(q.x(), q.y());
    push_candidate(out, std::move(c));
  }
}

// A prism support's shortest edge must leave a panel that is a quadrilateral, not a sliver: at
// least 1 mm between the face and the ground (the tabs lie a paper thickness, 0.1 mm, off each).
constexpr double kShortestTubeEdgeM = 0.001;

void add_prisms(const FabScene& scene, const std::vector<FacePiece>& pieces, const SupportOptions& options,
                std::vector<Candidate>& out) {
  const double ground = scene.ground_height_m;
  const double steep = options.steep_deg * std::numbers::pi / 180.0;
  // Prisms at every piece's centroid, at every thickness.
  for (const FacePiece& p : pieces) {
    const FabFace& f = scene.faces[static_cast<std::size_t>(p.face)];
    if (f.on_ground) continue;
    const double height = p.centroid.z() - ground;
    if (height < options.min_support_length_m) continue;
    for (double side : options.thicknesses_m) {
      if (f.tilt_rad < steep) {
        // Straight down from the face's lower side.
        Candidate c;
        c.kind = Candidate::Kind::Vertical;
        c.model = f.model;
        c.face = p.face;
        c.attach_normal = f.normal.z() < 0.0 ? f.normal : Vector3d(-f.normal);
        c.side_m = side;
        c.top = p.centroid;
        c.bottom = Vector3d(p.centroid.x(), p.centroid.y(), ground);
        c.length_m = height;
        if (shortest_tube_edge_m(c) < kShortestTubeEdgeM) continue;
        c.triangles = visible_body(c);
        fill_footprint(c);
        push_candidate(out, std::move(c));
      } else {
        // §5.1: "a regular support extended at an angle equal to half the angle between the face
        // normal and the ground normal": along the bisector of the glued side's normal and down.
        for (double s : {1.0, -1.0}) {
          Candidate c;
          c.kind = Candidate::Kind::Angled;
          c.model = f.model;
          c.face = p.face;
          c.attach_normal = s * f.normal;
          const Vector3d dir = (c.attach_normal - Vector3d::UnitZ()).normalized();
          if (dir.z() > -0.2) continue;  // too flat to reach the ground near the model
          // Its glue tab (1 cm, support_components.cpp) runs down the steep face from the tube's
          // end: the face must have room for both above the ground.
          if (height < side + 0.01) continue;
          c.side_m = side;
          c.top = p.centroid;
          c.length_m = height / -dir.z();
          c.bottom = c.top + c.length_m * dir;
          if (shortest_tube_edge_m(c) < kShortestTubeEdgeM) continue;
          c.triangles = visible_body(c);
          fill_footprint(c);
          push_candidate(out, std::move(c));
        }
      }
    }
  }
}

void add_tabs(const FabScene& scene, const SupportOptions& options, std::vector<Candidate>& out) {
  const double ground = scene.ground_height_m;
  const double steep = options.steep_deg * std::numbers::pi / 180.0;
  // Tabs: §5.1 "If there is a boundary edge on the lower end of the face, we can instead extend it
  // downward until it reaches the ground, and end it with a folded tab. This is only used when the
  // mass to support is small, and the distance from the boundary edge to the ground is small."
  for (std::size_t fi = 0; fi < scene.faces.size(); ++fi) {
    const FabFace& f = scene.faces[fi];
    if (f.model < 0 || f.on_ground || f.tilt_rad < steep) continue;
    if (scene.models[static_cast<std::size_t>(f.model)].mass_kg > options.tab_max_mass_kg) continue;
    const model::Component& comp = scene.scene->components()[static_cast<std::size_t>(f.component)].component;
    const model::Face& face = comp.face(f.face);
    int lowest = -1;
    double lowest_height = INFINITY;
    for (std::size_t k = 0; k < face.edges.size(); ++k) {
      if (comp.edge(face.edges[k]).is_interior()) continue;
      const Vector3d a = f.polygon[k], b = f.polygon[(k + 1) % f.polygon.size()];
      if (std::abs((b - a).normalized().z()) > 0.3) continue;  // not a lower edge
      const double h = std::max(a.z(), b.z()) - ground;
      if (h < lowest_height) {
        lowest_height = h;
        lowest = static_cast<int>(k);
      }
    }
    if (lowest < 0 || lowest_height > options.tab_max_height_m || lowest_height < options.min_support_length_m) continue;
    const Vector3d a = f.polygon[static_cast<std::size_t>(lowest)];
    const Vector3d b = f.polygon[(static_cast<std::size_t>(lowest) + 1) % f.polygon.size()];
    const Vector3d e = (b - a).normalized();
    Vector3d down = -Vector3d::UnitZ() - (-f.normal.z()) * f.normal;
    down -= down.dot(e) * e;
    if (down.norm() < 1e-6) continue;
    down.normalize();
    const double reach_a = (a.z() - ground) / -down.z(), reach_b = (b.z() - ground) / -down.z();
    const Vector3d a0 = a + reach_a * down, b0 = b + reach_b * down;
    Vector3d out_dir(f.normal.x(), f.normal.y(), 0.0);
    if (out_dir.norm() < 1e-6) continue;
    out_dir = out_dir.normalized() * options.tab_depth_m;
    Candidate c;
    c.kind = Candidate::Kind::Tab;
    c.model = f.model;
    c.face = static_cast<int>(fi);
    c.edge_slot = lowest;
    c.attach_normal = f.normal;
    c.side_m = (b - a).norm();
    c.top = 0.5 * (a + b);
    c.bottom = 0.5 * (a0 + b0);
    c.length_m = (c.top - c.bottom).norm();
    c.triangles = {{a, a0, b0}, {a, b0, b}, {a0, a0 + out_dir, b0 + out_dir}, {a0, b0 + out_dir, b0}};
    for (const Vector3d& q : {a0, b0, Vector3d(b0 + out_dir), Vector3d(a0 + out_dir)}) c.footprint.emplace_back(q.x(), q.y());
    c.footprint_area_m2 = c.side_m * options.tab_depth_m;
    c.footprint_centroid = Vector2d(c.bottom.x(), c.bottom.y()) + 0.5 * out_dir.head<2>();
    push_candidate(out, std::move(c));
  }
}

void add_curvature_supports(const FabScene& scene, const SupportOptions& options, std::vector<Candidate>& out) {
  // Curvature supports: §5.1 "a single, optional curvature support that attaches to the middle
  // of the beginning and end strips of the bend".
  if (!options.curvature_supports) return;
  const double side = options.thicknesses_m[options.thicknesses_m.size() / 2];
  for (std::size_t ci = 0; ci < scene.scene->components().size(); ++ci) {
    const int m = scene.component_model[ci];
    if (m < 0) continue;
    const model::Component& comp = scene.scene->components()[ci].component;
    for (std::size_t r = 0; r < comp.applied_count(); ++r) {
      const auto& chain = comp.records()[r].chain;
      if (!chain || chain->offsets_m.size() < 2) continue;
      if (chain->kind != model::StripChain::Kind::Bend && chain->kind != model::StripChain::Kind::SymmetricBend) continue;
      const double last_lo = chain->offsets_m[chain->offsets_m.size() - (chain->kind == model::StripChain::Kind::Bend ? 1 : 2)];
      const double last_hi = chain->kind == model::StripChain::Kind::Bend ? chain->total_width_m : chain->offsets_m.back();
      auto strip_centre = [&](double lo, double hi, int* face_out) {
        Vector3d sum = Vector3d::Zero();
        double area = 0.0;
        for (std::size_t fi = 0; fi < scene.faces.size(); ++fi) {
          const FabFace& f = scene.faces[fi];
          if (f.component != static_cast<int>(ci)) continue;
          const double t = (comp.face_material_centroid(f.face) - chain->origin_m).dot(chain->direction_m);
          if (t <= lo || t >= hi) continue;
          sum += f.area_m2 * f.vertex_average;
          area += f.area_m2;
          *face_out = static_cast<int>(fi);
        }
        return area > 0.0 ? Vector3d(sum / area) : Vector3d::Constant(NAN);
      };
      int first_face = -1, last_face = -1;
      const Vector3d first = strip_centre(chain->offsets_m[0], chain->offsets_m[1], &first_face);
      const Vector3d last = strip_centre(last_lo, last_hi, &last_face);
      if (!first.allFinite() || !last.allFinite() || (first - last).norm() < 4 * side) continue;
      Candidate c;
      c.kind = Candidate::Kind::Curvature;
      c.model = m;
      c.face = first_face;
      c.top = first;
      c.bottom = last;
      // Oriented towards the support, as for the other kinds: the strut runs to the end strip,
      // which may lie behind the first strip's front.
      const Vector3d first_normal = scene.faces[static_cast<std::size_t>(first_face)].normal;
      c.attach_normal = (last - first).dot(first_normal) >= 0.0 ? first_normal : Vector3d(-first_normal);
      c.side_m = side;
      c.length_m = (last - first).norm();
      c.triangles = visible_body(c);
      c.curvature_component = static_cast<int>(ci);
      c.curvature_record = static_cast<std::uint32_t>(r);
      c.face_end = last_face;
      push_candidate(out, std::move(c));
    }
  }
}

// Drops the candidates that cross a face of the scene or are enclosed by their own model, and
// renumbers the rest; the number dropped goes to `dropped_out`.
std::vector<Candidate> discard_blocked(const FabScene& scene, std::vector<Candidate>& out, std::size_t* dropped_out) {
  // §6.1 "supports cannot pass through any model in the scene": test the trimmed bodies against
  // every face (the ground's faces too, so a support stops on a floor, not under it).
  std::vector<Triangle3> scene_triangles;
  std::vector<int> owner;  // the model of scene_triangles[k]
  scene_triangles.reserve(scene.triangles.size());
  for (std::size_t k = 0; k < scene.triangles.size(); ++k) {
    if (is_degenerate(scene.triangles[k])) continue;
    scene_triangles.push_back(cgal(scene.triangles[k]));
    owner.push_back(scene.triangle_owner[k]);
  }
  Tree tree(scene_triangles.begin(), scene_triangles.end());
  tree.accelerate_distance_queries();
  // A support enclosed by its own model (inside a closed box, from the face glued under a table)
  // cannot be glued in place: rays from its middle in 14 directions all meet the model.
  using Ray3 = Kernel::Ray_3;
  using Id = Tree::Primitive_id;
  auto enclosed = [&](const Candidate& c) {
    if (c.kind == Candidate::Kind::Ground || c.kind == Candidate::Kind::Tab) return false;
    const Vector3d middle = 0.5 * (c.top + c.bottom);
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          if (std::abs(dx) + std::abs(dy) + std::abs(dz) != 1 && std::abs(dx) + std::abs(dy) + std::abs(dz) != 3) continue;
          // Slightly skewed, so a ray does not run along an edge or a face.
          const Vector3d dir = Vector3d(dx + 0.0137, dy + 0.0071, dz + 0.0029);
          std::vector<Id> hits;
          tree.all_intersected_primitives(Ray3(point(middle), point(middle + dir)), std::back_inserter(hits));
          const bool meets_model = std::any_of(hits.begin(), hits.end(), [&](const Id& id) {
            return owner[static_cast<std::size_t>(id - scene_triangles.cbegin())] == c.model;
          });
          if (!meets_model) return false;
        }
      }
    }
    return true;
  };
  std::vector<Candidate> kept;
  std::size_t dropped = 0;
  for (Candidate& c : out) {
    bool blocked = false;
    for (const Triangle& t : trimmed_body(c)) {
      if (!is_degenerate(t) && tree.do_intersect(cgal(t))) {
        blocked = true;
        break;
      }
    }
    blocked = blocked || enclosed(c);
    if (blocked) {
      ++dropped;
      continue;
    }
    c.id = static_cast<int>(kept.size());
    kept.push_back(std::move(c));
  }
  *dropped_out = dropped;
  return kept;
}

}  // namespace

std::vector<Candidate> make_candidates(const FabScene& scene, const std::vector<FacePiece>& pieces,
                                       const SupportOptions& options, std::size_t* discarded) {
  std::vector<Candidate> out;
  add_ground_pieces(scene, pieces, out);
  add_prisms(scene, pieces, options, out);
  add_tabs(scene, options, out);
  add_curvature_supports(scene, options, out);
  std::size_t dropped = 0;
  std::vector<Candidate> kept = discard_blocked(scene, out, &dropped);
  if (discarded) *discarded = dropped;
  return kept;
}

bool supports_intersect(const Candidate& a, const Candidate& b) {
  if (a.kind == Candidate::Kind::Ground || b.kind == Candidate::Kind::Ground) return false;
  // Quick rejection by bounding boxes of the full bodies.
  auto box = [](const Candidate& c, Vector3d& lo, Vector3d& hi) {
    lo = Vector3d::Constant(INFINITY);
    hi = -lo;
    for (const Triangle& t : c.triangles) {
      for (const Vector3d& p : {t.a, t.b, t.c}) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
    }
  };
  Vector3d alo, ahi, blo, bhi;
  box(a, alo, ahi);
  box(b, blo, bhi);
  if ((alo.array() > bhi.array()).any() || (blo.array() > ahi.array()).any()) return false;
  const std::vector<Triangle> ta = a.kind == Candidate::Kind::Tab ? a.triangles : trimmed_body(a);
  const std::vector<Triangle> tb = b.kind == Candidate::Kind::Tab ? b.triangles : trimmed_body(b);
  for (const Triangle& x : ta) {
    for (const Triangle& y : tb) {
      if (!is_degenerate(x) && !is_degenerate(y) && CGAL::do_intersect(cgal(x), cgal(y))) return true;
    }
  }
  return false;
}

}  // namespace papercraft::fab::detail
