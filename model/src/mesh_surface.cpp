#include "mesh_surface.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numeric>
#include <sstream>
#include <unordered_map>

#include "geometry.hpp"
#include "papercraft/common/errors.hpp"
#include "papercraft/common/format.hpp"
#include "papercraft/model/operation.hpp"
#include "sheet.hpp"

namespace papercraft::model::detail {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

std::uint64_t undirected(std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t{a} << 32) | b;
}
std::uint64_t directed(std::uint32_t a, std::uint32_t b) { return (std::uint64_t{a} << 32) | b; }

struct UnionFind {
  std::vector<std::size_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  std::size_t find(std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  // The smaller root wins, so classes are named by their first element (deterministic).
  void unite(std::size_t a, std::size_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (b < a) std::swap(a, b);
    parent[b] = a;
  }
};

// Every use of an undirected edge: (face, corner k) where the face runs faces[f][k] ->
// faces[f][k + 1] along it.
using EdgeUses = std::unordered_map<std::uint64_t, std::vector<std::pair<std::uint32_t, std::uint32_t>>>;

EdgeUses edge_uses(const Faces& faces) {
  EdgeUses uses;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const auto& face = faces[f];
    for (std::size_t k = 0; k < face.size(); ++k) {
      uses[undirected(face[k], face[(k + 1) % face.size()])].emplace_back(
          static_cast<std::uint32_t>(f), static_cast<std::uint32_t>(k));
    }
  }
  return uses;
}

Vector3d face_vector_area(const std::vector<Vector3d>& positions, const std::vector<std::uint32_t>& face) {
  std::vector<Vector3d> p;
  p.reserve(face.size());
  for (std::uint32_t i : face) p.push_back(positions[i]);
  return geom::vector_area(p);
}

// The position (corner index) of vertex v in a face.
std::size_t corner_of(const std::vector<std::uint32_t>& face, std::uint32_t v) {
  for (std::size_t k = 0; k < face.size(); ++k) {
    if (face[k] == v) return k;
  }
  PAPERCRAFT_ASSERT(false, "vertex not in face");
  return 0;
}

// The counts of a surface: pieces, closed pieces, boundary loops, Euler characteristic.
void count_topology(const std::vector<Eigen::Vector3d>& positions, const Faces& faces, SurfaceStats& stats) {
  const EdgeUses uses = edge_uses(faces);
  UnionFind pieces(faces.size());
  UnionFind loops(positions.size());
  std::vector<char> on_boundary(positions.size(), 0), used(positions.size(), 0), open(faces.size(), 0);
  for (const auto& [key, list] : uses) {
    for (std::size_t i = 1; i < list.size(); ++i) pieces.unite(list[0].first, list[i].first);
    if (list.size() == 1) {
      const auto a = static_cast<std::uint32_t>(key >> 32), b = static_cast<std::uint32_t>(key & 0xFFFFFFFFu);
      loops.unite(a, b);
      on_boundary[a] = on_boundary[b] = 1;
      open[list[0].first] = 1;
    }
  }
  for (const auto& face : faces) {
    for (std::uint32_t v : face) used[v] = 1;
  }
  std::vector<char> piece_open(faces.size(), 0);
  for (std::size_t f = 0; f < faces.size(); ++f) {
    if (open[f]) piece_open[pieces.find(f)] = 1;
  }
  stats.pieces = stats.closed_pieces = stats.boundary_loops = 0;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    if (pieces.find(f) != f) continue;
    ++stats.pieces;
    if (!piece_open[f]) ++stats.closed_pieces;
  }
  long vertices = 0;
  for (std::size_t v = 0; v < positions.size(); ++v) {
    vertices += used[v];
    if (on_boundary[v] && loops.find(v) == v) ++stats.boundary_loops;
  }
  stats.euler = vertices - static_cast<long>(uses.size()) + static_cast<long>(faces.size());
}

}  // namespace

double extent_of(const std::vector<Vector3d>& positions, const Faces& faces) {
  Vector3d lo = Vector3d::Constant(INFINITY), hi = -lo;
  for (const auto& face : faces) {
    for (std::uint32_t i : face) {
      lo = lo.cwiseMin(positions[i]);
      hi = hi.cwiseMax(positions[i]);
    }
  }
  return faces.empty() ? 0.0 : (hi - lo).maxCoeff();
}

SurfaceStats orient_surface(std::vector<Vector3d>& positions, std::vector<Vector2d>& texture,
                            Faces& faces, const FaceNamer& name, std::vector<std::uint32_t>* copied_from) {
  SurfaceStats stats;
  const EdgeUses uses = edge_uses(faces);
  // Non-manifold edges first, in face order so the message names the first one met.
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const auto& face = faces[f];
    for (std::size_t k = 0; k < face.size(); ++k) {
      const std::uint32_t a = face[k], b = face[(k + 1) % face.size()];
      const auto& list = uses.at(undirected(a, b));
      if (list.size() <= 2) continue;
      std::string faces_text;
      for (const auto& [g, j] : list) faces_text += (faces_text.empty() ? "" : ", ") + name(g);
      throw InputError("the edge between vertices " + std::to_string(a) + " and " + std::to_string(b) +
                       " at " + geom::point_text(positions[a]) + " - " + geom::point_text(positions[b]) + " has " +
                       std::to_string(list.size()) + " faces (" + faces_text +
                       "); a paper surface has at most two faces on an edge (non-manifold edge)");
    }
  }
  // Breadth first over each piece: a neighbour running an edge the same way as an oriented face
  // is flipped. `flip` is -1 while a face is not reached.
  std::vector<int> flip(faces.size(), -1);
  std::vector<std::size_t> piece_of(faces.size(), 0);
  std::vector<std::vector<std::size_t>> pieces;
  for (std::size_t seed = 0; seed < faces.size(); ++seed) {
    if (flip[seed] != -1) continue;
    pieces.emplace_back();
    flip[seed] = 0;
    std::deque<std::size_t> queue{seed};
    while (!queue.empty()) {
      const std::size_t f = queue.front();
      queue.pop_front();
      pieces.back().push_back(f);
      piece_of[f] = pieces.size() - 1;
      const auto& face = faces[f];
      for (std::size_t k = 0; k < face.size(); ++k) {
        const std::uint32_t a = face[k], b = face[(k + 1) % face.size()];
        for (const auto& [g, j] : uses.at(undirected(a, b))) {
          if (g == f) continue;
          const bool same_way = faces[g][j] == a;  // both run a -> b as given
          const int wanted = flip[f] ^ static_cast<int>(same_way);
          if (flip[g] == -1) {
            flip[g] = wanted;
            queue.push_back(g);
          } else if (flip[g] != wanted) {
            throw InputError("the surface cannot be oriented consistently (it is non-orientable, "
                             "like a Moebius strip): " + name(f) + " and " + name(g) +
                             " disagree across the edge between vertices " + std::to_string(a) +
                             " and " + std::to_string(b) + " at " + geom::point_text(positions[a]));
          }
        }
      }
    }
  }
  for (const auto& piece : pieces) {
    bool closed = true;
    std::size_t flipped = 0;
    for (std::size_t f : piece) {
      flipped += static_cast<std::size_t>(flip[f]);
      const auto& face = faces[f];
      for (std::size_t k = 0; k < face.size() && closed; ++k) {
        closed = uses.at(undirected(face[k], face[(k + 1) % face.size()])).size() == 2;
      }
    }
    bool reverse_all = false;
    if (closed) {
      // Outward: positive enclosed volume (sum of signed tetrahedra about a point of the piece).
      const Vector3d o = positions[faces[piece[0]][0]];
      double volume = 0.0;
      for (std::size_t f : piece) {
        const auto& face = faces[f];
        const double sign = flip[f] ? -1.0 : 1.0;
        for (std::size_t k = 1; k + 1 < face.size(); ++k) {
          volume += sign * (positions[face[0]] - o).dot((positions[face[k]] - o).cross(positions[face[k + 1]] - o));
        }
      }
      reverse_all = volume < 0.0;
    } else {
      reverse_all = 2 * flipped > piece.size();  // keep the orientation most faces were given
    }
    for (std::size_t f : piece) {
      const bool reverse = (flip[f] != 0) != reverse_all;
      if (reverse) {
        std::reverse(faces[f].begin(), faces[f].end());
        ++stats.flipped;
      }
    }
  }
  stats.split_vertices = split_along_edges(positions, texture, faces, {}, copied_from);
  count_topology(positions, faces, stats);
  return stats;
}

std::size_t split_along_edges(std::vector<Vector3d>& positions, std::vector<Vector2d>& material,
                              Faces& faces,
                              const std::set<std::pair<std::uint32_t, std::uint32_t>>& cut_edges,
                              std::vector<std::uint32_t>* copied_from) {
  std::vector<std::size_t> offset(faces.size() + 1, 0);
  for (std::size_t f = 0; f < faces.size(); ++f) offset[f + 1] = offset[f] + faces[f].size();
  UnionFind corners(offset.back());
  const EdgeUses uses = edge_uses(faces);
  for (const auto& [key, list] : uses) {
    if (list.size() != 2 || list[0].first == list[1].first) continue;
    const auto a = static_cast<std::uint32_t>(key >> 32), b = static_cast<std::uint32_t>(key & 0xFFFFFFFFu);
    if (cut_edges.count({a, b}) || cut_edges.count({b, a})) continue;
    const auto& [f, k] = list[0];
    const auto& [g, j] = list[1];
    for (std::uint32_t v : {a, b}) {
      corners.unite(offset[f] + corner_of(faces[f], v), offset[g] + corner_of(faces[g], v));
    }
  }
  // Per vertex: the class of its first corner (face order) keeps the vertex, others get copies.
  std::vector<std::size_t> first_class(positions.size(), std::numeric_limits<std::size_t>::max());
  std::unordered_map<std::size_t, std::uint32_t> copy_of_class;
  std::size_t copies = 0;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    for (std::size_t k = 0; k < faces[f].size(); ++k) {
      const std::uint32_t v = faces[f][k];
      const std::size_t cls = corners.find(offset[f] + k);
      if (first_class[v] == std::numeric_limits<std::size_t>::max()) first_class[v] = cls;
      if (cls == first_class[v]) continue;
      auto it = copy_of_class.find(cls);
      if (it == copy_of_class.end()) {
        const auto copy = static_cast<std::uint32_t>(positions.size());
        positions.push_back(positions[v]);
        if (!material.empty()) material.push_back(material[v]);
        if (copied_from) copied_from->push_back(v);
        it = copy_of_class.emplace(cls, copy).first;
        ++copies;
      }
      faces[f][k] = it->second;
    }
  }
  return copies;
}

bool is_planar_convex(const std::vector<Vector3d>& p, double scale) {
  if (p.size() < 3) return false;
  const Vector3d area = geom::vector_area(p);
  if (!(area.norm() > 1e-12 * scale * scale)) return false;
  // The same frame and test as the kernel's import (import.cpp), with half its tolerance.
  const Vector3d normal = area.normalized();
  const Vector3d u = (p[1] - p[0]).normalized(), v = normal.cross(u);
  const double tol = kPlanarTolerance * scale;
  std::vector<Vector2d> local;
  for (const Vector3d& q : p) {
    if (std::abs((q - p[0]).dot(normal)) > tol) return false;
    local.emplace_back((q - p[0]).dot(u), (q - p[0]).dot(v));
  }
  return geom::is_convex_ccw(local, tol);
}

std::vector<std::vector<std::size_t>> divide_polygon_2d(const std::vector<Vector2d>& polygon,
                                                        const std::string& name) {
  CreateSheet outline;
  outline.shape = CreateSheet::Shape::Outline;
  outline.outline = polygon;
  SheetOutline parts;
  try {
    parts = sheet_outline(outline);  // CGAL's optimal convex partition (sheet.cpp)
  } catch (const InputError& e) {
    throw InputError(name, "cannot be divided into convex faces: " + std::string(e.what()));
  }
  const bool reversed = geom::signed_area(polygon) < 0.0;  // sheet_outline made it CCW
  std::vector<std::vector<std::size_t>> out;
  for (auto face : parts.faces) {
    if (reversed) {
      for (std::size_t& i : face) i = polygon.size() - 1 - i;
      std::reverse(face.begin(), face.end());
    }
    out.push_back(std::move(face));
  }
  return out;
}

std::vector<std::vector<std::size_t>> divide_polygon(const std::vector<Vector3d>& p, double scale,
                                                     const std::string& name) {
  const std::size_t n = p.size();
  const Vector3d area = geom::vector_area(p);
  if (!(area.norm() > 1e-12 * scale * scale)) throw InputError(name, "has zero area (degenerate face)");
  const Vector3d normal = area.normalized();
  bool planar = true;
  for (const Vector3d& q : p) planar = planar && std::abs((q - p[0]).dot(normal)) <= kPlanarTolerance * scale;
  Vector3d u = p[1] - p[0];
  u = (u - u.dot(normal) * normal).normalized();
  const Vector3d v = normal.cross(u);
  std::vector<Vector2d> q;
  for (const Vector3d& x : p) q.emplace_back((x - p[0]).dot(u), (x - p[0]).dot(v));
  if (planar) return divide_polygon_2d(q, name);

  // Non-planar: ear clipping of the outline seen along the Newell normal (counter-clockwise
  // there). Of the possible ears the one with the largest smallest 3D angle is cut first, so a
  // warped quad is split along its better diagonal.
  std::vector<std::size_t> ring(n);
  std::iota(ring.begin(), ring.end(), 0);
  std::vector<std::vector<std::size_t>> out;
  auto min_angle = [&](std::size_t a, std::size_t b, std::size_t c) {
    auto angle = [&](std::size_t x, std::size_t y, std::size_t z) {
      const Vector3d e1 = p[y] - p[x], e2 = p[z] - p[x];
      return std::atan2(e1.cross(e2).norm(), e1.dot(e2));
    };
    return std::min({angle(a, b, c), angle(b, c, a), angle(c, a, b)});
  };
  while (ring.size() > 3) {
    const std::size_t m = ring.size();
    std::size_t best = m;
    double best_quality = -1.0;
    for (std::size_t i = 0; i < m; ++i) {
      const std::size_t a = ring[(i + m - 1) % m], b = ring[i], c = ring[(i + 1) % m];
      if (!(geom::cross2(q[b] - q[a], q[c] - q[b]) > 0.0)) continue;  // reflex or straight
      bool empty = true;
      for (std::size_t j = 0; j < m && empty; ++j) {
        const std::size_t x = ring[j];
        if (x == a || x == b || x == c) continue;
        empty = !(geom::cross2(q[b] - q[a], q[x] - q[a]) >= 0.0 && geom::cross2(q[c] - q[b], q[x] - q[b]) >= 0.0 &&
                  geom::cross2(q[a] - q[c], q[x] - q[c]) >= 0.0);
      }
      if (!empty) continue;
      const double quality = min_angle(a, b, c);
      if (quality > best_quality) {
        best_quality = quality;
        best = i;
      }
    }
    if (best == m) {
      throw InputError(name, "is not planar, and its outline seen along its normal crosses itself, so "
                             "it cannot be divided into triangles");
    }
    out.push_back({ring[(best + m - 1) % m], ring[best], ring[(best + 1) % m]});
    ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(best));
  }
  out.push_back(ring);
  for (const auto& tri : out) {
    if (!((p[tri[1]] - p[tri[0]]).cross(p[tri[2]] - p[tri[0]]).norm() > 2e-12 * scale * scale)) {
      throw InputError(name, "is not planar and dividing it into triangles gives a zero-area one "
                             "(collinear vertices)");
    }
  }
  return out;
}

namespace {

constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

// Unfolds a surface face by face onto the sheet: each piece (connected set of faces) from its
// largest face, breadth first across shared edges, pieces laid side by side. corner[f][k] is
// where corner k of face f lands; the corners are numbered offset[f] + k for the classes of
// corners that become one sheet vertex.
class SurfaceUnfolding {
 public:
  SurfaceUnfolding(const std::vector<Vector3d>& positions, const Faces& faces, double scale)
      : positions_(positions), faces_(faces), scale_(scale), nf_(faces.size()), normal_(nf_), area_(nf_),
        corner_(nf_), rank_(nf_, kNone), piece_of_(nf_, 0), offset_(nf_ + 1, 0) {
    for (std::size_t f = 0; f < nf_; ++f) {
      for (std::size_t k = 0; k < faces[f].size(); ++k) {
        half_.emplace(directed(faces[f][k], faces[f][(k + 1) % faces[f].size()]),
                      std::make_pair(static_cast<std::uint32_t>(f), static_cast<std::uint32_t>(k)));
      }
    }
    for (std::size_t f = 0; f < nf_; ++f) {
      const Vector3d a = face_vector_area(positions, faces[f]);
      area_[f] = a.norm();
      normal_[f] = a.normalized();
    }
    for (std::size_t f = 0; f < nf_; ++f) offset_[f + 1] = offset_[f] + faces[f].size();
  }

  void unfold_pieces() {
    std::vector<char> seen(nf_, 0);
    for (std::size_t seed = 0; seed < nf_; ++seed) {
      if (seen[seed]) continue;
      const std::vector<std::size_t> piece = collect_piece(seed, seen);
      const std::size_t root = root_of(piece);
      lay_root(root);
      unfold_from(root);
      place_piece(piece);
      record_topology(piece);
    }
  }

  // Corners of a vertex that unfold to one point are one vertex on the sheet.
  UnionFind corner_classes(bool allow_cuts) const {
    UnionFind classes(offset_.back());
    // On a disc every loop shrinks to a point, so the points of a vertex can differ only by
    // rounding or by defects under the tolerance: it stays one vertex, never a cut. Elsewhere (a
    // cylinder, a ring) they may lie apart, and with allow_cuts the surface is cut open there.
    std::vector<std::size_t> first(positions_.size(), kNone);
    for (std::size_t f = 0; f < nf_; ++f) {
      if (allow_cuts && !disc_[piece_of_[f]]) continue;
      for (std::size_t k = 0; k < faces_[f].size(); ++k) {
        std::size_t& c = first[faces_[f][k]];
        if (c == kNone) c = offset_[f] + k;
        classes.unite(c, offset_[f] + k);
      }
    }
    if (allow_cuts) unite_across_edges(classes);
    return classes;
  }

  // Each class: its point is the corner of the face unfolded first (class -> (rank, corner)).
  std::unordered_map<std::size_t, std::pair<std::size_t, std::size_t>> representatives(UnionFind& classes) const {
    std::unordered_map<std::size_t, std::pair<std::size_t, std::size_t>> representative;
    for (std::size_t f = 0; f < nf_; ++f) {
      for (std::size_t k = 0; k < faces_[f].size(); ++k) {
        const std::size_t cls = classes.find(offset_[f] + k);
        auto [it, fresh] = representative.emplace(cls, std::make_pair(rank_[f], offset_[f] + k));
        if (!fresh && rank_[f] < it->second.first) it->second = {rank_[f], offset_[f] + k};
      }
    }
    return representative;
  }

  Vector2d corner_point(std::size_t c) const {
    const std::size_t h = static_cast<std::size_t>(std::upper_bound(offset_.begin(), offset_.end(), c) - offset_.begin()) - 1;
    return corner_[h][c - offset_[h]];
  }
  std::size_t corner_index(std::size_t f, std::size_t k) const { return offset_[f] + k; }
  std::size_t piece_of(std::size_t f) const { return piece_of_[f]; }
  bool is_disc(std::size_t piece) const { return disc_[piece]; }

 private:
  // The piece's faces, reached across shared edges from `seed`.
  std::vector<std::size_t> collect_piece(std::size_t seed, std::vector<char>& seen) const {
    std::vector<std::size_t> piece{seed};
    seen[seed] = 1;
    for (std::size_t i = 0; i < piece.size(); ++i) {
      const auto& face = faces_[piece[i]];
      for (std::size_t k = 0; k < face.size(); ++k) {
        auto it = half_.find(directed(face[(k + 1) % face.size()], face[k]));
        if (it != half_.end() && !seen[it->second.first]) {
          seen[it->second.first] = 1;
          piece.push_back(it->second.first);
        }
      }
    }
    return piece;
  }

  // The piece's largest face (ties: lowest index).
  std::size_t root_of(const std::vector<std::size_t>& piece) const {
    std::size_t root = piece[0];
    for (std::size_t f : piece) {
      if (area_[f] > area_[root] || (area_[f] == area_[root] && f < root)) root = f;
    }
    return root;
  }

  // The root keeps world coordinates projected on its plane: a sheet lying in the XY plane
  // front side up gets material (u, v) = (x, y), as create_sheet does.
  void lay_root(std::size_t root) {
    const Vector3d n = normal_[root];
    Vector3d u = Vector3d::UnitX() - n.x() * n;
    if (u.norm() < 0.5) u = Vector3d::UnitY() - n.y() * n;
    u.normalize();
    const Vector3d v = n.cross(u);
    for (std::uint32_t i : faces_[root]) corner_[root].emplace_back(positions_[i].dot(u), positions_[i].dot(v));
    rank_[root] = next_rank_++;
  }

  void unfold_from(std::size_t root) {
    std::deque<std::size_t> queue{root};
    while (!queue.empty()) {
      const std::size_t f = queue.front();
      queue.pop_front();
      const auto& face = faces_[f];
      for (std::size_t k = 0; k < face.size(); ++k) {
        const std::uint32_t a = face[k], b = face[(k + 1) % face.size()];
        auto it = half_.find(directed(b, a));
        if (it == half_.end()) continue;
        const std::size_t g = it->second.first;
        if (rank_[g] != kNone) continue;
        // Unfold g about the shared edge: its own rigid frame on a -> b, placed on the sheet
        // along the edge's image in f. g lies right of a -> b (it runs b -> a), in 3D and on
        // the sheet alike, so the map keeps orientation.
        const Vector3d e1 = (positions_[b] - positions_[a]).normalized();
        const Vector3d e2 = normal_[g].cross(e1);
        const Vector2d ma = corner_[f][k], mb = corner_[f][(k + 1) % face.size()];
        const Vector2d d = (mb - ma).normalized(), d_perp(-d.y(), d.x());
        for (std::uint32_t i : faces_[g]) {
          const Vector3d r = positions_[i] - positions_[a];
          corner_[g].push_back(ma + r.dot(e1) * d + r.dot(e2) * d_perp);
        }
        rank_[g] = next_rank_++;
        queue.push_back(g);
      }
    }
  }

  // Lay pieces side by side where their sheets would overlap.
  void place_piece(const std::vector<std::size_t>& piece) {
    Eigen::AlignedBox2d box;
    for (std::size_t f : piece) {
      for (const Vector2d& m : corner_[f]) box.extend(m);
    }
    bool overlaps = false;
    for (const auto& other : boxes_) overlaps = overlaps || other.intersects(box);
    if (overlaps) {
      const Vector2d shift(laid_max_u_ + 0.05 * scale_ - box.min().x(), 0.0);
      for (std::size_t f : piece) {
        for (Vector2d& m : corner_[f]) m += shift;
      }
      box.translate(shift);
    }
    laid_max_u_ = std::max(laid_max_u_, box.max().x());
    boxes_.push_back(box);
  }

  // Is the piece a disc (Euler characteristic 1, one boundary loop)?
  void record_topology(const std::vector<std::size_t>& piece) {
    Faces own;
    for (std::size_t f : piece) {
      own.push_back(faces_[f]);
      piece_of_[f] = disc_.size();
    }
    SurfaceStats topology;
    count_topology(positions_, own, topology);
    disc_.push_back(topology.euler == 1 && topology.boundary_loops == 1);
  }

  // Off the discs, the corners on both sides of an edge that unfold to the same points.
  void unite_across_edges(UnionFind& classes) const {
    const double apart = kSeparateTolerance * scale_;
    for (std::size_t f = 0; f < nf_; ++f) {
      if (disc_[piece_of_[f]]) continue;
      const auto& face = faces_[f];
      for (std::size_t k = 0; k < face.size(); ++k) {
        const std::uint32_t a = face[k], b = face[(k + 1) % face.size()];
        auto it = half_.find(directed(b, a));
        if (it == half_.end()) continue;
        const std::size_t g = it->second.first, j = it->second.second;  // g runs b -> a at j
        const std::size_t ga = offset_[g] + (j + 1) % faces_[g].size(), gb = offset_[g] + j;
        const std::size_t fa = offset_[f] + k, fb = offset_[f] + (k + 1) % face.size();
        if ((corner_point(fa) - corner_point(ga)).norm() <= apart &&
            (corner_point(fb) - corner_point(gb)).norm() <= apart) {
          classes.unite(fa, ga);
          classes.unite(fb, gb);
        }
      }
    }
  }

  const std::vector<Vector3d>& positions_;
  const Faces& faces_;
  double scale_;
  std::size_t nf_;
  std::unordered_map<std::uint64_t, std::pair<std::uint32_t, std::uint32_t>> half_;  // a->b: (face, k)
  std::vector<Vector3d> normal_;
  std::vector<double> area_;
  std::vector<std::vector<Vector2d>> corner_;
  std::vector<std::size_t> rank_;  // visiting order
  std::size_t next_rank_ = 0;
  double laid_max_u_ = -INFINITY;
  std::vector<Eigen::AlignedBox2d> boxes_;
  std::vector<std::size_t> piece_of_;
  std::vector<char> disc_;  // per piece
  std::vector<std::size_t> offset_;
};

// One vertex per class; the first class of a vertex keeps its index.
void split_classes_into_vertices(const std::vector<Vector3d>& positions, const Faces& faces,
                                 const SurfaceUnfolding& unfolding, UnionFind& classes,
                                 const std::unordered_map<std::size_t, std::pair<std::size_t, std::size_t>>& representative,
                                 Development& dev) {
  dev.positions = positions;
  dev.material.assign(positions.size(), Vector2d::Zero());
  dev.source.resize(positions.size());
  std::iota(dev.source.begin(), dev.source.end(), 0u);
  dev.faces = faces;
  std::vector<std::size_t> first_class(positions.size(), kNone);
  std::unordered_map<std::size_t, std::uint32_t> copy_of;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    for (std::size_t k = 0; k < faces[f].size(); ++k) {
      const std::uint32_t v = faces[f][k];
      const std::size_t cls = classes.find(unfolding.corner_index(f, k));
      const Vector2d m = unfolding.corner_point(representative.at(cls).second);
      if (first_class[v] == kNone) {
        first_class[v] = cls;
        dev.material[v] = m;
      }
      if (cls == first_class[v]) continue;
      auto it = copy_of.find(cls);
      if (it == copy_of.end()) {
        it = copy_of.emplace(cls, static_cast<std::uint32_t>(dev.positions.size())).first;
        dev.positions.push_back(positions[v]);
        dev.material.push_back(m);
        dev.source.push_back(v);
        ++dev.cut_vertices;
      }
      dev.faces[f][k] = it->second;
    }
  }
}

}  // namespace

Development develop_surface(const std::vector<Vector3d>& positions, const Faces& faces, bool allow_cuts,
                            double scale) {
  Development dev;
  SurfaceUnfolding unfolding(positions, faces, scale);
  unfolding.unfold_pieces();
  UnionFind classes = unfolding.corner_classes(allow_cuts);
  const double exact = kMaterialTolerance * scale, apart = kSeparateTolerance * scale;
  const auto representative = unfolding.representatives(classes);
  std::uint32_t worst_vertex = 0;
  std::size_t worst_piece = 0;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    for (std::size_t k = 0; k < faces[f].size(); ++k) {
      const std::size_t c = unfolding.corner_index(f, k);
      const double gap = (unfolding.corner_point(c) - unfolding.corner_point(representative.at(classes.find(c)).second)).norm();
      if (gap > dev.mismatch_m) {
        dev.mismatch_m = gap;
        worst_vertex = faces[f][k];
        worst_piece = unfolding.piece_of(f);
      }
    }
  }
  if (dev.mismatch_m > exact) {
    const std::string where = "vertex " + std::to_string(worst_vertex) + " at " + geom::point_text(positions[worst_vertex]);
    if (!allow_cuts && !unfolding.is_disc(worst_piece) && dev.mismatch_m > apart) {
      dev.reason = "the surface unfolds without stretching but not into one piece: " + where +
                   " unfolds to points " + format_significant(dev.mismatch_m, 3) +
                   " m apart (it is not a disc: a cylinder or a ring needs a cut; cut_to_develop / "
                   "--cut-to-develop cuts it open along edges)";
    } else {
      dev.reason = "unfolding face by face, " + where + " lands at points " + format_significant(dev.mismatch_m, 3) +
                   " m apart, more than the " + format_significant(exact, 3) +
                   " m the kernel's isometry check allows (angle defects just under the "
                   "tolerance, or coordinates of low precision)";
    }
    return dev;
  }
  split_classes_into_vertices(positions, faces, unfolding, classes, representative, dev);
  std::string why;
  if (!is_isometric_development(dev.positions, dev.material, dev.faces, scale, &why)) {
    dev.reason = "the unfolding is not isometric within the kernel's tolerance: " + why;
    return dev;
  }
  dev.ok = true;
  return dev;
}

bool is_isometric_development(const std::vector<Vector3d>& positions, const std::vector<Vector2d>& material,
                              const Faces& faces, double scale, std::string* why) {
  if (material.size() != positions.size()) {
    if (why) *why = "there are " + std::to_string(material.size()) + " material points for " +
                    std::to_string(positions.size()) + " vertices";
    return false;
  }
  const double tol = 1e-9 * scale;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const auto& face = faces[f];
    std::vector<Vector2d> m;
    for (std::uint32_t i : face) m.push_back(material[i]);
    if (!(geom::signed_area(m) > 0.0)) {
      if (why) *why = "face " + std::to_string(f) + " is clockwise or degenerate on the sheet";
      return false;
    }
    // The kernel compares every edge and every distance from the first vertex (import.cpp);
    // here with half its tolerance.
    for (std::size_t a = 0; a < face.size(); ++a) {
      const std::size_t b = (a + 1) % face.size();
      const double pairs[2][2] = {{(positions[face[b]] - positions[face[a]]).norm(), (m[b] - m[a]).norm()},
                                  {(positions[face[a]] - positions[face[0]]).norm(), (m[a] - m[0]).norm()}};
      for (const auto& pr : pairs) {
        if (std::abs(pr[0] - pr[1]) > 0.5 * (1e-7 * pr[1] + tol)) {
          if (why) {
            *why = "face " + std::to_string(f) + ": a side or diagonal is " + format_significant(pr[0], 3) + " m in 3D and " +
                   format_significant(pr[1], 3) + " m on the sheet";
          }
          return false;
        }
      }
    }
  }
  return true;
}

}  // namespace papercraft::model::detail
